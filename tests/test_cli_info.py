"""``rtmschema info``: facts per file, JSON for machines, one-line errors, exit 2."""

import json
import subprocess
import sys

import numpy as np

import rtmschema
from rtmschema.cli import main

from conftest import make_animation, tree_env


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
                         capture_output=True, text=True, env=tree_env())
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 2 and "Traceback" not in run.stderr
    assert lines[0].startswith(f"rtmschema: error: {path}: frames[0].components[0].name at "
                               "offset 100 (0x64)")
    assert lines[1] == f"rtmschema: error: {tmp_path / 'none.rtm'}: no such file or folder"


def test_broken_pipe_is_quiet(tmp_path):
    path = tmp_path / "a.rtm"
    rtmschema.dump(make_animation(2, 2), path)
    run = subprocess.run(f"'{sys.executable}' -m rtmschema info {' '.join([str(path)] * 2000)} | head -1",
                         shell=True, capture_output=True, text=True, env=tree_env())
    assert run.stdout == f"{path}:\n"
    assert run.stderr == ""


def test_info_takes_folders_globs_format_and_skeleton(tmp_path, capsys):
    (tmp_path / "sub").mkdir()
    rtmschema.dump(make_animation(2, 2), tmp_path / "sub" / "a.rtm")
    rtmschema.dump(make_animation(3, 2), tmp_path / "sub" / "b.RTM")
    assert main(["info", "--format", "json", str(tmp_path)]) == 0
    by_folder = json.loads(capsys.readouterr().out)
    assert [f["frames"] for f in by_folder["files"]] == [2, 3]
    assert main(["info", "--json", str(tmp_path / "s*")]) == 0   # a glob matching a folder
    assert json.loads(capsys.readouterr().out) == by_folder
    assert main(["info", "--skeleton", "OFP2_ManSkeleton", str(tmp_path / "sub" / "a.rtm")]) == 0
    assert "frames        2" in capsys.readouterr().out
    run = subprocess.run([sys.executable, "-m", "rtmschema", "info", "--skeleton", "nope.cfg",
                          str(tmp_path)], capture_output=True, text=True)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.startswith("rtmschema: error: ") and "nope.cfg" in run.stderr
    assert len(run.stderr.splitlines()) == 1


def test_dump_converts_bmtr_through_the_skeleton_given(tmp_path, capsys):
    from rtmschema.schema.examples import build_example
    # spine is translated relative to its parent; pelvis is moved: through a skeleton where
    # spine's parent is pelvis, spine's absolute position moves with it, as a root it does not
    path = tmp_path / "b.rtm"
    path.write_bytes(build_example({"bmtr": {"translations": [
        {"frame": 0, "bone": 0, "xyz": [0, 5, 0]}, {"frame": 0, "bone": 1, "xyz": [0, 1, 0]}]}}))
    (tmp_path / "model.cfg").write_text(
        'class CfgSkeletons { class Flat { skeletonInherit = ""; '
        'skeletonBones[] = {"pelvis", "", "spine", "", "spine1", ""}; }; };\n')
    assert main(["dump", "--format", "json", str(path)]) == 0
    chained = json.loads(capsys.readouterr().out)
    assert main(["dump", "--format", "json", "--skeleton", f"{tmp_path / 'model.cfg'}:Flat",
                 str(path)]) == 0
    flat = json.loads(capsys.readouterr().out)
    assert chained != flat
    assert main(["info", "--json", "--skeleton", f"{tmp_path / 'model.cfg'}:Flat", str(path)]) == 0
    assert json.loads(capsys.readouterr().out)["files"][0]["format"].startswith("BMTR")
