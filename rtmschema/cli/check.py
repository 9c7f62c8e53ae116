"""``rtmschema check PATH...``: every deviation of RTM files from the format and the rules,
and of the addons' configs in folders (:mod:`rtmschema.checks.addon`)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator

from ..checks.addon import check_tree
from ..checks.checker import select_codes, skeleton_only
from ..checks.diagnostics import Severity
from ..checks.report import FileResult, text, to_json
from ..checks.sarif import to_sarif
from ..display import shown
from .arguments import whole_number
from .errors import error, note
from .interrupts import INTERRUPTS
from .limits import add_limit_arguments, limits_from
from .outputs import refuse_input, write_output

#: Show a progress bar (on a terminal) from this many files on.
MANY = 20
#: The most worker processes ``-j`` may ask for.
MAX_JOBS = 256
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
                    "error, a path that cannot be read, or no file checked at all.")
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="files, folders (searched recursively for regular *.rtm files, "
                        "symlinked folders followed once; with the configs of the addons in "
                        "them) or glob patterns")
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
    p.add_argument("-j", "--jobs", type=whole_number(1, MAX_JOBS), default=1, metavar="N",
                   help=f"worker processes, 1..{MAX_JOBS} (default 1)")
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the report here ('-': stdout, the default); never one of the inputs")
    add_limit_arguments(p)
    p.set_defaults(func=run, parser=p)


def _watched(results: Iterator[FileResult], total: int) -> Iterator[FileResult]:
    """Pass results through: a Ctrl-C that got lost on the way stops the run at the
    next file; on a terminal, from MANY files on, a bar is drawn on stderr (and
    cleared at the end, and on Ctrl-C)."""
    bar = sys.stderr.isatty() and total >= MANY
    width = 30
    try:
        for done, result in enumerate(results, 1):
            INTERRUPTS.check()
            if bar:
                filled = width * done // total
                sys.stderr.write(f"\rchecking [{'#' * filled}{'.' * (width - filled)}] "
                                 f"{done}/{total}")
                sys.stderr.flush()
            yield result
    finally:
        if bar:
            sys.stderr.write("\r\033[K")


def _exit_code(results: list[FileResult], strict: bool) -> int:
    if any(r.error is not None for r in results):
        return 2
    fails = Severity.WARNING if strict else Severity.ERROR
    return int(any(d.severity >= fails for r in results for d in r.diagnostics))


def run(args: argparse.Namespace) -> int:
    try:
        select_codes(args.select, args.ignore)
        # Without a skeleton the RTM4xx rules run only against those configs choose.
        if args.skeleton is None and (args.no_config or not any(map(os.path.isdir, args.paths))):
            for why in skeleton_only(args.select):
                args.parser.error(why)
    except ValueError as exc:
        args.parser.error(str(exc))
    results = check_tree(args.paths, skeleton=args.skeleton, select=args.select,
                         ignore=args.ignore, configs=not args.no_config, jobs=args.jobs,
                         progress=_watched, limits=limits_from(args), note=note)
    if not results:
        error(f"no file checked: no *.rtm file in {', '.join(map(shown, args.paths))}")
        return 2
    refuse_input(args.output, (r.path for r in results))
    for r in results:
        if r.error is not None:
            error(f"{shown(r.path)}: {r.error}")
    if args.format == "text":
        report = text(results, show_info=args.show_info)
    else:
        report = {"json": to_json, "sarif": to_sarif}[args.format](results)
    write_output(args.output, report)
    return _exit_code(results, args.strict)
