"""Values drawn from the schema's value domains, for the fuzzer (:mod:`rtmschema.fuzz`).

Every range, length, charset, float class and ``valid`` constraint comes from
``schemas/rtm.yaml`` through :mod:`rtmschema.schema`; this module only knows
how to draw from them and how to test a value against ``valid``.
"""

from __future__ import annotations

import ast
import math
from functools import cache
from typing import Any

import numpy as np

from ..animation import ENCODING, Animation, Property
from ..schema import Field, format_layout

#: The schema's charsets (``-domain.charset``) as the bytes they allow.
CHARSETS = {"ascii-name": bytes(range(0x21, 0x7F))}  # printable ASCII, no space
_ANY_BYTE = bytes(range(256))  # a string field without a charset
_F32 = np.finfo(np.float32)
# Realistic bone and property names are CamelCase words (Pelvis, LeftHandThumb1).
_WORDS = ("Pelvis", "Spine", "Neck", "Head", "Left", "Right", "Up", "Fore", "Arm", "Hand", "Leg",
          "Foot", "Toe", "Thumb", "Index", "Middle", "Ring", "Pinky", "Roll", "Weapon", "Camera",
          "Eye", "Jaw", "Brow", "Step", "Sound", "Helper")  # fmt: skip


def field(where: str) -> Field:
    """A schema field by ``type.id`` (``rtm_frame.frame_time``) or, on the root, ``id``."""
    type_name, _, field_id = where.rpartition(".")
    lay = format_layout()
    return lay.type(type_name or lay.root.name).field(field_id)


# --- valid ---------------------------------------------------------------------------------


@cache
def _expression(text: str) -> ast.expr:
    return ast.parse(text, mode="eval").body


def _eval(node: ast.expr, value: Any) -> Any:
    """The subset of Kaitai's expression language the schema's ``valid`` uses."""
    if isinstance(node, ast.BoolOp):
        parts = (_eval(v, value) for v in node.values)
        return all(parts) if isinstance(node.op, ast.And) else any(parts)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
        return not _eval(node.operand, value)
    if isinstance(node, ast.Compare):
        ops = {ast.Lt: float.__lt__, ast.LtE: float.__le__, ast.Gt: float.__gt__,
               ast.GtE: float.__ge__, ast.Eq: float.__eq__, ast.NotEq: float.__ne__}
        left = _eval(node.left, value)
        for op, right_node in zip(node.ops, node.comparators):
            right = _eval(right_node, value)
            if not ops[type(op)](float(left), float(right)):
                return False
            left = right
        return True
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Sub, ast.Add)):
        left, right = float(_eval(node.left, value)), float(_eval(node.right, value))
        return left - right if isinstance(node.op, ast.Sub) else left + right
    if isinstance(node, ast.Name) and node.id == "_":
        return value
    if isinstance(node, ast.Attribute) and node.attr == "length":
        return len(_eval(node.value, value))
    if isinstance(node, ast.Constant):
        return node.value
    raise ValueError(f"unsupported valid expression: {ast.unparse(node)}")


def satisfies(f: Field, value: Any) -> bool:
    """Whether ``value`` keeps to the field's ``valid`` (min, max, eq, expr)."""
    valid = f.valid or {}
    if "min" in valid and value < valid["min"]:
        return False
    if "max" in valid and value > valid["max"]:
        return False
    if "eq" in valid and value != valid["eq"]:
        return False
    return "expr" not in valid or bool(_eval(_expression(valid["expr"]), value))


def count_range(f: Field) -> tuple[int, int]:
    """The realistic range of a count field, within its ``valid``."""
    lo, hi = f.domain.range
    valid = f.valid or {}
    return max(int(lo), int(valid.get("min", lo))), min(int(hi), int(valid.get("max", hi)))


# --- floats by IEEE class --------------------------------------------------------------------


def of_class(rng: np.random.Generator, cls: str) -> float:
    """A float32 value (as a Python float) of one of the schema's float classes."""
    sign = float(rng.choice((-1.0, 1.0)))
    if cls == "zero":
        return 0.0
    if cls == "-0.0":
        return -0.0
    if cls == "subnormal":
        bits = np.uint32(rng.integers(1, 1 << 23)) | np.uint32((sign < 0) << 31)
        return float(bits.view(np.float32))
    if cls == "huge":
        return sign * float(np.float32(rng.uniform(1e38, float(_F32.max))))
    if cls == "nan":
        return math.nan
    if cls in ("inf", "-inf"):
        return float(cls)
    raise ValueError(f"unknown float class {cls!r}")


def class_of(x: float) -> str | None:
    """The float class of a float32 value; None for an ordinary normal number."""
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0:
        return "-0.0" if math.copysign(1, x) < 0 else "zero"
    if abs(x) < _F32.tiny:
        return "subnormal"
    return "huge" if abs(x) >= 1e38 else None


def inside(rng: np.random.Generator, f: Field) -> float:
    """A value of one of the classes a rule-clean file may hold in ``f``
    (``floats.inside``), of a sign its ``valid`` allows (no negative subnormal time)."""
    while True:
        x = of_class(rng, str(rng.choice(f.domain.floats_inside)))
        if satisfies(f, x):
            return x


def value(rng: np.random.Generator, f: Field, extreme: float = 0.2) -> float:
    """A float32 in the field's realistic range, or (with probability ``extreme``)
    of one of the classes a rule-clean file may hold."""
    if f.domain.floats_inside and rng.random() < extreme:
        return inside(rng, f)
    lo, hi = f.domain.range
    return float(np.float32(rng.uniform(lo, hi)))


# --- names ---------------------------------------------------------------------------------


def text(rng: np.random.Generator, f: Field, taken: set[str] | None = None) -> str:
    """A string of the field's length and charset; with ``taken`` (lower-case
    names already used, updated), one no other name equals ignoring case."""
    lo, hi = f.domain.length
    chars = CHARSETS[f.domain.charset] if f.domain.charset else _ANY_BYTE
    while True:
        if f.domain.charset and rng.random() < 0.6:  # realistic: CamelCase words
            words = rng.choice(_WORDS, int(rng.integers(1, 5)))
            name = "".join(words) + (str(rng.integers(10)) if rng.random() < 0.4 else "")
            name = name[:hi]
        else:
            size = int(rng.choice((lo, hi, rng.integers(lo, hi + 1))))
            name = bytes(rng.choice(np.frombuffer(chars, np.uint8), size)).decode(ENCODING)
        if len(name) < lo:
            continue
        if taken is None:
            return name
        if name.lower() not in taken:  # the game matches names ignoring (ASCII) case
            taken.add(name.lower())
            return name


# --- animations ----------------------------------------------------------------------------


def rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 3, 3) float64 rotations (rows: the axes): mostly small turns as in real
    poses, some uniformly random, some axis-aligned with -0.0 and subnormals
    where the schema allows them (the triplet's ``floats.inside``)."""
    q = rng.standard_normal((n, 4))
    small = rng.random(n) < 0.6
    q[small, 0] = 4.0 / rng.uniform(0.05, 1.0, small.sum())  # close to identity
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    m = np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
    ], axis=1).reshape(n, 3, 3)  # fmt: skip
    aligned = np.nonzero(rng.random(n) < 0.15)[0]
    triplet = field("transform.triplet")
    for i in aligned:
        perm = rng.permutation(3)
        signs = rng.choice((-1.0, 1.0), 3)
        axes = np.zeros((3, 3))
        axes[np.arange(3), perm] = signs
        if np.linalg.det(axes) < 0:
            axes[0] = -axes[0]
        zeros = axes == 0
        axes[zeros] = [inside(rng, triplet) for _ in range(int(zeros.sum()))]
        m[i] = axes
    return m


def translations(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 3) float64: realistic offsets in the domain's range, a few tiny or huge
    (rules look only at the finiteness of a translation, never its size)."""
    f = field("transform.triplet")
    out = rng.uniform(*f.domain.range, (n, 3))
    odd = rng.random((n, 3))
    out[odd < 0.05] = [of_class(rng, c) for c in rng.choice(("subnormal", "-0.0", "zero", "huge"),
                                                            int((odd < 0.05).sum()))]
    return out


def times(rng: np.random.Generator, n: int) -> np.ndarray:
    """n strictly increasing float32 frame times in the domain, after one of the
    conventions real files use (0..1, i/n, (i+1)/n, uneven)."""
    f = field("rtm_frame.frame_time")
    lo, hi = f.domain.range
    i = np.arange(n, dtype=np.float64)
    style = rng.integers(4)
    if style == 0 or n < 3:
        t = np.linspace(lo, hi, n)
    elif style == 1:
        t = lo + (hi - lo) * i / n
    elif style == 2:
        t = lo + (hi - lo) * (i + 1) / n
    else:
        t = np.sort(np.concatenate([[lo, hi], rng.uniform(lo, hi, n - 2)]))
    t = t.astype(np.float32)
    if not (np.diff(t) > 0).all():  # uneven draws that met in float32
        t = np.linspace(lo, hi, n, dtype=np.float32)
    if n > 1 and t[0] == 0 and rng.random() < 0.3:
        first = inside(rng, f)
        if first < t[1]:
            t[0] = first
    return t


def properties(rng: np.random.Generator, n: int) -> tuple[Property, ...]:
    phase, name, val = (field(f"rtm_property.{k}") for k in ("phase", "name", "value"))
    return tuple(Property(value(rng, phase), text(rng, name), text(rng, val)) for _ in range(n))


def displacement(rng: np.random.Generator) -> np.ndarray:
    f = field("vertex")
    if rng.random() < 0.5:  # most animations stand still
        return np.zeros(3, np.float32)
    return np.array([value(rng, f, extreme=0.3) for _ in range(3)], np.float32)


def shape(rng: np.random.Generator, budget: int) -> tuple[int, int]:
    """(frames, bones) from the count domains, at most ``budget`` components."""
    f_lo, f_hi = count_range(field("n_frames"))
    b_lo, b_hi = count_range(field("n_bones"))
    kind = rng.random()
    if kind < 0.1:
        return f_lo, b_lo
    if kind < 0.2:
        return max(f_lo, min(budget // b_hi, 8)), b_hi
    if kind < 0.3:
        bones = int(rng.integers(b_lo, 4))
        return min(f_hi, budget // bones), bones
    bones = int(rng.integers(b_lo, min(b_hi, 80) + 1))
    return int(rng.integers(f_lo, max(f_lo, min(60, budget // bones)) + 1)), bones


def animation(rng: np.random.Generator, *, budget: int = 4096,
              with_properties: bool | None = None) -> Animation:
    """A rule-clean animation drawn from the domains (at most ``budget`` components)."""
    n_frames, n_bones = shape(rng, budget)
    taken: set[str] = set()
    bones = tuple(text(rng, field("bone_names"), taken) for _ in range(n_bones))
    transforms = np.empty((n_frames, n_bones, 4, 3), np.float64)
    transforms[:, :, :3] = rotations(rng, n_frames * n_bones).reshape(n_frames, n_bones, 3, 3)
    transforms[:, :, 3] = translations(rng, n_frames * n_bones).reshape(n_frames, n_bones, 3)
    if with_properties is None:
        with_properties = bool(rng.random() < 0.4)
    lo, hi = field("rtm_mdat.n_properties").domain.range
    count = int(rng.integers(max(1, lo), hi + 1)) if with_properties else 0
    return Animation(bones, times(rng, n_frames), transforms.astype(np.float32),
                     displacement(rng), properties(rng, count))
