"""What differs between two animations, by data path: ``rtmschema diff`` and
``check --diff``.

Two files are compared as animations, whatever their formats (a BMTR file
against its plain conversion): header counts and displacement, properties,
bone names (ignoring case between BMTR, which writes every name in lower
case, and another format), frame times and matrices, and, where both files are plain, the raw
name fields of every frame (names and the padding after their NUL). Floats
are the same within ``tolerance`` (NaN equals NaN); names and texts exactly.

Frames pair by index when both files have as many; else by time, as ``diff``
pairs lines, within a bound on the work (:data:`MAX_ALIGN_WORK`; past it the
common start and end pair first, and what they leave, if still too much, by
index, with a note saying so); bones by index when the counts agree, else by
name (ignoring case). What only one file holds is reported at its index in that file
(``frames[2]: only in A (time 0.5)``). A change repeated over many
frames is one line, its largest instance named::

    frames[3].time: 0.25 -> 0.26
    frames[*].components[7].transform: largest change 0.12 at frames[40], in 37 of 41 frames
"""

from __future__ import annotations

import bisect
import difflib
import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np

from .animation import Animation
from .checks.rules.base import fmt
from .errors import PathPart, render_path
from .namefields import COLUMNS, lengths as name_lengths, padding, text

#: A change in more frames than this is summarised in one line.
LISTED = 5

Parts = tuple[PathPart | None, ...]  # None: any index


class Change(NamedTuple):
    """One difference: at ``parts``, ``a`` became ``b`` (as text), or ``detail`` says how."""

    parts: Parts
    a: str | None = None
    b: str | None = None
    detail: str | None = None

    @property
    def path(self) -> str:
        return render_path(self.parts)

    def __str__(self) -> str:
        how = f"{self.a} -> {self.b}" if self.detail is None else self.detail
        return f"{self.path}: {how}"

    def to_dict(self) -> dict[str, Any]:
        return {"path": self.path, "parts": list(self.parts), "a": self.a, "b": self.b,
                "detail": self.detail}


def _close(a: np.ndarray, b: np.ndarray, tolerance: float) -> np.ndarray:
    with np.errstate(invalid="ignore", over="ignore"):
        return (a == b) | (np.abs(a - b) <= tolerance) | (np.isnan(a) & np.isnan(b))


def _delta(a: np.ndarray, b: np.ndarray, close: np.ndarray) -> np.ndarray:
    """|a - b| where not close (inf where that is undefined), 0 where close."""
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.abs(a.astype(np.float64) - b.astype(np.float64))
    return np.where(close, 0.0, np.nan_to_num(d, nan=np.inf))


def _vector(v: np.ndarray) -> str:
    return "(" + ", ".join(fmt(x) for x in v) + ")"


#: How much work aligning may take, in steps of difflib's longest-match search (a
#: key of one side met on the other): 1000 equal frames against 999 take 1,000,000,
#: about 0.1 s. Past it, the common start and end are paired first, and what they
#: leave, if still too much, by index (8000 equal frames against 7999 took 5.6 s).
MAX_ALIGN_WORK = 2_000_000


class _Spent(Exception):
    """The alignment ran out of :class:`_Work`."""


class _Work:
    """What is left of :data:`MAX_ALIGN_WORK` for one alignment, shared by its parts."""

    def __init__(self) -> None:
        self.left = MAX_ALIGN_WORK

    def spend(self, steps: int) -> None:
        self.left -= steps
        if self.left < 0:
            raise _Spent


class _Matcher(difflib.SequenceMatcher):
    """difflib's matcher, charging each longest-match search to a :class:`_Work`
    before it runs: its loop meets, for each key of ``a`` in the range, that key's
    places in ``b`` up to the range's end."""

    def __init__(self, a: Sequence[Any], b: Sequence[Any], work: _Work) -> None:
        self.work = work
        super().__init__(None, a, b, autojunk=False)

    def find_longest_match(self, alo: int = 0, ahi: int | None = None, blo: int = 0,
                           bhi: int | None = None) -> difflib.Match:
        ahi = len(self.a) if ahi is None else ahi
        bhi = len(self.b) if bhi is None else bhi
        self.work.spend(ahi - alo)  # first the bound of the sum below, so that it is paid for
        self.work.spend(sum(bisect.bisect_left(self.b2j.get(key, ()), bhi) for key in self.a[alo:ahi]))
        return super().find_longest_match(alo, ahi, blo, bhi)


class _Aligned(NamedTuple):
    """Index pairs, what only A and only B hold, and the stretches ``(i1, i2, j1, j2)``
    that were too much work to align and are paired by index."""

    pairs: list[tuple[int, int]]
    only_a: list[int]
    only_b: list[int]
    rough: list[tuple[int, int, int, int]]


def _opcodes(a: Sequence[Any], b: Sequence[Any], work: _Work) -> list[tuple[str, int, int, int, int]] | None:
    try:
        return _Matcher(a, b, work).get_opcodes()
    except _Spent:
        return None


def _common(a: Sequence[Any], b: Sequence[Any]) -> int:
    """How many keys ``a`` and ``b`` start with in common."""
    n = 0
    for x, y in zip(a, b):
        if x != y:
            break
        n += 1
    return n


def _pairs(a: Sequence[Any], b: Sequence[Any], coarse: tuple[Sequence[Any], Sequence[Any]] | None = None,
           work: _Work | None = None) -> _Aligned:
    """Index pairs, and what only ``a`` / only ``b`` holds: by index when the
    lengths agree, else aligned as ``diff`` aligns lines, on the keys ``a`` and
    ``b`` and then, where those differ, on the ``coarse`` keys (frames: their
    whole content, then their time). Blocks that differ but are as long on
    both sides pair by index. The work is bounded (:data:`MAX_ALIGN_WORK`):
    past it the common start and end pair first, then the rest by index."""
    if len(a) == len(b):
        return _Aligned(list(zip(range(len(a)), range(len(b)))), [], [], [])
    if not a or not b:  # nothing to align, whatever work is left
        return _Aligned([], list(range(len(a))), list(range(len(b))), [])
    top = work is None
    work = _Work() if work is None else work
    ops = _opcodes(a, b, work)
    head = tail = 0
    if ops is None:  # too much to align as a whole: first the common start and end
        head = _common(a, b)
        tail = _common(a[head:][::-1], b[head:][::-1])
        if top:  # the rest is aligned afresh, once
            work = _Work()
        ops = _opcodes(a[head:len(a) - tail], b[head:len(b) - tail], work)
    pairs = [(i, i) for i in range(head)] + [(len(a) - k, len(b) - k) for k in range(tail, 0, -1)]
    only_a: list[int] = []
    only_b: list[int] = []
    rough: list[tuple[int, int, int, int]] = []
    if ops is None:  # still too much: by index
        i1, i2, j1, j2 = head, len(a) - tail, head, len(b) - tail
        n = min(i2 - i1, j2 - j1)
        return _Aligned(sorted(pairs + [(i1 + k, j1 + k) for k in range(n)]), list(range(i1 + n, i2)),
                       list(range(j1 + n, j2)), [(i1, i2, j1, j2)])
    for op, i1, i2, j1, j2 in ops:
        i1, i2, j1, j2 = i1 + head, i2 + head, j1 + head, j2 + head
        if op == "equal" or (op == "replace" and i2 - i1 == j2 - j1):
            pairs += zip(range(i1, i2), range(j1, j2))
        elif coarse is not None:
            inner = _pairs(coarse[0][i1:i2], coarse[1][j1:j2], work=work)
            pairs += [(i1 + i, j1 + j) for i, j in inner.pairs]
            only_a += [i1 + i for i in inner.only_a]
            only_b += [j1 + j for j in inner.only_b]
            rough += [(i1 + p, i1 + q, j1 + r, j1 + t) for p, q, r, t in inner.rough]
        else:
            only_a += range(i1, i2)
            only_b += range(j1, j2)
    return _Aligned(sorted(pairs), only_a, only_b, rough)


def _rough(name: str, rough: list[tuple[int, int, int, int]]) -> list[Change]:
    """The note that some of ``name`` (frames, properties) were paired by index."""
    if not rough:
        return []
    i1, i2, j1, j2 = rough[0]
    where = f"{name}[{i1}:{i2}] of A and [{j1}:{j2}] of B"
    if len(rough) > 1:
        where = f"{len(rough)} stretches, the first {where}"
    return [Change((name,), detail=f"too much work to align (more than {MAX_ALIGN_WORK:,} steps), "
                                   f"so paired by index: {where}")]


def _bone_pairs(a: Animation, b: Animation) -> tuple[list[tuple[int, int]], list[Change]]:
    changes = []
    if a.n_bones == b.n_bones:
        pairs = list(zip(range(a.n_bones), range(b.n_bones)))
    else:
        changes.append(Change(("header", "nBones"), str(a.n_bones), str(b.n_bones)))
        by_name = {name.lower(): j for j, name in enumerate(b.bones)}
        pairs = [(i, by_name[n.lower()]) for i, n in enumerate(a.bones) if n.lower() in by_name]
        paired_a, paired_b = {i for i, _ in pairs}, {j for _, j in pairs}
        changes += [Change(("bones", i), detail=f"only in A: {a.bones[i]!r}")
                    for i in range(a.n_bones) if i not in paired_a]
        changes += [Change(("bones", j), detail=f"only in B: {b.bones[j]!r}")
                    for j in range(b.n_bones) if j not in paired_b]
    # BMTR spells every name in lower case: against another format, case is no difference
    fold = a.format != b.format and "BMTR" in (a.format, b.format)
    changes += [Change(("bones", i), repr(a.bones[i]), repr(b.bones[j]))
                for i, j in pairs if a.bones[i] != b.bones[j]
                and not (fold and a.bones[i].lower() == b.bones[j].lower())]
    return pairs, changes


def _properties(a: Animation, b: Animation, tolerance: float) -> list[Change]:
    pa, pb = a.properties, b.properties
    whole = [(fmt(p.phase), p.name, p.value) for p in pa], [(fmt(p.phase), p.name, p.value) for p in pb]
    coarse = [k[:2] for k in whole[0]], [k[:2] for k in whole[1]]  # phase and name
    pairs, only_a, only_b, rough = _pairs(*whole, coarse=coarse)
    changes = _rough("properties", rough)
    changes += [Change(("properties", i), detail=f"only in A: {pa[i].name!r} at {fmt(pa[i].phase)}")
                for i in only_a]
    changes += [Change(("properties", j), detail=f"only in B: {pb[j].name!r} at {fmt(pb[j].phase)}")
                for j in only_b]
    for i, j in pairs:
        if not _close(np.float32(pa[i].phase), np.float32(pb[j].phase), tolerance):
            changes.append(Change(("properties", i, "phase"), fmt(pa[i].phase), fmt(pb[j].phase)))
        for field in ("name", "value"):
            if getattr(pa[i], field) != getattr(pb[j], field):
                changes.append(Change(("properties", i, field), repr(getattr(pa[i], field)),
                                      repr(getattr(pb[j], field))))
    return changes


def _frame_keys(anim: Animation, raw: bool) -> list[bytes]:
    """Each frame's content, exactly: its time and matrices, or (``raw``) its record's bytes."""
    kept = anim.preserved
    if raw and kept is not None:
        return [frame.tobytes() for frame in kept.frames]
    return [t.tobytes() + m.tobytes() for t, m in zip(anim.times, anim.transforms)]


def _reordered(a: Animation, b: Animation) -> list[int] | None:
    """B's frames as indexes of A's, when B holds A's frames (exactly, name
    fields too when both are plain) in another order."""
    if a.n_frames != b.n_frames or a.bones != b.bones or np.array_equal(a.times, b.times):
        return None
    raw = a.preserved is not None and b.preserved is not None
    keys: dict[bytes, list[int]] = {}
    for i, key in enumerate(_frame_keys(a, raw)):
        keys.setdefault(key, []).append(i)
    order = []
    for key in _frame_keys(b, raw):
        found = keys.get(key)
        if not found:
            return None
        order.append(found.pop(0))
    return order


def _summary(parts: Parts, delta: np.ndarray, frames_a: np.ndarray,
             one: Callable[[int], Change], many: Callable[[int], str] | None = None) -> list[Change]:
    """``one(k)`` for each paired frame ``k`` that differs, or one line for all
    beyond LISTED, which ``many(k)`` starts (default: the largest change) for
    the ``k`` of the largest. ``delta`` (n,) is each pair's largest change, 0
    where the same."""
    hit = np.nonzero(delta > 0)[0]
    if len(hit) <= LISTED:
        return [one(int(k)) for k in hit]
    k = int(np.argmax(delta))
    if many is None:
        largest = fmt(delta[k]) if np.isfinite(delta[k]) else "to or from a non-finite value"
        what = f"largest change {largest}"
    else:
        what = many(k)
    return [Change(("frames", None, *parts), detail=f"{what} at frames[{int(frames_a[k])}], "
                                                    f"in {len(hit)} of {len(delta)} frames")]


def _matrix_change(parts: Parts, ma: np.ndarray, mb: np.ndarray) -> Change:
    """A (4, 3) matrix change, told by its largest value."""
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.nan_to_num(np.abs(ma.astype(np.float64) - mb), nan=np.inf)
    r, c = np.unravel_index(np.argmax(d), d.shape)
    largest = fmt(d[r, c]) if np.isfinite(d[r, c]) else "non-finite"
    return Change(parts, detail=f"largest change {largest} at M{r + 1}{c + 1} "
                                f"({fmt(ma[r, c])} -> {fmt(mb[r, c])})")


def _header_padding(header: list[Change], n_bones: int) -> list[Change]:
    """The header fields whose padding differs, as one line beyond LISTED."""
    if len(header) <= LISTED:
        return header
    return [Change(("bones", None), detail=f"padding after the NUL differs in {len(header)} of "
                                           f"{n_bones} header fields (first at {header[0].path})")]


def _frame_padding(differ: np.ndarray, frames_a: np.ndarray,
                   bones: list[tuple[int, int]]) -> list[Change]:
    """The frame fields whose padding differs (``differ``: (n, k) by paired
    frame and bone): a line a bone, or one for all beyond LISTED bones."""
    columns = np.nonzero(differ.any(0))[0]
    if len(columns) > LISTED:
        f, c = (int(x[0]) for x in np.nonzero(differ))
        return [Change(("frames", None, "components", None, "name"),
                       detail=f"padding after the NUL differs in {int(differ.sum())} of "
                              f"{differ.size} fields, of {len(columns)} bones (first at "
                              f"frames[{int(frames_a[f])}].components[{bones[c][0]}])")]
    return [Change(("frames", None, "components", bones[c][0], "name"),
                   detail=f"padding after the NUL differs in {int(differ[:, c].sum())} of "
                          f"{len(differ)} frames (first at frames[{int(frames_a[differ[:, c].argmax()])}])")
            for c in columns]


def _name_fields(a: Animation, b: Animation, frames: tuple[np.ndarray, np.ndarray],
                 bones: list[tuple[int, int]]) -> list[Change]:
    """The raw name fields, where both files have them (plain files)."""
    ka, kb = a.preserved, b.preserved
    if ka is None or kb is None or not bones:
        return []
    fa, fb = frames
    ba, bb = (np.array(x, np.intp) for x in zip(*bones))
    header = [Change(("bones", i), detail=f"padding after the NUL: {np.count_nonzero(pa)} "
                                          f"non-zero bytes -> {np.count_nonzero(pb)}")
              for i, j in bones
              for pa, pb in [(padding(ka.names[i]), padding(kb.names[j]))]
              if not np.array_equal(pa, pb)]
    na, nb = ka.frame_names[fa][:, ba], kb.frame_names[fb][:, bb]   # (n, k, 32)
    la, lb = name_lengths(na), name_lengths(nb)
    names_differ = (la != lb) | ((na != nb) & (COLUMNS <= la[..., None])).any(-1)
    changes = _header_padding(header, len(bones))
    for c, (i, _) in enumerate(bones):
        parts = ("components", i, "name")
        changes += _summary(parts, names_differ[:, c].astype(float), fa, lambda k, c=c, p=parts:
                            Change(("frames", int(fa[k]), *p), repr(text(na[k, c])), repr(text(nb[k, c]))),
                            lambda k, c=c: f"{text(na[k, c])!r} -> {text(nb[k, c])!r}")
    pad_differ = (padding(na) != padding(nb)).any(-1) & ~names_differ
    return changes + _frame_padding(pad_differ, fa, bones)


def tolerance_of(value: float) -> float:
    """``value`` as a tolerance: a finite number of at least 0 (a ValueError else:
    a negative or NaN one would compare every value as unequal, silently)."""
    if (isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer))
            or not (math.isfinite(value) and value >= 0)):
        raise ValueError(f"tolerance {value!r} is not a finite number of at least 0")
    return float(value)


def diff(a: Animation, b: Animation, *, tolerance: float = 0.0) -> list[Change]:
    """Every difference between ``a`` and ``b``, by data path; ``[]`` when they
    are the same within ``tolerance`` (not counting their formats)."""
    for side in (a, b):
        if not isinstance(side, Animation):
            raise TypeError(f"diff compares two Animations, not {type(side).__name__}")
    tolerance = tolerance_of(tolerance)
    changes = []
    bones, bone_changes = _bone_pairs(a, b)
    if not _close(a.displacement, b.displacement, tolerance).all():
        changes.append(Change(("displacement",), _vector(a.displacement), _vector(b.displacement)))
    changes += _properties(a, b, tolerance)
    changes += bone_changes
    if a.n_frames != b.n_frames:
        changes.append(Change(("header", "nFrames"), str(a.n_frames), str(b.n_frames)))
    order = _reordered(a, b)
    if order is not None:
        return changes + [Change(("frames",), detail="the same frames in another order: "
                                 f"A's frames {', '.join(map(str, order))}")]
    times = [t.tobytes() for t in a.times], [t.tobytes() for t in b.times]
    whole = (_frame_keys(a, False), _frame_keys(b, False)) if a.n_bones == b.n_bones else times
    pairs, only_a, only_b, rough = _pairs(*whole, coarse=times)
    changes += _rough("frames", rough)
    changes += [Change(("frames", i), detail=f"only in A (time {fmt(a.times[i])})") for i in only_a]
    changes += [Change(("frames", j), detail=f"only in B (time {fmt(b.times[j])})") for j in only_b]
    if not pairs:
        return changes
    fa, fb = (np.array(x, np.intp) for x in zip(*pairs))
    ta, tb = a.times[fa], b.times[fb]
    changes += _summary(("time",), _delta(ta, tb, _close(ta, tb, tolerance)), fa, lambda k:
                        Change(("frames", int(fa[k]), "time"), fmt(ta[k]), fmt(tb[k])))
    for i, j in bones:
        ma, mb = a.transforms[fa, i], b.transforms[fb, j]          # (n, 4, 3)
        delta = _delta(ma, mb, _close(ma, mb, tolerance)).max((-1, -2))
        parts = ("components", i, "transform")
        changes += _summary(parts, delta, fa, lambda k, ma=ma, mb=mb, p=parts:
                            _matrix_change(("frames", int(fa[k]), *p), ma[k], mb[k]))
    return changes + _name_fields(a, b, (fa, fb), bones)
