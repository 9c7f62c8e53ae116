"""Rules on binarised (BMTR) files: what the reader records beside the
converted animation (``Decoded.bmtr``). The plain rules run on the converted
animation as on any other."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from ...bmtr.codec import BmtrSource
from ...errors import CorruptError, LimitError
from .base import Context, Finding, fmt, rule


def _source(ctx: Context) -> BmtrSource | None:
    src = ctx.decoded.bmtr
    return src if isinstance(src, BmtrSource) else None


@rule("RTM601")
def bmtr_bone_counts(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    src = _source(ctx)
    if src is not None and src.data.n_names is not None and src.data.n_bones != src.data.n_names:
        yield Finding(("header", "nBones"), f"nBones is {src.data.n_bones}, NoOfBones is "
                                            f"{src.data.n_names}; expected the same count twice")


@rule("RTM602")
def bmtr_frame_bones(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    src = _source(ctx)
    if src is None:
        return
    for f, n in enumerate(src.data.frame_bones):
        if n != src.data.n_names:
            yield Finding(("frames", f, "nElements"), f"holds {n} poses; expected one per bone, "
                                                      f"{src.data.n_names}")


@rule("RTM603")
def bmtr_time_count(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    src = _source(ctx)
    if src is not None and src.data.times_span is not None and len(src.data.times) != src.data.header_frames:
        yield Finding(("times", "nElements"), f"holds {len(src.data.times)} frame times; "
                                              f"expected nFrames, {src.data.header_frames}")


@rule("RTM604")
def bmtr_quaternion_length(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    src = _source(ctx)
    if src is None:
        return
    tolerance = params["tolerance"]
    with np.errstate(invalid="ignore", over="ignore"):
        length = np.linalg.norm(src.data.quaternions, axis=-1)
    far = ~(np.abs(length - 1) <= tolerance)  # NaN is far too
    if not far.any():
        return
    for f, b in zip(*np.nonzero(far)):
        yield Finding(("frames", int(f), "components", int(b), "quaternion"),
                      f"|q| is {fmt(length[f, b])}; expected 1 within {fmt(tolerance)}")


@rule("RTM605")
def bmtr_unknown_bone(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    src = _source(ctx)
    if src is None or ctx.skeleton is not None:  # with a skeleton to check against: RTM401's
        return
    unknown = src.unknown_bones
    if not unknown:
        return
    # One finding a file, at the first such bone: a rig of another skeleton
    # lacks dozens, and a line (and memory) for each would drown the rest.
    names = ", ".join(repr(ctx.anim.bones[b]) for b in unknown[:LISTED])
    more = f" and {len(unknown) - LISTED} more" if len(unknown) > LISTED else ""
    count = "a bone" if len(unknown) == 1 else f"{len(unknown)} bones"
    yield Finding(("bones", unknown[0]), f"{count} the skeleton {src.skeleton.name!r} lacks, "
                                         f"converted as roots: {names}{more}")


#: How many unknown bones RTM605 names before it only counts.
LISTED = 8


@rule("RTM606")
def bmtr_trailing_bytes(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    src = _source(ctx)
    if src is not None and src.data.trailing:
        yield Finding(("frames", len(src.data.frame_spans)),
                      f"{src.data.trailing} bytes after the last frame; expected the end of the file",
                      src.data.end)


@rule("RTM607")
def bmtr_undecodable(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    err = ctx.decoded.error
    if isinstance(err, CorruptError):
        yield Finding(err.parts, err.reason, err.offset)


@rule("RTM608")
def bmtr_memory_limit(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    err = ctx.decoded.error
    if isinstance(err, LimitError):
        yield Finding(err.parts, err.reason, err.offset)
