"""What the checker reports: one :class:`Diagnostic` a finding."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any, NamedTuple

from ..errors import PathPart


class Severity(enum.StrEnum):
    """How bad a finding is: equal to its text (``d.severity == "error"``, and
    hashed as it), ordered ``ERROR > WARNING > INFO``."""

    INFO = "info"
    WARNING = "warning"
    ERROR = "error"

    @classmethod
    def parse(cls, text: str) -> Severity:
        """``"warning"`` -> ``Severity.WARNING`` (the schema's and the JSON's spelling, in any case)."""
        try:
            return cls(text.lower())
        except ValueError:
            raise ValueError(f"unknown severity {text!r}; expected info, warning or error") from None

    # By rank, not as text; a severity's own text ("warning") orders as it does.
    def __lt__(self, other: object) -> bool:
        return _RANK[self] < _rank(other)

    def __le__(self, other: object) -> bool:
        return _RANK[self] <= _rank(other)

    def __gt__(self, other: object) -> bool:
        return _RANK[self] > _rank(other)

    def __ge__(self, other: object) -> bool:
        return _RANK[self] >= _rank(other)


_RANK: dict[str, int] = {str(s): i for i, s in enumerate(Severity)}


def _rank(other: object) -> int:
    try:
        return _RANK[other]  # type: ignore[index]
    except (KeyError, TypeError):  # not a severity (TypeError: unhashable)
        raise TypeError(f"cannot order a Severity and {other!r}") from None


def _fixable(fix: str | None, unsafe_fixes: bool) -> bool:
    return fix == "safe" or (unsafe_fixes and fix == "unsafe")


@dataclass(frozen=True)
class Diagnostic:
    """One finding: which rule, how bad, what was expected and found, and where.

    An animation's finding: ``path`` is the data path rendered
    (``frames[3].time``), ``parts`` the same as a tuple (``("frames", 3, "time")``),
    ``offset`` and ``length`` the bytes in the file of the field at ``path``: never
    past the end of the file (a truncated field's are the part that is there;
    length 0 at the end).

    A config's finding (RTM7xx): ``path`` is the class path of the value
    (``CfgMovesDogs.States.Walk.file``), ``line`` and ``column`` (from 1) where the
    config file writes it, ``offset`` and ``length`` None. ``file`` is the file a
    finding is in, when it comes from checking a folder.
    ``fix`` is how safe the rule's fix is (``"safe"``, ``"unsafe"``; None:
    the rule has none), as the schema says.
    """

    code: str
    rule: str
    severity: Severity
    message: str
    path: str
    offset: int | None
    parts: tuple[PathPart, ...] = ()
    length: int | None = None
    line: int | None = None
    column: int | None = None
    file: str | None = None
    fix: str | None = None

    @property
    def where(self) -> str:
        """``0x1A4`` (an animation's byte offset), ``123:17`` (a config's line and
        column), or empty for a finding on a file as a whole."""
        if self.line is not None:
            return f"{self.line}:{self.column}"
        return "" if self.offset is None else f"0x{self.offset:X}"

    def fixable(self, unsafe_fixes: bool = False) -> bool:
        """Whether ``--fix`` mends this finding (an unsafe fix only with ``unsafe_fixes``)."""
        return _fixable(self.fix, unsafe_fixes)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: code, rule, severity, message, path, fix, then offset and
        length (an animation's finding) or line and column (a config's)."""
        out: dict[str, Any] = {
            "code": self.code,
            "rule": self.rule,
            "severity": str(self.severity),
            "message": self.message,
            "path": self.path,
            "fix": self.fix,
        }
        if self.offset is not None:
            out["offset"], out["length"] = self.offset, self.length
        if self.line is not None:
            out["line"], out["column"] = self.line, self.column
        return out


class Counted(NamedTuple):
    """The findings of one rule on one file that a report only counts (``check``'s
    text without ``--show-info`` lists no info finding): ``n`` of them, made as a
    number rather than ``n`` diagnostics. Most real files pad every name with junk,
    and making, locating and sending back that info (RTM206, once a bone) took a
    fifth of the time a folder's check took."""

    code: str
    severity: Severity
    fix: str | None
    n: int

    def fixable(self, unsafe_fixes: bool = False) -> bool:
        """Whether ``--fix`` mends these findings (as :meth:`Diagnostic.fixable`)."""
        return _fixable(self.fix, unsafe_fixes)
