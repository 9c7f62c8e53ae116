"""``rtmschema fuzz -o DIR``: fuzz inputs from the schema, and their manifest."""

from __future__ import annotations

import argparse

from ..fuzz.generator import DEFAULT_COUNT, generate
from ..fuzz.manifest import MAX_SEED
from .arguments import whole_number

#: The most files one run writes.
MAX_COUNT = 1_000_000


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("fuzz", help="write valid, rule-breaking and damaged files with a "
                                    "manifest of what a checker must report")
    p.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="folder to write (created); the files an earlier run's manifest.json "
                        "there lists are replaced or removed, nothing else is written over")
    p.add_argument("--count", type=whole_number(0, MAX_COUNT), default=DEFAULT_COUNT, metavar="N",
                   help=f"files to write, 0..{MAX_COUNT} ({DEFAULT_COUNT})")
    p.add_argument("--seed", type=whole_number(0, MAX_SEED), default=0, metavar="S",
                   help="the same seed, the same files: 0..2^64-1 (0)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    manifest = generate(args.output, count=args.count, seed=args.seed)
    print(f"{len(manifest.entries)} files and manifest.json in {args.output}")
    return 0
