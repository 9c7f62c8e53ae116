"""Rules that compare the bones with a skeleton (only when one is given).

The game matches bone names ignoring case; :meth:`Skeleton.canonical` does the
same lookup.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from .base import Context, Finding, rule


@rule("RTM401")
def skeleton_unknown_bone(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    skeleton = ctx.skeleton
    if skeleton is None:
        return
    for b, bone in enumerate(ctx.anim.bones):
        if skeleton.canonical(bone) is None:
            yield Finding(("bones", b), f"{bone!r} is not a bone of the skeleton "
                                        f"{skeleton.name!r}")


@rule("RTM402")
def skeleton_bone_case(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    skeleton = ctx.skeleton
    if skeleton is None:
        return
    for b, bone in enumerate(ctx.anim.bones):
        canonical = skeleton.canonical(bone)
        if canonical is not None and canonical != bone:
            yield Finding(("bones", b), f"{bone!r} matches the skeleton's {canonical!r} "
                                        f"only ignoring case")


@rule("RTM403")
def skeleton_missing_bone(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    skeleton = ctx.skeleton
    if skeleton is None or ctx.counts is None or ctx.anim.n_bones < ctx.counts[1]:
        return  # not every bone name could be read: what is missing is unknown
    animated = {skeleton.canonical(bone) for bone in ctx.anim.bones}
    for bone in skeleton.bones:
        if bone not in animated:
            yield Finding(("bones",), f"the skeleton {skeleton.name!r} has {bone!r}, "
                                      f"which the file does not animate")
