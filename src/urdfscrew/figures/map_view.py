"""The interactive view of a workspace map: its index beside the mechanism.

The heatmap shows one index of a 2-D map (a section of a larger one, as in
:mod:`urdfscrew.figures.map_plot`) on a log scale, with the boundary points by kind; a 1-axis
map is drawn as :func:`~urdfscrew.figures.map_plot.plot_map` draws it, the index against the
axis (a line on a log scale, grey crosses at the bottom where a cell is not reachable, the
boundary points on the line). The index is a singularity index of the map or a field of its
grid (the LTI, the largest actuator effort: :mod:`urdfscrew.maps.performance_map`). Hovering a
cell shows its coordinates and index, hovering a boundary point its finding in words. The
mechanism beside it is drawn (as in :mod:`urdfscrew.figures.interactive`) at the cells of a
coarse sub-grid, one animation frame each: clicking a reachable cell shows the mechanism at the
nearest drawn cell (marked on the heatmap or the line).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from ..errors import UsageError
from .scene import LEGEND, check_show, joint_types, scene, systems

if TYPE_CHECKING:
    from ..maps.map_result import MapResult
    from ..mechanism.mechanism import Mechanism

#: At most this many cells along each axis get a drawn mechanism (a frame).
FRAMES_PER_AXIS = 12
_KIND_STYLE = {"DKS": ("circle", "#d62728"), "IKS": ("square", "#1f77b4"),
               "CS": ("triangle-up", "#2ca02c")}


def view_map(mech: Mechanism, result: MapResult, index: str = "direct",
             section: Mapping[str, float] | None = None, show=None,
             html_path: str | None = None, fields: Mapping[str, np.ndarray] | None = None):
    """The interactive view of a map; returns a :class:`~urdfscrew.figures.interactive.ViewFigure`.

    Args:
        mech: the mechanism the map is of.
        result: the map.
        index: "direct", "inverse" or "constraint", or the name of one of ``fields``.
        section: for a grid of 3 or more axes, the value of every axis but two.
        show: systems visible at first (as for :func:`urdfscrew.figures.interactive.view`).
        html_path: also write the self-contained HTML there.
        fields: further arrays of the grid's shape by name, as for
            :func:`~urdfscrew.figures.map_plot.plot_map` (``transmission``: the LTI, unit-free;
            ``effort``: the largest actuator effort, N or N·m; an infinite effort, unbalanced,
            is drawn as not reachable).

    Raises:
        UsageError: plotly missing, an unknown index, a bad section, or a map of another model.
    """
    from ..analysis.mechanism_analysis import analyse
    from ..mechanism.mechanism import Configuration
    from .interactive import write_html
    from .map_plot import FIELD_LABELS, FLOOR, INDICES, colour_range, point_value, section_index
    from .plotly_traces import TraceBuilder, ViewDrawing, figure_class, scene_layout

    fields = dict(fields or {})
    if index not in INDICES and index not in fields:
        raise UsageError(f"index must be one of {', '.join((*INDICES, *fields))}, got"
                         f" {index!r}")
    if result.model != mech.name:
        raise UsageError(f"the map is of {result.model!r}, not of {mech.name!r}")
    keys = check_show(show)
    idx, free = section_index(result.axes, section or {})
    if len(result.axes) == 1:
        free = (0,)
    grid = fields[index] if index in fields else getattr(result, f"index_{index}")
    values = np.asarray(grid, dtype=float)[idx]
    values = np.where(np.isinf(values), np.nan, values)  # an effort without bound: not drawn
    reach = np.asarray(result.reachable)[idx]
    one_axis = values.ndim == 1
    qs = np.asarray(result.q)[idx]
    if values.ndim == 1:
        values, reach, qs = values[:, None], reach[:, None], qs[:, None, :]
    ax0 = result.axes[free[0]]
    ax1 = result.axes[free[1]] if len(free) > 1 else None
    n0, n1 = values.shape
    s0, s1 = max(1, math.ceil(n0 / FRAMES_PER_AXIS)), max(1, math.ceil(n1 / FRAMES_PER_AXIS))
    acts = tuple(result.actuators)
    specs = systems(mech, acts)
    drawn: list[tuple[int, int]] = []
    scenes = []
    for i in range(0, n0, s0):
        for j in range(0, n1, s1):
            if not reach[i, j]:
                continue
            st = Configuration(np.array(qs[i, j]), 0.0)
            a = analyse(mech, st, acts, tol=result.tol, finite=False,
                        singularities=bool(acts),
                        generic_constraint_order=result.generic_constraint_order)
            drawn.append((i, j))
            scenes.append(scene(mech, st, a, specs))
    if not scenes:
        raise UsageError("no cell of the map is reachable: nothing to draw")
    shown = tuple(s.name for s in specs if s.key in keys)
    pitched = {s.system for sc in scenes for s in sc.screws if s.kind == "screw"}
    b = TraceBuilder(specs, joint_types(mech), mech.length, shown, pitched=sorted(pitched))
    data = [dict(st, **tr) for st, tr in zip(b.styles(), b.traces(scenes[0]), strict=True)]
    name = {(i, j): f"{i},{j}" for i, j in drawn}
    # Per cell, the frame of the nearest drawn cell (heatmap rows are axis 1, columns axis 0).
    pts = np.array(drawn, dtype=float)
    nearest = [[name[drawn[int(np.argmin(((pts - [i, j]) ** 2).sum(axis=1)))]]
                for i in range(n0)] for j in range(n1)]
    what = FIELD_LABELS.get(index, f"{index} index")
    drawable = reach & np.isfinite(values)
    label1 = ax1.name if ax1 is not None else ""
    hover = [[f"{ax0.name} = {ax0.values[i]:.6g}" + (f", {label1} = {ax1.values[j]:.6g}"
                                                      if ax1 is not None else "")
              + (f"<br>{what} {values[i, j]:.3g}" if drawable[i, j] else
                 "<br>not reachable" if not reach[i, j] else "<br>unbalanced")
              for i in range(n0)] for j in range(n1)]
    low, top = colour_range(values, reach)  # the PNG's scale (map_plot.colour_range)
    points = {kind: [p for p in result.boundaries if p.kind == kind and _in_section(p, idx, free)]
              for kind in _KIND_STYLE}
    if one_axis:  # the index against the axis, as map_plot draws a 1-axis map
        line = [max(float(values[i, 0]), FLOOR) if drawable[i, 0] else None for i in range(n0)]
        point_y = {kind: [point_value(kind, p.index, index, values[:, 0], ax0,
                                      float(p.coordinates[0])) for p in bps]
                   for kind, bps in points.items()}
        bottom = min([low, *(y for ys in point_y.values() for y in ys)]) / 2
        y_vals = [v if v is not None else bottom for v in line]
        plot_axes = {"xaxis": {"domain": [0.62, 0.98], "anchor": "y", "title": ax0.name},
                     "yaxis": {"domain": [0.5, 1.0], "anchor": "x", "type": "log",
                               "title": what + " (log scale)",
                               "range": [math.log10(bottom) - 0.1, math.log10(2 * top)]}}
    else:
        y_vals = ax1.values.tolist()
        plot_axes = {"xaxis": {"domain": [0.62, 0.92], "anchor": "y", "title": ax0.name},
                     "yaxis": {"domain": [0.5, 1.0], "anchor": "x", "title": label1}}
    fig = figure_class()(data=data, layout={
        "title": {"text": f"{mech.name}: {what} over {result.over}<br><sub>{LEGEND}</sub>",
                  "x": 0.01},
        "autosize": True, "margin": {"l": 10, "r": 10, "t": 70, "b": 10},
        "legend": {"groupclick": "togglegroup", "x": 0.62, "y": 0.42, "yanchor": "top",
                   "font": {"size": 9}, "tracegroupgap": 0},
        "hoverlabel": {"align": "left"}, "uirevision": "keep",
        "scene": scene_layout(scenes, {"x": [0, 0.5], "y": [0, 1]}, mech.length), **plot_axes})
    n3d = len(fig.data)
    if one_axis:
        fig.add_scatter(x=ax0.values.tolist(), y=line, mode="lines+markers", name=what,
                        line={"color": "#440154"}, marker={"size": 5},
                        customdata=[nearest[0][i] for i in range(n0)], hovertext=hover[0],
                        hovertemplate="%{hovertext}<extra>click: draw it</extra>",
                        meta={"system": "cells", "part": "cells"})
        gone = [i for i in range(n0) if not drawable[i, 0]]
        if gone:
            fig.add_scatter(x=[float(ax0.values[i]) for i in gone], y=[bottom] * len(gone),
                            mode="markers", name="not reachable" + (
                                " or unbalanced" if index == "effort" else ""),
                            marker={"symbol": "x", "size": 7, "color": "#999999"},
                            hovertext=[hover[0][i] for i in gone],
                            hovertemplate="%{hovertext}<extra></extra>",
                            meta={"system": "not reachable", "part": "unreachable"})
    else:
        z = [[None if not drawable[i, j] else math.log10(max(float(values[i, j]), FLOOR))
              for i in range(n0)] for j in range(n1)]
        fig.add_heatmap(x=ax0.values.tolist(), y=y_vals, z=z, customdata=nearest,
                        hovertext=hover,
                        hovertemplate="%{hovertext}<extra>click: draw it</extra>",
                        colorscale="Viridis", zmin=math.log10(low), zmax=math.log10(top),
                        colorbar={"title": {"text": f"log10 {what}"}, "x": 0.94, "len": 0.5,
                                  "y": 0.75},
                        meta={"system": "cells", "part": "cells"})
    for kind, (symbol, colour) in _KIND_STYLE.items():
        bps = points[kind]
        if not bps:
            continue
        # on the line of a 1-axis map, as the PNG draws them
        ys = point_y[kind] if one_axis else [float(p.coordinates[free[1]]) for p in bps]
        fig.add_scatter(x=[float(p.coordinates[free[0]]) for p in bps], y=ys,
                        mode="markers", name=f"{kind} boundary points",
                        marker={"symbol": symbol, "size": 6 if not one_axis else 9,
                                "color": colour, "line": {"color": "#ffffff", "width": 0.5}},
                        hovertext=[p.text for p in bps],
                        hovertemplate="%{hovertext}<extra></extra>",
                        meta={"system": f"{kind} boundary points", "part": "boundary"})
    here = len(fig.data)
    i0, j0 = drawn[0]
    def marker_y(cell: tuple[int, int]) -> float:
        return y_vals[cell[0]] if one_axis else y_vals[cell[1]]

    fig.add_scatter(x=[float(ax0.values[i0])], y=[marker_y((i0, j0))], mode="markers",
                    name="drawn cell", marker={"symbol": "x", "size": 12, "color": "#ff00ff"},
                    hoverinfo="skip", meta={"system": "drawn cell", "part": "marker"})
    per_frame = [b.traces(sc) for sc in scenes]
    varying = [k for k in range(n3d) if any(ts[k] != per_frame[0][k] for ts in per_frame)]
    fig.frames = [{"name": name[c], "traces": [*varying, here],
                   "data": [per_frame[f][k] for k in varying]
                   + [{"type": "scatter", "x": [float(ax0.values[c[0]])],
                       "y": [marker_y(c)]}],
                   "layout": {"title": {"text": f"{mech.name}: {_where(ax0, ax1, c)}:"
                                        f" {scenes[f].summary}<br><sub>{LEGEND}</sub>"}}}
                  for f, c in enumerate(drawn)]
    fig.urdfscrew = ViewDrawing(mech.name, specs, shown, tuple(scenes), None, (), LEGEND)
    if html_path is not None:
        write_html(fig, html_path)
    return fig


def _where(ax0, ax1, cell) -> str:
    text = f"{ax0.name} = {ax0.values[cell[0]]:.6g}"
    if ax1 is not None:
        text += f", {ax1.name} = {ax1.values[cell[1]]:.6g}"
    return text


def _in_section(p, idx, free) -> bool:
    """Whether a boundary point lies on the drawn section (its edge runs in it)."""
    for k, sel in enumerate(idx):
        if k in free or not isinstance(sel, int):
            continue
        if p.cell[k] != sel:
            return False
    return True
