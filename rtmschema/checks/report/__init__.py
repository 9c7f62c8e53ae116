"""The results of checking many files, which every report format reads: one
module a format, each with ``render(results) -> str`` (:mod:`.text`, :mod:`.json`,
:mod:`.sarif`); :mod:`.text` also makes the text forms a file at a time, and
:mod:`.statistics` counts findings by rule (``--statistics``)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from json import JSONEncoder  # not ``import json``: it would hide the submodule .json
from typing import Any, NamedTuple

from ..diagnostics import Counted, Diagnostic, Severity


class FileResult(NamedTuple):
    """One checked file: its findings, or why it could not be read. ``explained``
    counts the findings a fault among ``diagnostics`` explains (left out of them).
    With ``--fix``: ``diagnostics`` are what is left, ``fixed`` how many findings
    the fixes removed, ``note`` why fixable ones were left (the file cannot be
    read whole), ``unwritable`` why the fixed file could not be written (it is
    then as it was, and ``diagnostics`` are its findings), ``changes`` what
    fixing changed. ``counted``: findings made only as numbers, a rule each, which
    no report lists (:class:`~rtmschema.checks.diagnostics.Counted`)."""

    path: str
    diagnostics: list[Diagnostic]
    error: str | None = None
    explained: int = 0
    fixed: int = 0
    note: str | None = None
    unwritable: str | None = None
    changes: tuple[Any, ...] = ()  # rtmschema.diff.Change
    counted: tuple[Counted, ...] = ()


def listed(result: FileResult, show_info: bool = True) -> list[Diagnostic]:
    """The findings a report lists: without ``show_info``, none of info severity."""
    return [d for d in result.diagnostics if show_info or d.severity > Severity.INFO]


def summary(results: Sequence[FileResult], show_info: bool = True) -> dict[str, int]:
    """Files checked, clean (nothing listed) and unreadable, findings by severity, and
    findings explained by a fault (counted, not listed)."""
    counts = Counter(str(d.severity) for r in results for d in r.diagnostics)
    for c in (c for r in results for c in r.counted):
        counts[str(c.severity)] += c.n
    return {
        "files": len(results),
        "clean": sum(1 for r in results if r.error is None and not listed(r, show_info)),
        "unreadable": sum(1 for r in results if r.error is not None),
        **{str(s): counts[str(s)] for s in sorted(Severity, reverse=True)},
        "explained": sum(r.explained for r in results),
        "fixed": sum(r.fixed for r in results),
    }


#: json's C encoder, which runs only when nothing is indented.
_flat = JSONEncoder(allow_nan=False, separators=(", ", ": ")).encode


def json_text(document: Any, rows: frozenset[str]) -> str:
    """``document`` (its keys strings) as JSON indented by two, as
    ``json.dumps(indent=2)`` writes it, but the items of a list under a key in
    ``rows`` are one to a line. A report has a line a finding, and is written ten
    times faster: ``indent`` runs json's pure-Python encoder (2 s for the SARIF log
    of a folder's 58,000 findings)."""
    out: list[str] = []

    def write(value: Any, pad: str, row: bool) -> None:
        if isinstance(value, dict) and value:
            out.append("{")
            for i, (key, item) in enumerate(value.items()):
                if not isinstance(key, str):  # _flat(1) is 1, unquoted: not JSON
                    raise TypeError(f"keys must be str, not {type(key).__name__}: {key!r}")
                out.append(f"{',' if i else ''}\n{pad}  {_flat(key)}: ")
                write(item, pad + "  ", key in rows)
            out.append(f"\n{pad}}}")
        elif isinstance(value, list) and value:
            out.append("[")
            for i, item in enumerate(value):
                out.append(f"{',' if i else ''}\n{pad}  ")
                if row:
                    out.append(_flat(item))
                else:
                    write(item, pad + "  ", False)
            out.append(f"\n{pad}]")
        else:
            out.append(_flat(value))

    write(document, "", False)
    return "".join(out) + "\n"
