"""The results of checking many files, and their text and JSON forms.

(SARIF is in :mod:`rtmschema.checks.sarif`.)
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Sequence
from typing import Any, NamedTuple

from ..display import shown
from .diagnostics import Diagnostic, Severity


class FileResult(NamedTuple):
    """One checked file: its findings, or why it could not be read."""

    path: str
    diagnostics: list[Diagnostic]
    error: str | None = None


def summary(results: Sequence[FileResult]) -> dict[str, int]:
    """Files checked, clean and unreadable, and findings by severity."""
    counts = Counter(str(d.severity) for r in results for d in r.diagnostics)
    return {
        "files": len(results),
        "clean": sum(1 for r in results if r.error is None and not r.diagnostics),
        "unreadable": sum(1 for r in results if r.error is not None),
        **{str(s): counts[str(s)] for s in sorted(Severity, reverse=True)},
    }


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 or word == "info" else f"{n} {word}s"


def text(results: Sequence[FileResult], *, show_info: bool = True) -> str:
    """``path:0x1A4: RTM101 error frames[3].time: message`` (a config's finding:
    ``config.cpp:123:17: RTM701 error Cfg.States.Walk.file: message``), a line a
    finding, then a summary line. Without ``show_info`` info findings are only counted:
    most real files carry junk after the NUL of every name (RTM206), and a
    line for each would bury the warnings. File names are :func:`shown` escaped."""
    lines = []
    for r in results:
        path = shown(r.path)
        if r.error is not None:
            lines.append(f"{path}: cannot be read: {r.error}")
        lines.extend(f"{path}:{d.where + ':' if d.where else ''} {d.code} {d.severity} "
                     f"{d.path}: {d.message}"
                     for d in r.diagnostics if show_info or d.severity > Severity.INFO)
    s = summary(results)
    found = ", ".join(_plural(s[str(sev)], str(sev)) for sev in sorted(Severity, reverse=True))
    if s["info"] and not show_info:
        found += " (not shown: --show-info)"
    tail = f"; {_plural(s['unreadable'], 'file')} unreadable" if s["unreadable"] else ""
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
        files.append(entry)
    return json.dumps({"files": files, "summary": summary(results)}, indent=2,
                      allow_nan=False) + "\n"
