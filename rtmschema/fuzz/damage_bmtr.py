"""Structural damage to a clean BMTR file, where the outcome can be derived.

The fields' places come from the walk of the clean file (``BmtrData.walk``
and the arrays' spans); what a cut or a count means comes from the reader's
documented limits: every count is checked against the bytes left as soon as
it is read (``nFrames`` frames of at least an array prefix each,
``NoOfBones`` names of at least a byte, ``nKeystones`` keystones of at least
their fixed fields and two NULs: ``walk.least`` of the grammar), an LZO1X
array against what the bytes left can decompress to (``lzo.MAX_RATIO``). A cut the reader meets first as
such a count is reported at the count; any other at the end of the data, in
the field it falls in. Made here:

- truncation at the start of or inside a field (past the signature: a file
  shorter than ``BMTR`` is not told to be one);
- nFrames, NoOfBones or nKeystones lying by more than the bytes left hold
  (2^31-1, 2^32-1 or a random such count). Smaller lies make the reader
  misread the frames (another frame-time count, bytes left over) and are the
  coverage-guided fuzzer's.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from construct import Container

from .. import grammar
from ..bmtr import lzo
from ..bmtr.reader import TIME_DTYPE, TRANSFORM_DTYPE, ArraySpan, BmtrData, read_bmtr
from ..errors import render_path
from ..layout import BMTR_PATH_NAMES
from .damage import TRUNCATED_CODE
from .manifest import Expect, Fault
from ..schema import Expected
from ..walk import least

#: The code the bone counts' disagreement is reported under (NoOfBones' ``-rules``).
BONE_COUNTS_CODE = "RTM601"


@dataclass(frozen=True)
class Leaf:
    path: str
    start: int
    size: int


def leaves(bmtr: BmtrData) -> list[Leaf]:
    """Every field of a clean file, in file order."""
    walk = bmtr.walk
    inner = {p[:n] for p in walk.offsets for n in range(len(p))}  # structs and arrays
    starts = {render_path(p): at for p, at in walk.offsets.items()
              if p not in inner and p not in walk.elements and p[:1] not in (("times",), ("frames",))}
    for parts, (elements, _) in walk.elements.items():
        starts.update((render_path((*parts, i)), int(at)) for i, at in enumerate(elements))
    for prefix, span, _ in _spans(bmtr):
        starts[f"{prefix}.nElements"] = span.offset
        if bmtr.version >= 5:
            starts[f"{prefix}.compressed"] = span.data_offset - 1
        starts[f"{prefix}.data"] = span.data_offset
    ordered = sorted(starts.items(), key=lambda item: item[1])
    ends = [at for _, at in ordered[1:]] + [bmtr.end]
    return [Leaf(path, at, end - at) for (path, at), end in zip(ordered, ends) if end > at]


def _counts(bmtr: BmtrData) -> list[tuple[str, int, int, int]]:
    """The counts the reader checks against the bytes left, in file order:
    (path, offset, count, least bytes an item takes)."""
    ctx = Container(Version=bmtr.version)
    out = [("nFrames", bmtr.header_frames, least(grammar.BmtrFrame, ctx)),
           ("NoOfBones", bmtr.n_names, least(grammar.Asciiz))]
    if bmtr.version >= 4:
        out.append(("nFrameProperties", len(bmtr.keystones), least(grammar.BmtrKeystone)))
    return [(render_path(BMTR_PATH_NAMES[name]), bmtr.offset_of(BMTR_PATH_NAMES[name]), n, each)
            for name, n, each in out]


def _spans(bmtr: BmtrData) -> list[tuple[str, ArraySpan, int]]:
    """The arrays of a clean file: (path, span, item size)."""
    assert bmtr.times_span is not None  # a clean file has all its arrays
    return [("times", bmtr.times_span, TIME_DTYPE.itemsize)] + [
        (f"frames[{f}]", s, TRANSFORM_DTYPE.itemsize) for f, s in enumerate(bmtr.frame_spans)]


def cut_fault(bmtr: BmtrData, cut: int) -> Fault:
    """Where the reader gives up on the clean file cut to ``cut`` bytes."""
    for path, at, n, each in _counts(bmtr):
        if at + 4 <= cut and n * each > cut - at - 4:
            return Fault(TRUNCATED_CODE, at, path)
    for prefix, span, item in _spans(bmtr):
        size = span.n_elements * item
        if span.compressed and span.data_offset <= cut < span.data_offset + span.stored_size \
                and size > lzo.MAX_RATIO * (cut - span.data_offset):
            return Fault(TRUNCATED_CODE, span.offset, f"{prefix}.nElements")
    leaf = next(leaf for leaf in leaves(bmtr) if leaf.start <= cut < leaf.start + leaf.size)
    return Fault(TRUNCATED_CODE, cut, leaf.path)


Damage = tuple[bytes, Expect, str]


def truncate(rng: np.random.Generator, data: bytes, bmtr: BmtrData, inside: bool) -> Damage | None:
    candidates = [leaf for leaf in leaves(bmtr) if leaf.path != "header.Signature"
                  and (leaf.size > 1 or not inside)]
    leaf = candidates[rng.integers(len(candidates))]
    cut = leaf.start + (int(rng.integers(1, leaf.size)) if inside else 0)
    fault = cut_fault(bmtr, cut)
    where = f"{cut - leaf.start} bytes into" if inside else "at the start of"
    why = "" if fault.path == leaf.path else f"; {fault.path} then declares more than is left"
    return (data[:cut], Expect((), fault),
            f"BMTR truncated {where} {leaf.path}, after {cut} of {len(data)} bytes{why}")


def count_lie(rng: np.random.Generator, data: bytes, bmtr: BmtrData, count: str) -> Damage | None:
    path = f"header.{count}"
    found = [(at, n, each) for p, at, n, each in _counts(bmtr) if p == path]
    if not found:
        return None  # no keystone count before v4
    [(at, truth, each)] = found
    left = len(data) - at - 4
    fewest = left // each + 1  # the smallest count the bytes left cannot hold
    value = int(rng.choice([v for v in (2**31 - 1, 2**32 - 1, int(rng.integers(fewest, 2**32)))
                            if v >= fewest]))
    out = bytearray(data)
    struct.pack_into("<I", out, at, value)
    also = (Expected(BONE_COUNTS_CODE, "header.nBones"),) if count == "NoOfBones" else ()
    return (bytes(out), Expect(also, Fault(TRUNCATED_CODE, at, path)),
            f"BMTR {count} says {value}, the file holds {truth}; {left} bytes follow it")


#: name -> damage(rng, data, clean file as read); None when it does not apply.
DAMAGES: dict[str, Callable[[np.random.Generator, bytes, BmtrData], Damage | None]] = {
    "bmtr-truncate-boundary": lambda rng, d, b: truncate(rng, d, b, inside=False),
    "bmtr-truncate-inside": lambda rng, d, b: truncate(rng, d, b, inside=True),
    "bmtr-lie-nFrames": lambda rng, d, b: count_lie(rng, d, b, "nFrames"),
    "bmtr-lie-NoOfBones": lambda rng, d, b: count_lie(rng, d, b, "NoOfBones"),
    "bmtr-lie-nKeystones": lambda rng, d, b: count_lie(rng, d, b, "nKeystones"),
}


def apply(kind: str, rng: np.random.Generator, data: bytes) -> Damage | None:
    """The damage ``kind`` done to the clean file ``data``; None when it does not apply."""
    bmtr, error = read_bmtr(data)
    assert error is None, error  # damage is done to clean files
    return DAMAGES[kind](rng, data, bmtr)
