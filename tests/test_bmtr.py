"""The BMTR reader: corpus files, the plain/binarised oracle pair, armaio, bad input."""

from __future__ import annotations

import struct

import lzokay
from armaio import rtm as armaio_rtm  # the independent reader (make test installs it: .[test,peers])
import numpy as np
import pytest
from conftest import BMTR, CORPUS, best_time, reference_time
from hypothesis import given, settings
from hypothesis import strategies as st

import rtmschema
from rtmschema import grammar
from rtmschema.bmtr import lzo, reader
from rtmschema.bmtr.reader import (TRANSFORM_DTYPE, BmtrData, animation_parents,
                                   quaternion_rotations, to_matrices)
from rtmschema.errors import DecodeError, SignatureError, TrailingBytesError, TruncatedError
from rtmschema.skeleton import Skeleton

needs_bmtr = pytest.mark.skipif(not BMTR, reason=f"no BMTR corpus at {CORPUS}")

# (version, frames, bones) per corpus file, from the headers (armaio agrees on the v5 ones).
COUNTS = {
    "KoffeinFlummi__AGM__agm_dancing.rtm": (3, 2, 128),
    "MrClock8163__armaio__animation_bmtr.rtm": (5, 2, 4),
    "MrClock8163__armaio__animation_bmtr_lzo.rtm": (5, 165, 66),
    "SOCOMD__MODS__handpose_standard.rtm": (5, 2, 67),
    "SOCOMD__MODS__lav25_driver.rtm": (5, 2, 67),
    "SOCOMD__MODS__m249_reload_stand.rtm": (5, 304, 67),
    "sethduda__AdvancedRappelling__Rup_RopeFX_01_idle.rtm": (5, 41, 67),
    "sethduda__AdvancedRappelling__Rup_RopeFX_01_idle1.rtm": (5, 41, 67),
}

SMALL = CORPUS / "MrClock8163__armaio__animation_bmtr.rtm"  # 247 bytes, v5, raw arrays
V3 = CORPUS / "KoffeinFlummi__AGM__agm_dancing.rtm"  # LZO1X frames by the 1024-byte rule
LZO = CORPUS / "MrClock8163__armaio__animation_bmtr_lzo.rtm"
ORACLE_SKELETON = Skeleton(
    "oracle", [("pelvis", None), ("torso", "pelvis"), ("rightarm", "torso"), ("leftarm", "torso")]
)
MAN = Skeleton.builtin("OFP2_ManSkeleton")
V3_FIRST_STREAM = 0x57C  # the first frame's LZO1X data in the v3 file


def _read(path) -> bytes:
    return path.read_bytes()


def _v5(bones: list[str], frames: list[bytes], *, lzo: bool = False, version: int = 5) -> bytes:
    """A file with the given raw per-frame transform data; before v5 the
    1024-byte rule, not ``lzo``, decides what is compressed."""
    times = [i / max(len(frames) - 1, 1) for i in range(len(frames))]
    out = bytearray(b"BMTR" + struct.pack("<IB3fIIII", version, 1, 0, 0, 0, len(frames), 0, len(bones), len(bones)))
    out += b"".join(name.encode() + b"\0" for name in bones)
    out += struct.pack("<II", 0, 0) if version >= 4 else b""

    def array(n: int, raw: bytes) -> bytes:
        if version < 5:
            packed = len(raw) >= grammar.BMTR_LZO_THRESHOLD
            return struct.pack("<I", n) + (lzokay.compress(raw) if packed else raw)
        body = lzokay.compress(raw) if lzo else raw
        return struct.pack("<IB", n, grammar.BMTR_LZO if lzo else grammar.BMTR_RAW) + body

    out += array(len(times), struct.pack(f"<{len(times)}f", *times))
    for raw in frames:
        out += array(len(bones), raw)
    return bytes(out)


def _stored(data: bytes) -> BmtrData:
    """The file as stored, once ``loads`` accepted it (it raises what a strict read refuses)."""
    rtmschema.loads(data)
    return rtmschema.decode(data).bmtr.data


def _unknown(data: bytes, skeleton) -> tuple[str, ...]:
    decoded = rtmschema.decode(data, skeleton)
    return tuple(decoded.animation.bones[b] for b in decoded.bmtr.unknown_bones)


def _identity_frame(n_bones: int) -> bytes:
    rec = np.zeros(n_bones, TRANSFORM_DTYPE)
    rec["Quaternion"][:, 3] = grammar.BMTR_QUATERNION_SCALE
    return rec.tobytes()


# --- corpus -------------------------------------------------------------------


def test_corpus_lists_every_bmtr_file():
    assert sorted(p.name for p in BMTR) == sorted(COUNTS)


@needs_bmtr
@pytest.mark.parametrize("path", BMTR, ids=[p.name for p in BMTR])
def test_corpus_file_decodes_with_its_counts(path):
    bmtr = _stored(_read(path))
    version, frames, bones = COUNTS[path.name]
    assert (bmtr.version, bmtr.n_frames, len(bmtr.bones), bmtr.n_bones) == (version, frames, bones, bones)
    assert bmtr.quaternions.shape == (frames, bones, 4) and bmtr.quaternions.dtype == np.float32
    assert bmtr.translations.shape == (frames, bones, 3)
    assert bmtr.end == path.stat().st_size
    # real data, not misaligned garbage: unit quaternions, ordered times in 0..1
    assert np.abs(np.linalg.norm(bmtr.quaternions, axis=-1) - 1).max() < 2e-3
    assert np.all(np.diff(bmtr.times) >= 0) and 0 <= bmtr.times[0] and bmtr.times[-1] <= 1
    assert all(name and name == name.lower() for name in bmtr.bones)


@needs_bmtr
def test_v3_file_uses_the_size_rule_not_a_flag_byte():
    # armaio 0.1.0 never stores the version it reads (its default is 5), so it
    # expects v5 flag bytes in v3 files and loses its place at the first frame.
    bmtr = _stored(_read(V3))
    assert bmtr.zero is None and bmtr.keystones == ()
    assert not bmtr.times_span.compressed  # 2 times: 8 bytes < 1024
    assert all(s.compressed for s in bmtr.frame_spans)  # 128 bones: 1792 bytes >= 1024
    assert bmtr.frame_spans[0].data_offset == V3_FIRST_STREAM
    assert {"pelvis", "spine3", "rightarm", "lefthand"} <= set(bmtr.bones)


@needs_bmtr
@pytest.mark.parametrize("path", BMTR, ids=[p.name for p in BMTR])
def test_grammar_agrees_with_the_decoder(path):
    data = _read(path)
    bmtr = _stored(data)
    header = grammar.BmtrHeader.parse(data)
    assert tuple(header.BoneNames) == bmtr.bones
    assert (header.Version, header.nFrames, header.nBones) == (bmtr.version, bmtr.n_frames, bmtr.n_bones)
    props = header.Keystones.FrameProperties if header.Keystones else []
    assert [(k.Type, k.Name, k.Value) for k in props] == [(k.type, k.name, k.value) for k in bmtr.keystones]
    assert len(grammar.BmtrHeader.build(header)) == bmtr.times_span.offset
    times = grammar.BmtrTimes.parse(data[bmtr.times_span.offset :], Version=bmtr.version, lzo=lzo)
    assert times.nElements == bmtr.n_frames
    assert np.frombuffer(times.Data, "<f4").tolist() == bmtr.times.tolist()
    tree = grammar.BmtrFile.parse(data, lzo=lzo)
    assert [len(f.Data) for f in tree.Frames] == [14 * len(bmtr.bones)] * bmtr.n_frames
    assert TRANSFORM_DTYPE.itemsize == grammar.BmtrTransform.sizeof() == 14
    if not bmtr.frame_spans[0].compressed:
        first = grammar.BmtrTransform.parse(data[bmtr.frame_spans[0].data_offset :])
        assert np.allclose(np.array(first.Quaternion) / 16384, bmtr.quaternions[0, 0])
        assert np.allclose(first.Translation, bmtr.translations[0, 0])


@needs_bmtr
def test_offsets_point_at_the_fields():
    data = _read(SMALL)
    bmtr = _stored(data)
    assert data[bmtr.offset_of(("bones", 2)) :].startswith(b"rightarm\0")
    assert data[bmtr.offset_of(("keystones", 1, "name")) :].startswith(b"Test\0")
    assert bmtr.offset_of(("header", "nFrames")) == 0x15
    t = bmtr.offset_of(("frames", 1, "time"))
    assert struct.unpack_from("<f", data, t)[0] == bmtr.times[1]
    c = bmtr.offset_of(("frames", 1, "components", 3, "transform"))
    assert np.frombuffer(data, TRANSFORM_DTYPE, 1, c)["Translation"][0].tolist() == bmtr.translations[1, 3].tolist()


# --- conversion -----------------------------------------------------------------


@needs_bmtr
def test_oracle_pair_matches_within_1e3():
    tree = grammar.RtmFile.parse(_read(CORPUS / "MrClock8163__armaio__animation.rtm"))
    plain = np.array(
        [[[[v.x, v.y, v.z] for v in c.Transform.Triplet] for c in f.Components] for f in tree.Frames],
        dtype=np.float32,
    )
    arrays = rtmschema.loads(_read(SMALL), ORACLE_SKELETON)
    assert [n.split(b"\0")[0].decode().lower() for n in tree.BoneNames] == list(arrays.bones)
    assert np.abs(arrays.transforms - plain).max() < 1e-3
    assert np.abs(arrays.transforms[1] - plain[1]).max() > 0  # the oracle is not trivial ...
    assert np.abs(plain[1, 2, :3] - np.eye(3)).max() > 0.5  # ... its second frame turns the arms
    assert arrays.times.tolist() == [f.FrameTime for f in tree.Frames]
    assert arrays.displacement.tolist() == [tree.Vertex.x, tree.Vertex.y, tree.Vertex.z]
    assert [(p.phase, p.name, p.value) for p in arrays.properties] == [
        (p.Phase, p.Name, p.Value) for p in tree.Mdat.Properties
    ]
    assert arrays.version == 5 and _unknown(_read(SMALL), ORACLE_SKELETON) == ()


@needs_bmtr
def test_bone_the_skeleton_lacks_is_a_root():
    arrays = rtmschema.loads(_read(SMALL), MAN)  # MAN has no "torso"
    assert _unknown(_read(SMALL), MAN) == ("torso",)
    bmtr = _stored(_read(SMALL))
    alone = to_matrices(bmtr, [-1], [-1, -1, -1, -1])  # every bone a root: its own relative pose
    assert np.array_equal(arrays.transforms[:, 1], alone[:, 1])


def test_parents_skip_unanimated_skeleton_bones():
    # skeleton: 0 root > 1 > 2 > 3; the animation has bones 3, 0 and an unknown one
    parents = animation_parents([3, 0, -1], [-1, 0, 1, 2])
    assert parents.tolist() == [1, -1, -1]
    with pytest.raises(ValueError, match="cycle"):
        animation_parents([0], [1, 2, 1])
    bmtr = _stored(_v5(["a"], [_identity_frame(1)]))
    with pytest.raises(ValueError, match="cycle"):
        to_matrices(bmtr, [1, 0], [0])  # bone 0's nearest animated ancestor is itself


def test_single_bone_sign_convention():
    # a quarter turn about +Y: (x, y, z, w) = (0, sin 45, 0, cos 45), translation (1, 2, 3)
    rec = np.zeros((1, 1), TRANSFORM_DTYPE)
    rec["Quaternion"][0, 0] = np.round(np.array([0, np.sqrt(0.5), 0, np.sqrt(0.5)]) * 16384)
    rec["Translation"][0, 0] = (1, 2, 3)
    bmtr = _stored(_v5(["a"], [rec.tobytes()]))
    m = to_matrices(bmtr, [-1], [0])[0, 0]
    # Ry R Ry is R itself for a turn about Y; read as row vectors it turns the
    # other way (the conjugate): X goes to +Z
    assert np.allclose(m[:3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-4)
    assert np.allclose(m[3], [-1, 2, -3])


@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
def test_quaternion_rotations_keep_the_leading_shape(shape):
    # the textbook matrix of a unit quaternion (x y z w), with the readers' signs
    # (one Y row or column flipped): any leading shape, each quaternion its own
    q = np.random.default_rng(4).standard_normal((*shape, 4)).astype(np.float32)
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = np.moveaxis(q.astype(np.float64), -1, 0)
    textbook = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2) * [[1, -1, 1], [-1, 1, -1], [1, -1, 1]]
    got = quaternion_rotations(q)
    assert got.shape == (*shape, 3, 3) and got.dtype == np.float32
    assert np.allclose(got, textbook, atol=1e-6)


def test_rotation_planes_are_each_elements_terms_in_order():
    # bit for bit, the sign of a zero included: each element's two terms of
    # _ROTATION_TERMS one by one in float32, (q[a1] q[b1]) c1 + (q[a2] q[b2]) c2,
    # plus the identity's entry (0.0 off the diagonal), on stored quaternions
    # (i16 / 16384) with zeros, extremes and mixed signs among them
    stored = np.random.default_rng(9).integers(-32768, 32768, (4, 600))
    stored[:, :81] = np.stack(np.meshgrid(*[[0, -1, 32767]] * 4)).reshape(4, -1)
    q = stored.astype(np.float32) * np.float32(1 / grammar.BMTR_QUATERNION_SCALE)
    got = np.empty((9, q.shape[1]), np.float32)
    reader._rotation_planes(q, got)
    for i, row in enumerate(reader._ROTATION_TERMS):
        for j, ((c1, a1, b1), (c2, a2, b2)) in enumerate(row):
            sign = reader._ROTATION_SIGNS[i, j]
            want = (q[a1] * q[b1]) * np.float32(c1 * sign) + (q[a2] * q[b2]) * np.float32(c2 * sign)
            want += np.float32(sign if i == j else 0)
            assert np.array_equal(got[3 * i + j].view(np.uint32), want.view(np.uint32)), (i, j)
    assert not (np.signbit(got) & (got == 0)).any()  # no -0.0 left


def test_child_composes_onto_its_parent():
    rec = np.frombuffer(_identity_frame(2), TRANSFORM_DTYPE).copy()
    rec["Translation"][0] = (1, 0, 0)
    rec["Translation"][1] = (0, 1, 0)
    rec["Quaternion"][0] = np.round(np.array([0, 0, np.sqrt(0.5), np.sqrt(0.5)]) * 16384)  # parent: 90 deg about Z
    data = _v5(["p", "c"], [rec.tobytes()])
    m = to_matrices(_stored(data), [-1, 0], [0, 1])[0]
    local_child = to_matrices(_stored(data), [-1, -1], [0, 1])[0, 1]
    # row vectors: child absolute = child local @ parent absolute
    expected_t = local_child[3] @ m[0, :3] + m[0, 3]
    assert np.allclose(m[1, 3], expected_t, atol=1e-4)
    assert np.allclose(m[1, :3], local_child[:3] @ m[0, :3], atol=1e-4)


@needs_bmtr
@pytest.mark.parametrize("path", [p for p in BMTR if COUNTS[p.name][0] == 5], ids=lambda p: p.name)
def test_agrees_with_armaio_on_v5(path):
    theirs = armaio_rtm.read_rtm_file(str(path), armaio_rtm.OFP2_MANSKELETON_LOWERCASE)
    ours = rtmschema.loads(_read(path), MAN)
    expected = np.array([[np.array(f.transforms[b])[:, :3] for b in ours.bones] for f in theirs.frames])
    assert np.abs(ours.transforms - expected).max() < 1e-3
    assert np.allclose([f.phase for f in theirs.frames], ours.times)


# --- bad input --------------------------------------------------------------------


def _assert_decode_error(data: bytes) -> DecodeError:
    with pytest.raises(DecodeError) as info:
        _stored(data)
    err = info.value
    assert isinstance(err.offset, int) and 0 <= err.offset <= len(data)
    assert err.path and err.reason
    return err


@needs_bmtr
def test_truncation_at_every_offset_of_the_small_file():
    data = _read(SMALL)
    paths = set()
    for n in range(len(data)):
        err = _assert_decode_error(data[:n])
        assert isinstance(err, TruncatedError | SignatureError) or "need" in err.reason, (n, err)
        paths.add(err.path.split("[")[0].split(".")[0])
    assert {"header", "displacement", "bones", "keystones", "times", "frames"} <= paths


@needs_bmtr
@pytest.mark.parametrize("path", [V3, LZO], ids=["v3", "v5-lzo"])
def test_truncation_inside_lzo_streams(path):
    data = _read(path)
    bmtr = _stored(data)
    for i, span in enumerate(bmtr.frame_spans[:3]):
        for k in (span.stored_size // 2, span.stored_size - 1):
            n = span.data_offset + k  # inside frame i's stream: it is cut where the data ends
            err = _assert_decode_error(data[:n])
            assert (type(err), err.path, err.offset) == (TruncatedError, f"frames[{i}].data", n)
    for n in range(0, len(data), max(1, len(data) // 200)):
        err = _assert_decode_error(data[:n])
        assert err.path.startswith(("header", "displacement", "bones", "keystones", "times", "frames")), err


@needs_bmtr
def test_lying_frame_count_fails_at_once():
    data = bytearray(_read(SMALL).ljust(300, b"\0"))
    struct.pack_into("<I", data, 0x15, 2**32 - 1)
    err = _assert_decode_error(bytes(data))
    # 0.2 to 0.35 reference units (conftest.reference_time) through the grammar walker
    # (0.03 with the hand-written reader before it: this bound caught that 10x); a 10x
    # slower refusal fails
    assert best_time(lambda: _assert_decode_error(bytes(data))) < 1.0 * reference_time()
    assert (err.path, err.offset) == ("header.nFrames", 0x15)


@needs_bmtr
@pytest.mark.parametrize(
    ("offset", "path"),
    [(0x21, "header.NoOfBones"), (0x47, "header.nKeystones"), (0x70, "times.nElements"), (0x7D, "frames[0].nElements")],
)
def test_lying_counts_name_their_field(offset, path):
    data = bytearray(_read(SMALL))
    struct.pack_into("<I", data, offset, 2**32 - 1)
    err = _assert_decode_error(bytes(data))
    assert (err.path, err.offset) == (path, offset)


@needs_bmtr
def test_corrupt_lzo_stream():
    data = bytearray(_read(V3))
    data[V3_FIRST_STREAM] = 0x12  # was 0x98, a 135-byte literal run: now literals read as instructions
    err = _assert_decode_error(bytes(data))
    assert err.path == "frames[0].data" and err.offset == V3_FIRST_STREAM
    assert "LZO1X" in err.reason


@needs_bmtr
def test_lzo_garbage_in_every_frame_never_escapes_as_another_error():
    rng = np.random.default_rng(5)
    bmtr = _stored(_read(LZO))
    for span in [s for s in bmtr.frame_spans if s.compressed][:40]:
        data = bytearray(_read(LZO))
        data[span.data_offset : span.data_offset + span.stored_size] = rng.integers(0, 256, span.stored_size, np.uint8).tobytes()
        with pytest.raises(DecodeError):
            _stored(bytes(data))


def test_lzo_stream_of_the_wrong_size():
    short = _v5(["a", "b"], [_identity_frame(1)], lzo=True)  # gives 14 bytes, 28 declared
    assert "fewer" in _assert_decode_error(short).reason
    long = _v5(["a"], [_identity_frame(2)], lzo=True)
    assert "more" in _assert_decode_error(long).reason


def test_lzo_frames_round_trip():
    frames = [_identity_frame(3), np.arange(42, dtype=np.uint8).tobytes()]
    raw, packed = _stored(_v5(list("abc"), frames)), _stored(_v5(list("abc"), frames, lzo=True))
    assert all(s.compressed for s in packed.frame_spans)
    assert np.array_equal(raw.quaternions, packed.quaternions)
    assert np.array_equal(raw.translations, packed.translations, equal_nan=True)


@pytest.mark.parametrize("version", [3, 4])
def test_size_rule_before_v5(version):
    rng = np.random.default_rng(version)
    small, big = [f"b{i}" for i in range(73)], [f"b{i}" for i in range(74)]  # 1022 and 1036 bytes
    for bones, packed in ((small, False), (big, True)):
        frames = [rng.integers(0, 256, 14 * len(bones), np.uint8).tobytes() for _ in range(3)]
        bmtr = _stored(_v5(bones, frames, version=version))
        assert [s.compressed for s in bmtr.frame_spans] == [packed] * 3
        assert bmtr.bones == tuple(bones)
        expected = np.frombuffer(b"".join(frames), TRANSFORM_DTYPE)["Quaternion"] / 16384
        assert np.array_equal(bmtr.quaternions.reshape(-1, 4), expected.astype(np.float32))
        assert bmtr.zero == (0 if version == 4 else None)


def test_bad_flag_signature_version_and_trailing_bytes():
    good = _v5(["a"], [_identity_frame(1)])
    flag_at = len(good) - 14 - 1  # the frame's flag, before its one record
    bad_flag = bytearray(good)
    bad_flag[flag_at] = 7
    assert _assert_decode_error(bytes(bad_flag)).path == "frames[0].compressed"
    assert isinstance(_assert_decode_error(b"BMTX" + good[4:]), SignatureError)
    assert _assert_decode_error(good[:4] + struct.pack("<I", 6) + good[8:]).path == "header.Version"
    err = _assert_decode_error(good + b"xx")
    assert isinstance(err, TrailingBytesError) and err.offset == len(good)
    assert rtmschema.decode(good + b"xx").bmtr.data.end == len(good)


def test_frame_bone_count_must_match_header():
    data = bytearray(_v5(["a", "b"], [_identity_frame(2)]))
    frame_at = len(data) - 28 - 5
    struct.pack_into("<I", data, frame_at, 1)
    err = _assert_decode_error(bytes(data))
    assert (err.path, err.offset) == ("frames[0].nElements", frame_at)


@needs_bmtr
@settings(max_examples=300, deadline=None)
@given(st.data())
def test_mutated_files_raise_only_decode_error(data):
    source = _read(data.draw(st.sampled_from([SMALL, V3]), label="file"))
    buf = bytearray(source)
    for _ in range(data.draw(st.integers(1, 8), label="mutations")):
        at = data.draw(st.integers(0, len(buf) - 1))
        buf[at] = data.draw(st.integers(0, 255))
    try:
        _stored(bytes(buf))
    except DecodeError:
        pass


def test_the_shared_bone_hierarchy_cannot_be_changed_by_a_caller():
    """One hierarchy serves every file of the same bone list and skeleton (a cache): a
    caller writing into its arrays would change the conversion of the files after it."""
    from rtmschema.bmtr.reader import _hierarchy

    mapping, parents = np.array([0, 1, 2], np.intp), np.array([-1, 0, 1], np.intp)
    shared = _hierarchy(mapping.tobytes(), parents.tobytes())
    assert shared is _hierarchy(mapping.tobytes(), parents.tobytes())
    assert [a.tolist() for a in (shared.parents, shared.order, shared.position)] == [
        [-1, 0, 1], [0, 1, 2], [0, 1, 2]]
    for array in (shared.parents, shared.order, shared.position, *shared.levels):
        with pytest.raises(ValueError, match="read-only"):
            array[...] = 0
