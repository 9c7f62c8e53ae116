"""``rtmschema convert IN -o OUT [--skeleton NAME|model.cfg[:Class]] [--format RTM_0101|BMTR]
[--version 3|4|5]``: any readable file as plain RTM (the default) or as BMTR."""

from __future__ import annotations

import argparse

from ..codec import FORMATS, dumps
from ..grammar import BMTR_VERSIONS
from .limits import add_limit_arguments, limits_from, load_named
from .outputs import refuse_input, write_output


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "convert",
        help="write a file (BMTR or plain) as plain RTM, or as BMTR with --format BMTR",
        description="Read IN (plain RTM_0101 / RTM_MDAT, or binarised BMTR v3, v4, v5) and write "
        "it to OUT as a plain RTM file (--format BMTR: binarised), atomically (OUT holds its "
        "old bytes or the new, never half). Binarised poses are relative to their parent bone: --skeleton gives the "
        "hierarchy that turns them into the plain format's absolute matrices.",
    )
    p.add_argument("input", metavar="IN")
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="the file to write ('-': stdout); never IN itself")
    p.add_argument(
        "--skeleton",
        metavar="NAME|model.cfg[:Class]",
        help="the skeleton for binarised files: a builtin name or a model.cfg (default OFP2_ManSkeleton)",
    )
    p.add_argument("--format", choices=FORMATS, default=FORMATS[0],
                   help="the format to write (default the plain RTM_0101; BMTR as `rtmschema binarize`)")
    p.add_argument("--version", type=int, choices=BMTR_VERSIONS,
                   help="with --format BMTR: its version (default IN's own when it is BMTR, else 5)")
    add_limit_arguments(p)
    p.set_defaults(func=run, parser=p)


def run(args: argparse.Namespace) -> int:
    if args.version is not None and args.format != "BMTR":
        args.parser.error("--version is for --format BMTR")
    refuse_input(args.output, [args.input])
    limits = limits_from(args)
    anim = load_named(args.input, args.skeleton, limits)
    write_output(args.output, dumps(anim, args.format, args.version, args.skeleton))
    return 0
