"""``rtmschema info PATH...``: what each file holds."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..animation import Animation
from ..codec import load
from ..errors import RtmError
from . import reason
from ..checks.files import expand


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("info", help="print the format, frames, bones, times and properties of files")
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="files, folders (searched recursively for *.rtm) or glob patterns")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="text (default) or json: one JSON document for all files")
    p.add_argument("--json", action="store_const", const="json", dest="format",
                   help="the same as --format json")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="the skeleton binarised files are converted through (default "
                        "OFP2_ManSkeleton)")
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


def _failed(path: str, message: str) -> dict[str, str]:
    print(f"rtmschema: error: {path}: {message}", file=sys.stderr)
    return {"path": path, "error": message}


def run(args: argparse.Namespace) -> int:
    skeleton = None
    if args.skeleton is not None:
        from ..skeleton import Skeleton
        skeleton = Skeleton.resolve(args.skeleton)  # once, and a bad one before any file
    docs, seen = [], set()
    for arg in args.paths:
        try:
            files = expand([arg])
        except FileNotFoundError as exc:
            docs.append(_failed(arg, reason(exc)))
            continue
        for path in (f for f in files if f not in seen):
            seen.add(path)
            try:
                facts = summary(load(path, skeleton))
            except (RtmError, OSError) as exc:
                # One line per unreadable file, then go on with the others.
                docs.append(_failed(path, reason(exc)))
                continue
            docs.append({"path": path, **facts})
            if args.format == "text":
                print(_text(path, facts))
    if args.format == "json":
        json.dump({"files": docs}, sys.stdout, indent=2)
        print()
    return 2 if any("error" in d for d in docs) else 0
