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
(:func:`least`). A count the bytes cannot hold is reported at the count's
own field, before anything of its size is read. An array of
NUL-terminated strings is read in bulk (one search, one decode), so that a
file of many short names costs no Python work per name; so is an array of
flat records (numbers and latin-1 strings, e.g. properties and keystones):
numpy works out where a record at each offset would end and follows them
(:meth:`Walk._chain`), reads every field of all of them (:class:`Records`),
and the places of their fields are worked out only when asked for
(:class:`Places`).
"""

from __future__ import annotations

import struct
from functools import cache
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, NamedTuple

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
    GreedyBytes,
    Prefixed,
    Renamed,
    StringEncoded,
    Struct,
    Terminated,
    Validator,
    evaluate,
)

from .errors import CorruptError, DecodeError, PathPart, SignatureError, TruncatedError, render_path
from .layout import PATH_NAMES, dtype_of, unwrap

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


#: Encodings whose every byte is one character: a block of them decodes in one
#: go, and a character's index is its byte's.
_ONE_BYTE = frozenset({"latin-1", "latin1", "iso-8859-1", "iso8859-1"})


class _Flat(NamedTuple):
    """One field of a flat record: its name and data-path segments, and either
    a number's dtype, a NUL-terminated string's terminator, or a length-prefixed
    string's length format."""

    name: str
    segments: tuple[str, ...]
    number: np.dtype | None = None
    term: int | None = None
    prefix: struct.Struct | None = None
    prefix_dtype: np.dtype | None = None


def _flat(con: Construct, walk: Walk) -> tuple[_Flat, ...] | None:
    """``con``'s fields if it is a struct of numbers and one-byte-encoded strings
    (NUL-terminated, or after a u8 giving their length) that no hook reads."""
    con = unwrap(con)
    if not isinstance(con, Struct) or con in walk.hooks:
        return None
    fields = []
    for sc in con.subcons:
        inner = unwrap(sc)
        if inner in walk.hooks or not sc.name:
            return None
        segs = walk.segments(sc)
        if isinstance(inner, FormatField):
            fields.append(_Flat(sc.name, segs, number=dtype_of(inner)))
            continue
        if not (isinstance(inner, StringEncoded) and inner.encoding in _ONE_BYTE):
            return None
        raw = unwrap(inner.subcon)
        if isinstance(raw, NullTerminated) and len(raw.term) == 1 and unwrap(raw.subcon) is GreedyBytes:
            fields.append(_Flat(sc.name, segs, term=raw.term[0]))
        elif isinstance(raw, Prefixed) and isinstance(unwrap(raw.lengthfield), FormatField) \
                and unwrap(raw.lengthfield).length == 1 and unwrap(raw.subcon) is GreedyBytes:
            length = unwrap(raw.lengthfield)
            fields.append(_Flat(sc.name, segs, prefix=struct.Struct(length.fmtstr), prefix_dtype=dtype_of(length)))
        else:
            return None
    return tuple(fields)


def least(con: Construct, ctx: Any = None) -> int:
    """The fewest bytes ``con`` can take (in ``ctx``, for its conditions); worked
    out once for a construct whose size no condition decides."""
    con = unwrap(con)
    return _least(con, ctx) if _conditional(con) else _least_always(con)


@cache
def _least_always(con: Construct) -> int:
    return _least(con, None)


@cache
def _conditional(con: Construct) -> bool:
    """Whether an ``IfThenElse`` (``If``) inside ``con`` decides its size."""
    con = unwrap(con)
    if isinstance(con, IfThenElse):
        return True
    inner = list(getattr(con, "subcons", ()))
    inner += [getattr(con, name) for name in ("subcon", "lengthfield") if hasattr(con, name)]
    return any(_conditional(sc) for sc in inner)


def _least(con: Construct, ctx: Any) -> int:
    if isinstance(con, Struct):
        child = Container(_=ctx)
        return sum(least(sc, child) for sc in con.subcons)
    if isinstance(con, Array):
        return con.count * least(con.subcon, ctx) if isinstance(con.count, int) else 0
    if isinstance(con, FormatField):
        return con.length
    if isinstance(con, Bytes):
        return con.length if isinstance(con.length, int) else 0
    if isinstance(con, NullTerminated):
        return len(con.term)
    if isinstance(con, Prefixed):
        return least(con.lengthfield, ctx)
    if isinstance(con, IfThenElse):
        try:
            branch = con.thensubcon if evaluate(con.condfunc, ctx) else con.elsesubcon
        except (KeyError, AttributeError):  # its condition reads what is not known yet
            return min(least(con.thensubcon, ctx), least(con.elsesubcon, ctx))
        return least(branch, ctx)
    if isinstance(con, Const | StringEncoded | Validator):
        return least(con.subcon, ctx)
    return 0  # Pass, Optional blocks, hooked payloads: possibly nothing


class Records(Sequence):
    """An array of flat records read in bulk: a column per field (numbers as
    numpy arrays, strings as lists) and where each field of each record starts.
    As a sequence it gives each record as the walker's per-field reading would,
    a ``Container``, made when asked for."""

    def __init__(self, fields: tuple[_Flat, ...], starts: np.ndarray, ends: np.ndarray,
                 columns: dict[str, Any]) -> None:
        self.fields = fields
        self.starts = starts  # (n, fields): where each field of each record starts
        self.ends = ends  # (n,): where each record ends
        self.columns = columns

    def __len__(self) -> int:
        return len(self.ends)

    def __getitem__(self, i: Any) -> Any:
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        return Container({f.name: _item(self.columns[f.name][i]) for f in self.fields})

    def field_ends(self) -> np.ndarray:
        """(n, fields): where each field of each record ends."""
        return np.concatenate([self.starts[:, 1:], self.ends[:, None]], axis=1)

    def lengths(self, name: str) -> np.ndarray:
        """The byte length of string field ``name`` in each record (its text alone)."""
        j = next(j for j, f in enumerate(self.fields) if f.name == name)
        f = self.fields[j]
        size = self.field_ends()[:, j] - self.starts[:, j]
        return size - (1 if f.term is not None else f.prefix.size)

    def place(self, rest: Parts, end: bool) -> int | None:
        """Where the field at ``rest`` (``(i,)`` or ``(i, *segments)``) starts (or
        ends), None if these records have none there."""
        if not rest or not isinstance(rest[0], int) or not 0 <= rest[0] < len(self):
            return None
        i = rest[0]
        if len(rest) == 1:
            return int(self.ends[i] if end else self.starts[i, 0])
        for j, f in enumerate(self.fields):
            if f.segments and rest[1:] == f.segments:
                if not end:
                    return int(self.starts[i, j])
                return int(self.starts[i, j + 1] if j + 1 < len(self.fields) else self.ends[i])
        return None

    def places(self, prefix: Parts, end: bool) -> Iterator[tuple[Parts, int]]:
        """Every place :meth:`place` knows, in file order."""
        ends = self.field_ends()
        for i in range(len(self)):
            yield prefix + (i,), int(self.ends[i] if end else self.starts[i, 0])
            for j, f in enumerate(self.fields):
                if f.segments:
                    yield prefix + (i, *f.segments), int((ends if end else self.starts)[i, j])


def _item(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


class Places(dict):
    """Field offsets (or ends) by data path: a dict, in which the fields of
    bulk-read :class:`Records` take no entry each until the whole is asked for
    (iterating, ``len``): a lookup finds them in the records' arrays."""

    def __init__(self, end: bool = False) -> None:
        super().__init__()
        self.end = end
        self.records: dict[Parts, Records] = {}

    def __missing__(self, parts: Parts) -> int:
        for n in (1, 2):
            records = self.records.get(parts[:-n])
            if records is not None:
                at = records.place(parts[-n:], self.end)
                if at is not None:
                    return at
        raise KeyError(parts)

    def __contains__(self, parts: object) -> bool:
        return self.get(parts) is not None

    def __bool__(self) -> bool:  # without making an entry for every record, as len() would
        return bool(self.records) or dict.__len__(self) > 0

    def get(self, parts: Any, default: Any = None) -> Any:
        try:
            return self[parts]
        except KeyError:
            return default

    def _whole(self) -> None:
        for prefix, records in self.records.items():
            self.update(records.places(prefix, self.end))
        self.records.clear()

    def __iter__(self) -> Iterator[Parts]:
        self._whole()
        return super().__iter__()

    def __len__(self) -> int:
        self._whole()
        return super().__len__()

    def keys(self):  # type: ignore[override]
        self._whole()
        return super().keys()

    def values(self):  # type: ignore[override]
        self._whole()
        return super().values()

    def items(self):  # type: ignore[override]
        self._whole()
        return super().items()


class Spans(Mapping):
    """:meth:`Walk.span_of` of every field the walk reached, by data path, worked
    out when looked up: an eager dict would take an entry for each field of
    bulk-read :class:`Records` (three a property, of up to millions)."""

    def __init__(self, walk: Walk) -> None:
        self.walk = walk

    def __getitem__(self, parts: Parts) -> tuple[int, int]:
        if parts not in self.walk.offsets:
            raise KeyError(parts)
        return self.walk.span_of(parts)

    def __contains__(self, parts: object) -> bool:
        return parts in self.walk.offsets

    def __bool__(self) -> bool:
        return bool(self.walk.offsets)

    def __iter__(self) -> Iterator[Parts]:
        return iter(self.walk.offsets)

    def __len__(self) -> int:
        return len(self.walk.offsets)


class _Known(NamedTuple):
    """What walks of one configuration (names, hooked constructs, ``counts``) work
    out about the grammar, kept for the next walk: a check walks a file in well
    under a millisecond, as long as this is not worked out again each time."""

    names: Mapping[Any, tuple[str, ...]]
    plans: dict[Construct, list[tuple[Any, ...]]]
    flats: dict[Construct, tuple[_Flat, ...] | None]


_KNOWN: dict[tuple[int, frozenset[Construct], bool], _Known] = {}


def _known(names: Mapping[Any, tuple[str, ...]], hooks: Mapping[Construct, Hook], counts: bool) -> _Known:
    # keyed by the names' id: the entry holds them, so no other mapping can take the id
    key = (id(names), frozenset(hooks), counts)
    known = _KNOWN.get(key)
    if known is None:
        known = _KNOWN[key] = _Known(names, {}, {})
    return known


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
        self.offsets = Places()
        self.ends = Places(end=True)
        self.elements: dict[Parts, tuple[np.ndarray, np.ndarray]] = {}
        self.trailing = 0  # bytes after a Terminated
        self._known = _known(self.names, self.hooks, counts)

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
        plan = self._known.plans.get(con)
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
            self._known.plans[con] = plan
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
                need, left = value * least(unwrap(array).subcon, obj), len(data) - end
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
        left = len(self.data) - offset
        # (a count field: checked where it is read)
        if self.counts and name is None and count * (each := least(con.subcon, ctx)) > left:
            raise TruncatedError(
                f"declares {count} elements of {render_path(parts)}, needing at least "
                f"{count * each} bytes; {left} left",
                offset=self.offsets.get(at, offset), parts=at)
        if self.check_count is not None:
            self.check_count(self, parts, count, at, ctx)
        strings = _cstring(con.subcon)
        if strings is not None:
            return self._strings(strings, count, offset, parts)
        sub = unwrap(con.subcon)
        flat = self._known.flats.get(sub, False)
        if flat is False:
            flat = self._known.flats[sub] = _flat(sub, self)
        if flat is not None:
            return self._records(flat, sub, count, offset, parts, ctx)
        items: list[Any] = []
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

    def _records(self, fields: tuple[_Flat, ...], con: Construct, count: int, offset: int,
                 parts: Parts, ctx: Any) -> tuple[Records, int]:
        """``count`` flat records from ``offset``, in bulk; the first that the data
        cannot hold is then read field by field, for its fault."""
        starts, end = self._chain(fields, count, offset)
        view, n = np.frombuffer(self.data, np.uint8), len(starts)
        at = starts
        places = np.empty((n, len(fields)), np.int64)
        columns: dict[str, Any] = {}
        terms: dict[int, np.ndarray] = {}  # every byte value that ends a string, found in one search
        for j, f in enumerate(fields):
            places[:, j] = at
            if f.number is not None:
                columns[f.name] = _gather(view, at, f.number)
                at = at + f.number.itemsize
                continue
            if f.term is not None:
                if f.term not in terms:
                    terms[f.term] = offset + np.flatnonzero(view[offset:end] == f.term)
                text = at
                stop = terms[f.term][np.searchsorted(terms[f.term], at)] if n else at
                at = stop + 1
            else:
                text = at + f.prefix.size
                stop = text + _gather(view, at, f.prefix_dtype).astype(np.int64)
                at = stop
            columns[f.name] = _texts(view, text, stop)
        records = Records(fields, places, at, columns)
        self.offsets.records[parts] = records
        self.ends.records[parts] = records
        if n < count:  # the record the data ends in: read as the walker reads any, for its fault
            self.offsets[parts + (n,)] = end
            try:
                self.read(con, end, parts + (n,), ctx)
            except DecodeError as exc:
                exc.partial = records
                raise
            raise AssertionError(f"{render_path(parts + (n,))} was found incomplete, yet reads")
        return records, end

    def _chain(self, fields: tuple[_Flat, ...], count: int, offset: int) -> tuple[np.ndarray, int]:
        """Where each of the first ``count`` records from ``offset`` starts, as long
        as the data holds them whole, and where the last of those ends. Many
        records are followed in bulk a window at a time (:func:`_chain_bulk`),
        the last few, or one longer than a window, a step per string."""
        steps, skip = _steps(fields)
        view = np.frombuffer(self.data, np.uint8)
        found: list[np.ndarray] = []
        left, p = count, offset
        while left > _BULK:
            width = min(len(view) - p, _WINDOW)
            starts, end = _chain_bulk(view[p:p + width], steps, skip, left)
            if not len(starts):  # none whole in the window: one longer than it, or none at all
                if p + width == len(view):
                    return _joined(found), p
                starts, end = _chain_loop(self.data, steps, skip, 1, p)
                if not len(starts):
                    return _joined(found), p
            else:
                starts, end = starts + p, end + p
            found.append(starts)
            left -= len(starts)
            p = end
        starts, end = _chain_loop(self.data, steps, skip, left, p)
        found.append(starts)
        return _joined(found), end


#: Fewer records than this are followed a step per string: the bulk pass costs
#: some tens of numpy calls, whatever the count.
_BULK = 64
#: The bulk pass looks at this many bytes at a time (its arrays take about 40 times
#: as much memory), and follows the records ``2**_JUMP`` at a time.
_WINDOW = 1 << 16
_JUMP = 3


def _steps(fields: tuple[_Flat, ...]) -> tuple[list[tuple[int, int]], int]:
    """A flat record as the steps that find its end: (the fixed bytes before a
    string, its terminator or -1 for a u8 length) per string, and the fixed
    bytes after the last."""
    steps, skip = [], 0
    for f in fields:
        if f.number is not None:
            skip += f.number.itemsize
        else:
            steps.append((skip, -1 if f.term is None else f.term))
            skip = 0
    return steps, skip


def _joined(found: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(found) if found else np.zeros(0, np.int64)


def _chain_loop(data: bytes | memoryview, steps: list[tuple[int, int]], skip: int, count: int,
                offset: int) -> tuple[np.ndarray, int]:
    """:meth:`Walk._chain` one Python step per string (a terminator found by
    ``bytes.find``, a length read by indexing), from ``offset``."""
    size = len(data)
    out: list[int] = []
    append, find = out.append, data.find
    p = offset
    for _ in range(count):
        q = p
        for fixed, term in steps:
            if term >= 0:
                q = find(term, q + fixed) + 1
                if not q:
                    return np.array(out, np.int64), p
            else:
                q += fixed
                if q >= size:
                    return np.array(out, np.int64), p
                q += 1 + data[q]
        q += skip
        if q > size:
            return np.array(out, np.int64), p
        append(p)
        p = q
    return np.array(out, np.int64), p


def _record_ends(window: np.ndarray, steps: list[tuple[int, int]], skip: int) -> np.ndarray:
    """For each offset ``r`` of ``window`` (uint8), where a record starting there
    ends, or ``len(window) + 1`` when the window does not hold it whole; the
    two entries after the window's are that value too (the end of the window,
    and no record: neither starts a record). Each step moves an offset forward
    by at least a byte; one that reaches the window's end is held there (where
    one zero byte is read), so it ends past the end: no record."""
    size = len(window)
    none = size + 1
    padded = np.append(window, np.uint8(0))
    q = np.arange(size + 2, dtype=np.int64)
    nexts: dict[int, np.ndarray] = {}  # per terminator: where the first at or after each offset is
    for fixed, term in steps:
        q += fixed
        np.minimum(q, size, out=q)
        if term >= 0:
            after = nexts.get(term)
            if after is None:  # (the zero byte at the end, a NUL, changes nothing: it is past it)
                at = np.where(padded == term, np.arange(size + 1), size)
                after = nexts[term] = np.minimum.accumulate(at[::-1])[::-1]
            q = after[q]
        else:
            q += padded[q]
        q += 1
    q += skip
    q[q > size] = none
    return q


def _chain_bulk(window: np.ndarray, steps: list[tuple[int, int]], skip: int,
                count: int) -> tuple[np.ndarray, int]:
    """:meth:`Walk._chain` within ``window``, from its start, in bulk: each
    offset's next record worked out at once (:func:`_record_ends`), then
    followed ``2**_JUMP`` records at a time in Python and filled in between by
    numpy; the starts and end are relative to the window."""
    ends = _record_ends(window, steps, skip)
    none = len(window) + 1
    jump = ends
    for _ in range(_JUMP):
        jump = jump[jump]
    ahead = memoryview(jump)
    coarse, c = [0], 0
    for _ in range(count >> _JUMP):  # every 2**_JUMP-th start, until one is none
        c = ahead[c]
        coarse.append(c)
        if c == none:
            break
    rows = [np.array(coarse, np.int64)]
    for _ in range((1 << _JUMP) - 1):
        rows.append(ends[rows[-1]])
    chain = np.stack(rows, axis=1).ravel()[:count + 1]  # where record i starts, i = 0 .. count
    whole = chain[1:] != none
    n = len(whole) if whole.all() else int(whole.argmin())
    return chain[:n], int(chain[n]) if n < len(chain) else 0


def _gather(view: np.ndarray, at: np.ndarray, dtype: np.dtype) -> np.ndarray:
    """The ``dtype`` values at byte offsets ``at`` of ``view`` (uint8)."""
    raw = view[at[:, None] + np.arange(dtype.itemsize)] if len(at) else np.zeros((0, dtype.itemsize), np.uint8)
    return raw.view(dtype).reshape(len(at))


def _texts(view: np.ndarray, text: np.ndarray, stop: np.ndarray) -> list[str]:
    """The latin-1 strings at ``[text, stop)`` of ``view``, decoded at once: their
    bytes laid out as UTF-16 with U+0100 (which no latin-1 byte decodes to) after
    each, decoded, and split there."""
    if not len(text):  # (none: a dozen numpy calls saved, most BMTR files have no keystones)
        return []
    sizes = stop - text
    total, n = int(sizes.sum()), len(sizes)
    within = np.arange(total)
    out = np.full(total + n, 0x100, "<u2")
    out[within + np.repeat(np.arange(n), sizes)] = view[within + np.repeat(text - (np.cumsum(sizes) - sizes), sizes)]
    return out.tobytes().decode("utf-16-le").split("\u0100")[:-1]
