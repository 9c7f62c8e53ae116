"""The in-memory model: an animation as numpy arrays."""

from __future__ import annotations

import gc
import struct
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from itertools import repeat
from operator import itemgetter
from typing import Any, NamedTuple, Protocol

import numpy as np

from .grammar import NAME_SIZE

ENCODING = "latin-1"  # every byte maps to one character and back


class Property(NamedTuple):
    """A timed event of the ``RTM_MDAT`` block, e.g. ``(0.5, "StepSound", "")``."""

    phase: float
    name: str
    value: str


@dataclass(frozen=True)
class Preserved:
    """What a source file held beyond the arrays, kept so that
    ``dumps(loads(b)) == b``.

    ``names`` (uint8, (B, 32)) are the header's raw name fields and ``frames``
    the source's raw frame records (a structured view of its bytes, not a
    copy), whose name fields are ``frame_names`` (uint8, (F, B, 32)): junk
    after the NUL, and per-frame names that differ from the header. They are
    written again only while ``names`` still spells ``bones`` and the shapes
    fit. ``mdat`` is the raw properties block, written again only while the
    animation's ``properties`` is the very tuple it was decoded into.
    """

    names: np.ndarray
    frames: np.ndarray
    mdat: bytes | None = None
    mdat_properties: tuple[Property, ...] = ()

    @property
    def frame_names(self) -> np.ndarray:
        return self.frames["Components"]["BoneName"]


def frozen(array: np.ndarray) -> np.ndarray:
    """``array`` read-only, as a view that numpy will not make writeable again: the
    array and the array it views are made read-only (an array that owns its memory
    may be set writeable again, and so may a view of a writeable one). A decoded
    animation is written back by comparing it with what was decoded, which an
    edit in place would change too: the edit would be lost."""
    if isinstance(array.base, np.ndarray):
        array.base.flags.writeable = False
    array.flags.writeable = False
    return array.view()


def _float32(name: str, value: object, shape: tuple[int | None, ...]) -> np.ndarray:
    if isinstance(value, np.ndarray):
        if value.dtype != np.float32:
            raise ValueError(f"{name} must be float32, got {value.dtype}")
        arr = value
    else:
        try:
            with np.errstate(over="raise"):
                arr = np.asarray(value, dtype=np.float32)
        except FloatingPointError:  # as the text form refuses it: not turned into infinity
            raise ValueError(f"{name} holds a finite value beyond float32's range") from None
    if arr.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(arr.shape, shape)
    ):
        want = "(" + ", ".join("?" if w is None else str(w) for w in shape) + ")"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    return arr


def check_name(name: object, what: str) -> None:
    if not isinstance(name, str):
        raise ValueError(f"{what} must be a str, got {type(name).__name__}")
    try:
        raw = name.encode(ENCODING)
    except UnicodeEncodeError as exc:
        raise ValueError(f"{what} {name!r} is not latin-1: {exc.reason}") from None
    if len(raw) > NAME_SIZE:
        raise ValueError(f"{what} {name!r} is {len(raw)} bytes, the field holds {NAME_SIZE}")
    if b"\0" in raw:
        raise ValueError(f"{what} {name!r} contains a NUL")


def _names_fit(names: tuple[object, ...]) -> bool:
    """Whether every name passes :func:`check_name`, in bulk (a file may hold
    tens of thousands): one join, one encode, one count of NULs and the longest
    name, all C loops (latin-1: a name's bytes are its characters)."""
    try:
        raw = "\0".join(names).encode(ENCODING)  # type: ignore[arg-type]
    except (TypeError, UnicodeEncodeError):
        return False
    if raw.count(0) != max(len(names) - 1, 0):
        return False  # a name holds a NUL
    return max(map(len, names), default=0) <= NAME_SIZE  # type: ignore[arg-type]


class _Fitting(tuple):
    """Properties that :func:`properties` made from columns its caller checked:
    an :class:`Animation` takes them without checking each again. What tuple
    operations make of them (a slice, a sum) is a plain tuple, checked."""

    __slots__ = ()


def properties(phases: np.ndarray, names: Sequence[str], values: Sequence[str]) -> tuple[Property, ...]:
    """Properties from columns that fit the plain format (``phases`` float32,
    the texts latin-1 of at most 255 characters: the decoders check them in
    bulk), made in bulk: one C-level pass (the decoders run with the garbage
    collector paused, see :func:`paused_gc`)."""
    return _Fitting(map(tuple.__new__, repeat(Property), zip(np.asarray(phases, np.float32).tolist(), names, values)))


@contextmanager
def paused_gc() -> Iterator[None]:
    """The cyclic garbage collector paused, if it runs, while decoding or checking
    a file. What a decoder makes (tuples of numbers and strings, one a property)
    holds no cycles; the collector's passes over a hundred thousand of them
    would cost as much as the making, and those a call makes and drops again
    (a check's) are then never passed over at all."""
    paused = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if paused:
            gc.enable()


def _properties_fit(props: tuple[object, ...]) -> bool:
    """Whether every entry passes :func:`_check_property` as it is, in bulk:
    each a :class:`Property`, the phases packed as float32 in one call, the
    texts joined and encoded once, their lengths in one pass."""
    if not set(map(type, props)) <= {Property}:
        return False
    try:
        struct.pack(f"<{len(props)}f", *map(itemgetter(0), props))
    except (struct.error, TypeError, OverflowError):
        return False
    for column in (1, 2):
        texts = list(map(itemgetter(column), props))
        try:
            "".join(texts).encode(ENCODING)  # each a str, each latin-1
        except (TypeError, UnicodeEncodeError):
            return False
        if max(map(len, texts), default=0) > 255:  # latin-1: a byte per character
            return False
    return True


def _check_property(i: int, prop: object) -> Property:
    if not isinstance(prop, tuple) or len(prop) != 3:
        raise ValueError(f"properties[{i}] must be (phase, name, value), got {prop!r}")
    if type(prop) is not Property:
        prop = Property(*prop)
    try:
        struct.pack("<f", prop.phase)
    except (struct.error, TypeError, OverflowError):  # OverflowError: beyond float32
        raise ValueError(f"properties[{i}].phase {prop.phase!r} is not a float32") from None
    for key in ("name", "value"):
        text = getattr(prop, key)
        if not isinstance(text, str):
            raise ValueError(f"properties[{i}].{key} must be a str")
        try:
            size = len(text.encode(ENCODING))
        except UnicodeEncodeError:
            raise ValueError(f"properties[{i}].{key} {text!r} is not latin-1") from None
        if size > 255:
            raise ValueError(f"properties[{i}].{key} is {size} bytes, at most 255 fit")
    return prop


class BmtrKept(Protocol):
    """What a decoded binarised file keeps to be written again byte for byte: a
    ``rtmschema.bmtr.codec.BmtrSource``, typed here by what the writer reads so
    that the model imports nothing of the BMTR package."""

    data: Any  # the file as stored (rtmschema.bmtr.reader.BmtrData)
    skeleton: Any  # the Skeleton its matrices were converted through
    transforms: np.ndarray | None
    properties: tuple[Property, ...]


@dataclass(frozen=True, eq=False)
class Animation:
    """An RTM animation: ``F`` frames of ``B`` bones.

    ``transforms[f, b]`` is the 4x3 matrix of bone ``b`` in frame ``f``: rows X
    axis, Y axis, Z axis, translation (the spec's M11..M43). ``displacement`` is
    the spec's ``Vertex``. ``format`` is ``"RTM_0101"`` for plain files and
    ``"BMTR"`` for binarised ones (``version`` then holds the BMTR version).
    Arrays are not copied: treat them as read-only (the decoded ones are).
    ``preserved`` (plain) and ``bmtr`` (binarised) keep what a decoded file
    held beyond the arrays, so that it dumps back byte for byte.
    """

    bones: tuple[str, ...]
    times: np.ndarray
    transforms: np.ndarray
    # None (the default) is accepted and becomes zeros; after
    # __post_init__ it is always an array, which is what the type says.
    displacement: np.ndarray = None  # type: ignore[assignment]
    properties: tuple[Property, ...] = ()
    format: str = "RTM_0101"
    version: int | None = None
    preserved: Preserved | None = field(default=None, repr=False)
    bmtr: BmtrKept | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if isinstance(self.bones, str):  # ("Pelvis") for ("Pelvis",): six one-letter bones
            raise ValueError(f"bones must be a sequence of names, not one str ({self.bones!r})")
        bones = tuple(self.bones)
        if not _names_fit(bones):  # then find the first that does not, and say why
            for b, name in enumerate(bones):
                check_name(name, f"bones[{b}]")
        times = _float32("times", self.times, (None,))
        transforms = _float32("transforms", self.transforms, (len(times), len(bones), 4, 3))
        disp = np.zeros(3, np.float32) if self.displacement is None else self.displacement
        disp = _float32("displacement", disp, (3,))
        props = self.properties
        if type(props) is not _Fitting and not (type(props) is tuple and _properties_fit(props)):
            # then find the first that does not fit
            checked = tuple(_check_property(i, p) for i, p in enumerate(props))
            if not (isinstance(props, tuple) and all(a is b for a, b in zip(checked, props))):
                props = checked  # else keep the tuple itself: Preserved.mdat is tied to it
        for name, value in (("bones", bones), ("times", times), ("transforms", transforms),
                            ("displacement", disp), ("properties", props)):
            object.__setattr__(self, name, value)

    @property
    def n_frames(self) -> int:
        return len(self.times)

    @property
    def n_bones(self) -> int:
        return len(self.bones)

    def __eq__(self, other: object) -> bool:
        """Equal bones, properties and bit-identical arrays (NaN equals NaN)."""
        if not isinstance(other, Animation):
            return NotImplemented
        return (
            self.bones == other.bones
            and _props_key(self.properties) == _props_key(other.properties)
            and all(
                a.shape == b.shape and a.tobytes() == b.tobytes()
                for a, b in ((self.times, other.times), (self.transforms, other.transforms),
                             (self.displacement, other.displacement))
            )
        )

    __hash__ = None  # type: ignore[assignment]


def _props_key(props: tuple[Property, ...]) -> tuple[tuple[bytes, str, str], ...]:
    return tuple((struct.pack("<f", p.phase), p.name, p.value) for p in props)
