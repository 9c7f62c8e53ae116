"""The schema-driven fuzz generator: every file's outcome is what its manifest says."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import rtmschema
from rtmschema import Severity, Skeleton, check
from rtmschema.cli import main
from rtmschema.bmtr.reader import read_bmtr
from rtmschema.fuzz.draw_bmtr import skeleton_bones
from rtmschema.fuzz.variants_bmtr import REFUSED
from rtmschema.fuzz.variants_bmtr import rule_file as bmtr_rule_file
from rtmschema.schema.examples import build_example
from rtmschema.fuzz import DEFAULT_COUNT, generate
from rtmschema.fuzz.generator import SCHEDULE, damage_names, file_name, is_bmtr
from rtmschema.fuzz.manifest import Entry, Manifest
from rtmschema.schema import file_rule_specs, rule_specs

ROOT = Path(__file__).resolve().parent.parent

COUNT = 300  # every rule and damage several times over
# the faults that make a file undecodable: plain files' and BMTR files'
DECODE_CODES = {"RTM001", "RTM002", "RTM003", *REFUSED}


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fuzz")
    return folder, generate(folder, count=COUNT, seed=1)


def _is_bmtr(entry: Entry) -> bool:
    if entry.kind == "rule":
        return is_bmtr(rule_specs()[entry.file.split("-")[-1].removesuffix(".rtm")])
    return "bmtr" in entry.file


def _check(folder, entry: Entry):
    skeleton = None
    if entry.skeleton is not None:
        skeleton = Skeleton("manifest", [(b, p or None) for b, p in entry.skeleton])
    return check(folder / entry.file, skeleton=skeleton)


def test_every_file_gives_what_the_manifest_says(generated):
    folder, manifest = generated
    wrong = []
    for entry in manifest.entries:
        diags = _check(folder, entry)
        found = {(d.code, d.path) for d in diags}
        expect = entry.expect
        planted = {(f.code, f.path) for f in expect.findings}
        faults = [(d.code, d.offset, d.path) for d in diags if d.code in DECODE_CODES]
        if expect.fault is None:
            problems = [faults, planted - found]
        else:
            fault = expect.fault
            problems = [faults != [(fault.code, fault.offset, fault.path)], planted - found]
            planted.add((fault.code, fault.path))
        # the planted codes exactly where planted, no more often
        codes = {code for code, _ in planted}
        problems.append({(d.code, d.path) for d in diags if d.code in codes} - planted)
        if not expect.others:
            problems.append({(d.code, d.path) for d in diags
                             if d.severity >= Severity.WARNING} - planted)
        if any(problems):
            wrong.append((entry.file, entry.description, problems))
    assert wrong == []


def test_readers_accept_exactly_the_decodable_files(generated):
    folder, manifest = generated
    for entry in manifest.entries:
        data = (folder / entry.file).read_bytes()
        fault = entry.expect.fault
        if fault is None:
            assert rtmschema.loads(data).format == ("BMTR" if _is_bmtr(entry) else "RTM_0101")
        else:
            with pytest.raises(rtmschema.DecodeError) as caught:
                rtmschema.loads(data)
            assert (caught.value.offset, caught.value.path) == (fault.offset, fault.path), entry


def test_every_kind_rule_and_damage_is_made(generated):
    _, manifest = generated
    kinds = [e.kind for e in manifest.entries]
    assert kinds == [SCHEDULE[i % len(SCHEDULE)] for i in range(COUNT)]
    rule_codes = {e.file.split("-")[-1].removesuffix(".rtm") for e in manifest.entries if e.kind == "rule"}
    assert rule_codes == set(file_rule_specs())  # every rule of both file schemas, RTM6xx too
    damages = {e.file.split("-damage-")[1].removesuffix(".rtm") for e in manifest.entries
               if e.kind == "damage"}
    assert damages == set(damage_names())
    # each rule's file breaks it: the rule's own code is among the expected outcomes
    for e in manifest.entries:
        if e.kind == "rule":
            code = e.file.split("-")[-1].removesuffix(".rtm")
            fault = [e.expect.fault.code] if e.expect.fault else []
            assert code in [f.code for f in e.expect.findings] + fault


def test_valid_files_cover_the_domains(generated):
    folder, manifest = generated
    anims = [rtmschema.load(folder / e.file) for e in manifest.entries
             if e.kind == "valid" and not _is_bmtr(e)]
    bones = [a.n_bones for a in anims]
    frames = [a.n_frames for a in anims]
    names = [len(b) for a in anims for b in a.bones]
    assert min(bones) == 1 and max(bones) == 256 and max(frames) > 1000
    assert min(names) == 1 and max(names) == 31
    assert any(a.properties for a in anims) and not all(a.properties for a in anims)
    values = np.concatenate([a.transforms.reshape(-1) for a in anims])
    assert (np.signbit(values) & (values == 0)).any()  # -0.0
    assert ((values != 0) & (np.abs(values) < np.finfo(np.float32).tiny)).any()  # subnormals
    assert (np.abs(values) > 1e38).any()  # huge translations


def test_bmtr_valid_files_cover_the_domains(generated):
    folder, manifest = generated
    read = [read_bmtr((folder / e.file).read_bytes()) for e in manifest.entries
            if e.kind == "valid" and _is_bmtr(e)]
    assert all(error is None for _, error in read) and len(read) >= 10
    files = [b for b, _ in read]
    assert {b.version for b in files} == {3, 4, 5}
    spans = [s.compressed for b in files for s in b.frame_spans]
    assert any(spans) and not all(spans)  # LZO1X and raw
    assert any(b.keystones for b in files)
    skeleton = set(skeleton_bones())
    assert all(set(b.bones) <= skeleton for b in files)
    assert max(len(b.bones) for b in files) == len(skeleton) and min(len(b.bones) for b in files) <= 3
    lengths = np.concatenate([np.linalg.norm(b.quaternions, axis=-1).ravel() for b in files])
    assert np.abs(lengths - 1).max() < 1e-3  # unit quaternions, as stored in 16 bits


def test_bmtr_rule_files_vary():
    made = {code: [bmtr_rule_file(rule_specs()[code], np.random.default_rng([7, i])) for i in range(30)]
            for code in ("RTM602", "RTM604", "RTM607")}
    for code, files in made.items():
        assert len({repr(f.expect.to_json()) for f in files}) > 5, code
        if code != "RTM607":  # whose version may be the planted fault
            assert {f.data[4] for f in files} == {3, 4, 5}
    corruptions = {f.expect.fault.path.rsplit(".", 1)[-1] for f in made["RTM607"]}
    assert corruptions == {"Version", "compressed", "data"}  # version, flag, LZO1X stream
    for f in made["RTM607"]:  # the planted corruption is what the reader reports
        with pytest.raises(rtmschema.DecodeError) as caught:
            rtmschema.loads(f.data)
        assert (caught.value.offset, caught.value.path) == (f.expect.fault.offset, f.expect.fault.path)


def test_every_rule_has_a_file_at_the_default_count(tmp_path):
    manifest = generate(tmp_path, count=DEFAULT_COUNT, seed=0)
    planted = {f.code for e in manifest.entries for f in e.expect.findings}
    planted |= {e.expect.fault.code for e in manifest.entries if e.expect.fault}
    planted |= {e.file.split("-")[-1].removesuffix(".rtm") for e in manifest.entries
                if e.kind == "rule"}
    assert set(file_rule_specs()) <= planted


def test_damage_descriptions_name_the_field(generated):
    _, manifest = generated
    for e in manifest.entries:
        if e.kind == "damage" and e.file.endswith("truncate-boundary.rtm"):
            assert e.expect.fault.path in e.description and e.expect.others is False


def test_same_seed_same_files_and_a_larger_count_extends(tmp_path):
    a, b, c = (generate(tmp_path / name, count=n, seed=s)
               for name, n, s in (("a", 30, 5), ("b", 40, 5), ("c", 30, 6)))
    for entry in a.entries:
        assert (tmp_path / "a" / entry.file).read_bytes() == (tmp_path / "b" / entry.file).read_bytes()
    assert b.entries[:30] == a.entries
    assert (tmp_path / "a" / "manifest.json").read_bytes() != (tmp_path / "c" / "manifest.json").read_bytes()
    assert Manifest.load(tmp_path / "a" / "manifest.json") == a


def test_a_negative_count_is_refused_before_anything_is_written(tmp_path):
    """It made the folder and an empty run in it, where the CLI refuses --count -1."""
    assert generate(tmp_path / "none", count=0).entries == ()
    with pytest.raises(ValueError, match="count must be at least 0, not -1"):
        generate(tmp_path / "neg", count=-1)
    assert not (tmp_path / "neg").exists()


def test_manifest_json_is_plain(generated):
    folder, manifest = generated
    doc = json.loads((folder / "manifest.json").read_text())
    assert (doc["format"], doc["version"], doc["seed"], doc["count"]) == ("rtmschema-fuzz-manifest", 1, 1, COUNT)
    assert doc["rules"]["RTM101"] == {"slug": "time-order", "severity": "error"}
    shapes = {json.dumps(sorted(f["expect"]) if isinstance(f["expect"], dict) else f["expect"])
              for f in doc["files"]}
    assert shapes == {'"valid"', '["codes"]', '["also", "others", "undecodable"]'}
    for f in doc["files"]:
        assert set(f) <= {"file", "kind", "expect", "description", "skeleton"}
        assert (folder / f["file"]).is_file()


def test_cli_writes_the_folder_and_manifest(tmp_path, capsys):
    assert main(["fuzz", "-o", str(tmp_path / "out"), "--count", "12", "--seed", "3"]) == 0
    doc = json.loads((tmp_path / "out" / "manifest.json").read_text())
    assert len(doc["files"]) == 12 and doc["seed"] == 3
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(
        [f["file"] for f in doc["files"]] + ["manifest.json"])
    assert "12 files" in capsys.readouterr().out


def _fuzz_cli(out: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", "fuzz", "-o", str(out), *args],
                          env=env, capture_output=True, text=True, timeout=120)


def _running(out: Path, count: int, seed: int, until: str) -> subprocess.Popen[bytes]:
    """A ``fuzz`` run under way, once it has written ``until`` (killed if the wait fails)."""
    run = subprocess.Popen([sys.executable, "-m", "rtmschema", "fuzz", "-o", str(out),
                            "--count", str(count), "--seed", str(seed)],
                           env={**os.environ, "PYTHONPATH": str(ROOT)},
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while not (out / until).exists():
            assert run.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)
    except BaseException:
        run.kill()
        run.wait()
        raise
    return run


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def test_a_second_run_replaces_only_what_the_first_wrote(tmp_path):
    out = tmp_path / "out"
    generate(out, count=12, seed=3)
    (out / "notes.txt").write_text("mine\n")
    (out / "walk.rtm").write_bytes(b"mine")
    first = _snapshot(out)
    again = generate(out, count=7, seed=4)  # fewer files: the first run's others go
    files = _snapshot(out)
    assert sorted(files) == sorted([e.file for e in again.entries]
                                   + ["manifest.json", "notes.txt", "walk.rtm"])
    assert files["notes.txt"] == b"mine\n" and files["walk.rtm"] == b"mine"
    assert any(files[e.file] != first.get(e.file) for e in again.entries)  # another seed
    assert json.loads(files["manifest.json"])["seed"] == 4


@pytest.mark.parametrize("mine", ["0003-valid.rtm", "0001-rule-RTM001.rtm", "manifest.json"])
def test_a_folder_another_hand_wrote_is_refused_before_anything_is_written(tmp_path, mine):
    out = tmp_path / "out"
    out.mkdir()
    (out / mine).write_bytes(b"a user's own file")
    (out / "notes.txt").write_text("mine\n")
    before = _snapshot(out)
    proc = _fuzz_cli(out, "--count", "5")
    assert proc.returncode == 2, proc
    why = ("not an rtmschema fuzz manifest" if mine == "manifest.json"
           else "no manifest.json here says an earlier `rtmschema fuzz` run wrote it")
    assert proc.stderr == f"rtmschema: error: {out / mine}: not written over: {why}; " \
                          "choose a new or empty folder\n"
    assert _snapshot(out) == before and proc.stdout == ""


def test_a_link_named_as_a_generated_file_is_not_written_through(tmp_path):
    out = tmp_path / "out"
    generate(out, count=3, seed=1)
    target = tmp_path / "elsewhere.rtm"
    target.write_bytes(b"kept")
    (out / "0001-rule-RTM001.rtm").unlink()
    (out / "0001-rule-RTM001.rtm").symlink_to(target)
    proc = _fuzz_cli(out, "--count", "3")
    assert proc.returncode == 2
    assert "0001-rule-RTM001.rtm: not written over: not a regular file" in proc.stderr
    assert target.read_bytes() == b"kept" and (out / "0001-rule-RTM001.rtm").is_symlink()


def test_a_hard_link_elsewhere_keeps_its_bytes(tmp_path):
    out = tmp_path / "out"
    generate(out, count=3, seed=1)
    (tmp_path / "keep").mkdir()
    for name, kept in (("0000-valid.rtm", "a.rtm"), ("manifest.json", "m.json")):
        os.link(out / name, tmp_path / "keep" / kept)
    before = _snapshot(tmp_path / "keep")
    generate(out, count=3, seed=7)  # other bytes under the same names
    assert _snapshot(tmp_path / "keep") == before
    assert (out / "0000-valid.rtm").read_bytes() != before["a.rtm"]


def test_a_link_made_after_the_look_is_replaced_not_written_through(tmp_path, monkeypatch):
    from rtmschema.fuzz import generator
    out = tmp_path / "out"
    generate(out, count=3, seed=1)
    victim = tmp_path / "victim.txt"
    victim.write_bytes(b"precious")
    looked = generator._earlier_run

    def then_link(folder: Path) -> set[str]:
        ours = looked(folder)
        (folder / "0001-rule-RTM001.rtm").unlink()
        (folder / "0001-rule-RTM001.rtm").symlink_to(victim)
        return ours

    monkeypatch.setattr(generator, "_earlier_run", then_link)
    generate(out, count=3, seed=2)
    assert victim.read_bytes() == b"precious"
    assert not (out / "0001-rule-RTM001.rtm").is_symlink()


ENTRY = {"file": "0000-valid.rtm", "kind": "valid", "expect": "valid", "description": ""}


@pytest.mark.parametrize("manifest", [
    {"files": [{**ENTRY, "file": 5}]},
    {"files": [{**ENTRY, "kind": "other"}]},
    {"files": [{**ENTRY, "description": None}]},
    {"files": [{**ENTRY, "file": "0000-valid\u0000.rtm"}]},
    {"files": [{**ENTRY, "file": "\ud800.rtm"}]},
    {"files": [{**ENTRY, "file": "../escape.rtm"}]},
    {"files": [{**ENTRY, "file": "sub/0000-valid.rtm"}]},
    {"files": [{**ENTRY, "skeleton": [[1, 2]]}]},
    {"version": True},
    {"seed": "0"},
    {"seed": -5},
    {"pending": "0000-valid.rtm"},
    {"pending": [5]},
    {"pending": ["../escape.rtm"]},
    "deep",
], ids=["file-not-text", "kind", "description", "nul", "surrogate", "parent", "folder",
        "skeleton", "version-true", "seed-text", "seed-negative", "pending-text",
        "pending-number", "pending-parent", "deep"])
def test_a_crafted_manifest_is_refused_before_anything_is_written(tmp_path, manifest):
    out = tmp_path / "out"
    out.mkdir()
    if manifest == "deep":
        text = '{"format": "rtmschema-fuzz-manifest", "version": 1, "seed": 0, "files": ' \
               + "[" * 200_000 + "]" * 200_000 + "}"
    else:
        doc = {"format": "rtmschema-fuzz-manifest", "version": 1, "seed": 0, "files": [ENTRY]}
        text = json.dumps({**doc, **manifest})
    (out / "manifest.json").write_text(text)
    proc = _fuzz_cli(out, "--count", "3")
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr == f"rtmschema: error: {out / 'manifest.json'}: not written over: not an " \
                          "rtmschema fuzz manifest; choose a new or empty folder\n"
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json"]


def test_a_run_cut_short_lists_nothing_and_the_next_run_clears_it(tmp_path, monkeypatch):
    from rtmschema.fuzz import generator
    out = tmp_path / "out"
    generate(out, count=4, seed=1)
    made = generator._entry

    def cut(i: int, seed: int):
        if i == 6:
            raise KeyboardInterrupt
        return made(i, seed)

    monkeypatch.setattr(generator, "_entry", cut)
    with pytest.raises(KeyboardInterrupt):
        generate(out, count=9, seed=2)
    doc = json.loads((out / "manifest.json").read_text())
    assert doc["files"] == []  # no stale entries
    assert doc["pending"] == [file_name(i) for i in range(9)]  # the first run's among them
    assert len(list(out.glob("*.rtm"))) == 6
    monkeypatch.setattr(generator, "_entry", made)
    again = generate(out, count=2, seed=3)
    assert sorted(p.name for p in out.iterdir()) == sorted([e.file for e in again.entries]
                                                           + ["manifest.json"])


@pytest.mark.parametrize("mine", ["0099-valid.rtm", "0001-RULE-RTM001.rtm"])
def test_a_users_file_among_a_runs_is_refused_not_removed(tmp_path, mine):
    out = tmp_path / "f2"
    assert _fuzz_cli(out, "--count", "5", "--seed", "1").returncode == 0
    (out / mine).write_bytes(b"mine\n")  # named as a generated file, which no run wrote
    before = _snapshot(out)
    proc = _fuzz_cli(out, "--count", "5", "--seed", "1")
    assert (proc.returncode, proc.stdout) == (2, "")
    assert proc.stderr == f"rtmschema: error: {out / mine}: not written over: the manifest.json " \
                          "here does not list it as an earlier `rtmschema fuzz` run's; move it " \
                          "away or choose a new or empty folder\n"
    assert _snapshot(out) == before and before[mine] == b"mine\n"


def test_a_killed_run_is_cleared_by_the_next_and_nothing_else_is_touched(tmp_path):
    out = tmp_path / "out"
    generate(out, count=12, seed=3)
    mine = {"notes.txt": b"mine\n", "walk.rtm": b"mine", "0020-valid.rtm.bak": b"mine"}
    for name, data in mine.items():
        (out / name).write_bytes(data)
    run = _running(out, 2000, 4, until=file_name(21))
    run.send_signal(signal.SIGKILL)
    run.wait()
    assert run.returncode == -signal.SIGKILL  # cut short, not finished
    doc = json.loads((out / "manifest.json").read_text())
    assert doc["files"] == [] and doc["pending"] == [file_name(i) for i in range(2000)]
    left = {p.name for p in out.glob("[0-9]*.rtm")}
    assert {file_name(i) for i in range(22)} <= left <= set(doc["pending"])
    proc = _fuzz_cli(out, "--count", "3", "--seed", "5")
    assert proc.returncode == 0, proc.stderr
    files = _snapshot(out)
    assert sorted(files) == sorted([file_name(i) for i in range(3)] + ["manifest.json", *mine])
    assert {name: files[name] for name in mine} == mine


def test_a_failed_write_leaves_a_run_the_next_clears_the_earlier_runs_files_too(tmp_path,
                                                                                monkeypatch):
    from rtmschema.fuzz import generator
    out = tmp_path / "out"
    generate(out, count=12, seed=3)
    (out / "notes.txt").write_bytes(b"mine")
    put, calls = generator._put, []

    def full(path: Path, data: bytes, *, replace: bool) -> None:
        calls.append(path.name)
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        put(path, data, replace=replace)

    monkeypatch.setattr(generator, "_put", full)
    with pytest.raises(OSError, match="No space left"):
        generate(out, count=5, seed=4)  # fewer files: the first run's 0005..0011 not yet removed
    doc = json.loads((out / "manifest.json").read_text())
    assert doc["files"] == [] and doc["pending"] == [file_name(i) for i in range(12)]
    assert len(list(out.glob("*.rtm"))) == 12
    monkeypatch.setattr(generator, "_put", put)
    again = generate(out, count=3, seed=5)
    assert _snapshot(out).keys() == {*(e.file for e in again.entries), "manifest.json", "notes.txt"}
    assert (out / "notes.txt").read_bytes() == b"mine"


def test_a_file_made_meanwhile_under_a_name_the_run_writes_is_refused_and_not_listed(
        tmp_path, monkeypatch):
    from rtmschema.fuzz import generator
    out = tmp_path / "out"
    generate(out, count=2, seed=1)
    looked, mine = generator._earlier_run, out / file_name(3)

    def then_made(folder: Path) -> set[str]:
        ours = looked(folder)
        mine.write_bytes(b"mine")
        return ours

    monkeypatch.setattr(generator, "_earlier_run", then_made)
    with pytest.raises(FileExistsError, match="made while this run was writing"):
        generate(out, count=5, seed=2)
    assert mine.read_bytes() == b"mine"
    pending = json.loads((out / "manifest.json").read_text())["pending"]
    assert pending == [file_name(i) for i in (0, 1, 2, 4)]  # so the next run will not remove it
    monkeypatch.setattr(generator, "_earlier_run", looked)
    with pytest.raises(FileExistsError, match="does not list it"):
        generate(out, count=1, seed=3)
    assert mine.read_bytes() == b"mine"


def test_a_manifest_written_before_pending_was_added_is_read(tmp_path):
    out = tmp_path / "out"
    generate(out, count=4, seed=1)
    doc = json.loads((out / "manifest.json").read_text())
    del doc["pending"]
    (out / "manifest.json").write_text(json.dumps(doc))
    assert len(generate(out, count=2, seed=2).entries) == 2  # its files are the earlier run's
    assert sorted(p.name for p in out.iterdir()) == [file_name(0), file_name(1), "manifest.json"]
    # one of a run cut short lists no file: they are refused, with what to do
    (out / "manifest.json").write_text(json.dumps({**doc, "files": [], "pending": ["notes.txt"]}))
    (out / "notes.txt").write_bytes(b"mine")
    with pytest.raises(FileExistsError, match="move it away or choose a new") as refused:
        generate(out, count=2, seed=3)
    assert refused.value.filename == str(out / file_name(0))
    assert (out / "notes.txt").read_bytes() == b"mine"  # not a generated name: never removed


def test_only_names_of_ascii_digits_are_taken_for_generated_ones(tmp_path):
    out = tmp_path / "out"
    generate(out, count=2, seed=1)
    (out / "\u0660\u0660\u0660\u0660-valid.rtm").write_bytes(b"mine")  # Arabic-Indic digits
    generate(out, count=1, seed=2)
    assert (out / "\u0660\u0660\u0660\u0660-valid.rtm").read_bytes() == b"mine"


def test_a_file_named_as_a_generated_one_in_another_case_is_refused(tmp_path):
    # on a file system that ignores case it is the same file as 0000-valid.rtm
    out = tmp_path / "out"
    out.mkdir()
    (out / "0000-VALID.rtm").write_bytes(b"mine")
    proc = _fuzz_cli(out, "--count", "1")
    assert proc.returncode == 2 and "0000-VALID.rtm: not written over" in proc.stderr
    assert _snapshot(out) == {"0000-VALID.rtm": b"mine"}


def test_cli_refuses_a_negative_count(tmp_path, capsys):
    with pytest.raises(SystemExit) as caught:
        main(["fuzz", "-o", str(tmp_path), "--count", "-1"])
    assert caught.value.code == 2 and "-1 is outside 0..1000000" in capsys.readouterr().err


def test_generate_is_exported():
    assert rtmschema.generate is generate


@pytest.mark.parametrize("times", [[0, "inf", 1], [0, 0.5, "inf"], ["-inf", 0.5, 1],
                                   [0, "inf", "inf", 1]])
def test_infinite_times_are_rtm104s_alone(times):
    # found by the generator: an infinity was also out of order, a duplicate or out of range
    diags = check(build_example({"times": times}))
    assert {d.code for d in diags} == {"RTM104"}
    assert [d.path for d in diags] == [f"frames[{i}].time" for i, t in enumerate(times)
                                       if t in ("inf", "-inf")]


def test_a_second_run_at_once_into_the_same_folder_is_refused(tmp_path):
    # two at once each replaced the other's files, and the manifest the last one wrote
    # described 22 files the other run had made
    out = tmp_path / "out"
    generate(out, count=3, seed=1)
    first = _running(out, 2000, 2, until=file_name(5))
    try:
        before = json.loads((out / "manifest.json").read_text())
        second = _fuzz_cli(out, "--count", "4", "--seed", "3")
        assert second.returncode == 2
        assert second.stderr == (f"rtmschema: error: {out}: another `rtmschema fuzz` run is "
                                 "writing this folder; wait for it to end or choose another\n")
        assert json.loads((out / "manifest.json").read_text()) == before  # not touched
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
    assert first.returncode == -signal.SIGKILL
    again = generate(out, count=4, seed=3)  # the killed run's lock went with it
    assert _snapshot(out).keys() == {*(e.file for e in again.entries), "manifest.json"}


def test_a_file_that_cannot_be_written_whole_is_named(tmp_path):
    # a full disk, here a limit on a file's size: the error named no file
    resource = pytest.importorskip("resource")
    out = tmp_path / "out"

    def small_files() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # the write fails with EFBIG instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))  # the manifest fits

    proc = subprocess.run([sys.executable, "-m", "rtmschema", "fuzz", "-o", str(out),
                           "--count", "2"],
                          env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True,
                          text=True, timeout=120, preexec_fn=small_files)
    assert proc.returncode == 2
    assert proc.stderr == f"rtmschema: error: {out / file_name(0)}: {os.strerror(errno.EFBIG)}\n"
    pending = json.loads((out / "manifest.json").read_text())["pending"]
    assert pending == [file_name(0), file_name(1)]  # the next run clears the half-written one
