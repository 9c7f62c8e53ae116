"""Fixes of the frame times (RTM101, RTM102, RTM103, RTM105)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from ...animation import Animation
from .base import Parts, fix, index, take_frames


@fix("RTM101")
def sort_frames(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    """Frames in time order, stable; non-finite times (RTM104's) keep their slots."""
    t = anim.times
    slots = np.nonzero(np.isfinite(t))[0]
    order = np.arange(len(t))
    order[slots] = slots[np.argsort(t[slots], kind="stable")]
    return take_frames(anim, order)


@fix("RTM102")
def drop_duplicate_frames(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    """Without the reported frames (each the second of a pair of equal times)."""
    keep = np.ones(anim.n_frames, bool)
    keep[index(paths, 1)] = False
    return take_frames(anim, np.nonzero(keep)[0])


@fix("RTM103", "RTM105")
def rescale_times(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    """The finite times mapped linearly onto [0, 1], lowest to 0, highest to 1."""
    t = anim.times.astype(np.float64)
    finite = np.isfinite(t)
    if not finite.any():
        return anim
    low, high = t[finite].min(), t[finite].max()
    if not high > low:
        return anim  # one time (or all equal): no span to stretch
    t[finite] = (t[finite] - low) / (high - low)
    return dataclasses.replace(anim, times=t.astype(np.float32))
