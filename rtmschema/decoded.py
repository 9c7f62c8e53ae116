"""What decoding could read, and where each field of it lies in the bytes."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

from . import grammar, layout
from .animation import Animation
from .errors import DecodeError, PathPart

NAME = grammar.NAME_SIZE


class Source(Protocol):
    """Where the fields of a file read by another reader lie (a BMTR file's
    ``rtmschema.bmtr.codec.BmtrSource``), by data path."""

    def offset_of(self, parts: Sequence[PathPart]) -> int: ...

    def span_of(self, parts: Sequence[PathPart]) -> tuple[int, int]: ...


@dataclass(frozen=True)
class Decoded:
    """What :func:`decode` could read, and where.

    ``animation`` holds every complete frame before a fault (its
    ``preserved`` holds the raw name fields); ``error`` is the fault (None for
    a good file). For a BMTR file ``bmtr`` holds the file as stored (and
    data paths are its own: ``times``, ``frames[f].components[b].quaternion``).
    """

    animation: Animation
    error: DecodeError | None
    plain_offset: int = 0  # where RTM_0101 starts (after any MDAT block)
    mdat_offsets: dict[tuple[PathPart, ...], int] = field(default_factory=dict)
    bmtr: Source | None = None
    size: int | None = None  # bytes of the plain file decoded (paths past them are refused)

    def offset_of(self, parts: Sequence[PathPart]) -> int:
        """Byte offset of a data path such as ``("frames", 3, "time")``; a
        :class:`KeyError` for a path that is not in the bytes (no such field, an
        index past the bones, or a field that would start past the data's end);
        a frame cut short by the end of the data is still there."""
        if self.bmtr is not None:
            return self.bmtr.offset_of(parts)
        at = self._plain_offset(tuple(parts))
        if self.size is not None and at >= self.size:
            raise KeyError(f"{parts!r} would start at offset {at}, past the {self.size} bytes of the data")
        return at

    def _plain_offset(self, parts: tuple[PathPart, ...]) -> int:
        if parts in self.mdat_offsets:
            return self.mdat_offsets[parts]
        if parts[:1] == ("bones",):
            base = self.plain_offset + layout.HEADER.itemsize
            return base + layout.field_offset(layout.names_dtype(self.animation.n_bones), parts[1:])
        if parts[:1] == ("frames",):
            if len(parts) < 2 or int(parts[1]) < 0:
                raise KeyError(f"no frame at {parts!r}")
            frame = layout.frame_dtype(self.animation.n_bones)
            base = self.plain_offset + layout.HEADER.itemsize + NAME * self.animation.n_bones
            return base + frame.itemsize * int(parts[1]) + layout.field_offset(frame, parts[2:])
        return self.plain_offset + layout.field_offset(layout.HEADER, parts)
