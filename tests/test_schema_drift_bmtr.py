"""schemas/bmtr.yaml against the BMTR section of the construct grammar.

The grammar's BMTR structs use what Kaitai cannot export (NUL-terminated
strings, half floats, LZO1X payloads), so this walks them directly: names,
order, ids, static sizes, types, counts, optional fields and the end check.
"""

from __future__ import annotations

import dataclasses

from construct import Array, Const, FormatField, IfThenElse, NullTerminated, StringEncoded, Terminated, Validator
from test_schema_drift import STRUCTS, expected_id, grammar_fields, static_size

from rtmschema import grammar
from rtmschema.schema.ksy import _KAITAI_NUMBERS, _expression
from rtmschema.layout import unwrap
from rtmschema.schema import Field, Layout, format_layout

#: Kaitai has no half float: binary16 fields are u2 in the schema.
_NUMBERS = {**_KAITAI_NUMBERS, "e": "u2"}


def _grammar_type(con) -> tuple[str | None, object]:
    """(Kaitai type or None, repeat count or None) of a construct field."""
    con = unwrap(con)
    count = None
    if isinstance(con, IfThenElse):
        con = unwrap(con.thensubcon)
    if isinstance(con, Validator):  # the values it allows are the schema's `valid`
        con = unwrap(con.subcon)
    if isinstance(con, Array):
        count, con = _expression(con.count), unwrap(con.subcon)
    if isinstance(con, FormatField):
        return _NUMBERS[con.fmtstr[1:]], count
    if isinstance(con, StringEncoded) and isinstance(con.subcon, NullTerminated):
        return "strz", count
    if isinstance(con, Const):
        return None, count
    if isinstance(con, grammar.BmtrPayload):
        return "-size", count  # the schema describes its size in words
    names = {id(v): k for k, v in STRUCTS.items()}
    return names.get(id(con), type(con).__name__), count


def _schema_type(lay: Layout, f: Field) -> str | None:
    if f.size_text is not None:
        return "-size"
    if f.type in lay.types:
        return lay.types[f.type].grammar
    return f.type


def drift(lay: Layout) -> list[str]:
    problems: list[str] = []
    for name, t in {lay.root.name: lay.root, **lay.types}.items():
        struct = STRUCTS.get(t.grammar)
        if struct is None:
            problems.append(f"{name}: -grammar {t.grammar!r} is no struct of rtmschema.grammar")
            continue
        got, want = [f.grammar for f in t.seq], grammar_fields(struct)
        if got != want:
            problems.append(f"{name}: fields {got} here, {want} in {t.grammar}")
            continue
        subcons = {sc.name: sc for sc in struct.subcons if sc.name}
        for f in t.seq:
            sc = subcons[f.grammar]
            if f.id != expected_id(f.grammar):
                problems.append(f"{name}.{f.id}: the id of {f.grammar} is {expected_id(f.grammar)}")
            kind, count = _grammar_type(sc)
            if _schema_type(lay, f) != kind and not (kind is None and f.contents is not None):
                problems.append(f"{name}.{f.id}: type {_schema_type(lay, f)!r} here, {kind!r} in the grammar")
            if f.repeat_expr != count:
                problems.append(f"{name}.{f.id}: repeat-expr {f.repeat_expr!r} here, {count!r} in the grammar")
            optional = isinstance(unwrap(sc), IfThenElse)
            if (f.if_expr is not None) != optional:
                problems.append(f"{name}.{f.id}: optional here or in the grammar, not both")
            elif not optional and static_size(sc) != lay.size_of(f).static:
                problems.append(f"{name}.{f.id}: {lay.size_of(f)} bytes here, {static_size(sc)} in the grammar")
        if (name == lay.root.name) and lay.terminated != any(sc is Terminated for sc in struct.subcons):
            problems.append(f"root: -terminated {lay.terminated}, the grammar disagrees")
    return problems


def test_bmtr_schema_matches_the_grammar() -> None:
    assert drift(format_layout("bmtr")) == []
    assert format_layout("bmtr").root.grammar == "BmtrFile" and grammar.BmtrTransform.sizeof() == 14


def _with_field(lay: Layout, type_name: str, field_id: str, **changes) -> Layout:
    t = lay.type(type_name)
    seq = tuple(dataclasses.replace(f, **changes) if f.id == field_id else f for f in t.seq)
    if t is lay.root:
        return dataclasses.replace(lay, root=dataclasses.replace(t, seq=seq))
    return dataclasses.replace(lay, types={**lay.types, type_name: dataclasses.replace(t, seq=seq)})


def test_bmtr_drift_is_caught() -> None:
    lay = format_layout("bmtr")
    assert drift(_with_field(lay, "bmtr_transform", "quaternion", repeat_expr=3)) == [
        "bmtr_transform.quaternion: repeat-expr 3 here, 4 in the grammar",
        "bmtr_transform.quaternion: 6 bytes here, 8 in the grammar",
    ]
    assert drift(_with_field(lay, "bmtr_transform", "translation", type="f4")) == [
        "bmtr_transform.translation: type 'f4' here, 'u2' in the grammar",
        "bmtr_transform.translation: 12 bytes here, 6 in the grammar",
    ]
    assert drift(_with_field(lay, "bmtr", "bone_names", repeat_expr="n_bones")) == [
        "bmtr.bone_names: repeat-expr 'n_bones' here, 'no_of_bones' in the grammar"
    ]
    assert drift(_with_field(lay, "bmtr_frame", "compressed", if_expr=None)) == [
        "bmtr_frame.compressed: optional here or in the grammar, not both",
    ]
    assert drift(dataclasses.replace(lay, terminated=False)) == ["root: -terminated False, the grammar disagrees"]
