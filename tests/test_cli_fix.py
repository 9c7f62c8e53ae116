"""``rtmschema check --fix / --unsafe-fixes / --diff`` through a real process, and
``git diff`` of RTM files through ``rtmschema dump`` in a real git repository."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rtmschema
from rtmschema.checks.checker import Checker
from rtmschema.checks.fixing import fix_bytes
from rtmschema.cli import check_fix, main
from rtmschema.schema.examples import build_example

ROOT = Path(__file__).resolve().parent.parent
BROKEN = (ROOT / "examples" / "broken.rtm").read_bytes()
WALK = (ROOT / "examples" / "walk.rtm").read_bytes()


def cli(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", *argv], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=120)


def run(*argv: str, cwd: Path, capsys, monkeypatch) -> subprocess.CompletedProcess:
    """The CLI in this process (quicker), in the same form as :func:`cli`'s."""
    monkeypatch.chdir(cwd)
    code = main(list(argv))
    out, err = capsys.readouterr()
    return subprocess.CompletedProcess(argv, code, out, err)


@pytest.fixture
def files(tmp_path: Path) -> Path:
    (tmp_path / "broken.rtm").write_bytes(BROKEN)
    (tmp_path / "walk.rtm").write_bytes(WALK)
    return tmp_path


def test_fix_applies_the_safe_fixes_and_reports_what_is_left(files):
    done = cli("check", "--fix", ".", cwd=files)
    assert done.returncode == 1, done.stderr       # errors remain (RTM101, RTM301)
    fixed = (files / "broken.rtm").read_bytes()
    assert fixed == fix_bytes(BROKEN, Checker()).data != BROKEN
    assert (files / "walk.rtm").read_bytes() == WALK       # nothing to fix: not rewritten
    assert sorted(p.name for p in files.iterdir()) == ["broken.rtm", "walk.rtm"]  # no temporary file
    lines = done.stdout.splitlines()
    assert not any("RTM202" in line for line in lines)
    assert "fixed 1 finding in 1 file" in lines
    assert not any("fixable" in line for line in lines)   # what is left needs --unsafe-fixes
    assert lines[-1] == "2 files checked, 1 clean: 2 errors, 4 warnings, 0 info"
    assert not any("[*]" in line for line in lines[:-3])   # what is left needs --unsafe-fixes


def test_unsafe_fixes_leave_what_needs_a_person(files):
    done = cli("check", "--fix", "--unsafe-fixes", "broken.rtm", cwd=files)
    assert done.returncode == 1
    left = {d.code for d in rtmschema.check(files / "broken.rtm")}
    assert left == {"RTM301", "RTM304"}
    assert "fixed 5 findings in 1 file" in done.stdout.splitlines()
    assert rtmschema.load(files / "broken.rtm").format == "RTM_0101"
    assert (files / "broken.rtm").read_bytes().startswith(b"RTM_MDAT")   # its block kept


def test_the_text_report_marks_fixable_findings(files, capsys, monkeypatch):
    done = run("check", "broken.rtm", cwd=files, capsys=capsys, monkeypatch=monkeypatch)
    marked = [line.split()[1:3] for line in done.stdout.splitlines()
              if "[*]" in line and line.startswith("broken.rtm:")]
    assert marked == [["RTM202", "[*]"]]
    assert "[*] 1 fixable with --fix (4 more with --unsafe-fixes)" in done.stdout
    done = run("check", "--unsafe-fixes", "broken.rtm", cwd=files, capsys=capsys,
               monkeypatch=monkeypatch)
    assert sorted(line.split()[1] for line in done.stdout.splitlines()
                  if "[*]" in line and line.startswith("broken.rtm:")) == [
        "RTM101", "RTM102", "RTM202", "RTM302", "RTM501"]
    assert (files / "broken.rtm").read_bytes() == BROKEN


def test_json_findings_carry_their_fix(files, capsys, monkeypatch):
    doc = json.loads(run("check", "--format", "json", "broken.rtm", cwd=files, capsys=capsys,
                         monkeypatch=monkeypatch).stdout)
    fixes = {d["code"]: d["fix"] for d in doc["files"][0]["diagnostics"]}
    assert fixes == {"RTM501": "unsafe", "RTM202": "safe", "RTM101": "unsafe", "RTM302": "unsafe",
                     "RTM304": None, "RTM102": "unsafe", "RTM301": None}
    doc = json.loads(run("check", "--fix", "--format", "json", ".", cwd=files, capsys=capsys,
                         monkeypatch=monkeypatch).stdout)
    assert [f.get("fixed") for f in doc["files"]] == [1, None]
    assert doc["summary"]["fixed"] == 1


def test_diff_writes_nothing_and_says_what_would_change(files, capsys, monkeypatch):
    done = cli("check", "--diff", "--unsafe-fixes", ".", cwd=files)
    assert done.returncode == 1
    assert (files / "broken.rtm").read_bytes() == BROKEN
    out = done.stdout.splitlines()
    assert out[0] == "broken.rtm: would fix 5 findings"
    assert "  properties[1].phase: 1.25 -> 1" in out
    assert "  frames[3].components[2].name: 'spine1' -> 'Spine1'" in out
    assert "  header.nFrames: 21 -> 20" in out
    assert any(line.startswith("  frames[7].components[3].transform: largest change") for line in out)
    assert out[-1] == "would fix 5 findings in 1 file"
    clean = run("check", "--diff", "walk.rtm", cwd=files, capsys=capsys, monkeypatch=monkeypatch)
    assert (clean.returncode, clean.stdout) == (0, "nothing to fix\n")
    text = run("check", "--diff", "--format", "json", ".", cwd=files, capsys=capsys,
               monkeypatch=monkeypatch).stdout
    doc = json.loads(text)
    assert doc["summary"] == {"files": 1, "fixed": 1}
    assert doc["files"][0]["changes"][0]["path"] == "frames[3].components[2].name"
    # a change a line
    assert [json.loads(line.strip().rstrip(",")) for line in text.splitlines()
            if line.lstrip().startswith('{"path": ')] == doc["files"][0]["changes"]
    with pytest.raises(SystemExit) as usage:
        main(["check", "--diff", "--format", "sarif", "."])
    assert usage.value.code == 2


def test_diff_shows_a_name_with_a_newline_escaped(tmp_path):
    """A file name cannot forge a line of ``--diff``'s report: it is shown escaped,
    as the plain report shows it."""
    (tmp_path / "x\nFORGED.rtm").write_bytes(BROKEN)
    cut = build_example({"times": [0, 0.5, 0.5, 1], "raw": {"truncate": 900}})
    (tmp_path / "y\nCUT.rtm").write_bytes(cut)
    done = cli("check", "--diff", "--unsafe-fixes", ".", cwd=tmp_path)
    assert done.returncode == 1
    out = done.stdout.splitlines()
    assert out[0].startswith("y\\nCUT.rtm: not fixed: the file cannot be read whole")
    assert out[1] == "x\\nFORGED.rtm: would fix 5 findings"
    assert not any(line.startswith(("FORGED", "CUT")) for line in out)
    assert (tmp_path / "x\nFORGED.rtm").read_bytes() == BROKEN


def test_a_file_that_cannot_be_written_is_reported_and_left(files, monkeypatch, capsys):
    def refuse(path, data):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(check_fix, "write_file", refuse)
    monkeypatch.chdir(files)
    code = main(["check", "--fix", "broken.rtm"])
    out = capsys.readouterr().out.splitlines()
    assert code == 2
    assert (files / "broken.rtm").read_bytes() == BROKEN
    assert out[0] == "broken.rtm: cannot be written, left as it was: Permission denied"
    assert any(" RTM202 [*] warning " in line for line in out)     # its findings, as they are
    assert "fixed" not in " ".join(out[-3:])


def test_read_only_files_are_left_and_links_stay_links(files, capsys, monkeypatch):
    os.chmod(files / "broken.rtm", 0o444)
    done = run("check", "--fix", "broken.rtm", cwd=files, capsys=capsys, monkeypatch=monkeypatch)
    assert done.returncode == 2
    assert done.stdout.splitlines()[0] == ("broken.rtm: cannot be written, left as it was: "
                                           "the file is read-only")
    assert (files / "broken.rtm").read_bytes() == BROKEN
    os.chmod(files / "broken.rtm", 0o644)
    (files / "link.rtm").symlink_to("broken.rtm")
    done = run("check", "--fix", "link.rtm", cwd=files, capsys=capsys, monkeypatch=monkeypatch)
    assert done.returncode == 1 and (files / "link.rtm").is_symlink()
    assert (files / "broken.rtm").read_bytes() == fix_bytes(BROKEN, Checker()).data


def test_a_file_that_cannot_be_read_whole_is_left(files, capsys, monkeypatch):
    cut = build_example({"times": [0, 0.5, 0.5, 1], "raw": {"truncate": 900}})
    (files / "cut.rtm").write_bytes(cut)
    done = run("check", "--fix", "--unsafe-fixes", "cut.rtm", cwd=files, capsys=capsys,
               monkeypatch=monkeypatch)
    assert (files / "cut.rtm").read_bytes() == cut
    assert done.returncode == 1
    assert done.stdout.splitlines()[0].startswith("cut.rtm: not fixed: the file cannot be read whole")


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
def test_git_diff_shows_rtm_changes_as_text(files):
    """The README's two lines: a .gitattributes entry and the textconv driver."""
    repo = files / "repo"
    repo.mkdir()
    env = {**os.environ, "GIT_CONFIG_GLOBAL": os.devnull, "GIT_CONFIG_NOSYSTEM": "1",
           "PYTHONPATH": str(ROOT)}

    def git(*argv: str) -> str:
        return subprocess.run(["git", *argv], cwd=repo, env=env, check=True, capture_output=True,
                              text=True, timeout=60).stdout

    git("init", "-q")
    git("config", "user.name", "test")
    git("config", "user.email", "test@example.invalid")
    (repo / ".gitattributes").write_text("*.rtm diff=rtm\n")
    # the README's command, with this interpreter and tree (`rtmschema dump` once installed)
    git("config", "diff.rtm.textconv", f"{sys.executable} -m rtmschema dump")
    (repo / "walk.rtm").write_bytes(BROKEN)
    git("add", ".")
    git("commit", "-qm", "an animation")
    assert cli("check", "--fix", "walk.rtm", cwd=repo).returncode == 1
    out = git("diff")
    assert "Binary files" not in out
    changed = [line for line in out.splitlines() if line[:1] in "+-" and line[:3] not in ("+++", "---")]
    # frames[3]'s own spelling of Spine1 ("spine1", in hex) is gone: the RTM202 fix
    assert changed == ["-  raw_names:", '-    2: "7370696e6531"']
    assert " - time: 0.15" in out


ADDONS = ROOT.parent / "shared" / "addons"


@pytest.mark.skipif(not (ADDONS / "MFR_Dogs").is_dir(), reason=f"no addons at {ADDONS}")
def test_fix_in_an_addon_uses_the_skeleton_its_config_chooses(tmp_path, capsys, monkeypatch):
    addon = tmp_path / "MFR_Dogs"
    shutil.copytree(ADDONS / "MFR_Dogs", addon)
    for path in addon.rglob("*"):
        path.chmod(0o755 if path.is_dir() else 0o644)
    rtm = addon / "anims" / "man_carry.rtm"   # a CfgGesturesMale state: OFP2_ManSkeleton
    before = rtmschema.load(rtm)
    done = run("check", "--fix", "--select", "RTM402", ".", cwd=tmp_path, capsys=capsys,
               monkeypatch=monkeypatch)
    assert done.returncode == 0, done.stdout
    assert " RTM402 " not in done.stdout and "fixed" in done.stdout
    after = rtmschema.load(rtm)
    renamed = [(a, b) for a, b in zip(before.bones, after.bones) if a != b]
    assert ("Neck", "neck") in renamed                       # the skeleton's spelling
    assert all(a.lower() == b.lower() for a, b in renamed)
    assert np.array_equal(after.transforms, before.transforms)


def test_a_bmtr_file_is_fixed_as_bmtr(files, capsys, monkeypatch):
    from test_fixes_bmtr import _bmtr

    (files / "bin.rtm").write_bytes(_bmtr(4, [0.25, 0.5, 1]))
    done = run("check", "--fix", "--unsafe-fixes", "bin.rtm", cwd=files, capsys=capsys,
               monkeypatch=monkeypatch)
    assert done.returncode == 0 and "fixed 1 finding in 1 file" in done.stdout
    anim = rtmschema.load(files / "bin.rtm")
    assert (anim.format, anim.version) == ("BMTR", 4)
    assert anim.times.tolist() == [0, np.float32(1 / 3), 1]


def test_fix_reads_a_file_within_the_limits_the_check_was_given(tmp_path):
    """A BMTR file that takes more than the default 64 MiB to decode (2,400 frames of 100
    bones) is checked and fixed with --memory-ratio raised: the fix reads it within the same
    limits the check did (it used the defaults, and left the file 'not fixed')."""
    n_frames, n_bones = 2400, 100
    times = np.linspace(0, 1, n_frames, dtype=np.float32)
    times[1] = times[0]  # a duplicate frame time: RTM102, an unsafe fix
    matrices = np.zeros((n_frames, n_bones, 4, 3), np.float32)
    matrices[..., 0, 0] = matrices[..., 1, 1] = matrices[..., 2, 2] = 1
    anim = rtmschema.Animation(tuple(f"b{i}" for i in range(n_bones)), times, matrices)
    path = tmp_path / "big.rtm"
    path.write_bytes(rtmschema.dumps(anim, format="BMTR"))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    base = [sys.executable, "-m", "rtmschema", "check", "--isolated", "--select", "RTM102"]
    assert "64.0 MiB" in rtmschema.decode(path.read_bytes()).error.reason  # the default refuses
    run = subprocess.run([*base, "--memory-ratio", "10000", "--fix", "--unsafe-fixes", str(path)],
                         capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "fixed 1 finding in 1 file" in run.stdout and "not fixed" not in run.stdout
    assert rtmschema.loads(path.read_bytes(), limits=rtmschema.limits.Limits(memory_ratio=10000)
                           ).n_frames == n_frames - 1
