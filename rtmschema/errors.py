"""The exceptions rtmschema raises on bad input."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

PathPart = str | int


def render_path(parts: Sequence[PathPart | None]) -> str:
    """``("frames", 3, "components", 7, "name")`` -> ``frames[3].components[7].name``;
    None stands for any index (``frames[*].time``)."""
    out = ""
    for part in parts:
        if part is None:
            out += "[*]"
        elif isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else part
    return out


class RtmError(ValueError):
    """Base of every error about RTM data."""


class DecodeError(RtmError):
    """Bytes that are not a readable RTM file.

    ``offset`` is where decoding failed (for a truncated file: where the data
    ran out); ``parts`` is the data path as a list (jsonschema style) and
    ``path`` the same rendered, e.g. ``frames[3].components[7].name``.
    ``partial`` is what a :class:`~rtmschema.walk.Walk` had read of the
    enclosing struct or array when it met the fault.
    """

    partial: Any = None

    def __init__(self, message: str, *, offset: int, parts: Sequence[PathPart]) -> None:
        self.offset = offset
        self.parts = tuple(parts)
        self.path = render_path(self.parts)
        self.reason = message
        super().__init__(f"{self.path} at offset {offset} (0x{offset:X}): {message}")


class TruncatedError(DecodeError):
    """The data ends inside a declared field."""


class SignatureError(DecodeError):
    """The file starts with no known signature."""


class TrailingBytesError(DecodeError):
    """Bytes after the last declared frame."""


class CorruptError(DecodeError):
    """Bytes that are there but cannot be decoded: a corrupt compressed stream,
    an unknown version or flag."""


class EncodeError(RtmError):
    """An animation that cannot be written in the format asked for (a matrix that
    is no rotation, a value out of the format's range). ``parts`` is the data path
    of the value (``frames[3].components[7].transform``), ``path`` the same
    rendered; the message names it."""

    def __init__(self, message: str, *, parts: Sequence[PathPart]) -> None:
        self.parts = tuple(parts)
        self.path = render_path(self.parts)
        self.reason = message
        super().__init__(f"{self.path}: {message}")


class LimitError(DecodeError):
    """A file whose declared counts would take more memory than the limit
    (:class:`rtmschema.limits.Limits`) allows; nothing of that size was allocated."""
