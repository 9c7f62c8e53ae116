"""What a picture of an animation shows, as numbers: no matplotlib here.

A bone's position is its matrix's translation row (real files hold the joint's
posed position there); it is drawn with a line to its parent, which is the
nearest ancestor in the skeleton that the file has (the game's skeletons have
roll and twist bones that exporters often leave out). Bones the skeleton lacks,
and roots, are drawn as points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..animation import Animation
from ..skeleton import Skeleton

#: The two views: (name, horizontal axis, vertical axis) of the game's Y-up frame.
VIEWS = (("front", 0, 1), ("side", 2, 1))
AXIS_NAMES = "xyz"
#: Browsers show a GIF frame shorter than this for 0.1 s, so previews sample down to it.
MIN_FRAME_SECONDS = 0.02
#: The longest pass of an animated preview, in seconds, by picture suffix: what one
#: frame can be shown for, since one frame may take nearly all of it (a file of one
#: frame, or of uneven times). A GIF frame's delay is 16-bit centiseconds (its Graphic
#: Control Extension), a WebP frame's 24-bit milliseconds (its ANMF chunk).
MAX_PREVIEW_SECONDS = {".gif": 0xFFFF / 100, ".webp": 0xFFFFFF / 1000}


def parent_links(bones: tuple[str, ...], skeleton: Skeleton | None) -> npt.NDArray[np.intp]:
    """(B,) index of each bone's drawn parent in ``bones``, -1 for none."""
    links = np.full(len(bones), -1, dtype=np.intp)
    if skeleton is None:
        return links
    in_file = {name.lower(): i for i, name in enumerate(bones)}
    for i, name in enumerate(bones):
        if name not in skeleton:
            continue
        at = int(skeleton.parent_indices[skeleton.index(name)])
        while at >= 0 and skeleton.bones[at].lower() not in in_file:
            at = int(skeleton.parent_indices[at])
        if at >= 0:
            links[i] = in_file[skeleton.bones[at].lower()]
    return links


def side_of(bone: str) -> int:
    """-1 for a left bone, 1 for a right one, 0 else (by the name, as the game names them)."""
    name = bone.lower()
    if "left" in name:
        return -1
    if "right" in name:
        return 1
    return 0


def positions(anim: Animation) -> npt.NDArray[np.float64]:
    """(F, B, 3) bone positions: the translation rows, as float64."""
    return anim.transforms[:, :, 3, :].astype(np.float64)


def bounds(points: npt.NDArray[np.float64], horizontal: int, vertical: int,
           margin: float = 0.08) -> tuple[tuple[float, float], tuple[float, float]]:
    """Axis limits that hold every finite point of every frame, with equal scales
    on both axes (so a picture is never squashed and a preview never jumps)."""
    h, v = points[..., horizontal].ravel(), points[..., vertical].ravel()
    keep = np.isfinite(h) & np.isfinite(v)
    if not keep.any():
        return (-1.0, 1.0), (-1.0, 1.0)
    h, v = h[keep], v[keep]
    half = max(float(h.max() - h.min()), float(v.max() - v.min()), 0.1) / 2 * (1 + margin)
    hc, vc = float(h.max() + h.min()) / 2, float(v.max() + v.min()) / 2
    return (hc - half, hc + half), (vc - half, vc + half)


def rotation_degrees(anim: Animation) -> npt.NDArray[np.float64]:
    """(F, B) each matrix's angle of rotation from the rest pose, in degrees.

    ``arccos((trace - 1) / 2)`` of the 3x3 part; skewed or scaled matrices (which
    real files have) give a value clipped into [0, 180].
    """
    axes = anim.transforms[:, :, :3, :].astype(np.float64)
    cos = (np.trace(axes, axis1=2, axis2=3) - 1) / 2
    with np.errstate(invalid="ignore"):
        return np.degrees(np.arccos(np.clip(cos, -1, 1)))


def pick_frames(n_frames: int, requested: list[int]) -> list[int]:
    """Frame numbers as given, negative ones counted from the end (-1 the last).

    Raises ValueError naming the range for one out of it."""
    if n_frames == 0:
        raise ValueError("the animation has no frames to show")
    picked = []
    for n in requested:
        if not -n_frames <= n < n_frames:
            raise ValueError(f"frame {n} is out of range: the animation has {n_frames} frames "
                             f"(0..{n_frames - 1}, or -{n_frames}..-1 from the end)")
        picked.append(n % n_frames)
    return picked


@dataclass(frozen=True)
class Timing:
    """Which frames a preview shows and for how long each (seconds)."""

    frames: tuple[int, ...]
    seconds: tuple[float, ...]
    from_times: bool  # False: the file's times could not be used; frames are evenly spaced


def preview_timing(times: npt.NDArray[np.float32], duration: float, max_frames: int) -> Timing:
    """Frames sampled evenly to at most ``max_frames`` (and no shorter than
    :data:`MIN_FRAME_SECONDS`), each shown for its share of ``duration``.

    A frame's share is the time to the next frame over the whole time span, so
    the preview runs at the animation's own pace; the last frame gets the mean
    step. Where the times do not rise strictly (or are not finite), every frame
    gets the same share and ``from_times`` is False.
    """
    n = len(times)
    if n == 0:
        raise ValueError("the animation has no frames to show")
    keep = max(1, math.floor(min(n, max_frames, duration / MIN_FRAME_SECONDS)))  # min first: no inf to floor
    frames = np.unique(np.round(np.linspace(0, n - 1, keep)).astype(np.intp))
    t = times[frames].astype(np.float64)
    steps = np.diff(t)
    rising = len(frames) > 1 and bool(np.all(np.isfinite(t))) and bool(np.all(steps > 0))
    if rising:
        steps = np.append(steps, steps.mean())
        seconds = steps / steps.sum() * duration
    else:
        seconds = np.full(len(frames), duration / len(frames))
    return Timing(tuple(int(f) for f in frames), tuple(float(s) for s in seconds), rising)


def duration_fault(suffix: str, duration: float) -> str | None:
    """Why an animated preview (``.gif``, ``.webp``) cannot last ``duration`` seconds,
    or None when it can (see :data:`MAX_PREVIEW_SECONDS`)."""
    longest = MAX_PREVIEW_SECONDS[suffix.lower()]
    if not (duration > 0 and math.isfinite(duration)):
        return f"the duration must be a positive number of seconds, not {duration}"
    if duration > longest:
        return (f"{duration:.15g} s is more than a {suffix.lower()} picture can show a frame "
                f"for (at most {longest:.15g} s), and one frame may take nearly all of it")
    return None


def moving_bones(anim: Animation, count: int) -> list[int]:
    """The ``count`` bones that move most (translation range plus rotation range in
    radians, over the frames), in file order."""
    if anim.n_frames == 0 or anim.n_bones == 0:
        return []
    with np.errstate(invalid="ignore"):
        spread = np.nan_to_num(np.ptp(positions(anim), axis=0).sum(axis=1)) \
            + np.nan_to_num(np.radians(np.ptp(rotation_degrees(anim), axis=0)))
    top = np.argsort(-spread, kind="stable")[:count]
    return sorted(int(b) for b in top)


def bone_indices(bones: tuple[str, ...], wanted: list[str]) -> list[int]:
    """Indices of named bones, matched ignoring case as the game does; ValueError
    lists what the file has for a name it lacks."""
    index = {b.lower(): i for i, b in enumerate(bones)}
    missing = [w for w in wanted if w.lower() not in index]
    if missing:
        raise ValueError(f"no bone {', '.join(map(repr, missing))} in the animation; it has "
                         f"{', '.join(bones) if bones else 'no bones'}")
    return [index[w.lower()] for w in wanted]
