"""Fixes of the raw 32-byte name fields (RTM201, RTM202, RTM206).

A name is the bytes up to its NUL; what follows is padding (RTM206's). A name
fix writes the new name and its NUL over the old one and zeros whatever is
left of the old name, so the padding after it stays as it was.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...animation import Animation
from ...namefields import COLUMNS, lengths, names_only
from .base import Parts, fix, index, with_names, writable_names


def write_names(fields: np.ndarray, keys: np.ndarray) -> None:
    """Write names (``keys``: (n, 32), zero from each name's NUL on) into the
    fields (n, 32) in place, over each old name and its NUL; the padding
    after the longer of the two stays."""
    end = np.maximum(lengths(fields), lengths(keys))
    region = COLUMNS <= end[:, None]
    fields[region] = keys[region]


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
    names[bones] = names_only(names[bones])
    frame_names[:, bones] = names_only(frame_names[:, bones])
    return with_names(anim, anim.bones, names, frames)
