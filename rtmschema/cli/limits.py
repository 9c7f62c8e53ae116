"""``--max-file-size``, ``--max-memory`` and ``--memory-ratio``: the limits of
:class:`rtmschema.limits.Limits` from the command line, and the animation a command
names read within them."""

from __future__ import annotations

import argparse
import re
from typing import TYPE_CHECKING

from ..animation import Animation
from ..checks.files import Input, read_input
from ..codec import loads
from ..fileio import format_size
from ..limits import DEFAULT, Limits
from .arguments import whole_number

if TYPE_CHECKING:
    from ..bmtr.codec import SkeletonSpec

_SIZE = re.compile(r"(?P<n>[0-9]+)\s*(?P<unit>[KMGT]?)(?:i?B)?", re.IGNORECASE)
_UNITS = {"": 1, "K": 1024, "M": 1024**2, "G": 1024**3, "T": 1024**4}


def size(text: str) -> int:
    """``2G``, ``512MiB``, ``64k``, ``1000`` -> bytes (binary units); at least 1."""
    match = _SIZE.fullmatch(text.strip())
    if match is None:
        raise argparse.ArgumentTypeError(f"{text!r} is not a size (e.g. 4096, 64K, 512M, 2G)")
    value = int(match["n"]) * _UNITS[match["unit"].upper()]
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: a limit is at least 1 byte")
    return value


def add_limit_arguments(parser: argparse.ArgumentParser, *, memory: bool = True) -> None:
    """The limit options, in a group of their own; ``memory=False`` for a command
    that decodes no RTM data (only the file size applies)."""
    group = parser.add_argument_group("limits (a file beyond them is refused, never half read)")
    group.add_argument("--max-file-size", type=size, default=DEFAULT.file_bytes, metavar="SIZE",
                       help=f"refuse a file or stream larger than this "
                            f"(default {format_size(DEFAULT.file_bytes)})")
    if memory:
        group.add_argument("--max-memory", type=size, default=DEFAULT.memory_bytes, metavar="SIZE",
                           help="the most decoding one file may allocate "
                                f"(default {format_size(DEFAULT.memory_bytes)})")
        group.add_argument("--memory-ratio", type=whole_number(1), default=DEFAULT.memory_ratio, metavar="N",
                           help="... and at most N times the file's size, above "
                                f"{format_size(DEFAULT.memory_floor)} (default {DEFAULT.memory_ratio})")


def limits_from(args: argparse.Namespace) -> Limits:
    """The limits the options give (the defaults for those a command lacks)."""
    return Limits(file_bytes=args.max_file_size,
                  memory_bytes=getattr(args, "max_memory", DEFAULT.memory_bytes),
                  memory_ratio=getattr(args, "memory_ratio", DEFAULT.memory_ratio))


def load_named(path: str, skeleton: SkeletonSpec, limits: Limits) -> Animation:
    """The animation in the file a command line names (``-``: standard input), read
    and decoded within ``limits``."""
    return loads(read_input(Input(path, named=True), limits.file_bytes), skeleton, limits=limits)
