"""The results of checking many files, which every report format reads: one
module a format, each with ``render(results) -> str`` (:mod:`.text`, :mod:`.json`,
:mod:`.sarif`)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from typing import NamedTuple

from ..diagnostics import Diagnostic, Severity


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
