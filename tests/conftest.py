"""Shared fixtures: the real files in ../shared/corpus and small generated animations."""

from __future__ import annotations

import csv
import gc
import os
import time
import tracemalloc
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import rtmschema
from rtmschema.schema.examples import build_example

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT.parent / "shared" / "corpus"


def tree_env() -> dict[str, str]:
    """The environment for a subprocess that must run this working tree's
    rtmschema, not whichever is installed: the tree first on PYTHONPATH."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    return env


def corpus_files(fmt_prefix: str) -> list[Path]:
    """Corpus files whose MANIFEST format starts with ``fmt_prefix`` ("RTM_", "BMTR")."""
    manifest = CORPUS / "MANIFEST.tsv"
    if not manifest.exists():
        return []
    with open(manifest, newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    return sorted(CORPUS / row["file"] for row in rows if row["format"].startswith(fmt_prefix))


PLAIN = corpus_files("RTM_")
BMTR = corpus_files("BMTR")

needs_corpus = pytest.mark.skipif(not PLAIN, reason=f"no corpus at {CORPUS}")


def plain_params():
    return pytest.mark.parametrize("path", PLAIN, ids=[p.name for p in PLAIN])


def make_animation(n_frames: int = 3, n_bones: int = 2, seed: int = 0, **kw) -> rtmschema.Animation:
    rng = np.random.default_rng(seed)
    return rtmschema.Animation(
        bones=kw.pop("bones", tuple(f"Bone{b}" for b in range(n_bones))),
        times=kw.pop("times", np.linspace(0, 1, n_frames, dtype=np.float32)),
        transforms=kw.pop(
            "transforms", rng.standard_normal((n_frames, n_bones, 4, 3)).astype(np.float32)),
        **kw,
    )


def best_time(fn, runs: int = 3) -> float:
    """Best wall time of ``fn()`` over ``runs`` calls: the least disturbed by a busy machine."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def _reference_workload() -> None:
    a = np.arange(64, dtype=np.float32)
    for i in range(300):
        (a * i).sum()
        sorted(range(30), key=lambda x: -x)


def reference_time() -> float:
    """Seconds of a fixed workload of Python calls and small numpy operations,
    like decoding and checking a small file (about 1 ms on a quiet machine).
    Timing bounds are in these units, measured in the same test, so that a busy
    or slow machine slows both sides: a bound then catches a 10x slowdown of
    the code under test without failing on a noisy CI machine."""
    return best_time(_reference_workload, runs=5)


def in_linear_time(make, check, n: int) -> None:
    """``make`` of sizes n and 10n each passes ``check``, and the larger takes well
    under a second and not much more than ten times the smaller (a quadratic step
    takes a hundred times: these took tens of seconds before)."""
    took = []
    for size in (n, 10 * n):
        gc.collect()  # a collection of what earlier tests left is not the code's time
        gc.disable()
        try:
            started = time.perf_counter()
            result = make(size)
            took.append(time.perf_counter() - started)
        finally:
            gc.enable()
        check(result)
    assert took[1] < 1.0 and took[1] < 30 * took[0] + 0.05


#: check_invariants on a mutated seed (up to 3.3 KB) took at most 7 reference units
#: in 300 hypothesis examples; the regressions, 82 (65 KB) and 196 (48 KB, 15,210
#: bone names). The bound is about 3x those: 15 units plus 10 per KB.
UNITS_FIXED, UNITS_PER_KB = 15, 10


def assert_bounded(data: bytes) -> None:
    """check_invariants on ``data`` within time and memory bounds that a lying
    count, a finding per byte or a 10x slowdown would break. Time is taken
    without tracemalloc (which slows allocation), memory in a second run; the
    first call in a process also loads the schema, so warm up first."""
    from rtmschema.fuzz.invariants import check_invariants

    check_invariants(b"")
    elapsed = best_time(lambda: check_invariants(data))
    unit = reference_time()
    tracemalloc.start()
    try:
        check_invariants(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    bound = UNITS_FIXED + UNITS_PER_KB * len(data) / 1000
    assert elapsed < bound * unit, f"{elapsed / unit:.1f} reference units on {len(data)} bytes; bound {bound:.0f}"
    assert peak < 64 * len(data) + 4_000_000, f"{peak} bytes on {len(data)} bytes"


def write_tree(tree: Mapping[str, Any], folder: Path) -> None:
    """Write an addon rule's example ``tree`` (schemas/addon.yaml) into ``folder``: a
    string is a text file, ``{rtm: EXAMPLE}`` an animation, ``{hex: "..."}`` raw bytes."""
    for name, content in tree.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, str):
            path.write_text(content, encoding="utf-8", newline="\n")
        elif isinstance(content, Mapping) and set(content) == {"rtm"}:
            path.write_bytes(build_example(content["rtm"] or {}))
        elif isinstance(content, Mapping) and set(content) == {"hex"}:
            path.write_bytes(bytes.fromhex(content["hex"]))
        else:
            raise ValueError(f"tree.{name}: expected text, {{rtm: ...}} or {{hex: ...}}")
