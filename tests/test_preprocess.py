"""The config preprocessor: directives, macros, and where every output character came from."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from rtmschema.config.classes import parse_mapped
from rtmschema.config.preprocess import Preprocessor, preprocess, relative_resolver
from conftest import in_linear_time


def run(tmp_path: Path, text: str, **files: str):
    for name, content in files.items():
        (tmp_path / name).write_text(content)
    path = tmp_path / "config.cpp"
    path.write_text(text)
    mapped, problems = preprocess(path)
    return mapped, problems


def values(tmp_path: Path, text: str, **files: str) -> dict:
    mapped, problems = run(tmp_path, text, **files)
    assert problems == []
    root, errors = parse_mapped(mapped)
    assert errors == []
    return {p.name: (p.value, p.value_loc.line, p.value_loc.column)
            for p in root.members.values() if hasattr(p, "value")}


def test_object_and_function_macros_stringify_and_paste(tmp_path):
    got = values(tmp_path,
                 "#define ONE 1\n"
                 "#define PAIR(a,b) a##b\n"
                 "#define QUOTE(x) #x\n"
                 "#define PATH(f) \\A\\anims\\##f.rtm\n"
                 "a = ONE;\n"
                 "b = PAIR(1,2);\n"
                 "c = QUOTE(PATH(walk));\n")
    assert got["a"] == (1, 5, 5)
    assert got["b"] == (12, 6, 5)
    assert got["c"] == ("\\A\\anims\\walk.rtm", 7, 5)


def test_conditionals_undef_and_continuations(tmp_path):
    got = values(tmp_path,
                 "#define X\n"
                 "#ifdef X\n"
                 "a = 1;\n"
                 "#else\n"
                 "a = 2;\n"
                 "#endif\n"
                 "#undef X\n"
                 "#ifndef X\n"
                 "b = \\\n"
                 "   3;\n"
                 "#endif\n"
                 "#if 0\n"
                 "c = 1;\n"
                 "#endif\n"
                 "// d = 1;\n"
                 "/* e = 1;\n"
                 "   f = 1; */ g = 4;\n")
    assert got == {"a": (1, 3, 5), "b": (3, 10, 4), "g": (4, 17, 18)}


def test_a_quoted_backslash_path_is_text_not_an_escape(tmp_path):
    got = values(tmp_path, '#define A 1\np = "\\A3\\";\nq = "say ""hi"" A";\n')
    assert got["p"][0] == "\\A3\\" and got["q"][0] == 'say "hi" A'  # no expansion in strings


def test_relative_includes_keep_their_own_file_and_lines(tmp_path):
    (tmp_path / "sub").mkdir()
    mapped, problems = run(tmp_path, 'x = 1;\n#include "sub\\inc.hpp"\n',
                           **{"sub/inc.hpp": "\n\ny = 2;\n"})
    assert problems == []
    root, _ = parse_mapped(mapped)
    loc = root.members["y"].value_loc
    assert (Path(loc.file).name, loc.line, loc.column) == ("inc.hpp", 3, 5)


@pytest.mark.parametrize(("text", "code", "line", "message"), [
    ("#include \"nope.hpp\"\n", "RTM711", 1, 'names no file'),
    ("#ifdef A\n", "RTM710", 1, "is not closed with #endif"),
    ("#endif\n", "RTM710", 1, "#endif without #if"),
    ("\n  #frobnicate\n", "RTM710", 2, "unknown preprocessor directive '#frobnicate'"),
    ("#define F(a,b) a\nx = F(1);\n", "RTM710", 2, "macro F takes 2 arguments, given 1"),
    ("#if FOO\n#endif\n", "RTM710", 1, "cannot evaluate 'FOO'"),
    ("x = 1; /* never closed\n", "RTM710", 1, "unterminated /* comment"),
    ("#define A B\n#define B A\nx = A;\n", None, 0, ""),  # each stops at itself
])
def test_problems_name_their_line(tmp_path, text, code, line, message):
    _, problems = run(tmp_path, text)
    if code is None:
        assert problems == []
        return
    (p,) = problems
    assert (p.code, p.loc.line) == (code, line) and message in p.message


def test_deep_macro_nesting_is_a_finding_not_a_recursion_error(tmp_path):
    chain = "".join(f"#define M{i} M{i + 1}\n" for i in range(200))
    _, problems = run(tmp_path, chain + "x = M0;\n")
    assert [p.code for p in problems] == ["RTM710"] and "nest deeper" in problems[0].message


def test_include_depth_is_bounded(tmp_path):
    for i in range(40):
        (tmp_path / f"i{i}.hpp").write_text(f'#include "i{i + 1}.hpp"\n')
    (tmp_path / "i40.hpp").write_text("x = 1;\n")
    pre = Preprocessor(relative_resolver)
    (tmp_path / "config.cpp").write_text('#include "i0.hpp"\n')
    pre.run(tmp_path / "config.cpp")
    assert [p.code for p in pre.problems] == ["RTM711"]
    assert "nested deeper than" in pre.problems[0].message


def test_deep_nesting_is_a_syntax_error_not_a_recursion_error(tmp_path):
    mapped, _ = run(tmp_path, "x[] = " + "{" * 5000 + "}" * 5000 + ";\n"
                    + "class A { " * 5000 + "};" * 5000 + "\ny = 1;\n")
    root, errors = parse_mapped(mapped)
    assert [e.line for e in errors] == [1, 2]
    assert all("nest deeper than" in e.reason for e in errors)
    assert root.get("y") == 1  # and the rest is read


def test_mangled_configs_never_raise_nor_hang(tmp_path):
    """Random damage to a config with macros, includes and classes: findings, never an
    exception (2000 seeds were run while writing this; 150 here)."""
    import random

    base = ('#define A(x,y) x##y\n#define Q(x) #x\n#include "inc.hpp"\n'
            'class CfgMovesBasic;\nclass CfgMovesA: CfgMovesBasic {\n  skeletonName = "S";\n'
            '  class States {\n    class W { file = Q(A(\\a\\b, .rtm)); v[] = {1, {2, "x"}}; };\n'
            '    class V: W { v[] += {3}; };\n  };\n};\n/* tail */ delete X;\n')
    (tmp_path / "inc.hpp").write_text("#define B A(1,2)\nclass X { y = B; };\n")
    pieces = list('{};=",#\n/*\\()[]+:\'a1 ') + ["#define ", '#include "config.cpp"\n', "#ifdef A\n",
                                                "#endif\n", "class ", "A(", "Q(", "enum {"]
    for seed in range(150):
        rng = random.Random(seed)
        text = list(base)
        for _ in range(rng.randint(1, 30)):
            i = rng.randrange(len(text))
            if rng.random() < 0.4:
                del text[i]
            else:
                text.insert(i, rng.choice(pieces))
        (tmp_path / "config.cpp").write_text("".join(text))
        start = time.perf_counter()
        mapped, _ = preprocess(tmp_path / "config.cpp")
        parse_mapped(mapped)
        assert time.perf_counter() - start < 2, seed


def test_a_skipped_block_takes_no_branch_and_evaluates_none(tmp_path):
    got = values(tmp_path, "#ifdef NOPE\n#ifdef ALSO_NOPE\na = 1;\n#elif WHAT\na = 2;\n#else\n"
                           "a = 3;\n#endif\n#endif\n#\nb = 4;\n")
    assert got == {"b": (4, 11, 5)}


def test_a_continuation_may_have_blanks_or_a_line_comment_after_its_backslash(tmp_path):
    # CBA's script_macros_common.hpp (included by every CBA-based config) has a define whose
    # second line is ``...;\ // comment``; read as ending there, its last lines were config
    got = values(tmp_path,
                 "#define F(n) class n {\\\n"
                 "    file = #n;\\ // where the file is\n"
                 "    v = 1;\\  \n"
                 "}\n"
                 "F(walk);\n"
                 "after = 2;\n")
    assert got == {"after": (2, 6, 9)}
    mapped, _ = run(tmp_path, "#define F(n) class n {\\\n    file = #n;\\ // where\n    v = 1;\\\n}\nF(walk);\n")
    root, errors = parse_mapped(mapped)
    assert errors == [] and root.find_class("walk").get("file") == "walk"
    assert root.find_class("walk").get("v") == 1


def test_if_compares_two_values_as_the_game_does(tmp_path):
    got = values(tmp_path,
                 "#define A 1\n#define B 2\n#define X 16\n#define Y -18\n#define V ace\n"
                 "#if B > A\na = 1;\n#endif\n"
                 "#if X < Y\nb = 1;\n#else\nb = 2;\n#endif\n"
                 "#if V == ace\nc = 1;\n#endif\n"
                 "#if A != 1\nd = 1;\n#elif B >= 2\nd = 2;\n#endif\n"
                 "#if A<=0\ne = 1;\n#endif\n")
    assert {k: v[0] for k, v in got.items()} == {"a": 1, "b": 2, "c": 1, "d": 2}


def test_if_has_include_asks_whether_the_file_is_there(tmp_path):
    (tmp_path / "there.hpp").write_text("")
    mapped, problems = run(tmp_path,
                           '#if __has_include("there.hpp")\na = 1;\n#endif\n'
                           '#if __has_include("gone.hpp")\nb = 1;\n#else\nb = 2;\n#endif\n'
                           '#if __has_include("x < y")\nc = 1;\n#endif\n')
    root, errors = parse_mapped(mapped)
    assert (problems, errors) == ([], [])
    assert (root.get("a"), root.get("b"), root.get("c")) == (1, 2, None)


def test_if_on_what_cannot_be_compared_is_a_finding(tmp_path):
    _, problems = run(tmp_path, "#if a < b\n#endif\n")
    (p,) = problems
    assert (p.code, p.loc.line) == ("RTM710", 1) and "numbers for the last four" in p.message


def test_if_on_a_long_run_of_operators_is_refused_in_linear_time(tmp_path):
    # the old comparison regex backtracked quadratically: 40000 '==' took 24 s
    def check(result):
        (p,) = result[1]
        assert p.code == "RTM710" and "cannot evaluate" in p.message and len(p.message) < 400

    in_linear_time(lambda n: run(tmp_path, "#if " + "==" * n + " x y\n#endif\n"), check, 2000)


def test_if_numbers_are_the_games_not_pythons(tmp_path):
    big = "1" * 5000
    got = values(tmp_path,
                 "#if 0x10 > 5\na = 1;\n#endif\n"
                 "#if 0x0\nb = 1;\n#else\nb = 2;\n#endif\n"
                 f"#if {big}\nc = 1;\n#endif\n"
                 f"#if {big} > 0x10\nd = 1;\n#endif\n"
                 "#if 1.5e1 >= 15\ne = 1;\n#endif\n")
    assert {k: v[0] for k, v in got.items()} == {"a": 1, "b": 2, "c": 1, "d": 1, "e": 1}
    for nonsense in ("1_0", "nan > 1", "1 < inf", "1_0 > 5", "0o7", f"{big} z"):
        _, problems = run(tmp_path, f"#if {nonsense}\n#endif\n")
        (p,) = problems
        assert p.code == "RTM710" and "cannot evaluate" in p.message and len(p.message) < 400


def parse_unread(tmp_path: Path, text: str):
    """``text`` after an #include outside the checked tree: (problems, syntax errors)."""
    pre = Preprocessor(lambda written, including: "outside")
    mapped = pre.run(tmp_path / "config.cpp", '#include "\\x\\y.hpp"\n' + text)
    _, errors = parse_mapped(mapped, macros_missing=bool(pre.unread))
    return pre.problems, errors


def test_an_unclosed_class_with_a_long_word_is_read_in_linear_time(tmp_path):
    # with an #include unread, the macro-use search ran over the rest of the file and
    # backtracked quadratically inside each long word (65536 letters took 32 s)
    def check(result):
        _, errors = result
        assert [(e.code, e.line) for e in errors] == [("RTM710", 3)]
        assert "is not closed" in errors[0].reason

    in_linear_time(lambda n: parse_unread(tmp_path, "class A { v = " + "a" * n + ";\n"), check,
                   5000)


def test_exec_and_eval_are_built_in_and_an_unclosed_one_is_an_error(tmp_path):
    # an unclosed __EXEC was told as "used as a macro" (exit 0), and each rescanned the
    # rest of the file: 50 KB of it took 18 s
    from rtmschema.config.classes import MAX_ERRORS

    def check(result):
        problems, errors = result
        assert [p.code for p in problems] == ["RTM708"]  # the #include only
        assert [e.code for e in errors] == ["RTM710"] * (MAX_ERRORS + 1)
        assert "'(' of __EXEC is not closed with ')'" in errors[0].reason

    in_linear_time(lambda n: parse_unread(tmp_path, "__EXEC((;" * n), check, 500)
    _, errors = parse_unread(tmp_path, "class A { v = __EVAL((1 + 2); w = 1; };\n")
    assert [(e.code, e.reason) for e in errors][:1] == [
        ("RTM710", "'(' of __EVAL is not closed with ')'")]


def test_parentheses_in_sqf_strings_of_exec_and_eval_do_not_count(tmp_path):
    # SQF, the language of __EXEC and __EVAL, quotes strings in "" or ''
    mapped, problems = run(tmp_path, "__EXEC(_s = ')'; _t = \"(\";)\n"
                                     "class A { v = __EVAL(')' + \"(\"); w = 2; };\n")
    root, errors = parse_mapped(mapped)
    assert (problems, errors) == ([], [])
    assert root.find_class("a").get("v") == "__EVAL(')' + \"(\")"
    assert root.find_class("a").get("w") == 2


def test_a_stray_word_before_a_class_does_not_swallow_it_and_a_skip_says_how_far(tmp_path):
    text = ("PBO_URL\nclass A { v = 1; };\n"
            "classs B {\n  w = 1;\n};\nclass C { x = 1; };\n")
    pre = Preprocessor(lambda written, including: "outside")
    mapped = pre.run(tmp_path / "config.cpp", '#include "\\x\\y.hpp"\n' + text)
    root, errors = parse_mapped(mapped, macros_missing=True)
    assert [(e.code, e.line, e.reason) for e in errors] == [
        ("RTM708", 2, "not read: PBO_URL is used as a macro, and no #include read defines it; "
                      "the class after it is read"),
        ("RTM708", 4, "not read: classs is used as a macro, and no #include read defines it; "
                      "the statement up to line 6 is not read")]
    assert (root.find_class("a").get("v"), root.find_class("b"), root.find_class("c").get("x")) \
        == (1, None, 1)


def test_a_word_alone_at_the_end_of_a_file_or_class_is_a_macro_use_as_elsewhere(tmp_path):
    # it was a syntax error (RTM710), where the same word before a statement is RTM708
    problems, errors = parse_unread(tmp_path,
                                    "class A { v = 1;\n  VERSION_CONFIG\n\n};\nPBO_URL\n\n\n")
    assert [p.code for p in problems] == ["RTM708"]  # the #include
    assert [(e.code, e.line, e.column, e.reason) for e in errors] == [
        ("RTM708", 3, 3, "not read: VERSION_CONFIG is used as a macro, and no #include read "
                         "defines it; the statement up to line 3 is not read"),
        ("RTM708", 6, 1, "not read: PBO_URL is used as a macro, and no #include read defines "
                         "it; the statement up to line 6 is not read")]
    _, errors = parse_unread(tmp_path, "class A { v = 1; };\nclass")
    assert [(e.code, e.line) for e in errors] == [("RTM710", 3)]  # 'class' is no macro


def test_deeply_nested_ifs_are_read_in_linear_time(tmp_path):
    # each line looked at every enclosing #if: n levels around n lines took n * n steps
    def make(n):
        return run(tmp_path, "#if 1\n" * n + "x = 1;\n" * n + "#endif\n" * n)

    def check(result):
        mapped, problems = result
        assert problems == [] and mapped.text.count("x = 1;") >= 300

    in_linear_time(make, check, 300)


@pytest.mark.parametrize("make", [
    lambda n: "__EXEC(_x = 1;)\n" * (n // 16),  # a statement a line
    lambda n: "__EXEC(" + "(a)" * (n // 3) + ")\n",  # one statement, every '(' closed
    lambda n: "__EXEC(" + "(" * n + "\n",  # nothing closed
    lambda n: "__EXEC(_x = 1;)\r\n" * (n // 17),  # Windows line ends: no run of lines
])
def test_memory_is_a_few_bytes_a_character_of_config(tmp_path, make):
    # a 4 MB config of __EXEC(...) took 343 MB: a string, a tuple and an int object for
    # each line of the preprocessed text, every logical line kept at once, and a dict
    # entry for each '(' of the parser's __EXEC scan
    import tracemalloc
    text = make(128 * 1024)
    tracemalloc.start()
    try:
        mapped = Preprocessor(relative_resolver).run(tmp_path / "config.cpp", text)
        _, errors = parse_mapped(mapped)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert [e.code for e in errors] in ([], ["RTM710"])
    assert mapped.locate(mapped.size - 2).line == text.count("\n")  # still located
    assert peak < 12 * len(text) + 1_000_000, f"{peak / len(text):.1f} bytes a character"
