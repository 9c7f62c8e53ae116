"""BMTR, the binarised RTM: reading (versions 3, 4, 5) and conversion to the
plain model's absolute 4x3 matrices.

The file is read through the grammar (``grammar.BmtrFile``) by the walker
that reads plain files' ``RTM_MDAT`` block (:class:`rtmschema.walk.Walk`), with
the data paths of ``layout.BMTR_PATH_NAMES``. The compressed arrays (frame
times, one per frame) go through a hook here: each count is checked against
the bytes left and the memory limit before anything is decompressed or
allocated, and an LZO1X stream's end is found by :mod:`.lzo`. The per-bone
records are decoded with numpy, all frames at once.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache, cached_property, lru_cache
from itertools import repeat
from operator import attrgetter
from typing import Any, NamedTuple

import numpy as np
from construct import Container, FormatField, IfThenElse, evaluate

from .. import grammar
from . import lzo
from ..layout import BMTR_PATH_NAMES, dtype_of, unwrap
from ..limits import Limits, checked_limits
from ..walk import Parts, Records, Walk
from ..errors import (
    CorruptError,
    DecodeError,
    LimitError,
    PathPart,
    TrailingBytesError,
    TruncatedError,
    render_path,
)
from ..grammar import BMTR_LZO, BMTR_RAW, BMTR_VERSIONS, bmtr_compressed

#: One ``grammar.BmtrTransform`` as a numpy record, for vectorised decoding.
TRANSFORM_DTYPE = dtype_of(grammar.BmtrTransform)
TIME_DTYPE = np.dtype("<f4")

#: Bytes of memory decoding takes, beyond the file itself: per pose (the
#: record, its float quaternion and translation, the conversion's matrices and
#: temporaries, the animation's matrix), per bone name and per keystone (their
#: Python objects). Measured with tracemalloc on the corpus (see README).
POSE_BYTES = 288
NAME_BYTES = 128
KEYSTONE_BYTES = 512


class Keystone(NamedTuple):
    """A BMTR frame property (the plain format's ``RTM_MDAT`` property)."""

    type: int  # 0 = step sound, -1 = by name
    name: str
    phase: float
    value: str


class ArraySpan(NamedTuple):
    """Where one compressed array lies in the file."""

    offset: int  # of its element count
    data_offset: int  # of its first data byte
    stored_size: int  # bytes of data in the file (compressed or not)
    compressed: bool
    n_elements: int  # its own count


@dataclass(frozen=True, eq=False)
class BmtrData:
    """A decoded BMTR file, values as stored (transforms relative to the parent).

    What a file cannot agree on is kept as read, for the checker: the two
    bone counts (``n_bones``; ``bones`` are as many as ``NoOfBones``),
    ``header_frames`` against the count of ``times``, each frame's own bone
    count (``frame_bones``), bytes after the last frame (``trailing``).
    ``quaternions`` (x y z w) and ``translations`` hold the frames before the
    first whose bone count differs from ``len(bones)``. A partial result (the
    file has a fault) keeps the defaults for what was not reached; ``walk``
    knows where each field of the header, bones and keystones lies.
    """

    walk: Walk
    version: int = 0
    always1: int = 0
    displacement: np.ndarray = field(default_factory=lambda: np.zeros(3, np.float32))
    header_frames: int = 0  # nFrames
    generally0: int = 0
    n_bones: int = 0  # the header's first bone count, nBones
    n_names: int | None = None  # its second, NoOfBones (None: not reached)
    bones: tuple[str, ...] = ()
    zero: int | None = None  # v4 and later: the u32 before the keystone count
    keystone_records: Records | None = None  # the keystones as read, a column per field
    times: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))  # (T,)
    quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))
    translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))
    times_span: ArraySpan | None = None
    frame_spans: tuple[ArraySpan, ...] = ()
    frame_bones: tuple[int, ...] = ()  # each frame's nElements, as far as read
    end: int = 0  # offset just after the last frame (or after the last field before the fault)
    trailing: int = 0  # bytes after the last frame

    @cached_property
    def keystones(self) -> tuple[Keystone, ...]:
        """The keystones, made from their columns when asked for (the checker needs only those)."""
        records = self.keystone_records
        if not records:
            return ()
        cols = records.columns
        return tuple(map(tuple.__new__, repeat(Keystone), zip(cols["Type"].tolist(), cols["Name"],
                                                               cols["Phase"].tolist(), cols["Value"])))

    @property
    def n_frames(self) -> int:
        """Frames with both a time and a pose of every bone: the animation's."""
        return min(len(self.times), len(self.quaternions))

    def offset_of(self, parts: Sequence[PathPart]) -> int:
        """Byte offset of a data path; inside LZO1X data, the stream's start.

        Knows the header's, ``bones[b]``'s and ``keystones[i]``'s paths (or
        their nearest prefix read), ``times[.nElements|.compressed|.data]``,
        ``frames[f][.nElements|.compressed|.data]``, ``frames[f].time`` and
        ``frames[f].components[b][.quaternion|.translation|...]``;
        ``frames[n]`` past the last frame is where it ends. The plain model's
        ``properties[i]...`` are the keystones.
        """
        return self.span_of(parts)[0]

    def span_of(self, parts: Sequence[PathPart]) -> tuple[int, int]:
        """Byte offset and length of the field at a data path (paths as for
        :meth:`offset_of`), the length cut to the end of the data: a truncated
        field's span is the part that is there. Inside LZO1X data, the stream."""
        size = len(self.walk.data)
        start, length = self._span(tuple(parts))
        start = min(start, size)
        return start, max(0, min(length, size - start))

    def _array(self, parts: Parts, span: ArraySpan | None) -> ArraySpan | None:
        """``span``, or for the array the data ends in, the part of it that is there."""
        start = self.walk.offsets.get(parts)
        if span is not None or start is None or not self.version:
            return span
        size = len(self.walk.data)
        data_at = min(start + sum(f.format.size for f in _prefix(self.version)), size)
        return ArraySpan(start, data_at, size - data_at, False, 0)

    def _span(self, parts: Parts) -> tuple[int, int]:
        if parts[:1] == ("properties",):
            parts = ("keystones", *parts[1:])
        if parts[:1] == ("times",):
            return _array_span(self._array(("times",), self.times_span), parts[1:], self.end, TIME_DTYPE.itemsize)
        if parts[:1] == ("frames",) and len(parts) > 1:
            frame = int(parts[1])
            if parts[2:3] == ("time",):
                times = self._array(("times",), self.times_span)
                return _array_span(times, (frame,), self.end, TIME_DTYPE.itemsize)
            span = self.frame_spans[frame] if frame < len(self.frame_spans) else None
            span = self._array(("frames", frame), span)
            if span is not None and parts[2:3] == ("components",) and len(parts) > 3:
                start, length = _array_span(span, (int(parts[3]),), self.end, TRANSFORM_DTYPE.itemsize)
                if span.compressed or parts[4:5] not in (("quaternion",), ("translation",)):
                    return start, length
                name = parts[4].capitalize()
                sub, at = TRANSFORM_DTYPE.fields[name][:2]
                return start + at, sub.itemsize
            if span is None and not parts[2:]:
                return self.end, len(self.walk.data) - self.end  # past the last frame: what is left
            return _array_span(span, parts[2:], self.end, TRANSFORM_DTYPE.itemsize)
        for n in range(len(parts), 0, -1):
            try:
                return self.walk.span_of(parts[:n])
            except KeyError:
                continue
        raise KeyError(render_path(parts))


#: The data-path segments of an array's fields, by grammar name.
_PREFIX_FIELDS = {sc.name: BMTR_PATH_NAMES[sc.name] for sc in unwrap(grammar.BmtrTimes).subcons}


def _array_span(span: ArraySpan | None, rest: Parts, end: int, item: int) -> tuple[int, int]:
    """The span of ``rest`` (a prefix field, ``data``, an element index or
    nothing: the whole array) in the compressed array at ``span``."""
    if span is None:
        return end, 0
    if not rest:
        return span.offset, span.data_offset + span.stored_size - span.offset
    if isinstance(rest[0], int):
        if span.compressed:
            return span.data_offset, span.stored_size
        return span.data_offset + rest[0] * item, item
    if rest[:1] == _PREFIX_FIELDS["Data"]:
        return span.data_offset, span.stored_size
    count = _prefix(BMTR_VERSIONS[0])[0].format.size
    if rest[:1] == _PREFIX_FIELDS["nElements"]:
        return span.offset, count
    return span.offset + count, span.data_offset - span.offset - count  # the v5 flag


def _size(n: int) -> str:
    return f"{n / 2**20:.1f} MiB" if n >= 2**20 else f"{n} bytes"


class _Field(NamedTuple):
    segments: tuple[str, ...]
    format: struct.Struct


@cache
def _prefix(version: int) -> tuple[_Field, ...]:
    """The fixed fields before an array's data in files of ``version``, from
    the grammar (``BmtrArray``: its count, and from v5 on its flag)."""
    fields = []
    ctx = Container(_=Container(Version=version))
    for sc in unwrap(grammar.BmtrTimes).subcons:
        con = unwrap(sc)
        if isinstance(con, IfThenElse):
            con = unwrap(con.thensubcon if evaluate(con.condfunc, ctx) else con.elsesubcon)
        if isinstance(con, FormatField):
            fields.append(_Field(BMTR_PATH_NAMES[sc.name], struct.Struct(con.fmtstr)))
        elif isinstance(con, grammar.BmtrPayload):
            break
    return tuple(fields)


@cache
def _item_size(con: Any) -> int:
    """The bytes of one item of ``con``, a ``grammar.BmtrArray``."""
    return next(unwrap(sc).item for sc in con.subcons if isinstance(unwrap(sc), grammar.BmtrPayload))


class _Reader:
    """The walk's hooks and count check for one file, within ``budget`` bytes."""

    def __init__(self, data: bytes, budget: int, limits: Limits) -> None:
        self.budget = budget
        self.limits = limits
        self.spent = 0
        times, frame = unwrap(grammar.BmtrTimes), unwrap(grammar.BmtrFrame)
        self.walk = Walk(data, BMTR_PATH_NAMES, {
            times: self.hook(times, "nFrames", "frame times"),
            frame: self.hook(frame, "NoOfBones", "bones"),
        }, self.check_count, counts=True)

    def refuse(self, what: str, need: int, offset: int, parts: Parts) -> LimitError:
        lim = self.limits
        return LimitError(
            f"{what} would take about {_size(need)} to decode; the limit for a file of "
            f"{len(self.walk.data)} bytes is {_size(self.budget)} (Limits: memory_ratio "
            f"{lim.memory_ratio} x its size, at least memory_floor {_size(lim.memory_floor)}, at most "
            f"memory_bytes {_size(lim.memory_bytes)})", offset=offset, parts=parts)

    def check_count(self, walk: Walk, parts: Parts, count: int, count_at: Parts, ctx: Any) -> None:
        """Charge a counted array to the budget before it is read."""
        if parts == BMTR_PATH_NAMES["BoneNames"]:
            cost, what = NAME_BYTES, f"{count} bone names"
        elif parts == BMTR_PATH_NAMES["FrameProperties"]:
            cost, what = KEYSTONE_BYTES, f"{count} keystones"
        else:
            cost, what = ctx.NoOfBones * POSE_BYTES, f"{count} frames of {ctx.NoOfBones} bones"
        self.spent += count * cost
        if self.spent > self.budget:
            raise self.refuse(what, self.spent, walk.offsets.get(count_at, 0), count_at)

    def hook(self, con: Any, expected: str, what: str) -> Callable[[Walk, int, Parts, Any], tuple[Any, int]]:
        """Reads one compressed array of ``con`` (a ``grammar.BmtrArray``): its
        raw data and the fields of its :class:`ArraySpan`, as a plain tuple (the
        span is made in bulk, by :func:`_data`)."""
        item = _item_size(con)
        data_parts = _PREFIX_FIELDS["Data"]
        decompress = lzo.decompress

        seen: dict[int, tuple[Any, ...]] = {}

        def read(walk: Walk, offset: int, parts: Parts, ctx: Any) -> tuple[Any, int]:
            # once per array of arrays: what its struct says (Container lookups are slow)
            known = seen.get(id(ctx))
            if known is None:
                count_field, *flags = _prefix(ctx.Version)
                known = seen[id(ctx)] = (
                    ctx.Version, ctx[expected], count_field, count_field.format.size,
                    count_field.format.unpack_from, tuple((f, f.format.size, f.format.unpack_from) for f in flags),
                    walk.data, len(walk.data))
            version, expect, count, width, unpack, flags, data, end = known
            at = offset + width
            if at > end:
                walk.take(width, offset, parts + count.segments)  # raises
            n = unpack(data, offset)[0]
            size = n * item
            # Before its flag is read, a v5 array may be LZO1X, so its data may be that much smaller.
            if n != expect and size > (lzo.MAX_RATIO if bmtr_compressed(version, size, BMTR_LZO) else 1) \
                    * (end - at):
                raise TruncatedError(
                    f"holds {n} {what}, the header declares {expect}; {end - at} bytes "
                    f"left cannot hold them", offset=offset, parts=parts + count.segments)
            flag = None
            for f, f_width, f_unpack in flags:  # the v5 compression flag
                if at + f_width > end:
                    walk.take(f_width, at, parts + f.segments)  # raises
                flag = f_unpack(data, at)[0]
                if flag != BMTR_LZO and flag != BMTR_RAW:
                    raise CorruptError(
                        f"compression flag {flag}, expected {BMTR_RAW} (raw) or {BMTR_LZO} (LZO1X)",
                        offset=at, parts=parts + f.segments)
                at += f_width
            if not bmtr_compressed(version, size, flag):
                stop = at + size
                if stop > end:
                    walk.take(size, at, parts + data_parts)  # raises
                return (data[at:stop], (offset, at, size, False, n)), stop
            if size > lzo.MAX_RATIO * (end - at):
                raise TruncatedError(
                    f"declares {size} bytes of LZO1X data, more than the {end - at} bytes left "
                    f"can hold", offset=offset, parts=parts + count.segments)
            if size > self.budget:
                raise self.refuse(f"an array of {n} {what}", size, offset, parts + count.segments)
            if n != expect:  # the header's count charged other sizes: this one is charged here
                self.spent += size
                if self.spent > self.budget:
                    raise self.refuse(f"arrays of counts the header does not declare (this one: "
                                      f"{n} {what})", self.spent, offset, parts + count.segments)
            raw, used = decompress(data, at, size, parts + data_parts)
            return (raw, (offset, at, used, True, n)), at + used

        return read


def read_bmtr(data: bytes, limits: Limits | None = None) -> tuple[BmtrData, DecodeError | None]:
    """Decode a BMTR file (v3, v4 or v5) as far as its bytes allow, without
    converting it: never raises :class:`DecodeError`, returns it (the first
    fault, or the bytes after the last frame) beside what came before it.
    ``limits`` bounds the memory the declared counts may take."""
    data = bytes(data)
    limits = checked_limits(limits)
    reader = _Reader(data, limits.memory_for(len(data)), limits)
    walk = reader.walk
    error: DecodeError | None = None
    try:
        tree, end = walk.read(grammar.BmtrFile, 0)
    except DecodeError as exc:
        error, tree = exc, exc.partial or Container()
        end = max(walk.ends.values(), default=0)
    else:
        if walk.trailing:
            error = TrailingBytesError(f"{walk.trailing} bytes after the last frame", offset=end,
                                       parts=("frames", len(tree.Frames)))
    return _data(walk, tree, end, error), error


def _data(walk: Walk, tree: Container, end: int, error: DecodeError | None) -> BmtrData:
    """What the walk read, as :class:`BmtrData`."""
    frames = tree.get("Frames")
    raws, rows = zip(*frames) if frames else ((), ())
    spans = tuple(map(tuple.__new__, repeat(ArraySpan), rows))
    counts = tuple(map(attrgetter("n_elements"), spans))
    n_names = tree.get("NoOfBones")
    bones = tuple(tree.get("BoneNames") or ())
    # poses only up to the first frame of another bone count
    kept = len(counts)
    if counts.count(n_names) != kept:
        kept = next(f for f, n in enumerate(counts) if n != n_names)
    records = np.frombuffer(b"".join(raws[:kept]), dtype=TRANSFORM_DTYPE).reshape(kept, len(bones))
    times = tree.get("FrameTimes")
    block = tree.get("Keystones") or Container()
    disp = tree.get("Displacement") or {}
    with np.errstate(invalid="ignore", over="ignore"):  # damaged values stay NaN
        quaternions = _element_major(records["Quaternion"], 1 / grammar.BMTR_QUATERNION_SCALE)
        translations = _element_major(records["Translation"], 1)
    return BmtrData(
        walk=walk,
        version=tree.get("Version", 0),
        always1=tree.get("Always1", 0),
        displacement=np.array([disp.get(k, 0.0) for k in "xyz"], np.float32),
        header_frames=tree.get("nFrames", 0),
        generally0=tree.get("Generally0", 0),
        n_bones=tree.get("nBones", 0),
        n_names=n_names,
        bones=bones,
        zero=block.get("Zero"),
        keystone_records=block.get("FrameProperties"),
        times=np.frombuffer(times[0], TIME_DTYPE).astype(np.float32) if times else np.zeros(0, np.float32),
        quaternions=quaternions,
        translations=translations,
        times_span=ArraySpan(*times[1]) if times else None,
        frame_spans=spans,
        frame_bones=counts,
        end=end,
        trailing=walk.trailing if error is None or isinstance(error, TrailingBytesError) else 0,
    )


def _element_major(values: np.ndarray, scale: float) -> np.ndarray:
    """(F, B, n) ``values`` times ``scale`` as float32, laid out (n, B, F) in
    memory and seen (F, B, n): the conversion's planes without another copy."""
    out = np.empty(values.shape[::-1], np.float32)
    np.multiply(values.transpose(2, 1, 0), np.float32(scale), out=out, casting="unsafe")
    return out.transpose(2, 1, 0)


def count_error(bmtr: BmtrData) -> DecodeError | None:
    """The first count that keeps ``bmtr`` from one unambiguous animation: a
    frame-time count other than nFrames (which time goes with which frame?),
    a frame of another bone count than the names (which bones are missing?)."""
    if bmtr.times_span is not None and len(bmtr.times) != bmtr.header_frames:
        return DecodeError(
            f"holds {len(bmtr.times)} frame times, the header declares {bmtr.header_frames} frames",
            offset=bmtr.times_span.offset,
            parts=("times", "nElements"),
        )
    for f, span in enumerate(bmtr.frame_spans):
        if span.n_elements != len(bmtr.bones):
            return DecodeError(
                f"holds {span.n_elements} bones, the header declares {len(bmtr.bones)}",
                offset=span.offset,
                parts=("frames", f, "nElements"),
            )
    return None


def first_fault(error: DecodeError | None, bmtr: BmtrData) -> DecodeError | None:
    """What a strict reader refuses ``bmtr`` for: the first, by offset, of the
    decoding ``error`` and the counts :func:`count_error` finds."""
    faults = [e for e in (error, count_error(bmtr)) if e is not None]
    return min(faults, key=lambda e: e.offset, default=None)


# --- conversion to absolute matrices ----------------------------------------

#: The readers' sign convention: the rotation is conjugated and turned half a
#: turn about Y, i.e. Ry R^T Ry with Ry = diag(-1, 1, -1); in the plain
#: format's row-vector convention that is Ry R Ry, which flips the sign of
#: every element in exactly one Y row or column. Translations become Ry t.
_ROTATION_SIGNS = np.array([[1, -1, 1], [-1, 1, -1], [1, -1, 1]], dtype=np.float32)
_TRANSLATION_SIGNS = np.array([-1, 1, -1], dtype=np.float32)

_X, _Y, _Z, _W = range(4)
#: The rotation matrix of a unit quaternion (x y z w): element [i][j] is the
#: identity's plus these (coefficient, a, b) terms of q[a] * q[b].
_ROTATION_TERMS = (
    (((-2, _Y, _Y), (-2, _Z, _Z)), ((2, _X, _Y), (-2, _Z, _W)), ((2, _X, _Z), (2, _Y, _W))),
    (((2, _X, _Y), (2, _Z, _W)), ((-2, _X, _X), (-2, _Z, _Z)), ((2, _Y, _Z), (-2, _X, _W))),
    (((2, _X, _Z), (-2, _Y, _W)), ((2, _Y, _Z), (2, _X, _W)), ((-2, _X, _X), (-2, _Y, _Y))),
)


def _rotation_plan() -> tuple[tuple[tuple[int, int, np.float32], ...], tuple[tuple[int, int], ...], np.ndarray]:
    """:data:`_ROTATION_TERMS` with :data:`_ROTATION_SIGNS` as the distinct
    signed terms ``(a, b, c)`` (``c q[a] q[b]``: 12 of the 18, by product),
    each element's two of them, and the identity's signed entries as a (9, 1)
    column (+ 0.0 off the diagonal: -0.0 + 0.0 is 0.0, as the sum over all 16
    products gives)."""
    cells = [tuple((a, b, c * _ROTATION_SIGNS[i, j]) for c, a, b in cell)
             for i, row in enumerate(_ROTATION_TERMS) for j, cell in enumerate(row)]
    terms = sorted(set(sum(cells, ())))
    identity = (_ROTATION_SIGNS * np.eye(3, dtype=np.float32)).reshape(9, 1) + np.float32(0)
    return tuple(terms), tuple((terms.index(t1), terms.index(t2)) for t1, t2 in cells), identity


_TERMS, _ELEMENTS, _IDENTITY = _rotation_plan()


def _rotation_planes(q: np.ndarray, out: np.ndarray) -> None:
    """The signed rotations of (4, n) x y z w quaternion planes, written into the
    (9, n) ``out``: each of the 9 distinct products and 12 distinct signed terms
    once, then each element's sum, a plane at a time (the elements one by one,
    54 plane ops, took 6% longer for 20,000 quaternions and 40% for 134; a
    (9, 16) weight matrix over all 16 products, five times as long).

    Each element is ``c1 q[a1] q[b1] + c2 q[a2] q[b2]`` plus the identity's
    entry, in that order: for finite quaternions the same float32 value, the
    sign of a zero included, as the weighted sum over all 16 products."""
    terms = np.empty((len(_TERMS) + 1, q.shape[1]), np.float32)
    product, last = terms[-1], None
    for t, (a, b, c) in enumerate(_TERMS):
        if (a, b) != last:
            np.multiply(q[a], q[b], out=product)
            last = a, b
        np.multiply(product, c, out=terms[t])
    for element, (first, second) in zip(out, _ELEMENTS):
        np.add(terms[first], terms[second], out=element)
    out += _IDENTITY


def quaternion_rotations(quaternions: np.ndarray) -> np.ndarray:
    """The plain-format 3x3 rotations (signs flipped) of (..., 4) x y z w
    quaternions, as the conversion builds them: not normalised (the writer,
    rtmschema.bmtr.writer, inverts this)."""
    q = np.asarray(quaternions, np.float32)
    rotation = np.empty((9, q[..., 0].size), np.float32)
    _rotation_planes(q.reshape(-1, 4).T, rotation)
    return rotation.T.reshape(*q.shape[:-1], 3, 3)


def animation_parents(
    bone_to_skeleton: Sequence[int] | np.ndarray, parent_indices: Sequence[int] | np.ndarray
) -> np.ndarray:
    """For each animation bone, the animation index of its parent, or -1.

    ``bone_to_skeleton[b]`` is bone ``b``'s index in the skeleton, negative
    when the skeleton lacks it (a root then); ``parent_indices[s]`` is the
    skeleton parent of skeleton bone ``s``, negative for none. A skeleton
    parent the animation lacks keeps its rest pose (identity relative to its
    own parent), so the bone hangs on the nearest animated ancestor. All bones
    at once: one step up the skeleton per round.
    """
    mapping = np.asarray(bone_to_skeleton, np.intp).reshape(-1)
    skeleton_parent = np.asarray(parent_indices, np.intp).reshape(-1)
    parents = np.full(len(mapping), -1, dtype=np.intp)
    known = np.flatnonzero(mapping >= 0)
    animated = np.full(len(skeleton_parent) + 1, -1, dtype=np.intp)  # the last entry: "none"
    animated[mapping[known][::-1]] = known[::-1]  # the first bone of each skeleton bone
    up = skeleton_parent[mapping[known]]
    active = np.arange(len(known))
    for _ in range(len(skeleton_parent) + 1):
        up_here = up[active]
        found = np.where(up_here < 0, -1, animated[up_here])
        done = (up_here < 0) | (found >= 0)
        parents[known[active[done]]] = found[done]
        active = active[~done]
        if not len(active):
            return parents
        up[active] = skeleton_parent[up[active]]
    raise ValueError("the skeleton's parent indices form a cycle")


def _depth_levels(parents: np.ndarray) -> list[np.ndarray]:
    """Bones grouped by depth below their root, depth 1 first (roots left out)."""
    if not (parents >= 0).any():
        return []
    depth = np.zeros(len(parents), dtype=np.intp)
    up = parents.copy()
    for _ in range(len(parents) + 1):
        below = up >= 0
        if not below.any():
            break
        depth[below] += 1
        up[below] = parents[up[below]]
    else:
        raise ValueError("the parent indices form a cycle")
    order = np.argsort(depth, kind="stable")
    bounds = np.searchsorted(depth[order], np.arange(1, int(depth.max(initial=0)) + 2))
    return [order[lo:hi] for lo, hi in zip(bounds[:-1], bounds[1:])]


class _Hierarchy(NamedTuple):
    parents: np.ndarray  # each bone's parent (animation index), -1 for a root
    levels: list[np.ndarray]  # the bones below a root, by depth (_depth_levels)
    order: np.ndarray  # the roots, then each level
    position: np.ndarray  # each bone's place in ``order``


@lru_cache(maxsize=32)
def _hierarchy(mapping: bytes, skeleton_parents: bytes) -> _Hierarchy:
    """The hierarchy of an animation's bones (``mapping``: each one's skeleton index)
    in a skeleton (``skeleton_parents``), both intp arrays as bytes: the files of a
    game share a few bone lists, and working it out again took 80 us of the 500 us a
    small BMTR file takes to decode. Its arrays are read-only: they are shared."""
    parents = animation_parents(np.frombuffer(mapping, np.intp), np.frombuffer(skeleton_parents, np.intp))
    levels = _depth_levels(parents)
    order = np.concatenate([np.flatnonzero(parents < 0), *levels]).astype(np.intp)
    position = np.empty(len(parents), np.intp)
    position[order] = np.arange(len(parents))
    for array in (parents, order, position, *levels):
        array.flags.writeable = False
    return _Hierarchy(parents, levels, order, position)


def to_matrices(
    bmtr: BmtrData,
    parent_indices: Sequence[int] | np.ndarray,
    bone_to_skeleton: Sequence[int] | np.ndarray,
) -> np.ndarray:
    """Absolute plain-format transforms, float32 (F, B, 4, 3).

    Arguments as for :func:`animation_parents`. Each bone's relative
    quaternion and translation become a 4x3 row-vector matrix, then
    child @ parent down the hierarchy, one depth level at a time for all
    frames.
    """
    with np.errstate(invalid="ignore", over="ignore"):  # damaged values give NaN, as they should
        return _to_matrices(bmtr, parent_indices, bone_to_skeleton)


def _to_matrices(
    bmtr: BmtrData,
    parent_indices: Sequence[int] | np.ndarray,
    bone_to_skeleton: Sequence[int] | np.ndarray,
) -> np.ndarray:
    # Element-major (4, 3, B, F): each matrix element is one contiguous (B, F)
    # plane, so the products below run over whole planes, not 3x3 blocks; and
    # bones sorted by depth, so that each level is a slice.
    n_frames, n_bones = bmtr.quaternions.shape[:2]
    parents, levels, order, position = _hierarchy(
        np.asarray(bone_to_skeleton, np.intp).reshape(-1).tobytes(),
        np.asarray(parent_indices, np.intp).reshape(-1).tobytes())
    # (Few, large temporaries, written in place: each fresh one costs page faults.)
    m = np.empty((4, 3, n_bones, n_frames), np.float32)
    _rotation_planes(bmtr.quaternions.transpose(2, 1, 0).take(order, axis=1).reshape(4, -1),
                     m[:3].reshape(9, -1))
    np.multiply(bmtr.translations.transpose(2, 1, 0).take(order, axis=1),
                _TRANSLATION_SIGNS[:, None, None], out=m[3])

    lo = n_bones - sum(len(level) for level in levels)  # the roots come first
    for level in levels:
        hi = lo + len(level)
        parent = m.take(position[parents[level]], axis=2)
        child = m[:, :, lo:hi]
        new = child[:, 0, None] * parent[None, 0] + child[:, 1, None] * parent[None, 1] \
            + child[:, 2, None] * parent[None, 2]
        new[3] += parent[3]
        child[...] = new
        lo = hi
    out = np.empty((n_frames, n_bones, 4, 3), np.float32)
    out[:, order] = m.transpose(3, 2, 0, 1)
    return out


def convert(bmtr: BmtrData, parent_indices: Sequence[int] | np.ndarray, mapping: Sequence[int] | np.ndarray) -> np.ndarray:
    """``bmtr``'s first :attr:`~BmtrData.n_frames` frames as plain absolute
    transforms (arguments as for :func:`animation_parents`); a bone the skeleton lacks is a root."""
    return to_matrices(bmtr, parent_indices, mapping)[:bmtr.n_frames]
