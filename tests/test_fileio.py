"""rtmschema.fileio through its public functions: the mode a written file gets,
what a source may be, and that a failed write surfaces its own error."""

from __future__ import annotations

import io
import os
import stat

import pytest

from rtmschema import fileio


@pytest.fixture
def umask():
    """Set the process umask for one test, restored after."""
    old = os.umask(0o022)
    yield lambda mask: os.umask(mask)
    os.umask(old)


@pytest.mark.parametrize(("mask", "mode"), [(0o022, 0o644), (0o077, 0o600), (0o000, 0o666), (0o027, 0o640)])
def test_a_new_file_gets_the_umask_mode(tmp_path, umask, mask, mode):
    umask(mask)
    path = tmp_path / "new.rtm"
    fileio.atomic_write(path, b"data")
    assert path.read_bytes() == b"data"
    assert stat.S_IMODE(os.stat(path).st_mode) == mode
    assert os.umask(mask) == mask  # the umask is as it was


@pytest.mark.parametrize("mode", [0o755, 0o600, 0o641, 0o4755, 0o1777])
def test_an_existing_file_keeps_its_mode(tmp_path, umask, mode):
    umask(0o077)
    path = tmp_path / "old.rtm"
    path.write_bytes(b"old")
    os.chmod(path, mode)
    fileio.atomic_write(str(path), b"new")
    assert path.read_bytes() == b"new"
    assert stat.S_IMODE(os.stat(path).st_mode) == mode
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.rtm"]


def test_sources():
    assert fileio.read_source(b"ab") == b"ab"
    assert fileio.read_source(bytearray(b"ab")) == b"ab" and type(fileio.read_source(bytearray(b"ab"))) is bytes
    assert fileio.read_source(memoryview(b"abc")[1:]) == b"bc"
    assert fileio.read_source(io.BytesIO(b"xyz")) == b"xyz"
    with pytest.raises(TypeError, match="binary mode"):
        fileio.read_source(io.StringIO("text"))


def test_source_paths(tmp_path):
    path = tmp_path / "f.rtm"
    path.write_bytes(b"\x00\x01")
    assert fileio.read_source(path) == b"\x00\x01" and fileio.read_source(str(path)) == b"\x00\x01"


def test_targets(tmp_path):
    out = io.BytesIO()
    fileio.write_target(out, b"to a stream")
    assert out.getvalue() == b"to a stream"
    fileio.write_target(tmp_path / "p.rtm", b"to a path")
    fileio.write_target(str(tmp_path / "s.rtm"), b"to a str")
    assert (tmp_path / "p.rtm").read_bytes() == b"to a path" and (tmp_path / "s.rtm").read_bytes() == b"to a str"


def test_a_failure_after_the_temporary_file_is_gone_raises_its_own_error(tmp_path, monkeypatch):
    """os.replace may fail after moving nothing and the temporary file may be
    gone already: the error the caller sees is the write's, not the clean-up's."""
    path = tmp_path / "t.rtm"
    path.write_bytes(b"old")

    def replace(src, dst):
        os.unlink(src)
        raise OSError(18, "Invalid cross-device link")

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError, match="cross-device") as info:
        fileio.atomic_write(path, b"new")
    assert not isinstance(info.value, FileNotFoundError)
    assert path.read_bytes() == b"old" and sorted(p.name for p in tmp_path.iterdir()) == ["t.rtm"]
