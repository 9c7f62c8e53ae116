"""Write the example files in ``examples/`` with rtmschema's own writer.

    python tools/make_examples.py examples

``walk.rtm`` is a clean animation on 18 bones of the game's default skeleton: a
one-second walk (arms and legs swing, elbows and knees bend), times 0..1, with a
foot-step property block.
``broken.rtm`` is the same walk with planted deviations, one per kind, for
``rtmschema check`` to find (``make demo`` shows them).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import rtmschema
from rtmschema import Animation, Property
from rtmschema.fileio import atomic_write

#: The first seven bones keep their indices: the planted deviations of broken.rtm name them.
BONES = ("Pelvis", "Spine", "Spine1", "LeftArm", "RightArm", "LeftUpLeg", "RightUpLeg",
         "Spine3", "neck", "head", "LeftForeArm", "LeftHand", "RightForeArm", "RightHand",
         "LeftLeg", "LeftFoot", "RightLeg", "RightFoot")

#: Rest pose: each bone's joint in model space (metres; Y up, facing +Z) and the bone it
#: hangs from in this file (its nearest ancestor in OFP2_ManSkeleton that the file has).
REST = {
    "Pelvis": ((0, 1.0, 0), None), "Spine": ((0, 1.1, 0), "Pelvis"),
    "Spine1": ((0, 1.25, 0), "Spine"), "Spine3": ((0, 1.4, 0), "Spine1"),
    "neck": ((0, 1.5, 0), "Spine3"), "head": ((0, 1.62, 0), "neck"),
    "LeftArm": ((0.19, 1.45, 0), "Spine3"), "LeftForeArm": ((0.21, 1.17, 0), "LeftArm"),
    "LeftHand": ((0.22, 0.93, 0), "LeftForeArm"),
    "RightArm": ((-0.19, 1.45, 0), "Spine3"), "RightForeArm": ((-0.21, 1.17, 0), "RightArm"),
    "RightHand": ((-0.22, 0.93, 0), "RightForeArm"),
    "LeftUpLeg": ((0.1, 0.95, 0), "Pelvis"), "LeftLeg": ((0.1, 0.52, 0.01), "LeftUpLeg"),
    "LeftFoot": ((0.1, 0.09, -0.02), "LeftLeg"),
    "RightUpLeg": ((-0.1, 0.95, 0), "Pelvis"), "RightLeg": ((-0.1, 0.52, 0.01), "RightUpLeg"),
    "RightFoot": ((-0.1, 0.09, -0.02), "RightLeg"),
}


def rotation_x(angle: np.ndarray) -> np.ndarray:
    """(N,) angles -> (N, 3, 3) row-vector rotations about the X axis."""
    c, s = np.cos(angle), np.sin(angle)
    m = np.zeros(angle.shape + (3, 3))
    m[..., 0, 0] = 1
    m[..., 1, 1], m[..., 1, 2] = c, s
    m[..., 2, 1], m[..., 2, 2] = -s, c
    return m


def walk(n_frames: int = 21) -> Animation:
    """Limbs swing about X at the shoulders and hips, elbows and knees bend; each matrix
    holds the bone's absolute rotation and, as real files do, its joint's posed position."""
    times = np.linspace(0, 1, n_frames, dtype=np.float32)
    swing = 0.6 * np.sin(2 * np.pi * times.astype(np.float64))
    # Arms and legs swing in opposite phases; the torso stays in its rest pose.
    phase = {"LeftArm": 1, "RightArm": -1, "LeftUpLeg": -1, "RightUpLeg": 1}
    bend = {"LeftForeArm": -0.35, "RightForeArm": -0.35,
            "LeftLeg": np.maximum(0, swing) * 1.2, "RightLeg": np.maximum(0, -swing) * 1.2}
    rotation: dict[str, np.ndarray] = {}
    position: dict[str, np.ndarray] = {}
    transforms = np.zeros((n_frames, len(BONES), 4, 3))
    for bone in sorted(BONES, key=_depth):  # parents first
        joint, parent = REST[bone]
        local = rotation_x(phase.get(bone, 0) * swing + bend.get(bone, 0.0))
        if parent is None:
            rotation[bone], position[bone] = local, np.broadcast_to(joint, (n_frames, 3))
        else:
            offset = np.subtract(joint, REST[parent][0])
            rotation[bone] = local @ rotation[parent]
            position[bone] = position[parent] + np.einsum("j,fjk->fk", offset, rotation[parent])
        b = BONES.index(bone)
        transforms[:, b, :3], transforms[:, b, 3] = rotation[bone], position[bone]
    return Animation(
        bones=BONES,
        times=times,
        transforms=transforms.astype(np.float32),
        displacement=np.array([0, 0, 1.2], np.float32),
        properties=(Property(0.0, "StepSound", ""), Property(0.5, "StepSound", "")),
    )


def _depth(bone: str) -> int:
    parent = REST[bone][1]
    return 0 if parent is None else 1 + _depth(parent)


def broken() -> bytes:
    """The walk with deviations planted where ``rtmschema check`` must find them."""
    clean = walk()
    times = clean.times.copy()
    times[[5, 6]] = times[[6, 5]]              # RTM101 frames[6].time: goes back
    times[10] = times[9]                       # RTM102 frames[10].time: repeats
    m = clean.transforms.copy()
    m[7, 3, 1] = (0.3, 0.954, 0)               # RTM302 frames[7].components[3]: sheared
    m[8, 4, 0] *= -1                           # RTM304 frames[8].components[4]: mirrored
    m[12, 1, 2, 1] = np.nan                    # RTM301 frames[12].components[1]: NaN
    anim = Animation(
        bones=BONES, times=times, transforms=m, displacement=clean.displacement,
        properties=(Property(0.0, "StepSound", ""), Property(1.25, "StepSound", "")),  # RTM501
    )
    data = bytearray(rtmschema.dumps(anim))
    # RTM202 frames[3].components[2].name: the header's name in other letter case
    at = rtmschema.decode(bytes(data)).offset_of(("frames", 3, "components", 2, "name"))
    data[at:at + len(BONES[2])] = BONES[2].lower().encode()
    return bytes(data)


def main(folder: str) -> None:
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    rtmschema.dump(walk(), out / "walk.rtm")
    atomic_write(out / "broken.rtm", broken())


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "examples")
