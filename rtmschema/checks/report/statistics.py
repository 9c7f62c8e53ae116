"""As ruff's ``--statistics``: how many findings each rule made, as rows and as text."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from typing import Any

from ...schema import rule_specs
from . import FileResult, listed


def statistics(results: Sequence[FileResult], show_info: bool = True) -> list[dict[str, Any]]:
    """Per rule, how many findings were listed, most first."""
    counts = Counter(d.code for r in results for d in listed(r, show_info))
    specs = rule_specs()
    rows = sorted(counts.items(), key=lambda item: (-item[1], item[0]))
    severities = {d.code: str(d.severity) for r in results for d in r.diagnostics}
    return [{"code": code, "name": specs[code].slug, "severity": severities[code], "count": n}
            for code, n in rows]


def statistics_text(rows: Sequence[dict[str, Any]]) -> str:
    """``25<TAB>RTM302<TAB>warning<TAB>transform-skew``, a line a rule: tab-separated
    columns, the counts right-aligned and the severities padded to one width."""
    width = max((len(str(r["count"])) for r in rows), default=1)
    sev_w = max((len(r["severity"]) for r in rows), default=0)
    return "".join(f"{r['count']:>{width}}\t{r['code']}\t{r['severity']:<{sev_w}}\t{r['name']}\n"
                   for r in rows)
