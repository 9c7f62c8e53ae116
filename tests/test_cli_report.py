"""Reports that read well: a fault's explained findings counted, not listed; one line for a
rule's findings at one place over many frames; ``rtmschema rule``."""

from __future__ import annotations

import json
import struct
import subprocess
import sys

import pytest

from rtmschema import check as check_bytes
from rtmschema.checks.present import explain, frame_list, group
from rtmschema.cli import main
from rtmschema.schema import rule_specs
from rtmschema.schema.docs import generate
from rtmschema.schema.examples import build_example

SKEW = [[1, 0, 0], [0.7, 0.7, 0], [0, 0, 1], [0, 0, 0]]


def lying_bones() -> bytes:
    """20 bones and 31 frames, with nBones set to 400: the names run into the frames."""
    data = bytearray(build_example({"bones": [f"b{i}" for i in range(20)],
                                    "times": [i / 30 for i in range(31)]}))
    struct.pack_into("<i", data, len(b"RTM_0101") + 12 + 4, 400)
    return bytes(data)


def skewed() -> bytes:
    """Bone 1 skewed in frames 2..8 and 10 of 11: RTM302 eight times at one place."""
    frames = [*range(2, 9), 10]
    return build_example({"times": [i / 10 for i in range(11)],
                          "transforms": [{"frame": f, "bone": 1, "matrix": SKEW} for f in frames]})


def test_a_lying_count_gives_one_fault_and_says_how_many_it_explains(tmp_path, capsys):
    found = check_bytes(lying_bones())
    kept, _, n = explain(found)
    assert [d.code for d in kept] == ["RTM002"] and n == len(found) - 1 > 1000
    assert {d.code[:4] for d in found} - {"RTM0"} <= {"RTM1", "RTM2", "RTM3", "RTM4"}
    (tmp_path / "lie.rtm").write_bytes(lying_bones())
    assert main(["check", str(tmp_path / "lie.rtm")]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 and " RTM002 error " in lines[0]
    assert lines[0].endswith(f"[{n} findings it explains not listed: --show-explained]")
    assert lines[1].endswith(f"; {n} findings explained by a fault, not listed")
    assert main(["check", "--format", "json", str(tmp_path / "lie.rtm")]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["files"][0]["explained"] == n and doc["summary"]["explained"] == n
    assert [d["code"] for d in doc["files"][0]["diagnostics"]] == ["RTM002"]
    main(["check", "--show-explained", "--show-info", str(tmp_path / "lie.rtm")])
    out = capsys.readouterr().out
    assert out.count(" RTM204 error ") > 300 and "explained" not in out


def test_explains_is_in_the_schema_and_the_docs():
    assert rule_specs()["RTM002"].explains == ("RTM1", "RTM2", "RTM3", "RTM4")
    assert ("Explains: a report lists this finding and only counts the findings of RTM1xx, "
            "RTM2xx, RTM3xx, RTM4xx in the same file") in generate()["rules.md"]


def test_a_rule_at_one_place_over_many_frames_is_one_line(tmp_path, capsys):
    found = check_bytes(skewed())
    assert [d.code for d in found] == ["RTM302"] * 8
    (g,) = group(found)
    assert g.path == "frames[2..8,10].components[1].transform"
    assert g.message == f"{found[0].message} (in 8 frames; frame 2 shown)"
    (tmp_path / "skew.rtm").write_bytes(skewed())
    assert main(["check", str(tmp_path / "skew.rtm")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [f"{tmp_path / 'skew.rtm'}:0x{found[0].offset:X}: RTM302 warning "
                     f"frames[2..8,10].components[1].transform: {g.message}",
                     "1 file checked, 0 clean: 0 errors, 8 warnings, 0 info"]
    # machines get every finding
    main(["check", "--format", "json", str(tmp_path / "skew.rtm")])
    assert len(json.loads(capsys.readouterr().out)["files"][0]["diagnostics"]) == 8


def test_frame_lists():
    assert frame_list([3, 4, 5, 27]) == "3..5,27"
    assert frame_list([9, 1, 2]) == "1,2,9"
    assert frame_list(range(0, 40, 2)) == "0,2,4,6,8,10,12,14,..."
    one = check_bytes(build_example({"transforms": [{"frame": 1, "bone": 0, "matrix": SKEW}]}))
    assert [g.path for g in group(one)] == ["frames[1].components[0].transform"]


def test_rule_command(capsys):
    assert main(["rule", "time-order"]) == 0
    by_slug = capsys.readouterr().out
    assert main(["rule", "rtm101"]) == 0
    assert capsys.readouterr().out == by_slug
    assert by_slug.startswith("## RTM101 time-order\n\n**error** · path `frames[*].time`")
    assert by_slug.rstrip() in generate()["rules.md"]
    assert main(["rule", "--all"]) == 0
    everything = capsys.readouterr().out
    assert [line[3:9] for line in everything.splitlines() if line.startswith("## ")] == list(
        rule_specs())
    assert main(["rule", "--format", "json", "RTM002"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["code"], doc["name"], doc["explains"]) == ("RTM002", "truncated",
                                                           ["RTM1", "RTM2", "RTM3", "RTM4"])


@pytest.mark.parametrize("argv", [["rule", "RTM999"], ["rule"], ["rule", "RTM101", "--all"]])
def test_rule_command_errors(argv):
    proc = subprocess.run([sys.executable, "-m", "rtmschema", *argv], capture_output=True,
                          text=True)
    assert proc.returncode == 2 and proc.stdout == "" and "Traceback" not in proc.stderr
    assert "error: " in proc.stderr.splitlines()[-1]


def padded(n_bones: int) -> bytes:
    """Junk after the NUL of every header name: RTM206 (info, a safe fix) once a bone."""
    bones = [f"b{i}" for i in range(n_bones)]
    data = bytearray(build_example({"bones": bones, "times": [0, 0.5, 1]}))
    for b, name in enumerate(bones):
        data[28 + 32 * b + len(name) + 1] = ord("J")
    return bytes(data)


def _summary(text: str) -> tuple[str, str]:
    *_, hint, summary = text.splitlines()
    return hint, summary


def test_info_a_text_report_does_not_list_is_counted_as_if_it_were(tmp_path):
    """Without --show-info the workers send the info findings as numbers, a rule a file:
    the report's counts (info, fixable, explained) are those of the findings themselves,
    across worker processes, with per-file ignores and severities applied to them."""
    folder = tmp_path / "anims"
    folder.mkdir()
    for name, data in [("a.rtm", padded(4)), ("b.rtm", padded(7)), ("lie.rtm", lying_bones()),
                       ("skew.rtm", skewed())]:
        (folder / name).write_bytes(data)

    def run(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "rtmschema", "check", "-j", "2", *args,
                               str(folder)], capture_output=True, text=True, cwd=tmp_path)

    doc = json.loads(run("--format", "json").stdout)
    found = [d for f in doc["files"] for d in f["diagnostics"]]
    info = sum(d["severity"] == "info" for d in found)
    safe = sum(d["fix"] == "safe" for d in found)
    unsafe = sum(d["fix"] == "unsafe" for d in found)
    explained = doc["summary"]["explained"]
    assert info >= 11 and safe >= 11 and explained > 1000  # RTM206: a bone of a.rtm, b.rtm
    for fmt in ("text", "grouped"):
        hint, summary = _summary(run("--format", fmt).stdout)
        assert hint == (f"[*] {safe} fixable with --fix"
                        + (f" ({unsafe} more with --unsafe-fixes)" if unsafe else ""))
        assert summary == (f"4 files checked, 2 clean: 1 error, 8 warnings, {info} info "
                           f"(not shown: --show-info); {explained} findings explained by a "
                           f"fault, not listed")
    listed = run("--show-info").stdout
    assert listed.count(" RTM206 [*] info ") == info
    assert _summary(listed)[1].startswith(f"4 files checked, 0 clean: 1 error, 8 warnings, {info} info;")

    (tmp_path / "rtmschema.toml").write_text('[per-file-ignores]\n"b.rtm" = ["RTM206"]\n')
    hint, summary = _summary(run().stdout)
    assert f"8 warnings, {info - 7} info (not shown" in summary
    assert hint.startswith(f"[*] {safe - 7} fixable with --fix")
    (tmp_path / "rtmschema.toml").write_text('[severity]\nRTM206 = "warning"\n')
    text = run().stdout
    assert text.count(" RTM206 [*] warning ") == info
    assert f"1 error, {8 + info} warnings, 0 info;" in _summary(text)[1]
    (tmp_path / "rtmschema.toml").write_text('[severity]\ntransform-skew = "info"\n')
    hint, summary = _summary(run().stdout)
    assert f"1 error, 0 warnings, {info + 8} info (not shown" in summary
    assert unsafe == 8 and hint == f"[*] {safe} fixable with --fix (8 more with --unsafe-fixes)"

