"""Coverage-guided fuzzing of loads and check with atheris (libFuzzer).

    python tools/fuzz_atheris.py [-max_total_time=SECONDS] [libFuzzer flags...]

Seeds come from the real files in ../shared/corpus, the generated fuzz inputs
(``rtmschema fuzz``) and every input kept in tests/data/regressions; they and
the new inputs libFuzzer finds live in .fuzz/corpus (git-ignored), which
grows from run to run. An input that breaks an invariant
(:mod:`rtmschema.fuzz.invariants`), takes too long or too much memory is written to
tests/data/regressions/ by libFuzzer: fix the bug, keep the file, and the
tests replay it from then on.
"""

from __future__ import annotations

import operator
import shutil
import sys
from pathlib import Path

import atheris
from atheris.version_dependent import CMP_OP_SHIFT_AMOUNT

with atheris.instrument_imports(include=["rtmschema"]):
    import rtmschema.bmtr.codec
    import rtmschema.checks.checker
    import rtmschema.codec
    import rtmschema.fuzz.invariants

ROOT = Path(__file__).resolve().parent.parent
REGRESSIONS = ROOT / "tests" / "data" / "regressions"
CORPUS = ROOT.parent / "shared" / "corpus"


# atheris traces every `<`, `==`... of instrumented code through its native
# `_trace_cmp`, which leaks when an operand is a numpy array (measured: ~0.5 kB
# a comparison, 2 GB within 20,000 inputs of `check`). libFuzzer can use only
# the values of ints, strings and bytes anyway, so only those reach it.
_COMPARE = (operator.lt, operator.le, operator.eq, operator.ne, operator.gt, operator.ge)
_TRACED = (int, str, bytes)
_native_compare = atheris._trace_cmp


def _compare(left: object, right: object, op: int, counter: int, is_const: bool) -> object:
    if type(left) in _TRACED and type(right) in _TRACED:
        return _native_compare(left, right, op, counter, is_const)
    return _COMPARE[op >> CMP_OP_SHIFT_AMOUNT](left, right)


def one_input(data: bytes) -> None:
    global _native_compare
    # atheris.Fuzz() installs its libFuzzer-backed hooks on the module as it
    # starts, so the wrapper goes in on the first input.
    if atheris._trace_cmp is not _compare:
        _native_compare, atheris._trace_cmp = atheris._trace_cmp, _compare
    rtmschema.fuzz.invariants.check_invariants(data)


def seed_folder() -> Path:
    """The working corpus, topped up with the seeds."""
    folder = ROOT / ".fuzz" / "corpus"
    folder.mkdir(parents=True, exist_ok=True)
    for path in [*CORPUS.glob("*.rtm"), *REGRESSIONS.glob("*")]:
        if path.is_file():
            shutil.copy(path, folder / path.name)
    try:
        from rtmschema.fuzz import generate
    except ImportError:  # the schema-driven generator is optional here
        return folder
    generated = ROOT / ".fuzz" / "generated"
    generate(generated, count=200, seed=0)
    for path in generated.glob("*.rtm"):
        shutil.copy(path, folder / path.name)
    return folder


def main() -> None:
    REGRESSIONS.mkdir(parents=True, exist_ok=True)
    # libFuzzer writes an input that breaks something to the artifact prefix.
    args = [sys.argv[0], f"-artifact_prefix={REGRESSIONS}/", "-timeout=5", "-rss_limit_mb=2048",
            "-max_len=65536", *sys.argv[1:], str(seed_folder())]
    atheris.Setup(args, one_input)
    atheris.Fuzz()  # never returns: libFuzzer exits the process


if __name__ == "__main__":
    main()
