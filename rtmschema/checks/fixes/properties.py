"""Fixes of the RTM_MDAT properties (RTM501)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from ... import grammar
from ...animation import Animation
from .base import Parts, fix, index


@fix("RTM501")
def clamp_phases(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    """The reported phases clamped into [0, 1]; NaN stays (nothing is nearest)."""
    props = list(anim.properties)
    for i in index(paths, 1).tolist():
        phase = props[i].phase
        if not math.isnan(phase):
            props[i] = props[i]._replace(phase=min(max(phase, 0.0), 1.0))
    new = tuple(props)
    kept = anim.preserved
    if kept is None or kept.mdat is None or anim.properties is not kept.mdat_properties:
        return dataclasses.replace(anim, properties=new)
    # The source's block, parsed and built again with the new phases, so that
    # what the model does not hold (its Reserved word) stays as it was.
    tree = grammar.RtmMdat.parse(kept.mdat)
    for entry, prop in zip(tree.Properties, new):
        entry.Phase = prop.phase
    mdat = grammar.RtmMdat.build(tree)
    return dataclasses.replace(anim, properties=new, preserved=dataclasses.replace(
        kept, mdat=mdat, mdat_properties=new))
