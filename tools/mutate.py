"""Mutation testing: plant one small bug at a time in the package and see which the tests catch.

    python tools/mutate.py [MODULE ...]      # run the named modules (default: all below)
    python tools/mutate.py --survivors [MODULE ...]  # only the last survivors not judged equivalent, on the tests as they are
    python tools/mutate.py --report          # only rewrite docs/mutation.md from the last runs

`cosmic-ray <https://pypi.org/project/cosmic-ray/>`_ makes the mutants and runs the
tests; this script gives each module the tests it needs (``MODULES``), runs them in a
copy of the working tree (``.mutate/repo-PID``, so the tree being edited is never
mutated; ``../shared`` is linked beside the copy, where the tests look for it, and
tests that run ``python -m rtmschema`` see the mutant through PYTHONPATH), and writes
``docs/mutation.md``: per module the mutants killed, survived and judged equivalent.
A mutant judged equivalent (no test can tell it from the original) is listed with
its reason in ``tools/mutation_equivalent.yaml``, keyed by the original line and the
mutated line, so the entry follows the code when lines move.

Slow (every mutant is a pytest run): ``make mutate``, never in CI. Runs are kept in
``.mutate/`` per module; the report says which commit and source each was made on.
"""

from __future__ import annotations

import argparse
import ast
import hashlib
import json
import os
import re
import shlex
import shutil
import sqlite3
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
WORK = ROOT / ".mutate"
#: This run's copy of the tree (one per run, so that runs of different modules can overlap).
COPY = WORK / f"repo-{os.getpid()}"
EQUIVALENT = ROOT / "tools" / "mutation_equivalent.yaml"
REPORT = ROOT / "docs" / "mutation.md"

# Test files run in this order with -x (pytest collects them all first, then stops at the
# first failure), so the quick ones that kill most come first and the slow ones last: in
# the runs so far the first one or two files of each area (about a second each) killed
# most of its mutants; test_grammar.py (4 s) killed 2 of grammar.py's 125, so it goes last.
_GRAMMAR = ("test_codec.py", "test_offsets.py", "test_schema.py", "test_schema_drift.py", "test_engines.py",
            "test_roundtrip_props.py", "test_grammar.py")
_BMTR = ("test_bmtr_bytes.py", "test_bmtr.py", "test_bmtr_load.py", "test_bmtr_check.py",
         "test_schema_drift_bmtr.py", "test_bmtr_limits.py", "test_bmtr_write.py")
_RULES = ("test_rule_boundaries.py", "test_bmtr_bytes.py", "test_checker.py", "test_corpus_hand_checked.py",
          "test_bmtr_check.py")
_OUTPUTS = ("test_outputs.py", "test_cli_report.py", "test_cli_check.py", "test_cli_settings.py", "test_cli_fix.py",
            "test_checker.py")

#: module -> (area, the test files it needs). The five areas issue 16 names.
MODULES: dict[str, tuple[str, tuple[str, ...]]] = {
    "rtmschema/grammar.py": ("grammar and codec", ("test_bmtr_bytes.py",) + _GRAMMAR),
    "rtmschema/layout.py": ("grammar and codec", _GRAMMAR),
    # the time bounds last: a mutant that only slows the bulk reading down is caught there
    "rtmschema/walk.py": ("grammar and codec", ("test_walk.py", "test_walk_records.py") + _GRAMMAR
                          + ("test_regressions.py",)),
    "rtmschema/codec.py": ("grammar and codec", _GRAMMAR),
    "rtmschema/decoded.py": ("grammar and codec", ("test_spans.py",) + _GRAMMAR),  # spans: their own tests
    "rtmschema/namefields.py": ("grammar and codec", ("test_rule_boundaries.py", "test_fixes.py", "test_diff.py")
                                + _GRAMMAR + ("test_text.py",)),
    "rtmschema/bmtr/reader.py": ("BMTR reader and conversion", _BMTR),
    "rtmschema/bmtr/codec.py": ("BMTR reader and conversion", _BMTR),
    "rtmschema/bmtr/lzo.py": ("BMTR reader and conversion", _BMTR),
    "rtmschema/checks/checker.py": ("rules", _RULES),
    "rtmschema/checks/rules/base.py": ("rules", _RULES),
    "rtmschema/checks/rules/bmtr.py": ("rules", _RULES),
    "rtmschema/checks/rules/names.py": ("rules", _RULES),
    "rtmschema/checks/rules/properties.py": ("rules", _RULES),
    "rtmschema/checks/rules/skeleton.py": ("rules", _RULES),
    "rtmschema/checks/rules/structure.py": ("rules", _RULES),
    "rtmschema/checks/rules/times.py": ("rules", _RULES),
    "rtmschema/checks/rules/transforms.py": ("rules", _RULES),
    "rtmschema/checks/diagnostics.py": ("outputs (text, JSON, SARIF)", _OUTPUTS),
    "rtmschema/checks/report/__init__.py": ("outputs (text, JSON, SARIF)", _OUTPUTS),
    "rtmschema/checks/report/text.py": ("outputs (text, JSON, SARIF)", _OUTPUTS),
    "rtmschema/checks/report/json.py": ("outputs (text, JSON, SARIF)", _OUTPUTS),
    "rtmschema/checks/report/sarif.py": ("outputs (text, JSON, SARIF)", _OUTPUTS),
    "rtmschema/checks/report/statistics.py": ("outputs (text, JSON, SARIF)", _OUTPUTS),
    "rtmschema/fileio.py": ("file writer", ("test_write_failures.py", "test_fileio.py")),
}

#: The mutations run: the small slips a reviewer plants (a boundary off by one, a
#: condition negated, a sign or an operator swapped, a constant nudged, a loop or
#: a decorator dropped). cosmic-ray's every-operator-for-every-operator swaps and
#: its random variable replacers are left out: they multiply the count with
#: mutants that mostly fail to import, and make the table differ between runs.
OPERATORS = re.compile(
    r"core/(ReplaceComparisonOperator_(Lt_LtE|LtE_Lt|Gt_GtE|GtE_Gt|Lt_GtE|GtE_Lt|Gt_LtE|LtE_Gt"
    r"|Eq_NotEq|NotEq_Eq|Is_IsNot|IsNot_Is)"
    r"|ReplaceBinaryOperator_(Add_Sub|Sub_Add|Mul_Div|Div_Mul|FloorDiv_Mul|Mod_FloorDiv|Pow_Mul"
    r"|BitAnd_BitOr|BitOr_BitAnd|LShift_RShift|RShift_LShift)"
    r"|ReplaceUnaryOperator_USub_UAdd|AddNot|ReplaceTrueWithFalse|ReplaceFalseWithTrue"
    r"|ReplaceAndWithOr|ReplaceOrWithAnd|ReplaceBreakWithContinue|ReplaceContinueWithBreak"
    r"|NumberReplacer|ZeroIterationForLoop|ExceptionReplacer|RemoveDecorator)"
)


def _slug(module: str) -> str:
    return module.removesuffix(".py").replace("/", ".")


def _sha(path: Path) -> str:
    """The module's code, without its comments and docstrings (which no mutant
    touches: editing them leaves a measurement standing), hashed."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) \
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            node.body = body[1:] or [ast.Pass()]
    return hashlib.sha256(ast.dump(tree).encode()).hexdigest()[:12]


def _same(recorded: str, path: Path) -> bool:
    """Whether a run recorded as ``recorded`` measured the module as it is (runs
    before the hash left comments out recorded the file's bytes)."""
    return recorded in (_sha(path), hashlib.sha256(path.read_bytes()).hexdigest()[:12])


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()


#: The commit the copy was made from, and whether it had uncommitted edits.
COPIED: dict[str, object] = {}


def make_copy() -> None:
    """The working tree's files (edits included, ignored files not) in COPY."""
    COPIED.update(commit=_git("rev-parse", "--short", "HEAD"),
                  dirty=bool(_git("status", "--porcelain", "--untracked-files=no")))
    for name in _git("ls-files", "-co", "--exclude-standard", "-z").split("\0"):
        src = ROOT / name
        if name and src.is_file() and not name.startswith(".mutate/"):
            dst = COPY / name
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
    # schemas/ ships as rtmschema.schemas (package-dir): an editable install elsewhere
    # would map that name to its own tree's schemas, so the copy's come first
    (COPY / "rtmschema" / "schemas").symlink_to("../schemas")
    link = WORK / "shared"
    if not link.exists() and (ROOT.parent / "shared").exists():
        link.symlink_to((ROOT.parent / "shared").resolve())


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(COPY), "PYTHONDONTWRITEBYTECODE": "1"}


#: The largest corpus files (over 240 KB) take most of a run's time and reach no code
#: the smaller files of the same formats do not, so the mutation runs leave them out.
BIG_CORPUS = ("SwimFront", "StandIdle", "dogpet", "anim_inspect_assaultrifle", "man_carry",
              "RopeFX_01_Jump", "m249_reload_stand", "WalkBack")


def _test_command(tests: tuple[str, ...]) -> list[str]:
    present = [f"tests/{t}" for t in tests if (COPY / "tests" / t).exists()]
    return [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
            "--deselect", "tests/test_fuzz_atheris.py", "-k", f"not ({' or '.join(BIG_CORPUS)})", *present]


def run_module(module: str, again: bool = False) -> None:
    area, tests = MODULES[module]
    slug = _slug(module)
    command = _test_command(tests)
    start = time.perf_counter()
    baseline = subprocess.run(command, cwd=COPY, env=_env(), capture_output=True, text=True)
    took = time.perf_counter() - start
    if baseline.returncode != 0:
        sys.exit(f"{module}: the tests fail without a mutant:\n{baseline.stdout[-3000:]}")
    config = WORK / f"{slug}.toml"
    db = WORK / f"{slug}.sqlite"
    config.write_text(
        "[cosmic-ray]\n"
        f"module-path = {json.dumps(module)}\n"
        # a mutant that makes the tests hang (a loop that never ends) counts as killed
        f"timeout = {max(30.0, 4 * took):.0f}\n"
        "excluded-modules = []\n"
        f"test-command = {json.dumps(shlex.join(command))}\n"
        "[cosmic-ray.distributor]\nname = \"local\"\n"
    )
    meta = WORK / f"{slug}.json"
    same = meta.exists() and db.exists() and _same(json.loads(meta.read_text())["source"], COPY / module)
    if again and same:
        # the same mutants: only those that survived, and are not judged equivalent, are
        # tried on the tests as they are now (an equivalent one would survive again)
        equivalent = _equivalents()
        with sqlite3.connect(db) as con:
            again_ids = [job for job, diff in con.execute(
                "SELECT job_id, diff FROM work_results WHERE test_outcome = 'SURVIVED'")
                if (module, *_changed_lines(diff or "")) not in equivalent]
            con.executemany("DELETE FROM work_results WHERE job_id = ?", [(j,) for j in again_ids])
        print(f"{module}: baseline {took:.1f} s; {len(again_ids)} survivors tried again", flush=True)
    else:
        subprocess.run([sys.executable, "-m", "cosmic_ray.cli", "init", str(config), str(db), "--force"],
                       cwd=COPY, env=_env(), check=True)
        skipped = _skip_unlisted(db, COPY / module)
        print(f"{module}: baseline {took:.1f} s; {skipped} mutants of unlisted operators "
              "or in annotations skipped", flush=True)
    # written before the run too, so that an interrupted run can go on with --survivors
    meta.write_text(json.dumps({
        "module": module, "commit": COPIED["commit"], "dirty": COPIED["dirty"],
        "source": _sha(COPY / module), "tests": list(tests), "baseline_s": round(took, 1),
    }))
    subprocess.run([sys.executable, "-m", "cosmic_ray.cli", "exec", str(config), str(db)],
                   cwd=COPY, env=_env(), check=True)


def _annotation_lines(module: Path) -> set[tuple[int, int]]:
    """(line, column) of every character inside an annotation, which a module with
    ``from __future__ import annotations`` never evaluates: mutants there cannot
    change behaviour, so they are not run."""
    tree = ast.parse(module.read_text())
    if not any(isinstance(n, ast.ImportFrom) and n.module == "__future__"
               and any(a.name == "annotations" for a in n.names) for n in tree.body):
        return set()
    inside: set[tuple[int, int]] = set()
    for node in ast.walk(tree):
        notes = []
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            notes.append(node.returns)
        if isinstance(node, ast.arg):
            notes.append(node.annotation)
        if isinstance(node, ast.AnnAssign):
            notes.append(node.annotation)
        for note in filter(None, notes):
            for line in range(note.lineno, note.end_lineno + 1):
                first = note.col_offset if line == note.lineno else 0
                last = note.end_col_offset if line == note.end_lineno else 10_000
                inside.update((line, col) for col in range(first, last))
    return inside


def _skip_unlisted(db: Path, module: Path) -> int:
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    annotations = _annotation_lines(module)
    n = 0
    with use_db(str(db)) as work_db:
        for item in list(work_db.pending_work_items):
            if not all(OPERATORS.fullmatch(m.operator_name) and tuple(m.start_pos) not in annotations
                       for m in item.mutations):
                work_db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED,
                                                           output="not in OPERATORS, or in an annotation"))
                n += 1
    return n


def _changed_lines(diff: str) -> tuple[str, str]:
    """The original and the mutated line of a one-line mutant's diff, stripped."""
    old = [ln[1:].strip() for ln in diff.splitlines() if ln.startswith("-") and not ln.startswith("---")]
    new = [ln[1:].strip() for ln in diff.splitlines() if ln.startswith("+") and not ln.startswith("+++")]
    old, new = [ln for ln in old if ln], [ln for ln in new if ln]  # blank lines a reformat moved
    return " / ".join(old), " / ".join(new)


def _equivalents() -> dict[tuple[str, str, str], str]:
    entries = yaml.safe_load(EQUIVALENT.read_text()) if EQUIVALENT.exists() else []
    return {(e["module"], e["line"].strip(), e["mutant"].strip()): e["reason"] for e in entries or []}


def collect(module: str) -> dict | None:
    """Counts, survivors and equivalents of the last run of ``module``."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    slug = _slug(module)
    db, meta = WORK / f"{slug}.sqlite", WORK / f"{slug}.json"
    if not db.exists() or not meta.exists():
        return None
    info = json.loads(meta.read_text())
    equivalent = _equivalents()
    out = {**info, "area": MODULES[module][0], "killed": 0, "survived": [], "equivalent": [], "pending": 0,
           "stale": not _same(info["source"], ROOT / module)}
    with use_db(str(db), WorkDB.Mode.open) as work_db:
        results = dict(work_db.results)
        for item in work_db.work_items:
            result = results.get(item.job_id)
            if result is None:
                out["pending"] += 1
                continue
            if result.worker_outcome == WorkerOutcome.SKIPPED:
                continue
            if result.test_outcome != TestOutcome.SURVIVED:
                out["killed"] += 1  # a failing, crashing or hanging test run
                continue
            m = item.mutations[0]
            old, new = _changed_lines(result.diff or "")
            entry = {"line": m.start_pos[0], "operator": m.operator_name.removeprefix("core/"),
                     "old": old, "new": new}
            reason = equivalent.get((module, old, new))
            if reason is None:
                out["survived"].append(entry)
            else:
                out["equivalent"].append({**entry, "reason": reason})
    return out


def _code(text: str) -> str:
    return "`" + text.replace("`", "'").replace("|", "\\|") + "`"


def write_report() -> None:
    rows = [r for r in (collect(m) for m in MODULES) if r is not None]
    lines = [
        "# Mutation testing",
        "",
        "Generated by `make mutate` (`tools/mutate.py`, cosmic-ray): every mutant is one small",
        "planted bug (a boundary off by one, a condition negated, an operator swapped, a constant",
        "nudged, a loop or decorator dropped) in one module, tested with the tests that module",
        "needs. *Killed*: a test failed (or hung). *Survived*: every test passed; each one below",
        "is a gap in the tests. *Equivalent*: no input can tell the mutant from the original; the",
        "reason is given (`tools/mutation_equivalent.yaml`). The score is killed / (all - equivalent).",
        "*Measured on*: the commit whose tree was mutated; *source changed since* marks a module",
        "that differs now from what was measured; *not run*: mutants the run did not reach.",
        "",
        "| module | area | measured on | mutants | killed | survived | equivalent | score |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    area_totals: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0])
    for r in rows:
        n_surv, n_eq = len(r["survived"]), len(r["equivalent"])
        total = r["killed"] + n_surv + n_eq
        score = r["killed"] / (total - n_eq) if total > n_eq else 1.0
        commit = r["commit"] + ("+edits" if r["dirty"] else "") + (" (source changed since)" if r["stale"] else "")
        pending = f" ({r['pending']} not run)" if r["pending"] else ""
        lines.append(f"| `{r['module']}` | {r['area']} | {commit} | {total}{pending} | {r['killed']} "
                     f"| {n_surv} | {n_eq} | {score:.0%} |")
        t = area_totals[r["area"]]
        t[0] += r["killed"]
        t[1] += n_surv
        t[2] += n_eq
    lines += ["", "| area | killed | survived | equivalent | score |", "| --- | ---: | ---: | ---: | ---: |"]
    for area, (k, s, e) in area_totals.items():
        lines.append(f"| {area} | {k} | {s} | {e} | {k / (k + s) if k + s else 1:.0%} |")
    for title, key in (("Survivors", "survived"), ("Judged equivalent", "equivalent")):
        lines += ["", f"## {title}", ""]
        found = False
        for r in rows:
            for e in r[key]:
                found = True
                why = f" {e['reason']}" if key == "equivalent" else ""
                lines.append(f"- `{r['module']}`:{e['line']} {e['operator']}: {_code(e['old'])} "
                             f"-> {_code(e['new'])}.{why}")
        if not found:
            lines.append("None.")
    REPORT.write_text("\n".join(lines) + "\n")
    print(f"wrote {REPORT.relative_to(ROOT)}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modules", nargs="*", help=f"modules to run (default all): {', '.join(MODULES)}")
    parser.add_argument("--report", action="store_true", help="only rewrite docs/mutation.md")
    parser.add_argument("--survivors", action="store_true",
                        help="try only the last run's survivors again (where the module is unchanged)")
    args = parser.parse_args(argv)
    unknown = [m for m in args.modules if m not in MODULES]
    if unknown:
        parser.error(f"not a module of MODULES: {', '.join(unknown)}")
    if not args.report:
        WORK.mkdir(exist_ok=True)
        make_copy()
        try:
            for module in args.modules or MODULES:
                run_module(module, again=args.survivors)
        finally:
            shutil.rmtree(COPY)
    write_report()


if __name__ == "__main__":
    main()
