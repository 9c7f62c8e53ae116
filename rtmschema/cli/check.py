"""``rtmschema check PATH...``: every deviation of RTM files from the format and the rules."""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Iterator
from functools import partial

from ..checks.checker import Checker
from ..checks.diagnostics import Severity
from ..checks.report import FileResult, text, to_json
from ..checks.sarif import to_sarif
from ..display import shown
from ..errors import RtmError
from .arguments import whole_number
from .errors import error, note, reason
from .interrupts import INTERRUPTS
from .inputs import Input, expand, read_input
from .limits import add_limit_arguments, limits_from
from .outputs import refuse_input, write_output
from .pool import mapped

#: Show a progress bar (on a terminal) from this many files on.
MANY = 20
#: The most worker processes ``-j`` may ask for.
MAX_JOBS = 256
_FORMATS = ("text", "json", "sarif")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="report every deviation from the format and the rules",
        description="Check RTM files: every finding with its code, severity, data path, byte "
                    "offset and what was expected. Exit 0: no error (with --strict: no "
                    "warning either); 1: findings at that level; 2: usage error, a path "
                    "that cannot be read, or no file checked at all.")
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="files, folders (searched recursively for regular *.rtm files; "
                        "symlinked folders are followed once) or glob patterns")
    p.add_argument("--format", choices=_FORMATS, default="text", help="report format (text)")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="check the bones against a skeleton (rules RTM4xx)")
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


def check_file(checker: Checker, item: Input) -> FileResult:
    INTERRUPTS.check()
    if item.error is not None:
        return FileResult(item.path, [], item.error)
    try:
        return FileResult(item.path, checker(read_input(item, checker.limits.file_bytes)))
    except (OSError, RtmError, MemoryError) as exc:
        return FileResult(item.path, [], reason(exc))


def _lost(item: Input, exitcode: int) -> FileResult:
    """The result of a file whose worker process died checking it."""
    how = f"killed by {signal.Signals(-exitcode).name}" if exitcode < 0 else f"exit {exitcode}"
    return FileResult(item.path, [], f"the worker process checking it died ({how})")


def _progress(results: Iterator[FileResult], total: int) -> Iterator[FileResult]:
    """Pass results through, drawing a bar on stderr (cleared at the end, and on Ctrl-C)."""
    width = 30
    try:
        for done, result in enumerate(results, 1):
            filled = width * done // total
            sys.stderr.write(f"\rchecking [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
            sys.stderr.flush()
            yield result
    finally:
        sys.stderr.write("\r\033[K")


def _exit_code(results: list[FileResult], strict: bool) -> int:
    if any(r.error is not None for r in results):
        return 2
    fails = Severity.WARNING if strict else Severity.ERROR
    return int(any(d.severity >= fails for r in results for d in r.diagnostics))


def run(args: argparse.Namespace) -> int:
    try:
        checker = Checker(skeleton=args.skeleton, select=args.select, ignore=args.ignore,
                          limits=limits_from(args))
    except ValueError as exc:
        args.parser.error(str(exc))
    files, notes = expand(args.paths)
    for message in notes:
        note(message)
    if not files:
        error(f"no file checked: no *.rtm file in {', '.join(map(shown, args.paths))}")
        return 2
    refuse_input(args.output, (f.path for f in files))
    with mapped(partial(check_file, checker), files, args.jobs, _lost) as results_iter:
        if sys.stderr.isatty() and len(files) >= MANY:
            results_iter = _progress(results_iter, len(files))
        results = list(results_iter)
    for r in results:
        if r.error is not None:
            error(f"{shown(r.path)}: {r.error}")
    if args.format == "text":
        report = text(results, show_info=args.show_info)
    else:
        report = {"json": to_json, "sarif": to_sarif}[args.format](results)
    write_output(args.output, report)
    return _exit_code(results, args.strict)
