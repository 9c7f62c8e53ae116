"""Properties that hold for every input: RtmError or an Animation, a list from
check, byte-exact round trips, bounded time and memory."""

import struct

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rtmschema
from rtmschema.fuzz.invariants import check_invariants

from conftest import BMTR, PLAIN, assert_bounded, make_animation

SMALL_BMTR = [p.read_bytes() for p in BMTR if p.stat().st_size < 4000]
SEEDS = [rtmschema.dumps(make_animation(f, b, seed=f + b, properties=[(0.5, "StepSound", "")] * (f % 2)))
         for f, b in [(0, 0), (1, 1), (2, 3), (4, 2)]] + SMALL_BMTR


@st.composite
def mutated(draw):
    """A valid file damaged the ways real damage happens."""
    data = bytearray(draw(st.sampled_from(SEEDS)))
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["flip", "truncate", "insert", "delete", "count", "byte"]))
        at = draw(st.integers(0, max(len(data) - 1, 0)))
        if kind == "flip" and data:
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif kind == "truncate":
            del data[at:]
        elif kind == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=16))
        elif kind == "delete":
            del data[at:at + draw(st.integers(1, 16))]
        elif kind == "count" and len(data) >= at + 4:
            lie = draw(st.sampled_from([0, 1, 2**31 - 1, 2**32 - 1, 0x10000]))
            struct.pack_into("<I", data, at, lie)
        elif kind == "byte" and data:
            data[at] = draw(st.integers(0, 255))
    return bytes(data)


inputs = st.one_of(st.binary(max_size=512), mutated())
fast = settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@fast
@given(inputs)
def test_loads_and_check_keep_their_promises(data):
    check_invariants(data)


@fast
@given(mutated())
def test_time_and_memory_are_bounded(data):
    assert_bounded(data)


LYING_BASES = [SEEDS[2]] + [p.read_bytes() for p in BMTR if p.name.endswith("animation_bmtr.rtm")]


@pytest.mark.parametrize("base", LYING_BASES, ids=["plain-with-mdat", "bmtr-v5"][:len(LYING_BASES)])
def test_lying_counts_in_every_count_field(base):
    """Every 4 bytes read as a u32 count that lies: MDAT, header, BMTR arrays."""
    base = bytearray(base)
    for at in range(0, len(base) - 3):
        for lie in (0, 1, 2**31 - 1, 2**32 - 1):
            data = bytearray(base)
            struct.pack_into("<I", data, at, lie)
            check_invariants(bytes(data))


@pytest.mark.parametrize("path", PLAIN[:3] + BMTR[:3], ids=lambda p: p.name)
def test_corpus_keeps_promises(path):
    anim = check_invariants(path.read_bytes())
    assert anim is not None and anim.n_bones > 0
