"""Every input a fuzzer ever found that broke something is replayed here."""

from pathlib import Path

import pytest

from conftest import assert_bounded

FOUND = sorted(p for p in (Path(__file__).parent / "data" / "regressions").iterdir()
               if p.is_file() and p.name != "README.md")


@pytest.mark.parametrize("path", FOUND, ids=[p.name for p in FOUND])
def test_regression(path):
    assert_bounded(path.read_bytes())


# --- slow inputs: ../shared/regressions (issue 9: loads + check within 10 ms + 0.1 s per MB) ---

import time  # noqa: E402

import rtmschema  # noqa: E402

SHARED = Path(__file__).resolve().parent.parent.parent / "shared" / "regressions"
SLOW = sorted(SHARED.glob("*.rtm")) if SHARED.is_dir() else []


def _loads_and_check(data: bytes) -> None:
    try:
        rtmschema.loads(data)
    except rtmschema.DecodeError:
        pass
    rtmschema.check(data)


@pytest.mark.skipif(not SLOW, reason=f"no slow inputs at {SHARED}")
@pytest.mark.parametrize("path", SLOW, ids=[p.name for p in SLOW])
def test_slow_input_within_its_time(path):
    data = path.read_bytes()
    _loads_and_check(data)  # warm: the schema loads once per process
    bound = 0.010 + 0.1 * len(data) / 1e6
    # The machine is shared (often 8 jobs on 2 cores): the best of several runs of this
    # process's own CPU time, which another job's load does not inflate as it does wall time.
    best = float("inf")
    for _ in range(15):
        start = time.process_time()
        _loads_and_check(data)
        best = min(best, time.process_time() - start)
        if best < bound / 2:
            break
    assert best < bound, f"{best * 1e3:.1f} ms on {len(data)} bytes (bound {bound * 1e3:.1f} ms)"
    assert [d.code for d in rtmschema.check(data) if d.code in ("RTM605", "RTM607")]  # still refused
