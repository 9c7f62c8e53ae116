"""``rtmschema ksy [-o rtm.ksy]``: write the grammar as a Kaitai Struct spec."""

from __future__ import annotations

import argparse
import sys

from ..schema.ksy import dump_ksy, ksy_text


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "ksy",
        help="write the RTM grammar as a Kaitai Struct spec (.ksy)",
        description="Write the Kaitai Struct spec of the plain RTM format (with the optional "
        "RTM_MDAT block), generated from rtmschema.grammar.",
    )
    parser.add_argument("-o", "--output", metavar="OUT.ksy", help="file to write (default: stdout)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.output is None:
        sys.stdout.write(ksy_text())
    else:
        dump_ksy(args.output)
    return 0
