"""What `rtmschema check` makes of an addon's inputs: configs named alone, configs that
cannot be read, addons that share a prefix (the command line, through a subprocess)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from conftest import write_tree

ROOT = Path(__file__).resolve().parent.parent
SKELETON = ('class CfgSkeletons { class A_Skeleton { skeletonBones[] = '
            '{"Pelvis", "", "Spine", "Pelvis", "Spine1", "Spine"}; }; };\n')
MOVES = ('class CfgMovesBasic;\nclass CfgMovesA: CfgMovesBasic {\n    skeletonName = "A_Skeleton";\n'
         '    class States { class Walk { file = "\\A\\anims\\walk.rtm"; looped = 0; }; };\n};\n')


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "rtmschema", "check", *args], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=60)


def test_a_config_named_alone_needs_no_skeleton_for_skeleton_rules(tmp_path):
    write_tree({"A/config.cpp": MOVES, "A/model.cfg": SKELETON}, tmp_path)
    # nothing a skeleton would check: as for their folder, a clean run
    done = cli("--select", "RTM401", "A/config.cpp", "A/model.cfg", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "2 files checked, 2 clean: 0 errors, 0 warnings, 0 info\n"
    # an animation among them, or a config read as one (--no-config): a skeleton is needed
    for named in (["A/config.cpp", "x.rtm"], ["--no-config", "A/config.cpp"]):
        done = cli("--select", "RTM401", *named, cwd=tmp_path)
        assert done.returncode == 2 and "RTM401 checks bones against a skeleton" in done.stderr
