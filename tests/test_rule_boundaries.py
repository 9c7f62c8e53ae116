"""Rules tested at their boundaries, where a slip of one (``>`` for ``>=``, a
range one letter short, a tolerance doubled) changes what a modder is told."""

from __future__ import annotations

import numpy as np
import pytest

from rtmschema import check
from rtmschema.schema import rule_specs
from rtmschema.schema.examples import build_example


def codes(data: bytes) -> set[tuple[str, str]]:
    return {(d.code, d.path) for d in check(data)}


# ASCII around the letters: '@' 0x40 'A' .. 'Z' 0x5A '[' 0x5B, '`' 0x60 'a' .. 'z' 0x7A '{' 0x7B.
# Only A..Z fold (to a..z); '@'/'`' and '['/'{' differ by the same 0x20 and must not.
FOLDED = [("Zone", "zone"), ("zone", "Zone"), ("AZaz", "azAZ"), ("Az", "aZ")]
NOT_FOLDED = [("[x", "{x"), ("{x", "[x"), ("@x", "`x"), ("`x", "@x")]
COMPONENT = "frames[1].components[0].name"


@pytest.mark.parametrize(("header", "frame"), FOLDED)
def test_names_differing_only_in_letter_case_are_rtm202(header, frame):
    data = build_example({"bones": [header, "Spine"], "frame_names": [{"frame": 1, "bone": 0, "name": frame}]})
    assert codes(data) == {("RTM202", COMPONENT)}


@pytest.mark.parametrize(("header", "frame"), NOT_FOLDED)
def test_neighbours_of_the_letters_do_not_fold(header, frame):
    data = build_example({"bones": [header, "Spine"], "frame_names": [{"frame": 1, "bone": 0, "name": frame}]})
    assert codes(data) == {("RTM201", COMPONENT)}


@pytest.mark.parametrize(("first", "second"), FOLDED)
def test_header_names_equal_ignoring_case_are_duplicates(first, second):
    assert codes(build_example({"bones": [first, second]})) == {("RTM203", "bones[1]")}


@pytest.mark.parametrize(("first", "second"), NOT_FOLDED)
def test_header_names_differing_outside_the_letters_are_not(first, second):
    assert codes(build_example({"bones": [first, second]})) == set()


TOLERANCE = rule_specs()["RTM303"].parameters["tolerance"].default
TRANSFORM = "frames[1].components[2].transform"


def _scaled(length: float) -> bytes:
    """Bone 2 of frame 1 with every axis of ``length``: a uniform scale."""
    matrix = (np.eye(4, 3) * length).tolist()
    return build_example({"transforms": [{"frame": 1, "bone": 2, "matrix": matrix}]})


@pytest.mark.parametrize("side", [1, -1], ids=["up", "down"])
def test_scale_tolerance_from_both_sides(side):
    assert TOLERANCE == 0.02  # the schema's default, which the cases below sit around
    for off in (0.019, 0.0199):
        assert codes(_scaled(1 + side * off)) == set(), off
    for off in (0.0201, 0.021, 0.03, 0.05):
        assert codes(_scaled(1 + side * off)) == {("RTM303", TRANSFORM)}, off


def test_one_long_axis_is_enough():
    matrix = np.eye(4, 3)
    matrix[1, 1] = 1.03  # the Y axis only, 3% long
    assert codes(build_example({"transforms": [{"frame": 1, "bone": 2, "matrix": matrix.tolist()}]})) == {
        ("RTM303", TRANSFORM)}
