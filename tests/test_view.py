"""Pictures: `rtmschema preview` and `rtmschema plot`, judged by their pixels."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

import rtmschema
from rtmschema import Animation, Property, Skeleton
from rtmschema.view import draw
from rtmschema.view.skeleton import choose_skeleton
from rtmschema.view.geometry import (
    bounds,
    moving_bones,
    parent_links,
    pick_frames,
    preview_timing,
    rotation_degrees,
)

from conftest import CORPUS, needs_corpus

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
ADDONS = ROOT.parent / "shared" / "addons"
needs_addons = pytest.mark.skipif(not ADDONS.is_dir(), reason=f"no addons at {ADDONS}")
WHITE = (255, 255, 255)


def cli(*args: str, code: int = 0, pre: str = "") -> subprocess.CompletedProcess[str]:
    """Run the CLI of this working tree; ``pre`` runs first (to hide a package)."""
    script = f"import sys\n{pre}\nfrom rtmschema.cli import main\nsys.exit(main(sys.argv[1:]))"
    done = subprocess.run([sys.executable, "-c", script, *args], capture_output=True, text=True,
                          env=ENV, timeout=120)
    assert done.returncode == code, done.stderr
    return done


def rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))


def rotation_x(degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    return np.array([[1, 0, 0], [0, np.cos(a), np.sin(a)], [0, -np.sin(a), np.cos(a)]])


def posed(positions: list[list[tuple[float, float, float]]], bones: tuple[str, ...],
          rotations: dict[int, float] | None = None) -> Animation:
    """Frames of bone positions (identity rotations unless ``rotations`` gives
    bone -> degrees about X)."""
    m = np.zeros((len(positions), len(bones), 4, 3), np.float32)
    m[:, :, :3] = np.eye(3)
    for b, deg in (rotations or {}).items():
        m[:, b, :3] = rotation_x(deg)
    m[:, :, 3] = positions
    return Animation(bones, np.linspace(0, 1, len(positions), dtype=np.float32), m)


# A known pose: Pelvis low, Spine above it, LeftArm out to the side. LeftArm's parents
# LeftShoulder, Spine3, Spine2, Spine1 are not in the file: its line goes to Spine.
BONES = ("Pelvis", "Spine", "LeftArm", "camo")
POSE = [(0.0, 1.0, 0.0), (0.0, 1.5, 0.0), (0.4, 1.4, 0.2), (-0.3, 0.6, 0.0)]


def pixel(image: np.ndarray, fig: Figure, axes: int, x: float, y: float) -> tuple[int, int, int]:
    """The colour where data point (x, y) of ``fig.axes[axes]`` lands in ``image``
    (the figure laid out as it was saved: drawn once, by :func:`drawn`)."""
    px, py = fig.axes[axes].transData.transform((x, y))
    return tuple(int(c) for c in image[round(image.shape[0] - py), round(px), :3])


def drawn(fig: Figure) -> Figure:
    """The figure drawn once, so that its transforms are those of the saved picture."""
    fig.canvas.draw()
    return fig


def ink(colour: tuple[int, int, int]) -> bool:
    """Drawn on: a bone colour or a blend of them, not the white ground or the pale grid."""
    return 765 - sum(colour) > 150


def cli_title(path: Path) -> str:
    """The title the CLI gives a picture of ``path``: its name and the skeleton's choice."""
    return f"{path.name}\n{choose_skeleton(path, None)[1]}"


def decode_png(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def test_links_go_to_the_nearest_ancestor_the_file_has() -> None:
    links = parent_links(BONES, Skeleton.builtin("OFP2_ManSkeleton"))
    assert links.tolist() == [-1, 0, 1, -1]  # camo: not in the skeleton, a point
    assert parent_links(BONES, None).tolist() == [-1, -1, -1, -1]


def test_known_pose_draws_each_bone_where_it_must_be(tmp_path: Path) -> None:
    anim = posed([POSE], BONES)
    source = tmp_path / "pose.rtm"
    rtmschema.dump(anim, source)
    cli("preview", str(source), "-o", str(tmp_path / "pose.png"))
    image = decode_png((tmp_path / "pose.png").read_bytes())
    fig = drawn(draw.pose_figure(anim, [0], title=cli_title(source)))  # the figure the CLI drew
    assert image.shape[:2] == (fig.canvas.get_width_height()[1], fig.canvas.get_width_height()[0])
    left, centre = rgb(draw.SIDE_COLOURS[-1]), rgb(draw.SIDE_COLOURS[0])
    front, side = 0, 1
    assert pixel(image, fig, front, 0.4, 1.4) == left           # LeftArm's point
    assert pixel(image, fig, front, 0.2, 1.45) == left          # its line to Spine, half way
    assert pixel(image, fig, front, 0.0, 1.25) == centre        # Spine to Pelvis
    assert pixel(image, fig, front, -0.3, 0.6) == centre        # camo, a point
    assert pixel(image, fig, side, 0.2, 1.4) == left            # side view: z 0.2
    assert pixel(image, fig, front, -0.17, 0.83) == WHITE       # camo has no line
    assert pixel(image, fig, front, 0.27, 1.13) == WHITE        # nothing there


def test_two_frames_draw_two_pictures_and_the_same_frame_the_same(tmp_path: Path) -> None:
    walk = ROOT / "examples" / "walk.rtm"
    for name, frame in (("a", "0"), ("b", "5"), ("c", "-21")):
        cli("preview", str(walk), "-o", str(tmp_path / f"{name}.png"), "--frame", frame)
    a, b, c = (decode_png((tmp_path / f"{n}.png").read_bytes()) for n in "abc")
    changed = np.any(a != b, axis=2).mean()
    assert 0.005 < changed < 0.2  # the limbs and the title moved, not the whole picture
    assert np.array_equal(a[40:], c[40:])  # -21 is frame 0 of 21 (titles aside: same text)


def test_frames_out_of_range_and_pictures_of_unknown_kind_are_refused(tmp_path: Path) -> None:
    walk = str(ROOT / "examples" / "walk.rtm")
    done = cli("preview", walk, "-o", str(tmp_path / "x.png"), "--frame", "21", code=2)
    assert done.stderr == (f"rtmschema: error: {walk}: frame 21 is out of range: the animation "
                           "has 21 frames (0..20, or -21..-1 from the end)\n")
    done = cli("preview", walk, "-o", str(tmp_path / "x.jpg"), code=2)
    assert "must end in .png, .gif, .webp" in done.stderr
    done = cli("preview", walk, "-o", str(tmp_path / "x.gif"), "--duration", "0", code=2)
    assert "argument --duration: 0 is not a finite number above 0" in done.stderr
    done = cli("preview", walk, "-o", str(tmp_path / "x.gif"), "--max-frames", "0", code=2)
    assert "argument --max-frames: 0 is outside 1.." in done.stderr
    done = cli("plot", walk, "-o", str(tmp_path / "x.png"), "--bones", "Nope", code=2)
    assert done.stderr.startswith(f"rtmschema: error: {walk}: no bone 'Nope' in the animation; it has Pelvis,")
    assert not list(tmp_path.iterdir())


def test_pick_frames_counts_from_the_end() -> None:
    assert pick_frames(21, [0, -1, 5, -21]) == [0, 20, 5, 0]
    with pytest.raises(ValueError, match="frame -22 is out of range"):
        pick_frames(21, [-22])


def test_preview_timing_follows_the_frame_times() -> None:
    times = np.array([0, 0.1, 0.4, 1.0], np.float32)  # steps 0.1, 0.3, 0.6
    timing = preview_timing(times, duration=2.0, max_frames=100)
    assert timing.frames == (0, 1, 2, 3) and timing.from_times
    # each frame its step's share of 2 s; the last one the mean step (0.3333)
    np.testing.assert_allclose(timing.seconds, np.array([0.1, 0.3, 0.6, 1 / 3]) / (1 + 1 / 3) * 2)
    assert sum(timing.seconds) == pytest.approx(2.0)
    broken = preview_timing(np.array([0, 0.5, 0.5, 0.2], np.float32), duration=1.0, max_frames=100)
    assert not broken.from_times and broken.seconds == (0.25,) * 4
    # 0.5 s holds at most 25 pictures of 20 ms; max_frames caps it further
    assert len(preview_timing(np.linspace(0, 1, 300, dtype=np.float32), 0.5, 100).frames) == 25
    assert preview_timing(np.linspace(0, 1, 300, dtype=np.float32), 5, 7).frames == \
        (0, 50, 100, 150, 199, 249, 299)


def test_gif_has_every_frame_at_the_files_pace(tmp_path: Path) -> None:
    walk = ROOT / "examples" / "walk.rtm"  # 21 frames, times 0..1 in even steps
    cli("preview", str(walk), "-o", str(tmp_path / "walk.gif"), "--duration", "2")
    gif = Image.open(tmp_path / "walk.gif")
    assert gif.n_frames == 21
    shown, durations = [], []
    for i in range(gif.n_frames):
        gif.seek(i)
        durations.append(gif.info["duration"])
        shown.append(np.asarray(gif.convert("RGB")))
    assert durations == [95] * 21 or durations == [100] * 21 or set(durations) <= {90, 95, 100}
    assert sum(durations) == pytest.approx(2000, abs=21 * 10)  # GIF counts in 10 ms steps
    assert all(not np.array_equal(shown[i], shown[i + 1]) for i in range(20))

    def changed(a: int, b: int) -> float:  # where one frame has ink and the other not, below the titles
        inked = [(765 - shown[f][40:].astype(int).sum(axis=2)) > 150 for f in (a, b)]
        return float((inked[0] != inked[1]).mean())

    assert changed(0, 20) < changed(0, 5) / 20  # the loop closes: the last pose is the first
    cli("preview", str(walk), "-o", str(tmp_path / "few.webp"), "--max-frames", "5")
    assert Image.open(tmp_path / "few.webp").n_frames == 5


@pytest.mark.parametrize(("suffix", "duration", "limit"), [
    (".gif", "1e308", "655.35"), (".gif", "14000", "655.35"), (".gif", "655.36", "655.35"),
    (".webp", "1e12", "16777.215"), (".webp", "16777.216", "16777.215"),
])
def test_a_duration_the_picture_cannot_hold_is_a_usage_error(tmp_path: Path, suffix: str, duration: str,
                                                             limit: str) -> None:
    walk = str(ROOT / "examples" / "walk.rtm")
    done = cli("preview", walk, "-o", str(tmp_path / f"x{suffix}"), "--duration", duration, code=2)
    assert done.stderr.splitlines()[-1] == (
        f"rtmschema preview: error: argument --duration: {float(duration):.15g} s is more than a "
        f"{suffix} picture can show a frame for (at most {limit} s), and one frame may take nearly all of it")
    assert not list(tmp_path.iterdir())
    with pytest.raises(ValueError, match=f"at most {limit} s"):
        draw.preview(rtmschema.load(walk), suffix, duration=float(duration))


def test_the_longest_durations_are_written(tmp_path: Path) -> None:
    """At the limit: the one frame of a GIF of one frame takes all of it; the first of
    a WebP of ten frames, whose first step is most of the time, 89% (14,948,499 ms)."""
    one = tmp_path / "one.rtm"
    rtmschema.dump(posed([POSE], BONES), one)
    cli("preview", str(one), "-o", str(tmp_path / "one.gif"), "--duration", "655.35")
    assert Image.open(tmp_path / "one.gif").info["duration"] == 655350
    uneven = tmp_path / "uneven.rtm"
    times = np.array([0, 0.99, *np.linspace(0.99, 1, 9)[1:]], np.float32)
    rtmschema.dump(replace(posed([POSE] * 10, BONES), times=times), uneven)
    cli("preview", str(uneven), "-o", str(tmp_path / "uneven.webp"), "--duration", "16777.215")
    webp = Image.open(tmp_path / "uneven.webp")
    durations = []
    for i in range(webp.n_frames):
        webp.seek(i)
        webp.load()
        durations.append(webp.info["duration"])
    assert durations == [round(s * 1000) for s in preview_timing(times, 16777.215, 100).seconds]
    assert durations[0] == 14948499


def test_the_timing_of_a_huge_duration() -> None:
    times = np.linspace(0, 1, 300, dtype=np.float32)
    timing = preview_timing(times, 1e308, 100)  # min before floor: no inf to floor
    assert len(timing.frames) == 100 and sum(timing.seconds) == pytest.approx(1e308)


def test_rotation_angle_and_the_bones_that_move_most() -> None:
    anim = posed([POSE, POSE], BONES, rotations={2: 30.0})
    np.testing.assert_allclose(rotation_degrees(anim)[0], [0, 0, 30, 0], atol=1e-4)
    moving = posed([POSE, [(0, 1, 0), (0, 1.5, 0), (0.4, 1.0, 0.2), (-0.3, 0.6, 0)]], BONES)
    assert moving_bones(moving, 1) == [2]
    points = np.array([[[0, 0, 0], [2, 1, 0]]], float)
    (x0, x1), (y0, y1) = bounds(points, 0, 1, margin=0)
    assert (x1 - x0, y1 - y0, (x0 + x1) / 2, (y0 + y1) / 2) == (2, 2, 1, 0.5)  # equal scales


def test_plot_marks_bad_frame_times_and_step_sounds(tmp_path: Path) -> None:
    broken = ROOT / "examples" / "broken.rtm"
    anim = rtmschema.load(broken)
    assert draw.bad_time_frames(anim) == {6: "RTM101", 10: "RTM102"}
    cli("plot", str(broken), "-o", str(tmp_path / "p.png"), "--bones", "leftarm")
    image = decode_png((tmp_path / "p.png").read_bytes())
    fig = draw.curves_figure(anim, ["leftarm"], title=cli_title(broken))
    fig.canvas.draw()
    ax = fig.axes[0]
    (y_top, y_bottom) = ax.get_ylim()[1], ax.get_ylim()[0]
    red, green = rgb(draw.BAD_FRAME_COLOUR), rgb(draw.PROPERTY_COLOUR)

    def column(t: float, colour: tuple[int, int, int]) -> float:
        """How much of the axes' height at time t has (about) this colour."""
        px = round(ax.transData.transform((t, 0))[0])
        top = round(image.shape[0] - ax.transData.transform((t, y_top))[1])
        bottom = round(image.shape[0] - ax.transData.transform((t, y_bottom))[1])
        strip = image[top + 2:bottom - 2, px - 1:px + 2].astype(int)
        return float((np.abs(strip - colour).sum(axis=2) < 90).any(axis=1).mean())

    assert column(float(anim.times[6]), red) > 0.8     # RTM101 at frames[6]
    assert column(float(anim.times[10]), red) > 0.8    # RTM102 at frames[10]
    assert column(0.0, green) > 0.5                    # StepSound at phase 0 (dashed)
    assert column(0.7, red) < 0.05 and column(0.7, green) < 0.05


def test_library_figures_are_matplotlib_figures() -> None:
    anim = rtmschema.load(ROOT / "examples" / "walk.rtm")
    assert isinstance(rtmschema.pose_figure(anim, [0, -1]), Figure)
    fig = rtmschema.curves_figure(anim)
    assert isinstance(fig, Figure) and len(fig.axes) == 2 * draw.DEFAULT_CURVE_BONES
    # one bone or frame alone is that one (a str was read a letter a bone, an int refused)
    assert len(rtmschema.curves_figure(anim, "LeftArm").axes) == 2
    assert len(rtmschema.pose_figure(anim, -1).axes) == len(rtmschema.pose_figure(anim, [-1]).axes) == 2


def test_without_matplotlib_the_commands_say_what_to_install(tmp_path: Path) -> None:
    walk = str(ROOT / "examples" / "walk.rtm")
    for command in ("preview", "plot"):
        done = cli(command, walk, "-o", str(tmp_path / "x.png"), code=2,
                   pre="sys.modules['matplotlib'] = None")
        assert done.stderr == ("rtmschema: error: pictures need matplotlib and pillow (matplotlib "
                               "is not installed): pip install 'rtmschema[plot]'\n")
    assert not list(tmp_path.iterdir())


def test_check_and_load_do_not_import_matplotlib() -> None:
    walk = str(ROOT / "examples" / "walk.rtm")
    script = ("import sys, rtmschema; from rtmschema.cli import main; main(['check', sys.argv[1]]); "
              "rtmschema.load(sys.argv[1]); print(sorted(m for m in sys.modules "
              "if m.split('.')[0] in ('matplotlib', 'PIL')))")
    done = subprocess.run([sys.executable, "-c", script, walk], capture_output=True, text=True, env=ENV)
    assert done.stdout.splitlines()[-1] == "[]"


def lines_drawn(image: np.ndarray) -> int:
    """Pixels of the bone colours."""
    colours = np.array([rgb(c) for c in draw.SIDE_COLOURS.values()])
    return int((np.abs(image[:, :, None, :].astype(int) - colours).sum(axis=3) < 30).any(axis=2).sum())


@needs_corpus
@pytest.mark.parametrize("name", ["SOCOMD__MODS__PH_HighReady.rtm",      # plain
                                  "SOCOMD__MODS__m249_reload_stand.rtm"])  # BMTR v5
def test_real_man_animations_draw_a_figure(tmp_path: Path, name: str) -> None:
    anim = rtmschema.load(CORPUS / name)
    links = parent_links(anim.bones, Skeleton.builtin("OFP2_ManSkeleton"))
    assert (links >= 0).sum() >= 50  # the man skeleton connects the bones
    cli("preview", str(CORPUS / name), "-o", str(tmp_path / "p.png"), "--frame", "0", "-1")
    image = decode_png((tmp_path / "p.png").read_bytes())
    assert lines_drawn(image) > 3000
    fig = drawn(draw.pose_figure(anim, [0, -1], title=cli_title(CORPUS / name)))
    every_bone_drawn(image, fig, anim, [0, -1])  # each where its matrix puts it

def every_bone_drawn(image: np.ndarray, fig: Figure, anim: Animation, frames: list[int]) -> None:
    for row, frame in enumerate(frames):
        for view, h in enumerate((0, 2)):
            at = anim.transforms[frame, :, 3]
            hits = [ink(pixel(image, fig, 2 * row + view, float(p[h]), float(p[1]))) for p in at]
            assert sum(hits) == len(hits), (frame, view)


@needs_addons
def test_a_dog_is_drawn_with_the_skeleton_its_config_chooses(tmp_path: Path) -> None:
    dog = ADDONS / "MFR_Dogs" / "anims" / "IdleJump.rtm"
    done = cli("preview", str(dog), "-o", str(tmp_path / "dog.png"), "--frame", "0", "-1")
    assert done.stderr == ""
    skeleton, why = choose_skeleton(dog, None)
    assert skeleton.name == "MFR_Dogs_Skeleton"
    assert why.startswith("skeleton 'MFR_Dogs_Skeleton' chosen by CfgMovesDogs.skeletonName at ")
    anim = rtmschema.load(dog)
    links = parent_links(anim.bones, skeleton)
    assert (links >= 0).sum() >= 40  # the dog's own hierarchy, not the man's
    assert (parent_links(anim.bones, Skeleton.builtin("OFP2_ManSkeleton")) >= 0).sum() == 0
    image = decode_png((tmp_path / "dog.png").read_bytes())
    fig = drawn(draw.pose_figure(anim, [0, -1], skeleton, title=cli_title(dog)))
    every_bone_drawn(image, fig, anim, [0, -1])
    assert lines_drawn(image) > 2000
    # named by hand, the model.cfg gives the same hierarchy, drawn the same way
    spec = f"{ADDONS / 'MFR_Dogs' / 'model.cfg'}:MFR_Dogs_Skeleton"
    cli("preview", str(dog), "-o", str(tmp_path / "named.png"), "--frame", "0", "-1", "--skeleton", spec)
    named, why = choose_skeleton(dog, spec)
    assert why == "skeleton 'MFR_Dogs_Skeleton' (--skeleton)"
    assert parent_links(anim.bones, named).tolist() == links.tolist()
    image = decode_png((tmp_path / "named.png").read_bytes())
    every_bone_drawn(image, drawn(draw.pose_figure(anim, [0, -1], named, title=f"{dog.name}\n{why}")),
                     anim, [0, -1])
    assert lines_drawn(image) > 2000


def test_a_picture_never_replaces_its_input_and_a_fifo_is_written_to(tmp_path: Path) -> None:
    odd = tmp_path / "walk.png"  # an animation that happens to be named like a picture
    odd.write_bytes((ROOT / "examples" / "walk.rtm").read_bytes())
    for command in ("preview", "plot"):
        done = cli(command, str(odd), "-o", str(odd), code=2)
        assert "is an input" in done.stderr and done.stderr.count("\n") == 1
        assert odd.read_bytes() == (ROOT / "examples" / "walk.rtm").read_bytes()
    fifo = tmp_path / "out.png"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE)
    cli("plot", str(ROOT / "examples" / "walk.rtm"), "-o", str(fifo))
    assert reader.communicate(timeout=60)[0][:8] == b"\x89PNG\r\n\x1a\n" and fifo.is_fifo()
