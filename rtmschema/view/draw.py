"""matplotlib figures of an animation: :func:`pose_figure`, :func:`curves_figure`,
and :func:`preview` (every frame, as an animated GIF or WebP).

Figures are :class:`matplotlib.figure.Figure` objects drawn on the Agg canvas,
not pyplot's global state: a notebook shows the figure a function returns, and
the CLI saves it.
"""

from __future__ import annotations

import io
import textwrap
from collections.abc import Sequence

import numpy as np

from . import MissingExtra
from .geometry import (
    AXIS_NAMES,
    VIEWS,
    bone_indices,
    bounds,
    duration_fault,
    moving_bones,
    parent_links,
    pick_frames,
    positions,
    preview_timing,
    rotation_degrees,
    side_of,
)

try:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import Image
except ImportError as exc:  # the `plot` extra is not installed
    raise MissingExtra((exc.name or "matplotlib").split(".")[0]) from exc

from ..animation import Animation
from ..skeleton import DEFAULT_SKELETON, Skeleton

SkeletonSpec = Skeleton | str | None
#: Line colours by side: left, centre, right (the game's bone names say which).
SIDE_COLOURS = {-1: "#1f77b4", 0: "#333333", 1: "#d62728"}
BAD_FRAME_COLOUR = "#d62728"
PROPERTY_COLOUR = "#2ca02c"
#: How many bones `curves_figure` shows when none are named: the ones that move most.
DEFAULT_CURVE_BONES = 6
PREVIEW_FORMATS = {".gif": "GIF", ".webp": "WEBP"}


def _skeleton(spec: SkeletonSpec) -> Skeleton | None:
    return None if spec is None else Skeleton.resolve(spec)


def _figure(width: float, height: float, dpi: int) -> Figure:
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def pose_figure(anim: Animation, frames: int | Sequence[int] = (0,), skeleton: SkeletonSpec = DEFAULT_SKELETON,
                *, title: str | None = None, dpi: int = 100) -> Figure:
    """The pose at each of ``frames`` (one, or several; negative: from the end) as a
    stick figure, front (x, y) and side (z, y) views side by side, one row a frame.

    Every view keeps the limits of the whole animation, so frames compare."""
    picked = pick_frames(anim.n_frames, [frames] if isinstance(frames, int) else list(frames))
    points, links = positions(anim), parent_links(anim.bones, _skeleton(skeleton))
    title = _wrapped(title) if title else ""
    # equal-aspect views cannot shrink to make room: the figure grows by the title's lines
    fig = _figure(9, 4.4 * len(picked) + 0.4 + 0.2 * title.count("\n"), dpi)
    if title:
        fig.suptitle(title, fontsize=10)
    for row, frame in zip(fig.subplots(len(picked), len(VIEWS), squeeze=False), picked):
        _draw_frame(row, anim, points, links, frame)
    fig.tight_layout()
    return fig


def _draw_frame(row, anim: Animation, points: np.ndarray, links: np.ndarray, frame: int) -> None:
    """One frame's views into a row of axes (cleared first: previews redraw in place)."""
    for ax, (view, h, v) in zip(row, VIEWS):
        ax.clear()
        _draw_pose(ax, points, links, anim.bones, frame, h, v)
        ax.set_title(f"{view}: frame {frame} of {anim.n_frames}, time {_num(anim.times[frame])}",
                     fontsize=9)


def _draw_pose(ax, points: np.ndarray, links: np.ndarray, bones: tuple[str, ...], frame: int,
               h: int, v: int) -> None:
    (x0, x1), (y0, y1) = bounds(points, h, v)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{AXIS_NAMES[h]} (m)")
    ax.set_ylabel(f"{AXIS_NAMES[v]} (m)")
    ax.grid(True, linewidth=0.3)
    pose = points[frame]
    sides = [side_of(b) for b in bones]
    for child, parent in enumerate(links):
        if parent >= 0:
            ax.plot(pose[[parent, child], h], pose[[parent, child], v], color=SIDE_COLOURS[sides[child]],
                    linewidth=2, solid_capstyle="round", zorder=2)
    ax.scatter(pose[:, h], pose[:, v], s=14, c=[SIDE_COLOURS[s] for s in sides], zorder=3,
               edgecolors="none")


def _wrapped(title: str) -> str:
    """Long title lines (a config path) wrapped before layout, which leaves room for them."""
    return "\n".join(textwrap.fill(line, 100) for line in title.splitlines())


def _num(value: float) -> str:
    return f"{float(value):.6g}"


def bad_time_frames(anim: Animation) -> dict[int, str]:
    """Frames whose times break RTM101 (out of order) or RTM102 (repeated), as the
    rules themselves report them: frame -> code."""
    from ..checks.checker import Checker
    from ..codec import dumps

    found = Checker(select=["RTM101", "RTM102"])(dumps(anim))
    return {int(d.parts[1]): d.code for d in found if d.parts[:1] == ("frames",)}


def curves_figure(anim: Animation, bones: str | Sequence[str] | None = None, *, title: str | None = None,
                  dpi: int = 100) -> Figure:
    """Per bone (one named, or several, else the :data:`DEFAULT_CURVE_BONES` that move most), its
    translation (x, y, z) and its rotation angle from the rest pose against frame
    time; properties and keystones (step sounds) as labelled vertical lines; frames
    whose times break RTM101/RTM102 marked."""
    named = [bones] if isinstance(bones, str) else bones  # "LeftArm" is one bone, not seven
    picked = bone_indices(anim.bones, list(named)) if named else moving_bones(anim, DEFAULT_CURVE_BONES)
    if not picked:
        raise ValueError("the animation has no frames or no bones to plot")
    times = anim.times.astype(np.float64)
    points, angles = positions(anim), rotation_degrees(anim)
    bad = bad_time_frames(anim)
    fig = _figure(10, 1.9 * len(picked) + 1.2, dpi)
    if title:
        fig.suptitle(_wrapped(title), fontsize=10)
    axes = fig.subplots(len(picked), 2, squeeze=False, sharex=True)
    for (move, turn), b in zip(axes, picked):
        for axis in range(3):
            move.plot(times, points[:, b, axis], label=AXIS_NAMES[axis], linewidth=1.2)
        turn.plot(times, angles[:, b], color="#9467bd", linewidth=1.2)
        move.set_ylabel(f"{anim.bones[b]}\n(m)", fontsize=8)
        turn.set_ylabel("degrees", fontsize=8)
        for ax in (move, turn):
            ax.grid(True, linewidth=0.3)
            ax.tick_params(labelsize=7)
            _mark(ax, anim, times, bad)
    # titles above the marks' names
    axes[0][0].set_title("translation", fontsize=9, pad=44)
    axes[0][1].set_title("rotation from the rest pose", fontsize=9, pad=44)
    fig.legend(*axes[0][0].get_legend_handles_labels(), fontsize=7, loc="upper left", ncol=3)
    _label_marks(axes[0], anim, times, bad)
    for ax in axes[-1]:
        ax.set_xlabel("frame time")
    fig.tight_layout()
    return fig


def _mark(ax, anim: Animation, times: np.ndarray, bad: dict[int, str]) -> None:
    for prop in anim.properties:
        if np.isfinite(prop.phase):
            ax.axvline(prop.phase, color=PROPERTY_COLOUR, linestyle="--", linewidth=0.9, zorder=0)
    for frame in bad:
        if np.isfinite(times[frame]):
            ax.axvline(times[frame], color=BAD_FRAME_COLOUR, linewidth=1.4, zorder=0)


def _label_marks(row, anim: Animation, times: np.ndarray, bad: dict[int, str]) -> None:
    """Names over the top row's marks: the property, or the rule a frame breaks."""
    for ax in row:
        top = ax.get_xaxis_transform()
        for prop in anim.properties:
            if np.isfinite(prop.phase):
                ax.text(prop.phase, 1.02, prop.name or "(no name)", transform=top, fontsize=6,
                        color=PROPERTY_COLOUR, rotation=45, ha="left", va="bottom")
        for frame, code in bad.items():
            if np.isfinite(times[frame]):
                ax.text(times[frame], 1.02, f"{code} frames[{frame}]", transform=top, fontsize=6,
                        color=BAD_FRAME_COLOUR, rotation=45, ha="left", va="bottom")


def png(fig: Figure) -> bytes:
    """The figure as PNG bytes."""
    out = io.BytesIO()
    fig.savefig(out, format="png")
    return out.getvalue()


def preview(anim: Animation, suffix: str, skeleton: SkeletonSpec = DEFAULT_SKELETON, *,
            duration: float = 1.0, max_frames: int = 100, dpi: int = 72) -> bytes:
    """The whole animation as an animated GIF (``suffix`` ``.gif``) or WebP (``.webp``):
    one picture a frame, sampled evenly when there are more than ``max_frames``,
    each shown for its share of ``duration`` seconds by the frame times (see
    :func:`~rtmschema.view.geometry.preview_timing`)."""
    kind = PREVIEW_FORMATS.get(suffix.lower())
    if kind is None:
        raise ValueError(f"a preview is written as {' or '.join(PREVIEW_FORMATS)}, not {suffix!r}")
    fault = duration_fault(suffix, duration)
    if fault:
        raise ValueError(fault)
    timing = preview_timing(anim.times, duration, max_frames)
    points, links = positions(anim), parent_links(anim.bones, _skeleton(skeleton))
    fig = _figure(9, 4.8, dpi)
    row = fig.subplots(1, len(VIEWS))
    pictures = []
    for frame in timing.frames:
        _draw_frame(row, anim, points, links, frame)
        if not pictures:
            fig.tight_layout()  # once: every frame keeps the first one's layout
        fig.canvas.draw()
        pictures.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()))
    out = io.BytesIO()
    ms = [max(1, round(s * 1000)) for s in timing.seconds]
    pictures[0].save(out, format=kind, save_all=True, append_images=pictures[1:], duration=ms, loop=0)
    return out.getvalue()
