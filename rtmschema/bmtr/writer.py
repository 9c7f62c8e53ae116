"""A small BMTR writer (v3, v4, v5) through the construct grammar, for tests,
examples and fuzzing: rtmschema reads binarised files, the game's tools write
them. It can also write files that lie (other counts than the data), which
the checker's BMTR rules are about.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .. import grammar
from . import lzo
from .reader import TRANSFORM_DTYPE, Keystone

#: The rest pose of one bone: the unit quaternion, no translation.
REST = (0.0, 0.0, 0.0, 1.0)


def records(quaternions: np.ndarray, translations: np.ndarray) -> np.ndarray:
    """(F, B) BmtrTransform records from x y z w quaternions and translations."""
    q = np.asarray(quaternions, np.float64)
    out = np.zeros(q.shape[:-1], TRANSFORM_DTYPE)
    out["Quaternion"] = np.clip(np.round(q * grammar.BMTR_QUATERNION_SCALE), -32768, 32767)
    out["Translation"] = np.asarray(translations, np.float16)
    return out


def rest_pose(n_frames: int, n_bones: int) -> tuple[np.ndarray, np.ndarray]:
    """Quaternions and translations of every bone at rest in every frame."""
    return np.tile(np.array(REST, np.float32), (n_frames, n_bones, 1)), np.zeros((n_frames, n_bones, 3), np.float32)


def _resized(rows: np.ndarray, n: int, fill: np.ndarray) -> np.ndarray:
    """``rows`` cut to ``n``, or padded with ``fill``."""
    if n <= len(rows):
        return rows[:n]
    return np.concatenate([rows, np.repeat(fill[None], n - len(rows), axis=0)])


def _array(version: int, n: int, raw: bytes, compress: bool) -> dict:
    flag = grammar.BMTR_LZO if compress else grammar.BMTR_RAW
    return {"nElements": n, "Compressed": flag if version >= 5 else None, "Data": raw}


def build_bmtr(
    bones: Sequence[str],
    times: Sequence[float] | np.ndarray,
    quaternions: np.ndarray,
    translations: np.ndarray,
    *,
    displacement: Sequence[float] = (0.0, 0.0, 0.0),
    keystones: Sequence[Keystone] = (),
    version: int = 5,
    compress: bool = False,
    n_bones: int | None = None,
    generally0: int = 0,
    n_times: int | None = None,
    frame_bones: Mapping[int, int] | None = None,
) -> bytes:
    """The bytes of a BMTR file.

    ``quaternions`` (x y z w) and ``translations`` are (F, B, 4) and (F, B, 3),
    relative to the parent bone as BMTR stores them. ``compress`` makes every
    v5 array LZO1X; before v5 the 1024-byte rule decides. To write a file
    that lies: ``n_bones`` is the header's first bone count (the second counts
    the names), ``n_times`` the frame-time count (times cut, or padded with
    1.0), ``frame_bones`` maps frames to their own bone count (records cut, or
    padded with rest poses).
    """
    if version not in grammar.BMTR_VERSIONS:
        raise ValueError(f"BMTR version {version} is not one of {grammar.BMTR_VERSIONS}")
    recs = records(quaternions, translations)
    n_frames = len(recs)
    time_values = _resized(np.asarray(times, np.float32), len(times) if n_times is None else n_times, np.float32(1))
    rest = records(np.array(REST), np.zeros(3))
    frames = []
    for f, frame in enumerate(recs):
        count = (frame_bones or {}).get(f, len(bones))
        frames.append(_array(version, count, _resized(frame, count, rest).tobytes(), compress))
    tree = {
        "Type": grammar.BMTR_SIGNATURE,
        "Version": version,
        "Always1": 1,
        "Displacement": dict(zip("xyz", map(float, displacement))),
        "nFrames": n_frames,
        "Generally0": generally0,
        "nBones": len(bones) if n_bones is None else n_bones,
        "NoOfBones": len(bones),
        "BoneNames": list(bones),
        "Keystones": None if version < 4 else {
            "Zero": 0,
            "nFrameProperties": len(keystones),
            "FrameProperties": [{"Type": k.type, "Name": k.name, "Phase": k.phase, "Value": k.value} for k in keystones],
        },
        "FrameTimes": _array(version, len(time_values), time_values.astype("<f4").tobytes(), compress),
        "Frames": frames,
    }  # fmt: skip
    return grammar.BmtrFile.build(tree, lzo=lzo)
