"""``rtmschema check PATH...``: every deviation of RTM files from the format and the rules,
and of the addons' configs in folders (:mod:`rtmschema.checks.addon`)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator

from ..checks.addon import check_tree
from ..checks.checker import select_codes
from ..checks.diagnostics import Severity
from ..fileio import atomic_write
from ..checks.report import FileResult, text, to_json
from ..checks.sarif import to_sarif
from . import check_fix

#: Show a progress bar (on a terminal) from this many files on.
MANY = 20
_FORMATS = ("text", "json", "sarif")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="report every deviation from the format and the rules",
        description="Check RTM files: every finding with its code, severity, data path, byte "
                    "offset and what was expected. In folders, the configs of every addon "
                    "(config.cpp with its includes, model.cfg) are checked with the "
                    "animations: rules RTM7xx at file:line:column, and each animation "
                    "against the skeleton of every class that plays it. Exit 0: no error "
                    "(with --strict: no warning either); 1: findings at that level; 2: usage "
                    "error or a path that cannot be read.")
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="files, folders (searched recursively for *.rtm; with the configs of "
                        "the addons in them) or glob patterns")
    p.add_argument("--no-config", action="store_true",
                   help="check the animations of folders alone, without their configs "
                        "(config.cpp, model.cfg: rules RTM7xx, and the skeletons they choose)")
    p.add_argument("--format", choices=_FORMATS, default="text", help="report format (text)")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="check the bones of every animation against this skeleton (rules "
                        "RTM4xx), whatever the configs choose")
    p.add_argument("--select", metavar="CODES",
                   help="comma-separated codes or prefixes to check (RTM1 = RTM1xx); default all")
    p.add_argument("--ignore", metavar="CODES", help="comma-separated codes or prefixes to skip")
    p.add_argument("--strict", action="store_true", help="warnings fail too (exit 1)")
    p.add_argument("--show-info", action="store_true",
                   help="list info findings in the text report too (they are always counted, "
                        "and always in json and sarif)")
    p.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                   help="worker processes (default 1)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the report here, not to stdout")
    check_fix.add_arguments(p)
    p.set_defaults(func=run, parser=p)


def _progress(results: Iterator[FileResult], total: int) -> Iterator[FileResult]:
    """Pass results through, drawing a bar on stderr (from MANY files on)."""
    if total < MANY:
        yield from results
        return
    width = 30
    for done, result in enumerate(results, 1):
        filled = width * done // total
        sys.stderr.write(f"\rchecking [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
        sys.stderr.flush()
        yield result
    sys.stderr.write("\r\033[K")


def _exit_code(results: list[FileResult], strict: bool) -> int:
    if any(r.error is not None for r in results):
        return 2
    fails = Severity.WARNING if strict else Severity.ERROR
    return int(any(d.severity >= fails for r in results for d in r.diagnostics))


def run(args: argparse.Namespace) -> int:
    if args.jobs < 1:
        args.parser.error("-j must be at least 1")
    try:
        select_codes(args.select, args.ignore)
    except ValueError as exc:
        args.parser.error(str(exc))
    progress = _progress if sys.stderr.isatty() else None
    results = check_tree(args.paths, skeleton=args.skeleton, select=args.select,
                         ignore=args.ignore, configs=not args.no_config, jobs=args.jobs,
                         progress=progress, per_file=check_fix.job(args))
    for r in results:
        if r.error is not None:
            print(f"rtmschema: error: {r.path}: {r.error}", file=sys.stderr)
    if args.diff:
        report, code = check_fix.diff_report(results, args.format)
    else:
        if args.format == "text":
            report = text(results, show_info=args.show_info, unsafe_fixes=args.unsafe_fixes)
        else:
            report = {"json": to_json, "sarif": to_sarif}[args.format](results)
        code = check_fix.exit_code(results, _exit_code(results, args.strict))
    if args.output:
        atomic_write(args.output, report.encode("utf-8"))
    else:
        sys.stdout.write(report)
    return code
