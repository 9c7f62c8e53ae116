"""docs/text.md: the text form's schema as Markdown, with a dumped example.

Generated, never edited: ``python -m rtmschema.textdocs docs/text.md`` writes it
(tests/test_text_docs.py fails when it is stale).
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from typing import Any

import numpy as np

from .animation import Animation, Preserved, Property
from .fileio import atomic_write
from .text import padded_names, to_text
from .textschema import Reader, schema


def example() -> Animation:
    """Two bones, two frames, a property, junk after one name's NUL and a -0.0."""
    bones = ("Pelvis", "Spine")
    transforms = np.zeros((2, 2, 4, 3), np.float32)
    transforms[:, :, :3] = np.eye(3, dtype=np.float32)
    transforms[1, 1, 3] = (0.0, 0.05, -0.0)
    names = padded_names(bones).copy()
    names[1, 6:12] = np.frombuffer(b"\0ttPac", np.uint8)
    frame_names = np.broadcast_to(padded_names(bones), (2, 2, 32))
    return Animation(
        bones, np.array([0.0, 1.0], np.float32), transforms,
        displacement=np.array([0.0, 0.0, -1.62], np.float32),
        properties=(Property(0.5, "StepSound", ""),),
        preserved=Preserved(names, frame_names),
    )


def _type_name(reader: Reader, sch: dict[str, Any]) -> str:
    ref = sch.get("$ref", "").removeprefix("#/$defs/")
    sch = reader.resolve(sch)
    kind = sch["type"]
    if kind == "float32-row":
        name = f"float32-row of {sch['count']}"
    elif kind == "array":
        name = f"list of {_type_name(reader, sch['items'])}"
    elif kind == "object" and "propertyNames" in sch:
        name = f"map: bone index -> {_type_name(reader, sch['additionalProperties'])}"
    elif kind == "hex":
        name = f"hex, at most {sch['maxBytes']} bytes"
    else:
        name = kind
    return f"[{name}](#{ref.replace('_', '-')})" if ref else name


def _rows(reader: Reader, sch: dict[str, Any], path: str) -> Iterator[str]:
    """One table row per key, depth first; list items appear as ``key[]``."""
    sch = reader.resolve(sch)
    if sch["type"] == "array":
        yield from _rows(reader, sch["items"], path + "[]")
        return
    required = set(sch.get("required", ()))
    for key, sub in sch.get("properties", {}).items():
        full = f"{path}.{key}" if path else key
        resolved = reader.resolve(sub)
        doc = " ".join((sub.get("description") or resolved.get("description", "")).split())
        if "enum" in resolved:
            doc += " One of " + ", ".join(f"`{v}`" for v in resolved["enum"]) + "."
        yield f"| `{full}` | {_type_name(reader, sub)} | {'yes' if key in required else 'no'} | {doc} |"
        yield from _rows(reader, sub, full)


def markdown() -> str:
    root = schema()
    reader = Reader(root)
    lines = [
        "<!-- Generated from schemas/text.yaml by rtmschema.textdocs: do not edit. -->",
        f"# {root['title']}",
        "",
        root["description"].strip(),
        "",
        "`rtmschema dump FILE [-o OUT.yaml|OUT.json]` writes it; `rtmschema build TEXT -o "
        "FILE.rtm` reads it back. In Python: `rtmschema.to_text(anim, fmt)` and "
        "`rtmschema.from_text(text)`. JSON has the same keys; a value JSON cannot spell as a "
        "number (`.inf`, a NaN) is a string there. `build` rejects a text that breaks the "
        "schema with the line and key of the fault, e.g. `line 12, frames[0].time: expected "
        "a float32 value ...` (`rtmschema.TextError`, with `.line` and `.key`), and writes "
        "nothing.",
        "",
        "## Example",
        "",
        "```yaml",
        to_text(example()).rstrip("\n"),
        "```",
        "",
        "## Keys",
        "",
        "| key | type | required | meaning |",
        "|---|---|---|---|",
        *_rows(reader, root, ""),
        "",
        "## Rules across keys",
        "",
        *[f"- {rule}" for rule in root["constraints"]],
        "",
        "## Value types",
        "",
    ]
    for name, sch in root["$defs"].items():
        lines += [f"### {name.replace('_', '-')}", "", " ".join(sch["description"].split()), ""]
    return "\n".join(lines)


if __name__ == "__main__":
    atomic_write(sys.argv[1], markdown().encode("utf-8"))
