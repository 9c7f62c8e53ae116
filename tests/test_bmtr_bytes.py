"""BMTR files whose bytes this test lays out itself (struct and lzokay, never the
project's writer or grammar), so that a slip shared by the reader and the writer
cannot cancel out: the 1024-byte LZO1X rule before v5, exact truncation offsets,
and the conversion of a two-bone hierarchy against hand-computed matrices."""

from __future__ import annotations

import re
import struct

import lzokay
import numpy as np
import pytest

import rtmschema
from rtmschema.errors import DecodeError, TruncatedError
from rtmschema.grammar import bmtr_compressed
from rtmschema.skeleton import Skeleton

IDENTITY = (0, 0, 0, 16384)  # x y z w, as i16 scaled by 2**14


def cstr(text: str) -> bytes:
    return text.encode() + b"\0"


def header(version: int, n_frames: int, bones: list[str], displacement=(0.0, 0.0, 0.0)) -> bytes:
    out = b"BMTR" + struct.pack("<IB3fIIII", version, 1, *displacement, n_frames, 0, len(bones), len(bones))
    out += b"".join(cstr(b) for b in bones)
    if version >= 4:
        out += struct.pack("<II", 0, 0)  # Zero, no keystones
    return out


def record(quaternion=IDENTITY, translation=(0.0, 0.0, 0.0)) -> bytes:
    return struct.pack("<4h3e", *quaternion, *translation)


@pytest.mark.parametrize("version", [3, 4])
def test_the_1024_byte_rule_at_its_boundary(version):
    assert [bmtr_compressed(version, n, None) for n in (1023, 1024, 1025)] == [False, True, True]
    assert bmtr_compressed(version, 0, None) is False


def test_from_v5_the_flag_decides_whatever_the_size():
    assert [bmtr_compressed(5, n, 2) for n in (14, 1023, 1024, 1025)] == [True] * 4
    assert [bmtr_compressed(5, n, 0) for n in (14, 1023, 1024, 1025)] == [False] * 4


def _times_file(version: int, n_frames: int, *, lzo: bool) -> tuple[bytes, np.ndarray]:
    """One bone; the time array (4 bytes a frame) stored as LZO1X or raw as told."""
    times = np.linspace(0, 1, n_frames, dtype="<f4")
    raw = times.tobytes()
    out = header(version, n_frames, ["b"]) + struct.pack("<I", n_frames) + (lzokay.compress(raw) if lzo else raw)
    out += b"".join(struct.pack("<I", 1) + record(translation=(0.0, 0.0, f / 64)) for f in range(n_frames))
    return out, times


@pytest.mark.parametrize("version", [3, 4])
@pytest.mark.parametrize(("n_frames", "lzo"), [(255, False), (256, True), (257, True)],
                         ids=["1020-raw", "1024-lzo", "1028-lzo"])
def test_time_arrays_around_1024_bytes(version, n_frames, lzo):
    data, times = _times_file(version, n_frames, lzo=lzo)
    anim = rtmschema.loads(data)
    assert (anim.format, anim.version, anim.n_frames) == ("BMTR", version, n_frames)
    assert anim.times.tobytes() == times.tobytes()
    assert np.array_equal(anim.transforms[:, 0, 3], np.stack([np.zeros(n_frames), np.zeros(n_frames),
                                                              -np.arange(n_frames) / 64], -1))


@pytest.mark.parametrize(("n_frames", "lzo"), [(255, True), (256, False)], ids=["1020-lzo", "1024-raw"])
def test_the_other_storage_is_refused(n_frames, lzo):
    data, _ = _times_file(4, n_frames, lzo=lzo)
    with pytest.raises(DecodeError):
        rtmschema.loads(data)


def _frames_file(n_bones: int, *, lzo: bool) -> bytes:
    """v4, two frames of ``n_bones`` (14 bytes a bone) stored as told."""
    bones = [f"b{i}" for i in range(n_bones)]
    out = header(4, 2, bones) + struct.pack("<I2f", 2, 0.0, 1.0)
    for f in range(2):
        raw = b"".join(record(translation=(0.0, float(f), float(b % 7))) for b in range(n_bones))
        out += struct.pack("<I", n_bones) + (lzokay.compress(raw) if lzo else raw)
    return out


@pytest.mark.parametrize(("n_bones", "lzo"), [(73, False), (74, True)], ids=["1022-raw", "1036-lzo"])
def test_frame_arrays_around_1024_bytes(n_bones, lzo):
    anim = rtmschema.loads(_frames_file(n_bones, lzo=lzo))
    assert anim.n_bones == n_bones
    assert np.array_equal(anim.transforms[1, :, 3], [[0.0, 1.0, -(b % 7)] for b in range(n_bones)])


# A v5 file of two bones, two frames and one keystone; the offsets are those of this layout.
V5 = (
    b"BMTR" + struct.pack("<IB3fIIII", 5, 1, 0.5, 0, 1.5, 2, 0, 2, 2)  # 0..32: ... nBones 29, NoOfBones 33
    + cstr("Pelvis") + cstr("Xbone")                                    # 37, 44
    + struct.pack("<II", 0, 1)                                          # Zero 50, nKeystones 54
    + struct.pack("<i", -1) + cstr("s") + struct.pack("<f", 0.5) + cstr("v")  # keystone 58..69
    + struct.pack("<IB", 2, 0) + struct.pack("<2f", 0, 1)               # times: n 70, flag 74, data 75..82
    + struct.pack("<IB", 2, 0) + record((0, 11585, 0, 11585), (1, 2, 3)) + record(translation=(1, 0, 0))  # 83..115
    + struct.pack("<IB", 2, 0) + record() + record()                   # frames[1]: n 116, flag 120, data 121..148
)


def _truncation(n: int) -> tuple[str, int]:
    """(path, offset) of the error for ``V5[:n]``, from the layout above: a field
    cut short is reported where the data ends; a count whose items cannot fit in
    what is left (at least 5 bytes an array, 1 a name, 10 a keystone) at the count."""
    spans = [(0, 4, "header.Signature"), (4, 8, "header.Version"), (8, 9, "header.Always1"),
             (9, 21, "displacement"), (21, 25, "header.nFrames"), (25, 35, "@21 header.nFrames"),
             (35, 37, "header.NoOfBones"), (37, 39, "@33 header.NoOfBones"), (39, 44, "bones[0]"),
             (44, 50, "bones[1]"), (50, 54, "header.Zero"), (54, 58, "header.nKeystones"),
             (58, 68, "@54 header.nKeystones"), (68, 70, "keystones[0].value"),
             (70, 74, "times.nElements"), (74, 75, "times.compressed"), (75, 83, "times.data"),
             (83, 87, "frames[0].nElements"), (87, 88, "frames[0].compressed"), (88, 116, "frames[0].data"),
             (116, 120, "frames[1].nElements"), (120, 121, "frames[1].compressed"), (121, 149, "frames[1].data")]
    (path,) = [p for start, end, p in spans if start <= n < end]
    if n < 4:
        return path, 0  # the signature is compared whole
    if path.startswith("@"):
        at, path = path[1:].split(" ")
        return path, int(at)
    return path, n


def test_the_layout_reads_whole():
    anim = rtmschema.loads(V5)
    assert len(V5) == 149
    assert anim.bones == ("Pelvis", "Xbone") and anim.times.tolist() == [0.0, 1.0]
    assert [(p.phase, p.name, p.value) for p in anim.properties] == [(0.5, "s", "v")]
    assert anim.displacement.tolist() == [0.5, 0.0, 1.5]


@pytest.mark.parametrize("n", range(len(V5)))
def test_truncation_at_every_byte_names_the_field_and_offset(n):
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(V5[:n])
    err = info.value
    assert (err.path, err.offset) == _truncation(n)
    assert n < 4 or isinstance(err, TruncatedError)


def test_conversion_through_a_hierarchy_against_hand_computed_matrices():
    """Pelvis turned 90 degrees about Y (q = (0, s, 0, s), s = 11585 / 2**14, about
    sin 45) and moved (1, 2, 3); its child Xbone unturned, 1 along X. BMTR's axes
    differ from the plain format's in the sign of X and Z, which flips the
    rotation's X-Y and Y-Z entries (zero in a turn about Y) and the translation's X
    and Z: the pelvis's rows are the turn's, its translation (-1, 2, -3);
    the child's rows are its parent's, its translation (-1, 0, 0) turned by the
    parent, plus the parent's: (-1, 2, -3) + (0, 0, -1)."""
    skeleton = Skeleton("hand", [("pelvis", None), ("xbone", "pelvis")])
    anim = rtmschema.loads(V5, skeleton=skeleton)
    s = 11585 / 16384
    c = 1 - 2 * s * s  # about 0: cos 90
    turn = [[c, 0, 2 * s * s], [0, 1, 0], [-2 * s * s, 0, c]]
    pelvis, child = anim.transforms[0]
    assert np.allclose(pelvis, turn + [[-1, 2, -3]], atol=1e-6)
    assert np.allclose(child, turn + [[-1 - c, 2, -3 - 2 * s * s]], atol=1e-6)
    assert np.array_equal(anim.transforms[1], np.tile(np.eye(4, 3, dtype=np.float32), (2, 1, 1)))


def test_the_grammar_parses_and_builds_the_hand_laid_bytes():
    """rtmschema.grammar's BMTR structs (what other tools reuse) on the layout above."""
    from rtmschema.bmtr import lzo
    from rtmschema.grammar import BmtrFile

    tree = BmtrFile.parse(V5)
    assert tree.Type == b"BMTR"
    assert (tree.Version, tree.Always1, tree.nFrames, tree.Generally0, tree.nBones, tree.NoOfBones) == (5, 1, 2, 0, 2, 2)
    assert (tree.Displacement.x, tree.Displacement.y, tree.Displacement.z) == (0.5, 0.0, 1.5)
    assert tree.BoneNames == ["Pelvis", "Xbone"]
    assert tree.Keystones.Zero == 0 and tree.Keystones.nFrameProperties == 1
    (key,) = tree.Keystones.FrameProperties
    assert (key.Type, key.Name, key.Phase, key.Value) == (-1, "s", 0.5, "v")
    assert (tree.FrameTimes.nElements, tree.FrameTimes.Compressed) == (2, 0)
    assert tree.FrameTimes.Data == struct.pack("<2f", 0, 1)
    assert [(f.nElements, f.Compressed) for f in tree.Frames] == [(2, 0), (2, 0)]
    assert tree.Frames[0].Data == record((0, 11585, 0, 11585), (1, 2, 3)) + record(translation=(1, 0, 0))
    assert BmtrFile.build(tree) == V5


@pytest.mark.parametrize("version", [3, 4])
@pytest.mark.parametrize("n_frames", [255, 256])
def test_the_grammar_follows_the_1024_byte_rule(version, n_frames):
    from rtmschema.bmtr import lzo
    from rtmschema.grammar import BmtrFile

    data, times = _times_file(version, n_frames, lzo=n_frames == 256)
    tree = BmtrFile.parse(data, lzo=lzo)
    assert tree.FrameTimes.Compressed is None and tree.FrameTimes.Data == times.tobytes()
    assert (tree.Keystones is None) == (version == 3)
    assert BmtrFile.build(tree, lzo=lzo) == data


def test_the_grammar_reads_v5_lzo_by_its_flag():
    from rtmschema.bmtr import lzo
    from rtmschema.grammar import BmtrFile

    raw = record(translation=(1, 2, 3))
    data = (header(5, 1, ["b"]) + struct.pack("<IB", 1, 0) + struct.pack("<f", 0.0)
            + struct.pack("<IB", 1, 2) + lzokay.compress(raw))
    tree = BmtrFile.parse(data, lzo=lzo)
    assert tree.Frames[0].Compressed == 2 and tree.Frames[0].Data == raw
    assert BmtrFile.build(tree, lzo=lzo) == data


def _textbook(q) -> np.ndarray:
    """The rotation matrix of unit quaternion (x, y, z, w), column-vector convention."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


RY = np.diag([-1.0, 1.0, -1.0])  # BMTR's axes against the plain format's: X and Z flipped


def test_a_chain_of_three_bones_against_a_plain_composition():
    """Quaternions with every component non-zero down a three-bone chain; each
    bone's local matrix is Ry R Ry and its translation Ry t (format-facts: the
    readers' convention), composed child @ parent in row-vector form, written out
    here loop by loop."""
    quats = [(0.1, 0.2, 0.3, 0.9), (-0.5, 0.1, 0.4, 0.7), (0.3, -0.6, 0.2, 0.5)]
    stored = [tuple(int(round(c * 16384)) for c in q) for q in quats]
    moves = [(1.0, 2.0, 3.0), (0.5, -1.0, 0.25), (-2.0, 0.0, 1.5)]
    recs = b"".join(record(s, t) for s, t in zip(stored, moves))
    data = (header(5, 1, ["a", "b", "c"]) + struct.pack("<IB", 1, 0) + struct.pack("<f", 0.0)
            + struct.pack("<IB", 3, 0) + recs)
    anim = rtmschema.loads(data, skeleton=Skeleton("chain", [("a", None), ("b", "a"), ("c", "b")]))
    rotation, translation = np.eye(3), np.zeros(3)
    for b, (s, t) in enumerate(zip(stored, moves)):
        local = RY @ _textbook(np.array(s) / 16384) @ RY
        translation = (RY @ np.array(t)) @ rotation + translation
        rotation = local @ rotation
        assert np.allclose(anim.transforms[0, b, :3], rotation, atol=1e-5), b
        assert np.allclose(anim.transforms[0, b, 3], translation, atol=1e-5), b


@pytest.mark.parametrize(("quaternion", "rows"), [
    ((0, 0, 11585, 11585), [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]),   # 90 degrees about Z
    ((11585, 0, 0, 11585), [[1, 0, 0], [0, 0, 1], [0, -1, 0]]),   # 90 degrees about X
], ids=["z", "x"])
def test_turns_whose_signs_flip(quaternion, rows):
    data = (header(5, 1, ["a"]) + struct.pack("<IB", 1, 0) + struct.pack("<f", 0.0)
            + struct.pack("<IB", 1, 0) + record(quaternion, (1, 2, 3)))
    anim = rtmschema.loads(data, skeleton=Skeleton("one", [("a", None)]))
    assert np.allclose(anim.transforms[0, 0], rows + [[-1, 2, -3]], atol=1e-4)


def _one_lzo_frame(stream: bytes) -> bytes:
    """v5, one bone, one frame whose 14-byte record is flagged LZO1X and stored as ``stream``."""
    return (header(5, 1, ["a"]) + struct.pack("<IB", 1, 0) + struct.pack("<f", 0.0)
            + struct.pack("<IB", 1, 2) + stream)  # the stream starts at 61


def test_an_empty_lzo_array():
    # LZO1X's end-of-stream instruction alone (11 00 00) decodes to nothing
    anim = rtmschema.loads(header(5, 0, ["a"]) + struct.pack("<IB", 0, 2) + b"\x11\x00\x00")
    assert (anim.n_frames, anim.n_bones) == (0, 1)


@pytest.mark.parametrize(("stream", "reason"), [
    (b"\x00" * 200, "no LZO1X end of stream within 92 bytes (the most 14 bytes can take)"),  # 2 * 14 + 64
    (b"\x20" * 200, "LZO1X stream gives more than the 14 bytes declared"),
    (lzokay.compress(record()[:13]), "LZO1X stream gives fewer than the 14 bytes declared"),
    # one byte short, its last byte not 0: only the padding's one zero tells
    (lzokay.compress(b"\x01" * 13), "LZO1X stream gives fewer than the 14 bytes declared"),
    (lzokay.compress(record() * 2), "LZO1X stream gives more than the 14 bytes declared"),
], ids=["no-end", "too-long", "too-short", "one-short", "twice"])
def test_lzo_streams_that_do_not_fit(stream, reason):
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(_one_lzo_frame(stream))
    assert (info.value.path, info.value.offset, info.value.reason) == ("frames[0].data", 61, reason)


def test_a_stream_cut_where_its_data_ends():
    stream = lzokay.compress(record(translation=(1, 2, 3)))
    data = _one_lzo_frame(stream)
    assert rtmschema.loads(data).n_frames == 1
    with pytest.raises(TruncatedError) as info:
        rtmschema.loads(data[:-1])
    assert (info.value.path, info.value.offset) == ("frames[0].data", len(data) - 1)


@pytest.mark.parametrize("look_alikes", [1, 2, 3, 4])
def test_lzo_streams_whose_data_looks_like_their_end(look_alikes):
    """Records holding 11 0k 00 (the bytes of LZO1X's end-of-stream instruction),
    each once, so that the compressor keeps them as literals: the stream's true
    end must be found after that many look-alikes, or the next frame is misread."""
    rng = np.random.default_rng(look_alikes)
    n_bones = 40
    raw = bytearray(rng.integers(0, 256, 14 * n_bones, dtype=np.uint8).tobytes())
    for k, at in enumerate(sorted(rng.choice(np.arange(0, 14 * n_bones - 10, 20), look_alikes, replace=False))):
        raw[at:at + 3] = bytes([0x11, k, 0])
    stream = lzokay.compress(bytes(raw))
    assert len(re.findall(rb"\x11[\x00-\x03]\x00", stream)) == look_alikes + 1
    second = b"".join(record(translation=(float(b), 1.0, 2.0)) for b in range(n_bones))
    data = (header(5, 2, [f"b{b}" for b in range(n_bones)]) + struct.pack("<IB", 2, 0) + struct.pack("<2f", 0, 1)
            + struct.pack("<IB", n_bones, 2) + stream + struct.pack("<IB", n_bones, 0) + second)
    with np.errstate(invalid="ignore", over="ignore"):  # the random records: any half floats
        anim = rtmschema.loads(data, skeleton=Skeleton("flat", [(f"b{b}", None) for b in range(n_bones)]))
    assert np.array_equal(anim.transforms[1, :, 3], [[-b, 1.0, -2.0] for b in range(n_bones)])


@pytest.mark.parametrize(("n", "path", "offset", "reason"), [
    (256, "frames[0].data", 75, "data ends inside the LZO1X stream"),
    (257, "frames[0].nElements", 56, "declares 3598 bytes of LZO1X data, more than the 14 bytes left can hold"),
])
def test_lzo_declared_size_against_the_bytes_left(n, path, offset, reason):
    """14 bytes of stream left: 256 bones (3,584 bytes) are at most what they can
    give (256 bytes out per byte in), so the stream is read (and found cut);
    257 (3,598 bytes) are more, refused at the count before anything is read."""
    data = (header(5, 1, ["a"]) + struct.pack("<IB", 1, 0) + struct.pack("<f", 0.0)
            + struct.pack("<IB", n, 2) + b"\x20" * 14)
    with pytest.raises(TruncatedError) as info:
        rtmschema.loads(data)
    assert (info.value.path, info.value.offset, info.value.reason) == (path, offset, reason)


# --- the BMTR rules on files laid out here ------------------------------------------


def _file(bones, frames, *, n_bones=None, times=None, extra=b"") -> bytes:
    """v5, raw arrays: ``frames`` a list of record lists (each its own count)."""
    out = b"BMTR" + struct.pack("<IB3fIIII", 5, 1, 0, 0, 0, len(frames), 0,
                                len(bones) if n_bones is None else n_bones, len(bones))
    out += b"".join(cstr(b) for b in bones) + struct.pack("<II", 0, 0)
    t = [i / max(len(frames) - 1, 1) for i in range(len(frames))] if times is None else times
    out += struct.pack("<IB", len(t), 0) + struct.pack(f"<{len(t)}f", *t)
    for recs in frames:
        out += struct.pack("<IB", len(recs), 0) + b"".join(recs)
    return out + extra


def bmtr_findings(data: bytes) -> list[tuple[str, str, int, str]]:
    from rtmschema import check

    return [(d.code, d.path, d.offset, d.message) for d in check(data) if d.code.startswith("RTM6")]


I = record()


def test_bmtr_count_rules():
    # header 0..36, "pelvis" 37, "spine" 44, keystones 50, times 58, frames from 71 (33 bytes each)
    assert bmtr_findings(_file(["pelvis", "spine"], [[I, I], [I, I]], n_bones=3)) == [
        ("RTM601", "header.nBones", 29, "nBones is 3, NoOfBones is 2; expected the same count twice")]
    assert bmtr_findings(_file(["pelvis", "spine"], [[I, I], [I]])) == [
        ("RTM602", "frames[1].nElements", 104, "holds 1 poses; expected one per bone, 2")]
    assert bmtr_findings(_file(["pelvis", "spine"], [[I, I], [I, I]], times=[0.0])) == [
        ("RTM603", "times.nElements", 58, "holds 1 frame times; expected nFrames, 2")]
    assert bmtr_findings(_file(["pelvis", "spine"], [[I, I], [I, I]])) == []


def test_bmtr_quaternion_length_from_both_sides():
    """The tolerance is 0.01: w off by 162/16384 (0.0099) is within, by 165 (0.0101) is not."""
    recs = [record((0, 0, 0, 16384 + 162)), record((0, 0, 0, 16384 - 162)),
            record((0, 0, 0, 16384 + 165)), record((0, 0, 0, 16384 - 165))]
    data = _file(["pelvis", "a", "b", "c"], [recs], times=[0.0])
    at = 37 + 7 + 3 * 2 + 8 + 9 + 5  # names pelvis, a, b, c; keystones; times; the frame's prefix
    assert bmtr_findings(data) == [
        ("RTM605", "bones[1]", 44, "3 bones the skeleton 'OFP2_ManSkeleton' lacks, converted as roots: "
                                   "'a', 'b', 'c'"),
        ("RTM604", "frames[0].components[2].quaternion", at + 28, "|q| is 1.0100708; expected 1 within 0.01"),
        ("RTM604", "frames[0].components[3].quaternion", at + 42, "|q| is 0.9899292; expected 1 within 0.01")]


def test_bmtr_unknown_bones_one_finding_a_file():
    one = _file(["pelvis", "xa"], [[I, I]], times=[0.0])
    assert bmtr_findings(one) == [
        ("RTM605", "bones[1]", 44, "a bone the skeleton 'OFP2_ManSkeleton' lacks, converted as roots: 'xa'")]
    eight = _file(["pelvis"] + [f"x{i}" for i in range(8)], [[I] * 9], times=[0.0])
    assert bmtr_findings(eight)[0][3].endswith("'x6', 'x7'")
    ten = _file(["pelvis"] + [f"x{i}" for i in range(10)], [[I] * 11], times=[0.0])
    assert bmtr_findings(ten) == [
        ("RTM605", "bones[1]", 44, "10 bones the skeleton 'OFP2_ManSkeleton' lacks, converted as roots: "
                                   "'x0', 'x1', 'x2', 'x3', 'x4', 'x5', 'x6', 'x7' and 2 more")]
    from rtmschema import Skeleton, check

    with_skeleton = check(one, skeleton=Skeleton("sk", [("pelvis", None)]))
    assert [d.code for d in with_skeleton if d.code in ("RTM401", "RTM605")] == ["RTM401"]


def test_bmtr_trailing_and_corrupt():
    assert bmtr_findings(_file(["pelvis"], [[I]], times=[0.0], extra=b"ab")) == [
        ("RTM606", "frames[1]", 80, "2 bytes after the last frame; expected the end of the file")]
    from rtmschema import check

    assert [d.code for d in check(_file(["pelvis"], [[I]], times=[0.0], extra=b"ab"))] == ["RTM105", "RTM606"]
    corrupt = _one_lzo_frame(b"\x20" * 200)
    assert bmtr_findings(corrupt) == [
        ("RTM605", "bones[0]", 37, "a bone the skeleton 'OFP2_ManSkeleton' lacks, converted as roots: 'a'"),
        ("RTM607", "frames[0].data", 61, "LZO1X stream gives more than the 14 bytes declared")]


@pytest.mark.parametrize(("length", "fits"), [(32, True), (33, False)])
def test_bone_names_longer_than_the_plain_format_holds(length, fits):
    data = _file(["a" * length], [[I]], times=[0.0])
    if fits:
        assert rtmschema.loads(data).bones == ("a" * length,)
        return
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data)
    assert (info.value.path, info.value.offset, info.value.reason) == (
        "bones[0]", 37, "a bone name of 33 bytes; the plain format holds at most 32")
    decoded = rtmschema.decode(data[:-3])  # cut at the end too: the name, earlier, is the fault
    assert (decoded.error.path, decoded.animation.bones) == ("bones[0]", ("a" * 32,))


def _keystone_file(name: str, value: str) -> bytes:
    return (b"BMTR" + struct.pack("<IB3fIIII", 5, 1, 0, 0, 0, 1, 0, 1, 1) + cstr("a")
            + struct.pack("<II", 0, 1) + struct.pack("<i", -1) + cstr(name) + struct.pack("<f", 0.5) + cstr(value)
            + struct.pack("<IB", 1, 0) + struct.pack("<f", 0.0) + struct.pack("<IB", 1, 0) + I)


@pytest.mark.parametrize(("name", "value", "fault"), [
    ("n" * 255, "v" * 255, None),
    ("n" * 256, "v", ("keystones[0].name", 51, "a keystone name of 256 bytes; the plain format holds at most 255")),
    ("n", "v" * 256, ("keystones[0].value", 57, "a keystone value of 256 bytes; the plain format holds at most 255")),
], ids=["255", "name-256", "value-256"])
def test_keystone_texts_longer_than_the_plain_format_holds(name, value, fault):
    data = _keystone_file(name, value)
    if fault is None:
        assert [(p.name, p.value) for p in rtmschema.loads(data).properties] == [(name, value)]
        return
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data)
    assert (info.value.path, info.value.offset, info.value.reason) == fault


def test_a_file_cut_in_its_header_keeps_empty_defaults():
    data = rtmschema.decode(V5[:21]).bmtr.data  # up to the displacement
    assert (data.version, data.always1, data.displacement.tolist()) == (5, 1, [0.5, 0.0, 1.5])
    assert (data.header_frames, data.generally0, data.n_bones, data.n_names, data.bones) == (0, 0, 0, None, ())
    assert (data.zero, data.keystones, data.frame_bones, data.trailing) == (None, (), (), 0)
    early = rtmschema.decode(V5[:6]).bmtr.data  # in the version
    assert (early.version, early.always1, early.displacement.tolist()) == (0, 0, [0.0, 0.0, 0.0])
    assert data.quaternions.shape == (0, 0, 4) and data.translations.shape == (0, 0, 3)
    assert data.times.shape == (0,) and data.times_span is None and data.frame_spans == ()


def test_property_findings_on_a_bmtr_file_point_at_its_keystones():
    from rtmschema import check

    data = _keystone_file("", "v")  # keystone 0: name at 51, phase at 52
    data = data[:52] + struct.pack("<f", 1.5) + data[56:]
    assert [(d.code, d.path, d.offset) for d in check(data) if d.code.startswith("RTM5")] == [
        ("RTM502", "properties[0].name", 51), ("RTM501", "properties[0].phase", 52)]


@pytest.mark.parametrize("version", [3, 4])
def test_before_v5_a_frame_takes_at_least_its_4_byte_count(version):
    """nFrames 2 and 8 bytes after it: enough for two 4-byte counts, so the count
    stands and the file is cut later, in NoOfBones (v5 needs 5 bytes a frame)."""
    with pytest.raises(TruncatedError) as info:
        rtmschema.loads(header(version, 2, ["a"])[:33])
    assert (info.value.path, info.value.offset) == ("header.NoOfBones", 33)


def test_a_raw_frame_of_another_bone_count_that_the_bytes_cannot_hold():
    data = (header(4, 2, ["a", "b"]) + struct.pack("<I2f", 2, 0.0, 1.0) + struct.pack("<I", 2) + record() + record()
            + struct.pack("<I", 3) + b"x" * 30)  # 3 bones are 42 bytes; 30 are left
    with pytest.raises(TruncatedError) as info:
        rtmschema.loads(data)
    assert (info.value.path, info.value.offset, info.value.reason) == (
        "frames[1].nElements", 93, "holds 3 bones, the header declares 2; 30 bytes left cannot hold them")


# --- spans and the memory budget on the hand-laid V5 file ---------------------------


def test_spans_of_the_hand_laid_arrays():
    """Whole arrays (count, flag and data), their fields and elements, at the
    offsets of the V5 layout above."""
    src = rtmschema.decode(V5).bmtr
    times = [("times",), ("times", "nElements"), ("times", "compressed"), ("times", "data"), ("times", 1)]
    assert [src.span_of(p) for p in times] == [(70, 13), (70, 4), (74, 1), (75, 8), (79, 4)]
    frame = [("frames", 1), ("frames", 1, "nElements"), ("frames", 1, "compressed"), ("frames", 1, "data"),
             ("frames", 1, "time"), ("frames", 1, "components", 1),
             ("frames", 1, "components", 1, "quaternion"), ("frames", 1, "components", 1, "translation")]
    assert [src.span_of(p) for p in frame] == [(116, 33), (116, 4), (120, 1), (121, 28), (79, 4), (135, 14),
                                               (135, 8), (143, 6)]
    assert src.span_of(("frames",)) == (83, 66)
    # past the last frame: where the file ends, nothing; with bytes after it, those
    assert src.span_of(("frames", 2)) == (149, 0)
    assert src.span_of(("frames", 2, "components", 0)) == (149, 0)
    after = rtmschema.decode(V5 + b"ab").bmtr
    assert [after.span_of(p) for p in [("frames", 2), ("frames", 2, "data"), ("frames", 2, "components", 0)]] == [
        (149, 2), (149, 0), (149, 0)]
    assert src.span_of(("properties", 0, "value")) == src.span_of(("keystones", 0, "value")) == (68, 2)


def test_spans_of_arrays_a_cut_file_never_reached():
    """Cut in keystone 0 (58..69): the last whole field ends at 58, so what was not
    reached lies there, empty; a frame there is what is left of the file."""
    src = rtmschema.decode(V5[:60]).bmtr
    assert src.data.end == 58
    assert [src.span_of(p) for p in [("times",), ("times", "data"), ("frames", 0, "time"),
                                     ("frames", 1, "components", 0)]] == [(58, 0)] * 4
    assert src.span_of(("frames", 0)) == (58, 2)


def test_spans_of_the_array_a_file_is_cut_in():
    """Cut in frames[1]'s data (121..148), in its count (116..119) and in the
    times' data (75..82): the array's fields are where they would be, cut to
    what is there."""
    src = rtmschema.decode(V5[:130]).bmtr
    assert [src.span_of(p) for p in [("frames", 1), ("frames", 1, "nElements"), ("frames", 1, "compressed"),
                                     ("frames", 1, "data"), ("frames", 1, "components", 0),
                                     ("frames", 1, "components", 0, "quaternion"),
                                     ("frames", 1, "components", 0, "translation"),
                                     ("frames", 1, "components", 1)]] == [
        (116, 14), (116, 4), (120, 1), (121, 9), (121, 9), (121, 8), (129, 1), (130, 0)]
    src = rtmschema.decode(V5[:118]).bmtr
    assert [src.span_of(p) for p in [("frames", 1), ("frames", 1, "nElements"), ("frames", 1, "compressed"),
                                     ("frames", 1, "data")]] == [(116, 2), (116, 2), (118, 0), (118, 0)]
    src = rtmschema.decode(V5[:78]).bmtr
    assert [src.span_of(p) for p in [("times",), ("times", "data"), ("frames", 0, "time")]] == [
        (70, 8), (75, 3), (75, 3)]


def _budget(n: int):
    from rtmschema.limits import Limits

    return Limits(memory_bytes=n, memory_floor=n, memory_ratio=1)


@pytest.mark.parametrize(("budget", "fault"), [
    (1920, None),
    (1919, ("header.nFrames", 21, "2 frames of 2 bones would take about 1920 bytes")),
    (767, ("header.nKeystones", 54, "1 keystones would take about 768 bytes")),
    (255, ("header.NoOfBones", 33, "2 bone names would take about 256 bytes")),
], ids=["exact", "frames", "keystones", "names"])
def test_the_memory_budget_of_each_count_at_its_boundary(budget, fault):
    """V5 is charged 128 bytes a bone name, 512 a keystone and 288 a pose: 256,
    then 768, then 1,920 bytes in all; a budget of exactly that is enough."""
    from rtmschema.errors import LimitError

    if fault is None:
        assert rtmschema.loads(V5, limits=_budget(budget)).n_frames == 2
        return
    with pytest.raises(LimitError) as info:
        rtmschema.loads(V5, limits=_budget(budget))
    path, offset, need = fault
    assert (info.value.path, info.value.offset) == (path, offset)
    assert info.value.reason == (
        f"{need} to decode; the limit for a file of 149 bytes is {budget} bytes (Limits: memory_ratio 1 x its "
        f"size, at least memory_floor {budget} bytes, at most memory_bytes {budget} bytes)")


@pytest.mark.parametrize(("budget", "path", "offset"), [(420, "header.nFrames", 21), (419, "times.nElements", 47)])
def test_the_budget_of_an_lzo_array_at_its_boundary(budget, path, offset):
    """105 frame times (420 bytes) stored LZO1X: a budget of exactly 420 lets them
    be decompressed (the 105 frames are refused after them), one byte less not."""
    times = np.linspace(0, 1, 105, dtype="<f4").tobytes()
    data = (header(5, 105, ["a"]) + struct.pack("<IB", 105, 2) + lzokay.compress(times)
            + b"".join(struct.pack("<IB", 1, 0) + record() for _ in range(105)))
    assert rtmschema.loads(data).times.tobytes() == times
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data, limits=_budget(budget))
    assert (info.value.path, info.value.offset) == (path, offset)


def test_the_budget_in_mebibytes():
    """From 2**20 bytes on, sizes are told in MiB (to a tenth), below in bytes: a
    16 KiB file's budget is 64 x 16 KiB, exactly 1 MiB."""
    from rtmschema.errors import LimitError
    from rtmschema.limits import Limits

    data = header(5, 2000, ["a", "b"])  # 2000 frames of 2 bones: 1,152,000 bytes
    data += bytes(16384 - len(data))
    with pytest.raises(LimitError) as info:
        rtmschema.loads(data, limits=Limits(memory_bytes=3 * 2**19, memory_floor=2**20 - 1))
    assert info.value.reason == (
        "2000 frames of 2 bones would take about 1.1 MiB to decode; the limit for a file of 16384 bytes is "
        "1.0 MiB (Limits: memory_ratio 64 x its size, at least memory_floor 1048575 bytes, at most "
        "memory_bytes 1.5 MiB)")


def test_decoded_bmtr_data_cannot_change_under_the_checker():
    from dataclasses import FrozenInstanceError

    src = rtmschema.decode(V5).bmtr
    with pytest.raises(FrozenInstanceError):
        src.data.version = 3  # type: ignore[misc]
    with pytest.raises(FrozenInstanceError):
        src.unknown_bones = ()  # type: ignore[misc]


def test_a_bmtr_animation_is_read_only_as_a_plain_one_is():
    anim = rtmschema.loads(V5)
    for name in ("times", "transforms", "displacement"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(anim, name)[0] = 0
    assert anim.version == 5
    assert rtmschema.decode(V5[:6]).animation.version is None  # cut in the version


def test_the_first_text_too_long_is_the_fault():
    data = _file(["a" * 33, "b", "c" * 34], [[I, I, I]], times=[0.0])
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data)
    assert (info.value.path, info.value.offset, info.value.reason) == (
        "bones[0]", 37, "a bone name of 33 bytes; the plain format holds at most 32")
    assert rtmschema.decode(data).animation.bones == ("a" * 32, "b", "c" * 32)


def _look_alikes_after(declared: int) -> bytes:
    """v5, 40 bones, two frames: frame 0 LZO1X with one look-alike of the end
    instruction (11 00 00) early in its stream, frame 1 raw with three right
    after the stream's true end, so that the search for the end meets some
    too early, some too late; frame 0 declares ``declared`` bones."""
    rng = np.random.default_rng(1)
    raw = bytearray(rng.integers(0, 256, 14 * 40, dtype=np.uint8).tobytes())
    raw[20:23] = bytes([0x11, 0, 0])
    stream = lzokay.compress(bytes(raw))
    second = bytearray(b"".join(record(translation=(float(b), 1.0, 2.0)) for b in range(40)))
    for k in range(3):
        second[14 * k + 2:14 * k + 5] = bytes([0x11, 0, 0])  # in the quaternions
    data = (header(5, 2, [f"b{b}" for b in range(40)]) + struct.pack("<IB", 2, 0) + struct.pack("<2f", 0, 1)
            + struct.pack("<IB", declared, 2) + stream + struct.pack("<IB", 40, 0) + bytes(second))
    assert data.index(stream) == 213 and len(re.findall(rb"\x11\x00\x00", data[213:213 + 2 * 560 + 64])) == 5
    return data


def test_lzo_stream_end_found_between_look_alikes():
    with np.errstate(invalid="ignore", over="ignore"):  # the random records: any half floats
        anim = rtmschema.loads(_look_alikes_after(40), skeleton=Skeleton("flat", [(f"b{b}", None) for b in range(40)]))
    assert np.array_equal(anim.transforms[1, 3:, 3], [[-b, 1.0, -2.0] for b in range(3, 40)])
    with pytest.raises(DecodeError) as info:  # 20 bones declared, 40 in the stream
        rtmschema.loads(_look_alikes_after(20))
    assert (info.value.path, info.value.offset, info.value.reason) == (
        "frames[0].data", 213, "LZO1X stream gives more than the 280 bytes declared")


def test_a_short_stream_found_past_a_look_alike():
    """559 bytes (none 0) for 40 bones' 560, with a look-alike of the end early:
    the end is found by the search, and the one zero of padding tells it short."""
    rng = np.random.default_rng(2)
    raw = bytearray(rng.integers(1, 256, 14 * 40 - 1, dtype=np.uint8).tobytes())
    raw[20:23] = bytes([0x11, 0, 0])
    data = (header(5, 1, [f"b{b}" for b in range(40)]) + struct.pack("<IB", 1, 0) + struct.pack("<f", 0)
            + struct.pack("<IB", 40, 2) + lzokay.compress(bytes(raw)))
    with pytest.raises(DecodeError) as info:
        rtmschema.loads(data)
    assert (info.value.path, info.value.offset, info.value.reason) == (
        "frames[0].data", 209, "LZO1X stream gives fewer than the 560 bytes declared")
