"""``rtmschema docs (-o DIR | NAME)``: docs/format.md, bmtr.md, rules.md, text.md and settings.md
from the schemas."""

from __future__ import annotations

import argparse

from ..schema.docs import DOCS, generate, write_docs
from .errors import UsageError
from .outputs import write_output


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "docs",
        help="write the format, rule, text-form and settings docs generated from the schemas",
        description="Write format.md and bmtr.md (the plain and binarised layouts as tables) "
        "and rules.md (every check rule with its doc and examples), generated from "
        "schemas/rtm.yaml, schemas/bmtr.yaml and schemas/addon.yaml, text.md (the text "
        "form of `rtmschema dump`), generated from schemas/text.yaml, and settings.md (the "
        "settings of `rtmschema check`), generated from schemas/settings.yaml: all of them "
        "into the folder -o names, or one of them to stdout.",
    )
    parser.add_argument("name", nargs="?", choices=sorted(DOCS), metavar="NAME",
                        help=f"write only this one ({', '.join(sorted(DOCS))}); "
                             "to stdout without -o")
    parser.add_argument("-o", "--output", metavar="DIR",
                        help="folder to write into (created); the repository's is docs/")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.output is None:
        if args.name is None:
            raise UsageError("docs: name the folder to write into (-o docs/) "
                             f"or one document to print ({', '.join(sorted(DOCS))})")
        write_output(None, generate()[args.name])
        return 0
    for path in write_docs(args.output, only=args.name):
        print(path)
    return 0
