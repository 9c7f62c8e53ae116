"""What the checker reports: one :class:`Diagnostic` a finding."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from ..errors import PathPart


class Severity(enum.IntEnum):
    """How bad a finding is; compares as ``ERROR > WARNING > INFO``."""

    INFO = 0
    WARNING = 1
    ERROR = 2

    def __str__(self) -> str:
        return self.name.lower()

    @classmethod
    def parse(cls, text: str) -> Severity:
        """``"warning"`` -> ``Severity.WARNING`` (the schema's and the JSON's spelling)."""
        try:
            return cls[text.upper()]
        except KeyError:
            raise ValueError(f"unknown severity {text!r}; expected info, warning or error") from None


@dataclass(frozen=True)
class Diagnostic:
    """One finding: which rule, how bad, what was expected and found, and where.

    ``path`` is the data path rendered (``frames[3].time``), ``parts`` the same
    as a tuple (``("frames", 3, "time")``), ``offset`` the byte offset in the
    file of the field at ``path``. ``fix`` is how safe the rule's fix is
    (``"safe"``, ``"unsafe"``; None: the rule has none), as the schema says.
    """

    code: str
    rule: str
    severity: Severity
    message: str
    path: str
    offset: int
    parts: tuple[PathPart, ...] = ()
    fix: str | None = None

    def fixable(self, unsafe_fixes: bool = False) -> bool:
        """Whether ``--fix`` mends this finding (an unsafe fix only with ``unsafe_fixes``)."""
        return self.fix == "safe" or (unsafe_fixes and self.fix == "unsafe")

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: code, rule, severity, message, path, offset, fix."""
        return {
            "code": self.code,
            "rule": self.rule,
            "severity": str(self.severity),
            "message": self.message,
            "path": self.path,
            "offset": self.offset,
            "fix": self.fix,
        }
