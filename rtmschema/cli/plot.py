"""``rtmschema plot FILE -o OUT.png``: translation and rotation of bones against frame time."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..codec import load
from ..fileio import atomic_write
from ..view.skeleton import choose_skeleton


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plot", help="plot bones' translation and rotation against frame time (PNG)",
        description="Plot, for each bone of --bones (default: the six that move most), its "
        "translation (x, y, z) and its rotation angle from the rest pose against frame time, "
        "with the properties and keystones (step sounds) as dashed lines and the frames whose "
        "times break RTM101 or RTM102 marked in red. Needs the plot extra: "
        "pip install 'rtmschema[plot]'.")
    p.add_argument("input", metavar="FILE")
    p.add_argument("-o", "--output", metavar="OUT.png", required=True)
    p.add_argument("--bones", nargs="+", metavar="BONE",
                   help="bones to plot, by name (letter case ignored, as the game does)")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="the skeleton for decoding binarised files (default: the one the configs "
                        "of the addon FILE is in choose for it, else OFP2_ManSkeleton)")
    p.set_defaults(func=run, parser=p)


def run(args: argparse.Namespace) -> int:
    if Path(args.output).suffix.lower() != ".png":
        args.parser.error(f"-o {args.output}: the plot is a PNG; name it *.png")
    from ..view import draw  # matplotlib: only for this command

    skeleton, why = choose_skeleton(args.input, args.skeleton)
    anim = load(args.input, skeleton)
    try:
        fig = draw.curves_figure(anim, args.bones, title=f"{Path(args.input).name}\n{why}")
    except ValueError as exc:  # a bone the file lacks, nothing to plot
        print(f"rtmschema: error: {args.input}: {exc}", file=sys.stderr)
        return 2
    atomic_write(args.output, draw.png(fig))
    return 0
