"""Structural damage to a clean file, each with the outcome a reader must show.

Where the fields lie comes from the grammar-derived layout (:mod:`rtmschema.layout`
dtypes and ``data_path``, the walker's spans for the ``RTM_MDAT`` block); what
a changed value means comes from the schema (``valid``, ``-rules``). A damage
whose outcome cannot be derived so (a bit flip that moves a rotation, a count
that makes the frames misread into a readable file) is not made: those are the
coverage-guided fuzzer's.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cache

import numpy as np

from .. import grammar, layout
from .. import schema
from ..codec import decode
from ..decoded import Decoded
from .draw import field, satisfies
from ..errors import PathPart, render_path
from .manifest import Expect, Fault
from ..schema import Field, Expected

SIGNATURE_CODE = "RTM001"
TRUNCATED_CODE = "RTM002"
TRAILING_CODE = "RTM003"
KNOWN_SIGNATURES = (grammar.SIGNATURE, grammar.MDAT_SIGNATURE, grammar.BMTR_SIGNATURE)
LIES = (0, 1, -1, +1, 2**31 - 1, 2**32 - 1)  # -1/+1: off by one from the truth
NAME = grammar.NAME_SIZE


@dataclass(frozen=True)
class Leaf:
    """A field that is not split further in data paths: ``parts`` at ``start``, ``size`` bytes."""

    parts: tuple[PathPart, ...]
    start: int
    size: int

    @property
    def path(self) -> str:
        return render_path(self.parts)


@cache
def _table(dtype: np.dtype) -> tuple[Leaf, ...]:
    """The leaves of a fixed-size dtype: the runs of bytes with one data path."""
    out: list[Leaf] = []
    for rel in range(dtype.itemsize):
        parts = tuple(layout.data_path(dtype, rel))
        if out and out[-1].parts == parts:
            out[-1] = Leaf(parts, out[-1].start, out[-1].size + 1)
        else:
            out.append(Leaf(parts, rel, 1))
    return tuple(out)


@dataclass(frozen=True)
class Plain:
    """Where the RTM_0101 part's fields lie for the counts a header claims."""

    start: int
    n_bones: int
    n_frames: int

    @property
    def head_end(self) -> int:
        return self.start + layout.HEADER.itemsize

    @property
    def frames_at(self) -> int:
        return self.head_end + NAME * self.n_bones

    @property
    def frame_size(self) -> int:
        return layout.frame_size(self.n_bones)

    @property
    def end(self) -> int:
        return self.frames_at + self.n_frames * self.frame_size

    def _frame_leaf(self, f: int, rel: int) -> Leaf:
        """The leaf at byte ``rel`` of frame ``f`` (one component's leaves repeat)."""
        one = _table(layout.frame_dtype(1))
        component = layout.COMPONENT.itemsize
        first = min(leaf.start for leaf in one if "components" in leaf.parts)
        b = (rel - first) // component if rel >= first else 0
        for leaf in one:
            parts = leaf.parts
            if "components" in parts:
                at = parts.index("components") + 1
                parts = parts[:at] + (b,) + parts[at + 1:]
                start = leaf.start + b * component
            else:
                start = leaf.start
            if start <= rel < start + leaf.size:
                return Leaf(("frames", f, *parts), self.frames_at + f * self.frame_size + start,
                            leaf.size)
        raise AssertionError(f"no leaf at {rel} of a frame")  # the tables cover every byte

    def leaf_at(self, offset: int) -> Leaf:
        """The field holding byte ``offset`` (from the signature to the end)."""
        if offset < self.head_end:
            for leaf in _table(layout.HEADER):
                if leaf.start <= offset - self.start < leaf.start + leaf.size:
                    return Leaf(leaf.parts, self.start + leaf.start, leaf.size)
        if offset < self.frames_at:
            b = (offset - self.head_end) // NAME
            return Leaf(("bones", b), self.head_end + b * NAME, NAME)
        f, rel = divmod(offset - self.frames_at, self.frame_size)
        return self._frame_leaf(f, rel)

    def leaves(self) -> Iterator[Leaf]:
        at = self.start
        while at < self.end:
            leaf = self.leaf_at(at)
            yield leaf
            at = leaf.start + leaf.size


def plain(decoded: Decoded) -> Plain:
    anim = decoded.animation
    return Plain(decoded.plain_offset, anim.n_bones, anim.n_frames)


def leaves(decoded: Decoded) -> list[Leaf]:
    """Every leaf of an intact file, in file order: the MDAT block's, then the rest."""
    spans = decoded.mdat_spans
    mdat = sorted((Leaf(parts, at, size) for parts, (at, size) in spans.items()
                   if size and not any(other[:len(parts)] == parts and other != parts
                                       for other in spans)), key=lambda leaf: leaf.start)
    return mdat + list(plain(decoded).leaves())


# --- outcomes ------------------------------------------------------------------------------


def _schema_rule(f: Field) -> str | None:
    return f.rules[0] if len(f.rules) == 1 else None


def _count_findings(f: Field, path: str, value: int) -> tuple[Expected, ...]:
    """A count outside its ``valid`` is reported by the field's one rule."""
    code = _schema_rule(f)
    return () if satisfies(f, value) or code is None else (Expected(code, path),)


def lie(data: bytes, decoded: Decoded, count: str, value: int) -> Expect | None:
    """The outcome of the count field ``count`` ("nFrames", "nBones",
    "nProperties") holding ``value``; None where misread bytes could decode."""
    p = plain(decoded)
    n = len(data)
    if count == "nProperties":
        return _properties_lie(data, decoded, value)
    if count == "nFrames":
        claim, misread = Plain(p.start, p.n_bones, value), False
        findings = _count_findings(field("n_frames"), "header.nFrames", value)
    else:
        claim, misread = Plain(p.start, value, p.n_frames), True
        findings = _count_findings(field("n_bones"), "header.nBones", value)
    if n == claim.end:
        return None  # frames misread into a whole file: anything could be reported
    if n < claim.end:
        fault = Fault(TRUNCATED_CODE, n, claim.leaf_at(n).path)
    else:
        fault = Fault(TRAILING_CODE, claim.end, f"frames[{claim.n_frames}]")
    return Expect(findings, fault, misread)


def _read_property(data: bytes, at: int) -> tuple[int, str | None]:
    """Read one property as the schema lays it out (type ``rtm_property``): the
    offset after it, or where it runs out and the name of that field's path."""
    lay = schema.format_layout()
    values: dict[str, int] = {}
    for f in lay.type("rtm_property").seq:
        size = lay.size_of(f).static
        size = values[f.size] if size is None else size
        name = layout.PATH_NAMES[f.grammar.split(".")[0]][-1]
        if at + size > len(data):
            return at, name
        if f.type in ("u1", "u4"):
            values[f.id] = int.from_bytes(data[at:at + size], "little")
        at += size
    return at, None


def _properties_lie(data: bytes, decoded: Decoded, value: int) -> Expect | None:
    real = len(decoded.animation.properties)
    if value < real:
        at = decoded.offset_of(("properties", value))
    else:
        at = decoded.plain_offset
        for i in range(real, value):  # each property takes at least a byte: bounded by the data
            at, short = _read_property(data, at)
            if short is not None:
                return Expect((), Fault(TRUNCATED_CODE, len(data), f"properties[{i}].{short}"))
    head = data[at:at + len(grammar.SIGNATURE)]
    if head == grammar.SIGNATURE:
        return None  # the block ends where a plain header happens to start
    if len(head) < len(grammar.SIGNATURE) and grammar.SIGNATURE.startswith(head):
        return Expect((), Fault(TRUNCATED_CODE, len(data), "header.Signature"))
    return Expect((), Fault(SIGNATURE_CODE, at, "header.Signature"))


# Float leaves -> (the field holding the value, the element field of its triplet).
_FLOATS = {"displacement": ("vertex", "xyz_triplet"),
           "transform": ("transform.triplet", "xyz_triplet"),
           "phase": ("rtm_property.phase", None), "time": ("rtm_frame.frame_time", None)}


def float_outcome(leaf: Leaf, index: int, new: float) -> tuple[Expected, ...] | None:
    """What the checker reports when float ``index`` of ``leaf`` becomes ``new``
    in a clean file: the one rule of the field (and of its triplet element)
    when ``new`` breaks their ``valid``; nothing when it keeps to them and the
    field has no other rule; None (unknown) otherwise, e.g. a rotation moved."""
    outer_name, element = _FLOATS[str(leaf.parts[-1])]
    outer = field(outer_name)
    chain = [outer] + ([field(f"{element}.{'xyz'[index % 3]}")] if element else [])
    codes = set(outer.rules)
    for f in chain[1:]:
        codes &= set(f.rules)
    if len(codes) != 1:
        return None
    if all(satisfies(f, new) for f in chain):
        return () if set(outer.rules) == codes else None
    return (Expected(codes.pop(), leaf.path),)


# --- the damages ---------------------------------------------------------------------------

Damage = tuple[bytes, Expect, str]


def wrong_signature(rng: np.random.Generator, like: bytes) -> bytes:
    """8 bytes that start no known signature: a near miss of ``like`` or text."""
    while True:
        if rng.random() < 0.5:
            sig = bytearray(like)
            sig[rng.integers(len(sig))] = int(rng.integers(0x20, 0x7F))
        else:
            sig = bytearray(rng.integers(0, 256, len(like), np.uint8).tobytes())
        if not any(bytes(sig).startswith(known[:len(sig)]) for known in KNOWN_SIGNATURES):
            return bytes(sig)


def truncate(rng: np.random.Generator, data: bytes, decoded: Decoded,
             inside: bool) -> Damage | None:
    candidates = [leaf for leaf in leaves(decoded) if leaf.size > 1 or not inside]
    leaf = candidates[rng.integers(len(candidates))]
    cut = leaf.start + (int(rng.integers(1, leaf.size)) if inside else 0)
    where = f"{cut - leaf.start} bytes into" if inside else "at the start of"
    return (data[:cut], Expect((), Fault(TRUNCATED_CODE, cut, leaf.path)),
            f"truncated {where} {leaf.path}, after {cut} of {len(data)} bytes")


def count_lie(rng: np.random.Generator, data: bytes, decoded: Decoded, count: str) -> Damage | None:
    if count == "nProperties" and not decoded.mdat_spans:
        return None
    at = decoded.offset_of(("mdat" if count == "nProperties" else "header", count))
    truth = struct.unpack_from("<I", data, at)[0]
    lies = [v for v in (truth + d if d in (-1, 1) else d for d in LIES)
            if v != truth and 0 <= v < 2**32]
    value = int(rng.choice(lies))
    expect = lie(data, decoded, count, value)
    if expect is None:
        return None
    out = bytearray(data)
    struct.pack_into("<I", out, at, value)
    return bytes(out), expect, f"{count} says {value}, the file holds {truth}"


def bit_flip(rng: np.random.Generator, data: bytes, decoded: Decoded) -> Damage | None:
    """One bit of a signature, a count, a float or the reserved word, where its outcome is known."""
    groups: dict[PathPart, list[Leaf]] = {}
    for leaf in leaves(decoded):  # by field name, so that the few counts get their turn
        groups.setdefault(leaf.parts[-1], []).append(leaf)
    names = sorted(groups, key=str)
    for _ in range(64):
        group = groups[names[rng.integers(len(names))]]
        leaf = group[rng.integers(len(group))]
        byte = leaf.start + int(rng.integers(leaf.size))
        bit = int(rng.integers(8))
        out = bytearray(data)
        out[byte] ^= 1 << bit
        name = leaf.parts[-1]
        what = f"bit {bit} of byte {byte} ({leaf.path}) flipped"
        if name == "Signature":
            return bytes(out), Expect((), Fault(SIGNATURE_CODE, leaf.start, leaf.path)), what
        if name in ("nFrames", "nBones", "nProperties"):
            expect = lie(data, decoded, str(name), struct.unpack_from("<I", out, leaf.start)[0])
        elif name == "Reserved":  # kept, and no rule reads it
            expect = Expect() if not field("rtm_mdat.reserved").rules else None
        elif name in _FLOATS:
            index = (byte - leaf.start) // 4
            new = struct.unpack_from("<f", out, leaf.start + 4 * index)[0]
            findings = float_outcome(leaf, index, new)
            expect = None if findings is None else Expect(findings)
            what += f": {struct.unpack_from('<f', data, leaf.start + 4 * index)[0]!r} -> {new!r}"
        else:
            expect = None  # names: a changed byte renames a bone (rules compare names)
        if expect is not None:
            return bytes(out), expect, what
    return None


def insert(rng: np.random.Generator, data: bytes, decoded: Decoded) -> Damage | None:
    """Bytes inserted after the plain header: the frames end late, and the
    bytes after the insertion are misread."""
    p = plain(decoded)
    at = int(rng.integers(p.head_end, len(data) + 1))
    extra = rng.integers(0, 256, int(rng.integers(1, 65)), np.uint8).tobytes()
    expect = Expect((), Fault(TRAILING_CODE, len(data), f"frames[{p.n_frames}]"), at < len(data))
    return data[:at] + extra + data[at:], expect, f"{len(extra)} bytes inserted at {at}"


def remove(rng: np.random.Generator, data: bytes, decoded: Decoded) -> Damage | None:
    p = plain(decoded)
    at = int(rng.integers(p.head_end, len(data)))
    size = int(rng.integers(1, min(64, len(data) - at) + 1))
    end = len(data) - size
    expect = Expect((), Fault(TRUNCATED_CODE, end, p.leaf_at(end).path), at + size < len(data))
    return data[:at] + data[at + size:], expect, f"{size} bytes removed at {at}"


def signature(rng: np.random.Generator, data: bytes, decoded: Decoded) -> Damage | None:
    at = decoded.plain_offset
    sig = wrong_signature(rng, grammar.SIGNATURE)
    expect = Expect((), Fault(SIGNATURE_CODE, at, "header.Signature"))
    return data[:at] + sig + data[at + len(sig):], expect, f"signature {sig!r} at {at}"


def append(rng: np.random.Generator, data: bytes, decoded: Decoded) -> Damage | None:
    extra = rng.integers(0, 256, int(rng.integers(1, 3 * plain(decoded).frame_size)), np.uint8)
    expect = Expect((), Fault(TRAILING_CODE, len(data), f"frames[{decoded.animation.n_frames}]"))
    return data + extra.tobytes(), expect, f"{extra.size} bytes appended"


#: name -> damage(rng, data, decoded); None when it does not apply to the file.
DAMAGES: dict[str, Callable[[np.random.Generator, bytes, Decoded], Damage | None]] = {
    "truncate-boundary": lambda rng, d, dec: truncate(rng, d, dec, inside=False),
    "truncate-inside": lambda rng, d, dec: truncate(rng, d, dec, inside=True),
    "lie-nFrames": lambda rng, d, dec: count_lie(rng, d, dec, "nFrames"),
    "lie-nBones": lambda rng, d, dec: count_lie(rng, d, dec, "nBones"),
    "lie-nProperties": lambda rng, d, dec: count_lie(rng, d, dec, "nProperties"),
    "bit-flip": bit_flip,
    "insert": insert,
    "remove": remove,
    "signature": signature,
    "append": append,
}


def apply(kind: str, rng: np.random.Generator, data: bytes) -> Damage | None:
    """The damage ``kind`` done to the clean file ``data``; None when it does not apply."""
    return DAMAGES[kind](rng, data, decode(data))
