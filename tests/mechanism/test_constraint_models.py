"""Mechanism.from_pinocchio with Pinocchio's RigidConstraintModel (constraint_models.py).

The constraint models are built here the way example-parallel-robots' loader builds them: one
``RigidConstraintModel(CONTACT_3D or CONTACT_6D, model, frame.parentJoint, frame.placement,
..., LOCAL)`` per pair of frames. Expected mobilities are derived by hand in
tests/test_epr_format.py (the same mechanisms); the urdfscrew-format twin must agree.
"""

from __future__ import annotations

import re

import numpy as np
import pinocchio as pin
import pytest

import reader_fixtures as fx
import urdfscrew as us
from urdfscrew.closure.equations import closure_residual


def _summary(a: us.Analysis) -> tuple:
    r = a.mobility
    return r.dof, r.motion_type, r.platform_constraint.order, r.mechanism, r.grubler_kutzbach


def _model_and_constraints(spec: fx.Mech, kind=pin.ContactType.CONTACT_3D, **epr):
    """The example-parallel-robots URDF as Pinocchio reads it, plus one constraint model per
    closed_loop pair, built as the format's loader does (mechanisms without substitutions)."""
    files = fx.epr_files(spec, **epr)
    full = pin.buildModelFromXML(files["robot.urdf"])
    pairs = re.search(r"closed_loop: (.*)", files["robot.yaml"]).group(1)
    frames = [[s.strip(" '[]") for s in p.split(",")] for p in pairs.split("], [")]
    constraints = []
    for a, b in frames:
        fa, fb = full.frames[full.getFrameId(a)], full.frames[full.getFrameId(b)]
        cm = pin.RigidConstraintModel(kind, full, fa.parentJoint, fa.placement, fb.parentJoint,
                                      fb.placement, pin.ReferenceFrame.LOCAL)
        cm.name = f"{a}C{b}"
        constraints.append(cm)
    return full, constraints


def test_five_bar_contact_3d(tmp_path):
    # the 5-bar with a point closure at P: 2 DOF, 1T1R, constraint order 4, mobility 2, GK 1
    spec = fx.five_bar()
    model, cms = _model_and_constraints(spec)
    assert len(cms) == 1
    m = us.Mechanism.from_pinocchio(model, cms, "base", "effector", ["mot1", "mot2"])
    assert [lj.type for lj in m.loop_joints] == ["spherical"]
    assert m.loop_joints[0].name == "closedloop1_AC" + "closedloop1_B"
    assert m.needs_mounting
    assert float(np.abs(closure_residual(m, m.reference_q())).max()) > 0.3 * m.length
    a = us.analyse(m, finite=False)
    assert a.configuration.residual <= 1e-9 * m.length and a.mounting is not None
    assert _summary(a) == (2, "1T1R", 4, 2, 1)
    ref = tmp_path / "ref.urdf"
    ref.write_text(fx.urdfscrew_text(spec))
    assert _summary(us.analyse(us.load(str(ref)), finite=False)) == (2, "1T1R", 4, 2, 1)
    assert a.actuators == ("mot1", "mot2")


def test_five_bar_contact_6d_on_a_revolute_closure_joint():
    # frame A the joint frame of a dummy revolute at P, a 6D weld onto dist2 (the format's own
    # 5-bar): the dummy revolute is the coupler revolute: 2 DOF, 1T1R, mobility 2, GK -1
    spec = fx.five_bar()
    model, cms = _model_and_constraints(spec, pin.ContactType.CONTACT_6D,
                                        revolute_closures={"coupler": "closedloop1_A"})
    m = us.Mechanism.from_pinocchio(model, cms, "base", "effector", ["mot1", "mot2"])
    assert [lj.type for lj in m.loop_joints] == ["fixed"]
    assert _summary(us.analyse(m, finite=False)) == (2, "1T1R", 4, 2, -1)


def test_placements_in_the_body_frames_of_the_joints():
    # a constraint on a joint whose BODY frame is offset from the joint (a link merged through
    # a fixed joint): the loop-joint frames must land on the constraint's placements
    spec = fx.five_bar()
    model, cms = _model_and_constraints(spec)
    m = us.Mechanism.from_pinocchio(model, cms, "base", "effector")
    q = pin.randomConfiguration(m.model)
    m.update(q)
    data = m.data
    cm = cms[0]
    m1, m2 = m.loop_frames(0)
    want1 = data.oMi[cm.joint1_id] * cm.joint1_placement
    want2 = data.oMi[cm.joint2_id] * cm.joint2_placement
    np.testing.assert_allclose(m1.homogeneous, want1.homogeneous, atol=1e-12)
    np.testing.assert_allclose(m2.homogeneous, want2.homogeneous, atol=1e-12)


def test_loop_joint_specs_and_constraints_mix_and_default_no_mounting():
    m = us.load("fivebar")
    same = us.Mechanism.from_pinocchio(m.model, m.loop_joints, "base", "platform")
    assert not same.needs_mounting


@pytest.mark.parametrize(("edit", "phrase"), [
    (lambda cm: setattr(cm, "desired_contact_placement",
                        pin.SE3(np.eye(3), np.array([0.1, 0, 0]))), "desired_contact_placement"),
    (lambda cm: setattr(cm, "name", "mot1"), "already used"),
])
def test_bad_constraints_are_usage_errors(edit, phrase):
    model, cms = _model_and_constraints(fx.five_bar())
    edit(cms[0])
    with pytest.raises(us.UsageError, match=phrase):
        us.Mechanism.from_pinocchio(model, cms, "base", "effector")


def test_not_a_constraint_is_a_usage_error():
    model, _ = _model_and_constraints(fx.five_bar())
    with pytest.raises(us.UsageError, match="expected a LoopJointSpec or a"):
        us.Mechanism.from_pinocchio(model, ["coupler"], "base", "effector")
