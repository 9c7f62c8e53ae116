"""What must hold for any input bytes at all; shared by every fuzzer.

The hypothesis tests, the atheris harness (``tools/fuzz_atheris.py``) and the
regression replay all call :func:`check_invariants`, so they test one thing.
"""

from __future__ import annotations

from ..animation import Animation
from ..codec import dumps, loads
from ..errors import RtmError


class InvariantError(AssertionError):
    """An input made the library break one of its promises."""


def check_invariants(data: bytes) -> Animation | None:
    """Decode ``data`` and assert the library's promises on it.

    - ``loads`` returns an ``Animation`` or raises ``RtmError``, nothing else;
    - ``dumps(loads(data)) == data`` for plain files that decode;
    - ``check`` never raises and returns a list.
    """
    try:
        anim = loads(data)
    except RtmError:
        anim = None
    if anim is not None and anim.format != "BMTR" and dumps(anim) != data:
        raise InvariantError("dumps(loads(data)) differs from data")
    # Imported here: the checker is heavier, and a fuzzer may target loads alone.
    from ..checks.tree import check

    found = check(data)
    if not isinstance(found, list):
        raise InvariantError(f"check returned {type(found).__name__}, not a list")
    return anim
