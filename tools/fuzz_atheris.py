"""Coverage-guided fuzzing of loads and check with atheris (libFuzzer).

    python tools/fuzz_atheris.py [-max_total_time=SECONDS] [libFuzzer flags...]

Seeds come from the real files in ../shared/corpus, the generated fuzz inputs
(``rtmschema fuzz``) and every input kept in tests/data/regressions; they and
the new inputs libFuzzer finds live in .fuzz/corpus (git-ignored), which
grows from run to run. An input that breaks an invariant
(:mod:`rtmschema.invariants`), takes too long or too much memory is written to
tests/data/regressions/ by libFuzzer: fix the bug, keep the file, and the
tests replay it from then on.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import atheris

with atheris.instrument_imports(include=["rtmschema"]):
    import rtmschema.bmtr
    import rtmschema.checker
    import rtmschema.codec
    import rtmschema.invariants

ROOT = Path(__file__).resolve().parent.parent
REGRESSIONS = ROOT / "tests" / "data" / "regressions"
CORPUS = ROOT.parent / "shared" / "corpus"


def one_input(data: bytes) -> None:
    rtmschema.invariants.check_invariants(data)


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
