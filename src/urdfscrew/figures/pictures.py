"""Pictures: the mechanism with its screws in the seed's convention, and sweep plots (PNG).

The seed's convention (stated in every legend): **twists dashed, wrenches solid; a line vector
has a solid arrowhead, a couple vector a hollow arrowhead.** What is drawn is
:mod:`urdfscrew.figures.scene`'s data (the same as the interactive view): links between joint
centres, joints by type, base and platform outlines, and the chosen screw systems, one colour
per limb. Every element drawn has a legend entry.

A **planar** mechanism (every joint twist in one planar subgroup: revolute axes parallel to
``n``, prismatic directions normal to ``n``; :func:`~urdfscrew.figures.scene.planar_normal`) is
drawn in its plane by default (``projection="auto"``); ``projection="3d"`` draws it in 3D. In
the plane, a screw whose axis is normal to the plane is drawn where it meets the plane: a ring
(dashed for a twist, solid for a wrench) with a dot inside for a line vector, empty for a
couple.

Figures use matplotlib's Agg backend, 12 × 9 in at 100 dpi (1200 × 900 pixels), and are
deterministic for the same input. Each figure carries what was drawn in ``fig.urdfscrew``
(:class:`Drawing`), so tests and users can check the data rather than pixels.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import UsageError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..mechanism.mechanism import Configuration, Mechanism
    from ..sweeps.sweeping import SweepResult
    from .scene import ViewScrew

SHOW_CHOICES = ("limb-constraints", "platform-motions", "elimination", "all")
PROJECTIONS = ("auto", "plane", "3d")
LEGEND = "twists dashed, wrenches solid; line vector: solid arrowhead, couple: hollow arrowhead"
PLANE_LEGEND = ("axis normal to the plane: ring with a dot = line vector, empty ring = couple"
                " (dashed ring: twist, solid ring: wrench)")
_KEYS = {"limb-constraints": ("limb-constraints",), "platform-motions": ("platform-motions",),
         "elimination": ("elimination",),
         "all": ("limb-constraints", "platform-motions", "elimination")}
_JOINT_MARKERS = {"revolute": "o", "prismatic": "s", "spherical": "D", "universal": "P",
                  "cylindrical": "h", "planar": "p", "helical": "*"}
_INDEX_STYLE = (("index_inverse", "inverse (IKS)", "-", "o", "tab:blue"),
                ("index_direct", "direct (DKS)", "--", "s", "tab:red"),
                ("index_constraint", "constraint (CS)", ":", "D", "tab:green"),
                ("lti", "LTI (transmission)", "-.", "^", "tab:purple"),
                ("max_effort", "largest effort (load)", "-", "v", "tab:brown"))


@dataclass(frozen=True)
class Drawing:
    """What a figure shows.

    Attributes:
        screws: the drawn screws (:class:`~urdfscrew.figures.scene.ViewScrew`, the interactive
            view's data).
        legend: the convention in words.
        labels: every legend entry, in order.
        plane: the normal of the drawing plane (planar drawing), or None (3D).
    """

    screws: tuple[ViewScrew, ...]
    legend: str
    labels: tuple[str, ...] = ()
    plane: tuple[float, float, float] | None = None


def new_figure(width: float = 12.0, height: float = 9.0, dpi: int = 100) -> Figure:
    """A matplotlib Figure made with the object API (inches, dots per inch).

    Not registered with pyplot and no backend switched: a caller's ``plt.show()``, open figures
    and backend stay as they were; ``savefig`` renders it with Agg for PNG.

    Raises:
        UsageError: matplotlib is missing.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - matplotlib is a dependency
        raise UsageError("pictures need matplotlib: pip install matplotlib") from exc
    return Figure(figsize=(width, height), dpi=dpi)


def wrap_words(text: str, width: int) -> str:
    """``text`` broken into lines of at most ``width`` characters, only at spaces."""
    return "\n".join(textwrap.wrap(text, width, break_long_words=False,
                                   break_on_hyphens=False))


def _plane_basis(n: np.ndarray) -> np.ndarray:
    """Shape (2, 3): in-plane axes (x, y when ``n`` is z)."""
    ref = np.array([0.0, 0.0, 1.0])
    if abs(float(n @ ref)) > 1 - 1e-9:
        e1 = np.array([1.0, 0.0, 0.0])
    else:
        e1 = np.cross(ref, n)
        e1 /= np.linalg.norm(e1)
    return np.array([e1, np.cross(n, e1)])


def _plane(mech, state, projection: str) -> np.ndarray | None:
    from .scene import planar_normal

    if projection not in PROJECTIONS:
        raise UsageError(f"projection must be one of {', '.join(PROJECTIONS)}, got"
                         f" {projection!r}")
    if projection == "3d":
        return None
    rows = [r for rs in mech.edge_screws(state) for r in rs]
    n = planar_normal(rows, mech.length)
    if n is None and projection == "plane":
        raise UsageError(f"{mech.name} is not planar (its joint twists are not all in one"
                         " planar subgroup): use the 3D projection")
    return n


def draw(mech: Mechanism, state: Configuration | None = None,
         actuators: Sequence[str] | None = None, show: str | Sequence[str] = "all",
         tol: float | None = None, projection: str = "auto") -> Figure:
    """The mechanism with its screws; returns a matplotlib Figure.

    Args:
        mech: the mechanism (without a platform: its skeleton only).
        state: the configuration (default: assembled from the drawn pose).
        actuators: for elimination screws (default: the model's).
        show: one of :data:`SHOW_CHOICES` (``"all"``: limb constraints, platform motions and
            elimination screws), or a sequence of the view's system keys
            (:data:`~urdfscrew.figures.scene.SHOW_KEYS`, ``"all"`` there for every system).
        tol: rank tolerance of the analysis.
        projection: "auto" (in the plane for a planar mechanism, else 3D), "plane" or "3d".

    Raises:
        UsageError: unknown ``show`` or ``projection``, or "plane" for a spatial mechanism.
    """
    from .scene import check_show, scene, systems

    if isinstance(show, str):
        if show not in SHOW_CHOICES:
            raise UsageError(f"show must be one of {', '.join(SHOW_CHOICES)}, got {show!r}")
        keys = _KEYS[show]
    else:
        keys = check_show(show)
    from ..analysis.mechanism_analysis import analyse

    if state is None:
        state = mech.assemble()
    n = _plane(mech, state, projection)
    result = analyse(mech, state, actuators, tol=tol, finite=False,
                     singularities=bool(actuators or mech.actuators))
    specs = [s for s in systems(mech, result.actuators) if s.key in keys]
    sc = scene(mech, state, result, specs)
    fig = new_figure()
    if n is None:
        ax = fig.add_subplot(projection="3d")
        _Canvas3d(ax).draw(sc, specs, mech.length)
    else:
        ax = fig.add_subplot()
        _CanvasPlane(ax, n).draw(sc, specs, mech.length)
    m = result.mobility
    title = f"{mech.name}: " + (f"{m.dof} DOF {m.motion_type}" if m is not None
                                else sc.summary)
    if sc.summary.count(";"):
        title += " (" + sc.summary.split("; ", 1)[1] + ")"
    note = LEGEND if n is None else f"{LEGEND}; {PLANE_LEGEND}"
    ax.set_title(f"{title}\n{wrap_words(note, 110)}", fontsize=10)
    handles = _legend_handles(sc, specs, n is not None)
    fig.subplots_adjust(left=0.06, right=0.74, top=0.9, bottom=0.07)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=9,
              borderaxespad=0.0)
    fig.urdfscrew = Drawing(tuple(sc.screws), LEGEND, tuple(h.get_label() for h in handles),
                            None if n is None else tuple(float(x) for x in n))
    return fig


def _legend_handles(sc, specs, planar: bool):
    from matplotlib.lines import Line2D

    h = [Line2D([], [], color="k", ls="--", label="twist (motion)"),
         Line2D([], [], color="k", ls="-", label="wrench (constraint)"),
         Line2D([], [], color="k", marker="^", ls="", label="line vector (solid head)"),
         Line2D([], [], color="k", marker="^", ls="", markerfacecolor="none",
                label="couple vector (hollow head)")]
    if planar:
        h += [Line2D([], [], color="k", marker="$\\odot$", ms=12, ls="",
                      label="line vector normal to the plane"),
              Line2D([], [], color="k", marker="o", ms=10, ls="", markerfacecolor="none",
                     label="couple normal to the plane")]
    h += [Line2D([], [], color="#555555", lw=1.5, label="links"),
          Line2D([], [], color="k", lw=2.5, label="base"),
          Line2D([], [], color="#444444", lw=2.0, label="platform")]
    for t in sorted({j.type for j in sc.joints}):
        h.append(Line2D([], [], color="#333333", marker=_JOINT_MARKERS.get(t, "x"), ls="",
                        label=f"{t} joint"))
    drawn = {s.system for s in sc.screws}
    for spec in specs:
        if spec.name in drawn:
            h.append(Line2D([], [], color=spec.colour, lw=2.5,
                            ls="--" if spec.role == "twist" else "-", label=spec.name))
    return h


class _Canvas3d:
    """Draws a scene on matplotlib 3D axes."""

    def __init__(self, ax):
        self.ax = ax

    def _line(self, a, b, **kw):
        self.ax.plot(*zip(a, b, strict=True), **kw)

    def draw(self, sc, specs, L: float) -> None:
        ax = self.ax
        for a, b in sc.links:
            self._line(a, b, color="#555555", lw=1.5)
        for poly, col, lw in ((sc.base, "k", 2.5), (sc.platform, "#444444", 2.0)):
            if len(poly) >= 2:
                arr = np.array(poly)
                ax.plot(arr[:, 0], arr[:, 1], arr[:, 2], color=col, lw=lw)
        for j in sc.joints:
            ax.scatter(*j.point, marker=_JOINT_MARKERS.get(j.type, "x"), s=25, color="#333333",
                       depthshade=False)
        colour = {s.name: s.colour for s in specs}
        for s in sc.screws:
            col = colour[s.system]
            self._line(s.start, s.end, color=col, lw=2.0,
                       linestyle="--" if s.role == "twist" else "-")
            ax.scatter(*s.end, marker="^", s=60, edgecolors=col, depthshade=False,
                       facecolors="none" if s.kind == "couple" else col)
        pts = [j.point for j in sc.joints] + [p for s in sc.screws for p in (s.start, s.end)]
        arr = np.array(pts)
        lo, hi = arr.min(axis=0), arr.max(axis=0)
        mid, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-9)
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")


class _CanvasPlane:
    """Draws a scene projected on the plane normal to ``n``."""

    def __init__(self, ax, n: np.ndarray):
        self.ax, self.n = ax, n
        self.basis = _plane_basis(n)

    def p(self, x) -> np.ndarray:
        return self.basis @ np.asarray(x, dtype=float)

    def draw(self, sc, specs, L: float) -> None:
        ax = self.ax
        for a, b in sc.links:
            pa, pb = self.p(a), self.p(b)
            ax.plot([pa[0], pb[0]], [pa[1], pb[1]], color="#555555", lw=1.5, zorder=1)
        for poly, col, lw in ((sc.base, "k", 2.5), (sc.platform, "#444444", 2.0)):
            if len(poly) >= 2:
                arr = np.array([self.p(x) for x in poly])
                ax.plot(arr[:, 0], arr[:, 1], color=col, lw=lw, zorder=1)
        for j in sc.joints:
            q = self.p(j.point)
            ax.scatter(q[0], q[1], marker=_JOINT_MARKERS.get(j.type, "x"), s=30,
                       color="#333333", zorder=3)
        colour = {s.name: s.colour for s in specs}
        pts = [self.p(j.point) for j in sc.joints]
        for s in sc.screws:
            col = colour[s.system]
            a, b = np.array(s.start), np.array(s.end)
            d = (b - a) / np.linalg.norm(b - a)
            ls = "--" if s.role == "twist" else "-"
            if abs(float(d @ self.n)) > 1 - 1e-6:
                # Normal to the plane: a ring where the axis meets it (a couple: at its start).
                c = self.p(a if s.kind == "couple" else (a + b) / 2)
                ax.scatter(c[0], c[1], s=260, facecolors="none", edgecolors=col,
                           linestyles=ls, linewidths=2.0, zorder=4)
                if s.kind != "couple":
                    ax.scatter(c[0], c[1], s=22, color=col, zorder=4)
                pts.append(c)
                continue
            pa, pb = self.p(a), self.p(b)
            ax.plot([pa[0], pb[0]], [pa[1], pb[1]], color=col, lw=2.0, ls=ls, zorder=2)
            ax.annotate("", xy=pb, xytext=pb - 0.001 * (pb - pa), zorder=5,
                        arrowprops={"arrowstyle": "-|>,head_length=0.9,head_width=0.45",
                                    "lw": 1.5, "shrinkA": 0, "shrinkB": 0,
                                    "mutation_scale": 18, "edgecolor": col,
                                    "facecolor": "white" if s.kind == "couple" else col})
            pts += [pa, pb]
        arr = np.array(pts)
        lo, hi = arr.min(axis=0), arr.max(axis=0)
        mid, half = (lo + hi) / 2, 0.54 * max(float((hi - lo).max()), 1e-9)
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_aspect("equal", adjustable="box")
        ax.grid(True, color="0.9")
        e1, e2 = self.basis
        from ..screws.wording import fmt_vec

        ax.set_xlabel(f"along {fmt_vec(e1)}")
        ax.set_ylabel(f"along {fmt_vec(e2)}")


#: The index each event kind is plotted on.
_EVENT_INDEX = {"IKS": "index_inverse", "DKS": "index_direct", "CS": "index_constraint"}


def plot_sweep(result: SweepResult) -> Figure:
    """Indices along the path with the events marked; returns a matplotlib Figure.

    The x axis is the path's own coordinate when it has one (the crank angle of a one-actuator
    path: :attr:`~urdfscrew.sweeps.sweeping.SweepResult.coordinate`), else ``t``, over the
    whole path: the stretches where samples failed to assemble are shaded grey. One panel per
    index (log scale), so no curve hides another; each index has its own colour, line style
    and marker. Dotted vertical lines mark the located events in every panel, and each event's
    index is a point in its panel: an index below the panel's floor (a singular point, index
    ~0) is drawn at the floor as a triangle pointing down, with its value.
    """
    present = [st for st in _INDEX_STYLE if st[0] in result.series
               and not np.all(np.isnan(result.series[st[0]]))]
    fig = new_figure()
    if not present:
        ax = fig.add_subplot()
        ax.text(0.5, 0.5, "no index to plot (no sample assembled, or no actuator)",
                ha="center", va="center", transform=ax.transAxes)
        fig.urdfscrew = Drawing((), "indices against t", ())
        return fig
    name, xs = result.coordinate
    axes = fig.subplots(len(present), 1, sharex=True, squeeze=False)[:, 0]
    failed = [tuple(result.coordinate_at(list(span))) for span in result.failed_intervals()]
    labels = []
    for ax, (key, label, ls, marker, colour) in zip(axes, present, strict=True):
        y = np.maximum(np.ma.filled(np.asarray(result.series[key], dtype=float), np.nan), 1e-16)
        ax.semilogy(xs, y, ls=ls, marker=marker, ms=4, color=colour, label=label)
        # At least two decades, up to above 1: rounding noise on a constant index (1 - 1e-16)
        # must not be magnified into dips.
        finite = y[np.isfinite(y)]
        floor = min(float(finite.min()) / 2, 1e-2) if finite.size else 1e-2
        if finite.size:
            ax.set_ylim(floor, max(float(finite.max()) * 2, 1.5))
        ax.set_ylabel(f"{label}\n" + ("(N, or N·m)" if key == "max_effort" else "(0 = singular)"),
                      fontsize=9)
        ax.grid(True, which="major", color="0.9")
        labels.append(label)
        for lo, hi in failed:
            ax.axvspan(min(lo, hi), max(lo, hi), color="0.85", zorder=0, lw=0)
        for e in result.events:
            ex = float(result.coordinate_at(e.t))
            ax.axvline(ex, color="k", ls=":", lw=1)
            if _EVENT_INDEX.get(e.kind) != key:
                continue
            if e.index >= floor:
                ax.plot([ex], [e.index], marker="*", ms=11, color=colour, mec="k", zorder=5)
            else:  # below the axis: at the floor, marked, with its value
                ax.plot([ex], [floor], marker="v", ms=9, color=colour, mec="k", zorder=5,
                        clip_on=False)
                ax.annotate(f"{e.index:.1e}", (ex, floor), xytext=(4, 3),
                            textcoords="offset points", fontsize=7, va="bottom")
        ax.legend(loc="best", fontsize=9)
    for k, e in enumerate(result.events):
        axes[0].annotate(f"{e.kind} {name}={float(result.coordinate_at(e.t)):.6g}",
                         (float(result.coordinate_at(e.t)), 1.01 + 0.07 * (k % 2)),
                         xycoords=("data", "axes fraction"), fontsize=8, va="bottom",
                         ha="center", annotation_clip=False)
    lo, hi = float(np.min(xs)), float(np.max(xs))
    if hi > lo:
        pad = 0.02 * (hi - lo)
        axes[-1].set_xlim(lo - pad, hi + pad)
        if xs[-1] < xs[0]:  # the path's direction reads left to right
            axes[-1].invert_xaxis()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    extra = []
    if result.events:
        extra += [Line2D([], [], color="k", ls=":", label="located event"),
                  Line2D([], [], color="0.4", marker="v", ls="", label="event index below the"
                         " axis (value written)")]
    if failed:
        extra.append(Patch(color="0.85", label="samples not assembled"))
    if extra:
        axes[-1].legend(handles=[*axes[-1].get_legend_handles_labels()[0], *extra],
                        loc="best", fontsize=9)
        labels += [h.get_label() for h in extra]
    axes[-1].set_xlabel(_coordinate_label(result, name))
    axes[0].set_title(f"{result.model}: singularity indices along the path", pad=28)
    fig.urdfscrew = Drawing((), f"indices against {name}; dotted lines: located events;"
                            " grey: samples not assembled", tuple(labels))
    return fig


def _coordinate_label(result: SweepResult, name: str) -> str:
    """The x label: the path's coordinate with its unit, or ``t``."""
    if name == "t":
        return "t (path parameter)"
    if name in ("roll", "pitch", "yaw"):
        return f"{name} (rad)"
    if name in ("x", "y", "z"):
        return f"{name} (length units)"
    kind = "actuator" if result.path_kind == "actuators" else "joint"
    return f"{name} ({kind} value: rad or length units)"


def save(fig: Figure, path: str) -> None:
    """Save a figure as PNG (deterministic metadata).

    Raises:
        UsageError: if the file cannot be written or the name does not end in .png.
    """
    if not str(path).lower().endswith(".png"):
        raise UsageError(f"{path}: the output must be a .png file")
    try:
        fig.savefig(path, format="png", metadata={"Software": None})
    except OSError as exc:
        raise UsageError(f"{path}: cannot write the figure: {exc.strerror}") from None
