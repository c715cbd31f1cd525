"""The map heatmap: sections, markers by kind, bad sections."""

import dataclasses

import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.colors import LogNorm
from matplotlib.lines import Line2D

import urdfscrew as us
from slider_crank import SLIDER_CRANK, TH0
from urdfscrew.errors import UsageError
from urdfscrew.figures.map_plot import FLOOR, plot_map, section_index
from urdfscrew.figures.pictures import save as save_figure
from urdfscrew.maps.grids import Axis


@pytest.fixture(scope="module")
def rps_map():
    return us.workspace_map(us.load("3rps"), ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"],
                            over="actuators")


def test_heatmap_draws_the_boundary_points(rps_map, tmp_path):
    fig = plot_map(rps_map)
    assert "6 boundary points drawn" in fig.urdfscrew.legend
    ax = fig.axes[0]
    assert ax.get_xlabel() == "P1" and ax.get_ylabel() == "P2"
    meshes = [c for c in ax.collections if isinstance(c, QuadMesh)]  # the heatmap
    assert len(meshes) == 1
    mesh = meshes[0]
    data = mesh.get_array()
    assert np.ma.count_masked(data) == int((~rps_map.reachable).sum())  # grey cells
    assert isinstance(mesh.norm, LogNorm)
    save_figure(fig, str(tmp_path / "m.png"))
    assert (tmp_path / "m.png").stat().st_size > 1000


def test_sections():
    axes = (Axis("x", 0, 1, 3), Axis("y", 0, 1, 4), Axis("z", 0, 1, 5))
    idx, free = section_index(axes, {"y": 0.7})
    assert idx == (slice(None), 2, slice(None)) and free == (0, 2)
    with pytest.raises(UsageError, match="all but two"):
        section_index(axes, {})
    with pytest.raises(UsageError, match="not an axis"):
        section_index(axes, {"w": 0})
    with pytest.raises(UsageError, match="index must be one of"):
        plot_map(None, "bogus")


@pytest.fixture(scope="module")
def crank_map(tmp_path_factory):
    path = tmp_path_factory.mktemp("crank") / "slidercrank.urdf"
    path.write_text(SLIDER_CRANK)
    # the crank from -1.25 to -0.3: its dead point (IKS) at RA = -TH0 = -0.7 in between
    return us.workspace_map(us.load(str(path)), ["RA=-1.25:-0.3:10"], over="actuators")


@pytest.mark.parametrize("index", ["inverse", "direct"])
def test_a_one_axis_map_is_a_line_of_its_index(crank_map, index):
    fig = plot_map(crank_map, index)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "RA" and ax.get_yscale() == "log"
    lines = [ln for ln in ax.get_lines() if isinstance(ln, Line2D) and len(ln.get_xdata()) > 1]
    assert len(lines) == 1  # the index curve
    x, y = (np.asarray(v, dtype=float) for v in lines[0].get_data())
    assert np.array_equal(x, crank_map.axes[0].values)
    expected = np.maximum(getattr(crank_map, f"index_{index}"), FLOOR)
    assert np.allclose(y, expected, rtol=0, atol=0)
    assert not [c for c in ax.collections if isinstance(c, QuadMesh)]  # no heatmap row
    # the IKS point is drawn at its axis value: RA = -TH0 (closed form)
    iks = [p for p in crank_map.boundaries if p.kind == "IKS"]
    assert len(iks) == 1
    offsets = np.vstack([c.get_offsets() for c in ax.collections if len(c.get_offsets())])
    assert offsets.shape[0] == 1 and offsets[0, 0] == pytest.approx(-TH0, abs=1e-6)
    if index == "inverse":  # on the line of its own index: at about 0 (the floor)
        assert offsets[0, 1] == pytest.approx(FLOOR, rel=1e-6)
    assert "1 boundary points drawn" in fig.urdfscrew.legend


def test_a_one_axis_map_draws_its_unreachable_cells(crank_map):
    reach = crank_map.reachable.copy()
    reach[:3] = False
    masked = dataclasses.replace(crank_map, reachable=reach)
    fig = plot_map(masked, "direct")
    curves = [ln for ln in fig.axes[0].get_lines() if isinstance(ln, Line2D)]
    y = np.asarray(curves[0].get_ydata(), dtype=float)
    assert np.isnan(y[:3]).all() and np.isfinite(y[3:]).all()  # gaps where not reachable
    assert np.array_equal(np.asarray(curves[1].get_xdata()), crank_map.axes[0].values[:3])


def test_the_only_axis_of_a_map_cannot_be_sliced():
    with pytest.raises(UsageError, match="one axis"):
        section_index((Axis("x", 0, 1, 3),), {"x": 0.5})
