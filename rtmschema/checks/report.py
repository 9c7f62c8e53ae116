"""The results of checking many files, and their text and JSON forms.

(SARIF is in :mod:`rtmschema.checks.sarif`.)
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Sequence
from typing import Any, NamedTuple

from .diagnostics import Diagnostic, Severity


class FileResult(NamedTuple):
    """One checked file: its findings, or why it could not be read. With
    ``--fix``: ``diagnostics`` are what is left, ``fixed`` how many findings
    the fixes removed, ``note`` why fixable ones were left (the file cannot
    be read whole), ``unwritable`` why the fixed file could not be written
    (it is then as it was, and ``diagnostics`` are its findings), ``changes``
    what fixing changed."""

    path: str
    diagnostics: list[Diagnostic]
    error: str | None = None
    fixed: int = 0
    note: str | None = None
    unwritable: str | None = None
    changes: tuple[Any, ...] = ()  # rtmschema.diff.Change


def summary(results: Sequence[FileResult]) -> dict[str, int]:
    """Files checked, clean and unreadable, and findings by severity."""
    counts = Counter(str(d.severity) for r in results for d in r.diagnostics)
    return {
        "files": len(results),
        "clean": sum(1 for r in results if r.error is None and not r.diagnostics),
        "unreadable": sum(1 for r in results if r.error is not None),
        "fixed": sum(r.fixed for r in results),
        **{str(s): counts[str(s)] for s in sorted(Severity, reverse=True)},
    }


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 or word == "info" else f"{n} {word}s"


def _fix_hint(results: Sequence[FileResult], unsafe_fixes: bool) -> list[str]:
    """ruff's hint: how many findings ``--fix`` would mend, and how many more
    ``--unsafe-fixes`` would."""
    found = [d for r in results for d in r.diagnostics]
    now = sum(1 for d in found if d.fixable(unsafe_fixes))
    more = sum(1 for d in found if d.fixable(True)) - now
    if not now and not more:
        return []
    hint = f"[*] {now} fixable with --fix" if now else f"{more} fixable with --fix --unsafe-fixes"
    if now and more:
        hint += f" ({more} more with --unsafe-fixes)"
    return [hint]


def text(results: Sequence[FileResult], *, show_info: bool = True,
         unsafe_fixes: bool = False) -> str:
    """``path:0x1A4: RTM101 error frames[3].time: message`` (a config's finding:
    ``config.cpp:123:17: RTM701 error Cfg.States.Walk.file: message``), a line a
    finding (``RTM202 [*] warning`` when ``--fix`` would mend it), then how many
    were fixed or are fixable, then a summary line.
    Without ``show_info`` info findings are only counted: most real files
    carry junk after the NUL of every name (RTM206), and a line for each would
    bury the warnings."""
    lines = []
    for r in results:
        if r.error is not None:
            lines.append(f"{r.path}: cannot be read: {r.error}")
        if r.note is not None:
            lines.append(f"{r.path}: not fixed: {r.note}")
        if r.unwritable is not None:
            lines.append(f"{r.path}: cannot be written, left as it was: {r.unwritable}")
        lines.extend(f"{r.path}:{d.where + ':' if d.where else ''} {d.code}"
                     f"{' [*]' * d.fixable(unsafe_fixes)} {d.severity} {d.path}: {d.message}"
                     for d in r.diagnostics if show_info or d.severity > Severity.INFO)
    s = summary(results)
    found = ", ".join(_plural(s[str(sev)], str(sev)) for sev in sorted(Severity, reverse=True))
    if s["info"] and not show_info:
        found += " (not shown: --show-info)"
    tail = f"; {_plural(s['unreadable'], 'file')} unreadable" if s["unreadable"] else ""
    if s["fixed"]:
        files = sum(1 for r in results if r.fixed)
        lines.append(f"fixed {_plural(s['fixed'], 'finding')} in {_plural(files, 'file')}")
    lines += _fix_hint(results, unsafe_fixes)
    lines.append(f"{_plural(s['files'], 'file')} checked, {s['clean']} clean: {found}{tail}")
    return "\n".join(lines) + "\n"


def to_json(results: Sequence[FileResult]) -> str:
    """``{"files": [{"path", "diagnostics": [...]}], "summary": {...}}``; every
    file is listed, a clean one with an empty list, an unreadable one with
    ``"error"``."""
    files: list[dict[str, Any]] = []
    for r in results:
        entry: dict[str, Any] = {"path": r.path,
                                 "diagnostics": [d.to_dict() for d in r.diagnostics]}
        if r.error is not None:
            entry["error"] = r.error
        if r.fixed or r.note is not None or r.unwritable is not None:
            entry["fixed"] = r.fixed
        for key, why in (("not_fixed", r.note), ("unwritable", r.unwritable)):
            if why is not None:
                entry[key] = why
        files.append(entry)
    return json.dumps({"files": files, "summary": summary(results)}, indent=2) + "\n"
