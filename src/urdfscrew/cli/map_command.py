"""The ``urdfscrew map`` subcommand: a workspace map over a grid (thin: formats the result).

Exit codes: 0 when at least one cell was assembled, 1 when none was (the report and outputs are
still written), 2 for usage errors.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from ..errors import UsageError, require
from ..screws.wording import counted
from .common import (
    add_configuration_options,
    check_outputs,
    load_model,
    prepare_kernels,
    progress_bar,
    split_joints,
    start_configuration,
    wrap,
)
from .conventions import NOTES
from .json_output import print_json

#: Boundary points listed in the text report (all are in --json and --out).
SHOW_POINTS = 20
#: Largest map whose arrays --json prints (larger: --out).
JSON_ARRAYS_MAX = 100_000


def _cmd_map(args: argparse.Namespace) -> int:
    from ..maps.grids import parse_axis, parse_fix
    from ..maps.workspace import workspace_map

    axes = [parse_axis(a) for a in args.axis or []]
    fixed = dict(parse_fix(f) for f in args.fix or [])
    section = dict(parse_fix(s) for s in args.slice or [])
    if args.plot and not args.plot.lower().endswith(".png"):
        raise UsageError(f"--plot {args.plot}: the output must be a .png file")
    if args.html and not args.html.lower().endswith((".html", ".htm")):
        raise UsageError(f"--html {args.html}: the output must be an .html file")
    if section and not (args.plot or args.html):
        raise UsageError("--slice goes with --plot MAP.png or --html OUT.html (it picks the"
                         " section drawn)")
    if args.workers < 1:
        raise UsageError(f"--workers must be at least 1, got {args.workers}")
    check_performance_options(args)
    if args.plot or args.html:
        from ..figures.map_plot import section_index  # checked before the map runs: fail fast

        section_index(axes, section)
        for name, value in section.items():  # the section is at the nearest grid value: say so
            ax = next(a for a in axes if a.name == name)
            near = float(ax.values[int(np.argmin(np.abs(ax.values - value)))])
            if abs(near - value) > 1e-9 * max(abs(ax.hi - ax.lo), 1e-300):
                NOTES.append(f"--slice {name}={value:g}: drawn at the nearest grid value,"
                             f" {name} = {near:.6g}")
    if args.html:  # the extras, before the map (not after it)
        require("plotly", "--html (the interactive view)")
    if args.out and args.out.rstrip("/").lower().endswith(".zarr"):
        require("zarr", "--out MAP.zarr")
    if args.dask is not None:
        require("distributed", "--dask")
    check_outputs(args, {"--out": args.out, "--plot": args.plot,
                                     "--html": args.html})
    mech = load_model(args)
    acts = split_joints(args.actuators)
    start = start_configuration(args, mech)
    client = None
    if args.dask is not None:
        from ..maps.execution import dask_client

        client = dask_client(args.dask or None, args.workers if args.workers > 1 else 2)
    show = _phases(progress_bar(not args.quiet and sys.stderr.isatty()))
    wants_performance = args.index in ("transmission", "effort") or args.load is not None or (
        args.good_transmission is not None)
    prepare_kernels(int(np.prod([a.n for a in axes])), transmission=wants_performance)
    try:
        result = workspace_map(mech, axes, over=args.over, fixed=fixed, actuators=acts,
                               executor=client, workers=args.workers, tol=args.tol,
                               out=args.out, progress=show, start=start,
                               boundaries=not args.no_boundaries)
    finally:
        if client is not None:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None and args.dask == "":
                cluster.close()
    perf = None
    if wants_performance:
        from ..maps.performance_map import performance_map

        perf = performance_map(mech, result, load=args.load, load_point=args.load_point,
                               threshold=0.7 if args.good_transmission is None
                               else args.good_transmission)
    fields = {} if perf is None else {"transmission": perf.lti, "effort": perf.max_effort}
    if args.plot:
        from ..figures.map_plot import plot_map
        from ..figures.pictures import save

        save(plot_map(result, args.index, section, fields), args.plot)

    html_line = None
    if args.html and np.asarray(result.reachable).any():
        from .view_command import write_map_view

        html_line = write_map_view(mech, result, args.html, args.index, section, fields)
    status = 0 if np.asarray(result.reachable).any() else 1
    if args.json:
        size = int(np.asarray(result.reachable).size)
        d = result.to_dict(arrays=size <= JSON_ARRAYS_MAX)
        if perf is not None:
            d["performance"] = perf.to_dict(arrays=size <= JSON_ARRAYS_MAX)
        if size > JSON_ARRAYS_MAX:
            d["arrays"] = None
            d["notes"].append(f"the arrays of a map of more than {JSON_ARRAYS_MAX:,} cells are"
                              " not printed: keep them with --out MAP.npz or MAP.zarr")
        print_json(d)
        return status
    lines = format_map(result) + ([] if perf is None else performance_lines(result, perf))
    if args.out:
        lines.append(f"{args.out} already held this map complete: read back, not written again"
                     if result.read_back else f"wrote {args.out}")
    if args.plot:
        lines.append(f"wrote {args.plot}")
    if html_line:
        lines.append(html_line)
    print("\n".join(lines))
    return status


def check_performance_options(args: argparse.Namespace) -> None:
    """The transmission and effort options, checked before the map runs."""
    t = args.good_transmission
    if t is not None and not 0.0 < t <= 1.0:
        raise UsageError(f"--good-transmission must be in (0, 1] (an LTI), got {t:g}")
    if args.index == "effort" and args.load is None:
        raise UsageError("--index effort needs --load FX FY FZ MX MY MZ (the platform load)")
    if args.load_point is not None and args.load is None:
        raise UsageError("--load-point is the point of --load's moment: give --load too")
    if args.load is not None:
        from ..analysis.statics import check_load

        check_load(args.load, args.load_point)


def performance_lines(result, perf) -> list[str]:
    """The good-transmission share and the largest effort over the grid."""
    out = []
    if perf.reachable:
        out += wrap(f"good-transmission workspace: {perf.good} of {perf.reachable} reachable"
                    f" cells ({100 * perf.share:.1f} %) with LTI ≥ {perf.threshold:g}; LTI"
                    f" {np.nanmin(perf.lti):.3g} to {np.nanmax(perf.lti):.3g}", "  ")
    else:
        out += wrap("good-transmission workspace: no reachable cell has an LTI (no actuators,"
                    " or kinematically redundant limbs)", "  ")
    eff = perf.max_effort
    if eff is not None:
        finite = np.isfinite(eff)
        if finite.any():
            flat = int(np.argmax(np.where(finite, eff, -np.inf)))
            where = np.unravel_index(flat, eff.shape)
            at = ", ".join(f"{a.name} = {a.values[i]:.6g}" for a, i in
                           zip(result.axes, where, strict=True))
            top = float(eff.flat[flat])
            top = 0.0 if top < 1e-12 * float(np.abs(perf.load).max()) else top
            out += wrap(f"largest actuator effort for the load: {top:.4g} (N, or N·m"
                        f" for a revolute actuator) at {at}", "  ")
        bad = int(np.sum(np.isinf(eff)))
        if bad:
            out += wrap(f"the load cannot be balanced at {counted(bad, 'cell')} (a singularity:"
                        " efforts without bound)", "  ")
    return out


def _phases(show):
    """The progress bar of every phase of a map: the cells, then the boundary search.

    :func:`~urdfscrew.maps.workspace.workspace_map` starts the boundary search with ``(0, n)``
    (lines to search): its bar is a second one, named on the line above it.
    """
    if show is None:
        return None

    def phase(done: int, total: int) -> None:
        if done == 0:
            sys.stderr.write(f"searching {counted(total, 'grid line')} for boundary points\n")
        show(done, total)

    return phase


def format_map(result) -> list[str]:
    """The human report of a map: the grid, reachability, fields, then the boundary points."""
    reach = np.asarray(result.reachable)
    n, n_ok = reach.size, int(reach.sum())
    grid = " × ".join(f"{a.name} {a.lo:.6g}..{a.hi:.6g} ({a.n})" for a in result.axes)
    head = f"{result.model}: map over {result.over}, {grid}: {n} cells, {n_ok} reachable"
    if result.fixed:
        held = [f"{k} = {v + 0.0:.6g}" for k, v in result.fixed.items()]  # no -0
        head += "; held " + ", ".join(held[:8]) + (f" and {len(held) - 8} more"
                                                   if len(held) > 8 else "")
    if result.followed:
        head += f"; {', '.join(result.followed)} follow the motion"
    head += f"; actuators {', '.join(result.actuators) or 'none'}"
    if result.generic_constraint_order is not None:
        head += f"; generic platform constraint order {result.generic_constraint_order}"
    out = wrap(head, "")
    if result.resumed_chunks:
        out += wrap(f"resumed: {counted(result.resumed_chunks, 'finished chunk')} read back"
                     " from the output", "  ")
    from ..maps.cells import REASONS

    for code, (count, msg) in sorted(result.unreachable.items()):
        out += wrap(f"not reachable: {counted(count, 'cell')}: {REASONS[code]}; first error: {msg}",
                     "  ")
    if n_ok:
        dof = np.asarray(result.dof)[reach]
        vals, counts = np.unique(dof, return_counts=True)
        out += wrap("DOF: " + ", ".join(f"{v} at {counted(int(c), 'cell')}" for v, c in
                                        zip(vals, counts, strict=True)), "  ")
        for key, abbr in (("inverse", "IKS"), ("direct", "DKS"), ("constraint", "CS")):
            idx = np.asarray(getattr(result, f"index_{key}"), dtype=float)
            good = reach & ~np.isnan(idx)
            if not good.any():
                continue
            flat = int(np.nanargmin(np.where(good, idx, np.inf)))
            where = np.unravel_index(flat, idx.shape)
            at = ", ".join(f"{a.name} = {a.values[i]:.6g}" for a, i in
                           zip(result.axes, where, strict=True))
            flagged = int(np.asarray(getattr(result, key))[reach].sum())
            low, top = f"{np.nanmin(idx[good]):.3g}", f"{np.nanmax(idx[good]):.3g}"
            spread = (f"{low} at every reachable cell (to 3 digits)" if low == top else
                      f"{low} to {top} (smallest at {at})")
            out += wrap(f"{key} index ({abbr}): {spread}; flagged at"
                        f" {counted(flagged, 'cell')}", "  ")
    pts = result.boundaries
    if pts:
        kinds = sorted({p.kind for p in pts})
        count = ", ".join(f"{sum(p.kind == k for p in pts)} {k}" for k in kinds)
        edge = sum(p.reachable_edge for p in pts)
        out += wrap(f"boundary points: {count} ({edge} on the reachable set's edge)", "  ")
        for p in pts[:SHOW_POINTS]:
            at = ", ".join(f"{a.name} = {c:.8g}" for a, c in
                           zip(result.axes, p.coordinates, strict=True))
            out += wrap(f"{p.kind} at {at} (along {p.axis}), index {p.index:.2g}: {p.text}",
                         "    ")
        if len(pts) > SHOW_POINTS:
            out.append(f"    ... and {len(pts) - SHOW_POINTS} more (all in --json and --out)")
    elif n_ok and not result.boundaries_searched:
        out.append("  boundary points: not searched (--no-boundaries)")
    elif n_ok:
        out.append("  no singular point located on the grid's edges")
    for note in result.notes:
        out += wrap(f"note: {note}", "  ")
    if not n_ok:
        out.append("no cell could be assembled: nothing was analysed")
    return out


def add_parser(sub) -> None:
    """The ``map`` subcommand's parser."""
    p = sub.add_parser("map", help="singularity fields over a grid of poses, actuators or q",
                       description="A workspace map: every cell of a grid assembled (one"
                       " assembly mode, by continuation) and analysed, and the singular points"
                       " on the grid's edges located. Exits 0 when a cell was assembled, 1"
                       " when none was.")
    add_configuration_options(p, start="the map")
    p.add_argument("--over", choices=("actuators", "pose", "q"), required=True,
                   help="what the axes are: actuator values, platform pose coordinates (x y z"
                   " roll pitch yaw, as sweep: unless all six are named by --axis and --fix,"
                   " only coordinates the platform moves in freely, the free ones not named"
                   " held at the drawn configuration's values and the others following the"
                   " motion), or joints of one coordinate (q: by name or q<i>, held"
                   " exactly, the others solved)")
    p.add_argument("--axis", action="append", metavar="NAME=LO:HI:N", required=True,
                   help="a grid axis, e.g. x=-0.1:0.1:41 (at least one; repeat for more axes)")
    p.add_argument("--fix", action="append", metavar="NAME=VALUE",
                   help="hold a coordinate not on an axis (default: its value where the map"
                   " starts: the drawn configuration, or the one --q, --actuator-values or"
                   " --pose give)")
    p.add_argument("--out", metavar="MAP.npz|MAP.zarr",
                   help="keep the map (a re-run with the same map resumes)")
    p.add_argument("--plot", metavar="MAP.png", help="heatmap of an index (a line for a map of"
                   " one axis)")
    p.add_argument("--html", metavar="OUT.html", help="interactive view: the --plot picture"
                   " beside the mechanism, drawn at the cell clicked (sub-grid); needs plotly")
    p.add_argument("--index", choices=("direct", "inverse", "constraint", "transmission",
                                        "effort"), default="direct",
                   help="the index drawn by --plot and --html (default direct); transmission"
                        " is the LTI, effort the largest actuator effort (needs --load)")
    p.add_argument("--good-transmission", type=float, metavar="T",
                   help="report the share of reachable cells with LTI ≥ T (default 0.7 when"
                        " --index transmission or --load is given)")
    p.add_argument("--load", nargs=6, type=float, metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="a platform load (world frame, N and N·m): the largest actuator effort"
                        " over the grid (--index effort)")
    p.add_argument("--load-point", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="the point --load's moment is about (default: the platform frame's"
                        " origin at each cell)")
    p.add_argument("--slice", action="append", metavar="NAME=VALUE",
                   help="for --plot or --html of 3 or more axes: hold these axes (all but"
                   " two)")
    p.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--dask", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run the chunks on Dask: a new LocalCluster (of --workers processes,"
                   " at least 2) or the scheduler at ADDRESS (needs urdfscrew[dask])")
    p.add_argument("--no-boundaries", action="store_true",
                   help="skip the search for singular points on the grid's edges (the cells"
                   " only)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_map)

