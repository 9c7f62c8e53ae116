"""Folders walked as a check walks them, for its animations and its configs alike.

Every folder at or below a root, each before what it holds and in name order.
Symlinked folders are followed (modders link addons into a work drive), each
folder once: one reached again, by a loop or a second link, is noted and not
entered again. The system's own folders (``/proc``, ``/sys``, ``/dev``: no
animation lives there, and walking ``/proc`` takes minutes) are noted and not
searched, however they are reached; nor is a link up the tree, to a folder that
holds the root (a Wine prefix's ``dosdevices/z:`` leads to ``/``). The walk keeps
an explicit stack, never recursion.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import NamedTuple

from .display import shown


#: Paths to search: one path, or any iterable of them.
Paths = str | os.PathLike[str] | Iterable[str | os.PathLike[str]]


def path_list(paths: Paths) -> list[str | os.PathLike[str]]:
    """``paths`` as a list, one path (a str or a path object) as a list of one, never
    its characters: ``"/work/anims"`` iterated is ``"/"``, ``"w"``, ..., and ``"/"``
    is the whole file system."""
    if isinstance(paths, str | os.PathLike):
        return [paths]
    found = [paths] if isinstance(paths, bytes) else list(paths)
    odd = [p for p in found if not isinstance(p, str | os.PathLike)]
    if odd:
        raise TypeError(f"expected paths as str or path objects, got {odd[0]!r}")
    return found


class Listing(NamedTuple):
    """One folder: what it holds besides folders, by name, or why it could not be listed."""

    folder: Path
    entries: list[os.DirEntry[str]]
    error: OSError | None = None


def never(path: str) -> bool:
    """Excludes nothing (the default ``excluded``)."""
    return False


#: The system's own folders, where they exist.
SYSTEM = tuple(p for p in ("/proc", "/sys", "/dev") if os.path.isdir(p))


def real(path: str | os.PathLike[str]) -> Path:
    """``path`` with its links followed as far as they go: a link loop is left as it
    is (``Path.resolve`` raises there)."""
    return Path(os.path.realpath(path))


def named_like(folder: Path, given: str | os.PathLike[str]) -> Path:
    """A folder found by its real path, named as the user named ``given``, a path that
    leads into or near it: below the nearest folder on the way to ``given`` that holds
    it (``mod/include`` for ``folder`` /home/me/mod/include and ``given`` mod/addons/a),
    else relative to the working folder when ``given`` is, else as it is. The files found
    in it are then shown as those of a folder the user named are (a header found by game
    path beside ``mod/addons/a`` is ``mod/addons/main/x.hpp``, not an absolute path)."""
    given = Path(given)
    for above in (given, *given.parents):
        at = real(above)
        if folder.is_relative_to(at):
            return above / folder.relative_to(at)
    if given.is_absolute():
        return folder
    try:
        return Path(os.path.relpath(folder))
    except ValueError:  # on another drive than the working folder (Windows)
        return folder


def _system(target: str) -> str | None:
    """The system folder a folder's real path is in, if it is."""
    return next((s for s in SYSTEM if target == s or target.startswith(s + os.sep)), None)


def _system_note(path: Path, system: str) -> str:
    return f"{shown(str(path))}: the system's {system}, where no animation is: not searched"


def _again(path: Path, first: str) -> str:
    how = "a symlink loop" if Path(first) in path.parents else "reached again"
    return f"{shown(str(path))}: {how}: the folder {shown(first)} is searched once; not followed"


def walk(root: str | os.PathLike[str], notes: list[str] | None = None,
         excluded: Callable[[str], bool] = never,
         searched: dict[tuple[int, int], str] | None = None) -> Iterator[Listing]:
    """A :class:`Listing` of ``root`` and of every folder below it, parents first.
    ``excluded`` paths are neither listed nor entered; a folder reached again is
    told in ``notes``. ``searched`` (device and inode -> path) holds the folders
    earlier walks of the same run searched, which this one does not search again.
    A root that cannot be looked at is one listing with its error."""
    try:
        top = os.stat(root)
    except OSError as exc:
        yield Listing(Path(root), [], exc)
        return
    searched = {} if searched is None else searched
    first = searched.setdefault((top.st_dev, top.st_ino), str(root))
    top_real = str(real(root))
    system = _system(top_real)
    if first != str(root) or system is not None:
        if notes is not None:
            notes.append(_again(Path(root), first) if system is None
                         else _system_note(Path(root), system))
        return
    # each folder with its real path: a system folder is known however it is reached
    # (a link to / leads to the real /proc)
    stack = [(Path(root), top_real)]
    while stack:
        folder, folder_real = stack.pop()
        try:
            entries = sorted(os.scandir(folder), key=lambda e: e.name)
        except OSError as exc:
            yield Listing(folder, [], exc)
            continue
        files, below, unlisted = [], [], []
        for entry in entries:
            path = folder / entry.name
            if excluded(str(path)):
                continue
            try:
                is_folder = entry.is_dir()  # follows symlinks
            except OSError:  # a link loop, a link into what cannot be looked at: a file,
                is_folder = False  # whose reading says why
            if not is_folder:
                files.append(entry)
                continue
            try:
                info = entry.stat()
            except OSError as exc:  # a path too long to look at: said, not passed over
                unlisted.append(Listing(path, [], exc))
                continue
            linked = entry.is_symlink()
            target = str(real(path)) if linked else os.path.join(folder_real, entry.name)
            system = _system(target)
            if system is not None:
                if notes is not None:
                    notes.append(_system_note(path, system))
                continue
            if linked and top_real.startswith(os.path.join(target, "")):
                # a link up the tree (Wine's dosdevices/z: -> /) would search all that holds it
                if notes is not None:
                    notes.append(f"{shown(str(path))}: a link to {shown(target)}, which holds "
                                 f"{shown(str(root))}: not followed")
                continue
            first = searched.setdefault((info.st_dev, info.st_ino), str(path))
            if first != str(path):
                if notes is not None:
                    notes.append(_again(path, first))
                continue
            below.append((path, target))
        yield Listing(folder, files)
        yield from unlisted
        stack.extend(reversed(below))
