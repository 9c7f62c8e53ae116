"""Where a finding's bytes are: ``Decoded.span_of`` in both formats, the
diagnostic's ``offset`` and ``length``, and every output's region inside its file."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np
import pytest

import rtmschema
from rtmschema import check, decode
from rtmschema.bmtr.writer import build_bmtr, rest_pose
from rtmschema.schema.examples import build_example

ROOT = Path(__file__).resolve().parents[1]
BONES = ["pelvis", "spine", "spine1"]


def test_plain_spans_come_from_the_layout():
    data = build_example({"properties": [[0.5, "StepSound", "left"]]})
    decoded = decode(data)
    assert decoded.span_of(("frames", 1, "components", 2, "transform"))[1] == 48
    assert decoded.span_of(("frames", 1, "components", 2, "name"))[1] == 32
    assert decoded.span_of(("frames", 1, "time"))[1] == 4
    assert decoded.span_of(("bones", 2))[1] == 32
    assert decoded.span_of(("displacement",))[1] == 12
    assert decoded.span_of(("properties", 0, "phase"))[1] == 4
    at, length = decoded.span_of(("properties", 0, "name"))  # a u8 length, then the text
    assert (length, data[at:at + length]) == (10, b"\x09StepSound")
    at, length = decoded.span_of(("frames", 1))
    assert at == decoded.offset_of(("frames", 1, "time"))
    assert length == decoded.span_of(("frames", 2))[0] - at


def test_a_truncated_field_spans_the_part_that_is_there():
    data = build_example({})
    whole = decode(data)
    at, _ = whole.span_of(("frames", 2, "components", 1, "transform"))
    cut = decode(data[:at + 20])
    assert cut.span_of(("frames", 2, "components", 1, "transform")) == (at, 20)
    assert cut.span_of(("frames", 3, "time"))[1] == 0  # starts past the end
    [d] = check(data[:at + 20])
    assert (d.code, d.offset, d.length) == ("RTM002", at + 20, 0)  # where the data ends


def test_trailing_bytes_span_what_follows_the_frames():
    data = build_example({}) + b"\1" * 7
    [d] = check(data)
    assert (d.code, d.offset + d.length) == ("RTM003", len(data))
    assert d.length == 7


def _bmtr(**kw) -> bytes:
    q, t = kw.pop("pose", rest_pose(3, len(BONES)))
    return build_bmtr(kw.pop("bones", BONES), np.linspace(0, 1, 3), q, t, **kw)


@pytest.mark.parametrize("compress", [False, True])
def test_bmtr_spans_are_the_stored_fields(compress):
    q, t = rest_pose(3, len(BONES))
    t[1, 2] = (np.inf, 0, 0)
    data = _bmtr(pose=(q, t), bones=["pelvis", "spine", "no_such_bone_at_all"], compress=compress)
    found = {d.code: d for d in check(data)}
    decoded = decode(data)
    frame = decoded.bmtr.data.frame_spans[1]
    transform = found["RTM301"]
    if compress:  # a record inside LZO1X data: the stream that holds it
        assert (transform.offset, transform.length) == (frame.data_offset, frame.stored_size)
    else:  # the 14-byte record, not the plain format's 48-byte matrix
        assert transform.length == 14
    name = found["RTM605"]
    assert data[name.offset:name.offset + name.length] == b"no_such_bone_at_all\0"


def test_bmtr_trailing_bytes_span_what_follows():
    data = _bmtr() + b"\0" * 5
    [d] = [d for d in check(data) if d.code == "RTM606"]
    assert (d.offset, d.length) == (len(data) - 5, 5)


@pytest.fixture(scope="module")
def fuzzed(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("fuzz")
    rtmschema.generate(folder, count=200, seed=0)
    return folder


def test_no_diagnostic_runs_past_its_file(fuzzed):
    """The measured defect: a truncated field got its whole size (RTM002 at
    byteOffset 24550, byteLength 32, in a 24,550-byte file)."""
    at_end = 0
    for path in sorted(fuzzed.glob("*.rtm")):
        size = path.stat().st_size
        for d in check(path):
            assert 0 <= d.offset and 0 <= d.length and d.offset + d.length <= size, (path.name, d)
            at_end += d.offset == size
    assert at_end > 10  # the cases that ran past the end before


def test_sarif_and_json_regions_stay_inside_their_files(fuzzed):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    regions = 0
    for fmt in ("sarif", "json"):
        out = fuzzed.parent / f"report.{fmt}"
        proc = subprocess.run([sys.executable, "-m", "rtmschema", "check", str(fuzzed),
                               "--format", fmt, "-o", str(out)], env=env,
                              capture_output=True, text=True)
        assert proc.returncode == 1, proc.stderr
        doc = json.loads(out.read_text())
        if fmt == "json":
            spans = [(f["path"], d["offset"], d["length"])
                     for f in doc["files"] for d in f["diagnostics"]]
        else:
            (run,) = doc["runs"]
            uris = [a["location"]["uri"] for a in run["artifacts"]]
            spans = []
            for r in run["results"]:
                loc = r["locations"][0]["physicalLocation"]
                path = unquote(urlparse(uris[loc["artifactLocation"]["index"]]).path)
                spans.append((path, loc["region"]["byteOffset"], loc["region"]["byteLength"]))
        sizes = {path: os.path.getsize(path) for path in {p for p, _, _ in spans}}
        past = [(p, at, n) for p, at, n in spans if at + n > sizes[p]]
        assert past == []
        regions += len(spans)
    assert regions > 1000


def test_trailing_bytes_of_more_than_a_frame_span_all_of_them():
    data = build_example({})
    frame = decode(data).span_of(("frames", 1))[0] - decode(data).span_of(("frames", 0))[0]
    longer = data + b"\1" * (2 * frame + 5)  # two frames and five bytes more than declared
    decoded = decode(longer)
    n = decoded.animation.n_frames
    assert decoded.span_of(("frames", n)) == (len(data), 2 * frame + 5)
    assert decoded.span_of(("frames", n - 1))[1] == frame  # a declared frame: its own size
    [d] = check(longer)
    assert (d.code, d.offset, d.length) == ("RTM003", len(data), 2 * frame + 5)


def test_a_fault_at_a_fields_end_spans_nothing():
    data = build_example({})
    decoded = decode(data)
    at, size = decoded.span_of(("frames", 1, "time"))
    assert decoded.span_of(("frames", 1, "time"), at + 1) == (at + 1, size - 1)
    assert decoded.span_of(("frames", 1, "time"), at + size) == (at + size, 0)
    assert decoded.span_of(("frames", 1, "time"), at - 1) == (at - 1, 0)  # before the field: none of it
