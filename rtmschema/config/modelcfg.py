"""``model.cfg`` and the skeletons of its ``CfgSkeletons``.

The file goes through the preprocessor (:mod:`.preprocess`) and the class parser
(:mod:`.classes`). :func:`parse` and :func:`load` are strict (the first problem
raises :class:`ConfigError`); :func:`skeleton_pairs_located` reads a skeleton leniently,
for the addon checker, which reports every problem and goes on.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from .classes import ConfigClass, ConfigError, Property, Value, parse_mapped
from .preprocess import Loc, Preprocessor, relative_resolver

__all__ = ["ConfigClass", "ConfigError", "Property", "Value", "load", "parse",
           "skeleton_bones", "skeleton_names", "skeleton_pairs_located"]


def _strict(pre: Preprocessor, path: Path, text: str | None) -> ConfigClass:
    mapped = pre.run(path, text)
    root, errors = parse_mapped(mapped, path=str(path))
    problems = [ConfigError(p.message, path=p.loc.file, line=p.loc.line, column=p.loc.column,
                            code=p.code) for p in pre.problems]
    if problems or errors:
        raise (problems + errors)[0]
    return root


def parse(text: str, path: str = "<string>") -> ConfigClass:
    """Config text as an unnamed root class (includes relative to ``path``'s folder);
    raises :class:`ConfigError` at the first problem."""
    return _strict(Preprocessor(relative_resolver), Path(path), text)


def load(path: str | os.PathLike[str]) -> ConfigClass:
    """A config file (with what it includes) as an unnamed root class; strict."""
    return _strict(Preprocessor(relative_resolver), Path(path), None)


# --- CfgSkeletons -------------------------------------------------------------------------


class SkeletonProblem(NamedTuple):
    code: str  # RTM703 (unknown skeletonInherit), RTM704 (odd), RTM705 (loop), RTM708
    # (skeletonInherit of a class only declared here: defined outside), RTM710
    loc: Loc
    message: str


#: A skeleton outside this CfgSkeletons by name: its bones, or None if there is none.
Outside = Callable[[str], "list[tuple[str, str]] | None"]


def skeleton_pairs_located(skeletons: ConfigClass, cls: ConfigClass, outside: Outside | None = None
                           ) -> tuple[list[tuple[str, str, Loc]], list[SkeletonProblem]]:
    """The (bone, parent, where) of skeleton class ``cls`` of ``skeletons``: those of
    the skeleton ``skeletonInherit`` names (in this CfgSkeletons, else ``outside``),
    then its own ``skeletonBones``; both properties follow ``class B: A``, and a class
    inheriting one only declared here (``class A;``) without bones of its own has A's,
    from ``outside``. An odd list is read as pairs with the last name a root (RTM704).
    Never raises."""
    problems: list[SkeletonProblem] = []
    chain: list[str] = []
    node: ConfigClass | None = cls
    layers: list[list[tuple[str, str, Loc]]] = []
    while node is not None:
        chain.append(node.name.lower())
        layers.append(_own_pairs(node, problems))
        declared = _declared_base(node)
        if declared is not None and outside is not None and node.lookup("skeletonBones") is None:
            # ``class Mine: OFP2_ManSkeleton {};`` after ``class OFP2_ManSkeleton;``: the
            # bones are that outside skeleton's (its pivotsModel alone is changed)
            found = outside(declared.name)
            if found is None:
                problems.append(SkeletonProblem(
                    "RTM708", node.loc, f"{node.name!r} inherits class {declared.name!r}, "
                                        f"declared here (class {declared.name};) but defined "
                                        "outside the checked tree; its bones are not known, so "
                                        "the skeleton is not checked against"))
                break
            layers.append([(bone, parent, declared.loc) for bone, parent in found])
        inherit = node.get("skeletonInherit", "")
        where = node.lookup("skeletonInherit")
        loc = where.value_loc if where is not None else node.loc
        if not isinstance(inherit, str):
            problems.append(SkeletonProblem("RTM710", loc, f"skeletonInherit of {node.name!r} "
                                                           "is not a string"))
            break
        if not inherit:
            break
        if inherit.lower() in chain:
            problems.append(SkeletonProblem("RTM705", loc, "skeletonInherit loops: "
                                            + " -> ".join(chain + [inherit.lower()])))
            break
        base = skeletons.find_class(inherit)
        if base is None or not base.defined:
            found = outside(inherit) if outside is not None else None
            if found is None and base is not None:  # ``class Vehicle;``: another model.cfg's
                problems.append(SkeletonProblem(
                    "RTM708", loc, f"skeletonInherit {inherit!r} of {node.name!r} is declared "
                                   f"here (class {base.name};) but defined outside the checked "
                                   "tree; its bones are not known, so the skeleton is not "
                                   "checked against"))
            elif found is None:
                problems.append(SkeletonProblem(
                    "RTM703", loc, f"skeletonInherit {inherit!r} of {node.name!r} names no "
                                   "class defined in CfgSkeletons"))
            else:
                layers.append([(bone, parent, loc) for bone, parent in found])
            break
        node = base
    return [triple for layer in reversed(layers) for triple in layer], problems


def _declared_base(cls: ConfigClass) -> ConfigClass | None:
    """The class ``cls`` inherits (``class B: A``) that is only declared in this
    CfgSkeletons (``class A;``): defined outside it, its properties are not known."""
    return next((c for c in cls.ancestors() if not c.defined), None)


def _own_pairs(cls: ConfigClass, problems: list[SkeletonProblem]) -> list[tuple[str, str, Loc]]:
    own = cls.get("skeletonBones", [])
    prop = cls.lookup("skeletonBones")
    loc = prop.value_loc if prop is not None else cls.loc
    names = [b for b in own if isinstance(b, str)] if isinstance(own, list) else []
    located = prop is not None and isinstance(own, list) and len(names) == len(own)
    if prop is not None and not located:
        problems.append(SkeletonProblem("RTM710", loc, f"skeletonBones of {cls.name!r} is not "
                                                       "an array of strings"))
    if len(names) % 2:
        problems.append(SkeletonProblem("RTM704", loc, _odd_message(cls.name, names)))
        names = names + [""]
    return [(names[i], names[i + 1], prop.item_loc(i) if located and prop is not None else loc)
            for i in range(0, len(names) - 1, 2)]


def _odd_message(name: str, names: list[str]) -> str:
    """Which names look unparented: from the first pair whose parent is neither empty
    nor a bone the list names, the pairing has slipped."""
    bones = {b.lower() for b in names[0::2]}
    start = len(names) - 1
    for i in range(1, len(names), 2):
        if names[i] and names[i].lower() not in bones:
            start = i - 1
            break
    tail = ", ".join(repr(n) for n in names[start:])
    return (f"skeletonBones of {name!r} holds an odd number of names ({len(names)}); it lists "
            f"bone, parent pairs. These look unparented: {tail}. Read as pairs with the last "
            f"name a root")


def _cfg_skeletons(root: ConfigClass, path: str) -> ConfigClass:
    skeletons = root.find_class("CfgSkeletons")
    if skeletons is None or not skeletons.defined:
        raise ConfigError("no class CfgSkeletons in the file", path=path)
    return skeletons


def skeleton_names(root: ConfigClass, path: str = "<string>") -> list[str]:
    """The classes defined in ``CfgSkeletons``, in file order."""
    return [c.name for c in _cfg_skeletons(root, path).classes() if c.defined]


def skeleton_bones(
    root: ConfigClass, name: str, path: str = "<string>", outside: Outside | None = None
) -> tuple[str, list[tuple[str, str]]]:
    """``(class name as spelled, [(bone, parent), ...])`` of one skeleton, one it inherits
    from outside the file found by ``outside`` (the built-ins); raises
    :class:`ConfigError` on a problem other than an odd list (RTM704, read as pairs
    with the last name a root)."""
    skeletons = _cfg_skeletons(root, path)
    cls = skeletons.find_class(name)
    if cls is None or not cls.defined:
        raise ConfigError(
            f"no skeleton {name!r} in CfgSkeletons; it defines: "
            f"{', '.join(skeleton_names(root, path)) or 'none'}",
            path=path,
        )
    triples, problems = skeleton_pairs_located(skeletons, cls, outside)
    for p in problems:
        if p.code != "RTM704":
            raise ConfigError(p.message, path=p.loc.file, line=p.loc.line, column=p.loc.column,
                              code=p.code)
    return cls.name, [(bone, parent) for bone, parent, _ in triples]
