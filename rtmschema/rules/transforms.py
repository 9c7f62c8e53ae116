"""Rules on the pose matrices (``frames[f].components[b].transform``) and the
displacement, run over the whole (F, B, 4, 3) array at once.

Rows 0..2 are the X, Y and Z axes, row 3 the translation. The checks compare
squared lengths and squared dot products, so that no root or division runs per
matrix.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .base import Context, Finding, fmt, frame_chunks, rule

_AXES = "XYZ"
_PAIRS = ((0, 1), (0, 2), (1, 2))


def _at(f: int | np.integer, b: int | np.integer) -> tuple[str, int, str, int, str]:
    return ("frames", int(f), "components", int(b), "transform")


@dataclass(frozen=True)
class _Axes:
    """Per matrix, as (F, B) planes, so that every op streams over contiguous memory."""

    finite: np.ndarray   # (F, B) every value finite
    length2: np.ndarray  # (3, F, B) squared lengths of the axes X, Y, Z
    dot: np.ndarray      # (3, F, B) dot products of the pairs XY, XZ, YZ
    det: np.ndarray      # (F, B) determinant of the 3x3 rotation part


def _measure(m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Squared lengths, pair dot products and determinants of (F, B, 4, 3) matrices."""
    # rot[a, c]: component c of axis a, each a contiguous (F, B) plane
    rot = np.ascontiguousarray(np.moveaxis(m[..., :3, :], (2, 3), (0, 1)))
    (x0, x1, x2), (y0, y1, y2), (z0, z1, z2) = rot
    length2 = np.stack([x0 * x0 + x1 * x1 + x2 * x2, y0 * y0 + y1 * y1 + y2 * y2,
                        z0 * z0 + z1 * z1 + z2 * z2])
    dot = np.stack([x0 * y0 + x1 * y1 + x2 * y2, x0 * z0 + x1 * z1 + x2 * z2,
                    y0 * z0 + y1 * z1 + y2 * z2])
    det = x0 * (y1 * z2 - y2 * z1) + x1 * (y2 * z0 - y0 * z2) + x2 * (y0 * z1 - y1 * z0)
    return length2, dot, det


def _analyse(ctx: Context) -> _Axes:
    m = ctx.anim.transforms
    n_frames, n_bones = m.shape[:2]
    if np.isfinite(m).all():  # one flat pass; the per-matrix reduction is slower
        finite = np.ones((n_frames, n_bones), bool)
    else:
        finite = np.isfinite(m).all((-1, -2))
        m = np.where(finite[..., None, None], m, 0)  # keep NaN out of the sums
    axes = _Axes(finite, np.empty((3, n_frames, n_bones), np.float32),
                 np.empty((3, n_frames, n_bones), np.float32),
                 np.empty((n_frames, n_bones), np.float32))
    with np.errstate(over="ignore", invalid="ignore"):  # huge values: inf, then flagged
        for part in frame_chunks(n_frames, n_bones):
            axes.length2[:, part], axes.dot[:, part], axes.det[part] = _measure(m[part])
    return axes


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
    limit = float(params["tolerance"])
    first, second = map(list, zip(*_PAIRS))
    # |cos| > limit, squared so that no root or division runs per matrix
    with np.errstate(over="ignore", invalid="ignore"):
        skewed = axes.dot * axes.dot > limit * limit * axes.length2[first] * axes.length2[second]
    # a zero-length axis has no direction: RTM303 reports its length instead
    measurable = axes.finite & (axes.length2 > 0).all(0)
    for f, b in zip(*np.nonzero(skewed.any(0) & measurable)):
        length2 = axes.length2[:, f, b].astype(float)
        cos = np.abs(axes.dot[:, f, b]) / np.sqrt(length2[first] * length2[second])
        k = int(np.argmax(cos))
        i, j = _PAIRS[k]
        angle = float(np.degrees(np.arccos(min(cos[k], 1.0))))
        yield Finding(_at(f, b), f"axes {_AXES[i]} and {_AXES[j]} meet at {angle:.1f} degrees "
                                 f"(|cos| {cos[k]:.3f}); expected |cos| at most {fmt(limit)}")


@rule("RTM303")
def transform_scale(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    tol = float(params["tolerance"])
    off = (axes.length2 < (1 - tol) ** 2) | (axes.length2 > (1 + tol) ** 2)
    for f, b in zip(*np.nonzero(off.any(0) & axes.finite)):
        lengths = ", ".join(f"{_AXES[i]} {np.sqrt(axes.length2[i, f, b]):.4f}" for i in range(3))
        yield Finding(_at(f, b), f"axis lengths {lengths}; expected 1 within {fmt(tol)}")


@rule("RTM304")
def transform_mirror(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    for f, b in zip(*np.nonzero((axes.det < 0) & axes.finite)):
        yield Finding(_at(f, b), f"determinant {fmt(axes.det[f, b])}; expected a positive one "
                                 f"(a rotation, not a mirror)")


@rule("RTM306")
def displacement_nonfinite(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    d = ctx.anim.displacement
    if not np.isfinite(d).all():
        values = ", ".join(f"{axis}={fmt(v)}" for axis, v in zip("xyz", d))
        yield Finding(("displacement",), f"({values}); expected finite values")
