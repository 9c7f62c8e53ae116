"""Rules on the pose matrices (``frames[f].components[b].transform``) and the
displacement, run over the whole (F, B, 4, 3) array at once.

Rows 0..2 are the X, Y and Z axes, row 3 the translation. The checks compare
squared lengths and squared dot products, so that no root or division runs per
matrix.
"""

from __future__ import annotations

import math

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .base import Context, Finding, counter, fmt, frame_chunks, hits, rule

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


def _measure(m: np.ndarray, length2: np.ndarray, dot: np.ndarray, det: np.ndarray) -> None:
    """Squared axis lengths, pair dot products and determinants of (f, B, 4, 3)
    matrices, written into (3, f, B), (3, f, B) and (f, B) arrays."""
    # rot[a, c]: component c of axis a, each a contiguous (f, B) plane
    rot = np.ascontiguousarray(np.moveaxis(m[..., :3, :], (2, 3), (0, 1)))
    tmp = np.empty_like(det)
    for out, (a, b) in [(length2[0], (0, 0)), (length2[1], (1, 1)), (length2[2], (2, 2)),
                        *zip(dot, _PAIRS)]:
        np.multiply(rot[a, 0], rot[b, 0], out=out)
        for c in (1, 2):
            out += np.multiply(rot[a, c], rot[b, c], out=tmp)
    (x0, x1, x2), (y0, y1, y2), (z0, z1, z2) = rot
    np.multiply(x0, y1 * z2 - y2 * z1, out=det)
    det += np.multiply(x1, y2 * z0 - y0 * z2, out=tmp)
    det += np.multiply(x2, y0 * z1 - y1 * z0, out=tmp)


def _analyse(ctx: Context) -> _Axes:
    m = ctx.anim.transforms
    n_frames, n_bones = m.shape[:2]
    axes = _Axes(np.ones((n_frames, n_bones), bool), np.empty((3, n_frames, n_bones), np.float32),
                 np.empty((3, n_frames, n_bones), np.float32),
                 np.empty((n_frames, n_bones), np.float32))
    with np.errstate(over="ignore", invalid="ignore"):  # huge values: inf, then flagged
        for part in frame_chunks(n_frames, n_bones):
            chunk = m[part]
            # one flat pass while the chunk is in cache; the per-matrix reduction is slower
            if not np.isfinite(chunk).all():
                finite = axes.finite[part] = np.isfinite(chunk).all((-1, -2))
                chunk = np.where(finite[..., None, None], chunk, 0)  # keep NaN out of the sums
            _measure(chunk, axes.length2[:, part], axes.dot[:, part], axes.det[part])
    return axes


def _axes(ctx: Context) -> _Axes:
    return ctx.shared("axes", _analyse)


@rule("RTM301")
def transform_nonfinite(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    m = ctx.anim.transforms
    for f, b in hits(~_axes(ctx).finite):
        bad = ", ".join(f"M{r + 1}{c + 1}={fmt(m[f, b, r, c])}"
                        for r, c in hits(~np.isfinite(m[f, b])))
        yield Finding(_at(f, b), f"{bad}; expected finite values")


# Non-finite matrices were zeroed by the analysis: their dot products and
# determinants are 0, so RTM302 and RTM304 skip them (and zero-length axes,
# which are RTM303's) with no mask of their own.

def _cos(dot: float, length2_product: float) -> float:
    """|cos| of the angle between two axes; 0 where it is undefined (a zero
    or overflowing length: RTM303 reports those)."""
    norm = math.sqrt(length2_product)
    ratio = abs(dot) / norm if 0 < norm < math.inf else 0.0
    return ratio if math.isfinite(ratio) else 0.0


@rule("RTM302")
def transform_skew(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    limit = float(params["tolerance"])
    length2, dot = axes.length2, axes.dot
    skewed = np.zeros(axes.det.shape, bool)
    with np.errstate(over="ignore", invalid="ignore"):
        for k, (i, j) in enumerate(_PAIRS):
            # |cos| > limit, squared so that no root or division runs per matrix
            skewed |= dot[k] * dot[k] > limit * limit * length2[i] * length2[j]
    for f, b in hits(skewed):
        l2 = [float(v) for v in length2[:, f, b]]
        cos = [_cos(float(dot[k, f, b]), l2[i] * l2[j]) for k, (i, j) in enumerate(_PAIRS)]
        k = int(np.argmax(cos))
        i, j = _PAIRS[k]
        angle = float(np.degrees(np.arccos(min(cos[k], 1.0))))
        yield Finding(_at(f, b), f"axes {_AXES[i]} and {_AXES[j]} meet at {angle:.1f} degrees "
                                 f"(|cos| {cos[k]:.3f}); expected |cos| at most {fmt(limit)}")


def _scaled(ctx: Context, params: Mapping[str, Any]) -> np.ndarray:
    """(F, B) bool: the finite matrices with an axis length off 1 (the non-finite
    were zeroed by the analysis: RTM301's)."""
    axes = _axes(ctx)
    tol = float(params["tolerance"])
    return ((axes.length2 < (1 - tol) ** 2) | (axes.length2 > (1 + tol) ** 2)).any(0) & axes.finite


@rule("RTM303")
def transform_scale(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    tol = float(params["tolerance"])
    for f, b in hits(_scaled(ctx, params)):
        lengths = ", ".join(f"{_AXES[i]} {np.sqrt(axes.length2[i, f, b]):.4f}" for i in range(3))
        yield Finding(_at(f, b), f"axis lengths {lengths}; expected 1 within {fmt(tol)}")


@counter("RTM303")
def count_transform_scale(ctx: Context, params: Mapping[str, Any]) -> int:
    return int(np.count_nonzero(_scaled(ctx, params)))


@rule("RTM304")
def transform_mirror(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    axes = _axes(ctx)
    for f, b in hits(axes.det < 0):
        yield Finding(_at(f, b), f"determinant {fmt(axes.det[f, b])}; expected a positive one "
                                 f"(a rotation, not a mirror)")


@rule("RTM306")
def displacement_nonfinite(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    d = ctx.anim.displacement
    if not np.isfinite(d).all():
        values = ", ".join(f"{axis}={fmt(v)}" for axis, v in zip("xyz", d))
        yield Finding(("displacement",), f"({values}); expected finite values")
