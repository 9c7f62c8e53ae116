"""Argument types shared by the commands: a bad value is a usage error naming the
range, never a traceback deep inside the library."""

from __future__ import annotations

import argparse
from collections.abc import Callable


def whole_number(lo: int, hi: int | None = None) -> Callable[[str], int]:
    """An ``argparse`` type: a whole number in ``lo..hi`` (no upper bound for None)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < lo or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(
                f"{value} is outside {lo}..{'' if hi is None else hi}")
        return value
    return parse
