"""Skew and scale of the rotation parts of the plain corpus files: the figures behind the
RTM302 / RTM303 tolerances in schemas/rtm.yaml.

    python tools/corpus_transform_stats.py [CORPUS_DIR]   # default ../shared/corpus
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import rtmschema


def main(corpus: Path) -> None:
    worst_cos, worst_len, rows = [], [], []
    for path in sorted(corpus.glob("*.rtm")):
        if path.read_bytes()[:8] not in (b"RTM_0101", b"RTM_MDAT"):
            continue  # BMTR: another format
        axes = rtmschema.load(path).transforms[..., :3, :].reshape(-1, 3, 3).astype(np.float64)
        lengths = np.linalg.norm(axes, axis=2)
        unit = axes / lengths[..., None]
        cos = np.abs(np.stack([np.einsum("ij,ij->i", unit[:, a], unit[:, b])
                               for a, b in ((0, 1), (0, 2), (1, 2))], axis=1))  # fmt: skip
        worst_cos.append(cos.max(axis=1))
        worst_len.append(np.abs(lengths - 1).max(axis=1))
        rows.append((path.name, cos.max(), lengths.min(), lengths.max()))
    for name, c, lo, hi in rows:
        print(f"{name:60} max|cos| {c:.4f}  lengths {lo:.4f}..{hi:.4f}")
    cos, dev = np.concatenate(worst_cos), np.concatenate(worst_len)
    print(f"\n{len(rows)} files, {len(cos):,} matrices")
    print("max|cos| percentiles 99 / 99.9 / 100:", *(f"{np.percentile(cos, q):.4f}" for q in (99, 99.9, 100)))
    for t in (0.01, 0.015, 0.05):
        print(f"  matrices with max|cos| > {t}: {(cos > t).sum()}")
    print("max| |axis|-1 | percentiles 99 / 99.9 / 100:", *(f"{np.percentile(dev, q):.4f}" for q in (99, 99.9, 100)))
    for t in (0.005, 0.007, 0.02):
        print(f"  matrices with an axis length off by > {t}: {(dev > t).sum()}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2] / "shared" / "corpus")
