"""The map heatmap: sections, markers by kind, bad sections."""

import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.colors import LogNorm

import urdfscrew as us
from urdfscrew.errors import UsageError
from urdfscrew.figures.map_plot import plot_map, section_index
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
