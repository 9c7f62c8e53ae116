"""Rules on the file's framing: signature, truncation, trailing bytes, empty counts."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from ...errors import DecodeError, SignatureError, TrailingBytesError, TruncatedError
from .base import Context, Finding, rule


def _fault(ctx: Context, kind: type[DecodeError]) -> Iterator[Finding]:
    err = ctx.decoded.error
    if isinstance(err, kind):
        yield Finding(err.parts, err.reason, err.offset)


@rule("RTM001")
def signature(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    return _fault(ctx, SignatureError)


@rule("RTM002")
def truncated(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    return _fault(ctx, TruncatedError)


@rule("RTM003")
def trailing_bytes(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    if ctx.decoded.bmtr is None:  # a BMTR file's are RTM606's
        yield from _fault(ctx, TrailingBytesError)


@rule("RTM208")
def no_frames(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    if (ctx.counts is not None and ctx.counts[0] == 0
            and not isinstance(ctx.decoded.error, TruncatedError)):
        yield Finding(("header", "nFrames"), "nFrames is 0; expected at least one frame")


@rule("RTM209")
def no_bones(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    if ctx.counts is not None and ctx.counts[1] == 0:
        yield Finding(("header", "nBones"), "nBones is 0; expected at least one bone")
