"""Raw LZO1X streams as BMTR stores them: no header, no stored length.

Decompression is ``lzokay``'s (a maintained Rust port of LZ👌, MIT). Two
gaps of that API are closed here without an LZO decoder of our own:

* It does not report how many input bytes a stream took, and BMTR needs that
  to find the next field. A stream ends with its end-of-stream instruction
  (``0x11``, ``0x00..0x03``, ``0x00``), and decoding a prefix of a stream
  either runs out of input (the prefix is too short), succeeds (it ends at the
  stream's end) or leaves input over (too long). So the end is found by a
  binary search over the places where that instruction could end.
* With an output size larger than the stream's, it returns the output padded
  with zeros; when the output ends in a zero, a second decode into one byte
  less tells a short stream.

The output buffer is exactly the size the caller expects, and the input
looked at is capped (``max_stream_size``), so memory stays bounded by the
declared size, whatever the bytes are.
"""

from __future__ import annotations

from collections.abc import Sequence

import re

import lzokay

from ..errors import CorruptError, DecodeError, PathPart, TruncatedError

#: Most output one input byte can give: a zero length-extension byte adds 255.
MAX_RATIO = 256


def max_stream_size(size: int) -> int:
    """Upper bound of a valid stream's length for ``size`` output bytes.

    Every instruction but a literal run writes at least as many bytes as it
    takes; a literal run takes at most one byte more than it writes plus one
    per 255 of length, and writes at least 3.
    """
    return 2 * size + 64


#: The end-of-stream instruction: an M4 match of length 3 at distance 0
#: (liblzo writes 11 00 00; the low two bits of the distance are ignored).
_END = re.compile(rb"\x11[\x00-\x03]\x00")


def _end_candidates(window: bytes) -> list[int]:
    """Offsets just after each possible end-of-stream instruction, ascending."""
    return [m.end() for m in _END.finditer(window)]


def decompress(data: bytes, start: int, size: int, parts: Sequence[PathPart]) -> tuple[bytes, int]:
    """Decode the stream at ``data[start:]`` into exactly ``size`` bytes.

    Returns the output and the number of input bytes the stream took. Raises
    :class:`TruncatedError` when the data ends inside the stream and
    :class:`CorruptError` for a corrupt stream or one of another output size.
    """
    limit = start + max_stream_size(size)
    # The first possible end is nearly always the end: try it before searching them all.
    first = _END.search(data, start, limit)
    if first is not None:
        stream = data[start : first.end()]
        try:
            out = lzokay.decompress(stream, size)
        except (lzokay.InputOverrunError, lzokay.InputNotConsumedError):
            pass  # the stream goes on past it (or is corrupt): the search below tells
        except lzokay.LzokayError as exc:
            raise _corrupt(exc, start, size, parts) from None
        else:
            if not size or out[-1] == 0:  # zeros at the end may be a short stream's padding
                _check_not_short(stream, start, size, parts)
            return out, len(stream)
    window = data[start:limit]
    ends = _end_candidates(window)
    lo, hi = 0, len(ends)
    while lo < hi:
        mid = (lo + hi) // 2
        end = ends[mid]
        try:
            out = lzokay.decompress(window[:end], size)
        except lzokay.InputOverrunError:
            lo = mid + 1
        except lzokay.InputNotConsumedError:
            hi = mid
        except lzokay.LzokayError as exc:
            raise _corrupt(exc, start, size, parts) from None
        else:
            if not size or out[-1] == 0:
                _check_not_short(window[:end], start, size, parts)
            return out, end
    raise _failure(window, data, start, size, parts)


def _check_not_short(stream: bytes, start: int, size: int, parts: Sequence[PathPart]) -> None:
    if size == 0:
        return
    try:
        lzokay.decompress(stream, size - 1)
    except lzokay.OutputOverrunError:
        return  # it needs all `size` bytes: not short
    raise CorruptError(f"LZO1X stream gives fewer than the {size} bytes declared", offset=start, parts=parts)


def _corrupt(exc: Exception, start: int, size: int, parts: Sequence[PathPart]) -> DecodeError:
    if isinstance(exc, lzokay.OutputOverrunError):
        return CorruptError(f"LZO1X stream gives more than the {size} bytes declared", offset=start, parts=parts)
    return CorruptError(f"corrupt LZO1X stream ({exc})", offset=start, parts=parts)


def _failure(window: bytes, data: bytes, start: int, size: int, parts: Sequence[PathPart]) -> DecodeError:
    """The error to report when no end-of-stream position decodes."""
    try:
        lzokay.decompress(window, size)
    except lzokay.InputOverrunError:
        if start + len(window) >= len(data):
            return TruncatedError("data ends inside the LZO1X stream", offset=len(data), parts=parts)
    except lzokay.LzokayError as exc:
        return _corrupt(exc, start, size, parts)
    return CorruptError(
        f"no LZO1X end of stream within {len(window)} bytes (the most {size} bytes can take)",
        offset=start,
        parts=parts,
    )


def compress(data: bytes) -> bytes:
    """``data`` as a raw LZO1X stream (with its end-of-stream instruction)."""
    return lzokay.compress(data)
