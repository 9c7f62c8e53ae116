""".pre-commit-hooks.yaml, run by pre-commit itself (``pre-commit try-repo``) on a real git
repository: pre-commit installs this project into its own environment with pip, as it does
for a user, and runs the hook on the repository's files."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import write_tree
from rtmschema.schema import rule_specs
from rtmschema.schema.examples import build_example

ROOT = Path(__file__).resolve().parent.parent
HOOKS = ROOT / ".pre-commit-hooks.yaml"


def test_hooks_file_names_the_check_hooks():
    hooks = {h["id"]: h for h in yaml.safe_load(HOOKS.read_text(encoding="utf-8"))}
    assert sorted(hooks) == ["rtmschema-addons", "rtmschema-check"]
    for hook in hooks.values():
        assert hook["entry"].split() == ["rtmschema", "check", "--force-exclude"]
        assert hook["language"] == "python"
    assert hooks["rtmschema-addons"]["pass_filenames"] is False


def _git(cwd: Path, *argv: str) -> None:
    subprocess.run(["git", "-c", "user.email=test@example.invalid", "-c", "user.name=test",
                    *argv], cwd=cwd, check=True, capture_output=True)


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="not run from a git checkout")
def test_pre_commit_try_repo(tmp_path):
    pytest.importorskip("pre_commit", reason="pre-commit is not installed (the test extra has it)")
    project = tmp_path / "project"
    (project / "anims" / "old").mkdir(parents=True)
    (project / "anims" / "walk.rtm").write_bytes(build_example({}))
    (project / "anims" / "broken.RTM").write_bytes(build_example({"times": [0, 0.5, 0.4, 1]}))
    (project / "anims" / "old" / "broken.rtm").write_bytes(build_example({"times": [0, 0.6, 0.5, 1]}))
    (project / "notes.txt").write_text("not an animation\n")
    (project / "pyproject.toml").write_text('[tool.rtmschema]\nexclude = ["old"]\n')
    # an addon whose config names an animation it does not have (RTM701)
    addon = rule_specs()["RTM701"].examples["fail"].spec
    write_tree(addon["tree"], project / "addons")
    _git(project, "init", "-q")
    _git(project, "add", ".")
    _git(project, "commit", "-q", "-m", "animations")
    env = {**os.environ, "PRE_COMMIT_HOME": str(tmp_path / "cache"),
           # pip builds rtmschema with the environment's setuptools and asks nothing it need not
           "PIP_NO_BUILD_ISOLATION": "0", "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    env.pop("PYTHONPATH", None)  # the hook runs the copy pre-commit installed, nothing else
    # both hooks, in one environment
    run = subprocess.run([sys.executable, "-m", "pre_commit", "try-repo", str(ROOT),
                          "--all-files", "--verbose"],
                         cwd=project, env=env, capture_output=True, text=True, timeout=300)
    out = run.stdout + run.stderr
    assert run.returncode == 1, out
    assert "rtmschema check" in out and "Failed" in out
    assert ("anims/broken.RTM:0x264: RTM101 error frames[2].time: "
            "0.4 is lower than the previous time 0.5") in out
    assert "old/broken.rtm" not in out            # excluded by the project's configuration
    # rtmschema-check: walk.rtm and broken.RTM (not notes.txt), and the addon's animations
    assert "anims/old/broken.rtm" not in out
    assert "rtmschema check (addons)" in out
    at = addon["expect"]["at"]                     # the addons hook read the config
    assert f"addons/{at}: RTM701 error {addon['expect']['path']}: " in out
