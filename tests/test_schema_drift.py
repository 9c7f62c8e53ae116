"""schemas/rtm.yaml against the construct grammar: any disagreement is a failure.

Names, order and sizes are checked against the grammar's structs directly;
types, counts (repeat-expr), contents and encodings against the grammar's
Kaitai export (:func:`rtmschema.schema.ksy.to_ksy`, itself a walk of the grammar).
"""

from __future__ import annotations

import dataclasses

from construct import Prefixed, SizeofError, StringEncoded, Struct, Terminated

from rtmschema import grammar
from rtmschema.schema.ksy import snake_case, to_ksy
from rtmschema.layout import unwrap
from rtmschema.schema import Layout, format_layout

STRUCTS = {name: value for name, value in vars(grammar).items() if isinstance(value, Struct)}
STRINGS = ("str", "strz")


def grammar_fields(struct: Struct) -> list[str]:
    """The struct's field names in order; a PascalString ``X`` is ``X.length`` then ``X``."""
    names = []
    for sc in struct.subcons:
        if sc is Terminated:
            continue
        inner = unwrap(sc)
        if isinstance(inner, StringEncoded) and isinstance(inner.subcon, Prefixed):
            names.append(f"{sc.name}.length")
        names.append(sc.name)
    return names


def static_size(con) -> int | None:
    try:
        return con.sizeof()
    except SizeofError:
        return None


def expected_id(grammar_name: str) -> str:
    if grammar_name.endswith(".length"):
        return "len_" + snake_case(grammar_name.removesuffix(".length"))
    return snake_case(grammar_name)


def drift(lay: Layout) -> list[str]:
    """Every disagreement between ``lay`` and the grammar, one line each."""
    problems: list[str] = []
    spec = to_ksy()
    theirs_by_type = {spec["meta"]["id"]: spec, **spec["types"]}
    ours_by_type = {lay.root.name: lay.root, **lay.types}
    if set(ours_by_type) != set(theirs_by_type):
        problems.append(f"types {sorted(ours_by_type)} here, {sorted(theirs_by_type)} in the grammar")
    for name, t in ours_by_type.items():
        struct = STRUCTS.get(t.grammar)
        if struct is None or name not in theirs_by_type:
            problems.append(f"{name}: -grammar {t.grammar!r} is no struct of rtmschema.grammar")
            continue
        got, want = [f.grammar for f in t.seq], grammar_fields(struct)
        if got != want:
            problems.append(f"{name}: fields {got} here, {want} in {t.grammar}")
        subcons = {sc.name: sc for sc in struct.subcons if sc.name}
        for f in t.seq:
            if f.id != expected_id(f.grammar):
                problems.append(f"{name}.{f.id}: the id of {f.grammar} is {expected_id(f.grammar)}")
            sc = subcons.get(f.grammar)
            if sc is not None and static_size(sc) != lay.size_of(f).static:
                problems.append(f"{name}.{f.id}: {lay.size_of(f)} bytes here, "
                                f"{static_size(sc)} in {t.grammar}.{f.grammar}")
        if lay.type_size(name).static != static_size(struct):
            problems.append(f"{name}: {lay.type_size(name)} bytes here, {static_size(struct)} "
                            f"in {t.grammar}")
        theirs = [e for e in theirs_by_type[name]["seq"] if e["id"] != "end_of_file"]
        if [f.id for f in t.seq] != [e["id"] for e in theirs]:
            continue  # reported above, by grammar name
        for f, e in zip(t.seq, theirs):
            raw_as_text = f.type in STRINGS and "type" not in e and "size" in e
            for key, mine in (("type", f.type), ("size", f.size), ("contents", f.contents),
                              ("encoding", f.encoding), ("repeat-expr", f.repeat_expr)):
                if raw_as_text and key in ("type", "encoding"):
                    continue  # the grammar's raw name bytes, read here as a string
                if mine != e.get(key):
                    problems.append(f"{name}.{f.id}: {key} {mine!r} here, {e.get(key)!r} in the grammar")
            if (f.if_expr is None) != ("if" not in e):
                problems.append(f"{name}.{f.id}: optional here or in the grammar, not both")
    terminated = any(e["id"] == "end_of_file" for e in spec["seq"])
    if lay.terminated != terminated:
        problems.append(f"root: -terminated {lay.terminated}, the grammar {terminated}")
    ours_inst = {i.id: (i.pos, i.size) for i in lay.instances}
    theirs_inst = {k: (v["pos"], v["size"]) for k, v in spec.get("instances", {}).items()}
    if ours_inst != theirs_inst:
        problems.append(f"instances {ours_inst} here, {theirs_inst} in the grammar")
    return problems


def test_schema_matches_the_grammar() -> None:
    assert drift(format_layout()) == []


def _with_type(lay: Layout, name: str, **changes) -> Layout:
    types = dict(lay.types)
    types[name] = dataclasses.replace(types[name], **changes)
    return dataclasses.replace(lay, types=types)


def _with_field(lay: Layout, type_name: str, field_id: str, **changes) -> Layout:
    t = lay.type(type_name)
    seq = tuple(dataclasses.replace(f, **changes) if f.id == field_id else f for f in t.seq)
    return _with_type(lay, type_name, seq=seq)


def test_swapped_fields_are_drift() -> None:
    lay = format_layout()
    frame = lay.type("rtm_frame")
    problems = drift(_with_type(lay, "rtm_frame", seq=frame.seq[::-1]))
    assert problems == ["rtm_frame: fields ['Components', 'FrameTime'] here, "
                        "['FrameTime', 'Components'] in RtmFrame"]


def test_a_wrong_size_is_drift() -> None:
    problems = drift(_with_field(format_layout(), "rtm_component", "bone_name", size=31))
    assert "rtm_component.bone_name: 31 bytes here, 32 in RtmComponent.BoneName" in problems
    assert "rtm_component: 79 bytes here, 80 in RtmComponent" in problems
    assert "rtm_component.bone_name: size 31 here, 32 in the grammar" in problems


def test_a_wrong_count_is_drift() -> None:
    problems = drift(_with_field(format_layout(), "transform", "triplet", repeat_expr=3))
    assert "transform.triplet: repeat-expr 3 here, 4 in the grammar" in problems
    problems = drift(_with_field(format_layout(), "rtm_frame", "components", repeat_expr="n_bones"))
    assert problems == ["rtm_frame.components: repeat-expr 'n_bones' here, "
                        "'_parent.n_bones' in the grammar"]


def test_a_wrong_type_or_name_is_drift() -> None:
    problems = drift(_with_field(format_layout(), "rtm_mdat", "reserved", type="f4"))
    assert problems == ["rtm_mdat.reserved: type 'f4' here, 'u4' in the grammar"]
    problems = drift(_with_field(format_layout(), "rtm_frame", "frame_time", id="time"))
    assert "rtm_frame.time: the id of FrameTime is frame_time" in problems
    problems = drift(_with_field(format_layout(), "rtm_frame", "frame_time", grammar="Time"))
    assert problems[0] == "rtm_frame: fields ['Time', 'Components'] here, ['FrameTime', 'Components'] in RtmFrame"


def test_dropping_the_end_check_is_drift() -> None:
    problems = drift(dataclasses.replace(format_layout(), terminated=False))
    assert problems == ["root: -terminated False, the grammar True"]
