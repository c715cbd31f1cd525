"""The links' visual geometry read from URDF (urdfscrew.formats.visual_geometry)."""

from __future__ import annotations

import numpy as np
import pytest

from urdfscrew.errors import ModelError
from urdfscrew.formats.visual_geometry import (
    DEFAULT_RGBA,
    example_robot_data_share,
    mesh_path,
    package_folder,
    urdf_visuals,
)

#: A regular tetrahedron's corner and three unit edges from it (an OBJ of 4 triangles).
TETRA_OBJ = ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
             "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")


def robot(visuals: str, extra: str = "") -> str:
    return (f'<robot name="v">{extra}<link name="base"/>'
            f'<link name="arm">{visuals}</link>'
            '<joint name="j" type="revolute"><parent link="base"/><child link="arm"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
            '</robot>')


def bounds(v) -> np.ndarray:
    return np.array([v.vertices.min(axis=0), v.vertices.max(axis=0)])


def test_box_cylinder_sphere_in_the_link_frame_with_their_origins():
    text = robot('<visual><origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/>'
                 '<geometry><box size="0.2 0.04 0.06"/></geometry>'
                 '<material name="red"><color rgba="1 0 0 1"/></material></visual>'
                 '<visual><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.05" length="0.3"/>'
                 '</geometry><material name="red"/></visual>'
                 '<visual><geometry><sphere radius="0.07"/></geometry></visual>')
    g = urdf_visuals(text)
    assert [v.what for v in g.visuals] == ["box", "cylinder", "sphere"]
    assert all(v.link == "arm" for v in g.visuals)
    box, cyl, sph = g.visuals
    # the box's x half-size 0.1 turned onto y by yaw π/2, its y half-size 0.02 onto −x; centred
    # at (0.1, 0, 0): x in 0.1 ± 0.02, y in ±0.1, z in ±0.03
    assert np.allclose(bounds(box), [[0.08, -0.1, -0.03], [0.12, 0.1, 0.03]], atol=1e-12)
    assert len(box.faces) == 12  # 6 faces, 2 triangles each
    # URDF cylinders lie along z, centred: z in 0.5 ± 0.15, radius 0.05 about the z axis
    assert np.allclose(bounds(cyl)[:, 2], [0.35, 0.65])
    assert np.allclose(np.hypot(cyl.vertices[:, 0], cyl.vertices[:, 1]).max(), 0.05)
    assert np.allclose(np.linalg.norm(sph.vertices, axis=1), 0.07)
    # a colour by a material's name (defined on first use), else the default
    assert box.rgba == (1.0, 0.0, 0.0, 1.0) and cyl.rgba == (1.0, 0.0, 0.0, 1.0)
    assert sph.rgba == DEFAULT_RGBA
    assert g.faces_read == g.faces_kept == sum(len(v.faces) for v in g.visuals)
    assert g.warnings == ()


def test_a_relative_mesh_file_with_its_scale(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tetra.obj").write_text(TETRA_OBJ)
    text = robot('<visual><origin xyz="1 2 3"/><geometry>'
                 '<mesh filename="meshes/tetra.obj" scale="2 3 4"/></geometry></visual>')
    (v,) = urdf_visuals(text, tmp_path).visuals
    # the tetrahedron's corners (0,0,0), (1,0,0), (0,1,0), (0,0,1) scaled by (2,3,4), moved by
    # (1,2,3)
    expected = {(1, 2, 3), (3, 2, 3), (1, 5, 3), (1, 2, 7)}
    assert {tuple(np.round(p, 12)) for p in v.vertices} == expected
    assert len(v.faces) == 4 and v.what == "mesh tetra.obj"


def test_missing_meshes_are_said_and_the_rest_drawn(tmp_path):
    text = robot('<visual><geometry><mesh filename="gone.stl"/></geometry></visual>'
                 '<visual><geometry><mesh filename="package://nopkg/m.stl"/></geometry></visual>'
                 '<visual><geometry><box size="1 1 1"/></geometry></visual>')
    g = urdf_visuals(text, tmp_path)
    assert [v.what for v in g.visuals] == ["box"]
    assert len(g.unread) == 2 and "gone.stl" in g.unread[0] and "nopkg" in g.unread[1]
    (line,) = g.warnings
    assert "2 visual mesh files not drawn" in line and "\n" not in line


def test_package_uris_resolve_to_a_package_xml_above_the_model(tmp_path):
    pkg = tmp_path / "src" / "my_robot_description"
    (pkg / "urdf").mkdir(parents=True)
    (pkg / "meshes").mkdir()
    (pkg / "package.xml").write_text("<package><name>my_robot</name></package>")
    (pkg / "meshes" / "t.obj").write_text(TETRA_OBJ)
    assert package_folder("my_robot", pkg / "urdf") == pkg
    assert package_folder("my_robot_description", pkg / "urdf") == pkg  # by its folder's name
    path, why = mesh_path("package://my_robot/meshes/t.obj", pkg / "urdf")
    assert path == pkg / "meshes" / "t.obj" and why == ""
    other = tmp_path / "elsewhere"
    other.mkdir()
    assert package_folder("mine", pkg / "urdf", {"mine": other}) == other  # the user's mapping
    assert package_folder("absent", pkg / "urdf") is None


def test_example_robot_data_meshes_are_found():
    share = example_robot_data_share()
    if share is None:
        pytest.skip("example-robot-data is not installed")
    path, _ = mesh_path("package://example-robot-data/robots/ur_description/meshes/ur5/visual/"
                        "base.dae", None)
    assert path is not None and path.is_file()


def test_text_that_is_not_urdf_is_one_model_error():
    with pytest.raises(ModelError) as err:
        urdf_visuals("<robot")
    assert "\n" not in str(err.value)


def test_the_face_budget_is_shared_between_the_visuals(tmp_path):
    text = robot('<visual><geometry><sphere radius="1"/></geometry></visual>'
                 '<visual><origin xyz="3 0 0"/><geometry><sphere radius="1"/></geometry></visual>')
    full = urdf_visuals(text)
    assert full.faces_read == 640  # trimesh's icosphere of 2 subdivisions: 20·4² triangles
    g = urdf_visuals(text, max_faces=200)
    assert g.faces_read == 640 and g.faces_kept <= 200
    assert all(0 < len(v.faces) <= 100 for v in g.visuals)  # an equal share each


def test_package_uris_on_ros_package_path(tmp_path, monkeypatch):
    ws = tmp_path / "ws" / "src" / "arm_pkg"
    (ws / "meshes").mkdir(parents=True)
    (ws / "package.xml").write_text("<package><name>arm</name></package>")
    (ws / "meshes" / "t.obj").write_text(TETRA_OBJ)
    model_dir = tmp_path / "model"
    model_dir.mkdir()
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    text = robot('<visual><geometry><mesh filename="package://arm/meshes/t.obj"/></geometry>'
                 '</visual>')
    (v,) = urdf_visuals(text, model_dir).visuals
    assert len(v.vertices) == 4
