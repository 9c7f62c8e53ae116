"""Reading sources and writing files atomically."""

from __future__ import annotations

import os
import tempfile
from typing import BinaryIO

Source = str | os.PathLike[str] | BinaryIO | bytes | bytearray | memoryview
Target = str | os.PathLike[str] | BinaryIO


def read_source(source: Source) -> bytes:
    """The bytes of a path, a binary file object, or a bytes-like object."""
    if isinstance(source, (bytes, bytearray, memoryview)):
        return bytes(source)
    if isinstance(source, (str, os.PathLike)):
        with open(source, "rb") as f:
            return f.read()
    data = source.read()
    if not isinstance(data, (bytes, bytearray)):
        raise TypeError(f"{source!r} is not opened in binary mode")
    return bytes(data)


def atomic_write(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` so that it holds either its old bytes or the new.

    The bytes go to a temporary file in the same folder (same file system, so
    ``os.replace`` is atomic), which is flushed to disk before it replaces the
    target; on any failure the temporary file is removed and the target is as
    it was.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    try:
        mode = os.stat(path).st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{os.path.basename(path)}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_target(target: Target, data: bytes) -> None:
    """Write to a path atomically, or to an open binary file object."""
    if isinstance(target, (str, os.PathLike)):
        atomic_write(target, data)
    else:
        target.write(data)
