"""Which files a check covers: paths, folders and globs expanded."""

from __future__ import annotations

import errno
import glob
import os
from collections.abc import Iterable
from pathlib import Path


def is_rtm(path: Path) -> bool:
    # not is_file(): a dangling link is listed, then reported as unreadable
    return path.suffix.lower() == ".rtm" and not path.is_dir()


def expand(paths: Iterable[str]) -> list[str]:
    """Files named, found in folders (recursively, ``*.rtm`` in any case) or
    matched by globs, in order, each once. A path that names nothing raises
    FileNotFoundError."""
    found: dict[str, None] = {}
    for arg in paths:
        if os.path.isdir(arg):
            hits = sorted(str(p) for p in Path(arg).rglob("*") if is_rtm(p))
        elif os.path.exists(arg):
            hits = [arg]
        else:
            hits = sorted(glob.glob(arg, recursive=True)) if glob.has_magic(arg) else []
            hits = [h for h in hits if os.path.isfile(h)]
            if not hits:
                raise FileNotFoundError(errno.ENOENT, "no such file, folder or match", arg)
        found.update(dict.fromkeys(hits))
    return list(found)
