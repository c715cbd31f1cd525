"""Tests of urdfscrew.mechanism.free_flyer: a Pinocchio model with a free-flyer root, as an MJCF
reader builds it for a legged robot, is analysed relative to its floating body.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.formats.mechanism_format import LoopJointSpec, MechanismDescription


def floating_four_bar(free_joints: int = 1, parent_of_second: int = 0) -> pin.Model:
    """A planar four-bar (crank J1 at 0, rocker J3 at (0.4, 0, 0), coupler J2 at (0, 0.2, 0)
    on the crank, closed at C = (0.4, 0.3, 0)) hanging from a free-flying 'pelvis'."""
    model = pin.Model()
    inertia = pin.Inertia(0.1, np.zeros(3), np.eye(3) * 1e-4)
    ff = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
    model.appendBodyToJoint(ff, inertia, pin.SE3.Identity())
    model.addBodyFrame("pelvis", ff, pin.SE3.Identity(), model.addJointFrame(ff, 0))

    def add(name, parent, xyz):
        j = model.addJoint(parent, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array(xyz)), name)
        model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
        model.addBodyFrame(f"{name}_body", j, pin.SE3.Identity(), model.addJointFrame(j, 0))
        return j

    j1 = add("J1", ff, [0.0, 0.0, 0.0])
    add("J2", j1, [0.0, 0.2, 0.0])
    add("J3", ff, [0.4, 0.0, 0.0])
    if free_joints == 2:
        j = model.addJoint(parent_of_second, pin.JointModelFreeFlyer(), pin.SE3.Identity(),
                           "box_joint")
        model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
        model.addBodyFrame("box", j, pin.SE3.Identity(), model.addJointFrame(j, 0))
    return model


LOOP = LoopJointSpec("RC", "revolute", "J2_body", (0.4, 0.1, 0.0), (0.0, 0.0, 0.0),
                     "J3_body", (0.0, 0.3, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))


def description(model: pin.Model, drawn_q=None) -> MechanismDescription:
    return MechanismDescription("floating.xml", "", (), "pelvis", (), "pelvis", None, (LOOP,),
                                ("J1",), reader="test", model=model, drawn_q=drawn_q)


def test_free_flyer_root_is_locked_and_the_linkage_analysed_relative_to_it():
    # Drawn with the pelvis lifted and turned: the free flyer's 7 coordinates first, then
    # J1, J2, J3 = 0. Locked, the model keeps J1..J3 only; the four-bar: M = 1, GK −2,
    # redundant 3, driven by J1 (locked 0). The free flyer's 6 freedoms count nowhere.
    model = floating_four_bar()
    q = pin.neutral(model)
    q[:3] = (0.3, -0.2, 0.9)
    q[3:7] = pin.Quaternion(pin.utils.rotate("x", 0.4)).coeffs()
    mech = us.Mechanism.from_description(description(model, tuple(q)))
    assert mech.joint_names == ["J1", "J2", "J3"] and mech.model.nq == 3
    assert any("'root_joint' is a free-flyer base: it is locked" in w for w in mech.warnings)
    k = us.analyse(mech).linkage
    assert (k.mechanism, k.grubler_kutzbach, k.redundant_constraints, k.locked_dof) == (
        1, -2, 3, 0)


def test_several_free_flyers_or_one_inside_the_tree_are_refused():
    with pytest.raises(us.ModelError, match=r"2 free joints \(root_joint, box_joint\): only one"
                       " free-flyer base is supported"):
        us.Mechanism.from_description(description(floating_four_bar(2, 0)))
    with pytest.raises(us.ModelError, match="2 free joints"):
        us.Mechanism.from_description(description(floating_four_bar(2, 2)))


def test_a_free_joint_inside_the_tree_is_refused():
    model = pin.Model()
    j = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "J0")
    model.addBodyFrame("arm", j, pin.SE3.Identity(), model.addJointFrame(j, 0))
    f = model.addJoint(j, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "loose")
    model.addBodyFrame("ball", f, pin.SE3.Identity(), model.addJointFrame(f, 0))
    desc = MechanismDescription("tree.xml", "", (), "arm", (), "arm", None, model=model)
    with pytest.raises(us.ModelError, match="free joint 'loose' is inside the tree"):
        us.Mechanism.from_description(desc)
