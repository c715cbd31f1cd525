"""``urdfscrew draw MODEL --plot FIG.png``: the mechanism and its screws as a picture.

``--out FIG.png`` is the old spelling of ``--plot`` (deprecated: ``--out`` is the data a command
keeps, :mod:`urdfscrew.cli.conventions`).
"""

from __future__ import annotations

import argparse

from ..errors import UsageError
from .common import add_configuration_options, check_outputs, configure, show_system
from .conventions import add_deprecated, spelling


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew draw``; returns the exit code."""
    from ..figures.pictures import draw, save
    from ..figures.scene import check_show

    if not args.plot:
        raise UsageError("--plot FIG.png is required")
    option = spelling(args, "plot", "--plot")
    if not args.plot.lower().endswith(".png"):
        raise UsageError(f"{option} {args.plot}: the output must be a .png file")
    show = "all" if args.show is None else check_show(args.show)  # before any work
    check_outputs(args, {option: args.plot})
    mech, state, acts = configure(args)
    fig = draw(mech, state, acts, show=show, tol=args.tol,
               projection="3d" if args.three_d else "auto")
    save(fig, args.plot)
    print(f"wrote {args.plot} ({len(fig.urdfscrew.screws)} screws drawn)")
    return 0



def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``draw``."""
    from ..figures.scene import SHOW_KEYS

    p = sub.add_parser("draw", help="draw the mechanism with its screws (PNG)")
    add_configuration_options(p)
    p.add_argument("--show", nargs="+", metavar="SYSTEM", type=show_system,
                   help="the systems drawn, as for view: " + ", ".join(SHOW_KEYS) + " or all"
                   " (every system; default: limb-constraints platform-motions elimination)")
    p.add_argument("--3d", dest="three_d", action="store_true",
                   help="draw a planar mechanism in 3D (default: in its plane)")
    p.add_argument("--plot", metavar="FIG.png", help="the PNG to write (required)")
    add_deprecated(p, "--out", "plot", "--plot FIG.png (--out is the data a command keeps)",
                   metavar="FIG.png")
    p.set_defaults(func=run)
