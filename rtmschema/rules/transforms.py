"""Rules on the pose matrices (``frames[f].components[b].transform``) and the
displacement, run over the whole (F, B, 4, 3) array at once.

Rows 0..2 are the X, Y and Z axes, row 3 the translation. The checks work on
squared lengths and squared cosines so that no square root is taken per
matrix.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .base import Context, Finding, fmt, rule

_AXES = "XYZ"
_PAIRS = ((0, 1), (0, 2), (1, 2))


def _at(f: int | np.integer, b: int | np.integer) -> tuple[str, int, str, int, str]:
    return ("frames", int(f), "components", int(b), "transform")


@dataclass(frozen=True)
class _Axes:
    finite: np.ndarray   # (F, B) every value finite
    length2: np.ndarray  # (F, B, 3) squared axis lengths
    cos2: np.ndarray     # (F, B, 3) squared cosines of the pairs XY, XZ, YZ


def _analyse(ctx: Context) -> _Axes:
    m = ctx.anim.transforms
    finite = np.isfinite(m).all((-1, -2))
    rot = np.where(finite[..., None, None], m[..., :3, :], 0)  # NaN would spread
    length2 = np.einsum("fbij,fbij->fbi", rot, rot)
    with np.errstate(divide="ignore", invalid="ignore"):
        cos2 = np.stack([np.einsum("fbj,fbj->fb", rot[..., i, :], rot[..., j, :]) ** 2
                         / (length2[..., i] * length2[..., j]) for i, j in _PAIRS], -1)
    return _Axes(finite, length2, cos2)


def _axes(ctx: Context) -> _Axes:
    return ctx.shared("axes", _analyse)


@rule("RTM301")
def transform_nonfinite(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    m = ctx.anim.transforms
    for f, b in zip(*np.nonzero(~_axes(ctx).finite)):
        bad = ", ".join(f"M{r + 1}{c + 1}={fmt(m[f, b, r, c])}"
                        for r, c in zip(*np.nonzero(~np.isfinite(m[f, b]))))
        yield Finding(_at(f, b), f"{bad}; expected finite values")


@rule("RTM302")
def transform_skew(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    limit = float(params["max_cosine"])
    degenerate = (axes.length2 == 0).any(-1) & axes.finite
    skewed = (axes.cos2 > limit * limit).any(-1) & ~degenerate
    for f, b in zip(*np.nonzero(degenerate)):
        zero = ", ".join(_AXES[i] for i in np.nonzero(axes.length2[f, b] == 0)[0])
        yield Finding(_at(f, b), f"axis {zero} has length 0, so the axes span no rotation; "
                                 f"expected orthogonal axes")
    for f, b in zip(*np.nonzero(skewed)):
        k = int(np.argmax(axes.cos2[f, b]))
        i, j = _PAIRS[k]
        cos = float(np.sqrt(axes.cos2[f, b, k]))
        angle = float(np.degrees(np.arccos(min(cos, 1.0))))
        yield Finding(_at(f, b), f"axes {_AXES[i]} and {_AXES[j]} meet at {angle:.1f} degrees "
                                 f"(|cos| {cos:.3f}); expected |cos| at most {fmt(limit)}")


@rule("RTM303")
def transform_scale(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    tol = float(params["tolerance"])
    low, high = (1 - tol) ** 2, (1 + tol) ** 2
    scaled = ((axes.length2 < low) | (axes.length2 > high)).any(-1) & axes.finite
    for f, b in zip(*np.nonzero(scaled)):
        lengths = ", ".join(f"{_AXES[i]} {np.sqrt(axes.length2[f, b, i]):.4f}" for i in range(3))
        yield Finding(_at(f, b), f"axis lengths {lengths}; expected 1 within {fmt(tol)}")


@rule("RTM304")
def transform_mirror(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    m = ctx.anim.transforms
    det = np.einsum("fbj,fbj->fb", m[..., 0, :], np.cross(m[..., 1, :], m[..., 2, :]))
    for f, b in zip(*np.nonzero((det < 0) & _axes(ctx).finite)):
        yield Finding(_at(f, b), f"determinant {fmt(det[f, b])}; expected a positive one "
                                 f"(a rotation, not a mirror)")


@rule("RTM306")
def displacement_nonfinite(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    d = ctx.anim.displacement
    if not np.isfinite(d).all():
        values = ", ".join(f"{axis}={fmt(v)}" for axis, v in zip("xyz", d))
        yield Finding(("displacement",), f"({values}); expected finite values")
