"""``rtmschema dump FILE [-o OUT.yaml|OUT.json] [--format yaml|json] [--skeleton ...]``: the text form."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..text.form import FORMATS, to_text
from .limits import add_limit_arguments, limits_from, load_named
from .outputs import STDOUT, refuse_input, write_output

#: Output extension -> text format, when --format is not given.
EXTENSIONS = {".yaml": "yaml", ".yml": "yaml", ".json": "json"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "dump",
        help="write a file as lossless, editable text (YAML or JSON)",
        description="Write the text form of an RTM file (schemas/text.yaml, docs/text.md): "
        "header fields, properties, bone names, and per frame its time and one row of 12 "
        "matrix values per bone. `rtmschema build` turns it back into the same bytes.",
    )
    p.add_argument("file", metavar="FILE")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="file to write ('-' or none: stdout); never FILE itself")
    p.add_argument("--format", choices=FORMATS,
                   help="text format (default: from the extension of OUT, else yaml)")
    add_limit_arguments(p)
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="for a binarised FILE: the hierarchy its poses are converted through "
                   "(default OFP2_ManSkeleton); give `build` the same")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    refuse_input(args.output, [args.file])
    fmt = args.format
    if fmt is None and args.output not in (None, STDOUT):
        fmt = EXTENSIONS.get(Path(args.output).suffix.lower())
    limits = limits_from(args)
    anim = load_named(args.file, args.skeleton, limits)
    write_output(args.output, to_text(anim, fmt or "yaml"))
    return 0
