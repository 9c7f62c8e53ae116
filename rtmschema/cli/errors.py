"""How the command line reports what went wrong: one line on stderr, never a traceback."""

from __future__ import annotations

import sys

from ..display import shown
from ..fileio import reason


class UsageError(Exception):
    """A command line that cannot be carried out as given (exit 2, nothing written)."""


def describe(exc: BaseException) -> str:
    """One line for an error: an OS error as ``path: reason`` with the user's path."""
    if isinstance(exc, OSError) and exc.strerror and exc.filename:
        return f"{shown(str(exc.filename))}: {exc.strerror}"
    return shown(reason(exc))


def error(message: str) -> None:
    """``rtmschema: error: message`` on stderr."""
    print(f"rtmschema: error: {message}", file=sys.stderr)


def note(message: str) -> None:
    """``rtmschema: note: message`` on stderr: worth knowing, not a failure."""
    print(f"rtmschema: note: {message}", file=sys.stderr)
