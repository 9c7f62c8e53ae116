"""``check --fix``, ``--unsafe-fixes`` and ``--diff``: the fix flow of ``rtmschema check``.

With ``--fix`` each file's fixable findings are mended (:mod:`rtmschema.checks.fixing`),
the file is written back in place (atomically, in its own format) and the report lists
what is left. ``--diff`` writes nothing: it prints, per file, what fixing would
change (:mod:`rtmschema.diff`) and exits 1 when anything would.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from functools import partial

from ..checks.checker import Checker
from ..checks.fixing import fix_bytes
from ..checks.report import FileResult
from ..diff import diff
from ..fileio import atomic_write, read_source


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--fix", action="store_true",
                   help="apply the safe fixes of the findings ([*]) to the files, in place and "
                        "atomically, then report what is left")
    p.add_argument("--unsafe-fixes", action="store_true",
                   help="with --fix or --diff, apply the unsafe fixes too (they may change what "
                        "the game plays; see docs/rules.md); marks them [*] in the report")
    p.add_argument("--diff", action="store_true",
                   help="write nothing: print what --fix would change in each file (frames, "
                        "bones, names, values); exit 1 when something would change")


def fix_file(checker: Checker, unsafe: bool, write: bool, path: str) -> FileResult:
    """Fix one file (written back when ``write``); its result holds what is left."""
    try:
        data = read_source(path)
    except OSError as exc:
        return FileResult(path, [], exc.strerror or str(exc))
    result = fix_bytes(data, checker, unsafe=unsafe)
    if not result.changed:
        return FileResult(path, result.remaining, note=result.reason)
    assert result.before is not None and result.after is not None
    changes = tuple(diff(result.before, result.after))
    fixed = sum(result.fixed.values())
    if write:
        try:
            atomic_write(path, result.data)
        except OSError as exc:
            return FileResult(path, result.found,
                              note=f"cannot be written ({exc.strerror or exc}); left as it was")
    return FileResult(path, result.remaining, fixed=fixed, changes=changes)


def job(args: argparse.Namespace, checker: Checker) -> Callable[[str], FileResult] | None:
    """The per-file work of ``--fix`` / ``--diff``; None for a plain check."""
    if not (args.fix or args.diff):
        return None
    return partial(fix_file, checker, args.unsafe_fixes, not args.diff)


def print_diff(results: Sequence[FileResult]) -> int:
    """``--diff``'s output: per file what would change; 1 when something would."""
    out = []
    for r in results:
        if r.changes:
            out.append(f"{r.path}: would fix {r.fixed} finding{'s' * (r.fixed != 1)}")
            out += [f"  {change}" for change in r.changes]
    would = [r for r in results if r.changes]
    total = sum(r.fixed for r in would)
    out.append(f"would fix {total} finding{'s' * (total != 1)} in {len(would)} "
               f"file{'s' * (len(would) != 1)}" if would else "nothing to fix")
    sys.stdout.write("\n".join(out) + "\n")
    return 1 if would else 0
