"""The Kaitai Struct export: ids, docs, the committed spec and the CLI."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from rtmschema.cli import main
from rtmschema.schema import format_layout
from rtmschema.schema.ksy import ksy_text, snake_case, to_ksy

COMMITTED = Path(__file__).resolve().parents[1] / "schemas" / "rtm.ksy"


def ids(seq: list[dict]) -> list[str]:
    return [entry["id"] for entry in seq]


def test_committed_spec_is_current() -> None:
    assert COMMITTED.read_text(encoding="utf-8") == ksy_text(), (
        "schemas/rtm.ksy is stale: run `rtmschema ksy -o schemas/rtm.ksy`"
    )


def test_text_is_the_dict_as_yaml() -> None:
    assert yaml.safe_load(ksy_text()) == to_ksy()


@pytest.mark.parametrize(
    ("name", "snake"),
    [("nFrames", "n_frames"), ("BoneNames", "bone_names"), ("XYZTriplet", "xyz_triplet"),
     ("RtmMdat", "rtm_mdat"), ("Vertex", "vertex"), ("x", "x")],
)  # fmt: skip
def test_snake_case(name: str, snake: str) -> None:
    assert snake_case(name) == snake


def test_ids_are_the_spec_names_in_snake_case() -> None:
    spec = to_ksy()
    types = spec["types"]
    assert spec["meta"]["id"] == "rtm"
    assert spec["meta"]["endian"] == "le"
    assert ids(spec["seq"]) == [
        "mdat", "signature", "vertex", "n_frames", "n_bones", "bone_names", "frames", "end_of_file",
    ]  # fmt: skip
    assert ids(types["rtm_frame"]["seq"]) == ["frame_time", "components"]
    assert ids(types["rtm_component"]["seq"]) == ["bone_name", "transform"]
    (triplet,) = types["transform"]["seq"]
    assert {k: triplet[k] for k in ("id", "type", "repeat", "repeat-expr")} == {
        "id": "triplet", "type": "xyz_triplet", "repeat": "expr", "repeat-expr": 4}
    assert ids(types["xyz_triplet"]["seq"]) == ["x", "y", "z"]
    assert ids(types["rtm_mdat"]["seq"]) == ["signature", "reserved", "n_properties", "properties"]
    assert ids(types["rtm_property"]["seq"]) == ["phase", "len_name", "name", "len_value", "value"]


def test_layout_follows_the_grammar() -> None:
    spec = to_ksy()
    seq = {entry["id"]: entry for entry in spec["seq"]}
    assert seq["signature"]["contents"] == "RTM_0101"
    names = {key: seq["bone_names"][key] for key in ("id", "size", "repeat", "repeat-expr")}
    assert names == {"id": "bone_names", "size": 32, "repeat": "expr", "repeat-expr": "n_bones"}
    assert seq["frames"]["repeat-expr"] == "n_frames"
    components = spec["types"]["rtm_frame"]["seq"][1]
    assert components["repeat-expr"] == "_parent.n_bones"  # construct's this._.nBones
    name = spec["types"]["rtm_property"]["seq"][2]
    assert (name["size"], name["encoding"]) == ("len_name", "ISO-8859-1")


def test_mdat_is_read_only_when_the_file_starts_with_it() -> None:
    spec = to_ksy()
    assert spec["instances"]["magic"]["pos"] == 0
    assert spec["instances"]["magic"]["size"] == 8
    mdat = spec["seq"][0]
    assert mdat["type"] == "rtm_mdat"
    assert mdat["if"] == "magic == [" + ", ".join(f"0x{b:02x}" for b in b"RTM_MDAT") + "]"
    assert spec["types"]["rtm_mdat"]["seq"][0]["contents"] == "RTM_MDAT"


def test_meta_and_docs_come_from_the_schema_then_the_grammar_then_notes() -> None:
    lay = format_layout()
    plain = to_ksy()
    assert plain["meta"] == {**lay.meta, "ks-version": "0.9"}
    vertex = lay.root.field("vertex")
    assert plain["seq"][2]["doc"] == " ".join(vertex.doc.split())
    assert plain["seq"][2]["doc-ref"] == list(vertex.doc_ref)
    assert plain["types"]["rtm_frame"]["doc"] == lay.types["rtm_frame"].doc.strip()
    assert plain["doc-ref"] == list(lay.root.doc_ref)
    # Where the schema has no doc the grammar's stands: the end-of-file check.
    assert plain["seq"][-1]["doc"] == "no bytes: the file must end here"
    assert "valid" not in plain["types"]["rtm_frame"]["seq"][0]  # advisory in the schema
    spec = to_ksy({"rtm_frame": "One frame.", "rtm_frame.frame_time": {"doc": "Time.", "doc-ref": "X"},
                   "rtm": "Root."})
    frame = spec["types"]["rtm_frame"]
    assert frame["doc"] == "One frame."
    assert (frame["seq"][0]["doc"], frame["seq"][0]["doc-ref"]) == ("Time.", "X")
    assert spec["doc"] == "Root."


def test_cli_writes_the_file(tmp_path: Path) -> None:
    out = tmp_path / "out.ksy"
    assert main(["ksy", "-o", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == ksy_text()


def test_cli_writes_stdout_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ksy"]) == 0
    assert capsys.readouterr().out == ksy_text()


def test_cli_lists_ksy(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "ksy" in capsys.readouterr().out


def test_cli_unwritable_output_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ksy", "-o", str(tmp_path / "missing" / "rtm.ksy")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rtmschema: error: ") and err.count("\n") == 1
