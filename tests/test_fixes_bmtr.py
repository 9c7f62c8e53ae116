"""Fixing a binarised file keeps it BMTR of its version, and its poses as stored;
``rtmschema diff`` of a plain file against its BMTR form holds within the quantisation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rtmschema
from rtmschema.bmtr.reader import Keystone, read_bmtr
from rtmschema.bmtr.writer import build_bmtr, rest_pose
from rtmschema.checks.checker import Checker
from rtmschema.checks.fixing import fix_bytes
from rtmschema.diff import diff

from conftest import BMTR

BONES = ("pelvis", "spine", "spine1", "spine2", "spine3")


def _bmtr(version: int, times, keystones=()) -> bytes:
    """A BMTR file of ManSkeleton bones, each frame turning the spine a little."""
    n = len(times)
    q, t = rest_pose(n, len(BONES))
    angle = np.linspace(0, 0.6, n)
    q[:, 2] = np.stack([0 * angle, np.sin(angle / 2), 0 * angle, np.cos(angle / 2)], -1)
    t[:, 1] = [0, 0.12, 0.01]
    return build_bmtr(BONES, times, q, t, version=version, keystones=keystones, compress=True)


@pytest.mark.parametrize("version", [4, 5])
def test_a_fixed_bmtr_file_stays_bmtr_of_its_version_with_its_poses(version):
    data = _bmtr(version, [0.2, 0.4, 0.6, 0.8], [Keystone(-1, "StepSound", 1.25, "")])
    assert {d.code for d in rtmschema.check(data)} == {"RTM105", "RTM501"}
    result = fix_bytes(data, Checker(), unsafe=True)
    assert result.fixed == {"RTM105": 2, "RTM501": 1} and result.remaining == []
    assert result.data[:4] == b"BMTR"
    before, _ = read_bmtr(data)
    after, error = read_bmtr(result.data)
    assert error is None and after.version == version
    # what the fixes are about
    assert after.times.tolist() == [0, np.float32(1 / 3), np.float32(2 / 3), 1]
    assert [k.phase for k in after.keystones] == [1.0]
    # and everything else, as stored
    assert np.array_equal(after.quaternions, before.quaternions)
    assert np.array_equal(after.translations, before.translations)
    assert after.bones == before.bones
    assert np.array_equal(after.displacement, before.displacement)
    assert [k._replace(phase=0) for k in after.keystones] == [k._replace(phase=0) for k in before.keystones]


def test_a_version_3_file_keeps_version_3():
    data = _bmtr(3, [0.25, 0.5, 1])
    result = fix_bytes(data, Checker(), unsafe=True)
    assert result.fixed == {"RTM105": 1}
    assert read_bmtr(result.data)[0].version == 3


def test_bmtr_bone_names_stay_in_lower_case():
    """BMTR spells every name in lower case (as the game's binariser does), so a
    skeleton's other spelling (RTM402) cannot be written: the file is left."""
    skeleton = rtmschema.Skeleton("game", [("Pelvis", None), ("Spine", "Pelvis"), ("spine1", "Spine"),
                                           ("spine2", "spine1"), ("spine3", "spine2")])
    data = _bmtr(5, [0, 0.5, 1])
    result = fix_bytes(data, Checker(skeleton=skeleton))
    assert result.data == data and not result.fixed
    assert [d.path for d in result.remaining] == ["bones[0]", "bones[1]"]


@pytest.mark.skipif(not BMTR, reason="no BMTR corpus files in ../shared/corpus")
def test_real_bmtr_files_fixed_keep_their_poses():
    for path in BMTR:
        data = path.read_bytes()
        result = fix_bytes(data, Checker(), unsafe=True)
        if not result.changed:
            continue
        before, after = read_bmtr(data)[0], read_bmtr(result.data)[0]
        assert after.version == before.version, path.name
        assert np.array_equal(after.quaternions, before.quaternions), path.name
        assert np.array_equal(after.translations, before.translations), path.name


def test_plain_against_its_bmtr_form_within_the_quantisation():
    plain = rtmschema.loads(_bmtr(5, [0, 0.5, 1]))       # poses BMTR can hold exactly
    anim = rtmschema.Animation(plain.bones, plain.times, plain.transforms + np.float32(2e-4) *
                               np.eye(4, 3, dtype=np.float32)[None, None, ::-1])  # off the grid
    bmtr = rtmschema.loads(rtmschema.dumps(anim, "BMTR", 5))
    assert diff(anim, bmtr) != []                          # quantised: not bit for bit
    assert diff(anim, bmtr, tolerance=1e-3) == []          # within BMTR's precision


def test_the_walk_example_against_its_bmtr_form():
    """Rotations quantised to 1/32767 per quaternion component, translations to half
    floats (about 5e-4 of their size), names in lower case."""
    plain = rtmschema.load(Path(__file__).parent.parent / "examples" / "walk.rtm")
    bmtr = rtmschema.loads(rtmschema.dumps(plain, "BMTR", 5))
    assert bmtr.bones == tuple(b.lower() for b in plain.bones)
    assert {c.parts[-1] for c in diff(plain, bmtr)} == {"transform"}
    assert diff(plain, bmtr, tolerance=1e-3) == []
