"""Write tests/data/addon_findings.json: the findings on the real addons in
../shared/addons (every config finding, and the animation findings at warning or
worse), which tests/test_addon.py compares with a fresh run.

    PYTHONPATH=. python tools/addon_findings.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from test_addon import ADDONS, GOLDEN, golden_rows  # noqa: E402


def main() -> int:
    rows = golden_rows(ADDONS)
    GOLDEN.write_text(json.dumps({"source": "../shared/addons", "findings": rows}, indent=1) + "\n",
                      encoding="utf-8")
    print(f"{len(rows)} findings in {GOLDEN.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
