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
