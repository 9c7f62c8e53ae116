"""rtmschema.check: every rule against the schema's examples, every finding
reported, decode faults, select/ignore, sources, and the corpus golden file."""

from __future__ import annotations

import io
import json
import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rtmschema
from rtmschema import Diagnostic, Severity, Skeleton, check
from rtmschema.checks.checker import select_codes
from rtmschema.schema.examples import build_example
from rtmschema.checks.rules import IMPLEMENTATIONS
from rtmschema.schema import file_rule_specs, rule_specs

from conftest import CORPUS, PLAIN, make_animation, needs_corpus

RULES = rule_specs()
GOLDEN = Path(__file__).parent / "data" / "corpus_findings.json"


def example_skeleton(example) -> Skeleton | None:
    if example.skeleton is None:
        return None
    return Skeleton("example", [(bone, parent or None) for bone, parent in example.skeleton])


def found(data: bytes, **kw) -> set[tuple[str, str]]:
    return {(d.code, d.path) for d in check(data, **kw)}


def test_every_schema_rule_has_one_implementation_and_back():
    assert sorted(IMPLEMENTATIONS) == sorted(RULES)


@pytest.mark.parametrize("code", sorted(RULES))
def test_implementation_is_named_for_its_slug(code):
    assert IMPLEMENTATIONS[code].__name__ == RULES[code].slug.replace("-", "_")


FILE_RULES = sorted(file_rule_specs())  # the addon rules' examples are trees: test_addon.py


@pytest.mark.parametrize("code", FILE_RULES)
def test_fail_example_gives_exactly_its_findings(code):
    example = RULES[code].examples["fail"]
    diags = check(build_example(example), skeleton=example_skeleton(example))
    assert {(d.code, d.path) for d in diags} == {(f.code, f.path) for f in example.findings(code)}
    for d in diags:  # metadata is the schema's
        assert d.rule == RULES[d.code].slug
        assert d.severity is Severity.parse(RULES[d.code].severity)
        assert d.message and d.path == rtmschema.errors.render_path(d.parts)


@pytest.mark.parametrize("code", FILE_RULES)
def test_pass_example_gives_nothing(code):
    example = RULES[code].examples["pass"]
    assert check(build_example(example), skeleton=example_skeleton(example)) == []


def test_offsets_point_at_the_field():
    data = build_example({"times": [0, 0.5, 0.4, 1]})
    (d,) = check(data)
    assert (d.code, d.path, d.offset) == ("RTM101", "frames[2].time", 0x264)
    assert np.frombuffer(data, "<f4", count=1, offset=d.offset)[0] == np.float32(0.4)
    assert d.message == "0.4 is lower than the previous time 0.5"


def test_every_finding_is_reported_not_the_first():
    data = build_example({"times": [0, 0.5, 0.4, 0.3, 0.3, 1],
                          "transforms": [{"frame": f, "bone": 1, "matrix": [[-1, 0, 0], [0, 1, 0],
                                                                           [0, 0, 1], [0, 0, 0]]}
                                         for f in (1, 4)]})
    assert found(data) == {
        ("RTM101", "frames[2].time"), ("RTM101", "frames[3].time"), ("RTM102", "frames[4].time"),
        ("RTM304", "frames[1].components[1].transform"),
        ("RTM304", "frames[4].components[1].transform"),
    }


def test_sorted_by_offset():
    data = build_example({"times": [0, "nan", 0.5, 2], "displacement": [0, "inf", 0]})
    offsets = [d.offset for d in check(data)]
    assert offsets == sorted(offsets) and len(offsets) == 4


def test_frames_before_a_fault_are_still_checked():
    data = build_example({"times": ["nan", 0.5, 1, 1]})
    cut = data[:len(data) - 100]  # inside frame 3
    # frame 3 (the duplicate time) is cut, frame 0's NaN is still seen
    assert found(cut) == {("RTM104", "frames[0].time"),
                          ("RTM002", "frames[3].components[1].transform")}


def test_clean_file_is_empty_whatever_the_source(tmp_path):
    data = rtmschema.dumps(make_animation(4, 3, transforms=np.tile(
        np.eye(4, 3, dtype=np.float32), (4, 3, 1, 1))))
    path = tmp_path / "clean.rtm"
    path.write_bytes(data)
    assert check(data) == check(path) == check(str(path)) == check(io.BytesIO(data)) == []


def test_random_matrices_are_caught():
    """A clearly broken matrix (random values) is never quiet."""
    anim = make_animation(20, 5, seed=3)
    codes = {d.code for d in check(rtmschema.dumps(anim))}
    assert {"RTM302", "RTM303"} <= codes


def test_real_scale_is_info_and_export_noise_is_quiet():
    def matrix(sx, cos=0.0):
        return [[sx, 0, 0], [cos, float(np.sqrt(1 - cos * cos)), 0], [0, 0, 1], [0, 0, 0]]
    noisy = build_example({"transforms": [{"frame": 0, "bone": 0, "matrix": matrix(1.007, 0.015)},
                                          {"frame": 1, "bone": 1, "matrix": matrix(0.995)}]})
    assert check(noisy) == []
    scaled = build_example({"transforms": [{"frame": 2, "bone": 1, "matrix": matrix(0.904)}]})
    (d,) = check(scaled)
    assert (d.code, d.severity) == ("RTM303", Severity.INFO)


def test_select_and_ignore_like_ruff():
    everything = sorted(RULES)
    assert select_codes() == everything
    assert select_codes("RTM1") == [c for c in everything if c.startswith("RTM1")]
    assert select_codes("RTM1", ignore="RTM105") == ["RTM101", "RTM102", "RTM103", "RTM104"]
    assert select_codes(["RTM101"], ignore=["RTM1"]) == ["RTM101"]  # the longer entry wins
    assert select_codes(ignore="rtm2, RTM3") == [c for c in everything if c[3] not in "23"]
    with pytest.raises(ValueError, match="RTM9"):
        select_codes("RTM9")
    data = build_example({"times": [0.25, 0.5, 0.4]})
    assert found(data) == {("RTM101", "frames[2].time"), ("RTM105", "frames[0].time"),
                           ("RTM105", "frames[2].time")}
    assert found(data, ignore="RTM105") == {("RTM101", "frames[2].time")}
    assert found(data, select="RTM105", ignore=["RTM10"]) == {("RTM105", "frames[0].time"),
                                                              ("RTM105", "frames[2].time")}


def test_skeleton_rules_need_a_skeleton_and_take_a_name():
    example = RULES["RTM401"].examples["fail"]
    data = build_example(example)
    assert not {c for c, _ in found(data)} & {"RTM401", "RTM402", "RTM403"}
    anim = make_animation(2, 2, bones=("pelvis", "NoSuchBone"))
    diags = check(rtmschema.dumps(anim), skeleton="OFP2_ManSkeleton", select="RTM4")
    by_code = {}
    for d in diags:
        by_code.setdefault(d.code, []).append(d)
    assert [d.path for d in by_code["RTM401"]] == ["bones[1]"]
    assert [d.path for d in by_code["RTM402"]] == ["bones[0]"]  # the builtin spells it Pelvis
    missing = Skeleton.builtin("OFP2_ManSkeleton")
    assert len(by_code["RTM403"]) == len(missing.bones) - 1
    assert {d.path for d in by_code["RTM403"]} == {"bones"}


def test_undecodable_bytes_give_their_fault():
    assert found(b"") == {("RTM002", "header.Signature")}
    assert found(b"BMTR\x05\0\0\0junk") == {("RTM002", "displacement")}  # binarised, cut short
    assert found(b"BMTR\x07\0\0\0junk") == {("RTM607", "header.Version")}
    assert found(b"BMTX\x05\0\0\0junk") == {("RTM001", "header.Signature")}
    assert found(b"RTM_MDAT\0\0\0\0\x05\0\0\0") == {("RTM002", "properties[0].phase")}


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_never_raises_on_damaged_bytes(data):
    base = build_example({"properties": [[0.5, "StepSound", ""]]})
    cut = data.draw(st.integers(0, len(base)))
    pos = data.draw(st.integers(0, len(base) - 1))
    noise = data.draw(st.binary(min_size=1, max_size=8))
    damaged = (base[:pos] + noise + base[pos + len(noise):])[:cut] + data.draw(st.binary(max_size=90))
    diags = check(damaged)
    assert all(isinstance(d, Diagnostic) and 0 <= d.offset <= len(damaged) for d in diags)
    assert [d.offset for d in diags] == sorted(d.offset for d in diags)


@needs_corpus
def test_corpus_findings_match_the_golden_file():
    """Regenerate with tools/corpus_findings.py after a deliberate change."""
    golden = json.loads(GOLDEN.read_text())
    files = sorted(CORPUS.glob("*.rtm"))
    assert sorted(golden) == [p.name for p in files]
    for path in files:
        got: dict[str, list[str]] = {}
        for d in check(path):
            got.setdefault(d.code, []).append(d.path)
        assert got == golden[path.name], path.name


@needs_corpus
def test_plain_corpus_files_are_quiet_on_matrices():
    """Real exports' skew and scale stay under the tolerances (no RTM30x at all)."""
    for path in PLAIN:
        assert not [d for d in check(path, select="RTM3")], path.name


def test_junk_after_the_nul_is_padding_not_another_name():
    junk = "Pelvis".encode().hex() + "00" + "7474506163" + "6b"   # Pelvis\0ttPack
    other = "Spine2".encode().hex() + "00" + "ff" * 20          # another name, then junk
    data = build_example({"name_bytes": [{"frame": 1, "bone": 0, "hex": junk},
                                         {"frame": 2, "bone": 0, "hex": junk},
                                         {"frame": 2, "bone": 1, "hex": other}]})
    diags = check(data)
    assert {(d.code, d.path) for d in diags} == {
        ("RTM206", "frames[1].components[0].name"),   # the bone's first field with junk
        ("RTM201", "frames[2].components[1].name"),
        ("RTM206", "frames[2].components[1].name"),
    }
    padding = [d for d in diags if d.code == "RTM206"]
    assert "'Pelvis' in 2 of its 4 name fields" in padding[0].message
    assert "'Spine' in 1 of its 4 name fields" in padding[1].message


def test_severity_is_its_text_and_keeps_its_order():
    [d] = check(build_example({"times": [0, 0.5, 0.4, 1]}), select="RTM101")
    assert d.severity == "error" and "error" == d.severity and d.severity != "warning"
    assert {"error": 1}[d.severity] == 1 and {d.severity: 1}["error"] == 1  # hashed as its text
    assert hash(Severity.WARNING) == hash("warning")
    assert Severity.ERROR > Severity.WARNING > Severity.INFO
    assert sorted(Severity) == [Severity.INFO, Severity.WARNING, Severity.ERROR]
    assert d.severity >= "warning" and "info" < d.severity  # by rank, not alphabetically
    assert f"{d.severity}" == str(d.severity) == "error"
    assert json.loads(json.dumps({"s": d.severity})) == {"s": "error"}
    assert pickle.loads(pickle.dumps(d.severity)) is Severity.ERROR
    assert Severity.parse("Warning") is Severity.WARNING
    with pytest.raises(TypeError):
        Severity.ERROR > "fatal"
    with pytest.raises(TypeError):
        Severity.ERROR > 1


def test_selecting_only_skeleton_rules_without_a_skeleton_is_refused():
    data = rtmschema.dumps(make_animation(3, 2))
    for select in ("RTM401", "RTM4", ["RTM1", "RTM40"]):
        with pytest.raises(ValueError, match="checks bones against a skeleton"):
            check(data, select=select)
    assert check(data, select="RTM") == check(data)  # RTM4 among others: the others run
    assert [d.code for d in check(data, select="RTM401", skeleton="OFP2_ManSkeleton")] == [
        "RTM401", "RTM401"]  # Bone0, Bone1 are not the builtin skeleton's
    assert RULES["RTM401"].needs_skeleton and not RULES["RTM101"].needs_skeleton


def test_ignore_wins_a_tie_and_extend_select_adds():
    from rtmschema.checks.checker import Checker, Selection, resolve_codes

    assert select_codes("RTM101", ignore="RTM101") == []  # the same entry: ignore wins
    assert select_codes("RTM1,RTM2", ignore="RTM2") == [c for c in sorted(RULES) if c.startswith("RTM1")]
    levels = [Selection(select="RTM1"), Selection(extend_select="RTM201")]
    assert resolve_codes(levels) == [c for c in sorted(RULES) if c.startswith("RTM1")] + ["RTM201"]
    assert resolve_codes([Selection(select="RTM1", extend_select="RTM201", ignore="RTM201")]) == \
        [c for c in sorted(RULES) if c.startswith("RTM1")]
    with pytest.raises(TypeError):
        Checker("OFP2_ManSkeleton")  # every option by name


def test_a_selection_may_be_any_iterable_of_str_and_nothing_else(tmp_path):
    """A generator was read by the first step only (the skeleton test): the checker
    got none of its codes, ran no rule and called a broken file clean."""
    data = build_example({"bones": ["a"], "times": [1, 0]})  # RTM101: times going back
    assert [d.code for d in check(data, select=["RTM101"])] == ["RTM101"]
    for select in ((c for c in ["RTM101"]), iter(["RTM101"]), {"RTM101"}, ("time-order",)):
        assert [d.code for d in check(data, select=select)] == ["RTM101"]
    assert check(data, select="RTM101,RTM102", ignore=(c for c in ["RTM101"])) == []
    path = tmp_path / "a.rtm"
    path.write_bytes(data)
    assert [d.code for d in check(tmp_path, select=(c for c in ["RTM101"]))] == ["RTM101"]
    for bad in (101, [101], b"RTM1", [None]):
        with pytest.raises(TypeError, match="select: expected codes, prefixes or slugs as str"):
            check(data, select=bad)
    with pytest.raises(TypeError, match="ignore: expected codes"):
        select_codes(ignore=[1])
    with pytest.raises(TypeError, match=r"as str, got 5$"):  # the first that is not
        select_codes(select=["RTM101", 5, 6.5])


def test_the_checker_counts_the_rules_it_is_told_to_count():
    from rtmschema.checks.checker import Checker
    from rtmschema.checks.diagnostics import Counted
    from rtmschema.checks.rules import COUNTERS

    bones = [f"b{i}" for i in range(5)]
    skew = [[1, 0, 0], [0.7, 0.7, 0], [0, 0, 1], [0, 0, 0]]
    data = bytearray(build_example({"bones": bones, "times": [0, 0.5, 1],
                                    "transforms": [{"frame": 1, "bone": 2, "matrix": skew}]}))
    for b, name in enumerate(bones):  # junk after every header name's NUL: RTM206 a bone
        data[28 + 32 * b + len(name) + 1] = ord("J")
    checker = Checker()
    made = checker(bytes(data))
    assert sorted({d.code for d in made}) == ["RTM206", "RTM302"]
    found, counted = checker.run(bytes(data), frozenset({"RTM206", "RTM101"}))
    assert found == [d for d in made if d.code != "RTM206"]
    assert counted == [Counted("RTM206", Severity.INFO, "safe", 5)]  # none where none is found
    # a rule with no counter of its own is counted by its findings
    found, counted = checker.run(bytes(data), frozenset({"RTM206", "RTM302"}))
    assert found == [] and "RTM302" not in COUNTERS
    assert counted == [Counted("RTM206", Severity.INFO, "safe", 5), Counted("RTM302", Severity.WARNING, "unsafe", 1)]


def test_a_folder_with_a_file_that_cannot_be_read_is_not_called_clean(tmp_path):
    """check(folder) returned the findings alone: a FIFO among the animations, a file
    over the size limit were left out without a word, and the folder came back []."""
    import os

    from rtmschema.checks.tree import UncheckedError
    from rtmschema.limits import Limits

    broken = build_example({"bones": ["a"], "times": [1, 0]})  # RTM101
    (tmp_path / "a.rtm").write_bytes(broken)
    assert [d.code for d in check(tmp_path, select="RTM101")] == ["RTM101"]
    (tmp_path / "big.rtm").write_bytes(broken + bytes(4096))
    os.mkfifo(tmp_path / "pipe.rtm")
    with pytest.raises(UncheckedError) as info:
        check(tmp_path, select="RTM101", limits=Limits(file_bytes=len(broken)))
    assert [(Path(p).name, why) for p, why in info.value.unread] == [
        ("big.rtm", f"larger than the limit of {len(broken)} bytes ({len(broken)} bytes): {len(broken) + 4096} bytes"),
        ("pipe.rtm", "a FIFO, not a regular file: skipped")]
    assert [(Path(d.file).name, d.code) for d in info.value.diagnostics] == [("a.rtm", "RTM101")]
    assert str(info.value).startswith("2 of the files could not be checked: ")


def test_jobs_is_a_whole_number_of_processes(tmp_path):
    # 2.5 reached the pool's range() as a TypeError of its own; -1 and True ran serially
    from rtmschema.checks.tree import check_tree
    for name in ("a.rtm", "b.rtm"):
        (tmp_path / name).write_bytes(build_example({"times": [1, 0]}))
    serial = check_tree([tmp_path], jobs=0)
    assert [("RTM101" in [d.code for d in r.diagnostics]) for r in serial] == [True, True]
    assert check_tree([tmp_path], jobs=2) == serial
    for bad, error in ((2.5, TypeError), (True, TypeError), ("2", TypeError), (-1, ValueError)):
        with pytest.raises(error, match=f"jobs is a whole number of worker processes, not {bad!r}"):
            check_tree([tmp_path], jobs=bad)


def _counts_both_ways(data: bytes) -> tuple[dict[str, int], dict[str, int]]:
    """Per counted rule: the findings its rule makes, and what its counter says."""
    from rtmschema.checks.checker import Checker
    from rtmschema.checks.rules import COUNTERS

    checker = Checker()
    made: dict[str, int] = dict.fromkeys(COUNTERS, 0)
    for d in checker(data):
        if d.code in COUNTERS:
            made[d.code] += 1
    counted = dict.fromkeys(COUNTERS, 0)
    counted.update({c.code: c.n for c in checker.run(data, frozenset(COUNTERS))[1]})
    return made, counted


@st.composite
def _padded_and_scaled(draw) -> bytes:
    """A plain file with junk after some names' NUL (header and frame fields), some
    matrices scaled and some not finite: what RTM206's and RTM303's counters count."""
    from rtmschema import layout

    n_frames, n_bones = draw(st.integers(0, 4)), draw(st.integers(1, 4))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    m = np.zeros((n_frames, n_bones, 4, 3), np.float32)
    m[..., :3, :] = np.eye(3, dtype=np.float32)
    m[..., :3, :] *= rng.choice([1.0, 1.0, 0.5, 1.02, 1.2], (n_frames, n_bones, 3, 1))
    m[rng.random((n_frames, n_bones)) < 0.2, 0, 0] = rng.choice([np.nan, np.inf])
    anim = make_animation(n_frames, n_bones, bones=tuple(f"B{b}" * draw(st.integers(1, 9))
                                                         for b in range(n_bones)), transforms=m)
    data = bytearray(rtmschema.dumps(anim))
    header = np.frombuffer(data, np.uint8, count=32 * n_bones, offset=28).reshape(n_bones, 32)
    frames = np.frombuffer(data, layout.frame_dtype(n_bones), offset=28 + 32 * n_bones)
    for fields in (header[None], frames["Components"]["BoneName"]):
        junk = rng.random(fields.shape[:2]) < draw(st.sampled_from([0.0, 0.3, 1.0]))
        fields[junk, 31] = rng.integers(1, 256, int(junk.sum()), dtype=np.uint8)
    return bytes(data)


@settings(max_examples=80, deadline=None)
@given(_padded_and_scaled())
def test_every_counter_counts_what_its_rule_finds(data):
    made, counted = _counts_both_ways(data)
    assert counted == made


@pytest.mark.parametrize("code", ["RTM206", "RTM303"])
def test_the_counted_rules_of_many_findings_have_counters_that_find_them(code):
    from rtmschema.checks.rules import COUNTERS

    bones = [f"b{i}" for i in range(3)]
    wide = [[1.5, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]
    data = bytearray(build_example({"bones": bones, "times": [0, 0.5, 1], "transforms": [
        {"frame": f, "bone": b, "matrix": wide} for f in range(3) for b in range(3)]}))
    data[28 + 32 + 5] = ord("J")  # bones[1]'s header field
    assert code in COUNTERS
    made, counted = _counts_both_ways(bytes(data))
    assert made[code] == counted[code] == {"RTM206": 1, "RTM303": 9}[code]


@needs_corpus
def test_the_counters_agree_with_their_rules_on_the_corpus():
    totals = {}
    for path in sorted(CORPUS.glob("*.rtm")):
        made, counted = _counts_both_ways(path.read_bytes())
        assert counted == made, path.name
        for code, n in made.items():
            totals[code] = totals.get(code, 0) + n
    assert totals["RTM206"] > 0  # most real files pad their names with junk
