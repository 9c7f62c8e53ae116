"""Skeletons: named bone hierarchies, matched ignoring case as the game does."""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Sequence
from functools import cache, lru_cache
from pathlib import Path

import numpy as np
import numpy.typing as npt

from .errors import RtmError

#: The game's default character skeleton: what binarised files are converted through,
#: and pictures drawn with, when nothing else says which.
DEFAULT_SKELETON = "OFP2_ManSkeleton"
#: Builtin skeletons: lower-case name -> (name, package data file).
_BUILTINS = {DEFAULT_SKELETON.lower(): (DEFAULT_SKELETON, "ofp2_manskeleton.tsv")}

#: ``model.cfg:Class`` in ``--skeleton``; the class part cannot hold a path separator,
#: so a Windows drive letter (``C:\\...``) is not taken for one.
_PATH_CLASS = re.compile(r"(?P<path>.+):(?P<cls>[A-Za-z_][A-Za-z0-9_]*)")


class SkeletonError(RtmError):
    """A skeleton that is not a tree of uniquely named bones, or one that cannot be found."""


class Skeleton:
    """An immutable bone hierarchy.

    ``bones`` are (bone, parent) pairs, parent ``""`` or ``None`` for a root. The bones
    keep their input order unless a child comes before its parent; then they are
    reordered so that parents always come first.
    """

    __slots__ = ("name", "bones", "parents", "parent_indices", "_index")

    name: str
    bones: tuple[str, ...]
    parents: tuple[str | None, ...]
    parent_indices: npt.NDArray[np.intp]
    _index: dict[str, int]

    def __init__(self, name: str, bones: Iterable[tuple[str, str | None]]) -> None:
        parent_of: dict[str, str | None] = {}  # lower bone -> lower parent
        spelling: dict[str, str] = {}
        for bone, parent in bones:
            if not bone:
                raise SkeletonError(f"skeleton {name!r}: an empty bone name")
            key = bone.lower()
            if key in spelling:
                raise SkeletonError(f"skeleton {name!r}: bone {bone!r} is listed twice "
                                    f"(as {spelling[key]!r}; names are compared ignoring case)")
            spelling[key] = bone
            parent_of[key] = parent.lower() if parent else None
        for key, parent in parent_of.items():
            if parent is not None and parent not in parent_of:
                raise SkeletonError(f"skeleton {name!r}: the parent {parent!r} of bone "
                                    f"{spelling[key]!r} is not a bone of the skeleton")
        order = _parents_first(parent_of, spelling, name)
        index = {key: i for i, key in enumerate(order)}
        parents = [parent_of[key] for key in order]
        self._set(
            name=name,
            bones=tuple(spelling[key] for key in order),
            parents=tuple(None if p is None else spelling[p] for p in parents),
            parent_indices=_frozen(np.array([-1 if p is None else index[p] for p in parents],
                                            dtype=np.intp)),
            _index=index,
        )

    def _set(self, **values: object) -> None:
        for attr, value in values.items():
            object.__setattr__(self, attr, value)

    def __setattr__(self, attr: str, value: object) -> None:
        raise AttributeError(f"Skeleton is immutable; cannot set {attr!r}")

    def __delattr__(self, attr: str) -> None:
        raise AttributeError(f"Skeleton is immutable; cannot delete {attr!r}")

    def __len__(self) -> int:
        return len(self.bones)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name.lower() in self._index

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Skeleton):
            return NotImplemented
        return (self.name, self.bones, self.parents) == (other.name, other.bones, other.parents)

    def __hash__(self) -> int:
        return hash((self.name, self.bones, self.parents))

    def __repr__(self) -> str:
        return f"<Skeleton {self.name!r}: {len(self)} bones>"

    def index(self, name: str) -> int:
        """The position of a bone, ignoring case; KeyError when it is not one."""
        try:
            return self._index[name.lower()]
        except KeyError:
            raise KeyError(f"no bone {name!r} in skeleton {self.name!r}") from None

    def indices(self, names: Sequence[str]) -> npt.NDArray[np.intp]:
        """Each name's position (ignoring case), -1 where the skeleton lacks it;
        in bulk, for files of many names."""
        return _indices(self, tuple(names)).copy()

    def canonical(self, name: str) -> str | None:
        """The skeleton's spelling of ``name`` (matched ignoring case), or None."""
        i = self._index.get(name.lower())
        return None if i is None else self.bones[i]

    def lower(self) -> Skeleton:
        """The same skeleton with lower-case bone names, as binarised files spell them."""
        pairs = zip(self.bones, self.parents)
        return Skeleton(self.name, ((b.lower(), p and p.lower()) for b, p in pairs))

    def __reduce__(self) -> tuple[type[Skeleton], tuple[str, list[tuple[str, str | None]]]]:
        # Rebuilt through __init__ (the slots are read-only), e.g. for worker processes.
        return Skeleton, (self.name, list(zip(self.bones, self.parents)))

    @classmethod
    def repaired(cls, name: str, bones: Iterable[tuple[str, str | None]]
                 ) -> tuple[Skeleton, list[tuple[str, int, str]]]:
        """A skeleton even from pairs that make no tree, as the game reads them: an
        empty or repeated bone is skipped, a parent that is no bone (RTM706) or that
        closes a loop (RTM705) makes a root. Also the problems: (code, index of the
        pair, message)."""
        problems: list[tuple[str, int, str]] = []
        parent_of: dict[str, str] = {}
        spelled: dict[str, str] = {}
        index: dict[str, int] = {}
        for i, (bone, parent) in enumerate(bones):
            if bone and bone.lower() not in parent_of:
                parent_of[bone.lower()] = (parent or "").lower()
                spelled[bone.lower()] = bone
                index[bone.lower()] = i
        for key, parent in parent_of.items():
            if parent and parent not in parent_of:
                problems.append(("RTM706", index[key], f"the parent {parent!r} of bone "
                                 f"{spelled[key]!r} is not a bone of the skeleton {name!r}; "
                                 "read as a root"))
                parent_of[key] = ""
        done: set[str] = set()
        for key in parent_of:
            chain: list[str] = []
            node = key
            while node and node not in done:
                if node in chain:
                    loop = chain[chain.index(node):] + [node]
                    problems.append(("RTM705", index[node], f"the bone parents of skeleton "
                                     f"{name!r} loop: {' -> '.join(spelled[k] for k in loop)}; "
                                     f"{spelled[node]!r} read as a root"))
                    parent_of[node] = ""
                    break
                chain.append(node)
                node = parent_of[node]
            done.update(chain)
        pairs = ((spelled[k], spelled[p] if p else None) for k, p in parent_of.items())
        return cls(name, pairs), problems

    @classmethod
    def builtin(cls, name: str) -> Skeleton:
        """A skeleton shipped with rtmschema, by name ignoring case."""
        try:
            return _load_builtin(name.lower())
        except KeyError:
            raise SkeletonError(f"no builtin skeleton {name!r}; there are: "
                                f"{', '.join(cls.builtin_names())}") from None

    @classmethod
    def builtin_pairs(cls, name: str) -> list[tuple[str, str]] | None:
        """A built-in skeleton's (bone, parent) pairs as a model.cfg lists them (parent ""
        for a root), or None when there is none by that name: what a model.cfg's
        ``skeletonInherit`` of it (``class OFP2_ManSkeleton;`` declared there) inherits."""
        try:
            builtin = cls.builtin(name)
        except SkeletonError:
            return None
        return list(zip(builtin.bones, (p or "" for p in builtin.parents)))

    @staticmethod
    def builtin_names() -> tuple[str, ...]:
        return tuple(spelled for spelled, _ in _BUILTINS.values())

    @classmethod
    def from_model_cfg(cls, path: str | os.PathLike[str], name: str | None = None) -> Skeleton:
        """A skeleton from the ``CfgSkeletons`` of a model.cfg.

        ``name`` is the skeleton class; without it the file must define exactly one
        skeleton with bones (empty ones such as the usual ``Default`` do not count).
        """
        from .config import modelcfg  # the config reader, for this only: a check starts sooner

        where = os.fspath(path)
        root = modelcfg.load(path)
        if name is None:
            names = modelcfg.skeleton_names(root, where)
            with_bones = [n for n in names
                          if modelcfg.skeleton_bones(root, n, where, cls.builtin_pairs)[1]]
            if len(with_bones) != 1:
                raise SkeletonError(f"{where}: name the skeleton class (model.cfg:Class); "
                                    f"CfgSkeletons defines: {', '.join(names) or 'none'}")
            name = with_bones[0]
        # a skeleton inheriting a built-in has its bones, as in a checked folder
        spelled, pairs = modelcfg.skeleton_bones(root, name, where, cls.builtin_pairs)
        # as the game reads it: a checked folder reports its problems (RTM704-RTM706)
        return cls.repaired(spelled, pairs)[0]

    @classmethod
    def resolve(cls, spec: str | os.PathLike[str] | Skeleton) -> Skeleton:
        """The skeleton for ``--skeleton NAME|model.cfg[:Class]``: a builtin name, or a
        path (a str or a path object) to a model.cfg with an optional ``:Class``."""
        if isinstance(spec, Skeleton):
            return spec
        if isinstance(spec, os.PathLike):
            spec = os.fspath(spec)
        if not isinstance(spec, str):
            raise TypeError(f"a skeleton is a Skeleton, a builtin name or a model.cfg path, "
                            f"not {type(spec).__name__}")
        if spec.lower() in _BUILTINS:
            return cls.builtin(spec)
        match = _PATH_CLASS.fullmatch(spec)
        if Path(spec).is_file() or match is None:
            path, name = spec, None
        else:
            path, name = match["path"], match["cls"]
        head, colon, tail = spec.rpartition(":")
        if match is None and colon and Path(head).is_file():  # the file is there, the class not
            raise SkeletonError(f"skeleton {spec!r}: {tail!r} after ':' is not a class name "
                                "(model.cfg:Class)")
        if not Path(path).is_file():
            raise SkeletonError(f"skeleton {spec!r} is neither a builtin "
                                f"({', '.join(cls.builtin_names())}) nor a model.cfg file")
        return cls.from_model_cfg(path, name)


def _parents_first(parent_of: dict[str, str | None], spelling: dict[str, str],
                   name: str) -> list[str]:
    """The bones in input order, except that each one's ancestors are moved before it."""
    order: list[str] = []
    placed: set[str] = set()
    for key in parent_of:
        chain: list[str] = []  # key and its ancestors not yet placed, child first
        node: str | None = key
        while node is not None and node not in placed:
            if node in chain:
                loop = chain[chain.index(node):] + [node]
                raise SkeletonError(f"skeleton {name!r}: the parents form a cycle (bone -> parent): "
                                    f"{' -> '.join(spelling[k] for k in loop)}")
            chain.append(node)
            node = parent_of[node]
        order.extend(reversed(chain))
        placed.update(chain)
    return order


def _frozen(array: npt.NDArray[np.intp]) -> npt.NDArray[np.intp]:
    array.flags.writeable = False
    return array


@cache
def _load_builtin(key: str) -> Skeleton:
    spelled, filename = _BUILTINS[key]
    text = (Path(__file__).parent / "data" / filename).read_text(encoding="utf-8")
    rows = [line.split("\t") for line in text.splitlines()[1:] if line]  # after the header
    return Skeleton(spelled, ((row[0], row[1] if len(row) > 1 else None) for row in rows))


@lru_cache(maxsize=256)
def _indices(skeleton: Skeleton, names: tuple[str, ...]) -> npt.NDArray[np.intp]:
    """:meth:`Skeleton.indices`, kept: the files of a game share a few bone lists.
    Each distinct name is looked up once: files of many names repeat them."""
    table = {name: skeleton._index.get(name.lower(), -1) for name in set(names)}
    return np.fromiter(map(table.__getitem__, names), np.intp, len(names))
