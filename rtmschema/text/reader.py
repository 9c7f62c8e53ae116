"""The text form's schema (``schemas/text.yaml``) and reading a document against it,
with the line and key of every fault.

The reader walks the node tree PyYAML composes (with the C parser when PyYAML has
it), so every value keeps its line; scalars come back as their text, numbers are
turned into float32 later, in bulk (:mod:`rtmschema.text.floats`).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from functools import cache, lru_cache
from importlib.resources import files
from typing import Any

import yaml
from yaml.events import CollectionEndEvent, CollectionStartEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from . import floats as floattext
from ..errors import PathPart, RtmError, render_path
from ..schema import Loader

#: The schema file, installed with the package as ``rtmschema.schemas``.
SCHEMA = files("rtmschema.schemas").joinpath("text.yaml")


_STR = "tag:yaml.org,2002:str"
#: The deepest nesting a text may have; the text form itself nests 5 levels.
MAX_DEPTH = 32
_INT = "tag:yaml.org,2002:int"
_PLAIN = "!rtmschema-plain"  # an unquoted scalar, its type not yet resolved


class _Composer(Loader):  # type: ignore[misc, valid-type]
    """Composes without resolving plain scalars: most of a text is rows and hex, read
    as text; the few the schema types (strings, integers) are resolved by :func:`_tag`."""

    def resolve(self, kind: type, value: str, implicit: tuple[bool, bool]) -> str:
        if kind is ScalarNode:
            return _PLAIN if implicit[0] else _STR
        return super().resolve(kind, value, implicit)


_RESOLVER = yaml.resolver.Resolver()


def _tag(node: ScalarNode) -> str:
    """The tag YAML gives the scalar (``tag:yaml.org,2002:bool`` for ``yes``)."""
    if node.tag == _PLAIN:
        return _RESOLVER.resolve(ScalarNode, node.value, (True, False))
    return node.tag
_DECIMAL = re.compile(r"[-+]?[0-9]+")
_HEX = re.compile(r"(?:[0-9a-fA-F]{2})*")


class TextError(RtmError):
    """A text form that cannot be built: ``line`` (1-based) and ``key`` (a data path
    such as ``frames[3].time``, None for a YAML syntax error) say where."""

    def __init__(self, message: str, *, line: int, key: str | None) -> None:
        self.line = line
        self.key = key
        self.reason = message
        where = f"line {line}" if key is None else f"line {line}, {key or '(document)'}"
        super().__init__(f"{where}: {message}")


@cache
def schema() -> dict[str, Any]:
    return yaml.load(SCHEMA.read_text(encoding="utf-8"), Loader=Loader)


def _not_yaml(exc: yaml.YAMLError) -> TextError:
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        problem = " ".join(str(p) for p in (exc.context, exc.problem) if p)
        return TextError(f"not YAML: {problem}", line=mark.line + 1 if mark else 1, key=None)
    return TextError(f"not YAML: {exc}", line=1, key=None)


def too_deep(text: str) -> TextError:
    """The fault of a text nested deeper than a recursive reader goes (Python's
    JSON reader, PyYAML's composer without libyaml): found by reading the event
    stream, which takes no recursion, at the line where it passes :data:`MAX_DEPTH`."""
    depth = 0
    try:
        for event in yaml.parse(text, Loader=Loader):
            if isinstance(event, CollectionStartEvent):
                depth += 1
                if depth > MAX_DEPTH:
                    return TextError(f"nested more than {MAX_DEPTH} levels deep (the text "
                                     "form nests 5)", line=event.start_mark.line + 1, key=None)
            elif isinstance(event, CollectionEndEvent):
                depth -= 1
    except yaml.YAMLError as exc:
        return _not_yaml(exc)
    return TextError(f"nested too deeply to read (more than {MAX_DEPTH} levels)", line=1, key=None)


def compose(text: str) -> Node:
    """The YAML (or JSON) node tree of ``text``."""
    try:
        node = yaml.compose(text, Loader=_Composer)
    except yaml.YAMLError as exc:
        raise _not_yaml(exc) from None
    except RecursionError:
        raise too_deep(text) from None
    if node is None:
        raise TextError("the text holds no document", line=1, key="")
    return node


def _line(node: Node) -> int:
    return node.start_mark.line + 1


@lru_cache(maxsize=8)
def _row(count: int) -> re.Pattern[str]:
    return floattext.row_pattern(count)


class Reader:
    """Reads a node tree against the schema into plain values: dicts, lists, str,
    int; float32 values and rows stay text, hex becomes bytes. ``lines`` maps the
    data path of every mapping, sequence and member read to its line."""

    def __init__(self, root: dict[str, Any] | None = None) -> None:
        self.root = schema() if root is None else root
        self.lines: dict[tuple[PathPart, ...], int] = {}
        # The nodes of each list of rows, for the line of one row should it fail later.
        self.rows: dict[tuple[PathPart, ...], list[Node]] = {}

    def line_of(self, parts: tuple[PathPart, ...]) -> int:
        """The line of the value at ``parts``, or of the nearest one holding it."""
        if parts[:-1] in self.rows and isinstance(parts[-1], int):
            return _line(self.rows[parts[:-1]][parts[-1]])
        while parts not in self.lines:
            parts = parts[:-1]
        return self.lines[parts]

    def fail(self, node: Node, parts: tuple[PathPart, ...], message: str) -> TextError:
        return TextError(message, line=_line(node), key=render_path(parts))

    def resolve(self, sch: dict[str, Any]) -> dict[str, Any]:
        while "$ref" in sch:
            sch = self.root["$defs"][sch["$ref"].removeprefix("#/$defs/")]
        return sch

    def read(self, node: Node, sch: dict[str, Any], parts: tuple[PathPart, ...] = ()) -> Any:
        sch = self.resolve(sch)
        kind = sch["type"]
        want = MappingNode if kind == "object" else SequenceNode if kind == "array" else ScalarNode
        if not isinstance(node, want):
            got = {MappingNode: "a mapping", SequenceNode: "a list"}.get(type(node), "a scalar")
            raise self.fail(node, parts, f"expected {_KIND_NAMES[kind]}, got {got}")
        value = _READERS[kind](self, node, sch, parts)
        if "const" in sch and value != sch["const"]:
            raise self.fail(node, parts, f"must be {sch['const']!r}, got {value!r}")
        if "enum" in sch and value not in sch["enum"]:
            raise self.fail(node, parts, f"must be one of {', '.join(map(str, sch['enum']))}, got {value!r}")
        return value

    def _object(self, node: MappingNode, sch: dict[str, Any], parts: tuple[PathPart, ...]) -> dict:
        self.lines.setdefault(parts, _line(node))  # a member's line is its key's
        props = sch.get("properties", {})
        extra = sch.get("additionalProperties", True)
        names = sch.get("propertyNames")
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, ScalarNode):
                raise self.fail(key_node, parts, "keys must be plain names")
            key: Any = key_node.value
            if names is not None:
                key = self._integer(key_node, self.resolve(names), parts + (key,), any_tag=True)
            if key in out:
                raise self.fail(key_node, parts + (key,), "the key appears twice")
            if key in props:
                sub = props[key]
            elif extra is False:
                known = ", ".join(props)
                raise self.fail(key_node, parts + (key,), f"unknown key (known: {known})")
            elif extra is True:
                raise self.fail(key_node, parts + (key,), "the schema gives no type for this key")
            else:
                sub = extra
            self.lines[parts + (key,)] = _line(key_node)
            out[key] = self.read(value_node, sub, parts + (key,))
        missing = [k for k in sch.get("required", ()) if k not in out]
        if missing:
            raise self.fail(node, parts, f"missing key{'s' * (len(missing) > 1)}: {', '.join(missing)}")
        return out

    def _array(self, node: SequenceNode, sch: dict[str, Any], parts: tuple[PathPart, ...]) -> list:
        self.lines.setdefault(parts, _line(node))  # a member's line is its key's
        n = len(node.value)
        if n < sch.get("minItems", 0) or n > sch.get("maxItems", n):
            raise self.fail(node, parts, f"has {n} items, the schema allows "
                                         f"{sch.get('minItems', 0)}..{sch.get('maxItems', 'any')}")
        items = self.resolve(sch["items"])
        if items["type"] == "float32-row":  # the bulk of a file: no per-row dispatch
            pattern = _row(items["count"])
            for i, row in enumerate(node.value):
                if not (isinstance(row, ScalarNode) and pattern.fullmatch(row.value)):
                    self.read(row, items, parts + (i,))  # raises the precise fault
            self.rows[parts] = node.value
            return [row.value for row in node.value]
        return [self.read(item, items, parts + (i,)) for i, item in enumerate(node.value)]

    def _string(self, node: ScalarNode, sch: dict[str, Any], parts: tuple[PathPart, ...]) -> str:
        tag = _tag(node)
        if tag != _STR:
            kind = tag.rsplit(":", 1)[-1]
            raise self.fail(node, parts, f"{node.value!r} reads as a {kind} in YAML: quote it")
        text = node.value
        if "encoding" in sch:
            try:
                size = len(text.encode(sch["encoding"]))
            except UnicodeEncodeError as exc:
                raise self.fail(node, parts, f"{text[exc.start:exc.end]!r} is not {sch['encoding']}") from None
            if size > sch["maxBytes"]:
                raise self.fail(node, parts, f"is {size} bytes, at most {sch['maxBytes']} fit")
        if "pattern" in sch and not re.search(sch["pattern"], text):
            raise self.fail(node, parts, f"{text!r} does not match {sch['pattern']}")
        return text

    def _integer(self, node: ScalarNode, sch: dict[str, Any], parts: tuple[PathPart, ...],
                 any_tag: bool = False) -> int:
        if not ((any_tag or _tag(node) == _INT) and _DECIMAL.fullmatch(node.value)):
            raise self.fail(node, parts, f"expected a decimal integer, got {node.value!r}")
        value = int(node.value)
        lo, hi = sch.get("minimum"), sch.get("maximum")
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise self.fail(node, parts, f"{value} is outside {lo}..{hi if hi is not None else ''}")
        return value

    def _float32(self, node: ScalarNode, sch: dict[str, Any], parts: tuple[PathPart, ...]) -> str:
        text = node.value.strip()
        if not floattext.is_token(text):
            raise self.fail(node, parts, f"expected a float32 value (a decimal, .inf, -.inf or "
                                         f"nan:0xHHHHHHHH), got {node.value!r}")
        why = floattext.nan_bits_error(text)
        if why:
            raise self.fail(node, parts, why)
        return text

    def _float32_row(self, node: ScalarNode, sch: dict[str, Any], parts: tuple[PathPart, ...]) -> str:
        tokens = node.value.split()
        for i, token in enumerate(tokens):
            if not floattext.is_token(token):
                raise self.fail(node, parts, f"value {i + 1} is not a float32 value: {token!r}")
            why = floattext.nan_bits_error(token)
            if why:
                raise self.fail(node, parts, f"value {i + 1}: {why}")
        if len(tokens) != sch["count"]:
            raise self.fail(node, parts, f"expected {sch['count']} values separated by spaces, "
                                         f"got {len(tokens)}")
        return node.value

    def _hex(self, node: ScalarNode, sch: dict[str, Any], parts: tuple[PathPart, ...]) -> bytes:
        text = node.value
        if not _HEX.fullmatch(text):
            raise self.fail(node, parts, f"expected hex digits, two per byte, got {text!r}")
        if len(text) > 2 * sch["maxBytes"]:
            raise self.fail(node, parts, f"is {len(text) // 2} bytes, at most {sch['maxBytes']} fit")
        return bytes.fromhex(text)


_READERS: dict[str, Callable[..., Any]] = {
    "object": Reader._object,
    "array": Reader._array,
    "string": Reader._string,
    "integer": Reader._integer,
    "float32": Reader._float32,
    "float32-row": Reader._float32_row,
    "hex": Reader._hex,
}

_KIND_NAMES = {
    "object": "a mapping", "array": "a list", "string": "a string", "integer": "an integer",
    "float32": "a float32 value", "float32-row": "a row of float32 values", "hex": "hex digits",
}  # fmt: skip
