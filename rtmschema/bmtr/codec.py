"""BMTR files through the plain API: :func:`rtmschema.decode` and
:func:`rtmschema.loads` hand binarised files here (by their first 4 bytes).

The result is the same :class:`~rtmschema.Animation` a plain file gives
(``format="BMTR"``, ``version`` 3/4/5, keystones as properties, absolute
matrices through a skeleton's hierarchy), so the plain writer and the
checker's plain rules apply unchanged.

What ``loads`` accepts, and what only :func:`decode` reads (for the checker):

* the two bone counts disagree: accepted, ``NoOfBones`` counts the names;
* a quaternion far from unit length: accepted and converted as stored (as
  other readers do; the plain transform rules then see the skew or scale);
* a bone the skeleton lacks: accepted, converted as a root;
* a frame-time count other than nFrames, or a frame of another bone count:
  ``loads`` raises (which time or which bones go where is a guess);
  ``decode`` keeps the frames before the first such mismatch;
* a bone name over 32 bytes or a keystone text over 255 bytes (more than the
  plain format holds): a :class:`CorruptError` from both; ``decode`` cuts
  them to fit;
* bytes after the last frame: a :class:`TrailingBytesError` from ``loads``,
  ``decode``'s ``error`` (as for plain files);
* anything else (truncation, corrupt LZO1X, an unknown version or flag):
  ``decode``'s ``error``, with what came before it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..animation import ENCODING, Animation, Property
from .reader import (
    TIME_DTYPE,
    TRANSFORM_DTYPE,
    ArraySpan,
    BmtrData,
    convert,
    first_fault,
    read_bmtr,
    skeleton_indices,
)
from ..decoded import Decoded
from ..errors import CorruptError, DecodeError, PathPart, render_path
from ..grammar import NAME_SIZE
from ..skeleton import Skeleton

#: The game's default character skeleton, which binarised files are converted through.
DEFAULT_SKELETON = "OFP2_ManSkeleton"

#: The most bytes an ``RTM_MDAT`` property name or value holds (a u8 length).
_PROPERTY_TEXT = 255

SkeletonSpec = Skeleton | str | None


def resolve_skeleton(skeleton: SkeletonSpec) -> Skeleton:
    """A :class:`Skeleton`, a builtin name or a ``model.cfg[:Class]`` spec; None is the default."""
    return Skeleton.resolve(DEFAULT_SKELETON if skeleton is None else skeleton)


@dataclass(frozen=True, eq=False)
class BmtrSource:
    """What a decoded BMTR file held beyond its animation (``Decoded.bmtr``)."""

    data: BmtrData
    skeleton: Skeleton  # the one the matrices were converted through
    unknown_bones: tuple[int, ...]  # indices of the bones it lacks (converted as roots)

    def offset_of(self, parts: Sequence[PathPart]) -> int:
        return self.data.offset_of(parts)

    def span_of(self, parts: Sequence[PathPart]) -> tuple[int, int]:
        """Byte offset (:meth:`BmtrData.offset_of`'s) and length of a data path;
        a value inside LZO1X data is the whole stream (it has no bytes of its own)."""
        offset = self.data.offset_of(parts)
        return offset, self._length(tuple(parts), offset)

    def _length(self, parts: tuple[PathPart, ...], offset: int) -> int:
        bmtr = self.data
        if parts[:1] == ("times",):
            return _array_length(bmtr.times_span, parts[1:], TIME_DTYPE.itemsize)
        if parts[:1] == ("frames",) and len(parts) > 1:
            frame = int(parts[1])
            if parts[2:3] == ("time",):
                return _array_length(bmtr.times_span, (frame,), TIME_DTYPE.itemsize)
            if frame >= len(bmtr.frame_spans):  # where the frames end: what follows them
                return bmtr.trailing if frame == len(bmtr.frame_spans) else 0
            within = parts[2:]
            if within[:1] == ("components",):
                within = within[1:]
            return _array_length(bmtr.frame_spans[frame], within, TRANSFORM_DTYPE.itemsize)
        if parts[:1] == ("properties",):
            parts = ("keystones", *parts[1:])
        key = render_path(parts)
        if key in bmtr.sizes:
            return bmtr.sizes[key]
        # A record or list (``keystones[1]``, ``bones``): from its first field to its last's end.
        ends = [bmtr.offsets[k] + bmtr.sizes[k] for k in bmtr.sizes
                if k.startswith((key + ".", key + "["))]
        return max(ends, default=offset) - offset


def _array_length(span: ArraySpan | None, within: tuple[PathPart, ...], item: int) -> int:
    """Bytes of what ``within`` names in one compressed array: the whole array
    (``()``), its ``nElements``, ``compressed`` flag or ``data``, or an element
    (an index, then for a transform ``quaternion`` or ``translation``)."""
    if span is None:
        return 0
    if not within:
        return span.data_offset + span.stored_size - span.offset
    if within[0] == "nElements":
        return 4
    if within[0] == "compressed":
        return 1
    if within[0] == "data" or span.compressed:
        return span.stored_size
    if len(within) > 1 and within[1] in _TRANSFORM_FIELDS:
        return TRANSFORM_DTYPE.fields[_TRANSFORM_FIELDS[within[1]]][0].itemsize
    return item


#: Data-path names of a transform record's fields -> their grammar names.
_TRANSFORM_FIELDS = {"quaternion": "Quaternion", "translation": "Translation"}


def _fit(text: str, size: int, parts: tuple[PathPart, ...], bmtr: BmtrData, what: str) -> tuple[str, DecodeError | None]:
    if len(text.encode(ENCODING)) <= size:
        return text, None
    return text[:size], CorruptError(
        f"{what} of {len(text)} bytes; the plain format holds at most {size}",
        offset=bmtr.offset_of(parts), parts=parts,
    )


def _plain_fields(bmtr: BmtrData) -> tuple[tuple[str, ...], tuple[Property, ...], DecodeError | None]:
    """Bone names and properties cut to what plain RTM holds, and the first cut."""
    cuts: list[DecodeError | None] = []
    bones = []
    for b, name in enumerate(bmtr.bones):
        parts: tuple[PathPart, ...] = ("bones", b)
        name, cut = _fit(name, NAME_SIZE, parts, bmtr, "a bone name")
        bones.append(name)
        cuts.append(cut)
    props = []
    for i, k in enumerate(bmtr.keystones):
        texts = []
        for key in ("name", "value"):
            parts = ("keystones", i, key)
            text, cut = _fit(getattr(k, key), _PROPERTY_TEXT, parts, bmtr, f"a keystone {key}")
            texts.append(text)
            cuts.append(cut)
        props.append(Property(k.phase, *texts))
    return tuple(bones), tuple(props), next((c for c in cuts if c is not None), None)


def decode(data: bytes, skeleton: SkeletonSpec = None) -> Decoded:
    """Decode a BMTR file as far as it goes; raises only for a bad ``skeleton``."""
    skel = resolve_skeleton(skeleton)
    bmtr, error = read_bmtr(data)
    mapping = skeleton_indices(bmtr.bones, skel)
    arrays = convert(bmtr, skel, mapping)
    bones, properties, cut = _plain_fields(bmtr)
    if cut is not None and (error is None or cut.offset < error.offset):
        error = cut
    animation = Animation(
        bones,
        arrays.times,
        arrays.transforms,
        arrays.displacement,
        properties,
        format="BMTR",
        version=bmtr.version or None,
    )
    unknown = tuple(b for b, s in enumerate(mapping) if s < 0)
    return Decoded(animation, error, len(data), bmtr=BmtrSource(bmtr, skel, unknown))


def strict_error(decoded: Decoded) -> DecodeError | None:
    """What makes ``loads`` refuse a decoded BMTR file: the first fault by offset."""
    assert decoded.bmtr is not None
    return first_fault(decoded.error, decoded.bmtr.data)


def loads(data: bytes, skeleton: SkeletonSpec = None) -> Animation:
    """A whole BMTR file as an :class:`Animation`; raises on any fault (see above)."""
    decoded = decode(data, skeleton)
    error = strict_error(decoded)
    if error is not None:
        raise error
    return decoded.animation
