"""``rtmschema docs [-o DIR]``: write docs/format.md, bmtr.md, rules.md and text.md from the schemas."""

from __future__ import annotations

import argparse

from ..schema.docs import write_docs


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "docs",
        help="write the format, rule and text-form docs generated from the schemas",
        description="Write format.md and bmtr.md (the plain and binarised layouts as tables) "
        "and rules.md (every check rule with its doc and examples), generated from "
        "schemas/rtm.yaml, schemas/bmtr.yaml and schemas/addon.yaml, and text.md (the text form of "
        "`rtmschema dump`), generated from schemas/text.yaml.",
    )
    parser.add_argument("-o", "--output", metavar="DIR", default="docs",
                        help="folder to write into (default: docs)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    for path in write_docs(args.output):
        print(path)
    return 0
