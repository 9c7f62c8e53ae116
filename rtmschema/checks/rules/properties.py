"""Rules on the RTM_MDAT properties (``properties[i]``)."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any

from .base import Context, Finding, fmt, rule


@rule("RTM501")
def property_phase(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    for i, prop in enumerate(ctx.anim.properties):
        if not (math.isfinite(prop.phase) and 0 <= prop.phase <= 1):
            yield Finding(("properties", i, "phase"),
                          f"{fmt(prop.phase)}; expected a finite phase in [0, 1]")


@rule("RTM502")
def property_name_empty(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    for i, prop in enumerate(ctx.anim.properties):
        if not prop.name:
            yield Finding(("properties", i, "name"),
                          f"an empty name (value {prop.value!r}); expected a property name")
