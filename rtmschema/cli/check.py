"""``rtmschema check PATH...``: every deviation of RTM files from the format and the rules.

Flags and settings are ruff's where ruff has one (names and meaning); every setting can
also come from a configuration file (:mod:`rtmschema.cli.settings`).
"""

from __future__ import annotations

import argparse
import errno
import glob
import json
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
from typing import Any

from ..checks.checker import Checker
from ..checks.diagnostics import Severity
from ..checks.present import explain
from ..checks.report import (FileResult, grouped_lines, statistics, statistics_text, summary_line,
                             text_lines, to_json)
from ..checks.sarif import to_sarif
from ..errors import RtmError
from ..fileio import Source, atomic_write
from ..schema.settings import SettingsError, settings_schema
from . import reason
from .settings import Settings, resolve, show

#: Show a progress bar (on a terminal) from this many files on.
MANY = 20
#: The path that means standard input, as in ruff.
STDIN = "-"
#: The formats printed a file at a time, as files finish.
STREAMED = {"text": text_lines, "grouped": grouped_lines}


def _help(key: str) -> str:
    return settings_schema()[key].summary


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="report every deviation from the format and the rules",
        description="Check RTM files: every finding with its code, severity, data path, byte "
                    "offset and what was expected. Exit 0: no error (with --strict: no "
                    "warning either); 1: findings at that level; 2: usage error or a path "
                    "that cannot be read. Settings also come from [tool.rtmschema] in the "
                    "nearest pyproject.toml or an rtmschema.toml (docs/settings.md).")
    p.add_argument("paths", nargs="*", metavar="PATH", default=["."],
                   help="files, folders (searched recursively for *.rtm), glob patterns, or - "
                        "for standard input (default: .)")
    codes = "comma-separated rule codes, prefixes (RTM1 = RTM1xx), slugs or ALL; repeatable"
    for key in ("select", "extend-select", "ignore"):
        p.add_argument(f"--{key}", action="append", metavar="RULES",
                       help=f"{_help(key)} ({codes})")
    for key in ("exclude", "extend-exclude"):
        p.add_argument(f"--{key}", action="append", metavar="GLOBS",
                       help=f"{_help(key)} (comma-separated; repeatable)")
    p.add_argument("--force-exclude", action="store_true",
                   help="apply the exclusions to files named on the command line too")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]", help=_help("skeleton"))
    p.add_argument("--format", choices=settings_schema()["format"].choices,
                   help=f"{_help('format')} (default: text)")
    p.add_argument("--strict", action=argparse.BooleanOptionalAction, help=_help("strict"))
    p.add_argument("--show-info", action=argparse.BooleanOptionalAction, help=_help("show-info"))
    p.add_argument("--show-explained", action="store_true",
                   help="list the findings a fault explains too (a truncated file's names and "
                        "matrices read by a lying count)")
    p.add_argument("--statistics", action="store_true",
                   help="print how many findings each rule gave, not the findings")
    p.add_argument("--exit-zero", action="store_true",
                   help="exit 0 even when there are findings (2 still for unreadable input)")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="print the findings and nothing else (no summary, no progress)")
    p.add_argument("-s", "--silent", action="store_true",
                   help="print nothing but errors; the exit code says what was found")
    p.add_argument("--stdin-filename", metavar="PATH",
                   help="the name to report standard input (-) under; also what "
                        "per-file-ignores and the configuration search see")
    p.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                   help="worker processes (default 1; 0: one per core; never more than "
                        "files or cores)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the report here, not to stdout")
    p.add_argument("--config", metavar="FILE",
                   help="read this configuration file (pyproject.toml or rtmschema.toml) "
                        "rather than looking for one")
    p.add_argument("--no-config", "--isolated", action="store_true", dest="no_config",
                   help="read no configuration file (--isolated, as ruff calls it)")
    p.add_argument("--show-settings", action="store_true",
                   help="print the settings in force, each with where it came from, and exit")
    p.set_defaults(func=run, parser=p)


def _is_rtm(name: str) -> bool:
    return name.lower().endswith(".rtm")


def _walk(folder: str, excluded: Callable[[str], bool]) -> list[str]:
    """The ``*.rtm`` files (any case) under ``folder``, not descending into excluded folders."""
    found = []
    for root, dirs, names in os.walk(folder):
        dirs[:] = [d for d in dirs if not excluded(os.path.join(root, d))]
        # a dangling link is listed, then reported as unreadable
        found += [p for p in (str(Path(root, n)) for n in names) if _is_rtm(p) and not excluded(p)]
    return sorted(found)


def expand(paths: Iterable[str], excluded: Callable[[str], bool] = lambda path: False,
           force_exclude: bool = False) -> list[str]:
    """Files named, found in folders (recursively, ``*.rtm`` in any case) or matched by
    globs (a matched folder is searched), in order, each once; ``excluded`` paths are
    left out of folders and globs, and out of files named only with ``force_exclude``.
    A path that names nothing raises FileNotFoundError."""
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


def check_file(checker: Checker, explained: bool, item: tuple[str, Source, frozenset[str]]
               ) -> FileResult:
    """One file's result; ``explained``: keep the findings a fault explains."""
    name, source, skip = item
    try:
        found = checker(source, skip)
    except OSError as exc:
        return FileResult(name, [], reason(exc))
    if explained:
        return FileResult(name, found)
    kept, n = explain(found)
    return FileResult(name, kept, explained=n)


def cores() -> int:
    """The cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1  # pragma: no cover (macOS, Windows)


def workers(jobs: int, n_files: int) -> int:
    """Worker processes for ``-j jobs``: 0 is one a core; never more than files or cores."""
    return max(1, min(jobs or cores(), cores(), n_files))


class _Out:
    """Where the report goes: stdout as it comes (clearing the progress bar first), or,
    with ``-o``, gathered and written atomically at the end."""

    def __init__(self, output: str | None, bar: bool, total: int) -> None:
        self.output, self.bar, self.total, self.done = output, bar, total, 0
        self.parts: list[str] = []

    def write(self, text: str) -> None:
        if not text:
            return
        if self.output is not None:
            self.parts.append(text)
            return
        if self.bar:
            sys.stderr.write("\r\033[K")
        sys.stdout.write(text)
        sys.stdout.flush()
        self.draw()

    def step(self) -> None:
        self.done += 1
        self.draw()

    def draw(self) -> None:
        if self.bar:
            width = 30
            filled = width * self.done // self.total
            sys.stderr.write(f"\rchecking [{'#' * filled}{'.' * (width - filled)}] "
                             f"{self.done}/{self.total}")
            sys.stderr.flush()

    def close(self) -> None:
        if self.bar:
            sys.stderr.write("\r\033[K")
        if self.output is not None:
            atomic_write(self.output, "".join(self.parts).encode("utf-8"))


def _exit_code(results: list[FileResult], strict: bool, exit_zero: bool) -> int:
    if any(r.error is not None for r in results):
        return 2
    if exit_zero:
        return 0
    fails = Severity.WARNING if strict else Severity.ERROR
    return int(any(d.severity >= fails for r in results for d in r.diagnostics))


def _flag_values(args: argparse.Namespace) -> dict[str, Any]:
    """The command line's value for each setting, None where not given."""
    def split(values: list[str] | None) -> list[str] | None:
        if values is None:
            return None
        return [v.strip() for value in values for v in value.split(",") if v.strip()]

    return {"select": split(args.select), "extend-select": split(args.extend_select),
            "ignore": split(args.ignore), "exclude": split(args.exclude),
            "extend-exclude": split(args.extend_exclude), "skeleton": args.skeleton,
            "format": args.format, "strict": args.strict, "show-info": args.show_info}


def _error(message: str) -> int:
    print(f"rtmschema: error: {message}", file=sys.stderr)
    return 2


def run(args: argparse.Namespace) -> int:
    if args.jobs < 0:
        args.parser.error(f"argument -j/--jobs: {args.jobs} is below 0 (0 means one per core)")
    stdin = STDIN in args.paths
    if stdin and len(args.paths) > 1:
        args.parser.error("- (standard input) cannot be checked together with other paths")
    if args.stdin_filename is not None and not stdin:
        args.parser.error("--stdin-filename names standard input: give - as the path")
    where = [args.stdin_filename or "."] if stdin else args.paths
    try:
        settings = resolve(_flag_values(args), where, config=args.config,
                           no_config=args.no_config)
    except SettingsError as exc:
        return _error(str(exc))
    if args.show_settings:
        sys.stdout.write(show(settings))
        return 0
    try:
        checker = Checker(skeleton=settings["skeleton"], levels=settings.levels,
                          severity=settings["severity"])
    except RtmError as exc:  # a model.cfg that cannot be read or is no skeleton
        return _error(str(exc))
    if stdin:
        name = args.stdin_filename or STDIN
        items = [(name, sys.stdin.buffer, settings.ignored_codes(name))]
    else:
        files = expand(args.paths, settings.excluded, args.force_exclude)
        items = [(f, f, settings.ignored_codes(f)) for f in files]
    return _report(args, settings, checker, items)


def _report(args: argparse.Namespace, settings: Settings, checker: Checker,
            items: list[tuple[str, Source, frozenset[str]]]) -> int:
    fmt, show_info = settings["format"], settings["show-info"]
    silent = args.silent and args.output is None  # a report asked for is still written
    quiet = args.quiet or silent
    one = partial(check_file, checker, args.show_explained)
    n = workers(args.jobs, len(items))
    pool = ProcessPoolExecutor(max_workers=n) if n > 1 else None
    results_iter: Iterator[FileResult] = (pool.map(one, items, chunksize=4) if pool is not None
                                          else map(one, items))
    bar = sys.stderr.isatty() and len(items) >= MANY and not quiet
    out = _Out(args.output, bar, len(items))
    streamed = STREAMED.get(fmt) if not (args.statistics or silent) else None
    results = []
    try:
        for r in results_iter:
            results.append(r)
            if r.error is not None:
                print(f"rtmschema: error: {r.path}: {r.error}", file=sys.stderr)
            if streamed is not None:
                out.write("".join(f"{line}\n" for line in streamed(r, show_info)))
            out.step()
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    if silent:
        pass
    elif args.statistics:
        rows = statistics(results, show_info or fmt not in STREAMED)
        out.write(json.dumps(rows, indent=2) + "\n" if fmt == "json" else statistics_text(rows))
    elif streamed is not None:
        if not quiet:
            out.write(summary_line(results, show_info) + "\n")
    else:
        out.write({"json": to_json, "sarif": to_sarif}[fmt](results))
    out.close()
    return _exit_code(results, settings["strict"], args.exit_zero)
