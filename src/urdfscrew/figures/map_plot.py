"""The picture of a workspace map: a 2-D heatmap of an index with its boundary points.

The index is drawn on a logarithmic colour scale (values below :data:`FLOOR` at the floor),
unreachable cells in grey, and the boundary points over it by kind (DKS, IKS, CS; filled where
the point is on the reachable set's edge). A grid of 3 or more axes is cut to a 2-D section by
``section`` (each other axis at the grid value nearest the one asked for). A 1-axis grid is
drawn as a line: the index against the axis on a logarithmic scale (gaps where not reachable),
the boundary points on it at their index (at least :data:`FLOOR`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import UsageError
from .pictures import Drawing, new_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..maps.grids import Axis
    from ..maps.map_result import MapResult

#: The smallest index drawn (the colour scale's floor).
FLOOR = 1e-6
#: Marker and colour of each kind of boundary point.
MARKERS = {"DKS": ("o", "#d62728"), "IKS": ("s", "#1f77b4"), "CS": ("^", "#2ca02c")}
INDICES = ("direct", "inverse", "constraint")

#: How the fields of a map's grid that are not singularity indices are labelled.
FIELD_LABELS = {"transmission": "LTI", "effort": "largest actuator effort (N, or N·m)"}


def colour_range(values: np.ndarray, reachable: np.ndarray | None = None) -> tuple[float, float]:
    """The colour scale of a map's index, one rule for the PNG and the HTML view.

    From the smallest to the largest index drawn (reachable, finite cells; each at least
    :data:`FLOOR`), a decade wide at least where they are all equal; ``(FLOOR, 1)`` when none is.

    Args:
        values: the index of the cells drawn (any shape).
        reachable: which of them are reachable (same shape; default: the finite ones).
    """
    v = np.asarray(values, dtype=float)
    keep = np.isfinite(v) if reachable is None else np.isfinite(v) & np.asarray(reachable, bool)
    if not keep.any():
        return FLOOR, 1.0
    d = np.maximum(v[keep], FLOOR)
    low, top = float(d.min()), float(d.max())
    return low, top if top > low else 10 * low


def section_index(axes: Sequence[Axis], section: Mapping[str, float]) -> tuple[
        tuple[int | slice, ...], tuple[int, ...]]:
    """The grid index of a 2-D section of a grid of ``axes``, and the two axes left.

    Raises:
        UsageError: an unknown axis, a section of a plotted axis, or not exactly 2 axes left
            on a grid of 3 or more axes (of the only axis of a 1-axis grid: it is drawn
            whole).
    """
    names = [a.name for a in axes]
    for name in section:
        if name not in names:
            raise UsageError(f"--slice {name}: not an axis of the map; axes: {', '.join(names)}")
    if len(axes) == 1 and section:
        raise UsageError(f"the map has one axis ({names[0]}): it is drawn whole; --slice"
                         " picks the section of a map of 3 or more axes")
    idx: list[int | slice] = []
    free = []
    for i, a in enumerate(axes):
        if a.name in section:
            idx.append(int(np.argmin(np.abs(a.values - float(section[a.name])))))
        else:
            idx.append(slice(None))
            free.append(i)
    if len(axes) >= 2 and len(free) != 2:
        raise UsageError(f"the map has {len(names)} axes ({', '.join(names)}): give --slice"
                         f" NAME=VALUE for all but two of them ({len(free)} left)")
    return tuple(idx), tuple(free)


def plot_map(result: MapResult, index: str = "direct",
             section: Mapping[str, float] | None = None,
             fields: Mapping[str, np.ndarray] | None = None) -> Figure:
    """The heatmap of ``index_<index>`` (module docstring); returns a matplotlib Figure.

    ``fields``: further arrays of the grid's shape by name (``transmission``: the LTI,
    ``effort``: the largest actuator effort, :mod:`urdfscrew.maps.performance_map`), drawn when
    ``index`` names one.

    Raises:
        UsageError: an unknown index, or a section that does not leave 2 axes.
    """
    fields = dict(fields or {})
    if index not in INDICES and index not in fields:
        raise UsageError(f"index must be one of {', '.join((*INDICES, *fields))}, got"
                         f" {index!r}")
    from matplotlib import colormaps
    from matplotlib.colors import LogNorm

    section = dict(section or {})
    idx, free = section_index(result.axes, section)
    grid = fields[index] if index in fields else getattr(result, f"index_{index}")
    vals = np.asarray(grid[idx], dtype=float)
    vals = np.where(np.isinf(vals), np.nan, vals)  # an effort without bound: drawn grey
    if vals.ndim == 1:  # one axis: the index against it
        return _plot_line(result, index, vals)
    fig = new_figure()
    ax = fig.add_subplot()
    xa = result.axes[free[0]]
    xs = xa.values
    ys = result.axes[free[1]].values
    vals = vals.T  # rows: the second axis (vertical), columns: the first (horizontal)
    data = np.ma.masked_invalid(np.maximum(vals, FLOOR))
    cmap = colormaps["viridis"].with_extremes(bad="0.7")
    low, top = colour_range(vals)
    mesh = ax.pcolormesh(xs, ys, data, shading="nearest", cmap=cmap,
                         norm=LogNorm(vmin=low, vmax=top))
    fig.colorbar(mesh, ax=ax, label=f"{FIELD_LABELS.get(index, index + ' index')} (log scale;"
                 + (" grey: not reachable or unbalanced)" if index == "effort" else
                    " 0 = singular; grey: not reachable)"))
    fixed_axes = [i for i, s in enumerate(idx) if not isinstance(s, slice)]
    plotted = {result.axes[i].name for i in free}
    shown = 0
    for kind, (marker, colour) in MARKERS.items():
        pts = [p for p in result.boundaries if p.kind == kind and p.axis in plotted and all(
            p.cell[i] == idx[i] for i in fixed_axes)]
        if not pts:
            continue
        shown += len(pts)
        px = [p.coordinates[free[0]] for p in pts]
        py = [p.coordinates[free[1]] for p in pts]
        edge = [p.reachable_edge for p in pts]
        ax.scatter([x for x, e in zip(px, edge, strict=True) if e],
                   [y for y, e in zip(py, edge, strict=True) if e], marker=marker, s=36,
                   color=colour, edgecolors="k", linewidths=0.5,
                   label=f"{kind} (on the reachable set's edge)")
        ax.scatter([x for x, e in zip(px, edge, strict=True) if not e],
                   [y for y, e in zip(py, edge, strict=True) if not e], marker=marker, s=36,
                   facecolors="none", edgecolors=colour, linewidths=1.2, label=kind)
    ax.set_xlabel(xa.name)
    ax.set_ylabel(result.axes[free[1]].name)
    cut = ", ".join(f"{result.axes[i].name} = {result.axes[i].values[idx[i]]:.6g}"
                    for i in fixed_axes)
    _finish(fig, ax, result, index, cut, shown, "heatmap")
    return fig


def _finish(fig, ax, result: MapResult, index: str, cut: str, shown: int, what: str) -> None:
    """The title (the section and the held values), the legend and the figure's words."""
    held = ", ".join(f"{k} = {v + 0.0:.6g}" for k, v in result.fixed.items())  # no -0
    extra = "; ".join(s for s in (cut, held) if s)
    name = {"transmission": "transmission (LTI)", "effort": "largest actuator effort"}.get(
        index, f"{index} index")
    ax.set_title(f"{result.model}: {name} over {result.over}" + (
        f" ({extra})" if extra else ""))
    if shown:
        handles, labels = ax.get_legend_handles_labels()
        keep = [(h, lab) for h, lab in zip(handles, labels, strict=True)
                if not hasattr(h, "get_offsets") or len(h.get_offsets())]
        ax.legend([h for h, _ in keep], [lab for _, lab in keep], loc="best", fontsize=9)
    fig.urdfscrew = Drawing((), f"{index} index {what}; {shown} boundary points drawn")


def _plot_line(result: MapResult, index: str, vals: np.ndarray) -> Figure:
    """A 1-axis map: the index (n,) against the axis, log scale, and its boundary points."""
    fig = new_figure()
    ax = fig.add_subplot()
    xa = result.axes[0]
    reach = np.asarray(result.reachable, bool) & np.isfinite(vals)
    ys = np.where(reach, np.maximum(vals, FLOOR), np.nan)  # NaN: a gap in the line
    ax.plot(xa.values, ys, "-", color="#440154", marker=".",
            label=FIELD_LABELS.get(index, f"{index} index"))
    if (~reach).any():  # the cells not reachable (or unbalanced): crosses along the bottom
        ax.plot(xa.values[~reach], np.full(int((~reach).sum()), 0.03), "x", color="0.5",
                linestyle="none", transform=ax.get_xaxis_transform(),
                label="not reachable" + (" or unbalanced" if index == "effort" else ""))
    low, top = colour_range(vals, reach)
    ax.set_yscale("log")
    shown = 0
    for kind, (marker, colour) in MARKERS.items():
        pts = [p for p in result.boundaries if p.kind == kind]
        if not pts:
            continue
        shown += len(pts)
        for edge in (True, False):
            sel = [p for p in pts if p.reachable_edge == edge]
            if not sel:
                continue
            px = [p.coordinates[0] for p in sel]
            py = [point_value(kind, p.index, index, vals, xa, p.coordinates[0]) for p in sel]
            low = min(low, *py)
            face = {"color": colour, "edgecolors": "k", "linewidths": 0.5} if edge else {
                "facecolors": "none", "edgecolors": colour, "linewidths": 1.2}
            ax.scatter(px, py, marker=marker, s=36, zorder=3, **face,
                       label=f"{kind} (on the reachable set's edge)" if edge else kind)
    ax.set_ylim(low / 2, 2 * top)  # the curve and the points (a singular one: at the floor)
    ax.set_xlabel(xa.name)
    ax.set_ylabel(FIELD_LABELS.get(index, f"{index} index")
                  + (" (log scale)" if index == "effort" else " (log scale; 0 = singular)"))
    _finish(fig, ax, result, index, "", shown, "line")
    if not shown and (~reach).any():  # no point, but the unreachable cells' markers
        ax.legend(loc="best", fontsize=9)
    return fig


#: The index of each kind of boundary point.
KIND_INDEX = {"DKS": "direct", "IKS": "inverse", "CS": "constraint"}


def point_value(kind: str, point_index: float, index: str, vals: np.ndarray,
                 axis: Axis, t: float) -> float:
    """Where a boundary point is drawn on a 1-axis map's line (at least :data:`FLOOR`).

    At its own index when the line is the index of its kind (``point_index``: about 0),
    else on the line: interpolated between the cells either side, straight on the log scale
    as the line is drawn (:data:`FLOOR` when one of them is not reachable).
    """
    if KIND_INDEX[kind] == index:
        v = float(point_index)
    else:
        v = float(np.exp(np.interp(t, axis.values, np.log(np.maximum(vals, FLOOR)))))
    return max(v, FLOOR) if np.isfinite(v) else FLOOR
