"""``urdfscrew view``: the interactive view of one configuration as a self-contained HTML file.

``urdfscrew sweep ... --html OUT.html`` uses :func:`write_sweep_view` from here, ``urdfscrew map
... --html OUT.html`` :func:`write_map_view`.
"""

from __future__ import annotations

import argparse
import os
import sys

from ..errors import UsageError, require
from ..figures.scene import SHOW_KEYS


def _check_html(path: str | None, option: str) -> str:
    if not path:
        raise UsageError(f"{option} OUT.html is required")
    if not path.lower().endswith((".html", ".htm")):
        raise UsageError(f"{option} {path}: the output must be an .html file")
    return path


def _report(fig, path: str) -> str:
    d = fig.urdfscrew
    n = sum(len(sc.screws) for sc in d.scenes[:1] if sc is not None)
    size = os.path.getsize(path) / 1e6
    frames = f", {len(d.scenes)} frames" if d.t is not None else ""
    geom = getattr(d, "visuals", None)
    if geom is not None and geom.visuals:
        frames += (f"; visual geometry {geom.faces_kept:,} triangles"
                   + (f" of {geom.faces_read:,}" if geom.faces_read > geom.faces_kept else ""))
    return (f"wrote {path} ({size:.1f} MB{frames}; {n} screws in the first frame, in"
            f" {len(d.systems)} systems; open it in a browser: file://{os.path.abspath(path)})")


def visual_warnings(fig) -> None:
    """Say on stderr what of the robot's visual geometry was not drawn (one line each)."""
    geom = fig.urdfscrew.visuals
    for line in () if geom is None else geom.warnings:
        print(f"urdfscrew: warning: {line}", file=sys.stderr)


def write_sweep_view(mech, result, path: str, show=None, visuals: bool = True) -> str:
    """Write the view of a sweep to ``path``; returns the line the CLI prints."""
    from ..figures.interactive import view

    fig = view(mech, result, show=show, html_path=path, visuals=None if visuals else False)
    visual_warnings(fig)
    return _report(fig, path)


def write_map_view(mech, result, path: str, index: str = "direct", section=None,
                   fields=None) -> str:
    """Write the view of a map to ``path``; returns the line the CLI prints.

    ``fields``: the grid's further arrays by name, as for ``view_map``.
    """
    from ..figures.map_view import view_map

    fig = view_map(mech, result, index, section, html_path=path, fields=fields)
    return _report(fig, path)


def _cmd_view(args: argparse.Namespace) -> int:
    from ..figures.interactive import view
    from ..figures.scene import check_show
    from .common import check_outputs, configure

    path = _check_html(args.html, "--html")
    show = check_show(args.show)
    require("plotly", "the view")  # before the model is read and analysed
    check_outputs(args, {"--html": path})
    mech, state, acts = configure(args)
    fig = view(mech, state, acts, show=show, tol=args.tol, html_path=path,
               visuals=False if args.no_visuals else None)
    visual_warnings(fig)
    print(_report(fig, path))
    return 0


def add_parser(sub) -> None:
    """Add the ``view`` subcommand to ``sub`` (argparse subparsers)."""
    from .common import add_configuration_options, show_system

    p = sub.add_parser("view", help="interactive 3D view of the mechanism and its screws (HTML)",
                       description="Write a self-contained HTML page (plotly.js embedded, works"
                       " offline) showing the skeleton and, per limb and for the platform, the"
                       " joint twists, constraint wrenches, actuation and elimination screws in"
                       " the seed's convention (twists dashed, wrenches solid; line vectors with"
                       " solid heads, couples with hollow heads). Every system is in the legend"
                       " (click to show or hide it); hover a screw's middle dot for its words and"
                       " Plücker coordinates. Needs plotly: pip install 'urdfscrew[view]'.")
    add_configuration_options(p)
    p.add_argument("--show", nargs="+", metavar="SYSTEM", type=show_system,
                   help="systems shown at first (the rest are hidden, in the legend): "
                   + ", ".join(SHOW_KEYS) + " or all (default: limb-constraints"
                   " platform-motions actuation elimination)")
    p.add_argument("--html", metavar="OUT.html", help="output HTML file (required)")
    add_visuals_option(p)
    p.set_defaults(func=_cmd_view)


def add_visuals_option(p) -> None:
    """``--no-visuals``: the skeleton only, without the links' visual geometry."""
    p.add_argument("--no-visuals", action="store_true",
                   help="draw the skeleton only, not the links' visual geometry (URDF"
                   " <visual> meshes and shapes, MJCF geoms; drawn translucent by default"
                   " when the file has any)")
