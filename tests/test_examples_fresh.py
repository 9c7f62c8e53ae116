"""The committed examples/ are what tools/make_examples.py writes today."""

import subprocess
import sys
from pathlib import Path

import numpy as np

import rtmschema
from conftest import tree_env

ROOT = Path(__file__).resolve().parent.parent


def test_examples_are_regenerated(tmp_path):
    subprocess.run([sys.executable, str(ROOT / "tools" / "make_examples.py"), str(tmp_path)], check=True,
                   env=tree_env())
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["broken.rtm", "walk.rtm"]
    for name in written:
        fresh, kept = rtmschema.load(tmp_path / name), rtmschema.load(ROOT / "examples" / name)
        stale = f"examples/{name} is stale: run `make examples`"
        assert (fresh.bones, fresh.properties) == (kept.bones, kept.properties), stale
        assert fresh.times.tobytes() == kept.times.tobytes(), stale
        # sin/cos may differ in the last bit between numpy builds
        np.testing.assert_allclose(fresh.transforms, kept.transforms, atol=1e-6, err_msg=stale)
        assert [(d.code, d.path) for d in rtmschema.check(tmp_path / name)] == \
            [(d.code, d.path) for d in rtmschema.check(ROOT / "examples" / name)], stale
