"""How much one input may make rtmschema read and allocate.

Every limit is checked against what a file declares (its size, its counts)
before anything of that size is read or allocated, so a hostile file is refused
with a message naming the limit, never with a MemoryError. The defaults fit
every real animation by a wide margin; the CLI and the library can raise them.

Measured (README, "Memory"): a plain file takes about 0.6 times its size to
load; a BMTR file about 240 bytes per pose, 17 to 26 times the size of real
files, charged at 288 (``rtmschema.bmtr.reader.POSE_BYTES``). The largest real
BMTR files (a few hundred frames of 67 to 128 bones) take a few MB, far under
the 64 MiB floor; a hostile one declaring 2000 x 2000 poses in 345 kB would
take about 1.1 GB and is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

GIB = 1024**3


@dataclass(frozen=True)
class Limits:
    #: A file (or stream) larger than this is refused before it is read.
    file_bytes: int = 2 * GIB
    #: Decoding may allocate at most this many bytes, whatever the file's size.
    memory_bytes: int = 4 * GIB
    #: ... and, above ``memory_floor``, at most this many times the file's size
    #: (a compressed BMTR file can declare far more than it holds).
    memory_ratio: int = 64
    #: Allocations up to this size are always allowed, so small files are never refused.
    memory_floor: int = 64 * 1024**2

    def __post_init__(self) -> None:
        for name in ("file_bytes", "memory_bytes", "memory_ratio", "memory_floor"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be at least 1, not {getattr(self, name)}")

    def memory_for(self, file_size: int) -> int:
        """The most that decoding a file of ``file_size`` bytes may allocate."""
        return min(self.memory_bytes, max(self.memory_floor, self.memory_ratio * file_size))


DEFAULT = Limits()


def checked_limits(limits: Limits | None) -> Limits:
    """``limits``, or :data:`DEFAULT` for None; anything else is a TypeError up front
    (an int or a dict failed later as an AttributeError, or for a plain file never)."""
    if limits is None:
        return DEFAULT
    if not isinstance(limits, Limits):
        raise TypeError(f"limits must be a rtmschema.limits.Limits, not {type(limits).__name__}")
    return limits
