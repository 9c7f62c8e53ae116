"""``rtmschema plot FILE -o OUT.png``: translation and rotation of bones against frame time."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..view.skeleton import choose_skeleton
from .errors import error
from .limits import add_limit_arguments, limits_from, load_named
from .outputs import refuse_input, write_output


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
    add_limit_arguments(p)
    p.set_defaults(func=run, parser=p)


def run(args: argparse.Namespace) -> int:
    if Path(args.output).suffix.lower() != ".png":
        args.parser.error(f"-o {args.output}: the plot is a PNG; name it *.png")
    refuse_input(args.output, [args.input])
    from ..view import draw  # matplotlib: only for this command

    skeleton, why = choose_skeleton(args.input, args.skeleton)
    limits = limits_from(args)
    anim = load_named(args.input, skeleton, limits)
    try:
        fig = draw.curves_figure(anim, args.bones, title=f"{Path(args.input).name}\n{why}")
    except ValueError as exc:  # a bone the file lacks, nothing to plot
        error(f"{args.input}: {exc}")
        return 2
    write_output(args.output, draw.png(fig))
    return 0
