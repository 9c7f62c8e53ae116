"""The text form: lossless both ways, hand edits, faults with line and key, the CLI."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

import rtmschema
from rtmschema import Animation, Property, TextError, from_text, to_text
from rtmschema.animation import Preserved
from rtmschema.cli import main
from rtmschema import grammar
from rtmschema.grammar import RtmFile

from conftest import make_animation, needs_corpus, plain_params, reference_time, tree_env

FORMATS = ("yaml", "json")


def roundtrip(data: bytes, fmt: str) -> bytes:
    return rtmschema.dumps(from_text(to_text(rtmschema.loads(data), fmt), fmt))


def f32(*patterns: int) -> np.ndarray:
    return np.array(patterns, np.uint32).view(np.float32)


def plain_file(*, names=(b"Pelvis", b"Spine"), frame_names=None, mdat=None, times=(0.0, 1.0),
               vertex=(0.0, 0.0, -1.62)) -> bytes:
    """A file built by the grammar: raw name fields as given, identity-ish transforms."""
    names = [n.ljust(32, b"\0") for n in names]
    frame_names = frame_names or [names] * len(times)
    frames = [
        dict(FrameTime=t, Components=[
            dict(BoneName=n.ljust(32, b"\0"),
                 Transform=dict(Triplet=[dict(x=1.0 + f, y=-0.0, z=b / 3) for _ in range(4)]))
            for b, n in enumerate(frame_names[f])])
        for f, t in enumerate(times)
    ]  # fmt: skip
    return RtmFile.build(dict(Mdat=mdat, Vertex=dict(zip("xyz", vertex)), nFrames=len(times),
                              nBones=len(names), BoneNames=names, Frames=frames))


# --- lossless ----------------------------------------------------------------------

@needs_corpus
@plain_params()
@pytest.mark.parametrize("fmt", FORMATS)
def test_corpus_builds_back_byte_for_byte(path: Path, fmt: str) -> None:
    data = path.read_bytes()
    assert roundtrip(data, fmt) == data


@pytest.mark.parametrize("fmt", FORMATS)
def test_special_floats_everywhere(fmt: str) -> None:
    specials = f32(0x80000000, 0x7FC00001, 0xFFC00000, 0x7F800001, 0x7F800000, 0xFF800000,
                   0x00000001, 0x7F7FFFFF, 0x3DCCCCCD, 0x33D6BF95, 0xCB189680, 0x00800000)
    transforms = np.resize(specials, (2, 3, 4, 3)).astype(np.float32)
    anim = make_animation(2, 3, transforms=transforms, times=f32(0x7FC00000, 0x80000000),
                          displacement=f32(0x80000000, 0xFFC00123, 0x7F800000),
                          properties=(Property(float(f32(0x80000000)[0]), "a", "b"),))
    data = rtmschema.dumps(anim)
    assert roundtrip(data, fmt) == data
    back = from_text(to_text(anim, fmt))
    assert back.transforms.tobytes() == anim.transforms.tobytes()
    assert back.times.view(np.uint32).tolist() == [0x7FC00000, 0x80000000]


def test_nan_phase_keeps_its_payload() -> None:
    block = RtmFile.build(dict(Mdat=None, Vertex=dict(x=0, y=0, z=0), nFrames=0, nBones=0,
                               BoneNames=[], Frames=[]))  # fmt: skip
    mdat = (b"RTM_MDAT" + (0).to_bytes(4, "little") + (1).to_bytes(4, "little")
            + (0x7F800001).to_bytes(4, "little") + b"\x01a\x00")  # a signalling NaN phase
    data = mdat + block
    for fmt in FORMATS:
        assert roundtrip(data, fmt) == data
    assert "phase: nan:0x7f800001" in to_text(rtmschema.loads(data))


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize(("reserved", "props"), [(0, 0), (7, 0), (0xFFFFFFFF, 2)])
def test_mdat_block_reserved_word_and_empty_block(fmt: str, reserved: int, props: int) -> None:
    properties = [dict(Phase=i / 2, Name="StepSound", Value="") for i in range(props)]
    data = plain_file(mdat=dict(Reserved=reserved, nProperties=props, Properties=properties))
    assert roundtrip(data, fmt) == data
    text = to_text(rtmschema.loads(data), fmt)
    doc = yaml.safe_load(text)
    assert doc["mdat"]["reserved"] == reserved
    assert len(doc["mdat"]["properties"]) == props


@pytest.mark.parametrize("fmt", FORMATS)
def test_no_mdat_block_no_mdat_key(fmt: str) -> None:
    data = plain_file()
    assert "mdat" not in yaml.safe_load(to_text(rtmschema.loads(data), fmt))
    assert roundtrip(data, fmt) == data


@pytest.mark.parametrize("fmt", FORMATS)
def test_raw_names_only_where_not_zero_padding(fmt: str) -> None:
    names = (b"Pelvis", b"Spine\0\0ttPack\0\x01", b"A" * 32, b"")
    frame_names = [names, (b"Pelvis", b"Other\0junk", b"A" * 32, b"\0\0\x07")]
    data = plain_file(names=names, frame_names=frame_names)
    assert roundtrip(data, fmt) == data
    doc = yaml.safe_load(to_text(rtmschema.loads(data), fmt))
    assert doc["bones"] == ["Pelvis", "Spine", "A" * 32, ""]
    raw = {int(k): v for k, v in doc["raw_names"].items()}
    assert raw == {1: b"Spine\0\0ttPack\0\x01".hex()}
    assert doc["frames"][0]["raw_names"] == doc["raw_names"]  # frame 0 copies the header's fields
    frame1 = {int(k): v for k, v in doc["frames"][1]["raw_names"].items()}
    # frame fields are compared with the header's *name*, zero-padded
    assert frame1 == {1: b"Other\0junk".hex(), 3: "000007"}


@pytest.mark.parametrize("fmt", FORMATS)
def test_awkward_names_and_values(fmt: str) -> None:
    bones = ("yes", "null", "1e3", "with space", "caf\xe9", "#x", "a: b", "\x7f\x85", "- x", "007", "")
    props = (Property(0.0, "on", ""), Property(1.0, "x\"y\\z", "\xff" * 255), Property(0.5, "", "~"))
    anim = make_animation(2, len(bones), bones=bones, properties=props)
    back = from_text(to_text(anim, fmt))
    assert back.bones == bones
    assert back.properties == props
    assert rtmschema.dumps(back) == rtmschema.dumps(anim)
    assert yaml.safe_load(to_text(anim, fmt))["bones"] == list(bones)
    if fmt == "yaml":  # quoted where a YAML 1.2 reader would see a number, a bool, a comment
        assert all(f'\n- {quoted}\n' in to_text(anim) for quoted in ('"1e3"', '"yes"', '"#x"', '"007"'))


@pytest.mark.parametrize("fmt", FORMATS)
def test_empty_animation(fmt: str) -> None:
    anim = Animation((), np.zeros(0, np.float32), np.zeros((0, 0, 4, 3), np.float32))
    assert rtmschema.dumps(from_text(to_text(anim, fmt))) == rtmschema.dumps(anim)
    bones_only = make_animation(0, 2)
    assert from_text(to_text(bones_only, fmt)).bones == ("Bone0", "Bone1")
    frames_only = make_animation(3, 0)
    assert from_text(to_text(frames_only, fmt)).times.tobytes() == frames_only.times.tobytes()


def test_binarised_source_keeps_format_and_version() -> None:
    anim = make_animation(2, 2, format="BMTR", version=5)
    text = to_text(anim)
    assert "format: BMTR\nversion: 5\n" in text
    back = from_text(text)
    assert (back.format, back.version) == ("BMTR", 5)
    assert back == anim


def test_floats_are_yaml_floats_for_other_readers() -> None:
    anim = make_animation(2, 1, times=np.array([1e-5, 0.5], np.float32))
    doc = yaml.safe_load(to_text(anim))
    assert doc["frames"][0]["time"] == pytest.approx(1e-5)
    assert json.loads(to_text(anim, "json"))["frames"][1]["time"] == 0.5


# --- hand edits -----------------------------------------------------------------------

def test_hand_edit_of_a_time_and_a_value_yaml() -> None:
    anim = make_animation(3, 2, transforms=np.zeros((3, 2, 4, 3), np.float32))
    text = to_text(anim)
    assert "- time: 0.5\n" in text
    text = text.replace("- time: 0.5\n", "- time: 0.25\n")
    rows = text.split("  - 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0  # Bone1\n")
    assert len(rows) == 4  # one per frame
    text = (rows[0] + "  - 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 1.5 -2 3e2  # Bone1\n"
            + "  - 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0  # Bone1\n".join(rows[1:]))
    back = rtmschema.loads(rtmschema.dumps(from_text(text)))
    assert back.times.tolist() == [0.0, 0.25, 1.0]
    assert back.transforms[0, 1, 3].tolist() == [1.5, -2.0, 300.0]
    assert not back.transforms[1:].any()


def test_hand_edit_json(tmp_path: Path) -> None:
    source = tmp_path / "a.rtm"
    rtmschema.dump(make_animation(2, 1, transforms=np.ones((2, 1, 4, 3), np.float32)), source)
    assert main(["dump", str(source), "-o", str(tmp_path / "a.json")]) == 0
    doc = json.loads((tmp_path / "a.json").read_text())
    doc["frames"][1]["time"] = 0.75
    doc["frames"][0]["transforms"][0] = " ".join(["2.5"] * 12)
    doc["displacement"] = "0 0 -1.62"
    (tmp_path / "b.json").write_text(json.dumps(doc))
    assert main(["build", str(tmp_path / "b.json"), "-o", str(tmp_path / "b.rtm")]) == 0
    back = rtmschema.load(tmp_path / "b.rtm")
    assert back.times.tolist() == [0.0, 0.75]
    assert (back.transforms[0, 0] == 2.5).all() and (back.transforms[1] == 1).all()
    assert back.displacement.tolist() == [0.0, 0.0, pytest.approx(-1.62)]


def test_renaming_a_bone_keeps_its_junk_only_if_it_still_spells_the_name() -> None:
    data = plain_file(names=(b"Pelvis", b"Spine\0junk"))
    text = to_text(rtmschema.loads(data))
    with pytest.raises(TextError, match=r"raw_names\[1\]: spells 'Spine', bones\[1\] is 'Spine2'"):
        from_text(text.replace("- Spine\n", "- Spine2\n"))
    # drop the raw field as well: the new name is written zero-padded
    edited = "\n".join(line for line in text.replace("- Spine\n", "- Spine2\n").splitlines()
                       if not line.startswith(("raw_names:", "  1: ")))
    back = from_text(edited)
    assert back.bones == ("Pelvis", "Spine2")
    assert rtmschema.loads(rtmschema.dumps(back)).preserved.names[1].tobytes() == b"Spine2".ljust(32, b"\0")


# --- faults: line and key --------------------------------------------------------------

SMALL = to_text(make_animation(2, 2, properties=(Property(0.5, "StepSound", ""),)))


def line_of(text: str, needle: str) -> int:
    return text[:text.index(needle)].count("\n") + 1


def edited(old: str, new: str, text: str = SMALL) -> str:
    assert old in text
    return text.replace(old, new, 1)


@pytest.mark.parametrize(
    ("old", "new", "key", "message"),
    [
        ("- time: 0.0\n", "- time: zero\n", "frames[0].time", "expected a float32 value"),
        ("- time: 1.0\n", "- time: nan:0x3f800000\n", "frames[1].time", "not a NaN bit pattern"),
        ("- time: 1.0\n", "- time: [1]\n", "frames[1].time", "expected a float32 value, got a list"),
        ("- time: 1.0\n", "- tme: 1.0\n", "frames[1].tme", "unknown key (known: time, raw_names, transforms)"),
        ("format: RTM_0101\n", "format: RTM_0102\n", "format", "must be one of RTM_0101, BMTR"),
        ("rtm_text: 1\n", "rtm_text: 2\n", "rtm_text", "must be 1"),
        ("rtm_text: 1\n", "rtm_text: '1'\n", "rtm_text", "expected a decimal integer"),
        ("n_frames: 2\n", "n_frames: 3\n", "n_frames", "says 3, the text has 2 frames"),
        ("n_bones: 2\n", "n_bones: -1\n", "n_bones", "-1 is outside 0..4294967295"),
        ("format: RTM_0101\n", "format: RTM_0101\nversion: 5\n", "version", "only with format BMTR"),
        ("format: RTM_0101\n", "format: BMTR\nversion: 9\n", "version", "must be one of 3, 4, 5, got 9"),
        ("displacement: 0.0 0.0 0.0\n", "displacement: 0.0 0.0\n", "displacement",
         "expected 3 values separated by spaces, got 2"),
        ("- Bone1\n", "- yes\n", "bones[1]", "'yes' reads as a bool in YAML: quote it"),
        ("- Bone1\n", f"- {'B' * 33}\n", "bones[1]", "is 33 bytes, at most 32 fit"),
        ("- Bone1\n", '- "\\u0100"\n', "bones[1]", "is not latin-1"),
        ("- Bone1\n", '- "a\\0b"\n', "bones[1]", "does not match"),
        ("    name: StepSound\n", "    name: [x]\n", "mdat.properties[0].name", "expected a string"),
        ("    value: \"\"\n", "", "mdat.properties[0]", "missing key: value"),
        ("  reserved: 0\n", "  reserved: 0\n  reserved: 1\n", "mdat.reserved", "the key appears twice"),
        ("bones:\n", "raw_names:\n  2: 41\nbones:\n", "raw_names[2]", "bone index 2, there are 2 bones"),
        ("bones:\n", "raw_names:\n  x: 41\nbones:\n", "raw_names.x", "expected a decimal integer"),
        ("bones:\n", "raw_names:\n  1: 4\nbones:\n", "raw_names[1]", "expected hex digits"),
        ("bones:\n", f"raw_names:\n  1: {'41' * 33}\nbones:\n", "raw_names[1]", "is 33 bytes, at most 32"),
    ],
)  # fmt: skip
def test_faults_name_line_and_key(old: str, new: str, key: str, message: str) -> None:
    text = edited(old, new)
    with pytest.raises(TextError) as info:
        from_text(text)
    err = info.value
    assert err.key == key
    assert message in err.reason
    # the line of the faulty key or value: the edit's last new line (a missing key: its mapping)
    added = [line for line in new.splitlines() if line not in old.splitlines()]
    assert err.line == (line_of(text, added[-1]) if added else line_of(text, "  - phase: 0.5"))
    assert str(err).startswith(f"line {err.line}, {key}: ")


def test_row_faults_point_at_the_row() -> None:
    rows = [line for line in SMALL.splitlines() if line.endswith("# Bone1")]
    short = " ".join(rows[1].split()[1:-3])  # frame 1, bone 1: 11 values
    text = SMALL.replace(rows[1], f"  - {short}  # Bone1")
    with pytest.raises(TextError, match="expected 12 values separated by spaces, got 11") as info:
        from_text(text)
    assert (info.value.key, info.value.line) == ("frames[1].transforms[1]", line_of(text, short))
    bad = SMALL.replace(rows[0], rows[0].replace("  - ", "  - x", 1))
    with pytest.raises(TextError, match=r"frames\[0\]\.transforms\[1\]: value 1 is not a float32 value: 'x"):
        from_text(bad)


def test_missing_row_names_the_frame() -> None:
    text = SMALL.replace([line for line in SMALL.splitlines() if "# Bone1" in line][0] + "\n", "", 1)
    with pytest.raises(TextError, match=r"frames\[0\]\.transforms: has 1 rows, there are 2 bones") as info:
        from_text(text)
    assert info.value.line == line_of(text, "  transforms:")


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [("bones: [a\nframes: []\n", 2, "not YAML"), ("", 1, "holds no document"),
     ("- 1\n- 2\n", 1, "expected a mapping, got a list"), ("a: 1\n---\nb: 2\n", 2, "not YAML")],
)  # fmt: skip
def test_documents_that_are_not_the_form(text: str, line: int, message: str) -> None:
    with pytest.raises(TextError, match=message) as info:
        from_text(text)
    assert info.value.line == line


def test_missing_top_level_keys() -> None:
    with pytest.raises(TextError, match=r"line 1, \(document\): missing keys: format, displacement, bones, frames"):
        from_text("rtm_text: 1\n")


def test_strict_json() -> None:
    text = to_text(make_animation(1, 1), "json")
    assert from_text(text, "json") == from_text(text)
    with pytest.raises(TextError, match=r"line 1: not JSON") as info:
        from_text("rtm_text: 1\n", "json")
    assert info.value.key is None
    with pytest.raises(ValueError, match="fmt must be"):
        from_text(text, "toml")
    with pytest.raises(ValueError, match="fmt must be"):
        to_text(make_animation(1, 1), "xml")


# --- command line ------------------------------------------------------------------------

@needs_corpus
@plain_params()
def test_cli_dump_build_every_corpus_file(path: Path, tmp_path: Path) -> None:
    for ext in (".yaml", ".json"):
        text, out = tmp_path / f"a{ext}", tmp_path / f"a{ext}.rtm"
        assert main(["dump", str(path), "-o", str(text)]) == 0
        assert text.read_text(encoding="utf-8").startswith("{" if ext == ".json" else "#")
        assert main(["build", str(text), "-o", str(out)]) == 0
        assert out.read_bytes() == path.read_bytes()


def test_cli_dump_stdout_and_format(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    source = tmp_path / "a.rtm"
    anim = make_animation(2, 2)
    rtmschema.dump(anim, source)
    assert main(["dump", str(source)]) == 0
    assert capsys.readouterr().out == to_text(rtmschema.load(source))
    assert main(["dump", str(source), "--format", "json"]) == 0
    assert capsys.readouterr().out == to_text(rtmschema.load(source), "json")
    assert main(["dump", str(source), "-o", str(tmp_path / "x.txt"), "--format", "json"]) == 0
    assert (tmp_path / "x.txt").read_text().startswith("{")


def test_cli_build_fault_is_one_line_and_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = tmp_path / "bad.yaml"
    text.write_text(edited("- time: 1.0\n", "- time: soon\n"), encoding="utf-8")
    out = tmp_path / "out.rtm"
    assert main(["build", str(text), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    line = line_of(text.read_text(), "- time: soon")
    assert err == f"rtmschema: error: line {line}, frames[1].time: expected a float32 value (a decimal, " \
                  ".inf, -.inf or nan:0xHHHHHHHH), got 'soon'\n"
    assert not out.exists()


def test_text_versions_are_the_writers() -> None:
    """The text schema states the BMTR versions the writer can write: a text that
    passes its schema never reaches the writer with another."""
    from rtmschema.text.reader import schema

    assert tuple(schema()["properties"]["version"]["enum"]) == grammar.BMTR_VERSIONS


def test_cli_build_of_an_unwritable_version_is_one_line(tmp_path: Path) -> None:
    text = tmp_path / "v9.yaml"
    text.write_text(edited("format: RTM_0101\n", "format: BMTR\nversion: 9\n"), encoding="utf-8")
    out = tmp_path / "out.rtm"
    run = subprocess.run([sys.executable, "-m", "rtmschema", "build", str(text), "-o", str(out)],
                         capture_output=True, text=True, env=tree_env(), timeout=60)
    line = line_of(text.read_text(), "version: 9")
    assert (run.returncode, run.stdout) == (2, "")
    assert run.stderr == f"rtmschema: error: line {line}, version: must be one of 3, 4, 5, got 9\n"
    assert not out.exists()


def test_cli_build_rejects_bytes_that_are_not_utf8(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = tmp_path / "bad.yaml"
    text.write_bytes(SMALL.encode() .replace(b"- Bone1", b"- Bone\xff", 1))
    assert main(["build", str(text), "-o", str(tmp_path / "o.rtm")]) == 2
    assert f"line {line_of(SMALL, '- Bone1')}: not UTF-8: byte 0xFF" in capsys.readouterr().err


def test_cli_build_reads_stdin(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import io
    import sys

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(SMALL.encode())))
    assert main(["build", "-", "-o", str(tmp_path / "o.rtm")]) == 0
    assert rtmschema.load(tmp_path / "o.rtm") == from_text(SMALL)


# --- speed -----------------------------------------------------------------------------

#: Bounds in conftest.reference_time units, about 3x what was measured on a busy
#: machine (dump, build: yaml 10,400 and 12,200; json 9,300 and 13,000 units), so
#: that a 10x slowdown fails.
DUMP_UNITS = {"yaml": 30_000, "json": 30_000}
BUILD_UNITS = {"yaml": 40_000, "json": 40_000}


def test_ten_megabytes_in_seconds() -> None:
    """65 bones x 2000 frames (10.4 MB), junk after every frame name's NUL (the worst case)."""
    rng = np.random.default_rng(3)
    anim = rtmschema.loads(rtmschema.dumps(make_animation(2000, 65, seed=3)))
    records = anim.preserved.frames.copy()
    records["Components"]["BoneName"][:, :, 20:] = rng.integers(1, 256, (2000, 65, 12), dtype=np.uint8)
    anim = Animation(anim.bones, anim.times, anim.transforms,
                     preserved=Preserved(anim.preserved.names, records))
    data = rtmschema.dumps(anim)
    assert len(data) > 10_000_000
    loaded = rtmschema.loads(data)
    for fmt in FORMATS:
        start = time.perf_counter()
        text = to_text(loaded, fmt)
        dumped = time.perf_counter()
        back = rtmschema.dumps(from_text(text, fmt))
        built = time.perf_counter()
        unit = reference_time()  # measured beside, so that a busy machine slows both sides
        assert back == data
        dump, build = (dumped - start) / unit, (built - dumped) / unit
        print(f"{fmt}: dump {dumped - start:.2f} s ({dump:.0f} units), build {built - dumped:.2f} s "
              f"({build:.0f} units), {len(text) / 1e6:.1f} MB")
        assert dump < DUMP_UNITS[fmt] and build < BUILD_UNITS[fmt]
