"""The fixes of ``check --fix``: one a rule the schema marks fixable, each held to the
rule's ``fixed`` example, and each changing only what its finding is about (the
other frames, bones and bytes are compared)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rtmschema
from rtmschema import Skeleton, grammar
from rtmschema.checks.checker import Checker
from rtmschema.checks.fixes import FIXES
from rtmschema.checks.fixing import fix_bytes
from rtmschema.codec import decode
from rtmschema.checks.rules.base import fmt
from rtmschema.diff import Change, diff
from rtmschema.schema import rule_specs
from rtmschema.schema.examples import build_example

RULES = rule_specs()
FIXABLE = sorted(code for code, r in RULES.items() if r.fix is not None)
BONES = ("Pelvis", "Spine", "Spine1", "LeftArm", "RightArm", "Head")


def _skeleton(example) -> Skeleton | None:
    bones = example.skeleton
    return None if bones is None else Skeleton("example", [(b, p or None) for b, p in bones])


def test_the_rules_with_a_fix_are_the_fixes_and_back():
    assert FIXABLE == sorted(FIXES)
    for code in FIXABLE:
        assert RULES[code].fix.safety in ("safe", "unsafe")
        assert len(RULES[code].fix.doc) > 60, f"{code}: say what the fix does and why it is that safe"


def test_safe_fixes_are_those_that_keep_what_the_game_plays():
    safe = sorted(code for code in FIXABLE if RULES[code].fix.safety == "safe")
    assert safe == ["RTM202", "RTM206", "RTM402"]


@pytest.mark.parametrize("code", FIXABLE)
def test_the_fix_makes_the_fail_example_its_fixed_example(code):
    rule = RULES[code]
    example = rule.examples["fail"]
    checker = Checker(select=code, skeleton=_skeleton(example))
    result = fix_bytes(build_example(example), checker, unsafe=True)
    assert result.fixed == {code: 1}
    assert [d.code for d in result.remaining] == []
    want = build_example(rule.fix.fixed)
    # the nearest rotation comes from an SVD, whose last bit is the LAPACK build's
    assert diff(rtmschema.loads(result.data), rtmschema.loads(want), tolerance=1e-6) == []
    if code != "RTM302":
        assert result.data == want


@pytest.mark.parametrize("code", FIXABLE)
def test_unsafe_fixes_run_only_when_asked(code):
    example = RULES[code].examples["fail"]
    data = build_example(example)
    result = fix_bytes(data, Checker(select=code, skeleton=_skeleton(example)))
    if RULES[code].fix.safety == "unsafe":
        assert result.data == data and not result.fixed
        assert [d.code for d in result.remaining] == [code]
    else:
        assert result.fixed == {code: 1}


# --- a fix changes only what its finding is about ---------------------------------------


def _rotations(n: int, rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((n, 3, 3)))
    q *= np.sign(np.diagonal(r, axis1=-2, axis2=-1))[:, None, :]
    q[np.linalg.det(q) < 0, 0] *= -1
    return q


def _base(n_frames: int = 12, properties=((0.25, "StepSound", ""), (0.75, "StepSound", "x"))):
    """A clean animation of real-looking poses: random rotations and translations."""
    rng = np.random.default_rng(7)
    m = np.zeros((n_frames, len(BONES), 4, 3))
    m[..., :3, :] = _rotations(n_frames * len(BONES), rng).reshape(n_frames, len(BONES), 3, 3)
    m[..., 3, :] = rng.uniform(-1, 1, (n_frames, len(BONES), 3))
    return rtmschema.Animation(BONES, np.linspace(0, 1, n_frames, dtype=np.float32),
                               m.astype(np.float32), np.float32([0, 0, 1.2]), tuple(properties))


def _patched(data: bytes, patches: dict[tuple, bytes]) -> bytes:
    """``data`` with the fields at data paths overwritten (from their start)."""
    out = bytearray(data)
    located = decode(data)
    for parts, raw in patches.items():
        at = located.offset_of(parts)
        out[at:at + len(raw)] = raw
    return bytes(out)


def _field(parts: tuple, data: bytes, size: int) -> range:
    at = decode(data).offset_of(parts)
    return range(at, at + size)


def _changed(a: bytes, b: bytes) -> set[int]:
    assert len(a) == len(b)
    return set(np.nonzero(np.frombuffer(a, np.uint8) != np.frombuffer(b, np.uint8))[0].tolist())


def _clean_base() -> bytes:
    """The base file, with junk padding in bone 4's header field and frames 2 and 9
    (RTM206's, and what every other fix must keep) and a non-zero MDAT Reserved word."""
    data = rtmschema.dumps(_base())
    junk = b"RightArm\0old name".ljust(32, b"\0")
    data = _patched(data, {("bones", 4): junk, ("frames", 2, "components", 4, "name"): junk,
                           ("frames", 9, "components", 4, "name"): junk})
    reserved = bytearray(data)
    reserved[8:12] = (7).to_bytes(4, "little")
    data = bytes(reserved)
    assert {d.code for d in rtmschema.check(data)} == {"RTM206"}
    return data


def _fix(data: bytes, code: str, skeleton=None, left: int = 0) -> bytes:
    """``data`` with ``code``'s fix applied; ``left`` of its findings remain."""
    result = fix_bytes(data, Checker(select=code, skeleton=skeleton), unsafe=True)
    assert result.fixed[code] >= 1
    assert len([d for d in result.remaining if d.code == code]) == left
    return result.data


def test_component_name_fixes_touch_only_that_name():
    base = _clean_base()
    spine = ("frames", 5, "components", 2, "name")
    other = ("frames", 7, "components", 1, "name")
    data = _patched(base, {spine: b"spINE1\0", other: b"Shoulder_long\0"})
    codes = {(d.code, d.path) for d in rtmschema.check(data, select="RTM20")}
    assert codes >= {("RTM202", "frames[5].components[2].name"),
                     ("RTM201", "frames[7].components[1].name")}
    fixed = _fix(data, "RTM202")
    assert _changed(data, fixed) == {_field(spine, data, 32)[i] for i in (0, 2, 3, 4)}  # s, I, N, E
    fixed = _fix(fixed, "RTM201")
    at = _field(other, data, 32)
    # "Spine" and its NUL over "Shoulder_long", zeros to the old NUL; the padding after stays
    assert bytes(fixed[at.start:at.stop]) == b"Spine".ljust(32, b"\0")
    assert _changed(data, fixed) - set(at) == _changed(data, _fix(data, "RTM202"))


def test_padding_fix_zeros_only_after_the_nul_of_that_bone():
    data = _clean_base()
    fixed = _fix(data, "RTM206")
    header = _field(("bones", 4), data, 32)
    frames = [_field(("frames", f, "components", 4, "name"), data, 32) for f in (2, 9)]
    after_nul = {r.start + i for r in (header, *frames) for i in range(9, 32)}
    changed = _changed(data, fixed)
    assert changed and changed <= after_nul
    assert all(fixed[i] == 0 for i in after_nul)
    assert rtmschema.loads(fixed) == rtmschema.loads(data)


def test_skeleton_spelling_renames_the_header_and_the_frames_only():
    data = _clean_base()
    skeleton = Skeleton("game", [("pelvis", None), ("spine", "pelvis"), ("spine1", "spine"),
                                 ("leftarm", "spine1"), ("RIGHTARM", "spine1"), ("head", "spine1")])
    fixed = _fix(data, "RTM402", skeleton)
    anim = rtmschema.loads(fixed)
    assert anim.bones == ("pelvis", "spine", "spine1", "leftarm", "RIGHTARM", "head")
    names = [_field(("bones", b), data, 32) for b in range(len(BONES))]
    names += [_field(("frames", f, "components", b, "name"), data, 32)
              for f in range(anim.n_frames) for b in range(len(BONES))]
    changed = _changed(data, fixed)
    assert changed <= {i for r in names for i in r}
    # only letters changed case; the junk after RightArm's NUL is where it was
    assert all(bytes([data[i]]).lower() == bytes([fixed[i]]).lower() for i in changed)
    assert {d.code for d in rtmschema.check(fixed, skeleton=skeleton)} == {"RTM206"}
    assert np.array_equal(anim.transforms, rtmschema.loads(data).transforms)


def test_phase_clamp_changes_four_bytes_and_keeps_the_block():
    data = rtmschema.dumps(_base(properties=((0.25, "StepSound", ""), (1.25, "StepSound", "x"),
                                             (float("nan"), "Other", ""))))
    fixed = _fix(data, "RTM501", left=1)
    at = _field(("properties", 1, "phase"), data, 4)
    assert _changed(data, fixed) <= set(at)
    assert rtmschema.loads(fixed).properties[1].phase == 1.0
    assert fixed.startswith(grammar.MDAT_SIGNATURE)
    # the NaN phase has no nearest phase: it stays, and the loop still ends
    assert [d.path for d in rtmschema.check(fixed)] == ["properties[2].phase"]


def test_matrix_fixes_touch_only_the_rotation_of_that_matrix():
    data = _clean_base()
    anim = rtmschema.loads(data)
    m = anim.transforms.copy()
    y = m[3, 1, 1] + 0.3 * m[3, 1, 0].astype(np.float64)   # Y turned toward X, still unit
    m[3, 1, 1] = y / np.linalg.norm(y)
    m[6, 5, :3] *= np.float32([1.15, 1, 1])[:, None]  # scale X
    damaged = rtmschema.dumps(type(anim)(anim.bones, anim.times, m, anim.displacement,
                                         anim.properties, preserved=anim.preserved))
    found = {(d.code, d.path) for d in rtmschema.check(damaged, select="RTM3")}
    assert found == {("RTM302", "frames[3].components[1].transform"),
                     ("RTM303", "frames[6].components[5].transform")}
    for code, parts in (("RTM302", ("frames", 3, "components", 1, "transform")),
                        ("RTM303", ("frames", 6, "components", 5, "transform"))):
        fixed = _fix(damaged, code)
        assert _changed(damaged, fixed) <= set(_field(parts, damaged, 36))  # the axes, not row 4
        after = rtmschema.loads(fixed).transforms[parts[1], parts[3]]
        rot = after[:3].astype(np.float64)
        lengths = np.linalg.norm(rot, axis=-1)
        if code == "RTM302":   # orthogonal, each axis as long as before
            unit = rot / lengths[:, None]
            assert np.allclose(unit @ unit.T, np.eye(3), atol=1e-6)
            assert np.allclose(lengths, np.linalg.norm(m[3, 1, :3], axis=-1), atol=1e-6)
        else:                  # unit axes, angles as before
            assert np.allclose(lengths, 1, atol=1e-6)
            assert np.allclose(rot, anim.transforms[6, 5, :3], atol=1e-6)
    assert {d.code for d in rtmschema.check(_fix(_fix(damaged, "RTM302"), "RTM303"))} == {"RTM206"}


def _frames(data: bytes) -> list[bytes]:
    """Each frame's raw record, and the bytes before the first."""
    located = decode(data)
    start = located.offset_of(("frames", 0, "time"))
    size = len(data[start:]) // located.animation.n_frames
    return [data[:start]] + [data[start + i * size:start + (i + 1) * size]
                             for i in range(located.animation.n_frames)]


def test_sort_moves_whole_frames_and_nothing_else():
    base = _clean_base()
    times = rtmschema.loads(base).times.copy()
    times[[3, 8]] = times[[8, 3]]
    data = _patched(base, {("frames", 3, "time"): times[3].tobytes(),
                           ("frames", 8, "time"): times[8].tobytes()})
    fixed = _fix(data, "RTM101")
    before, after = _frames(data), _frames(fixed)
    assert after[0] == before[0]      # MDAT, header and names
    order = [0, 1, 2, 8, 4, 5, 6, 7, 3, 9, 10, 11]
    assert after[1:] == [before[1 + i] for i in order]  # frames 2 and 9 carry their junk names


def test_sort_keeps_non_finite_times_in_their_slots():
    anim = _base(6)
    times = np.float32([0, 0.6, 0.2, np.nan, 0.8, 1])
    data = rtmschema.dumps(type(anim)(anim.bones, times, anim.transforms))
    fixed = rtmschema.loads(_fix(data, "RTM101"))
    assert fixed.times.tobytes() == np.float32([0, 0.2, 0.6, np.nan, 0.8, 1]).tobytes()
    assert np.array_equal(fixed.transforms[[1, 2]], anim.transforms[[2, 1]])
    assert np.array_equal(fixed.transforms[3:], anim.transforms[3:])


def test_duplicate_fix_drops_the_second_frame_whole():
    base = _clean_base()
    t = rtmschema.loads(base).times
    data = _patched(base, {("frames", 5, "time"): t[4].tobytes()})
    fixed = _fix(data, "RTM102")
    before, after = _frames(data), _frames(fixed)
    assert after[1:] == before[1:6] + before[7:]
    assert rtmschema.loads(fixed).n_frames == 11
    assert after[0][:-1] != before[0][:-1]                 # nFrames, in the header
    assert diff(rtmschema.loads(data), rtmschema.loads(fixed)) == [
        Change(("header", "nFrames"), "12", "11"),
        Change(("frames", 5), detail=f"only in A (time {fmt(t[4])})")]


@pytest.mark.parametrize("times,want", [
    ([0.5, 1.5, 4.5, 13.5], [0, 1 / 13, 4 / 13, 1]),     # seconds (RTM103)
    ([0.25, 0.5, 0.75, 1], [0, 1 / 3, 2 / 3, 1]),        # (i+1)/n (RTM105)
])
def test_rescale_changes_only_the_times(times, want):
    anim = _base(4)
    data = rtmschema.dumps(type(anim)(anim.bones, np.float32(times), anim.transforms,
                                      anim.displacement, anim.properties))
    code = "RTM103" if max(times) > 1 else "RTM105"
    fixed = _fix(data, code)
    got = rtmschema.loads(fixed)
    assert got.times.tolist() == np.float32(want).tolist()
    assert got.times[0] == 0 and got.times[-1] == 1
    time_bytes = {i for f in range(4) for i in _field(("frames", f, "time"), data, 4)}
    assert _changed(data, fixed) <= time_bytes


def test_a_single_frame_cannot_be_rescaled():
    anim = _base(1)
    data = rtmschema.dumps(type(anim)(anim.bones, np.float32([0.5]), anim.transforms))
    result = fix_bytes(data, Checker(select="RTM105"), unsafe=True)
    assert result.data == data and not result.fixed
    assert [d.code for d in result.remaining] == ["RTM105", "RTM105"]


def test_a_plain_file_without_properties_gets_no_block():
    anim = _base(properties=())
    data = rtmschema.dumps(type(anim)(anim.bones, anim.times[::-1].copy(), anim.transforms))
    fixed = _fix(data, "RTM101")
    assert fixed.startswith(grammar.SIGNATURE) and len(fixed) == len(data)


def test_every_fix_in_one_run_on_the_broken_example():
    data = (Path(__file__).parent.parent / "examples" / "broken.rtm").read_bytes()
    safe = fix_bytes(data, Checker())
    assert safe.fixed == {"RTM202": 1}
    full = fix_bytes(data, Checker(), unsafe=True)
    assert full.fixed == {"RTM101": 1, "RTM102": 1, "RTM202": 1, "RTM302": 1, "RTM501": 1}
    assert sorted(d.code for d in full.remaining) == ["RTM301", "RTM304"]   # no fix: for a person
    assert rtmschema.check(full.data) == full.remaining


def test_a_file_that_cannot_be_read_whole_is_not_fixed():
    data = build_example({"times": [0, 0.5, 0.4, 1], "raw": {"append_hex": "00"}})
    result = fix_bytes(data, Checker(), unsafe=True)
    assert result.data == data and not result.fixed
    assert "cannot be read whole" in result.reason
    assert "RTM101" in {d.code for d in result.remaining}


def test_fixing_the_fuzz_files_never_raises_and_reports_what_is_left(tmp_path):
    """Every kind of file the fuzzer writes (valid, breaking one rule, damaged)."""
    rtmschema.generate(tmp_path, count=40, seed=13)
    checker = Checker()
    fixed = 0
    for path in sorted(tmp_path.glob("*.rtm")):
        data = path.read_bytes()
        result = fix_bytes(data, checker, unsafe=True)
        assert checker(result.data) == result.remaining, path.name
        if result.changed:
            fixed += 1
            assert rtmschema.loads(result.data).format == rtmschema.loads(data).format
            assert result.data[:8] == data[:8]                 # RTM_MDAT stays RTM_MDAT
            assert not {d.code for d in result.remaining} & set(result.fixed) - {"RTM105", "RTM501"}
    assert fixed >= 5


def test_fix_bytes_takes_bytes_like_data_only(tmp_path):
    """A path was read by the checker, and with nothing to fix handed back as the "fixed
    data" (a str); with something to fix it failed in the decoder."""
    example = RULES["RTM202"].examples["fail"]
    data = build_example(example)
    want = fix_bytes(data, Checker(select="RTM202"))
    assert want.fixed == {"RTM202": 1}
    for same in (bytearray(data), memoryview(data)):
        got = fix_bytes(same, Checker(select="RTM202"))
        assert type(got.data) is bytes and got.data == want.data
    path = tmp_path / "a.rtm"
    path.write_bytes(data)
    for bad in (str(path), path, None):
        for select in ("RTM202", "RTM101"):  # something to fix, and nothing
            with pytest.raises(TypeError, match="expected bytes-like data"):
                fix_bytes(bad, Checker(select=select))
