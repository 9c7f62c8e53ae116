"""``rtmschema check`` on addons as modders lay them out: configs split over ``#include``d
headers (by relative and by game path, HEMTT's ``include`` folder, a mod's other addons),
each finding at a place named as the user names files. Through the CLI, in a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rtmschema
from conftest import tree_env


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rtmschema", *args], cwd=cwd, env=tree_env(),
                          capture_output=True, text=True, timeout=60)


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


PATCHES = "class CfgPatches {{ class {0} {{ units[] = {{}}; requiredAddons[] = {{}}; }}; }};\n"


@pytest.fixture
def mod(tmp_path: Path) -> Path:
    """A HEMTT project: ``addons/main`` (prefix z\\mod\\addons\\main) with a header that
    redefines nothing, ``addons/b`` including it by game path, a header of its own by
    relative path and CBA's by game path from ``include/``; every header has one syntax
    error, and b's config redefines a class and a value the headers define."""
    root = tmp_path / "mod"
    write(root / "addons/main/$PBOPREFIX$", "z\\mod\\addons\\main\n")
    write(root / "addons/main/config.cpp", PATCHES.format("mod_main"))
    write(root / "addons/main/script_macros.hpp", "#define MAIN 1\nclass CfgMain { x = ; };\n")
    write(root / "include/x/cba/addons/main/script_macros_common.hpp",
          "#define CBA 1\nclass CfgCba { y = ; };\n")
    write(root / "addons/b/$PBOPREFIX$", "z\\mod\\addons\\b\n")
    write(root / "addons/b/include/moves.hpp",
          "class CfgMovesBasic {\n    class Default;\n};\nclass CfgFoo {\n    a = 1;\n    z = ;\n};\n")
    write(root / "addons/b/config.cpp",
          '#include "\\x\\cba\\addons\\main\\script_macros_common.hpp"\n'
          '#include "\\z\\mod\\addons\\main\\script_macros.hpp"\n'
          + PATCHES.format("mod_b") +
          '#include "include\\moves.hpp"\n'
          "class CfgFoo {\n    a = 2;\n};\n"
          "class CfgFoo {};\n")
    return tmp_path


def _findings(out: str) -> dict[str, list[str]]:
    """Each finding line by the file it names (``path:line:column: ...``)."""
    found: dict[str, list[str]] = {}
    for line in out.splitlines():
        if line.count(":") >= 3 and " RTM" in line:
            found.setdefault(line.split(":", 1)[0], []).append(line)
    return found


@pytest.mark.parametrize("named", ["mod/addons/b", "mod/addons/b/config.cpp", "mod"])
def test_headers_are_shown_as_the_user_names_files(mod: Path, named: str) -> None:
    # a config named alone used to show the headers its includes found by game path (in
    # another addon, in HEMTT's include folder) by their absolute paths
    done = cli("check", named, cwd=mod)
    assert done.returncode == 1, done.stderr
    found = _findings(done.stdout)
    assert sorted(found) == ["mod/addons/b/config.cpp", "mod/addons/b/include/moves.hpp",
                             "mod/addons/main/script_macros.hpp",
                             "mod/include/x/cba/addons/main/script_macros_common.hpp"], done.stdout
    # and a config named by its absolute path, by absolute paths
    absolute = cli("check", str(mod / "mod/addons/b/config.cpp"), cwd=mod / "mod")
    assert sorted(_findings(absolute.stdout)) == [
        str(mod / p) for p in ("mod/addons/b/config.cpp", "mod/addons/b/include/moves.hpp",
                               "mod/addons/main/script_macros.hpp",
                               "mod/include/x/cba/addons/main/script_macros_common.hpp")]


def test_an_earlier_definition_in_a_header_is_named_with_its_file(mod: Path) -> None:
    # "already defined (line 4)" named a line of the header as if it were the config's
    for named in ("mod/addons/b", "mod/addons/b/config.cpp"):
        done = cli("check", named, cwd=mod)
        lines = _findings(done.stdout)["mod/addons/b/config.cpp"]
        assert [line.split(": ", 2)[2] for line in lines] == [
            "class 'CfgFoo' is already defined (at mod/addons/b/include/moves.hpp:4)",
            "'a' is already defined (at mod/addons/b/include/moves.hpp:5); the later value is used",
            "class 'CfgFoo' is already defined (line 5)",  # the config's own line
        ], done.stdout
        assert [line.split(":")[1] for line in lines] == ["5", "6", "8"]


def test_a_skeleton_inheriting_the_builtin_one_is_a_skeleton_option_too(tmp_path: Path) -> None:
    # a mod's model.cfg declares the game's skeleton and inherits it: checked in a folder,
    # its animations are checked against both bone lists; --skeleton model.cfg:Class said
    # "its bones are not known" and exited 2
    write(tmp_path / "S/model.cfg",
          "class CfgSkeletons {\n    class OFP2_ManSkeleton;\n"
          "    class S_Skel: OFP2_ManSkeleton {\n        skeletonInherit = \"OFP2_ManSkeleton\";\n"
          "        skeletonBones[] = {\"s_tail\", \"Pelvis\"};\n    };\n};\n")
    bones = ("Pelvis", "s_tail", "Spine3", "bogus")
    transforms = np.zeros((2, len(bones), 4, 3), np.float32)
    transforms[:, :, [0, 1, 2], [0, 1, 2]] = 1
    (tmp_path / "S/idle.rtm").write_bytes(rtmschema.dumps(rtmschema.Animation(
        bones=bones, times=np.array([0, 1], np.float32), transforms=transforms)))
    done = cli("check", "--select", "RTM401", "--skeleton", "S/model.cfg:S_Skel", "S/idle.rtm",
               cwd=tmp_path)
    assert (done.returncode, done.stderr) == (1, ""), done.stderr
    assert done.stdout.splitlines()[0] == (
        "S/idle.rtm:0x7C: RTM401 error bones[3]: 'bogus' is not a bone of the skeleton 'S_Skel'")


def test_a_config_named_beside_its_folder_is_one_result(mod: Path) -> None:
    # pre-commit or a shell glob names a config and its folder: it (and its headers) were
    # reported twice, once read alone, and counted twice
    done = cli("check", "--format", "json", "mod/addons/b", "mod/addons/b/config.cpp",
               "./mod/addons/b/include/moves.hpp", "mod/addons/b/config.cpp", cwd=mod)
    report = json.loads(done.stdout)
    paths = [f["path"] for f in report["files"]]
    assert sorted(paths) == ["mod/addons/b/config.cpp", "mod/addons/b/include/moves.hpp",
                             "mod/addons/main/script_macros.hpp",
                             "mod/include/x/cba/addons/main/script_macros_common.hpp"]
    assert report["summary"]["files"] == 4
    # named alone twice, a config is read once
    alone = json.loads(cli("check", "--format", "json", "mod/addons/main/script_macros.hpp",
                           "./mod/addons/main/script_macros.hpp", cwd=mod).stdout)
    assert [f["path"] for f in alone["files"]] == ["mod/addons/main/script_macros.hpp"]


def test_check_dot_inside_an_addon_takes_its_prefix_from_the_folders_name(tmp_path: Path) -> None:
    # `rtmschema check .` in an addon with no $PBOPREFIX$ (a one-addon repository, where
    # the pre-commit hook runs it): the folder's name was "", no game path led into the
    # addon, and a missing animation was an info "outside the checked tree", exit 0
    write(tmp_path / "myanims/config.cpp",
          PATCHES.format("my_anims_main") +
          'class CfgMovesBasic;\nclass CfgMovesMy: CfgMovesBasic {\n'
          '    skeletonName = "OFP2_ManSkeleton";\n'
          '    class States { class My_Gone { file = "\\myanims\\anims\\gone.rtm"; }; };\n};\n')
    for cwd, named in ((tmp_path / "myanims", "."), (tmp_path / "myanims/anims", "..")):
        cwd.mkdir(exist_ok=True)
        done = cli("check", "--select", "RTM7", named, cwd=cwd)
        assert done.returncode == 1, done.stdout
        assert done.stdout.splitlines()[0] == (
            f"{Path(named) / 'config.cpp'}:5:43: RTM701 error CfgMovesMy.States.My_Gone.file: "
            f'"\\myanims\\anims\\gone.rtm" names no file: the addon "myanims" ({named}) has '
            "none there")


def test_an_include_climbing_out_of_the_tree_is_not_read(tmp_path: Path) -> None:
    # checked by a relative name ("A", "."), a folder's parent was "." lexically, which
    # holds every relative path: #include "..\..\secret.hpp" read a file of the machine
    # outside every addon (and quoted it in a syntax error)
    write(tmp_path / "secret.hpp", "class Leak { password = ; };\n")
    write(tmp_path / "work/A/config.cpp",
          '#include "..\\..\\secret.hpp"\n' + PATCHES.format("A"))
    for cwd, named in ((tmp_path / "work", "A"), (tmp_path / "work/A", "."),
                       (tmp_path / "work/A", "config.cpp")):
        done = cli("check", "--show-info", "--format", "json", named, cwd=cwd)
        files = json.loads(done.stdout)["files"]
        assert [f["path"] for f in files] == [str(Path(named) / "config.cpp")
                                             if named != "config.cpp" else named], named
        assert [(d["code"], d["line"]) for d in files[0]["diagnostics"]] == [("RTM708", 1)]
        assert "outside the checked tree" in files[0]["diagnostics"][0]["message"]


def test_a_config_named_from_inside_its_addon_has_its_game_path(mod: Path) -> None:
    # `rtmschema check config.cpp` in the addon's folder: its findings' class path was the
    # file's name ("config.cpp"), not its game path as when its folder is checked
    inside = cli("check", "config.cpp", cwd=mod / "mod/addons/b")
    folder = cli("check", "mod/addons/b", cwd=mod)
    ours = [line.split(" ", 3)[3] for line in inside.stdout.splitlines()
            if line.startswith("config.cpp:")]
    theirs = [line.split(" ", 3)[3] for line in folder.stdout.splitlines()
              if line.startswith("mod/addons/b/config.cpp:")]
    assert ours[0].startswith("z\\mod\\addons\\b\\config.cpp: class 'CfgFoo'"), ours
    assert [o.split(" (at ")[0] for o in ours] == [t.split(" (at ")[0] for t in theirs]


def test_force_exclude_leaves_out_a_config_named_as_an_animation(tmp_path: Path) -> None:
    # a hook naming changed files runs `check --force-exclude FILES`: an excluded .rtm was
    # left out, an excluded config.cpp or .hpp was checked all the same
    write(tmp_path / "pyproject.toml", '[tool.rtmschema]\nexclude = ["old"]\n')
    for name in ("old/config.cpp", "old/moves.hpp", "new/config.cpp"):
        write(tmp_path / name, "class A { x = ; };\n")
    done = cli("check", "--force-exclude", "old/config.cpp", "old/moves.hpp", "new/config.cpp",
               cwd=tmp_path)
    assert done.stdout.splitlines() == [
        "new/config.cpp:1:15: RTM710 error A: expected a value, found ';'",
        "1 file checked, 0 clean: 1 error, 0 warnings, 0 info"], done.stderr
    # named without --force-exclude, a file is checked whatever the excludes say
    assert cli("check", "old/moves.hpp", cwd=tmp_path).returncode == 1


def test_a_file_named_twice_in_two_spellings_is_checked_once(tmp_path: Path) -> None:
    # a shell glob and a path, or a hook and a folder: ./anims/a.rtm was another file than
    # anims/a.rtm, checked and counted twice
    transforms = np.zeros((2, 1, 4, 3), np.float32)
    transforms[:, :, [0, 1, 2], [0, 1, 2]] = 1
    (tmp_path / "anims").mkdir()
    (tmp_path / "anims/a.rtm").write_bytes(rtmschema.dumps(rtmschema.Animation(
        bones=("Pelvis",), times=np.array([0, 1], np.float32), transforms=transforms)))
    done = cli("check", "anims/a.rtm", "./anims/a.rtm", "anims//a.rtm", "anims", cwd=tmp_path)
    assert done.stdout.splitlines() == ["1 file checked, 1 clean: 0 errors, 0 warnings, 0 info"]


def test_a_configs_text_and_folder_names_cannot_forge_report_lines(tmp_path: Path) -> None:
    # a finding quotes a config's value (a state's file) and names the addon by its folder:
    # an escape sequence there drove the terminal, a newline in a folder's name split the
    # finding's line in two
    write(tmp_path / "E/config.cpp",
          PATCHES.format("E") + 'class CfgMovesE { class States { class S {\n'
          '    file = "\\E\\a\x1b[2Jred.rtm"; }; }; };\n')
    write(tmp_path / "nl\nx/config.cpp", "x = ;\n")
    for fmt in ("text", "grouped"):
        done = cli("check", "--format", fmt, "E", "nl\nx", cwd=tmp_path)
        assert "\x1b" not in done.stdout
        lines = [line for line in done.stdout.splitlines() if " RTM7" in line]
        assert len(lines) == 2, done.stdout
        assert lines[0].endswith("has none there") and "\\x1b[2Jred.rtm" in lines[0]
        assert lines[1].endswith("nl\\nx\\config.cpp: expected a value, found ';'")
