"""The links' visual geometry in the interactive view (urdfscrew.figures.visual_traces)."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("plotly")

import urdfscrew as us  # noqa: E402
from urdfscrew.figures.interactive import view  # noqa: E402
from urdfscrew.figures.visual_traces import (  # noqa: E402
    FRAME_FACES,
    face_budget,
    mechanism_visuals,
    visual_traces,
)
from urdfscrew.formats.visual_geometry import MAX_FACES  # noqa: E402
from urdfscrew.sweeps.paths import linear_path  # noqa: E402
from urdfscrew.sweeps.sweeping import sweep  # noqa: E402

#: base -- j1 (revolute z) -- a -- j2 (revolute z, 0.3 along a's x) -- b, with a box on b:
#: centre 0.1 along b's x, 0.2 x 0.02 x 0.02.
CHAIN = """<robot name="boxes">
  <link name="base"/><link name="a"/>
  <link name="b"><visual><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.02 0.02"/>
    </geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"""


@pytest.fixture
def chain(tmp_path):
    (tmp_path / "boxes.urdf").write_text(CHAIN)
    return us.load(str(tmp_path / "boxes.urdf"), platform="")


def mesh_traces(fig):
    return [t for t in fig.data if t.type == "mesh3d"]


def box_bounds(x, y, z) -> np.ndarray:
    p = np.column_stack([x, y, z]).astype(float)
    return np.array([p.min(axis=0), p.max(axis=0)])


def test_the_box_is_drawn_where_its_link_is(chain):
    fig = view(chain, us.Configuration(np.array([0.0, np.pi / 2]), 0.0))
    (mesh,) = mesh_traces(fig)
    # b's frame at (0.3, 0, 0), turned π/2 about z: the box's length (b's x, 0 to 0.2) lies
    # along world y from 0 to 0.2, its width 0.02 along x about 0.3
    assert np.allclose(box_bounds(mesh.x, mesh.y, mesh.z),
                       [[0.29, 0.0, -0.01], [0.31, 0.2, 0.01]], atol=2e-3 * chain.length)
    assert len(mesh.i) == 12 and mesh.opacity < 1  # translucent: the screws stay visible
    assert mesh.showlegend and mesh.name == "visual geometry"
    assert fig.urdfscrew.visuals.faces_kept == 12


def test_visuals_can_be_left_out(chain):
    fig = view(chain, us.Configuration(np.array([0.0, 0.0]), 0.0), visuals=False)
    assert mesh_traces(fig) == [] and fig.urdfscrew.visuals is None


def test_a_model_without_visuals_draws_the_skeleton_only():
    fig = view(us.load("3rps"))
    assert mesh_traces(fig) == [] and fig.urdfscrew.visuals is None


def test_a_sweep_moves_the_mesh_in_every_frame(tmp_path):
    (tmp_path / "boxes.urdf").write_text(CHAIN)
    chain = us.load(str(tmp_path / "boxes.urdf"), platform="b")  # sweeps follow a platform
    result = sweep(chain, linear_path("q", [0.0, 0.0], [0.0, np.pi / 2], 4))
    fig = view(chain, result)
    (mesh,) = mesh_traces(fig)
    k = [i for i, t in enumerate(fig.data) if t.type == "mesh3d"][0]
    last = fig.frames[-1]
    (data,) = [d for d, i in zip(last.data, last.traces, strict=True) if i == k]
    # the triangles are sent once; each frame carries the vertices
    assert data.i is None and len(data.x) == len(mesh.x)
    # at the first sample the box lies along x from 0.3 to 0.5; at the last as in the test above
    assert np.allclose(box_bounds(mesh.x, mesh.y, mesh.z),
                       [[0.3, -0.01, -0.01], [0.5, 0.01, 0.01]], atol=2e-3 * chain.length)
    assert np.allclose(box_bounds(data.x, data.y, data.z),
                       [[0.29, 0.0, -0.01], [0.31, 0.2, 0.01]], atol=2e-3 * chain.length)


def test_the_face_budget_shrinks_with_the_frames():
    assert face_budget(1) == MAX_FACES
    assert face_budget(200) * 200 <= FRAME_FACES
    assert face_budget(10**6) >= 800  # a floor: a robot stays recognisable


def test_a_200_sample_ur5_keeps_its_visual_data_within_budget():
    try:
        mech = us.load("ur5")
    except Exception:  # noqa: BLE001
        pytest.skip("example-robot-data's ur5 is not available")
    geom = mechanism_visuals(mech, face_budget(200))
    assert geom.faces_read > 50_000 and geom.faces_kept <= face_budget(200)
    assert geom.warnings == ()  # every mesh found (package://example-robot-data)
    qs = np.linspace([0, -1, 1, 0, 1, 0], [1, -0.5, 1.5, 1, 1.5, 1], 200)
    kept, first, frames = visual_traces(mech, list(qs), geom)
    assert {v.link for v in kept.visuals} >= {"base_link", "shoulder_link", "wrist_3_link"}
    size = len(json.dumps(frames)) + len(json.dumps(first))
    assert size < 10e6  # bytes: of the 20 MB a 200-sample view may take
