"""The game's config preprocessor: ``#include``, ``#define`` (with and without
arguments, ``#`` and ``##``), ``#undef``, ``#ifdef``/``#ifndef``/``#if``/``#else``/``#endif``
(``#if`` on a value, two values compared, or ``__has_include("file")``), line
continuations and comments, with every output character traced back to its file, line
and column.

Written here rather than taken from pcpp (a C99 preprocessor): the game's lexical
rules are not C's (strings escape quotes as ``""`` and keep backslashes, as in
``"\\A3\\data\\"``; ``'`` is an ordinary character), includes are game paths resolved
through addon prefixes, macro arguments keep their spaces, and a value from a macro
must be located at the macro's use, not its definition. Everything is bounded:
include depth and cycles, macro nesting, and the total output, so a hostile file
gives a finding in bounded time and memory.
"""

from __future__ import annotations

import io
import os
import re
from array import array
from bisect import bisect_right
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

from ..fileio import FileTooLargeError, read_regular, reason

#: A config larger than this is not read (the largest real ones are a few MB).
MAX_FILE_BYTES = 32 * 1024**2
#: The preprocessed text of one config, includes and macros expanded, at most.
MAX_OUTPUT_CHARS = 16 * 1024**2
MAX_INCLUDE_DEPTH = 32
MAX_MACRO_DEPTH = 64


class Loc(NamedTuple):
    """A place in a source file; line and column count from 1."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class Unreadable(NamedTuple):
    """A file that cannot be read at all (gone, a FIFO or device, no permission, over the
    size limit), and why: an input not checked, as an animation that cannot be read is."""

    file: Path
    reason: str


class Problem(NamedTuple):
    """Something the preprocessor could not do: ``code`` is the rule (RTM708/710/711),
    ``path`` the directive (``#include``), empty for the file as a whole; ``unreadable``
    when that is a file that cannot be read (the config, or the file an #include names)."""

    code: str
    loc: Loc
    message: str
    path: str = ""
    unreadable: Unreadable | None = None


class _Source:
    """One file's text and where its lines start."""

    __slots__ = ("path", "text", "line_starts")

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.text = text
        self.line_starts = array("q", [0])  # 8 bytes a line, not an int object
        self.line_starts.extend(m.end() for m in re.finditer("\n", text))

    def loc(self, offset: int) -> Loc:
        line = bisect_right(self.line_starts, offset)
        return Loc(self.path, line, offset - self.line_starts[line - 1] + 1)


@dataclass
class Mapped:
    """Preprocessed text and, for every run of it, where it came from.

    Span ``i`` covers the output from ``starts[i]`` to the next span: a literal one copies
    ``sources[i]`` from ``offsets[i]`` on, character for character (text copied on from
    where the last one ends extends it); another (a macro's expansion) is located as a
    whole at ``offsets[i]``, the macro's use. The text and the spans are kept compact (a
    few bytes a character and a span, no object a line): a config of a few MB is one
    string, not a string and a tuple a line. ``unread_from`` is where the first
    ``#include`` not read would have put its text (None: every one was read): what comes
    before it cannot be its fault. ``files`` are the files read into it, in order, each
    with where its text starts.
    """

    starts: array[int] = field(default_factory=lambda: array("q"))
    offsets: array[int] = field(default_factory=lambda: array("q"))
    literal: bytearray = field(default_factory=bytearray)
    sources: list[_Source] = field(default_factory=list)
    size: int = 0
    unread_from: int | None = None
    files: list[tuple[Path, int]] = field(default_factory=list)
    _buffer: io.StringIO = field(default_factory=io.StringIO, repr=False)
    _text: str | None = field(default=None, repr=False)

    def __repr__(self) -> str:  # the fields hold the whole text: a REPL would print megabytes
        return f"<Mapped: {self.size:,} characters from {len(self.files)} files>"

    def add(self, text: str, source: _Source, offset: int, literal: bool) -> None:
        if not text:
            return
        self._buffer.write(text)
        self._text = None
        if not (literal and self.literal and self.literal[-1] and self.sources[-1] is source
                and self.offsets[-1] + self.size - self.starts[-1] == offset):
            self.starts.append(self.size)
            self.offsets.append(offset)
            self.literal.append(literal)
            self.sources.append(source)
        self.size += len(text)

    @property
    def text(self) -> str:
        if self._text is None:
            self._text = self._buffer.getvalue()
        return self._text

    def locate(self, pos: int) -> Loc | None:
        """The source place of output character ``pos`` (the end maps to the last one)."""
        if not self.starts:
            return None
        i = max(0, bisect_right(self.starts, pos) - 1)
        offset = self.offsets[i]
        if self.literal[i]:
            end = self.starts[i + 1] if i + 1 < len(self.starts) else self.size
            offset += min(pos - self.starts[i], end - self.starts[i] - (pos >= self.size))
        return self.sources[i].loc(offset)


#: Game path resolution: (path as written, the including file) -> a file, or a reason.
Resolver = Callable[[str, str], "Path | str"]

# The lexical pieces of a source file, in order of precedence.
_PIECES = re.compile(
    r'(?P<str>"(?:[^"\n]|"")*"?)'
    r"|(?P<line>//[^\n]*)"
    r"|(?P<block>/\*(?:.|\n)*?(?:\*/|\Z))"
    # a '\' ending a line continues it, also with blanks or a // comment after it, as in
    # CBA's F_FILEPATH (``...;\ // \MAINPREFIX\...``), which every CBA-based config includes
    r"|(?P<cont>\\[ \t]*(?://[^\n]*)?\r?\n)"
    r"|(?P<nl>\r?\n)"
    r'|(?P<text>[^"/\\\r\n]+|[/\\\r])'
)
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_DIRECTIVE = re.compile(r"\s*#\s*([A-Za-z_]*)\s*")
_DEFINE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(\([^)]*\))?")
# ``#if`` as the game (and HEMTT) take it: one value, or two compared; or whether a file exists.
# The operands hold no operator character, so the match cannot backtrack (a run of
# operators is refused in one pass).
_COMPARISON = re.compile(r"([^\s=!<>]+)\s*(==|!=|<=|>=|<|>)\s*([^\s=!<>]+)")
# The numbers ``#if`` takes: hex or decimal integers (alone or compared), decimals with a
# fraction or exponent (compared); not Python's extras (``1_0``, ``nan``, ``inf``, ``0o7``).
_HEX = re.compile(r"[+-]?0[xX]([0-9a-fA-F]+)")
_DECIMAL = re.compile(r"[+-]?([0-9]+)")
_REAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
#: A message quotes at most this much of what it cannot evaluate.
_SHOWN_CHARS = 60
_HAS_INCLUDE = re.compile(r'__has_include\s*\(\s*(?:"([^"]*)"|<([^>]*)>)\s*\)')
# Inside macro text: strings, identifiers, the operators # and ##, everything else.
_MACRO_TOKENS = re.compile(r'"(?:[^"]|"")*"?|[A-Za-z_][A-Za-z0-9_]*|##|#|[^"A-Za-z_#]+')


class _Macro(NamedTuple):
    params: tuple[str, ...] | None  # None: an object-like macro
    body: str


class _Made(NamedTuple):
    """An expansion made: its text, how many levels of macros below its own it entered,
    and how many characters it counted towards MAX_OUTPUT_CHARS."""

    text: str
    height: int
    counted: int


class _Abort(Exception):
    """A limit was hit (and said): the rest of the config is not read."""


class _Line(NamedTuple):
    """A logical line: its text (comments removed, continuations joined) and, per
    piece of it, ``(start in text, offset in the source)``."""

    text: str
    pieces: list[tuple[int, int]]
    start: int  # source offset of its first character
    end: int  # source offset of the newline after it (or of the end of the file)

    def offset(self, i: int) -> int:
        """The source offset of character ``i`` of the text."""
        k = max(0, bisect_right([p[0] for p in self.pieces], i) - 1)
        start, at = self.pieces[k]
        return at + i - start


def _lines(source: _Source, problems: list[Problem]) -> Iterator[_Line]:
    """The logical lines, one at a time (a list of them took ten times the file)."""
    text_parts: list[str] = []
    pieces: list[tuple[int, int]] = []
    length = 0
    first = 0
    for m in _PIECES.finditer(source.text):
        kind = m.lastgroup
        if kind == "nl":
            yield _Line("".join(text_parts), pieces, first, m.start())
            text_parts, pieces, length, first = [], [], 0, m.end()
            continue
        if kind == "cont":
            continue
        piece = m.group()
        if kind == "line":
            continue
        if kind == "block":
            if not piece.endswith("*/") or len(piece) < 4:
                problems.append(Problem("RTM710", source.loc(m.start()), "unterminated /* comment",
                                        "comment"))
            piece = " "
        if not text_parts:
            first = m.start()
        pieces.append((length, m.start()))
        text_parts.append(piece)
        length += len(piece)
    yield _Line("".join(text_parts), pieces, first, len(source.text))


def decode_text(data: bytes) -> str:
    """Config text: UTF-8 (with or without BOM), else a single-byte code page."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:  # older files are in a Windows code page; names are ASCII
        return data.decode("latin-1")


#: How much of a file with a NUL byte is looked at to tell UTF-16 text from binary data.
_UTF16_SAMPLE = 4096


def utf16_order(data: bytes) -> str | None:
    """``"little-endian"`` or ``"big-endian"`` for UTF-16 text, else None: by its byte-order
    mark, or (saved without one) by its first characters, three in four of them ASCII, each
    a NUL byte and the ASCII one, in the same order."""
    if data.startswith(b"\xff\xfe"):
        return "little-endian"
    if data.startswith(b"\xfe\xff"):
        return "big-endian"
    sample = data[:_UTF16_SAMPLE]
    units = len(sample) // 2
    if b"\0" not in sample or not units:  # ASCII in UTF-16 has NULs: text is not counted
        return None
    for order, low, high in (("little-endian", 0, 1), ("big-endian", 1, 0)):
        ascii_units = sum(1 for lo, hi in zip(sample[low::2], sample[high::2])
                          if hi == 0 and 0 < lo < 0x80)
        if 4 * ascii_units >= 3 * units:
            return order
    return None


def read_config(path: Path, shown: str, max_bytes: int = MAX_FILE_BYTES) -> str | Problem:
    """A config file's text, or why it is not one (over ``max_bytes`` or
    :data:`MAX_FILE_BYTES`, binary, UTF-16, unreadable)."""
    where = Loc(shown, 1, 1)
    limit = min(max_bytes, MAX_FILE_BYTES)
    try:
        data = read_regular(path, limit)  # a FIFO or device is not waited for
    except (FileTooLargeError, OSError) as exc:
        why = (f"{exc.size} bytes; configs over {limit} bytes are not read"
               if isinstance(exc, FileTooLargeError) else reason(exc))
        return Problem("RTM710", where, f"cannot be read: {why}", unreadable=Unreadable(path, why))
    if data.startswith(b"\0raP"):
        return Problem("RTM710", where, "a rapified (binarised) config, not config text; "
                                        "check the source it was made from")
    order = utf16_order(data)
    if order is not None:  # Notepad's "Unicode": the text is there, in a form not read
        return Problem("RTM710", where, f"UTF-16 text ({order}), which neither the game's nor "
                                        "the binariser's config reader reads (they read UTF-8 "
                                        "or the ANSI code page); save it as UTF-8")
    nul = data.find(b"\0")
    if nul >= 0:
        return Problem("RTM710", where, f"binary data (a NUL byte at offset {nul}), not "
                                        "config text")
    return decode_text(data)


class Preprocessor:
    """Preprocesses one config (and what it includes) into :class:`Mapped` text.

    ``resolve`` turns an ``#include`` path into a file, or a reason it names none:
    ``"outside"`` (a prefix no checked root provides: RTM708) or a message (RTM711).
    ``shown`` renders a file's path in findings; a file over ``max_bytes`` is not read
    (:func:`read_config`).
    """

    def __init__(self, resolve: Resolver, shown: Callable[[Path], str] = str,
                 max_bytes: int = MAX_FILE_BYTES) -> None:
        self.resolve = resolve
        self.shown = shown
        self.max_bytes = max_bytes
        self.macros: dict[str, _Macro] = {}
        self.problems: list[Problem] = []
        self.out = Mapped()
        self.aborted = False
        self.expanded = 0  # characters made by macro expansion, at every nesting level
        # Expansions made (while no #define or #undef changes the macros), each with how
        # deep it nested and how many characters it counted: CBA's GVAR(x) is a dozen
        # expansions, the same for every x but the last, and a config makes thousands.
        self._made: dict[tuple[str, tuple[str, ...] | None, frozenset[str]], _Made] = {}
        self._deepest = 0  # the deepest nesting of macros entered in the expansion being made
        # The #includes not read (outside the checked tree, missing, too deep): the macros
        # they define are undefined. A loop is not one: the file it names is being read.
        self.unread: list[Problem] = []

    @property
    def files(self) -> list[Path]:
        """The files read, in order (the config first)."""
        return [file for file, _ in self.out.files]

    def run(self, path: Path, text: str | None = None) -> Mapped:
        """The file at ``path`` (or ``text`` as if it were that file) preprocessed."""
        if text is None:
            read = read_config(path, self.shown(path), self.max_bytes)
            if isinstance(read, Problem):
                self.problems.append(read)
                self.aborted = True
                return self.out
            text = read
        try:
            self._file(path, text, ())
        except _Abort:
            self.aborted = True
        return self.out

    # --- files and directives -----------------------------------------------------------

    def _file(self, path: Path, text: str, chain: tuple[Path, ...]) -> None:
        source = _Source(self.shown(path), text)
        self.out.files.append((path, self.out.size))
        chain = chain + (path,)
        # (active, taken, where it opened); a block inside a skipped one is never active, so
        # the innermost says whether every enclosing block is (no pass over them a line)
        conditions: list[tuple[bool, bool, Loc]] = []
        for line in _lines(source, self.problems):
            active = conditions[-1][0] if conditions else True
            directive = _DIRECTIVE.match(line.text)
            if directive is None:
                if active:
                    self._emit(line, source)
                    self._check_size(source, line.end)  # before the '\n' a last line is given
                    self.out.add("\n", source, line.end, True)
                continue
            name, rest = directive.group(1), line.text[directive.end():].strip()
            where = source.loc(line.offset(line.text.index("#")))
            if name in ("ifdef", "ifndef", "if"):
                truth = self._condition(name, rest, where, path) if active else False
                conditions.append((truth, truth or not active, where))  # inside a skipped
                # block no branch is taken, nor evaluated
            elif name in ("else", "elif"):
                if not conditions:
                    self._problem("RTM710", where, f"#{name} without #if, #ifdef or #ifndef", name)
                    continue
                _, taken, opened = conditions[-1]
                truth = not taken and (name == "else"
                                       or self._condition("if", rest, where, path))
                conditions[-1] = (truth, taken or truth, opened)
            elif name == "endif":
                if conditions:
                    conditions.pop()
                else:
                    self._problem("RTM710", where, "#endif without #if, #ifdef or #ifndef", name)
            elif not active:
                continue
            elif name == "include":
                self._include(rest, where, chain)
            elif name == "define":
                self._define(rest, where)
            elif name == "undef":
                self.macros.pop(rest.split()[0] if rest else "", None)
                self._made.clear()
            elif name not in ("pragma", "line", ""):  # "#" alone is the null directive
                self._problem("RTM710", where, f"unknown preprocessor directive '#{name}'", name)
        for _, _, opened in conditions:
            self._problem("RTM710", opened, "#if, #ifdef or #ifndef is not closed with #endif", "if")

    def _problem(self, code: str, loc: Loc, message: str, directive: str = "",
                 unreadable: Unreadable | None = None) -> None:
        self.problems.append(Problem(code, loc, message, f"#{directive}" if directive else "macro",
                                     unreadable))

    def _condition(self, name: str, rest: str, where: Loc, including: Path) -> bool:
        if name != "if":
            word = _IDENT.match(rest)
            if word is None:
                self._problem("RTM710", where, f"#{name} needs a macro name", name)
                return False
            return (word.group() in self.macros) == (name == "ifdef")
        has = _HAS_INCLUDE.fullmatch(rest)
        if has is not None:  # evaluated by the game when it loads the config
            written = has.group(1) if has.group(1) is not None else has.group(2)
            target = self.resolve(written, str(including))
            if target == "outside":  # the game may find it, and read what defines macros
                self._not_read("RTM708", where, f"#if __has_include(\"{written}\"): outside the "
                                                "checked tree; taken as absent", "if")
            return not isinstance(target, str)
        value = self._expand(rest, frozenset(), 0, where).strip()
        compared = _COMPARISON.fullmatch(value)
        if compared is None:
            integer = _HEX.fullmatch(value) or _DECIMAL.fullmatch(value)
            if integer is not None:  # nonzero: no int() of what may be 5000 digits
                return integer.group(1).strip("0") != ""
        else:
            left, operator, right = compared.groups()
            if operator in ("==", "!="):  # as text, as the game compares them
                return (left == right) == (operator == "==")
            a, b = _if_number(left), _if_number(right)
            if a is not None and b is not None:
                return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[operator]
        self._problem("RTM710", where, f"#if {_shorten(rest)}: cannot evaluate "
                                       f"{_shorten(value)!r}; expected an integer, or two values "
                                       "compared with ==, !=, <, <=, >, >= (numbers for the "
                                       "last four)", "if")
        return False

    def _include(self, rest: str, where: Loc, chain: tuple[Path, ...]) -> None:
        m = re.fullmatch(r'"([^"]*)"|<([^>]*)>', rest)
        if m is None:
            self._not_read("RTM711", where, f"#include {rest}: expected \"file\" or <file>")
            return
        written = m.group(1) if m.group(1) is not None else m.group(2)
        target = self.resolve(written, str(chain[-1]))
        if isinstance(target, str):
            if target == "outside":
                self._not_read("RTM708", where, f"#include \"{written}\" is outside the checked "
                                                "tree; not read (macros it defines stay undefined)")
            else:
                self._not_read("RTM711", where, f"#include \"{written}\": {target}")
            return
        if target in chain:  # not an unread include: the file it names is being read
            loop = " -> ".join(self.shown(p) for p in chain[chain.index(target):] + (target,))
            self._problem("RTM711", where, f"#include \"{written}\" includes itself: {loop}",
                          "include")
            return
        if len(chain) > MAX_INCLUDE_DEPTH:
            self._not_read("RTM711", where, f"#include \"{written}\": includes nested deeper "
                                            f"than {MAX_INCLUDE_DEPTH}")
            return
        text = read_config(target, self.shown(target), self.max_bytes)
        if isinstance(text, Problem):
            self._not_read(text.code, where, f"#include \"{written}\": {text.message}",
                           unreadable=text.unreadable)
            return
        self._file(target, text, chain)

    def _not_read(self, code: str, where: Loc, message: str, directive: str = "include",
                  unreadable: Unreadable | None = None) -> None:
        """An #include whose file is not read (or an ``#if __has_include`` of one outside,
        taken as absent): the macros it defines are undefined."""
        self._problem(code, where, message, directive, unreadable)
        self.unread.append(self.problems[-1])
        if self.out.unread_from is None:
            self.out.unread_from = self.out.size

    def _define(self, rest: str, where: Loc) -> None:
        m = _DEFINE.match(rest)
        if m is None:
            self._problem("RTM710", where, "#define needs a macro name", "define")
            return
        params = None
        if m.group(2) is not None:
            params = tuple(p.strip() for p in m.group(2)[1:-1].split(",")) if m.group(2) != "()" else ()
        self.macros[m.group(1)] = _Macro(params, rest[m.end():].strip())
        self._made.clear()

    # --- macro expansion ----------------------------------------------------------------

    def _emit(self, line: _Line, source: _Source) -> None:
        text = line.text
        if not self.macros or not any(w in self.macros for w in _IDENT.findall(text)):
            self._copy(line, source, 0, len(text))  # the common case: no macro on the line
            return
        done = 0  # text before this is written
        for m in _MACRO_TOKENS.finditer(text):
            word = m.group()
            if m.start() < done or word not in self.macros:
                continue
            where = source.loc(line.offset(m.start()))
            expansion, end = self._invoke(word, text, m.end(), frozenset(), 0, where)
            if end is None:
                continue
            self._copy(line, source, done, m.start())
            self.out.add(expansion, source, line.offset(m.start()), False)
            done = end
        self._copy(line, source, done, len(text))

    def _copy(self, line: _Line, source: _Source, start: int, end: int) -> None:
        """Characters start..end of the line, located piece by piece."""
        for k, (p_start, at) in enumerate(line.pieces):
            p_end = line.pieces[k + 1][0] if k + 1 < len(line.pieces) else len(line.text)
            lo, hi = max(start, p_start), min(end, p_end)
            if lo < hi:
                self.out.add(line.text[lo:hi], source, at + lo - p_start, True)

    def _check_size(self, source: _Source, offset: int) -> None:
        """Stop (said at the end of the line just read) past MAX_OUTPUT_CHARS: a
        macro's expansion is bounded as it is made, the text it is put in here."""
        if self.out.size > MAX_OUTPUT_CHARS:
            self.problems.append(Problem("RTM710", source.loc(offset), f"the config is more "
                                         f"than {MAX_OUTPUT_CHARS} characters, its includes "
                                         "and macros expanded; reading stopped"))
            raise _Abort

    def _expand(self, text: str, disabled: frozenset[str], depth: int, where: Loc) -> str:
        """``text`` with its macros expanded (they are located at ``where``)."""
        out: list[str] = []
        done = 0
        for m in _MACRO_TOKENS.finditer(text):
            if m.start() < done:  # inside a macro call's arguments, already consumed
                continue
            word = m.group()
            if word not in self.macros or word in disabled:
                continue
            expansion, end = self._invoke(word, text, m.end(), disabled, depth, where)
            if end is None:
                continue
            out.append(text[done:m.start()])
            out.append(expansion)
            done = end
        out.append(text[done:])
        return "".join(out)

    def _invoke(self, name: str, text: str, after: int, disabled: frozenset[str], depth: int,
                where: Loc) -> tuple[str, int | None]:
        """Expand macro ``name`` used at ``text[...after]``: its text and where the use ends
        (None: not a use, e.g. a macro with arguments named without them)."""
        if depth >= MAX_MACRO_DEPTH:
            self._problem("RTM710", where, f"macros nest deeper than {MAX_MACRO_DEPTH} "
                                           f"(at {name!r}); expansion stopped")
            raise _Abort
        macro = self.macros[name]
        end, raw = after, None
        if macro.params is not None:
            args = _arguments(text, after)
            if args is None:
                return "", None
            values, end = args
            raw = tuple(values)
        key = (name, raw, disabled)
        made = self._made.get(key)
        # made before: the same text, counted the same, unless here it would nest too deep
        # or pass the limit (then made again, to stop where the first making would have)
        if made is not None and depth + made.height < MAX_MACRO_DEPTH and (
                self.expanded + made.counted + self.out.size <= MAX_OUTPUT_CHARS):
            self.expanded += made.counted
            self._deepest = max(self._deepest, depth + made.height)
            return made.text, end
        outer, counted, problems = self._deepest, self.expanded, len(self.problems)
        self._deepest = depth
        result = self._make(name, macro, raw, disabled, depth, where)
        if len(self.problems) == problems:
            self._made[key] = _Made(result, self._deepest - depth, self.expanded - counted)
        self._deepest = max(outer, self._deepest)
        return result, end

    def _make(self, name: str, macro: _Macro, values: tuple[str, ...] | None,
              disabled: frozenset[str], depth: int, where: Loc) -> str:
        """The expansion of a use of ``macro`` with the arguments ``values`` as written."""
        body = macro.body
        if macro.params is not None:
            assert values is not None
            # the game expands arguments first, # operands too: QUOTE(PATHTO(x)) works
            expanded = [self._expand(v, disabled, depth + 1, where) for v in values]
            if len(expanded) != len(macro.params) and not (not macro.params and expanded == [""]):
                self._problem("RTM710", where, f"macro {name} takes {len(macro.params)} "
                                               f"arguments, given {len(expanded)}")
            body = _substitute(body, dict(zip(macro.params, expanded)))
        result = self._expand(body, disabled | {name}, depth + 1, where)
        self.expanded += len(result)  # every level counts, so a doubling stops early
        if self.expanded + self.out.size > MAX_OUTPUT_CHARS:
            self._problem("RTM710", where, f"macro {name} expands to more than "
                                           f"{MAX_OUTPUT_CHARS} characters; expansion stopped")
            raise _Abort
        return result


def _if_number(word: str) -> int | float | None:
    """An operand of ``#if a < b`` as a number (hex as ``#if 0x10`` takes it), or None."""
    if _HEX.fullmatch(word):
        return int(word, 16)
    return float(word) if _REAL.fullmatch(word) else None


def _shorten(text: str) -> str:
    """``text``, cut to what a message can quote."""
    return text if len(text) <= _SHOWN_CHARS else f"{text[:_SHOWN_CHARS]}... ({len(text)} chars)"


def _arguments(text: str, at: int) -> tuple[list[str], int] | None:
    """The arguments of a macro call whose '(' follows ``at`` (after blanks), split at
    top-level commas and kept with their spaces; and where the call ends."""
    i = at
    while i < len(text) and text[i] in " \t":
        i += 1
    if i >= len(text) or text[i] != "(":
        return None
    depth, start, values = 0, i + 1, []
    j = i
    while j < len(text):
        c = text[j]
        if c == '"':
            close = text.find('"', j + 1)
            j = len(text) if close < 0 else close
        elif c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
            if depth == 0:
                values.append(text[start:j])
                return values, j + 1
        elif c == "," and depth == 1:
            values.append(text[start:j])
            start = j + 1
        j += 1
    return None


def _substitute(body: str, args: dict[str, str]) -> str:
    """The body with parameters replaced, ``#p`` stringified and ``##`` pasted."""
    out: list[str] = []
    tokens = [m.group() for m in _MACRO_TOKENS.finditer(body)]
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if token == "#" and i + 1 < len(tokens) and tokens[i + 1] in args:
            out.append(f'"{args[tokens[i + 1]]}"')
            i += 2
            continue
        if token == "##":
            if out:
                out[-1] = out[-1].rstrip()
            i += 1
            while i < len(tokens) and tokens[i].isspace():
                i += 1
            continue
        out.append(args.get(token, token))
        i += 1
    return "".join(out)


def preprocess(path: str | os.PathLike[str], resolve: Resolver | None = None,
               shown: Callable[[Path], str] = str) -> tuple[Mapped, list[Problem]]:
    """One config preprocessed: the text with its source map, and the problems met.
    Without ``resolve``, includes are found relative to the including file only."""
    pre = Preprocessor(resolve or relative_resolver, shown)
    out = pre.run(Path(path))
    return out, pre.problems


def relative_resolver(written: str, including: str) -> Path | str:
    """An ``#include`` relative to the including file's folder (backslashes allowed)."""
    target = Path(including).parent / written.replace("\\", "/").lstrip("/")
    return target if target.is_file() else "names no file"
