"""Plotly traces of scenes: what the interactive views draw, trace by trace.

:class:`TraceBuilder` turns :mod:`urdfscrew.figures.scene` data into plotly trace dicts in a
fixed trace order (so that animation frames share it), in the seed's convention (twists dashed,
wrenches solid, line vectors with solid heads, couples with hollow heads). Both the view of a
configuration or sweep (:mod:`urdfscrew.figures.interactive`) and the view of a map
(:mod:`urdfscrew.figures.map_view`) build their figures with it. plotly is imported only when a
figure class is asked for (:func:`figure_class`).
"""

from __future__ import annotations

import functools
import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import MissingDependency
from .scene import Scene, SystemSpec

_JOINT_SYMBOLS = {"revolute": "circle", "prismatic": "square", "spherical": "diamond",
                  "universal": "cross", "cylindrical": "circle-open", "planar": "square-open",
                  "helical": "diamond-open"}

@dataclass(frozen=True)
class ViewDrawing:
    """What a view draws.

    Attributes:
        model: the model name.
        systems: the systems, in legend order.
        shown: names of the systems visible at first (the others are legend-only).
        scenes: one per frame (one for a single configuration; one per sample of a sweep,
            None where the sample was not assembled).
        t: the sweep's samples, or None for a single configuration.
        events: ``(kind, t, sample index, text)`` of a sweep's events.
        legend: the drawing convention in words.
        visuals: the links' visual geometry drawn
            (:class:`~urdfscrew.formats.visual_geometry.VisualGeometry`), or None (the skeleton
            only).
    """

    model: str
    systems: tuple[SystemSpec, ...]
    shown: tuple[str, ...]
    scenes: tuple[Scene | None, ...]
    t: tuple[float, ...] | None
    events: tuple[tuple[str, float, int, str], ...]
    legend: str
    visuals: object | None = None


def plotly_objects():
    """``plotly.graph_objects``, or a MissingDependency naming the extra to install."""
    try:
        import plotly.graph_objects as go
    except ImportError as exc:
        raise MissingDependency("plotly", "the view") from exc
    return go


@functools.cache
def figure_class() -> type:
    """The plotly Figure subclass the views return (``ViewFigure``; plotly imported here)."""
    go = plotly_objects()

    class ViewFigure(go.Figure):
        """A plotly Figure with the drawn data in ``urdfscrew`` (a :class:`ViewDrawing`)."""

        urdfscrew: ViewDrawing | None = None

    return ViewFigure


def _r(x: float, digits: int) -> float:
    return round(float(x), digits)


class TraceBuilder:
    """Turns scenes into trace dicts with a fixed trace order (frames share it)."""

    def __init__(self, specs: Sequence[SystemSpec], joint_types: Sequence[str], length: float,
                 shown: Sequence[str], scene_ref: str = "scene", pitched: Sequence[str] = ()):
        self.specs = list(specs)
        self.pitched = set(pitched)  # systems with a screw of finite pitch in some frame
        self.types = sorted(set(joint_types))
        self.L = length
        self.shown = set(shown)
        self.scene_ref = scene_ref
        self.digits = max(0, 3 - math.floor(math.log10(length)))

    def _xyz(self, points) -> dict:
        xs, ys, zs = [], [], []
        for p in points:
            if p is None:
                xs.append(None)
                ys.append(None)
                zs.append(None)
            else:
                xs.append(_r(p[0], self.digits))
                ys.append(_r(p[1], self.digits))
                zs.append(_r(p[2], self.digits))
        return {"x": xs, "y": ys, "z": zs}

    def _heads(self, screws) -> tuple[dict, dict]:
        """The arrowheads: solid cones for lines and screws, hollow ones for couples.

        A solid head is a cone trace (tip at the end); a hollow head is two crossed triangle
        outlines, so it reads as hollow from any side.
        """
        tips, dirs, wire = [], [], []
        hl, rad = 0.12 * self.L, 0.045 * self.L
        for s in screws:
            a, b = np.array(s.start), np.array(s.end)
            n = float(np.linalg.norm(b - a))
            if n == 0:
                continue
            d = (b - a) / n
            if s.kind != "couple":
                tips.append(b)
                dirs.append(d * hl)
                continue
            u = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
            u /= np.linalg.norm(u)
            w = np.cross(d, u)
            foot = b - hl * d
            for e in (u, w):
                wire += [foot + rad * e, b, foot - rad * e, foot + rad * e, None]
        cone = self._xyz(tips)
        uvw = self._xyz(dirs)
        cone.update(u=uvw["x"], v=uvw["y"], w=uvw["z"])
        return cone, self._xyz(wire)

    def traces(self, sc: Scene | None) -> list[dict]:
        """Every trace of one frame (data only, no style)."""
        out: list[dict] = []
        joints = () if sc is None else sc.joints
        links = [] if sc is None else [p for seg in sc.links for p in (*seg, None)]
        out.append({"type": "scatter3d", **self._xyz(links)})
        out.append({"type": "scatter3d", **self._xyz([] if sc is None else sc.base)})
        out.append({"type": "scatter3d", **self._xyz([] if sc is None else sc.platform)})
        for t in self.types:
            js = [j for j in joints if j.type == t]
            out.append({"type": "scatter3d", **self._xyz([j.point for j in js]),
                        "hovertext": [f"{j.name} ({j.type})" for j in js]})
        for spec in self.specs:
            screws = [] if sc is None else [s for s in sc.screws if s.system == spec.name]
            segs = [p for s in screws for p in (s.start, s.end, None)]
            out.append({"type": "scatter3d", **self._xyz(segs)})
            mesh, wire = self._heads(screws)
            out.append({"type": "cone", **mesh})
            out.append({"type": "scatter3d", **wire})
            mids = [tuple((np.array(s.start) + np.array(s.end)) / 2) for s in screws]
            words = [(f"<b>{s.label}</b>: " if s.label else "") + f"{hover_lines(s.text)}<br>"
                     f"{s.plucker_text}" for s in screws]
            out.append({"type": "scatter3d", **self._xyz(mids), "hovertext": words,
                        "text": [f"h={_fmt(s.pitch)}" if s.kind == "screw" else ""
                                 for s in screws],
                        "customdata": [s.kind for s in screws]})
        return out

    def styles(self) -> list[dict]:
        """The style of each trace, in the order of :meth:`traces`."""
        sr = self.scene_ref
        base = {"scene": sr, "hoverinfo": "skip"}
        out = [dict(base, mode="lines", name="links", legendgroup="links",
                    line={"color": "#555555", "width": 4}, meta={"system": "links",
                                                                "part": "links"}),
               dict(base, mode="lines", name="base", legendgroup="base",
                    line={"color": "#000000", "width": 6}, meta={"system": "base",
                                                                "part": "outline"}),
               dict(base, mode="lines", name="platform", legendgroup="platform",
                    line={"color": "#444444", "width": 6}, meta={"system": "platform",
                                                                "part": "outline"})]
        for t in self.types:
            out.append({"scene": sr, "mode": "markers", "name": f"{t} joints",
                        "legendgroup": f"{t} joints",
                        "hovertemplate": "%{hovertext}<extra></extra>",
                        "marker": {"symbol": _JOINT_SYMBOLS.get(t, "x"), "size": 5,
                                   "color": "#333333"},
                        "meta": {"system": f"{t} joints", "part": "joints"}})
        for spec in self.specs:
            vis = True if spec.name in self.shown else "legendonly"
            group = {"scene": sr, "legendgroup": spec.name, "visible": vis}
            width = 3 if spec.key == "joint-twists" else 5
            out.append(dict(group, mode="lines", name=spec.name, showlegend=True,
                            hoverinfo="skip",
                            line={"color": spec.colour, "width": width,
                                  "dash": "dash" if spec.role == "twist" else "solid"},
                            meta={"system": spec.name, "part": "lines", "role": spec.role}))
            out.append(dict(group, name=spec.name, showlegend=False, hoverinfo="skip",
                            anchor="tip", sizemode="raw", sizeref=1.0, showscale=False,
                            colorscale=[[0, spec.colour], [1, spec.colour]],
                            lighting={"ambient": 0.9, "diffuse": 0.4},
                            meta={"system": spec.name, "part": "solid heads"}))
            out.append(dict(group, mode="lines", name=spec.name, showlegend=False,
                            hoverinfo="skip", line={"color": spec.colour, "width": 3},
                            meta={"system": spec.name, "part": "hollow heads"}))
            # Text (the pitch labels) only where needed: WebGL text is slow to set up.
            mode = "markers+text" if spec.name in self.pitched else "markers"
            out.append(dict(group, mode=mode, name=spec.name, showlegend=False,
                            hovertemplate="%{hovertext}<extra>%{fullData.name}</extra>",
                            marker={"color": spec.colour, "size": 3},
                            textfont={"color": spec.colour, "size": 12},
                            textposition="top center",
                            meta={"system": spec.name, "part": "screws", "role": spec.role}))
        return out


def _fmt(x: float | None) -> str:
    from ..screws.wording import fmt_num

    return "inf" if x is None else fmt_num(x)


def _bounds(scenes: Sequence[Scene | None], length: float) -> tuple[np.ndarray, float]:
    """Centre and half-width of a cube holding the joints and the screws near them.

    A screw drawn farther than ``length`` from the joints' box (an axis far away, near a
    singularity) is left outside, so the mechanism is not shrunk to a dot.
    """
    joints = [j.point for sc in scenes if sc is not None for j in sc.joints]
    arr = np.array(joints) if joints else np.zeros((1, 3))
    jlo, jhi = arr.min(axis=0) - length, arr.max(axis=0) + length
    pts = joints + [p for sc in scenes if sc is not None for s in sc.screws
                    for p in (s.start, s.end)
                    if np.all(np.asarray(p) >= jlo) and np.all(np.asarray(p) <= jhi)]
    arr = np.array(pts) if pts else np.zeros((1, 3))
    lo, hi = arr.min(axis=0), arr.max(axis=0)
    return (lo + hi) / 2, max(float((hi - lo).max()) / 2 * 1.05, 1e-9)


def scene_layout(scenes: Sequence[Scene | None], domain: dict, length: float) -> dict:
    """A plotly 3D scene layout: a cube holding ``scenes`` (:func:`_bounds`) in ``domain``."""
    mid, half = _bounds(scenes, length)
    axes = {}
    for k, name in enumerate("xyz"):
        axes[f"{name}axis"] = {"range": [mid[k] - half, mid[k] + half], "title": name}
    return dict(axes, aspectmode="cube", domain=domain,
                camera={"eye": {"x": 1.6, "y": -1.6, "z": 1.05}})


def hover_lines(text: str, width: int = 90) -> str:
    """Break hover text at spaces (never inside a word) every ``width`` characters."""
    return "<br>".join(textwrap.wrap(text, width, break_long_words=False,
                                     break_on_hyphens=False))
