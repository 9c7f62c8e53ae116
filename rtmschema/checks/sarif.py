"""Findings as a SARIF 2.1.0 log, for GitHub code scanning and other viewers.

Rule metadata comes from the schema. An animation finding's region is its field's
bytes (``byteOffset``/``byteLength``), a config finding's its line and column
(``startLine``/``startColumn``); the data or class path is the logical location.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from functools import cache
from pathlib import Path
from typing import Any
from urllib.parse import quote

from construct import Array, Const, Construct, Select, SizeofError, Struct

from .. import __version__, grammar
from .diagnostics import Severity
from ..errors import PathPart
from ..layout import PATH_NAMES, unwrap
from .report import FileResult
from ..schema import rule_specs

SCHEMA_URI = "https://json.schemastore.org/sarif-2.1.0.json"
_LEVELS = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}
_ROOT = "SRCROOT"

_Key = tuple[PathPart | None, ...]


@cache
def _sizes() -> dict[_Key, int]:
    """Size in bytes of every fixed-size field of the grammar, by data path
    with the indexes left out (None)."""
    sizes: dict[_Key, int] = {}

    def visit(con: Construct, key: _Key) -> None:
        con = unwrap(con)
        try:
            sizes[key] = con.sizeof()
        except SizeofError:
            pass  # sized by a count, or variable (strings)
        if isinstance(con, Struct):
            for sc in con.subcons:
                if sc.name:
                    visit(sc, key + PATH_NAMES.get(sc.name, (sc.name,)))
        elif isinstance(con, Array):
            visit(con.subcon, key + (None,))
        elif isinstance(con, Select):  # Optional(block)
            visit(con.subcons[0], key)
        elif isinstance(con, Const):
            visit(con.subcon, key)

    visit(grammar.RtmFile, ())
    return sizes


def byte_length(parts: Sequence[PathPart]) -> int | None:
    """Size of the field at a data path, if the grammar fixes it."""
    return _sizes().get(tuple(None if isinstance(p, int) else p for p in parts))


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


def to_sarif(results: Sequence[FileResult]) -> str:
    """The SARIF 2.1.0 log of ``results`` as JSON text."""
    rules = _rule_metadata()
    index = {rule["id"]: i for i, rule in enumerate(rules)}
    artifacts, found, notes = [], [], []
    for i, r in enumerate(results):
        uri, base = _uri(r.path)
        artifacts.append({"location": _location(uri, base)})
        if r.error is not None:
            notes.append({"level": "error", "message": {"text": f"{r.path}: {r.error}"},
                          "locations": [{"physicalLocation": {
                              "artifactLocation": {**_location(uri, base), "index": i}}}]})
        for d in r.diagnostics:
            region: dict[str, int] = {}
            if d.line is not None:  # a config's finding: a text region
                region = {"startLine": d.line, "startColumn": d.column or 1}
            elif d.offset is not None:
                region = {"byteOffset": d.offset}
                size = byte_length(d.parts)
                if size is not None:
                    region["byteLength"] = size
            found.append({
                "ruleId": d.code,
                "ruleIndex": index[d.code],
                "level": _LEVELS[d.severity],
                "message": {"text": f"{d.path}: {d.message}"},
                "locations": [{
                    "physicalLocation": {
                        "artifactLocation": {**_location(uri, base), "index": i},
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
    return json.dumps(log, indent=2) + "\n"
