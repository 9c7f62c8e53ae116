"""BMTR through the public API: load/loads/decode/dumps, the reader's tolerance,
the BMTR writer, `rtmschema convert`, and bad input."""

from __future__ import annotations

import struct

from armaio import rtm as armaio_rtm  # the independent reader (make test installs it: .[test,peers])
import numpy as np
import pytest
from conftest import BMTR, CORPUS
from hypothesis import given, settings
from hypothesis import strategies as st
from test_bmtr import COUNTS, LZO, MAN, ORACLE_SKELETON, SMALL, V3, needs_bmtr

import rtmschema
from rtmschema.bmtr.reader import Keystone
from rtmschema.bmtr.writer import build_bmtr, rest_pose
from rtmschema.cli import main
from rtmschema.errors import CorruptError, DecodeError, EncodeError, RtmError, TrailingBytesError, TruncatedError
from rtmschema.skeleton import SkeletonError

PLAIN_TWIN = CORPUS / "MrClock8163__armaio__animation.rtm"


def _file(bones=("pelvis", "spine", "spine1"), n_frames=3, **kw) -> bytes:
    q, t = rest_pose(n_frames, len(bones))
    t[:, 1] = (0.1, 0.2, 0.3)
    return build_bmtr(list(bones), np.linspace(0, 1, n_frames), q, t, **kw)


# --- the corpus ---------------------------------------------------------------


@needs_bmtr
def test_oracle_pair_through_load():
    plain = rtmschema.load(PLAIN_TWIN)
    binarised = rtmschema.load(SMALL, skeleton=ORACLE_SKELETON)
    assert (binarised.format, binarised.version, plain.format) == ("BMTR", 5, "RTM_0101")
    assert [b.lower() for b in plain.bones] == list(binarised.bones)
    assert np.abs(binarised.transforms - plain.transforms).max() < 1e-3
    assert binarised.times.tolist() == plain.times.tolist()
    assert binarised.properties == plain.properties and len(plain.properties) == 2
    assert np.array_equal(binarised.displacement, plain.displacement)


@needs_bmtr
@pytest.mark.parametrize("path", BMTR, ids=[p.name for p in BMTR])
def test_every_corpus_file_loads_and_converts_to_plain(path):
    anim = rtmschema.load(path)
    version, frames, bones = COUNTS[path.name]
    assert (anim.format, anim.version, anim.n_frames, anim.n_bones) == ("BMTR", version, frames, bones)
    assert anim.transforms.dtype == np.float32 and np.isfinite(anim.transforms).all()
    plain = rtmschema.dumps(anim)
    assert plain[:8] in (b"RTM_0101", b"RTM_MDAT")
    again = rtmschema.loads(plain)
    assert again == anim and again.format == "RTM_0101" and again.version is None
    decoded = rtmschema.decode(path.read_bytes())
    assert decoded.error is None and decoded.animation == anim and decoded.bmtr.data.version == version


@needs_bmtr
@pytest.mark.parametrize("path", [p for p in BMTR if COUNTS[p.name][0] == 5], ids=lambda p: p.name)
def test_load_agrees_with_armaio(path):
    theirs = armaio_rtm.read_rtm_file(str(path), armaio_rtm.OFP2_MANSKELETON_LOWERCASE)
    ours = rtmschema.load(path)
    expected = np.array([[np.array(f.transforms[b])[:, :3] for b in ours.bones] for f in theirs.frames])
    assert np.abs(ours.transforms - expected).max() < 1e-3


@needs_bmtr
def test_skeleton_argument_forms():
    data = LZO.read_bytes()
    default = rtmschema.loads(data)
    assert rtmschema.loads(data, "ofp2_manskeleton") == default
    assert rtmschema.loads(data, MAN) == default
    assert rtmschema.load(LZO, rtmschema.Skeleton.resolve("OFP2_ManSkeleton")) == default
    flat = rtmschema.loads(data, rtmschema.Skeleton("flat", [(b, None) for b in default.bones]))
    assert flat != default  # the hierarchy matters
    with pytest.raises(SkeletonError):
        rtmschema.loads(data, "no_such_skeleton")
    # plain files need no skeleton: it is not even resolved
    assert rtmschema.loads(PLAIN_TWIN.read_bytes(), "no_such_skeleton") == rtmschema.load(PLAIN_TWIN)


def test_bones_match_the_skeleton_ignoring_case():
    lower, upper = _file(), _file(("PELVIS", "Spine", "SPINE1"))
    a, b = rtmschema.loads(lower), rtmschema.loads(upper)
    assert b.bones == ("PELVIS", "Spine", "SPINE1")
    assert np.array_equal(a.transforms, b.transforms)
    # spine1 hangs on spine: its absolute translation includes spine's
    assert np.allclose(a.transforms[0, 2, 3], a.transforms[0, 1, 3], atol=1e-3)
    assert rtmschema.decode(upper).bmtr.unknown_bones == ()


def test_a_bone_the_skeleton_lacks_is_a_root():
    decoded = rtmschema.decode(_file(("pelvis", "tail", "spine")))
    assert decoded.error is None and decoded.bmtr.unknown_bones == (1,)
    assert np.allclose(decoded.animation.transforms[0, 1, 3], (-0.1, 0.2, -0.3), atol=1e-3)


# --- what loads accepts, what only decode reads ----------------------------------


def test_bone_counts_that_disagree_are_accepted():
    anim = rtmschema.loads(_file(n_bones=7))
    assert anim.n_bones == 3
    assert rtmschema.decode(_file(n_bones=7)).bmtr.data.n_bones == 7


def test_a_time_count_other_than_nframes():
    data = _file(n_frames=4, n_times=3)
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data)
    assert info.value.path == "times.nElements" and data[info.value.offset] == 3
    decoded = rtmschema.decode(data)
    assert decoded.error is None and decoded.animation.n_frames == 3
    assert decoded.bmtr.data.header_frames == 4


def test_a_frame_of_another_bone_count():
    data = _file(n_frames=4, frame_bones={2: 2})
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data)
    assert info.value.path == "frames[2].nElements"
    assert info.value.offset == rtmschema.decode(data).offset_of(("frames", 2, "nElements"))
    decoded = rtmschema.decode(data)
    assert decoded.error is None and decoded.animation.n_frames == 2
    assert decoded.bmtr.data.frame_bones == (3, 3, 2, 3)


def test_trailing_bytes():
    data = _file() + b"\0\0"
    with pytest.raises(TrailingBytesError) as info:
        rtmschema.loads(data)
    assert info.value.offset == len(data) - 2 and info.value.path == "frames[3]"
    decoded = rtmschema.decode(data)
    assert isinstance(decoded.error, TrailingBytesError) and decoded.animation.n_frames == 3
    assert decoded.bmtr.data.trailing == 2 and decoded.offset_of(("frames", 3)) == len(data) - 2


def test_names_longer_than_plain_holds():
    data = _file(("pelvis", "x" * 40, "spine"), keystones=[Keystone(-1, "n" * 300, 0.5, "")])
    with pytest.raises(CorruptError) as info:
        rtmschema.loads(data)
    assert info.value.path == "bones[1]"
    decoded = rtmschema.decode(data)
    assert decoded.error.path == "bones[1]" and decoded.animation.bones[1] == "x" * 32
    assert decoded.animation.properties[0].name == "n" * 255


def test_a_truncated_file_keeps_the_frames_before_the_cut():
    data = _file(n_frames=5)
    decoded = rtmschema.decode(data)
    cut = decoded.offset_of(("frames", 3)) + 3
    partial = rtmschema.decode(data[:cut])
    assert isinstance(partial.error, TruncatedError) and partial.error.path.startswith("frames[3]")
    assert partial.animation.n_frames == 3
    assert np.array_equal(partial.animation.transforms, decoded.animation.transforms[:3])
    header_cut = rtmschema.decode(data[:30])  # 5 frames cannot fit in what is left
    assert header_cut.animation.n_frames == 0 and header_cut.error.path == "header.nFrames"
    assert header_cut.bmtr.data.version == 5 and header_cut.bmtr.data.bones == ()


def test_offsets_of_bmtr_paths():
    data = _file(version=5)
    decoded = rtmschema.decode(data)
    at = decoded.offset_of(("frames", 1, "components", 2, "quaternion"))
    assert struct.unpack_from("<4h", data, at) == (0, 0, 0, 16384)
    at = decoded.offset_of(("frames", 0, "components", 1, "translation"))
    assert np.frombuffer(data, "<f2", 3, at).tolist() == pytest.approx([0.1, 0.2, 0.3], abs=1e-3)
    assert decoded.offset_of(("times", "nElements")) == decoded.bmtr.data.times_span.offset
    assert data[decoded.offset_of(("bones", 1)) :].startswith(b"spine\0")
    assert decoded.offset_of(("header", "nBones")) == 29


# --- the writer -------------------------------------------------------------------


@pytest.mark.parametrize("version", [3, 4, 5])
@pytest.mark.parametrize("compress", [False, True])
def test_writer_round_trip(version, compress):
    rng = np.random.default_rng(version)
    q = rng.normal(size=(4, 80, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    t = rng.uniform(-1, 1, (4, 80, 3))
    data = build_bmtr([f"b{i}" for i in range(80)], [0, 0.25, 0.5, 1], q, t, version=version,
                      compress=compress, keystones=[Keystone(0, "StepSound", 0.5, "")],
                      displacement=(0, 0, -1.5))  # fmt: skip
    rtmschema.loads(data)  # a whole good file
    bmtr = rtmschema.decode(data).bmtr.data
    assert bmtr.version == version and bmtr.n_frames == 4
    # 80 bones x 14 bytes >= 1024: v3/v4 compress by size; v5 as told
    assert all(s.compressed == (compress or version < 5) for s in bmtr.frame_spans)
    assert np.abs(bmtr.quaternions - q).max() < 1e-4
    assert np.abs(bmtr.translations - t).max() < 1e-3
    assert bmtr.keystones == ((Keystone(0, "StepSound", 0.5, ""),) if version >= 4 else ())
    assert bmtr.displacement.tolist() == [0, 0, -1.5]


def test_writer_refuses_an_unknown_version():
    with pytest.raises(EncodeError, match="BMTR version 6 cannot be written") as err:
        _file(version=6)
    assert err.value.parts == ("version",)


# --- convert ------------------------------------------------------------------------


@needs_bmtr
@pytest.mark.parametrize("path", [SMALL, V3, PLAIN_TWIN], ids=["v5", "v3", "plain"])
def test_convert_writes_plain_rtm_that_loads_equal(tmp_path, path):
    out = tmp_path / "out.rtm"
    assert main(["convert", str(path), "-o", str(out)]) == 0
    assert out.read_bytes()[:8] in (b"RTM_0101", b"RTM_MDAT")
    assert rtmschema.load(out) == rtmschema.load(path)


@needs_bmtr
def test_convert_with_a_skeleton(tmp_path):
    out = tmp_path / "out.rtm"
    assert main(["convert", str(SMALL), "-o", str(out), "--skeleton", "OFP2_ManSkeleton"]) == 0
    assert rtmschema.load(out) == rtmschema.load(SMALL)
    cfg = tmp_path / "model.cfg"
    cfg.write_text('class CfgSkeletons { class Oracle { skeletonBones[] = {"pelvis", "", "torso", '
                   '"pelvis", "rightarm", "torso", "leftarm", "torso"}; }; };')  # fmt: skip
    assert main(["convert", str(SMALL), "-o", str(out), "--skeleton", f"{cfg}:Oracle"]) == 0
    plain = rtmschema.load(PLAIN_TWIN)
    assert np.abs(rtmschema.load(out).transforms - plain.transforms).max() < 1e-3


def test_convert_errors_are_one_line_and_leave_the_output(tmp_path, capsys):
    bad = tmp_path / "bad.rtm"
    bad.write_bytes(_file()[:-3])
    out = tmp_path / "out.rtm"
    out.write_bytes(b"old")
    assert main(["convert", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "frames[2]" in err
    assert out.read_bytes() == b"old"
    assert main(["convert", str(tmp_path / "none.rtm"), "-o", str(out)]) == 2
    assert main(["convert", str(bad), "-o", str(out), "--skeleton", "nope"]) == 2
    assert out.read_bytes() == b"old" and sorted(p.name for p in tmp_path.iterdir()) == ["bad.rtm", "out.rtm"]


# --- bad input ----------------------------------------------------------------------


def _mutants(data: bytes, draw) -> bytes:
    buf = bytearray(data)
    for _ in range(draw(st.integers(1, 8), label="mutations")):
        at = draw(st.integers(0, len(buf) - 1))
        buf[at] = draw(st.integers(0, 255))
    if draw(st.booleans(), label="cut"):
        del buf[draw(st.integers(0, len(buf))) :]
    return bytes(buf)


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_mutated_files_through_loads_raise_only_rtm_error(data):
    sources = [_file(version=v, compress=c) for v in (3, 4, 5) for c in (False, True)]
    if BMTR:
        sources += [SMALL.read_bytes(), V3.read_bytes()]
    mutant = _mutants(data.draw(st.sampled_from(sources), label="file"), data.draw)
    decoded = rtmschema.decode(mutant)  # never raises
    assert decoded.animation.n_frames <= 5
    try:
        rtmschema.loads(mutant)
    except RtmError:
        pass


@pytest.mark.parametrize("field", ["nFrames", "NoOfBones", "nKeystones", "times", "frames[0]"])
def test_lying_counts_through_loads(field):
    data = bytearray(_file(version=5, keystones=[Keystone(0, "a", 0.5, "")], compress=True))
    offsets = {"nFrames": 0x15, "NoOfBones": 0x21}
    decoded = rtmschema.decode(bytes(data))
    at = offsets.get(field) or {
        "nKeystones": decoded.offset_of(("header", "nKeystones")),
        "times": decoded.offset_of(("times", "nElements")),
        "frames[0]": decoded.offset_of(("frames", 0, "nElements")),
    }[field]
    for lie in (2**32 - 1, 2**31, 100_000):
        struct.pack_into("<I", data, at, lie)
        with pytest.raises(RtmError):
            rtmschema.loads(bytes(data))
        assert rtmschema.decode(bytes(data)).error is not None


def test_broken_lzo_through_loads():
    data = bytearray(_file(version=5, compress=True))
    span = rtmschema.decode(bytes(data)).bmtr.data.frame_spans[1]
    data[span.data_offset : span.data_offset + 3] = b"\x11\x00\x00"  # ends at once: 0 bytes
    with pytest.raises(CorruptError) as info:
        rtmschema.loads(bytes(data))
    assert info.value.path == "frames[1].data" and info.value.offset == span.data_offset
    decoded = rtmschema.decode(bytes(data))
    assert decoded.error.path == "frames[1].data" and decoded.animation.n_frames == 1
