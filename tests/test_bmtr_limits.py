"""BMTR memory bounded from the declared counts (rtmschema.limits), and the
spans of BMTR fields (BmtrSource.span_of) that findings' lengths come from."""

from __future__ import annotations

import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rtmschema
from rtmschema.bmtr.writer import build_bmtr, rest_pose
from rtmschema.errors import LimitError
from rtmschema.limits import Limits
from rtmschema.schema import rule_specs
from rtmschema.schema.examples import build_example

ROOT = Path(__file__).resolve().parent.parent


def _file(bones=("pelvis", "spine", "spine1"), n_frames=3, **kw) -> bytes:
    return build_bmtr(list(bones), np.linspace(0, 1, n_frames), *rest_pose(n_frames, len(bones)), **kw)


def _hostile() -> bytes:
    """RTM608's fail example: 6000 frames of 15000 names declared in 50 kB."""
    return build_example(rule_specs()["RTM608"].examples["fail"])


def test_declared_counts_beyond_the_limit_are_refused_before_allocating():
    data = _hostile()
    with pytest.raises(LimitError) as info:
        rtmschema.loads(data)
    err = info.value
    assert (err.path, err.offset) == ("header.nFrames", 21)
    assert "6000 frames of 15000 bones" in err.reason and "64.0 MiB" in err.reason
    assert isinstance(err, rtmschema.DecodeError)
    decoded = rtmschema.decode(data)
    assert isinstance(decoded.error, LimitError) and decoded.animation.n_frames == 0
    assert [(d.code, d.path) for d in rtmschema.check(data) if d.code == "RTM608"] == [("RTM608", "header.nFrames")]


def test_the_limit_is_the_callers():
    data = _file(n_frames=40, bones=[f"b{i}" for i in range(60)])  # 2,400 poses
    assert rtmschema.loads(data).n_frames == 40
    tight = Limits(memory_floor=1, memory_ratio=1)  # the file's own size: too little
    with pytest.raises(LimitError) as info:
        rtmschema.loads(data, limits=tight)
    assert info.value.path == "header.nFrames" and "40 frames of 60 bones" in info.value.reason
    assert isinstance(rtmschema.decode(data, limits=tight).error, LimitError)
    assert rtmschema.loads(data, limits=Limits(memory_floor=1, memory_ratio=1000)).n_frames == 40


def test_a_huge_lzo_array_is_refused_before_decompressing():
    # one v5 LZO1X frame declaring 2**26 poses (940 MB raw) in a 4 MB file: the bytes could
    # hold it at the LZO ratio, the limit (64 MiB floor, 64 x 4 MB = 256 MiB) cannot
    data = bytearray(_file(version=5, compress=True))
    span = rtmschema.decode(bytes(data)).bmtr.data.frame_spans[0]
    struct.pack_into("<I", data, span.offset, 2**26)
    data += bytes(4_000_000)
    with pytest.raises(LimitError) as info:
        rtmschema.loads(bytes(data))
    assert (info.value.path, info.value.offset) == ("frames[0].nElements", span.offset)


def test_arrays_of_counts_the_header_does_not_declare_are_charged_too():
    """Frames whose own count is not the header's bone count are not covered by what the
    header's counts charged: 40 frames of 300,000 poses each, LZO1X from 22 kB of zeros,
    would decompress to 168 MB of a 0.9 MB file; each frame alone is within the limit."""
    import lzokay
    import tracemalloc

    n_frames, poses = 40, 300_000
    head = b"BMTR" + struct.pack("<IB3fIIII", 5, 1, 0, 0, 0, n_frames, 0, 1, 1) + b"a\0" \
        + struct.pack("<II", 0, 0)
    times = struct.pack("<IB", n_frames, 0) + struct.pack(f"<{n_frames}f", *range(n_frames))
    frame = struct.pack("<IB", poses, 2) + lzokay.compress(bytes(14 * poses))
    data = head + times + frame * n_frames
    limit = 16 * 2**20  # four frames' 4.2 MB
    tracemalloc.start()
    try:
        decoded = rtmschema.decode(data, limits=Limits(memory_bytes=limit))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    err = decoded.error
    assert isinstance(err, LimitError) and err.path == "frames[3].nElements"
    assert err.offset == len(head + times) + 3 * len(frame)
    assert "arrays of counts the header does not declare (this one: 300000 bones)" in err.reason
    assert peak < 2 * limit
    # a limit of exactly the header's charge (a name, 40 poses) and four such frames takes four
    charged = 128 + n_frames * 288 + 4 * 14 * poses
    for budget, refused in [(charged, 4), (charged - 1, 3)]:
        err = rtmschema.decode(data, limits=Limits(memory_bytes=budget)).error
        assert isinstance(err, LimitError) and err.path == f"frames[{refused}].nElements"


def test_check_cli_reports_the_limit_without_a_traceback(tmp_path):
    path = tmp_path / "hostile.rtm"
    path.write_bytes(_hostile())
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run([sys.executable, "-m", "rtmschema", "check", str(path)],
                         capture_output=True, text=True, env=env, timeout=60)
    assert run.returncode == 1, run.stderr
    assert "RTM608" in run.stdout and "Traceback" not in run.stderr + run.stdout


# --- spans ------------------------------------------------------------------------


def test_spans_of_bmtr_fields():
    name = "n" * 26  # 27 bytes with its NUL
    data = _file(bones=("pelvis", name, "spine"), version=5)
    src = rtmschema.decode(data).bmtr
    at, length = src.span_of(("bones", 1))
    assert length == 27 and data[at:at + length] == name.encode() + b"\0"
    assert src.offset_of(("bones", 1)) == at
    at, length = src.span_of(("frames", 1, "components", 2))
    assert length == 14 and struct.unpack_from("<4h", data, at) == (0, 0, 0, 16384)
    assert src.span_of(("frames", 1, "components", 2, "transform"))[1] == 14
    assert src.span_of(("frames", 1, "components", 2, "quaternion")) == (at, 8)
    assert src.span_of(("frames", 1, "components", 2, "translation")) == (at + 8, 6)
    assert src.span_of(("header", "nFrames")) == (0x15, 4)
    assert src.span_of(("header", "Version")) == (4, 4)
    assert src.span_of(("displacement",)) == (9, 12)
    t = src.span_of(("frames", 2, "time"))
    assert t[1] == 4 and struct.unpack_from("<f", data, t[0])[0] == 1.0
    assert src.span_of(("frames", 0, "nElements"))[1] == 4
    assert src.span_of(("frames", 0, "compressed"))[1] == 1
    assert src.span_of(("frames", 3)) == (len(data), 0)  # past the last frame: nothing


def test_spans_stop_at_the_end_of_the_data():
    data = _file(bones=("pelvis", "spine"))
    full = rtmschema.decode(data).bmtr
    at, _ = full.span_of(("frames", 2, "components", 1))
    cut = data[:at + 5]
    src = rtmschema.decode(cut).bmtr
    assert rtmschema.decode(cut).error.path.startswith("frames[2]")
    # the fault's field: the part that is there
    offset, length = src.span_of(("frames", 2, "data"))
    assert offset + length == len(cut)
    name_at, _ = full.span_of(("bones", 1))
    short = data[:name_at + 3]  # inside "spine\0"
    src = rtmschema.decode(short).bmtr
    assert src.span_of(("bones", 1)) == (name_at, 3)
    bones_at = src.offset_of(("bones", 0))
    assert src.span_of(("bones", 2)) == (bones_at, len(short) - bones_at)  # not reached: its array's
    nothing = data[:0x15 + 2]  # inside nFrames
    src = rtmschema.decode(nothing).bmtr
    assert src.span_of(("header", "nFrames")) == (0x15, 2)


def test_lzo_spans_are_the_stream():
    data = _file(version=5, compress=True)
    src = rtmschema.decode(data).bmtr
    span = src.data.frame_spans[1]
    assert src.span_of(("frames", 1, "components", 2, "quaternion")) == (span.data_offset, span.stored_size)
    assert src.span_of(("frames", 1, "data")) == (span.data_offset, span.stored_size)
