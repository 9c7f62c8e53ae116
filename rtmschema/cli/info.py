"""``rtmschema info PATH...``: what each file holds."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from ..animation import Animation
from ..codec import loads
from ..display import shown
from ..errors import RtmError
from ..fileio import reason
from .errors import error, note
from .interrupts import INTERRUPTS
from ..checks.files import expand, read_input
from .limits import add_limit_arguments, limits_from


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "info", help="print the format, frames, bones, times and properties of files",
        description="Print what each file holds. The time range is that of the finite "
                    "times; how many are not finite (NaN, infinite) is said beside it. In "
                    "JSON a number that is not finite is the string \"nan\", \"inf\" or "
                    "\"-inf\", since JSON has no such numbers.")
    p.add_argument("paths", nargs="+", metavar="PATH",
                   help="files, folders (searched for regular *.rtm files as by `check`) or "
                        "glob patterns")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="text (default) or json: one JSON document for all files")
    p.add_argument("--json", action="store_const", const="json", dest="format",
                   help="the same as --format json")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="the skeleton binarised files are converted through (default "
                        "OFP2_ManSkeleton)")
    add_limit_arguments(p)
    p.set_defaults(func=run)


def json_number(value: float) -> float | str:
    """A float as JSON can hold it: itself, or ``"nan"``, ``"inf"``, ``"-inf"``."""
    if math.isfinite(value):
        return value
    return "nan" if math.isnan(value) else "inf" if value > 0 else "-inf"


def summary(anim: Animation) -> dict[str, Any]:
    """The facts ``info`` prints, as plain JSON-ready values (non-finite numbers
    as :func:`json_number` strings)."""
    times = anim.times
    finite = times[np.isfinite(times)]
    return {
        "format": anim.format if anim.version is None else f"{anim.format} v{anim.version}",
        "frames": anim.n_frames,
        "bones": anim.n_bones,
        "time_range": [float(finite.min()), float(finite.max())] if len(finite) else None,
        "times_not_finite": int(len(times) - len(finite)),
        "properties": [[json_number(p.phase), p.name, p.value] for p in anim.properties],
        "displacement": [json_number(float(v)) for v in anim.displacement],
        "bone_names": list(anim.bones),
    }


def _g(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:g}"


def _text(path: str, facts: dict[str, Any]) -> str:
    tr, odd = facts["time_range"], facts["times_not_finite"]
    times = "-" if tr is None else f"{tr[0]:g} .. {tr[1]:g}"
    if odd:
        times += f" ({odd} of {facts['frames']} not finite)"
    lines = [
        f"{shown(path)}:",
        f"  format        {facts['format']}",
        f"  frames        {facts['frames']}",
        f"  bones         {facts['bones']}",
        f"  time range    {times}",
        f"  displacement  ({', '.join(map(_g, facts['displacement']))})",
        f"  properties    {len(facts['properties'])}",
    ]
    lines += [f"    {_g(phase)}  {name!r} = {value!r}" for phase, name, value in facts["properties"]]
    return "\n".join(lines)


def _failed(path: str, message: str) -> dict[str, str]:
    error(f"{shown(path)}: {message}")
    return {"path": path, "error": message}


def run(args: argparse.Namespace) -> int:
    skeleton = None
    if args.skeleton is not None:
        from ..skeleton import Skeleton
        skeleton = Skeleton.resolve(args.skeleton)  # once, and a bad one before any file
    limits = limits_from(args)
    items, notes = expand(args.paths)
    for message in notes:
        note(message)
    docs = []
    for item in items:
        INTERRUPTS.check()
        why = item.error
        if why is None:
            try:
                facts = summary(loads(read_input(item, limits.file_bytes), skeleton,
                                      limits=limits))
            except (RtmError, OSError, MemoryError) as exc:
                why = reason(exc)
        if why is not None:
            # One line per unreadable file, then go on with the others.
            docs.append(_failed(item.path, why))
            continue
        docs.append({"path": item.path, **facts})
        if args.format == "text":
            print(_text(item.path, facts))
    if not items:
        error(f"no file read: no *.rtm file in {', '.join(map(shown, args.paths))}")
    if args.format == "json":
        json.dump({"files": docs}, sys.stdout, indent=2, allow_nan=False)
        print()
    return 2 if not items or any("error" in d for d in docs) else 0
