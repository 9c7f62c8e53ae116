"""float32 values as text that reads back bit for bit, formatted and parsed in bulk.

A value is written as the shortest decimal that identifies it among float32s
(``0.1``, ``-0.0``, ``1.0e-05``), ``.inf`` / ``-.inf``, or, for a NaN, its bit
pattern: ``nan:0x7fc00000`` (sign and payload kept). The exponent always follows a
mantissa with a point, so that YAML 1.1 readers (PyYAML) take the value for a float.

Decimals are read through float64 and then rounded to float32. That double
rounding could, in theory, miss by one unit for a decimal very close to the
midpoint of two float32s; :func:`format_f32` checks every value it writes by
reading it back the same way and falls back to the float64 repr (exact for any
float32) for a value that would not come back.
"""

from __future__ import annotations

import re

import numpy as np

NUMBER = r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
INF = r"[-+]?\.?(?:inf|Inf|INF)"
NAN = r"nan:0x[0-9a-fA-F]{8}|\.?(?:nan|NaN|NAN)"
#: One float32 value in the text form.
TOKEN = f"(?:{NUMBER}|{INF}|{NAN})"

_TOKEN_RE = re.compile(TOKEN)
_NAN_PREFIX = "nan:0x"
_EXPONENT_WITHOUT_POINT = re.compile(r"^([-+]?[0-9]+)e")
_QUIET_NAN = 0x7FC0_0000


def row_pattern(count: int) -> re.Pattern[str]:
    """``count`` tokens separated by white space."""
    return re.compile(rf"\s*{TOKEN}(?:\s+{TOKEN}){{{count - 1}}}\s*" if count else r"\s*")


def is_token(text: str) -> bool:
    return _TOKEN_RE.fullmatch(text) is not None


class OutOfRange(ValueError):
    """A finite decimal that no float32 holds: beyond its range (it would read as
    an infinity) or, not zero, below its smallest value (it would read as zero)."""

    def __init__(self, index: int, token: str, large: bool = True) -> None:
        self.index, self.token = index, token
        if large:
            super().__init__(f"{token} is outside the float32 range (finite values are at most "
                             f"{np.finfo(np.float32).max:.8g} in magnitude; write .inf for an infinity)")
        else:
            super().__init__(f"{token} is below the float32 range (the smallest value not zero is "
                             f"{np.finfo(np.float32).smallest_subnormal:.2g} in magnitude; write 0 for zero)")


def _read_decimals(tokens: list[str]) -> np.ndarray:
    """Decimal tokens -> float32 through float64 (correctly rounded), in one C pass;
    :class:`OutOfRange` for the first that no finite float32 holds, or that is not
    zero and would read as zero."""
    values = np.fromstring(" ".join(tokens), dtype=np.float64, sep=" ")
    if len(values) != len(tokens):
        raise ValueError("not all tokens are decimals")  # callers match TOKEN first
    with np.errstate(over="ignore"):
        out = values.astype(np.float32)
    lost = (np.isinf(out) & np.isfinite(values)) | ((out == 0) & (values != 0))
    if lost.any():
        i = int(np.argmax(lost))
        raise OutOfRange(i, tokens[i], large=bool(np.isinf(out[i])))
    return out


def misread(values: np.ndarray, tokens: list[str]) -> np.ndarray:
    """Indices of the finite ``values`` (1-d float32) whose decimal ``tokens`` do not
    read back to the same bits."""
    finite = np.isfinite(values)
    back = np.zeros_like(values)
    back[finite] = _read_decimals([t for t, ok in zip(tokens, finite) if ok])
    return np.flatnonzero(finite & (back.view(np.uint32) != values.view(np.uint32)))


def _format_unique(values: np.ndarray) -> list[str]:
    strs = values.astype(str)  # Dragon4 shortest-unique digits, one C loop
    tokens = strs.tolist()
    for i in np.flatnonzero(np.char.find(strs, "e") >= 0):  # 1e-05 -> 1.0e-05
        tokens[i] = _EXPONENT_WITHOUT_POINT.sub(r"\1.0e", tokens[i])
    for i in misread(values, tokens):
        tokens[i] = repr(float(values[i]))  # float32 -> float64 is exact, and so is its repr
    for i in np.flatnonzero(~np.isfinite(values)):  # rare: inf and NaN
        v = values[i]
        tokens[i] = (".inf" if v > 0 else "-.inf") if np.isinf(v) else \
            f"{_NAN_PREFIX}{int(values[i:i + 1].view(np.uint32)[0]):08x}"
    return tokens


def format_f32(values: np.ndarray) -> list[str]:
    """float32 values -> one token per value (flattened, C order) that
    :func:`parse_f32` reads back to the same bits."""
    bits = np.ascontiguousarray(values, dtype=np.float32).reshape(-1).view(np.uint32)
    # Animations repeat values (zeros, ones, static bones): format each once.
    unique, inverse = np.unique(bits, return_inverse=True)
    return np.array(_format_unique(unique.view(np.float32)), dtype=object)[inverse].tolist()


def parse_f32(tokens: list[str]) -> np.ndarray:
    """Tokens (each matching :data:`TOKEN`) -> float32 array, bit for bit; a finite
    decimal too large for float32, or too small for any but zero, raises
    :class:`OutOfRange` with its index."""
    special = [i for i, t in enumerate(tokens) if "n" in t or "N" in t]  # inf, nan
    if not special:
        return _read_decimals(tokens)
    decimals = list(tokens)
    bits = {}
    for i in special:
        t = decimals[i]
        decimals[i] = "0"
        if t.startswith(_NAN_PREFIX):
            bits[i] = int(t[len(_NAN_PREFIX):], 16)
        elif "a" in t or "A" in t:  # nan, .nan: the quiet NaN
            bits[i] = _QUIET_NAN
        else:
            bits[i] = 0xFF80_0000 if t.startswith("-") else 0x7F80_0000
    out = _read_decimals(decimals)
    view = out.view(np.uint32)
    for i, b in bits.items():
        view[i] = b
    return out


def nan_bits_error(token: str) -> str | None:
    """Why a ``nan:0x...`` token is not a NaN, or None."""
    if not token.startswith(_NAN_PREFIX):
        return None
    bits = int(token[len(_NAN_PREFIX):], 16)
    if (bits >> 23) & 0xFF == 0xFF and bits & 0x7F_FFFF:
        return None
    return f"{token} is not a NaN bit pattern (exponent all ones, mantissa not zero)"
