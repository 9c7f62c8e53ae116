"""Configs as real mods write them (found sweeping ACE3, CBA_A3 and other public mods):
each test is a small reproduction, written here, of a construct the game accepts."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from rtmschema.checks.tree import check_tree, diagnostics
from conftest import write_tree

ROOT = Path(__file__).resolve().parent.parent

SKELETON = ('class CfgSkeletons { class A_Skeleton { skeletonBones[] = '
            '{"Pelvis", "", "Spine", "Pelvis"}; }; };\n')


def findings(*folders: Path, **kw) -> list:
    return list(diagnostics(check_tree(list(folders), **kw)))


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", "check", *args], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=120)


# A HEMTT project: the headers of another mod it includes by game path live in include/.
HEMTT_PROJECT = {
    "proj/include/x/cba/addons/main/script_macros_common.hpp": (
        "#define DOUBLES(var1,var2) ##var1##_##var2\n#define QUOTE(var1) #var1\n"
        "#define ADDON DOUBLES(PREFIX,COMPONENT)\n#define GVAR(var1) DOUBLES(ADDON,var1)\n"
        "#define PATHTOF(var1) \\MAINPREFIX\\PREFIX\\addons\\COMPONENT\\var1\n"),
    "proj/addons/a/$PBOPREFIX$": "z\\p\\addons\\a\n",
    "proj/addons/a/script_component.hpp": (
        "#define MAINPREFIX z\n#define PREFIX p\n#define COMPONENT a\n"
        '#include "\\x\\cba\\addons\\main\\script_macros_common.hpp"\n'),
    "proj/addons/a/config.cpp": (
        '#include "script_component.hpp"\n'
        "class CfgMovesBasic;\n"
        "class CfgMovesA: CfgMovesBasic {\n"
        '    skeletonName = "A_Skeleton";\n'
        "    class States {\n"
        "        class GVAR(walk) { file = QUOTE(PATHTOF(anims\\walk.rtm)); looped = 0; };\n"
        "        class GVAR(run) { file = QUOTE(PATHTOF(anims\\run.rtm)); looped = 0; };\n"
        "    };\n};\n"),
    "proj/addons/a/model.cfg": SKELETON,
    "proj/addons/a/anims/walk.rtm": {"rtm": {}},
}


@pytest.mark.parametrize("checked", ["proj", "proj/addons", "proj/addons/a"])
def test_a_hemtt_projects_include_folder_answers_game_path_includes(tmp_path, checked):
    write_tree(HEMTT_PROJECT, tmp_path)
    found = [(d.code, d.path, d.line) for d in findings(tmp_path / checked, select="RTM7")]
    assert found == [("RTM701", "CfgMovesA.States.p_a_run.file", 7)]


def test_without_the_include_folder_the_include_is_outside(tmp_path):
    write_tree({k: v for k, v in HEMTT_PROJECT.items() if "/include/" not in k}, tmp_path)
    found = [d for d in findings(tmp_path / "proj", select="RTM708") if d.path == "#include"]
    assert [(Path(d.file).name, d.line) for d in found] == [("script_component.hpp", 4)]


def test_an_include_folder_after_an_addon_in_the_walk_is_found_too(tmp_path):
    # a folder above the project checked: "addons" sorts before "include", the walk has
    # left the addon when it meets the include folder beside it
    write_tree({f"top/{k}": v for k, v in HEMTT_PROJECT.items()}, tmp_path)
    found = [(d.code, d.path) for d in findings(tmp_path / "top", select="RTM7")]
    assert found == [("RTM701", "CfgMovesA.States.p_a_run.file")]


def test_a_header_every_addon_includes_has_its_problems_said_once(tmp_path):
    # ACE3's addons/main/script_macros.hpp is included by every component's config
    header = ('#include "\\x\\cba\\addons\\main\\script_macros_common.hpp"\n'
              "oops = ;\n")
    write_tree({"m/main/$PBOPREFIX$": "z\\m\\main\n", "m/main/config.cpp": '#include "macros.hpp"\n',
                "m/main/macros.hpp": header,
                "m/a/config.cpp": '#include "\\z\\m\\main\\macros.hpp"\n',
                "m/b/config.cpp": '#include "\\z\\m\\main\\macros.hpp"\n'}, tmp_path)
    found = [(d.code, Path(d.file).name, d.line) for d in findings(tmp_path / "m", select="RTM7")]
    assert found == [("RTM708", "macros.hpp", 1), ("RTM710", "macros.hpp", 2)]


def test_a_header_two_addons_include_is_said_once_whatever_each_did_not_read(tmp_path):
    # each addon has an #include of its own not read: the hint of each differs
    uses = '#include "\\common\\macros.hpp"\n};\n'
    write_tree({"m/common/config.cpp": "class CfgPatches { class common {}; };\n",
                "m/common/macros.hpp": "class Shared { x = ; };\n",
                "m/a/config.cpp": '#include "\\A3\\a.hpp"\nclass CA {\n' + uses,
                "m/b/config.cpp": '\n\n#include "\\A3\\b.hpp"\nclass CB {\n' + uses}, tmp_path)
    found = [(d.code, Path(d.file).name, d.line, d.path) for d in findings(tmp_path / "m")
             if d.code == "RTM710"]
    assert found == [("RTM710", "macros.hpp", 1, "CA.Shared")]

# An ACE3-style component checked without the addon whose header defines its macros.
COMPONENT = (
    '#include "\\z\\ace\\addons\\main\\script_macros.hpp"\n'
    "class CfgPatches { class ADDON { author = ECSTRING(common,ACETeam);\n"
    "    PBO_URL\n    VERSION_CONFIG; units[] = {}; }; };\n"
    "class CfgMovesBasic { class ManActions {\n"
    + "".join(f"    GVAR(g{i}) = QGVAR(g{i});\n" for i in range(60))
    + "}; };\n"
    "class CfgGesturesMale { skeletonName = \"A_Skeleton\";\n"
    "  class States { class GVAR(wave) { file = \"\\A\\anims\\wave.rtm\"; };\n"
    "    class Plain { file = \"\\A\\anims\\gone.rtm\"; }; }; };\n")


def test_macro_uses_of_an_unread_include_are_not_syntax_errors_and_the_rest_is_read(tmp_path):
    write_tree({"A/config.cpp": COMPONENT, "A/model.cfg": SKELETON}, tmp_path)
    found = findings(tmp_path, select="RTM7", ignore="RTM707")
    assert not [d for d in found if d.code == "RTM710"]
    unread = [(d.line, d.column, d.message.split(";")[0]) for d in found
              if d.code == "RTM708" and "not read:" in d.message]
    assert unread[:3] == [(2, 43, "not read: ECSTRING is used as a macro, and no #include read "
                                  "defines it"),
                          (3, 5, "not read: PBO_URL is used as a macro, and no #include read "
                                 "defines it"),
                          (6, 5, "not read: GVAR is used as a macro, and no #include read "
                                 "defines it")]
    assert len(unread) == 63  # one for each statement, more than the 50 syntax errors cap
    assert "; an #include was not read (at A/config.cpp:1:1)" in found[1].message.replace(
        str(tmp_path) + "/", "")
    # past them all, the states are read: the one without a macro is checked
    assert [(d.code, d.path) for d in found if d.code == "RTM701"] == [
        ("RTM701", "CfgGesturesMale.States.Plain.file")]


def test_cli_exits_0_on_a_component_whose_macros_are_outside(tmp_path):
    write_tree({"A/config.cpp": COMPONENT.replace("gone.rtm", "wave.rtm"), "A/model.cfg": SKELETON,
                "A/anims/wave.rtm": {"rtm": {}}}, tmp_path)
    done = cli("A", "--select", "RTM7", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "RTM710" not in done.stdout


def test_cli_exits_0_on_a_config_ending_in_a_macro_of_an_include_outside(tmp_path):
    write_tree({"A/config.cpp": '#include "\\x\\y\\z.hpp"\nclass A { x = 1; };\nPBO_URL'}, tmp_path)
    done = cli("A", "--show-info", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.splitlines()[1].startswith(
        f"{Path('A') / 'config.cpp'}:3:1: RTM708 info A\\config.cpp: not read: PBO_URL is used "
        "as a macro, and no #include read defines it; the statement up to line 3 is not read")


@pytest.mark.parametrize(("config", "code"), [
    # a real syntax error stays one, include read or not
    ('#include "\\x\\y\\z.hpp"\nclass A { looped 0; };\n', "RTM710"),
    ('#include "\\x\\y\\z.hpp"\nclass A { x = ; };\n', "RTM710"),
    ('#include "\\x\\y\\z.hpp"\nclass A { class ; };\n', "RTM710"),
    # with every include read, an undefined macro is the config's error
    ("// every include read\nclass A { class GVAR(x) {}; };\n", "RTM710"),
    ("// every include read\nclass A { VERSION_CONFIG; };\n", "RTM710"),
    # only an include not read makes it a macro use
    ('#include "\\x\\y\\z.hpp"\nclass A { class GVAR(x) {}; };\n', "RTM708"),
    ('#include "missing.hpp"\nclass A { class GVAR(x) {}; };\n', "RTM708"),
    # a word alone at the end of the file or of its class, as before the next statement
    ('#include "\\x\\y\\z.hpp"\nPBO_URL', "RTM708"),
    ('#include "\\x\\y\\z.hpp"\nPBO_URL\n\n', "RTM708"),
    ('#include "\\x\\y\\z.hpp"\nclass A { x = 1; PBO_URL };\n', "RTM708"),
    ("// every include read\nPBO_URL", "RTM710"),
    ("// every include read\nclass A { x = 1; PBO_URL };\n", "RTM710"),
])
def test_what_counts_as_a_macro_use_of_an_unread_include(tmp_path, config, code):
    write_tree({"A/config.cpp": config}, tmp_path)
    found = findings(tmp_path, select="RTM708,RTM710")
    assert [d.code for d in found if d.line == 2] == [code]


_HAS_CBA = '#if __has_include("\\x\\cba\\main\\script_macros.hpp")\n'


@pytest.mark.parametrize(("config", "code"), [
    (_HAS_CBA + '#include "\\x\\cba\\main\\script_macros.hpp"\n#endif\n'
     "class A { VERSION_CONFIG; };\n", "RTM708"),
    (_HAS_CBA + "#endif\nclass A { class GVAR(x) {}; };\n", "RTM708"),
    # before it, the config's own error
    ("class A { VERSION_CONFIG; };\n" + _HAS_CBA + "#endif\n", "RTM710"),
])
def test_a_has_include_taken_as_absent_is_an_include_not_read(tmp_path, config, code):
    # RTM708's docs say so, but what the true branch would have defined was a syntax error
    write_tree({"A/config.cpp": config}, tmp_path)
    found = findings(tmp_path, select="RTM708,RTM710")
    assert [d.code for d in found if "VERSION_CONFIG" in d.message or "GVAR" in d.message] \
        == [code]


def test_has_include_of_another_addon_follows_the_checked_tree(tmp_path):
    # an optional dependency, as mods write their CfgPatches and compatibility states
    config = ('#if __has_include("\\z\\ace\\addons\\main\\script_component.hpp")\n'
              "class CfgPatches { class a { requiredAddons[] = {\"ace_main\"}; }; };\n"
              "#else\n"
              "class CfgPatches { class a { requiredAddons[] = {}; }; };\n"
              "#endif\n")
    write_tree({"A/config.cpp": config}, tmp_path)
    (absent,) = findings(tmp_path / "A", select="RTM7")
    assert (absent.code, absent.line, absent.path) == ("RTM708", 1, "#if")
    assert "taken as absent" in absent.message
    write_tree({"ace/$PBOPREFIX$": "z\\ace\\addons\\main\n", "ace/config.cpp": "x = 1;\n",
                "ace/script_component.hpp": ""}, tmp_path)
    assert findings(tmp_path, select="RTM7") == []
    import rtmschema.config
    root = rtmschema.config.load(tmp_path / "A" / "config.cpp", [tmp_path])
    assert root.find_class("CfgPatches").find_class("a").get("requiredAddons") == ["ace_main"]


def test_exec_and_eval_are_read_as_the_game_reads_them(tmp_path):
    # dialog configs compute their layout with __EXEC and __EVAL (SQF run while loading)
    from rtmschema.config.classes import parse_mapped
    from rtmschema.config.preprocess import preprocess
    (tmp_path / "config.cpp").write_text(
        "class Dialog {\n"
        "    __EXEC( _x = 0.0075;  _y = 0.01;)\n"
        "    __EXEC(_w = \"a;)\" + str 2);\n"
        "    x = __EVAL(_x * 12);\n"
        "    list[] = {__EVAL(format [\"%1,%2\", 1, 2]), 3, __EVAL(max(1, 2))};\n"
        "    after = 1;\n"
        "};\n")
    mapped, problems = preprocess(tmp_path / "config.cpp")
    root, errors = parse_mapped(mapped)
    assert (problems, errors) == ([], [])
    dialog = root.find_class("Dialog")
    assert set(dialog.members) == {"x", "list", "after"}
    assert dialog.get("x") == "__EVAL(_x * 12)"
    assert dialog.get("list") == ['__EVAL(format ["%1,%2", 1, 2])', 3, "__EVAL(max(1, 2))"]
    assert dialog.get("after") == 1


def test_addons_are_read_in_the_order_their_required_addons_give(tmp_path):
    # a compatibility addon that sorts first changes a state of the addon it requires: the
    # game loads it after that one, so its file is the one played
    write_tree({
        "m/a_compat/config.cpp": (
            'class CfgPatches { class a_compat { requiredAddons[] = {"Z_Main"}; }; };\n'
            "class CfgMovesBasic;\nclass CfgMovesMaleSdr: CfgMovesBasic { class States {\n"
            '    class z_Walk { file = "\\a_compat\\anims\\walk2.rtm"; }; }; };\n'),
        "m/a_compat/anims/walk2.rtm": {"rtm": {}},
        "m/z_main/config.cpp": (
            'class CfgPatches { class z_main { requiredAddons[] = {"A3_Anims_F"}; }; };\n'
            "class CfgMovesBasic;\nclass CfgMovesMaleSdr: CfgMovesBasic { class States {\n"
            '    class z_Walk { file = "\\A3\\anims_f\\data\\anim\\walk.rtm"; looped = 1; }; }; };\n'),
    }, tmp_path)
    assert findings(tmp_path / "m", select="RTM7") == []


def test_a_handanim_left_as_a_macro_use_is_said_so_not_called_outside(tmp_path):
    # as LS and other CBA-based weapon mods write it, checked without CBA's macros
    write_tree({"W/config.cpp": (
        '#include "\\x\\cba\\addons\\main\\script_macros_common.hpp"\n'
        "class CfgWeapons { class Rifle_Base_F; class W_Gun: Rifle_Base_F {\n"
        '    handAnim[] = {"OFP2_ManSkeleton", QPATHTOF(anims\\gun_handanim.rtm)}; }; };\n')},
        tmp_path)
    found = [d for d in findings(tmp_path, select="RTM708") if d.path != "#include"]
    assert [(d.path, d.line, d.column) for d in found] == [("CfgWeapons.W_Gun.handAnim[1]", 3, 39)]
    assert found[0].message == ("QPATHTOF(anims\\gun_handanim.rtm) is a macro use that was not "
                                "expanded (no #define of it was read); not checked")


def test_a_skeleton_a_config_defines_is_known_and_checked_against(tmp_path):
    # DayZ-era animation addons define their creatures' skeletons in config.cpp, as the
    # game's own animation configs do, not in a model.cfg
    write_tree({
        "D/config.cpp": (
            "class CfgSkeletons {\n"
            "    class Default { isDiscrete = 1; skeletonInherit = \"\"; skeletonBones[] = {}; };\n"
            "    class D_Skeleton: Default { isDiscrete = 0;\n"
            '        skeletonBones[] = {"Hips", "", "spine", "Hips", "tail", "Hips",}; };\n'
            "};\n"
            'class CfgMovesD { skeletonName = "D_Skeleton";\n'
            '    class States { class Bark { file = "\\D\\bark.rtm"; looped = 0; }; }; };\n'),
        "D/bark.rtm": {"rtm": {"bones": ["Hips", "spine", "tail", "wing"]}},
    }, tmp_path)
    found = [(d.code, d.message.split(" (")[0]) for d in findings(tmp_path, select="RTM4,RTM7")]
    assert found == [("RTM401", "'wing' is not a bone of the skeleton 'D_Skeleton'")]


def test_after_the_syntax_error_cap_the_unread_rest_is_not_also_unclosed(tmp_path):
    from rtmschema.config.classes import MAX_ERRORS, parse_mapped
    from rtmschema.config.preprocess import preprocess
    (tmp_path / "config.cpp").write_text(
        "class A {\n  class B {\n" + "    x 1;\n" * (MAX_ERRORS + 5) + "  };\n};\n")
    mapped, _ = preprocess(tmp_path / "config.cpp")
    _, errors = parse_mapped(mapped)
    assert len(errors) == MAX_ERRORS + 1
    assert errors[-1].reason == f"{MAX_ERRORS} syntax errors; the rest of the config is not read"


def test_an_hpp_named_alone_is_read_where_its_config_includes_it(tmp_path):
    # a pre-commit hook or an editor passes the changed CfgMoves.hpp: its macros come from
    # the config.cpp that includes it
    write_tree({
        "A/config.cpp": '#define GVAR(x) A_##x\nclass CfgMovesBasic;\n#include "CfgMoves.hpp"\n'
                        "oops 1;\n",
        "A/CfgMoves.hpp": ("class CfgMovesA: CfgMovesBasic { class States {\n"
                           "    class GVAR(walk) { looped 0; };\n"
                           "    class GVAR(run) { looped = 0; }; }; };\n"),
    }, tmp_path)
    results = check_tree([str(tmp_path / "A" / "CfgMoves.hpp")])
    assert [(Path(r.path).name, [(d.code, d.line, d.path) for d in r.diagnostics])
            for r in results] == [("CfgMoves.hpp", [("RTM710", 2, "CfgMovesA.States.A_walk")])]
    done = cli(str(Path("A") / "CfgMoves.hpp"), cwd=tmp_path)
    assert done.returncode == 1 and done.stdout.splitlines()[0].startswith(
        "A/CfgMoves.hpp:2:31: RTM710 error CfgMovesA.States.A_walk: expected '='")


def test_a_link_to_an_hpp_named_alone_is_read_through_the_real_config(tmp_path):
    # the link is outside the addon: the config.cpp beside its target includes it, and the
    # findings are said under the name the user gave
    write_tree({"a/config.cpp": '#include "\\A3\\x.hpp"\nclass C1 {\n#include "twice.hpp"\n};\n',
                "a/twice.hpp": "class Twice { y = ; };\n"}, tmp_path)
    (tmp_path / "link.hpp").symlink_to(Path("a") / "twice.hpp")
    done = cli("--show-info", "link.hpp", cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert done.stdout.splitlines()[0] == (  # the other files named as the user names them
        "link.hpp:1:19: RTM710 error C1.Twice: expected a value, found ';'; an #include was "
        f"not read (at {Path('a') / 'config.cpp'}:1:1)")


def test_an_hpp_named_alone_is_read_alone_when_its_config_stops_before_it(tmp_path):
    from rtmschema.config.classes import MAX_ERRORS, MAX_UNREAD
    bad = "bad bad;\n" * (MAX_ERRORS + 5)
    bomb = "".join(f"#define M{i} M{i - 1}\n" for i in range(1, 80)) + "class B { x = M79; };\n"
    hpp = "class InHpp { x = ; };\nclass Uses { PROP };\n"
    write_tree({"capped/config.cpp": bad + '#include "a.hpp"\n', "capped/a.hpp": hpp,
                "bomb/config.cpp": '#include "a.hpp"\n' + bomb, "bomb/a.hpp": hpp,
                # the cap after it: read through the config, whose macro it uses
                "after/config.cpp": '#define PROP y = 1;\n#include "a.hpp"\n' + bad,
                "after/a.hpp": hpp,
                # and past MAX_UNREAD macro uses before it, told by a line after the cap's
                "untold/config.cpp": ('#include "\\A3\\x.hpp"\n'
                                      + "VERSION_CONFIG;\n" * (MAX_UNREAD + 5)
                                      + '#define PROP y = 1;\n#include "a.hpp"\n'
                                      + "x = ;\n" * MAX_ERRORS),
                "untold/a.hpp": hpp}, tmp_path)
    for folder, count in (("capped", 2), ("bomb", 2), ("after", 1), ("untold", 1)):
        results = check_tree([str(tmp_path / folder / "a.hpp")])
        assert [(Path(r.path).name, [(d.code, d.line, d.column) for d in r.diagnostics][:1],
                 len(r.diagnostics)) for r in results] == [("a.hpp", [("RTM710", 1, 19)], count)]
    done = cli("--show-info", "a.hpp", cwd=tmp_path / "capped")
    assert done.returncode == 1 and done.stdout.splitlines()[0] == (
        "a.hpp:1:19: RTM710 error InHpp: expected a value, found ';'")


def test_the_includes_of_an_aborted_config_are_not_counted_clean(tmp_path):
    bomb = "".join(f"#define M{i} M{i - 1}\n" for i in range(1, 80)) + "class B { x = M79; };\n"
    write_tree({"bomb/config.cpp": '#include "a.hpp"\n' + bomb,
                "bomb/a.hpp": "class InHpp { x = ; };\n"}, tmp_path)
    results = check_tree([str(tmp_path / "bomb")])
    assert [(Path(r.path).name, [d.code for d in r.diagnostics]) for r in results] == [
        ("config.cpp", ["RTM710"])]


def test_only_a_hemtt_projects_include_folder_answers_and_only_its_own_addons(tmp_path):
    uses = 'class CfgPatches { class a { units[] = {}; }; };\n#include "\\x.hpp"\nFOO;\n'
    write_tree({
        # a folder named include with no addons/ beside it is no project's
        "t10/mod/a/config.cpp": uses, "t10/tools/deep/include/x.hpp": "class Broken { x = ; };\n",
        # a project whose addons/ does not hold the checked folder
        "t8/addons/.keep": "", "t8/include/x.hpp": "class Broken { x = ; };\n",
        "t8/other/mod/a/config.cpp": uses,
        # two projects checked together: each addon reads its own project's include/
        "p1/addons/a/config.cpp": uses, "p1/include/x.hpp": "#define FOO class P1 {}\n",
        "p2/addons/b/config.cpp": uses, "p2/include/x.hpp": "#define FOO class P2 {}\n",
    }, tmp_path)
    for checked in ("t10", "t8/other/mod", "t8/other"):
        found = findings(tmp_path / checked)
        assert [(d.code, Path(d.file).name) for d in found] == [
            ("RTM708", "config.cpp"), ("RTM708", "config.cpp")], checked  # the #include, FOO
    from rtmschema.config.model import Addons
    addons = Addons.read([tmp_path / "p1", tmp_path / "p2"])
    assert addons.issues == [] and sorted(c.name for c in addons.root.classes()) == [
        "CfgPatches", "P1", "P2"]


def test_a_skeleton_inheriting_a_class_only_declared_is_outside_not_unknown(tmp_path):
    # a model.cfg that declares the base skeletons another model.cfg (the game's, a parent
    # folder's) defines: 'class Vehicle;'
    write_tree({
        "V/config.cpp": ('class CfgMovesBasic;\nclass CfgMovesV: CfgMovesBasic { skeletonName = '
                         '"V_Skeleton";\n  class States { class Open { file = "\\V\\open.rtm"; }; }; };\n'),
        "V/model.cfg": ("class CfgSkeletons {\n    class Vehicle;\n    class V_Skeleton: Vehicle {\n"
                        '        skeletonInherit = "Vehicle";\n'
                        '        skeletonBones[] = {"door", ""}; };\n};\n'),
        "V/open.rtm": {"rtm": {"bones": ["door", "wheel"]}},
    }, tmp_path)
    found = [(d.code, d.line) for d in findings(tmp_path, select="RTM4,RTM7")]
    assert found == [("RTM708", 4)]  # and no RTM401 for 'wheel': the skeleton is not known
    (outside,) = [d for d in findings(tmp_path, select="RTM708")]
    assert "is declared here (class Vehicle;) but defined outside the checked tree" in outside.message


def test_an_include_with_a_leading_slash_is_a_game_path_never_a_path_of_this_machine(tmp_path):
    # '/x/cba/...' is how some mods write '\x\cba\...'; '/etc/...' must not be read from the host
    host = tmp_path / "host.hpp"
    host.write_text("class FromTheHost {};\n")
    write_tree({"A/config.cpp": (f'#include "/x/cba/addons/main/script_macros_common.hpp"\n'
                                 f'#include "{host}"\nclass X {{}};\n')}, tmp_path)
    results = check_tree([tmp_path / "A"], select="RTM7")
    assert [Path(r.path).name for r in results] == ["config.cpp"]
    assert [(d.code, d.line) for d in results[0].diagnostics] == [("RTM708", 1), ("RTM708", 2)]


def test_the_unread_macro_uses_told_are_bounded(tmp_path, monkeypatch):
    from rtmschema.config import classes
    from rtmschema.config.classes import parse_mapped
    from rtmschema.config.preprocess import preprocess
    monkeypatch.setattr(classes, "MAX_UNREAD", 3)
    (tmp_path / "config.cpp").write_text("".join(f"GVAR(g{i}) = 1;\n" for i in range(10))
                                         + "after = 2;\n")
    mapped, _ = preprocess(tmp_path / "config.cpp")
    root, errors = parse_mapped(mapped, macros_missing=True)
    assert [(e.code, e.line) for e in errors] == [("RTM708", 1), ("RTM708", 2), ("RTM708", 3),
                                                  ("RTM708", 4)]
    assert errors[-1].reason == ("7 more statements not read for a macro use are not told "
                                 "(the first 3 are)")
    assert root.get("after") == 2  # and the rest is read


def test_an_include_loop_is_no_unread_include_and_gives_no_hint(tmp_path):
    # a loop names a file being read: its macros are defined, so neither a hint "an
    # #include was not read" on errors elsewhere nor macro uses taken for granted
    write_tree({"A/config.cpp": '#include "self.hpp"\nclass C1 {\n#include "twice.hpp"\n};\n',
                "A/self.hpp": 'class InHpp { x = 1; };\n#include "self.hpp"\n',
                "A/twice.hpp": "class Twice { y = ; };\nGVAR(z) = 1;\n"}, tmp_path)
    found = [(d.code, d.path, d.message) for d in findings(tmp_path, select="RTM71")]
    assert [f[:2] for f in found] == [("RTM711", "#include"), ("RTM710", "C1.Twice"),
                                      ("RTM710", "C1")]
    assert not [f for f in found if "not read" in f[2]]


def test_an_unreadable_include_is_an_unread_one(tmp_path):
    from rtmschema.config.preprocess import Preprocessor, relative_resolver

    (tmp_path / "bin.hpp").write_bytes(b"\0raP")
    (tmp_path / "self.hpp").write_text('#include "self.hpp"\n')
    pre = Preprocessor(relative_resolver)
    pre.run(tmp_path / "config.cpp", '#include "bin.hpp"\n#include "self.hpp"\n#include "gone.hpp"\n')
    assert [(p.code, p.loc.line) for p in pre.unread] == [("RTM710", 1), ("RTM711", 3)]


def test_a_file_given_as_an_eval_is_said_to_be_one_not_an_undefined_macro(tmp_path):
    write_tree({"a/config.cpp": (
        "class CfgPatches { class a { units[] = {}; requiredAddons[] = {}; }; };\n"
        "class CfgMovesBasic;\n"
        "class CfgMovesMaleSdr: CfgMovesBasic { class States {\n"
        '    class S { file = __EVAL("\\a\\b.rtm"); };\n'
        "    class T { file = GVAR(x); };\n"
        "}; };\n")}, tmp_path)
    told = {(d.line, d.message) for d in findings(tmp_path) if d.code == "RTM708"}
    assert told == {
        (4, '__EVAL("\\a\\b.rtm") is an __EVAL value, which the game works out as it loads the '
            'config; not checked'),
        (5, "GVAR(x) is a macro use that was not expanded (no #define of it was read); not checked")}


def test_a_relative_include_climbs_no_further_than_the_addons_beside_it(tmp_path):
    """``..\\main\\macros.hpp`` reads the mod's other addon, named or not; a relative include
    that climbs out of the mod's folder of addons names no file of this machine."""
    write_tree({
        "secret.hpp": "root:x:0:0:root:/root:/bin/bash\n",  # not a config: an error if read
        "mod/addons/a/config.cpp": (
            "class CfgPatches { class a { units[] = {}; requiredAddons[] = {}; }; };\n"
            '#include "..\\..\\..\\secret.hpp"\n'
            '#include "..\\main\\macros.hpp"\n'
            "class X { v = M; };\n"),
        "mod/addons/main/config.cpp": "class CfgPatches { class main { units[] = {}; requiredAddons[] = {}; }; };\n",
        "mod/addons/main/macros.hpp": "#define M 1\n",
    }, tmp_path)
    for checked in (tmp_path / "mod" / "addons", tmp_path / "mod" / "addons" / "a"):
        found = findings(checked)
        assert [(d.code, d.line, Path(d.file).name) for d in found] == [("RTM708", 2, "config.cpp")]
        assert "is outside the checked tree; not read" in found[0].message
    run = cli("--show-info", "mod/addons/a", cwd=tmp_path)
    assert "secret.hpp" not in run.stdout.replace('"..\\..\\..\\secret.hpp"', "")
    assert run.stdout.endswith("2 files checked, 1 clean: 0 errors, 0 warnings, 1 info\n")


def test_what_comes_before_the_first_unread_include_is_not_blamed_on_it(tmp_path):
    # the hint went on every error, and a word before the #include was taken for its macro
    write_tree({"A/config.cpp": ('class A { x = ; };\nFOO;\n'
                                 'class Outer {\n#include "\\x\\y.hpp"\n};\n'
                                 'class B { y = ; };\nBAR;\n')}, tmp_path)
    done = cli("A", "--show-info", cwd=tmp_path)
    config = Path("A") / "config.cpp"
    hint = f"; an #include was not read (at {config}:4:1)"
    assert done.returncode == 1 and done.stdout.splitlines()[:-1] == [
        f"{config}:1:15: RTM710 error A: expected a value, found ';'",
        f"{config}:2:4: RTM710 error A\\config.cpp: expected '=' after 'FOO', found ';'",
        f"{config}:4:1: RTM708 info #include: #include \"\\x\\y.hpp\" is outside the checked "
        "tree; not read (macros it defines stay undefined)",
        f"{config}:6:15: RTM710 error B: expected a value, found ';'{hint}",
        f"{config}:7:1: RTM708 info A\\config.cpp: not read: BAR is used as a macro, and no "
        f"#include read defines it; the statement up to line 7 is not read{hint}"]


def test_a_config_that_stops_says_what_it_did_not_read_and_counts_none_of_it_clean(tmp_path):
    # the files such a config includes got no finding: one past the syntax errors' cap
    # was even counted clean, unread
    bomb = "".join(f"#define M{i} M{i - 1}\n" for i in range(1, 80)) + "class B { x = M79; };\n"
    write_tree({"bomb/config.cpp": '#include "a.hpp"\n' + bomb + '#include "b.hpp"\n',
                "bomb/a.hpp": "class InA { x = ; };\n", "bomb/b.hpp": "class InB { x = ; };\n",
                "capped/config.cpp": ('#include "a.hpp"\n' + "bad bad;\n" * 55
                                      + '#include "b.hpp"\n#include "c.hpp"\n'),
                "capped/a.hpp": "class InA { x = 1; };\n",
                "capped/b.hpp": "class InB { x = ; };\n", "capped/c.hpp": ""}, tmp_path)
    done = cli("--show-info", "bomb", "capped", cwd=tmp_path)
    lines = done.stdout.splitlines()
    assert done.returncode == 1 and [line for line in lines if "not read" in line] == [
        f"{Path('bomb') / 'config.cpp'}:81:15: RTM710 error macro: macros nest deeper than 64 "
        "(at 'M15'); expansion stopped; bomb\\config.cpp is not read, nor the files it includes "
        "(bomb\\a.hpp)",
        f"{Path('capped') / 'config.cpp'}:51:5: RTM710 error capped\\config.cpp: 50 syntax errors; "
        "the rest of the config is not read, nor the files it includes after this "
        "(capped\\b.hpp, capped\\c.hpp)"]
    # checked: the two configs and capped/a.hpp, read before the cap (the one clean)
    assert lines[-1] == "3 files checked, 1 clean: 52 errors, 0 warnings, 0 info"


def test_a_header_included_twice_is_named_once_by_a_config_that_stops(tmp_path):
    bomb = "".join(f"#define A{i} A{i - 1} A{i - 1}\n" for i in range(1, 41))
    write_tree({"dup/config.cpp": '#include "a.hpp"\n#include "a.hpp"\n#define A0 x\n' + bomb
                + "class M { v = A40; };\n", "dup/a.hpp": "class X {};\n"}, tmp_path)
    (stop,) = [i for i in check_tree([str(tmp_path / "dup")])[0].diagnostics if "not read" in i.message]
    assert stop.message.endswith("; dup\\config.cpp is not read, nor the files it includes (dup\\a.hpp)")


def test_a_config_past_the_size_limit_is_said_not_counted_clean(tmp_path, monkeypatch):
    # a config too large for MAX_OUTPUT_CHARS stopped without a word, and was clean
    from rtmschema.config import preprocess
    monkeypatch.setattr(preprocess, "MAX_OUTPUT_CHARS", 1000)
    write_tree({"A/config.cpp": '#include "a.hpp"\n' + "class C { x = 1; };\n" * 100,
                "A/a.hpp": "class InA { x = ; };\n"}, tmp_path)
    results = check_tree([str(tmp_path / "A")])
    assert [(Path(r.path).name, [(d.code, d.line, d.message) for d in r.diagnostics])
            for r in results] == [("config.cpp", [(
                "RTM710", 50, "the config is more than 1000 characters, its includes and macros "
                              "expanded; reading stopped; A\\config.cpp is not read, nor the files "
                              "it includes (A\\a.hpp)")])]


def test_a_header_one_config_stops_before_is_checked_where_another_reads_it(tmp_path):
    header = '#include "\\B\\common.hpp"\n'
    write_tree({"A/config.cpp": "bad bad;\n" * 55 + header, "B/config.cpp": header,
                "B/common.hpp": "class Common { x = ; };\n"}, tmp_path)
    results = check_tree([str(tmp_path)])
    assert [(Path(r.path).relative_to(tmp_path).as_posix(), len(r.diagnostics))
            for r in results] == [("A/config.cpp", 51), ("B/common.hpp", 1),
                                  ("B/config.cpp", 0)]
    assert results[0].diagnostics[-1].message.endswith(
        "the rest of the config is not read, nor the files it includes after this "
        "(B\\common.hpp)")
