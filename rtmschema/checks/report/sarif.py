"""Findings as a SARIF 2.1.0 log, for GitHub code scanning and other viewers.

Rule metadata comes from the schema. An animation finding's region is its field's
bytes (the diagnostic's ``offset`` and ``length``), a config finding's its line and
column (``startLine``/``startColumn``); the data or class path is the logical location.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any
from urllib.parse import quote

from ... import __version__
from ..diagnostics import Severity
from . import FileResult, json_text
from ...schema import rule_specs

SCHEMA_URI = "https://json.schemastore.org/sarif-2.1.0.json"
_LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}
_ROOT = "SRCROOT"


def _uri(path: str) -> tuple[str, str | None]:
    """The artifact URI: relative to the working folder where possible. Links
    are not followed: the artifact is the path the findings were reported for."""
    absolute = Path(os.path.abspath(path))
    try:
        return quote(absolute.relative_to(Path.cwd()).as_posix()), _ROOT
    except ValueError:
        return absolute.as_uri(), None


def _location(uri: str, base: str | None) -> dict[str, Any]:
    return {"uri": uri, "uriBaseId": base} if base else {"uri": uri}


def _rule_metadata() -> list[dict[str, Any]]:
    out = []
    for code, rule in sorted(rule_specs().items()):
        out.append({
            "id": code,
            "name": rule.slug,
            "shortDescription": {"text": rule.summary},
            "fullDescription": {"text": rule.doc},
            "help": {"text": rule.doc, "markdown": f"**{code} {rule.slug}**: {rule.summary}\n\n{rule.doc}"},
            "defaultConfiguration": {"level": _LEVELS[Severity.parse(rule.severity)]},
        })
    return out


def render(results: Sequence[FileResult]) -> str:
    """The SARIF 2.1.0 log of ``results`` as JSON text, a line a result, artifact and
    notification."""
    rules = _rule_metadata()
    index = {rule["id"]: i for i, rule in enumerate(rules)}
    artifacts, found, notes = [], [], []
    for i, r in enumerate(results):
        uri, base = _uri(r.path)
        artifacts.append({"location": _location(uri, base)})
        artifact = {**_location(uri, base), "index": i}  # one object for all the file's results
        if r.error is not None:
            notes.append({"level": "error", "message": {"text": f"{r.path}: {r.error}"},
                          "locations": [{"physicalLocation": {"artifactLocation": artifact}}]})
        for d in r.diagnostics:
            region: dict[str, int] = {}
            if d.line is not None:  # a config's finding: a text region
                region = {"startLine": d.line, "startColumn": d.column or 1}
            elif d.offset is not None:
                region = {"byteOffset": d.offset, "byteLength": d.length or 0}
            found.append({
                "ruleId": d.code,
                "ruleIndex": index[d.code],
                "level": _LEVELS[d.severity],
                "message": {"text": f"{d.path}: {d.message}"},
                "locations": [{
                    "physicalLocation": {
                        "artifactLocation": artifact,
                        **({"region": region} if region else {}),
                    },
                    "logicalLocations": [{"fullyQualifiedName": d.path}],
                }],
            })
    run = {
        "tool": {"driver": {"name": "rtmschema", "version": __version__,
                            "semanticVersion": __version__, "rules": rules}},
        "originalUriBaseIds": {_ROOT: {"uri": Path.cwd().resolve().as_uri() + "/"}},
        "artifacts": artifacts,
        "invocations": [{"executionSuccessful": not notes,
                         "toolExecutionNotifications": notes}],
        "results": found,
    }
    log = {"$schema": SCHEMA_URI, "version": "2.1.0", "runs": [run]}
    return json_text(log, frozenset({"results", "artifacts", "toolExecutionNotifications"}))
