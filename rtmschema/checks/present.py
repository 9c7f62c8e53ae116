"""What a report shows of a file's findings: the ones a fault explains are counted, not
listed; in the text reports, one rule's findings at one bone in many frames are one line.

A rule's ``explains`` (``schemas/rtm.yaml``) says which findings its own make moot: a
truncated file whose nBones lies reads frame data as hundreds of empty names (RTM204),
and RTM002 says why once.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from typing import NamedTuple

from ..errors import PathPart
from ..schema import rule_specs
from .diagnostics import Counted, Diagnostic


@cache
def explains(code: str) -> tuple[str, ...]:
    """The code prefixes a finding of rule ``code`` explains (the schema's ``explains``)."""
    rule = rule_specs().get(code)
    return () if rule is None else rule.explains


def explain(diagnostics: Sequence[Diagnostic], counted: Sequence[Counted] = ()
            ) -> tuple[list[Diagnostic], list[Counted], int]:
    """The findings no other finding of the file explains (those made and those
    counted), and how many are explained."""
    prefixes = tuple(p for code in [*(d.code for d in diagnostics), *(c.code for c in counted)]
                     for p in explains(code))
    if not prefixes:
        return list(diagnostics), list(counted), 0
    kept = [d for d in diagnostics if not d.code.startswith(prefixes)]
    kept_counted = [c for c in counted if not c.code.startswith(prefixes)]
    n = len(diagnostics) - len(kept) + sum(c.n for c in counted) - sum(c.n for c in kept_counted)
    return kept, kept_counted, n


class Group(NamedTuple):
    """One rule's findings at one place in many frames: the first, and every frame."""

    first: Diagnostic
    frames: tuple[int, ...]

    @property
    def path(self) -> str:
        """``frames[3..27].components[2].transform`` (just the first's path for one frame)."""
        if len(self.frames) <= 1:
            return self.first.path
        return f"frames[{frame_list(self.frames)}]" + self.first.path.split("]", 1)[1]

    @property
    def message(self) -> str:
        if len(self.frames) <= 1:
            return self.first.message
        return f"{self.first.message} (in {len(self.frames)} frames; frame {self.frames[0]} shown)"


def _frame_key(parts: tuple[PathPart, ...]) -> tuple[PathPart, ...] | None:
    """The path with its frame index left out, for a finding inside one frame."""
    if len(parts) >= 3 and parts[0] == "frames" and isinstance(parts[1], int):
        return parts[2:]
    return None


def group(diagnostics: Sequence[Diagnostic]) -> list[Group]:
    """The findings of one file with those of one rule at one place inside frames
    (``frames[i].components[2].transform``, any ``i``) merged into the first of them;
    in order of each group's first finding."""
    groups: dict[object, list[Diagnostic]] = {}
    for i, d in enumerate(diagnostics):
        key = _frame_key(d.parts)
        groups.setdefault(i if key is None else (d.code, key), []).append(d)
    return [Group(ds[0], tuple(int(d.parts[1]) for d in ds) if _frame_key(ds[0].parts) else ())
            for ds in groups.values()]


#: A frame list longer than this many runs ends with "...".
RUNS = 8


def frame_list(frames: Sequence[int]) -> str:
    """``3..27``, ``1,4,9..12``: sorted frame numbers as runs."""
    runs: list[list[int]] = []
    for f in sorted(frames):
        if runs and f == runs[-1][1] + 1:
            runs[-1][1] = f
        else:
            runs.append([f, f])
    text = [str(a) if a == b else f"{a},{b}" if b == a + 1 else f"{a}..{b}" for a, b in runs]
    return ",".join(text[:RUNS]) + (",..." if len(text) > RUNS else "")
