"""``rtmschema info``: facts per file, JSON for machines, one-line errors, exit 2."""

import json
import subprocess
import sys

import numpy as np

import rtmschema
from rtmschema.cli import main

from conftest import make_animation


def test_info_text_and_json(tmp_path, capsys):
    path = tmp_path / "a.rtm"
    rtmschema.dump(make_animation(5, 3, properties=[(0.5, "StepSound", "")],
                                  displacement=np.array([0, 0, -1.5], np.float32)), path)
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "frames        5" in out and "bones         3" in out
    assert "time range    0 .. 1" in out and "(0, 0, -1.5)" in out and "'StepSound'" in out
    assert main(["info", "--json", str(path)]) == 0
    doc = json.loads(capsys.readouterr().out)["files"][0]
    assert doc["frames"] == 5 and doc["bones"] == 3 and doc["format"] == "RTM_0101"
    assert doc["time_range"] == [0.0, 1.0] and doc["properties"] == [[0.5, "StepSound", ""]]
    assert doc["bone_names"] == ["Bone0", "Bone1", "Bone2"]


def test_info_bad_file_is_one_line_exit_2(tmp_path):
    path = tmp_path / "cut.rtm"
    path.write_bytes(rtmschema.dumps(make_animation(2, 2))[:100])
    run = subprocess.run([sys.executable, "-m", "rtmschema", "info", str(path), str(tmp_path / "none.rtm")],
                         capture_output=True, text=True)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 2 and "Traceback" not in run.stderr
    assert "frames[0].components[0].name at offset 100 (0x64)" in lines[0]
    assert lines[1].endswith("none.rtm: no such file or folder")


def test_broken_pipe_is_quiet(tmp_path):
    path = tmp_path / "a.rtm"
    rtmschema.dump(make_animation(2, 2), path)
    run = subprocess.run(f"'{sys.executable}' -m rtmschema info {' '.join([str(path)] * 2000)} | head -1",
                         shell=True, capture_output=True, text=True)
    assert run.stdout == f"{path}:\n"
    assert run.stderr == ""
