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
* declared counts that would take more memory than ``limits`` allow
  (:class:`rtmschema.limits.Limits`): a :class:`~rtmschema.errors.LimitError`
  from both, before anything of that size is allocated;
* anything else (truncation, corrupt LZO1X, an unknown version or flag):
  ``decode``'s ``error``, with what came before it.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..animation import Animation, Property, frozen, properties
from .reader import BmtrData, convert, first_fault, read_bmtr
from ..decoded import Decoded
from ..errors import CorruptError, DecodeError, PathPart
from ..grammar import NAME_SIZE
from ..layout import BMTR_PATH_NAMES
from ..limits import Limits
from ..skeleton import DEFAULT_SKELETON, Skeleton

#: The most bytes an ``RTM_MDAT`` property name or value holds (a u8 length).
_PROPERTY_TEXT = 255

SkeletonSpec = Skeleton | str | os.PathLike[str] | None


def resolve_skeleton(skeleton: SkeletonSpec) -> Skeleton:
    """A :class:`Skeleton`, a builtin name or a ``model.cfg[:Class]`` spec; None is the default."""
    return Skeleton.resolve(DEFAULT_SKELETON if skeleton is None else skeleton)


@dataclass(frozen=True, eq=False)
class BmtrSource:
    """What a decoded BMTR file held beyond its animation (``Decoded.bmtr``)."""

    data: BmtrData
    skeleton: Skeleton  # the one the matrices were converted through
    unknown_bones: tuple[int, ...]  # indices of the bones it lacks (converted as roots)
    # For a byte-exact re-dump (rtmschema.bmtr.writer, which writes the file's
    # arrays again as stored while what they decode to is unchanged): the
    # animation's matrices and properties as decoded, to tell what changed.
    transforms: np.ndarray | None = None
    properties: tuple[Property, ...] = ()

    def offset_of(self, parts: Sequence[PathPart]) -> int:
        return self.data.offset_of(parts)

    def span_of(self, parts: Sequence[PathPart]) -> tuple[int, int]:
        """Byte offset and length of the field at a data path, the length cut
        to the end of the data (see :meth:`BmtrData.span_of`)."""
        return self.data.span_of(parts)


def _fit(texts: Sequence[str], size: int, path: tuple[PathPart, ...], bmtr: BmtrData,
         what: str, lengths: np.ndarray | None = None) -> tuple[Sequence[str], DecodeError | None]:
    """``texts`` cut to ``size`` bytes, and the first cut (at ``path``, its
    ``None`` the text's index); in bulk: only the long ones cost Python work."""
    if lengths is None:  # latin-1: a byte per character
        lengths = np.fromiter(map(len, texts), np.intp, len(texts))
    long = np.flatnonzero(lengths > size)
    if not len(long):
        return texts, None
    out = list(texts)
    for i in long:
        out[i] = out[i][:size]
    first = int(long[0])
    parts = tuple(first if p is None else p for p in path)
    return out, CorruptError(
        f"{what} of {lengths[first]} bytes; the plain format holds at most {size}",
        offset=bmtr.offset_of(parts), parts=parts,
    )


def _plain_fields(bmtr: BmtrData) -> tuple[tuple[str, ...], tuple[Property, ...], DecodeError | None]:
    """Bone names and properties cut to what plain RTM holds, and the first cut."""
    read = bmtr.walk.elements.get(BMTR_PATH_NAMES["BoneNames"])  # the names' sizes, with their NULs
    lengths = None if read is None else read[1][:len(bmtr.bones)] - 1
    bones, cut = _fit(bmtr.bones, NAME_SIZE, ("bones", None), bmtr, "a bone name", lengths)
    cuts = [cut]
    records = bmtr.keystone_records
    props: tuple[Property, ...] = ()
    if records:
        texts = {}
        for key, name in (("name", "Name"), ("value", "Value")):
            texts[key], cut = _fit(records.columns[name], _PROPERTY_TEXT, ("keystones", None, key), bmtr,
                                   f"a keystone {key}", records.lengths(name))
            cuts.append(cut)
        props = properties(records.columns["Phase"], texts["name"], texts["value"])
    found = [c for c in cuts if c is not None]
    return tuple(bones), props, min(found, key=lambda c: c.offset, default=None)


def decode(data: bytes, skeleton: SkeletonSpec = None, *, limits: Limits | None = None) -> Decoded:
    """Decode a BMTR file as far as it goes; raises only for a bad ``skeleton``.
    ``limits`` bounds the memory its declared counts may take."""
    skel = resolve_skeleton(skeleton)
    bmtr, error = read_bmtr(data, limits)
    mapping = skel.indices(bmtr.bones)
    transforms = convert(bmtr, skel.parent_indices, mapping)
    bones, properties, cut = _plain_fields(bmtr)
    if cut is not None and (error is None or cut.offset < error.offset):
        error = cut
    # as plain files decode: the source below is compared with them
    times, transforms, displacement = map(frozen, (bmtr.times[:bmtr.n_frames], transforms, bmtr.displacement))
    unknown = tuple(np.flatnonzero(mapping < 0).tolist())
    source = BmtrSource(bmtr, skel, unknown, transforms, properties)
    animation = Animation(
        bones,
        times,
        transforms,
        displacement,
        properties,
        format="BMTR",
        version=bmtr.version or None,
        bmtr=source,
    )
    return Decoded(animation, error, len(data), bmtr=source)


def strict_error(decoded: Decoded) -> DecodeError | None:
    """What makes ``loads`` refuse a decoded BMTR file: the first fault by offset."""
    assert isinstance(decoded.bmtr, BmtrSource)
    return first_fault(decoded.error, decoded.bmtr.data)


def loads(data: bytes, skeleton: SkeletonSpec = None, *, limits: Limits | None = None) -> Animation:
    """A whole BMTR file as an :class:`Animation`; raises on any fault (see above)."""
    decoded = decode(data, skeleton, limits=limits)
    error = strict_error(decoded)
    if error is not None:
        raise error
    return decoded.animation
