"""The grammar walker on its own: NUL-terminated strings (in bulk), If,
validators, counts checked against the bytes left, hooks, partial results."""

from __future__ import annotations

import struct

import pytest
from construct import Array, If, Int8ul, Int16ul, Int32ul, Struct, this

from rtmschema.errors import CorruptError, DecodeError, TruncatedError
from rtmschema.grammar import Asciiz, OneOf
from rtmschema.walk import Walk

Names = Struct(
    "Version" / OneOf(Int32ul, (1, 2)),
    "n" / Int32ul,
    "Names" / Array(this.n, Asciiz),
    "Extra" / If(this.Version >= 2, Int8ul),
)
PATHS = {"Names": ("names",)}


def _data(names: list[bytes], version: int = 2, n: int | None = None) -> bytes:
    body = b"".join(name + b"\0" for name in names)
    return struct.pack("<II", version, len(names) if n is None else n) + body + (b"\7" if version >= 2 else b"")


def test_strings_in_bulk_with_their_places():
    names = [b"pelvis", b"", b"\xe9t\xe9", b"x" * 40]
    walk = Walk(_data(names), PATHS, counts=True)
    tree, end = walk.read(Names, 0)
    assert tree.Names == ["pelvis", "", "\xe9t\xe9", "x" * 40] and tree.Extra == 7 and end == len(_data(names))
    assert walk.offset_of(("names", 2)) == 8 + 7 + 1
    assert walk.span_of(("names", 3)) == (8 + 7 + 1 + 4, 41)  # with its NUL
    with pytest.raises(KeyError):
        walk.offset_of(("names", 4))


def test_if_leaves_out_an_absent_field():
    walk = Walk(_data([b"a"], version=1), PATHS, counts=True)
    tree, _ = walk.read(Names, 0)
    assert tree.Extra is None and ("Extra",) not in walk.offsets and ("Version",) in walk.offsets


def test_a_validator_names_its_field():
    with pytest.raises(CorruptError) as info:
        Walk(_data([b"a"], version=7), PATHS).read(Names, 0)
    assert (info.value.path, info.value.offset) == ("Version", 0) and "1, 2" in info.value.reason


def test_a_count_the_bytes_cannot_hold_fails_at_the_count():
    data = _data([b"a", b"b"], n=10**9)
    with pytest.raises(TruncatedError) as info:
        Walk(data, PATHS, counts=True).read(Names, 0)
    assert (info.value.path, info.value.offset) == ("n", 4)
    assert info.value.partial.n == 10**9  # kept, for whoever reports the count


def test_a_string_without_its_nul_keeps_those_before():
    data = _data([b"ab", b"cd"])[:-3]  # "cd" loses its NUL (and Extra is gone)
    walk = Walk(data, PATHS, counts=True)
    with pytest.raises(TruncatedError) as info:
        walk.read(Names, 0)
    assert info.value.path == "names[1]" and info.value.offset == len(data)
    assert info.value.partial.Names == ["ab"]
    assert walk.span_of(("names", 1)) == (11, 1)  # the part that is there


def test_a_hook_reads_its_construct():
    Item = Struct("v" / Int8ul)
    Outer = Struct("n" / Int32ul, "Items" / Array(this.n, Item))
    seen = []

    def hook(walk, offset, parts, ctx):
        seen.append((offset, parts, ctx.n))
        if walk.data[offset] == 0xFF:
            raise DecodeError("bad item", offset=offset, parts=parts)
        return walk.data[offset] * 2, offset + 1

    tree, _ = Walk(b"\3\0\0\0\1\2\3", hooks={Item: hook}).read(Outer, 0)
    assert tree.Items == [2, 4, 6] and seen[1] == (5, ("Items", 1), 3)
    with pytest.raises(DecodeError) as info:
        Walk(b"\3\0\0\0\1\xff\3", hooks={Item: hook}).read(Outer, 0)
    assert info.value.partial.Items == [2] and info.value.path == "Items[1]"


# --- arrays of flat records (properties, keystones), read in bulk ---

from rtmschema import grammar  # noqa: E402
from rtmschema.layout import BMTR_PATH_NAMES  # noqa: E402
from rtmschema.walk import Records  # noqa: E402

PROPS = [(0.25, "Step", "Sound"), (0.5, "", ""), (1.0, "\xe9" * 255, "x\0y")]


def _mdat(props=PROPS) -> bytes:
    return grammar.RtmMdat.build(dict(Reserved=0, nProperties=len(props),
                                      Properties=[dict(Phase=p, Name=n, Value=v) for p, n, v in props]))


def _layout(props=PROPS, at=16) -> list[list[tuple[str, int, int]]]:
    """Each property's fields as (segment, start, end), laid out by hand."""
    out = []
    for _, name, value in props:
        fields = [("phase", at, at + 4)]
        at += 4
        for seg, text in (("name", name), ("value", value)):
            fields.append((seg, at, at + 1 + len(text)))
            at += 1 + len(text)
        out.append(fields)
    return out


def test_records_in_bulk_with_their_places():
    data = _mdat()
    walk = Walk(data)
    tree, end = walk.read(grammar.RtmMdat, 0)
    assert end == len(data) and isinstance(tree.Properties, Records)
    assert [(p.Phase, p.Name, p.Value) for p in tree.Properties] == PROPS
    assert tree.Properties[1] == grammar.RtmMdat.parse(data).Properties[1]
    listed = {}
    for i, fields in enumerate(_layout()):
        assert walk.offset_of(("properties", i)) == fields[0][1]
        assert walk.span_of(("properties", i)) == (fields[0][1], fields[-1][2] - fields[0][1])
        listed[("properties", i)] = fields[0][1]
        for seg, start, stop in fields:
            assert walk.span_of(("properties", i, seg)) == (start, stop - start)
            assert ("properties", i, seg) in walk.offsets
            listed[("properties", i, seg)] = start
    assert ("properties", 3) not in walk.offsets and ("properties", 0, "other") not in walk.offsets
    with pytest.raises(KeyError):
        walk.offset_of(("properties", 3, "name"))
    # iterated, the offsets list every field, as a field-by-field walk would have
    assert {k: v for k, v in walk.offsets.items() if k[:1] == ("properties",) and len(k) > 1} == listed


@pytest.mark.parametrize("cut", range(16, len(_mdat())))
def test_a_record_the_data_ends_in_fails_at_its_field(cut):
    layout = _layout()
    i, seg = next((i, seg) for i, fields in enumerate(layout) for seg, _, stop in fields if stop > cut)
    with pytest.raises(TruncatedError) as info:
        Walk(_mdat()[:cut]).read(grammar.RtmMdat, 0)
    assert info.value.parts == ("properties", i, seg) and info.value.offset == cut
    assert [(p.Phase, p.Name, p.Value) for p in info.value.partial.Properties] == PROPS[:i]


def test_keystones_in_bulk_and_the_one_the_data_ends_in():
    keys = [dict(Type=0, Name="a", Phase=0.5, Value=""), dict(Type=-1, Name="", Phase=2.0, Value="b\xff")]
    data = grammar.BmtrKeystones.build(dict(Zero=0, nFrameProperties=2, FrameProperties=keys))
    walk = Walk(data, BMTR_PATH_NAMES, counts=True)
    tree, end = walk.read(grammar.BmtrKeystones, 0)
    assert end == len(data) and [dict(k) for k in tree.FrameProperties] == keys
    cols = tree.FrameProperties.columns
    assert cols["Type"].tolist() == [0, -1] and cols["Name"] == ["a", ""]
    assert tree.FrameProperties.lengths("Value").tolist() == [0, 2]
    assert walk.span_of(("keystones", 1, "type")) == (8 + 11, 4)
    assert walk.span_of(("keystones", 1, "value")) == (8 + 11 + 9, 3)
    with pytest.raises(TruncatedError) as info:
        Walk(data[:-1], BMTR_PATH_NAMES).read(grammar.BmtrKeystones, 0)
    assert info.value.parts == ("keystones", 1, "value") and len(info.value.partial.FrameProperties) == 1


# --- the places of the first string, nested strings, hooked arrays, counts of unknown-size items ---

from construct import Bytes  # noqa: E402


def test_the_first_string_starts_at_the_array():
    data = _data([b"ab", b"c"])
    walk = Walk(data, PATHS, counts=True)
    walk.read(Names, 0)
    assert walk.span_of(("names", 0)) == (8, 3) and walk.span_of(("names", 1)) == (11, 2)


def test_strings_nested_a_level_down_have_their_places():
    Outer = Struct("inner" / Struct("n" / Int8ul, "names" / Array(this.n, Asciiz)))
    data = b"\3" + b"ab\0" + b"\0" + b"xyz\0"
    walk = Walk(data)
    tree, end = walk.read(Outer, 0)
    assert tree.inner.names == ["ab", "", "xyz"] and end == len(data)
    assert [walk.span_of(("inner", "names", i)) for i in range(3)] == [(1, 3), (4, 1), (5, 4)]


def test_a_hooked_array_that_faults_keeps_the_last_good_items_end():
    Item = Struct("v" / Int8ul)
    Outer = Struct("n" / Int32ul, "Items" / Array(this.n, Item))

    def hook(walk, offset, parts, ctx):
        if walk.data[offset] == 0xFF:
            raise DecodeError("bad item", offset=offset, parts=parts)
        return walk.data[offset], offset + 1 + walk.data[offset]  # an item takes 1 + its value bytes

    walk = Walk(b"\3\0\0\0\1\0\2\0\0\xff", hooks={Item: hook})
    with pytest.raises(DecodeError):
        walk.read(Outer, 0)
    assert walk.offsets[("Items", 2)] == 9  # where the item the fault is in starts
    assert walk.ends[("Items", 1)] == 9 and ("Items", 2) not in walk.ends


def test_a_count_of_items_whose_size_a_field_decides_asks_one_byte_each():
    """An item of a u8 and that many bytes takes at least its u8: a count is held
    against that, not more (the item's Bytes count for nothing)."""
    Item = Struct("n" / Int8ul, "raw" / Bytes(this.n))
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    data = b"\5" + b"\0" * 5  # five items of no bytes: the five bytes left hold them
    tree, end = Walk(data, counts=True).read(Outer, 0)
    assert [i.raw for i in tree.Items] == [b""] * 5 and end == 6
    with pytest.raises(TruncatedError) as info:
        Walk(b"\6" + b"\0" * 5, counts=True).read(Outer, 0)
    assert info.value.parts == ("count",) and "at least 6 bytes; 5 left" in info.value.reason


def test_a_count_of_items_with_a_condition_on_their_own_fields():
    """An item whose optional field depends on the item's own flag: before it is
    read, the condition cannot be known, so the item takes at least its flag."""
    Item = Struct("flag" / Int8ul, "x" / If(this.flag == 1, Int32ul))
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    data = b"\3" + b"\0" + b"\1\7\0\0\0" + b"\0"
    tree, end = Walk(data, counts=True).read(Outer, 0)
    assert [(i.flag, i.x) for i in tree.Items] == [(0, None), (1, 7), (0, None)] and end == len(data)
    with pytest.raises(TruncatedError) as info:
        Walk(b"\4\0\0\0", counts=True).read(Outer, 0)
    assert info.value.parts == ("count",)


def test_records_of_zero_bytes_are_not_taken_one_byte_late():
    """Records whose every byte is 0 (phase 0.0, empty texts): a walk that started one
    byte late would never meet the right one again; each must start where it does."""
    n = 1000
    data = _mdat([(0.0, "", "")] * n)
    walk = Walk(data)
    tree, end = walk.read(grammar.RtmMdat, 0)
    assert end == len(data)
    assert tree.Properties.starts[:, 0].tolist() == list(range(16, 16 + 6 * n, 6))


def test_records_of_texts_with_a_wider_length_are_read_field_by_field():
    """Only a u8 length makes a flat record; texts after a u16 length are read one by one."""
    from construct import PascalString, Int16ul

    Item = Struct("n" / Int8ul, "text" / PascalString(Int16ul, "latin-1"))
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    items = [dict(n=i, text="x" * (i * 7 % 300)) for i in range(80)]  # above the bulk threshold
    data = Outer.build(dict(count=len(items), Items=items))
    tree, end = Walk(data).read(Outer, 0)
    assert end == len(data)
    assert [(i.n, i.text) for i in tree.Items] == [(i["n"], i["text"]) for i in items]


def test_bytes_left_after_a_terminated_struct_are_counted():
    from construct import Terminated

    Whole = Struct("v" / Int8ul, Terminated)
    walk = Walk(b"\1\2\3\4")
    walk.read(Whole, 0)
    assert walk.trailing == 3
    walk = Walk(b"\1\2\3\4")
    walk.read(Struct("v" / Int8ul), 0)  # no Terminated: nothing is counted
    assert walk.trailing == 0


def test_a_field_the_data_ends_in_is_not_in_the_partial_struct():
    """A number cut short has no partial value: its struct's partial holds the fields
    before it and no entry for it (not a None)."""
    with pytest.raises(TruncatedError) as info:
        Walk(b"\2\0\0\0\1", PATHS).read(Names, 0)  # "n" is cut after one byte
    assert dict(info.value.partial) == {"Version": 2}


def test_records_with_an_unnamed_field_are_read_field_by_field():
    """A record with an unnamed field is not a flat record: each item keeps its named
    fields only, as construct gives them."""
    Item = Struct("a" / Int8ul, Int8ul)
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    data = bytes([70]) + bytes(range(140))
    tree, end = Walk(data).read(Outer, 0)
    assert end == len(data)
    assert [dict(i) for i in tree.Items] == [{"a": 2 * k} for k in range(70)]


def test_a_hooked_text_inside_a_struct_goes_through_its_hook():
    from rtmschema.layout import unwrap

    def hook(walk, offset, parts, ctx):
        end = walk.data.index(b"\0", offset)
        return walk.data[offset:end].decode().upper(), end + 1

    Outer = Struct("n" / Int8ul, "name" / Asciiz)
    tree, _ = Walk(b"\1ab\0", hooks={unwrap(Asciiz): hook}).read(Outer, 0)
    assert tree.name == "AB"


def test_a_count_of_items_of_fixed_arrays_asks_their_whole_size():
    Item = Struct("pair" / Array(2, Int8ul))
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    with pytest.raises(TruncatedError) as info:
        Walk(b"\3" + b"\0" * 5, counts=True).read(Outer, 0)
    assert info.value.parts == ("count",) and "at least 6 bytes; 5 left" in info.value.reason


def test_a_count_from_the_parent_struct_is_held_against_the_bytes_left():
    """A count that is not a sibling field (``this._.n``) is checked where the array
    starts, against what its items take at least."""
    Outer = Struct("n" / Int8ul, "inner" / Struct("Items" / Array(this._.n, Int32ul)))
    with pytest.raises(TruncatedError) as info:
        Walk(b"\3" + b"\0" * 8, counts=True).read(Outer, 0)
    assert info.value.parts == ("inner", "Items") and "at least 12 bytes; 8 left" in info.value.reason


def test_a_one_byte_field_cut_short_says_byte():
    with pytest.raises(TruncatedError) as info:
        Walk(b"").read(Struct("v" / Int8ul), 0)
    assert info.value.reason == "expected 1 byte, the data ends after 0"
    with pytest.raises(TruncatedError) as info:
        Walk(b"\1").read(Struct("v" / Int16ul), 0)
    assert info.value.reason == "expected 2 bytes, the data ends after 1"


def test_many_records_declared_none_whole():
    """100 properties declared, the data ends inside the first: none is read."""
    data = _mdat([(0.5, "abc", "def")] * 100)[:16 + 6]
    with pytest.raises(TruncatedError) as info:
        Walk(data).read(grammar.RtmMdat, 0)
    assert info.value.parts == ("properties", 0, "name") and len(info.value.partial.Properties) == 0


def test_places_past_the_records_are_not_there():
    data = _mdat()
    walk = Walk(data)
    walk.read(grammar.RtmMdat, 0)
    for parts in (("properties", 3), ("properties", -1), ("properties", 3, "name"), ("properties", "x")):
        assert parts not in walk.offsets and parts not in walk.ends
        assert walk.offsets.get(parts) is None


def test_an_array_of_structs_cut_short_keeps_the_items_before():
    """Items that are not flat records (an optional field) are read one by one; the
    partial array of the one the data ends in holds those before it."""
    Item = Struct("flag" / Int8ul, "x" / If(this.flag == 1, Int32ul))
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    data = b"\3" + b"\0" + b"\1\7\0\0\0" + b"\1\2"  # the third item's x is cut
    with pytest.raises(TruncatedError) as info:
        Walk(data).read(Outer, 0)
    assert info.value.parts == ("Items", 2, "x")
    assert [(i.flag, i.x) for i in info.value.partial.Items] == [(0, None), (1, 7)]


def test_a_field_that_takes_nothing_counts_for_nothing():
    from construct import Pass

    Item = Struct("flag" / Int8ul, "nothing" / Pass)
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    tree, end = Walk(b"\3\1\2\3", counts=True).read(Outer, 0)
    assert [i.flag for i in tree.Items] == [1, 2, 3] and end == 4


def test_a_text_field_without_its_nul_fails_at_the_field():
    with pytest.raises(TruncatedError) as info:
        Walk(b"\1abc").read(Struct("n" / Int8ul, "s" / Asciiz), 0)
    assert info.value.parts == ("s",) and info.value.offset == 4


def test_fields_that_are_there_keep_their_places():
    """An optional field that is there, and a field that reads as None without being
    optional, keep their offsets and ends; only an optional field that is not there has none."""
    from construct import Pass

    walk = Walk(_data([b"a"], version=2), PATHS, counts=True)
    walk.read(Names, 0)
    at = len(_data([b"a"], version=2)) - 1
    assert walk.offsets[("Extra",)] == at and walk.ends[("Extra",)] == at + 1
    walk = Walk(b"\1")
    walk.read(Struct("v" / Int8ul, "p" / Pass), 0)
    assert walk.offsets[("p",)] == 1 and walk.ends[("p",)] == 1


def test_no_strings_and_strings_the_data_has_no_room_for():
    walk = Walk(_data([]), PATHS, counts=True)
    tree, end = walk.read(Names, 0)
    assert tree.Names == [] and end == 9 and tree.Extra == 7
    data = _data([b"a"])[:8]  # one name declared, the data ends where it would start
    with pytest.raises(TruncatedError) as info:
        Walk(data, PATHS).read(Names, 0)
    assert info.value.parts == ("names", 0) and info.value.partial.Names == []


def test_an_mdat_block_cut_in_its_header_is_located_in_it():
    """The walker's places are what locate a fault in an RTM_MDAT block cut before
    its properties, not the plain header's layout."""
    import rtmschema

    data = b"RTM_MDAT" + b"\0\0\0\0" + b"\1\0"  # cut in nProperties
    decoded = rtmschema.decode(data)
    assert decoded.error.parts == ("mdat", "nProperties")
    assert decoded.span_of(("mdat", "nProperties")) == (12, 2)
    assert decoded.span_of(("mdat", "Reserved")) == (8, 4)


def test_the_count_field_an_array_names():
    from rtmschema.walk import count_field

    assert count_field(this.n) == "n" and count_field(this.nBones) == "nBones"
    assert count_field(this._.n) is None  # the parent's: not a sibling
    assert count_field(this.n * 2) is None and count_field(5) is None


def test_an_array_counted_by_an_expression_is_read():
    Outer = Struct("n" / Int8ul, "Items" / Array(this.n * 2, Int8ul))
    tree, end = Walk(b"\2\1\2\3\4", counts=True).read(Outer, 0)
    assert tree.Items == [1, 2, 3, 4] and end == 5


def test_a_count_of_items_whose_optional_field_the_parent_decides():
    """An item's optional field decided by the parent's version: known when the count
    is checked, so the item takes at least that field."""
    Item = Struct("x" / If(this._.version >= 2, Int32ul))
    Outer = Struct("version" / Int8ul, "count" / Int8ul, "Items" / Array(this.count, Item))
    with pytest.raises(TruncatedError) as info:
        Walk(b"\2\3" + b"\0" * 8, counts=True).read(Outer, 0)
    assert info.value.parts == ("count",) and "at least 12 bytes; 8 left" in info.value.reason
    tree, end = Walk(b"\1\3", counts=True).read(Outer, 0)  # version 1: items of nothing
    assert [i.x for i in tree.Items] == [None] * 3 and end == 2


def test_a_nul_terminated_text_read_on_its_own():
    walk = Walk(b"ab\0cd")
    assert walk.read(Asciiz, 0) == ("ab", 3)
    assert Walk(b"\0x").read(Asciiz, 0) == ("", 1)
    with pytest.raises(TruncatedError) as info:
        Walk(b"abc").read(Asciiz, 0)
    assert info.value.offset == 3


def test_a_count_of_items_holding_a_counted_array_asks_their_fixed_part():
    """An item of a count and that many bytes takes at least its count: a nested array
    whose count is read counts for nothing, no more and no less."""
    Item = Struct("n" / Int8ul, "xs" / Array(this.n, Int8ul))
    Outer = Struct("count" / Int8ul, "Items" / Array(this.count, Item))
    tree, end = Walk(b"\3\0\0\0", counts=True).read(Outer, 0)
    assert [i.xs for i in tree.Items] == [[], [], []] and end == 4
    with pytest.raises(TruncatedError) as info:
        Walk(b"\4\0\0\0", counts=True).read(Outer, 0)
    assert info.value.parts == ("count",)


def test_a_negative_string_index_is_no_place():
    walk = Walk(_data([b"ab", b"c"]), PATHS, counts=True)
    walk.read(Names, 0)
    with pytest.raises(KeyError):
        walk.offset_of(("names", -1))


def test_a_take_past_the_end_says_nothing_is_left():
    with pytest.raises(TruncatedError) as info:
        Walk(b"\1").take(4, 3, ("x",))
    assert info.value.reason == "expected 4 bytes, the data ends after 0" and info.value.offset == 1
