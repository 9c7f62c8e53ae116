"""Which skeleton a picture draws its lines with, and why."""

from __future__ import annotations

import os

from ..skeleton import DEFAULT_SKELETON, Skeleton


def choose_skeleton(path: str | os.PathLike[str], spec: str | Skeleton | None) -> tuple[Skeleton, str]:
    """The skeleton for a picture of the animation at ``path``, and a line saying why.

    ``spec`` (``--skeleton``) wins; else the first skeleton that the configs of the
    addon the file is in choose for it (as ``rtmschema check FOLDER`` does); else
    the game's man skeleton."""
    if spec is not None:
        skeleton = Skeleton.resolve(spec)
        return skeleton, f"skeleton {skeleton.name!r} (--skeleton)"
    from ..config.model import skeletons_for  # reads the addon's configs: only for pictures

    for choice, skeleton in skeletons_for(path):
        if skeleton is not None:
            return skeleton, str(choice)
    return Skeleton.builtin(DEFAULT_SKELETON), f"skeleton {DEFAULT_SKELETON!r} (no config chooses one)"
