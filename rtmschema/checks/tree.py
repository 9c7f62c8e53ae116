"""Checking a tree: the animations, and (for folders) the addons' configs with them.

:func:`iter_tree` is what ``rtmschema check PATH...`` runs (:func:`check_tree` and
:func:`check` of a folder list its results). Files named alone are
checked alone; in folders, the configs of every addon root (``config.cpp`` with its
includes, ``model.cfg``) are read (:class:`~rtmschema.config.model.Addons`), the
RTM7xx rules run on them, and every animation is checked with the RTM4xx rules
against the skeleton of every class that plays it, each such finding naming the
class and the place that chose the skeleton. ``skeleton`` overrides that choice.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterable, Iterator
from dataclasses import replace
from functools import lru_cache, partial
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from ..codec import decode
from ..fileio import Source
from ..display import shown
from ..errors import RtmError
from ..fileio import read_regular, reason
from ..limits import DEFAULT as DEFAULT_LIMITS, Limits, checked_limits
from ..folders import Paths, path_list, real
from ..schema import rule_specs
from ..skeleton import Skeleton
from . import rules as _rules
from .checker import Checker, Codes, listed, select_codes, skeleton_only
from .diagnostics import Counted, Diagnostic, Severity
from .files import Input, expand, read_input
from .report import FileResult
from .rules.addon import AddonContext
from .workers import mapped

if TYPE_CHECKING:
    from ..config.model import Addons

#: A file named alone with one of these suffixes is a config (config.cpp, an include,
#: model.cfg, description.ext), checked alone with the rules that need no references.
CONFIG_SUFFIXES = (".cpp", ".hpp", ".h", ".hh", ".inc", ".cfg", ".ext")
ALONE_CODES = ("RTM703", "RTM704", "RTM705", "RTM706", "RTM708", "RTM710", "RTM711")

#: What one animation is checked with: (skeleton, note naming who chose it) pairs;
#: the first gets every rule, the others the RTM4xx rules only.
Plan = list[tuple["Skeleton | None", str]]
#: Results passed through as they come, e.g. to draw a progress bar: (results, how many).
Progress = Callable[[Iterator[FileResult], int], Iterator[FileResult]]


def named_config(path: str) -> bool:
    """Whether a path named is a config to check alone (by its suffix), not an animation:
    one that cannot be read (a FIFO, a dangling symlink) too, an unreadable config, not
    read as an animation (a FIFO waited for, its text an RTM001)."""
    return (Path(path).suffix.lower() in CONFIG_SUFFIXES and os.path.lexists(path)
            and not os.path.isdir(path))


@lru_cache(maxsize=64)
def checker_for(skeleton: Skeleton | None, codes: tuple[str, ...], limits: Limits = DEFAULT_LIMITS) -> Checker:
    return Checker(skeleton=skeleton, select=list(codes), limits=limits)


class Job(NamedTuple):
    """One animation to check, and the plan to check it with."""

    item: Input
    plan: Plan


#: The work on one animation: (job, rule codes, limits) -> its result; check_animation,
#: or ``check --fix``'s (rtmschema.cli.check_fix), which mends it first.
PerFile = Callable[[Job, tuple[str, ...], Limits], FileResult]


def check_animation(job: Job, codes: tuple[str, ...], limits: Limits,
                    counted: frozenset[str] = frozenset()) -> FileResult:
    """One animation checked as its plan says, read once, the findings of the rules in
    ``counted`` only counted (a module function: it runs in workers)."""
    item, plan = job
    if item.error is not None:
        return FileResult(item.path, [], item.error)
    found: list[Diagnostic] = []
    counts: list[Counted] = []  # a rule's for each skeleton it is checked against
    try:
        data = read_input(item, limits.file_bytes)
        for i, (skeleton, note) in enumerate(plan):
            chosen = codes if i == 0 else tuple(c for c in codes if c.startswith("RTM4"))
            if not chosen:
                continue
            diagnostics, numbers = checker_for(skeleton, chosen, limits).run(data, counted)
            counts += numbers
            for d in diagnostics:
                if note and d.code.startswith("RTM4"):
                    d = replace(d, message=f"{d.message} ({note})")
                found.append(d)
    except (OSError, RtmError, MemoryError) as exc:
        return FileResult(item.path, found, reason(exc), counted=tuple(counts))
    found.sort(key=lambda d: (d.offset or 0, d.code))
    return FileResult(item.path, found, counted=tuple(counts))


def _lost(job: Job, exitcode: int) -> FileResult:
    """The result of an animation whose worker process died checking it."""
    how = f"killed by {signal.Signals(-exitcode).name}" if exitcode < 0 else f"exit {exitcode}"
    return FileResult(job.item.path, [], f"the worker process checking it died ({how})")


def _plans(files: list[str], addons: Addons | None, override: Skeleton | None) -> list[Plan]:
    plans: list[Plan] = []
    for path in files:
        if override is not None or addons is None:
            plans.append([(override, "")])
            continue
        plan: Plan = []
        uses = addons.uses_of(path)
        for choice, skeleton in addons.skeletons_of(path):
            if skeleton is None:  # RTM703 or RTM708 says so
                continue
            user = next(r.user for r in uses if r.choice == choice)
            plan.append((skeleton, f"{choice}, for {user}"))
        plans.append(plan or [(None, "")])
    return plans


def _addon_diagnostics(addons: Addons, codes: Iterable[str], limits: Limits) -> list[Diagnostic]:
    specs = rule_specs()
    cache: dict[Path, Any] = {}

    def animation(path: Path) -> Any:
        if path not in cache:
            try:
                cache[path] = decode(read_regular(path, limits.file_bytes), None,
                                     limits=limits).animation
            except (OSError, ValueError):
                cache[path] = None
        return cache[path]

    ctx = AddonContext(addons, animation)
    out = []
    for code in codes:
        spec = specs[code]
        params = {name: p.default for name, p in spec.parameters.items()}
        for f in _rules.IMPLEMENTATIONS[code](ctx, params):  # type: ignore[arg-type]
            loc = f.loc
            out.append(Diagnostic(code, spec.slug, Severity.parse(spec.severity), f.message,
                                  f.path, None, line=loc.line if loc else None,
                                  column=loc.column if loc else None,
                                  file=loc.file if loc else f.file))
    return out


def iter_tree(paths: Paths, *, skeleton: Skeleton | str | os.PathLike[str] | None = None,
              select: Codes = None, ignore: Codes = None, configs: bool = True, jobs: int = 1,
              excluded: Callable[[str], bool] | None = None, force_exclude: bool = False,
              progress: Progress | None = None, limits: Limits | None = None,
              note: Callable[[str], None] | None = None, per_file: PerFile | None = None,
              counted: Iterable[str] = ()) -> Iterator[FileResult]:
    """:func:`check_tree`'s results one at a time, each animation's as soon as it is
    checked (with the config findings on it; in the order named, whatever order the
    ``jobs`` worker processes finish in), then the config files'. ``excluded`` paths
    are left out as :func:`~rtmschema.checks.files.expand` says, and config findings
    on them too; ``progress`` is handed the animations' results and their number;
    ``note`` hears what was not followed (a symlink loop); ``per_file`` does the work
    on each animation (default :func:`check_animation`; it runs in the workers), and
    the findings of the rules in ``counted`` are only counted (:class:`FileResult`'s
    ``counted``; not with ``per_file``). Closing the generator early stops the workers."""
    limits = checked_limits(limits)
    if isinstance(jobs, bool) or not isinstance(jobs, int):  # range(2.5) failed in the pool
        raise TypeError(f"jobs is a whole number of worker processes, not {jobs!r}")
    if jobs < 0:
        raise ValueError(f"jobs is a whole number of worker processes, not {jobs!r}")
    paths = [os.fspath(p) for p in path_list(paths)]
    override = Skeleton.resolve(skeleton) if skeleton is not None else None
    chosen = select_codes(select, ignore)
    specs = rule_specs()
    file_codes = tuple(c for c in chosen if specs[c].scope != "addon")
    addon_codes = [c for c in chosen if specs[c].scope == "addon"]
    named: dict[Path, str] = {}  # each once, however spelled
    for p in paths if configs else ():
        if named_config(p) and not (
                force_exclude and excluded is not None and excluded(p)):  # as expand does
            named.setdefault(real(p), p)
    named_configs = list(named.values())
    found, notes = expand(paths, excluded or (lambda path: False), force_exclude)
    for message in notes:
        if note is not None:
            note(message)
    files = [f for f in found if f.path not in named_configs]
    folders = [p for p in paths if os.path.isdir(p)]
    addons = _config_reader().read(folders, limits.file_bytes) if configs and folders else None
    jobs_list = [Job(f, plan) for f, plan in zip(files, _plans([f.path for f in files], addons,
                                                             override))]
    # The config findings first, so that each animation's come out with it.
    by_file: dict[str, list[Diagnostic]] = {}
    for d in _addon_diagnostics(addons, addon_codes, limits) if addons is not None else ():
        by_file.setdefault(d.file or "", []).append(d)
    if per_file is not None and counted:
        raise ValueError("counted: the findings of a per_file's work are all made")
    one = partial(per_file or partial(check_animation, counted=frozenset(counted)),
                  codes=file_codes, limits=limits)
    with mapped(one, jobs_list, jobs, _lost) as done:
        for r in done if progress is None else progress(done, len(files)):
            extra = by_file.pop(r.path, [])
            yield r._replace(diagnostics=r.diagnostics + extra) if extra else r
    # a folder named that reads a config named too checks it whole: not again alone (its
    # result, and its includes', twice)
    in_folders = {real(f) for f in [*addons.files_read, *addons.unreadable] if excluded is None
                  or not excluded(str(f))} if addons is not None else set()
    for config in named_configs:  # checked alone: its own problems, no references
        if real(config) in in_folders:
            continue
        alone = _config_reader().read_alone(config, limits.file_bytes)
        yield from _configs(alone, _addon_diagnostics(alone, [c for c in addon_codes
                                                              if c in ALONE_CODES], limits))
    if addons is not None:
        # Configs under an excluded path are still read (another addon's includes and game
        # paths may lead there), but neither they nor excluded animations get findings.
        yield from (r for r in _configs(addons, [d for ds in by_file.values() for d in ds])
                    if excluded is None or not excluded(r.path))


def _config_reader() -> type[Addons]:
    """The config reader, imported where configs are read: a check of files named alone
    starts 8 ms sooner without it."""
    from ..config.model import Addons

    return Addons


def check_tree(paths: Paths, *, skeleton: Skeleton | str | os.PathLike[str] | None = None,
               select: Codes = None, ignore: Codes = None, configs: bool = True,
               jobs: int = 1, progress: Progress | None = None, limits: Limits | None = None,
               note: Callable[[str], None] | None = None) -> list[FileResult]:
    """Every finding on the files and folders named: one :class:`FileResult` per
    animation and per config file read, animations in the order named, configs
    after them; a path that names nothing, or a FIFO or device found in a folder
    (:func:`~rtmschema.checks.files.expand`), is a result with its ``error`` and
    every other path is still checked. ``note`` hears what was not followed (a
    symlink loop). ``jobs`` worker processes (:mod:`rtmschema.checks.workers`).
    Raises ValueError for unknown codes, SkeletonError for a ``skeleton`` that
    cannot be found."""
    return list(iter_tree(paths, skeleton=skeleton, select=select, ignore=ignore,
                          configs=configs, jobs=jobs, progress=progress, limits=limits,
                          note=note))


def _configs(addons: Addons, found: list[Diagnostic]) -> Iterator[FileResult]:
    """A result for each config file read, with its findings; one with its ``error`` for
    each that cannot be read (as an animation's); and one for each other file a finding
    names (a config.bin)."""
    by_file: dict[str, list[Diagnostic]] = {}
    for d in found:
        by_file.setdefault(d.file or "", []).append(d)
    for path in addons.files_read:
        yield FileResult(str(path), _sorted(by_file.pop(str(path), [])))
    for path, (why, _) in addons.unreadable.items():
        yield FileResult(str(path), _sorted(by_file.pop(str(path), [])), why)
    for path, diagnostics in by_file.items():
        yield FileResult(path, _sorted(diagnostics))


def _sorted(found: list[Diagnostic]) -> list[Diagnostic]:
    return sorted(found, key=lambda d: (d.line or 0, d.column or 0, d.code))


def diagnostics(results: Iterable[FileResult]) -> Iterator[Diagnostic]:
    """Every finding of ``results``, each with its ``file``."""
    for r in results:
        for d in r.diagnostics:
            yield d if d.file else replace(d, file=r.path)


class UncheckedError(RtmError):
    """Files in a folder given to :func:`check` that could not be read (a FIFO, a file
    over ``limits.file_bytes``), raised once every other file is checked: ``unread``
    holds (path, why) for each, ``diagnostics`` the findings on the others. Returning
    those alone would call the folder clean of files never checked."""

    def __init__(self, unread: list[tuple[str, str]], found: list[Diagnostic]) -> None:
        self.unread = unread
        self.diagnostics = found
        each = "; ".join(f"{shown(path)}: {why}" for path, why in unread)
        super().__init__(f"{len(unread)} of the files could not be checked: {each}")


def check(source: Source, *, skeleton: Skeleton | str | os.PathLike[str] | None = None, select: Codes = None,
          ignore: Codes = None, limits: Limits | None = None) -> list[Diagnostic]:
    """Every finding on ``source`` (a path, a binary file object or bytes),
    sorted by offset; ``[]`` for a clean file. Bad bytes never raise: a fault
    is reported as RTM001..RTM003 (a BMTR file's also as RTM606..RTM608) and what was read
    before it is checked too.
    Skeleton rules (RTM4xx) run only with a ``skeleton``: selecting only them
    without one, on a file, is a ValueError. A file larger than
    ``limits.file_bytes`` raises :class:`~rtmschema.fileio.FileTooLargeError`
    before it is read.

    A folder is checked as ``rtmschema check FOLDER`` does: its animations, and the
    configs of the addons in it (RTM7xx; each animation against the skeletons the
    configs choose, unless ``skeleton`` is given). Every finding then has its ``file``;
    a file in it that cannot be read raises :class:`UncheckedError` once the others are
    checked. A config file's path (``config.cpp``, an ``.hpp``, ``model.cfg``) is checked
    as ``rtmschema check`` checks it named alone, not as an animation."""
    select, ignore = listed(select, "select"), listed(ignore, "ignore")
    if isinstance(source, (str, os.PathLike)) and (os.path.isdir(source)
                                                   or named_config(os.fspath(source))):
        results = check_tree([source], skeleton=skeleton, select=select, ignore=ignore, limits=limits)
        found = list(diagnostics(results))
        unread = [(r.path, r.error) for r in results if r.error is not None]
        if unread:
            raise UncheckedError(unread, found)
        return found
    if skeleton is None and skeleton_only(select):
        raise ValueError(skeleton_only(select)[0])
    return Checker(skeleton=skeleton, select=select, ignore=ignore, limits=limits)(source)
