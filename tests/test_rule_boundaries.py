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


def findings(data: bytes) -> list[tuple[str, str, str]]:
    return [(d.code, d.path, d.message) for d in check(data)]


@pytest.mark.parametrize(("byte", "bad"), [(0x1F, True), (0x20, False), (0x21, False), (0x7E, False),
                                           (0x7F, True), (0x80, True), (0x01, True)])
def test_name_charset_boundaries(byte, bad):
    name = "Sp" + chr(byte) + "ine"
    got = findings(build_example({"bones": ["Pelvis", name]}))
    expected = [("RTM207", "bones[1]", f"{name!r} holds non-ASCII or control bytes (0x{byte:02X} at 2); "
                                       "expected printable ASCII")]
    assert got == (expected if bad else [])


def test_an_empty_name_with_junk_after_its_nul():
    data = build_example({"name_bytes": [{"frame": "header", "bone": 1, "hex": "004142"}]})
    assert {(c, p) for c, p, _ in findings(data)} >= {("RTM204", "bones[1]"), ("RTM206", "bones[1]")}


def test_one_letter_duplicates_and_empty_names():
    assert [(c, p) for c, p, _ in findings(build_example({"bones": ["a", "A"]}))] == [("RTM203", "bones[1]")]
    empty = build_example({"bones": ["Pelvis", "", ""]})
    assert [(c, p) for c, p, _ in findings(empty)] == [("RTM204", "bones[1]"), ("RTM204", "bones[2]")]


def test_unterminated_name_message():
    assert findings(build_example({"bones": ["Pelvis", "x" * 32]})) == [
        ("RTM205", "bones[1]", "the 32-byte field holds no NUL; expected a name of at most 31 bytes "
                               "and its terminator")]


def test_padding_counts_header_and_frame_fields():
    data = build_example({"bones": ["Pelvis", "Spine"], "name_bytes": [
        {"frame": "header", "bone": 0, "hex": "50656c766973004142"},
        {"frame": 1, "bone": 0, "hex": "50656c76697300414243"},
        {"frame": 2, "bone": 0, "hex": "50656c76697300"}]})
    assert findings(data) == [("RTM206", "bones[0]", "non-zero bytes after the NUL of 'Pelvis' in 2 of its "
                                                     "4 name fields; expected zero padding")]


LONG = "Bip01_L_Finger_ThumbTipNubX"  # 27 bytes: four 8-byte words with its NUL


@pytest.mark.parametrize("at", [0, 7, 8, 15, 16, 23, 24, 26])
def test_long_names_differing_in_any_word(at):
    """One bit off (the low bit, so not a letter case) anywhere in a name of four words."""
    frame = LONG[:at] + chr(ord(LONG[at]) ^ 1) + LONG[at + 1:]
    data = build_example({"bones": [LONG, "Spine"], "frame_names": [{"frame": 1, "bone": 0, "name": frame}]})
    assert findings(data) == [("RTM201", COMPONENT, f"{frame!r} differs from the header's name {LONG!r} "
                                                    f"at this index (bones[0])")]


def test_case_message():
    data = build_example({"bones": [LONG, "Spine"], "frame_names": [{"frame": 1, "bone": 0, "name": LONG.upper()}]})
    assert findings(data) == [("RTM202", COMPONENT, f"{LONG.upper()!r} differs from the header's name "
                                                    f"{LONG!r} only in letter case (bones[0])")]
