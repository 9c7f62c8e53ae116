"""Clean BMTR files drawn from ``schemas/bmtr.yaml``'s value domains, for the fuzzer.

Bones are the conversion skeleton's (OFP2_ManSkeleton, spelt in lower case as
binarised files spell them), so that none is converted as a root (RTM605);
rotations are realistic unit quaternions, translations and the displacement
come from their fields' ranges, times and keystones from the plain format's
conventions (:mod:`rtmschema.fuzz.draw`), as the converted animation must keep the
plain rules too.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from . import draw
from .. import grammar
from ..bmtr.reader import Keystone
from ..bmtr.codec import resolve_skeleton
from ..bmtr.writer import build_bmtr
from ..schema import Field, format_layout


def bmtr_field(type_name: str, field_id: str) -> Field:
    """A field of ``schemas/bmtr.yaml`` (``type_name`` "" for the root)."""
    lay = format_layout("bmtr")
    return lay.type(type_name or lay.root.name).field(field_id)


def skeleton_bones() -> tuple[str, ...]:
    """The conversion skeleton's bones, in lower case."""
    return tuple(b.lower() for b in resolve_skeleton(None).bones)


@dataclass(frozen=True)
class Draft:
    """A BMTR file to write: :func:`~rtmschema.bmtr.writer.build_bmtr`'s arguments
    (``lies``: its keyword arguments that make a file lie)."""

    bones: tuple[str, ...]
    times: np.ndarray  # float32 (F,)
    quaternions: np.ndarray  # (F, B, 4) x y z w
    translations: np.ndarray  # (F, B, 3)
    displacement: np.ndarray
    keystones: tuple[Keystone, ...]
    version: int
    compress: bool
    lies: dict[str, Any] = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return len(self.times)

    def build(self) -> bytes:
        return build_bmtr(self.bones, self.times, self.quaternions, self.translations,
                          displacement=self.displacement, keystones=self.keystones,
                          version=self.version, compress=self.compress, **self.lies)

    def with_lies(self, **lies: Any) -> Draft:
        return replace(self, lies={**self.lies, **lies})

    def describe(self) -> str:
        arrays = "LZO1X" if self.compress and self.version >= 5 else (
            "raw" if self.version >= 5 else "LZO1X from 1024 bytes")
        return (f"BMTR v{self.version}, {len(self.bones)} bones, {self.n_frames} frames, "
                f"{len(self.keystones)} keystones, arrays {arrays}")


def quaternions(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Unit quaternions (x y z w) of ``shape``: mostly small turns, as in real poses."""
    q = rng.standard_normal((*shape, 4))
    q[..., 3] = np.where(rng.random(shape) < 0.7, 4.0 / rng.uniform(0.05, 1.0, shape), q[..., 3])
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def translations(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    lo, hi = bmtr_field("bmtr_transform", "translation").domain.range
    return rng.uniform(lo, hi, (*shape, 3))


def keystones(rng: np.random.Generator, n: int) -> tuple[Keystone, ...]:
    name = bmtr_field("bmtr_keystone", "name")
    lo, hi = bmtr_field("bmtr_keystone", "value").domain.length
    phase = bmtr_field("bmtr_keystone", "phase")
    # the value has no charset but is NUL-terminated: drawn from the name's, cut to its length
    return tuple(Keystone(int(rng.choice((0, -1))), draw.text(rng, name), draw.value(rng, phase),
                          draw.text(rng, name)[:int(rng.integers(lo, hi + 1))]) for _ in range(n))


def pick_bones(rng: np.random.Generator, n: int, taken: set[str] = frozenset()) -> list[str]:
    """``n`` distinct skeleton bones none of ``taken`` (lower case) is."""
    free = [b for b in skeleton_bones() if b not in taken]
    return [str(b) for b in rng.choice(free, n, replace=False)]


def draft(rng: np.random.Generator, *, budget: int = 4096) -> Draft:
    """A clean BMTR file (at most ``budget`` poses) drawn from the domains."""
    every = skeleton_bones()
    f_lo, f_hi = draw.count_range(bmtr_field("", "n_frames"))
    b_lo = draw.count_range(bmtr_field("", "no_of_bones"))[0]
    kind = rng.random()
    if kind < 0.2:  # the whole skeleton: frames of 1024 bytes or more, LZO1X before v5
        n_bones = len(every)
    elif kind < 0.3:
        n_bones = b_lo
    else:
        n_bones = int(rng.integers(b_lo, len(every) + 1))
    n_frames = int(rng.integers(f_lo, max(f_lo, min(f_hi, budget // n_bones)) + 1))
    bones = pick_bones(rng, n_bones)
    if rng.random() < 0.5:  # in skeleton order, as binarisers write them
        bones.sort(key=every.index)
    version = int(rng.choice(grammar.BMTR_VERSIONS))
    k_lo, k_hi = bmtr_field("bmtr_keystones", "n_frame_properties").domain.range
    n_keys = int(rng.integers(k_lo, k_hi + 1)) if version >= 4 and rng.random() < 0.5 else 0
    shape = (n_frames, n_bones)
    return Draft(tuple(bones), draw.times(rng, n_frames), quaternions(rng, shape),
                 translations(rng, shape),
                 np.array([draw.value(rng, bmtr_field("", "displacement")) if rng.random() < 0.5
                           else 0.0 for _ in range(3)], np.float32),
                 keystones(rng, n_keys), version, bool(rng.random() < 0.5))
