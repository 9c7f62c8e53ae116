"""Where a command writes: ``-o FILE``, ``-o -`` or stdout, and never over its own input.

Writing goes through :func:`rtmschema.fileio.write_file`: a regular file is
replaced atomically, a symlink's target is written, a file with several hard
links is overwritten in place, a device or FIFO is written to. An output that
is one of the command's inputs is refused before anything is read or written.
"""

from __future__ import annotations

import os
import stat
import sys
from collections.abc import Iterable

from ..display import shown
from ..fileio import write_file
from .errors import UsageError

#: ``-o -``: standard output.
STDOUT = "-"


def _same(a: str, b: str) -> bool:
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        sa, sb = os.stat(a), os.stat(b)
    except OSError:
        return False
    return (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)


def _stdin_is(output: str) -> bool:
    """Whether standard input is the regular file ``output`` (``- < FILE -o FILE``)."""
    try:
        given, out = os.fstat(sys.stdin.fileno()), os.stat(output)
    except (OSError, ValueError, AttributeError):  # no stdin (closed, replaced), no such file
        return False
    return stat.S_ISREG(given.st_mode) and (given.st_dev, given.st_ino) == (out.st_dev, out.st_ino)


def refuse_input(output: str | None, inputs: Iterable[str]) -> None:
    """Raise :class:`UsageError` when ``output`` is one of ``inputs``: the same path,
    or the same file (device and inode: a hard link, a symlink to it); ``-`` is
    standard input, the same file when it was redirected from it."""
    if output is None or output == STDOUT:
        return
    for path in inputs:
        if path == STDOUT:  # as an input: standard input
            if _stdin_is(output):
                raise UsageError(f"the output {shown(output)} is an input (standard input "
                                 "reads it); refusing to overwrite it: write somewhere else")
        elif _same(output, path):
            same = "" if path == output else f" (the same file as {shown(path)})"
            raise UsageError(f"the output {shown(output)} is an input{same}; "
                             "refusing to overwrite it: write somewhere else")


def write_output(output: str | None, data: bytes | str) -> None:
    """Write to ``output``, or to stdout when it is None or ``-``; text as UTF-8."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    sys.stdout.flush()  # what was printed comes first, also before -o /dev/stdout
    if output is None or output == STDOUT:
        sys.stdout.buffer.write(raw)
        sys.stdout.buffer.flush()
    else:
        write_file(output, raw)
