"""loads/dumps: values, byte-exact round trips, and errors that name offset and path."""

import struct
import tracemalloc

import numpy as np
import pytest

import rtmschema
from rtmschema import Animation, DecodeError, Property
from rtmschema.errors import SignatureError, TrailingBytesError, TruncatedError

from conftest import CORPUS, best_time, make_animation, needs_corpus, plain_params, reference_time


@needs_corpus
@plain_params()
def test_corpus_round_trip(path):
    data = path.read_bytes()
    anim = rtmschema.loads(data)
    assert rtmschema.dumps(anim) == data
    assert anim.transforms.shape == (anim.n_frames, anim.n_bones, 4, 3)
    assert anim.transforms.dtype == anim.times.dtype == np.float32
    assert all(name and "\0" not in name for name in anim.bones)


@needs_corpus
def test_corpus_values():
    anim = rtmschema.load(CORPUS / "MrClock8163__armaio__animation.rtm")
    assert anim.format == "RTM_0101" and anim.version is None
    assert (anim.n_frames, anim.n_bones) == (2, 4)
    assert anim.times.tolist() == [0.0, 1.0]
    assert anim.displacement.tolist() == [1.0, 3.0, 2.0]
    assert [(p.name, p.value) for p in anim.properties] == [("Step", "Sound"), ("Test", "Prop")]
    assert anim.properties[1].phase == pytest.approx(0.47368422)
    with open(CORPUS / "MoonieFR__MFR_Dogs__SwimFront.rtm", "rb") as f:
        swim = rtmschema.load(f)
    assert (swim.n_frames, swim.n_bones) == (351, 50)
    assert swim.displacement.tolist() == pytest.approx([0, 0, -1.3])
    assert swim.times[0] == 0 and swim.times[-1] == pytest.approx(1.0)


def small_file() -> tuple[bytes, list[tuple[int, int, str]]]:
    """A 2-frame, 2-bone file with properties, and its fields (start, end, path)
    worked out by hand from the spec and the facts note."""
    anim = make_animation(2, 2, properties=[(0.25, "StepSound", ""), (0.5, "Ab", "cde")])
    fields = [(0, 8, "header.Signature"), (8, 12, "mdat.Reserved"), (12, 16, "mdat.nProperties")]
    at = 16
    for i, (name, value) in enumerate([("StepSound", ""), ("Ab", "cde")]):
        fields += [(at, at + 4, f"properties[{i}].phase"),
                   (at + 4, at + 5 + len(name), f"properties[{i}].name"),
                   (at + 5 + len(name), at + 6 + len(name) + len(value), f"properties[{i}].value")]
        at += 6 + len(name) + len(value)
    fields += [(at, at + 8, "header.Signature"), (at + 8, at + 20, "displacement"),
               (at + 20, at + 24, "header.nFrames"), (at + 24, at + 28, "header.nBones")]
    at += 28
    for b in range(2):
        fields.append((at, at + 32, f"bones[{b}]"))
        at += 32
    for f in range(2):
        fields.append((at, at + 4, f"frames[{f}].time"))
        at += 4
        for b in range(2):
            fields += [(at, at + 32, f"frames[{f}].components[{b}].name"),
                       (at + 32, at + 80, f"frames[{f}].components[{b}].transform")]
            at += 80
    data = rtmschema.dumps(anim)
    assert len(data) == at
    return data, fields


def test_truncation_at_every_byte():
    data, fields = small_file()
    for cut in range(len(data)):
        with pytest.raises(TruncatedError) as info:
            rtmschema.loads(data[:cut])
        err = info.value
        # The field that holds byte `cut` is the one the data ends in (or before).
        want = next(path for start, end, path in fields if start <= cut < end)
        assert (err.offset, err.path) == (cut, want), cut
        assert isinstance(err, DecodeError) and isinstance(err, rtmschema.RtmError)


def test_decode_keeps_what_was_read_before_the_fault():
    data, _ = small_file()
    decoded = rtmschema.decode(data[:-10])
    assert isinstance(decoded.error, TruncatedError)
    assert decoded.error.path == "frames[1].components[1].transform"
    assert decoded.animation.n_frames == 1 and decoded.animation.n_bones == 2
    assert decoded.offset_of(("frames", 1, "time")) == len(data) - 4 - 2 * 80


def test_trailing_bytes():
    anim = make_animation(10, 3)
    data = rtmschema.dumps(anim)
    more = rtmschema.dumps(make_animation(12, 3))
    frame = 4 + 80 * 3
    with pytest.raises(TrailingBytesError) as info:
        rtmschema.loads(data + more[-2 * frame:])
    assert info.value.offset == len(data)
    assert "header says 10 frames, the file holds 12" in str(info.value)
    assert f"{2 * frame} bytes" in str(info.value)
    with pytest.raises(TrailingBytesError, match="7 bytes after the last declared frame"):
        rtmschema.loads(data + bytes(7))


def test_wrong_signature():
    data = rtmschema.dumps(make_animation(1, 1))
    with pytest.raises(SignatureError) as info:
        rtmschema.loads(b"RTM_0102" + data[8:])
    assert (info.value.offset, info.value.path) == (0, "header.Signature")
    assert "RTM_0102" in str(info.value)
    for data, error, offset in [(b"XYZ", SignatureError, 0), (b"", TruncatedError, 0),
                                (b"R", TruncatedError, 1), (b"RTM_", TruncatedError, 4)]:
        # a short prefix of a signature is a cut file; anything else is not an RTM file
        with pytest.raises(error) as info:
            rtmschema.loads(data)
        assert (type(info.value), info.value.path, info.value.offset) == (error, "header.Signature", offset)


@pytest.mark.parametrize("frames,bones", [(2**32 - 1, 1), (1, 2**32 - 1), (2**31 - 1, 2**31 - 1)])
def test_lying_counts_fail_at_once_without_allocating(frames, bones):
    data = bytearray(rtmschema.dumps(make_animation(1, 1)))
    struct.pack_into("<II", data, 20, frames, bones)
    data = bytes(data[:100])
    tracemalloc.start()
    with pytest.raises(TruncatedError) as info:
        rtmschema.loads(data)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1_000_000

    def refused():
        with pytest.raises(TruncatedError):
            rtmschema.loads(data)

    # about 0.1 reference units (conftest.reference_time): a 10x slower refusal fails
    assert best_time(refused) < 0.5 * reference_time()
    assert info.value.offset == 100
    assert f"says {frames} frames" in str(info.value)


def test_mdat_lying_property_count():
    data = bytearray(rtmschema.dumps(make_animation(1, 1, properties=[(0.5, "a", "b")])))
    struct.pack_into("<I", data, 12, 2**32 - 1)
    with pytest.raises(TruncatedError) as info:
        rtmschema.loads(bytes(data))
    assert info.value.path.startswith("properties[")


def test_new_animation_writes_zero_padding_and_mdat_only_with_properties():
    anim = Animation(("Pelvis",), np.zeros(1, np.float32), np.zeros((1, 1, 4, 3), np.float32))
    data = rtmschema.dumps(anim)
    assert type(data) is bytes
    assert data[:8] == b"RTM_0101" and data[28:60] == b"Pelvis" + bytes(26)
    with_props = rtmschema.dumps(Animation(anim.bones, anim.times, anim.transforms,
                                           properties=[Property(0.5, "StepSound", "")]))
    assert with_props[:8] == b"RTM_MDAT"
    assert with_props[8:16] == struct.pack("<II", 0, 1)
    assert with_props[16:20] == struct.pack("<f", 0.5) and with_props[20:30] == b"\x09StepSound"
    assert with_props[31:] == data


def test_junk_after_nul_survives_and_edits_drop_it():
    data = bytearray(rtmschema.dumps(make_animation(2, 2)))
    data[28 + 6:28 + 10] = b"junk"  # after "Bone0\0" in the header
    anim = rtmschema.loads(bytes(data))
    assert anim.bones == ("Bone0", "Bone1")
    assert rtmschema.dumps(anim) == bytes(data)
    renamed = Animation(("Hips", "Bone1"), anim.times, anim.transforms)
    assert b"junk" not in rtmschema.dumps(renamed)


def test_odd_floats_are_bit_exact():
    nan = np.frombuffer(struct.pack("<I", 0x7FA00001), np.float32)[0]  # signalling, payload
    times = np.array([-0.0, np.inf, nan], np.float32)
    anim = make_animation(3, 1, times=times, displacement=np.array([-0.0, nan, -np.inf], np.float32))
    back = rtmschema.loads(rtmschema.dumps(anim))
    assert back.times.tobytes() == times.tobytes()
    assert back == anim


@pytest.mark.parametrize("kwargs,message", [
    (dict(times=np.zeros(3, np.float64)), "times must be float32"),
    (dict(times=np.zeros((3, 1), np.float32)), "times must have shape"),
    (dict(transforms=np.zeros((3, 2, 3, 3), np.float32)), r"transforms must have shape \(3, 2, 4, 3\)"),
    (dict(transforms=np.zeros((2, 2, 4, 3), np.float32)), "transforms must have shape"),
    (dict(displacement=[0, 0]), "displacement must have shape"),
    (dict(bones=("A" * 33, "B")), "33 bytes, the field holds 32"),
    (dict(bones=("A\0B", "B")), "contains a NUL"),
    (dict(bones=("B", "A" * 33)), r"bones\[1\] 'A+' is 33 bytes"),
    (dict(bones=("B", "", "A\0")), r"bones\[2\] 'A\\x00' contains a NUL"),
    (dict(bones="AB"), r"bones must be a sequence of names, not one str \('AB'\)"),
    (dict(bones=("Ā", "B")), "not latin-1"),
    (dict(properties=[(0.5, "x" * 256, "")]), "at most 255"),
    (dict(properties=[("half", "x", "")]), "phase"),
    (dict(properties=[(1e300, "x", "")]), r"properties\[0\]\.phase 1e\+300 is not a float32"),
    (dict(times=[0, 0.5, 1e39]), "times holds a finite value beyond float32's range"),
    (dict(displacement=[0, -1e300, 0]), "displacement holds a finite value beyond float32's range"),
])
def test_animation_rejects_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        make_animation(3, 2, **kwargs)


def test_dump_is_atomic(tmp_path, monkeypatch):
    target = tmp_path / "a.rtm"
    target.write_bytes(b"old contents")
    anim = make_animation(2, 2)

    def fail(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("os.fsync", fail)
    with pytest.raises(OSError, match="No space"):
        rtmschema.dump(anim, target)
    assert target.read_bytes() == b"old contents"
    assert [p.name for p in tmp_path.iterdir()] == ["a.rtm"]
    monkeypatch.undo()
    rtmschema.dump(anim, target)
    assert rtmschema.load(target) == anim
    assert [p.name for p in tmp_path.iterdir()] == ["a.rtm"]


def test_walker_reports_a_wrong_constant_as_a_signature_error():
    from rtmschema import grammar
    from rtmschema.walk import Walk

    with pytest.raises(SignatureError) as info:
        Walk(b"RTM_MDAX" + bytes(8)).read(grammar.RtmMdat, 0)
    assert (info.value.offset, info.value.path) == (0, "header.Signature")
    assert "b'RTM_MDAX'" in str(info.value)


# --- what mutation found the codec's tests missed ---

def _with_mdat(reserved: int = 0) -> bytes:
    anim = make_animation(2, 2, properties=[(0.5, "step", "a"), (1.0, "", "b")])
    data = bytearray(rtmschema.dumps(anim))
    struct.pack_into("<I", data, 8, reserved)  # not 0: kept as it was, byte for byte
    return bytes(data)


def test_an_mdat_block_kept_as_read_and_rebuilt_when_the_properties_change():
    data = _with_mdat(reserved=7)
    anim = rtmschema.loads(data)
    assert rtmschema.dumps(anim) == data  # the block as read, its Reserved of 7 with it
    changed = Animation(anim.bones, anim.times, anim.transforms, anim.displacement,
                        properties=anim.properties[:1], preserved=anim.preserved)
    again = rtmschema.loads(rtmschema.dumps(changed))
    assert again.properties == ((0.5, "step", "a"),)
    assert rtmschema.dumps(changed)[8:12] == b"\0\0\0\0"  # rebuilt: Reserved 0


def test_a_second_mdat_signature_is_a_wrong_signature_not_a_short_file():
    data = _with_mdat()
    start = data.index(b"RTM_0101")
    with pytest.raises(SignatureError) as info:
        rtmschema.loads(data[:start] + b"RTM_MDAT" + data[start + 8:])
    assert info.value.offset == start and info.value.parts == ("header", "Signature")


def test_a_bone_name_of_32_bytes_without_nul():
    anim = make_animation(2, 3)
    data = bytearray(rtmschema.dumps(anim))
    data[28:60] = b"n" * 32  # bones[0], no NUL: the field holds 32 bytes of name
    decoded = rtmschema.decode(bytes(data))
    assert decoded.animation.bones[0] == "n" * 32 and decoded.animation.bones[1:] == anim.bones[1:]


def test_decoded_arrays_are_read_only():
    """Not merely flagged: numpy lets an array that owns its memory be set writeable
    again, and a BMTR animation edited so was written back with its old poses."""
    for data in (rtmschema.dumps(make_animation(2, 2)), _with_mdat(), rtmschema.dumps(make_animation(2, 0)),
                 rtmschema.dumps(Animation(("pelvis",), np.zeros(2, np.float32),
                                           np.tile(np.eye(4, 3, dtype=np.float32), (2, 1, 1, 1))),
                                 format="BMTR")):
        anim = rtmschema.loads(data)
        for arr in (anim.times, anim.transforms, anim.displacement):
            assert not arr.flags.writeable
            with pytest.raises(ValueError, match="cannot set WRITEABLE flag"):
                arr.flags.writeable = True


def test_decode_and_loads_take_skeleton_by_name_and_limits_only_by_name():
    from rtmschema.limits import Limits

    data = rtmschema.dumps(make_animation(2, 2))
    assert rtmschema.decode(data, skeleton="OFP2_ManSkeleton").error is None
    assert rtmschema.loads(data, skeleton="OFP2_ManSkeleton").n_bones == 2
    for fn in (rtmschema.decode, rtmschema.loads):
        with pytest.raises(TypeError):
            fn(data, None, Limits())


def test_load_takes_limits_only_by_name(tmp_path):
    from rtmschema.limits import Limits

    path = tmp_path / "a.rtm"
    rtmschema.dump(make_animation(2, 2), path)
    assert rtmschema.load(path, limits=Limits()).n_bones == 2
    with pytest.raises(TypeError):
        rtmschema.load(path, None, Limits())


def test_a_wrong_signature_shows_the_eight_bytes_found():
    data = b"RTM_0102" + rtmschema.dumps(make_animation(2, 2))[8:]
    with pytest.raises(SignatureError) as info:
        rtmschema.loads(data)
    assert info.value.reason == "expected b'RTM_0101' or b'RTM_MDAT', found b'RTM_0102'"


def _rotations(n_frames: int, n_bones: int) -> Animation:
    """Identity rotations, moved about: matrices BMTR can hold."""
    transforms = np.tile(np.eye(4, 3, dtype=np.float32), (n_frames, n_bones, 1, 1))
    transforms[:, :, 3] = np.arange(n_frames * n_bones * 3, dtype=np.float32).reshape(n_frames, n_bones, 3)
    return make_animation(n_frames, n_bones, transforms=transforms)


def test_the_bmtr_version_dumps_chooses():
    plain = _rotations(3, 2)
    assert rtmschema.dumps(plain, "BMTR")[4:8] == struct.pack("<I", 5)  # a plain animation: 5
    assert rtmschema.dumps(plain, "BMTR", 3)[4:8] == struct.pack("<I", 3)
    v4 = rtmschema.loads(rtmschema.dumps(plain, "BMTR", 4))
    assert v4.version == 4 and rtmschema.dumps(v4, "BMTR")[4:8] == struct.pack("<I", 4)  # its own
    assert rtmschema.dumps(v4, "BMTR", 5)[4:8] == struct.pack("<I", 5)


def test_dumps_refuses_a_matrix_that_is_no_rotation_unless_asked_to_mend_it(tmp_path):
    from rtmschema.errors import EncodeError

    anim = _rotations(2, 2)
    transforms = anim.transforms.copy()
    transforms[1, 1, 0] *= 2  # a scaled X axis: no rotation
    scaled = Animation(anim.bones, anim.times, transforms)
    with pytest.raises(EncodeError):
        rtmschema.dumps(scaled, "BMTR")
    with pytest.raises(EncodeError):
        rtmschema.dump(scaled, tmp_path / "a.rtm", "BMTR")
    assert not (tmp_path / "a.rtm").exists()
    assert rtmschema.dumps(scaled, "BMTR", orthonormalize=True)[:4] == b"BMTR"


def test_plain_size_is_the_size_dumps_writes():
    from rtmschema.codec import plain_size

    for anim in (make_animation(3, 2), rtmschema.loads(_with_mdat())):
        assert plain_size(anim) == len(rtmschema.dumps(anim))


def test_dumps_and_dump_take_their_arguments_by_name(tmp_path):
    anim = _rotations(2, 2)
    data = rtmschema.dumps(anim, format="BMTR", version=4, skeleton="OFP2_ManSkeleton", orthonormalize=False)
    assert data[:8] == b"BMTR" + struct.pack("<I", 4)
    rtmschema.dump(anim, tmp_path / "a.rtm", format="BMTR", version=3, skeleton=None)
    assert (tmp_path / "a.rtm").read_bytes()[:8] == b"BMTR" + struct.pack("<I", 3)
    # a plain animation that names a version still binarises as v5: the version is a BMTR file's
    plain = Animation(anim.bones, anim.times, anim.transforms, version=4)
    assert rtmschema.dumps(plain, "BMTR")[4:8] == struct.pack("<I", 5)


def test_decode_and_loads_take_bytes_like_data_only():
    """Anything with the buffer protocol is data; anything else is a TypeError, not
    what bytes() makes of it: an int is that many zero bytes (loads(2**40) would
    allocate a TiB), a pathlib.Path its own spelling read as the file's bytes."""
    import pathlib

    data = rtmschema.dumps(make_animation(2, 2))
    for same in (bytearray(data), memoryview(data), np.frombuffer(data, np.uint8)):
        assert rtmschema.loads(same) == rtmschema.loads(data)
        assert rtmschema.decode(same).error is None
    tracemalloc.start()
    try:
        for bad in (2**24, 1.5, None, [82, 84, 77], "walk.rtm", pathlib.Path("walk.rtm")):
            for fn in (rtmschema.loads, rtmschema.decode):
                with pytest.raises(TypeError, match=f"expected bytes-like data, got {type(bad).__name__}"):
                    fn(bad)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20
    with pytest.raises(TypeError, match=r"\(a path or a file object: load\(\) reads it\)"):
        rtmschema.loads(pathlib.Path("walk.rtm"))


def test_limits_of_another_kind_are_a_type_error_up_front(tmp_path):
    """A plain file needs no memory limit, so limits=5 passed for one and failed for
    a BMTR file or a path (AttributeError: 'int' object has no attribute 'file_bytes')."""
    data = rtmschema.dumps(make_animation(2, 2))
    path = tmp_path / "a.rtm"
    path.write_bytes(data)
    for limits in (5, {"file_bytes": 1}, "64MiB"):
        for call in (lambda: rtmschema.loads(data, limits=limits), lambda: rtmschema.decode(data, limits=limits),
                     lambda: rtmschema.load(path, limits=limits), lambda: rtmschema.check(data, limits=limits),
                     lambda: rtmschema.check(tmp_path, limits=limits)):
            with pytest.raises(TypeError, match="limits must be a rtmschema.limits.Limits"):
                call()
