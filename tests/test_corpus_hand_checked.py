"""The corpus golden file (tests/data/corpus_findings.json) is written by the code
under test, so on its own it catches change, not error. Here its time and name
findings are derived again from the bytes by a reader of a few lines that shares
nothing with rtmschema (struct, and the spec's layout), and a few files are
checked against values read off them by hand."""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import pytest

from conftest import CORPUS, PLAIN, needs_corpus

GOLDEN = json.loads((Path(__file__).parent / "data" / "corpus_findings.json").read_text())
TIME_CODES = {"RTM101", "RTM102", "RTM103", "RTM104", "RTM105"}
NAME_CODES = {"RTM201", "RTM202", "RTM203", "RTM204", "RTM205", "RTM206", "RTM207"}


def read_plain(data: bytes) -> tuple[list[float], list[bytes], list[list[bytes]]]:
    """Frame times, header name fields and per-frame name fields, by the spec:
    [RTM_MDAT, u32 reserved, u32 n, n x (f32, u8 len + name, u8 len + value)]
    RTM_0101, 3 x f32, u32 frames, u32 bones, bones x 32-byte names, then per
    frame an f32 time and per bone a 32-byte name and 12 f32."""
    at = 0
    if data[:8] == b"RTM_MDAT":
        (n,) = struct.unpack_from("<I", data, 12)
        at = 16
        for _ in range(n):
            at += 4
            at += 1 + data[at]
            at += 1 + data[at]
    assert data[at:at + 8] == b"RTM_0101"
    n_frames, n_bones = struct.unpack_from("<II", data, at + 20)
    at += 28
    names = [data[at + 32 * b:at + 32 * b + 32] for b in range(n_bones)]
    at += 32 * n_bones
    times, frame_names = [], []
    for _ in range(n_frames):
        times.append(struct.unpack_from("<f", data, at)[0])
        frame_names.append([data[at + 4 + 80 * b:at + 4 + 80 * b + 32] for b in range(n_bones)])
        at += 4 + 80 * n_bones
    assert at == len(data)
    return times, names, frame_names


def _name(field: bytes) -> bytes:
    return field.split(b"\0", 1)[0]


def _junk(field: bytes) -> bool:
    return b"\0" in field and any(field[field.index(b"\0") + 1:])


def expected_findings(data: bytes) -> dict[str, list[str]]:
    """The time and name findings the schema's rules describe, worked out plainly."""
    times, names, frame_names = read_plain(data)
    out: dict[str, list[str]] = {}

    def add(code: str, path: str) -> None:
        out.setdefault(code, []).append(path)

    finite = [math.isfinite(t) for t in times]
    for i, t in enumerate(times):
        if not finite[i]:
            add("RTM104", f"frames[{i}].time")
        elif not 0 <= t <= 1:
            add("RTM103", f"frames[{i}].time")
        if i and finite[i] and finite[i - 1]:
            if t < times[i - 1]:
                add("RTM101", f"frames[{i}].time")
            elif t == times[i - 1]:
                add("RTM102", f"frames[{i}].time")
    if times and finite[0] and times[0] != 0:
        add("RTM105", "frames[0].time")
    if times and finite[-1] and times[-1] != 1:
        add("RTM105", f"frames[{len(times) - 1}].time")
    seen: dict[bytes, int] = {}
    for b, field in enumerate(names):
        name = _name(field)
        if not name:
            add("RTM204", f"bones[{b}]")
        elif name.lower() in seen:
            add("RTM203", f"bones[{b}]")
        else:
            seen[name.lower()] = b
        if b"\0" not in field:
            add("RTM205", f"bones[{b}]")
        if any(not 0x20 <= c < 0x7F for c in name):
            add("RTM207", f"bones[{b}]")
        if _junk(field) or any(_junk(frame[b]) for frame in frame_names):
            add("RTM206", f"bones[{b}]")
    for f, frame in enumerate(frame_names):
        for b, field in enumerate(frame):
            if _name(field) != _name(names[b]):
                code = "RTM202" if _name(field).lower() == _name(names[b]).lower() else "RTM201"
                add(code, f"frames[{f}].components[{b}].name")
    return {code: sorted(paths) for code, paths in out.items()}


@needs_corpus
@pytest.mark.parametrize("path", PLAIN, ids=[p.name for p in PLAIN])
def test_golden_time_and_name_findings_agree_with_a_plain_reading(path):
    golden = {code: sorted(paths) for code, paths in GOLDEN[path.name].items() if code in TIME_CODES | NAME_CODES}
    assert golden == expected_findings(path.read_bytes())


# Read off the files by hand (a hex viewer and the spec's layout), not by the code above.
HAND = {
    # 14 frames timed 0.5, 1.5, .. 13.5 (seconds, not fractions); 50 bones, junk after every name
    "MoonieFR__MFR_Dogs__RunFront.rtm": (14, 50, 0.5, 13.5, {
        "RTM103": [f"frames[{i}].time" for i in range(1, 14)],
        "RTM105": ["frames[0].time", "frames[13].time"], "RTM206": [f"bones[{b}]" for b in range(50)]}),
    # a single pose at time 0.5: first and last time both off, on frame 0
    "SOCOMD__MODS__PH_HighReady.rtm": (1, 171, 0.5, 0.5, {
        "RTM105": ["frames[0].time", "frames[0].time"], "RTM206": [f"bones[{b}]" for b in range(171)]}),
    # 19 frames 0.05 .. 0.95 in steps of 0.05, clean names
    "SOCOMD__MODS__PH_LowReady.rtm": (19, 66, 0.05, 0.95, {"RTM105": ["frames[0].time", "frames[18].time"]}),
    # two frames at 0 and 1, clean names: nothing to report
    "MoonieFR__MFR_Dogs__WalkFrontRF.rtm": (2, 50, 0.0, 1.0, {}),
}


@needs_corpus
@pytest.mark.parametrize("name", sorted(HAND))
def test_golden_agrees_with_hand_checked_files(name):
    n_frames, n_bones, first, last, findings = HAND[name]
    times, names, _ = read_plain((CORPUS / name).read_bytes())
    assert (len(times), len(names)) == (n_frames, n_bones)
    assert math.isclose(times[0], first, rel_tol=1e-6) and math.isclose(times[-1], last, rel_tol=1e-6)
    assert {code: sorted(paths) for code, paths in GOLDEN[name].items()} == \
        {code: sorted(paths) for code, paths in findings.items()}
