"""``urdfscrew draw MODEL --out FIG.png``: the mechanism and its screws as a picture."""

from __future__ import annotations

import argparse

from ..errors import UsageError
from .common import add_configuration_options, check_outputs, configure


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew draw``; returns the exit code."""
    from ..figures.pictures import draw, save

    if not args.out:
        raise UsageError("--out FIG.png is required")
    if not args.out.lower().endswith(".png"):
        raise UsageError(f"--out {args.out}: the output must be a .png file")
    check_outputs(args, {"--out": args.out})
    mech, state, acts = configure(args)
    fig = draw(mech, state, acts, show=args.show, tol=args.tol,
               projection="3d" if args.three_d else "auto")
    save(fig, args.out)
    print(f"wrote {args.out} ({len(fig.urdfscrew.screws)} screws drawn)")
    return 0



def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``draw``."""
    p = sub.add_parser("draw", help="draw the mechanism with its screws (PNG)")
    add_configuration_options(p)
    p.add_argument("--show", choices=("limb-constraints", "platform-motions", "elimination",
                                      "all"), default="all", help="which screws (default all)")
    p.add_argument("--3d", dest="three_d", action="store_true",
                   help="draw a planar mechanism in 3D (default: in its plane)")
    p.add_argument("--out", metavar="FIG.png", help="output PNG")
    p.set_defaults(func=run)
