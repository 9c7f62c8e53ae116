"""The text reports: a line a finding, ``path:0x1A4: RTM101 error frames[3].time: message``
(:func:`text_lines`), or ruff's ``grouped`` form (:func:`grouped_lines`), made a file at a
time so that ``check`` can print each file's findings as soon as it is done, and a
summary line to end with (:func:`summary_line`); :func:`render` is the whole report."""

from __future__ import annotations

from collections.abc import Sequence

from ...display import shown
from ..diagnostics import Diagnostic, Severity
from ..present import Group, explains, group
from . import FileResult, listed, summary


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 or word == "info" else f"{n} {word}s"


def _message(result: FileResult, g: Group, first_fault: bool) -> str:
    if first_fault and result.explained:
        return (f"{g.message} [{_plural(result.explained, 'finding')} it explains not listed: "
                f"--show-explained]")
    return g.message


def _groups(result: FileResult, show_info: bool) -> list[tuple[Group, str, str]]:
    """The file's listed findings grouped, each with its path and message to print, which
    may quote a config's text or a folder's name: a newline or an escape sequence there
    is shown escaped (:func:`~rtmschema.display.shown`), never printed."""
    out, noted = [], False
    for g in group(listed(result, show_info)):
        fault = not noted and bool(explains(g.first.code))
        noted = noted or fault
        out.append((g, shown(g.path), shown(_message(result, g, fault))))
    return out


def _fix_notes(result: FileResult) -> list[str]:
    """Why ``--fix`` left a file as it was."""
    lines = [f"not fixed: {shown(result.note)}"] if result.note is not None else []
    if result.unwritable is not None:
        lines.append(f"cannot be written, left as it was: {shown(result.unwritable)}")
    return lines


def _marked(d: Diagnostic, unsafe_fixes: bool) -> str:
    """``RTM202 [*]`` for a finding ``--fix`` mends (ruff's mark), else the code."""
    return f"{d.code} [*]" if d.fixable(unsafe_fixes) else d.code


def text_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = False) -> list[str]:
    """``path:0x1A4: RTM101 error frames[3].time: message`` (a config's finding:
    ``config.cpp:123:17: RTM701 error Cfg.States.Walk.file: message``), a line a finding
    (one for a rule's findings at one place in many frames: ``frames[3..27]``);
    ``RTM202 [*]`` marks one ``--fix`` mends."""
    path = shown(result.path)
    lines = [f"{path}: cannot be read: {shown(result.error)}"] if result.error is not None else []
    lines += [f"{path}: {note}" for note in _fix_notes(result)]
    lines += [f"{path}:{g.first.where + ':' if g.first.where else ''} "
              f"{_marked(g.first, unsafe_fixes)} {g.first.severity} {where}: {message}"
              for g, where, message in _groups(result, show_info)]
    return lines


def grouped_lines(result: FileResult, show_info: bool = True, unsafe_fixes: bool = False) -> list[str]:
    """As ruff's ``grouped``: the file's name, its findings indented under it, a blank
    line; nothing for a file with nothing listed."""
    groups = _groups(result, show_info)
    if result.error is None and not groups and not _fix_notes(result):
        return []
    width = max((len(g.first.where) for g, _, _ in groups), default=0)
    lines = [f"{shown(result.path)}:"]
    if result.error is not None:
        lines.append(f"  cannot be read: {shown(result.error)}")
    lines += [f"  {note}" for note in _fix_notes(result)]
    lines += [f"  {g.first.where:<{width}} {_marked(g.first, unsafe_fixes)} {g.first.severity} "
              f"{where}: {message}" for g, where, message in groups]
    return lines + [""]


def summary_line(results: Sequence[FileResult], show_info: bool = True) -> str:
    """``3 files checked, 1 clean: 1 error, 1 warning, 0 info``, and what was not listed."""
    s = summary(results, show_info)
    found = ", ".join(_plural(s[str(sev)], str(sev)) for sev in sorted(Severity, reverse=True))
    if s["info"] and not show_info:
        found += " (not shown: --show-info)"
    tail = f"; {_plural(s['unreadable'], 'file')} unreadable" if s["unreadable"] else ""
    if s["explained"]:
        tail += f"; {_plural(s['explained'], 'finding')} explained by a fault, not listed"
    return f"{_plural(s['files'], 'file')} checked, {s['clean']} clean: {found}{tail}"


def fix_lines(results: Sequence[FileResult], unsafe_fixes: bool = False) -> list[str]:
    """How many findings ``--fix`` mended, and ruff's hint: how many it would
    mend, and how many more ``--unsafe-fixes`` would."""
    lines = []
    fixed = sum(r.fixed for r in results)
    if fixed:
        files = sum(1 for r in results if r.fixed)
        lines.append(f"fixed {_plural(fixed, 'finding')} in {_plural(files, 'file')}")
    found = [d for r in results for d in r.diagnostics]
    counted = [c for r in results for c in r.counted]
    now = (sum(1 for d in found if d.fixable(unsafe_fixes))
           + sum(c.n for c in counted if c.fixable(unsafe_fixes)))
    more = sum(1 for d in found if d.fixable(True)) + sum(c.n for c in counted if c.fixable(True)) - now
    if now:  # as ruff, a hint only where --fix would do something
        lines.append(f"[*] {now} fixable with --fix" + (f" ({more} more with --unsafe-fixes)"
                                                        if more else ""))
    return lines


def render(results: Sequence[FileResult], *, show_info: bool = True,
           unsafe_fixes: bool = False) -> str:
    """The whole text report: every file's :func:`text_lines`, then what was fixed
    or is fixable (:func:`fix_lines`), then the summary line. Without ``show_info``
    info findings are only counted: most real files carry junk after the NUL of
    every name (RTM206), and a line for each would bury the warnings."""
    lines = [line for r in results for line in text_lines(r, show_info, unsafe_fixes)]
    lines += fix_lines(results, unsafe_fixes)
    return "\n".join([*lines, summary_line(results, show_info)]) + "\n"
