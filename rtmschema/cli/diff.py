"""``rtmschema diff A B [--tolerance T] [--format text|json]``: what differs between two animations."""

from __future__ import annotations

import argparse
import sys

from ..checks.report import json_text
from ..codec import load
from ..diff import diff, tolerance_of

_FORMATS = ("text", "json")


def _tolerance(text: str) -> float:
    try:
        return tolerance_of(float(text))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number of at least 0") from None


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "diff", help="say what differs between two animations, by data path",
        description="Compare two RTM files as animations, in any formats (a BMTR file against "
                    "its plain conversion): header counts, displacement, properties, bone "
                    "names, frame times and matrices, and the raw name fields of plain files. "
                    "Exit 0: the same (floats within --tolerance); 1: they differ; 2: a file "
                    "cannot be read.")
    p.add_argument("a", metavar="A")
    p.add_argument("b", metavar="B")
    p.add_argument("--tolerance", type=_tolerance, default=0.0, metavar="T",
                   help="largest difference of two floats that counts as the same (default 0; "
                        "1e-3 covers BMTR's quantisation: rotations to 1/32767, translations as "
                        "half floats)")
    p.add_argument("--format", choices=_FORMATS, default="text", help="output format (text)")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="the skeleton that converts binarised files (default OFP2_ManSkeleton)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    a, b = load(args.a, args.skeleton), load(args.b, args.skeleton)
    changes = diff(a, b, tolerance=args.tolerance)
    if args.format == "json":
        sys.stdout.write(json_text({"a": args.a, "b": args.b, "tolerance": args.tolerance,
                                    "same": not changes, "changes": [c.to_dict() for c in changes]},
                                   frozenset({"changes"})))
    else:
        sys.stdout.write("".join(f"{c}\n" for c in changes))
    return 1 if changes else 0
