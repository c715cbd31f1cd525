"""The ``urdfscrew`` command line: thin wrappers that format the library's results.

Exit codes: 0 success, 1 analysis or input failure, 2 usage error. Errors are one line on
stderr (``urdfscrew: error: ...``); ``--debug`` shows the traceback instead. ``sweep`` exits 0
only when every sample was assembled; otherwise 1, after writing the whole report.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING

from . import cli_view, rank_decisions
from .errors import UrdfScrewError, UsageError

if TYPE_CHECKING:
    from .analysis import Analysis
    from .sweeps import SweepResult


class _Parser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line and raise :class:`UsageError`.

    Negative numbers written with an exponent (``-1e-3``) are values, not options.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(
            r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$")

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{message} (see '{self.prog} --help')")


def _cmd_pairs(args: argparse.Namespace) -> int:
    from .pairs import standard_pairs

    pairs = standard_pairs(pitch=args.pitch)
    if args.json:
        print(json.dumps({"pairs": [p.to_dict() for p in pairs]}, indent=2))
        return 0
    print(
        "Kinematic pairs (axes along z through the origin; U: x then y; H pitch "
        f"{args.pitch:g}), seed §3.1"
    )
    for p in pairs:
        c = p.constraint
        print(
            f"\n{p.symbol}  {p.name}: {p.dof} DOF; constraint {c.order}-system "
            f"({c.translations} moments, {c.rotations} force directions)"
        )
        print(f"   motion:     {p.motion.name('twist')}")
        print(f"   constraint: {c.name('wrench')}")
        for line in c.describe("wrench"):
            print(f"     - {line}")
    return 0


def _cmd_models(args: argparse.Namespace) -> int:
    from .models import model_names

    names = model_names()
    if args.json:
        print(json.dumps({"models": names}, indent=2))
        return 0
    width = max(len(n) for n in names)
    for name, origin in names.items():
        print(f"{name:<{width}}  {origin}")
    return 0


def _parse_args_kv(items: Sequence[str] | None) -> dict[str, str]:
    out = {}
    for item in items or []:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise UsageError(f"--arg '{item}' must look like name:=value")
        out[name] = value
    return out


def _split_joints(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names = [s.strip() for s in text.split(",") if s.strip()]
    if text.strip() and not names:
        raise UsageError("--actuators must be a comma-separated list of joint names")
    return names


def _load(args: argparse.Namespace):
    """Load the model the options name (``--arg``, ``--platform``, ``--base``, ...).

    The reader's warnings are printed on stderr once the command has succeeded (an error stays
    one line).
    """
    from .loading import load

    platform = "" if args.no_platform else args.platform
    mech = load(args.model, _parse_args_kv(args.arg), platform=platform, base=args.base,
                loops=args.loops, closing=args.closing)
    _WARNINGS.extend(mech.warnings)
    return mech


#: Warnings of the running command, printed by :func:`main` when it succeeds.
_WARNINGS: list[str] = []


def _configure(args: argparse.Namespace):
    """Load the model and assemble the configuration the options ask for."""
    mech = _load(args)
    acts = _split_joints(args.actuators)
    if args.actuator_values is not None:
        names = list(mech.actuators) if acts is None else acts
        if len(args.actuator_values) != len(names):
            raise UsageError(f"--actuator-values has {len(args.actuator_values)} values for"
                             f" {len(names)} actuators ({', '.join(names) or 'none'})")
        state = mech.assemble(actuators=dict(zip(names, args.actuator_values, strict=True)))
    elif args.pose is not None:
        state = mech.assemble(pose=args.pose)
    elif args.q is not None:
        state = mech.assemble(q=mech.check_q(args.q))
    else:
        state = mech.assemble()
    return mech, state, acts


WIDTH = 100


def _wrap(text: str, indent: str = "", more: str = "    ") -> list[str]:
    return textwrap.wrap(text, WIDTH, initial_indent=indent, subsequent_indent=indent + more,
                         break_on_hyphens=False) or [indent]


def _bullets(lines: Sequence[str], indent: str = "    ") -> list[str]:
    out: list[str] = []
    for ln in lines:
        out += _wrap(f"- {ln}", indent, "  ")
    return out


def _yes_no(flag: bool | None) -> str:
    return "n/a" if flag is None else ("yes" if flag else "no")


def _mounting_lines(a: Analysis) -> list[str]:
    """How a mechanism drawn open was mounted (none for files drawn assembled)."""
    mt = a.mounting
    if mt is None:
        return []
    if mt.steps == 0:
        return _wrap(f"mounted: the drawn configuration closes the loops (closure error"
                     f" {mt.drawn_residual:.2g})", "  ")
    return _wrap(f"mounted: the drawn configuration does not close the loops (closure error"
                 f" {mt.drawn_residual:.2g}); the assembly found nearest it is"
                 f" {mt.distance:.3g} away in joint space ({mt.steps} continuation steps,"
                 f" {mt.restarts} restarts)", "  ")


def format_analysis(a: Analysis) -> str:
    """Human-readable report of an :class:`~urdfscrew.analysis.Analysis` (≤ 100 columns)."""
    if a.mobility is None:
        return format_linkage(a)
    r = a.mobility
    c = a.configuration
    dev = "" if c.pose_deviation is None else f"; pose deviation {c.pose_deviation:.2g}"
    out = _wrap(f"{a.model}: {len(r.limbs)} limbs; assembled with residual {c.residual:.2g}"
                f" ({c.iterations} iterations){dev}; characteristic length {r.length:.4g}")
    out += _wrap(f"reader: {a.reader}", "  ") + _mounting_lines(a)
    for lb in r.limbs:
        out += _wrap(f"{lb.name} ({', '.join(lb.joints)}):")
        name = lb.constraint.name("wrench")
        out += _wrap(f"motion {lb.motion.order}-system, constraint {lb.constraint.order}-system:"
                     f" {name}", "  ")
        described = lb.constraint.describe("wrench")
        if described != [name]:
            out += _bullets(described)
    pc, pm = r.platform_constraint, r.platform_motion
    out.append("platform:")
    out += _wrap(f"constraint {pc.order}-system: {pc.name('wrench')}", "  ")
    out += _bullets(pc.describe("wrench"))
    out += _wrap(f"{r.dof} DOF: {r.motion_type} ({pm.name('twist')})", "  ")
    out += _bullets(pm.describe("twist"))
    out.append(f"  redundant constraints: {r.redundant_constraints}")
    out.append(f"  mechanism mobility: {r.mechanism} (idle {r.idle});"
               f" Grübler–Kutzbach: {r.grubler_kutzbach}")
    lie = {None: "yes (the motion type persists)",
           "parasitic": "no (axes move with the pose: parasitic motion)",
           "singular": "no, at a singular configuration: the bracket test sees the motion lost"
                       " or gained here, not parasitic motion"}[a.lie_reason]
    out += _wrap(f"Lie closed: {lie}", "  ")
    if r.finite is not None:
        f = r.finite
        out.append(f"  finite motion: {f.finite} of {f.first_order} first-order freedoms are"
                   " finite" + ("" if f.all_finite else " (the rest are first order only)"))
    if r.locked_dof is not None:
        s = a.singularity
        if r.locked_dof == 0:
            what = "fully controlled"
        elif s is not None and s.underactuated and not s.direct and not s.constraint:
            what = "the motion left free by under-actuation"
        elif s is not None and s.constraint and not s.direct:
            what = ("motion gained at the constraint singularity; the actuators still control"
                    " the generic motion")
        else:
            what = "uncontrolled motion remains"
        out += _wrap(f"actuators ({', '.join(a.actuators)}): locked DOF {r.locked_dof} ({what})",
                     "  ")
        if r.locked_dof and r.locked_motion is not None:
            out += _bullets(r.locked_motion.describe("twist"))
    s = a.singularity
    if s is not None:
        idx = ", ".join(f"{k} {v:.3g}" for k, v in sorted(s.indices.items()))
        out += _wrap(f"singularity: {s.text}", "  ")
        out += _wrap(f"indices (0 = singular, unit-free): {idx}", "    ")
    if r.marginal:
        out.append("warning: a rank decision lies within a factor 100 of the tolerance"
                   " (marginal); see --json 'tolerance'")
    return "\n".join(out)


def format_linkage(a: Analysis) -> str:
    """The report of a mechanism without a platform: the whole, then one block per loop group."""
    k = a.linkage
    c = a.configuration
    out = _wrap(f"{a.model}: a linkage (no platform), {len(k.groups)} loop group(s); assembled"
                f" with residual {c.residual:.2g} ({c.iterations} iterations); characteristic"
                f" length {k.length:.4g}")
    out += _wrap(f"reader: {a.reader}", "  ") + _mounting_lines(a)
    out.append(f"  mechanism mobility: {k.mechanism} (idle {k.idle}); Grübler–Kutzbach:"
               f" {k.grubler_kutzbach}; redundant closure constraints:"
               f" {k.redundant_constraints} of {k.equations}")
    if k.nearby is not None:
        out += _wrap(f"mobility changes here: {k.mechanism} here, {k.nearby} at nearby"
                     " configurations (a singular configuration of the linkage)"
                     if k.mobility_changes else f"mobility nearby: {k.nearby} (no change here)",
                     "  ")
    if k.finite is not None:
        f = k.finite
        out.append(f"  finite motion: {f.finite} of {f.first_order} first-order freedoms are"
                   " finite" + ("" if f.all_finite else " (the rest are first order only)"))
    if k.locked_dof is not None:
        what = "the actuators drive it" if k.locked_dof == 0 else "motion remains"
        out += _wrap(f"actuators ({', '.join(k.actuators)}): locked mobility {k.locked_dof}"
                     f" ({what})", "  ")
    for g in k.groups:
        out += _wrap(f"{g.name} ({', '.join(g.loop_joints)}): mobility {g.mobility};"
                     f" Grübler–Kutzbach {g.grubler_kutzbach}; redundant {g.redundant} of"
                     f" {g.equations}", "")
        out += _wrap(f"joints: {', '.join(g.joints)}", "  ")
        acts = (f"actuators: {', '.join(g.actuators)}; locked mobility {g.locked}"
                if g.actuators else "actuators: none")
        out += _wrap(acts, "  ")
    if k.open_joints:
        out += _wrap(f"joints on no loop (one freedom each): {', '.join(k.open_joints)}", "")
    return "\n".join(out)


def _cmd_analyse(args: argparse.Namespace) -> int:
    from .analysis import analyse

    mech, state, acts = _configure(args)
    result = analyse(mech, state, acts, tol=args.tol, finite=not args.no_finite)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        print(format_analysis(result))
    return 0


def _progress_bar(enabled: bool):
    if not enabled:
        return None

    def show(i: int, n: int) -> None:
        width = 40
        done = int(width * i / max(n, 1))
        sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {i}/{n}")
        if i >= n:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .paths import linear_path, read_trajectory
    from .sweeps import sweep

    mech = _load(args)
    acts = _split_joints(args.actuators)
    ends = {"pose": (args.from_pose, args.to_pose),
            "actuators": (args.from_actuators, args.to_actuators)}
    given = [k for k, (a, b) in ends.items() if a is not None or b is not None]
    if len(given) > 1:
        raise UsageError("give one kind of path: --from-pose/--to-pose or"
                         " --from-actuators/--to-actuators, not both")
    if args.from_pose is not None or args.to_pose is not None:
        if args.from_pose is None or args.to_pose is None:
            raise UsageError("--from-pose and --to-pose go together")
        path = linear_path("pose", args.from_pose, args.to_pose, args.steps)
    elif args.from_actuators is not None or args.to_actuators is not None:
        if args.from_actuators is None or args.to_actuators is None:
            raise UsageError("--from-actuators and --to-actuators go together")
        names = list(mech.actuators) if acts is None else acts
        if len(args.from_actuators) != len(names) or len(args.to_actuators) != len(names):
            raise UsageError(f"--from-actuators/--to-actuators need {len(names)} values each"
                             f" ({', '.join(names) or 'no actuators'})")
        path = linear_path("actuators", args.from_actuators, args.to_actuators, args.steps,
                           names)
    elif args.trajectory is not None:
        path = read_trajectory(args.trajectory, mech, acts or mech.actuators)
    else:
        raise UsageError("give a path: --from-pose/--to-pose, --from-actuators/--to-actuators"
                         " or --trajectory FILE.csv")
    show = _progress_bar(not args.quiet and sys.stderr.isatty())
    if args.plot and not args.plot.lower().endswith(".png"):
        raise UsageError(f"--plot {args.plot}: the output must be a .png file")
    if args.html and not args.html.lower().endswith((".html", ".htm")):
        raise UsageError(f"--html {args.html}: the output must be an .html file")
    result = sweep(mech, path, acts, tol=args.tol, progress=show, workers=args.workers,
                   csv_path=args.csv, start=args.start_q)
    if args.plot:
        from .pictures import plot_sweep, save

        save(plot_sweep(result), args.plot)
    html_line = None
    if args.html:
        from .cli_view import write_sweep_view

        html_line = write_sweep_view(mech, result, args.html)
    status = 0 if result.complete else 1
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
        return status
    print("\n".join(format_sweep(result)))
    if html_line:
        print(html_line)
    return status


def format_sweep(result: SweepResult) -> list[str]:
    """The human report of a sweep: a summary line, the failed runs, then the events."""
    n, n_bad = result.t.size, len(result.failed)
    head = (f"{result.model}: {n} samples, {n - n_bad} assembled, {n_bad} failed;"
            f" actuators {', '.join(result.actuators) or 'none'}")
    if result.generic_constraint_order is not None and n_bad < n:
        head += f"; generic platform constraint order {result.generic_constraint_order}"
    out = _wrap(head, "")
    for r in result.failed_runs:
        where = (f"t = {r.first:.10g}" if r.count == 1 else
                 f"t = {r.first:.10g} .. {r.last:.10g}")
        out += _wrap(f"failed: {r.count} sample(s) at {where}: {r.cause}; first error:"
                     f" {r.message}", "  ")
    for note in result.notes:
        out += _wrap(f"note: {note}", "  ")
    for e in result.events:
        where = f"t = {e.t:.10g}"
        if e.t_accuracy:
            where += f" (±{e.t_accuracy:.1g})"
        out += _wrap(f"{e.kind} at {where}, index {e.index:.2g}: {e.text}", "  ")
    if n_bad == n:
        out.append("no sample could be assembled: nothing was analysed")
    elif not result.events:
        out.append("no singularity found at the assembled samples or between them"
                   if n_bad else "no singularity found along the path")
    return out


def _cmd_draw(args: argparse.Namespace) -> int:
    from .pictures import draw, save

    if not args.out:
        raise UsageError("--out FIG.png is required")
    if not args.out.lower().endswith(".png"):
        raise UsageError(f"--out {args.out}: the output must be a .png file")
    mech, state, acts = _configure(args)
    fig = draw(mech, state, acts, show=args.show, tol=args.tol,
               projection="3d" if args.three_d else "auto")
    save(fig, args.out)
    print(f"wrote {args.out} ({len(fig.urdfscrew.screws)} screws drawn)")
    return 0


#: Largest accepted magnitude of a length-like option value (as for file coordinates).
MAX_VALUE = 1e9


def _finite(text: str) -> float:
    """The type of numeric options: a finite number of magnitude at most MAX_VALUE."""
    try:
        val = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: '{text}'") from None
    if not math.isfinite(val) or abs(val) > MAX_VALUE:
        raise argparse.ArgumentTypeError(
            f"must be a finite number within ±{MAX_VALUE:g}, got '{text}'")
    return val


def _tol(text: str) -> float:
    """The type of --tol: a number in (0, 1)."""
    try:
        val = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: '{text}'") from None
    if not 0.0 < val < 1.0:
        raise argparse.ArgumentTypeError(f"must be a number in (0, 1), got '{text}'")
    return val


POSE_HELP = ("the platform's link frame in the base frame: X Y Z in the model's length units,"
             " ROLL PITCH YAW in radians, URDF roll-pitch-yaw about the fixed axes x, y, z"
             " (R = Rz(yaw) Ry(pitch) Rx(roll)); the coordinates the platform moves in are met"
             " exactly, the others may be off its motion by up to 1e-6 L (L the"
             " characteristic length; the deviation is reported)")


def _add_reader_options(p: argparse.ArgumentParser) -> None:
    from .formats import CLOSING_CHOICES

    p.add_argument("--loops", metavar="FILE.yaml", default=None,
                   help="closure file of an example-parallel-robots URDF (default: the model's"
                   " stem .yaml, or robot.yaml, beside it)")
    p.add_argument("--closing", choices=CLOSING_CHOICES, default="point",
                   help="how onshape-to-robot closing_<name>_1/_2 frames close: point (their"
                   " origins coincide; default) or frame (the frames coincide)")


def _add_configuration_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", help="bundled model name, robot name, or .urdf/.urdf.xacro/.xml path")
    p.add_argument("--arg", action="append", metavar="NAME:=VALUE", help="xacro argument")
    _add_reader_options(p)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--q", nargs="+", type=float, metavar="V", help="Pinocchio q (initial guess)")
    g.add_argument("--actuator-values", nargs="+", type=float, metavar="V",
                   help="hold the actuated joints at these values (forward kinematics)")
    g.add_argument("--pose", nargs=6, type=float, metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"),
                   help="drive the platform to this pose (inverse kinematics); " + POSE_HELP)
    p.add_argument("--actuators", metavar="J1,J2,...", help="actuated joints (default: model's)")
    p.add_argument("--tol", type=_tol, default=None, help="rank tolerance (default 1e-9)")
    _add_link_options(p)


def _add_link_options(p: argparse.ArgumentParser) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--platform", metavar="LINK", help="the platform link (default: the file's"
                   " <mechanism>, else the leaf with the most movable joints above it)")
    g.add_argument("--no-platform", action="store_true", help="no platform: analyse the"
                   " mechanism as a linkage (e.g. the legs of a legged robot)")
    p.add_argument("--base", metavar="LINK", help="the base link (default: the file's"
                   " <mechanism>, else the URDF root; the root or a link fixed to it)")


def get_argument_parser() -> argparse.ArgumentParser:
    """The parser of every subcommand."""
    from . import cli_convert

    parser = _Parser(prog="urdfscrew",
                     description="Screw-theory mobility, constraint and singularity analysis of"
                     " URDF mechanisms. Exit codes: 0 success, 1 input or analysis failure,"
                     " 2 usage error.")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    p = sub.add_parser("pairs", help="motion and constraint systems of R P C U S E H")
    p.add_argument("--pitch", type=_finite, default=0.1, help="helical pitch (default 0.1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_pairs)
    p = sub.add_parser("analyse", aliases=["analyze"], help="mobility analysis at a configuration")
    _add_configuration_options(p)
    p.add_argument("--no-finite", action="store_true", help="skip the finite-motion check")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_analyse)
    p = sub.add_parser("sweep", help="singularities along a path",
                       description="Singularities along a path. Exits 0 when every sample was"
                       " assembled, 1 otherwise (the report, --json, --csv and --plot are"
                       " still written, with a summary of what failed and why).")
    p.add_argument("model", help="bundled model name, robot name, or .urdf/.urdf.xacro/.xml path")
    p.add_argument("--arg", action="append", metavar="NAME:=VALUE", help="xacro argument")
    _add_reader_options(p)
    six = ("X", "Y", "Z", "ROLL", "PITCH", "YAW")
    p.add_argument("--from-pose", nargs=6, type=float, metavar=six,
                   help="start pose; " + POSE_HELP)
    p.add_argument("--to-pose", nargs=6, type=float, metavar=six,
                   help="end pose (the path is linear in the six numbers)")
    p.add_argument("--from-actuators", nargs="+", type=float, metavar="V", help="start values")
    p.add_argument("--to-actuators", nargs="+", type=float, metavar="V", help="end values")
    p.add_argument("--trajectory", metavar="FILE.csv", help="CSV with t and pose/joint columns")
    p.add_argument("--steps", type=int, default=50, help="intervals of a linear path (50)")
    p.add_argument("--start-q", nargs="+", type=_finite, metavar="Q",
                   help="initial guess of the first sample (Pinocchio q; default: the drawn"
                   " configuration): picks the assembly mode followed")
    p.add_argument("--actuators", metavar="J1,J2,...", help="actuated joints (default: model's)")
    p.add_argument("--tol", type=_tol, default=None, help="rank tolerance (default 1e-9)")
    p.add_argument("--csv", metavar="OUT.csv", help="write the series to CSV (streamed)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="OUT.png", help="plot the indices against t")
    p.add_argument("--html", metavar="OUT.html", help="interactive view of the sweep (slider,"
                   " play, indices, events); needs plotly: pip install 'urdfscrew[view]'")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_link_options(p)
    p.set_defaults(func=_cmd_sweep)
    from .cli_map import add_parser as add_map_parser

    add_map_parser(sub)
    p = sub.add_parser("draw", help="draw the mechanism with its screws (PNG)")
    _add_configuration_options(p)
    p.add_argument("--show", choices=("limb-constraints", "platform-motions", "elimination",
                                      "all"), default="all", help="which screws (default all)")
    p.add_argument("--3d", dest="three_d", action="store_true",
                   help="draw a planar mechanism in 3D (default: in its plane)")
    p.add_argument("--out", metavar="FIG.png", help="output PNG")
    p.set_defaults(func=_cmd_draw)
    cli_convert.add_parser(sub)
    cli_view.add_parser(sub)
    p = sub.add_parser("models", help="list the models that can be named")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_models)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    try:
        _WARNINGS.clear()
        args = get_argument_parser().parse_args(argv)
        rank_decisions.environment_backend()  # a bad URDFSCREW_KERNELS fails every command
        code = int(args.func(args))
        for line in dict.fromkeys(_WARNINGS):
            print(f"urdfscrew: warning: {line}", file=sys.stderr)
        return code
    except UsageError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {exc}", file=sys.stderr)
        return 2
    except UrdfScrewError as exc:
        if debug:
            raise
        print(f"urdfscrew: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("urdfscrew: interrupted", file=sys.stderr)
        return 130
