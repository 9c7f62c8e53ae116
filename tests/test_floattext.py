"""float32 <-> text, bit for bit."""

import numpy as np
import pytest

from rtmschema.text import floats as floattext
from rtmschema.text.floats import format_f32, misread, parse_f32


def bits(values) -> np.ndarray:
    return np.asarray(values, np.float32).view(np.uint32)


@pytest.mark.parametrize(
    ("pattern", "token"),
    [(0x3DCCCCCD, "0.1"), (0x80000000, "-0.0"), (0x00000000, "0.0"), (0x3F800000, "1.0"),
     (0x3727C5AC, "1.0e-05"), (0x00000001, "1.0e-45"), (0x7F7FFFFF, "3.4028235e+38"),
     (0x7F800000, ".inf"), (0xFF800000, "-.inf"), (0x7FC00000, "nan:0x7fc00000"),
     (0x7FC00001, "nan:0x7fc00001"), (0xFFC00000, "nan:0xffc00000"),
     (0x7F800001, "nan:0x7f800001")],
)  # fmt: skip
def test_tokens(pattern: int, token: str) -> None:
    value = np.array([pattern], np.uint32).view(np.float32)
    assert format_f32(value) == [token]
    assert bits(parse_f32([token]))[0] == pattern


def test_random_bit_patterns_read_back_exactly() -> None:
    rng = np.random.default_rng(7)
    patterns = rng.integers(0, 2**32, 200_000, dtype=np.uint64).astype(np.uint32)
    patterns[:1000] |= 0x7F80_0000  # plenty of NaNs with payloads, and infinities
    values = patterns.view(np.float32)
    tokens = format_f32(values)
    assert all(floattext.is_token(t) for t in tokens)
    assert np.array_equal(bits(parse_f32(tokens)), patterns)


def test_values_keep_their_shape_order() -> None:
    values = np.arange(12, dtype=np.float32).reshape(2, 2, 3)
    assert format_f32(values) == [f"{v}.0" for v in range(12)]


@pytest.mark.parametrize(("token", "value"), [("1", 1.0), ("+.5", 0.5), ("2.", 2.0), ("1e3", 1000.0),
                                              ("inf", np.inf), ("-inf", -np.inf), ("+.inf", np.inf)])
def test_hand_written_spellings(token: str, value: float) -> None:
    assert parse_f32([token])[0] == np.float32(value)


def test_bare_nan_is_the_quiet_nan() -> None:
    assert bits(parse_f32(["nan", ".nan", "NaN"])).tolist() == [0x7FC0_0000] * 3


def test_misread_finds_tokens_that_do_not_read_back() -> None:
    values = np.array([0.1, 0.2, np.nan, 3.0], np.float32)
    assert misread(values, ["0.1", "0.20001", "nan:0x7fc00000", "3"]).tolist() == [1]
    # the fallback format_f32 uses for such a value: the float64 repr is exact
    assert parse_f32([repr(float(values[1]))])[0] == values[1]


@pytest.mark.parametrize("count", [0, 1, 3, 12])
def test_row_pattern(count: int) -> None:
    row = " ".join(["-1.5e-07", "nan:0x7fc00001", ".inf"] * 4)
    tokens = row.split()[:count]
    assert floattext.row_pattern(count).fullmatch("  ".join(tokens))
    assert not floattext.row_pattern(count).fullmatch(" ".join(tokens + ["1.0"]))


@pytest.mark.parametrize("token", ["1_0", "0x10", "1,5", "nan:0x7fc0", "infinity", "", "1e", "--1"])
def test_not_tokens(token: str) -> None:
    assert not floattext.is_token(token)


def test_nan_bits_error() -> None:
    assert floattext.nan_bits_error("nan:0x7fc00001") is None
    assert floattext.nan_bits_error("0.5") is None
    assert "not a NaN" in floattext.nan_bits_error("nan:0x3f800000")
    assert "not a NaN" in floattext.nan_bits_error("nan:0x7f800000")  # that is +inf
