"""The interactive view: a plotly figure of the mechanism and its screws, and offline HTML.

``view(mech, state)`` draws one configuration; ``view(mech, sweep_result)`` draws every sample
of a sweep as an animation frame (a slider and a play button), with the singularity indices
beside it, the current ``t`` marked, and the events listed (clicking one jumps to the sample
nearest it). What is drawn is :mod:`urdfscrew.figures.scene`'s data, in the seed's convention:
twists dashed, wrenches solid, line vectors with solid (filled cone) heads, couples with hollow
(wire cone) heads, screws of finite pitch labelled ``h=…``. Each system is one legend entry
(click to show or hide it); hovering the dot at a screw's middle shows its words and Plücker
coordinates.

The figure is a :class:`ViewFigure` (a ``plotly.graph_objects.Figure``) whose ``urdfscrew``
attribute holds the drawn data (:class:`ViewDrawing`), so the drawing is checkable without a
browser. Every trace carries ``meta = {"system": ..., "part": ...}``; the screws' midpoint
trace (part ``"screws"``) has one point per screw with its kind in ``customdata``.

:func:`write_html` writes one self-contained file: plotly.js is embedded, nothing is fetched
when the page is opened. plotly is the optional extra ``view`` (``pip install 'urdfscrew[view]'``).
"""

from __future__ import annotations

import html
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..errors import UsageError
from .plotly_traces import (
    TraceBuilder,
    ViewDrawing,
    figure_class,
    hover_lines,
    plotly_objects,
    scene_layout,
)
from .scene import LEGEND, check_show, scene, systems
from .visual_traces import face_budget, mechanism_visuals, visual_traces

if TYPE_CHECKING:
    from ..mechanism.mechanism import Configuration, Mechanism
    from ..sweeps.sweeping import SweepResult

_INDEX_STYLE = (("index_inverse", "inverse (IKS)", "solid", "circle", "#1f77b4"),
                ("index_direct", "direct (DKS)", "dash", "square", "#d62728"),
                ("index_constraint", "constraint (CS)", "dot", "diamond", "#2ca02c"),
                ("lti", "LTI (transmission)", "dashdot", "triangle-up", "#9467bd"),
                ("max_effort", "largest effort (load)", "solid", "triangle-down", "#8c564b"))
DIV_ID = "urdfscrew-view"


def _analyses(mech, states, actuators, tol, generic_order=None):
    from ..analysis.mechanism_analysis import analyse

    out = []
    for st in states:
        if st is None:
            out.append(None)
            continue
        out.append(analyse(mech, st, actuators, tol=tol, finite=False,
                           singularities=bool(actuators),
                           generic_constraint_order=generic_order))
    return out


def view(mech: Mechanism, state_or_sweep: Configuration | SweepResult | None = None,
         actuators: Sequence[str] | None = None, show: Sequence[str] | str | None = None,
         tol: float | None = None, html_path: str | None = None,
         visuals: bool | None = None):
    """The interactive view of ``mech``; returns a :class:`ViewFigure` (a plotly Figure).

    Args:
        mech: the mechanism (with a platform).
        state_or_sweep: a configuration (default: assembled from the drawn pose), or a
            :class:`~urdfscrew.sweeps.sweeping.SweepResult` of ``mech`` (one frame per sample; its
            actuators and tolerance are used).
        actuators: actuated joints for a configuration (default: the model's).
        show: systems visible at first: keys of :data:`~urdfscrew.figures.scene.SHOW_KEYS` or
            "all" (default :data:`~urdfscrew.figures.scene.DEFAULT_SHOW`); the rest stay in the
            legend, hidden.
        tol: rank tolerance of the analysis.
        html_path: also write the self-contained HTML there (:func:`write_html`).
        visuals: draw the links' visual geometry (:mod:`urdfscrew.figures.visual_traces`):
            None draws it when the model file has any, False never (the skeleton only).

    Raises:
        UsageError: plotly missing, an unknown ``show`` key, or a sweep of another model.
        ModelError: the model file's visual elements cannot be read.
    """
    from ..mechanism.mechanism import Configuration
    from ..sweeps.sweeping import SweepResult

    keys = check_show(show)
    if show is None and mech.graph.platform is None:
        keys = (*keys, "joint-twists")  # a linkage has nothing else to show
    fig_cls = figure_class()
    if isinstance(state_or_sweep, SweepResult):
        sw = state_or_sweep
        if sw.model != mech.name:
            raise UsageError(f"the sweep is of {sw.model!r}, not of {mech.name!r}")
        acts = tuple(sw.actuators)
        states = [None if np.isnan(q[0]) else Configuration(q, 0.0) for q in sw.q]
        results = _analyses(mech, states, acts, sw.tol or tol, sw.generic_constraint_order)
    else:
        st = mech.assemble() if state_or_sweep is None else state_or_sweep
        acts = mech.resolve_actuators(actuators)
        states = [st]
        results = _analyses(mech, states, acts, tol)
        sw = None
    specs = systems(mech, acts)
    from .scene import joint_types

    scenes = tuple(None if a is None else scene(mech, s, a, specs)
                   for s, a in zip(states, results, strict=True))
    shown = tuple(s.name for s in specs if s.key in keys)
    events = ()
    if sw is not None:
        events = tuple((e.kind, float(e.t), int(np.argmin(np.abs(sw.t - e.t))), e.text)
                       for e in sw.events)
    pitched = {s.system for sc in scenes if sc is not None for s in sc.screws
               if s.kind == "screw"}
    b = TraceBuilder(specs, joint_types(mech), mech.length, shown, pitched=sorted(pitched))
    styles = b.styles()
    first = next((sc for sc in scenes if sc is not None), None)
    data = [dict(st, **tr) for st, tr in zip(styles, b.traces(scenes[0]), strict=True)]
    geom, vis_frames = None, None
    if visuals is not False:
        geom, trace, vis_frames = visual_traces(
            mech, [None if s is None else s.q for s in states],
            mechanism_visuals(mech, face_budget(len(states))))
        if geom.visuals:
            data.append(trace)
        else:
            vis_frames = None
            if not geom.unread:
                geom = None
    title = f"{mech.name}: {first.summary if first else 'no sample assembled'}"
    layout: dict = {"title": {"text": f"{title}<br><sub>{LEGEND}</sub>", "x": 0.01},
                    "autosize": True, "margin": {"l": 10, "r": 10, "t": 70, "b": 10},
                    "legend": {"groupclick": "togglegroup", "itemsizing": "constant",
                               "font": {"size": 11}},
                    "hoverlabel": {"align": "left"}, "uirevision": "keep"}
    if sw is None:
        layout["scene"] = scene_layout(scenes, {"x": [0, 1], "y": [0, 1]}, mech.length)
        fig = fig_cls(data=data, layout=layout)
    else:
        layout["scene"] = scene_layout(scenes, {"x": [0, 0.52], "y": [0, 1]}, mech.length)
        layout["margin"]["b"] = 90
        fig = fig_cls(data=data, layout=layout)
        _add_sweep(fig, b, sw, scenes, events,
                   None if vis_frames is None else (len(data) - 1, vis_frames))
    fig.urdfscrew = ViewDrawing(mech.name, specs, shown, scenes,
                                None if sw is None else tuple(float(x) for x in sw.t), events,
                                LEGEND, geom)
    if html_path is not None:
        write_html(fig, html_path)
    return fig


def _add_sweep(fig, b: TraceBuilder, sw: SweepResult, scenes, events,
               extra: tuple[int, list[dict]] | None = None) -> None:
    """Index plot, current-t marker, events, frames, slider and play button.

    ``extra``: a trace's index and its data in every frame (the visual geometry).
    """
    present = [st for st in _INDEX_STYLE if st[0] in sw.series
               and not np.all(np.isnan(sw.series[st[0]]))]
    kind_of = {"index_inverse": "IKS", "index_direct": "DKS", "index_constraint": "CS"}
    # Against the path's own coordinate (the crank angle of a one-actuator path), else t.
    coord, xs = sw.coordinate
    failed = [[float(x) for x in sw.coordinate_at(list(span))] for span in sw.failed_intervals()]
    # One panel per index (stacked, sharing t), so no curve hides another.
    top, bottom, gap = 1.0, 0.36, 0.04
    n_p = max(len(present), 1)
    h = (top - bottom - gap * (n_p - 1)) / n_p
    axes_layout: dict = {}
    markers: list[tuple[int, list[float]]] = []
    for p, (key, label, dash, symbol, colour) in enumerate(present):
        ax = "" if p == n_p - 1 else str(p + 2)  # the bottom panel owns "x"/"y"
        xa, ya = f"x{ax}", f"y{ax}"
        y = sw.series[key]
        yv = [None if math.isnan(v) else max(float(v), 1e-16) for v in y]
        vals = [v for v in yv if v is not None]
        ylo, yhi = min(min(vals) / 3, 1e-2), max(max(vals) * 3, 1.5)
        fig.add_scatter(x=xs.tolist(), y=yv, mode="lines+markers", name=label,
                        line={"dash": dash, "color": colour, "width": 2},
                        marker={"symbol": symbol, "size": 5, "color": colour},
                        xaxis=xa, yaxis=ya, legendgroup="indices",
                        meta={"system": label, "part": "index"})
        mine = [(e, ev) for e, ev in zip(events, sw.events, strict=True)
                if kind_of.get(key) == e[0] or (p == 0 and e[0] not in
                                                {kind_of.get(st[0]) for st in present})]
        if mine:
            fig.add_scatter(x=[float(sw.coordinate_at(e[1])) for e, _ in mine],
                            y=[max(float(ev.index), ylo * 1.5) for _, ev in mine],
                            mode="markers", name="events (click: go to sample)",
                            showlegend=p == 0, legendgroup="events",
                            marker={"symbol": "x", "size": 11, "color": "#000000"},
                            hovertext=[f"<b>{k} at t = {t:.6g}</b> (sample {i}), index"
                                       f" {ev.index:.2g}<br>{hover_lines(txt)}"
                                       for (k, t, i, txt), ev in mine],
                            customdata=[e[2] for e, _ in mine],
                            hovertemplate="%{hovertext}<extra></extra>", xaxis=xa, yaxis=ya,
                            meta={"system": "events", "part": "events"})
        t0 = float(xs[0])
        markers.append((len(fig.data), [ylo, yhi]))
        fig.add_scatter(x=[t0, t0], y=[ylo, yhi], mode="lines", name="current t",
                        showlegend=p == 0, legendgroup="current t",
                        line={"color": "#000000", "width": 1.5, "dash": "dot"},
                        hoverinfo="skip", xaxis=xa, yaxis=ya,
                        meta={"system": "current t", "part": "marker"})
        y0 = top - (p + 1) * h - p * gap
        axes_layout[f"xaxis{ax}"] = {"domain": [0.58, 0.83], "anchor": ya,
                                     **({"title": coord} if ax == "" else
                                        {"matches": "x", "showticklabels": False})}
        axes_layout[f"yaxis{ax}"] = {"domain": [y0, y0 + h], "anchor": xa, "type": "log",
                                     "title": {"text": f"{label}", "font": {"size": 11}},
                                     "range": [math.log10(ylo), math.log10(yhi)]}
    fig.update_layout(**axes_layout,
                      legend={"x": 0.85, "y": 1.0, "yanchor": "top", "orientation": "v"},
                      # the samples not assembled, shaded in every panel
                      shapes=[{"type": "rect", "xref": "x", "yref": "paper", "x0": lo,
                               "x1": hi, "y0": bottom, "y1": top, "fillcolor": "#d9d9d9",
                               "opacity": 0.6, "line": {"width": 0}, "layer": "below"}
                              for lo, hi in failed])
    per_frame = [b.traces(sc) for sc in scenes]
    varying = [i for i in range(len(per_frame[0]))
               if any(ts[i] != per_frame[0][i] for ts in per_frame)]
    frames, steps = [], []
    for k, sc in enumerate(scenes):
        name = str(k)
        tk, xk = float(sw.t[k]), float(xs[k])
        note = sc.summary if sc is not None else "not assembled"
        data = [per_frame[k][i] for i in varying] + [{"type": "scatter", "x": [xk, xk],
                                                          "y": yr} for _, yr in markers]
        more = [] if extra is None else [extra[0]]
        if extra is not None:
            data.append(extra[1][k])
        frames.append({"name": name, "data": data,
                       "traces": [*varying, *(i for i, _ in markers), *more],
                       "layout": {"title": {"text": f"{sw.model}: t = {tk:.6g} (sample {k}):"
                                            f" {note}<br><sub>{LEGEND}</sub>"}}})
        steps.append({"method": "animate", "label": f"{tk:.4g}",
                      "args": [[name], {"mode": "immediate", "frame": {"duration": 0,
                                                                       "redraw": True},
                                        "transition": {"duration": 0}}]})
    fig.frames = frames
    fig.update_layout(
        sliders=[{"active": 0, "steps": steps, "x": 0.07, "len": 0.45, "y": 0,
                  "yanchor": "top", "pad": {"t": 10, "b": 0}, "ticklen": 0,
                  "font": {"color": "rgba(0,0,0,0)", "size": 1},
                  "currentvalue": {"prefix": "t = ", "font": {"size": 13, "color": "#222222"}}}],
        updatemenus=[{"type": "buttons", "direction": "left", "x": 0.0, "y": 0,
                      "xanchor": "left", "yanchor": "top", "showactive": False,
                      "pad": {"t": 20},
                      "buttons": [
                          {"label": "▶", "method": "animate",
                           "args": [None, {"frame": {"duration": 60, "redraw": True},
                                           "fromcurrent": True, "transition": {"duration": 0},
                                           "mode": "immediate"}]},
                          {"label": "❚❚", "method": "animate",
                           "args": [[None], {"frame": {"duration": 0, "redraw": False},
                                             "mode": "immediate", "transition": {"duration": 0}}]},
                      ]}])


_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:8px}} #events button{{display:block;text-align:left;
margin:2px 0;font-size:13px;cursor:pointer;background:#f4f4f4;border:1px solid #ccc;
padding:3px 6px;width:100%}} p.note{{color:#444;font-size:13px;margin:4px 0}}</style>
</head><body>
<div id="{div}" style="width:100%;height:calc(100vh - 16px);min-height:540px"></div>
<p class="note">{legend}. Click a legend entry to show or hide a system; hover the dot in a
screw's middle for its words and Plücker coordinates (ray coordinates, direction first).</p>
{events}
<script type="application/json" id="urdfscrew-figure">{fig}</script>
<script>{plotly}</script>
<script>
(function() {{
  window.urdfscrewTimes = {{script: performance.now()}};
  var fig = JSON.parse(document.getElementById("urdfscrew-figure").textContent);
  window.urdfscrewTimes.parsed = performance.now();
  var gd = document.getElementById("{div}");
  var added = {{}};  // the names of the frames Plotly.addFrames has taken (none before)
  function jump(k) {{
    if (!added[String(k)]) return;
    Plotly.animate(gd, [String(k)], {{mode: "immediate", frame: {{duration: 0, redraw: true}},
                                     transition: {{duration: 0}}}});
    if (gd.layout.sliders && gd.layout.sliders.length)
      Plotly.relayout(gd, {{"sliders[0].active": k}});
  }}
  window.urdfscrewJump = jump;
  Plotly.newPlot(gd, fig.data, fig.layout, {{responsive: true, displaylogo: false}})
    .then(function() {{ window.urdfscrewTimes.plotted = performance.now();
                        return fig.frames ? Plotly.addFrames(gd, fig.frames) : null; }})
    .then(function() {{
      (fig.frames || []).forEach(function(f) {{ added[String(f.name)] = true; }});
      window.urdfscrewFrames = Object.keys(added).length;
      gd.on("plotly_click", function(ev) {{
        var p = ev.points && ev.points[0];
        if (!p || !p.data.meta) return;
        if (p.data.meta.part === "events") jump(p.customdata);
        else if (p.data.meta.part === "index") jump(p.pointIndex);
        else if (p.data.meta.part === "cells") jump(p.customdata);
      }});
      document.querySelectorAll("#events button").forEach(function(b) {{
        b.addEventListener("click", function() {{ jump(Number(b.dataset.sample)); }});
      }});
      window.urdfscrewReadyMs = performance.now();
      window.urdfscrewReady = true;
    }});
}})();
</script>
</body></html>
"""


def to_html(fig) -> str:
    """The self-contained HTML page of a view (plotly.js embedded; no network at view time)."""
    plotly_objects()
    from plotly.offline import get_plotlyjs

    d = getattr(fig, "urdfscrew", None)
    events = ""
    if d is not None and d.events:
        items = "\n".join(
            f'<button data-sample="{i}">{html.escape(k)} at t = {t:.6g} (sample {i}):'
            f" {html.escape(txt)}</button>" for k, t, i, txt in d.events)
        events = f'<div id="events"><b>Events</b> (click to go to the sample)\n{items}</div>'
    fig_json = fig.to_json(validate=False, pretty=False, remove_uids=True)
    fig_json = fig_json.replace("</", "<\\/")
    title = html.escape(d.model if d is not None else "urdfscrew view")
    return _PAGE.format(title=title, div=DIV_ID, legend=html.escape(LEGEND), events=events,
                        plotly=get_plotlyjs(), fig=fig_json)


def write_html(fig, path: str) -> None:
    """Write :func:`to_html` of ``fig`` to ``path`` (UTF-8).

    Raises:
        UsageError: the name does not end in .html, or the file cannot be written.
    """
    if not str(path).lower().endswith((".html", ".htm")):
        raise UsageError(f"{path}: the output must be an .html file")
    text = to_html(fig)
    try:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        raise UsageError(f"{path}: cannot write the view: {exc.strerror}") from None

