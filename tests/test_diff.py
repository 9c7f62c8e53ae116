"""``rtmschema diff`` and :func:`rtmschema.diff.diff`: what differs, by data path,
across formats, with diff's exit codes."""

from __future__ import annotations

import dataclasses
import difflib
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import rtmschema
from rtmschema.bmtr.writer import build_bmtr, rest_pose
from rtmschema.checks.rules.base import fmt
from rtmschema.cli import main
from rtmschema.diff import LISTED, Change, _pairs, diff

from conftest import BMTR, make_animation, reference_time

ROOT = Path(__file__).resolve().parent.parent


def cli(*argv: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", *argv], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=60)


def run(*argv: str, capsys) -> subprocess.CompletedProcess:
    """The CLI in this process (quicker), in the same form as :func:`cli`'s."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return subprocess.CompletedProcess(argv, code, out, err)


def lines(a, b, **kw) -> list[str]:
    return [str(c) for c in diff(a, b, **kw)]


def test_the_same_animation_has_no_difference():
    anim = make_animation(5, 3)
    assert diff(anim, anim) == []
    assert diff(anim, rtmschema.loads(rtmschema.dumps(anim))) == []


def test_what_is_not_two_animations_and_a_tolerance_is_refused():
    """A negative or NaN tolerance made every float unequal, silently (or equal: NaN
    compares false both ways); diff(a, None) was an AttributeError deep inside."""
    anim = make_animation(3, 2)
    assert diff(anim, anim, tolerance=np.float32(0.5)) == [] and diff(anim, anim, tolerance=2) == []
    for bad in (-1e-9, float("nan"), float("inf"), "0.1", None, True):
        with pytest.raises(ValueError, match=f"tolerance {bad!r} is not a finite number of at least 0"):
            diff(anim, anim, tolerance=bad)
    for a, b in ((anim, None), (rtmschema.dumps(anim), anim)):
        with pytest.raises(TypeError, match="diff compares two Animations, not (NoneType|bytes)"):
            diff(a, b)


def test_times_one_by_one_then_summarised():
    a = make_animation(20, 2)
    t = a.times.copy()
    t[3] += np.float32(0.01)
    assert lines(a, dataclasses.replace(a, times=t)) == [f"frames[3].time: {fmt(a.times[3])} -> "
                                                         f"{fmt(t[3])}"]
    assert diff(a, dataclasses.replace(a, times=t), tolerance=0.02) == []
    many = a.times * np.float32(0.9)
    (change,) = diff(a, dataclasses.replace(a, times=many))
    assert change.parts == ("frames", None, "time")
    assert change.path == "frames[*].time"
    assert change.detail == "largest change 0.100000024 at frames[19], in 19 of 20 frames"
    assert 19 > LISTED


def test_matrices_by_bone_with_the_largest_change():
    a = make_animation(41, 8)
    m = a.transforms.copy()
    m[:, 7, 2, 1] += np.linspace(0, 0.12, 41, dtype=np.float32)
    m[4, 2, 3, 0] += np.float32(0.5)
    changes = lines(a, dataclasses.replace(a, transforms=m))
    assert len(changes) == 2
    assert re.fullmatch(r"frames\[4\]\.components\[2\]\.transform: largest change 0\.50*\d? at M41 "
                        r"\(\S+ -> \S+\)", changes[0])
    assert re.fullmatch(r"frames\[\*\]\.components\[7\]\.transform: largest change 0\.120*\d? "
                        r"at frames\[40\], in 40 of 41 frames", changes[1])


def test_nan_equals_nan_and_not_a_number():
    a = make_animation(3, 2)
    m = a.transforms.copy()
    m[1, 0, 0, 0] = np.nan
    b = dataclasses.replace(a, transforms=m)
    assert diff(b, b) == []
    (change,) = diff(a, b, tolerance=1)
    assert change.path == "frames[1].components[0].transform" and "non-finite" in change.detail


def test_header_bones_and_properties():
    a = make_animation(3, 3, properties=((0.5, "StepSound", ""),), displacement=[0, 0, 1])
    b = dataclasses.replace(a, bones=("Bone0", "bone1", "Bone2"), displacement=np.float32([0, 0, 2]),
                            properties=((0.5, "StepSound", "left"), (0.9, "Step", "")))
    assert lines(a, b) == [
        "displacement: (0, 0, 1) -> (0, 0, 2)",
        "properties[1]: only in B: 'Step' at 0.9",
        "properties[0].value: '' -> 'left'",
        "bones[1]: 'Bone1' -> 'bone1'",
    ]


def test_frames_pair_by_content_then_time_when_the_counts_differ():
    a = make_animation(6, 2)
    keep = [0, 1, 3, 4, 5]
    m = a.transforms[keep].copy()
    m[3, 1, 0, 0] += 1                                   # A's frame 4
    b = dataclasses.replace(a, times=a.times[keep], transforms=m)
    changes = lines(a, b)
    assert changes[0] == "header.nFrames: 6 -> 5"
    assert changes[1] == f"frames[2]: only in A (time {fmt(a.times[2])})"
    assert changes[2].startswith("frames[4].components[1].transform: largest change 1 at M11")
    assert len(changes) == 3


def frames_of(poses: list[int]) -> rtmschema.Animation:
    """One bone at time 0, frame f posed as ``poses[f]``: a pose number p is the
    identity with p added to its translation's x."""
    m = np.tile(np.eye(4, 3, dtype=np.float32), (len(poses), 1, 1, 1))
    m[:, 0, 3, 0] = poses
    return rtmschema.Animation(("pelvis",), np.zeros(len(poses), np.float32), m)


def timed(a: rtmschema.Animation, b: rtmschema.Animation) -> tuple[list[str], float]:
    start = time.perf_counter()
    changes = lines(a, b)
    return changes, (time.perf_counter() - start) / reference_time()


def test_many_equal_frames_align_in_bounded_time():
    """4000 equal frames against 3999: difflib alone took 1.4 s (and 4x per doubling);
    the common start and end pair first. About 20 reference units now."""
    changes, units = timed(frames_of([0] * 4000), frames_of([0] * 3999))
    assert changes == ["header.nFrames: 4000 -> 3999", "frames[3999]: only in A (time 0)"]
    assert units < 300, f"{units:.0f} reference units"


def test_frames_too_alike_to_align_pair_by_index_with_a_note():
    """What the common start and end leave, too much work to align, pairs by index,
    and is still told frame by frame: first nothing in common (difflib took 10 s),
    then ten poses over and over against them backwards (the matching itself runs
    out of work; difflib took 18 s)."""
    changes, units = timed(frames_of([1] + [0] * 3000 + [2]), frames_of([3] + [0] * 2999 + [4]))
    assert changes == [
        "header.nFrames: 3002 -> 3001",
        "frames: too much work to align (more than 2,000,000 steps), so paired by index: "
        "frames[0:3002] of A and [0:3001] of B",
        "frames[3001]: only in A (time 0)",
        "frames[0].components[0].transform: largest change 2 at M41 (1 -> 3)",
        "frames[3000].components[0].transform: largest change 4 at M41 (0 -> 4)",
    ]
    assert units < 300, f"{units:.0f} reference units"
    poses = [p % 10 for p in range(3000)]  # B's frame k is A's when k is 4 mod 5: 600 of 2999
    changes, units = timed(frames_of(poses), frames_of(poses[:-1][::-1]))
    assert changes[:3] == [
        "header.nFrames: 3000 -> 2999",
        "frames: too much work to align (more than 2,000,000 steps), so paired by index: "
        "frames[0:3000] of A and [0:2999] of B",
        "frames[2999]: only in A (time 0)",
    ]
    assert changes[3] == "frames[*].components[0].transform: largest change 8 at frames[0], in 2400 of 2999 frames"
    assert units < 1500, f"{units:.0f} reference units"


def test_alignment_within_the_work_bound_is_difflibs():
    """Where the work fits, the pairs are what difflib's matching gives, unchanged."""
    rng = np.random.default_rng(0)
    for _ in range(300):
        a, b = (list(rng.integers(0, int(rng.integers(1, 6)), int(rng.integers(0, 12)))) for _ in "ab")
        if len(a) == len(b):
            continue
        pairs, only_a, only_b = [], [], []
        for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, a, b, autojunk=False).get_opcodes():
            if op == "equal" or (op == "replace" and i2 - i1 == j2 - j1):
                pairs += zip(range(i1, i2), range(j1, j2))
            else:
                only_a += range(i1, i2)
                only_b += range(j1, j2)
        assert _pairs(a, b) == (sorted(pairs), only_a, only_b, [])


def test_reordered_frames_are_one_line():
    a = make_animation(4, 2)
    b = dataclasses.replace(a, times=a.times[[0, 2, 1, 3]], transforms=a.transforms[[0, 2, 1, 3]])
    assert lines(a, b) == ["frames: the same frames in another order: A's frames 0, 2, 1, 3"]


def test_raw_name_fields_of_plain_files():
    a = rtmschema.dumps(make_animation(3, 2))
    located = rtmschema.decode(a)
    raw = bytearray(a)
    at = located.offset_of(("frames", 1, "components", 0, "name"))
    raw[at:at + 8] = b"bONE0\0xy"
    at = located.offset_of(("bones", 1))
    raw[at + 6:at + 9] = b"abc"
    at = located.offset_of(("frames", 2, "components", 1, "name"))
    raw[at + 20] = 0x41
    assert lines(rtmschema.loads(a), rtmschema.loads(bytes(raw))) == [
        "bones[1]: padding after the NUL: 0 non-zero bytes -> 3",
        "frames[1].components[0].name: 'Bone0' -> 'bONE0'",
        "frames[*].components[1].name: padding after the NUL differs in 1 of 3 frames "
        "(first at frames[2])",
    ]


def _bmtr(tmp_path: Path) -> tuple[Path, bytes]:
    """A BMTR v5 file (relative poses, quantised quaternions) of the default skeleton's bones."""
    bones = ("pelvis", "spine", "spine1")
    q, t = rest_pose(4, 3)
    angle = np.linspace(0, 0.8, 4)
    q[:, 1] = np.stack([np.sin(angle / 2), 0 * angle, 0 * angle, np.cos(angle / 2)], -1)
    t[:, 2] = [0, 0.1, 0.2]
    data = build_bmtr(bones, [0, 0.25, 0.5, 1], q, t, version=5, compress=True)
    path = tmp_path / "anim_bmtr.rtm"
    path.write_bytes(data)
    return path, data


def test_a_bmtr_file_and_its_plain_conversion_are_the_same(tmp_path, capsys):
    path, _ = _bmtr(tmp_path)
    plain = tmp_path / "plain.rtm"
    assert cli("convert", str(path), "-o", str(plain)).returncode == 0
    assert plain.read_bytes()[:8] == b"RTM_0101"
    done = cli("diff", str(path), str(plain))
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "")
    # and a real change across the formats is seen
    anim = rtmschema.load(plain)
    m = anim.transforms.copy()
    m[2, 1, 3, 1] += np.float32(0.01)
    rtmschema.dump(dataclasses.replace(anim, transforms=m, preserved=None), plain)
    done = run("diff", str(path), str(plain), capsys=capsys)
    assert done.returncode == 1
    assert done.stdout.startswith("frames[2].components[1].transform: largest change 0.01")
    assert run("diff", str(path), str(plain), "--tolerance", "0.011", capsys=capsys).returncode == 0


@pytest.mark.skipif(not BMTR, reason="no BMTR corpus files in ../shared/corpus")
def test_real_bmtr_files_against_their_conversions(tmp_path):
    for source in BMTR[:3]:
        plain = tmp_path / f"{source.stem}.rtm"
        rtmschema.dump(rtmschema.load(source), plain)
        assert diff(rtmschema.load(source), rtmschema.load(plain)) == [], source.name


def test_cli_exit_codes_and_json(tmp_path, capsys):
    a, b = tmp_path / "a.rtm", tmp_path / "b.rtm"
    anim = make_animation(4, 2)
    rtmschema.dump(anim, a)
    t = anim.times.copy()
    t[2] = np.float32(0.7)
    rtmschema.dump(dataclasses.replace(anim, times=t), b)
    assert cli("diff", str(a), str(a)).returncode == 0
    done = cli("diff", str(a), str(b))
    assert (done.returncode, done.stdout) == (1, f"frames[2].time: {fmt(anim.times[2])} -> 0.7\n")
    done = run("diff", str(a), str(b), "--format", "json", capsys=capsys)
    doc = json.loads(done.stdout)
    assert done.returncode == 1 and doc["same"] is False and doc["tolerance"] == 0
    assert doc["changes"] == [{"path": "frames[2].time", "parts": ["frames", 2, "time"],
                               "a": fmt(anim.times[2]), "b": "0.7", "detail": None}]
    assert [json.loads(line.strip().rstrip(",")) for line in done.stdout.splitlines()
            if line.lstrip().startswith('{"path": ')] == doc["changes"]  # a change a line, as check --diff
    missing = run("diff", str(a), str(tmp_path / "nope.rtm"), capsys=capsys)
    assert missing.returncode == 2 and "nope.rtm" in missing.stderr and "Traceback" not in missing.stderr
    (tmp_path / "junk.rtm").write_bytes(b"not an animation")
    bad = run("diff", str(a), str(tmp_path / "junk.rtm"), capsys=capsys)
    assert bad.returncode == 2 and "Signature" in bad.stderr
    with pytest.raises(SystemExit) as usage:
        main(["diff", str(a), str(b), "--tolerance", "-1"])
    assert usage.value.code == 2


def test_change_forms():
    change = Change(("frames", None, "components", 7, "transform"), detail="largest change 0.12")
    assert str(change) == "frames[*].components[7].transform: largest change 0.12"
    assert change.to_dict()["parts"] == ["frames", None, "components", 7, "transform"]
