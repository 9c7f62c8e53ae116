"""The checker on binarised files: the RTM6xx rules at their paths and offsets,
the plain rules on the converted animation, `rtmschema check` on BMTR files."""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
from conftest import BMTR
from hypothesis import given, settings
from hypothesis import strategies as st
from test_bmtr import needs_bmtr

import rtmschema
from rtmschema import check
from rtmschema.bmtr.writer import build_bmtr, rest_pose
from rtmschema.cli import main
from rtmschema.schema.examples import build_example

BONES = ["pelvis", "spine", "spine1"]


def _file(n_frames: int = 3, quaternions=None, **kw) -> bytes:
    q, t = rest_pose(n_frames, len(BONES))
    if quaternions is not None:
        q = quaternions
    return build_bmtr(kw.pop("bones", BONES), np.linspace(0, 1, n_frames), q, t, **kw)


def _found(data: bytes, **kw) -> set[tuple[str, str]]:
    return {(d.code, d.path) for d in check(data, **kw)}


@pytest.mark.parametrize("version", [3, 4, 5])
@pytest.mark.parametrize("compress", [False, True])
def test_clean_files_of_every_version_are_quiet(version, compress):
    assert check(_file(version=version, compress=compress)) == []


@pytest.mark.parametrize("version", [3, 4, 5])
def test_each_rule_at_its_path_and_offset(version):
    data = _file(version=version, n_bones=9)
    [d] = check(data)
    assert (d.code, d.path, d.offset) == ("RTM601", "header.nBones", 29)
    assert struct.unpack_from("<I", data, d.offset)[0] == 9

    data = _file(4, version=version, frame_bones={1: 5, 3: 1})
    diags = [d for d in check(data) if d.code == "RTM602"]
    assert [d.path for d in diags] == ["frames[1].nElements", "frames[3].nElements"]
    assert [struct.unpack_from("<I", data, d.offset)[0] for d in diags] == [5, 1]
    read = rtmschema.decode(data).bmtr.data  # the poses of the frames before the first of them
    assert read.frame_bones == (3, 5, 3, 1) and read.quaternions.shape == (1, 3, 4) and read.n_frames == 1

    data = _file(version=version, n_times=5)
    [d] = [d for d in check(data) if d.code == "RTM603"]
    assert d.path == "times.nElements" and struct.unpack_from("<I", data, d.offset)[0] == 5

    q, _ = rest_pose(3, 3)
    q[2, 1] = (0.5, 0, 0, 0.5)
    data = _file(quaternions=q, version=version)
    # converted as stored, the bone and its child are scaled: the plain RTM303 sees it too
    assert _found(data) == {("RTM604", "frames[2].components[1].quaternion"),
                            ("RTM303", "frames[2].components[1].transform"),
                            ("RTM303", "frames[2].components[2].transform")}  # fmt: skip
    [d] = [d for d in check(data) if d.code == "RTM604"]
    assert struct.unpack_from("<4h", data, d.offset) == (8192, 0, 0, 8192)  # raw: 42 bytes < 1024
    assert "0.7071" in d.message

    data = _file(version=version) + b"\x01"
    [d] = check(data)
    assert (d.code, d.path, d.offset) == ("RTM606", "frames[3]", len(data) - 1)

    data = bytearray(_file(version=version))
    data[4] = 9
    [d] = check(bytes(data))
    assert (d.code, d.path, d.offset) == ("RTM607", "header.Version", 4)


def test_unknown_bones_are_rtm605_or_with_a_skeleton_rtm401():
    data = _file(bones=["pelvis", "tail", "spine"])
    assert _found(data) == {("RTM605", "bones[1]")}
    with_skeleton = _found(data, skeleton="OFP2_ManSkeleton")
    assert ("RTM401", "bones[1]") in with_skeleton and ("RTM605", "bones[1]") not in with_skeleton


def test_a_corrupt_stream_is_rtm607_at_its_start_and_earlier_frames_are_checked():
    q, _ = rest_pose(3, 3)
    q[0, 0] = (0, 0, 0, 0.5)
    data = bytearray(_file(quaternions=q, compress=True))
    span = rtmschema.decode(bytes(data)).bmtr.data.frame_spans[1]
    data[span.data_offset : span.data_offset + 3] = b"\x11\x00\x00"
    assert _found(bytes(data)) == {
        ("RTM607", "frames[1].data"),
        ("RTM604", "frames[0].components[0].quaternion"),  # frame 0 came before the fault
        ("RTM105", "frames[0].time"),  # the converted animation ends at 0
    }


def test_plain_rules_run_on_the_converted_animation():
    data = build_bmtr(BONES, [0, 0.5, 0.4, 1], *rest_pose(4, 3), displacement=(0, float("nan"), 0))
    assert _found(data) == {("RTM101", "frames[2].time"), ("RTM306", "displacement")}
    diags = {d.code: d for d in check(data)}
    assert struct.unpack_from("<f", data, diags["RTM101"].offset)[0] == pytest.approx(0.4)


@needs_bmtr
@pytest.mark.parametrize("path", BMTR, ids=[p.name for p in BMTR])
def test_corpus_bmtr_files_keep_the_bmtr_rules_quiet(path):
    assert not [d for d in check(path, select="RTM60") if d.code != "RTM605"]


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_check_never_raises_on_mutated_bmtr(data):
    base = build_example({"bmtr": {"version": data.draw(st.sampled_from([3, 4, 5])),
                                   "compress": data.draw(st.booleans())},
                          "properties": [[0.5, "StepSound", ""]]})  # fmt: skip
    buf = bytearray(base)
    for _ in range(data.draw(st.integers(1, 6))):
        buf[data.draw(st.integers(0, len(buf) - 1))] = data.draw(st.integers(0, 255))
    buf = buf[: data.draw(st.integers(0, len(buf)))] + data.draw(st.binary(max_size=20))
    diags = check(bytes(buf))
    assert all(0 <= d.offset <= len(buf) for d in diags)


def test_check_cli_on_bmtr(tmp_path, capsys):
    clean, broken = tmp_path / "clean.rtm", tmp_path / "broken.rtm"
    clean.write_bytes(_file())
    broken.write_bytes(_file(n_frames=4, frame_bones={2: 1}))
    assert main(["check", str(clean)]) == 0
    capsys.readouterr()
    assert main(["check", "--format", "json", str(clean), str(broken)]) == 1
    report = json.loads(capsys.readouterr().out)
    by_path = {f["path"]: f for f in report["files"]}
    assert by_path[str(clean)]["diagnostics"] == []
    codes = {(d["code"], d["path"]) for d in by_path[str(broken)]["diagnostics"]}
    assert ("RTM602", "frames[2].nElements") in codes
    assert main(["check", "--select", "RTM6", str(broken), "--skeleton", "OFP2_ManSkeleton"]) == 1
    assert "RTM602" in capsys.readouterr().out


def test_a_bone_name_count_too_large_for_the_data_is_reported_with_its_value():
    # found by the fuzz generator: RTM601 said "NoOfBones is 0" for a NoOfBones
    # of 2^32-1, the reader having dropped the count when it failed its check
    data = bytearray(_file())
    struct.pack_into("<I", data, 33, 2**32 - 1)
    diags = {d.code: d for d in check(bytes(data))}
    assert set(diags) == {"RTM601", "RTM002"}
    assert diags["RTM601"].message == ("nBones is 3, NoOfBones is 4294967295; "
                                       "expected the same count twice")
    assert (diags["RTM002"].path, diags["RTM002"].offset) == ("header.NoOfBones", 33)


@pytest.mark.parametrize("version", [3, 5])
def test_the_header_count_rules_read_a_bmtr_header_as_a_plain_one(version):
    """RTM208 (no frames), RTM209 (no bones) and RTM403 (a skeleton bone not animated)
    take the counts a BMTR header declares as they take the plain header's."""
    empty = _file(n_frames=0, version=version)
    assert _found(empty) == {("RTM208", "header.nFrames")}
    assert {(d.code, d.offset) for d in check(empty)} == {
        ("RTM208", rtmschema.decode(empty).offset_of(("header", "nFrames")))}
    no_bones = build_bmtr([], np.linspace(0, 1, 3), *rest_pose(3, 0), version=version)
    assert ("RTM209", "header.nBones") in _found(no_bones)
    skeleton = rtmschema.Skeleton("Three", [("pelvis", None), ("spine", "pelvis"),
                                            ("spine1", "spine"), ("head", "spine1")])
    # more frames than bones: nBones, not nFrames, tells whether every name was read
    assert [d.message for d in check(_file(n_frames=5, version=version), skeleton=skeleton,
                                     select="RTM403")] \
        == ["the skeleton 'Three' has 'head', which the file does not animate"]
    # cut short in the bone names: which bones are missing is unknown
    cut = _file(version=version)[:40]
    assert check(cut, skeleton=skeleton, select="RTM403") == []
