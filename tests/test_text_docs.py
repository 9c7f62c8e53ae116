"""schemas/text.yaml ships with the package; docs/text.md (stale test: test_docs.py) shows it."""

from pathlib import Path

import yaml

from rtmschema import from_text
from rtmschema.text import docs as textdocs
from rtmschema.text import schema as textschema

ROOT = Path(__file__).resolve().parents[1]


def test_packaged_schema_is_schemas_text_yaml() -> None:
    assert textschema.SCHEMA.read_bytes() == (ROOT / "schemas" / "text.yaml").read_bytes()


def test_docs_list_every_key_of_the_schema() -> None:
    md = textdocs.markdown()
    for key in ("rtm_text", "mdat.reserved", "mdat.properties[].phase", "frames[].raw_names",
                "frames[].transforms"):
        assert f"| `{key}` |" in md
    for name in textschema.schema()["$defs"]:
        assert f"### {name.replace('_', '-')}" in md


def test_the_example_in_the_docs_builds() -> None:
    md = textdocs.markdown()
    example = md.split("```yaml\n", 1)[1].split("```", 1)[0]
    assert from_text(example) == textdocs.example()
    assert yaml.safe_load(example)["raw_names"] == {1: "5370696e6500007474506163"}


def test_key_table_escapes_pipes(monkeypatch):
    import copy

    patched = copy.deepcopy(textdocs.schema())
    first = next(iter(patched["properties"]))
    patched["properties"][first]["description"] = "this | or\n that"
    monkeypatch.setattr(textdocs, "schema", lambda: patched)
    rows = [line for line in textdocs.markdown().splitlines() if line.startswith(f"| `{first}` |")]
    assert rows and rows[0].endswith("| this \\| or that |")
