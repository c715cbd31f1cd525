"""One colour rule for a map's PNG and HTML: from the smallest to the largest index drawn."""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.figures.map_plot import FLOOR, colour_range, plot_map


@pytest.fixture(scope="module")
def rpr_map():
    from urdfscrew.maps.grids import parse_axis

    mech = us.load("3rpr", {"actuation": "P"})
    res = us.workspace_map(mech, [parse_axis("x=-0.1:0.1:3"), parse_axis("y=-0.1:0.1:3")],
                           over="pose", fixed={"yaw": 0.3})
    return mech, res


def test_the_png_and_the_html_scale_to_the_indices_drawn(rpr_map):
    pytest.importorskip("plotly")
    from urdfscrew.figures.map_view import view_map

    mech, res = rpr_map
    values = np.asarray(res.index_direct, dtype=float)[np.asarray(res.reachable)]
    lo, hi = float(values.min()), float(values.max())  # the rule: the data's own range
    assert hi > lo > FLOOR
    norm = next(c for c in plot_map(res).axes[0].collections if hasattr(c, "norm")).norm
    assert (norm.vmin, norm.vmax) == pytest.approx((lo, hi))
    heat = next(t for t in view_map(mech, res).data if t.type == "heatmap")
    assert (heat.zmin, heat.zmax) == pytest.approx((math.log10(lo), math.log10(hi)))


def test_colour_range_rules():
    assert colour_range(np.array([np.nan, np.nan])) == (FLOOR, 1.0)  # nothing reachable
    assert colour_range(np.array([0.5, 0.5])) == (0.5, 5.0)  # one value: a decade
    assert colour_range(np.array([0.0, 0.2])) == (FLOOR, 0.2)  # a singular cell at the floor
    assert colour_range(np.array([0.1, 0.9]), np.array([True, False])) == (0.1, 1.0)
