"""``urdfscrew sweep MODEL ...``: singularities along a path, located between samples."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from ..errors import UsageError, require
from ..screws.wording import counted
from .common import (
    POSE_HELP,
    PoseAction,
    add_configuration_options,
    check_outputs,
    load_model,
    prepare_kernels,
    progress_bar,
    split_joints,
    start_configuration,
    wrap,
)
from .conventions import add_deprecated
from .json_output import print_json

if TYPE_CHECKING:
    from ..sweeps.sweeping import SweepResult


def run(args: argparse.Namespace) -> int:
    """Run ``urdfscrew sweep``; returns the exit code."""
    from ..sweeps.paths import linear_path, read_trajectory
    from ..sweeps.sweeping import sweep

    if args.plot and not args.plot.lower().endswith(".png"):
        raise UsageError(f"--plot {args.plot}: the output must be a .png file")
    if args.html and not args.html.lower().endswith((".html", ".htm")):
        raise UsageError(f"--html {args.html}: the output must be an .html file")
    if args.html:
        require("plotly", "--html (the interactive view)")  # before the sweep, not after it
    check_outputs(args, {"--csv": args.csv, "--plot": args.plot,
                                     "--html": args.html})
    mech = load_model(args)
    acts = split_joints(args.actuators)
    ends = {"pose": (args.from_pose, args.to_pose),
            "actuators": (args.from_actuators, args.to_actuators)}
    given = [k for k, (a, b) in ends.items() if a is not None or b is not None]
    steps = 50 if args.steps is None else args.steps
    if len(given) > 1:
        raise UsageError("give one kind of path: --from-pose/--to-pose or"
                         " --from-actuators/--to-actuators, not both")
    if args.from_pose is not None or args.to_pose is not None:
        if args.from_pose is None or args.to_pose is None:
            raise UsageError("--from-pose and --to-pose go together")
        a, b = args.from_pose, args.to_pose
        if isinstance(a, dict) != isinstance(b, dict) or (isinstance(a, dict) and set(a) != set(b)):
            raise UsageError("--from-pose and --to-pose must both be six numbers, or both name"
                             " the same coordinates (e.g. z=0.35 roll=0 pitch=0)")
        path = linear_path("pose", a, b, steps)
    elif args.from_actuators is not None or args.to_actuators is not None:
        if args.from_actuators is None or args.to_actuators is None:
            raise UsageError("--from-actuators and --to-actuators go together")
        names = list(mech.actuators) if acts is None else acts
        if not names:
            raise UsageError("the model declares no actuators: choose them with --actuators"
                             " JOINT [JOINT ...] (its movable joints: "
                             + ", ".join(mech.free_joints) + ")")
        if len(args.from_actuators) != len(names) or len(args.to_actuators) != len(names):
            raise UsageError(f"--from-actuators/--to-actuators need {len(names)} values each"
                             f" ({', '.join(names) or 'no actuators'})")
        path = linear_path("actuators", args.from_actuators, args.to_actuators, steps,
                           names)
    elif args.trajectory is not None:
        if args.steps is not None:
            raise UsageError("--steps sets the intervals of a linear path; a --trajectory's"
                             " samples are its rows")
        path = read_trajectory(args.trajectory, mech, acts or mech.actuators)
    else:
        raise UsageError("give a path: --from-pose/--to-pose, --from-actuators/--to-actuators"
                         " or --trajectory FILE.csv")
    start = start_configuration(args, mech)
    show = progress_bar(not args.quiet and sys.stderr.isatty())
    perf = None
    if args.transmission or args.load is not None:
        from ..analysis.performance import PerformanceSeries

        perf = PerformanceSeries((), None, None if args.load is None else tuple(args.load),
                                 None if args.load_point is None else tuple(args.load_point))
    elif args.load_point is not None:
        raise UsageError("--load-point is the point of --load's moment: give --load too")
    prepare_kernels(path.t.size, transmission=perf is not None)
    result = sweep(mech, path, acts, tol=args.tol, progress=show, workers=args.workers,
                   csv_path=args.csv, start=start, performance=perf)
    if args.plot:
        from ..figures.pictures import plot_sweep, save

        save(plot_sweep(result), args.plot)
    html_line = None
    if args.html:
        from .view_command import write_sweep_view

        html_line = write_sweep_view(mech, result, args.html,
                                     visuals=not getattr(args, "no_visuals", False))
    status = 0 if result.complete else 1
    if args.json:
        print_json(result.to_dict())
        return status
    lines = format_sweep(result)
    lines += [f"wrote {f}" for f in (args.csv, args.plot) if f]
    print("\n".join(lines + ([html_line] if html_line else [])))
    return status


def format_sweep(result: SweepResult) -> list[str]:
    """The human report of a sweep: a summary line, the failed runs, then the events."""
    n, n_bad = result.t.size, len(result.failed)
    head = (f"{result.model}: {n} samples, {n - n_bad} assembled, {n_bad} failed;"
            f" actuators {', '.join(result.actuators) or 'none'}")
    if result.generic_constraint_order is not None and n_bad < n:
        head += f"; generic platform constraint order {result.generic_constraint_order}"
    out = wrap(head, "")
    out += pose_lines(result)
    for r in result.failed_runs:
        where = (f"t = {r.first:.10g}" if r.count == 1 else
                 f"t = {r.first:.10g} .. {r.last:.10g}")
        out += wrap(f"failed: {counted(r.count, 'sample')} at {where}: {r.cause}; first error:"
                     f" {r.message}", "  ")
    for note in result.notes:
        out += wrap(f"note: {note}", "  ")
    out += performance_lines(result)
    name = result.coordinate[0]
    for e in result.events:
        where = f"t = {e.t:.10g}"
        if e.t_accuracy:
            where += f" (±{e.t_accuracy:.1g})"
        if name != "t":  # the path's own coordinate, which the plot's x axis shows
            where += f", {name} = {float(result.coordinate_at(e.t)):.10g}"
        out += wrap(f"{e.kind} at {where}, index {e.index:.2g}: {e.text}", "  ")
    if n_bad == n:
        out.append("no sample could be assembled: nothing was analysed")
    elif not result.events:
        out.append("no singularity found at the assembled samples or between them"
                   if n_bad else "no singularity found along the path")
    return out



def performance_lines(result: SweepResult, good: float = 0.7) -> list[str]:
    """The transmission and effort series in one line each (with --transmission / --load)."""
    import numpy as np

    out = []
    lti = result.series.get("lti")
    if lti is not None and not np.all(np.isnan(lti)):
        ok = ~np.isnan(lti)
        k = int(np.nanargmin(lti))
        out += wrap(f"transmission: LTI {np.nanmin(lti):.3g} (smallest, at t = {result.t[k]:.6g})"
                    f" to {np.nanmax(lti):.3g}; good (LTI ≥ {good:g}) at"
                    f" {int(np.sum(lti[ok] >= good))} of {int(ok.sum())} assembled samples",
                    "  ")
    eff = result.series.get("max_effort")
    if eff is not None and not np.all(np.isnan(eff)):
        finite = np.isfinite(eff)
        if finite.any():
            k = int(np.argmax(np.where(finite, eff, -np.inf)))
            out += wrap(f"largest actuator effort for the load: {eff[k]:.4g} (N, or N·m for a"
                        f" revolute actuator) at t = {result.t[k]:.6g}", "  ")
        if (~finite & ~np.isnan(eff)).any():
            bad = counted(int(np.sum(np.isinf(eff))), "sample")
            out += wrap(f"the load cannot be balanced at {bad} (a singularity: efforts without"
                        " bound)", "  ")
    return out


def pose_lines(result: SweepResult) -> list[str]:
    """For a named pose path: the coordinates given, the held ones' values, the followed range."""
    import numpy as np

    held = dict(getattr(result, "pose_held", {}) or {})
    if not (result.pose_followed or held) or result.platform_pose is None:
        return []
    poses = result.platform_pose
    ok = ~np.isnan(poses[:, 0])
    names = ("x", "y", "z", "roll", "pitch", "yaw")
    ranges = []
    for c in result.pose_followed:
        if not ok.any():
            break
        v = poses[ok, names.index(c)]
        # below the assembly tolerance (1e-10 L, or rad) is written 0
        floor = 1e-10 * ((result.length or 1.0) if c in ("x", "y", "z") else 1.0)
        lo, hi = (0.0 if abs(x) < floor else float(x) for x in (v.min(), v.max()))
        a, b = f"{lo:.6g}", f"{hi:.6g}"
        ranges.append(f"{c} {a}" if a == b else f"{c} {a} to {b}")
    took = f" ({', '.join(ranges)})" if ranges else ""
    line = f"pose: {', '.join(result.pose_given)} given"
    if held:
        floors = {c: 1e-10 * ((result.length or 1.0) if c in ("x", "y", "z") else 1.0)
                  for c in held}
        line += "; " + ", ".join(f"{c} {0.0 if abs(v) < floors[c] else v:.6g}"
                                 for c, v in held.items())
        line += " held at " + ("its starting value" if len(held) == 1 else
                               "their starting values")
    if result.pose_followed:
        line += f"; {', '.join(result.pose_followed)} followed the motion{took}"
    return wrap(line, "  ")


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``sweep``."""
    p = sub.add_parser("sweep", help="singularities along a path",
                       description="Singularities along a path. Exits 0 when every sample was"
                       " assembled, 1 otherwise (the report, --json, --csv and --plot are"
                       " still written, with a summary of what failed and why).")
    add_configuration_options(p, start="the sweep")
    p.add_argument("--from-pose", nargs="+", action=PoseAction, metavar="X|NAME=VALUE",
                   help="start pose; " + POSE_HELP)
    p.add_argument("--to-pose", nargs="+", action=PoseAction, metavar="X|NAME=VALUE",
                   help="end pose, in the form of --from-pose (the path is linear in the values"
                   " given; of the coordinates not named, the free ones are held at their"
                   " starting values, the others follow the motion)")
    p.add_argument("--from-actuators", nargs="+", type=float, metavar="V", help="start values")
    p.add_argument("--to-actuators", nargs="+", type=float, metavar="V", help="end values")
    p.add_argument("--trajectory", metavar="FILE.csv", help="CSV with t and pose/joint columns"
                   " (pose: x,y,z,roll,pitch,yaw, or the free coordinates only, e.g."
                   " t,z,roll,pitch); header 't' (increasing) plus one kind of column: the"
                   " pose coordinates (length units, radians), or the actuated joints by name"
                   " (one column each, rad or length units; the actuators are the model's or"
                   " --actuators), or q0,q1,...,q<nq-1> (Pinocchio's configuration vector,"
                   " all of it: a continuous joint takes two entries; each row is closed"
                   " nearest); one number per column per row (docs/analysis.md, 'Trajectory"
                   " files')")
    p.add_argument("--steps", type=int, default=None,
                   help="intervals of a linear path (default 50)")
    add_deprecated(p, "--start-q", "q", "--q (the configuration the sweep starts from)",
                   nargs="+", type=float, metavar="Q")
    p.add_argument("--csv", metavar="OUT.csv", help="write the series to CSV (streamed)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--plot", metavar="OUT.png", help="plot the indices against t")
    p.add_argument("--html", metavar="OUT.html", help="interactive view of the sweep (slider,"
                   " play, indices, events); needs plotly: pip install 'urdfscrew[view]'")
    from .view_command import add_visuals_option

    add_visuals_option(p)
    p.add_argument("--transmission", action="store_true",
                   help="also the transmission series (lti, transmission_input/_output,"
                        " constraint_index) at every sample (slower)")
    p.add_argument("--load", nargs=6, type=float, metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="a platform load (world frame, N and N·m): the series max_effort, the"
                        " largest actuator effort at each sample (with the transmission series)")
    p.add_argument("--load-point", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="the point --load's moment is about (default: the platform frame's"
                        " origin at each sample)")
    p.set_defaults(func=run)
