"""Writing BMTR (rtmschema.dumps(anim, format="BMTR")): checked against bytes laid
out here by hand with struct, against Binarize's own output (the corpus's
plain/binarised twin), against the real BMTR files' stored records (parsed
with construct and a dtype of this file, not the reader's conversion), and
through armaio, another reader."""

from __future__ import annotations

import os
import re
import struct
import subprocess
import sys
from dataclasses import replace

import lzokay
import numpy as np
import pytest
from conftest import BMTR, CORPUS, PLAIN, ROOT
from hypothesis import given, settings
from hypothesis import strategies as st
from test_bmtr import LZO, MAN, ORACLE_SKELETON, SMALL, V3, needs_bmtr

import rtmschema
from rtmschema import Animation, Property, grammar
from rtmschema.bmtr import lzo
from rtmschema.bmtr.writer import _may_pay, nearest_rotations, precision
from rtmschema.errors import EncodeError

PLAIN_TWIN = CORPUS / "MrClock8163__armaio__animation.rtm"
#: One stored pose, laid out here rather than taken from the grammar.
RECORD = np.dtype([("q", "<i2", 4), ("t", "<f2", 3)])
S = 16384
C45 = 11585  # round(16384 * cos 45°)


def _parsed(data: bytes):
    """A BMTR file's stored values through construct's parse of the grammar."""
    tree = grammar.BmtrFile.parse(data, lzo=lzo)
    recs = np.stack([np.frombuffer(f.Data, RECORD) for f in tree.Frames])
    return tree, recs


def _fresh(anim: Animation, **kw) -> Animation:
    """The animation from its arrays alone: nothing kept from the source bytes."""
    return Animation(anim.bones, anim.times.copy(), anim.transforms.copy(), anim.displacement.copy(),
                     tuple(anim.properties), **kw)


def _rotation_y(degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _pose(rotation: np.ndarray, translation) -> np.ndarray:
    return np.vstack([rotation, translation]).astype(np.float32)


# --- hand-laid bytes ------------------------------------------------------------------------

# pelvis (a root of OFP2_ManSkeleton) turned 90° about Y at (1, 2, 3); spine (its child)
# unrotated at (0, 1, 0). In the reader's convention (format-facts.md: the rotation
# conjugated and turned half a turn about Y, the translation (-x, y, -z)) pelvis is
# q = (0, sin 45°, 0, cos 45°), t = (-1, 2, -3); spine, relative to pelvis, is the
# inverse turn q = (0, -sin 45°, 0, cos 45°) and t = ((0,1,0) - (1,2,3)) R^T = (-3, -1, 1),
# stored (3, -1, -1).
TWO = Animation(("pelvis", "spine"), np.array([0, 1], np.float32),
                np.array([[_pose(_rotation_y(90), (1, 2, 3)), _pose(np.eye(3), (0, 1, 0))]] * 2))
TWO_RECORDS = struct.pack("<4h3e", 0, C45, 0, C45, -1, 2, -3) + struct.pack("<4h3e", 0, -C45, 0, C45, 3, -1, -1)


def _hand_file(version: int, keystones: bytes = b"") -> bytes:
    head = b"BMTR" + struct.pack("<IB3fIIII", version, 1, 0, 0, 0, 2, 1, 2, 2) + b"pelvis\0spine\0"
    if version >= 4:
        head += keystones or struct.pack("<II", 0, 0)
    flag = b"\0" if version >= 5 else b""
    times = struct.pack("<I", 2) + flag + struct.pack("<2f", 0, 1)
    frame = struct.pack("<I", 2) + flag + TWO_RECORDS
    return head + times + frame + frame


@pytest.mark.parametrize("version", [3, 4, 5])
def test_hand_laid_bytes(version):
    assert rtmschema.dumps(TWO, format="BMTR", version=version) == _hand_file(version)


def test_hand_laid_bytes_read_back_to_the_matrices():
    back = rtmschema.loads(_hand_file(5))
    assert np.abs(back.transforms - TWO.transforms).max() < 2e-4  # 1/16384 of a unit quaternion


def test_keystones_from_properties():
    anim = replace(TWO, properties=(rtmschema.Property(0.5, "StepSound", "x"),))
    keystones = struct.pack("<II", 0, 1) + struct.pack("<i", -1) + b"StepSound\0" + struct.pack("<f", 0.5) + b"x\0"
    assert rtmschema.dumps(anim, format="BMTR", version=4) == _hand_file(4, keystones)
    with pytest.raises(EncodeError, match="version 3 holds no keystones") as err:
        rtmschema.dumps(anim, format="BMTR", version=3)
    assert err.value.parts == ("properties",)


def test_bone_names_are_written_in_lower_case():
    anim = replace(TWO, bones=("Pelvis", "Spine"))
    assert rtmschema.dumps(anim, format="BMTR") == _hand_file(5)


# --- compression rules ----------------------------------------------------------------------


def _rest(n_bones: int, n_frames: int = 2, names=None) -> Animation:
    poses = np.tile(_pose(np.eye(3), (0, 0, 0)), (n_frames, n_bones, 1, 1))
    return Animation(tuple(names or (f"b{i}" for i in range(n_bones))),
                     np.linspace(0, 1, n_frames, dtype=np.float32), poses)


def _frame_arrays(data: bytes, version: int, names: list[str]):
    """(kind, raw records) of the two identical frames of a :func:`_rest` file, walked by hand."""
    at = 4 + 4 + 1 + 12 + 4 * 4 + sum(len(n) + 1 for n in names) + (8 if version >= 4 else 0)
    prefix = 4 + (version >= 5)
    assert struct.unpack_from("<I", data, at) == (2,)
    at += prefix + 8  # two raw times
    frames = data[at:]
    one = frames[:len(frames) // 2]
    assert frames == one + one and struct.unpack_from("<I", one) == (len(names),)
    body = one[prefix:]
    if (version >= 5 and one[4] == 2) or (version < 5 and len(names) * RECORD.itemsize >= 1024):
        return [("lzo", lzokay.decompress(body, len(names) * RECORD.itemsize))] * 2
    assert version < 5 or one[4] == 0
    return [("raw", body)] * 2


@pytest.mark.parametrize(("version", "n_bones", "expect"), [
    (5, 37, "lzo"),  # 518 bytes of rest poses: compressible, and at least 512
    (5, 36, "raw"),  # 504 bytes: below the v5 minimum, though LZO1X would halve it
    (4, 74, "lzo"),  # 1036 bytes: the 1024-byte rule
    (4, 73, "raw"),  # 1022 bytes
    (3, 74, "lzo"),
])  # fmt: skip
def test_compression_rule(version, n_bones, expect):
    anim = _rest(n_bones)
    data = rtmschema.dumps(anim, format="BMTR", version=version)
    arrays = _frame_arrays(data, version, list(anim.bones))
    rest = np.zeros(n_bones, RECORD)
    rest["q"][:, 3] = S
    assert [kind for kind, _ in arrays] == [expect, expect]
    assert all(raw == rest.tobytes() for _, raw in arrays)


def test_v5_leaves_incompressible_frames_raw():
    rng = np.random.default_rng(3)
    q = rng.standard_normal((2, 60, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = np.moveaxis(q, -1, 0)  # a rotation from random quaternions: nothing repeats
    rot = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1).reshape(2, 60, 3, 3)
    poses = np.concatenate([rot, rng.uniform(-1, 1, (2, 60, 1, 3))], axis=2).astype(np.float32)
    anim = Animation(tuple(f"b{i}" for i in range(60)), np.array([0, 1], np.float32), poses)
    anim = replace(anim, transforms=np.stack([poses[0], poses[0]]))  # two identical frames
    arrays = _frame_arrays(rtmschema.dumps(anim, format="BMTR"), 5, list(anim.bones))
    assert [kind for kind, _ in arrays] == ["raw", "raw"]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.binary(min_size=1, max_size=8), min_size=64, max_size=160), st.randoms())
def test_may_pay_never_rules_out_an_array_lzo1x_would_shrink(pieces, rnd):
    # rows of 600 bytes with some repetition, as records have
    row = b"".join(rnd.choice(pieces) for _ in range(600))[:600].ljust(600, b"\1")
    if not _may_pay(np.frombuffer(row, np.uint8)[None])[0]:
        assert 25 * len(lzokay.compress(row)) >= 24 * len(row)


@needs_bmtr
def test_may_pay_on_the_corpus_arrays():
    for path in BMTR:
        _, recs = _parsed(path.read_bytes())
        rows = recs.view(np.uint8).reshape(len(recs), -1)
        pays = _may_pay(rows)
        for row, pay in zip(rows, pays):
            if not pay:
                assert 25 * len(lzokay.compress(row.tobytes())) >= 24 * len(row)


# --- Binarize's own output and the real files -----------------------------------------------


@needs_bmtr
def test_binarizes_the_plain_twin_to_binarizes_bytes():
    """armaio's plain animation.rtm and animation_bmtr.rtm, the game's Binarize output of it."""
    plain = rtmschema.load(PLAIN_TWIN)
    assert rtmschema.dumps(plain, format="BMTR", skeleton=ORACLE_SKELETON) == SMALL.read_bytes()


@needs_bmtr
@pytest.mark.parametrize("path", BMTR, ids=[p.name for p in BMTR])
def test_loaded_file_dumps_back_byte_for_byte(path):
    data = path.read_bytes()
    anim = rtmschema.loads(data)
    # read-only, as plain files decode: the writer compares them with what the file held
    assert not (anim.transforms.flags.writeable or anim.times.flags.writeable)
    assert rtmschema.dumps(anim, format="BMTR") == data
    # the call check --fix makes to keep a file in its format
    assert rtmschema.dumps(anim, format=anim.format, version=anim.version, skeleton=None) == data
    assert rtmschema.dumps(anim, format=anim.format, version=anim.version, skeleton=MAN) == data


#: Records whose rotation part does not fix w: a stored quaternion off unit
#: length with |x y z| < 0.05 (its matrix is, within float32, that of the unit
#: quaternion with the same x y z).
UNRECOVERABLE = {LZO.name: 495}


@needs_bmtr
@pytest.mark.parametrize("path", BMTR, ids=[p.name for p in BMTR])
def test_rebuilt_from_matrices_binarises_to_the_same_records(path):
    data = path.read_bytes()
    anim = rtmschema.loads(data)
    fresh = _fresh(anim)
    assert fresh.bmtr is None
    ours = rtmschema.dumps(fresh, format="BMTR", version=anim.version)
    theirs_tree, theirs = _parsed(data)
    ours_tree, mine = _parsed(ours)
    q0, q1 = theirs["q"].astype(int), mine["q"].astype(int)
    units = np.minimum(np.abs(q1 - q0).max(-1), np.abs(q1 + q0).max(-1))  # sign aside
    length = np.linalg.norm(q0, axis=-1) / S
    small = np.linalg.norm(q0[..., :3], axis=-1) / S < 0.05
    off = units > 1
    assert off.sum() == UNRECOVERABLE.get(path.name, 0)
    assert (small & (np.abs(length - 1) > 1e-4))[off].all()
    xyz = np.minimum(np.abs(q1 - q0)[..., :3].max(-1), np.abs(q1 + q0)[..., :3].max(-1))
    assert xyz[off].max(initial=0) <= 1
    assert (np.abs(np.linalg.norm(q1, axis=-1) / S - 1) < 1e-4)[off].all()  # ours: unit length
    h0, h1 = theirs["t"].astype(np.float64), mine["t"].astype(np.float64)
    step = np.spacing(np.maximum(np.abs(theirs["t"]), np.abs(mine["t"]))).astype(np.float64)
    assert (np.abs(h1 - h0) <= step).all()  # within one half-float step
    for key in ("Version", "Always1", "nFrames", "Generally0", "nBones", "NoOfBones", "BoneNames",
                "Keystones"):
        assert ours_tree[key] == theirs_tree[key], key
    assert ours_tree.FrameTimes.Data == theirs_tree.FrameTimes.Data
    # no BMTR finding on what we wrote but the skeleton's (bones OFP2_ManSkeleton lacks)
    found = [(d.code, d.path) for d in rtmschema.check(ours, select="RTM6")]
    assert found == [(d.code, d.path) for d in rtmschema.check(data, select="RTM605")]
    assert (ours_tree.Displacement.x, ours_tree.Displacement.y, ours_tree.Displacement.z) == \
        (theirs_tree.Displacement.x, theirs_tree.Displacement.y, theirs_tree.Displacement.z)


@needs_bmtr
@pytest.mark.parametrize("path", [p for p in BMTR if p.read_bytes()[4] == 5], ids=lambda p: p.name)
def test_armaio_reads_our_v5_files_to_the_same_matrices(path, tmp_path):
    armaio_rtm = pytest.importorskip("armaio.rtm")
    anim = rtmschema.load(path)
    ours = tmp_path / "ours.rtm"
    ours.write_bytes(rtmschema.dumps(_fresh(anim), format="BMTR"))
    skeleton = armaio_rtm.OFP2_MANSKELETON_LOWERCASE

    def matrices(p):
        frames = armaio_rtm.read_rtm_file(str(p), skeleton).frames
        return np.array([[np.array(f.transforms[b])[:, :3] for b in anim.bones] for f in frames])

    assert np.abs(matrices(ours) - matrices(path)).max() < 5e-5


MAN_PLAIN = [p for p in PLAIN if all(b in MAN for b in rtmschema.load(p).bones)] if PLAIN else []


@pytest.mark.skipif(not MAN_PLAIN, reason=f"no plain corpus of the man skeleton at {CORPUS}")
@pytest.mark.parametrize("path", MAN_PLAIN, ids=[p.name for p in MAN_PLAIN])
def test_plain_man_animations_round_trip_within_the_quantisation(path):
    anim = rtmschema.load(path)
    back = rtmschema.loads(rtmschema.dumps(anim, format="BMTR"))
    assert (back.format, back.version) == ("BMTR", 5)
    assert list(back.bones) == [b.lower() for b in anim.bones]
    assert back.times.tobytes() == anim.times.tobytes()
    # exporters' matrices carry up to 1.4% of skew and scale, which a quaternion cannot hold:
    # what comes back is their nearest rotation, within 16-bit quaternions and half floats
    want = nearest_rotations(anim.transforms[..., :3, :])
    chord = np.linalg.norm(back.transforms[..., :3, :] - want, axis=(-2, -1)) / (2 * np.sqrt(2))
    assert np.degrees(2 * np.arcsin(chord)).max() < 0.05
    assert np.linalg.norm(back.transforms[..., 3, :] - anim.transforms[..., 3, :], axis=-1).max() < 2e-3


# --- edits, refusals ------------------------------------------------------------------------


@needs_bmtr
def test_an_edit_rewrites_only_what_it_touched():
    data = LZO.read_bytes()
    anim = rtmschema.loads(data)
    transforms = anim.transforms.copy()
    transforms[10, 5, 3] += np.float32(0.01)  # move one bone in one frame
    out = rtmschema.dumps(replace(anim, transforms=transforms), format="BMTR")
    _, theirs = _parsed(data)
    _, mine = _parsed(out)
    same = (theirs == mine).all(-1)
    assert same[:10].all() and same[11:].all() and not same[10].all()
    # every frame but the 10th is its stored bytes (the LZO1X streams too)
    tail = rtmschema.dumps(anim, format="BMTR")
    assert tail == data and len(out) - len(data) < 60
    back = rtmschema.loads(out)
    assert np.abs(back.transforms[10, 5, 3] - transforms[10, 5, 3]).max() < 2e-3


def test_a_skewed_matrix_is_refused_naming_frame_and_bone():
    transforms = TWO.transforms.copy()
    transforms[1, 1, 1] = (0.5, 0.8, 0)  # spine's Y axis leans into X
    anim = replace(TWO, transforms=transforms)
    with pytest.raises(EncodeError, match="bone 'spine' is no rotation .*RTM302.*--orthonormalize") as err:
        rtmschema.dumps(anim, format="BMTR")
    assert err.value.parts == ("frames", 1, "components", 1, "transform")
    fixed = rtmschema.loads(rtmschema.dumps(anim, format="BMTR", orthonormalize=True))
    nearest = nearest_rotations(transforms[1, 1, :3])
    assert np.abs(fixed.transforms[1, 1, :3] - nearest).max() < 2e-4
    assert np.abs(fixed.transforms[0] - TWO.transforms[0]).max() < 2e-4  # the rest as before


def test_a_mirror_and_nan_are_refused():
    mirrored = TWO.transforms.copy()
    mirrored[0, 0, 0] *= -1
    with pytest.raises(EncodeError, match="bone 'pelvis' is no rotation .*RTM304") as err:
        rtmschema.dumps(replace(TWO, transforms=mirrored), format="BMTR")
    assert err.value.parts == ("frames", 0, "components", 0, "transform")
    nan = TWO.transforms.copy()
    nan[1, 0, 3, 2] = np.nan
    for ortho in (False, True):
        with pytest.raises(EncodeError, match="RTM301"):
            rtmschema.dumps(replace(TWO, transforms=nan), format="BMTR", orthonormalize=ortho)


def test_a_translation_beyond_half_float_range_is_refused():
    far = TWO.transforms.copy()
    far[:, 1, 3] = (0, 70000, 0)
    with pytest.raises(EncodeError, match=r"bone 'spine': translation .* = 69998 m .*at most 65504") as err:
        rtmschema.dumps(replace(TWO, transforms=far), format="BMTR")
    assert err.value.parts == ("frames", 0, "components", 1, "transform")


def test_bad_arguments():
    with pytest.raises(EncodeError, match=r"BMTR version 6 cannot be written \(the versions are 3, 4, 5\)") as err:
        rtmschema.dumps(TWO, format="BMTR", version=6)
    assert err.value.parts == ("version",)
    for odd in (5.0, "5", True, np.float64(4)):
        with pytest.raises(EncodeError, match=rf"BMTR version {re.escape(repr(odd))} cannot be written"):
            rtmschema.dumps(TWO, format="BMTR", version=odd)
    assert rtmschema.loads(rtmschema.dumps(TWO, format="BMTR", version=np.int64(4))).version == 4
    with pytest.raises(ValueError, match="format 'bmtr'"):
        rtmschema.dumps(TWO, format="bmtr")
    with pytest.raises(ValueError, match="no version"):
        rtmschema.dumps(TWO, version=5)
    with pytest.raises(EncodeError, match="not ASCII"):
        rtmschema.dumps(replace(TWO, bones=("pelvis", "spïne")), format="BMTR")
    assert rtmschema.dumps(TWO, format=TWO.format, version=TWO.version) == rtmschema.dumps(TWO)


def test_precision():
    cost = precision(TWO, rtmschema.dumps(TWO, format="BMTR"))
    assert cost.bones == TWO.bones
    # 11585 / 16384 is cos 45° to 1.5e-5 (pelvis about 3e-3 degrees off); spine's exact
    # half floats, turned by that pelvis, land 3.3 m x 5.8e-5 rad away
    assert cost.rotation_degrees.max() < 0.005 and cost.rotation_degrees[0] > 0.003
    assert cost.translation_metres[0] == 0 and 1e-4 < cost.translation_metres[1] < 3e-4
    assert cost.skew_degrees.max() < 1e-5  # rigid matrices


def test_precision_tells_skew_from_quantisation():
    scaled = TWO.transforms.copy()
    scaled[:, 1, :3] = np.diag([1.01, 1, 1])  # X 1% long: ||A - I|| = 0.01, a chord of 0.405 degrees
    anim = replace(TWO, transforms=scaled)
    cost = precision(anim, rtmschema.dumps(anim, format="BMTR"))
    assert abs(cost.skew_degrees[1] - 0.405) < 0.001 and cost.skew_degrees[0] < 1e-5
    assert cost.rotation_degrees.max() < 0.005


def test_dump_to_a_file(tmp_path):
    target = tmp_path / "two.rtm"
    rtmschema.dump(TWO, target, format="BMTR", version=4)
    assert target.read_bytes() == _hand_file(4)


# --- the command line -----------------------------------------------------------------------


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "rtmschema", *map(str, args)], capture_output=True,
                          text=True, env=env, timeout=120)


@needs_bmtr
def test_cli_binarize_with_report(tmp_path):
    cfg = tmp_path / "model.cfg"
    cfg.write_text('class CfgSkeletons { class Oracle { skeletonBones[] = {"pelvis", "", "torso", '
                   '"pelvis", "rightarm", "torso", "leftarm", "torso"}; }; };')  # fmt: skip
    out = tmp_path / "out.rtm"
    run = _cli("binarize", PLAIN_TWIN, "-o", out, "--skeleton", f"{cfg}:Oracle", "--report")
    assert run.returncode == 0, run.stderr
    assert out.read_bytes() == SMALL.read_bytes()
    lines = run.stdout.splitlines()
    assert lines[0] == f"{out}: BMTR v5, 2 frames x 4 bones; 247 bytes (plain RTM: 849 bytes, 29% of it)"
    assert lines[1].split() == ["bone", "rotation", "(deg)", "translation", "(m)", "skew", "dropped", "(deg)"]
    rows = {line.split()[0]: tuple(map(float, line.split()[1:])) for line in lines[2:]}
    assert set(rows) == {"Pelvis", "Torso", "RightArm", "LeftArm"}
    assert all(0 <= deg < 0.01 and 0 <= m < 1e-3 and skew < 1e-3 for deg, m, skew in rows.values())
    assert rows["Pelvis"] == (0, 0, 0)  # at rest: nothing to lose
    # the binarised twin through its text form and back, with its skeleton: Binarize's bytes again
    text, built = tmp_path / "twin.yaml", tmp_path / "built.rtm"
    assert _cli("dump", SMALL, "-o", text, "--skeleton", f"{cfg}:Oracle").returncode == 0
    run = _cli("build", text, "-o", built, "--skeleton", f"{cfg}:Oracle")
    assert run.returncode == 0, run.stderr
    assert built.read_bytes() == SMALL.read_bytes()


def test_cli_binarize_refuses_and_keeps_the_old_output(tmp_path):
    skewed = TWO.transforms.copy()
    skewed[1, 1, 1] = (0.5, 0.8, 0)
    src = tmp_path / "skewed.rtm"
    rtmschema.dump(replace(TWO, transforms=skewed), src)
    out = tmp_path / "out.rtm"
    out.write_bytes(b"old")
    run = _cli("binarize", src, "-o", out, "--version", "4")
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "frames[1].components[1].transform: bone 'spine' is no rotation" in run.stderr
    assert out.read_bytes() == b"old"
    run = _cli("binarize", src, "-o", out, "--version", "4", "--orthonormalize")
    assert run.returncode == 0 and out.read_bytes()[:8] == b"BMTR\4\0\0\0"
    before = src.read_bytes()
    run = _cli("binarize", src, "-o", src)
    assert run.returncode == 2 and "is an input; refusing" in run.stderr and src.read_bytes() == before


@needs_bmtr
def test_cli_convert_and_build_keep_a_bmtr_file_bmtr(tmp_path):
    out = tmp_path / "same.rtm"
    assert _cli("convert", V3, "-o", out, "--format", "BMTR").returncode == 0
    assert out.read_bytes() == V3.read_bytes()
    text = tmp_path / "v3.yaml"
    assert _cli("dump", V3, "-o", text).returncode == 0
    built = tmp_path / "built.rtm"
    run = _cli("build", text, "-o", built)
    assert run.returncode == 0, run.stderr
    assert built.read_bytes()[:8] == b"BMTR\3\0\0\0"
    again = rtmschema.load(built)
    assert np.abs(again.transforms - rtmschema.load(V3).transforms).max() < 2e-3
    run = _cli("convert", V3, "-o", out, "--version", "4")
    assert run.returncode == 2 and "--version is for --format BMTR" in run.stderr


def test_bmtr_md_has_the_writing_side_with_the_writers_numbers():
    from rtmschema.bmtr import writer
    from rtmschema.schema.docs import generate

    text = generate()["bmtr.md"]
    writing = text[text.index("\n## Writing\n"):]
    for title in ("The quaternion and its signs", "The compression rule per version", "What precision is lost"):
        assert f"\n### {title}\n" in writing
    assert f"at least {writer.V5_MIN_SIZE} bytes and the stream is below 96% of it" in writing
    assert "{" not in writing  # every placeholder filled


def test_a_scaled_rotation_is_written_as_the_rotation():
    # 1% larger axes (within RTM303's 2%): a quaternion cannot hold the scale, so the
    # rotation itself is written: 30° about Y is (0, sin 15°, 0, cos 15°)
    scaled = replace(TWO, bones=("b0", "b1"), transforms=np.array(
        [[_pose(1.01 * _rotation_y(30), (0, 0, 0)), _pose(np.eye(3), (0, 0, 0))]] * 2))
    _, recs = _parsed(rtmschema.dumps(scaled, format="BMTR"))
    assert recs["q"][0, 0].tolist() == [0, round(S * np.sin(np.radians(15))), 0, round(S * np.cos(np.radians(15)))]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0, 0.006))  # within RTM302/303
def test_skewed_matrices_get_their_nearest_rotations_quaternion(seed, skew):
    rng = np.random.default_rng(seed)
    q = rng.standard_normal((40, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q.T
    rot = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
                    2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                    2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)], -1).reshape(40, 3, 3)
    noisy = rot @ (np.eye(3) + rng.uniform(-skew, skew, (40, 3, 3)))
    poses = np.concatenate([noisy, np.zeros((40, 1, 3))], axis=1)[None].astype(np.float32)
    anim = Animation(tuple(f"b{i}" for i in range(40)), np.array([0], np.float32), poses)
    back = rtmschema.loads(rtmschema.dumps(anim, format="BMTR"))
    nearest = nearest_rotations(poses[0, :, :3])
    assert np.abs(back.transforms[0, :, :3] - nearest).max() < 2.5e-4  # 16-bit components


def test_a_missing_parent_is_skipped_and_an_unknown_bone_is_a_root():
    # spine1's parent spine is not in the file: spine1 is written relative to pelvis, as
    # spine was in TWO; tail is no bone of the skeleton: its pose is its absolute matrix
    # (identity at (0, 1, 0): stored (0, 0, 0, 1) and (-0, 1, -0), written +0)
    expected = _hand_file(5).replace(b"pelvis\0spine\0", b"pelvis\0spine1\0")
    assert rtmschema.dumps(replace(TWO, bones=("pelvis", "spine1")), format="BMTR") == expected
    tail = struct.pack("<4h3e", 0, 0, 0, S, 0, 1, 0)
    out = rtmschema.dumps(replace(TWO, bones=("pelvis", "tail")), format="BMTR")
    assert out.endswith(TWO_RECORDS[:14] + tail) and out.count(tail) == 2


def test_a_nul_in_a_property_is_refused_not_written_unreadable():
    """A plain file's counted strings may hold a NUL; BMTR's end at one: the file
    written would read its name short and every field after it shifted."""
    for prop, field in ((Property(0.5, "Step\0Sound", ""), "name"), (Property(0.5, "a", "b\0"), "value")):
        anim = replace(TWO, properties=(prop,))
        assert rtmschema.loads(rtmschema.dumps(anim)).properties == (prop,)  # plain holds it
        with pytest.raises(EncodeError, match="holds a NUL") as err:
            rtmschema.dumps(anim, format="BMTR")
        assert err.value.parts == ("properties", 0, field)
