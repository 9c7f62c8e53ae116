"""Fixes of the raw 32-byte name fields (RTM201, RTM202, RTM206).

A name is the bytes up to its NUL; what follows is padding (RTM206's). A name
fix writes the new name and its NUL over the old one and zeros whatever is
left of the old name, so the padding after it stays as it was.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...animation import Animation
from ..rules.names import _COLUMNS as COLUMNS, _key as name_keys, _lengths as name_lengths
from .base import Parts, fix, index, with_names, writable_names


def write_names(fields: np.ndarray, keys: np.ndarray) -> None:
    """Write names (``keys``: (n, 32), zero from each name's NUL on) into the
    fields (n, 32) in place, over each old name and its NUL; the padding
    after the longer of the two stays."""
    end = np.maximum(name_lengths(fields), name_lengths(keys))
    region = COLUMNS <= end[:, None]
    fields[region] = keys[region]


def names_only(names: np.ndarray) -> np.ndarray:
    """(..., 32) name fields -> their names alone, zero from each NUL on."""
    return name_keys(names, name_lengths(names))


@fix("RTM201", "RTM202")
def header_name(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    """The reported frame fields spelled as the header spells their bone
    (another name, RTM201; the same in other letter case, RTM202)."""
    fields = writable_names(anim)
    if fields is None:
        return anim
    names, frames = fields
    f, b = index(paths, 1), index(paths, 3)
    frame_names = frames["Components"]["BoneName"]
    mended = frame_names[f, b]  # a copy (fancy index), written back
    write_names(mended, names_only(names)[b])
    frame_names[f, b] = mended
    return with_names(anim, anim.bones, names, frames)


@fix("RTM206")
def zero_padding(anim: Animation, paths: Sequence[Parts], skeleton: object) -> Animation:
    """Zeros after the NUL of every field of the reported bones."""
    fields = writable_names(anim)
    if fields is None:
        return anim
    names, frames = fields
    # a finding sits at the bone's first field with junk: bones[b] or frames[f].components[b].name
    bones = np.unique([int(p[1] if p[0] == "bones" else p[3]) for p in paths])
    frame_names = frames["Components"]["BoneName"]
    names[bones] = _cleared(names[bones])
    frame_names[:, bones] = _cleared(frame_names[:, bones])
    return with_names(anim, anim.bones, names, frames)


def _cleared(fields: np.ndarray) -> np.ndarray:
    """Fields (..., 32) with every byte after the first NUL zero."""
    return np.where(COLUMNS <= name_lengths(fields)[..., None], fields, 0).astype(np.uint8)
