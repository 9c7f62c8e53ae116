"""The rule registry and what every rule gets to look at.

A rule is a small function named for what it checks, registered under its
code with :func:`rule`. It receives the :class:`Context` (what could be
decoded) and its parameters (the schema's defaults) and yields a
:class:`Finding` for every deviation. Its slug, severity and doc live in the
schema (``schemas/rtm.yaml``), never here.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ... import grammar, layout
from ...bmtr.codec import BmtrSource
from ...decoded import Decoded
from ...errors import PathPart

if TYPE_CHECKING:
    from ...animation import Animation
    from ...skeleton import Skeleton


class Finding(NamedTuple):
    """A deviation at ``parts``; ``offset`` only where ``parts`` cannot locate it
    (a decode fault knows its own offset). Where the field's bytes are is the
    checker's to work out (:meth:`Decoded.span_of`)."""

    parts: tuple[PathPart, ...]
    message: str
    offset: int | None = None


@dataclass(frozen=True)
class Context:
    """The decoded file, its bytes and the skeleton to check against."""

    decoded: Decoded
    data: bytes
    skeleton: Skeleton | None = None
    memo: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def anim(self) -> Animation:
        return self.decoded.animation

    @cached_property
    def counts(self) -> tuple[int, int] | None:
        """``(nFrames, nBones)`` as the file's header declares them, plain or BMTR; None
        when the bytes end before them (or hold no header)."""
        source = self.decoded.bmtr
        if isinstance(source, BmtrSource):  # both counts are read once NoOfBones, after them, is
            data = source.data
            return None if data.n_names is None else (data.header_frames, data.n_bones)
        at = self.decoded.plain_offset
        if (self.data[at:at + len(grammar.SIGNATURE)] != grammar.SIGNATURE
                or len(self.data) < at + layout.HEADER.itemsize):
            return None
        header = np.frombuffer(self.data, layout.HEADER, count=1, offset=at)[0]
        return int(header["nFrames"]), int(header["nBones"])

    @property
    def header_names(self) -> np.ndarray:
        """The raw header name fields, uint8 (B, 32)."""
        kept = self.anim.preserved
        return kept.names if kept is not None else np.zeros((0, grammar.NAME_SIZE), np.uint8)

    @property
    def frame_names(self) -> np.ndarray:
        """The raw name fields of every frame's components, uint8 (F, B, 32)."""
        kept = self.anim.preserved
        if kept is not None:
            return kept.frame_names
        return np.zeros((self.anim.n_frames, 0, grammar.NAME_SIZE), np.uint8)

    def shared(self, key: str, compute: Callable[[Context], Any]) -> Any:
        """``compute(self)``, once per file: analyses several rules read."""
        if key not in self.memo:
            self.memo[key] = compute(self)
        return self.memo[key]


RuleFunc = Callable[[Context, Mapping[str, Any]], Iterable[Finding]]
CountFunc = Callable[[Context, Mapping[str, Any]], int]

#: code -> the function that implements it; filled by the rule modules.
IMPLEMENTATIONS: dict[str, RuleFunc] = {}

#: code -> how many findings its rule yields, worked out without making them. For
#: rules that may find one a bone or one a matrix and are mostly only counted (info
#: severity, not shown): 130,000 messages cost 0.7 s to count, a sum of a mask 1 ms.
COUNTERS: dict[str, CountFunc] = {}


def _register(table: dict[str, Any], code: str, what: str) -> Callable[[Any], Any]:
    def register(func: Any) -> Any:
        if code in table:
            raise ValueError(f"{code} {what} twice: {table[code].__name__} and {func.__name__}")
        table[code] = func
        return func
    return register


def rule(code: str) -> Callable[[RuleFunc], RuleFunc]:
    """Register the decorated function as the implementation of ``code``."""
    return _register(IMPLEMENTATIONS, code, "is implemented")


def counter(code: str) -> Callable[[CountFunc], CountFunc]:
    """Register the decorated function as the count of ``code``'s findings (it must
    equal the number its rule yields: tests hold every counter to its rule)."""
    return _register(COUNTERS, code, "is counted")


#: Per-frame analyses run over this many components at a time: their
#: temporaries then stay in the CPU's cache (measured: ~30% faster than
#: whole-array passes on a 10 MB file).
CHUNK = 16384


def frame_chunks(n_frames: int, n_bones: int) -> Iterator[slice]:
    """Slices of frames covering ``range(n_frames)``, about CHUNK components each."""
    step = max(1, CHUNK // max(n_bones, 1))
    for start in range(0, n_frames, step):
        yield slice(start, start + step)


def hits(mask: np.ndarray) -> Iterator[tuple[int, ...]]:
    """The indexes where ``mask`` is set, as ints; a single cheap pass when none
    is (the usual case: ``np.nonzero`` costs ten times ``any``)."""
    if mask.any():
        yield from zip(*(index.tolist() for index in np.nonzero(mask)))


def fmt(value: float) -> str:
    """A float32 as its shortest round-tripping text: ``0.4``, ``nan``, ``-inf``, ``1e+30``."""
    x = np.float32(value)
    if np.isfinite(x) and x != 0 and not 1e-4 <= abs(x) < 1e6:
        return np.format_float_scientific(x, trim="-", exp_digits=1)
    return np.format_float_positional(x, trim="-")
