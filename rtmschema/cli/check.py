"""``rtmschema check PATH...``: every deviation of RTM files from the format and the rules,
and of the addons' configs in folders (:mod:`rtmschema.checks.tree`).

Flags and settings are ruff's where ruff has one (names and meaning); every setting can
also come from a configuration file (:mod:`rtmschema.cli.settings`).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from collections.abc import Iterator
from dataclasses import replace
from contextlib import closing
from typing import Any

from ..checks.tree import iter_tree, named_config
from ..checks.checker import Checker, skeleton_only
from ..checks.diagnostics import Diagnostic, Severity
from ..checks.present import explain
from ..checks.report import FileResult
from ..checks.report.statistics import statistics, statistics_text
from ..checks.report.text import fix_lines, grouped_lines, summary_line, text_lines
from ..display import shown
from ..errors import RtmError
from ..fileio import reason
from ..schema import rule_specs
from ..schema.settings import SettingsError, settings_schema
from .arguments import whole_number
from .errors import error, note
from .interrupts import INTERRUPTS
from .limits import add_limit_arguments, limits_from
from .outputs import STDOUT, refuse_input, write_output
from . import check_fix
from .settings import Settings, resolve, show

#: Show a progress bar (on a terminal) from this many files on.
MANY = 20
#: The path that means standard input, as in ruff.
STDIN = "-"
#: The most worker processes ``-j`` may ask for.
MAX_JOBS = 256
#: The formats printed a file at a time, as files finish.
STREAMED = {"text": text_lines, "grouped": grouped_lines}


def _help(key: str) -> str:
    return settings_schema()[key].summary


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="report every deviation from the format and the rules",
        description="Check RTM files: every finding with its code, severity, data path, byte "
                    "offset and what was expected. In folders, the configs of every addon "
                    "(config.cpp with its includes, model.cfg) are checked with the "
                    "animations: rules RTM7xx at file:line:column, and each animation "
                    "against the skeleton of every class that plays it. Exit 0: no error "
                    "(with --strict: no warning either); 1: findings at that level; 2: usage "
                    "error, a path that cannot be read, or no file checked at all. Settings "
                    "also come from [tool.rtmschema] in the nearest pyproject.toml or an "
                    "rtmschema.toml (docs/settings.md).")
    p.add_argument("paths", nargs="*", metavar="PATH", default=["."],
                   help="files, folders (searched recursively for regular *.rtm files, "
                        "symlinked folders followed once; with the configs of the addons in "
                        "them), glob patterns, or - for standard input (default: .)")
    p.add_argument("--no-config", action="store_true",
                   help="check the animations of folders alone, without their configs "
                        "(config.cpp, model.cfg: rules RTM7xx, and the skeletons they choose)")
    codes = "comma-separated rule codes, prefixes (RTM1 = RTM1xx), slugs or ALL; repeatable"
    for key in ("select", "extend-select", "ignore"):
        p.add_argument(f"--{key}", action="append", metavar="RULES",
                       help=f"{_help(key)} ({codes})")
    for key in ("exclude", "extend-exclude"):
        p.add_argument(f"--{key}", action="append", metavar="GLOBS",
                       help=f"{_help(key)} (comma-separated; repeatable)")
    p.add_argument("--force-exclude", action="store_true",
                   help="apply the exclusions to files named on the command line too")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help=f"{_help('skeleton')} Overrides what the addons' configs choose.")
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
    p.add_argument("-j", "--jobs", type=whole_number(0, MAX_JOBS), default=1, metavar="N",
                   help=f"worker processes, 0..{MAX_JOBS} (default 1; 0: one per core; never "
                        "more than files or cores)")
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the report here ('-': stdout, the default); never one of the inputs")
    p.add_argument("--config", metavar="FILE",
                   help="read this configuration file (pyproject.toml or rtmschema.toml) "
                        "rather than looking for one")
    p.add_argument("--isolated", action="store_true",
                   help="read no settings file (pyproject.toml, rtmschema.toml), as ruff's")
    p.add_argument("--show-settings", action="store_true",
                   help="print the settings in force, each with where it came from, and exit")
    add_limit_arguments(p)
    check_fix.add_arguments(p)
    p.set_defaults(func=run, parser=p)


def _finish(settings: Settings, explained: bool, r: FileResult) -> FileResult:
    """A result as the report shows it: per-file ignores and severities of the settings
    applied, and (unless ``explained``) what a fault explains counted, not listed."""
    overrides = settings["severity"]
    # by file, looked up once a file: a file may have thousands of findings
    ignored: dict[str, frozenset[str]] = {r.path: settings.ignored_codes(r.path)}
    found: list[Diagnostic] = []
    for d in r.diagnostics:
        where = d.file or r.path
        if where not in ignored:
            ignored[where] = settings.ignored_codes(where)
        if d.code in ignored[where]:
            continue
        if d.code in overrides:
            d = replace(d, severity=Severity.parse(overrides[d.code]))
        found.append(d)
    counted = [c._replace(severity=Severity.parse(overrides[c.code])) if c.code in overrides else c
               for c in r.counted if c.code not in ignored[r.path]]
    if explained:
        return r._replace(diagnostics=found, counted=tuple(counted))
    kept, kept_counted, n = explain(found, counted)
    return r._replace(diagnostics=kept, counted=tuple(kept_counted), explained=n)


def counted_codes(settings: Settings, listing: bool) -> frozenset[str]:
    """The rules whose findings a report only counts: with ``listing`` (a text report
    of the findings), those of severity info (after the settings' ``severity``) unless
    ``show-info``; else none."""
    if not listing or settings["show-info"]:
        return frozenset()
    specs, overrides = rule_specs(), settings["severity"]
    return frozenset(code for code, spec in specs.items()
                     if Severity.parse(overrides.get(code, spec.severity)) == Severity.INFO)


def _stdin(checker: Checker, name: str) -> Iterator[FileResult]:
    try:
        yield FileResult(name, checker(sys.stdin.buffer))
    except (OSError, RtmError, MemoryError) as exc:
        yield FileResult(name, [], reason(exc))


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
        self.clear()
        sys.stdout.write(text)
        sys.stdout.flush()
        self.draw()

    def step(self) -> None:
        self.done += 1
        self.draw()

    def clear(self) -> None:
        if self.bar:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()

    def draw(self) -> None:
        if self.bar and self.done <= self.total:
            width = 30
            filled = width * self.done // self.total
            sys.stderr.write(f"\rchecking [{'#' * filled}{'.' * (width - filled)}] "
                             f"{self.done}/{self.total}")
            sys.stderr.flush()

    def close(self) -> None:
        if self.output is not None:
            write_output(self.output, "".join(self.parts))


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


def run(args: argparse.Namespace) -> int:
    stdin = STDIN in args.paths
    if stdin and len(args.paths) > 1:
        args.parser.error("- (standard input) cannot be checked together with other paths")
    if stdin and (args.fix or args.diff):
        args.parser.error("--fix and --diff mend files: not standard input (-)")
    if args.stdin_filename is not None and not stdin:
        args.parser.error("--stdin-filename names standard input: give - as the path")
    where = [args.stdin_filename or "."] if stdin else args.paths
    try:
        settings = resolve(_flag_values(args), where, config=args.config,
                           no_config=args.isolated)
    except SettingsError as exc:
        error(str(exc))
        return 2
    if args.show_settings:
        sys.stdout.write(show(settings))
        return 0
    flags = _flag_values(args)
    # Without a skeleton the RTM4xx rules run only against those configs choose; a
    # config named alone is no animation, which a skeleton would be needed for.
    animations = [p for p in args.paths if args.no_config or not named_config(p)]
    if settings["skeleton"] is None and animations and (
            args.no_config or not any(map(os.path.isdir, animations))):
        try:
            for why in skeleton_only(flags["select"]):
                args.parser.error(why)
        except ValueError as exc:
            args.parser.error(str(exc))
    output = None if args.output == STDOUT else args.output
    refuse_input(output, args.paths)
    out = _Out(output, False, 0)
    quiet = args.quiet or (args.silent and output is None)

    def progress(results: Iterator[FileResult], total: int) -> Iterator[FileResult]:
        out.total, out.bar = total, sys.stderr.isatty() and total >= MANY and not quiet
        return results

    limits = limits_from(args)
    left_out: list[str] = []  # what the exclusions took: checking nothing is then no error

    def excluded(path: str) -> bool:
        if settings.excluded(path):
            left_out.append(path)
            return True
        return False

    if stdin:
        checker = Checker(skeleton=settings["skeleton"], select=settings.codes, limits=limits)
        results = _stdin(checker, args.stdin_filename or STDIN)
    else:
        per_file = check_fix.per_file(args, settings["format"])
        # a generator: a bad skeleton raises at the first result
        results = iter_tree(args.paths, skeleton=settings["skeleton"], select=settings.codes,
                            configs=not args.no_config, jobs=workers(args.jobs, sys.maxsize),
                            excluded=excluded, force_exclude=args.force_exclude,
                            progress=progress, limits=limits, note=note, per_file=per_file,
                            counted=counted_codes(settings, per_file is None
                                                  and settings["format"] in STREAMED))
    with closing(results):  # however the run ends, the workers are stopped then
        return _report(args, settings, out, (_finish(settings, args.show_explained, r)
                                             for r in results), left_out)


def _report(args: argparse.Namespace, settings: Settings, out: _Out,
            results_iter: Iterator[FileResult], left_out: list[str]) -> int:
    """Print the results as they come, then the report's end; the exit code. No
    file checked is an error (exit 2) unless the exclusions left files out
    (``left_out``, filled while the results come)."""
    fmt, show_info = settings["format"], settings["show-info"]
    silent = args.silent and out.output is None  # a report asked for is still written
    quiet = args.quiet or silent
    streamed = STREAMED.get(fmt) if not (args.statistics or silent or args.diff) else None
    results = []
    for r in results_iter:
        INTERRUPTS.check()  # a Ctrl-C that got lost on the way stops the run here
        results.append(r)
        if r.error is not None:
            out.clear()
            error(f"{shown(r.path)}: {r.error}")
        if streamed is not None:
            out.write("".join(f"{line}\n" for line in streamed(r, show_info, args.unsafe_fixes)))
        out.step()
    out.clear()
    out.bar = False  # the report's end is printed without it
    if not results and not left_out:
        error(f"no file checked: no *.rtm file in {', '.join(map(shown, args.paths))}")
        return 2
    refuse_input(out.output, (r.path for r in results))  # a file found in a folder, too
    if args.diff:
        report, code = check_fix.diff_report(results, fmt)
        out.write(report)
        out.close()
        return code
    if silent:
        pass
    elif args.statistics:
        rows = statistics(results, show_info or fmt not in STREAMED)
        out.write(json.dumps(rows, indent=2) + "\n" if fmt == "json" else statistics_text(rows))
    elif streamed is not None:
        if not quiet:
            out.write("".join(f"{line}\n" for line in fix_lines(results, args.unsafe_fixes)))
            out.write(summary_line(results, show_info) + "\n")
    else:
        # imported when asked for: SARIF's names the package version, from its metadata,
        # whose import takes longer than the start of a check
        out.write(importlib.import_module(f"rtmschema.checks.report.{fmt}").render(results))
    out.close()
    return check_fix.exit_code(results, _exit_code(results, settings["strict"], args.exit_zero))
