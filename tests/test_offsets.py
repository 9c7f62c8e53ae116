"""Decoded.offset_of against offsets worked out by hand from the spec's layout,
and its refusal of paths that are not in the bytes."""

from __future__ import annotations

import pytest

import rtmschema
from conftest import make_animation
from rtmschema.errors import TrailingBytesError, TruncatedError

PROPS = (rtmschema.Property(0.0, "ab", "c"), rtmschema.Property(0.5, "d", ""))
# RTM_MDAT (8) Reserved (4) nProperties (4), then phase (4), u8 length + name, u8 length + value
# per property: 16 + (4 + 3 + 2) + (4 + 2 + 1) = 32. RTM_0101 at 32: Vertex 40, nFrames 52,
# nBones 56, 2 names of 32 bytes at 60; frames at 124, 4 + 2 * (32 + 48) = 164 bytes each.
DATA = rtmschema.dumps(make_animation(3, 2, properties=PROPS))
HAND = {
    ("properties", 0, "phase"): 16, ("properties", 0, "name"): 20, ("properties", 0, "value"): 23,
    ("properties", 1, "phase"): 25, ("properties", 1, "name"): 29, ("properties", 1, "value"): 31,
    ("mdat", "nProperties"): 12, ("displacement",): 40, ("header", "nFrames"): 52,
    ("header", "nBones"): 56, ("bones", 0): 60, ("bones", 1): 92,
    ("frames", 0, "time"): 124, ("frames", 0, "components", 0, "name"): 128,
    ("frames", 0, "components", 0, "transform"): 160, ("frames", 1, "time"): 288,
    ("frames", 2, "components", 1, "name"): 452 + 4 + 80, ("frames", 2, "components", 1, "transform"): 568,
}


def test_the_layout_is_as_worked_out():
    assert len(DATA) == 124 + 3 * 164 == 616


@pytest.mark.parametrize("parts", list(HAND), ids=str)
def test_offsets_worked_out_by_hand(parts):
    assert rtmschema.decode(DATA).offset_of(parts) == HAND[parts]


@pytest.mark.parametrize("parts", [
    ("frames", 3, "time"), ("frames", 99), ("frames", -1, "time"), ("bones", 2), ("bones", -1),
    ("frames", 0, "components", 2, "name"), ("frames", 0, "components", -1, "name"),
    ("properties", 2, "phase"), ("frames", 0, "nothing"), ("nothing",), ("frames",),
], ids=str)
def test_paths_outside_the_file_are_refused(parts):
    with pytest.raises(KeyError):
        rtmschema.decode(DATA).offset_of(parts)


def test_a_frame_cut_short_is_still_in_the_file():
    cut = DATA[:300]  # inside frames[1]: its time is there, its second bone is not
    decoded = rtmschema.decode(cut)
    assert decoded.error is not None
    assert decoded.offset_of(("frames", 1, "time")) == 288
    assert decoded.offset_of(("frames", 1, "components", 0, "name")) == 292
    with pytest.raises(KeyError):
        decoded.offset_of(("frames", 1, "components", 1, "name"))  # would start at 372


# No MDAT: names at 28, frames at 28 + 2 * 32 = 92, 164 bytes a frame, 3 frames: 584 bytes.
PLAIN3 = rtmschema.dumps(make_animation(3, 2))
CLAIM = "the header says 3 frames of 2 bones, which take 584 bytes; the data has"


@pytest.mark.parametrize(("data", "error", "path", "offset", "reason", "frames", "bones"), [
    (PLAIN3 + PLAIN3[92:256], TrailingBytesError, "frames[3]", 584,
     "164 bytes after the last declared frame (the header says 3 frames, the file holds 4)", 3, 2),
    (PLAIN3 + PLAIN3[92:420] + b"xy", TrailingBytesError, "frames[3]", 584,
     "330 bytes after the last declared frame (2 whole frames and 2 bytes)", 3, 2),
    (PLAIN3 + b"xyz", TrailingBytesError, "frames[3]", 584,
     "3 bytes after the last declared frame (not a whole frame)", 3, 2),
    (PLAIN3[:30], TruncatedError, "bones[0]", 30,
     f"the data ends 2 bytes into bones[0] (which starts at 0x1C); {CLAIM} 30", 0, 0),
    (PLAIN3[:100], TruncatedError, "frames[0].components[0].name", 100,
     f"the data ends 4 bytes into frames[0].components[0].name (which starts at 0x60); {CLAIM} 100", 0, 2),
    (PLAIN3[:129], TruncatedError, "frames[0].components[0].transform", 129,
     f"the data ends 1 bytes into frames[0].components[0].transform (which starts at 0x80); {CLAIM} 129", 0, 2),
    (PLAIN3[:338], TruncatedError, "frames[1].components[0].transform", 338,
     f"the data ends 46 bytes into frames[1].components[0].transform (which starts at 0x124); {CLAIM} 338", 1, 2),
], ids=["one-more-frame", "frames-and-bytes", "bytes", "in-names", "in-name", "in-matrix", "in-second-frame"])
def test_faults_worked_out_by_hand(data, error, path, offset, reason, frames, bones):
    decoded = rtmschema.decode(data)
    err = decoded.error
    assert (type(err), err.path, err.offset, err.reason) == (error, path, offset, reason)
    assert (decoded.animation.n_frames, decoded.animation.n_bones) == (frames, bones)
    assert decoded.animation.times.tolist() == rtmschema.loads(PLAIN3).times[:frames].tolist()


def test_what_decode_returns_is_frozen():
    import dataclasses

    from test_bmtr_bytes import V5

    for decoded in (rtmschema.decode(PLAIN3), rtmschema.decode(V5)):
        with pytest.raises(dataclasses.FrozenInstanceError):
            decoded.error = None  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        rtmschema.decode(V5).bmtr.skeleton = None  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        rtmschema.decode(V5).bmtr.data.end = 0  # type: ignore[misc]


def test_bmtr_offsets_of_whole_frames():
    from test_bmtr_bytes import V5

    decoded = rtmschema.decode(V5)  # frames[0] at 83, frames[1] at 116, the end at 149
    assert [decoded.offset_of(p) for p in [("frames", 0), ("frames", 1), ("frames", 0, "data"),
                                           ("frames", 2)]] == [83, 116, 88, 149]


@pytest.mark.parametrize(("cut", "path", "reason"), [
    (14, "mdat.nProperties", "expected 4 bytes, the data ends after 2"),
    (17, "properties[0].phase", "expected 4 bytes, the data ends after 1"),
    (20, "properties[0].name", "expected 1 byte, the data ends after 0"),   # its length byte
    (21, "properties[0].name", "expected 2 bytes, the data ends after 0"),  # 'ab'
    (22, "properties[0].name", "expected 2 bytes, the data ends after 1"),
])
def test_mdat_cut_inside_a_field(cut, path, reason):
    err = rtmschema.decode(DATA[:cut]).error
    assert (type(err), err.path, err.offset, err.reason) == (TruncatedError, path, cut, reason)


def test_bmtr_spans_worked_out_by_hand():
    """(offset, length) of fields of test_bmtr_bytes.V5 (its layout is written out
    there), with two bytes after the last frame."""
    from test_bmtr_bytes import V5

    data = rtmschema.decode(V5 + b"xy").bmtr.data
    assert {p: data.span_of(p) for p in [
        ("header", "nFrames"), ("bones", 1), ("keystones", 0, "name"), ("times",), ("frames", 0, "time"),
        ("frames", 0), ("frames", 1), ("frames", 0, "nElements"), ("frames", 0, "compressed"),
        ("frames", 0, "data"), ("frames", 1, "components", 1, "translation"),
        ("frames", 1, "components", 0, "quaternion"), ("frames", 2)]} == {
        ("header", "nFrames"): (21, 4), ("bones", 1): (44, 6), ("keystones", 0, "name"): (62, 2),
        ("times",): (70, 13), ("frames", 0, "time"): (75, 4),
        ("frames", 0): (83, 33), ("frames", 1): (116, 33), ("frames", 0, "nElements"): (83, 4),
        ("frames", 0, "compressed"): (87, 1), ("frames", 0, "data"): (88, 28),
        ("frames", 1, "components", 1, "translation"): (143, 6),
        ("frames", 1, "components", 0, "quaternion"): (121, 8),
        ("frames", 2): (149, 2)}  # past the last frame: what is left


def test_spans_from_a_place_inside_a_field_and_past_the_frames():
    """``at`` inside a field: the rest of it; before it or at the end: nothing.
    Past the last frame: all the bytes after it, more than a frame's worth too."""
    from rtmschema import check
    from rtmschema.schema.examples import build_example

    data = build_example({})  # 3 frames of 3 bones, 856 bytes; frames[1].time at 368
    decoded = rtmschema.decode(data)
    assert decoded.span_of(("frames", 1, "time")) == (368, 4)
    assert [decoded.span_of(("frames", 1, "time"), at=at) for at in (369, 372, 380, 367, 856)] == [
        (369, 3), (372, 0), (380, 0), (367, 0), (856, 0)]
    # a frame is its 244 bytes; one at the end, or past it, is empty
    assert [decoded.span_of(p) for p in [("frames", 1), ("frames", 3), ("frames", 4), ("frames", 4, "time")]] == [
        (368, 244), (856, 0), (1100, 0), (1100, 0)]
    longer = data + bytes(300)  # a whole frame (244 bytes) and 56 more
    assert rtmschema.decode(longer).span_of(("frames", 3)) == (856, 300)
    assert [(d.code, d.path, d.offset, d.length) for d in check(longer)] == [("RTM003", "frames[3]", 856, 300)]
