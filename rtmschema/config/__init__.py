"""The game's config files: the preprocessor (:mod:`.preprocess`), the class language
(:mod:`.classes`), ``model.cfg`` skeletons (:mod:`.modelcfg`), addon roots and game paths
(:mod:`.addon`), and what an addon's configs say about its animations (:mod:`.model`).

:func:`load` reads one config on its own (raising its first problem; :func:`read`
returns them all)::

    root, problems = rtmschema.config.read("MFR_Dogs/config.cpp")
    moves = root.find_class("CfgMovesDogs")
    moves.get("skeletonName"), moves.lookup("skeletonName").loc   # value, file:line:column
"""

from __future__ import annotations

import os
from pathlib import Path

from ..folders import Paths
from .addon import Tree
from .classes import ConfigClass, ConfigError, Property, parse_mapped
from .preprocess import Loc, Preprocessor

__all__ = ["ConfigClass", "ConfigError", "Loc", "Property", "load", "read"]


def read(path: str | os.PathLike[str], folders: Paths | None = None
         ) -> tuple[ConfigClass, list[ConfigError]]:
    """A config file with what it includes (relative paths, and game paths into the
    addons under ``folders``, by default the addon it is in and those beside it) as an
    unnamed root class, inheritance resolved, every class and value with its
    :class:`Loc`; and every problem met (the reading goes on after each)."""
    path = Path(path)
    tree = Tree.around(path) if folders is None else Tree.find(folders)
    pre = Preprocessor(tree.resolve_include)
    mapped = pre.run(path)
    problems = [ConfigError(p.message, path=p.loc.file, line=p.loc.line, column=p.loc.column,
                            code=p.code) for p in pre.problems]
    root, errors = parse_mapped(mapped, path=str(path), macros_missing=bool(pre.unread))
    return root, problems + errors


def load(path: str | os.PathLike[str], folders: Paths | None = None
         ) -> ConfigClass:
    """:func:`read`, raising the first error as :class:`ConfigError` (an include outside
    the addons, RTM708, is not one: it is left out)."""
    root, problems = read(path, folders)
    errors = [p for p in problems if p.code != "RTM708"]
    if errors:
        raise errors[0]
    return root
