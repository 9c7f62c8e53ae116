"""Rule files: each rule's schema fail example, moved and varied with a seed.

Every variation is a symmetry of the rule set, so the varied file breaks the
same rule, with the same extra findings (``expect.also``), at the example's
paths with their indexes moved:

- names are renamed by one case-preserving permutation of the ASCII letters
  and one of the digits: equality, equality ignoring case, length and charset
  are kept;
- bones, frames and properties are inserted, never into an empty list, keeping
  the order of the example's own; inserted bones join the skeleton, if any;
- every time and phase goes through one increasing map that fixes the ends of
  the domain (checked to keep the order and classes of all values in float32);
  inserted frames take times strictly between two increasing neighbours that
  keep to ``valid``;
- a matrix's axes are turned by one rotation (lengths, angles, the sign of the
  determinant and non-finite values are kept) and get a random finite
  translation; other components get random clean poses;
- the displacement's axes are permuted and its finite values redrawn;
- a string no rule reads (a property's value) is redrawn;
- byte damage (``raw``) moves with the field it hits.
"""

from __future__ import annotations

import copy
import math
import re
import string
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import draw
from ..animation import ENCODING
from ..codec import decode
from .damage import SIGNATURE_CODE, TRAILING_CODE, TRUNCATED_CODE, leaves, wrong_signature
from ..schema.examples import DEFAULT_BONES, DEFAULT_TIMES, build_example
from .manifest import Expect, Fault
from ..schema import Expected, Rule

_INDEX = re.compile(r"(\w+)\[(\d+)\]")
_AXIS = {"bones": "bones", "components": "bones", "frames": "frames", "properties": "properties"}


@dataclass(frozen=True)
class RuleFile:
    data: bytes
    expect: Expect
    skeleton: tuple[tuple[str, str], ...] | None
    description: str


def _renamer(rng: np.random.Generator) -> Callable[[str], str]:
    lower = "".join(rng.permutation(list(string.ascii_lowercase)))
    digits = "".join(rng.permutation(list(string.digits)))
    table = str.maketrans(string.ascii_lowercase + string.ascii_uppercase + string.digits,
                          lower + lower.upper() + digits)
    return lambda name: name.translate(table)


def merge(items: list[Any], inserts: Mapping[int, list[Any]]) -> tuple[list[Any], list[int]]:
    """``items`` with ``inserts[i]`` placed before item i (i == len: at the end), and
    where each old index went (one more entry: the old end)."""
    merged: list[Any] = []
    moved: list[int] = []
    for i in range(len(items) + 1):
        merged.extend(inserts.get(i, ()))
        moved.append(len(merged))
        if i < len(items):
            merged.append(items[i])
    return merged, moved


def slots(rng: np.random.Generator, allowed: list[int], most: int) -> dict[int, int]:
    """How many items go into each of a few random ``allowed`` slots."""
    out: dict[int, int] = {}
    if allowed:
        for slot in rng.choice(allowed, int(rng.integers(0, most + 1))):
            out[int(slot)] = out.get(int(slot), 0) + 1
    return out


def _pattern(values: list[float], lo: float, hi: float) -> tuple[Any, ...]:
    """What rules can see of a list of values: classes, sides of the domain's
    ends, and the order of every pair of finite values."""
    f32 = [float(np.float32(v)) for v in values]
    per = tuple((draw.class_of(v), (v > lo) - (v < lo), (v > hi) - (v < hi)) if math.isfinite(v)
                else (draw.class_of(v),) for v in f32)
    pairs = tuple((a > b) - (a < b) for i, a in enumerate(f32) for b in f32[i + 1:]
                  if math.isfinite(a) and math.isfinite(b))
    return per, pairs


def _increasing_map(rng: np.random.Generator, lo: float, hi: float) -> Callable[[float], float]:
    """A random increasing map fixing ``lo`` and ``hi`` (piecewise linear)."""
    knot_x, knot_y = (lo + (hi - lo) * rng.uniform(0.2, 0.8) for _ in range(2))
    stretch = float(rng.uniform(0.5, 4.0))

    def remap(x: float) -> float:
        if not math.isfinite(x) or x == lo or x == hi:
            return x  # keeps NaN payloads, infinities and -0.0
        if x < lo or x > hi:
            edge = lo if x < lo else hi
            return edge + (x - edge) * stretch
        if x <= knot_x:
            return lo + (x - lo) * (knot_y - lo) / (knot_x - lo)
        return knot_y + (x - knot_x) * (hi - knot_y) / (hi - knot_x)

    return remap


def remap(rng: np.random.Generator, values: list[float], f: Any) -> list[float]:
    """``values`` through one increasing map of ``f``'s domain, if that keeps their pattern."""
    lo, hi = f.domain.range
    turn = _increasing_map(rng, lo, hi)
    new = [float(np.float32(turn(v))) for v in values]
    return new if _pattern(new, lo, hi) == _pattern(values, lo, hi) else values


def between(rng: np.random.Generator, a: float, b: float, n: int) -> list[float]:
    """Up to n float32 values strictly between a < b, increasing."""
    picks = sorted({float(np.float32(v)) for v in rng.uniform(a, b, n)})
    return [v for v in picks if a < v < b]


def vary_times(rng: np.random.Generator, times: list[float]) -> tuple[list[float], list[int]]:
    """Frame times through one increasing map, with frames inserted between
    increasing neighbours that keep to ``valid``; and where each old index went."""
    f = draw.field("rtm_frame.frame_time")
    old = remap(rng, [float(t) for t in times], f)
    good = [i for i in range(1, len(old)) if old[i - 1] < old[i]
            and draw.satisfies(f, old[i - 1]) and draw.satisfies(f, old[i])]
    inserts = {i: between(rng, old[i - 1], old[i], k) for i, k in slots(rng, good, 12).items()}
    return merge(old, inserts)


def every_slot(items: list[Any]) -> list[int]:
    """Where items can go: anywhere, but never into an empty list (counts of 0 are rules')."""
    return list(range(len(items) + 1)) if items else []


def move_path(path: str, moved: Mapping[str, list[int]]) -> str:
    """A data path with its indexes moved (``moved``: old -> new index per axis)."""
    return _INDEX.sub(lambda m: f"{m[1]}[{moved[_AXIS[m[1]]][int(m[2])]}]", path)


def _rotate(rng: np.random.Generator, matrix: list[list[Any]],
            turn: np.ndarray) -> list[list[float]]:
    rows = np.array([[float(v) for v in row] for row in matrix], np.float64)
    with np.errstate(invalid="ignore", over="ignore"):  # NaN and infinity stay non-finite
        axes = rows[:3] @ turn
    translation = rows[3] if not np.isfinite(rows[3]).all() else draw.translations(rng, 1)[0]
    return [[float(v) for v in np.float32(row)] for row in (*axes, translation)]


class _Variation:
    """One example's spec, varied; ``moved`` maps old indexes to new per axis."""

    def __init__(self, rng: np.random.Generator, spec: Mapping[str, Any]) -> None:
        self.rng = rng
        self.old = copy.deepcopy({k: v for k, v in spec.items() if k not in ("expect", "raw")})
        self.spec: dict[str, Any] = {}
        self.moved: dict[str, list[int]] = {}
        self.rename = _renamer(rng)
        self._bones()
        self._times()
        self._properties()
        self._components()
        self._displacement()

    def _bones(self) -> None:
        old = [self.rename(b) for b in self.old.get("bones", DEFAULT_BONES)]
        skeleton = [[self.rename(b), self.rename(p)] for b, p in self.old.get("skeleton", ())]
        taken = {n.lower() for n in old + [b for pair in skeleton for b in pair]}
        taken |= {self.rename(e["name"]).lower() for e in self.old.get("frame_names", ())}
        counts = slots(self.rng, every_slot(old), 6)
        inserts = {slot: [draw.text(self.rng, draw.field("bone_names"), taken) for _ in range(k)]
                   for slot, k in counts.items()}
        bones, self.moved["bones"] = merge(old, inserts)
        self.spec["bones"] = bones
        if "skeleton" in self.old:
            parents = [b for b, _ in skeleton] + [""]
            for new in (b for group in inserts.values() for b in group):
                skeleton.append([new, parents[self.rng.integers(len(parents))]])
            self.spec["skeleton"] = skeleton

    def _times(self) -> None:
        self.spec["times"], self.moved["frames"] = vary_times(
            self.rng, self.old.get("times", DEFAULT_TIMES))

    def _properties(self) -> None:
        old = self.old.get("properties")
        if old is None:
            self.moved["properties"] = []
            return
        value_field = draw.field("rtm_property.value")
        phases = remap(self.rng, [float(p) for p, _, _ in old], draw.field("rtm_property.phase"))
        old = [[phase, self.rename(name),
                value if value_field.rules else draw.text(self.rng, value_field)]
               for phase, (_, name, value) in zip(phases, old)]
        inserts = {slot: [list(p) for p in draw.properties(self.rng, k)]
                   for slot, k in slots(self.rng, every_slot(old), 3).items()}
        self.spec["properties"], self.moved["properties"] = merge(old, inserts)

    def _components(self) -> None:
        frames, bones = self.moved["frames"], self.moved["bones"]
        turn = draw.rotations(self.rng, 1)[0]
        transforms = [{"frame": frames[t["frame"]], "bone": bones[t["bone"]],
                       "matrix": _rotate(self.rng, t["matrix"], turn)}
                      for t in self.old.get("transforms", ())]
        used = {(t["frame"], t["bone"]) for t in transforms}
        used |= {(frames[e["frame"]], bones[e["bone"]]) for e in self.old.get("frame_names", ())}
        n_frames, n_bones = len(self.spec["times"]), len(self.spec["bones"])
        if n_frames and n_bones:
            for _ in range(int(self.rng.integers(0, 9))):
                at = (int(self.rng.integers(n_frames)), int(self.rng.integers(n_bones)))
                if at not in used:
                    used.add(at)
                    pose = np.vstack([draw.rotations(self.rng, 1)[0],
                                      draw.translations(self.rng, 1)])
                    transforms.append({"frame": at[0], "bone": at[1],
                                       "matrix": [[float(v) for v in np.float32(r)] for r in pose]})
        self.spec["transforms"] = transforms
        self.spec["frame_names"] = [{"frame": frames[e["frame"]], "bone": bones[e["bone"]],
                                     "name": self.rename(e["name"])}
                                    for e in self.old.get("frame_names", ())]
        self.spec["name_bytes"] = [
            {"frame": e["frame"] if e["frame"] == "header" else frames[e["frame"]],
             "bone": bones[e["bone"]], "hex": self._name_bytes(bytes.fromhex(e["hex"])).hex()}
            for e in self.old.get("name_bytes", ())]

    def _name_bytes(self, raw: bytes) -> bytes:
        """The name renamed; non-zero padding redrawn non-zero, zeros kept."""
        name, nul, pad = raw.partition(b"\0")
        pad = bytes(int(self.rng.integers(1, 256)) if b else 0 for b in pad)
        return self.rename(name.decode(ENCODING)).encode(ENCODING) + nul + pad

    def _displacement(self) -> None:
        f = draw.field("vertex")
        old = [float(v) for v in self.old.get("displacement", (0, 0, 0))]
        self.spec["displacement"] = [v if not math.isfinite(v) else draw.value(self.rng, f)
                                     for v in (old[i] for i in self.rng.permutation(3))]

    def path(self, path: str) -> str:
        return move_path(path, self.moved)


def _damaged(rng: np.random.Generator, raw: Mapping[str, Any], old_spec: Mapping[str, Any],
             v: _Variation, clean: bytes) -> tuple[dict[str, Any], Fault]:
    """The example's byte damage, moved to the varied file, and the fault it makes."""
    if "signature" in raw:
        sig = wrong_signature(rng, raw["signature"].encode("latin-1"))
        return {"signature": sig.decode("latin-1")}, Fault(SIGNATURE_CODE, 0, "header.Signature")
    if "truncate" in raw:
        before = decode(build_example({k: x for k, x in old_spec.items() if k != "raw"}))
        cut = raw["truncate"]
        leaf = next(leaf for leaf in leaves(before) if leaf.start <= cut < leaf.start + leaf.size)
        at = decode(clean).offset_of(_moved_parts(leaf.parts, v.moved))
        cut = at + int(rng.integers(leaf.size))
        return {"truncate": cut}, Fault(TRUNCATED_CODE, cut, v.path(leaf.path))
    extra = rng.integers(0, 256, int(rng.integers(1, 65)), np.uint8).tobytes()
    n_frames = decode(clean).animation.n_frames
    return {"append_hex": extra.hex()}, Fault(TRAILING_CODE, len(clean), f"frames[{n_frames}]")


def _moved_parts(parts: tuple[Any, ...], moved: Mapping[str, list[int]]) -> tuple[Any, ...]:
    return tuple(moved[_AXIS[str(parts[i - 1])]][p] if isinstance(p, int) else p
                 for i, p in enumerate(parts))


def rule_file(rule: Rule, rng: np.random.Generator) -> RuleFile:
    """A file that breaks ``rule`` (and only what its fail example also breaks)."""
    example = rule.examples["fail"]
    v = _Variation(rng, example.spec)
    findings = tuple(sorted((Expected(f.code, v.path(f.path)) for f in example.findings(rule.code)),
                            key=lambda f: (f.code, f.path)))
    spec = {k: x for k, x in v.spec.items() if k != "skeleton"}
    data = build_example(spec)
    raw = example.spec.get("raw")
    if raw is None:
        expect = Expect(findings)
    else:
        spec["raw"], fault = _damaged(rng, raw, example.spec, v, data)
        data = build_example(spec)
        expect = Expect(tuple(f for f in findings if f.code != fault.code), fault)
    skeleton = v.spec.get("skeleton")
    shape = f"{len(v.spec['bones'])} bones, {len(v.spec['times'])} frames"
    return RuleFile(
        data, expect, None if skeleton is None else tuple((b, p) for b, p in skeleton),
        f"{rule.code} {rule.slug}: the schema's fail example varied ({shape}); "
        f"{rule.summary}")
