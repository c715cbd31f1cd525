"""Figures: pictures (matplotlib, PNG) and interactive views (plotly, HTML) of results.

Modules: ``scene`` (what a view shows, as plain data), ``pictures`` (:func:`draw`, sweep plots),
``map_plot`` (a map's heatmap), ``plotly_traces`` (scenes as plotly traces), ``interactive``
(:func:`view`, :func:`write_html`), ``map_view`` (a map's interactive view). matplotlib is used
through its object API only (no backend switched, no figure left with pyplot); plotly is
imported on first use.
"""

from .interactive import to_html, view, write_html
from .map_plot import plot_map
from .pictures import draw, plot_sweep, save

__all__ = ["draw", "plot_map", "plot_sweep", "save", "to_html", "view", "write_html"]
