"""Fixes of the pose matrices (RTM302, RTM303): rows 0..2 are the axes, row 3
the translation, which no fix touches."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from ...animation import Animation
from .base import Parts, fix, index


def _mended(anim: Animation, paths: Sequence[Parts], mend) -> Animation:
    """``anim`` with the rotation parts at ``paths`` replaced by ``mend`` of them
    ((k, 3, 3) float64 -> the same and a (k,) mask of those it could mend)."""
    f, b = index(paths, 1), index(paths, 3)
    rot = anim.transforms[f, b, :3, :].astype(np.float64)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        new, ok = mend(rot)
    transforms = anim.transforms.copy()
    transforms[f[ok], b[ok], :3, :] = new[ok].astype(np.float32)
    return dataclasses.replace(anim, transforms=transforms)


def _lengths(rot: np.ndarray) -> np.ndarray:
    return np.sqrt((rot * rot).sum(-1))


def _deskew(rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearest rotation (polar factor U Vᵀ of the SVD), each axis scaled
    back to its old length; not for mirrors or degenerate matrices."""
    ok = np.isfinite(rot).all((-1, -2)) & (np.linalg.det(np.where(np.isfinite(rot), rot, 0)) > 0)
    u, _, vt = np.linalg.svd(np.where(ok[:, None, None], rot, np.eye(3)))
    return (u @ vt) * _lengths(rot)[..., None], ok


def _unscale(rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each axis divided by its length; not for zero or non-finite lengths."""
    lengths = _lengths(rot)
    ok = (np.isfinite(lengths) & (lengths > 0)).all(-1)
    return rot / np.where(ok[:, None], lengths, 1)[..., None], ok


@fix("RTM302")
def nearest_rotation(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    return _mended(anim, paths, _deskew)


@fix("RTM303")
def unit_axes(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    return _mended(anim, paths, _unscale)
