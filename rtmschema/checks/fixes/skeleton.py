"""Fixes against a skeleton (RTM402)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ...animation import Animation
from ...namefields import fields_of, folded as fold_case, names_only
from .base import Parts, fix, index, with_names, writable_names
from .names import write_names

if TYPE_CHECKING:
    from ...skeleton import Skeleton


@fix("RTM402")
def skeleton_spelling(anim: Animation, paths: Sequence[Parts], skeleton: Skeleton | None) -> Animation:
    """The reported bones renamed to the skeleton's spelling, in the header and
    in every frame field that spells the header's name ignoring case."""
    if skeleton is None:
        return anim
    bones = list(anim.bones)
    renamed = {}
    for b in index(paths, 1).tolist():
        canonical = skeleton.canonical(bones[b])
        if canonical is not None:
            renamed[b] = canonical
            bones[b] = canonical
    fields = writable_names(anim)
    if fields is None:  # no raw fields (BMTR): the names are all there is
        return dataclasses.replace(anim, bones=tuple(bones))
    names, frames = fields
    frame_names = frames["Components"]["BoneName"]
    for b, canonical in renamed.items():
        key = fields_of((canonical,))[0]
        header = names_only(names[b:b + 1])[0]
        column = frame_names[:, b]
        same = (fold_case(names_only(column)) == fold_case(header)).all(-1)
        mended = column[same]  # a copy: written back below (column is a view)
        write_names(mended, key[None].repeat(len(mended), 0))
        column[same] = mended
        write_names(names[b:b + 1], key[None])  # a view: in place
    return with_names(anim, tuple(bones), names, frames)
