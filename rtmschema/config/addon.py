"""Addons as the game sees them: roots, prefixes and game paths.

An addon root is a folder with a ``config.cpp``; a ``config.cpp`` below one belongs
to it, as in a PBO. Its prefix comes from a ``$PBOPREFIX$`` file (or the other names
packers read it under: ``$PBOPREFIX$.txt``, Mikero's ``pboprefix.txt``, PBO Manager's
``$PREFIX$``), else the folder's name. A game path (``\\MFR_Dogs\\anims\\Walk.rtm``) names a file
of the root whose prefix it starts with: case-insensitive, backslashed, with or
without the leading ``\\``; roots that share a prefix are read one at a time
(:meth:`Tree.layers`), as the game loads one of them. When no prefix matches, a root also answers to its
CfgPatches class names (the PBO's name, usually), and a path whose rest (after its first
part, or after the root folder's name: ``\\mymod\\anims\\x.rtm`` of a folder ``anims``
packed from the P: drive) names a file of exactly one root is taken as that root's:
repositories name folders otherwise than the PBO. A project built with HEMTT keeps the headers of other mods it includes (CBA's
``\\x\\cba\\addons\\main\\script_macros_common.hpp``) in an ``include`` folder beside its
``addons`` folder, at their game paths (HEMTT mounts ``<project>/include`` as a layer
over the project): an include that a file of the project's ``addons``, ``optionals``
(or ``include``) folder makes is read from there, and only such an include; no other folder named
``include`` is one. An include by game path that none of these answers is looked for
in the addons beside the one that makes it, when their folder is not checked (one addon
of a mod checked alone: its headers come from the mod's main addon). Any other path (the
game's own ``\\A3\\...``) is outside the checked tree.
"""

from __future__ import annotations

import os
import posixpath
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import NamedTuple

from ..fileio import open_regular, reason
from ..folders import Paths, named_like, path_list, real, walk as walk_folders

#: The names of the file holding a PBO's prefix, in lower case, the first found read
#: (the BI wiki's "PBOPREFIX" page names the last two: Mikero's tools, PBO Manager).
PREFIX_FILES = ("$pboprefix$", "$pboprefix$.txt", "pboprefix.txt", "$prefix$")
#: HEMTT's folder of headers by game path, beside a project's ``addons`` folder.
INCLUDE_FOLDER = "include"
#: The folders of a HEMTT project whose addons it builds (its "optional mod folders" too),
#: with that include folder as a layer.
BUILT_FOLDERS = ("addons", "optionals", INCLUDE_FOLDER)


def _walk(folder: Path) -> Iterator[tuple[Path, list[str]]]:
    """Every folder under ``folder`` with its file names, as the animations are
    found (:func:`rtmschema.folders.walk`: symlinked folders followed once)."""
    for listing in walk_folders(folder):
        yield listing.folder, [entry.name for entry in listing.entries]


@dataclass
class Root:
    """One addon: its folder, prefix (lower case, ``\\``-separated) and files."""

    folder: Path
    prefix: str
    #: every file below the folder: lower-case relative path ('/'-separated) -> real one
    files: dict[str, str] = field(default_factory=dict)
    #: the file that gives it its prefix: its prefix file, else its config (the prefix is
    #: then the folder's name)
    prefix_from: Path | None = None
    #: its prefix file and why it cannot be read (a FIFO, no permission): an unreadable
    #: input, the prefix unknown (the folder's name is taken)
    prefix_unreadable: tuple[Path, str] | None = None

    @property
    def name(self) -> str:
        """Its folder's name, also for a folder named ``.`` or ``..`` (``check .`` in the
        addon): what a packer names the PBO, and its prefix without a prefix file."""
        return Path(os.path.abspath(self.folder)).name

    def add(self, folder: Path, filenames: list[str]) -> None:
        """The files of one of its folders."""
        rel = folder.relative_to(self.folder).as_posix()
        for name in filenames:
            key = f"{rel}/{name}" if rel != "." else name
            self.files[key.lower()] = key

    def configs(self) -> list[Path]:
        """Its config.cpp files, the root's first."""
        found = [self.folder / real for low, real in self.files.items()
                 if low.rsplit("/", 1)[-1] == "config.cpp"]
        return sorted(found, key=lambda p: (p.parent != self.folder, str(p)))


def read_prefix(path: Path) -> str:
    """The prefix a ``$PBOPREFIX$`` file gives: its first line, or a ``prefix=`` line;
    OSError when it cannot be read."""
    with open_regular(path) as f:  # a FIFO is not waited for
        text = f.read(4096).decode("utf-8-sig", "replace")
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    for line in lines:
        key, eq, value = line.partition("=")
        if eq and key.strip().lower() == "prefix":
            return value.strip()
    return lines[0] if lines and "=" not in lines[0] else ""


def _project_of(folder: Path) -> Path | None:
    """The include folder of the HEMTT project a folder is in: of the nearest folder at or
    above it with both an ``addons`` and an ``include`` folder that is the folder itself,
    or holds it in one of its :data:`BUILT_FOLDERS` (HEMTT builds only those)."""
    here = real(folder)
    for above in (here, *here.parents):
        if (above / "addons").is_dir() and (above / INCLUDE_FOLDER).is_dir() and (
                here == above or _in_project(here, above)):
            return above / INCLUDE_FOLDER
    return None


def _in_project(path: Path, project: Path) -> bool:
    """Whether a real path is in one of a HEMTT project's :data:`BUILT_FOLDERS`."""
    return any(path.is_relative_to(project / folder) for folder in BUILT_FOLDERS)


def _addons_in(folder: Path) -> list[Path]:
    """The folders directly in ``folder`` that hold a config.cpp: its addons, found without
    walking the rest of it (the folder of a checked addon may be a home or a drive)."""
    try:
        subfolders = sorted(entry.path for entry in os.scandir(folder) if entry.is_dir())
    except OSError:
        return []
    found = []
    for sub in subfolders:
        try:
            if any(name.lower() == "config.cpp" for name in os.listdir(sub)):
                found.append(Path(sub))
        except OSError:
            continue
    return found


def _include_root(folder: Path) -> Root:
    """An include folder as a root without prefix: its files by path below it."""
    include = Root(folder, "")
    for dirpath, filenames in _walk(folder):
        include.add(dirpath, filenames)
    return include


def folders_around(path: Path) -> list[Path]:
    """The folder holding the addon a file is in (the topmost ancestor with a config.cpp)
    and so the addons beside it: mods include their other addons' macros by game path."""
    tops = [f for f in real(path).parents if (f / "config.cpp").is_file()]
    return [named_like(tops[-1].parent, path)] if tops else []


def _inside(path: Path, folder: Path) -> bool:
    """Whether ``path`` is ``folder`` or below it, as absolute paths: a folder named ``.``
    or ``A`` holds ``../../etc/passwd`` as a relative path, lexically."""
    return Path(os.path.abspath(path)).is_relative_to(os.path.abspath(folder))


def _root_above(roots: dict[Path, Root], folder: Path) -> Root | None:
    """The root of ``roots`` (by folder) that is ``folder`` or holds it: a lookup a level,
    not a test a root (a tree of thousands of addons)."""
    return next((roots[f] for f in (folder, *folder.parents) if f in roots), None)


def _climbed(root: Root, candidate: Path) -> str | None:
    """The game path a relative include that climbs out of ``root`` makes (None: above
    the game's own root)."""
    prefix = normalize(root.prefix).replace("\\", "/")
    joined = posixpath.normpath(f"{prefix}/{Path(os.path.relpath(candidate, root.folder)).as_posix()}")
    return None if joined.startswith("..") else "\\" + joined.replace("/", "\\")


def _parts(game_path: str) -> list[str]:
    """The parts of a game path, as written: no empty ones (a leading or doubled ``\\``), no ``.``."""
    return [p for p in game_path.replace("/", "\\").split("\\") if p and p != "."]


def normalize(game_path: str) -> str:
    """``\\MFR_Dogs\\anims\\x.rtm`` -> ``mfr_dogs\\anims\\x.rtm`` (no leading or doubled ``\\``)."""
    return "\\".join(_parts(game_path)).lower()


class Resolved(NamedTuple):
    """A game path looked up: ``kind`` is ``found``, ``case`` (only ignoring letter
    case), ``missing`` (in a checked root, no such file) or ``outside``."""

    kind: str
    root: Root | None = None
    path: Path | None = None  # the file, for found and case
    real: str = ""  # its path in the root as the folder spells it, backslashed


class Tree:
    """The addon roots under the checked folders."""

    def __init__(self, roots: Iterable[Root], loose_model_cfgs: Iterable[Path] = (),
                 includes: Iterable[Root] = (), checked: Iterable[Path] = ()) -> None:
        self.roots = list(roots)
        self._checked = [real(folder) for folder in checked]  # the folders the roots are in
        self._beside: dict[Path, Tree] = {}  # by folder: the addons in it, not checked
        self._by_folder = {root.folder: root for root in self.roots}
        self.loose_model_cfgs = list(loose_model_cfgs)  # model.cfg files outside every root
        self.includes = list(includes)  # HEMTT include folders (prefix ""), for #include only
        # by project, the deepest first: a project inside another's addons/ reads its own
        self._projects = sorted(((real(r.folder).parent, r) for r in self.includes),
                                key=lambda pr: -len(pr[0].parts))
        # by prefix, and by alias, the first root of each; a game path asks each of its
        # own prefixes, the longest first (x\cba\addons\main wins over x\cba)
        self._by_prefix: dict[str, Root] = {}
        for root in self.roots:
            self._by_prefix.setdefault(normalize(root.prefix), root)
        self._aliases: dict[str, Root] = {}

    @classmethod
    def find(cls, folders: Paths) -> Tree:
        """The roots at or below each folder (the topmost folder with a config.cpp);
        one folder may be given alone."""
        roots: list[Root] = []
        tops: dict[Path, Root] = {}  # by its real folder: a folder's root is one of its own
        loose: list[Path] = []
        includes: dict[Path, Root] = {}  # by real folder
        for folder in path_list(folders):
            current: Root | None = None
            project = _project_of(Path(folder))
            if project is not None:  # a folder inside a HEMTT project: its include folder
                includes.setdefault(real(project), _include_root(named_like(project, folder)))
            for dirpath, filenames in _walk(Path(folder)):
                lower = {name.lower(): name for name in filenames}
                if current is not None and dirpath.is_relative_to(current.folder):
                    current.add(dirpath, filenames)
                    continue
                if dirpath.name.lower() == INCLUDE_FOLDER and (dirpath.parent / "addons").is_dir():
                    here = real(dirpath)  # a project's, outside every addon (just above)
                    if here not in includes and _root_above(tops, here) is None:
                        includes[here] = _include_root(dirpath)
                if not {"config.cpp", "config.bin", "model.cfg"} & lower.keys():
                    continue  # nothing here makes a root (the real path costs a call a level)
                here = real(dirpath)
                known = _root_above(tops, here)
                if known is not None:  # a folder named twice, inside another one named, or
                    current = known  # reached again through a link: its root has its files
                    continue
                if "config.cpp" not in lower and "config.bin" not in lower:
                    loose.append(dirpath / lower["model.cfg"])  # skeletons outside any addon
                    continue
                prefix_file = next((dirpath / lower[n] for n in PREFIX_FILES if n in lower), None)
                prefix, unreadable = "", None
                try:
                    prefix = read_prefix(prefix_file) if prefix_file is not None else ""
                except OSError as exc:
                    assert prefix_file is not None
                    unreadable = (prefix_file, reason(exc))
                config = dirpath / (lower.get("config.cpp") or lower["config.bin"])
                current = Root(dirpath, prefix, prefix_from=prefix_file if prefix else config,
                               prefix_unreadable=unreadable)
                current.prefix = prefix or current.name
                current.add(dirpath, filenames)
                roots.append(current)
                tops[here] = current
        return cls(roots, loose, includes.values(), map(Path, path_list(folders)))

    def shared_prefixes(self) -> list[list[Root]]:
        """The roots that share a prefix (ignoring case), a list a prefix, in the order
        found: two PBOs with one prefix conflict, the game reads the files of one."""
        by_prefix: dict[str, list[Root]] = {}
        for root in self.roots:
            by_prefix.setdefault(normalize(root.prefix), []).append(root)
        return [roots for roots in by_prefix.values() if len(roots) > 1]

    def layers(self) -> list[Tree]:
        """The trees the game may load: [self], or when roots share a prefix, one a version
        of them (the first root of each such prefix, then the second...: a copy beside its
        addon, two versions of one), each with every other root."""
        shared = self.shared_prefixes()
        if not shared:
            return [self]
        group = {id(root): roots for roots in shared for root in roots}
        return [Tree([r for r in self.roots if id(r) not in group
                      or group[id(r)][min(k, len(group[id(r)]) - 1)] is r],
                     self.loose_model_cfgs, self.includes, self._checked)
                for k in range(max(map(len, shared)))]

    @classmethod
    def around(cls, path: Path) -> Tree:
        """The addons around a file (:func:`folders_around`); when its addon shares its
        prefix with another, those of the :meth:`layers` that holds it: its includes by
        game path are its own addon's files."""
        found = cls.find(folders_around(path))
        return next((t for t in found.layers() if t.root_holding(path) is not None), found)

    def root_of(self, path: Path) -> Root | None:
        """The root whose folder holds ``path`` (a lookup a level: asked for every finding)."""
        return _root_above(self._by_folder, path)

    def add_alias(self, name: str, root: Root) -> None:
        """Another name the root answers to when no prefix matches: the PBO's name, which
        is usually its CfgPatches class when the folder is named otherwise."""
        self._aliases.setdefault(normalize(name), root)

    def root_holding(self, path: Path) -> Root | None:
        """:meth:`root_of`, also for a path named by another way than the roots' folders
        (a config named alone as ``config.cpp`` from inside its addon, or through a link):
        by its real path then."""
        return self.root_of(path) or _root_above(self._by_real_folder, real(path))

    @cached_property
    def _by_real_folder(self) -> dict[Path, Root]:
        return {real(root.folder): root for root in self.roots}

    @cached_property
    def _holders(self) -> dict[str, Root | None]:
        """Each file (lower-case relative path) of the roots -> its root; None where more
        than one holds it."""
        holders: dict[str, Root | None] = {}
        for root in self.roots:
            for rel in root.files:
                holders[rel] = root if rel not in holders else None
        return holders

    def resolve(self, game_path: str) -> Resolved:
        """The file a game path names: by prefix; else by a root's alias; else, when the
        rest of the path after its first part, or after a part that is the name of the
        root's folder, is a file of exactly one root, that one (a folder named neither as
        the prefix nor as the PBO; or an addon packed from ``P:\\mymod\\anims`` without
        a prefix file, whose prefix Addon Builder takes from the drive: ``mymod\\anims``)."""
        key = normalize(game_path)
        # the key and each prefix of it (whole parts), the longest first
        prefixes = [key, *(key[:i] for i in reversed(range(len(key))) if key[i] == "\\")]
        for by in (self._by_prefix, self._aliases):
            for prefix in prefixes:
                if prefix in by:
                    return self._in(by[prefix], key[len(prefix) + 1:], game_path)
        parts = key.split("\\")
        for i in range(1, len(parts)):
            holder = self._holders.get("/".join(parts[i:]))
            if holder is not None and (i == 1 or holder.name.lower() == parts[i - 1]):
                return self._in(holder, "\\".join(parts[i:]), game_path)
        return Resolved("outside")

    @staticmethod
    def _in(root: Root, rel: str, game_path: str) -> Resolved:
        real = root.files.get(rel.replace("\\", "/"))
        if real is None:
            return Resolved("missing", root)
        # as written but for the separators normalize drops: only letter case may differ
        kind = "found" if "/".join(_parts(game_path)).endswith(real) else "case"
        return Resolved(kind, root, root.folder / real, real.replace("/", "\\"))

    def resolve_include(self, written: str, including: str) -> Path | str:
        """An ``#include``: relative to the including file, else a game path. A relative
        one that climbs out of its addon names what the game reads there, by the game
        path it makes (a checked addon's file), else a file of an addon beside it; any
        other file of this machine is outside, as is one out of a HEMTT include folder."""
        here = Path(including).parent
        relative = written.replace("\\", "/")
        game_path = relative.startswith("/")  # never a path of this machine: /etc/... too
        if not game_path:
            candidate = Path(os.path.normpath(here / relative))  # "..\common.hpp" too
            root = self.root_holding(here)
            if root is not None and not _inside(candidate, root.folder):
                climbed = _climbed(root, candidate)
                found = self.resolve(climbed) if climbed is not None else Resolved("outside")
                if found.path is not None:
                    return found.path
                # an addon beside it that was not named (one of a mod's others), else outside
                beside = _inside(candidate, root.folder.parent) and candidate.is_file()
                return candidate if beside else "outside"
            elif root is None and any(_inside(here, i.folder) and not _inside(candidate, i.folder)
                                      for i in self.includes):
                return "outside"
            elif candidate.is_file():
                return candidate
            elif root is not None:  # the same file in other letter case, as Windows finds it
                rel = Path(os.path.relpath(candidate, root.folder)).as_posix()
                spelled = root.files.get(os.path.normpath(rel).replace("\\", "/").lower())
                if spelled is not None:
                    return root.folder / spelled
        found = self.resolve(written)
        if found.kind in ("found", "case"):
            assert found.path is not None
            return found.path
        key = normalize(written).replace("\\", "/")
        including_real = real(including)
        for project, include in self._projects:  # the including file's project's only
            if _in_project(including_real, project) and key in include.files:
                return include.folder / include.files[key]
        if found.kind == "outside":
            beside = self._addons_beside(Path(including))
            there = beside.resolve(written) if beside is not None else found
            if there.path is not None:
                return there.path
            if game_path:
                return "outside"
        return "names no file"

    def _addons_beside(self, file: Path) -> Tree | None:
        """The addons in the folder that holds the addon a file is in, when that folder
        is not checked (one addon of a mod checked alone): the mod's other addons, whose
        headers its includes name by game path (as :func:`folders_around`, for a file
        named alone). Read once a folder, for includes only; None outside every root."""
        root = self.root_of(file)
        if root is None:
            return None
        folder = real(root.folder).parent
        if any(folder.is_relative_to(checked) for checked in self._checked):
            return None  # its addons are the checked ones
        if folder not in self._beside:
            self._beside[folder] = Tree.find(_addons_in(named_like(folder, root.folder)))
        return self._beside[folder]

    def rtm_files(self) -> list[Path]:
        """Every .rtm under the roots."""
        return [root.folder / real for root in self.roots for low, real in root.files.items()
                if low.endswith(".rtm")]

    def model_cfgs(self) -> list[Path]:
        """Every model.cfg: those of the roots, then those outside them."""
        return [root.folder / real for root in self.roots for low, real in root.files.items()
                if low.rsplit("/", 1)[-1] == "model.cfg"] + self.loose_model_cfgs

    def binarised_configs(self) -> list[Path]:
        return [root.folder / real for root in self.roots for low, real in root.files.items()
                if low.rsplit("/", 1)[-1] == "config.bin"]
