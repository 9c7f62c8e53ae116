"""The package list in pyproject.toml ships every subpackage."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_every_subpackage_is_listed():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "rtmschema").rglob("__init__.py")}
    mapped = set(config.get("package-dir", {}))
    assert found | mapped == set(config["packages"])
