"""The measurement behind RTM709's tolerances (schemas/addon.yaml): for every animation of
the corpus (../shared/corpus) and of the real addons (../shared/addons), the seam (the
largest change of any bone value from the last frame to the first) against the largest
change between consecutive frames, and their ratio.

    PYTHONPATH=. python tools/corpus_loop_seams.py

Cycles (walks, runs, trots, swims, turns, idles) come out at ratios up to 0.38,
transitions (stand to sit, dying, weapon raises) from 2 up; 2-frame poses at 0 or 1.
"""

from __future__ import annotations

import sys
from pathlib import Path

from rtmschema.checks.rules.addon import seam
from rtmschema.codec import decode

SHARED = Path(__file__).resolve().parent.parent.parent / "shared"


def main() -> int:
    files = sorted((SHARED / "corpus").glob("*.rtm")) + sorted((SHARED / "addons").rglob("*.rtm"))
    print(f"{'file':60} {'frames':>6} {'seam':>8} {'step':>8} {'ratio':>7}")
    for path in files:
        try:
            anim = decode(path.read_bytes(), None).animation
        except ValueError as exc:
            print(f"{path.name[:60]:60} cannot be read: {exc}")
            continue
        if anim.n_frames < 2 or anim.n_bones == 0:
            continue
        wrap, step = seam(anim.transforms)
        ratio = wrap / step if step else 0.0
        print(f"{path.name[:60]:60} {anim.n_frames:6d} {wrap:8.4f} {step:8.4f} {ratio:7.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
