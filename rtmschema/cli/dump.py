"""``rtmschema dump FILE [-o OUT.yaml|OUT.json] [--format yaml|json] [--skeleton ...]``: the text form."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..codec import load
from ..fileio import atomic_write
from ..text.form import FORMATS, to_text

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
    p.add_argument("-o", "--output", metavar="OUT", help="file to write (default: stdout)")
    p.add_argument("--format", choices=FORMATS,
                   help="text format (default: from the extension of OUT, else yaml)")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="for a binarised FILE: the hierarchy its poses are converted through "
                   "(default OFP2_ManSkeleton); give `build` the same")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    fmt = args.format
    if fmt is None and args.output is not None:
        fmt = EXTENSIONS.get(Path(args.output).suffix.lower())
    text = to_text(load(args.file, args.skeleton), fmt or "yaml")
    if args.output is None:
        sys.stdout.write(text)
    else:
        atomic_write(args.output, text.encode("utf-8"))
    return 0
