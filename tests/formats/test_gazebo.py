"""Closures written for Gazebo: SDF ``<joint>`` elements inside an URDF's ``<gazebo>``.

The fixture is a planar four-bar written here (not copied from Gazebo's tutorials), with link
frames turned so that only SDF's conventions close it as planar: A = (0, 0, 0) and
D = (0.5, 0, 0) on the ground, B = A + 0.2 (cos 60°, sin 60°) = (0.1, 0.1732..., 0),
C = (0.45, 0.3, 0). Tree: ground -RA- crank -RB- coupler, ground -RD- rocker; the rocker frame
sits at D turned by roll = π/2 (so the world z axis is its y axis). The loop is closed at C by
a Gazebo revolute joint RC (parent coupler, child rocker) whose pose is written, as SDF wants
it, in the **child** (rocker) frame: C − D = (−0.05, 0.3, 0) in world coordinates is
Rx(π/2)ᵀ (−0.05, 0.3, 0) = (−0.05, 0, −0.3) in the rocker frame, with roll −π/2 so that the
joint frame is parallel to the world, and ``<axis><xyz>0 0 1`` in the joint frame is the world
z axis. Read in any other frame, the closing axis would not be parallel to the other three and
the linkage would lock.

Hand-derived: planar Grübler 3 (4 − 1) − 2·4 = 1; spatial Grübler–Kutzbach 6·3 − 5·4 = −2;
redundant constraints 1 − (−2) = 3. The open tree (what was read before) has mobility 3.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.errors import ModelError

B = (0.2 * math.cos(math.pi / 3), 0.2 * math.sin(math.pi / 3), 0.0)
C = (0.45, 0.3, 0.0)
D = (0.5, 0.0, 0.0)
HALF = math.pi / 2
MASS = ('<inertial><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0"'
        ' ixz="0" iyz="0"/></inertial>')


def _joint(name: str, parent: str, child: str, xyz, rpy="0 0 0", axis="0 0 1") -> str:
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{" ".join(map(repr, xyz))}" rpy="{rpy}"/>'
            f'<axis xyz="{axis}"/><limit lower="-3" upper="3" effort="1" velocity="1"/>'
            "</joint>")


def four_bar(gazebo_joint: str | None = None) -> str:
    """The Gazebo-closed four-bar of the module docstring (``gazebo_joint`` replaces RC)."""
    links = "".join(f'<link name="{n}">{MASS}</link>'
                    for n in ("ground", "crank", "coupler", "rocker"))
    rc = gazebo_joint if gazebo_joint is not None else (
        '<joint name="RC" type="revolute"><parent>coupler</parent><child>rocker</child>'
        f'<pose>{C[0] - D[0]!r} 0 {-C[1]!r} {-HALF!r} 0 0</pose>'
        "<axis><xyz>0 0 1</xyz></axis></joint>")
    return ('<?xml version="1.0"?><robot name="gz_fourbar">' + links
            + _joint("RA", "ground", "crank", (0.0, 0.0, 0.0))
            + _joint("RB", "crank", "coupler", B)
            + _joint("RD", "ground", "rocker", D, f"{HALF!r} 0 0", "0 1 0")
            + '<gazebo reference="crank"><material>Gazebo/Wood</material></gazebo>'
            + f"<gazebo>{rc}</gazebo></robot>")


def mobility(m: us.Mechanism) -> dict:
    """The JSON mobility block of an analysis (linkages included)."""
    return us.analyse(m, finite=False).to_dict()["mobility"]


def write(tmp_path, text: str, name: str = "model.urdf") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_gazebo_revolute_closes_the_four_bar(tmp_path):
    m = us.load(write(tmp_path, four_bar()), platform="")
    assert m.reader == "urdfscrew"
    (lj,) = m.loop_joints
    assert (lj.name, lj.type, lj.link1, lj.link2) == ("RC", "revolute", "coupler", "rocker")
    # link1: C in the coupler frame (at B, parallel to the world): C − B; frame world-aligned
    assert np.allclose(lj.xyz1, np.subtract(C, B), atol=1e-15)
    assert np.allclose(lj.rpy1, 0.0, atol=1e-15)
    assert np.allclose(lj.xyz2, (-0.05, 0.0, -0.3), atol=1e-15)
    assert np.allclose(lj.axis, (0.0, 0.0, 1.0), atol=1e-15)
    a = us.analyse(m, finite=False)
    assert a.configuration.residual <= 1e-12 * m.length   # closed as drawn, by construction
    mob = a.to_dict()["mobility"]
    assert (mob["mechanism"], mob["grubler_kutzbach"], mob["redundant_constraints"]) == (1, -2, 3)
    assert not any("gazebo" in w for w in m.warnings)


def test_same_as_the_urdfscrew_loop_joint(tmp_path):
    # The same loop written as our <loop_joint> (C in the coupler and in the rocker frames).
    ours = four_bar("").replace("<gazebo></gazebo>", (
        '<loop_joint name="RC" type="revolute">'
        f'<link1 link="coupler" xyz="{C[0] - B[0]!r} {C[1] - B[1]!r} 0" rpy="0 0 0"/>'
        f'<link2 link="rocker" xyz="-0.05 0 -0.3" rpy="{-HALF!r} 0 0"/>'
        '<axis xyz="0 0 1"/></loop_joint>'))
    a_gz = us.analyse(us.load(write(tmp_path, four_bar()), platform="rocker"), finite=False)
    a_ours = us.analyse(us.load(write(tmp_path, ours, "ours.urdf"), platform="rocker"),
                        finite=False)
    assert a_gz.to_dict()["mobility"] == a_ours.to_dict()["mobility"]
    assert a_gz.mobility.dof == 1 and a_gz.mobility.motion_type == "0T1R"   # the rocker turns


def test_gazebo_fixed_joint_welds(tmp_path):
    # RC as a fixed joint: coupler and rocker welded, a triangle ground-crank-(coupler+rocker)
    # on three revolutes: planar 3 (3 − 1) − 2·3 = 0.
    fixed = ('<joint name="RC" type="fixed"><parent>coupler</parent><child>rocker</child>'
             '<pose>-0.05 0 -0.3 0 0 0</pose></joint>')
    m = us.load(write(tmp_path, four_bar(fixed)), platform="")
    assert [lj.type for lj in m.loop_joints] == ["fixed"]
    assert mobility(m)["mechanism"] == 0


def test_axis_in_the_model_frame(tmp_path):
    # use_parent_model_frame: the axis is in the model (root link) frame; world z again.
    joint = ('<joint name="RC" type="revolute"><parent>coupler</parent><child>rocker</child>'
             '<pose>-0.05 0 -0.3 0 0 0</pose><axis><xyz>0 0 1</xyz>'
             "<use_parent_model_frame>true</use_parent_model_frame></axis></joint>")
    m = us.load(write(tmp_path, four_bar(joint)), platform="")
    (lj,) = m.loop_joints
    # the joint frame is the rocker's (roll π/2): world z is its y axis
    assert np.allclose(lj.axis, (0.0, 1.0, 0.0), atol=1e-15)
    assert mobility(m)["mechanism"] == 1


def test_fixing_the_root_to_the_world_is_the_base(tmp_path):
    world = ('<joint name="fix" type="fixed"><parent>world</parent><child>ground</child>'
             "</joint>")
    text = four_bar().replace("<gazebo><joint", f"<gazebo>{world}<joint")
    m = us.load(write(tmp_path, text), platform="")
    assert [lj.name for lj in m.loop_joints] == ["RC"]
    assert not any("fix" in w for w in m.warnings)


@pytest.mark.parametrize(("joint", "phrase"), [
    ('<joint name="G" type="gearbox"><parent>coupler</parent><child>rocker</child></joint>',
     "<gazebo> joint 'G' is not read: it has type 'gearbox'"),
    ('<joint name="G" type="weird"><parent>coupler</parent><child>rocker</child></joint>',
     "<gazebo> joint 'G' is not read: it has type 'weird'"),
    ('<joint name="G" type="screw"><parent>coupler</parent><child>rocker</child></joint>',
     "<gazebo> joint 'G' is not read: a screw joint can only be a tree joint"),
    ('<joint name="G" type="revolute"><parent>world</parent><child>rocker</child></joint>',
     "<gazebo> joint 'G' is not read: it joins 'rocker' to the world"),
])
def test_joints_that_cannot_close_a_loop_are_warned_about(tmp_path, capsys, joint, phrase):
    m = us.load(write(tmp_path, four_bar(joint)), platform="")
    assert not m.loop_joints
    assert any(phrase in w and "left open" in w for w in m.warnings), m.warnings
    assert main(["analyse", write(tmp_path, four_bar(joint)), "--no-platform", "--no-finite",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert any(phrase in w for w in data["warnings"])


@pytest.mark.parametrize(("joint", "phrase"), [
    ('<joint name="G" type="ball"><parent>coupler</parent><child>nope</child></joint>',
     "<gazebo> joint 'G': link 'nope' does not exist; links are: ground, crank"),
    ('<joint name="RA" type="ball"><parent>coupler</parent><child>rocker</child></joint>',
     "<gazebo> joint 'RA': the name is already used by a joint"),
    ('<joint type="ball"><parent>coupler</parent><child>rocker</child></joint>',
     "a <gazebo> <joint> has no name attribute"),
    ('<joint name="G" type="ball"><parent>coupler</parent></joint>',
     "<gazebo> joint 'G' has no <child>"),
    ('<joint name="G" type="ball"><parent>coupler</parent><child>rocker</child>'
     "<pose>1 2 3</pose></joint>", "<gazebo> joint 'G' <pose>='1 2 3' must have 6 numbers"),
])
def test_bad_gazebo_joints_are_one_line_errors(tmp_path, capsys, joint, phrase):
    path = write(tmp_path, four_bar(joint))
    with pytest.raises(ModelError, match="model.urdf: "):
        us.load(path)
    assert main(["analyse", path, "--no-finite"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("urdfscrew: error: ") and err.count("\n") == 1
    assert phrase in err and path in err


def test_other_readers_close_gazebo_joints_too(tmp_path):
    # An onshape-to-robot export (closing_* frames) with a Gazebo joint: both are read.
    text = four_bar().replace("</robot>", (
        '<link name="closing_x_1"/><link name="closing_x_2"/>'
        '<joint name="closing_x_1_frame" type="fixed"><parent link="coupler"/>'
        f'<child link="closing_x_1"/><origin xyz="{C[0] - B[0]!r} {C[1] - B[1]!r} 0"/></joint>'
        '<joint name="closing_x_2_frame" type="fixed"><parent link="rocker"/>'
        '<child link="closing_x_2"/><origin xyz="-0.05 0 -0.3"/></joint></robot>'))
    m = us.load(write(tmp_path, text), platform="")
    assert m.reader == "onshape-to-robot"
    assert sorted(lj.name for lj in m.loop_joints) == ["RC", "closing_x"]
    # the point closure at C repeats what RC imposes: the mobility stays 1
    assert mobility(m)["mechanism"] == 1
