"""The grammar walker on its own: NUL-terminated strings (in bulk), If,
validators, counts checked against the bytes left, hooks, partial results."""

from __future__ import annotations

import struct

import pytest
from construct import Array, If, Int8ul, Int32ul, Struct, this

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
