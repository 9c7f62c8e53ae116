"""Every input a fuzzer ever found that broke something is replayed here."""

from pathlib import Path

import pytest

from conftest import assert_bounded

FOUND = sorted(p for p in (Path(__file__).parent / "data" / "regressions").iterdir()
               if p.is_file() and p.name != "README.md")


@pytest.mark.parametrize("path", FOUND, ids=[p.name for p in FOUND])
def test_regression(path):
    assert_bounded(path.read_bytes())
