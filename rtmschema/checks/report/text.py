"""The text report: a line a finding, ``path:0x1A4: RTM101 error frames[3].time: message``,
then a summary line."""

from __future__ import annotations

from collections.abc import Sequence

from ..diagnostics import Severity
from . import FileResult, summary


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 or word == "info" else f"{n} {word}s"


def render(results: Sequence[FileResult], *, show_info: bool = True) -> str:
    """The report of ``results`` (a config's finding: ``config.cpp:123:17: RTM701
    error Cfg.States.Walk.file: message``). Without ``show_info`` info findings
    are only counted: most real files carry junk after the NUL of every name
    (RTM206), and a line for each would bury the warnings."""
    lines = []
    for r in results:
        if r.error is not None:
            lines.append(f"{r.path}: cannot be read: {r.error}")
        lines.extend(f"{r.path}:{d.where + ':' if d.where else ''} {d.code} {d.severity} "
                     f"{d.path}: {d.message}"
                     for d in r.diagnostics if show_info or d.severity > Severity.INFO)
    s = summary(results)
    found = ", ".join(_plural(s[str(sev)], str(sev)) for sev in sorted(Severity, reverse=True))
    if s["info"] and not show_info:
        found += " (not shown: --show-info)"
    tail = f"; {_plural(s['unreadable'], 'file')} unreadable" if s["unreadable"] else ""
    lines.append(f"{_plural(s['files'], 'file')} checked, {s['clean']} clean: {found}{tail}")
    return "\n".join(lines) + "\n"
