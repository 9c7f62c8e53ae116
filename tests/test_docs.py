"""docs/format.md, docs/rules.md and docs/text.md: generated from the schemas, committed, never stale."""

from __future__ import annotations

from pathlib import Path

import pytest

from rtmschema.cli import main
from rtmschema.docs import DOCS, generate
from rtmschema.schema import layout, rules

DOCS_DIR = Path(__file__).resolve().parent.parent / "docs"


@pytest.mark.parametrize("name", sorted(DOCS))
def test_committed_docs_are_current(name: str) -> None:
    committed = (DOCS_DIR / name).read_text(encoding="utf-8")
    assert committed == generate()[name], f"docs/{name} is stale: run `rtmschema docs -o docs/`"


def test_cli_writes_every_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "new" / "docs"
    assert main(["docs", "-o", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["format.md", "rules.md", "text.md"]
    assert (out / "rules.md").read_text(encoding="utf-8") == generate()["rules.md"]
    assert capsys.readouterr().out.split() == [str(out / name) for name in ("format.md", "rules.md", "text.md")]


def test_format_md_tables_every_field_with_offsets() -> None:
    text = generate()["format.md"]
    lay = layout()
    for t in (lay.root, *lay.types.values()):
        assert f"\n## {t.name}\n" in text
        for f in t.seq:
            assert f"| `{f.id}` | `{f.grammar}` |" in text
    assert "| 28 + \\|mdat\\| | 32 × n_bones | strz (ISO-8859-1) [n_bones] | `bone_names` |" in text
    assert "| 4 | 80 × _parent.n_bones | [rtm_component](#rtm_component) [_parent.n_bones] |" in text
    assert "[RTM104](rules.md#rtm104-time-nonfinite)" in text


def test_rules_md_has_every_rule_with_examples() -> None:
    text = generate()["rules.md"]
    for r in rules().values():
        assert f"\n## {r.code} {r.slug}\n\n**{r.severity}** · path `{r.path}`" in text
        assert f"[{r.code}](#{r.code.lower()}-{r.slug})" in text
    assert "times: [0, 0.5, 0.4, 1]\nexpect: {path: 'frames[2].time'}" in text
    assert "| `tolerance` | 0.05 |" in text
