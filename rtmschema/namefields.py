"""The 32-byte name fields (``BoneName``) of a plain file's header and frames, as uint8
arrays (..., 32). A name runs to the field's first NUL, or fills the field when it
has none; the bytes after the NUL are padding, which the game does not read (often
junk in real files). What a name is, is said here once, for the codec, the rules,
the fixes and ``diff``.
"""

from __future__ import annotations

import numpy as np

from .animation import ENCODING
from .grammar import NAME_SIZE

#: Byte positions in a field, to compare with a name's length.
COLUMNS = np.arange(NAME_SIZE)


def lengths(fields: np.ndarray) -> np.ndarray:
    """The length of each field's name: the index of its first NUL, NAME_SIZE if none."""
    zero = fields == 0
    return np.where(zero.any(-1), zero.argmax(-1), NAME_SIZE)


def names_only(fields: np.ndarray, length: np.ndarray | None = None) -> np.ndarray:
    """The fields with their padding zeroed: the name bytes alone (``length``: the
    fields' :func:`lengths`, when the caller has them)."""
    length = lengths(fields) if length is None else length
    return np.where(COLUMNS < length[..., None], fields, 0).astype(np.uint8, copy=False)


def padding(fields: np.ndarray, length: np.ndarray | None = None) -> np.ndarray:
    """The fields with their names zeroed: what follows each name's NUL."""
    length = lengths(fields) if length is None else length
    return np.where(COLUMNS > length[..., None], fields, 0).astype(np.uint8, copy=False)


def folded(fields: np.ndarray) -> np.ndarray:
    """ASCII letters in lower case, as the game compares names."""
    upper = (fields >= ord("A")) & (fields <= ord("Z"))
    return np.where(upper, fields + 32, fields).astype(np.uint8)


def text(field: np.ndarray) -> str:
    """One field's name."""
    return field.tobytes().split(b"\0", 1)[0].decode(ENCODING)


def texts(fields: np.ndarray) -> tuple[str, ...]:
    """(B, 32) fields -> each name: one decode, and a slice a name (a file may hold
    thousands)."""
    text_ = fields.tobytes().decode(ENCODING)
    return tuple(text_[i:i + n] for i, n in zip(range(0, len(text_), NAME_SIZE),
                                                lengths(fields).tolist()))


def fields_of(names: tuple[str, ...]) -> np.ndarray:
    """(B, 32) fields holding ``names``, zero-padded."""
    fresh = np.zeros((len(names), NAME_SIZE), np.uint8)
    for b, name in enumerate(names):
        raw = name.encode(ENCODING)
        fresh[b, :len(raw)] = np.frombuffer(raw, np.uint8)
    return fresh
