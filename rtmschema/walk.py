"""Read a variable-length construct struct with every field's offset and path.

construct's own parse stops at the first problem and reports it as a string;
the checker needs the offset and data path of the fault, the offsets of every
field it read, and to never loop or allocate more than the bytes allow. This
walker interprets the grammar's structs itself, field by field, for the
variable-length parts (the ``RTM_MDAT`` block, the BMTR header, bone names and
keystones); the fixed-size bulk goes through numpy (:mod:`rtmschema.layout`),
and what the grammar cannot say alone (the BMTR arrays, possibly LZO1X) through
a hook the caller gives.

With ``counts``, every counted array is checked against the bytes left as
soon as its count is read: the count times the fewest bytes an element takes
(:meth:`Walk.least`). A count the bytes cannot hold is reported at the count's
own field, before anything of its size is read. An array of
NUL-terminated strings is read in bulk (one search, one decode), so that a
file of many short names costs no Python work per name.
"""

from __future__ import annotations

import struct
from functools import cache
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from construct import (
    Array,
    Bytes,
    Const,
    Construct,
    Container,
    FormatField,
    IfThenElse,
    NullTerminated,
    Pass,
    Prefixed,
    Renamed,
    StringEncoded,
    Struct,
    Terminated,
    Validator,
    evaluate,
)

from .errors import CorruptError, DecodeError, PathPart, SignatureError, TruncatedError, render_path
from .layout import PATH_NAMES, unwrap

Parts = tuple[PathPart, ...]
#: Reads one value of the construct it is registered for: (walk, offset, parts, ctx) -> (value, end).
Hook = Callable[["Walk", int, Parts, Any], tuple[Any, int]]
#: Called before a counted array is read: (walk, array's parts, count, its count
#: field's parts, the struct's context); may raise a DecodeError to refuse it.
CountCheck = Callable[["Walk", Parts, int, Parts, Any], None]


class _Keys:
    """Stands in for a context and records the names an expression looks up."""

    def __init__(self) -> None:
        self.keys: list[str] = []

    def __getitem__(self, key: str) -> _Keys:
        self.keys.append(key)
        return self

    __getattr__ = __getitem__


def count_field(count: Any) -> str | None:
    """The sibling field an array's count names (``this.nBones`` -> ``"nBones"``), if one."""
    if not callable(count):
        return None
    keys = _Keys()
    try:
        count(keys)
    except Exception:  # an expression more than a plain field
        return None
    return keys.keys[0] if len(keys.keys) == 1 else None


def _find(data: bytes | memoryview, byte: int, start: int, count: int) -> np.ndarray:
    """Offsets of the first ``count`` occurrences of ``byte`` from ``start``
    (fewer if the data ends first), found in chunks that double, so that
    neither a long tail nor many hits costs more than the hits themselves."""
    view = np.frombuffer(data, np.uint8)
    found: list[np.ndarray] = []
    step, need = 1 << 16, count
    while need and start < len(view):
        hits = np.flatnonzero(view[start:start + step] == byte)[:need] + start
        found.append(hits)
        need -= len(hits)
        start += step
        step *= 2
    return np.concatenate(found) if found else np.zeros(0, np.intp)


@cache
def _counted(struct: Struct) -> dict[str, list[Renamed]]:
    """The arrays of ``struct`` by the sibling field that counts them."""
    out: dict[str, list[Renamed]] = {}
    for sc in struct.subcons:
        con = unwrap(sc)
        name = count_field(con.count) if isinstance(con, Array) else None
        if name is not None:
            out.setdefault(name, []).append(sc)
    return out


def _cstring(con: Construct) -> StringEncoded | None:
    """``con`` if it is a NUL-terminated string (construct's ``CString``)."""
    con = unwrap(con)
    if isinstance(con, StringEncoded) and isinstance(unwrap(con.subcon), NullTerminated):
        return con
    return None


class Walk:
    """One pass over ``data``.

    ``offsets`` and ``ends`` map each data path read to where it starts and
    ends (a field the data ends inside has an offset and no end); the elements
    of a bulk-read string array are in ``elements`` (their starts and sizes,
    as arrays) rather than one entry each. ``names`` maps grammar field names
    (or, where one name means two things, the grammar's field object) to
    data-path segments; ``hooks`` read the constructs they are registered for;
    ``check_count`` may refuse a counted array before it is read; with
    ``counts`` every count is first checked against the bytes left (else a
    lying count ends where the data does: each element takes a byte). At a
    ``Terminated`` the bytes left over are counted in ``trailing``.
    """

    def __init__(self, data: bytes | memoryview, names: Mapping[Any, tuple[str, ...]] = PATH_NAMES,
                 hooks: Mapping[Construct, Hook] | None = None,
                 check_count: CountCheck | None = None, counts: bool = False) -> None:
        self.data = data
        self.counts = counts
        self.names = names
        self.hooks = hooks or {}
        self.check_count = check_count
        self.offsets: dict[Parts, int] = {}
        self.ends: dict[Parts, int] = {}
        self.elements: dict[Parts, tuple[np.ndarray, np.ndarray]] = {}
        self.trailing = 0  # bytes after a Terminated
        self._plans: dict[int, list[tuple[Any, ...]]] = {}

    def take(self, size: int, offset: int, parts: Parts) -> bytes:
        end = offset + size
        if end > len(self.data):
            have = len(self.data) - offset
            raise TruncatedError(
                f"expected {size} byte{'s' * (size != 1)}, the data ends after {max(have, 0)}",
                offset=len(self.data),
                parts=parts,
            )
        return bytes(self.data[offset:end])

    def segments(self, sc: Construct) -> tuple[str, ...]:
        segs = self.names.get(sc)
        return self.names.get(sc.name, (sc.name,)) if segs is None else segs

    def offset_of(self, parts: Parts) -> int:
        """Where the field at ``parts`` starts; KeyError if it was not reached."""
        if parts in self.offsets:
            return self.offsets[parts]
        starts = self.elements.get(parts[:-1], (None,))[0]
        if starts is not None and isinstance(parts[-1], int) and 0 <= parts[-1] < len(starts):
            return int(starts[parts[-1]])
        raise KeyError(render_path(parts))

    def span_of(self, parts: Parts) -> tuple[int, int]:
        """Offset and length of the field at ``parts``, the length cut to the
        end of the data (the part of a truncated field that is there)."""
        start = self.offset_of(parts)
        end = self.ends.get(parts)
        if end is None and parts[:-1] in self.elements and isinstance(parts[-1], int):
            end = start + int(self.elements[parts[:-1]][1][parts[-1]])
        return start, min(len(self.data) if end is None else end, len(self.data)) - start

    def least(self, con: Construct, ctx: Any = None) -> int:
        """The fewest bytes ``con`` can take (in ``ctx``, for its conditions)."""
        con = unwrap(con)
        if isinstance(con, Struct):
            child = Container(_=ctx)
            return sum(self.least(sc, child) for sc in con.subcons)
        if isinstance(con, Array):
            return con.count * self.least(con.subcon, ctx) if isinstance(con.count, int) else 0
        if isinstance(con, FormatField):
            return con.length
        if isinstance(con, Bytes):
            return con.length if isinstance(con.length, int) else 0
        if isinstance(con, NullTerminated):
            return len(con.term)
        if isinstance(con, Prefixed):
            return self.least(con.lengthfield, ctx)
        if isinstance(con, IfThenElse):
            try:
                branch = con.thensubcon if evaluate(con.condfunc, ctx) else con.elsesubcon
            except (KeyError, AttributeError):  # its condition reads what is not known yet
                return min(self.least(con.thensubcon, ctx), self.least(con.elsesubcon, ctx))
            return self.least(branch, ctx)
        if isinstance(con, Const | StringEncoded | Validator):
            return self.least(con.subcon, ctx)
        return 0  # Pass, Optional blocks, hooked payloads: possibly nothing

    def read(self, con: Construct, offset: int, parts: Parts = (), ctx: Any = None,
             scope: Parts = ()) -> tuple[Any, int]:
        """Parse ``con`` at ``offset``; returns the value and the offset after it.

        ``scope`` is the data path of the struct ``con`` is a field of (where
        its count field lies). On a fault the :class:`DecodeError`'s
        ``partial`` holds what the enclosing structs and arrays had read.
        """
        con = unwrap(con)
        hook = self.hooks.get(con)
        if hook is not None:
            return hook(self, offset, parts, ctx)
        if isinstance(con, Struct):
            obj = Container(_=ctx)
            try:
                offset = self._struct(con, obj, offset, parts)
            except DecodeError as exc:
                del obj["_"]
                exc.partial = obj
                raise
            del obj["_"]
            return obj, offset
        if isinstance(con, Array):
            return self._array(con, offset, parts, ctx, scope)
        if isinstance(con, IfThenElse):
            branch = con.thensubcon if evaluate(con.condfunc, ctx) else con.elsesubcon
            return self.read(branch, offset, parts, ctx, scope)
        if con is Pass:
            return None, offset
        if isinstance(con, Validator):
            value, end = self.read(con.subcon, offset, parts, ctx)
            if not con._validate(value, ctx, parts):
                allowed = getattr(con, "values", None)
                raise CorruptError(f"unknown value {value}" + (
                    f", expected one of {', '.join(map(str, allowed))}" if allowed else ""),
                    offset=offset, parts=parts)
            return value, end
        if isinstance(con, Const):
            value, end = self.read(con.subcon, offset, parts, ctx)
            if value != con.value:  # the grammar's only constants are signatures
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
        if isinstance(con, NullTerminated):
            end = self.data.find(con.term, offset)
            if end < 0:
                raise TruncatedError("no NUL terminator before the end of the data",
                                     offset=len(self.data), parts=parts)
            return bytes(self.data[offset:end]), end + len(con.term)
        if con is Terminated:  # the data should end here: what is left is the caller's to report
            self.trailing = len(self.data) - offset
            return None, offset
        if isinstance(con, Prefixed):
            size, start = self.read(con.lengthfield, offset, parts, ctx)
            return self.take(size, start, parts), start + size
        raise TypeError(f"the walker cannot read {con!r}")

    def _plan(self, con: Struct) -> list[tuple[Any, ...]]:
        """What reading each field of ``con`` needs, worked out once per walk:
        (field, name, segments, is optional, arrays it counts, its struct format if a
        number, its terminator and encoding if a NUL-terminated string)."""
        plan = self._plans.get(id(con))
        if plan is None:
            plan = []
            for sc in con.subcons:
                inner = unwrap(sc)
                number = isinstance(inner, FormatField) and inner not in self.hooks
                text = _cstring(inner) if inner not in self.hooks else None
                plan.append((sc, sc.name, self.segments(sc) if sc.name else (),
                             isinstance(inner, IfThenElse),
                             tuple(_counted(con).get(sc.name, ())) if self.counts else (),
                             struct.Struct(inner.fmtstr) if number else None,
                             None if text is None else (unwrap(text.subcon).term, text.encoding)))
            self._plans[id(con)] = plan
        return plan

    def _struct(self, con: Struct, obj: Container, offset: int, parts: Parts) -> int:
        """Read ``con``'s fields into ``obj``; a field's partial value is kept on a fault."""
        data = self.data
        for sc, name, segs, optional, counted, number, text in self._plan(con):
            sub = parts + segs
            if segs:  # a field without segments is part of its parent's
                self.offsets[sub] = offset
            # numbers and NUL-terminated strings that are all there: inline (the common case)
            if number is not None and offset + number.size <= len(data):
                value, end = number.unpack_from(data, offset)[0], offset + number.size
            elif text is not None and (nul := data.find(text[0], offset)) >= 0:
                value, end = bytes(data[offset:nul]).decode(text[1]), nul + len(text[0])
            else:
                try:
                    value, end = self.read(sc, offset, sub, obj, parts)
                except DecodeError as exc:
                    if name and exc.partial is not None:
                        obj[name] = exc.partial
                    raise
            if name:
                obj[name] = value
            if not segs:
                pass
            elif value is None and optional:
                del self.offsets[sub]  # an optional field that is not there
            else:
                self.ends[sub] = end
            for array in counted:
                # a count the bytes left cannot hold fails at once, at the count
                need, left = value * self.least(unwrap(array).subcon, obj), len(data) - end
                if need > left:
                    raise TruncatedError(
                        f"declares {value} elements of {render_path(parts + self.segments(array))},"
                        f" needing at least {need} bytes; {left} left", offset=offset, parts=sub)
            offset = end
        return offset

    def _array(self, con: Array, offset: int, parts: Parts, ctx: Any, scope: Parts) -> tuple[list, int]:
        count = con.count(ctx) if callable(con.count) else con.count
        name = count_field(con.count)
        at = scope + self.names.get(name, (name,)) if name else parts  # where the count is
        least = self.least(con.subcon, ctx)
        left = len(self.data) - offset
        if self.counts and name is None and count * least > left:  # a count field: where it is read
            raise TruncatedError(
                f"declares {count} elements of {render_path(parts)}, needing at least "
                f"{count * least} bytes; {left} left",
                offset=self.offsets.get(at, offset), parts=at)
        if self.check_count is not None:
            self.check_count(self, parts, count, at, ctx)
        strings = _cstring(con.subcon)
        if strings is not None:
            return self._strings(strings, count, offset, parts)
        items: list[Any] = []
        sub = unwrap(con.subcon)
        hook = self.hooks.get(sub)
        if hook is not None:  # hooked elements keep their own places: only a fault's is noted
            start = offset
            try:
                for i in range(count):
                    start = offset
                    value, offset = hook(self, offset, parts + (i,), ctx)
                    items.append(value)
            except DecodeError as exc:
                self.offsets[parts + (len(items),)] = start
                if items:
                    self.ends[parts + (len(items) - 1,)] = start
                exc.partial = items
                raise
            return items, offset
        try:
            for i in range(count):
                at = parts + (i,)
                self.offsets[at] = offset
                value, offset = self.read(sub, offset, at, ctx)
                self.ends[at] = offset
                items.append(value)
        except DecodeError as exc:
            exc.partial = items
            raise
        return items, offset

    def _strings(self, con: StringEncoded, count: int, offset: int, parts: Parts) -> tuple[list[str], int]:
        """``count`` NUL-terminated strings from ``offset``, in bulk."""
        term = unwrap(con.subcon).term  # one byte (NUL), found with numpy
        terms = _find(self.data, term[0], offset, count)
        found = len(terms)  # the strings whose terminator is there
        end = int(terms[-1]) + 1 if found else offset
        block = self.data[offset:end]
        rel = np.concatenate([[0], terms[:-1] + 1 - offset]).astype(np.int64)[:found]
        starts, sizes = offset + rel, terms + 1 - offset - rel
        values = bytes(block[:-len(term)]).decode(con.encoding).split(term.decode()) if found else []
        if found < count:
            starts = np.append(starts, end)
            sizes = np.append(sizes, len(self.data) - end)
            self.elements[parts] = (starts, sizes)
            exc = TruncatedError("no NUL terminator before the end of the data",
                                 offset=len(self.data), parts=parts + (found,))
            exc.partial = values
            raise exc
        self.elements[parts] = (starts, sizes)
        return values, end
