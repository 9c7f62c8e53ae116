"""``rtmschema info FILE...``: what each file holds."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..animation import Animation
from ..codec import load
from ..errors import RtmError


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("info", help="print the format, frames, bones, times and properties of files")
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--json", action="store_true", help="one JSON document for all files")
    p.set_defaults(func=run)


def summary(anim: Animation) -> dict[str, Any]:
    """The facts ``info`` prints, as plain JSON-ready values."""
    times = anim.times
    return {
        "format": anim.format if anim.version is None else f"{anim.format} v{anim.version}",
        "frames": anim.n_frames,
        "bones": anim.n_bones,
        "time_range": [float(times.min()), float(times.max())] if len(times) else None,
        "properties": [list(p) for p in anim.properties],
        "displacement": [float(v) for v in anim.displacement],
        "bone_names": list(anim.bones),
    }


def _text(path: str, facts: dict[str, Any]) -> str:
    tr = facts["time_range"]
    lines = [
        f"{path}:",
        f"  format        {facts['format']}",
        f"  frames        {facts['frames']}",
        f"  bones         {facts['bones']}",
        f"  time range    {'-' if tr is None else f'{tr[0]:g} .. {tr[1]:g}'}",
        f"  displacement  ({', '.join(f'{v:g}' for v in facts['displacement'])})",
        f"  properties    {len(facts['properties'])}",
    ]
    lines += [f"    {phase:g}  {name!r} = {value!r}" for phase, name, value in facts["properties"]]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    status, docs = 0, []
    for path in args.files:
        try:
            facts = summary(load(path))
        except (RtmError, OSError) as exc:
            # One line per unreadable file, then go on with the others.
            print(f"{path}: error: {exc}", file=sys.stderr)
            docs.append({"path": path, "error": str(exc)})
            status = 2
            continue
        docs.append({"path": path, **facts})
        if not args.json:
            print(_text(path, facts))
    if args.json:
        json.dump({"files": docs}, sys.stdout, indent=2)
        print()
    return status
