"""schemas/rtm.ksy compiled by the real Kaitai Struct compiler reads what ``rtmschema.load`` reads.

Needs Node.js and the compiler installed from tools/kaitai/package-lock.json:
``npm ci --prefix tools/kaitai``. Skips only when node or npm is not on PATH.
"""

from __future__ import annotations

import importlib.util
import shutil
import struct
import subprocess
from pathlib import Path
from types import ModuleType
from typing import Any

import kaitaistruct
import numpy as np
import pytest

import rtmschema
from rtmschema.grammar import MDAT_SIGNATURE, RtmFile

from conftest import CORPUS, PLAIN, needs_corpus, plain_params

ROOT = Path(__file__).resolve().parents[1]
KSY = ROOT / "schemas" / "rtm.ksy"
TOOLS = ROOT / "tools" / "kaitai"


@pytest.fixture(scope="session")
def rtm_parser(tmp_path_factory: pytest.TempPathFactory) -> Any:
    """The ``Rtm`` class the compiler generates from the committed spec."""
    missing = [tool for tool in ("node", "npm") if shutil.which(tool) is None]
    if missing:
        pytest.skip(f"{' and '.join(missing)} not on PATH: the Kaitai Struct compiler runs on Node.js")
    if not (TOOLS / "node_modules" / "kaitai-struct-compiler").is_dir():
        pytest.fail("kaitai-struct-compiler is not installed: run `npm ci --prefix tools/kaitai`")
    out = tmp_path_factory.mktemp("kaitai")
    done = subprocess.run(
        ["node", str(TOOLS / "compile.js"), "--target", "python", str(KSY), str(out)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["rtm.py"]
    spec = importlib.util.spec_from_file_location("kaitai_rtm", out / "rtm.py")
    assert spec is not None and spec.loader is not None
    module: ModuleType = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.Rtm


def f32(values: Any) -> bytes:
    """float32 bytes: compares bit for bit (NaN payloads, -0.0)."""
    return np.asarray(values, dtype=np.float32).tobytes()


def kaitai_values(rtm: Any) -> dict[str, Any]:
    """What a reader gets out of a file through the Kaitai-generated parser."""
    mdat = getattr(rtm, "mdat", None)  # Kaitai leaves an absent block unset
    return {
        "counts": (rtm.n_frames, rtm.n_bones),
        "displacement": f32([rtm.vertex.x, rtm.vertex.y, rtm.vertex.z]),
        "bones": [name.split(b"\0", 1)[0].decode("latin-1") for name in rtm.bone_names],
        "raw_names": list(rtm.bone_names),
        "times": f32([frame.frame_time for frame in rtm.frames]),
        "frame_names": [[c.bone_name for c in frame.components] for frame in rtm.frames],
        "transforms": f32(
            [[[(t.x, t.y, t.z) for t in c.transform.triplet] for c in frame.components] for frame in rtm.frames]
        ),
        "mdat": None if mdat is None else (mdat.reserved, mdat.n_properties),
        "properties": [] if mdat is None else [(f32(p.phase), p.name, p.value) for p in mdat.properties],
    }


def rtmschema_values(data: bytes) -> dict[str, Any]:
    """The same facts from ``rtmschema.loads``: the expected side."""
    anim = rtmschema.loads(data)
    kept = anim.preserved
    mdat = None
    if kept.mdat is not None:  # the raw block: Reserved is not part of the Animation
        reserved, count = struct.unpack_from("<II", kept.mdat, len(MDAT_SIGNATURE))
        mdat = (reserved, count)
    return {
        "counts": (anim.n_frames, anim.n_bones),
        "displacement": anim.displacement.tobytes(),
        "bones": list(anim.bones),
        "raw_names": [row.tobytes() for row in kept.names],
        "times": anim.times.tobytes(),
        "frame_names": [[field.tobytes() for field in frame] for frame in kept.frame_names],
        "transforms": anim.transforms.tobytes(),
        "mdat": mdat,
        "properties": [(f32(p.phase), p.name, p.value) for p in anim.properties],
    }


@needs_corpus
def test_corpus_has_plain_files() -> None:
    assert CORPUS / "MrClock8163__armaio__animation.rtm" in PLAIN  # the one with an RTM_MDAT block


@plain_params()
def test_generated_parser_reads_corpus_like_rtmschema(rtm_parser: Any, path: Path) -> None:
    data = path.read_bytes()
    assert kaitai_values(rtm_parser.from_bytes(data)) == rtmschema_values(data)


def small_file(*, properties: int) -> bytes:
    """Two bones, two frames, built by the grammar."""
    names = [b"Pelvis".ljust(32, b"\0"), b"Spine\0junk".ljust(32, b"\0")]
    triplets = [dict(x=float(i), y=-0.0, z=0.5) for i in range(4)]
    components = [dict(BoneName=n, Transform=dict(Triplet=triplets)) for n in names]
    mdat = None
    if properties:
        props = [dict(Phase=i / properties, Name="StepSound", Value=f"v{i}") for i in range(properties)]
        mdat = dict(Reserved=0, nProperties=properties, Properties=props)
    tree = dict(Mdat=mdat, Vertex=dict(x=0.0, y=0.0, z=-1.62), nFrames=2, nBones=2, BoneNames=names,
                Frames=[dict(FrameTime=t, Components=components) for t in (0.0, 1.0)])  # fmt: skip
    return RtmFile.build(tree)


@pytest.mark.parametrize("properties", [0, 1, 3])
def test_generated_parser_reads_built_files(rtm_parser: Any, properties: int) -> None:
    data = small_file(properties=properties)
    rtm = rtm_parser.from_bytes(data)
    assert kaitai_values(rtm) == rtmschema_values(data)
    assert hasattr(rtm, "mdat") == bool(properties)


def test_generated_parser_rejects_what_the_grammar_rejects(rtm_parser: Any) -> None:
    data = small_file(properties=0)
    with pytest.raises(kaitaistruct.ValidationExprError):  # construct: Terminated
        rtm_parser.from_bytes(data + b"\0")
    with pytest.raises(kaitaistruct.ValidationNotEqualError):  # construct: Const(b"RTM_0101")
        rtm_parser.from_bytes(b"RTM_0102" + data[8:])
    with pytest.raises(EOFError):
        rtm_parser.from_bytes(data[:-1])
    # A bit-exact float survives: a NaN payload in the first frame time.
    nan = struct.pack("<I", 0x7FC0_1234)
    at = 8 + 12 + 8 + 2 * 32
    patched = data[:at] + nan + data[at + 4 :]
    assert f32(rtm_parser.from_bytes(patched).frames[0].frame_time) == nan
