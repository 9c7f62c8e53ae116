"""The lossless text form of an animation (YAML or JSON): :func:`to_text`, :func:`from_text`.

``dumps(from_text(to_text(anim))) == dumps(anim)`` byte for byte: floats are
written so that they read back bit for bit (:mod:`rtmschema.text.floats`), raw
name fields appear where they are not the name padded with zeros, and the
RTM_MDAT block keeps its reserved word and its phases' bits. The keys and
types are ``schemas/text.yaml`` (docs/text.md); :func:`from_text` checks a
text against it and raises :class:`TextError` with the line and key of a
fault. Bulk values go through numpy, not per-value Python.
"""

from __future__ import annotations

import json
import re
import struct
from dataclasses import replace
from collections.abc import Callable
from typing import Any

import numpy as np
from yaml.nodes import ScalarNode
from yaml.resolver import Resolver

from .. import grammar
from ..animation import ENCODING, Animation, Preserved, Property
from ..codec import decode, dumps, mdat_block
from ..namefields import fields_of
from ..errors import PathPart, render_path
from .floats import NUMBER, OutOfRange, format_f32, parse_f32
from .reader import Reader, TextError, compose, schema, too_deep
from ..walk import Walk

__all__ = ["TextError", "decode_text", "from_text", "to_text"]

FORMATS = ("yaml", "json")
VERSION = 1
NAME = grammar.NAME_SIZE
ROW = 12  # values per transform: 4 rows x 3

_YAML_HEAD = (
    "# An RTM animation in rtmschema's text form (schemas/text.yaml, docs/text.md).\n"
    "# `rtmschema build THIS -o FILE.rtm` writes the binary file again, byte for byte.\n"
)
_ROWS_NOTE = "# transforms: one row per bone, M11 M12 M13  M21 M22 M23  M31 M32 M33  M41 M42 M43\n"
_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*|[0-9a-f]+")
_NUMBER = re.compile(NUMBER)  # also a number to YAML 1.2 readers: quote such strings
_JSON_NUMBER = re.compile(r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?")
_RESOLVER = Resolver()
_STR = "tag:yaml.org,2002:str"


def _field_hex(field: np.ndarray) -> str:
    return field.tobytes().rstrip(b"\0").hex()


# --- writing ------------------------------------------------------------------------

def _raw_fields(fields: np.ndarray, padded: np.ndarray) -> list[tuple[int, ...]]:
    """Indices (leading axes) of the name fields that differ from ``padded``."""
    return list(zip(*np.nonzero((fields != padded).any(axis=-1))))


def _mdat(block: bytes) -> dict[str, Any]:
    """An RTM_MDAT block as text values."""
    walk = Walk(block)
    tree, _ = walk.read(grammar.RtmMdat, 0)
    bits = [block[walk.offsets[("properties", i, "phase")]:][:4] for i in range(tree.nProperties)]
    phases = format_f32(np.frombuffer(b"".join(bits), np.float32))
    props = [{"phase": phase, "name": p.Name, "value": p.Value}
             for phase, p in zip(phases, tree.Properties)]
    return {"reserved": tree.Reserved, "properties": props}


def _as_written(anim: Animation) -> Preserved:
    """The raw name fields and MDAT block exactly as dumps() writes them, read back."""
    written = decode(dumps(anim)).animation.preserved
    assert written is not None  # a plain file read back always keeps them
    return written


def _document(anim: Animation) -> dict[str, Any]:
    """Every value of the text form, numbers already as text."""
    written = _as_written(anim)
    header_names, frame_names = written.names, written.frame_names
    padded = fields_of(anim.bones)
    frame_raw: list[dict[int, str]] = [{} for _ in range(anim.n_frames)]
    for f, b in _raw_fields(frame_names, padded[None]):
        frame_raw[f][int(b)] = _field_hex(frame_names[f, b])
    tokens = format_f32(anim.transforms)
    return {
        "format": anim.format,
        "version": anim.version,
        "displacement": " ".join(format_f32(anim.displacement)),
        "mdat": None if written.mdat is None else _mdat(written.mdat),
        "bones": anim.bones,
        "raw_names": {int(b): _field_hex(header_names[b]) for (b,) in _raw_fields(header_names, padded)},
        "times": format_f32(anim.times),
        "frame_raw": frame_raw,
        "rows": [" ".join(tokens[i:i + ROW]) for i in range(0, len(tokens), ROW)],
    }


def _quoted(text: str) -> str:
    """A JSON string (ASCII, every control character escaped), which is also a YAML
    double-quoted scalar."""
    return json.dumps(text)


def _yaml_str(text: str) -> str:
    """A YAML scalar that reads back as the string ``text``, for YAML 1.1 and 1.2 readers."""
    if (_PLAIN.fullmatch(text) and not _NUMBER.fullmatch(text)
            and _RESOLVER.resolve(ScalarNode, text, (True, False)) == _STR):
        return text
    return _quoted(text)


def _bone_comment(b: int, name: str) -> str:
    return f"  # {name}" if name.isprintable() and name.strip() == name and name else f"  # bones[{b}]"


def _yaml(doc: dict[str, Any]) -> str:
    bones = doc["bones"]
    out = [_YAML_HEAD, f"rtm_text: {VERSION}\n", f"format: {doc['format']}\n"]
    if doc["version"] is not None:
        out.append(f"version: {doc['version']}\n")
    out += [f"n_frames: {len(doc['times'])}\n", f"n_bones: {len(bones)}\n",
            f"displacement: {doc['displacement']}\n"]
    if doc["mdat"] is not None:
        props = doc["mdat"]["properties"]
        out.append(f"mdat:\n  reserved: {doc['mdat']['reserved']}\n  properties:{' []' * (not props)}\n")
        out += [f"  - phase: {p['phase']}\n    name: {_yaml_str(p['name'])}\n"
                f"    value: {_yaml_str(p['value'])}\n" for p in props]
    out.append("bones:" + "".join(f"\n- {_yaml_str(name)}" for name in bones) + (" []\n" if not bones else "\n"))
    out += _yaml_raw(doc["raw_names"], "")
    out.append("frames:" + (" []\n" if not doc["times"] else "\n" + _ROWS_NOTE))
    suffix = [f"{_bone_comment(b, name)}\n" for b, name in enumerate(bones)]
    rows = doc["rows"]
    for f, time in enumerate(doc["times"]):
        out.append(f"- time: {time}\n")
        out += _yaml_raw(doc["frame_raw"][f], "  ")
        if bones:
            out.append("  transforms:\n")
            out += [f"  - {row}{end}" for row, end in zip(rows[f * len(bones):(f + 1) * len(bones)], suffix)]
        else:
            out.append("  transforms: []\n")
    return "".join(out)


def _yaml_raw(raw: dict[int, str], indent: str) -> list[str]:
    if not raw:
        return []
    return [f"{indent}raw_names:\n", *(f"{indent}  {b}: {_yaml_str(h)}\n" for b, h in raw.items())]


def _json_float(token: str) -> str:
    return token if _JSON_NUMBER.fullmatch(token) else _quoted(token)


def _json_raw(raw: dict[int, str]) -> str:
    return "{" + ", ".join(f'"{b}": "{h}"' for b, h in raw.items()) + "}"


def _json(doc: dict[str, Any]) -> str:
    bones = doc["bones"]
    head: list[str] = [f'"rtm_text": {VERSION}', f'"format": {_quoted(doc["format"])}']
    if doc["version"] is not None:
        head.append(f'"version": {doc["version"]}')
    head += [f'"n_frames": {len(doc["times"])}', f'"n_bones": {len(bones)}',
             f'"displacement": "{doc["displacement"]}"']
    if doc["mdat"] is not None:
        props = ",\n".join(
            f'    {{"phase": {_json_float(p["phase"])}, "name": {_quoted(p["name"])}, '
            f'"value": {_quoted(p["value"])}}}' for p in doc["mdat"]["properties"])
        head.append(f'"mdat": {{"reserved": {doc["mdat"]["reserved"]}, "properties": ['
                    + (f"\n{props}\n  ]}}" if props else "]}"))
    head.append('"bones": [' + ", ".join(map(_quoted, bones)) + "]")
    if doc["raw_names"]:
        head.append(f'"raw_names": {_json_raw(doc["raw_names"])}')
    rows = doc["rows"]
    frames = []
    for f, time in enumerate(doc["times"]):
        raw = f'"raw_names": {_json_raw(doc["frame_raw"][f])}, ' if doc["frame_raw"][f] else ""
        body = ",\n".join(f'      "{row}"' for row in rows[f * len(bones):(f + 1) * len(bones)])
        frames.append(f'    {{"time": {_json_float(time)}, {raw}"transforms": ['
                      + (f"\n{body}\n    ]}}" if body else "]}"))
    head.append('"frames": [' + (("\n" + ",\n".join(frames) + "\n  ]") if frames else "]"))
    return "{\n" + ",\n".join(f"  {item}" for item in head) + "\n}\n"


def to_text(anim: Animation, fmt: str = "yaml") -> str:
    """The text form of ``anim``, ``fmt`` "yaml" or "json"."""
    if fmt not in FORMATS:
        raise ValueError(f"fmt must be one of {', '.join(FORMATS)}, got {fmt!r}")
    doc = _document(anim)
    return _yaml(doc) if fmt == "yaml" else _json(doc)


# --- reading ------------------------------------------------------------------------

def decode_text(data: bytes) -> str:
    """UTF-8 bytes (a BOM is allowed) -> str, or a :class:`TextError` with the line."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise TextError(f"not UTF-8: byte 0x{data[exc.start]:02X}", line=line, key=None) from None


class _Build:
    """A read document and the lines of its keys, for the rules across keys."""

    def __init__(self, doc: dict[str, Any], reader: Reader) -> None:
        self.doc, self.reader = doc, reader

    def fail(self, parts: tuple[PathPart, ...], message: str) -> TextError:
        return TextError(message, line=self.reader.line_of(parts), key=render_path(parts))

    def floats(self, tokens: list[str], where: Callable[[int], tuple[tuple[PathPart, ...], str]]) -> np.ndarray:
        """:func:`parse_f32`, with a value no float32 holds refused at its line and key;
        ``where(i)`` is the key of token ``i`` and a prefix for the message."""
        try:
            return parse_f32(tokens)
        except OutOfRange as exc:
            parts, prefix = where(exc.index)
            raise self.fail(parts, prefix + str(exc)) from None

    def check(self) -> None:
        doc = self.doc
        counts = (("n_frames", len(doc["frames"]), "frames"), ("n_bones", len(doc["bones"]), "bones"))
        for key, have, what in counts:
            if key in doc and doc[key] != have:
                raise self.fail((key,), f"says {doc[key]}, the text has {have} {what}")
        if "version" in doc and doc["format"] != "BMTR":
            raise self.fail(("version",), f"a version is given only with format BMTR, not {doc['format']}")
        n_bones = len(doc["bones"])
        for f, frame in enumerate(doc["frames"]):
            if len(frame["transforms"]) != n_bones:
                raise self.fail(("frames", f, "transforms"),
                                f"has {len(frame['transforms'])} rows, there are {n_bones} bones")

    def names(self, key: tuple[PathPart, ...], raw: dict[int, bytes], out: np.ndarray,
              bones: tuple[str, ...] | None) -> None:
        """Write raw name fields into ``out`` (B, 32); header fields must spell ``bones``."""
        for b, field in raw.items():
            if b >= len(out):
                raise self.fail(key + (b,), f"bone index {b}, there are {len(out)} bones")
            field = field.ljust(NAME, b"\0")
            spelled = field.split(b"\0", 1)[0].decode(ENCODING)
            if bones is not None and spelled != bones[b]:
                raise self.fail(key + (b,), f"spells {spelled!r}, bones[{b}] is {bones[b]!r}")
            out[b] = np.frombuffer(field, np.uint8)

    def animation(self) -> Animation:
        doc = self.doc
        bones, frames = tuple(doc["bones"]), doc["frames"]
        n_frames, n_bones = len(frames), len(bones)
        rows = " ".join(row for frame in frames for row in frame["transforms"])

        def in_row(i: int) -> tuple[tuple[PathPart, ...], str]:
            f, at = divmod(i, n_bones * ROW)
            return ("frames", f, "transforms", at // ROW), f"value {at % ROW + 1}: "

        fresh = Animation(
            bones=bones,
            times=self.floats([frame["time"] for frame in frames], lambda f: (("frames", f, "time"), "")),
            transforms=self.floats(rows.split(), in_row).reshape(n_frames, n_bones, 4, 3),
            displacement=self.floats(doc["displacement"].split(),
                                     lambda i: (("displacement",), f"value {i + 1}: ")),
            format=doc["format"],
            version=doc.get("version"),
        )
        # The raw records of the file a fresh writer makes, then the text's raw name fields.
        records = _as_written(fresh)
        names, frame_records = records.names.copy(), records.frames.copy()
        self.names(("raw_names",), doc.get("raw_names", {}), names, bones)
        frame_names = frame_records["Components"]["BoneName"]
        for f, frame in enumerate(frames):
            self.names(("frames", f, "raw_names"), frame.get("raw_names", {}), frame_names[f], None)
        properties: tuple[Property, ...] = ()
        block = None
        if "mdat" in doc:
            properties, block = self.mdat(doc["mdat"])
        return replace(fresh, properties=properties,
                       preserved=Preserved(names, frame_records, block, properties))


    def mdat(self, mdat: dict[str, Any]) -> tuple[tuple[Property, ...], bytes]:
        """The properties and the block's exact bytes (phases bit for bit, NaN payloads too)."""
        return _mdat_block(mdat, self.floats([p["phase"] for p in mdat["properties"]],
                                             lambda i: (("mdat", "properties", i, "phase"), "")))


def _mdat_block(mdat: dict[str, Any], phases: np.ndarray) -> tuple[tuple[Property, ...], bytes]:
    """The properties of an ``mdat`` text with their parsed ``phases``, and the block's bytes."""
    items = mdat["properties"]
    properties = tuple(Property(float(phase), p["name"], p["value"]) for phase, p in zip(phases, items))
    block = bytearray(mdat_block(properties, mdat["reserved"]))
    walk = Walk(bytes(block))
    walk.read(grammar.RtmMdat, 0)
    for i, bits in enumerate(phases.view(np.uint32)):
        at = walk.offsets[("properties", i, "phase")]
        block[at:at + 4] = struct.pack("<I", bits)
    return properties, bytes(block)


def from_text(text: str, fmt: str | None = None) -> Animation:
    """The animation a text form describes; raises :class:`TextError` (line, key) on a
    text that breaks ``schemas/text.yaml``. ``fmt`` "json" also insists on strict JSON;
    None or "yaml" read YAML, of which JSON is a subset."""
    if fmt not in (None, *FORMATS):
        raise ValueError(f"fmt must be None or one of {', '.join(FORMATS)}, got {fmt!r}")
    if fmt == "json":
        try:
            json.loads(text)
        except json.JSONDecodeError as exc:
            raise TextError(f"not JSON: {exc.msg} (column {exc.colno})", line=exc.lineno, key=None) from None
        except RecursionError:
            raise too_deep(text) from None
    reader = Reader()
    doc = reader.read(compose(text), schema())
    build = _Build(doc, reader)
    build.check()
    return build.animation()
