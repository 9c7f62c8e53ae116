"""The fix registry, and what fixes share: frames taken whole, indexes out of findings.

A fix is a function registered under a rule's code with :func:`fix`. It gets
the animation (as decoded, with the raw fields of :class:`Preserved`), the data
paths of that rule's findings in the file, and the skeleton the check ran
with, and returns the mended animation: a new one, the input is read-only. It
changes only what those findings are about; everything else, down to the raw
name fields and the properties block, goes through as it was.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...animation import Animation, Preserved
from ...errors import PathPart

if TYPE_CHECKING:
    from ...skeleton import Skeleton

Parts = tuple[PathPart, ...]
FixFunc = Callable[[Animation, Sequence[Parts], "Skeleton | None"], Animation]

#: code -> the function that mends its findings; filled by the fix modules.
FIXES: dict[str, FixFunc] = {}


def fix(*codes: str) -> Callable[[FixFunc], FixFunc]:
    """Register the decorated function as the fix of each of ``codes``."""
    def register(func: FixFunc) -> FixFunc:
        for code in codes:
            if code in FIXES:
                raise ValueError(f"{code} has two fixes: {FIXES[code].__name__} and {func.__name__}")
            FIXES[code] = func
        return func
    return register


def index(paths: Sequence[Parts], at: int) -> np.ndarray:
    """The integers at position ``at`` of every path (``1`` of ``frames[3].time`` is 3)."""
    return np.array([int(p[at]) for p in paths], np.intp)


def take_frames(anim: Animation, keep: np.ndarray) -> Animation:
    """The animation with the frames ``keep`` (indexes, in their new order),
    each whole: its time, its matrices and its raw record."""
    kept = anim.preserved
    if kept is not None:
        kept = dataclasses.replace(kept, frames=kept.frames[keep])
    return dataclasses.replace(anim, times=anim.times[keep], transforms=anim.transforms[keep],
                               preserved=kept)


def writable_names(anim: Animation) -> tuple[np.ndarray, np.ndarray] | None:
    """Copies of the raw name fields, the header's (B, 32) and the frame
    records (whose ``["Components"]["BoneName"]`` is (F, B, 32)), to mend and
    hand to :func:`with_names`; None for an animation without them (BMTR)."""
    kept = anim.preserved
    if kept is None:
        return None
    return kept.names.copy(), kept.frames.copy()


def with_names(anim: Animation, bones: tuple[str, ...], names: np.ndarray,
               frames: np.ndarray) -> Animation:
    """The animation with ``bones``, whose raw fields are now ``names`` and ``frames``."""
    kept = anim.preserved
    assert kept is not None
    return dataclasses.replace(anim, bones=bones,
                               preserved=Preserved(names, frames, kept.mdat, kept.mdat_properties))
