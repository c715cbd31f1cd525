"""``urdfscrew convert IN OUT.urdf``: any readable model written in the urdfscrew format.

The model is loaded by whichever reader accepts it, assembled (the configuration options of
``analyse`` choose where: by default the assembly nearest the drawn configuration), and written
by :func:`urdfscrew.mechanism.urdf_writer.urdf_from_mechanism` with that configuration as the
neutral one.
"""

from __future__ import annotations

import argparse

from ..errors import UsageError
from ..screws.wording import counted
from .common import add_configuration_options, check_outputs, configure, wrap


def _cmd_convert(args: argparse.Namespace) -> int:
    from ..mechanism.urdf_writer import urdf_from_mechanism, write_urdf

    if not args.out.lower().endswith(".urdf"):
        raise UsageError(f"{args.out}: the output must be a .urdf file")
    check_outputs(args, {"the output": args.out})
    mech, state, acts = configure(args)
    path = write_urdf(urdf_from_mechanism(mech, state.q, acts), args.out)
    acts = mech.resolve_actuators(acts)
    print("\n".join(wrap(
        f"wrote {path}: {counted(mech.model.njoints - 1, 'joint')},"
        f" {counted(len(mech.loop_joints), 'loop joint')},"
        f" actuators {', '.join(acts) or 'none'}; base {mech.base}, platform"
        f" {mech.platform or 'none'}; drawn at the assembled configuration (residual"
        f" {state.residual:.2g})")))
    return 0


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``convert``."""
    p = sub.add_parser("convert", help="write a model in the urdfscrew format (mounted pose as"
                       " neutral)", description="Write any readable model as a urdfscrew URDF:"
                       " its tree, <loop_joint>s, <mechanism> and <actuator>s, with the"
                       " assembled configuration baked into the joint origins (neutral ="
                       " mounted). Visual and collision geometry is not written.")
    add_configuration_options(p)
    p.add_argument("out", metavar="OUT.urdf", help="the file to write")
    p.set_defaults(func=_cmd_convert)
