"""Which files a check reads: paths, folders and globs expanded to files, and each
file read within a size limit.

Only regular files are read as animations from folders and globs (a FIFO
would block the run, a device never end); one found there is reported and
skipped. A path named on the command line is read whatever it is (``/dev/stdin``,
a pipe), within the size limit. Symlinked folders are followed once: a folder
reached again (a loop, or two links to it) is noted and not searched again.
Folders are walked with an explicit stack, never by recursion. Excluded paths
(``check``'s ``exclude`` settings) are left out of folders and globs, and out of
the paths named only with ``force_exclude``.
"""

from __future__ import annotations

import errno
import glob
import os
import re
import stat
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from .. import folders
from ..folders import never
from ..globs import name_piece
from ..fileio import kind, read_limited, read_regular

#: The extension searched for in folders (in any case).
SUFFIX = ".rtm"
#: A named input ``-``: standard input.
STDIN = "-"


@dataclass(frozen=True)
class Input:
    """One file to read. ``named``: given on the command line itself (not found in
    a folder or by a glob); ``error``: why it cannot be read, found before reading."""

    path: str
    named: bool
    error: str | None = None


def _found(path: str) -> Input:
    """A file found in a folder or by a glob: regular, or reported and skipped."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return Input(path, False)  # a dangling link: reading it says why
    if stat.S_ISREG(mode):
        return Input(path, False)
    return Input(path, False, f"{kind(mode)}, not a regular file: skipped")


Excluded = Callable[[str], bool]


def _search(root: str, notes: list[str], wanted: Callable[[Path], bool],
            excluded: Excluded = never, searched: dict[tuple[int, int], str] | None = None
            ) -> list[Input]:
    """Every file under ``root`` that is ``wanted`` and not ``excluded``, sorted
    (:func:`rtmschema.folders.walk`: symlinked folders followed once, excluded
    folders not entered, and those in ``searched`` not searched again)."""
    hits = []
    for listing in folders.walk(root, notes, excluded, searched):
        if listing.error is not None:
            hits.append(Input(str(listing.folder), False,
                              f"cannot list the folder: {listing.error.strerror}"))
        for entry in listing.entries:
            path = listing.folder / entry.name
            if wanted(path):
                hits.append(_found(str(path)))
    hits.sort(key=lambda i: i.path)
    return hits


def is_rtm(path: Path) -> bool:
    return path.name.lower().endswith(SUFFIX)


def _component(part: str) -> str:
    """One path component of a glob as a regex; like :mod:`glob`, a wildcard does not
    match a leading dot unless the pattern starts with one."""
    out = "" if part.startswith(".") else r"(?!\.)"
    i = 0
    while i < len(part):
        regex, i = name_piece(part, i)
        out += regex
    return out


def _glob(pattern: str, notes: list[str], excluded: Excluded) -> list[Input]:
    """The files a glob matches (a folder it matches is searched). One with ``**``
    is matched while walking its fixed leading folder as a folder is searched (glob
    itself would follow a symlink loop down to the system's limit, once per loop
    and level)."""
    parts = Path(pattern).parts
    if "**" not in parts:
        return [i for h in sorted(glob.glob(pattern)) if not excluded(h)
                for i in (_search(h, notes, is_rtm, excluded) if os.path.isdir(h)
                          else [_found(h)])]
    fixed = next(i for i, part in enumerate(parts) if glob.has_magic(part))
    root = str(Path(*parts[:fixed])) if fixed else "."
    regex = ""
    for i, part in enumerate(parts[fixed:], fixed):
        last = i == len(parts) - 1
        if part == "**":
            regex += r"(?:(?!\.)[^/]*/)*" + (r"(?!\.)[^/]+" if last else "")
        else:
            regex += _component(part) + ("" if last else "/")
    match = re.compile(regex, re.DOTALL).fullmatch
    if not os.path.isdir(root):
        return []
    return _search(root, notes, lambda path: match(path.relative_to(root).as_posix()) is not None,
                   excluded)


def expand(paths: Iterable[str], excluded: Excluded = never, force_exclude: bool = False
           ) -> tuple[list[Input], list[str]]:
    """The files to read for ``paths`` (files, folders searched for ``*.rtm``,
    globs), in order, each once; and notes on what was not followed. ``excluded``
    paths are left out of folders and globs, and out of the paths named only with
    ``force_exclude``. A path that names nothing, or cannot be looked at, is an
    :class:`Input` with an error: every other path is still expanded."""
    found: dict[str, Input] = {}
    notes: list[str] = []
    searched: dict[tuple[int, int], str] = {}  # a folder named twice (through a link) once
    for arg in paths:
        if force_exclude and excluded(arg):
            continue
        try:
            mode = os.stat(arg).st_mode
        except OSError as exc:
            if exc.errno == errno.ENOENT and glob.has_magic(arg):
                hits = _glob(arg, notes, excluded)
                if hits:
                    found.update((_key(i.path), i) for i in hits if _key(i.path) not in found)
                    continue
                why = "no such file, folder or match"
            elif exc.errno == errno.ENOENT:
                why = ("a symlink to nothing" if os.path.islink(arg)
                       else "no such file or folder")
            elif exc.errno == errno.ELOOP:
                why = "a symlink loop (too many levels of symbolic links)"
            else:
                why = exc.strerror or str(exc)
            found.setdefault(_key(arg), Input(arg, True, why))
            continue
        hits = (_search(arg, notes, is_rtm, excluded, searched) if stat.S_ISDIR(mode)
                else [Input(arg, True)])
        found.update((_key(i.path), i) for i in hits if _key(i.path) not in found)
    return list(found.values()), notes


def _key(path: str) -> str:
    """What makes two names of a file one: ``./a.rtm`` is ``a.rtm``, ``anims//a.rtm`` is
    ``anims/a.rtm`` (not ``x/../a.rtm``: ``x`` may be a link elsewhere); ``-`` stays."""
    return path if path == STDIN else str(Path(path))


def read_input(item: Input, limit: int) -> bytes:
    """The bytes of ``item``, at most ``limit`` of them
    (:class:`~rtmschema.fileio.FileTooLargeError` beyond). A file found in a
    folder is opened without waiting (a FIFO swapped in since it was listed
    never blocks) and read only if it is a regular file. ``-`` is stdin."""
    if item.path == STDIN and item.named:
        return read_limited(sys.stdin.buffer, limit)
    if not item.named:
        return read_regular(item.path, limit)
    with open(item.path, "rb") as f:
        return read_limited(f, limit)
