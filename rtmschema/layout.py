"""Numpy structured dtypes derived from the construct grammar, and data paths.

The fixed-size part of a plain file (header, bone names, frames) is decoded and
encoded through these dtypes, so bulk work runs at memory speed. They are made
by walking :mod:`rtmschema.grammar`, never written out by hand: the grammar is
the one statement of the layout.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import numpy as np
from construct import (
    Array,
    Bytes,
    Const,
    Construct,
    Container,
    FormatField,
    Renamed,
    Select,
    SizeofError,
    Struct,
)

from . import grammar
from .errors import PathPart

# struct-module format letters -> numpy kind and size (numpy's own letters
# differ for 'L', which is 8 bytes on 64-bit Linux).
_FORMATS = {
    "b": "i1", "B": "u1", "h": "i2", "H": "u2", "i": "i4", "I": "u4",
    "l": "i4", "L": "u4", "q": "i8", "Q": "u8", "e": "f2", "f": "f4", "d": "f8",
}

# Grammar field name -> data-path segment(s) used in errors and diagnostics.
PATH_NAMES: dict[str, tuple[str, ...]] = {
    "Signature": ("header", "Signature"),
    "Vertex": ("displacement",),
    "nFrames": ("header", "nFrames"),
    "nBones": ("header", "nBones"),
    "BoneNames": ("bones",),
    "Frames": ("frames",),
    "FrameTime": ("time",),
    "Components": ("components",),
    "BoneName": ("name",),
    "Transform": ("transform",),
    "Mdat": (),
    "Reserved": ("mdat", "Reserved"),
    "nProperties": ("mdat", "nProperties"),
    "Properties": ("properties",),
    "Phase": ("phase",),
    "Name": ("name",),
    "Value": ("value",),
}

# The same for the binarised format. The keys are grammar field names, or a
# grammar field itself where one name means two things (a keystone's Type is
# not the file's); a field without segments belongs to its parent's path.
BMTR_PATH_NAMES: dict[Any, tuple[str, ...]] = {
    "Type": ("header", "Signature"),
    "Version": ("header", "Version"),
    "Always1": ("header", "Always1"),
    "Displacement": ("displacement",),
    "x": (), "y": (), "z": (),  # the displacement is one field, as in plain files
    "nFrames": ("header", "nFrames"),
    "Generally0": ("header", "Generally0"),
    "nBones": ("header", "nBones"),
    "NoOfBones": ("header", "NoOfBones"),
    "BoneNames": ("bones",),
    "Keystones": (),
    "Zero": ("header", "Zero"),
    "nFrameProperties": ("header", "nKeystones"),
    "FrameProperties": ("keystones",),
    grammar.BmtrKeystone.Type: ("type",),
    "Name": ("name",),
    "Phase": ("phase",),
    "Value": ("value",),
    "FrameTimes": ("times",),
    "Frames": ("frames",),
    "nElements": ("nElements",),
    "Compressed": ("compressed",),
    "Data": ("data",),
}  # fmt: skip

# Data paths stop at these fields: nobody needs `transform.Triplet[2].y`.
_LEAVES = frozenset({"Vertex", "Transform", "BoneName", "Signature"})


def unwrap(con: Construct) -> Construct:
    """The construct under its names and docs (``"x" / T * "doc"`` nests Renamed)."""
    while isinstance(con, Renamed):
        con = con.subcon
    return con


def dtype_of(con: Construct, ctx: Any = None) -> np.dtype:
    """The numpy dtype of a fixed-size construct; counts are read from ``ctx``."""
    con = unwrap(con)
    if isinstance(con, Const):
        return dtype_of(con.subcon, ctx)
    if isinstance(con, Struct):
        child = Container(_=ctx)
        return np.dtype([(sc.name, dtype_of(sc, child)) for sc in con.subcons if sc.name])
    if isinstance(con, Array):
        count = con.count(ctx) if callable(con.count) else con.count
        return np.dtype((dtype_of(con.subcon, ctx), (int(count),)))
    if isinstance(con, FormatField):
        return np.dtype(con.fmtstr[0] + _FORMATS[con.fmtstr[1]])
    if isinstance(con, Bytes):
        return np.dtype((np.uint8, (int(con.length),)))
    raise TypeError(f"no numpy dtype for {con!r}")


def _static_header(struct: Struct) -> list[Renamed]:
    """The named fields of ``struct`` after the optional block, up to the first
    one whose size depends on a count."""
    fields = []
    for sc in struct.subcons:
        if isinstance(unwrap(sc), Select):  # the optional MDAT block: read by the walker
            continue
        try:
            sc.sizeof()
        except SizeofError:
            break
        fields.append(sc)
    return fields


_HEADER_FIELDS = _static_header(grammar.RtmFile)
_COUNTED = {sc.name: sc for sc in grammar.RtmFile.subcons if sc.name}

#: Signature, Vertex, nFrames, nBones: what must be read to know the rest.
HEADER = np.dtype([(sc.name, dtype_of(sc)) for sc in _HEADER_FIELDS])


@lru_cache(maxsize=64)
def names_dtype(n_bones: int) -> np.dtype:
    return dtype_of(_COUNTED["BoneNames"], Container(nBones=n_bones))


@lru_cache(maxsize=64)
def frame_dtype(n_bones: int) -> np.dtype:
    """One ``RtmFrame`` of ``n_bones`` components."""
    return dtype_of(grammar.RtmFrame, Container(nBones=n_bones))


COMPONENT = dtype_of(grammar.RtmComponent)


def frame_size(n_bones: int) -> int:
    """Bytes of one frame, for any count a header may claim (numpy dtypes
    cannot describe more than 2**31 bytes, so this is arithmetic)."""
    return frame_dtype(0).itemsize + n_bones * COMPONENT.itemsize


def data_path(dtype: np.dtype, rel: int, prefix: Sequence[PathPart] = ()) -> list[PathPart]:
    """The data path of the field holding byte ``rel`` of a value of ``dtype``."""
    parts = list(prefix)
    while True:
        if dtype.subdtype is not None:  # an array: pick the element
            base, shape = dtype.subdtype
            if base.names is None and dtype.base == np.uint8:
                return parts  # a byte field (a name): a leaf
            index, rel = divmod(rel, base.itemsize)
            parts.append(int(index))
            dtype = base
            continue
        if dtype.names is None:
            return parts
        for name in dtype.names:
            sub, start = dtype.fields[name][:2]
            if start <= rel < start + sub.itemsize:
                parts.extend(PATH_NAMES.get(name, (name,)))
                if name in _LEAVES:
                    return parts
                dtype, rel = sub, rel - start
                break
        else:
            raise ValueError(f"offset {rel} is outside {dtype}")


def field_offset(dtype: np.dtype, parts: Sequence[PathPart]) -> int:
    """Inverse of :func:`data_path`: the byte offset of a data path in ``dtype``."""
    offset, i = 0, 0
    while i < len(parts):
        part = parts[i]
        if isinstance(part, int):
            if dtype.subdtype is None or not 0 <= part < dtype.shape[0]:
                raise KeyError(f"index {part} is outside {dtype}")
            base = dtype.subdtype[0]
            offset += part * base.itemsize
            dtype, i = base, i + 1
            continue
        for name in dtype.names or ():
            segs = PATH_NAMES.get(name, (name,))
            if tuple(parts[i:i + len(segs)]) == segs:
                sub, start = dtype.fields[name][:2]
                offset += start
                dtype, i = sub, i + len(segs)
                break
        else:
            raise KeyError(f"no field {part!r} in {dtype}")
    return offset
