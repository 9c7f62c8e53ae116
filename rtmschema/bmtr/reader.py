"""BMTR, the binarised RTM: decoding (versions 3, 4, 5) and conversion to the
plain model's absolute 4x3 matrices.

The layout is ``grammar.BmtrHeader`` and its neighbours (sources named there).
The decoder reads by hand rather than through construct so that each failure
names its byte offset and data path, and so that every declared count is
checked against the bytes left before anything is decompressed or allocated.
The per-bone records are decoded with numpy, all frames at once.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from .. import grammar
from . import lzo
from ..animation import Property
from ..layout import dtype_of
from ..skeleton import Skeleton
from ..errors import (
    CorruptError,
    DecodeError,
    PathPart,
    SignatureError,
    TrailingBytesError,
    TruncatedError,
    render_path,
)
from ..grammar import BMTR_LZO, BMTR_RAW, BMTR_SIGNATURE, BMTR_VERSIONS, bmtr_compressed

#: One ``grammar.BmtrTransform`` as a numpy record, for vectorised decoding.
TRANSFORM_DTYPE = dtype_of(grammar.BmtrTransform)
TIME_DTYPE = np.dtype("<f4")

_U8 = struct.Struct("<B")
_U32 = struct.Struct("<I")
_I32 = struct.Struct("<i")
_F32 = struct.Struct("<f")
_XYZ = struct.Struct("<3f")

#: Smallest keystone: i32 type, empty name, f32 phase, empty value.
MIN_KEYSTONE = 4 + 1 + 4 + 1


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
    file has a fault) keeps the defaults for what was not reached.
    ``offsets`` maps rendered data paths of the header, ``bones[b]`` and
    ``keystones[i].*`` to their byte offsets (see :meth:`offset_of` for frames).
    """

    version: int = 0
    always1: int = 0
    displacement: np.ndarray = field(default_factory=lambda: np.zeros(3, np.float32))
    header_frames: int = 0  # nFrames
    generally0: int = 0
    n_bones: int = 0  # the header's first bone count, nBones
    n_names: int = 0  # its second, NoOfBones: the names (``bones``, when all were read)
    bones: tuple[str, ...] = ()
    zero: int | None = None  # v4 and later: the u32 before the keystone count
    keystones: tuple[Keystone, ...] = ()
    times: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))  # (T,)
    quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 4), np.float32))
    translations: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3), np.float32))
    times_span: ArraySpan | None = None
    frame_spans: tuple[ArraySpan, ...] = ()
    frame_bones: tuple[int, ...] = ()  # each frame's nElements, as far as read
    offsets: Mapping[str, int] = field(default_factory=dict)
    sizes: Mapping[str, int] = field(default_factory=dict)  # bytes of each field in ``offsets``
    end: int = 0  # offset just after the last frame (or of the fault)
    trailing: int = 0  # bytes after the last frame

    @property
    def n_frames(self) -> int:
        """Frames with both a time and a pose of every bone: the animation's."""
        return min(len(self.times), len(self.quaternions))

    def offset_of(self, parts: Sequence[PathPart]) -> int:
        """Byte offset of a data path; inside LZO1X data, the stream's start.

        Knows the paths in ``offsets`` (or their nearest recorded prefix),
        ``times[.nElements]``, ``frames[f][.nElements|.data]``,
        ``frames[f].time`` and ``frames[f].components[b][.quaternion|.translation|...]``;
        ``frames[n]`` past the last frame is where it ends. The plain model's
        ``properties[i]...`` are the keystones.
        """
        parts = tuple(parts)
        if parts[:1] == ("properties",):
            parts = ("keystones", *parts[1:])
        if parts[:1] == ("times",):
            return self.end if self.times_span is None else self.times_span.offset
        if parts[:1] == ("frames",) and len(parts) > 1:
            frame = int(parts[1])
            if parts[2:3] == ("time",):
                if self.times_span is None:
                    return self.end
                return _element_offset(self.times_span, frame, TIME_DTYPE.itemsize)
            if frame >= len(self.frame_spans):
                return self.end
            span = self.frame_spans[frame]
            if parts[2:3] == ("components",) and len(parts) > 3:
                at = _element_offset(span, int(parts[3]), TRANSFORM_DTYPE.itemsize)
                if not span.compressed and parts[4:5] == ("translation",):
                    at += TRANSFORM_DTYPE.fields["Translation"][1]
                return at
            return span.data_offset if parts[2:3] == ("data",) else span.offset
        for n in range(len(parts), 0, -1):
            key = render_path(parts[:n])
            if key in self.offsets:
                return self.offsets[key]
        raise KeyError(render_path(parts))


def _element_offset(span: ArraySpan, index: int, size: int) -> int:
    return span.data_offset if span.compressed else span.data_offset + index * size


class _Reader:
    """A cursor over the file that turns every shortfall into a TruncatedError."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0
        self.offsets: dict[str, int] = {}
        self.sizes: dict[str, int] = {}  # bytes of each field in ``offsets``

    def left(self) -> int:
        return len(self.data) - self.pos

    def _need(self, n: int, parts: Sequence[PathPart]) -> None:
        if n > self.left():
            raise TruncatedError(
                f"needs {n} bytes at offset {self.pos}, {self.left()} left",
                offset=len(self.data),
                parts=parts,
            )

    def unpack(self, fmt: struct.Struct, parts: Sequence[PathPart], *, record: bool = True) -> Any:
        """Read one field; ``record`` its offset (frames have theirs in ArraySpan)."""
        self._need(fmt.size, parts)
        if record:
            key = render_path(parts)
            self.offsets[key], self.sizes[key] = self.pos, fmt.size
        values = fmt.unpack_from(self.data, self.pos)
        self.pos += fmt.size
        return values[0] if len(values) == 1 else values

    def take(self, n: int, parts: Sequence[PathPart]) -> bytes:
        self._need(n, parts)
        self.pos += n
        return self.data[self.pos - n : self.pos]

    def cstring(self, parts: Sequence[PathPart]) -> str:
        end = self.data.find(b"\0", self.pos)
        if end < 0:
            raise TruncatedError("no NUL terminator before the end of the data", offset=len(self.data), parts=parts)
        key = render_path(parts)
        self.offsets[key], self.sizes[key] = self.pos, end + 1 - self.pos
        text = self.data[self.pos : end].decode("latin-1")
        self.pos = end + 1
        return text

    def count(self, parts: Sequence[PathPart], min_each: int, what: str,
              keep: tuple[dict[str, Any], str] | None = None) -> int:
        """A u32 count whose items take at least ``min_each`` bytes each; kept
        in ``keep`` (a dict and key) before that check, so that a count too
        large for the data is still reported with its value."""
        at = self.pos
        n = self.unpack(_U32, parts)
        if keep is not None:
            keep[0][keep[1]] = n
        if n * min_each > self.left():
            raise TruncatedError(
                f"declares {n} {what}, needing at least {n * min_each} bytes; {self.left()} left",
                offset=at,
                parts=parts,
            )
        return n


def array_prefix_size(version: int) -> int:
    """Bytes before an array's data: the count, and the flag in v5."""
    return 4 if version < 5 else 5


def _array(
    r: _Reader, version: int, parts: tuple[PathPart, ...], item: int, expected: int, what: str
) -> tuple[bytes, ArraySpan]:
    """One compressed array of ``item``-byte items: its data and span.

    Its own count is read even when it differs from the ``expected`` one, as
    long as the bytes left can hold it (else the count is the fault).
    """
    at = r.pos
    n = r.unpack(_U32, (*parts, "nElements"), record=False)
    size = n * item
    # Before its flag is read, a v5 array may be LZO1X, so its data may be that much smaller.
    may_be_lzo = bmtr_compressed(version, size, BMTR_LZO)
    if n != expected and size > (lzo.MAX_RATIO if may_be_lzo else 1) * r.left():
        raise TruncatedError(
            f"holds {n} {what}, the header declares {expected}; {r.left()} bytes left cannot hold them",
            offset=at,
            parts=(*parts, "nElements"),
        )
    flag = None
    if version >= 5:
        flag = r.unpack(_U8, (*parts, "compressed"), record=False)
        if flag not in (BMTR_RAW, BMTR_LZO):
            raise CorruptError(
                f"compression flag {flag}, expected {BMTR_RAW} (raw) or {BMTR_LZO} (LZO1X)",
                offset=r.pos - 1,
                parts=(*parts, "compressed"),
            )
    compressed = bmtr_compressed(version, size, flag)
    data_at = r.pos
    if not compressed:
        return r.take(size, (*parts, "data")), ArraySpan(at, data_at, size, False, n)
    if size > lzo.MAX_RATIO * r.left():
        raise TruncatedError(
            f"declares {size} bytes of LZO1X data, more than the {r.left()} bytes left can hold",
            offset=at,
            parts=(*parts, "nElements"),
        )
    out, used = lzo.decompress(r.data, data_at, size, (*parts, "data"))
    r.pos += used
    return out, ArraySpan(at, data_at, used, True, n)


def _read(r: _Reader, got: dict[str, Any]) -> None:
    """Read the file into ``got`` field by field, so that a fault keeps what came before."""
    data = r.data
    if not data.startswith(BMTR_SIGNATURE):
        kind = TruncatedError if BMTR_SIGNATURE.startswith(data) else SignatureError
        raise kind(f"expected {BMTR_SIGNATURE!r}, found {data[:4]!r}", offset=0, parts=("header", "Signature"))
    r.offsets["header.Signature"], r.sizes["header.Signature"] = 0, len(BMTR_SIGNATURE)
    r.pos = len(BMTR_SIGNATURE)
    version = r.unpack(_U32, ("header", "Version"))
    if version not in BMTR_VERSIONS:
        raise CorruptError(f"unknown BMTR version {version}", offset=r.pos - 4, parts=("header", "Version"))
    got["version"] = version
    got["always1"] = r.unpack(_U8, ("header", "Always1"))
    got["displacement"] = np.array(r.unpack(_XYZ, ("displacement",)), dtype=np.float32)
    # each frame takes at least its array prefix: a lying count fails here
    n_frames = r.count(("header", "nFrames"), array_prefix_size(version), "frames", (got, "header_frames"))
    got["generally0"] = r.unpack(_U32, ("header", "Generally0"))
    got["n_bones"] = r.unpack(_U32, ("header", "nBones"))
    n_names = r.count(("header", "NoOfBones"), 1, "bone names", (got, "n_names"))
    r.offsets["bones"] = r.pos
    got["bones"] = bones = []
    for b in range(n_names):
        bones.append(r.cstring(("bones", b)))

    if version >= 4:
        got["zero"] = r.unpack(_U32, ("header", "Zero"))
        got["keystones"] = keystones = []
        n_keystones = r.count(("header", "nKeystones"), MIN_KEYSTONE, "keystones")
        r.offsets["keystones"] = r.pos
        for i in range(n_keystones):
            keystones.append(
                Keystone(
                    r.unpack(_I32, ("keystones", i, "type")),
                    r.cstring(("keystones", i, "name")),
                    r.unpack(_F32, ("keystones", i, "phase")),
                    r.cstring(("keystones", i, "value")),
                )
            )

    times_raw, got["times_span"] = _array(r, version, ("times",), TIME_DTYPE.itemsize, n_frames, "frame times")
    got["times"] = np.frombuffer(times_raw, dtype=TIME_DTYPE).astype(np.float32)
    got["chunks"] = chunks = []
    got["frame_spans"] = spans = []
    for f in range(n_frames):
        chunk, span = _array(r, version, ("frames", f), TRANSFORM_DTYPE.itemsize, n_names, "bones")
        spans.append(span)
        if len(spans) == len(chunks) + 1 and span.n_elements == n_names:
            chunks.append(chunk)  # poses only up to the first frame of another bone count


def read_bmtr(data: bytes) -> tuple[BmtrData, DecodeError | None]:
    """Decode a BMTR file (v3, v4 or v5) as far as its bytes allow, without
    converting it: never raises :class:`DecodeError`, returns it (the first
    fault, or the bytes after the last frame) beside what came before it."""
    r = _Reader(bytes(data))
    got: dict[str, Any] = {}
    error: DecodeError | None = None
    try:
        _read(r, got)
    except DecodeError as exc:
        error = exc
    else:
        if r.left():
            n = len(got["frame_spans"])
            error = TrailingBytesError(f"{r.left()} bytes after the last frame", offset=r.pos, parts=("frames", n))
    chunks = got.pop("chunks", [])
    bones = tuple(got.pop("bones", ()))
    records = np.frombuffer(b"".join(chunks), dtype=TRANSFORM_DTYPE).reshape(len(chunks), len(bones))
    spans = tuple(got.pop("frame_spans", ()))
    keystones = tuple(got.pop("keystones", ()))
    return BmtrData(
        **got,
        bones=bones,
        keystones=keystones,
        quaternions=records["Quaternion"].astype(np.float32) / np.float32(grammar.BMTR_QUATERNION_SCALE),
        translations=records["Translation"].astype(np.float32),
        frame_spans=spans,
        frame_bones=tuple(s.n_elements for s in spans),
        offsets=r.offsets,
        sizes=r.sizes,
        end=r.pos,
        trailing=r.left() if error is None or isinstance(error, TrailingBytesError) else 0,
    ), error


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
    for f, n in enumerate(bmtr.frame_bones):
        if n != len(bmtr.bones):
            return DecodeError(
                f"holds {n} bones, the header declares {len(bmtr.bones)}",
                offset=bmtr.frame_spans[f].offset,
                parts=("frames", f, "nElements"),
            )
    return None


def decode_bmtr(data: bytes, *, allow_trailing: bool = False) -> BmtrData:
    """Decode a whole BMTR file strictly.

    Raises the first fault (by offset): a :class:`DecodeError` (or subclass)
    naming its offset and data path, a count :func:`count_error` reports, or
    bytes after the last frame (a :class:`TrailingBytesError`, unless
    ``allow_trailing``).
    """
    bmtr, error = read_bmtr(data)
    if allow_trailing and isinstance(error, TrailingBytesError):
        error = None
    error = first_fault(error, bmtr)
    if error is not None:
        raise error
    return bmtr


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


def animation_parents(
    bone_to_skeleton: Sequence[int] | np.ndarray, parent_indices: Sequence[int] | np.ndarray
) -> np.ndarray:
    """For each animation bone, the animation index of its parent, or -1.

    ``bone_to_skeleton[b]`` is bone ``b``'s index in the skeleton, negative
    when the skeleton lacks it (a root then); ``parent_indices[s]`` is the
    skeleton parent of skeleton bone ``s``, negative for none. A skeleton
    parent the animation lacks keeps its rest pose (identity relative to its
    own parent), so the bone hangs on the nearest animated ancestor.
    """
    skeleton_parent = [int(p) for p in parent_indices]
    animated: dict[int, int] = {}
    for b, s in enumerate(bone_to_skeleton):
        if s >= 0:
            animated.setdefault(int(s), b)
    parents = np.full(len(bone_to_skeleton), -1, dtype=np.intp)
    for b, s in enumerate(bone_to_skeleton):
        if s < 0:
            continue
        p = skeleton_parent[s]
        for _ in range(len(skeleton_parent)):
            if p < 0 or p in animated:
                break
            p = skeleton_parent[p]
        else:
            raise ValueError("the skeleton's parent indices form a cycle")
        parents[b] = animated.get(p, -1)
    return parents


def _depth_levels(parents: np.ndarray) -> list[np.ndarray]:
    """Bones grouped by depth below their root, depth 1 first (roots left out)."""
    depth = np.full(len(parents), -1, dtype=np.intp)
    for b in range(len(parents)):
        chain = []
        while depth[b] < 0 and parents[b] >= 0:
            chain.append(b)
            b = parents[b]
            if len(chain) > len(parents):
                raise ValueError("the parent indices form a cycle")
        d = max(depth[b], 0)
        depth[b] = d
        for c in reversed(chain):
            d += 1
            depth[c] = d
    return [np.flatnonzero(depth == d) for d in range(1, int(depth.max(initial=0)) + 1)]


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
    x, y, z, w = np.moveaxis(bmtr.quaternions, -1, 0)
    rotation = np.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
            2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(*x.shape, 3, 3) * _ROTATION_SIGNS  # fmt: skip
    translation = bmtr.translations * _TRANSLATION_SIGNS

    parents = animation_parents(bone_to_skeleton, parent_indices)
    for level in _depth_levels(parents):
        up = parents[level]
        parent_rotation = rotation[:, up]
        translation[:, level] = (translation[:, level, None, :] @ parent_rotation)[:, :, 0] + translation[:, up]
        rotation[:, level] = rotation[:, level] @ parent_rotation
    return np.concatenate([rotation, translation[:, :, None, :]], axis=2)


# --- the plain model's arrays -------------------------------------------------


class BmtrArrays(NamedTuple):
    """A BMTR file as the fields of ``Animation(..., format="BMTR", version=...)``."""

    bones: tuple[str, ...]
    times: np.ndarray  # float32 (F,)
    transforms: np.ndarray  # float32 (F, B, 4, 3), absolute
    displacement: np.ndarray  # float32 (3,)
    properties: tuple[Property, ...]  # the keystones
    version: int
    unknown_bones: tuple[str, ...]  # bones the skeleton lacks, converted as roots


def skeleton_indices(bones: Sequence[str], skeleton: Skeleton) -> list[int]:
    """Each bone's index in ``skeleton`` (matched ignoring case), -1 where it lacks it."""
    return [skeleton.index(name) if name in skeleton else -1 for name in bones]


def convert(bmtr: BmtrData, skeleton: Skeleton, mapping: Sequence[int] | None = None) -> BmtrArrays:
    """``bmtr``'s first :attr:`~BmtrData.n_frames` frames as plain absolute
    transforms, through ``skeleton``'s hierarchy; a bone it lacks is a root.
    ``mapping`` is :func:`skeleton_indices` of the bones, when the caller has it."""
    if mapping is None:
        mapping = skeleton_indices(bmtr.bones, skeleton)
    n = bmtr.n_frames
    transforms = to_matrices(bmtr, skeleton.parent_indices, mapping)[:n]
    return BmtrArrays(
        bones=bmtr.bones,
        times=bmtr.times[:n],
        transforms=np.ascontiguousarray(transforms),
        displacement=bmtr.displacement,
        properties=tuple(Property(k.phase, k.name, k.value) for k in bmtr.keystones),
        version=bmtr.version,
        unknown_bones=tuple(name for name, s in zip(bmtr.bones, mapping) if s < 0),
    )


def bmtr_to_arrays(data: bytes, skeleton: Skeleton) -> BmtrArrays:
    """Decode a BMTR file strictly and convert it through ``skeleton``'s
    hierarchy (bones matched ignoring case)."""
    return convert(decode_bmtr(data), skeleton)
