"""Which files a check covers: paths, folders and globs expanded."""

from __future__ import annotations

import errno
import glob
import os
from collections.abc import Callable, Iterable
from pathlib import Path


def is_rtm(path: Path) -> bool:
    # not is_file(): a dangling link is listed, then reported as unreadable
    return path.suffix.lower() == ".rtm" and not path.is_dir()


def _never(path: str) -> bool:
    return False


def _walk(folder: str, excluded: Callable[[str], bool]) -> list[str]:
    """The ``*.rtm`` files (any case) under ``folder``, not entering excluded folders."""
    found = []
    for root, dirs, names in os.walk(folder):
        dirs[:] = [d for d in dirs if not excluded(os.path.join(root, d))]
        found += [p for p in (str(Path(root, n)) for n in names)
                  if is_rtm(Path(p)) and not excluded(p)]
    return sorted(found)


def expand(paths: Iterable[str], excluded: Callable[[str], bool] = _never,
           force_exclude: bool = False) -> list[str]:
    """Files named, found in folders (recursively, ``*.rtm`` in any case) or
    matched by globs (a folder matched is searched), in order, each once.
    ``excluded`` paths are left out of folders and globs, and out of the paths
    named only with ``force_exclude``. A path that names nothing raises
    FileNotFoundError."""
    found: dict[str, None] = {}
    for arg in paths:
        if os.path.isdir(arg):
            hits = [] if force_exclude and excluded(arg) else _walk(arg, excluded)
        elif os.path.lexists(arg):
            hits = [] if force_exclude and excluded(arg) else [arg]
        else:
            matched = sorted(glob.glob(arg, recursive=True)) if glob.has_magic(arg) else []
            if not matched:
                raise FileNotFoundError(errno.ENOENT, "no such file, folder or match", arg)
            hits = [h for m in matched if not excluded(m)
                    for h in (_walk(m, excluded) if os.path.isdir(m) else [m])]
        found.update(dict.fromkeys(hits))
    return list(found)
