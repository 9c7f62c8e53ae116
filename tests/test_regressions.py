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


def _best_cpu(data: bytes, runs: int, bound: float) -> float:
    """The best of ``runs`` of this process's CPU time for loads plus check. The
    machine is shared (often 8 jobs on 2 cores): CPU time, which another job's load
    does not inflate as it does wall time, and the best of several runs."""
    _loads_and_check(data)  # warm: the schema loads once per process
    best = float("inf")
    for _ in range(runs):
        start = time.process_time()
        _loads_and_check(data)
        best = min(best, time.process_time() - start)
        if best < bound / 2:
            break
    return best


def _bound(data: bytes) -> float:
    return 0.010 + 0.1 * len(data) / 1e6


@pytest.mark.skipif(not SLOW, reason=f"no slow inputs at {SHARED}")
@pytest.mark.parametrize("path", SLOW, ids=[p.name for p in SLOW])
def test_slow_input_within_its_time(path):
    data = path.read_bytes()
    bound = _bound(data)
    best = _best_cpu(data, 15, bound)
    assert best < bound, f"{best * 1e3:.1f} ms on {len(data)} bytes (bound {bound * 1e3:.1f} ms)"
    assert [d.code for d in rtmschema.check(data) if d.code in ("RTM605", "RTM607")]  # still refused


# --- generated worst cases: as many properties (keystones) as the bytes hold, 1-byte texts ---

def _many_properties(kind: str, n: int) -> bytes:
    import numpy as np

    from rtmschema.animation import Animation, Property
    from rtmschema.bmtr.reader import Keystone
    from rtmschema.bmtr.writer import build_bmtr, rest_pose

    if kind.startswith("plain"):
        # 1-byte texts are shared objects; distinct 2-byte ones cost a string each
        letters = [chr(c) for c in range(ord("a"), ord("z") + 1)]
        props = (Property(0.5, "a", "b"),) * n if kind == "plain" else tuple(
            Property(0.5, letters[i % 26] + letters[i // 26 % 26], letters[i // 676 % 26] + "x")
            for i in range(n))
        return rtmschema.dumps(Animation((), np.zeros(1, np.float32), np.zeros((1, 0, 4, 3), np.float32),
                                         properties=props))
    return build_bmtr([], [0.0], *rest_pose(1, 0), keystones=[Keystone(0, "a", 0.5, "b")] * n,
                      version=int(kind[-1]))


WORST = [("plain", 20_000), ("plain", 100_000), ("plain-distinct", 100_000), ("bmtr4", 20_000),
         ("bmtr4", 100_000), ("bmtr5", 20_000), ("bmtr5", 100_000)]


@pytest.mark.parametrize("kind,n", WORST, ids=[f"{k}-{n}" for k, n in WORST])
def test_many_properties_within_their_time(kind, n):
    data = _many_properties(kind, n)
    anim = rtmschema.loads(data)
    assert len(anim.properties) == n
    assert anim.properties[-1] == ((0.5, "a", "b") if kind != "plain-distinct" else (0.5, "dy", "rx"))
    bound = _bound(data)
    best = _best_cpu(data, 15, bound)
    assert best < bound, f"{best * 1e3:.1f} ms on {len(data)} bytes (bound {bound * 1e3:.1f} ms)"
