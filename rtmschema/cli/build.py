"""``rtmschema build TEXT -o FILE.rtm``: the binary file a text form describes."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..codec import dumps
from ..text.form import FORMATS, decode_text, from_text
from .dump import EXTENSIONS
from ..checks.files import Input, read_input
from .limits import add_limit_arguments, limits_from
from .outputs import refuse_input, write_output


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "build",
        help="turn a text form (from `rtmschema dump`) back into an RTM file",
        description="Check a text form against schemas/text.yaml and write the RTM file it "
        "describes, in its `format` (a binarised file's text builds a BMTR file of its version); "
        "a fault is reported with its line and key, and nothing is written.",
    )
    p.add_argument("text", metavar="TEXT", help="the text form, YAML or JSON ('-' for stdin)")
    p.add_argument("-o", "--output", metavar="FILE.rtm", required=True,
                   help="file to write ('-': stdout); never TEXT itself")
    p.add_argument("--format", choices=FORMATS,
                   help="insist on this format (default: from the extension of TEXT; "
                   "YAML reads JSON too)")
    add_limit_arguments(p, memory=False)
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="for a text of `format: BMTR`, which is written binarised again: the bone "
                   "hierarchy (default OFP2_ManSkeleton, as `rtmschema dump` read it)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    refuse_input(args.output, [args.text])
    data = read_input(Input(args.text, named=True), limits_from(args).file_bytes)
    fmt = args.format or EXTENSIONS.get(Path(args.text).suffix.lower())
    anim = from_text(decode_text(data), fmt)
    # A text of a binarised file builds a binarised file: the format is the text's.
    write_output(args.output, dumps(anim, anim.format, anim.version, args.skeleton))
    return 0
