"""The JSON report: ``{"files": [{"path", "diagnostics": [...]}], "summary": {...}}``."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from . import FileResult, json_text, summary


def render(results: Sequence[FileResult]) -> str:
    """The report of ``results``: every file is listed, a clean one with an
    empty list, an unreadable one with ``"error"``, one with findings a fault
    explains with their count ``"explained"``; a diagnostic is its
    :meth:`~rtmschema.Diagnostic.to_dict`, on a line of its own."""
    files: list[dict[str, Any]] = []
    for r in results:
        entry: dict[str, Any] = {"path": r.path,
                                 "diagnostics": [d.to_dict() for d in r.diagnostics]}
        if r.error is not None:
            entry["error"] = r.error
        if r.explained:
            entry["explained"] = r.explained
        if r.fixed or r.note is not None or r.unwritable is not None:
            entry["fixed"] = r.fixed
        for key, why in (("not_fixed", r.note), ("unwritable", r.unwritable)):
            if why is not None:
                entry[key] = why
        files.append(entry)
    return json_text({"files": files, "summary": summary(results)}, frozenset({"diagnostics"}))
