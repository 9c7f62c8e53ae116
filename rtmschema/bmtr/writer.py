"""Writing BMTR (v3, v4, v5): :func:`binarise` turns an animation's absolute
matrices into the parent-relative quaternions and half-float translations the
game reads, the exact inverse of :func:`rtmschema.bmtr.reader.to_matrices`;
:func:`build_bmtr` lays out given records as they are (also files that lie,
for the checker's tests and the fuzzer).

Both build the file through the grammar (``grammar.BmtrHeader`` with
construct, the records through its derived dtype, each array's prefix through
``grammar.BmtrFrame``'s fields), so the field order is stated once.

The conversion (:func:`records_from_matrices`), per frame and bone with
parent ``p`` (the nearest ancestor the file animates, as the reader hangs
bones): the relative rotation is ``A_b @ inv(A_p)`` and the translation
``(t_b - t_p) @ inv(A_p)``, the reader's sign flips undone (they are their own
inverse); the quaternion is read off the rotation so that the reader's formula
gives the matrix back, also for a stored quaternion off unit length
(:func:`stored_quaternions`). docs/bmtr.md ("Writing") says what is chosen and
why, and what precision it costs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from construct import Container, IfThenElse

from .. import grammar
from ..animation import Animation, Property
from ..errors import EncodeError, PathPart
from ..layout import dtype_of, unwrap
from ..skeleton import Skeleton
from . import lzo
from .codec import BmtrSource, SkeletonSpec, loads, resolve_skeleton
from .reader import (
    _TRANSLATION_SIGNS,
    TIME_DTYPE,
    TRANSFORM_DTYPE,
    ArraySpan,
    Keystone,
    _depth_levels,
    animation_parents,
    quaternion_rotations,
)

#: The rest pose of one bone: the unit quaternion, no translation.
REST = (0.0, 0.0, 0.0, 1.0)

#: Keystone type of a property written fresh: "by name" (plain properties carry none).
KEYSTONE_BY_NAME = -1

#: Version 5's compression rule, measured on the corpus's 564 v5 arrays: an
#: array is LZO1X when its raw data takes at least V5_MIN_SIZE bytes and the
#: stream is below V5_RATIO of it. Every compressed one saved at least 4%
#: (the closest, 887 of 924 bytes), arrays of 56 and 164 bytes stayed raw
#: though LZO1X shrinks them by 15 to 75%, and the smallest compressed one
#: takes 924 bytes: the minimum lies in 165..924.
V5_MIN_SIZE = 512
V5_RATIO = (24, 25)

#: The largest finite half float.
HALF_MAX = float(np.finfo(np.float16).max)

#: How far (any element) the reader's matrix of a recovered quaternion may lie
#: from the given one for the quaternion to be stored as recovered: float32
#: noise of decoded BMTR poses stays below 1e-6; exporters' skew is 1e-3 and more.
IMAGE_TOLERANCE = 1e-5

#: Below this length of the quaternion's x y z part the rotation part of a
#: matrix fixes x y z but not w (``1 - 2(y² + z²)`` and the rest hold w only
#: in products with x, y, z): w is then taken for a unit quaternion.
SMALL_ROTATION = 0.05


# --- the conversion ---------------------------------------------------------------------


def nearest_rotations(rotations: np.ndarray) -> np.ndarray:
    """The nearest rotation (polar decomposition, through the SVD) of each
    (..., 3, 3) matrix, float64; a mirror's nearest proper rotation."""
    u, _, vt = np.linalg.svd(np.asarray(rotations, np.float64))
    d = np.sign(np.linalg.det(u @ vt))
    u[..., :, 2] *= d[..., None]
    return u @ vt


# The conversion works on "planes": a (3, 3, n) matrix array holds each element
# as one contiguous vector of n, so that every step is a few vector operations.


def _planes(m: np.ndarray) -> np.ndarray:
    """(..., r, c) -> (r, c, ...) float32 (the precision of the matrices given), contiguous."""
    return np.ascontiguousarray(np.moveaxis(np.asarray(m, np.float32), (-2, -1), (0, 1)))


def _rows(planes: np.ndarray) -> np.ndarray:
    """(r, c, n) -> (n, r, c), the inverse of :func:`_planes`."""
    return np.moveaxis(planes, (0, 1), (-2, -1))


def _matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(3, 3, n) @ (3, 3, n), matrix by matrix."""
    return a[:, 0, None] * b[0][None] + a[:, 1, None] * b[1][None] + a[:, 2, None] * b[2][None]


def _vecmat(t: np.ndarray, m: np.ndarray) -> np.ndarray:
    """(3, n) row vectors times (3, 3, n) matrices."""
    return t[0] * m[0] + t[1] * m[1] + t[2] * m[2]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.stack([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]])


def _cofactors(m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cofactor matrices (inverse transposed times the determinant) and determinants."""
    cof = np.stack([_cross(m[1], m[2]), _cross(m[2], m[0]), _cross(m[0], m[1])])
    return cof, (m[0] * cof[0]).sum(0)


def _inverse3(m: np.ndarray) -> np.ndarray:
    cof, det = _cofactors(m)
    return np.swapaxes(cof, 0, 1) / det


def _recover(rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[list[np.ndarray]]]:
    """x y z w (4, n) of (3, 3, n) matrices as the reader builds them from a
    quaternion (:func:`~rtmschema.bmtr.reader.quaternion_rotations`: the plain
    convention, whose signs flip the elements 01, 10, 12, 21); also Shepperd's
    unit quaternion and the symmetric 4x4 matrix ``N`` (4 q qᵀ for a rotation).

    The reader's formula gives ``s² R + (1 - s²) I`` for a quaternion of length
    s, so its diagonal fixes x², y², z² whatever s is: the largest of x, y, z
    and the products with it recover the quaternion as stored, off unit length
    too. Where x y z are short (a small rotation) the products with w are all
    that hold w, and the unit quaternion is used instead.
    """
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = rotation
    d0, d1, d2 = 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22  # 4x², 4y², 4z²
    d3 = 1 + m00 + m11 + m22  # 4w², for s = 1
    a, b, c = -(m01 + m10), m02 + m20, -(m12 + m21)  # 4xy, 4xz, 4yz
    e, g, h = m12 - m21, m02 - m20, m01 - m10  # 4xw, 4yw, 4zw
    n = [[d0, a, b, e], [a, d1, c, g], [b, c, d2, h], [e, g, h, d3]]
    # the branch of the largest of x, y, z: its row of N is 4 q_k (x, y, z, w), q_k = sqrt(d_k) / 2
    over_x = d1 > d0
    dk = np.where(over_x, d1, d0)
    over_xy = d2 > dk
    dk = np.where(over_xy, d2, dk)
    row = np.stack([np.where(over_xy, n[2][i], np.where(over_x, n[1][i], n[0][i])) for i in range(4)])
    exact = row / (2 * np.sqrt(np.maximum(dk, np.float32(1e-30))))
    # Shepperd: the branch of the largest of x, y, z, w, normalised
    unit = np.where(d3 > dk, np.stack(n[3]), row)
    unit /= np.sqrt((unit * unit).sum(0))
    return np.where(dk >= 4 * SMALL_ROTATION**2, exact, unit), unit, n


def _top_eigenvector(n: list[list[np.ndarray]], q: np.ndarray, steps: int = 2) -> np.ndarray:
    """The unit quaternion of the rotation nearest each matrix (Bar-Itzhack:
    the top eigenvector of N, which is 3K + I of his K), by power iteration from
    ``q``, Shepperd's quaternion, within about ε of it for a matrix ε off a
    rotation. N's eigenvalues are then 4 and O(ε), so each step multiplies the
    error by about ε / 4: within RTM302/303's 2%, 2 steps leave 5e-7."""
    for _ in range(steps):
        q = np.stack([n[i][0] * q[0] + n[i][1] * q[1] + n[i][2] * q[2] + n[i][3] * q[3] for i in range(4)])
        q /= np.sqrt((q * q).sum(0))
    return q


def stored_quaternions(relative: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The quaternions (4, n) to store for (3, 3, n) relative rotations in the
    plain convention, w >= 0: the one recovered (:func:`_recover`) where the
    reader's formula gives the matrix back (within :data:`IMAGE_TOLERANCE`: a
    pose read from BMTR, its length kept, or a rigid one), else the unit
    quaternion of the nearest rotation (a matrix with some skew or scale, which
    a quaternion cannot hold); and where it did not (``off``, (n,))."""
    q, unit, n = _recover(relative)
    # The reader's matrix of q is the given one exactly when N = 4 q qᵀ (but for
    # N[3][3] = 4 (1 - |xyz|²), which holds no w): each element of the matrix is
    # a sum of halves of N's, and N's of doubles of the matrix's.
    worst, term = np.zeros_like(q[0]), np.empty_like(q[0])
    for i in range(4):
        for j in range(i, 4 if i < 3 else 3):
            np.multiply(q[i], q[j], out=term)
            term *= 4
            np.subtract(n[i][j], term, out=term)
            np.maximum(worst, np.abs(term, out=term), out=worst)
    off = worst > 2 * IMAGE_TOLERANCE
    if off.all():  # an exporter's matrices: every one a little skewed
        q = _top_eigenvector(n, unit)
    elif off.any():
        (d0, a, b, e), (_, d1, c, g), (_, _, d2, h), (_, _, _, d3) = ([v[off] for v in r] for r in n)
        n_off = [[d0, a, b, e], [a, d1, c, g], [b, c, d2, h], [e, g, h, d3]]
        q[:, off] = _top_eigenvector(n_off, unit[:, off])
    return q * np.where(q[3] < 0, np.float32(-1), np.float32(1)), off


def half_floats(values: np.ndarray) -> np.ndarray:
    """float16 of translations as Binarize writes them (the corpus's plain and
    binarised twin): toward zero, and below the smallest normal half float
    (2**-14) a plain +0 (no file in the corpus holds a subnormal or -0.0). A
    value within float32 noise (1/64 of a step) of a half float is that half
    float, so that a pose read from BMTR is written back as it was stored.
    Beyond the half-float range: inf, for the caller to refuse."""
    v = np.asarray(values, np.float32)  # float32 holds every half float and its neighbours' midpoints
    with np.errstate(over="ignore"):
        nearest = v.astype(np.float16)
    bits = nearest.view(np.uint16)
    magnitude = bits & 0x7FFF
    # the half float one step nearer zero (a sign-magnitude pattern: one less)
    down_bits = np.where(magnitude > 0, bits - 1, bits).astype(np.uint16)
    near, down = nearest.astype(np.float32), down_bits.view(np.float16).astype(np.float32)
    with np.errstate(invalid="ignore"):
        away = (np.abs(near) > np.abs(v)) & (np.abs(v - near) > np.abs(near - down) / 64)
    out = np.where(away & (magnitude < 0x7C00), down_bits, bits)
    out[(out & 0x7FFF) < 0x0400] = 0  # below 2**-14
    return out.view(np.float16)


def _bone_at(f: int | np.integer, b: int | np.integer, what: str = "transform") -> tuple[PathPart, ...]:
    return ("frames", int(f), "components", int(b), what)


def _refuse_non_rotations(anim: Animation, mask: np.ndarray) -> None:
    """Raise for the first matrix under ``mask`` (F, B) that the checker's
    transform rules (RTM301 finite, RTM302 skew, RTM303 scale, RTM304 mirror,
    with the schema's tolerances) report: it is no rotation."""
    from ..checks import rules
    from ..decoded import Decoded
    from ..schema import rule_specs

    ctx = rules.Context(Decoded(anim, None, 0), b"")
    specs = rule_specs()
    first: list[tuple[int, int, str, str]] = []  # per rule, its first finding under the mask
    for code in ("RTM301", "RTM302", "RTM303", "RTM304"):
        params = {name: p.default for name, p in specs[code].parameters.items()}
        hit = next((fd for fd in rules.IMPLEMENTATIONS[code](ctx, params) if mask[fd.parts[1], fd.parts[3]]), None)
        if hit is not None:
            first.append((hit.parts[1], hit.parts[3], code, hit.message))
    if first:
        f, b, code, message = min(first)
        advice = "" if code == "RTM301" else "; --orthonormalize writes its nearest rotation"
        raise EncodeError(f"bone {anim.bones[b]!r} is no rotation ({code}: {message}){advice}",
                          parts=_bone_at(f, b))


#: Poses converted at a time.
CHUNK = 16384


Selection = tuple[slice | np.ndarray, np.ndarray]


def _pairs(sel: Selection, flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frame and bone of the poses at ``flat`` positions of a selection: the
    frames ``slice`` by the bones array, frame-major, or (frame, bone) pairs."""
    frames, bones = sel
    if isinstance(frames, slice):
        f, b = np.divmod(flat, len(bones))
        return frames.start + f, bones[b]
    return frames[flat], bones[flat]


def _convert(anim: Animation, sel: Selection, root: bool, parents: np.ndarray,
             has_children: np.ndarray, given: np.ndarray, got: np.ndarray, out: np.ndarray) -> None:
    """Write the records of the poses ``sel`` of one level into ``out``, and
    into ``got`` what a reader makes of those it does not get as given
    (``given`` and ``got``: (F, B, 4, 3) matrices)."""
    frames, bones = sel
    shape = (frames.stop - frames.start, len(bones)) if isinstance(frames, slice) else (len(bones),)
    mine = _planes(given[sel].reshape(-1, 4, 3))
    if root:
        rel_rotation, rel_translation = mine[:3], mine[3]
    else:
        up = _planes(got[frames, parents[bones]].reshape(-1, 4, 3))
        inverse = _inverse3(up[:3])
        rel_rotation = _matmul(mine[:3], inverse)
        rel_translation = _vecmat(mine[3] - up[3], inverse)
    q, skewed = stored_quaternions(rel_rotation)
    t = rel_translation * _TRANSLATION_SIGNS[:, None]
    half = half_floats(t)
    if np.isinf(half).any():
        axis, i = np.argwhere(np.isinf(half))[0]
        (f,), (b,) = _pairs(sel, np.array([i]))
        raise EncodeError(
            f"bone {anim.bones[b]!r}: translation {'xyz'[axis]} = {t[axis, i]:g} m relative "
            f"to its parent is beyond half-float range (at most {HALF_MAX:g} in magnitude)",
            parts=_bone_at(f, b))
    quantised = np.clip(np.rint(q * grammar.BMTR_QUATERNION_SCALE), -32768, 32767)
    out["Quaternion"][sel] = quantised.T.reshape(*shape, 4)
    out["Translation"][sel] = half.T.reshape(*shape, 3)
    skewed &= np.broadcast_to(has_children[bones], shape).reshape(-1)
    if skewed.any():  # what a reader makes of them, for their children
        rotation = _planes(quaternion_rotations(quantised[:, skewed].T / grammar.BMTR_QUATERNION_SCALE))
        translation = half[:, skewed].astype(np.float32) * _TRANSLATION_SIGNS[:, None]
        if not root:
            parent = up[:, :, skewed]
            translation = _vecmat(translation, parent[:3]) + parent[3]
            rotation = _matmul(rotation, parent[:3])
        decoded = _rows(np.concatenate([rotation, translation[None]]))
        if skewed.all():  # an exporter's matrices: the whole selection at once
            got[sel] = decoded.reshape(*shape, 4, 3)
        else:
            got[_pairs(sel, np.flatnonzero(skewed))] = decoded


def records_from_matrices(anim: Animation, skeleton: Skeleton, *, orthonormalize: bool = False,
                          mask: np.ndarray | None = None) -> np.ndarray:
    """(F, B) ``BmtrTransform`` records of ``anim``'s absolute matrices through
    ``skeleton`` (bones it lacks are roots; a parent the file lacks is skipped,
    as the reader does). Only the poses under ``mask`` (F, B; default all) are
    written and checked: a matrix that is no rotation is refused (or,
    ``orthonormalize``, replaced by its nearest rotation); a translation beyond
    half-float range is refused. Raises :class:`EncodeError` naming frame,
    bone and value."""
    mapping = skeleton.indices(anim.bones)
    parents = animation_parents(mapping, skeleton.parent_indices)
    if mask is None:
        mask = np.ones((anim.n_frames, anim.n_bones), bool)
    # a pose depends on its parent's matrix too
    needed = mask.copy()
    child = np.flatnonzero(parents >= 0)
    np.logical_or.at(needed, (slice(None), parents[child]), mask[:, child])
    transforms = anim.transforms
    if orthonormalize:
        finite = np.isfinite(transforms).all((-1, -2))
        if not finite[needed].all():
            _refuse_non_rotations(anim, needed & ~finite)
        fixed = np.asarray(transforms, np.float64).copy()
        fixed[needed, :3, :] = nearest_rotations(fixed[needed, :3, :])
        transforms = fixed
    else:
        _refuse_non_rotations(anim, needed)
    given = np.asarray(transforms, np.float32)
    out = np.zeros((anim.n_frames, anim.n_bones), TRANSFORM_DTYPE)
    # Level by level from the roots, each pose relative to its parent. A parent
    # whose matrix its quaternion reproduces (a pose read from BMTR, a rigid
    # one) is taken as given, which inverts the reader exactly; one with skew
    # or scale as a reader decodes its written pose (its nearest rotation), so
    # that its children keep their own absolute pose instead of inheriting the
    # skew, compounded down the chain.
    got = given.copy()
    roots = np.flatnonzero(parents < 0)
    has_children = np.zeros(anim.n_bones, bool)
    has_children[parents[child]] = True
    for level in [roots, *_depth_levels(parents)]:
        if not level.size:
            continue
        # chunks of about CHUNK poses, whose temporaries stay in cache: whole frames
        # while every pose of the level is written, else (an edit) the poses one by one
        if mask[:, level].all():
            step = max(1, CHUNK // len(level))
            chunks: list[Selection] = [(slice(f, min(f + step, anim.n_frames)), level)
                                       for f in range(0, anim.n_frames, step)]
        else:
            f, b = np.nonzero(mask[:, level])
            chunks = [(f[i:i + CHUNK], level[b[i:i + CHUNK]]) for i in range(0, len(f), CHUNK)]
        for sel in chunks:
            _convert(anim, sel, level is roots, parents, has_children, given, got, out)
    return out


# --- compressed arrays --------------------------------------------------------------------


def _prefix_dtype(version: int) -> np.dtype:
    """An array's fields before its data (``grammar.BmtrFrame``) in ``version``."""
    ctx = Container(_=Container(Version=version))
    fields = []
    for sc in grammar.BmtrFrame.subcons:
        con = unwrap(sc)
        if isinstance(con, grammar.BmtrPayload):
            break
        if isinstance(con, IfThenElse):
            if not con.condfunc(ctx):
                continue
            con = con.thensubcon
        fields.append((sc.name, dtype_of(con)))
    return np.dtype(fields)


def _may_pay(rows: np.ndarray) -> np.ndarray:
    """For each row of raw bytes (N, n): whether LZO1X could bring it below the
    v5 ratio. Each match instruction takes at least 2 bytes for the L it
    copies, and all but the last of those L bytes start a byte pair that
    occurred before; the stream ends with 3 bytes. So it takes at least
    n - (repeated pairs) + 3 bytes, and rows that cannot pay are not handed to
    the compressor (the same result, without the work)."""
    n = rows.shape[1]
    if n < 2:
        return np.zeros(len(rows), bool)
    pairs = np.sort((rows[:, :-1].astype(np.uint16) << 8) | rows[:, 1:], axis=1)
    repeated = (np.diff(pairs, axis=1) == 0).sum(1)
    num, den = V5_RATIO
    return den * (n - repeated + 3) < num * n


def _store(raw: bytes, packed: bool) -> tuple[int, bytes]:
    return (grammar.BMTR_LZO, lzo.compress(raw)) if packed else (grammar.BMTR_RAW, raw)


def encode_arrays(version: int, raws: Sequence[bytes], may_pay: np.ndarray | None = None) -> list[tuple[int, bytes]]:
    """Each raw array as (flag, stored data) under ``version``'s rule: before
    v5 LZO1X exactly from BMTR_LZO_THRESHOLD bytes on (what readers assume);
    in v5 by :data:`V5_MIN_SIZE` and :data:`V5_RATIO`. ``may_pay`` (v5) may
    rule arrays out beforehand (:func:`_may_pay`)."""
    out = []
    num, den = V5_RATIO
    for i, raw in enumerate(raws):
        if version < 5:
            out.append(_store(raw, grammar.bmtr_compressed(version, len(raw), None)))
            continue
        if len(raw) >= V5_MIN_SIZE and (may_pay is None or may_pay[i]):
            stream = lzo.compress(raw)
            if den * len(stream) < num * len(raw):
                out.append((grammar.BMTR_LZO, stream))
                continue
        out.append((grammar.BMTR_RAW, raw))
    return out


def _array_bytes(version: int, counts: Sequence[int], stored: Sequence[tuple[int, bytes]]) -> bytes:
    prefix = np.zeros(len(counts), _prefix_dtype(version))
    prefix["nElements"] = counts
    if "Compressed" in prefix.dtype.names:
        prefix["Compressed"] = [flag for flag, _ in stored]
    size = prefix.dtype.itemsize
    heads = prefix.tobytes()
    return b"".join(part for i, (_, data) in enumerate(stored) for part in (heads[i * size:(i + 1) * size], data))


# --- the file -----------------------------------------------------------------------------


def _header(version: int, bones: Sequence[str], n_frames: int, displacement: Sequence[float],
            keystones: Sequence[Keystone], *, always1: int = 1, generally0: int = 0,
            zero: int = 0, n_bones: int | None = None) -> bytes:
    return grammar.BmtrHeader.build({
        "Version": version,
        "Always1": always1,
        "Displacement": dict(zip("xyz", map(float, displacement))),
        "nFrames": n_frames,
        "Generally0": generally0,
        "nBones": len(bones) if n_bones is None else n_bones,
        "NoOfBones": len(bones),
        "BoneNames": list(bones),
        "Keystones": None if version < 4 else {
            "Zero": zero,
            "nFrameProperties": len(keystones),
            "FrameProperties": [{"Type": k.type, "Name": k.name, "Phase": k.phase, "Value": k.value}
                                for k in keystones],
        },
    })  # fmt: skip


def _ascii(text: str, parts: tuple[PathPart, ...]) -> str:
    if not text.isascii():
        raise EncodeError(f"{text!r} is not ASCII, which BMTR's strings are", parts=parts)
    if "\0" in text:  # a plain file's property may hold one: its strings are counted
        raise EncodeError(f"{text!r} holds a NUL, which would end it in BMTR's NUL-terminated "
                          "strings (and shift everything after)", parts=parts)
    return text


def _keystones(anim: Animation, kept: tuple[Keystone, ...], kept_props: tuple[Property, ...]) -> list[Keystone]:
    """The properties as keystones; a property the source had keeps its type."""
    by_name = {k.name: k.type for k in kept}
    out = []
    for i, p in enumerate(anim.properties):
        same = i < len(kept_props) and p == kept_props[i] and i < len(kept)
        kind = kept[i].type if same else by_name.get(p.name, KEYSTONE_BY_NAME)
        out.append(Keystone(kind, _ascii(p.name, ("properties", i, "name")), p.phase,
                            _ascii(p.value, ("properties", i, "value"))))
    return out


@dataclass(frozen=True)
class _Kept:
    """What a decoded source lets the writer reuse."""

    records: np.ndarray  # (F, B) the source's records, where ``same`` holds
    same: np.ndarray  # (F, B) the pose decodes to the matrix the animation holds
    frames: dict[int, bytes]  # frame -> its stored data, for frames kept whole
    times: bytes | None  # the stored frame-time data, if the times are the source's


def _stored(source: BmtrSource, span: ArraySpan) -> bytes:
    """An array's data as the source file stores it."""
    return bytes(source.data.walk.data[span.data_offset:span.data_offset + span.stored_size])


def _kept(anim: Animation, version: int, skeleton: Skeleton) -> _Kept | None:
    """The source's records where they still decode to ``anim``'s matrices: the
    same bones, the same effective hierarchy, and a pose whose own matrix and
    its parent's are bit for bit the ones the source decoded to."""
    source = anim.bmtr
    if source is None or source.transforms is None or source.data.bones != anim.bones:
        return None
    data = source.data
    mapping = skeleton.indices(anim.bones)
    parents = animation_parents(mapping, skeleton.parent_indices)
    old = animation_parents(source.skeleton.indices(anim.bones), source.skeleton.parent_indices)
    if not np.array_equal(parents, old):
        return None
    n = min(anim.n_frames, data.n_frames)
    grid = np.zeros((anim.n_frames, anim.n_bones), bool)
    if anim.transforms is source.transforms:
        grid[:n] = True
    else:  # bit for bit, so that -0.0 and NaN payloads count as what they are
        now, then = (m[:n].reshape(n, anim.n_bones, 12).view(np.uint32) for m in (anim.transforms, source.transforms))
        grid[:n] = (now == then).all(-1)
    same = grid.copy()
    child = np.flatnonzero(parents >= 0)
    same[:, child] &= grid[:, parents[child]]
    records = np.zeros((anim.n_frames, anim.n_bones), TRANSFORM_DTYPE)
    records["Quaternion"][:n] = np.rint(data.quaternions[:n] * grammar.BMTR_QUATERNION_SCALE)
    records["Translation"][:n] = data.translations[:n]
    reuse = version == data.version
    frames = {f: _stored(source, data.frame_spans[f]) for f in np.flatnonzero(same[:n].all(1))} if reuse else {}
    times = None
    if reuse and data.times_span is not None and anim.n_frames == len(data.times) \
            and anim.times.tobytes() == data.times.tobytes():
        times = _stored(source, data.times_span)
    return _Kept(records, same, frames, times)


def _writable(version: object) -> int:
    """``version`` as an int; one the grammar has no layout for is bad input (an
    :class:`EncodeError` at ``version``), not a programming error, and so is one
    that merely equals a version (``5.0``, ``True``: construct fails on them)."""
    if isinstance(version, int | np.integer) and not isinstance(version, bool) \
            and version in grammar.BMTR_VERSIONS:
        return int(version)
    versions = ", ".join(map(str, grammar.BMTR_VERSIONS))
    raise EncodeError(f"BMTR version {version!r} cannot be written (the versions are {versions})",
                      parts=("version",))


def binarise(anim: Animation, version: int = 5, skeleton: SkeletonSpec = None, *,
             orthonormalize: bool = False) -> bytes:
    """The BMTR file (``version`` 3, 4 or 5) of ``anim`` through ``skeleton``
    (default OFP2_ManSkeleton; for an animation decoded from BMTR, the one it
    was converted through). Bone names are written in lower case, as every
    binarised file spells them. A decoded BMTR animation written unchanged,
    at its own version and hierarchy, gives back its bytes; what changed is
    written fresh."""
    version = _writable(version)
    if version < 4 and anim.properties:
        raise EncodeError(f"BMTR version {version} holds no keystones, and the animation has "
                          f"{len(anim.properties)} properties: write version 4 or 5, or drop them",
                          parts=("properties",))
    source = anim.bmtr
    if skeleton is None and source is not None:
        skeleton = source.skeleton
    skel = resolve_skeleton(skeleton)
    bones = [_ascii(name, ("bones", b)).lower() for b, name in enumerate(anim.bones)]
    kept = _kept(anim, version, skel)
    if kept is None:
        records = records_from_matrices(anim, skel, orthonormalize=orthonormalize)
    else:
        records = kept.records
        if not kept.same.all():
            fresh = records_from_matrices(anim, skel, orthonormalize=orthonormalize, mask=~kept.same)
            records = np.where(kept.same, records, fresh)
    if source is None:  # the values every corpus file has
        header = dict(always1=1, generally0=int(anim.n_frames == 2), zero=0)
        keystones = _keystones(anim, (), ())
    else:
        data = source.data
        header = dict(always1=data.always1, generally0=data.generally0, zero=data.zero or 0)
        keystones = _keystones(anim, data.keystones, source.properties)
    head = _header(version, bones, anim.n_frames, anim.displacement, keystones, **header)
    frames_kept = kept.frames if kept is not None else {}
    fresh_frames = [f for f in range(anim.n_frames) if f not in frames_kept]
    rows = records[fresh_frames].view(np.uint8).reshape(len(fresh_frames), anim.n_bones * TRANSFORM_DTYPE.itemsize)
    may_pay = _may_pay(rows) if version >= 5 else None
    stored_fresh = iter(encode_arrays(version, [row.tobytes() for row in rows], may_pay))
    stored = []
    for f in range(anim.n_frames):
        if f in frames_kept:
            span = source.data.frame_spans[f]
            flag = grammar.BMTR_LZO if span.compressed else grammar.BMTR_RAW
            stored.append((flag, frames_kept[f]))
        else:
            stored.append(next(stored_fresh))
    times = np.ascontiguousarray(anim.times, TIME_DTYPE).tobytes()
    if kept is not None and kept.times is not None:
        span = source.data.times_span
        time_array = [(grammar.BMTR_LZO if span.compressed else grammar.BMTR_RAW, kept.times)]
    else:
        time_array = encode_arrays(version, [times])
    return b"".join([
        head,
        _array_bytes(version, [anim.n_frames], time_array),
        _array_bytes(version, [anim.n_bones] * anim.n_frames, stored),
    ])


# --- precision ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Precision:
    """What binarising cost, per bone, the largest over the frames: the
    rotation error quantisation made (degrees, against the given matrix's
    nearest rotation, which is what a quaternion can hold), the skew and scale
    dropped (degrees, the given matrix against its nearest rotation: 0 for a
    rigid one) and the translation error (metres), as a reader gets them back."""

    bones: tuple[str, ...]
    rotation_degrees: np.ndarray  # (B,)
    skew_degrees: np.ndarray  # (B,)
    translation_metres: np.ndarray  # (B,)


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Degrees between (..., 3, 3) rotations: ||A - B||_F = 2 sqrt(2) sin(θ / 2), no arccos near 1."""
    chord = np.linalg.norm(a - b, axis=(-2, -1)) / (2 * np.sqrt(2))
    return np.degrees(2 * np.arcsin(np.clip(chord, 0, 1)))


def precision(anim: Animation, data: bytes, skeleton: SkeletonSpec = None) -> Precision:
    """Compare ``anim`` with the BMTR ``data`` written from it, read back through ``skeleton``."""
    skel = resolve_skeleton(skeleton if skeleton is not None or anim.bmtr is None else anim.bmtr.skeleton)
    got = np.asarray(loads(data, skel).transforms, np.float64)
    want = np.asarray(anim.transforms, np.float64)
    nearest = nearest_rotations(want[..., :3, :])

    def worst(per_pose: np.ndarray) -> np.ndarray:
        return per_pose.max(0) if anim.n_frames else np.zeros(anim.n_bones)

    return Precision(anim.bones, worst(_angle(got[..., :3, :], nearest)), worst(_angle(want[..., :3, :], nearest)),
                     worst(np.linalg.norm(got[..., 3, :] - want[..., 3, :], axis=-1)))


# --- fixtures: records laid out as given ----------------------------------------------------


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
    """The bytes of a BMTR file of the records given, as they are.

    ``quaternions`` (x y z w) and ``translations`` are (F, B, 4) and (F, B, 3),
    relative to the parent bone as BMTR stores them. ``compress`` makes every
    v5 array LZO1X; before v5 the 1024-byte rule decides. To write a file
    that lies: ``n_bones`` is the header's first bone count (the second counts
    the names), ``n_times`` the frame-time count (times cut, or padded with
    1.0), ``frame_bones`` maps frames to their own bone count (records cut, or
    padded with rest poses).
    """
    version = _writable(version)
    recs = records(quaternions, translations)
    time_values = _resized(np.asarray(times, np.float32), len(times) if n_times is None else n_times, np.float32(1))
    rest = records(np.array(REST), np.zeros(3))
    counts = [(frame_bones or {}).get(f, len(bones)) for f in range(len(recs))]
    raws = [_resized(frame, n, rest).tobytes() for frame, n in zip(recs, counts)]
    packed = (lambda raw: compress) if version >= 5 else (lambda raw: grammar.bmtr_compressed(version, len(raw), None))
    time_raw = time_values.astype(TIME_DTYPE).tobytes()
    return b"".join([
        _header(version, bones, len(recs), displacement, keystones, generally0=generally0, n_bones=n_bones),
        _array_bytes(version, [len(time_values)], [_store(time_raw, packed(time_raw))]),
        _array_bytes(version, counts, [_store(raw, packed(raw)) for raw in raws]),
    ])
