"""Rules on an addon's configs read together with its animations (RTM7xx).

They run once per checked tree, not per file: each looks at the
:class:`~rtmschema.config.model.Addons` read from the folders (references,
skeletons, the problems met reading the configs) and yields an
:class:`AddonFinding` located at a config file, line and column, or at a file.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from .base import rule

if TYPE_CHECKING:  # the configs are read (and their reader imported) for folders only
    from ...config.model import Addons, Choice, Reference
    from ...config.preprocess import Loc


class AddonFinding(NamedTuple):
    """A finding at ``loc``, or (``loc`` None) on the file ``file`` as a whole."""

    path: str
    message: str
    loc: Loc | None = None
    file: str = ""


@dataclass
class AddonContext:
    """The configs read, and the animations decoded on demand (once each)."""

    addons: Addons
    animation: Callable[[Path], Any]  # path -> Animation, or None when it cannot be read
    memo: dict[str, Any] = field(default_factory=dict)


def _issues(ctx: AddonContext, code: str) -> Iterator[AddonFinding]:
    for issue in ctx.addons.issues:
        if issue.code == code:
            yield AddonFinding(issue.path, issue.message, issue.loc)


#: A finding on a value that other states inherit names at most this many of them.
_NAMED_USERS = 5


def _written_once(references: Iterable[Reference], looped: bool = False
                  ) -> Iterator[tuple[Reference, str]]:
    """Each value once (with ``looped``, each with each ``looped = 1`` that makes it a
    loop), with what its finding adds about the other states that inherit it: a base
    state's file, inherited by 50 variants, is one mistake, said once."""
    by_value: dict[tuple[Loc, str, Loc | None], list[Reference]] = {}
    for ref in references:
        by_value.setdefault((ref.loc, ref.written, ref.looped if looped else None),
                            []).append(ref)
    for first, *others in by_value.values():
        names = [r.user.rsplit(".", 1)[-1] for r in others]
        shown = ", ".join(names[:_NAMED_USERS])
        more = f" and {len(names) - _NAMED_USERS} more" if len(names) > _NAMED_USERS else ""
        states = "1 more state" if len(names) == 1 else f"{len(names)} more states"
        yield first, f" (the file of {states} too: {shown}{more})" if names else ""


@rule("RTM701")
def animation_missing(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    for ref, users in _written_once(r for r in ctx.addons.references
                                    if r.resolved.kind == "missing"):
        assert ref.resolved.root is not None
        yield AddonFinding(ref.path, f"{ref.quoted} names no file: the addon "
                                     f"\"{ref.resolved.root.prefix}\" "
                                     f"({ref.resolved.root.folder}) has none there{users}", ref.loc)


@rule("RTM702")
def animation_path_case(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    for ref, users in _written_once(r for r in ctx.addons.references
                                    if r.resolved.kind == "case"):
        yield AddonFinding(ref.path, f"{ref.quoted} matches the file "
                                     f"\"{ref.resolved.real}\" only ignoring letter case{users}",
                           ref.loc)


def _choices(ctx: AddonContext, wanted: Callable[[str], bool]
             ) -> Iterator[tuple[Choice, str, Loc]]:
    """Each choice of a skeleton whose name is ``wanted``, once: with the path and place
    of a finding on it (a config's choice where it is written; the game's, for lack of a
    place in the checked tree, at the first reference that it is the skeleton of)."""
    seen: set[Loc] = set()
    for ref in ctx.addons.references:
        choice = ref.choice
        if choice is None or choice.loc in seen or not wanted(choice.name):
            continue
        seen.add(choice.loc)
        if choice.chooser.startswith("the game's"):
            yield choice, ref.path, ref.loc
        else:
            yield choice, choice.chooser, choice.loc


@rule("RTM703")
def skeleton_unknown(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    yield from _issues(ctx, "RTM703")
    known = ", ".join(ctx.addons.known_skeletons())
    for choice, path, loc in _choices(ctx, lambda name: not ctx.addons.knows_skeleton(name)):
        yield AddonFinding(path, f"{choice.name!r} names no skeleton: no model.cfg or config "
                                 f"under the checked folders defines it, nor is it the game's; known: "
                                 f"{known}", loc)


@rule("RTM704")
def skeleton_bones_odd(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    return _issues(ctx, "RTM704")


@rule("RTM705")
def skeleton_cycle(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    return _issues(ctx, "RTM705")


@rule("RTM706")
def skeleton_parent_missing(ctx: AddonContext, params: Mapping[str, Any]
                            ) -> Iterator[AddonFinding]:
    return _issues(ctx, "RTM706")


@rule("RTM707")
def animation_unused(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    for path in ctx.addons.unused():
        yield AddonFinding(ctx.addons.game_path(path), "no config refers to this animation "
                           "(no state's file, no handAnim[])", None, str(path))


@rule("RTM708")
def animation_outside(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    yield from _issues(ctx, "RTM708")
    for choice, path, loc in _choices(ctx, ctx.addons.game_only):
        by = f" (chosen by {choice.chooser})" if path != choice.chooser else ""
        yield AddonFinding(path, f"{choice.name!r} is the game's skeleton{by}, whose bones "
                                 "rtmschema does not know: the animations played with it are "
                                 "not checked against it", loc)
    for ref, users in _written_once(r for r in ctx.addons.references
                                    if r.resolved.kind == "outside"):
        yield AddonFinding(ref.path, f"{ref.quoted} is outside the checked tree (no "
                                     f"checked addon has its prefix); not checked{users}", ref.loc)


def seam(transforms: np.ndarray) -> tuple[float, float]:
    """(the largest change of any bone value from the last frame to the first, the
    largest change between consecutive frames): rotation axis components and
    translations (metres) alike."""
    t = transforms.astype(np.float64)
    wrap = float(np.abs(t[-1] - t[0]).max())
    step = float(np.abs(np.diff(t, axis=0)).max()) if len(t) > 1 else 0.0
    return wrap, step


@rule("RTM709")
def loop_seam(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    ratio, floor = float(params["seam_ratio"]), float(params["min_seam"])
    for ref, users in _written_once((r for r in ctx.addons.references
                                     if r.looped is not None and r.resolved.path is not None),
                                    looped=True):
        anim = ctx.animation(ref.resolved.path)
        if anim is None or anim.n_frames < 2 or anim.n_bones == 0:
            continue
        wrap, step = seam(anim.transforms)
        if wrap > floor and wrap > ratio * step:
            yield AddonFinding(ref.path, f"looped (looped = 1 at {ref.looped}), but "
                                         f"\"{ref.resolved.real}\" ends {wrap:.3g} from its first "
                                         f"pose, {wrap / step if step else float('inf'):.3g} "
                                         f"times its largest step between frames ({step:.3g}); "
                                         f"expected at most {ratio:g}x that step{users}", ref.loc)


@rule("RTM710")
def config_syntax(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    return _issues(ctx, "RTM710")


@rule("RTM711")
def include_missing(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    return _issues(ctx, "RTM711")


@rule("RTM712")
def config_binarised(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    for issue in ctx.addons.issues:
        if issue.code == "RTM712":
            yield AddonFinding(issue.path, issue.message, None, issue.loc.file)


@rule("RTM713")
def prefix_shared(ctx: AddonContext, params: Mapping[str, Any]) -> Iterator[AddonFinding]:
    for first, *others in ctx.addons.tree.shared_prefixes():
        for root in others:
            assert root.prefix_from is not None  # every root of a tree has it
            yield AddonFinding(ctx.addons.game_path(root.prefix_from),
                               f"the addon {root.folder} has the prefix \"{root.prefix}\" of the "
                               f"addon {first.folder}: the game reads the files of only one of "
                               "two PBOs with one prefix (by load order); each is checked as "
                               "the one loaded", None, str(root.prefix_from))
