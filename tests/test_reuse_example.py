"""examples/reuse_grammar.py runs, and its fuzz part takes rtmschema.fuzz when there is one."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import types
from pathlib import Path

import pytest

from conftest import CORPUS, needs_corpus, tree_env

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "examples" / "reuse_grammar.py"


def run(*args: str) -> str:
    done = subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          timeout=120, cwd=ROOT, env=tree_env())
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_runs_on_the_example_file() -> None:
    out = run()
    assert "grammar: 21 frames x 18 bones; a frame record is 1444 bytes" in out
    assert "grammar: built 30974 bytes (same size: True)" in out
    assert "numpy: Pelvis       origin travels  0.9500" in out
    assert "builds back byte for byte" in out
    assert out.rstrip().endswith("crashed on none; 0 disagreements with rtmschema")


@needs_corpus
def test_runs_on_a_real_file_with_an_mdat_block() -> None:
    out = run(str(CORPUS / "MrClock8163__armaio__animation.rtm"))
    assert "0 disagreements with rtmschema" in out


def load_script() -> types.ModuleType:
    spec = importlib.util.spec_from_file_location("reuse_grammar", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_fuzz_inputs_come_from_rtmschema_fuzz_when_installed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    script = load_script()
    data = (ROOT / "examples" / "walk.rtm").read_bytes()
    calls = []

    def generate(folder: Path, count: int, seed: int) -> None:  # as tools/fuzz_atheris.py calls it
        calls.append((count, seed))
        folder.mkdir(parents=True)
        (folder / "a.rtm").write_bytes(data[:-1])
        (folder / "b.rtm").write_bytes(data)

    monkeypatch.setitem(sys.modules, "rtmschema.fuzz", types.SimpleNamespace(generate=generate))
    source, inputs = script.fuzz_inputs(data, tmp_path)
    assert (source, inputs, calls) == ("rtmschema.fuzz.generate", [data[:-1], data], [(200, 0)])


def test_tiny_reader_disagreement_is_reported(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    script = load_script()
    data = (ROOT / "examples" / "walk.rtm").read_bytes()
    monkeypatch.setattr(script, "tiny_reader", lambda blob: (["Pelvis"], []))
    monkeypatch.setattr(script, "fuzz_inputs", lambda d, out: ("test", [data, b"junk"]))
    with pytest.raises(SystemExit, match="input 0: tiny_reader reads other values than rtmschema\n"
                                         "input 1: tiny_reader accepts it, rtmschema says"):
        script.feed_the_reader(data, tmp_path)


def test_the_docs_page_shows_the_real_output() -> None:
    page = (ROOT / "docs" / "grammar-reuse.md").read_text(encoding="utf-8")
    shown = page.split("```text\n", 1)[1].split("```", 1)[0].splitlines()[1:]  # after the command
    assert shown == run().splitlines(), "docs/grammar-reuse.md shows old output of the example"
