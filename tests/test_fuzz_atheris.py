"""CI's short, bounded coverage-guided fuzz pass (tools/fuzz_atheris.py)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from conftest import tree_env

ROOT = Path(__file__).resolve().parent.parent
SECONDS = 60


def test_a_short_fuzz_pass_finds_nothing():
    before = set((ROOT / "tests" / "data" / "regressions").iterdir())
    run = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "fuzz_atheris.py"), f"-max_total_time={SECONDS}",
         "-runs=1000000", "-print_final_stats=1"],
        cwd=ROOT, capture_output=True, text=True, timeout=SECONDS + 180, env=tree_env(),
    )
    log = run.stderr
    found = set((ROOT / "tests" / "data" / "regressions").iterdir()) - before
    assert run.returncode == 0 and not found, f"{sorted(found)}\n{log[-3000:]}"
    runs = int(re.search(r"stat::number_of_executed_units: (\d+)", log)[1])
    assert re.search(rf"Done {runs} runs in \d+ second", log), log[-2000:]
    assert runs >= 500, log[-2000:]  # ~100 a second here; far fewer means the harness is stuck
    # the harness keeps atheris's leaking compare hook off numpy arrays: flat at ~80 MB
    rss = [int(mb) for mb in re.findall(r" rss: (\d+)Mb", log)]
    assert rss and max(rss) < 400, log[-2000:]
