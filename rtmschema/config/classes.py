"""The game's config language (``config.cpp``, ``model.cfg``, ``.hpp``) after the
preprocessor: ``class A { ... };``, ``class B: A { ... };``, ``class A;`` (forward
declaration), ``delete A;``, ``name = value;``, ``name[] = {...};`` (nested braces),
``name[] += {...};`` (append to the inherited array), strings with ``""`` escaping,
numbers and bare words; ``enum {...};`` blocks (constants for the engine) and
``__EXEC(...)`` statements are skipped, an ``__EVAL(...)`` value is kept as written.

Names are matched ignoring case everywhere, as the game does. Every class and value
keeps its :class:`~rtmschema.config.preprocess.Loc` (file, line, column) through the
preprocessor. The parser goes on after a syntax error (it skips to the end of the
statement), so one run reports every error, each at its place, and one mistake loses
nothing after it: a ';' missing at the end of a line is read as there, as the game reads
on; a class header it cannot read (``class B: public A {``) has its body read, with no
base; an array or string left open ends its statement, not the next one.
"""

from __future__ import annotations

import re
from array import array
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import NamedTuple, TypeAlias

from ..display import shown
from ..errors import RtmError
from .preprocess import Loc, Mapped

Value: TypeAlias = "str | int | float | list[Value]"

#: Classes (and arrays) nest at most this deep (real configs: about 10).
MAX_NESTING = 128
#: After this many syntax errors in one config the rest of it is skipped.
MAX_ERRORS = 50
#: At most this many statements left unread for a macro that was not defined are told.
MAX_UNREAD = 1000


class ConfigError(RtmError):
    """A config that cannot be read: ``path:line:column: reason``."""

    def __init__(self, reason: str, *, path: str, line: int | None = None,
                 column: int | None = None, code: str = "RTM710") -> None:
        self.reason = reason
        self.path = path
        self.line = line
        self.column = column
        self.code = code
        self.class_path = ""  # the class whose body holds the error (set by the parser)
        #: found at or after the first #include not read, whose macros may be its cause
        self.after_unread = False
        #: for the error after which the rest of the config is not read: where that rest
        #: starts in the preprocessed text
        self.rest_from: int | None = None
        #: where the reading goes on after it (a ';' missing at the end of a line: right
        #: there); None: past the end of the statement it broke
        self.resume: int | None = None
        where = path if line is None else f"{path}:{line}:{column}"
        super().__init__(f"{where}: {reason}")

    @property
    def loc(self) -> Loc:
        return Loc(self.path, self.line or 1, self.column or 1)


class Property(NamedTuple):
    """A value, with where its name, its value and (an array's) its elements are in the
    preprocessed text ``mapped``: located through the source map when asked (a config
    of thousands of states is read for the few values a finding names)."""

    name: str
    value: Value
    append: bool  # ``name[] += {...}``: extends the array inherited from the base class
    mapped: Mapped
    at: int  # of the name
    value_at: int
    item_positions: tuple[int, ...] = ()  # an array's own elements (top level)
    #: the property read before this one whose elements its ``+=`` comes after (maybe of
    #: another config, whose text they are located in)
    extends: Property | None = None

    @property
    def loc(self) -> Loc:
        """Where its name is written."""
        return self._locate(self.at)

    @property
    def value_loc(self) -> Loc:
        return self._locate(self.value_at)

    @property
    def line(self) -> int:
        return self.loc.line

    def item_loc(self, i: int) -> Loc:
        """Where element ``i`` of the array (top level) is written."""
        prop = self
        while prop.extends is not None:  # a loop: an array may be appended to 1,000 times
            before = prop.extends.value
            assert isinstance(before, list)  # only an array is extended
            if i >= len(before):
                i -= len(before)
                break
            prop = prop.extends
        if i >= len(prop.item_positions):
            return prop.value_loc
        return prop._locate(prop.item_positions[i])

    def _locate(self, pos: int) -> Loc:
        found = self.mapped.locate(pos)
        assert found is not None  # text holding a property has spans
        return found


@dataclass(eq=False)
class ConfigClass:
    """One ``class`` (a file itself is an unnamed one). ``base`` is the resolved ``: A``
    (None for none, or a base outside the configs read: ``base_name`` keeps its name)."""

    name: str
    loc: Loc = Loc("", 0, 0)
    outer: ConfigClass | None = None
    base: ConfigClass | None = None
    base_name: str = ""
    defined: bool = True  # False for a class only forward-declared with ``class A;``
    unit: int = 0  # which config (config.cpp with its includes) defined it
    members: dict[str, Property | ConfigClass] = field(default_factory=dict)  # by lower name

    def __repr__(self) -> str:  # not the fields: outer and base lead to the whole tree
        return (f"<ConfigClass {self.path or '(file)'} at {self.loc}, "
                f"{len(self.members)} members>")

    @property
    def line(self) -> int:
        return self.loc.line

    @property
    def column(self) -> int:
        return self.loc.column

    @property
    def path(self) -> str:
        """``CfgMovesBasic.States.Walk``: the names from the root."""
        names = []
        cls: ConfigClass | None = self
        while cls is not None and cls.outer is not None:
            names.append(cls.name)
            cls = cls.outer
        return ".".join(reversed(names))

    def ancestors(self) -> Iterator[ConfigClass]:
        """This class, then its base, its base's base...; stops at a loop."""
        seen: set[int] = set()
        cls: ConfigClass | None = self
        while cls is not None and id(cls) not in seen:
            seen.add(id(cls))
            yield cls
            cls = cls.base

    def member(self, name: str) -> Property | ConfigClass | None:
        """What ``name`` is here: the nearest definition along the base classes."""
        key = name.lower()
        for cls in self.ancestors():
            found = cls.members.get(key)
            if found is not None:
                return found
        return None

    def lookup(self, name: str) -> Property | None:
        """The property that gives ``name`` its value here (through the base classes)."""
        found = self.member(name)
        return found if isinstance(found, Property) else None

    def get(self, name: str, default: Value | None = None) -> Value | None:
        """The value of a property, looked up through the base classes; ``+=`` resolved."""
        key = name.lower()
        appended: list[Value] = []
        for cls in self.ancestors():
            member = cls.members.get(key)
            if isinstance(member, Property):
                if not member.append:
                    if not appended:
                        return member.value
                    base = member.value if isinstance(member.value, list) else []
                    return base + appended
                assert isinstance(member.value, list)
                appended = member.value + appended
            elif member is not None:
                break
        return appended if appended else default

    def find_class(self, name: str) -> ConfigClass | None:
        """A nested class by name, looked up through the base classes."""
        found = self.member(name)
        return found if isinstance(found, ConfigClass) else None

    def classes(self) -> Iterator[ConfigClass]:
        """The classes declared directly in this one, in file order."""
        return (m for m in self.members.values() if isinstance(m, ConfigClass))


_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_INT = re.compile(r"[+-]?(?:0[xX][0-9a-fA-F]+|[0-9]+)")
_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_BARE_END = re.compile(r'[;,{}="\n]')
_BLANKS = re.compile(r"\s*")
_STRING = re.compile(r'"(?:[^"\n]|"")*"?')
_EVAL = re.compile(r"__EVAL[ \t]*\(")
# What the parentheses of __EXEC/__EVAL are counted through: SQF strings may hold them.
_SQF_PIECE = re.compile(r"[()\"']")
# What only a macro use left unexpanded makes of a statement: a call ``GVAR(x)`` (never
# config syntax outside a string), or a word standing alone (``VERSION_CONFIG;``, or
# ``PBO_URL`` before the next statement's first word, the '}' closing its class or the end
# of the file: the statement is cut at the token it broke at, so its end is the file's).
# A word starts only after a non-word character and is taken whole (possessive), so the
# search is linear even over a long word (a statement may be the rest of the file).
# __EXEC and __EVAL are the config parser's own, never a macro.
_MACRO_USE = re.compile(r"(?<!\w)(?!__EXEC\b|__EVAL\b)([A-Za-z_]\w*+)[ \t]*+\("
                        r"|\A\s*+(?!(?:class|delete|enum|__EXEC|__EVAL)\b)([A-Za-z_]\w*+)\s*+"
                        r"(?:[;}]|[A-Za-z_]|\Z)")
# After a word standing alone: a class statement, read rather than skipped with the word.
_CLASS_NEXT = re.compile(r"\s*+(?=class\b)")


# ``= value;`` after a property's name: a whole string or bare word (no __EVAL), as
# scalar() reads one, then the ';' (anything else is left to the statement's full reading).
_SCALAR = re.compile(r'\s*=\s*('
                     r'"((?:[^"\n]|"")*)"'
                     r'|(?!__EVAL[ \t]*\()([^;,{}="\s](?:[^;,{}="\n]*[^;,{}="\s])?))\s*;')
# What ends a class header that is not ``class A: B {``: its body, or a statement's end.
_HEADER_END = re.compile(r'[{};"]')
# An array element that is a whole string or bare word, with the ',' or '}' after it.
_ITEM = re.compile(r'"((?:[^"\n]|"")*)"\s*([,}])|([^;,{}="\s](?:[^;,{}="\n]*[^;,{}="\s])?)\s*([,}])')


def _number(word: str) -> str | int | float:
    """A bare word as the number it spells, else the word."""
    if _INT.fullmatch(word):
        return int(word, 16) if "x" in word.lower() else int(word)
    if _FLOAT.fullmatch(word):
        return float(word)
    return word


class _Parser:
    """Recursive descent over the preprocessed text; positions become locations
    through the source map only where something is kept or reported."""

    def __init__(self, mapped: Mapped, root: ConfigClass, unit: int, path: str,
                 macros_missing: bool = False) -> None:
        self.mapped = mapped
        self.macros_missing = macros_missing
        # before the first #include not read, its macros are not missing yet
        self.unread_from = mapped.unread_from or 0
        self.text = mapped.text
        self.root = root
        self.unit = unit
        self.path = path
        self.pos = 0
        self.errors: list[ConfigError] = []
        self.failed = 0  # syntax errors (not unread macro uses), towards MAX_ERRORS
        self.unread = 0  # statements not read for a macro use left unexpanded
        self.first_untold = 0  # where the first of them past MAX_UNREAD is
        self.depth = 0
        self.seen: set[tuple[int, str]] = set()  # (class, property) defined by this unit
        self.unclosed: bytearray | None = None  # 1 at each '(' never closed

    def loc(self, pos: int) -> Loc:
        return self.mapped.locate(pos) or Loc(self.path, 1, 1)

    def error(self, reason: str, pos: int | None = None) -> ConfigError:
        pos = self.pos if pos is None else pos
        loc = self.loc(pos)
        error = ConfigError(reason, path=loc.file, line=loc.line, column=loc.column)
        error.after_unread = self.macros_missing and pos >= self.unread_from
        return error

    def earlier(self, loc: Loc, pos: int) -> str:
        """Where something met before the text at ``pos`` is: ``(line 12)`` in the same file,
        else ``(at include/x.hpp:12)``: a header's line numbers are not the config's."""
        if loc.file == self.loc(pos).file:
            return f"(line {loc.line})"
        return f"(at {shown(loc.file)}:{loc.line})"

    def found(self) -> str:
        if self.pos >= len(self.text):
            return "the end of the file"
        match = _IDENT.match(self.text, self.pos)
        return repr(match.group() if match else self.text[self.pos])

    def skip(self) -> None:
        self.pos = _BLANKS.match(self.text, self.pos).end()  # type: ignore[union-attr]

    def peek(self, token: str) -> bool:
        self.skip()
        return self.text.startswith(token, self.pos)

    def expect(self, token: str, context: str) -> None:
        after_previous = self.pos  # where the token is missing, e.g. the end of a line
        if not self.peek(token):
            raise self.error(f"expected {token!r} {context}, found {self.found()}", after_previous)
        self.pos += len(token)

    def ident(self, what: str) -> str:
        self.skip()
        match = _IDENT.match(self.text, self.pos)
        if match is None:
            raise self.error(f"expected {what}, found {self.found()}")
        self.pos = match.end()
        return match.group()

    def parse_file(self) -> None:
        while True:
            self.skip()
            if self.pos >= len(self.text):
                break
            self.guarded(self.root)
        if self.unread > MAX_UNREAD:  # as MAX_ERRORS ends with a line, so does this
            told = self.error(f"{self.unread - MAX_UNREAD} more statements not read for a "
                              f"macro use are not told (the first {MAX_UNREAD} are)",
                              self.first_untold)
            told.code = "RTM708"
            self.errors.append(told)

    def guarded(self, cls: ConfigClass) -> None:
        """One statement; on a syntax error, note it and go on after the statement (or
        where the error says to resume)."""
        start = self.pos
        try:
            self.statement(cls)
        except ConfigError as exc:
            use = self.macro_use(start) if self.macros_missing else None
            if use is not None:  # an #include not read defines it: not a syntax error
                name, at, resume = use
                if resume is None:
                    self.recover(start)
                    last = self.pos - 1  # its last character, not the blank lines after it
                    while last > at and self.text[last].isspace():  # (recover went over them)
                        last -= 1
                    skipped = f"the statement up to line {self.loc(last).line} is not read"
                else:  # a word alone before a class: the class is read
                    self.pos = resume
                    skipped = "the class after it is read"
                self.unread += 1
                if self.unread == MAX_UNREAD + 1:
                    self.first_untold = at
                if self.unread <= MAX_UNREAD:
                    found = self.error(f"not read: {name} is used as a macro, and no #include "
                                       f"read defines it; {skipped}", at)
                    found.code = "RTM708"
                    self.note(found, cls)
                return
            if self.failure(exc, cls):
                return
            if exc.resume is not None:
                self.pos = exc.resume
            else:
                self.recover(start)

    def failure(self, error: ConfigError, cls: ConfigClass) -> bool:
        """Keep a syntax error found in the body of ``cls``, counted towards MAX_ERRORS;
        True when that is reached (said, and the rest of the text is not read)."""
        self.failed += 1
        self.note(error, cls)
        if self.failed < MAX_ERRORS:
            return False
        stop = self.error(f"{MAX_ERRORS} syntax errors; the rest of the config is not read")
        stop.rest_from = self.pos
        self.errors.append(stop)
        self.pos = len(self.text)
        return True

    def macro_use(self, start: int) -> tuple[str, int, int | None] | None:
        """If what broke the statement from ``start`` up to the token it stopped at is a
        word that only a macro can be (the use of one no #include read defined): that
        word, where it is, and where to go on if it stands alone before a ``class``
        (else None: the statement is skipped)."""
        statement = _STRING.sub(lambda m: " " * len(m.group()), self.text[start:self.pos + 1])
        match = _MACRO_USE.search(statement, max(0, self.unread_from - start))
        if match is None:
            return None
        if match.group(1):
            return match.group(1), start + match.start(1), None
        then = _CLASS_NEXT.match(self.text, start + match.end(2))
        return match.group(2), start + match.start(2), None if then is None else then.end()

    def note(self, error: ConfigError, cls: ConfigClass) -> None:
        """Keep a syntax error found in the body of ``cls``."""
        error.class_path = cls.path
        self.errors.append(error)

    def recover(self, start: int) -> None:
        """Skip from ``start`` past the end of its statement, or to a '}' that closes the
        enclosing class (left for it): the next ';' outside strings and class bodies. An
        array left open ends there too (not past its class's '}'), and a string left open
        outside every body with its line (not with the next line's ';', losing that
        statement too)."""
        text, i = self.text, start
        arrays: list[bool] = []  # the braces open: True for an array's, False for a body's
        bodies = 0  # how many of them are a body's
        before = ""  # the character before this one that is not blank
        while i < len(text):
            c = text[i]
            if c == '"':
                close = text.find('"', i + 1)
                newline = text.find("\n", i + 1)
                if 0 <= close and (newline < 0 or close < newline):
                    i = close
                elif not bodies:
                    self.pos = len(text) if newline < 0 else newline
                    return
                else:
                    i = max(i, newline)
            elif c == "{":  # after '=' or ',' (or in an array), an array's
                arrays.append(before in ("=", ",") or (before == "{" and arrays[-1]))
                bodies += not arrays[-1]
            elif c == "}":
                if not arrays:
                    self.pos = i if i > start else i + 1
                    return
                bodies -= not arrays.pop()
            elif c == ";" and not bodies:
                self.pos = i + 1
                return
            if not c.isspace():
                before = c
            i += 1
        self.pos = len(text)

    def body(self, cls: ConfigClass) -> None:
        while not self.peek("}"):
            if self.failed >= MAX_ERRORS:  # the rest is not read: nor said to be unclosed
                return
            if self.pos >= len(self.text):
                raise self.error(f"class {cls.name!r} {self.earlier(cls.loc, self.pos)} is not "
                                 "closed with '}'")
            self.guarded(cls)
        self.pos += 1
        missing = self.unended(f"after '}}' closing class {cls.name!r}")
        if missing is not None:
            raise missing

    def statement(self, cls: ConfigClass) -> None:
        start = self.pos
        word = self.ident("'class', 'delete' or a property name")
        if word == "class":
            self.class_statement(cls)
        elif word == "delete":
            cls.members.pop(self.ident("a class name after 'delete'").lower(), None)
            self.expect(";", "after 'delete'")
        elif word == "enum" and self.peek("{"):  # ``enum { DESTRUCTNO = 0, ... };``: constants
            self.pos += 1
            close = self.text.find("}", self.pos)
            if close < 0:
                raise self.error("enum is not closed with '}'", start)
            self.pos = close + 1
            self.expect(";", "after the enum")
        elif word == "__EXEC" and self.peek("("):  # ``__EXEC(_x = 1;)``: SQF run while loading
            self.pos = self.parenthesised(start, "__EXEC")
            if self.peek(";"):
                self.pos += 1
        else:
            self.property_statement(cls, word, start)

    def parenthesised(self, start: int, what: str) -> int:
        """Where the '(' here is closed, for ``__EXEC``/``__EVAL`` (``what``): their text is
        SQF, whose strings are in "" or ''. Unbalanced uses, each going to the end of the
        file, are read in linear time overall: a scan that finds no ')' marks every '('
        left open, and a later one stops at a mark (the parser skips past a use that is
        closed, so the scans of those never overlap)."""
        close = self.scan_parentheses(self.pos)
        if close is None:
            raise self.error(f"'(' of {what} is not closed with ')'", start)
        return close

    def scan_parentheses(self, at: int) -> int | None:
        """The end of the parenthesis opened at ``at``, or None (then every '(' still open
        is marked unclosed)."""
        if self.unclosed is not None and self.unclosed[at]:
            return None
        # the '(' open, 8 bytes each (a dict of every pair took 100 bytes a '(')
        text, opened, i = self.text, array("q", [at]), at + 1
        while True:
            m = _SQF_PIECE.search(text, i)
            if m is None:
                break
            j, c = m.start(), m.group()
            if c == "(":
                if self.unclosed is not None and self.unclosed[j]:
                    break  # unclosed: so is every '(' still open here
                opened.append(j)
            elif c == ")":
                opened.pop()
                if not opened:
                    return j + 1
            else:
                end = text.find(c, j + 1)  # "" or '' inside is two strings side by side
                if end < 0:
                    break
                j = end
            i = j + 1
        if self.unclosed is None:  # a byte per character, not a dict entry per '('
            self.unclosed = bytearray(len(text))
        for j in opened:
            self.unclosed[j] = 1
        return None

    def class_statement(self, outer: ConfigClass) -> None:
        self.skip()
        start = self.pos
        name = self.ident("a class name")
        loc = self.loc(start)
        existing = outer.members.get(name.lower())
        if isinstance(existing, Property):
            raise self.error(f"{name!r} is already a property {self.earlier(existing.loc, start)}",
                             start)
        if self.peek(";"):  # forward declaration
            self.pos += 1
            if existing is None:
                outer.members[name.lower()] = ConfigClass(name, loc, outer, defined=False,
                                                          unit=self.unit)
            return
        if existing is not None and existing.defined and existing.unit == self.unit:
            # reported, and read into the first definition: nothing of it is lost
            self.note(self.error(f"class {name!r} is already defined "
                                 f"{self.earlier(existing.loc, start)}", start), outer)
        cls = existing or ConfigClass(name, loc, outer, unit=self.unit)
        declared = existing is not None and not existing.defined
        if self.depth >= MAX_NESTING:
            raise self.error(f"classes nest deeper than {MAX_NESTING}")
        base_name, base_pos = "", 0
        try:
            if self.peek(":"):
                self.pos += 1
                self.skip()
                base_pos = self.pos
                base_name = self.ident("a base class name")
            self.expect("{", f"to open class {name!r}")
        except ConfigError as exc:
            # ``class A: {``, ``class A: public B {``: the body after it is read, as a class
            # with no base (skipped with the header, every class deriving from it said its
            # base was undefined)
            opened = _HEADER_END.search(self.text, self.pos)
            if opened is None or opened.group() != "{" or (
                    self.macros_missing and self.macro_use(start) is not None):
                raise  # ``class GVAR(x) {`` of an #include not read: told as a macro use
            if self.failure(exc, outer):
                return
            base_name, self.pos = "", opened.end()
        if base_name:
            cls.base = self.resolve_base(outer, base_name, cls, base_pos, declared)
            cls.base_name = base_name
        cls.name, cls.loc, cls.defined, cls.unit = name, loc, True, self.unit
        outer.members[name.lower()] = cls
        self.depth += 1
        try:
            self.body(cls)
        finally:
            self.depth -= 1

    def resolve_base(self, outer: ConfigClass, name: str, cls: ConfigClass, pos: int,
                     declared: bool) -> ConfigClass | None:
        """The base class by name, searched in the enclosing class (through its bases),
        then further out. ``class A: A`` names the A the enclosing class inherits; a
        base never defined in the configs read is outside them (the game's) when it
        is forward-declared, else an error, noted: the class is then read with no base, so
        that its body is checked and the classes deriving from it find it."""
        scope: ConfigClass | None = outer
        while scope is not None:
            base = scope.find_class(name)
            if base is cls:  # ``class A; class A: A``: the inherited A, outside the configs
                base = scope.base.find_class(name) if scope.base is not None else None
                if base is None:
                    return None
            if base is not None:
                if any(ancestor is cls for ancestor in base.ancestors()):
                    raise self.error(f"class {cls.name!r} would inherit from itself", pos)
                return base
            scope = scope.outer
        if not declared:
            self.note(self.error(f"base class {name!r} of {cls.name!r} is not defined before it",
                                 pos), outer)
        return None

    def property_statement(self, cls: ConfigClass, name: str, start: int) -> None:
        item_positions: list[int] = []
        simple = _SCALAR.match(self.text, self.pos)
        if simple is not None:  # most of a config: read as the rest of this would read it
            quoted, bare = simple.group(2, 3)
            value: Value = quoted.replace('""', '"') if quoted is not None else _number(bare)
            append, value_at, self.pos = False, simple.start(1), simple.end()
            missing = None
        else:
            value, append, value_at, missing = self.property_value(name, item_positions)
        key = name.lower()
        existing = cls.members.get(key)
        extends = None
        if isinstance(existing, Property) and append and isinstance(existing.value, list):
            assert isinstance(value, list)
            value = existing.value + value
            extends, append = existing, existing.append
        elif isinstance(existing, ConfigClass):
            raise self.error(f"{name!r} is already a class {self.earlier(existing.loc, start)}",
                             start)
        elif (id(cls), key) in self.seen and existing is not None:
            self.note(self.error(f"{name!r} is already defined "
                                 f"{self.earlier(existing.loc, start)}; the later value is used",
                                 start), cls)
        self.seen.add((id(cls), key))
        cls.members[key] = Property(name, value, append, self.mapped, start, value_at,
                                    tuple(item_positions), extends)
        if missing is not None:
            raise missing

    def unended(self, context: str) -> ConfigError | None:
        """The ';' that ends a statement, read; else the error, raised here unless the
        statement ends its line: the game then reads on at the next line (its log says
        "Missing ';' at the end of line"), so the caller keeps what it read and raises the
        error for the reading to go on right after the statement, not past the next one's
        ';' (one missing ';' lost the state after it, its animation taken as unused)."""
        after = self.pos
        if self.peek(";"):
            self.pos += 1
            return None
        error = self.error(f"expected ';' {context}, found {self.found()}", after)
        if "\n" not in self.text[after:self.pos]:
            raise error
        error.resume = after
        return error

    def property_value(self, name: str, item_positions: list[int]
                       ) -> tuple[Value, bool, int, ConfigError | None]:
        """What follows a property's name, up to its ';': (its value, whether it is
        appended with ``+=``, where the value starts, the error of a ';' missing at the end
        of its line, :meth:`unended`); an array's elements' places are added to
        ``item_positions``."""
        is_array = self.peek("[")
        if is_array:
            self.pos += 1
            self.expect("]", f"after '{name}['")
        append = is_array and self.peek("+=")
        if append:
            self.pos += 2
        else:
            self.expect("=", f"after {name + '[]' if is_array else name!r}")
        value_at = _BLANKS.match(self.text, self.pos).end()  # type: ignore[union-attr]
        if is_array:
            self.expect("{", f"to open the array {name}[]")
            value: Value = self.array(item_positions)
        else:
            if self.peek("{"):
                raise self.error(f"an array value needs '{name}[]'")
            value = self.scalar()
        after_value = self.pos
        missing = None
        if not self.peek("}"):  # the game takes a class's last value without its ';'
            self.pos = after_value
            missing = self.unended(f"after the value of {name!r}")
        return value, append, value_at, missing

    def array(self, positions: list[int] | None = None) -> list[Value]:
        """The elements after an opening '{', up to and including the closing '}'."""
        start = self.pos - 1
        items: list[Value] = []
        while not self.peek("}"):
            if self.pos >= len(self.text):
                raise self.error("array is not closed with '}'", start)
            if positions is not None:
                positions.append(self.pos)
            simple = (_ITEM.match(self.text, self.pos)  # the common case, in one match
                      if not self.text.startswith("__EVAL", self.pos) else None)
            if simple is not None:
                quoted, quoted_end, bare, bare_end = simple.groups()
                end = quoted_end or bare_end
                items.append(quoted.replace('""', '"') if quoted is not None else _number(bare))
                self.pos = simple.end()
                if end == "}":
                    return items
                continue
            if self.peek("{"):
                if self.depth >= MAX_NESTING:
                    raise self.error(f"arrays and classes nest deeper than {MAX_NESTING}")
                self.pos += 1
                self.depth += 1
                try:
                    items.append(self.array())
                finally:
                    self.depth -= 1
            else:
                items.append(self.scalar())
            if not self.peek(","):
                self.expect("}", "or ',' in the array")
                return items
            self.pos += 1  # a trailing comma before '}' is tolerated
        self.pos += 1
        return items

    def scalar(self) -> str | int | float:
        self.skip()
        if self.peek('"'):
            return self.string()
        evaluated = _EVAL.match(self.text, self.pos)
        if evaluated is not None:  # ``__EVAL(1 + 2)``: SQF the game evaluates; kept as written
            start, self.pos = self.pos, evaluated.end() - 1
            self.pos = self.parenthesised(start, "__EVAL")
            return self.text[start:self.pos]
        match = _BARE_END.search(self.text, self.pos)
        end = len(self.text) if match is None else match.start()
        word = self.text[self.pos : end].strip()
        if not word:
            raise self.error(f"expected a value, found {self.found()}")
        self.pos += len(self.text[self.pos : end].rstrip())
        return _number(word)

    def string(self) -> str:
        start = self.pos
        self.pos += 1
        parts = []
        while True:
            end = self.text.find('"', self.pos)
            newline = self.text.find("\n", self.pos)
            if end < 0 or 0 <= newline < end:
                raise self.error("unterminated string", start)
            parts.append(self.text[self.pos : end])
            self.pos = end + 1
            if not self.text.startswith('"', self.pos):  # '""' is an escaped quote
                return '"'.join(parts)
            self.pos += 1


def parse_mapped(mapped: Mapped, root: ConfigClass | None = None, unit: int = 0,
                 path: str = "<string>", macros_missing: bool = False
                 ) -> tuple[ConfigClass, list[ConfigError]]:
    """Preprocessed text into ``root`` (a new one by default): every config read into
    the same root makes the game's one tree (a later unit may reopen a class). Returns
    the root and the syntax errors, in order. With ``macros_missing`` (an #include was
    not read), a statement broken by what only a macro use can be is not an error: it is
    told with code RTM708, and the statement is skipped."""
    root = root if root is not None else ConfigClass("", Loc(path, 1, 1))
    parser = _Parser(mapped, root, unit, path, macros_missing)
    parser.parse_file()
    return root, parser.errors
