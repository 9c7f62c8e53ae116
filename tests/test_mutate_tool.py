"""tools/mutate.py's own logic (the mutation runs themselves are `make mutate`, not CI)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("mutate", ROOT / "tools" / "mutate.py")
mutate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(mutate)


def test_every_equivalent_names_a_line_of_its_module_and_a_reason():
    entries = mutate._equivalents()
    assert entries
    for (module, line, mutant), reason in entries.items():
        assert module in mutate.MODULES
        source = {ln.strip() for ln in (ROOT / module).read_text().splitlines()}
        assert line in source, (module, line)  # a stale entry: judge the mutant again
        assert mutant != line and reason.strip()


def test_every_module_and_test_file_exists():
    for module, (_, tests) in mutate.MODULES.items():
        assert (ROOT / module).is_file()
        assert all((ROOT / "tests" / t).is_file() for t in tests), module


def test_changed_lines_of_a_diff():
    diff = "--- a/x.py\n+++ b/x.py\n@@ -1,3 +1,3 @@\n a = 1\n-    if x >= 2:\n+    if x > 2:\n b = 2\n"
    assert mutate._changed_lines(diff) == ("if x >= 2:", "if x > 2:")


def test_annotations_are_found_only_where_they_are_not_evaluated(tmp_path):
    lazy = tmp_path / "lazy.py"
    lazy.write_text("from __future__ import annotations\n\ndef f(a: int | None, b=1 | 2) -> str | None:\n"
                    "    x: int | str = 3\n")
    inside = mutate._annotation_lines(lazy)
    assert (3, 9) in inside and (3, 13) in inside       # a: int | None
    assert (3, 25) not in inside                        # the default 1 | 2 runs
    assert (3, 34) in inside and (4, 11) in inside      # -> str | None; x: int | str
    eager = tmp_path / "eager.py"
    eager.write_text(lazy.read_text().split("\n", 1)[1])
    assert mutate._annotation_lines(eager) == set()


def test_a_measurement_stands_when_only_comments_and_docstrings_change(tmp_path):
    a, b, c = tmp_path / "a.py", tmp_path / "b.py", tmp_path / "c.py"
    a.write_text('"""Module."""\n\ndef f(x):\n    """Doc."""\n    return x + 1  # why\n')
    b.write_text('"""Another."""\n\n\ndef f(x):\n    """Other doc,\n    two lines."""\n    # a comment\n    return x + 1\n')
    c.write_text('"""Module."""\n\ndef f(x):\n    """Doc."""\n    return x + 2  # why\n')
    assert mutate._sha(a) == mutate._sha(b) != mutate._sha(c)
    assert mutate._same(mutate._sha(a), b) and not mutate._same(mutate._sha(a), c)
    import hashlib
    assert mutate._same(hashlib.sha256(a.read_bytes()).hexdigest()[:12], a)  # a run recorded before
