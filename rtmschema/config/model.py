"""What an addon's configs say about its animations, read once for all the checks.

:meth:`Addons.read` finds the addon roots under some folders, reads every
``config.cpp`` (with its includes) into the game's one class tree and every
``model.cfg``'s ``CfgSkeletons``, then works out:

- the references: the ``file`` of every state (in ``States``, or Operation
  Flashpoint's ``StatesExt``) of every ``CfgMoves*`` and ``CfgGestures*`` class, those
  it inherits from the class it derives from too (the ``file`` inherited; ``.rtm`` added
  when missing), and the skeleton/file pairs of
  ``handAnim[]`` in ``CfgWeapons``, each resolved to a file;
- for each, the skeleton chosen (:class:`Choice`): the ``skeletonName`` of its moves or
  gestures class (inherited), or for the game's own classes the data file
  ``rtmschema/data/game_skeletons.yaml``; ``handAnim[]`` names its own;
- the skeletons: ``CfgSkeletons`` classes of the model.cfg files, then of the configs
  (``skeletonInherit`` followed), then the built-ins;
- every problem met on the way (:class:`Issue`, with its rule code and place).

:meth:`Addons.skeletons_of` answers, for one animation, which skeletons the
configs choose for it (what a preview needs).
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import NamedTuple

import yaml

from ..folders import Paths, real
from ..skeleton import Skeleton, SkeletonError
from .addon import Resolved, Root, Tree, folders_around
from .classes import ConfigClass, Property, parse_mapped
from .modelcfg import skeleton_pairs_located
from .preprocess import MAX_FILE_BYTES, Loc, Mapped, Preprocessor, Problem

GAME_SKELETONS = Path(__file__).resolve().parents[1] / "data" / "game_skeletons.yaml"
#: The classes of a moves or gestures class that hold its states (lower case): ``States``,
#: and Operation Flashpoint's ``StatesExt`` (CfgMovesMC's, where the classes deriving from
#: it, ``CfgMovesMCWoman``, give some of its states their own file).
STATE_CLASSES = ("states", "statesext")


class Issue(NamedTuple):
    """A problem of the configs: its rule, where, the class path and what."""

    code: str
    loc: Loc
    path: str
    message: str
    #: the message without what one config adds (an #include it did not read): what says
    #: the problem once, however many configs meet it ("" when the message is that)
    reason: str = ""


@dataclass(frozen=True)
class Choice:
    """A skeleton a config chooses: its name as written, what chose it and where."""

    name: str
    chooser: str  # "CfgMovesDogs.skeletonName", or "the game's CfgMovesMaleSdr"
    loc: Loc

    def __str__(self) -> str:
        return f"skeleton {self.name!r} chosen by {self.chooser} at {self.loc}"


@dataclass(frozen=True)
class Reference:
    """A config value naming an animation."""

    path: str  # the value's class path: CfgMovesDogs.States.StandIdle.file
    user: str  # the class that plays it: CfgMovesDogs.States.StandIdle
    written: str  # as the config writes it
    loc: Loc
    choice: Choice | None
    looped: Loc | None  # where ``looped`` is set true, for a looped state
    resolved: Resolved

    @property
    def quoted(self) -> str:
        """The value as findings quote it, saying so when the ``.rtm`` it is looked up
        with was added (``file = "\\mod\\walk"`` finds ``walk.rtm``)."""
        added = "" if _with_extension(self.written) == self.written else " (with .rtm added)"
        return f'"{self.written}"{added}'


def _with_extension(written: str) -> str:
    """An animation's file name as it is looked up: ``.rtm`` added when it has none."""
    return written if written.lower().endswith(".rtm") else written + ".rtm"


@dataclass
class SkeletonDef:
    """A ``CfgSkeletons`` class, built once: the skeleton (None when unusable)."""

    name: str
    skeleton: Skeleton | None
    loc: Loc


@cache
def game_skeletons() -> dict[str, tuple[str, str, Loc]]:
    """The data file: lower class name -> (class, skeleton, where the file says so)."""
    text = GAME_SKELETONS.read_text(encoding="utf-8")
    node = yaml.compose(text)
    # named by its place in the package (rtmschema/data/...): the same wherever it is installed
    shown = GAME_SKELETONS.relative_to(GAME_SKELETONS.parents[2]).as_posix()
    out = {}
    for key, value in node.value if node is not None else ():
        out[key.value.lower()] = (key.value, value.value,
                                  Loc(shown, key.start_mark.line + 1, key.start_mark.column + 1))
    return out


@cache
def _game_names() -> frozenset[str]:
    """The skeletons the data file names, in lower case."""
    return frozenset(skeleton.lower() for _, skeleton, _ in game_skeletons().values())


@cache
def _builtin_names() -> frozenset[str]:
    return frozenset(name.lower() for name in Skeleton.builtin_names())


def _load_order(root: ConfigClass, units: int) -> list[int]:
    """The configs (by unit) in the order the game loads them: each after the ones whose
    CfgPatches classes its requiredAddons[] name, else in the order found (a loop, or a
    name no checked config defines, leaves that order)."""
    patches = root.find_class("CfgPatches")
    addons = [a for a in patches.classes() if a.defined] if patches is not None else []
    unit_of = {a.name.lower(): a.unit for a in addons}
    needs: list[set[int]] = [set() for _ in range(units)]
    for addon in addons:
        required = addon.get("requiredAddons", [])
        for name in required if isinstance(required, list) else []:
            if isinstance(name, str) and unit_of.get(name.lower(), addon.unit) != addon.unit:
                needs[addon.unit].add(unit_of[name.lower()])
    order: list[int] = []
    done: set[int] = set()
    waiting = list(range(units))
    while waiting:
        ready = next((u for u in waiting if needs[u] <= done), waiting[0])
        order.append(ready)
        done.add(ready)
        waiting.remove(ready)
    return order


#: A finding that says what a config that stopped did not read names at most this many files.
_NAMED_FILES = 5


def _said_key(issue: Issue) -> tuple[str, Loc, str]:
    """What an issue says: the same from two configs is said once."""
    return issue.code, issue.loc, issue.reason or issue.message


def _unexpanded(value: str) -> bool:
    """``QUOTE(PATHTOF(anims\\x.rtm))`` left as a bare word: a macro the configs read do
    not define."""
    return bool(re.match(r"[A-Za-z_]\w*\(", value)) and value.rstrip().endswith(")")


def _truthy(value: object) -> bool:
    if isinstance(value, (int, float)):
        return value != 0
    return isinstance(value, str) and value.strip().lower() in ("1", "true")


def _states(top: ConfigClass, name: str) -> Iterator[tuple[str, ConfigClass]]:
    """The states of a moves or gestures class in its ``States`` (or ``StatesExt``:
    ``name``), as the game finds them: those inherited too, from the class it derives
    from (``class CfgMovesE: CfgMovesD {};`` plays CfgMovesD's states, with its own
    skeleton) or from the base of its ``States`` (``class States: States``); each by the
    nearest definition of its name, with the name of the class holding them as spelled."""
    own = next((cls.members[name] for cls in top.ancestors()
                if isinstance(cls.members.get(name), ConfigClass) and cls.members[name].defined),
               None)
    seen: set[str] = set()
    for states in own.ancestors() if isinstance(own, ConfigClass) else ():
        for state in states.classes():
            if state.name.lower() not in seen:
                seen.add(state.name.lower())
                if state.defined:
                    yield own.name, state


@dataclass
class Addons:
    """The configs of the addon roots under some folders, read together."""

    tree: Tree
    root: ConfigClass = field(default_factory=lambda: ConfigClass("", Loc("", 1, 1)))
    issues: list[Issue] = field(default_factory=list)
    files_read: dict[Path, None] = field(default_factory=dict)  # in order, each once
    #: the config files that cannot be read at all: why, and where that was met (the file
    #: itself, or the #include naming it); inputs not checked, no finding
    unreadable: dict[Path, tuple[str, Loc]] = field(default_factory=dict)
    references: list[Reference] = field(default_factory=list)
    skeleton_defs: dict[str, SkeletonDef] = field(default_factory=dict)  # by lower name
    _uses: dict[Path, list[Reference]] = field(default_factory=dict, repr=False)
    # what the issues say (:func:`_said_key`), kept as they are told: a set rebuilt for every
    # config would be quadratic in thousands of addons
    _said: set[tuple[str, Loc, str]] = field(default_factory=set, repr=False)
    # files a config read but did not parse (it stopped before them), and files one parsed:
    # a header one config stopped before is checked when another parses it
    _unparsed: set[Path] = field(default_factory=set, repr=False)
    _parsed: set[Path] = field(default_factory=set, repr=False)
    #: the readings of the versions of addons that share a prefix (:meth:`read`), each of
    #: which chooses the skeletons of its own states (their classes are not kept: a copy
    #: each of every addon's, the memory grew with the number of versions)
    layers: list[Addons] = field(default_factory=list, repr=False)
    #: a config file larger than this is not read (an unreadable input): --max-file-size
    max_bytes: int = MAX_FILE_BYTES

    @classmethod
    def read(cls, folders: Paths, max_bytes: int = MAX_FILE_BYTES) -> Addons:
        """The addons under ``folders``. Roots that share a prefix (a copy of an addon beside
        it, two versions of one) are read as the game may load them, one version at a time
        with every other addon (:meth:`Tree.layers`): each version's states against its own
        files and skeletons; what the readings find is said once. A config over
        ``max_bytes`` is not read."""
        tree = Tree.find(folders)
        trees = tree.layers()
        if len(trees) == 1:
            return cls._read_tree(tree, max_bytes)
        layers = []
        for layer in trees:  # what a reading's own classes were needed for is kept: not them
            layers.append(cls._read_tree(layer, max_bytes))
            layers[-1].root = ConfigClass("", Loc("", 1, 1))
        self = cls(tree, layers=layers, max_bytes=max_bytes)
        references: set[tuple[str, Loc, Path | None]] = set()
        for layer in layers:
            self._once(layer.issues)
            self.files_read.update(layer.files_read)
            for file, unreadable in layer.unreadable.items():
                self.unreadable.setdefault(file, unreadable)
            for name, skeleton in layer.skeleton_defs.items():  # the names known
                self.skeleton_defs.setdefault(name, skeleton)
            for ref in layer.references:  # another addon's, the same in every reading: once
                if (ref.path, ref.loc, ref.resolved.path) not in references:
                    references.add((ref.path, ref.loc, ref.resolved.path))
                    self.references.append(ref)
        return self

    @classmethod
    def _read_tree(cls, tree: Tree, max_bytes: int) -> Addons:
        """The configs of the roots of ``tree``, read together as the game loads them."""
        self = cls(tree, max_bytes=max_bytes)
        self._prefixes_unreadable(tree.roots)
        units = [(root, config) for root in self.tree.roots for config in root.configs()]
        prepared = [(config, *self._preprocess(config)) for _, config in units]
        # in the game's load order: an addon after those its CfgPatches requiredAddons[] name
        order = list(range(len(units)))
        for _ in range(2):  # read again only when that order is another
            self.root = ConfigClass("", Loc("", 1, 1))
            found = [issue for unit in order
                     for issue in self._parse(*prepared[unit], self.root, unit)[0]]
            loaded = _load_order(self.root, len(units))
            if loaded == order:
                break
            order = loaded
        self._once(found)
        patches = self.root.members.get("cfgpatches")
        if isinstance(patches, ConfigClass):
            for addon in patches.classes():
                if addon.defined and addon.unit < len(units):
                    self.tree.add_alias(addon.name, units[addon.unit][0])
        for binarised in self.tree.binarised_configs():
            self._tell([Issue("RTM712", Loc(str(binarised), 1, 1), self.game_path(binarised),
                              "a rapified (binarised) config; not checked: check the "
                              "config.cpp it was made from")])
        self._define_skeletons([*map(self._read_model_cfg, self.tree.model_cfgs()), self.root])
        self._find_references()
        self._uncount_unparsed()
        return self

    @classmethod
    def read_alone(cls, path: str | os.PathLike[str], max_bytes: int = MAX_FILE_BYTES) -> Addons:
        """One config file named alone (a config.cpp, an .hpp, a model.cfg): its own
        problems only, its includes found in the addons around it. An .hpp that a
        config.cpp of its addon includes is read there, with the macros defined before it
        (:meth:`_read_through`); its findings are said under its name as given (a link's
        too)."""
        path = Path(path)
        self = cls(Tree.around(path), max_bytes=max_bytes)
        self._prefixes_unreadable([root] if (root := self.tree.root_holding(path)) else [])
        if path.name.lower() == "model.cfg":
            self._define_skeletons([self._read_model_cfg(path)])
            return self
        through = self._read_through(path)
        if not through:
            self._read(path, self.root)
            self._uncount_unparsed()
        self._define_skeletons([self.root])  # its CfgSkeletons, as a folder's read defines them
        if through:  # what the rest of that config says is not this file's
            kept = [i for i in self.issues if i.loc.file == str(path)]
            self.issues, self._said = [], set()
            self._tell(kept)
            self.unreadable = {f: (why, loc) for f, (why, loc) in self.unreadable.items()
                               if loc.file == str(path)}
            self.files_read = {path: None}
        return self

    def _prefixes_unreadable(self, roots: list[Root]) -> None:
        """The prefix files of ``roots`` that cannot be read, as unreadable inputs: what
        their game paths name is not known."""
        for root in roots:
            if root.prefix_unreadable is not None:
                file, why = root.prefix_unreadable
                self.unreadable.setdefault(file, (why, Loc(str(file), 1, 1)))

    def _read_through(self, path: Path) -> bool:
        """The file read as part of the config.cpp of its addon that includes it, as that
        config is (a config.cpp is read itself), its findings said under its name as given.
        False when none includes it, or when that
        reading does not reach it: the preprocessor stopped (a macro bomb), or the syntax
        errors reached their cap before its text."""
        root = self.tree.root_holding(path)
        if root is None or path.name.lower() == "config.cpp":
            return False
        named = real(path)

        def shown(file: Path) -> str:  # the file as named (a link's too), the others as found
            return str(path) if real(file) == named else str(file)

        for config in root.configs():
            pre = Preprocessor(self.tree.resolve_include, shown, self.max_bytes)
            mapped = pre.run(config)
            if not any(real(f) == named for f in pre.files):
                continue
            if pre.aborted:
                return False
            into = ConfigClass("", Loc("", 1, 1))
            found, unreached = self._parse(config, mapped, pre.unread, into, 0)
            if any(real(f) == named for f in unreached):
                return False
            self.root = into
            self._once([*self._problems(config, pre), *found])
            return True
        return False

    def _read(self, path: Path, into: ConfigClass) -> None:
        """One config (with its includes) read into ``into``, its problems said."""
        self._once(self._parse(path, *self._preprocess(path), into, 0)[0])

    def _preprocess(self, path: Path) -> tuple[Mapped | None, list[Problem]]:
        """A config preprocessed (None when it cannot be read), and the #includes not
        read; its preprocessor problems are said."""
        pre = Preprocessor(self.tree.resolve_include, max_bytes=self.max_bytes)
        mapped = pre.run(path)
        # an aborted config is not parsed: the files it includes are not checked (nor clean)
        read = pre.files[:1] if pre.aborted else pre.files
        self.files_read.update(dict.fromkeys(read))
        self._once(self._problems(path, pre))
        # macros from an include that was not read (e.g. CBA's) leave their uses unexpanded
        return (None if pre.aborted else mapped), pre.unread

    def _problems(self, path: Path, pre: Preprocessor) -> list[Issue]:
        """The preprocessor problems of a config (the files that cannot be read are kept
        in :attr:`unreadable`, not made issues); the last one of a config that stopped (a
        macro bomb, the size limit of its text) says that it, and what it includes, is not
        read."""
        issues = []
        for p in pre.problems:
            if p.unreadable is not None:
                self.unreadable.setdefault(p.unreadable.file, (p.unreadable.reason, p.loc))
            else:
                issues.append(Issue(p.code, p.loc, p.path or self.game_path(path), p.message))
        if pre.aborted and pre.files:  # not when the config itself cannot be read: said so
            stop = issues[-1]
            # named: two configs stopping in the header both include are both said
            issues[-1] = stop._replace(message=f"{stop.message}; {self.game_path(path)} is not "
                                               "read, nor the files it includes"
                                               f"{self._named(pre.files[1:])}")
        return issues

    def _named(self, files: list[Path]) -> str:
        """The files a config that stopped did not read, as its finding names them (each
        once: a header may be included twice)."""
        files = list(dict.fromkeys(files))
        if not files:
            return ""
        more = f" and {len(files) - _NAMED_FILES} more" if len(files) > _NAMED_FILES else ""
        return f" ({', '.join(self.game_path(f) for f in files[:_NAMED_FILES])}{more})"

    def _parse(self, path: Path, mapped: Mapped | None, unread: list[Problem], into: ConfigClass,
               unit: int) -> tuple[list[Issue], list[Path]]:
        """A preprocessed config parsed into ``into``: its syntax problems, and the files it
        includes that the parser did not reach (the syntax errors reached their cap before
        them)."""
        if mapped is None:
            return [], []
        _, errors = parse_mapped(mapped, into, unit, str(path), macros_missing=bool(unread))
        hint = ("" if not unread else f"; an #include was not read (at {unread[0].loc}"
                f"{f', and {len(unread) - 1} more' if len(unread) > 1 else ''})")
        issues, unreached = [], []
        for e in errors:
            reason = e.reason
            if e.rest_from is not None:
                unreached = [f for f, start in mapped.files if start >= e.rest_from]
                if unreached:
                    reason += f", nor the files it includes after this{self._named(unreached)}"
            issues.append(Issue(e.code, e.loc, e.class_path or self.game_path(path),
                                reason + (hint if e.after_unread else ""), reason))
        self._unparsed.update(unreached)
        self._parsed.update({f for f, _ in mapped.files} - set(unreached))
        return issues, unreached

    def _uncount_unparsed(self) -> None:
        """The files no config parsed are not checked: named by the finding of the config
        that stopped before them, not counted clean."""
        for file in self._unparsed - self._parsed:
            self.files_read.pop(file, None)

    def _tell(self, issues: Iterable[Issue]) -> None:
        """Issues said: every one is added here, so :meth:`_once` knows them all."""
        for issue in issues:
            self._said.add(_said_key(issue))
            self.issues.append(issue)

    def _once(self, issues: Iterable[Issue]) -> None:
        """Problems of a config not yet said: a header several addons include (their
        script_macros.hpp) is read once for each, its problems are said once."""
        for issue in issues:
            if _said_key(issue) not in self._said:  # the first config's kept
                self._tell([issue])

    def _read_model_cfg(self, path: Path) -> ConfigClass:
        """A model.cfg read (its problems said) into a root of its own."""
        root = ConfigClass("", Loc(str(path), 1, 1))
        self._read(path, root)
        return root

    def _define_skeletons(self, roots: list[ConfigClass]) -> None:
        """The ``CfgSkeletons`` classes of the model.cfg files, or of the configs (as the
        game's own animation configs and older mods define theirs), in that order, each
        name by the first; built once all are known, so that a skeleton can inherit one
        a model.cfg read after its own defines (another addon's, which sorts later)."""
        found: dict[str, tuple[ConfigClass, ConfigClass]] = {}  # by lower name
        for root in roots:
            skeletons = root.find_class("CfgSkeletons")
            for cls in skeletons.classes() if skeletons is not None else ():
                if cls.defined and cls.name.lower() not in self.skeleton_defs:
                    found.setdefault(cls.name.lower(), (skeletons, cls))

        def define(key: str) -> None:
            if key not in self.skeleton_defs:  # else built, or being built (a loop)
                skeletons, cls = found[key]
                self.skeleton_defs[key] = SkeletonDef(cls.name, None, cls.loc)
                self.skeleton_defs[key] = self._build(skeletons, cls, define, found)

        for key in found:
            define(key)

    def _build(self, skeletons: ConfigClass, cls: ConfigClass, define: Callable[[str], None],
               known: Mapping[str, object]) -> SkeletonDef:
        """A skeleton class built, a skeleton of another CfgSkeletons it inherits defined
        first (``define``, for the names ``known``)."""
        path = f"CfgSkeletons.{cls.name}"

        def outside(name: str) -> list[tuple[str, str]] | None:
            if name.lower() in known:
                define(name.lower())
            if name.lower() in self.skeleton_defs:
                found = self.skeleton_defs[name.lower()].skeleton
                return [] if found is None else list(zip(found.bones, (p or "" for p in found.parents)))
            return Skeleton.builtin_pairs(name)

        triples, problems = skeleton_pairs_located(skeletons, cls, outside)
        self._tell(Issue(p.code, p.loc, path, p.message) for p in problems)
        if any(p.code in ("RTM705", "RTM708") for p in problems):  # a loop, or bones not known
            return SkeletonDef(cls.name, None, cls.loc)
        return SkeletonDef(cls.name, self._tree_of(cls.name, triples, path), cls.loc)

    def _tree_of(self, name: str, triples: list[tuple[str, str, Loc]], path: str) -> Skeleton:
        """The skeleton as the game reads it (:meth:`Skeleton.repaired`), its problems
        located at the bones' places."""
        skeleton, problems = Skeleton.repaired(name, ((b, p) for b, p, _ in triples))
        self._tell(Issue(code, triples[i][2], path, message) for code, i, message in problems)
        return skeleton

    # --- references -----------------------------------------------------------------

    def _choice(self, top: ConfigClass) -> Choice | None:
        """The skeleton of a moves or gestures class: its skeletonName (inherited), or
        the game's for the game's classes."""
        game = game_skeletons()
        for cls in top.ancestors():
            own = cls.members.get("skeletonname")
            if isinstance(own, Property) and isinstance(own.value, str):
                return Choice(own.value, f"{cls.path}.skeletonName", own.value_loc)
            if cls.name.lower() in game:
                spelled, skeleton, loc = game[cls.name.lower()]
                return Choice(skeleton, f"the game's {spelled}", loc)
        return None

    def _find_references(self) -> None:
        for top in self.root.classes():
            low = top.name.lower()
            if top.defined and (low.startswith("cfgmoves") or low.startswith("cfggestures")):
                choice = self._choice(top)
                for name in STATE_CLASSES:
                    for spelled, state in _states(top, name):
                        self._state(state, choice, f"{top.path}.{spelled}.{state.name}")
            elif top.defined and low == "cfgweapons":
                for weapon in top.classes():
                    self._hand_anims(weapon)

    def _state(self, state: ConfigClass, choice: Choice | None, user: str) -> None:
        """A state's file, played by ``user`` (the state's path, or a moves class deriving
        from the one that defines it: ``CfgMovesE.States.Idle`` for CfgMovesD's)."""
        prop = state.lookup("file")
        if prop is None or not isinstance(prop.value, str) or not prop.value.strip():
            return
        written = prop.value
        if not self._expanded(written, prop.value_loc, f"{state.path}.file"):
            return
        target = _with_extension(written)
        looped = None
        looped_prop = state.lookup("looped")
        if looped_prop is not None and _truthy(looped_prop.value):
            looped = looped_prop.value_loc
        self.references.append(Reference(f"{user}.file", user, written,
                                         prop.value_loc, choice, looped,
                                         self.tree.resolve(target)))

    def _expanded(self, written: str, loc: Loc, path: str) -> bool:
        """Whether a file name is one, not a macro use left as written or an ``__EVAL``
        the game works out when it loads the config (then said)."""
        if not _unexpanded(written):
            return True
        what = ("an __EVAL value, which the game works out as it loads the config"
                if re.match(r"__EVAL\s*\(", written) else
                "a macro use that was not expanded (no #define of it was read)")
        # once: a state a derived moves class inherits is met again
        self._once([Issue("RTM708", loc, path, f"{written} is {what}; not checked")])
        return False

    def _hand_anims(self, weapon: ConfigClass) -> None:
        prop = weapon.members.get("handanim")
        if not isinstance(prop, Property) or not isinstance(prop.value, list):
            return
        values = prop.value
        for i in range(0, len(values) - 1, 2):
            skeleton, written = values[i], values[i + 1]
            if not isinstance(skeleton, str) or not isinstance(written, str) or not written:
                continue
            if not self._expanded(written, prop.item_loc(i + 1), f"{weapon.path}.handAnim[{i + 1}]"):
                continue
            target = _with_extension(written)
            choice = Choice(skeleton, f"{weapon.path}.handAnim[{i}]", prop.item_loc(i))
            self.references.append(Reference(f"{weapon.path}.handAnim[{i + 1}]", weapon.path,
                                             written, prop.item_loc(i + 1), choice, None,
                                             self.tree.resolve(target)))

    # --- answers --------------------------------------------------------------------

    def game_path(self, path: Path) -> str:
        """A file's game path (``prefix\\rel\\file``), or its name outside every root."""
        root = self.tree.root_holding(path)
        if root is None:
            return path.name
        # a config named alone by another way than its root's folder: by their real paths
        rel = (path.relative_to(root.folder) if path.is_relative_to(root.folder) else
               Path(os.path.relpath(real(path), real(root.folder)))).as_posix().replace("/", "\\")
        return f"{root.prefix.strip(chr(92))}\\{rel}"

    def skeleton(self, name: str) -> Skeleton | None:
        """A skeleton by name: a model.cfg's under the tree, else a built-in; None if neither
        (or it is unusable)."""
        found = self.skeleton_defs.get(name.lower())
        if found is not None:
            return found.skeleton
        try:
            return Skeleton.builtin(name)
        except SkeletonError:
            return None

    def knows_skeleton(self, name: str) -> bool:
        """Whether a skeleton is defined: by a config read, by rtmschema or by the game."""
        key = name.lower()
        return key in self.skeleton_defs or key in _builtin_names() or key in _game_names()

    def known_skeletons(self) -> list[str]:
        """The names of every skeleton known (:meth:`knows_skeleton`), sorted."""
        return sorted({d.name for d in self.skeleton_defs.values()} | set(Skeleton.builtin_names())
                      | {skeleton for _, skeleton, _ in game_skeletons().values()})

    def game_only(self, name: str) -> bool:
        """Whether a skeleton is the game's (``game_skeletons.yaml``) and neither the configs
        read nor rtmschema give its bones: nothing is checked against it."""
        key = name.lower()
        return key in _game_names() and key not in _builtin_names() and key not in self.skeleton_defs

    def uses_of(self, rtm: str | os.PathLike[str]) -> list[Reference]:
        """The references that resolve to this animation file."""
        by_file = self._by_file()
        return by_file.get(real(rtm), []) if by_file else []  # no path to resolve for none

    def _by_file(self) -> dict[Path, list[Reference]]:
        if not self._uses:
            for r in self.references:
                if r.resolved.path is not None:
                    self._uses.setdefault(real(r.resolved.path), []).append(r)
        return self._uses

    def skeletons_of(self, rtm: str | os.PathLike[str]) -> list[tuple[Choice, Skeleton | None]]:
        """Each distinct skeleton the configs choose for this animation, with the first
        choice of it (None for a skeleton no model.cfg nor built-in defines)."""
        out: dict[str, tuple[Choice, Skeleton | None]] = {}
        for layer in self.layers or [self]:  # a skeleton by the reading that chose it
            for ref in layer.uses_of(rtm):
                if ref.choice is not None and ref.choice.name.lower() not in out:
                    out[ref.choice.name.lower()] = (ref.choice, layer.skeleton(ref.choice.name))
        return list(out.values())

    def unused(self) -> list[Path]:
        """The .rtm files under the roots that no reference names."""
        used = self._by_file()
        return [p for p in self.tree.rtm_files() if real(p) not in used]


def skeletons_for(rtm: str | os.PathLike[str], folders: Paths | None = None
                  ) -> list[tuple[Choice, Skeleton | None]]:
    """The skeletons the configs choose for one animation (e.g. to preview it), each with
    the choice (class, file and line) that made it: :meth:`Addons.skeletons_of` over
    ``folders``, by default the addon the file is in (its topmost folder with a config.cpp)
    and those beside it, whose macros and skeletons it may use."""
    path = real(rtm)
    return Addons.read(folders_around(path) if folders is None else folders).skeletons_of(path)
