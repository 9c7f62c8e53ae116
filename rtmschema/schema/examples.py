"""The schema's example language: overrides on a default clean animation, turned into bytes.

The language is documented at the top of ``schemas/rtm.yaml``; every rule's
pass and fail examples are written in it::

    build_example({"times": [0, 0.5, 0.4, 1]})   # 4 frames, the third out of order

The bytes come from rtmschema's own writer (:func:`rtmschema.codec.dumps`, or
:func:`rtmschema.bmtr.writer.build_bmtr` for a ``bmtr:`` example, whose keys
``schemas/bmtr.yaml`` documents); what the writer cannot produce (raw name
fields, byte damage) is patched in afterwards at the offsets the decoder
reports for the data paths.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .. import grammar
from ..animation import ENCODING, Animation, Property
from ..bmtr.reader import Keystone
from ..bmtr.writer import build_bmtr, rest_pose
from ..codec import decode, dumps
from . import EXAMPLE_KEYS, Example, SchemaError

DEFAULT_BONES = ("Pelvis", "Spine", "Spine1")
#: Binarised files spell bone names in lower case.
DEFAULT_BMTR_BONES = tuple(b.lower() for b in DEFAULT_BONES)
_BMTR_KEYS = ("version", "compress", "n_bones", "n_times", "frame_bones", "quaternions", "translations")
_PLAIN_ONLY = ("transforms", "frame_names", "name_bytes")
DEFAULT_TIMES = (0.0, 0.5, 1.0)
_FLOAT_WORDS = ("nan", "inf", "-inf", "-0.0")
_IDENTITY = np.eye(4, 3, dtype=np.float32)  # axes X, Y, Z, then a zero translation


def _float(value: Any, where: str) -> float:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if value in _FLOAT_WORDS:
        return float(value)
    raise SchemaError(f"{where}: {value!r} is not a number nor one of {', '.join(_FLOAT_WORDS)}")


def _floats(values: Any, where: str) -> list[float]:
    return [_float(v, f"{where}[{i}]") for i, v in enumerate(values)]


def _index(value: Any, count: int, where: str) -> int:
    if not isinstance(value, int) or not 0 <= value < count:
        raise SchemaError(f"{where}: {value!r} is not an index below {count}")
    return value


def _name_field(raw: bytes, where: str) -> bytes:
    if len(raw) > grammar.NAME_SIZE:
        raise SchemaError(f"{where}: {len(raw)} bytes, the field holds {grammar.NAME_SIZE}")
    return raw.ljust(grammar.NAME_SIZE, b"\0")


def example_animation(spec: Mapping[str, Any]) -> Animation:
    """The animation an example describes, before any raw name or byte change."""
    bones = tuple(spec.get("bones", DEFAULT_BONES))
    times = np.array(_floats(spec.get("times", DEFAULT_TIMES), "times"), np.float32)
    transforms = np.tile(_IDENTITY, (len(times), len(bones), 1, 1))
    for i, t in enumerate(spec.get("transforms", ())):
        where = f"transforms[{i}]"
        f = _index(t["frame"], len(times), f"{where}.frame")
        b = _index(t["bone"], len(bones), f"{where}.bone")
        rows = [_floats(row, f"{where}.matrix[{r}]") for r, row in enumerate(t["matrix"])]
        transforms[f, b] = np.array(rows, np.float32)  # ValueError unless 4 rows of 3
    displacement = np.array(_floats(spec.get("displacement", (0, 0, 0)), "displacement"), np.float32)
    properties = tuple(
        Property(_float(phase, f"properties[{i}][0]"), name, value)
        for i, (phase, name, value) in enumerate(spec.get("properties", ()))
    )
    return Animation(bones, times, transforms, displacement, properties)


def _bmtr_bytes(spec: Mapping[str, Any]) -> bytes:
    """The BMTR file of a ``bmtr:`` example, before ``raw`` damage."""
    opts = spec["bmtr"] or {}
    unknown = sorted(set(opts) - set(_BMTR_KEYS)) + [k for k in _PLAIN_ONLY if k in spec]
    if unknown:
        raise SchemaError(f"bmtr: key {unknown[0]!r} does not apply to a BMTR example")
    anim = example_animation({"bones": DEFAULT_BMTR_BONES, **spec})
    quaternions, translations = rest_pose(anim.n_frames, anim.n_bones)
    for key, values, width in (("quaternions", quaternions, "xyzw"), ("translations", translations, "xyz")):
        for i, entry in enumerate(opts.get(key, ())):
            where = f"bmtr.{key}[{i}]"
            f = _index(entry["frame"], anim.n_frames, f"{where}.frame")
            b = _index(entry["bone"], anim.n_bones, f"{where}.bone")
            values[f, b] = _floats(entry[width], f"{where}.{width}")
    frame_bones = {}
    for i, entry in enumerate(opts.get("frame_bones", ())):
        frame_bones[_index(entry["frame"], anim.n_frames, f"bmtr.frame_bones[{i}].frame")] = int(entry["count"])
    return build_bmtr(
        anim.bones, anim.times, quaternions, translations,
        displacement=anim.displacement,
        keystones=[Keystone(-1, p.name, p.phase, p.value) for p in anim.properties],
        version=opts.get("version", 5), compress=bool(opts.get("compress", False)),
        n_bones=opts.get("n_bones"), n_times=opts.get("n_times"), frame_bones=frame_bones,
    )  # fmt: skip


def _name_fields(spec: Mapping[str, Any], data: bytearray) -> None:
    """Patch the ``frame_names`` and ``name_bytes`` of a plain example into its bytes."""
    anim = example_animation(spec)
    located = decode(bytes(data))
    for i, entry in enumerate(spec.get("frame_names", ())):
        where = f"frame_names[{i}]"
        f = _index(entry["frame"], anim.n_frames, f"{where}.frame")
        b = _index(entry["bone"], anim.n_bones, f"{where}.bone")
        at = located.offset_of(("frames", f, "components", b, "name"))
        data[at:at + grammar.NAME_SIZE] = _name_field(entry["name"].encode(ENCODING), where)
    for i, entry in enumerate(spec.get("name_bytes", ())):
        where = f"name_bytes[{i}]"
        b = _index(entry["bone"], anim.n_bones, f"{where}.bone")
        if entry["frame"] == "header":
            parts: tuple[str | int, ...] = ("bones", b)
        else:
            parts = ("frames", _index(entry["frame"], anim.n_frames, f"{where}.frame"),
                     "components", b, "name")  # fmt: skip
        at = located.offset_of(parts)
        data[at:at + grammar.NAME_SIZE] = _name_field(bytes.fromhex(entry["hex"]), where)


def _damage(raw: Mapping[str, Any], data: bytearray) -> None:
    """The ``raw`` byte changes, in place."""
    unknown = sorted(set(raw) - {"signature", "overwrite", "truncate", "append_hex", "append_zeros"})
    if unknown:
        raise SchemaError(f"raw: unknown key {unknown[0]!r}")
    if "signature" in raw:
        signature = raw["signature"].encode("latin-1")
        if len(signature) != len(grammar.SIGNATURE):
            raise SchemaError(f"raw.signature: {raw['signature']!r} is not 8 bytes")
        data[:8] = signature
    for i, entry in enumerate(raw.get("overwrite", ())):
        patch = bytes.fromhex(entry["hex"])
        at = _index(entry["at"], len(data) - len(patch) + 1, f"raw.overwrite[{i}].at")
        data[at:at + len(patch)] = patch
    if "truncate" in raw:
        del data[raw["truncate"]:]
    if "append_hex" in raw:
        data += bytes.fromhex(raw["append_hex"])
    if "append_zeros" in raw:
        data += bytes(int(raw["append_zeros"]))


def build_example(example: Example | Mapping[str, Any]) -> bytes:
    """The bytes of an example (an :class:`~rtmschema.schema.Example` or its mapping)."""
    spec = example.spec if isinstance(example, Example) else example
    unknown = sorted(set(spec) - set(EXAMPLE_KEYS))
    if unknown:
        raise SchemaError(f"example: unknown key {unknown[0]!r}")
    if "bmtr" in spec:
        data = bytearray(_bmtr_bytes(spec))
    else:
        data = bytearray(dumps(example_animation(spec)))
        _name_fields(spec, data)
    _damage(spec.get("raw", {}), data)
    return bytes(data)
