"""``rtmschema binarize IN -o OUT [--version 3|4|5] [--skeleton ...] [--orthonormalize] [--report]``:
any readable animation as a binarised (BMTR) file, as the game's Binarize writes it."""

from __future__ import annotations

import argparse

import numpy as np

from ..codec import dumps
from ..grammar import BMTR_VERSIONS
from .limits import add_limit_arguments, limits_from, load_named
from .outputs import refuse_input, write_output


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "binarize",
        help="write the binarised (BMTR) form of an animation, as the game ships it",
        description="Read IN (plain RTM, or BMTR) and write it to OUT as a BMTR file, atomically: "
        "each bone's absolute matrix becomes a quaternion and half-float translation relative "
        "to its parent in --skeleton. A matrix that is no rotation (skewed, scaled, mirrored) is "
        "refused, naming frame and bone, unless --orthonormalize; so is a translation beyond "
        "half-float range. A BMTR file read and written at its own version gives back its bytes.",
    )
    p.add_argument("input", metavar="IN")
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="the BMTR file to write ('-': stdout); never IN itself")
    p.add_argument("--version", type=int, choices=BMTR_VERSIONS,
                   help="BMTR version (default: IN's own when it is BMTR, else 5)")
    p.add_argument(
        "--skeleton",
        metavar="NAME|model.cfg[:Class]",
        help="the bone hierarchy: a builtin name or a model.cfg (default OFP2_ManSkeleton)",
    )
    p.add_argument("--orthonormalize", action="store_true",
                   help="write a matrix that is no rotation as its nearest rotation instead of refusing it")
    p.add_argument("--report", action="store_true",
                   help="print the file sizes and, per bone, the largest rotation (degrees) and "
                   "translation (metres) error that quantisation made, and the skew and scale "
                   "(degrees) dropped from matrices that are not quite rotations")
    add_limit_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    refuse_input(args.output, [args.input])
    limits = limits_from(args)
    anim = load_named(args.input, args.skeleton, limits)
    data = dumps(anim, "BMTR", args.version, args.skeleton, orthonormalize=args.orthonormalize)
    write_output(args.output, data)
    if args.report:
        print(report(anim, data, args))
    return 0


def report(anim, data: bytes, args: argparse.Namespace) -> str:
    """The sizes, then the quantisation error per bone (worst first)."""
    from ..bmtr.writer import precision
    from ..codec import plain_size

    cost = precision(anim, data, args.skeleton)
    plain = plain_size(anim)
    lines = [f"{args.output}: BMTR v{int.from_bytes(data[4:8], 'little')}, {anim.n_frames} frames x "
             f"{anim.n_bones} bones; {len(data)} bytes (plain RTM: {plain} bytes, "
             f"{len(data) / plain:.0%} of it)" if plain else f"{args.output}: {len(data)} bytes"]
    if anim.n_bones:
        width = max(len(b) for b in anim.bones)
        lines.append(f"  {'bone':<{width}}  rotation (deg)  translation (m)  skew dropped (deg)")
        for b in np.lexsort((-cost.translation_metres, -cost.rotation_degrees)):
            lines.append(f"  {anim.bones[b]:<{width}}  {cost.rotation_degrees[b]:14.6f}  "
                         f"{cost.translation_metres[b]:15.8f}  {cost.skew_degrees[b]:18.6f}")
    return "\n".join(lines)
