"""``rtmschema check``'s settings: [tool.rtmschema] / rtmschema.toml, every key, and the
flags that override them, through the real CLI."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from rtmschema.cli import main
from rtmschema.cli.check import workers
from rtmschema.schema.examples import build_example
from rtmschema.schema.settings import SettingsError, settings_schema, validate

DOCS = Path(__file__).resolve().parent.parent / "docs"
ROOT = Path(__file__).resolve().parent.parent

CLEAN = build_example({})
BROKEN = build_example({"times": [0, 0.5, 0.4, 1]})        # RTM101 error at 0x264
WARNS = build_example({"times": [0, 0.5, 0.5, 1]})         # RTM102 warning at 0x264
INFO = build_example({"times": [0.25, 0.5, 1]})            # RTM105 info


@pytest.fixture
def proj(tmp_path, monkeypatch):
    """A project: pyproject.toml (no table yet), anims/{broken,warns,clean}.rtm,
    anims/legacy/old.rtm (broken); cwd is the project."""
    (tmp_path / "anims" / "legacy").mkdir(parents=True)
    (tmp_path / "anims" / "broken.rtm").write_bytes(BROKEN)
    (tmp_path / "anims" / "warns.rtm").write_bytes(WARNS)
    (tmp_path / "anims" / "clean.rtm").write_bytes(CLEAN)
    (tmp_path / "anims" / "legacy" / "old.rtm").write_bytes(BROKEN)
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "anims"\n')
    monkeypatch.chdir(tmp_path)
    return tmp_path


def configure(proj: Path, body: str, name: str = "pyproject.toml") -> Path:
    path = proj / name
    head = "[tool.rtmschema]\n" if name == "pyproject.toml" else ""
    path.write_text(head + body)
    return path


def check(argv, capsys):
    code = main(["check", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def codes(out: str) -> list[str]:
    return re.findall(r"^\S+:0x[0-9A-F]+: (RTM\d{3}) ", out, re.M)


def findings(out: str) -> list[tuple[str, str]]:
    return re.findall(r"^(\S+):0x[0-9A-F]+: (RTM\d{3}) ", out, re.M)


# --- the configuration file -----------------------------------------------------------------


def test_pyproject_table_is_found_above_the_checked_paths(proj, capsys):
    configure(proj, 'ignore = ["RTM101"]\n')
    code, out, _ = check(["anims"], capsys)
    assert code == 0 and codes(out) == ["RTM102"]
    code, out, _ = check(["--isolated", "anims"], capsys)
    assert code == 1 and sorted(codes(out)) == ["RTM101", "RTM101", "RTM102"]


def test_a_pyproject_without_the_table_is_passed_over(proj, capsys):
    configure(proj, 'ignore = ["RTM1"]\n')
    (proj / "anims" / "pyproject.toml").write_text('[project]\nname = "inner"\n')
    code, out, _ = check(["anims/broken.rtm"], capsys)
    assert code == 0 and codes(out) == []


def test_rtmschema_toml_wins_over_pyproject_in_its_folder(proj, capsys):
    configure(proj, 'ignore = ["RTM1"]\n')
    configure(proj, 'select = ["RTM102"]\n', "rtmschema.toml")
    code, out, _ = check(["anims"], capsys)
    assert code == 0 and codes(out) == ["RTM102"]
    # --config names the file: here the pyproject.toml
    code, out, _ = check(["--config", "pyproject.toml", "anims"], capsys)
    assert codes(out) == []


@pytest.mark.parametrize("body, message", [
    ('selec = ["RTM1"]\n', "tool.rtmschema.selec: unknown key (did you mean 'select'?)"),
    ('select = "RTM1"\n', "tool.rtmschema.select: expected a list of strings, got a string"),
    ('ignore = ["RTM9"]\n', "tool.rtmschema.ignore[0]: 'RTM9' is no rule code, prefix or slug"),
    ('strict = 1\n', "tool.rtmschema.strict: expected true or false, got an integer"),
    ('format = "xml"\n', "tool.rtmschema.format: 'xml' is not one of text, grouped, json, sarif"),
    ('[tool.rtmschema.severity]\nRTM1 = "error"\n', "tool.rtmschema.severity.RTM1: a severity is "
                                                   "set per rule"),
    ('[tool.rtmschema.severity]\nRTM101 = "fatal"\n', "tool.rtmschema.severity.RTM101: 'fatal' is "
                                                     "not one of error, warning, info"),
    ('[tool.rtmschema.per-file-ignores]\n"a/*" = "RTM1"\n',
     "tool.rtmschema.per-file-ignores.'a/*': expected a list of strings"),
    ('select = [\n', "not valid TOML"),
])
def test_configuration_errors_name_the_file_and_key(proj, body, message, capsys):
    path = configure(proj, body)
    code, out, err = check(["anims"], capsys)
    assert code == 2 and out == ""
    (line,) = err.splitlines()
    assert line.startswith(f"rtmschema: error: {path}: ") and message in line, line


def test_a_configuration_error_is_one_line_from_the_process(proj):
    configure(proj, 'ignore = ["RTM9"]\n', "rtmschema.toml")
    proc = subprocess.run([sys.executable, "-m", "rtmschema", "check", "anims"],
                          capture_output=True, text=True, cwd=proj)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == (f"rtmschema: error: {proj / 'rtmschema.toml'}: ignore[0]: 'RTM9' is no "
                           "rule code, prefix or slug (codes look like RTM101, RTM1 is every "
                           "RTM1xx, slugs like time-order; ALL is every rule)\n")


def test_show_settings_says_where_each_value_came_from(proj, capsys):
    path = configure(proj, 'ignore = ["RTM2"]\nformat = "grouped"\n')
    code, out, _ = check(["--show-settings", "--select", "RTM1", "--strict", "anims"], capsys)
    assert code == 0
    lines = dict(re.findall(r"^(\S+)\s+= (.*?)\s+# (.*)$", out, re.M) and
                 [(m[0], (m[1], m[2])) for m in re.findall(r"^(\S+)\s+= (.*?)\s+# (.*)$", out, re.M)])
    assert lines["select"] == ('["RTM1"]', "command line (--select)")
    assert lines["ignore"] == ('["RTM2"]', f"{path} [tool.rtmschema]")
    assert lines["format"] == ('"grouped"', f"{path} [tool.rtmschema]")
    assert lines["strict"] == ("true", "command line (--strict)")
    assert lines["exclude"] == ("[]", "default")
    assert f"configuration: {path}" in out
    assert "rules (5): RTM101, RTM102, RTM103, RTM104, RTM105" in out
    assert set(lines) == set(settings_schema())


def test_cli_select_replaces_extend_select_adds_to_the_configured_choice(proj, capsys):
    configure(proj, 'select = ["RTM102"]\n')
    assert codes(check(["anims"], capsys)[1]) == ["RTM102"]
    assert sorted(codes(check(["--extend-select", "time-order", "anims"], capsys)[1])) == [
        "RTM101", "RTM101", "RTM102"]
    assert codes(check(["--select", "RTM101", "anims/warns.rtm"], capsys)[1]) == []
    # the more specific selector wins within a level; the command line's level comes last
    configure(proj, 'ignore = ["RTM1"]\nextend-select = ["RTM102"]\n')
    assert codes(check(["anims"], capsys)[1]) == ["RTM102"]
    assert sorted(codes(check(["--extend-select", "RTM101", "anims"], capsys)[1])) == [
        "RTM101", "RTM101", "RTM102"]


def test_per_file_ignores_by_path_and_by_name(proj, capsys):
    configure(proj, '[tool.rtmschema.per-file-ignores]\n"anims/legacy/*.rtm" = ["RTM1"]\n'
                    '"warns.rtm" = ["time-duplicate"]\n')
    code, out, _ = check(["anims"], capsys)
    assert findings(out) == [("anims/broken.rtm", "RTM101")]
    # patterns are relative to the configuration's folder, not to the current one
    code, out, _ = check([str(proj / "anims")], capsys)
    assert [code for _, code in findings(out)] == ["RTM101"]


def test_exclude_extend_exclude_and_force_exclude(proj, capsys):
    configure(proj, 'exclude = ["legacy"]\n')
    assert [p for p, _ in findings(check(["anims"], capsys)[1])] == [
        "anims/broken.rtm", "anims/warns.rtm"]
    assert "1 file checked" in check(["anims/legacy/old.rtm"], capsys)[1]   # named: checked
    assert "0 files checked" in check(["--force-exclude", "anims/legacy/old.rtm"], capsys)[1]
    assert "2 files checked" in check(["anims/**/*.rtm", "--extend-exclude", "broken*"],
                                      capsys)[1]
    # --exclude replaces the configured patterns
    out = check(["--exclude", "warns.rtm,clean.rtm", "anims"], capsys)[1]
    assert [p for p, _ in findings(out)] == ["anims/broken.rtm", "anims/legacy/old.rtm"]
    configure(proj, 'exclude = ["anims/**/old.rtm"]\n')
    assert "3 files checked" in check(["anims"], capsys)[1]


def test_severity_overrides(proj, capsys):
    configure(proj, '[tool.rtmschema.severity]\ntime-duplicate = "error"\nRTM101 = "info"\n')
    code, out, _ = check(["anims/warns.rtm"], capsys)
    assert code == 1 and "RTM102 error frames[2].time" in out
    code, out, _ = check(["anims/broken.rtm"], capsys)
    assert code == 0 and codes(out) == []            # an info finding: counted, not listed
    assert "0 errors, 0 warnings, 1 info (not shown: --show-info)" in out
    (proj / "info.rtm").write_bytes(INFO)
    configure(proj, '[tool.rtmschema.severity]\nRTM105 = "warning"\n')
    assert codes(check(["info.rtm"], capsys)[1]) == ["RTM105"]


def test_skeleton_from_the_configuration_folder(proj, capsys):
    (proj / "cfg").mkdir()
    (proj / "cfg" / "model.cfg").write_text(
        'class CfgSkeletons { class Rig { skeletonInherit = ""; '
        'skeletonBones[] = {"Pelvis", "", "Spine", "Pelvis"}; }; };\n')
    configure(proj, 'skeleton = "cfg/model.cfg:Rig"\nselect = ["RTM4"]\n')
    (proj / "anims" / "sub").mkdir()
    code, out, _ = check(["--show-info", "anims/clean.rtm"], capsys)
    # Spine1 is not in the rig: RTM401, the configured skeleton was read from cfg/
    assert code == 1 and codes(out) == ["RTM401"]
    configure(proj, 'skeleton = "cfg/missing.cfg"\n')
    code, _, err = check(["anims"], capsys)
    assert code == 2 and err.startswith("rtmschema: error: ") and "missing.cfg" in err
    assert len(err.splitlines()) == 1


def test_format_strict_and_show_info_keys_and_their_flags(proj, capsys):
    (proj / "anims" / "info.rtm").write_bytes(INFO)
    configure(proj, 'format = "json"\nstrict = true\nshow-info = true\n')
    code, out, _ = check(["anims/warns.rtm"], capsys)
    assert code == 1 and json.loads(out)["summary"]["warning"] == 1
    code, out, _ = check(["--format", "text", "--no-strict", "anims/warns.rtm"], capsys)
    assert code == 0 and codes(out) == ["RTM102"]
    assert codes(check(["--format", "text", "anims/info.rtm"], capsys)[1]) == ["RTM105"]
    assert codes(check(["--format", "text", "--no-show-info", "anims/info.rtm"], capsys)[1]) == []


def test_the_documented_example_is_valid():
    text = (DOCS / "settings.md").read_text(encoding="utf-8")
    example = re.search(r"```toml\n(.*?)```", text, re.S)[1]
    table = tomllib.loads(example)["tool"]["rtmschema"]
    assert validate(table)["per-file-ignores"] == {"legacy/*.rtm": ("RTM2", "time-bounds")}
    assert set(table) <= set(settings_schema())
    with pytest.raises(SettingsError, match="did you mean 'exclude'"):
        validate({"exlude": []})


# --- ruff's flags ---------------------------------------------------------------------------


def test_version():
    proc = subprocess.run([sys.executable, "-m", "rtmschema", "--version"],
                          capture_output=True, text=True)
    assert proc.returncode == 0 and re.fullmatch(r"rtmschema \S+\n", proc.stdout)


def test_repeated_select_adds_up_and_takes_slugs_and_all(proj, capsys):
    assert sorted(codes(check(["--select", "RTM101", "--select", "time-duplicate", "anims"],
                              capsys)[1])) == ["RTM101", "RTM101", "RTM102"]
    assert codes(check(["--select", "ALL", "--ignore", "RTM101", "anims"], capsys)[1]) == ["RTM102"]
    assert codes(check(["--ignore", "ALL", "--select", "RTM102", "anims"], capsys)[1]) == ["RTM102"]
    assert codes(check(["--select", "rtm1", "--ignore", "time-order,RTM105", "anims"],
                       capsys)[1]) == ["RTM102"]


def test_statistics(proj, capsys):
    code, out, _ = check(["--statistics", "anims"], capsys)
    assert code == 1
    assert out.splitlines() == ["2\tRTM101\terror  \ttime-order", "1\tRTM102\twarning\ttime-duplicate"]
    code, out, _ = check(["--statistics", "--format", "json", "anims"], capsys)
    assert json.loads(out) == [
        {"code": "RTM101", "name": "time-order", "severity": "error", "count": 2},
        {"code": "RTM102", "name": "time-duplicate", "severity": "warning", "count": 1}]


def test_exit_zero_quiet_silent(proj, capsys):
    code, out, _ = check(["--exit-zero", "anims"], capsys)
    assert code == 0 and len(codes(out)) == 3
    code, out, _ = check(["-q", "anims"], capsys)
    assert code == 1 and len(out.splitlines()) == 3 and "checked" not in out
    code, out, _ = check(["--silent", "anims"], capsys)
    assert code == 1 and out == ""
    code, out, _ = check(["--silent", "--exit-zero", "anims"], capsys)
    assert code == 0 and out == ""
    # a report asked for with -o is written whole, even when silent
    code, out, _ = check(["--silent", "-o", "report.txt", "anims"], capsys)
    assert code == 1 and out == ""
    assert (proj / "report.txt").read_text().splitlines()[-1].startswith("4 files checked")
    (proj / "missing.rtm").symlink_to(proj / "gone.rtm")
    code, _, err = check(["--exit-zero", "missing.rtm"], capsys)
    assert code == 2 and "missing.rtm" in err              # unreadable input still fails


def test_stdin_with_a_filename(proj):
    configure(proj, '[tool.rtmschema.per-file-ignores]\n"legacy/*" = ["RTM101"]\n')

    def stdin(*argv):
        return subprocess.run([sys.executable, "-m", "rtmschema", "check", *argv],
                              input=BROKEN, capture_output=True, cwd=proj)

    proc = stdin("-")
    assert proc.returncode == 1
    assert proc.stdout.decode().startswith("-:0x264: RTM101 error frames[2].time: ")
    proc = stdin("-", "--stdin-filename", "anims/x.rtm")
    assert proc.returncode == 1 and proc.stdout.decode().startswith("anims/x.rtm:0x264: RTM101")
    proc = stdin("-", "--stdin-filename", "legacy/x.rtm")   # per-file-ignores see the name
    assert proc.returncode == 0 and b"1 file checked, 1 clean" in proc.stdout
    proc = stdin("-", "anims")
    assert proc.returncode == 2 and b"standard input" in proc.stderr


def test_jobs_zero_is_one_per_core_never_more_than_files_or_cores(proj, capsys):
    one = check(["--format", "json", "anims"], capsys)
    assert check(["--format", "json", "-j", "0", "anims"], capsys) == one
    assert workers(1000, 3) <= 3
    assert workers(1000, 10_000) == workers(0, 10_000) >= 1
    assert workers(0, 1) == 1 and workers(2, 0) == 1


def test_a_glob_matching_folders_searches_them(proj, capsys):
    out = check(["anim*"], capsys)[1]
    assert "4 files checked" in out


def test_streamed_text_and_grouped_format(proj, capsys):
    code, out, _ = check(["--format", "grouped", "anims"], capsys)
    assert code == 1
    assert out.split("\n\n") == [
        "anims/broken.rtm:\n  0x264 RTM101 error frames[2].time: 0.4 is lower than the previous "
        "time 0.5",
        "anims/legacy/old.rtm:\n  0x264 RTM101 error frames[2].time: 0.4 is lower than the "
        "previous time 0.5",
        "anims/warns.rtm:\n  0x264 RTM102 warning frames[2].time: 0.5 equals the previous time; "
        "expected a later time",
        "4 files checked, 1 clean: 2 errors, 1 warning, 0 info\n"]


def test_the_text_report_streams_as_files_finish(proj, monkeypatch):
    import rtmschema.checks.tree as tree

    events = []
    real = tree.check_animation

    def recorded(*args, **kwargs):
        result = real(*args, **kwargs)
        events.append(("checked", result.path))
        return result

    class Stdout:
        def write(self, text):
            events.append(("printed", text))

        def flush(self):
            pass

    monkeypatch.setattr(tree, "check_animation", recorded)
    monkeypatch.setattr(sys, "stdout", Stdout())
    assert main(["check", "anims"]) == 1
    # each file's line is out before the next file is checked
    # broken.rtm, clean.rtm (nothing to print), legacy/old.rtm, warns.rtm, the summary
    assert [kind for kind, _ in events] == ["checked", "printed", "checked", "checked", "printed",
                                            "checked", "printed", "printed"]
    assert events[1][1].startswith("anims/broken.rtm:0x264: RTM101")
    assert events[-1][1].startswith("4 files checked")


@pytest.mark.parametrize("pattern", ["[abc]", "[!abc]", "[]a]", "[!]a]", "[z-a]", "[a-c-e]", "[!]",
                                     "[", "[\\]", "[^x]", "[.]", "[]]", "[--0]", "[!z-a]"])
def test_a_glob_class_is_read_as_fnmatch_reads_it_within_a_name(pattern):
    from rtmschema.globs import char_class

    found = char_class(pattern, 0)
    if found is None:  # no ] closes it: the [ is an ordinary character
        assert fnmatch_case(pattern, pattern)
        return
    regex, end = found
    assert end == len(pattern)
    for ch in "abcdexz]!^\\.-0":
        assert bool(re.fullmatch(regex, ch)) == fnmatch_case(ch, pattern), ch
    assert not re.fullmatch(regex, "/")  # a class matches a character of a name


def fnmatch_case(name: str, pattern: str) -> bool:
    import fnmatch

    return fnmatch.fnmatchcase(name, pattern)


def test_character_classes_fnmatch_refuses_are_no_traceback(proj, capsys):
    """A backwards range ([z-a]) or a class of nothing but its negation ([!]) in a path
    glob, --exclude or per-file-ignores: read as fnmatch reads them, never re.error."""
    code, out, err = check(["**/[z-a].rtm"], capsys)
    assert (code, err) == (2, "rtmschema: error: **/[z-a].rtm: no such file, folder or match\n")
    code, out, err = check(["--no-config", "anims/**/[!]b]*.rtm"], capsys)  # not b..., not ]...
    assert code == 1 and "warns.rtm" in out and "broken.rtm" not in out and "old.rtm" in out
    code, out, err = check(["--no-config", "--exclude", "[z-a]", "anims"], capsys)
    assert code == 1 and out.endswith("4 files checked, 1 clean: 2 errors, 1 warning, 0 info\n")
    configure(proj, '[tool.rtmschema.per-file-ignores]\n"[!]x]*" = ["RTM1"]\n"[z-a]" = ["RTM2"]\n')
    code, out, err = check(["--no-config", "anims"], capsys)
    assert code == 0 and out.endswith("4 files checked, 4 clean: 0 errors, 0 warnings, 0 info\n")


def test_a_settings_file_that_is_not_utf8_or_nests_too_deep_is_a_settings_error(proj, capsys):
    (proj / "pyproject.toml").write_bytes(b'[tool.rtmschema]\nselect = ["\xff"]\n')
    code, out, err = check(["anims"], capsys)
    assert (code, err) == (2, f"rtmschema: error: {proj / 'pyproject.toml'}: not valid TOML: "
                              "not UTF-8 (byte 0xFF at offset 28)\n")
    (proj / "pyproject.toml").write_text("[tool.rtmschema]\nx = " + "[" * 5000 + "]" * 5000 + "\n")
    code, out, err = check(["anims"], capsys)
    assert (code, err) == (2, f"rtmschema: error: {proj / 'pyproject.toml'}: not valid TOML: "
                              "nested too deeply to read\n")
