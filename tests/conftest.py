"""Shared fixtures: the real files in ../shared/corpus and small generated animations."""

from __future__ import annotations

import csv
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import rtmschema

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT.parent / "shared" / "corpus"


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


def assert_bounded(data: bytes) -> None:
    """check_invariants on ``data`` within generous time and memory bounds for a
    shared machine; a lying count or a finding per byte would blow them by orders.
    Time is taken without tracemalloc (which slows allocation), memory in a second
    run; the first call in a process also loads the schema, so warm up first."""
    from rtmschema.fuzz.invariants import check_invariants

    check_invariants(b"")
    start = time.perf_counter()
    check_invariants(data)
    elapsed = time.perf_counter() - start
    tracemalloc.start()
    try:
        check_invariants(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert elapsed < 0.5, f"{elapsed:.3f} s on {len(data)} bytes"
    assert peak < 64 * len(data) + 4_000_000, f"{peak} bytes on {len(data)} bytes"
