"""bytes <-> Animation for plain RTM files (``RTM_0101``, optionally after ``RTM_MDAT``).

Binarised files (``BMTR``, told by their first 4 bytes) are read by
:mod:`rtmschema.bmtr.codec` into the same model; :func:`dumps` writes plain RTM,
or BMTR through :mod:`rtmschema.bmtr.writer` when asked (``format="BMTR"``).

Decoding reads the header with the grammar-derived dtypes, checks every count
against the data's size before anything is allocated, then views the frames
through one structured dtype: no per-value Python work.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from . import grammar, layout, namefields
from .animation import Animation, Preserved, Property
from .animation import frozen, paused_gc, properties as make_properties
from .errors import (
    DecodeError,
    PathPart,
    SignatureError,
    TrailingBytesError,
    TruncatedError,
    render_path,
)
from .decoded import Decoded
from .fileio import Source, Target, as_bytes, read_source, write_target
from .limits import Limits, checked_limits
from .walk import Spans, Walk

if TYPE_CHECKING:
    from .bmtr.codec import SkeletonSpec

NAME = grammar.NAME_SIZE
SIGNATURES = (grammar.SIGNATURE, grammar.MDAT_SIGNATURE)


def _floats(triplets: np.ndarray) -> np.ndarray:
    """(..., 3) float32 view of structured ``XYZTriplet``s: a view of their bytes
    (numpy's ``structured_to_unstructured`` does the same at ten times the cost)."""
    return triplets.view(triplets.dtype[0]).reshape(*triplets.shape, len(triplets.dtype.names))


def _matrices(components: np.ndarray) -> np.ndarray:
    """The (F, B, 4, 3) float32 view of the matrices inside structured components."""
    return _floats(components["Transform"]["Triplet"])


def _records(matrices: np.ndarray) -> np.ndarray:
    """(F, B, 4, 3) matrices as (F, B, 1) opaque 48-byte items: numpy then
    copies one block per matrix instead of twelve floats."""
    f, b = matrices.shape[:2]
    return matrices.reshape(f, b, 12).view(f"V{12 * matrices.itemsize}")


def _truncated(data: bytes, dtype: np.dtype, start: int, prefix: list[PathPart],
               context: str) -> TruncatedError:
    """The fault for data that ends inside a value of ``dtype`` laid at ``start``."""
    n = len(data)
    parts = layout.data_path(dtype, n - start, prefix)
    field_at = start + layout.field_offset(dtype, parts[len(prefix):])
    return TruncatedError(
        f"the data ends {n - field_at} bytes into {render_path(parts)} (which starts at "
        f"0x{field_at:X}); {context}",
        offset=n, parts=parts,
    )


def _signature_error(data: bytes, at: int) -> DecodeError:
    head = data[at:at + 8]
    if len(head) < 8 and any(sig.startswith(head) for sig in SIGNATURES):
        return TruncatedError(f"expected 8 bytes, the data ends after {len(head)}",
                              offset=len(data), parts=("header", "Signature"))
    return SignatureError(
        f"expected {grammar.SIGNATURE!r} or {grammar.MDAT_SIGNATURE!r}, found {head!r}",
        offset=at, parts=("header", "Signature"))


def _empty() -> Animation:
    """What a file holds when its fault comes before the first bone name."""
    return Animation((), np.zeros(0, np.float32), np.zeros((0, 0, 4, 3), np.float32))


def _is_bmtr(data: bytes) -> bool:
    return data[:len(grammar.BMTR_SIGNATURE)] == grammar.BMTR_SIGNATURE


@paused_gc()
def decode(data: bytes | bytearray | memoryview, skeleton: SkeletonSpec = None, *,
           limits: Limits | None = None) -> Decoded:
    """Decode as much as the bytes allow; never raises on bad data.

    ``skeleton`` (a :class:`~rtmschema.Skeleton`, a builtin name or a
    ``model.cfg[:Class]`` spec; default ``OFP2_ManSkeleton``) converts BMTR
    files to absolute matrices; plain files do not need it. ``limits``
    (default :data:`rtmschema.limits.DEFAULT`) bounds the memory a BMTR file's
    declared counts may take: beyond it ``error`` is a
    :class:`~rtmschema.errors.LimitError` (a plain file takes a fixed multiple
    of its size, see the README).
    """
    data, limits = as_bytes(data), checked_limits(limits)
    if _is_bmtr(data):
        from .bmtr import codec as bmtr_codec

        return bmtr_codec.decode(data, skeleton, limits=limits)
    walk = Walk(data)
    properties: tuple[Property, ...] = ()
    mdat: bytes | None = None
    start = 0
    if data.startswith(grammar.MDAT_SIGNATURE):
        try:
            tree, start = walk.read(grammar.RtmMdat, 0)
        except DecodeError as exc:
            return Decoded(_empty(), exc, len(data), 0, Spans(walk))
        cols = tree.Properties.columns
        properties = make_properties(cols["Phase"], cols["Name"], cols["Value"])
        mdat = data[:start]
    if data[start:start + 8] != grammar.SIGNATURE:
        return Decoded(_empty(), _signature_error(data, start), len(data), start, Spans(walk))
    head_end = start + layout.HEADER.itemsize
    if len(data) < head_end:
        err = _truncated(data, layout.HEADER, start, [], "the header is 28 bytes")
        return Decoded(_empty(), err, len(data), start, Spans(walk))

    header = np.frombuffer(data, layout.HEADER, count=1, offset=start)[0]
    n_frames, n_bones = int(header["nFrames"]), int(header["nBones"])
    frame_size = layout.frame_size(n_bones)
    frames_at = head_end + NAME * n_bones
    size = frames_at + n_frames * frame_size
    claim = (f"the header says {n_frames} frames of {n_bones} bones, which take "
             f"{size} bytes; the data has {len(data)}")
    error: DecodeError | None = None
    have_bones, have_frames = n_bones, n_frames
    # A fault is located in a dtype only as long as the bytes that exist: a
    # header may claim more than numpy can describe.
    if len(data) < frames_at:
        have_bones, have_frames = (len(data) - head_end) // NAME, 0
        error = _truncated(data, layout.names_dtype(have_bones + 1), head_end, ["bones"], claim)
    elif len(data) < size:
        have_frames = (len(data) - frames_at) // frame_size
        frame_at = frames_at + have_frames * frame_size
        reach = min(n_bones, (len(data) - frame_at) // layout.COMPONENT.itemsize + 1)
        error = _truncated(data, layout.frame_dtype(reach), frame_at, ["frames", have_frames], claim)
    elif len(data) > size:
        extra = len(data) - size
        whole, rest = divmod(extra, frame_size)
        if rest == 0 and whole:
            detail = f"the header says {n_frames} frames, the file holds {n_frames + whole}"
        else:
            detail = f"{whole} whole frames and {rest} bytes" if whole else "not a whole frame"
        error = TrailingBytesError(f"{extra} bytes after the last declared frame ({detail})",
                                   offset=size, parts=("frames", n_frames))

    names = np.frombuffer(data, np.uint8, count=NAME * have_bones, offset=head_end)
    names = names.reshape(have_bones, NAME)
    if have_bones < n_bones:  # no frame can be read without all of the names
        frames = np.zeros(0, layout.frame_dtype(have_bones))
    else:
        frames = np.frombuffer(data, layout.frame_dtype(n_bones), count=have_frames,
                               offset=frames_at)
    components = frames["Components"]
    times = np.ascontiguousarray(frames["FrameTime"])
    transforms = np.empty((have_frames, have_bones, 4, 3), np.float32)
    _records(transforms)[...] = _records(_matrices(components))
    displacement = _floats(header["Vertex"][None])[0].copy()
    times, transforms, displacement = map(frozen, (times, transforms, displacement))
    animation = Animation(
        bones=namefields.texts(names),
        times=times,
        transforms=transforms,
        displacement=displacement,
        properties=properties,
        preserved=Preserved(names, frames, mdat, properties),
    )
    return Decoded(animation, error, len(data), start, Spans(walk))


@paused_gc()
def loads(data: bytes | bytearray | memoryview, skeleton: SkeletonSpec = None, *,
          limits: Limits | None = None) -> Animation:
    """Decode a whole RTM file, plain or BMTR (``skeleton`` and ``limits`` as
    for :func:`decode`); raises :class:`~rtmschema.DecodeError` on any fault."""
    data, limits = as_bytes(data), checked_limits(limits)
    if _is_bmtr(data):
        from .bmtr import codec as bmtr_codec

        return bmtr_codec.loads(data, skeleton, limits=limits)
    decoded = decode(data)
    if decoded.error is not None:
        raise decoded.error
    return decoded.animation


def load(source: Source, skeleton: SkeletonSpec = None, *, limits: Limits | None = None) -> Animation:
    """:func:`loads` of a path or a binary file object; one larger than
    ``limits.file_bytes`` raises :class:`~rtmschema.fileio.FileTooLargeError`
    before it is read."""
    limits = checked_limits(limits)
    return loads(read_source(source, limits.file_bytes), skeleton, limits=limits)


def _kept(anim: Animation, frame: np.dtype) -> Preserved | None:
    """The source's raw fields, while the header names still spell ``bones``
    and the shapes fit; their name fields are then written again."""
    kept = anim.preserved
    if (kept is not None and kept.frames.dtype == frame and len(kept.frames) == anim.n_frames
            and namefields.texts(kept.names) == anim.bones):
        return kept
    return None


def mdat_block(properties: Sequence[Property], reserved: int = 0) -> bytes:
    """The ``RTM_MDAT`` block of ``properties``, built by the grammar."""
    return grammar.RtmMdat.build(dict(
        Reserved=reserved,
        nProperties=len(properties),
        Properties=[dict(Phase=p.phase, Name=p.name, Value=p.value) for p in properties],
    ))


def _mdat_block(anim: Animation) -> bytes:
    kept = anim.preserved
    if kept is not None and kept.mdat is not None and anim.properties is kept.mdat_properties:
        return kept.mdat
    return mdat_block(anim.properties) if anim.properties else b""


def _encode_plain(anim: Animation, out: np.ndarray) -> None:
    """Write the RTM_0101 part of ``anim`` into ``out`` (uint8, exactly its size)."""
    n_frames, n_bones = anim.n_frames, anim.n_bones
    frame = layout.frame_dtype(n_bones)
    names_at = layout.HEADER.itemsize
    frames_at = names_at + NAME * n_bones

    header = out[:names_at].view(layout.HEADER)
    header["Signature"] = np.frombuffer(grammar.SIGNATURE, np.uint8)
    header["nFrames"], header["nBones"] = n_frames, n_bones
    _floats(header["Vertex"])[...] = anim.displacement

    frames = out[frames_at:].view(frame)
    kept = _kept(anim, frame)
    if kept is not None:
        # One block copy brings the raw name fields; times and matrices follow.
        out[names_at:frames_at] = kept.names.reshape(-1)
        out[frames_at:] = kept.frames.view(np.uint8)  # as bytes: a structured copy goes field by field
    else:
        names = namefields.fields_of(anim.bones)
        out[names_at:frames_at] = names.reshape(-1)
        frames["Components"]["BoneName"] = names
    frames["FrameTime"] = anim.times
    _records(_matrices(frames["Components"]))[...] = _records(anim.transforms)


def _rtm_size(anim: Animation) -> int:
    """Bytes of the RTM_0101 part of ``anim`` as a plain file."""
    return layout.HEADER.itemsize + NAME * anim.n_bones + anim.n_frames * layout.frame_size(anim.n_bones)


def plain_size(anim: Animation) -> int:
    """Bytes of ``anim`` as a plain file."""
    return len(_mdat_block(anim)) + _rtm_size(anim)


#: What :func:`dumps` writes: the plain format, and the binarised one.
FORMATS = (grammar.SIGNATURE.decode(), grammar.BMTR_SIGNATURE.decode())


def dumps(anim: Animation, format: str = FORMATS[0], version: int | None = None,
          skeleton: SkeletonSpec = None, *, orthonormalize: bool = False) -> bytes:
    """Encode an animation: a plain RTM file (``format="RTM_0101"``, the
    default), or a binarised one (``format="BMTR"``, ``version`` 3, 4 or 5:
    default the animation's own BMTR version, else 5) through ``skeleton``
    (as for :func:`decode`; for a decoded BMTR animation, default the one it
    was converted through). A matrix that is no rotation is refused with an
    :class:`~rtmschema.errors.EncodeError` naming frame and bone, or with
    ``orthonormalize`` written as its nearest rotation (see
    :func:`rtmschema.bmtr.writer.binarise`). ``dumps(anim, anim.format,
    anim.version)`` keeps a file in its format."""
    if not isinstance(anim, Animation):
        raise TypeError(f"expected an Animation, got {type(anim).__name__}")
    if format not in FORMATS:
        raise ValueError(f"format {format!r} is not one of {', '.join(FORMATS)}")
    if format == grammar.BMTR_SIGNATURE.decode():
        from .bmtr.writer import binarise

        if version is None:
            version = anim.version if anim.format == format and anim.version is not None else 5
        return binarise(anim, version, skeleton, orthonormalize=orthonormalize)
    if version is not None:
        raise ValueError(f"the plain format {format} has no version (got {version!r})")
    mdat = _mdat_block(anim)
    size = _rtm_size(anim)
    # numpy writes straight into the BytesIO's own buffer, which getvalue()
    # then hands over without a copy (CPython, while no view is left): one
    # buffer of the file's size instead of two, which on files of a few MB
    # costs more in page faults than the encoding itself.
    out = io.BytesIO()
    out.write(mdat)
    out.seek(len(mdat) + size - 1)
    out.write(b"\0")
    view = out.getbuffer()
    _encode_plain(anim, np.frombuffer(view, np.uint8, offset=len(mdat)))
    del view  # not release(): should a view survive, getvalue() copies instead of failing
    return out.getvalue()


def dump(anim: Animation, target: Target, format: str = FORMATS[0], version: int | None = None,
         skeleton: SkeletonSpec = None, *, orthonormalize: bool = False) -> None:
    """:func:`dumps` to a path (written atomically) or a binary file object."""
    write_target(target, dumps(anim, format, version, skeleton, orthonormalize=orthonormalize))
