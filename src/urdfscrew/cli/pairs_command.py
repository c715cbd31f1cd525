"""``urdfscrew pairs``: the motion and constraint systems of the kinematic pairs (seed §3.1)."""

from __future__ import annotations

import argparse

from .common import finite_number
from .json_output import print_json


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew pairs``; returns the exit code."""
    from ..screws.pairs import standard_pairs
    from ..screws.wording import counted

    pairs = standard_pairs(pitch=args.pitch)
    if args.json:
        print_json({"pairs": [p.to_dict() for p in pairs]})
        return 0
    print(
        "Kinematic pairs (axes along z through the origin; U: x then y; H pitch "
        f"{args.pitch + 0.0:g}), seed §3.1"  # + 0.0: no -0
    )
    for p in pairs:
        c = p.constraint
        print(
            f"\n{p.symbol}  {p.name}: {p.dof} DOF; constraint {c.order}-system "
            f"({counted(c.translations, 'moment')}, {counted(c.rotations, 'force direction')})"
        )
        print(f"   motion:     {p.motion.name('twist')}")
        print(f"   constraint: {c.name('wrench')}")
        for line in c.describe("wrench"):
            print(f"     - {line}")
    return 0



def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``pairs``."""
    p = sub.add_parser("pairs", help="motion and constraint systems of R P C U S E H")
    p.add_argument("--pitch", type=finite_number, default=0.1,
                   help="the helical pair's pitch (length units per rad; default 0.1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=run)
