"""``rtmschema check PATH...``: every deviation of RTM files from the format and the rules."""

from __future__ import annotations

import argparse
import errno
import glob
import os
import sys
from collections.abc import Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path

from ..checks.checker import Checker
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
                    "offset and what was expected. Exit 0: no error (with --strict: no "
                    "warning either); 1: findings at that level; 2: usage error or a path "
                    "that cannot be read.")
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="files, folders (searched recursively for *.rtm) or glob patterns")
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
    p.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                   help="worker processes (default 1)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the report here, not to stdout")
    check_fix.add_arguments(p)
    p.set_defaults(func=run, parser=p)


def _is_rtm(path: Path) -> bool:
    # not is_file(): a dangling link is listed, then reported as unreadable
    return path.suffix.lower() == ".rtm" and not path.is_dir()


def expand(paths: Iterable[str]) -> list[str]:
    """Files named, found in folders (recursively, ``*.rtm`` in any case) or
    matched by globs, in order, each once. A path that names nothing raises
    FileNotFoundError."""
    found: dict[str, None] = {}
    for arg in paths:
        if os.path.isdir(arg):
            hits = sorted(str(p) for p in Path(arg).rglob("*") if _is_rtm(p))
        elif os.path.exists(arg):
            hits = [arg]
        else:
            hits = sorted(glob.glob(arg, recursive=True)) if glob.has_magic(arg) else []
            hits = [h for h in hits if os.path.isfile(h)]
            if not hits:
                raise FileNotFoundError(errno.ENOENT, "no such file, folder or match", arg)
        found.update(dict.fromkeys(hits))
    return list(found)


def check_file(checker: Checker, path: str) -> FileResult:
    try:
        return FileResult(path, checker(path))
    except OSError as exc:
        return FileResult(path, [], exc.strerror or str(exc))


def _progress(results: Iterator[FileResult], total: int) -> Iterator[FileResult]:
    """Pass results through, drawing a bar on stderr."""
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
        checker = Checker(skeleton=args.skeleton, select=args.select, ignore=args.ignore)
    except ValueError as exc:
        args.parser.error(str(exc))
    files = expand(args.paths)
    one = check_fix.job(args, checker) or partial(check_file, checker)
    if args.jobs > 1 and len(files) > 1:
        pool = ProcessPoolExecutor(max_workers=min(args.jobs, len(files)))
        results_iter: Iterator[FileResult] = pool.map(one, files, chunksize=4)
    else:
        pool, results_iter = None, map(one, files)
    try:
        if sys.stderr.isatty() and len(files) >= MANY:
            results_iter = _progress(results_iter, len(files))
        results = list(results_iter)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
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
