"""``rtmschema ksy [-o rtm.ksy]``: write the grammar as a Kaitai Struct spec."""

from __future__ import annotations

import argparse

from ..schema.ksy import ksy_text
from .outputs import write_output


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "ksy",
        help="write the RTM grammar as a Kaitai Struct spec (.ksy)",
        description="Write the Kaitai Struct spec of the plain RTM format (with the optional "
        "RTM_MDAT block), generated from rtmschema.grammar.",
    )
    parser.add_argument("-o", "--output", metavar="OUT.ksy",
                        help="file to write ('-' or none: stdout)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    write_output(args.output, ksy_text())
    return 0
