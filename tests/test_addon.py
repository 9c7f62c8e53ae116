"""Checking addons: configs, skeletons and animations together (rules RTM7xx)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import rtmschema
import rtmschema.config
from rtmschema.checks.tree import check_tree, diagnostics
from rtmschema.config.addon import Tree
from rtmschema.config.model import Addons, Issue
from rtmschema.config.preprocess import Loc
from rtmschema.schema import rule_specs
from conftest import in_linear_time, write_tree

ROOT = Path(__file__).resolve().parent.parent
ADDONS = ROOT.parent / "shared" / "addons"
GOLDEN = Path(__file__).parent / "data" / "addon_findings.json"
needs_addons = pytest.mark.skipif(not (ADDONS / "MFR_Dogs").is_dir(),
                                  reason="../shared/addons is not there")
ADDON_RULES = sorted(code for code, r in rule_specs().items() if r.scope == "addon")


def findings(folder: Path, **kw) -> list[rtmschema.Diagnostic]:
    return list(diagnostics(check_tree([folder], **kw)))


def where(d: rtmschema.Diagnostic, folder: Path) -> str:
    name = Path(d.file or "").relative_to(folder).as_posix()
    return f"{name}:{d.line}:{d.column}" if d.line is not None else name


# --- the schema's examples ----------------------------------------------------------------


@pytest.mark.parametrize("code", ADDON_RULES)
def test_pass_example_tree_gives_nothing(code, tmp_path):
    write_tree(rule_specs()[code].examples["pass"].spec["tree"], tmp_path)
    assert findings(tmp_path) == []


@pytest.mark.parametrize("code", ADDON_RULES)
def test_fail_example_tree_gives_exactly_its_findings(code, tmp_path):
    example = rule_specs()[code].examples["fail"]
    write_tree(example.spec["tree"], tmp_path)
    found = findings(tmp_path)
    assert {(d.code, d.path) for d in found} == {(f.code, f.path) for f in example.findings(code)}
    (own,) = [d for d in found if d.code == code]
    assert where(own, tmp_path) == example.spec["expect"]["at"]
    assert own.rule == rule_specs()[code].slug and own.message


# --- the real addons ----------------------------------------------------------------------


def golden_rows(folder: Path) -> list[list]:
    """Every config finding, and the animation findings at warning or worse, as rows."""
    rows = []
    for d in findings(folder):
        if d.code.startswith("RTM7") or d.severity >= rtmschema.Severity.WARNING:
            name = Path(d.file or "").relative_to(folder).as_posix()
            message = d.message.replace(f"{folder}/", "")  # the same on every machine
            rows.append([name, d.where, d.code, str(d.severity), d.path, message])
    return rows


@needs_addons
def test_the_real_addons_give_the_golden_findings():
    rows = golden_rows(ADDONS)
    assert rows == json.loads(GOLDEN.read_text(encoding="utf-8"))["findings"]


@needs_addons
def test_the_real_addons_read_as_the_readme_says():
    addons = Addons.read([ADDONS])
    prefixes = sorted(r.prefix for r in addons.tree.roots)
    assert prefixes == ["AR_AdvancedRappelling", "MFR_Dogs"]  # one from $PBOPREFIX$
    dogs = addons.skeletons_of(ADDONS / "MFR_Dogs" / "anims" / "StandIdle.rtm")
    ((choice, skeleton),) = dogs
    assert choice.name == "MFR_Dogs_Skeleton" and choice.chooser == "CfgMovesDogs.skeletonName"
    assert (Path(choice.loc.file).name, choice.loc.line) == ("CfgMovesDogs.hpp", 13)
    assert skeleton is not None and len(skeleton) == 49  # 97 names: 48 pairs and a root
    ((choice, skeleton),) = addons.skeletons_of(
        ADDONS / "AR_AdvancedRappelling" / "anims" / "Rup_RopeFX_01_aim.rtm")
    assert (choice.name, choice.chooser) == ("OFP2_ManSkeleton", "the game's CfgMovesMaleSdr")
    assert Path(choice.loc.file).name == "game_skeletons.yaml"
    # the 97-name skeleton is a finding at its line, and the check goes on
    odd = [i for i in addons.issues if i.code == "RTM704"]
    assert [(Path(i.loc.file).name, i.loc.line) for i in odd] == [("model.cfg", 14)]
    assert "'weapon', 'launcher', 'head'" in odd[0].message


@needs_addons
def test_every_animation_is_checked_against_its_skeleton_and_says_who_chose_it():
    found = findings(ADDONS / "AR_AdvancedRappelling", select="RTM401")
    assert found and all(d.file and d.file.endswith(".rtm") for d in found)
    assert all("chosen by the game's CfgMovesMaleSdr at" in d.message
               and "for CfgMovesMaleSdr.States." in d.message for d in found)


# --- small trees --------------------------------------------------------------------------

MOVES = """\
class CfgMovesBasic;
class CfgMovesA: CfgMovesBasic
{
    skeletonName = "A_Skeleton";
    class States
    {
        class Base { file = "\\A\\anims\\walk.rtm"; looped = 0; };
        class Child: Base {};
    };
};
"""
SKELETON = ('class CfgSkeletons { class A_Skeleton { skeletonBones[] = '
            '{"Pelvis", "", "Spine", "Pelvis", "Spine1", "Spine"}; }; };\n')


def tree(tmp_path: Path, config: str = MOVES) -> Path:
    write_tree({"A/config.cpp": config, "A/model.cfg": SKELETON, "A/anims/walk.rtm": {"rtm": {}}},
               tmp_path)
    return tmp_path


def test_a_state_inherits_its_file_and_both_are_checked(tmp_path):
    write_tree({"A/config.cpp": MOVES.replace("walk.rtm", "gone.rtm"), "A/model.cfg": SKELETON},
               tmp_path)
    missing = [d for d in findings(tmp_path) if d.code == "RTM701"]
    # one value, one mistake: said once, at the value in Base, naming the state inheriting it
    assert [(d.path, d.line, d.column) for d in missing] == [("CfgMovesA.States.Base.file", 7, 29)]
    assert missing[0].message.endswith("has none there (the file of 1 more state too: Child)")


def test_prefix_file_and_includes_by_game_path(tmp_path):
    write_tree({
        "src/$PBOPREFIX$": "x\\mod\\addons\\a\n",
        "src/config.cpp": '#include "\\x\\mod\\addons\\a\\cfg\\moves.hpp"\n',
        "src/cfg/moves.hpp": MOVES.replace("\\\\A\\\\anims", "\\\\x\\\\mod\\\\addons\\\\a\\\\anims")
                                   .replace('"\\A\\anims', '"\\x\\mod\\addons\\a\\anims'),
        "src/model.cfg": SKELETON,
        "src/anims/walk.rtm": {"rtm": {}},
    }, tmp_path)
    assert findings(tmp_path) == []


def test_macros_give_values_located_at_their_use(tmp_path):
    config = ('#define ANIM(name) \\A\\anims\\##name.rtm\n'
              '#define QUOTE(x) #x\n'
              'class CfgMovesBasic;\n'
              'class CfgMovesA: CfgMovesBasic {\n'
              '    skeletonName = "A_Skeleton";\n'
              '    class States { class W { file = QUOTE(ANIM(nope)); looped = 0; }; };\n'
              '};\n')
    (d,) = [d for d in findings(tree(tmp_path, config)) if d.code == "RTM701"]
    assert (d.line, d.column) == (6, 37)
    assert '"\\A\\anims\\nope.rtm" names no file' in d.message


def test_handanim_pairs_name_their_skeleton(tmp_path):
    config = ('class CfgWeapons { class Rifle; class Gun: Rifle {\n'
              '  handAnim[] = {"A_Skeleton", "\\A\\anims\\walk.rtm", "Other", "\\A\\anims\\x.rtm"};\n'
              '}; };\n')
    found = findings(tree(tmp_path, config))
    assert {(d.code, d.path, d.line, d.column) for d in found} == {
        ("RTM703", "CfgWeapons.Gun.handAnim[2]", 2, 52),
        ("RTM701", "CfgWeapons.Gun.handAnim[3]", 2, 61),
    }


def test_include_cycle_and_depth_are_findings(tmp_path):
    write_tree({"A/config.cpp": '#include "a.hpp"\n', "A/a.hpp": '#include "b.hpp"\n',
                "A/b.hpp": '#include "a.hpp"\n'}, tmp_path)
    (d,) = findings(tmp_path)
    assert (d.code, Path(d.file).name, d.line) == ("RTM711", "b.hpp", 1)
    assert "includes itself" in d.message and "a.hpp -> " in d.message


def test_macros_that_expand_without_end_are_bounded(tmp_path, monkeypatch):
    from rtmschema.config import preprocess
    monkeypatch.setattr(preprocess, "MAX_OUTPUT_CHARS", 100_000)  # the default takes ~2 s
    doubling = "".join(f"#define M{i + 1} M{i} M{i}\n" for i in range(40))
    write_tree({"A/config.cpp": "#define M0 x\n#define SELF SELF SELF\n" + doubling
                + "a = SELF;\nb = M40;\n"}, tmp_path)
    found = findings(tmp_path)
    assert [(d.code, d.line) for d in found] == [("RTM710", 44)]
    assert "expands to more than" in found[0].message


def test_binary_configs_and_config_bin_are_findings_a_huge_one_unreadable(tmp_path, monkeypatch):
    from rtmschema.config import preprocess
    monkeypatch.setattr(preprocess, "MAX_FILE_BYTES", 1000)
    write_tree({"A/config.cpp": {"hex": "0072615000000000"}, "B/config.cpp": "x = 1;\n" * 200,
                "C/config.bin": {"hex": "0072615000"}}, tmp_path)
    results = check_tree([tmp_path])
    got = {(Path(d.file).parent.name, d.code): d.message for d in diagnostics(results)}
    assert "rapified" in got["A", "RTM710"]
    assert "rapified" in got["C", "RTM712"]
    assert [(Path(r.path).parent.name, r.error) for r in results if r.error] == [
        ("B", "1400 bytes; configs over 1000 bytes are not read")]


def test_syntax_errors_are_reported_and_the_rest_is_read(tmp_path):
    config = MOVES.replace('class Child: Base {};', 'class Child: Base { a[] = {1,,2}; };\n'
                           '        class Other { file = "\\A\\anims\\none.rtm"; };')
    found = findings(tree(tmp_path, config))
    assert [(d.code, d.path, d.line) for d in found if d.severity == rtmschema.Severity.ERROR] == [
        ("RTM710", "CfgMovesA.States.Child", 8), ("RTM701", "CfgMovesA.States.Other.file", 9)]


def test_no_config_and_a_file_named_alone_check_animations_alone(tmp_path):
    folder = tree(tmp_path, MOVES.replace("walk.rtm", "gone.rtm"))
    assert findings(folder, configs=False) == []
    alone = check_tree([str(folder / "A" / "anims" / "walk.rtm")])
    assert [(r.path, r.diagnostics) for r in alone] == [(str(folder / "A/anims/walk.rtm"), [])]


def test_one_folder_given_alone_is_that_folder_not_its_characters(tmp_path, monkeypatch):
    """A str was iterated a character at a time: "/", "w", ... and "/" is the whole
    file system (Addons.read("/work/addons") read for minutes)."""
    from rtmschema.config.model import skeletons_for

    folder = tree(tmp_path / "mods")
    monkeypatch.chdir(tmp_path)  # "mods" by its characters names nothing here
    listed = [(r.path, r.diagnostics) for r in check_tree(["mods"])]
    assert listed and [(r.path, r.diagnostics) for r in check_tree("mods")] == listed
    assert [(r.path, r.diagnostics) for r in check_tree(Path("mods"))] == listed
    assert Addons.read("mods").files_read == Addons.read(["mods"]).files_read != {}
    rtm = folder / "A" / "anims" / "walk.rtm"
    assert skeletons_for(rtm, "mods") == skeletons_for(rtm, ["mods"]) != []
    from rtmschema.folders import path_list

    for bad in (b"/work", [b"/work"], [1]):
        with pytest.raises(TypeError, match="expected paths as str or path objects"):
            path_list(bad)


def test_skeleton_overrides_the_configs_choice(tmp_path):
    folder = tree(tmp_path)
    found = findings(folder, skeleton="OFP2_ManSkeleton", select="RTM403")  # 3 bones of many
    assert found and all("chosen by" not in d.message for d in found)


def test_config_load_resolves_inheritance_with_locations(tmp_path):
    folder = tree(tmp_path)
    root = rtmschema.config.load(folder / "A" / "config.cpp")
    child = root.find_class("CfgMovesA").find_class("States").find_class("child")
    assert child.get("file") == "\\A\\anims\\walk.rtm"
    prop = child.lookup("file")
    assert (Path(prop.loc.file).name, prop.loc.line, prop.loc.column) == ("config.cpp", 7, 22)
    assert child.base is not None and child.base.name == "Base"


# --- the command line ---------------------------------------------------------------------


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", "check", *args], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=120)


def test_cli_text_json_and_sarif_locate_config_findings(tmp_path):
    tree(tmp_path, MOVES.replace("walk.rtm", "gone.rtm"))
    write_tree({"A/anims/other.rtm": {"rtm": {}}}, tmp_path)  # two animations: -j 2 splits them
    done = cli("A", "--select", "RTM701", cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert done.stdout.splitlines()[0] == (
        'A/config.cpp:7:29: RTM701 error CfgMovesA.States.Base.file: "\\A\\anims\\gone.rtm" '
        'names no file: the addon "A" (A) has none there (the file of 1 more state too: Child)')
    report = json.loads(cli("A", "--format", "json", "--select", "RTM701,RTM707", cwd=tmp_path).stdout)
    config = next(f for f in report["files"] if f["path"] == "A/config.cpp")
    assert {(d["line"], d["column"]) for d in config["diagnostics"]} == {(7, 29)}
    assert all("offset" not in d for d in config["diagnostics"])
    sarif = json.loads(cli("A", "--format", "sarif", "--select", "RTM1,RTM701", cwd=tmp_path).stdout)
    regions = {r["ruleId"]: r["locations"][0]["physicalLocation"].get("region")
               for r in sarif["runs"][0]["results"]}
    assert regions["RTM701"] == {"startLine": 7, "startColumn": 29}
    parallel = cli("A", "--format", "json", "--select", "RTM701,RTM707", "-j", "2", cwd=tmp_path)
    assert json.loads(parallel.stdout) == report
    ignored = cli("A", "--ignore", "RTM7", cwd=tmp_path)
    assert ignored.returncode == 0 and "RTM7" not in ignored.stdout


@needs_addons
def test_cli_the_97_name_skeleton_is_a_finding_not_a_refusal(tmp_path):
    dogs = ADDONS / "MFR_Dogs"
    done = cli(str(dogs), "--skeleton", f"{dogs}/model.cfg:MFR_Dogs_Skeleton", "--select",
               "RTM704,RTM401", cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert f"{dogs}/model.cfg:14:3: RTM704 warning CfgSkeletons.MFR_Dogs_Skeleton:" in done.stdout


def test_macros_from_outside_includes_are_said_not_guessed(tmp_path):
    config = ('#include "\\x\\cba\\addons\\main\\script_macros_common.hpp"\n'
              'class CfgMovesBasic;\n'
              'class CfgMovesA: CfgMovesBasic {\n'
              '    skeletonName = "A_Skeleton";\n'
              '    class States { class W { file = QUOTE(PATHTOF(anims\\walk.rtm)); looped = 0; };\n'
              '        class GVAR(x) {}; };\n'
              '};\n')
    found = findings(tree(tmp_path, config))
    got = [(d.code, d.line) for d in found if d.code != "RTM707"]
    assert got == [("RTM708", 1), ("RTM708", 5), ("RTM708", 6)]
    assert "not read: GVAR is used as a macro" in found[-1].message


def test_the_library_checks_a_folder_and_answers_skeletons(tmp_path):
    from rtmschema.config.model import skeletons_for
    folder = tree(tmp_path, MOVES.replace("walk.rtm\"; looped = 0; };", "walk.rtm\"; };\n        "
                                          "class Gone { file = \"\\\\A\\\\anims\\\\gone.rtm\"; };"))
    (d,) = [d for d in rtmschema.check(folder) if d.code == "RTM701"]
    assert (Path(d.file).name, d.line, d.path) == ("config.cpp", 8, "CfgMovesA.States.Gone.file")
    ((choice, skeleton),) = skeletons_for(folder / "A" / "anims" / "walk.rtm")
    assert (choice.name, choice.chooser, choice.loc.line) == ("A_Skeleton", "CfgMovesA.skeletonName", 4)
    assert skeleton is not None and skeleton.bones == ("Pelvis", "Spine", "Spine1")


def test_a_model_cfg_outside_every_addon_is_read_too(tmp_path):
    write_tree({"anims/model.cfg": SKELETON.replace('"Spine1", "Spine"', '"Spine1"')}, tmp_path)
    assert [(d.code, d.path) for d in findings(tmp_path)] == [("RTM704", "CfgSkeletons.A_Skeleton")]


def test_a_class_defined_twice_is_reported_and_nothing_of_it_is_lost(tmp_path):
    config = MOVES + ('class CfgMovesA: CfgMovesBasic {\n'
                      '    class States { class Later { file = "\\A\\anims\\none.rtm"; }; };\n};\n')
    found = [(d.code, d.line) for d in findings(tree(tmp_path, config))]
    assert found == [("RTM710", 11), ("RTM710", 12), ("RTM701", 12)]  # CfgMovesA, States twice


@needs_addons
def test_folders_named_twice_or_nested_give_each_addon_once():
    addons = Addons.read([ADDONS / "MFR_Dogs", ADDONS, ADDONS / "MFR_Dogs"])
    assert sorted(r.prefix for r in addons.tree.roots) == ["AR_AdvancedRappelling", "MFR_Dogs"]


@pytest.mark.parametrize("patches", ["class CfgPatches { class RebalanceMod { units[] = {}; }; };\n", ""])
def test_a_folder_named_otherwise_than_its_prefix_is_found(tmp_path, patches):
    # by its CfgPatches name (the PBO's, usually), else by the rest of the path
    config = patches + MOVES.replace('"\\A\\anims\\walk.rtm"', '"RebalanceMod\\anims\\walk.rtm"')
    write_tree({"repo/config.cpp": config, "repo/model.cfg": SKELETON,
                "repo/anims/walk.rtm": {"rtm": {}}}, tmp_path)
    assert findings(tmp_path) == []
    moved = config.replace("anims\\walk.rtm", "anims\\run.rtm")
    write_tree({"repo/config.cpp": moved}, tmp_path)
    codes = sorted(d.code for d in findings(tmp_path))
    assert codes == (["RTM701", "RTM707"] if patches else ["RTM707", "RTM708"])


def test_cba_style_macros_name_classes_and_files(tmp_path):
    """The macros bigger mods use (CBA's QUOTE, DOUBLES, GVAR, QPATHTOF) from another
    addon's include, by game path."""
    write_tree({
        "addons/main/$PBOPREFIX$": "z\\ace\\addons\\main\n",
        "addons/main/config.cpp": "class CfgPatches { class ace_main { units[] = {}; }; };\n",
        "addons/main/script_mod.hpp": (
            "#define MAINPREFIX z\n#define PREFIX ace\n"
            "#define DOUBLES(var1,var2) var1##_##var2\n#define QUOTE(var1) #var1\n"
            "#define ADDON DOUBLES(PREFIX,COMPONENT)\n"
            "#define PATHTOF(var1) \\MAINPREFIX\\PREFIX\\addons\\COMPONENT\\var1\n"
            "#define QPATHTOF(var1) QUOTE(PATHTOF(var1))\n#define GVAR(var1) DOUBLES(ADDON,var1)\n"),
        "addons/gestures/$PBOPREFIX$": "z\\ace\\addons\\gestures\n",
        "addons/gestures/script_component.hpp": (
            '#define COMPONENT gestures\n#include "\\z\\ace\\addons\\main\\script_mod.hpp"\n'),
        "addons/gestures/config.cpp": (
            '#include "script_component.hpp"\n'
            "class CfgPatches { class ADDON { units[] = {}; name = QUOTE(ADDON); }; };\n"
            "class CfgGesturesMale {\n    class Default;\n    class States {\n"
            "        class GVAR(wave): Default { file = QPATHTOF(anims\\wave.rtm); looped = 0; };\n"
            "        class GVAR(point): Default { file = QPATHTOF(anims\\point.rtm); looped = 0; };\n"
            "    };\n};\n"),
        "addons/gestures/anims/wave.rtm": {"rtm": {}},
    }, tmp_path)
    found = [d for d in findings(tmp_path, select="RTM7")]
    assert [(d.code, d.path, d.line, d.column) for d in found] == [
        ("RTM701", "CfgGesturesMale.States.ace_gestures_point.file", 7, 45)]
    assert '"\\z\\ace\\addons\\gestures\\anims\\point.rtm" names no file' in found[0].message
    root = rtmschema.config.load(tmp_path / "addons" / "gestures" / "config.cpp")
    assert root.find_class("CfgPatches").find_class("ace_gestures").get("name") == "ace_gestures"


def test_a_config_named_alone_is_checked_alone(tmp_path):
    # as a pre-commit hook passes changed files: no RTM001 on a config, its own problems
    folder = tree(tmp_path, MOVES.replace("looped = 0;", "looped 0;"))
    results = check_tree([str(folder / "A" / "config.cpp"), str(folder / "A" / "model.cfg")])
    got = {Path(r.path).name: [(d.code, d.line) for d in r.diagnostics] for r in results}
    assert got == {"config.cpp": [("RTM710", 7)], "model.cfg": []}


def test_a_config_named_alone_has_its_cfgskeletons_checked(tmp_path):
    # the same RTM703..706/708 findings as when its folder is checked
    write_tree({"a/config.cpp": (
        "class CfgSkeletons {\n  class Vehicle;\n"
        '  class FromDeclared: Vehicle { skeletonInherit = "Vehicle"; skeletonBones[] = {"c", ""}; };\n'
        '  class Odd { skeletonBones[] = {"c", "a", "d"}; };\n'
        '  class Loop1 { skeletonInherit = "Loop2"; };\n  class Loop2 { skeletonInherit = "Loop1"; };\n'
        '  class Unknown { skeletonInherit = "NoSuch"; };\n};\n')}, tmp_path)
    expected = ["a/config.cpp:3:51: RTM708", "a/config.cpp:4:33: RTM704",
                "a/config.cpp:4:34: RTM706", "a/config.cpp:5:35: RTM705",
                "a/config.cpp:6:35: RTM705", "a/config.cpp:7:37: RTM703"]
    for named in ("a", str(Path("a") / "config.cpp")):
        done = cli("--show-info", named, cwd=tmp_path)
        assert [" ".join(line.split()[:2]) for line in done.stdout.splitlines()[:-1]] == expected


def test_a_symlinked_addon_folder_is_checked_with_its_configs(tmp_path):
    # modders link addons into a work folder: its configs are read as its animations are
    tree(tmp_path / "real", MOVES.replace("walk.rtm", "gone.rtm"))
    (tmp_path / "work").mkdir()
    (tmp_path / "work" / "A").symlink_to(tmp_path / "real" / "A")
    (tmp_path / "real" / "A" / "anims" / "loop").symlink_to(tmp_path / "real" / "A")

    def seen(folder: Path) -> list[tuple[str, str, str]]:
        return sorted((d.code, d.path, where(d, folder)) for d in findings(folder))

    real, linked = seen(tmp_path / "real"), seen(tmp_path / "work")
    assert [code for code, *_ in real] == ["RTM701", "RTM707"]
    assert linked == real  # the loop inside is followed no more than once either way
    addons = Addons.read([tmp_path / "work"])
    assert [r.folder for r in addons.tree.roots] == [tmp_path / "work" / "A"]
    assert sorted(addons.tree.roots[0].files) == ["anims/walk.rtm", "config.cpp", "model.cfg"]


def test_an_excluded_addon_is_read_for_its_files_but_reported_on_by_none(tmp_path):
    # B's config names an animation that is not there, and includes a file of A's by
    # game path; A is excluded: still read (B's include resolves), reported on by nothing
    tree(tmp_path / "mods")
    b_config = ('#include "\\A\\defs.hpp"\n'
                + MOVES.replace("CfgMovesA", "CfgMovesB").replace("\\A\\anims\\walk.rtm", "\\B\\gone.rtm"))
    write_tree({"A/defs.hpp": "#define UNUSED 1\n", "B/config.cpp": b_config,
                "A/anims/unused.rtm": {"rtm": {}}}, tmp_path / "mods")

    def reported(*args: str) -> dict[str, list[str]]:
        done = cli("mods", "--format", "json", *args, cwd=tmp_path)
        return {f["path"]: sorted(d["code"] for d in f["diagnostics"])
                for f in json.loads(done.stdout)["files"]}

    everything = reported()
    assert everything["mods/A/anims/unused.rtm"] == ["RTM707"]
    assert everything["mods/B/config.cpp"] == ["RTM701"]
    without_a = reported("--exclude", "A")
    assert without_a == {"mods/B/config.cpp": ["RTM701"]}  # the include resolved: no RTM71x



def test_an_addon_reached_twice_reads_its_nested_configs_once(tmp_path):
    # a config.cpp in a sub-folder belongs to the addon above it, however the folder is named
    write_tree({"addons/Foo/config.cpp": "class CfgPatches { class Foo { units[] = {}; }; };\n",
                "addons/Foo/sub/config.cpp": "class CfgPatches { class FooSub { units[] = {}; }; };\n"
                                             "class X { a = ,; };\n"}, tmp_path)
    (tmp_path / "work").mkdir()
    (tmp_path / "work" / "Foo").symlink_to(tmp_path / "addons" / "Foo")
    for named in (["addons"], ["work", "addons"], ["addons", "addons/Foo/sub"]):
        report = json.loads(cli(*named, "--format", "json", cwd=tmp_path).stdout)
        found = [(f["path"], d["code"]) for f in report["files"] for d in f["diagnostics"]]
        assert len(found) == 1 and found[0][1] == "RTM710", (named, found)
        assert sum(f["path"].endswith("config.cpp") for f in report["files"]) == 2, named


def test_problems_are_said_once_in_linear_time_over_thousands_of_configs():
    # each config's problems were checked against a set of every issue said before,
    # rebuilt for each config: quadratic (3000 tiny addons spent a third of their time there)
    def make(n):
        addons = Addons(Tree([]))
        addons._tell([Issue("RTM705", Loc("model.cfg", 1, 1), "CfgSkeletons.S", "a loop")])
        for i in range(n):  # a config, and the header it includes, said again by the next
            header = Issue("RTM710", Loc("common.hpp", 1, i % 100 + 1), "", f"e{i % 100}; hint {i}",
                           f"e{i % 100}")
            own = Issue("RTM710", Loc(f"a{i}/config.cpp", 2, 1), "A", "e; hint", "e")
            addons._once([own, own._replace(message="e; another hint"), header])
        # said by another way (a skeleton's problem), and again by a config: said once
        addons._once([Issue("RTM705", Loc("model.cfg", 1, 1), "CfgSkeletons.S", "a loop")])
        return n, addons.issues

    def check(result):
        n, issues = result
        assert len(issues) == 1 + n + 100
        assert [(i.loc.file, i.message) for i in issues[:4]] == [
            ("model.cfg", "a loop"), ("a0/config.cpp", "e; hint"), ("common.hpp", "e0; hint 0"),
            ("a1/config.cpp", "e; hint")]

    in_linear_time(make, check, 1000)


def test_game_paths_resolve_in_linear_time_over_thousands_of_addons():
    # each game path was tested against every root's prefix and alias, and one of no
    # prefix had every root's files searched: quadratic in addons
    from rtmschema.config.addon import Root

    def make(n):
        roots = [Root(Path(f"/mods/a{i}"), f"x\\mod{i}\\addons\\a{i}",
                      {"anims/walk.rtm": "anims/Walk.rtm", "config.cpp": "config.cpp",
                       f"own{i}.hpp": f"own{i}.hpp"}) for i in range(n)]
        roots.append(Root(Path("/mods/main"), "x\\mod0", {"data/main.paa": "data/main.paa"}))
        tree = Tree(roots)
        tree.add_alias("pbo_0", roots[0])
        tree.add_alias("pbo_0_twice", roots[1])
        tree.add_alias("PBO_0", roots[2])  # a name already given: the first root keeps it
        found = [tree.resolve(f"\\x\\mod{i}\\addons\\a{i}\\anims\\walk.rtm") for i in range(n)]
        others = [tree.resolve(p) for p in (
            "\\X\\MOD0\\data\\main.paa",             # the shorter prefix, when the longer one is not it
            "\\x\\mod0\\addons\\a0",                 # the prefix itself
            "pbo_0\\anims\\walk.rtm",                # by alias
            "pbo_0_twice\\config.cpp",
            f"\\elsewhere\\own{n - 1}.hpp",          # no prefix: the one root that holds it
            "\\elsewhere\\config.cpp",               # held by every root: not one
            "\\a3\\anims_f\\data\\anim\\sdr.rtm",    # the game's own
            "\\x\\mod0\\addons\\a0\\anims\\missing.rtm")]
        return n, roots, found, others

    def check(result):
        n, roots, found, others = result
        assert [(r.kind, r.root) for r in found] == [("case", roots[i]) for i in range(n)]
        assert found[0].path == Path("/mods/a0/anims/Walk.rtm")
        assert [(r.kind, r.root and r.root.folder.name, r.real) for r in others] == [
            ("found", "main", "data\\main.paa"), ("missing", "a0", ""), ("case", "a0", "anims\\Walk.rtm"),
            ("found", "a1", "config.cpp"), ("found", f"a{n - 1}", f"own{n - 1}.hpp"),
            ("outside", None, ""), ("outside", None, ""), ("missing", "a0", "")]

    in_linear_time(make, check, 300)
