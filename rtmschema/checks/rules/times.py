"""Rules on the frame times (``frames[f].time``)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from ...errors import TruncatedError
from .base import Context, Finding, fmt, rule


def _at(i: int | np.integer) -> tuple[str, int, str]:
    return ("frames", int(i), "time")


def _finite_pairs(t: np.ndarray) -> np.ndarray:
    """(F-1,) bool: both times of each neighbouring pair are finite. Non-finite
    times are RTM104's alone; NaN compares False anyway, but an infinity would
    otherwise also be out of order, a duplicate or out of range."""
    finite = np.isfinite(t)
    return finite[1:] & finite[:-1]


@rule("RTM101")
def time_order(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    t = ctx.anim.times
    for i in np.nonzero((t[1:] < t[:-1]) & _finite_pairs(t))[0] + 1:
        yield Finding(_at(i), f"{fmt(t[i])} is lower than the previous time {fmt(t[i - 1])}")


@rule("RTM102")
def time_duplicate(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    t = ctx.anim.times
    for i in np.nonzero((t[1:] == t[:-1]) & _finite_pairs(t))[0] + 1:
        yield Finding(_at(i), f"{fmt(t[i])} equals the previous time; expected a later time")


@rule("RTM103")
def time_range(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    t = ctx.anim.times
    for i in np.nonzero(((t < 0) | (t > 1)) & np.isfinite(t))[0]:  # non-finite: RTM104's
        yield Finding(_at(i), f"{fmt(t[i])} is outside [0, 1]")


@rule("RTM104")
def time_nonfinite(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    t = ctx.anim.times
    for i in np.nonzero(~np.isfinite(t))[0]:
        yield Finding(_at(i), f"{fmt(t[i])}; expected a finite time")


@rule("RTM105")
def time_bounds(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    t = ctx.anim.times
    if not len(t) or isinstance(ctx.decoded.error, TruncatedError):
        return  # a truncated file's end is missing, not mistimed
    if np.isfinite(t[0]) and t[0] != 0:
        yield Finding(_at(0), f"the first time is {fmt(t[0])}; by the spec's convention it is 0")
    if np.isfinite(t[-1]) and t[-1] != 1:
        yield Finding(_at(len(t) - 1),
                      f"the last time is {fmt(t[-1])}; by the spec's convention it is 1")
