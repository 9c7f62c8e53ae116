"""``rtmschema preview FILE -o OUT.png|.gif|.webp``: the pose as a stick figure, or the
whole animation as an animated picture."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..view.geometry import MAX_PREVIEW_SECONDS, duration_fault
from ..view.skeleton import choose_skeleton
from .arguments import positive_number, whole_number
from .errors import error
from .limits import add_limit_arguments, limits_from, load_named
from .outputs import refuse_input, write_output

PICTURE_SUFFIXES = (".png", ".gif", ".webp")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "preview", help="draw the pose as a stick figure (PNG) or the whole animation (GIF, WebP)",
        description="Draw FILE's pose as a stick figure, front (x, y) and side (z, y) views: each "
        "bone at its matrix's translation row, a line to its parent in the skeleton (bones the "
        "skeleton lacks as points). OUT.png shows the frames of --frame; OUT.gif or OUT.webp the "
        "whole animation, each frame for its share of --duration by the frame times. Needs the "
        "plot extra: pip install 'rtmschema[plot]'.")
    p.add_argument("input", metavar="FILE")
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="the picture: .png (the frames of --frame), .gif or .webp (every frame)")
    p.add_argument("--frame", type=int, nargs="+", default=[0], metavar="N",
                   help="frames to draw in a PNG, one row each; negative ones count from the end "
                        "(-1 the last); default 0")
    p.add_argument("--skeleton", metavar="NAME|model.cfg[:Class]",
                   help="the bone hierarchy for the lines, and for decoding binarised files "
                        "(default: the one the configs of the addon FILE is in choose for it, "
                        "else OFP2_ManSkeleton)")
    p.add_argument("--duration", type=positive_number, default=1.0, metavar="SECONDS",
                   help="how long one pass of the animation takes in a GIF or WebP (the file's "
                        "times say only how it is divided; the game takes it from the config's "
                        "speed); default 1, at most "
                        + ", ".join(f"{s:.15g} for {x}" for x, s in MAX_PREVIEW_SECONDS.items()))
    p.add_argument("--max-frames", type=whole_number(1), default=100, metavar="N",
                   help="at most this many pictures in a GIF or WebP, sampled evenly; default 100")
    add_limit_arguments(p)
    p.set_defaults(func=run, parser=p)


def run(args: argparse.Namespace) -> int:
    suffix = Path(args.output).suffix.lower()
    if suffix not in PICTURE_SUFFIXES:
        args.parser.error(f"-o {args.output}: the picture must end in {', '.join(PICTURE_SUFFIXES)}")
    if suffix != ".png" and args.frame != [0]:
        args.parser.error("--frame picks the frames of a PNG; a GIF or WebP shows every frame")
    fault = None if suffix == ".png" else duration_fault(suffix, args.duration)
    if fault:
        args.parser.error(f"argument --duration: {fault}")
    refuse_input(args.output, [args.input])
    from ..view import draw  # matplotlib: only for this command

    skeleton, why = choose_skeleton(args.input, args.skeleton)
    limits = limits_from(args)
    anim = load_named(args.input, skeleton, limits)
    title = f"{Path(args.input).name}\n{why}"
    try:
        if suffix == ".png":
            data = draw.png(draw.pose_figure(anim, args.frame, skeleton, title=title))
        else:
            data = draw.preview(anim, suffix, skeleton, duration=args.duration,
                                max_frames=args.max_frames)
    except ValueError as exc:  # a frame out of range, a file with no frames
        error(f"{args.input}: {exc}")
        return 2
    write_output(args.output, data)
    return 0
