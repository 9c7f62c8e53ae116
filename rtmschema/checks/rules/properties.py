"""Rules on the RTM_MDAT properties (``properties[i]``), on all of them at once:
a file may hold a hundred thousand."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from operator import itemgetter
from typing import Any

import numpy as np

from .base import Context, Finding, fmt, hits, rule


def _phases(ctx: Context) -> np.ndarray:
    props = ctx.anim.properties
    return np.fromiter(map(itemgetter(0), props), np.float64, len(props))


@rule("RTM501")
def property_phase(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    phases = ctx.shared("property phases", _phases)
    with np.errstate(invalid="ignore"):
        outside = ~((phases >= 0) & (phases <= 1))  # NaN is outside too
    for (i,) in hits(outside):
        yield Finding(("properties", i, "phase"),
                      f"{fmt(phases[i])}; expected a finite phase in [0, 1]")


@rule("RTM502")
def property_name_empty(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    props = ctx.anim.properties
    empty = np.fromiter(map(len, map(itemgetter(1), props)), np.intp, len(props)) == 0
    for (i,) in hits(empty):
        yield Finding(("properties", i, "name"),
                      f"an empty name (value {props[i].value!r}); expected a property name")
