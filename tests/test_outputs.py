"""The three report formats, field by field, for several files at once: each SARIF
result points at its own artifact (index, uri, uriBaseId), the JSON and text forms
carry every finding with its file, and an unreadable file is reported in each."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rtmschema.cli import main
from rtmschema.schema.examples import build_example

# RTM101 error at 0x264 (frames[2].time) / RTM102 warning at 0x264
BROKEN = build_example({"times": [0, 0.5, 0.4, 1]})
WARNS = build_example({"times": [0, 0.5, 0.5, 1]})
CLEAN = build_example({})


@pytest.fixture
def files(tmp_path, tmp_path_factory, monkeypatch):
    """In cwd: a.rtm (clean), b c.rtm (an error; a space to quote), sub/d.rtm (a
    warning), lost/gone.rtm (a dangling link: found in its folder, unreadable);
    outside cwd: far.rtm (an error). Returns the arguments naming them."""
    (tmp_path / "sub").mkdir()
    (tmp_path / "lost").mkdir()
    (tmp_path / "a.rtm").write_bytes(CLEAN)
    (tmp_path / "b c.rtm").write_bytes(BROKEN)
    (tmp_path / "sub" / "d.rtm").write_bytes(WARNS)
    (tmp_path / "lost" / "gone.rtm").symlink_to(tmp_path / "nowhere.rtm")
    far = tmp_path_factory.mktemp("elsewhere") / "far.rtm"
    far.write_bytes(BROKEN)
    monkeypatch.chdir(tmp_path)
    return ["a.rtm", "b c.rtm", "sub/d.rtm", "lost", str(far)]


def _check(argv, capsys) -> tuple[int, str]:
    code = main(["check", *argv])
    return code, capsys.readouterr().out


def test_sarif_results_point_at_their_own_artifacts(files, capsys):
    code, out = _check(["--format", "sarif", *files], capsys)
    assert code == 2  # lost/gone.rtm cannot be read
    (run,) = json.loads(out)["runs"]
    far = Path(files[4])
    assert run["originalUriBaseIds"] == {"SRCROOT": {"uri": Path.cwd().as_uri() + "/"}}
    assert [a["location"] for a in run["artifacts"]] == [
        {"uri": "a.rtm", "uriBaseId": "SRCROOT"},
        {"uri": "b%20c.rtm", "uriBaseId": "SRCROOT"},
        {"uri": "sub/d.rtm", "uriBaseId": "SRCROOT"},
        {"uri": "lost/gone.rtm", "uriBaseId": "SRCROOT"},
        {"uri": far.as_uri()},  # outside the base: absolute, no uriBaseId
    ]
    located = [(r["ruleId"], r["level"], r["locations"][0]["physicalLocation"]) for r in run["results"]]
    assert located == [
        ("RTM101", "error", {"artifactLocation": {"uri": "b%20c.rtm", "uriBaseId": "SRCROOT", "index": 1},
                             "region": {"byteOffset": 0x264, "byteLength": 4}}),
        ("RTM102", "warning", {"artifactLocation": {"uri": "sub/d.rtm", "uriBaseId": "SRCROOT", "index": 2},
                               "region": {"byteOffset": 0x264, "byteLength": 4}}),
        ("RTM101", "error", {"artifactLocation": {"uri": far.as_uri(), "index": 4},
                             "region": {"byteOffset": 0x264, "byteLength": 4}}),
    ]
    for r in run["results"]:
        assert r["message"]["text"].startswith("frames[2].time: ")
        assert r["locations"][0]["logicalLocations"] == [{"fullyQualifiedName": "frames[2].time"}]
        assert run["tool"]["driver"]["rules"][r["ruleIndex"]]["id"] == r["ruleId"]
    (invocation,) = run["invocations"]
    assert invocation["executionSuccessful"] is False
    (note,) = invocation["toolExecutionNotifications"]
    assert note["level"] == "error" and note["message"]["text"].startswith("lost/gone.rtm: ")
    assert note["locations"] == [{"physicalLocation": {"artifactLocation": {
        "uri": "lost/gone.rtm", "uriBaseId": "SRCROOT", "index": 3}}}]


def test_sarif_of_readable_files_is_a_successful_execution(files, capsys):
    _, out = _check(["--format", "sarif", "a.rtm"], capsys)
    assert out.startswith('{\n  "$schema": ') and out.endswith("}\n")
    (run,) = json.loads(out)["runs"]
    assert run["results"] == [] and run["invocations"] == [
        {"executionSuccessful": True, "toolExecutionNotifications": []}]


def test_json_carries_every_file_and_finding(files, capsys):
    code, out = _check(["--format", "json", *files], capsys)
    doc = json.loads(out)
    assert code == 2
    finding = {"rule": "time-order", "severity": "error", "code": "RTM101", "path": "frames[2].time",
               "offset": 0x264, "length": 4, "message": "0.4 is lower than the previous time 0.5",
               "fix": "unsafe"}
    by_path = {f["path"]: f for f in doc["files"]}
    assert list(by_path) == ["a.rtm", "b c.rtm", "sub/d.rtm", "lost/gone.rtm", files[4]]
    assert by_path["a.rtm"] == {"path": "a.rtm", "diagnostics": []}
    assert by_path["b c.rtm"] == {"path": "b c.rtm", "diagnostics": [finding]}
    assert by_path[files[4]] == {"path": files[4], "diagnostics": [finding]}
    assert [d["code"] for d in by_path["sub/d.rtm"]["diagnostics"]] == ["RTM102"]
    assert set(by_path["lost/gone.rtm"]) == {"path", "diagnostics", "error"} and by_path["lost/gone.rtm"]["error"]
    assert doc["summary"] == {"files": 5, "clean": 1, "unreadable": 1, "error": 2, "warning": 1, "info": 0,
                              "explained": 0, "fixed": 0}


def test_text_lines_and_summary(files, capsys):
    code, out = _check(files, capsys)
    lines = out.splitlines()
    assert code == 2
    assert lines[0] == "b c.rtm:0x264: RTM101 error frames[2].time: 0.4 is lower than the previous time 0.5"
    assert lines[1].startswith("sub/d.rtm:0x264: RTM102 warning frames[2].time: ")
    assert lines[2].startswith("lost/gone.rtm: cannot be read: ")
    assert lines[3] == f"{files[4]}:0x264: RTM101 error frames[2].time: 0.4 is lower than the previous time 0.5"
    assert lines[4] == "5 files checked, 1 clean: 2 errors, 1 warning, 0 info; 1 file unreadable"
    assert len(lines) == 5


@pytest.mark.parametrize(("argv", "summary"), [
    (["a.rtm"], "1 file checked, 1 clean: 0 errors, 0 warnings, 0 info"),
    (["b c.rtm", "b c.rtm"], "1 file checked, 0 clean: 1 error, 0 warnings, 0 info"),
    (["a.rtm", "b c.rtm", "lost"], "3 files checked, 1 clean: 1 error, 0 warnings, 0 info; 1 file unreadable"),
])
def test_summary_plurals(files, capsys, argv, summary):
    assert _check(argv, capsys)[1].splitlines()[-1] == summary


def test_two_unreadable_files(files, capsys, tmp_path):
    (tmp_path / "lost" / "gone2.rtm").symlink_to(tmp_path / "nowhere2.rtm")
    out = _check(["lost"], capsys)[1]
    assert out.splitlines()[-1] == "2 files checked, 0 clean: 0 errors, 0 warnings, 0 info; 2 files unreadable"


def test_severity_and_diagnostic_values():
    from rtmschema import Diagnostic, Severity

    assert [Severity.parse(s) for s in ("info", "WARNING", "Error")] == [Severity.INFO, Severity.WARNING,
                                                                          Severity.ERROR]
    with pytest.raises(ValueError, match="unknown severity 'fatal'"):
        Severity.parse("fatal")
    assert Severity.ERROR > Severity.WARNING > Severity.INFO and str(Severity.WARNING) == "warning"
    d = Diagnostic("RTM101", "time-order", Severity.ERROR, "m", "frames[1].time", 0x20, ("frames", 1, "time"),
                   length=4)
    assert {d, d} == {d}  # frozen: hashable, and no field can change under a report
    with pytest.raises(AttributeError):
        d.offset = 0  # type: ignore[misc]
    assert d.to_dict() == {"code": "RTM101", "rule": "time-order", "severity": "error", "message": "m",
                           "path": "frames[1].time", "offset": 0x20, "length": 4, "fix": None}


def test_severities_order_by_rank_with_each_other_and_their_texts():
    import operator

    from rtmschema import Severity

    ranked = [Severity.INFO, Severity.WARNING, Severity.ERROR]
    for op in (operator.lt, operator.le, operator.gt, operator.ge):
        for i, a in enumerate(ranked):
            for j, b in enumerate(ranked):
                assert op(a, b) is op(i, j), (op, a, b)
                assert op(a, str(b)) is op(i, j), (op, a, str(b))  # "warning" orders as WARNING
    assert sorted([Severity.ERROR, Severity.INFO, Severity.WARNING]) == ranked
    with pytest.raises(TypeError, match="cannot order a Severity and 'fatal'"):
        Severity.INFO < "fatal"  # noqa: B015
    with pytest.raises(TypeError, match="cannot order a Severity and"):
        Severity.INFO >= []  # noqa: B015


def test_json_layout_and_summary_order(files, capsys):
    _, out = _check(["--format", "json", "a.rtm"], capsys)
    assert out.startswith('{\n  "files": [\n    {\n      "path": "a.rtm",') and out.endswith("}\n")
    assert list(json.loads(out)["summary"]) == ["files", "clean", "unreadable", "error", "warning", "info",
                                                "explained", "fixed"]


def test_text_report_shows_info_unless_told_not_to():
    from rtmschema import Diagnostic, Severity
    from rtmschema.checks import report
    from rtmschema.checks.report import text

    note = Diagnostic("RTM105", "time-bounds", Severity.INFO, "m", "frames[0].time", 4)
    results = [report.FileResult("x.rtm", [note])]
    assert text.render(results).splitlines() == ["x.rtm:0x4: RTM105 info frames[0].time: m",
                                                 "1 file checked, 0 clean: 0 errors, 0 warnings, 1 info"]
    with pytest.raises(TypeError):
        text.render(results, False)  # show_info is keyword-only
    # a file counts as not clean only for what the report shows (issue 14)
    assert text.render(results, show_info=False).splitlines() == [
        "1 file checked, 1 clean: 0 errors, 0 warnings, 1 info (not shown: --show-info)"]


def test_text_report_marks_only_safe_fixes_unless_told():
    from rtmschema import Diagnostic, Severity
    from rtmschema.checks import report
    from rtmschema.checks.report import text

    unsafe = Diagnostic("RTM101", "time-order", Severity.ERROR, "m", "frames[2].time", 4, fix="unsafe")
    results = [report.FileResult("x.rtm", [unsafe])]
    # no mark and no hint: --fix alone would mend nothing (as ruff)
    assert text.render(results).splitlines() == [
        "x.rtm:0x4: RTM101 error frames[2].time: m", "1 file checked, 0 clean: 1 error, 0 warnings, 0 info"]
    assert text.render(results, unsafe_fixes=True).splitlines() == [
        "x.rtm:0x4: RTM101 [*] error frames[2].time: m", "[*] 1 fixable with --fix",
        "1 file checked, 0 clean: 1 error, 0 warnings, 0 info"]


def test_the_explained_count_goes_on_the_fault_not_on_the_first_finding(tmp_path, monkeypatch, capsys):
    """A cut file whose property finding (RTM501, at 0x10) comes before the fault
    (RTM002), which explains the RTM101 of frame 2: the note is the fault's."""
    data = build_example({"properties": [[1.5, "a", "x"]], "times": [0, 0.5, 0.4, 1]})
    (tmp_path / "cut.rtm").write_bytes(data[:-10])
    monkeypatch.chdir(tmp_path)
    phase = "RTM501 warning properties[0].phase: 1.5; expected a finite phase in [0, 1]"
    note = " [1 finding it explains not listed: --show-explained]"
    for fmt, first, fault in (("text", f"cut.rtm:0x10: {phase}", "cut.rtm:0x45A: RTM002 error "),
                              ("grouped", f"  0x10  {phase}", "  0x45A RTM002 error ")):
        lines = _check(["--format", fmt, "cut.rtm"], capsys)[1].splitlines()
        (i,) = [i for i, line in enumerate(lines) if first == line]
        assert lines[i + 1].startswith(fault) and lines[i + 1].endswith(note), fmt


def test_sarif_text_regions_of_config_findings():
    """A config's finding (RTM7xx) has a line and column, from 1; without a column
    the region starts at column 1."""
    from rtmschema import Diagnostic, Severity
    from rtmschema.checks import report
    from rtmschema.checks.report import sarif

    def finding(column):
        return Diagnostic("RTM701", "x", Severity.ERROR, "m", "CfgMoves.a", None, (), line=3, column=column)

    (run,) = json.loads(sarif.render([report.FileResult("config.cpp", [finding(5), finding(None)])]))["runs"]
    assert [r["locations"][0]["physicalLocation"]["region"] for r in run["results"]] == [
        {"startLine": 3, "startColumn": 5}, {"startLine": 3, "startColumn": 1}]
    # a byte region without a length is empty, at its offset; no place at all, no region
    placed = Diagnostic("RTM101", "x", Severity.ERROR, "m", "frames[1].time", 0x20)
    nowhere = Diagnostic("RTM101", "x", Severity.ERROR, "m", "frames", None)
    (run,) = json.loads(sarif.render([report.FileResult("a.rtm", [placed, nowhere])]))["runs"]
    assert [r["locations"][0]["physicalLocation"].get("region") for r in run["results"]] == [
        {"byteOffset": 0x20, "byteLength": 0}, None]



def test_what_fix_did_in_each_format(tmp_path, monkeypatch, capsys):
    """--fix --unsafe-fixes on four files: clean (nothing said), cut (not fixed:
    cannot be read whole), fixable (fixed), read-only (cannot be written)."""
    case = build_example({"bones": ["Zone", "Spine"], "frame_names": [{"frame": 1, "bone": 0, "name": "zone"}]})
    (tmp_path / "clean.rtm").write_bytes(CLEAN)
    (tmp_path / "cut.rtm").write_bytes(build_example({"times": [0, 0.5, 0.4, 1], "raw": {"append_hex": "00"}}))
    (tmp_path / "ro.rtm").write_bytes(case)
    (tmp_path / "ro.rtm").chmod(0o444)
    monkeypatch.chdir(tmp_path)

    def fix(fmt: str) -> str:
        (tmp_path / "fix.rtm").write_bytes(case)
        code, out = _check(["--fix", "--unsafe-fixes", "--format", fmt, "clean.rtm", "cut.rtm", "fix.rtm",
                            "ro.rtm"], capsys)
        assert code == 2  # ro.rtm could not be written
        return out

    not_fixed = ("the file cannot be read whole (1 bytes after the last declared frame (not a whole frame)), "
                 "so it is not fixed")
    doc = json.loads(fix("json"))
    assert [{k: v for k, v in f.items() if k != "diagnostics"} for f in doc["files"]] == [
        {"path": "clean.rtm"},
        {"path": "cut.rtm", "fixed": 0, "not_fixed": not_fixed},
        {"path": "fix.rtm", "fixed": 1},
        {"path": "ro.rtm", "fixed": 0, "unwritable": "the file is read-only"}]
    assert [[d["code"] for d in f["diagnostics"]] for f in doc["files"]] == [[], ["RTM101", "RTM003"], [],
                                                                             ["RTM202"]]
    assert doc["summary"]["fixed"] == 1 and doc["summary"]["clean"] == 2
    case_line = ("RTM202 [*] warning frames[1].components[0].name: 'zone' differs from the header's name "
                 "'Zone' only in letter case (bones[0])")
    tail = ["fixed 1 finding in 1 file", "[*] 2 fixable with --fix",
            "4 files checked, 2 clean: 2 errors, 1 warning, 0 info"]
    assert fix("text").splitlines() == [
        f"cut.rtm: not fixed: {not_fixed}",
        "cut.rtm:0x264: RTM101 [*] error frames[2].time: 0.4 is lower than the previous time 0.5",
        "cut.rtm:0x44C: RTM003 error frames[4]: 1 bytes after the last declared frame (not a whole frame)",
        "ro.rtm: cannot be written, left as it was: the file is read-only",
        f"ro.rtm:0x104: {case_line}", *tail]
    assert fix("grouped").splitlines() == [
        "cut.rtm:", f"  not fixed: {not_fixed}",
        "  0x264 RTM101 [*] error frames[2].time: 0.4 is lower than the previous time 0.5",
        "  0x44C RTM003 error frames[4]: 1 bytes after the last declared frame (not a whole frame)", "",
        "ro.rtm:", "  cannot be written, left as it was: the file is read-only", f"  0x104 {case_line}", "", *tail]


def test_json_summary_counts_a_file_of_info_findings_as_not_clean(tmp_path, monkeypatch, capsys):
    """JSON carries every finding, info too, so its summary counts them whatever
    --show-info says (the text summary counts what it shows)."""
    (tmp_path / "info.rtm").write_bytes(build_example({"times": [0, 0.5, 0.75]}))  # RTM105 info only
    monkeypatch.chdir(tmp_path)
    code, out = _check(["--format", "json", "info.rtm"], capsys)
    doc = json.loads(out)
    assert code == 0 and [d["code"] for d in doc["files"][0]["diagnostics"]] == ["RTM105"]
    assert doc["summary"] == {"files": 1, "clean": 0, "unreadable": 0, "error": 0, "warning": 0, "info": 1,
                              "explained": 0, "fixed": 0}


def test_statistics_ties_in_code_order(tmp_path, monkeypatch, capsys):
    """RTM102 (frame 2) is found before RTM101 (frame 3), once each: equal counts
    are listed by code."""
    (tmp_path / "t.rtm").write_bytes(build_example({"times": [0, 0.5, 0.5, 0.4, 1]}))
    monkeypatch.chdir(tmp_path)
    assert _check(["--statistics", "t.rtm"], capsys) == (
        1, "1\tRTM101\terror  \ttime-order\n1\tRTM102\twarning\ttime-duplicate\n")


def test_json_text_is_indented_json_with_a_line_a_row():
    from rtmschema.checks.report import json_text
    doc = {"a": [1, {"b": []}, {}], "rows": [{"x": [1, 2], "y": "é\n"}, [3]], "n": None,
           "deep": {"rows": [True]}, "lists": [[{"in": "a list"}]]}
    # nothing in rows: exactly json's own indented text, for a list as well
    assert json_text(doc, frozenset()) == json.dumps(doc, indent=2) + "\n"
    assert json_text([doc], frozenset()) == json.dumps([doc], indent=2) + "\n"
    text = json_text(doc, frozenset({"rows"}))
    assert json.loads(text) == doc
    assert text.splitlines()[8:12] == ['  "rows": [', '    {"x": [1, 2], "y": "\\u00e9\\n"},',
                                       '    [3]', '  ],']
    assert '      true' in text.splitlines()  # a key's rows, at any depth
    with pytest.raises(ValueError):
        json_text({"rows": [float("nan")]}, frozenset({"rows"}))
    # a key not a string was written unquoted ({1: 2} as '{\n  1: 2\n}'), not JSON
    for doc in ({1: 2}, {"a": [{None: 1}]}):
        with pytest.raises(TypeError, match="keys must be str"):
            json_text(doc, frozenset())
    assert json.loads(json_text({"rows": [{1: 2}]}, frozenset({"rows"}))) == {"rows": [{"1": 2}]}


def test_reports_write_a_line_a_finding(files, capsys):
    """Each JSON diagnostic and SARIF result is one line, the whole of one object."""
    _, out = _check(["--format", "json", *files], capsys)
    lines = [line for line in out.splitlines() if '"code": ' in line]
    assert len(lines) == 3 and all(json.loads(line.strip().rstrip(","))["code"] for line in lines)
    _, out = _check(["--format", "sarif", *files], capsys)
    lines = [line for line in out.splitlines() if '"ruleId": ' in line]
    (run,) = json.loads(out)["runs"]
    assert [json.loads(line.strip().rstrip(",")) for line in lines] == run["results"]
    assert len(lines) == 3
