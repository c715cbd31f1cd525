"""``urdfscrew analyse MODEL``: the analysis at one configuration, in words or as JSON."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from ..errors import UsageError
from ..screws.wording import counted
from .common import WARNINGS, add_configuration_options, bullets, configure, wrap
from .json_output import print_json

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..analysis.mechanism_analysis import Analysis
    from ..mechanism.pairs import Pair


def mounting_lines(a: Analysis) -> list[str]:
    """How a mechanism drawn open was mounted (none for files drawn assembled)."""
    mt = a.mounting
    if mt is None:
        return []
    fp = mt.precision
    if fp is not None:  # closed at the file's precision (closure.mounting.FilePrecision)
        return wrap(f"closed at the file's precision: the loops close to {fp.gap:.2g}"
                    f" ({fp.relative:.2g} L, accepted up to {fp.bound:.2g}) and no joint motion"
                    " closes them further; analysed as closed, rank decisions at tolerance"
                    f" {fp.rank_tol:.2g} (√(gap/L), above the file's rounding)", "  ")
    if mt.steps == 0:
        return wrap(f"mounted: the drawn configuration closes the loops (closure error"
                     f" {mt.drawn_residual:.2g})", "  ")
    return wrap(f"mounted: the drawn configuration does not close the loops (closure error"
                 f" {mt.drawn_residual:.2g}); the assembly found nearest it is"
                 f" {mt.distance:.3g} away in joint space ({mt.steps} continuation steps,"
                 f" {mt.restarts} restarts)", "  ")


def pose_lines(a: Analysis) -> list[str]:
    """The platform pose (the convention of --pose), and which coordinates were given."""
    if a.platform_pose is None:
        return []
    d = a.pose_dict()
    length = a.mobility.length if a.mobility is not None else 1.0

    def text(items) -> str:  # below the assembly tolerance (1e-10 L) is written 0
        out = []
        for k, v in items:
            floor = 1e-10 * (length if k in ("x", "y", "z") else 1.0)
            out.append(f"{k} {0.0 if abs(v) < floor else v:.6g}")
        return ", ".join(out)

    pose = d["platform_pose"]
    if d["pose_given"] is None:
        return wrap(f"platform pose: {text(pose.items())} (length units; roll, pitch, yaw in"
                    " rad, as --pose)", "  ")
    given = [(k, pose[k]) for k in pose if k in d["pose_given"]]
    held = [(k, pose[k]) for k in pose if k in d["pose_held"]]
    followed = list(d["pose_followed"].items())
    line = f"platform pose: {text(given)} given"
    line += (f"; {text(held)} held at " + ("its starting value" if len(held) == 1 else
                                           "their starting values")) if held else ""
    line += f"; {text(followed)} followed the motion" if followed else ""
    line += f" (length units, rad; pose deviation {a.configuration.pose_deviation:.2g})"
    return wrap(line, "  ")


def format_analysis(a: Analysis, pairs: Sequence[Pair] = ()) -> str:
    """Human-readable report of an :class:`~urdfscrew.analysis.Analysis` (≤ 100 columns).

    ``pairs``: the mechanism's pairs (:func:`~urdfscrew.mechanism.pairs.joint_pairs`): a limb's
    joints are named as the pairs they are written as (``S1`` for ``S1_x, S1_y, S1_z``).
    """
    from ..mechanism.pairs import pair_names

    if a.mobility is None:
        return format_linkage(a)
    r = a.mobility
    c = a.configuration
    dev = "" if c.pose_deviation is None else f"; pose deviation {c.pose_deviation:.2g}"
    out = wrap(f"{a.model}: {counted(len(r.limbs), 'limb')}; assembled with residual"
                f" {c.residual:.2g}"
                f" ({c.iterations} iterations){dev}; characteristic length {r.length:.4g}")
    out += wrap(f"reader: {a.reader}", "  ") + mounting_lines(a) + pose_lines(a)
    if c.note:
        out += wrap(f"note: {c.note}", "  ")
    if c.actuator_deviation is not None:
        each = ", ".join(f"{j} {v:+.2g}" for j, v in c.actuator_deviation.items())
        out += wrap(f"actuator values: {len(c.actuator_deviation)} values over-determine the"
                    f" {r.dof - (r.locked_dof or 0)} freedoms they control; met in least"
                    f" squares, reached − given: {each}", "  ")
    for lb in r.limbs:
        out += wrap(f"{lb.name} ({', '.join(pair_names(lb.joints, pairs))}):")
        name = lb.constraint.name("wrench")
        out += wrap(f"motion {lb.motion.order}-system, constraint {lb.constraint.order}-system:"
                     f" {name}", "  ")
        described = lb.constraint.describe("wrench")
        if described != [name]:
            out += bullets(described)
    pc, pm = r.platform_constraint, r.platform_motion
    out.append("platform:")
    out += wrap(f"constraint {pc.order}-system: {pc.name('wrench')}", "  ")
    out += bullets(pc.describe("wrench"))
    out += wrap(f"{r.dof} DOF: {r.motion_type} ({pm.name('twist')})", "  ")
    out += bullets(pm.describe("twist"))
    out.append(f"  redundant constraints: {r.redundant_constraints}")
    kinds = "" if not r.idle or r.idle_kinds is None else f": {r.idle_kinds.words()}"
    out += wrap(f"mechanism mobility: {r.mechanism} (idle {r.idle}{kinds});"
                f" Grübler–Kutzbach: {r.grubler_kutzbach}", "  ")
    lie = {None: ("trivially (no motion)" if r.dof == 0 else
                  "trivially (one screw: whether it persists as the platform moves is not"
                  " tested)" if r.dof == 1 else
                  "yes (a subalgebra, as the motions of a persistent type are: 3T, spherical,"
                  " Schoenflies, planar)"),
           "parasitic": "no (axes move with the pose: parasitic motion)",
           "singular": "no, at a singular configuration: the bracket test sees the motion lost"
                       " or gained here, not parasitic motion"}[a.lie_reason]
    out += wrap(f"Lie closed: {lie}", "  ")
    if r.finite is not None:
        f = r.finite
        out.append(f"  finite motion: {f.finite} of {f.first_order} first-order freedoms are"
                   " finite" + ("" if f.all_finite else " (the rest are first order only)"))
    if r.locked_dof is not None:
        s = a.singularity
        t = a.transmission
        stuck = t.immobile if t is not None else ()
        if r.dof == 0 and len(stuck) == len(a.actuators):
            what = ("cannot move: the structure locks " + ("it" if len(stuck) == 1 else "them")
                    if r.mechanism == 0 else "cannot move: the platform has 0 DOF")
        elif r.locked_dof == 0:
            what = "fully controlled"
        elif s is not None and s.underactuated and not s.direct and not s.constraint:
            what = "the motion left free by under-actuation"
        elif s is not None and s.constraint and not s.direct:
            what = ("motion gained at the constraint singularity; the actuators still control"
                    " the generic motion")
        else:
            what = "uncontrolled motion remains"
        out += wrap(f"actuators ({', '.join(a.actuators)}): locked DOF {r.locked_dof} ({what})",
                     "  ")
        if r.locked_dof and r.locked_motion is not None:
            out += bullets(r.locked_motion.describe("twist"))
    if r.redundancy is not None:
        out += wrap(r.redundancy.headline, "  ")
        out += bullets(r.redundancy.details())
    s = a.singularity
    if s is not None:
        idx = ", ".join(f"{k} {v:.3g}" for k, v in sorted(s.indices.items()))
        out += wrap(f"singularity: {s.text}", "  ")
        if r.dof or s.inverse or s.direct or s.constraint:  # none to tell on 0 DOF
            out += wrap(f"indices (0 = singular, unit-free): {idx}", "    ")
        flagged = {"inverse": s.inverse, "direct": s.direct, "constraint": s.constraint}
        near = [f"{k} index {v:.2g}" for k, v in sorted(s.indices.items())
                if v is not None and v < NEAR_INDEX and not flagged.get(k, True)]
        if r.dof and near:
            out += wrap(f"near a singularity: {', '.join(near)}, below {NEAR_INDEX:g} but not"
                        " below the rank tolerance that flags one (a singular point located by"
                        " a sweep or map and given to 8 digits reads so)", "    ")
    out += transmission_lines(a)
    if r.marginal:
        out.append("warning: a rank decision lies within a factor 100 of the tolerance"
                   " (marginal); see --json 'tolerance'")
    fp = a.file_precision
    if fp is not None and fp.decisions:  # analysis.file_precision
        out += wrap("warning: rank decisions within the file's precision ("
                    + ", ".join(d.system for d in fp.decisions) + "): the answer may depend on"
                    f" digits beyond it; {fp.remedy()} (see --json 'file_precision')", "")
    return "\n".join(out)


#: An index below this, not flagged at the rank tolerance, is reported as near a singularity.
NEAR_INDEX = 1e-6


def transmission_lines(a: Analysis) -> list[str]:
    """The transmission and constraint indices (power coefficients), when there are actuators."""
    t = a.transmission
    if t is None:
        return []
    if t.reason is not None:
        return wrap(f"transmission: not defined ({t.reason})", "  ")
    if t.lti is None:
        return wrap("transmission: not defined (every actuator is in a kinematically redundant"
                    " limb, which has no transmission wrench of its own)", "  ")

    def each(values) -> str:
        return ", ".join(f"{j} {'n/a' if v is None else format(v, '.3g')}"
                         for j, v in zip(t.actuators, values, strict=True))

    lti = "n/a" if t.lti is None else f"{t.lti:.3g} ({'good' if t.good() else 'below 0.7'})"
    out = wrap(f"transmission (power coefficients, 1 = best, 0 = singular): LTI {lti};"
               f" input {each(t.input)}; output {each(t.output)}"
               + (f"; n/a for {', '.join(t.immobile)}: cannot move in the mechanism (rate 0 in"
                  " every motion)" if t.immobile else ""), "  ")
    if t.constraint is None:
        ci = "not defined (the limb constraints are redundant)"
    elif not t.constraint:
        ci = "1 (no limb constraint)"
    else:
        ci = f"{t.ci:.3g} (" + ", ".join(f"{lb} {v:.3g}" for lb, v in zip(
            t.constraint_limbs, t.constraint, strict=True)) + ")"
        if a.singularity is not None and a.singularity.direct:
            ci += ("; at a DKS it vanishes with the locked motion, whatever the constraints"
                   " (docs/analysis.md)")
    out += wrap(f"constraint index: {ci}", "    ")
    return out


def format_linkage(a: Analysis) -> str:
    """The report of a mechanism without a platform: the whole, then one block per loop group."""
    k = a.linkage
    c = a.configuration
    out = wrap(f"{a.model}: a linkage (no platform), {counted(len(k.groups), 'loop group')};"
               " assembled"
                f" with residual {c.residual:.2g} ({c.iterations} iterations); characteristic"
                f" length {k.length:.4g}")
    out += wrap(f"reader: {a.reader}", "  ") + mounting_lines(a)
    if c.note:
        out += wrap(f"note: {c.note}", "  ")
    if a.platform_fallback is not None:
        out += wrap(a.platform_fallback, "  ")
    out.append(f"  mechanism mobility: {k.mechanism} (idle {k.idle}); Grübler–Kutzbach:"
               f" {k.grubler_kutzbach}; redundant closure constraints:"
               f" {k.redundant_constraints} of {k.equations}")
    if k.nearby is not None:
        out += wrap(f"mobility changes here: {k.mechanism} here, {k.nearby} at nearby"
                     " configurations (a singular configuration of the linkage)"
                     if k.mobility_changes else f"mobility nearby: {k.nearby} (no change here)",
                     "  ")
    if k.finite is not None:
        f = k.finite
        out.append(f"  finite motion: {f.finite} of {f.first_order} first-order freedoms are"
                   " finite" + ("" if f.all_finite else " (the rest are first order only)"))
    if k.locked_dof is not None:
        what = ("cannot move: the linkage is a structure, mobility 0"
                if k.mechanism == 0 else "the actuators drive it" if k.locked_dof == 0
                else "motion remains")
        out += wrap(f"actuators ({', '.join(k.actuators)}): locked mobility {k.locked_dof}"
                     f" ({what})", "  ")
    for g in k.groups:
        out += wrap(f"{g.name} ({', '.join(g.loop_joints)}): mobility {g.mobility};"
                     f" Grübler–Kutzbach {g.grubler_kutzbach}; redundant {g.redundant} of"
                     f" {g.equations}", "")
        out += wrap(f"joints: {', '.join(g.joints)}", "  ")
        acts = (f"actuators: {', '.join(g.actuators)}; locked mobility {g.locked}"
                if g.actuators else "actuators: none")
        out += wrap(acts, "  ")
    if k.open_joints:
        out += wrap(f"joints on no loop (one freedom each): {', '.join(k.open_joints)}", "")
    return "\n".join(out)


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew analyse``; returns the exit code."""
    from ..analysis.mechanism_analysis import analyse

    mech, state, acts = configure(args)
    result = analyse(mech, state, acts, tol=args.tol, finite=not args.no_finite)
    WARNINGS.extend(result.warnings)  # with those of assembly (a file closed at its precision)
    balance = None
    if args.load is not None:
        from ..analysis.statics import statics

        if result.mobility is None:  # a linkage: nothing for the load to act on
            raise UsageError("--load needs a platform (the load acts on it): name one with"
                             " --platform LINK")
        if result.actuation is None:
            from ..batch.coupled_limbs import refuse_coupled

            refuse_coupled(mech, "--load (the actuator efforts) is")  # limbs coupled by mimics
            raise UsageError("--load needs actuators (the model's <actuator>s or --actuators)")
        balance = statics(mech, result.configuration, result.mobility, result.actuation,
                          args.load, args.load_point)
    elif args.load_point is not None:
        raise UsageError("--load-point is the point of --load's moment: give --load too")
    if args.json:
        from ..mechanism.pairs import joint_pairs, pair_names
        from ..mechanism.pinocchio_adapter import q_names

        d = result.to_dict()
        d["configuration"]["q_names"] = q_names(mech.model)  # beside "q", entry by entry
        pairs = joint_pairs(mech)
        d["pairs"] = [p.to_dict() for p in pairs]  # S, U, C as the file writes them
        for lb in d.get("limbs", []):
            lb["pairs"] = pair_names(lb["joints"], pairs)
        if balance is not None:
            d["statics"] = balance.to_dict()
        print_json(d)
    else:
        from ..mechanism.pairs import joint_pairs

        text = format_analysis(result, joint_pairs(mech))
        if balance is not None:
            from .statics_text import statics_lines

            text += "\n" + "\n".join(statics_lines(result, balance))
        print(text)
    return 0



def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``analyse`` (alias ``analyze``)."""
    p = sub.add_parser("analyse", aliases=["analyze"], help="mobility analysis at a configuration")
    add_configuration_options(p)
    p.add_argument("--no-finite", action="store_true", help="skip the finite-motion check")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--load", nargs=6, type=float, metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="a wrench on the platform (world frame, N and N·m): report the actuator"
                        " efforts and limb reactions that hold it")
    p.add_argument("--load-point", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="the point --load's moment is about (default: the platform frame's"
                        " origin)")
    p.set_defaults(func=run)
