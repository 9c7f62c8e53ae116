"""What `rtmschema check` makes of an addon's inputs: configs named alone, configs that
cannot be read, addons that share a prefix (the command line, through a subprocess)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from conftest import write_tree

ROOT = Path(__file__).resolve().parent.parent
SKELETON = ('class CfgSkeletons { class A_Skeleton { skeletonBones[] = '
            '{"Pelvis", "", "Spine", "Pelvis", "Spine1", "Spine"}; }; };\n')
MOVES = ('class CfgMovesBasic;\nclass CfgMovesA: CfgMovesBasic {\n    skeletonName = "A_Skeleton";\n'
         '    class States { class Walk { file = "\\A\\anims\\walk.rtm"; looped = 0; }; };\n};\n')


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", "check", *args], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=60)


def test_a_config_named_alone_needs_no_skeleton_for_skeleton_rules(tmp_path):
    write_tree({"A/config.cpp": MOVES, "A/model.cfg": SKELETON}, tmp_path)
    # nothing a skeleton would check: as for their folder, a clean run
    done = cli("--select", "RTM401", "A/config.cpp", "A/model.cfg", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "2 files checked, 2 clean: 0 errors, 0 warnings, 0 info\n"
    # an animation among them, or a config read as one (--no-config): a skeleton is needed
    for named in (["A/config.cpp", "x.rtm"], ["--no-config", "A/config.cpp"]):
        done = cli("--select", "RTM401", *named, cwd=tmp_path)
        assert done.returncode == 2 and "RTM401 checks bones against a skeleton" in done.stderr


def test_a_config_that_cannot_be_read_is_an_unreadable_input_in_every_format(tmp_path):
    # a FIFO as config.cpp, as an #include'd header, as model.cfg: exit 2, each unreadable
    # with its reason, as an animation is; a config with a syntax error is still RTM710
    write_tree({"A/model.cfg": SKELETON, "B/config.cpp": '#include "hdr.hpp"\n' + MOVES,
                "C/config.cpp": MOVES, "D/config.cpp": "class CfgPatches { class D {} }\n"},
               tmp_path)
    for fifo in ("A/config.cpp", "B/hdr.hpp", "C/model.cfg", "E/a.rtm"):
        (tmp_path / fifo).parent.mkdir(exist_ok=True)
        os.mkfifo(tmp_path / fifo)
    unreadable = ["A/config.cpp", "B/hdr.hpp", "C/model.cfg", "E/a.rtm"]
    why = "a FIFO, not a regular file: skipped"
    text = cli("--select", "RTM710", ".", cwd=tmp_path)
    assert text.returncode == 2, text.stderr
    assert sorted(line for line in text.stdout.splitlines() if "cannot be read" in line) == [
        f"{name}: cannot be read: {why}" for name in unreadable]
    assert "D/config.cpp:1:30: RTM710 error CfgPatches: expected ';'" in text.stdout
    assert text.stdout.endswith("; 4 files unreadable\n")
    assert sorted(text.stderr.splitlines()) == [f"rtmschema: error: {n}: {why}" for n in unreadable]
    report = json.loads(cli("--select", "RTM710", "--format", "json", ".", cwd=tmp_path).stdout)
    errors = {f["path"]: (f["error"], f["diagnostics"]) for f in report["files"] if "error" in f}
    assert errors == {name: (why, []) for name in unreadable}
    assert report["summary"]["unreadable"] == 4 and report["summary"]["error"] == 2
    sarif = json.loads(cli("--select", "RTM710", "--format", "sarif", ".", cwd=tmp_path).stdout)
    (run,) = sarif["runs"]
    notes = run["invocations"][0]["toolExecutionNotifications"]
    assert sorted(n["message"]["text"] for n in notes) == [f"{n}: {why}" for n in unreadable]
    assert [r["ruleId"] for r in run["results"]] == ["RTM710"] * 2  # D's syntax, no more


def test_a_copy_of_an_addon_beside_it_is_said_and_each_is_checked_as_its_own(tmp_path):
    # "FCLA - Copy" with FCLA's $PBOPREFIX$: the game loads one of them; each copy's states
    # play its own files with its own skeleton (here the copy's lacks Spine1), none unused
    moves = MOVES.replace("\\A\\", "\\FCLA\\")
    tree = {"FCLA/$PBOPREFIX$": "FCLA\n", "FCLA/config.cpp": moves, "FCLA/model.cfg": SKELETON,
            "FCLA/anims/walk.rtm": {"rtm": {}}}
    tree.update({name.replace("FCLA/", "FCLA - Copy/"): content for name, content in tree.items()})
    tree["FCLA - Copy/model.cfg"] = SKELETON.replace('"Spine1"', '"Spine2"')
    write_tree(tree, tmp_path)
    done = cli("--show-info", "--format", "json", ".", cwd=tmp_path)
    found = [(f["path"], d["code"]) for f in json.loads(done.stdout)["files"]
             for d in f["diagnostics"]]
    assert sorted(found) == [("FCLA - Copy/$PBOPREFIX$", "RTM713"),
                             ("FCLA - Copy/anims/walk.rtm", "RTM401"),
                             ("FCLA - Copy/anims/walk.rtm", "RTM403")], done.stderr
    text = cli("--select", "RTM7", ".", cwd=tmp_path)
    assert text.returncode == 0 and text.stdout.splitlines()[0] == (
        'FCLA - Copy/$PBOPREFIX$: RTM713 warning FCLA\\$PBOPREFIX$: the addon FCLA - Copy has '
        'the prefix "FCLA" of the addon FCLA: the game reads the files of only one of two PBOs '
        "with one prefix (by load order); each is checked as the one loaded")


def test_a_copy_named_alone_includes_its_own_headers_by_game_path(tmp_path):
    config = '#include "\\FCLA\\macros.hpp"\nclass CfgPatches { class FCLA { units[] = {}; }; };\n'
    write_tree({"FCLA/$PBOPREFIX$": "FCLA\n", "FCLA/config.cpp": config,
                "FCLA/macros.hpp": "class Good {};\n", "FCLA - Copy/$PBOPREFIX$": "FCLA\n",
                "FCLA - Copy/config.cpp": config, "FCLA - Copy/macros.hpp": "class Bad { x = ; };\n"},
               tmp_path)
    done = cli("FCLA - Copy/config.cpp", cwd=tmp_path)
    assert done.returncode == 1 and done.stdout.startswith(
        "FCLA - Copy/macros.hpp:1:17: RTM710 error Bad: expected a value"), done.stdout


def test_a_config_named_that_is_a_fifo_is_an_unreadable_config_not_an_animation(tmp_path):
    # named, it was read as an animation: waited for (a hang with no writer), and its text
    # an RTM001 'expected RTM_0101'; as a config in a folder, it is unreadable: exit 2
    (tmp_path / "A").mkdir()
    os.mkfifo(tmp_path / "A/config.cpp")
    done = cli("--select", "RTM401", "--format", "json", "A/config.cpp", cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    (result,) = json.loads(done.stdout)["files"]
    assert result == {"path": "A/config.cpp", "diagnostics": [],
                      "error": "a FIFO, not a regular file: skipped"}
    text = cli("A/config.cpp", cwd=tmp_path)  # not waited for
    assert text.returncode == 2 and text.stdout.startswith(
        "A/config.cpp: cannot be read: a FIFO, not a regular file: skipped\n"), text.stdout


def test_max_file_size_bounds_the_configs_read_as_it_does_animations(tmp_path):
    # configs were read up to 32 MiB whatever --max-file-size said; over it, a header is
    # an unreadable input (exit 2) and its config, under it, is still checked
    header = "// " + "x" * 2000 + "\n"
    write_tree({"B/config.cpp": '#include "big.hpp"\n' + MOVES.replace("\\A\\", "\\B\\"),
                "B/big.hpp": header}, tmp_path)
    for named in (".", "B/config.cpp"):
        done = cli("--max-file-size", "1500", "--format", "json", named, cwd=tmp_path)
        assert done.returncode == 2, done.stderr
        errors = {f["path"]: f.get("error") for f in json.loads(done.stdout)["files"]}
        assert errors == {"B/config.cpp": None, "B/big.hpp": f"{len(header)} bytes; configs "
                                                             "over 1500 bytes are not read"}, named
    assert cli("--max-file-size", "3000", ".", cwd=tmp_path).returncode == 1  # RTM701: read


def test_a_prefix_file_that_cannot_be_read_is_an_unreadable_input(tmp_path):
    # a FIFO $PBOPREFIX$ was taken as no prefix file (the folder's name), exit 0: what the
    # addon's game paths name is not known
    write_tree({"A/config.cpp": MOVES.replace("\\A\\", "\\mymod\\"), "A/model.cfg": SKELETON,
                "A/anims/walk.rtm": {"rtm": {}}}, tmp_path)
    os.mkfifo(tmp_path / "A/$PBOPREFIX$")
    for named in (".", "A/config.cpp"):
        done = cli("--format", "json", named, cwd=tmp_path)
        assert done.returncode == 2, done.stderr
        errors = {f["path"]: f.get("error") for f in json.loads(done.stdout)["files"]}
        assert errors["A/$PBOPREFIX$"] == "a FIFO, not a regular file: skipped", named
        assert errors["A/config.cpp"] is None and list(errors.values()).count(None) == len(errors) - 1


def test_a_file_value_with_doubled_or_dot_parts_is_found_not_a_letter_case_mismatch(tmp_path):
    # '\\A\\anims\\walk' and '\A\.\anims\walk.rtm' name walk.rtm, letter for letter: RTM702
    # said they matched it 'only ignoring letter case'
    states = "".join(f'class S{i} {{ file = "{value}"; }};\n' for i, value in enumerate(
        ["\\\\A\\\\anims\\\\walk", "\\A\\.\\anims\\walk.rtm", "\\\\A\\\\anims\\\\Walk.rtm"]))
    write_tree({"A/config.cpp": MOVES.replace('class Walk { file = "\\A\\anims\\walk.rtm"; '
                                              'looped = 0; };', states),
                "A/model.cfg": SKELETON, "A/anims/walk.rtm": {"rtm": {}}}, tmp_path)
    done = cli("--select", "RTM702", ".", cwd=tmp_path)
    assert done.returncode == 0 and done.stdout.splitlines() == [
        'A/config.cpp:6:19: RTM702 warning CfgMovesA.States.S2.file: "\\\\A\\\\anims\\\\Walk.rtm" '
        'matches the file "anims\\walk.rtm" only ignoring letter case',
        "3 files checked, 2 clean: 0 errors, 1 warning, 0 info"], done.stdout


def test_the_library_checks_a_config_path_as_a_config_not_as_an_animation(tmp_path):
    # rtmschema.check("A/config.cpp") read it as RTM: an RTM001 'expected RTM_0101'
    import rtmschema
    from rtmschema.checks.tree import UncheckedError

    write_tree({"A/config.cpp": "class CfgPatches { class A {} }\n"}, tmp_path)
    found = rtmschema.check(tmp_path / "A/config.cpp")
    assert [(d.code, d.file, d.line, d.column) for d in found] == [
        ("RTM710", str(tmp_path / "A/config.cpp"), 1, column) for column in (30, 32)]
    os.mkfifo(tmp_path / "A/model.cfg")
    try:
        rtmschema.check(tmp_path / "A/model.cfg")
    except UncheckedError as exc:
        assert exc.unread == [(str(tmp_path / "A/model.cfg"), "a FIFO, not a regular file: skipped")]
    else:
        raise AssertionError("a FIFO model.cfg checked")
