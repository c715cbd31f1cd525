"""``urdfscrew view``: the links' visual geometry on the command line."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytest.importorskip("plotly")

#: One revolute joint; its link carries a box and a mesh file that is not there.
ROBOT = """<robot name="r"><link name="base"/>
<link name="arm"><visual><geometry><mesh filename="meshes/arm.stl"/></geometry></visual>
<visual><geometry><box size="0.3 0.02 0.02"/></geometry></visual></link>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


def run(*args):
    return subprocess.run([sys.executable, "-m", "urdfscrew", *args], capture_output=True,
                          text=True, timeout=600)


def test_visuals_drawn_and_a_missing_mesh_said_in_one_line(tmp_path):
    (tmp_path / "r.urdf").write_text(ROBOT)
    out = tmp_path / "r.html"
    p = run("view", str(tmp_path / "r.urdf"), "--html", str(out))
    assert p.returncode == 0, p.stderr
    assert "visual geometry 12 triangles" in p.stdout  # the box: 6 faces, 2 triangles each
    (line,) = [ln for ln in p.stderr.splitlines() if "mesh" in ln]
    assert line.startswith("urdfscrew: warning: 1 visual mesh file not drawn")
    assert "arm.stl" in line
    assert '"name":"visual geometry"' in out.read_text()


def test_no_visuals_draws_the_skeleton_only(tmp_path):
    (tmp_path / "r.urdf").write_text(ROBOT)
    out = tmp_path / "r.html"
    p = run("view", str(tmp_path / "r.urdf"), "--html", str(out), "--no-visuals")
    assert p.returncode == 0, p.stderr
    assert "visual geometry" not in p.stdout and "mesh" not in p.stderr
    assert '"name":"visual geometry"' not in out.read_text()
