"""``check --fix``: apply the fixes of a file's findings, then check what is left.

One fix runs at a time, the lowest code first, on the animation decoded from
the bytes of the step before; the result is written in the source's format
and checked again, so every later fix sees the file as it now is, as ruff
re-lints after each round. A fix that leaves its findings as many as before
is not tried again, so the loop ends.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..animation import Animation
from ..codec import decode, dumps
from ..errors import EncodeError, RtmError
from ..fileio import as_bytes
from .checker import Checker
from .diagnostics import Diagnostic
from .fixes import FIXES

if TYPE_CHECKING:
    from ..skeleton import Skeleton

#: More rounds than this and a fix is undoing another's work: stop.
MAX_ROUNDS = 4 * len(FIXES)


class NotFixable(RtmError):
    """Why a file with fixable findings was left as it was (it cannot be read
    whole, or not written back in its format)."""


def encode_like(anim: Animation, skeleton: Skeleton | None = None) -> bytes:
    """``anim`` in the format (and BMTR version) it was read from; a BMTR file
    through the skeleton it was converted with."""
    try:
        return dumps(anim, anim.format, anim.version, skeleton)
    except EncodeError as exc:  # a matrix BMTR cannot hold (no rotation)
        raise NotFixable(f"the fixed animation cannot be written as {anim.format}: {exc}") from None


@dataclass(frozen=True)
class FixResult:
    """What fixing did to one file's bytes.

    ``data`` is the fixed file (the input's bytes when nothing changed),
    ``before`` and ``after`` the animations (None when the input could not be
    read whole), ``fixed`` how many findings each code's fix removed, and
    ``found`` the findings on the input and ``remaining`` those on ``data``.
    ``reason`` says why fixable findings were left (:class:`NotFixable`).
    """

    source: bytes
    data: bytes
    found: list[Diagnostic]
    remaining: list[Diagnostic]
    fixed: Counter[str] = field(default_factory=Counter)
    before: Animation | None = None
    after: Animation | None = None
    reason: str | None = None

    @property
    def changed(self) -> bool:
        return self.data != self.source


def _whole(data: bytes, checker: Checker) -> Animation:
    """The animation of bytes that decode without a fault, else NotFixable."""
    decoded = decode(data, checker.skeleton, limits=checker.limits)
    error = decoded.error
    if decoded.bmtr is not None:
        from ..bmtr.codec import strict_error
        error = strict_error(decoded)
    if error is not None:
        raise NotFixable(f"the file cannot be read whole ({error.reason}), so it is not fixed")
    return decoded.animation


def fix_bytes(data: bytes | bytearray | memoryview, checker: Checker, *, unsafe: bool = False) -> FixResult:
    """Apply the fixes of ``checker``'s findings on ``data`` (the unsafe ones too with ``unsafe``)."""
    data = as_bytes(data)  # the checker would read a path, and the result hand it back as "data"
    original = findings = checker(data)
    if not any(d.fixable(unsafe) for d in findings):
        return FixResult(data, data, findings, findings)
    try:
        before = anim = _whole(data, checker)
        current, fixed, spent = data, Counter[str](), set()
        for _ in range(MAX_ROUNDS):
            todo = sorted({d.code for d in findings if d.fixable(unsafe)} - spent)
            if not todo:
                break
            code = todo[0]
            paths = [d.parts for d in findings if d.code == code]
            mended = encode_like(FIXES[code](anim, paths, checker.skeleton), checker.skeleton)
            left = checker(mended) if mended != current else findings
            gone = len(paths) - sum(1 for d in left if d.code == code)
            if gone <= 0:  # nothing it can mend (a NaN phase): leave the code alone
                spent.add(code)
                continue
            fixed[code] += gone
            current, findings, anim = mended, left, _whole(mended, checker)
    except NotFixable as exc:
        return FixResult(data, data, original, original, reason=str(exc))
    return FixResult(data, current, original, findings, fixed, before, anim)
