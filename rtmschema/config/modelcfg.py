"""A reader for the game's config syntax as used in ``model.cfg``, and ``CfgSkeletons``.

Supported: ``class A { ... };``, ``class B: A { ... };``, ``class A;`` (forward
declaration), ``delete A;``, ``name = value;``, ``name[] = {...};`` (nested braces),
``name[] += {...};`` (append to the inherited array), strings with ``""`` escaping,
numbers, bare words, ``//`` and ``/* */`` comments. Preprocessor lines (``#include``,
``#define``, ...) are not: run the file through a preprocessor first.

Names are matched ignoring case everywhere, as the game does.
"""

from __future__ import annotations

import os
import re
from bisect import bisect_right
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import NamedTuple, TypeAlias

from ..errors import RtmError
from ..fileio import FileTooLargeError, read_source

Value: TypeAlias = "str | int | float | list[Value]"


class ConfigError(RtmError):
    """A model.cfg that cannot be read: ``path:line:column: reason``."""

    def __init__(
        self, reason: str, *, path: str, line: int | None = None, column: int | None = None
    ) -> None:
        self.reason = reason
        self.path = path
        self.line = line
        self.column = column
        where = path if line is None else f"{path}:{line}:{column}"
        super().__init__(f"{where}: {reason}")


class Property(NamedTuple):
    name: str
    value: Value
    append: bool  # ``name[] += {...}``: extends the array inherited from the base class
    line: int


@dataclass(eq=False)
class ConfigClass:
    """One ``class`` (the file itself is an unnamed one). ``base`` is the resolved ``: A``."""

    name: str
    line: int = 0
    column: int = 0
    outer: ConfigClass | None = None
    base: ConfigClass | None = None
    defined: bool = True  # False for a class only forward-declared with ``class A;``
    members: dict[str, Property | ConfigClass] = field(default_factory=dict)  # by lower name

    def _lineage(self, name: str) -> Iterator[Property | ConfigClass]:
        """The members called ``name`` up the base classes, nearest first, up to the
        first that is not a ``+=``; a loop, not recursion: chains can be long."""
        key = name.lower()
        cls: ConfigClass | None = self
        while cls is not None:
            member = cls.members.get(key)
            if member is not None:
                yield member
                if not (isinstance(member, Property) and member.append):
                    return
            cls = cls.base

    def get(self, name: str, default: Value | None = None) -> Value | None:
        """The value of a property, looked up through the base classes; ``+=`` resolved."""
        found = list(self._lineage(name))
        if not found or not isinstance(found[0], Property):
            return default
        value: list[Value] = []
        for member in reversed(found):
            if not isinstance(member, Property):
                continue
            if not member.append:
                if not isinstance(member.value, list):
                    if member is found[0]:
                        return member.value
                    continue  # a scalar below a `+=` adds nothing
                value = list(member.value)
            else:
                assert isinstance(member.value, list)
                value = value + member.value
        return value

    def find_class(self, name: str) -> ConfigClass | None:
        """A nested class by name, looked up through the base classes."""
        member = next(self._lineage(name), None)
        return member if isinstance(member, ConfigClass) else None

    def classes(self) -> Iterator[ConfigClass]:
        """The classes declared directly in this one, in file order."""
        return (m for m in self.members.values() if isinstance(m, ConfigClass))


_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_INT = re.compile(r"[+-]?(?:0[xX][0-9a-fA-F]+|[0-9]+)")
_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_BARE_END = re.compile(r'[;,{}="\n]|//|/\*')
_DIRECTIVE = re.compile(r"#\s*\w*")
#: How deep classes and arrays may nest (real model.cfg files nest a few levels); the
#: parser recurses per level, so a deeper file is refused at the line it goes deeper.
MAX_DEPTH = 64


class _Parser:
    """Recursive descent over the text; positions become line:column only for errors."""

    def __init__(self, text: str, path: str) -> None:
        self.text = text
        self.path = path
        self.pos = 0
        self.depth = 0  # classes and arrays open around pos
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def where(self, pos: int) -> tuple[int, int]:
        line = bisect_right(self.line_starts, pos)
        return line, pos - self.line_starts[line - 1] + 1

    def error(self, reason: str, pos: int | None = None) -> ConfigError:
        line, column = self.where(self.pos if pos is None else pos)
        return ConfigError(reason, path=self.path, line=line, column=column)

    def found(self) -> str:
        if self.pos >= len(self.text):
            return "the end of the file"
        match = _IDENT.match(self.text, self.pos)
        return repr(match.group() if match else self.text[self.pos])

    def skip(self) -> None:
        """Skip blanks and comments; stop with an error at a preprocessor line."""
        text = self.text
        while self.pos < len(text):
            if text[self.pos].isspace():
                self.pos += 1
            elif text.startswith("//", self.pos):
                end = text.find("\n", self.pos)
                self.pos = len(text) if end < 0 else end
            elif text.startswith("/*", self.pos):
                end = text.find("*/", self.pos + 2)
                if end < 0:
                    raise self.error("unterminated /* comment")
                self.pos = end + 2
            else:
                break
        if text.startswith("#", self.pos) and self.first_on_line():
            directive = _DIRECTIVE.match(text, self.pos)
            assert directive is not None
            raise self.error(
                f"preprocessor directive {directive.group()!r} is not supported; "
                "preprocess the file first (e.g. with CfgConvert)"
            )

    def first_on_line(self) -> bool:
        line_start = self.text.rfind("\n", 0, self.pos) + 1
        return not self.text[line_start : self.pos].strip()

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

    def parse_file(self) -> ConfigClass:
        root = ConfigClass("")
        while True:
            self.skip()
            if self.pos >= len(self.text):
                return root
            self.statement(root)

    def deeper(self, what: str, pos: int) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(f"{what} nested more than {MAX_DEPTH} levels deep", pos)

    def body(self, cls: ConfigClass) -> None:
        self.deeper(f"class {cls.name!r}", self.pos)
        while not self.peek("}"):
            if self.pos >= len(self.text):
                raise self.error(f"class {cls.name!r} (line {cls.line}) is not closed with '}}'")
            self.statement(cls)
        self.pos += 1
        self.depth -= 1
        self.expect(";", f"after '}}' closing class {cls.name!r}")

    def statement(self, cls: ConfigClass) -> None:
        start = self.pos
        word = self.ident("'class', 'delete' or a property name")
        if word == "class":
            self.class_statement(cls)
        elif word == "delete":
            cls.members.pop(self.ident("a class name after 'delete'").lower(), None)
            self.expect(";", "after 'delete'")
        else:
            self.property_statement(cls, word, start)

    def class_statement(self, outer: ConfigClass) -> None:
        self.skip()
        start = self.pos
        name = self.ident("a class name")
        line, column = self.where(start)
        existing = outer.members.get(name.lower())
        if isinstance(existing, Property):
            raise self.error(f"{name!r} is already a property (line {existing.line})", start)
        if self.peek(";"):  # forward declaration
            self.pos += 1
            if existing is None:
                outer.members[name.lower()] = ConfigClass(name, line, column, outer, defined=False)
            return
        if existing is not None and existing.defined:
            raise self.error(f"class {name!r} is already defined (line {existing.line})", start)
        cls = existing or ConfigClass(name, line, column, outer)
        cls.name, cls.line, cls.column, cls.defined = name, line, column, True
        if self.peek(":"):
            self.pos += 1
            self.skip()
            base_pos = self.pos
            cls.base = self.resolve_base(outer, self.ident("a base class name"), cls, base_pos)
        self.expect("{", f"to open class {name!r}")
        outer.members[name.lower()] = cls
        self.body(cls)

    def resolve_base(self, outer: ConfigClass, name: str, cls: ConfigClass, pos: int) -> ConfigClass:
        """The base class by name, searched in the enclosing class, then further out."""
        scope: ConfigClass | None = outer
        while scope is not None:
            base = scope.find_class(name)
            if base is not None:
                ancestor: ConfigClass | None = base
                while ancestor is not None:
                    if ancestor is cls:
                        raise self.error(f"class {cls.name!r} would inherit from itself", pos)
                    ancestor = ancestor.base
                return base
            scope = scope.outer
        raise self.error(f"base class {name!r} of {cls.name!r} is not defined before it", pos)

    def property_statement(self, cls: ConfigClass, name: str, start: int) -> None:
        line = self.where(start)[0]
        is_array = self.peek("[")
        if is_array:
            self.pos += 1
            self.expect("]", f"after '{name}['")
        append = is_array and self.peek("+=")
        if append:
            self.pos += 2
        else:
            self.expect("=", f"after {name + '[]' if is_array else name!r}")
        if is_array:
            self.expect("{", f"to open the array {name}[]")
            value: Value = self.array()
        else:
            if self.peek("{"):
                raise self.error(f"an array value needs '{name}[]'")
            value = self.scalar()
        self.expect(";", f"after the value of {name!r}")
        key = name.lower()
        existing = cls.members.get(key)
        if isinstance(existing, Property) and append and isinstance(existing.value, list):
            assert isinstance(value, list)
            value = existing.value + value
            append = existing.append
        elif existing is not None:
            raise self.error(f"{name!r} is already defined (line {existing.line})", start)
        cls.members[key] = Property(name, value, append, line)

    def array(self) -> list[Value]:
        """The elements after an opening '{', up to and including the closing '}'."""
        start = self.pos - 1
        self.deeper("array", start)
        items: list[Value] = []
        while not self.peek("}"):
            if self.pos >= len(self.text):
                raise self.error("array is not closed with '}'", start)
            if self.peek("{"):
                self.pos += 1
                items.append(self.array())
            else:
                items.append(self.scalar())
            if not self.peek(","):
                self.expect("}", "or ',' in the array")
                self.depth -= 1
                return items
            self.pos += 1  # a trailing comma before '}' is tolerated
        self.pos += 1
        self.depth -= 1
        return items

    def scalar(self) -> str | int | float:
        self.skip()
        if self.peek('"'):
            return self.string()
        match = _BARE_END.search(self.text, self.pos)
        end = len(self.text) if match is None else match.start()
        word = self.text[self.pos : end].strip()
        if not word:
            raise self.error(f"expected a value, found {self.found()}")
        self.pos += len(self.text[self.pos : end].rstrip())
        if _INT.fullmatch(word):
            return int(word, 16) if "x" in word.lower() else int(word)
        if _FLOAT.fullmatch(word):
            return float(word)
        return word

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


def parse(text: str, path: str = "<string>") -> ConfigClass:
    """The file as an unnamed root class; ``path`` is used in error messages."""
    return _Parser(text, path).parse_file()


#: The largest model.cfg read (real ones take a few hundred kB); a larger file is
#: refused before it is read.
MAX_BYTES = 64 * 1024**2


def load(path: str | os.PathLike[str]) -> ConfigClass:
    try:
        data = read_source(path, MAX_BYTES)
    except FileTooLargeError as exc:
        raise ConfigError(str(exc), path=os.fspath(path)) from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:  # older files are in a Windows code page; names are ASCII
        text = data.decode("latin-1")
    return parse(text, os.fspath(path))


# --- CfgSkeletons -------------------------------------------------------------------------


def _cfg_skeletons(root: ConfigClass, path: str) -> ConfigClass:
    skeletons = root.find_class("CfgSkeletons")
    if skeletons is None or not skeletons.defined:
        raise ConfigError("no class CfgSkeletons in the file", path=path)
    return skeletons


def skeleton_names(root: ConfigClass, path: str = "<string>") -> list[str]:
    """The classes defined in ``CfgSkeletons``, in file order."""
    return [c.name for c in _cfg_skeletons(root, path).classes() if c.defined]


def skeleton_bones(
    root: ConfigClass, name: str, path: str = "<string>"
) -> tuple[str, list[tuple[str, str]]]:
    """``(class name as spelled, [(bone, parent), ...])`` of one skeleton.

    The bones are those of the skeleton named by ``skeletonInherit`` (recursively),
    then the class's own ``skeletonBones``; both properties follow ``class B: A``.
    """
    skeletons = _cfg_skeletons(root, path)

    def fail(reason: str, cls: ConfigClass) -> ConfigError:
        return ConfigError(reason, path=path, line=cls.line, column=cls.column)

    def own(cls: ConfigClass) -> tuple[str, list[tuple[str, str]]]:
        """``skeletonInherit`` and the ``skeletonBones`` pairs of one class."""
        inherit = cls.get("skeletonInherit", "")
        own = cls.get("skeletonBones", [])
        if not isinstance(inherit, str):
            raise fail(f"skeletonInherit of {cls.name!r} is not a string", cls)
        names = [b for b in own if isinstance(b, str)] if isinstance(own, list) else []
        if not isinstance(own, list) or len(names) != len(own):
            raise fail(f"skeletonBones of {cls.name!r} is not an array of strings", cls)
        if len(names) % 2:
            raise fail(f"skeletonBones of {cls.name!r} has an odd number of names "
                       f"({len(names)}); it lists bone, parent pairs", cls)
        return inherit, list(zip(names[0::2], names[1::2]))

    cls = skeletons.find_class(name)
    if cls is None or not cls.defined:
        raise ConfigError(
            f"no skeleton {name!r} in CfgSkeletons; it defines: "
            f"{', '.join(skeleton_names(root, path)) or 'none'}",
            path=path,
        )
    # Up the skeletonInherit chain with a loop (chains can be long), then the
    # bases' bones first.
    chain, seen, layers = [cls.name.lower()], {cls.name.lower()}, []
    at = cls
    while True:
        inherit, pairs = own(at)
        layers.append(pairs)
        if not inherit:
            break
        if inherit.lower() in seen:
            raise fail(f"skeletonInherit loops: {' -> '.join(chain + [inherit.lower()])}", at)
        base = skeletons.find_class(inherit)
        if base is None or not base.defined:
            raise fail(f"skeletonInherit {inherit!r} of {at.name!r} names no class "
                       "defined in CfgSkeletons", at)
        chain.append(inherit.lower())
        seen.add(inherit.lower())
        at = base
    return cls.name, [pair for pairs in reversed(layers) for pair in pairs]
