"""The fuzzer's manifest: each generated file and what a checker must say about it.

The JSON form is documented in :mod:`rtmschema.fuzz` and docs/fuzzing.md.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..fileio import atomic_write
from ..schema import Expected, rule_specs

FORMAT = "rtmschema-fuzz-manifest"
VERSION = 1
KINDS = ("valid", "rule", "damage")
#: Seeds are what numpy's SeedSequence takes: whole numbers from 0.
MAX_SEED = 2**64 - 1
#: Its name in the folder of the files it lists.
FILE_NAME = "manifest.json"
#: What an entry's file may be called: a plain name in that folder.
_FILE = re.compile(r"(?!\.\.?$)[A-Za-z0-9_.-]+", re.ASCII)


@dataclass(frozen=True)
class Fault:
    """Where a reader must give up: the decode rule's code, the offset, the data path."""

    code: str
    offset: int
    path: str


@dataclass(frozen=True)
class Expect:
    """The outcome of one file.

    ``findings`` must all be reported; nothing else may be reported at warning or
    error level, except, when ``others`` is set, about the bytes a damage made
    the reader misread (only with a ``fault``).
    """

    findings: tuple[Expected, ...] = ()
    fault: Fault | None = None
    others: bool = False

    def to_json(self) -> str | dict[str, Any]:
        codes = [{"code": f.code, "path": f.path} for f in self.findings]
        if self.fault is None:
            return {"codes": codes} if codes else "valid"
        fault = {"code": self.fault.code, "offset": self.fault.offset, "path": self.fault.path}
        return {"undecodable": fault, "also": codes, "others": "any" if self.others else "none"}

    @classmethod
    def from_json(cls, doc: str | dict[str, Any]) -> Expect:
        if doc == "valid":
            return cls()
        assert isinstance(doc, dict)
        key = "codes" if "codes" in doc else "also"
        findings = tuple(Expected(c["code"], c["path"]) for c in doc.get(key, ()))
        if "undecodable" not in doc:
            return cls(findings)
        f = doc["undecodable"]
        return cls(findings, Fault(f["code"], f["offset"], f["path"]), doc["others"] == "any")


@dataclass(frozen=True)
class Entry:
    """One generated file; ``skeleton`` ((bone, parent) pairs, parent "" for a
    root) is the skeleton to check it against, for the skeleton rules."""

    file: str
    kind: str
    expect: Expect
    description: str
    skeleton: tuple[tuple[str, str], ...] | None = None

    def to_json(self) -> dict[str, Any]:
        doc: dict[str, Any] = {"file": self.file, "kind": self.kind,
                               "expect": self.expect.to_json(), "description": self.description}
        if self.skeleton is not None:
            doc["skeleton"] = [list(pair) for pair in self.skeleton]
        return doc

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> Entry:
        skeleton = doc.get("skeleton")
        if not (isinstance(doc["file"], str) and _FILE.fullmatch(doc["file"])
                and doc["kind"] in KINDS and isinstance(doc["description"], str)
                and (skeleton is None or all(isinstance(b, str) and isinstance(p, str)
                                             for b, p in skeleton))):
            raise ValueError(f"not a manifest entry: {doc!r:.200}")
        return cls(doc["file"], doc["kind"], Expect.from_json(doc["expect"]), doc["description"],
                   None if skeleton is None else tuple((b, p) for b, p in skeleton))


@dataclass(frozen=True)
class Manifest:
    """A run's files. ``pending`` names the files a run not yet complete may have left in
    the folder: those it is about to write and the earlier run's it has yet to replace or
    remove (empty once complete), so that the next run removes them and nothing else."""

    seed: int
    entries: tuple[Entry, ...]
    pending: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "seed": self.seed,
            "count": len(self.entries),
            "rules": {code: {"slug": r.slug, "severity": r.severity} for code, r in rule_specs().items()},
            "files": [e.to_json() for e in self.entries],
            "pending": list(self.pending),
        }

    def write(self, folder: str | os.PathLike[str]) -> Path:
        """``folder``/manifest.json, replaced by a new file (a hard link elsewhere keeps its bytes)."""
        path = Path(folder) / FILE_NAME
        atomic_write(path, (json.dumps(self.to_json(), indent=1, allow_nan=False) + "\n").encode())
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Manifest:
        return cls.from_bytes(Path(path).read_bytes(), path)

    @classmethod
    def from_bytes(cls, data: bytes, path: str | os.PathLike[str] = FILE_NAME) -> Manifest:
        """The manifest that ``data`` (the JSON, as ``path`` holds it) says; a
        :class:`ValueError` for anything else."""
        try:
            doc = json.loads(data.decode("utf-8"))
            if (doc.get("format") == FORMAT and type(doc.get("version")) is int
                    and doc["version"] == VERSION and type(doc.get("seed")) is int
                    and 0 <= doc["seed"] <= MAX_SEED):
                pending = doc.get("pending", [])  # absent from manifests written before it was
                if not (isinstance(pending, list)
                        and all(isinstance(name, str) and _FILE.fullmatch(name) for name in pending)):
                    raise ValueError("pending: not file names")
                return cls(doc["seed"], tuple(Entry.from_json(e) for e in doc["files"]),
                           tuple(pending))
        except (ValueError, AttributeError, KeyError, TypeError, AssertionError, RecursionError):
            pass
        raise ValueError(f"{path}: not a {FORMAT} version {VERSION}")
