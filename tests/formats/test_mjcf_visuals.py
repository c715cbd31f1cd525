"""An MJCF file's geoms as visual geometry (urdfscrew.formats.mjcf_visuals)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("mujoco")

from urdfscrew.errors import ModelError  # noqa: E402
from urdfscrew.formats.mjcf_visuals import mjcf_visuals  # noqa: E402

TETRA_OBJ = ("v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\n"
             "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")


def arm(mesh: str = "wedge.obj") -> str:
    """Two hinged bodies; geoms of each kind, one in collision group 3, a plane on the floor."""
    return f"""<mujoco model="geoms"><compiler angle="radian"/>
  <asset><mesh name="wedge" file="{mesh}"/>
         <material name="blue" rgba="0 0 1 1"/></asset>
  <worldbody>
    <geom type="plane" size="1 1 0.1"/>
    <body name="upper" pos="0 0 0.5">
      <joint name="j1" type="hinge" axis="0 0 1"/>
      <geom type="box" pos="0.15 0 0" size="0.15 0.02 0.03" rgba="1 0 0 1"/>
      <geom type="sphere" size="0.2" group="3"/>
      <geom type="sphere" size="0.05" rgba="1 1 1 0"/>
      <body name="lower" pos="0.3 0 0">
        <joint name="j2" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" material="blue"/>
        <geom type="mesh" mesh="wedge" pos="0.1 0 0"/>
      </body>
    </body>
  </worldbody></mujoco>"""


def bounds(v) -> np.ndarray:
    return np.array([v.vertices.min(axis=0), v.vertices.max(axis=0)])


def test_geoms_in_their_bodys_frame(tmp_path):
    (tmp_path / "wedge.obj").write_text(TETRA_OBJ)
    (tmp_path / "arm.xml").write_text(arm())
    g = mjcf_visuals(tmp_path / "arm.xml")
    # the plane, the group-3 sphere and the transparent sphere are not drawn
    assert [(v.link, v.what) for v in g.visuals] == [
        ("upper", "box"), ("lower", "capsule"), ("lower", "mesh wedge")]
    box, cap, wedge = g.visuals
    # box centre (0.15, 0, 0) in the body frame, half sizes (0.15, 0.02, 0.03)
    assert np.allclose(bounds(box), [[0.0, -0.02, -0.03], [0.3, 0.02, 0.03]])
    assert box.rgba == (1.0, 0.0, 0.0, 1.0)
    # capsule from (0,0,0) to (0,0,-0.2), radius 0.01: z from -0.21 to 0.01, |x|, |y| ≤ 0.01
    assert np.allclose(bounds(cap), [[-0.01, -0.01, -0.21], [0.01, 0.01, 0.01]], atol=1e-9)
    assert cap.rgba == (0.0, 0.0, 1.0, 1.0)  # its material's colour
    # MuJoCo moves a mesh to its own frame and the geom's pose with it: the corners land where
    # the file put them, the wedge's corners moved by the geom's pos (0.1, 0, 0)
    expected = np.array([[0.1, 0, 0], [0.15, 0, 0], [0.1, 0.05, 0], [0.1, 0, 0.05]])
    got = wedge.vertices
    assert len(got) == 4
    # (MuJoCo keeps mesh vertices in float32: 1e-7 of 0.15 m is its rounding, not ours)
    assert all(np.min(np.linalg.norm(got - e, axis=1)) < 1e-7 for e in expected)
    assert g.unread == ()


def test_a_missing_mesh_file_is_said_and_the_other_geoms_drawn(tmp_path):
    (tmp_path / "arm.xml").write_text(arm("not_here.obj"))
    g = mjcf_visuals(tmp_path / "arm.xml")
    assert [v.what for v in g.visuals] == ["box", "capsule"]
    assert len(g.unread) == 1 and "not_here.obj" in g.unread[0]
    assert len(g.warnings) == 1


def test_a_file_mujoco_cannot_compile_is_one_model_error(tmp_path):
    (tmp_path / "bad.xml").write_text("<mujoco><worldbody><body><geom type='nope'/></body>"
                                      "</worldbody></mujoco>")
    with pytest.raises(ModelError) as err:
        mjcf_visuals(tmp_path / "bad.xml")
    assert "\n" not in str(err.value)
