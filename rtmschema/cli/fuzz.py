"""``rtmschema fuzz -o DIR``: fuzz inputs from the schema, and their manifest."""

from __future__ import annotations

import argparse

from ..fuzz.generator import DEFAULT_COUNT, generate


def _count(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} is below 0")
    return value


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("fuzz", help="write valid, rule-breaking and damaged files with a "
                                    "manifest of what a checker must report")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="folder to write (created)")
    p.add_argument("--count", type=_count, default=DEFAULT_COUNT, metavar="N",
                   help=f"files to write ({DEFAULT_COUNT})")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="the same seed, the same files (0)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    manifest = generate(args.output, count=args.count, seed=args.seed)
    print(f"{len(manifest.entries)} files and manifest.json in {args.output}")
    return 0
