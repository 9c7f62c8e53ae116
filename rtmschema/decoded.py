"""What decoding could read, and where each field of it lies in the bytes."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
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
    a good file). :meth:`span_of` locates any data path: from the layout's
    dtypes, and for ``RTM_MDAT`` the walker's ``mdat_spans``. For a BMTR file
    ``bmtr`` holds the file as stored (and data paths are its own: ``times``,
    ``frames[f].components[b].quaternion``).
    """

    animation: Animation
    error: DecodeError | None
    size: int  # of the file, in bytes: no span runs past it, no plain field starts there
    plain_offset: int = 0  # where RTM_0101 starts (after any MDAT block)
    # offset and length of each RTM_MDAT field by data path (a walk.Spans, looked up lazily)
    mdat_spans: Mapping[tuple[PathPart, ...], tuple[int, int]] = field(default_factory=dict)
    bmtr: Source | None = None

    def span_of(self, parts: Sequence[PathPart], at: int | None = None) -> tuple[int, int]:
        """Byte offset and length of a data path such as ``("frames", 3, "time")``.

        The length is what the file holds of the field: it never runs past the
        end (0 for a field that starts there). ``at``, for a fault that knows
        its own offset, is a place in the field: the span is then the rest of
        the field from there (nothing when the data ends there). A
        :class:`KeyError` for a path that names no field (no such name, an index
        past the bones, a negative frame).
        """
        if at is not None and at >= self.size:
            return at, 0
        if self.bmtr is not None:
            offset, length = self.bmtr.span_of(parts)
        else:
            offset, length = self._plain_span(tuple(parts))
        end = min(offset + length, self.size)
        if at is None:
            return offset, max(0, end - offset)
        return at, max(0, end - at) if offset <= at else 0

    def offset_of(self, parts: Sequence[PathPart]) -> int:
        """Byte offset of a data path (:meth:`span_of`'s first half); for a plain
        file also a :class:`KeyError` for a field that would start at or past the
        data's end (a frame cut short by the end is still there)."""
        if self.bmtr is not None:
            return self.bmtr.offset_of(parts)
        at = self._plain_span(tuple(parts))[0]
        if at >= self.size:
            raise KeyError(f"{parts!r} would start at offset {at}, past the {self.size} bytes of the data")
        return at

    def _plain_span(self, parts: tuple[PathPart, ...]) -> tuple[int, int]:
        if self.mdat_spans and parts in self.mdat_spans:  # a file without MDAT has none to look up
            return self.mdat_spans[parts]
        head = parts[0] if parts else None
        if head == "bones":
            base = self.plain_offset + layout.HEADER.itemsize
            offset, length = layout.field_span(layout.names_dtype(self.animation.n_bones), parts[1:])
        elif head == "frames":
            if len(parts) < 2 or int(parts[1]) < 0:
                raise KeyError(f"no frame at {parts!r}")
            frame = layout.frame_dtype(self.animation.n_bones)
            base = self.plain_offset + layout.HEADER.itemsize + NAME * self.animation.n_bones
            f = int(parts[1])
            offset, length = layout.field_span(frame, parts[2:])
            offset += frame.itemsize * f
            if len(parts) == 2 and f >= self.animation.n_frames:
                length = self.size  # past the whole frames: what the file holds from there on
        else:
            base = self.plain_offset
            offset, length = layout.field_span(layout.HEADER, parts)
        return base + offset, length
