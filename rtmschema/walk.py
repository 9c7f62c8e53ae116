"""Read a variable-length construct struct with every field's offset and path.

construct's own parse stops at the first problem and reports it as a string;
the checker needs the offset and data path of the fault, the offsets of every
field it read, and to never loop or allocate more than the bytes allow. This
walker interprets the grammar's structs itself, field by field, for the
variable-length parts (the ``RTM_MDAT`` block); the fixed-size bulk goes
through numpy (:mod:`rtmschema.layout`).
"""

from __future__ import annotations

import struct
from typing import Any

from construct import (
    Array,
    Bytes,
    Const,
    Construct,
    Container,
    FormatField,
    Prefixed,
    StringEncoded,
    Struct,
)

from .errors import PathPart, SignatureError, TruncatedError
from .layout import PATH_NAMES, unwrap


class Walk:
    """One pass over ``data``; ``spans`` maps each data path read to its offset
    and length (for a field the data ends in: the part that is there)."""

    def __init__(self, data: bytes | memoryview) -> None:
        self.data = data
        self.spans: dict[tuple[PathPart, ...], tuple[int, int]] = {}

    def take(self, size: int, offset: int, parts: tuple[PathPart, ...]) -> bytes:
        end = offset + size
        if end > len(self.data):
            have = len(self.data) - offset
            raise TruncatedError(
                f"expected {size} byte{'s' * (size != 1)}, the data ends after {max(have, 0)}",
                offset=len(self.data),
                parts=parts,
            )
        return bytes(self.data[offset:end])

    def field(self, con: Construct, offset: int, parts: tuple[PathPart, ...],
              ctx: Any) -> tuple[Any, int]:
        """:meth:`read` of a named field, recording its span."""
        self.spans[parts] = (offset, max(len(self.data) - offset, 0))  # until it is read whole
        value, end = self.read(con, offset, parts, ctx)
        self.spans[parts] = (offset, end - offset)
        return value, end

    def read(self, con: Construct, offset: int, parts: tuple[PathPart, ...] = (),
             ctx: Any = None) -> tuple[Any, int]:
        """Parse ``con`` at ``offset``; returns the value and the offset after it."""
        con = unwrap(con)
        if isinstance(con, Struct):
            obj = Container(_=ctx)
            for sc in con.subcons:
                if sc.name:
                    sub = parts + PATH_NAMES.get(sc.name, (sc.name,))
                    obj[sc.name], offset = self.field(sc, offset, sub, obj)
                else:
                    _, offset = self.read(sc, offset, parts, obj)
            del obj["_"]
            return obj, offset
        if isinstance(con, Array):
            count = con.count(ctx) if callable(con.count) else con.count
            # Each element consumes at least one byte, so a lying count ends in
            # a TruncatedError after at most len(data) elements.
            items = []
            for i in range(count):
                value, offset = self.field(con.subcon, offset, parts + (i,), ctx)
                items.append(value)
            return items, offset
        if isinstance(con, Const):
            value, end = self.read(con.subcon, offset, parts, ctx)
            if value != con.value:  # the grammar's only constants are signatures
                self.spans[parts] = (offset, end - offset)
                raise SignatureError(f"expected {con.value!r}, found {value!r}",
                                     offset=offset, parts=parts)
            return value, end
        if isinstance(con, FormatField):
            raw = self.take(con.length, offset, parts)
            return struct.unpack(con.fmtstr, raw)[0], offset + con.length
        if isinstance(con, Bytes):
            length = con.length(ctx) if callable(con.length) else con.length
            return self.take(length, offset, parts), offset + length
        if isinstance(con, StringEncoded):
            raw, end = self.read(con.subcon, offset, parts, ctx)
            return raw.decode(con.encoding), end
        if isinstance(con, Prefixed):
            size, start = self.read(con.lengthfield, offset, parts, ctx)
            return self.take(size, start, parts), start + size
        raise TypeError(f"the walker cannot read {con!r}")
