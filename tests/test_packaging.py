"""The package list in pyproject.toml ships every subpackage."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_every_subpackage_is_listed():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "rtmschema").rglob("__init__.py")}
    mapped = set(config.get("package-dir", {}))
    assert found | mapped == set(config["packages"])


def test_the_test_set_up_installs_every_test_dependency():
    """``make test`` installs the ``test`` and ``peers`` extras; the tests import
    them unconditionally (no importorskip), so a broken install fails here first,
    naming what is missing, rather than as skipped oracles."""
    import importlib.metadata
    import re

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    missing = []
    for requirement in extras["test"] + extras["peers"]:
        name = re.match(r"[A-Za-z0-9_.-]+", requirement).group()
        try:
            importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            missing.append(requirement)
    assert missing == []


def test_subprocesses_run_this_tree(tmp_path):
    """conftest.tree_env: a subprocess, wherever it runs, imports the rtmschema
    of this working tree, not an installed one."""
    import subprocess
    import sys

    from conftest import tree_env

    done = subprocess.run([sys.executable, "-c", "import rtmschema; print(rtmschema.__file__)"],
                          cwd=tmp_path, env=tree_env(), capture_output=True, text=True, check=True)
    assert done.stdout.strip() == str(ROOT / "rtmschema" / "__init__.py")
