"""Regenerate tests/data/corpus_findings.json: what ``rtmschema check`` finds on
every corpus file (the plain ones and the binarised ones), as
``{file: {code: [data path, ...]}}``.

    python tools/corpus_findings.py

Run it after a deliberate change to a rule (or to what the codec reads), and
review the diff: tests/test_checker.py compares the checker with this file.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT.parent / "shared" / "corpus"
GOLDEN = ROOT / "tests" / "data" / "corpus_findings.json"


def findings(path: Path) -> dict[str, list[str]]:
    from rtmschema import check

    out: dict[str, list[str]] = {}
    for d in check(path):
        out.setdefault(d.code, []).append(d.path)
    return dict(sorted(out.items()))


def main() -> int:
    files = sorted(CORPUS.glob("*.rtm"))
    if not files:
        print(f"no corpus at {CORPUS}", file=sys.stderr)
        return 2
    golden = {p.name: findings(p) for p in files}
    # one line per file and code, so that a diff shows what changed where
    files_json = []
    for name, codes in golden.items():
        inner = ",\n".join(f"    {json.dumps(code)}: {json.dumps(paths)}"
                           for code, paths in codes.items())
        files_json.append(f"  {json.dumps(name)}: {{\n{inner}\n  }}" if codes
                          else f"  {json.dumps(name)}: {{}}")
    GOLDEN.write_text("{\n" + ",\n".join(files_json) + "\n}\n")
    print(f"wrote {GOLDEN.relative_to(ROOT)}: {len(golden)} files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
