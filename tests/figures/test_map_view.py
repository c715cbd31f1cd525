"""The interactive view of a map (figures.map_view): what it draws, for 1 and 2 axes and fields.

The view draws the map it is given: the expected values here are the map's own arrays (or an
array made up in the test), and what is checked is that the view shows each of them where the
PNG (figures.map_plot) shows it: a 1-axis map as a line on a log scale, unreachable cells as
crosses along the bottom, boundary points on the line, clicking a cell drawing its nearest frame.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.figures.map_plot import FLOOR, colour_range, point_value
from urdfscrew.figures.map_view import view_map
from urdfscrew.maps.grids import parse_axis


@pytest.fixture(scope="module")
def rps_line():
    # The 3-RPS with P1 from -0.6 to 0.6 (P2 = P3 = 0): the platform cannot be assembled for
    # the cells far from 0 (a leg too short or too long for the others): some cells are not
    # reachable, and DKS points lie where the line leaves the reachable set.
    mech = us.load("3rps")
    res = us.workspace_map(mech, [parse_axis("P1=-0.6:0.6:9")], over="actuators")
    reach = np.asarray(res.reachable)
    assert reach.any() and not reach.all() and res.boundaries
    return mech, res


def _trace(fig, part):
    return [t for t in fig.data if getattr(t, "meta", None) and t.meta.get("part") == part]


def test_a_one_axis_map_is_a_line_of_its_index_on_a_log_scale(rps_line):
    mech, res = rps_line
    fig = view_map(mech, res)
    assert not [t for t in fig.data if t.type == "heatmap"]
    (line,) = _trace(fig, "cells")
    assert line.type == "scatter" and "lines" in line.mode
    assert fig.layout.yaxis.type == "log"
    reach = np.asarray(res.reachable)
    values = np.asarray(res.index_direct)
    assert np.allclose(line.x, res.axes[0].values)
    for v, r, y in zip(values, reach, line.y, strict=True):
        assert (y is None) == (not r)
        if r:
            assert y == pytest.approx(max(v, FLOOR))
    # the unreachable cells: crosses at the bottom of the axis, below every value drawn
    (gone,) = _trace(fig, "unreachable")
    assert np.allclose(gone.x, res.axes[0].values[~reach])
    low, _ = colour_range(values, reach)
    assert max(gone.y) < low and 10 ** fig.layout.yaxis.range[0] < min(gone.y)
    # every click lands on a frame, and the frames are the reachable cells
    assert set(line.customdata) <= {f.name for f in fig.frames}
    assert len(fig.frames) == int(reach.sum())


def test_a_one_axis_maps_boundary_points_sit_on_the_line_as_in_the_png(rps_line):
    mech, res = rps_line
    fig = view_map(mech, res, index="inverse")
    values = np.asarray(res.index_inverse, dtype=float)
    drawn = {}
    for t in _trace(fig, "boundary"):
        kind = t.name.split()[0]
        drawn[kind] = list(zip(t.x, t.y, strict=True))
    assert sum(len(v) for v in drawn.values()) == len(res.boundaries)
    for p in res.boundaries:
        y = point_value(p.kind, p.index, "inverse", values, res.axes[0], float(p.coordinates[0]))
        assert any(x == pytest.approx(p.coordinates[0]) and yy == pytest.approx(y)
                   for x, yy in drawn[p.kind])


def test_a_field_of_the_grid_is_drawn_in_place_of_an_index():
    # A made-up LTI field on a 3 x 2 pose map of the 3-RPR: the heatmap shows log10 of it,
    # and an infinite value (an effort without bound) is not drawn.
    mech = us.load("3rpr", {"actuation": "P"})
    res = us.workspace_map(mech, [parse_axis("x=-0.1:0.1:3"), parse_axis("y=-0.1:0.1:2")],
                           over="pose", fixed={"yaw": 0.3})
    assert np.asarray(res.reachable).all()
    field = np.array([[0.5, 0.25], [0.125, math.inf], [1.0, 0.01]])  # (x, y)
    fig = view_map(mech, res, index="effort", fields={"effort": field})
    (heat,) = [t for t in fig.data if t.type == "heatmap"]
    z = np.array(heat.z, dtype=float)  # rows: y, columns: x
    assert z.shape == (2, 3)
    assert np.isnan(z[1, 1])
    keep = np.isfinite(field.T)
    assert np.allclose(z[keep], np.log10(field.T[keep]))
    assert heat.zmin == pytest.approx(-2.0) and heat.zmax == pytest.approx(0.0)
    assert "largest actuator effort" in fig.layout.title.text
    with pytest.raises(us.UsageError, match="index must be one of"):
        view_map(mech, res, index="transmission", fields={"effort": field})


def test_cli_map_html_draws_the_lti(tmp_path):
    out = tmp_path / "m.html"
    res = subprocess.run([sys.executable, "-m", "urdfscrew", "map", "3rpr", "--over", "pose",
                          "--axis", "x=-0.1:0.1:3", "--fix", "yaw=0.3", "--index",
                          "transmission", "--html", str(out)],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    assert out.exists() and "LTI" in out.read_text()
