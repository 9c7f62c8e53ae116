"""The rules and examples of schemas/rtm.yaml, its loader, and the example language."""

from __future__ import annotations

import re
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

from rtmschema import Skeleton, check, grammar
from rtmschema.codec import decode, loads
from rtmschema.schema.examples import build_example, example_animation
from rtmschema.schema import SEVERITIES, SchemaError, file_rule_specs, format_layout, load, parse, rule_specs

ROOT = Path(__file__).resolve().parent.parent
SCHEMA = ROOT / "schemas" / "rtm.yaml"
SHARED = ROOT.parent / "shared"

# Issue 3's table (then issue 5's BMTR rules): code, slug, default severity. Codes are stable: this list only grows.
TABLE = """
RTM001 signature error | RTM002 truncated error | RTM003 trailing-bytes error
RTM101 time-order error | RTM102 time-duplicate warning | RTM103 time-range warning
RTM104 time-nonfinite error | RTM105 time-bounds info
RTM201 component-name error | RTM202 component-name-case warning | RTM203 bone-duplicate error
RTM204 bone-name-empty error | RTM205 bone-name-unterminated warning
RTM206 bone-name-padding info | RTM207 bone-name-charset warning | RTM208 no-frames warning
RTM209 no-bones warning
RTM301 transform-nonfinite error | RTM302 transform-skew warning | RTM303 transform-scale info
RTM304 transform-mirror warning | RTM306 displacement-nonfinite error
RTM401 skeleton-unknown-bone error | RTM402 skeleton-bone-case warning
RTM403 skeleton-missing-bone info
RTM501 property-phase warning | RTM502 property-name-empty warning
RTM601 bmtr-bone-counts warning | RTM602 bmtr-frame-bones error | RTM603 bmtr-time-count error
RTM604 bmtr-quaternion-length warning | RTM605 bmtr-unknown-bone warning
RTM606 bmtr-trailing-bytes error | RTM607 bmtr-undecodable error
RTM608 bmtr-memory-limit error
RTM701 animation-missing error | RTM702 animation-path-case warning | RTM703 skeleton-unknown error
RTM704 skeleton-bones-odd warning | RTM705 skeleton-cycle error
RTM706 skeleton-parent-missing warning | RTM707 animation-unused info
RTM708 animation-outside info | RTM709 loop-seam warning | RTM710 config-syntax error
RTM711 include-missing error | RTM712 config-binarised info
"""
ISSUE_RULES = [tuple(entry.split()) for entry in TABLE.replace("\n", "|").split("|") if entry.strip()]


def test_the_rules_are_the_issues_table() -> None:
    assert [(r.code, r.slug, r.severity) for r in rule_specs().values()] == ISSUE_RULES


def test_codes_slugs_and_severities_are_valid_and_unique() -> None:
    all_rules = list(rule_specs().values())
    assert len({r.code for r in all_rules}) == len({r.slug for r in all_rules}) == 47
    for r in all_rules:
        assert re.fullmatch(r"RTM\d{3}", r.code)
        assert re.fullmatch(r"[a-z]+(-[a-z]+)*", r.slug)
        assert r.severity in SEVERITIES
        assert "\n" not in r.summary and r.summary.endswith(".")
        assert len(r.doc) > 150, f"{r.code}: the doc should say what, why and how to fix"


def test_tolerances_have_defaults_and_measured_docs() -> None:
    params = {code: r.parameters for code, r in rule_specs().items() if r.parameters}
    assert sorted(params) == ["RTM302", "RTM303", "RTM604", "RTM709"]
    seam = params["RTM709"]
    assert (seam["seam_ratio"].default, seam["min_seam"].default) == (1.0, 0.05)
    assert "0.38" in seam["seam_ratio"].doc and "2.0" in seam["seam_ratio"].doc
    assert params["RTM604"]["tolerance"].default == 0.01 and "37,284 poses" in params["RTM604"]["tolerance"].doc
    skew, scale = params["RTM302"]["tolerance"], params["RTM303"]["tolerance"]
    assert (skew.default, scale.default) == (0.05, 0.02)
    assert "68,194 matrices" in skew.doc and "0.0151" in skew.doc
    assert "0.9948..1.0070" in scale.doc


def test_the_package_reads_the_top_level_file() -> None:
    shipped = files("rtmschema.schemas").joinpath("rtm.yaml")
    assert shipped.read_text(encoding="utf-8") == SCHEMA.read_text(encoding="utf-8")
    assert load() is load()  # read once


def test_rule_path_patterns() -> None:
    r = rule_specs()
    assert r["RTM101"].matches("frames[3].time")
    assert not r["RTM101"].matches("frames[x].time")
    assert not r["RTM101"].matches("frames[3].time.x")
    assert r["RTM206"].matches("bones[0]") and r["RTM206"].matches("frames[2].components[7].name")
    assert r["RTM002"].matches("properties[1].value")
    assert r["RTM306"].matches("displacement") and not r["RTM306"].matches("bones[0]")


def test_field_rules_and_domains() -> None:
    lay = format_layout()
    time = lay.type("rtm_frame").field("frame_time")
    assert time.rules == ("RTM101", "RTM102", "RTM103", "RTM104", "RTM105")
    assert time.domain.range == (0.0, 1.0) and "nan" in time.domain.floats_outside
    assert lay.root.field("n_bones").domain.range == (0, 256)
    assert lay.root.field("n_frames").domain.range == (0, 5000)
    assert lay.root.field("bone_names").domain.length == (1, 31)
    assert str(lay.type_size("rtm_frame")) == "4 + 80 × _parent.n_bones"


@pytest.mark.skipif(not SHARED.exists(), reason="no ../shared")
def test_doc_refs_name_real_sections() -> None:
    spec = {line.strip() for line in (SHARED / "spec" / "rtm-format.txt").read_text().splitlines()}
    facts = {line[3:].strip() for line in (SHARED / "notes" / "format-facts.md").read_text().splitlines()
             if line.startswith("## ")}
    lay = format_layout()
    refs = list(lay.doc_ref)
    for t in (lay.root, *lay.types.values()):
        refs += [*t.doc_ref, *(ref for f in t.seq for ref in f.doc_ref)]
    refs += [ref for i in lay.instances for ref in i.doc_ref]
    bmtr = format_layout("bmtr")
    bmtr_refs = [*bmtr.doc_ref, *(ref for t in (bmtr.root, *bmtr.types.values())
                                  for ref in (*t.doc_ref, *(r for f in t.seq for r in f.doc_ref)))]
    assert bmtr_refs and all(r.startswith(("format-facts.md: ", "wiki: ")) for r in bmtr_refs)
    refs += [r for r in bmtr_refs if r.startswith("format-facts.md: ")]
    for ref in refs:
        if ref.startswith("format-facts.md: "):
            assert ref.removeprefix("format-facts.md: ") in facts, ref
        else:
            assert ref in spec, ref


# --- the loader refuses a broken schema -------------------------------------------------------


def _broken(old: str, new: str) -> str:
    text = SCHEMA.read_text(encoding="utf-8")
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


@pytest.mark.parametrize(("old", "new", "message"), [
    ("severity: warning", "severity: warn", "rules[4].severity: 'warn' is not one of error, warning, info"),
    ("code: RTM002", "code: RTM001", "rules[1].code: RTM001 appears twice"),
    ("slug: truncated", "slug: signature", "rules[1].slug: 'signature' appears twice"),
    ("code: RTM003", "code: RTM3", "rules[2].code: 'RTM3' is not of the form RTMnnn"),
    ("slug: time-order", "slug: Time_Order", "rules[3].slug: 'Time_Order' is not lower-case"),
    ("        default: 0.05\n", "", "rules[18].parameters.tolerance: missing 'default'"),
    ("expect: {path: \"frames[2].time\"}", "expect: {path: \"bones[2]\"}",
     "rules[3].examples.fail.expect.path: 'bones[2]' does not fit 'frames[*].time'"),
    ("-rules: [RTM208]", "-rules: [RTM999]", "rtm.n_frames.-rules: no rule RTM999"),
    ("        raw: {truncate: 370}", "        raw: {truncate: 370}\n        colour: red",
     "rules[1].examples.fail: unknown key 'colour'"),
    ("range: [0, 5000]", "range: [5000, 0]", "root.seq[3].-domain.range: expected [low, high]"),
    ("inside: [zero, \"-0.0\"], outside: [nan, inf, -inf]}", "inside: [tiny]}",
     "root.seq[2].-domain.floats.inside: 'tiny' is not one of"),
    ("    type: rtm_frame\n", "    type: rtm_frames\n", "rtm.frames: unknown type 'rtm_frames'"),
    ("    fix: unsafe\n", "    fix: maybe\n", "rules[3].fix: 'maybe' is not one of safe, unsafe"),
    ("    fixed: {times: [0, 0.4, 0.5, 1]}\n", "", "rules[3]: 'fix' needs 'fixed' too"),
    ("    fixed: {times: [0, 0.4, 0.5, 1]}", "    fixed: {times: [0, 0.4, 0.5, 1], colour: red}",
     "rules[3].fixed: unknown key 'colour'"),
])  # fmt: skip
def test_a_broken_schema_names_the_key(old: str, new: str, message: str) -> None:
    with pytest.raises(SchemaError) as info:
        parse(_broken(old, new))
    assert str(info.value).startswith(message)


# --- examples ---------------------------------------------------------------------------------


def parts_of(path: str) -> tuple[str | int, ...]:
    return tuple(int(p) if p.isdigit() else p for p in re.findall(r"[^.\[\]]+", path))


def _skeleton(example) -> Skeleton | None:
    if example.skeleton is None:
        return None
    return Skeleton("example", [(bone, parent or None) for bone, parent in example.skeleton])


# The rules on one file; the addon rules' tree examples run in test_addon.py.
ALL_EXAMPLES = [(code, kind) for code in file_rule_specs() for kind in ("pass", "fail")]


@pytest.mark.parametrize(("code", "kind"), ALL_EXAMPLES)
def test_every_example_builds(code: str, kind: str) -> None:
    example = rule_specs()[code].examples[kind]
    data = build_example(example)
    decoded = decode(data)
    if kind == "pass":
        assert decoded.error is None
        return
    reported = {(d.code, d.path): d.offset for d in check(data, skeleton=_skeleton(example))}
    for finding in example.findings(code):
        assert rule_specs()[finding.code].matches(finding.path)
        at = decoded.offset_of(parts_of(finding.path))  # the path exists in these bytes
        assert 0 <= at < len(data)
        if finding.code == "RTM002":  # a cut field: reported where the data ends
            assert reported[finding.code, finding.path] == len(data)
        else:
            assert reported[finding.code, finding.path] == at
    passing = rule_specs()[code].examples["pass"]
    assert (data, example.skeleton) != (build_example(passing), passing.skeleton)


@pytest.mark.parametrize("code", ["RTM001", "RTM002", "RTM003"])
def test_byte_damage_examples_fail_decoding_at_the_expected_path(code: str) -> None:
    example = rule_specs()[code].examples["fail"]
    error = decode(build_example(example)).error
    assert error is not None and error.path == example.spec["expect"]["path"]


def _axes(code: str, kind: str) -> np.ndarray:
    return example_animation(rule_specs()[code].examples[kind].spec).transforms[1, 2, :3].astype(np.float64)


def test_skew_and_scale_examples_straddle_the_tolerances() -> None:
    def worst_cos(m: np.ndarray) -> float:
        u = m / np.linalg.norm(m, axis=1, keepdims=True)
        return max(abs(u[i] @ u[j]) for i, j in ((0, 1), (0, 2), (1, 2)))

    def worst_scale(m: np.ndarray) -> float:
        return float(np.abs(np.linalg.norm(m, axis=1) - 1).max())

    skew = rule_specs()["RTM302"].parameters["tolerance"].default
    scale = rule_specs()["RTM303"].parameters["tolerance"].default
    assert worst_cos(_axes("RTM302", "pass")) < skew < worst_cos(_axes("RTM302", "fail"))
    assert worst_scale(_axes("RTM302", "fail")) < scale  # the skew example is not scaled
    assert worst_scale(_axes("RTM303", "pass")) < scale < worst_scale(_axes("RTM303", "fail"))
    assert np.linalg.det(_axes("RTM304", "fail")) < 0 < np.linalg.det(_axes("RTM304", "pass"))


def test_the_default_example_is_the_documented_clean_animation() -> None:
    anim = loads(build_example({}))
    assert anim.bones == ("Pelvis", "Spine", "Spine1")
    assert anim.times.tolist() == [0.0, 0.5, 1.0]
    assert (anim.transforms == np.eye(4, 3, dtype=np.float32)).all()
    assert anim.displacement.tolist() == [0, 0, 0] and anim.properties == ()


def test_example_overrides() -> None:
    anim = loads(build_example({
        "times": [0, "nan", "inf"],
        "displacement": ["-0.0", 1, "-inf"],
        "transforms": [{"frame": 2, "bone": 0, "matrix": [[2, 0, 0], [0, 2, 0], [0, 0, 2], [1, 2, 3]]}],
        "properties": [[0.25, "StepSound", ""]],
    }))  # fmt: skip
    assert np.isnan(anim.times[1]) and anim.times[2] == np.inf
    assert np.signbit(anim.displacement[0]) and anim.displacement[2] == -np.inf
    assert anim.transforms[2, 0].tolist() == [[2, 0, 0], [0, 2, 0], [0, 0, 2], [1, 2, 3]]
    assert (anim.transforms[1, 0] == np.eye(4, 3)).all()
    assert tuple(anim.properties[0]) == (0.25, "StepSound", "")


def test_raw_names_and_damage() -> None:
    clean = build_example({})
    data = build_example({
        "frame_names": [{"frame": 1, "bone": 2, "name": "Spine2"}],
        "name_bytes": [{"frame": "header", "bone": 0, "hex": "50656c7669730074"}],
    })
    decoded = decode(data)
    raw = decoded.animation.preserved
    assert raw.names[0].tobytes() == b"Pelvis\0t".ljust(32, b"\0")
    assert raw.frame_names[1, 2].tobytes() == b"Spine2".ljust(32, b"\0")
    assert raw.frame_names[0, 2].tobytes() == b"Spine1".ljust(32, b"\0")
    assert len(data) == len(clean) and decoded.error is None
    damaged = build_example({"raw": {"signature": "XXXXXXXX", "truncate": 100, "append_hex": "ff"}})
    assert damaged == b"XXXXXXXX" + clean[8:100] + b"\xff"


@pytest.mark.parametrize(("spec", "message"), [
    ({"times": ["soon"]}, "times[0]: 'soon' is not a number"),
    ({"transforms": [{"frame": 3, "bone": 0, "matrix": []}]}, "transforms[0].frame: 3 is not an index below 3"),
    ({"frame_names": [{"frame": 0, "bone": 0, "name": "x" * 33}]}, "frame_names[0]: 33 bytes"),
    ({"raw": {"signature": "RTM"}}, "raw.signature: 'RTM' is not 8 bytes"),
    ({"raw": {"cut": 3}}, "raw: unknown key 'cut'"),
    ({"bytes": 1}, "example: unknown key 'bytes'"),
])  # fmt: skip
def test_a_bad_example_names_the_key(spec: dict, message: str) -> None:
    with pytest.raises(SchemaError) as info:
        build_example(spec)
    assert str(info.value).startswith(message)


def test_signature_constant_matches_the_grammar() -> None:
    assert format_layout().root.field("signature").contents.encode() == grammar.SIGNATURE
    assert format_layout().type("rtm_mdat").field("signature").contents.encode() == grammar.MDAT_SIGNATURE


def test_the_compiled_schema_is_the_yaml_parsed() -> None:
    """schemas/compiled.json, which the package reads instead of the YAML, is current."""
    from rtmschema import schema

    folder = Path(__file__).resolve().parents[1] / "schemas"
    texts = [(folder / name).read_text(encoding="utf-8") for name in (*schema.FILES, schema.SETTINGS)]
    assert (folder / schema.COMPILED).read_text(encoding="utf-8") == schema.compiled_text(texts), (
        "schemas/compiled.json is stale: run `python tools/compile_schema.py`")
    assert load() == parse(*texts[:len(schema.FILES)])


def test_a_compiled_schema_of_other_texts_is_not_read(tmp_path, monkeypatch) -> None:
    """A compiled.json made from other YAML (an edited schema, not compiled again) is passed
    over and the YAML parsed; so is one that is not JSON."""
    from rtmschema import schema

    folder = Path(__file__).resolve().parents[1] / "schemas"
    names = (*schema.FILES, schema.SETTINGS)
    for name in names:
        (tmp_path / name).write_text((folder / name).read_text(encoding="utf-8"), encoding="utf-8")
    edited = (tmp_path / "rtm.yaml").read_text(encoding="utf-8").replace(
        "summary: ", "summary: Edited. ", 1)
    (tmp_path / "rtm.yaml").write_text(edited, encoding="utf-8")
    monkeypatch.setattr(schema, "shipped", lambda: tmp_path)
    for compiled in ((folder / schema.COMPILED).read_text(encoding="utf-8"), "{not json"):
        (tmp_path / schema.COMPILED).write_text(compiled, encoding="utf-8")
        schema.shipped_trees.cache_clear()
        try:
            trees = schema.shipped_trees()
        finally:
            schema.shipped_trees.cache_clear()
        assert trees == tuple(schema.parse_yaml((tmp_path / n).read_text(encoding="utf-8"))
                              for n in names)
        assert any("Edited. " in r["summary"] for r in trees[0]["rules"])


def test_json_must_hold_the_yaml_as_it_is() -> None:
    from rtmschema import schema

    with pytest.raises(SchemaError, match="does not hold"):
        schema.compiled_text(["1: a number as a key\n"])
    with pytest.raises(SchemaError, match="cannot hold"):
        schema.compiled_text(["when: 2024-01-01\n"])


def test_a_check_reads_the_compiled_schema_without_pyyaml(tmp_path) -> None:
    import subprocess
    import sys

    path = tmp_path / "a.rtm"
    import rtmschema

    rtmschema.dump(rtmschema.Animation(("pelvis",), np.array([0, 1], np.float32),
                                       np.tile(np.eye(4, 3, dtype=np.float32), (2, 1, 1, 1))), path)
    probe = ("import sys; from rtmschema.cli import main; code = main(['check', sys.argv[1]]); "
             "print(code, 'yaml' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", probe, str(path)], capture_output=True, text=True,
                          env={"PYTHONPATH": str(Path(__file__).resolve().parents[1])}, check=True)
    assert done.stdout.split()[-2:] == ["0", "False"]


def test_the_addon_schema_names_every_game_whose_configs_are_read() -> None:
    # it said "Arma 3" alone, while the configs read include OFP's (CfgMovesMC's StatesExt)
    # and the Arma 2 mod DayZ's (its skeletons in config.cpp)
    from rtmschema.config.model import STATE_CLASSES
    from rtmschema.schema import parse_yaml, shipped

    top = parse_yaml((shipped() / "addon.yaml").read_text(encoding="utf-8"))
    assert "statesext" in STATE_CLASSES
    for game in ("Operation Flashpoint", "Arma 2", "DayZ", "Arma 3"):
        assert game in top["meta"]["application"], game
    assert "OFP" in top["doc"] and "StatesExt" in top["doc"] and "DayZ" in top["doc"]
    assert "CfgSkeletons of a model.cfg, of a config.cpp" in " ".join(top["doc"].split())
