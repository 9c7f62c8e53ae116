"""Arrays of flat records (RTM_MDAT properties, BMTR keystones) read in bulk by the
walker, against construct's own parse of the same bytes: every field, every place,
and where the data ends inside a record. Counts above the bulk threshold, records
that cross the walker's windows, and one longer than a window are all covered."""

from __future__ import annotations

import random

import numpy as np
import pytest

from rtmschema import grammar
from rtmschema.errors import TruncatedError
from rtmschema.walk import Walk

LATIN1 = bytes(range(256)).decode("latin-1")


def _text(rng: random.Random, longest: int, nul: bool) -> str:
    """A random latin-1 text: NUL only where the format allows one (a u8-length text)."""
    alphabet = LATIN1 if nul else LATIN1[1:]
    length = rng.choice([0, 1, 2, rng.randrange(longest + 1)])
    return "".join(rng.choice(alphabet) for _ in range(length))


def _phase(rng: random.Random) -> float:
    """A float32 whose bytes are often NUL (0.0, 1.0, 0.5) or anything at all."""
    if rng.random() < 0.5:
        return rng.choice([0.0, 1.0, 0.5, 0.25])
    return float(np.frombuffer(rng.randbytes(4), "<f4")[0])


def _properties(rng: random.Random, n: int) -> list[dict]:
    return [dict(Phase=_phase(rng), Name=_text(rng, 255, True), Value=_text(rng, 255, True))
            for _ in range(n)]


def _keystones(rng: random.Random, n: int, longest: int = 40) -> list[dict]:
    return [dict(Type=rng.choice([0, -1, rng.randrange(-2**31, 2**31)]), Name=_text(rng, longest, False),
                 Phase=_phase(rng), Value=_text(rng, longest, False)) for _ in range(n)]


def _same(a: float, b: float) -> bool:
    return np.float32(a).tobytes() == np.float32(b).tobytes()


def _record_starts(blob: bytes, con, items: list[dict], first: int) -> list[int]:
    """Where each record starts, from construct's own build of each alone."""
    starts, at = [], first
    for item in items:
        starts.append(at)
        at += len(con.build(item))
    return starts + [at]


CASES = [(65, 1), (300, 2), (3000, 3), (20_000, 4)]


@pytest.mark.parametrize("n,seed", CASES)
def test_properties_read_in_bulk_as_construct_reads_them(n, seed):
    rng = random.Random(seed)
    props = _properties(rng, n)
    blob = grammar.RtmMdat.build(dict(Reserved=0, nProperties=n, Properties=props))
    parsed = grammar.RtmMdat.parse(blob)
    walk = Walk(blob)
    tree, end = walk.read(grammar.RtmMdat, 0)
    assert end == len(blob)
    got = tree.Properties
    assert len(got) == n
    assert got.columns["Name"] == [p.Name for p in parsed.Properties]
    assert got.columns["Value"] == [p.Value for p in parsed.Properties]
    assert all(map(_same, got.columns["Phase"], [p.Phase for p in parsed.Properties]))
    starts = _record_starts(blob, grammar.RtmProperty, props, 16)
    for i in (0, 1, n // 2, n - 1):
        assert walk.offsets[("properties", i)] == starts[i]
        assert walk.offsets[("properties", i, "name")] == starts[i] + 4
        assert walk.offsets[("properties", i, "value")] == starts[i] + 5 + len(props[i]["Name"])
        assert walk.ends[("properties", i)] == starts[i + 1]


@pytest.mark.parametrize("n,seed", CASES[:3])
def test_properties_cut_short_fail_in_the_record_the_data_ends_in(n, seed):
    rng = random.Random(100 + seed)
    props = _properties(rng, n)
    blob = grammar.RtmMdat.build(dict(Reserved=0, nProperties=n, Properties=props))
    starts = _record_starts(blob, grammar.RtmProperty, props, 16)
    for cut in sorted(rng.sample(range(17, len(blob)), 12)) + [len(blob) - 1]:
        record = next(i for i in range(n) if starts[i + 1] > cut)  # the first not whole
        with pytest.raises(TruncatedError) as caught:
            Walk(blob[:cut]).read(grammar.RtmMdat, 0)
        assert caught.value.parts[:2] == ("properties", record), (cut, caught.value)
        assert caught.value.offset <= cut
        assert len(caught.value.partial.Properties) == record


def _keystones_blob(items: list[dict]) -> bytes:
    return grammar.BmtrKeystones.build(dict(Zero=0, nFrameProperties=len(items), FrameProperties=items))


@pytest.mark.parametrize("n,seed", CASES)
def test_keystones_read_in_bulk_as_construct_reads_them(n, seed):
    rng = random.Random(200 + seed)
    items = _keystones(rng, n)
    blob = _keystones_blob(items)
    parsed = grammar.BmtrKeystones.parse(blob)
    walk = Walk(blob)
    tree, end = walk.read(grammar.BmtrKeystones, 0)
    assert end == len(blob)
    got = tree.FrameProperties
    assert got.columns["Name"] == [k.Name for k in parsed.FrameProperties]
    assert got.columns["Value"] == [k.Value for k in parsed.FrameProperties]
    assert got.columns["Type"].tolist() == [k.Type for k in parsed.FrameProperties]
    assert all(map(_same, got.columns["Phase"], [k.Phase for k in parsed.FrameProperties]))
    starts = _record_starts(blob, grammar.BmtrKeystone, items, 8)
    assert got.starts[:, 0].tolist() == starts[:-1]
    assert got.ends.tolist() == starts[1:]


def test_a_keystone_longer_than_the_bulk_window_among_many():
    """One record longer than the bulk pass's window (64 KiB) is followed a step at a
    time, and the bulk pass goes on after it."""
    rng = random.Random(7)
    items = _keystones(rng, 500)
    items[200]["Name"] = "n" * 70_000
    items[201]["Value"] = "v" * 200_000
    blob = _keystones_blob(items)
    tree, end = Walk(blob).read(grammar.BmtrKeystones, 0)
    assert end == len(blob)
    assert tree.FrameProperties.columns["Name"] == [k["Name"] for k in items]
    assert tree.FrameProperties.columns["Value"] == [k["Value"] for k in items]
    assert tree.FrameProperties.ends.tolist() == _record_starts(blob, grammar.BmtrKeystone, items, 8)[1:]


@pytest.mark.parametrize("missing", ["a terminator", "bytes of a phase"])
def test_keystones_cut_short_fail_in_the_record_the_data_ends_in(missing):
    rng = random.Random(9)
    items = _keystones(rng, 400)
    blob = _keystones_blob(items)
    starts = _record_starts(blob, grammar.BmtrKeystone, items, 8)
    record = 333
    name_end = starts[record] + 4 + len(items[record]["Name"]) + 1
    cut = name_end - 1 if missing == "a terminator" else name_end + 2
    with pytest.raises(TruncatedError) as caught:
        Walk(blob[:cut]).read(grammar.BmtrKeystones, 0)
    field = "name" if missing == "a terminator" else "phase"
    assert caught.value.parts[:2] == ("FrameProperties", record)
    assert caught.value.parts[-1] == field, caught.value.parts
    assert len(caught.value.partial.FrameProperties) == record
