"""Addon folders laid out and written as modders write them, checked through the CLI:
the findings are exactly the deviations planted, each once, at its file:line:column.
The animations are written with rtmschema's own writer; the configs are small
reproductions, written here, of constructs read in public mods and the BI wiki."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

import rtmschema
from rtmschema.animation import Animation
from rtmschema.skeleton import Skeleton
from conftest import tree_env

#: The bones of the game's man skeleton, as a character animation holds them.
MAN = Skeleton.builtin("OFP2_ManSkeleton").bones


def rtm(bones: tuple[str, ...] = MAN, frames: int = 3) -> bytes:
    """A still animation of ``bones``, in the plain format."""
    transforms = np.tile(np.eye(4, 3, dtype=np.float32), (frames, len(bones), 1, 1))
    return rtmschema.dumps(Animation(tuple(bones), np.linspace(0, 1, frames,
                                                               dtype=np.float32), transforms))


def write(tree: dict[str, str | bytes], folder: Path) -> None:
    for name, content in tree.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8", newline="\n")


def check(folder: Path, *args: str) -> list[tuple[str, str, str]]:
    """(file:line:column relative to ``folder``, code, message) of every finding, info too."""
    done = subprocess.run([sys.executable, "-m", "rtmschema", "check", "--show-info",
                           "--format", "json", *args, "."], cwd=folder, env=tree_env(),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode in (0, 1), done.stderr
    assert done.stderr == ""
    out = []
    for result in json.loads(done.stdout)["files"]:
        assert "error" not in result, result
        for d in result["diagnostics"]:
            where = Path(d.get("file", result["path"])).as_posix()
            if d.get("line") is not None:
                where += f":{d['line']}:{d['column']}"
            out.append((where, d["code"], d["message"]))
    return out


def codes(found: list[tuple[str, str, str]]) -> list[tuple[str, str]]:
    return [(where, code) for where, code, _ in found]


# --- model.cfg skeletons -------------------------------------------------------------------

# The BI wiki's CfgSkeletons example ("Howto Model Config"): ``class Vehicle: Default {};``
# a skeleton class inheriting another by class takes its bones. A character mod's model.cfg
# declares the game's skeleton and inherits it to set its own pivotsModel.
MAN_BY_CLASS = {
    "mych/$PBOPREFIX$": "mych\n",
    "mych/config.cpp": (
        "class CfgMovesMaleSdr;\n"
        "class CfgMovesMyMan: CfgMovesMaleSdr {\n"
        '    skeletonName = "MyMan_Skeleton";\n'
        "    class States {\n"
        "        class AmovPercMstpSnonWnonDnon;\n"
        '        class mych_idle: AmovPercMstpSnonWnonDnon { file = "\\mych\\anims\\idle.rtm"; };\n'
        "    };\n};\n"
        "class CfgMovesMyDog: CfgMovesMyMan {\n"
        '    skeletonName = "MyDog_Skeleton";\n'
        "    class States {\n"
        '        class mych_dog_sit { file = "\\mych\\anims\\dog.rtm"; };\n'
        "    };\n};\n"),
    "mych/model.cfg": (
        "class CfgSkeletons {\n"
        '    class Default { isDiscrete = 1; skeletonInherit = ""; skeletonBones[] = {}; };\n'
        "    class OFP2_ManSkeleton;\n"
        "    class MyMan_Skeleton: OFP2_ManSkeleton {\n"
        '        pivotsModel = "A3\\anims_f\\data\\skeleton\\SkeletonPivots.p3d";\n'
        "    };\n"
        "    class Dog_F_Skeleton;\n"
        "    class MyDog_Skeleton: Dog_F_Skeleton {};\n"
        "};\n"),
    "mych/anims/idle.rtm": rtm(MAN + ("NotABone",)),
    "mych/anims/dog.rtm": rtm(("tail", "Pelvis")),
}


def test_a_skeleton_inheriting_the_games_by_class_has_its_bones(tmp_path):
    # it had none: every bone of every animation played with it was "not a bone" (103)
    write(MAN_BY_CLASS, tmp_path)
    found = check(tmp_path)
    assert codes(found) == [("mych/anims/idle.rtm", "RTM401"),  # the dog's is not known
                            ("mych/model.cfg:8:11", "RTM708")]
    assert found[0][2].startswith("'NotABone' is not a bone of the skeleton 'MyMan_Skeleton'")
    assert found[1][2] == ("'MyDog_Skeleton' inherits class 'Dog_F_Skeleton', declared here "
                           "(class Dog_F_Skeleton;) but defined outside the checked tree; its "
                           "bones are not known, so the skeleton is not checked against")


# --- the parser's one-match reading of ``name = value;`` ----------------------------------

PIECES = ['x', ' ', '=', ';', '"', '""', 'a b', '\n', '}', '{', ',', '1', '-0.5e3', '0x1F',
          '__EVAL(1+2)', '__EVAL', '\\my\\anims\\a.rtm', '+=', '[]', '\t', 'class', 'true']


def _members(text: str) -> tuple[list, list]:
    from rtmschema.config.classes import Property, parse_mapped
    from rtmschema.config.preprocess import Preprocessor, relative_resolver
    mapped = Preprocessor(relative_resolver).run(Path("c.cpp"), text)
    root, errors = parse_mapped(mapped, path="c.cpp")
    cls = root.find_class("C")
    props = [(p.name, p.value, p.append, p.loc, p.value_loc, p.item_positions)
             for p in (cls.members.values() if cls is not None else ()) if isinstance(p, Property)]
    return props, [(e.reason, e.loc) for e in errors]


def test_a_value_read_in_one_match_is_read_as_the_full_reading_reads_it(monkeypatch):
    # the one-match reading made a config of 5,000 states read in 1.6 s, not 2.3: it must
    # take exactly what the statement's full reading takes, and leave it everything else
    import random
    from rtmschema.config import classes
    rng = random.Random(5)
    texts = ["class C {\n  v" + rng.choice(["", " = ", "=", " =\n  "])
             + "".join(rng.choice(PIECES) for _ in range(rng.randint(1, 4)))
             + rng.choice([";", " ;", "\n;", ""]) + "\n  w = 2;\n};\n" for _ in range(3000)]
    fast = [_members(t) for t in texts]
    monkeypatch.setattr(classes, "_SCALAR", classes.re.compile(r"(?!)"))
    assert [_members(t) for t in texts] == fast
    assert sum(1 for props, errors in fast if not errors and len(props) == 2) > 300


# A mod's units addon inherits the skeleton its core addon's model.cfg defines (pboProject's
# "chained model.cfgs" of its wiki page are the same idea within one addon): the units addon
# sorts first, and its model.cfg was read before the core's, so the skeleton it inherits was
# "defined outside the checked tree" (RTM703 without the declaration), and not checked.
def test_a_skeleton_inherits_one_a_model_cfg_read_after_its_own_defines(tmp_path):
    write({"a_units/config.cpp": (
               "class CfgPatches { class a_units { requiredAddons[] = {\"z_core\"}; }; };\n"
               "class CfgMovesBasic;\n"
               "class CfgMovesHeavy: CfgMovesBasic {\n"
               '    skeletonName = "Heavy_Skeleton";\n'
               '    class States { class h_idle { file = "\\a_units\\anims\\idle.rtm"; }; };\n'
               "};\n"
               "class CfgMovesHeavy2: CfgMovesHeavy {\n"
               '    skeletonName = "Heavy2_Skeleton";\n'
               '    class States { class h2_idle { file = "\\a_units\\anims\\idle.rtm"; }; };\n'
               "};\n"),
           "a_units/model.cfg": (
               "class CfgSkeletons {\n"
               "    class Core_Skeleton;\n"
               '    class Heavy_Skeleton { skeletonInherit = "Core_Skeleton"; '
               'skeletonBones[] = {"armor", "spine"}; };\n'
               "    class Heavy2_Skeleton: Core_Skeleton {};\n"
               "};\n"),
           "a_units/anims/idle.rtm": rtm(("pelvis", "spine", "armor", "NotABone")),
           "z_core/config.cpp": "class CfgPatches { class z_core { units[] = {}; }; };\n",
           "z_core/model.cfg": (
               "class CfgSkeletons { class Core_Skeleton { skeletonBones[] = "
               '{"pelvis", "", "spine", "pelvis"}; }; };\n')}, tmp_path)
    found = check(tmp_path)
    assert [(where, code) for where, code, _ in found] == [("a_units/anims/idle.rtm", "RTM401")] * 3
    assert [m.split(" (")[0] for _, _, m in found] == [
        "'armor' is not a bone of the skeleton 'Heavy2_Skeleton'",  # Core_Skeleton's bones
        "'NotABone' is not a bone of the skeleton 'Heavy_Skeleton'",
        "'NotABone' is not a bone of the skeleton 'Heavy2_Skeleton'"]


# --- prefixes ------------------------------------------------------------------------------

# The BI wiki's "PBOPREFIX" page: "When using Mikero's Tools to pack PBOs you can use a file
# called pboprefix.txt ... PBO Manager require to use $prefix$ filename instead" (pboman3's
# docs/prefix_files.md lists both names too). The folder is named otherwise, as a
# repository's source folder often is.
def test_the_prefix_files_of_mikeros_tools_and_pbo_manager_give_the_prefix(tmp_path):
    for name in ("pboprefix.txt", "$PREFIX$", "$PBOPREFIX$.txt"):
        folder = tmp_path / name.strip("$").replace(".", "_")
        write({f"anims_src/{name}": "my\\anims\n",
               "anims_src/config.cpp": (
                   "class CfgPatches { class my_anims_patch { units[] = {}; }; };\n"
                   "class CfgMovesMaleSdr { class States {\n"
                   '    class my_a { file = "\\my\\anims\\data\\a.rtm"; };\n'
                   '    class my_b { file = "\\my\\anims\\data\\b.rtm"; };\n'
                   "}; };\n"),
               "anims_src/data/a.rtm": rtm()}, folder)
        # b is missing; a is found and checked (not "outside", not unused)
        assert codes(check(folder)) == [("anims_src/config.cpp:4:25", "RTM701")], name


# --- syntax errors: one each, and nothing after them lost ---------------------------------

# The game's log of configs it reads unbinarised (RPT excerpts on pastebin, e.g. w4Qq6ebb,
# 9GG0eXtn): "File ...config.cpp, line 324: '/CfgVehicles/.../phareG01.size': Missing ';' at
# the end of line", and it reads on. The statement after the one missing its ';' was skipped
# with it: its state's file was never resolved, its animation said unused.
def test_a_semicolon_missing_at_the_end_of_a_line_loses_nothing_after_it(tmp_path):
    write({"ms/config.cpp": (
               "class CfgMovesBasic;\n"
               "class CfgMovesMaleSdr: CfgMovesBasic {\n"
               "    class States {\n"
               "        class AmovPercMstpSnonWnonDnon;\n"
               "        class ms_a: AmovPercMstpSnonWnonDnon {\n"
               "            speed = 0.5\n"
               '            file = "\\ms\\anims\\a.rtm";\n'
               "        };\n"
               "        class ms_b: AmovPercMstpSnonWnonDnon {\n"
               '            InterpolateTo[] = {"Unconscious", 0.02}\n'
               '            file = "\\ms\\anims\\b.rtm";\n'
               "        };\n"
               "        class ms_c: AmovPercMstpSnonWnonDnon {\n"
               '            file = "\\ms\\anims\\c.rtm"\n'
               "        }\n"
               '        class ms_d: ms_c { file = "\\ms\\anims\\d.rtm"; };\n'
               "        class ms_e: ms_c { speed = 1 looped = 0; };\n"  # not at a line's end
               '        class ms_f: ms_c { file = "\\ms\\anims\\missing.rtm"; };\n'
               "    };\n};\n"),
           **{f"ms/anims/{x}.rtm": rtm() for x in "abcd"}}, tmp_path)
    found = check(tmp_path)
    assert codes(found) == [("ms/config.cpp:6:24", "RTM710"), ("ms/config.cpp:10:52", "RTM710"),
                            ("ms/config.cpp:15:10", "RTM710"), ("ms/config.cpp:17:44", "RTM710"),
                            ("ms/config.cpp:18:35", "RTM701")]
    assert [m for _, _, m in found[:4]] == [
        "expected ';' after the value of 'speed', found 'file'",
        "expected ';' after the value of 'InterpolateTo', found 'file'",
        "expected ';' after '}' closing class 'ms_c', found 'class'",
        "expected ';' after the value of 'speed', found '='"]


# A class header the game cannot read (C++'s ``class B: public A``, a base left out): the
# class was skipped with its body, so every class deriving from it said its base was
# undefined (the cascade of f744ef1's undefined base, from a typo) and its animation unused.
def test_a_broken_class_header_is_one_error_and_its_body_is_read(tmp_path):
    write({"hs/config.cpp": (
               "class CfgMovesBasic;\n"
               "class CfgMovesMaleSdr: CfgMovesBasic {\n"
               "    class States {\n"
               "        class AmovPercMstpSnonWnonDnon;\n"
               "        class hs_a: public AmovPercMstpSnonWnonDnon {\n"
               '            file = "\\hs\\anims\\a.rtm";\n'
               "        };\n"
               '        class hs_b: hs_a { file = "\\hs\\anims\\b.rtm"; };\n'
               "        class hs_c: {\n"
               '            file = "\\hs\\anims\\c.rtm";\n'
               "        };\n"
               '        class hs_d: hs_c { file = "\\hs\\anims\\missing.rtm"; };\n'
               "        class hs_e: hs_c;\n"  # nothing to read: the statement is skipped
               '        class hs_f: hs_c { file = "\\hs\\anims\\d.rtm"; };\n'
               "    };\n};\n"),
           **{f"hs/anims/{x}.rtm": rtm() for x in "abcd"}}, tmp_path)
    found = check(tmp_path)
    assert [(where, code, message) for where, code, message in found] == [
        ("hs/config.cpp:5:27", "RTM710",
         "expected '{' to open class 'hs_a', found 'AmovPercMstpSnonWnonDnon'"),
        ("hs/config.cpp:9:21", "RTM710", "expected a base class name, found '{'"),
        ("hs/config.cpp:12:35", "RTM701", '"\\hs\\anims\\missing.rtm" names no file: the addon '
                                          f'"hs" ({Path("hs")}) has none there'),
        ("hs/config.cpp:13:25", "RTM710", "expected '{' to open class 'hs_e', found ';'")]


# A string or an array left open: the reading went on to the next line's ';' (losing the
# statement there) or past the class's '}' (the states after it read as members of this one,
# the moves class "not closed"): four mistakes gave every animation after them as unused.
def test_a_string_or_array_left_open_ends_its_statement_not_the_ones_after(tmp_path):
    write({"us/config.cpp": (
               "class CfgMovesBasic;\n"
               "class CfgMovesMaleSdr: CfgMovesBasic {\n"
               "    class States {\n"
               "        class AmovPercMstpSnonWnonDnon;\n"
               "        class us_a: AmovPercMstpSnonWnonDnon {\n"
               '            actions = "NoActions;\n'
               '            file = "\\us\\anims\\a.rtm";\n'
               "        };\n"
               "        class us_c: us_a {\n"
               '            InterpolateTo[] = {"Unconscious", {0.02, 1};\n'
               '            file = "\\us\\anims\\c.rtm";\n'
               "        };\n"
               '        class us_d: us_a { file = "\\us\\anims\\missing.rtm"; };\n'
               "        classs us_x {\n"  # a class body after a typo is still skipped whole
               '            file = "\\us\\anims\\x.rtm";\n'
               "        };\n"
               "    };\n};\n"),
           **{f"us/anims/{x}.rtm": rtm() for x in "acx"}}, tmp_path)
    assert codes(check(tmp_path)) == [
        ("us/anims/x.rtm", "RTM707"),
        ("us/config.cpp:6:23", "RTM710"),  # unterminated string
        ("us/config.cpp:10:56", "RTM710"),  # expected '}' or ',' in the array, found ';'
        ("us/config.cpp:13:35", "RTM701"),
        ("us/config.cpp:14:16", "RTM710")]  # expected '=' after 'classs', found 'us_x'


# --- ``+=`` across configs -----------------------------------------------------------------

# A weapons addon adds its hand animations to a core addon's rifle with ``handAnim[] +=``
# (the BI wiki's "Array+=" page: the syntax "allows to add items to an existing array"), the
# two read as one class; the core sorts after it but loads first (requiredAddons[]). The
# core's items were located in the text of the addon appending to them: their findings named
# that config's file and the line of its ``+=``. Each item is found at its own place.
def test_items_appended_to_from_another_config_keep_their_own_places(tmp_path):
    write({"z_core/config.cpp": (
               "class CfgPatches { class z_core { units[] = {}; }; };\n"
               "class CfgWeapons {\n"
               "    class Rifle {\n"
               "        handAnim[] = {\n"
               '            "OFP2_ManSkeleton", "\\z_core\\anims\\Missing.rtm",\n'
               '            "OFP2_ManSkeleton", "\\z_core\\anims\\Case.rtm"\n'
               "        };\n"
               "    };\n};\n"),
           "z_core/anims/case.rtm": rtm(),
           "a_ext/config.cpp": (
               'class CfgPatches { class a_ext { requiredAddons[] = {"z_core"}; }; };\n'
               "// the rifle of the core, with this addon's hands\n"
               "class CfgWeapons {\n"
               "    class Rifle {\n"
               '        handAnim[] += {"OFP2_ManSkeleton", "\\a_ext\\anims\\gone.rtm"};\n'
               '        handAnim[] += {"OFP2_ManSkeleton", "\\a_ext\\anims\\lost.rtm"};\n'
               "    };\n};\n")}, tmp_path)
    found = check(tmp_path)
    assert found == [
        ("a_ext/config.cpp:5:44", "RTM701", '"\\a_ext\\anims\\gone.rtm" names no file: the addon '
         f'"a_ext" ({Path("a_ext")}) has none there'),
        ("a_ext/config.cpp:6:44", "RTM701", '"\\a_ext\\anims\\lost.rtm" names no file: the addon '
         f'"a_ext" ({Path("a_ext")}) has none there'),
        ("z_core/config.cpp:5:33", "RTM701", '"\\z_core\\anims\\Missing.rtm" names no file: the '
         f'addon "z_core" ({Path("z_core")}) has none there'),
        ("z_core/config.cpp:6:33", "RTM702", '"\\z_core\\anims\\Case.rtm" matches the file '
         '"anims\\case.rtm" only ignoring letter case')]


# --- Operation Flashpoint's StatesExt -------------------------------------------------------

# OFP's CfgMovesMC keeps states in StatesExt as well as States, and the classes deriving from
# it give some of those their own there (the 1.85 config's "class CfgMovesMCWoman: CfgMovesMC
# { class StatesExt { class CivilBase: Default {...}; class Civil: CivilBase { file =
# "\o\anim\zenskastojistat.rtm"; ... }; }; }", quoted on the BI forums, thread 133304, with a
# mod's "class MyCfgMoves: CfgMovesMC { class StatesExt { class Combat: Default {...} } }").
# Their states were never read: a mod's animation in StatesExt was unused, its file unchecked.
def test_the_states_of_operation_flashpoints_statesext_are_read(tmp_path):
    write({"ofpw/config.cpp": (
               "class CfgPatches { class ofpw { units[] = {}; requiredAddons[] = {}; }; };\n"
               "class CfgMovesMC;\n"
               "class CfgMovesOfpWoman: CfgMovesMC {\n"
               "    class Default;\n"
               "    class States {\n"
               '        class OfpWave: Default { file = "\\ofpw\\anim\\wave.rtm"; };\n'
               "    };\n"
               "    class StatesExt {\n"
               '        class CivilBase: Default { aiming = "aimingNo"; duty = -1; };\n'
               "        class Civil: CivilBase {\n"
               '            file = "\\ofpw\\anim\\stand.rtm";\n'
               "            looped = 1;\n"
               "        };\n"
               '        class CivilLying: CivilBase { file = "\\ofpw\\anim\\Lie.rtm"; };\n'
               '        class CivilDying: CivilBase { file = "\\o\\anim\\zenskastojistat.rtm"; };\n'
               "    };\n};\n"),
           "ofpw/anim/wave.rtm": rtm(),
           "ofpw/anim/stand.rtm": rtm()}, tmp_path)
    assert check(tmp_path) == [
        ("ofpw/config.cpp:14:46", "RTM701", '"\\ofpw\\anim\\Lie.rtm" names no file: the addon '
         f'"ofpw" ({Path("ofpw")}) has none there'),
        ("ofpw/config.cpp:15:46", "RTM708", '"\\o\\anim\\zenskastojistat.rtm" is outside the '
         "checked tree (no checked addon has its prefix); not checked")]


# --- configs saved as UTF-16 ----------------------------------------------------------------

# Windows' Notepad saved "Unicode" as UTF-16 (little-endian, with a byte-order mark; "Unicode
# big endian" the other way round), and other editors save it without the mark. Its ASCII
# text has a NUL beside each character: the config was "binary data", which it is not.
def test_a_config_saved_as_utf16_is_said_to_be_utf16_text_not_binary(tmp_path):
    text = ("// Конфиг аддона\r\n"  # a Russian mod's comment: UTF-16 beyond Latin-1
            "class CfgPatches { class X { units[] = {}; }; };\r\nclass CfgMovesBasic;\r\n")
    write({"le/config.cpp": b"\xff\xfe" + text.replace("X", "le").encode("utf-16-le"),
           "be/config.cpp": b"\xfe\xff" + text.replace("X", "be").encode("utf-16-be"),
           "nobom/config.cpp": text.replace("X", "nobom").encode("utf-16-le"),
           "png/config.cpp": b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR" + bytes(range(256)),
           "inc/config.cpp": ('class CfgPatches { class inc { units[] = {}; }; };\n'
                              '#include "moves.hpp"\n'),
           "inc/moves.hpp": b"\xff\xfe" + "class CfgMovesBasic;\r\n".encode("utf-16-le")},
          tmp_path)
    said = ("UTF-16 text ({}), which neither the game's nor the binariser's config reader "
            "reads (they read UTF-8 or the ANSI code page); save it as UTF-8")
    assert check(tmp_path) == [
        ("inc/config.cpp:2:1", "RTM710", '#include "moves.hpp": ' + said.format("little-endian")),
        ("be/config.cpp:1:1", "RTM710", said.format("big-endian")),
        ("le/config.cpp:1:1", "RTM710", said.format("little-endian")),
        ("nobom/config.cpp:1:1", "RTM710", said.format("little-endian")),
        ("png/config.cpp:1:1", "RTM710", "binary data (a NUL byte at offset 8), not config text")]


def test_only_text_of_ascii_and_nul_bytes_side_by_side_is_taken_for_utf16():
    from rtmschema.config.preprocess import utf16_order
    assert [utf16_order(data) for data in (
        b"", b"\0", bytes(100), b"x = 1;\n", b"x\0y\0" + bytes(range(1, 256)),
        "x = 1;".encode("utf-16-be"), "x = 1;".encode("utf-16-le")[:-1])] == [
        None, None, None, None, None, "big-endian", "little-endian"]


# --- a value inherited by many states ------------------------------------------------------

# ACE3's advanced_fatigue/CfgMovesMaleSdr.hpp: variants of a state (Dfl, Dl, Dr of Df) inherit
# it and change only their speed; ACE3's arsenal/CfgGestures.hpp names the game's
# "a3\anims_f\..." without the leading backslash. One value written once was one finding
# for every state inheriting it.
def test_a_file_that_variants_inherit_is_one_finding_that_names_them(tmp_path):
    moving = np.tile(np.eye(4, 3, dtype=np.float32), (5, 2, 1, 1))
    moving[:, 0, 3, 0] = np.linspace(0, 2, 5)  # Pelvis slides 2 m and never comes back
    write({"va/config.cpp": (
               "class CfgMovesBasic;\n"
               "class CfgMovesMaleSdr: CfgMovesBasic {\n"
               "    class States {\n"
               "        class AmovPercMstpSnonWnonDnon;\n"
               "        class va_Df: AmovPercMstpSnonWnonDnon {\n"
               '            file = "\\va\\anims\\Missing.rtm";\n'
               "        };\n"
               "        class va_Dfl: va_Df { speed = 0.6; };\n"
               "        class va_Dl: va_Dfl { speed = 0.7; };\n"
               '        class va_Db: va_Df { file = "\\va\\anims\\Slide.rtm"; looped = 1; };\n'
               "        class va_Dbl: va_Db { speed = 0.6; };\n"
               "        class va_Dbr: va_Db { looped = true; };\n"  # its own: said on its own
               '        class va_G: va_Df { file = "a3\\anims_f\\data\\anim\\sdr\\gst\\gestureEmpty.rtm"; };\n'
               "        class va_G2: va_G {};\n"
               "    };\n};\n"),
           "va/anims/slide.rtm": rtmschema.dumps(Animation(("Pelvis", "Spine"), np.linspace(
               0, 1, 5, dtype=np.float32), moving))}, tmp_path)
    found = check(tmp_path, "--select", "RTM7")
    assert [(where, code, message.split(" (the file")[-1]) for where, code, message in found] == [
        ("va/config.cpp:6:20", "RTM701", " of 2 more states too: va_Dfl, va_Dl)"),
        ("va/config.cpp:10:37", "RTM702", " of 2 more states too: va_Dbl, va_Dbr)"),
        ("va/config.cpp:10:37", "RTM709", " of 1 more state too: va_Dbl)"),
        ("va/config.cpp:10:37", "RTM709", 'looped (looped = 1 at va/config.cpp:12:40), but '
         '"anims\\slide.rtm" ends 2 from its first pose, 4 times its largest step between '
         'frames (0.5); expected at most 1x that step'),
        ("va/config.cpp:13:36", "RTM708", " of 1 more state too: va_G2)")]


# RTM709 said "expected at most 1 times": the seam_ratio it gives reads as a factor of the
# step for any value (the schema's parameter; a project may set another).
def test_a_loops_seam_is_said_against_any_seam_ratio_as_a_factor_of_the_step(tmp_path):
    from rtmschema.checks.rules.addon import AddonContext, loop_seam
    from rtmschema.config.model import Addons
    moving = np.tile(np.eye(4, 3, dtype=np.float32), (5, 1, 1, 1))
    moving[:, 0, 3, 0] = np.linspace(0, 2, 5)  # ends 2 from its start, in steps of 0.5
    write({"sr/config.cpp": (
               "class CfgMovesBasic;\n"
               "class CfgMovesSr: CfgMovesBasic { class States {\n"
               '    class sr_loop { file = "\\sr\\anims\\slide.rtm"; looped = 1; };\n'
               "}; };\n"),
           "sr/anims/slide.rtm": rtmschema.dumps(Animation(("Pelvis",), np.linspace(
               0, 1, 5, dtype=np.float32), moving))}, tmp_path)
    ctx = AddonContext(Addons.read([tmp_path]), lambda path: rtmschema.load(path))
    said = {ratio: [(f.path, f.loc.line, f.loc.column, f.message.split("; ")[-1])
                    for f in loop_seam(ctx, {"seam_ratio": ratio, "min_seam": 0.05})]
            for ratio in (0.5, 2.5, 4.0)}
    at = ("CfgMovesSr.States.sr_loop.file", 3, 28)
    assert said == {0.5: [(*at, "expected at most 0.5x that step")],
                    2.5: [(*at, "expected at most 2.5x that step")],
                    4.0: []}  # 4 times its step: not over 4x


# --- the game's skeletons -----------------------------------------------------------------

# Breaking Point's dogs (CfgMovesDog_BP: CfgMovesAnimal_Base_F, access = ReadAndCreate,
# skeletonName = "Dog_F", the game's dog skeleton); KAM's and others' states added to the
# game's own CfgMovesDog_F; a cow mod's unquoted skeletonName and collisionVertexPattern[].
# "Dog_F" was an unknown skeleton: an error for the game's own name.
def test_a_skeleton_of_the_games_without_known_bones_is_outside_not_unknown(tmp_path):
    write({"bp/config.cpp": (
               "class CfgMovesAnimal_Base_F { class Default; class DefaultDie; };\n"
               "class CfgMovesDog_BP: CfgMovesAnimal_Base_F {\n"
               "\taccess = ReadAndCreate;\n"
               '\tskeletonName = "Dog_F";\n'
               "\tclass States {\n"
               '\t\tclass bp_sit: Default { file = "\\bp\\anims\\sit.rtm"; };\n'
               "\t\tclass bp_sit2: bp_sit { speed = 2; };\n"
               "\t};\n};\n"
               "class CfgMovesDog_F: CfgMovesAnimal_Base_F {\n"
               "\tclass States {\n"
               "\t\tclass Dog_Idle_Stop;\n"
               '\t\tclass bp_trick: Dog_Idle_Stop { file = "\\bp\\anims\\trick.rtm"; };\n'
               '\t\tclass bp_trick2: Dog_Idle_Stop { file = "\\bp\\anims\\trick.rtm"; };\n'
               "\t};\n};\n"
               "class CfgMovesCow_F: CfgMovesAnimal_Base_F {\n"
               "\tskeletonName = Cow_F_skeleton;\n"
               "\tcollisionVertexPattern[] = { 1a, 2a, 3a };\n"
               '\tclass States { class cow_idle: Default { file = "\\bp\\anims\\cow.rtm"; }; };\n'
               "};\n"),
           **{f"bp/anims/{x}.rtm": rtm(("pelvis", "spine")) for x in ("sit", "trick", "cow")}},
          tmp_path)
    found = check(tmp_path)
    assert codes(found) == [("bp/config.cpp:4:17", "RTM708"), ("bp/config.cpp:13:42", "RTM708"),
                            ("bp/config.cpp:18:17", "RTM703")]
    assert found[0][2] == ("'Dog_F' is the game's skeleton, whose bones rtmschema does not know: "
                           "the animations played with it are not checked against it")
    assert "(chosen by the game's CfgMovesDog_F)" in found[1][2]
    assert found[2][2].endswith("known: Cock_F, Dog_F, Goat_F, Hen_F, OFP2_ManSkeleton, Sheep_F")


# --- HEMTT projects ------------------------------------------------------------------------

# HEMTT builds a project's addons/ and its optionals/ (AceArsenalExtended's PR #60: "Rename
# 'compats' folder to 'optionals' so that latest version of HEMTT will build the config data
# inside it"), both with include/ as a layer. A compat addon in optionals/ did not read the
# CBA macros from include/: its states were "not read", its file unchecked.
def test_an_optional_addon_of_a_hemtt_project_reads_the_projects_include_folder(tmp_path):
    write({".hemtt/project.toml": 'name = "Mod"\nprefix = "mym"\nmainprefix = "z"\n',
           "include/x/cba/addons/main/script_macros_common.hpp": (
               "#define DOUBLES(var1,var2) var1##_##var2\n#define QUOTE(var1) #var1\n"
               "#define GVAR(var1) DOUBLES(DOUBLES(PREFIX,COMPONENT),var1)\n"
               "#define QPATHTOF(var1) QUOTE(\\z\\PREFIX\\addons\\COMPONENT\\var1)\n"),
           "addons/main/$PBOPREFIX$": "z\\mym\\addons\\main\n",
           "addons/main/config.cpp": "class CfgPatches { class mym_main { units[] = {}; }; };\n",
           "optionals/compat/$PBOPREFIX$": "z\\mym\\addons\\compat\n",
           "optionals/compat/config.cpp": (
               "#define PREFIX mym\n#define COMPONENT compat\n"
               '#include "\\x\\cba\\addons\\main\\script_macros_common.hpp"\n'
               "class CfgMovesBasic;\n"
               "class CfgMovesMaleSdr: CfgMovesBasic { class States {\n"
               "    class AmovPercMstpSnonWnonDnon;\n"
               "    class GVAR(sit): AmovPercMstpSnonWnonDnon { file = QPATHTOF(anims\\sit.rtm); };\n"
               "}; };\n"),
           "optionals/compat/anims/sit.rtm": rtm(MAN + ("NotABone",))}, tmp_path)
    found = check(tmp_path / "optionals" / "compat")
    assert codes(found) == [("anims/sit.rtm", "RTM401")]
    assert found[0][2].endswith("for CfgMovesMaleSdr.States.mym_compat_sit)")


# ACE3's components each include "\z\ace\addons\main\script_mod.hpp" and
# "\z\ace\addons\main\script_macros.hpp" by game path from their script_component.hpp. One
# component checked alone (a folder named, as pre-commit's hook args or a user do) read
# none of the main addon beside it: every state was "not read", its missing file unsaid.
ACE_STYLE = {
    "mod/addons/main/$PBOPREFIX$": "z\\mym\\addons\\main\n",
    "mod/addons/main/config.cpp": "class CfgPatches { class mym_main { units[] = {}; }; };\n",
    "mod/addons/main/script_mod.hpp": "#define MAINPREFIX z\n#define PREFIX mym\n",
    "mod/addons/main/script_macros.hpp": (
        "#define DOUBLES(var1,var2) var1##_##var2\n#define QUOTE(var1) #var1\n"
        "#define GVAR(var1) DOUBLES(DOUBLES(PREFIX,COMPONENT),var1)\n"
        "#define QPATHTOF(var1) QUOTE(\\MAINPREFIX\\PREFIX\\addons\\COMPONENT\\var1)\n"),
    "mod/addons/sit/$PBOPREFIX$": "z\\mym\\addons\\sit\n",
    "mod/addons/sit/script_component.hpp": (
        "#define COMPONENT sit\n"
        '#include "\\z\\mym\\addons\\main\\script_mod.hpp"\n'
        '#include "\\z\\mym\\addons\\main\\script_macros.hpp"\n'),
    "mod/addons/sit/config.cpp": (
        '#include "script_component.hpp"\n'
        "class CfgPatches { class mym_sit { requiredAddons[] = {\"mym_main\"}; }; };\n"
        "class CfgMovesBasic;\n"
        "class CfgMovesMaleSdr: CfgMovesBasic { class States {\n"
        "    class AmovPercMstpSnonWnonDnon;\n"
        "    class GVAR(chair): AmovPercMstpSnonWnonDnon { file = QPATHTOF(anims\\chair.rtm); };\n"
        "    class GVAR(floor): AmovPercMstpSnonWnonDnon { file = QPATHTOF(anims\\floor.rtm); };\n"
        "}; };\n"),
    "mod/addons/sit/anims/chair.rtm": rtm(),
}


def test_one_addon_of_a_mod_checked_alone_reads_the_headers_of_the_addons_beside_it(tmp_path):
    write(ACE_STYLE, tmp_path)
    for folder, config in (("mod/addons/sit", "config.cpp"), ("mod/addons", "sit/config.cpp"),
                           ("mod", "addons/sit/config.cpp")):
        found = check(tmp_path / folder)
        assert codes(found) == [(f"{config}:7:58", "RTM701")], folder
        assert found[0][2].startswith('"\\z\\mym\\addons\\sit\\anims\\floor.rtm" names no file')


# Addon Builder packs P:\mymod\anims with the prefix "mymod\anims" (its log: "[SourceDir]=
# P:\TMY_Helmand_V2 ... [Project]=P:\ ... [AddonPrefix]=TMY_Helmand_V2", pastebin baDN0WQS):
# a repository of such a mod has no prefix file, and its configs name "\mymod\anims\...".
# The folder "anims" answered only to "anims\...": every animation outside, and unused.
def test_an_addon_packed_from_the_p_drive_without_a_prefix_file_is_found(tmp_path):
    write({"mymod-master/anims/config.cpp": (
               "class CfgPatches { class mymod_anims { units[] = {}; }; };\n"
               "class CfgMovesBasic;\n"
               "class CfgMovesMaleSdr: CfgMovesBasic { class States {\n"
               "    class AmovPercMstpSnonWnonDnon;\n"
               '    class mm_walk: AmovPercMstpSnonWnonDnon { file = "\\mymod\\anims\\data\\walk.rtm"; };\n'
               '    class mm_run: mm_walk { file = "\\mymod\\anims\\data\\Run.rtm"; };\n'
               '    class mm_game: mm_walk { file = "\\a3\\anims_f\\data\\anim\\sdr\\walk.rtm"; };\n'
               "}; };\n"),
           "mymod-master/anims/data/walk.rtm": rtm(MAN + ("NotABone",)),
           "mymod-master/anims/data/run.rtm": rtm()}, tmp_path)
    found = check(tmp_path / "mymod-master")
    assert codes(found) == [("anims/data/walk.rtm", "RTM401"), ("anims/config.cpp:6:36", "RTM702"),
                            ("anims/config.cpp:7:37", "RTM708")]  # the game's: not a file here


# --- macro expansions made once ------------------------------------------------------------

class _Forgetful(dict):
    """A memo that keeps nothing: every expansion made again, as before it was kept."""

    def __setitem__(self, key, value) -> None:
        pass


MACRO_TEXTS = [
    # CBA's nesting, the same inner expansions for every use; PREFIX redefined between uses
    ("#define DOUBLES(a,b) a##_##b\n#define QUOTE(a) #a\n#define PREFIX p\n#define COMPONENT c\n"
     "#define GVAR(a) DOUBLES(DOUBLES(PREFIX,COMPONENT),a)\n#define QGVAR(a) QUOTE(GVAR(a))\n"
     + "".join(f"class GVAR(s{i}) {{ x = QGVAR(s{i % 3}); }};\n" for i in range(20))
     + "#undef PREFIX\n#define PREFIX q\nclass GVAR(s1) {};\n#undef COMPONENT\nv = GVAR(z);\n"),
    # a chain made shallow first, then used where it nests past MAX_MACRO_DEPTH
    ("".join(f"#define A{i + 1} A{i}\n" for i in range(60)) + "#define A0 end\n"
     + "#define W(a) a\nx = A60;\ny = W(W(W(W(W(A60)))));\n"),  # arguments: as x's A60
    # problems are said at every use: an expansion that made one is not kept
    "#define ONE(a) a\nx = ONE(1, 2);\ny = ONE(1, 2);\n",
    # a doubling past the output limit (set low below) stops at the same macro
    "".join(f"#define D{i + 1} D{i} D{i}\n" for i in range(12)) + "#define D0 ab\nx = D3;\ny = D12;\n",
]


def test_an_expansion_made_once_is_what_making_it_again_gives(monkeypatch):
    # CBA-style configs of thousands of states spent 2.1 s of 3 expanding the same macros
    from rtmschema.config import preprocess
    monkeypatch.setattr(preprocess, "MAX_OUTPUT_CHARS", 20000)

    def run(text: str, forget: bool) -> tuple:
        pre = preprocess.Preprocessor(preprocess.relative_resolver)
        if forget:
            pre._made = _Forgetful()
        out = pre.run(Path("c.cpp"), text)
        return (out.text, [out.locate(i) for i in range(out.size)], pre.problems, pre.expanded,
                pre.aborted)

    for text in MACRO_TEXTS:
        kept, made_again = run(text, False), run(text, True)
        assert kept == made_again
    assert [p.message for p in run(MACRO_TEXTS[1], False)[2]] == [
        "macros nest deeper than 64 (at 'A1'); expansion stopped"]
    assert len(run(MACRO_TEXTS[2], False)[2]) == 2
    assert run(MACRO_TEXTS[3], False)[2][-1].message.startswith("macro D")


# --- a big mod -----------------------------------------------------------------------------

def big_mod(folder: Path, states: int) -> dict[str, tuple[str, int, int]]:
    """A mod of two addons as the pieces above: a core addon whose model.cfg inherits the
    game's skeleton by class and whose header has the macros, and a pack of ``states``
    states (each a variant of a base every 50) in an #included .hpp, with four deviations
    planted. Returns where each is: code -> (file, line, column)."""
    lines = []
    planted: dict[str, tuple[str, int, int]] = {}
    for i in range(states):
        base = "AmovPercMstpSnonWnonDnon" if i % 50 == 0 else f"GVAR(s{i - i % 50})"
        anim = f"a{i % 20}.rtm"
        if i == states // 3:
            anim = "gone.rtm"
            planted["RTM701"] = ("pack/states.hpp", len(lines) + 2, 12)
        if i == states // 2:
            anim = f"A{i % 20}.rtm"
            planted["RTM702"] = ("pack/states.hpp", len(lines) + 2, 12)
        semicolon = ";"
        if i == 2 * states // 3:
            semicolon = ""
            planted["RTM710"] = ("pack/states.hpp", len(lines) + 3, 15)
        lines += [f"class GVAR(s{i}): {base} {{",
                  f"    file = QPATHTOF(anims\\{anim});",
                  f"    speed = -{1 + i % 7}{semicolon}",
                  "    ConnectTo[] = {QGVAR(s0), 0.02, \"AmovPercMstpSnonWnonDnon\", 0.1};",
                  "};"]
    write({"core/$PBOPREFIX$": "z\\bm\\addons\\core\n",
           "core/config.cpp": "class CfgPatches { class bm_core { units[] = {}; }; };\n",
           "core/macros.hpp": ACE_STYLE["mod/addons/main/script_macros.hpp"]
                              + "#define MAINPREFIX z\n#define PREFIX bm\n",
           "core/model.cfg": ("class CfgSkeletons { class OFP2_ManSkeleton;\n"
                              "    class BigMan_Skeleton: OFP2_ManSkeleton {}; };\n"),
           "pack/$PBOPREFIX$": "z\\bm\\addons\\pack\n",
           "pack/config.cpp": (
               "#define COMPONENT pack\n#include \"\\z\\bm\\addons\\core\\macros.hpp\"\n"
               "class CfgPatches { class bm_pack { requiredAddons[] = {\"bm_core\"}; }; };\n"
               "class CfgMovesMaleSdr;\n"
               "class CfgMovesBigMan: CfgMovesMaleSdr {\n"
               '    skeletonName = "BigMan_Skeleton";\n'
               "    class States {\n"
               "        class AmovPercMstpSnonWnonDnon;\n"
               '        #include "states.hpp"\n'
               "    };\n};\n"),
           "pack/states.hpp": "\n".join(lines) + "\n",
           **{f"pack/anims/a{i}.rtm": rtm() for i in range(1, 20)},
           "pack/anims/a0.rtm": rtm(MAN + ("NotABone",))}, folder)
    planted["RTM401"] = ("pack/anims/a0.rtm", 0, 0)
    return planted


def test_a_big_mod_gives_its_planted_findings_in_linear_time(tmp_path):
    from rtmschema.checks.tree import check_tree, diagnostics
    from conftest import in_linear_time
    planted = {n: big_mod(tmp_path / str(n), n) for n in (100, 1000)}
    found = {n: [] for n in planted}

    def make(n: int) -> int:
        found[n] = list(diagnostics(check_tree([tmp_path / str(n)])))
        return n

    def expected(n: int) -> None:
        assert sorted((d.code, Path(d.file).relative_to(tmp_path / str(n)).as_posix(),
                       d.line or 0, d.column or 0) for d in found[n]) \
            == sorted((code, *where) for code, where in planted[n].items()), n

    in_linear_time(make, expected, 100)


def test_a_big_mod_through_the_cli(tmp_path):
    planted = big_mod(tmp_path, 3000)
    assert sorted((code, where) for where, code, _ in check(tmp_path)) == sorted(
        (code, f"{f}:{line}:{col}" if line else f) for code, (f, line, col) in planted.items())


def test_the_addons_beside_are_found_without_walking_their_folder(tmp_path):
    # the folder of an addon checked alone may be a home or a drive: only the addons
    # directly in it are read, not an addon deeper in one of its other folders
    write({**ACE_STYLE, "mod/addons/old/backup/$PBOPREFIX$": "z\\mym\\addons\\backup\n",
           "mod/addons/old/backup/config.cpp": "class CfgPatches { class b { units[] = {}; }; };\n",
           "mod/addons/old/backup/defs.hpp": "#define B 1\n"}, tmp_path)
    config = tmp_path / "mod/addons/sit/config.cpp"
    config.write_text('#include "\\z\\mym\\addons\\backup\\defs.hpp"\n' + config.read_text())
    found = check(tmp_path / "mod/addons/sit")
    assert codes(found) == [("config.cpp:1:1", "RTM708"), ("config.cpp:8:58", "RTM701")]
    assert found[0][2].startswith('#include "\\z\\mym\\addons\\backup\\defs.hpp" is outside')
    assert codes(check(tmp_path / "mod")) == [("addons/sit/config.cpp:8:58", "RTM701")]


# --- states a moves class inherits ----------------------------------------------------------

# A moves class deriving from another plays its states (the engine looks States up through
# the base), with its own skeletonName: class CfgMovesE: CfgMovesD {} (a variant of a
# creature), or class States: States adding one. Only the states a class wrote itself were
# read: the base's animations went unchecked against the derived skeleton.
def test_a_moves_class_plays_the_states_it_inherits_with_its_own_skeleton(tmp_path):
    write({"D/config.cpp": (
               "class CfgPatches { class D { units[] = {}; requiredAddons[] = {}; }; };\n"
               "class CfgSkeletons {\n"
               '    class D_Skel { skeletonInherit = ""; skeletonBones[] = {"Hips", "", "tail", "Hips"}; };\n'
               '    class E_Skel { skeletonInherit = ""; skeletonBones[] = {"Root", "", "Hips", "Root"}; };\n'
               '    class G_Skel { skeletonInherit = ""; skeletonBones[] = {"Hips", "", "head", "Hips"}; };\n'
               "};\n"
               'class CfgMovesD { skeletonName = "D_Skel";\n'
               '    class States { class D_Idle { file = "\\D\\idle.rtm"; looped = 0; }; }; };\n'
               'class CfgMovesE: CfgMovesD { skeletonName = "E_Skel"; };\n'
               'class CfgMovesG: CfgMovesD { skeletonName = "G_Skel";\n'
               '    class States: States { class G_Nod { file = "\\D\\nod.rtm"; }; }; };\n'),
           "D/idle.rtm": rtm(("Hips", "tail")),
           "D/nod.rtm": rtm(("Hips", "head"))}, tmp_path)
    found = check(tmp_path, "--select", "RTM401")
    assert [(where, code) for where, code, _ in found] == [("D/idle.rtm", "RTM401")] * 2
    assert [message.rsplit(" (skeleton ", 1)[-1] for _, _, message in found] == [
        "'E_Skel' chosen by CfgMovesE.skeletonName at D/config.cpp:9:45, for "
        "CfgMovesE.States.D_Idle)",
        "'G_Skel' chosen by CfgMovesG.skeletonName at D/config.cpp:10:45, for "
        "CfgMovesG.States.D_Idle)"]


def test_a_file_written_without_its_extension_is_said_to_be_looked_up_with_it(tmp_path):
    """``file = "\\my\\anims\\walk"`` is looked up as walk.rtm: a finding quoting the value
    says so (walk.RTM on disk matched "only ignoring letter case", which named no case
    difference the user wrote)."""
    write({"my/$PBOPREFIX$": "my\n",
           "my/config.cpp": (
               "class CfgMovesMaleSdr { class States {\n"
               '    class my_walk { file = "\\my\\anims\\walk"; };\n'
               '    class my_run { file = "\\my\\anims\\run"; };\n'
               '    class my_idle { file = "\\my\\anims\\Idle.rtm"; };\n'
               "}; };\n"),
           "my/anims/walk.RTM": rtm(), "my/anims/idle.rtm": rtm()}, tmp_path)
    found = [f for f in check(tmp_path) if f[1] in ("RTM701", "RTM702")]
    assert found == [
        ("my/config.cpp:2:28", "RTM702", '"\\my\\anims\\walk" (with .rtm added) matches the file '
                                         '"anims\\walk.RTM" only ignoring letter case'),
        ("my/config.cpp:3:27", "RTM701", '"\\my\\anims\\run" (with .rtm added) names no file: the '
                                         'addon "my" (my) has none there'),
        ("my/config.cpp:4:28", "RTM702", '"\\my\\anims\\Idle.rtm" matches the file '
                                         '"anims\\idle.rtm" only ignoring letter case')]


def test_the_readings_of_addons_sharing_a_prefix_keep_no_copies_of_their_classes(tmp_path):
    # each version's reading parses every addon again: keeping them all held a copy of
    # every class a version (20 copies beside 200 addons: 1.2 GB, now 128 MB)
    import gc
    import tracemalloc

    from conftest import write_tree
    from rtmschema.config.model import Addons

    body = "".join(f'class W{i} {{ scope = 2; displayName = "w{i}"; }};\n' for i in range(150))
    kept = []
    for copies in (1, 4):
        folder = tmp_path / str(copies)
        write_tree({**{f"C{c}/$PBOPREFIX$": "P\n" for c in range(copies)},
                    **{f"C{c}/config.cpp": f"class CfgWeapons {{ {body} }};\n" for c in range(copies)},
                    **{f"O{o}/config.cpp": f"class CfgVehicles{o} {{ {body} }};\n" for o in range(3)}},
                   folder)
        tracemalloc.start()
        addons = Addons.read([folder])
        gc.collect()
        kept.append(tracemalloc.get_traced_memory()[0])
        tracemalloc.stop()
        assert len(addons.layers) == (copies if copies > 1 else 0)
    assert kept[1] < 1.5 * kept[0], kept  # was 4 times
