"""Tests of urdfscrew.mechanism.urdf_writer: a mechanism written in the urdfscrew format and read
back.

The reference is the original mechanism itself: the written file, read by the urdfscrew reader,
must give the same analysis (orders, DOF and type, counts, singularity flags), and its neutral
configuration must be the configuration written (the mounted one).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdf_builders import two_chain_loop
from urdfscrew.formats.mechanism_format import LoopJointSpec
from urdfscrew.mechanism.urdf_writer import urdf_from_mechanism, write_urdf


def summary(a: us.Analysis) -> tuple:
    """What must survive conversion: every order and count, and the singularity flags."""
    if a.mobility is None:
        k = a.linkage
        return ("linkage", k.mechanism, k.idle, k.grubler_kutzbach, k.redundant_constraints,
                k.locked_dof, k.nearby, tuple((g.loop_joints, g.mobility) for g in k.groups))
    r, s = a.mobility, a.singularity
    return (r.dof, r.motion_type, r.constraint_order, tuple(lb.constraint.order for lb in r.limbs),
            tuple(lb.joints for lb in r.limbs), r.mechanism, r.idle, r.grubler_kutzbach,
            r.redundant_constraints, r.locked_dof, a.actuators,
            None if s is None else (s.inverse, s.direct, s.constraint,
                                    s.generic_constraint_order))


def converted(mech: us.Mechanism, q=None) -> us.Mechanism:
    return us.Mechanism.from_urdf_string(urdf_from_mechanism(mech, q), "converted.urdf")


@pytest.mark.parametrize("name", ["3rps", "3upu", "fivebar", "rdelta", "fourbar",
                                  "parallelogram"])
def test_bundled_models_analyse_the_same_after_conversion(name):
    mech = us.load(name)
    state = mech.assemble()
    back = converted(mech, state.q)
    assert back.reference_q() == pytest.approx(np.zeros(back.model.nq))
    assert summary(us.analyse(back, finite=False)) == summary(
        us.analyse(mech, state, finite=False))


def test_an_unassembled_file_is_written_mounted():
    # two_chain_loop is not closed at q = 0: after conversion its neutral q is the assembly.
    mech = us.Mechanism.from_urdf_string(two_chain_loop("spherical"), "open.urdf")
    q0 = mech.reference_q()
    from urdfscrew.closure.equations import closure_residual

    assert float(np.abs(closure_residual(mech, q0)).max()) > 1e-3
    state = mech.assemble()
    back = converted(mech, state.q)
    assert float(np.abs(closure_residual(back, back.reference_q())).max()) < 1e-12
    assert us.analyse(back).configuration.iterations == 0
    assert summary(us.analyse(back, finite=False)) == summary(
        us.analyse(mech, state, finite=False))
    # Every link frame is where it was: world placements at the mounted q and at neutral agree.
    for link in ("a3tip", "b3", "base"):
        f, g = mech.model.getFrameId(link), back.model.getFrameId(link)
        pin.framesForwardKinematics(mech.model, mech.data, state.q)
        pin.framesForwardKinematics(back.model, back.data, back.reference_q())
        assert np.allclose(mech.data.oMf[f].homogeneous, back.data.oMf[g].homogeneous,
                           atol=1e-12)


def test_limits_and_mimic_offsets_follow_the_baked_configuration():
    # J2 mimics J1 with multiplier 2 and offset 0.1. Written at J1 = 0.3 (J2 = 0.7): limits
    # [-3.14, 3.14] become [-3.44, 2.84] for J1 and [-3.84, 2.44] for J2, and the offset
    # 0.1 + 2 · 0.3 − 0.7 = 0.
    from urdf_builders import joint, link, robot

    text = robot(link("base"), link("a"), link("b"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 joint("J2", "revolute", "base", "b", xyz="0.2 0 0", axis="0 0 1",
                       extra='<mimic joint="J1" multiplier="2" offset="0.1"/>'),
                 '<mechanism base="base" platform="a"/>')
    mech = us.Mechanism.from_urdf_string(text, "mimic.urdf")
    q = mech.reference_q()
    mech.set_joint_value(q, "J1", 0.3)
    mech.apply_mimic(q)
    root = ET.fromstring(urdf_from_mechanism(mech, q))
    lim = {j.get("name"): j.find("limit") for j in root.iter("joint")}
    assert float(lim["J1"].get("lower")) == pytest.approx(-3.44)
    assert float(lim["J1"].get("upper")) == pytest.approx(2.84)
    assert float(lim["J2"].get("lower")) == pytest.approx(-3.84)
    mimic = next(j for j in root.iter("joint") if j.get("name") == "J2").find("mimic")
    assert (mimic.get("joint"), float(mimic.get("multiplier")), float(mimic.get("offset"))) == (
        "J1", 2.0, 0.0)
    assert root.find("mechanism").attrib == {"base": "base", "platform": "a"}


def pinocchio_four_bar() -> us.Mechanism:
    """A planar four-bar built with Pinocchio's API (no URDF), as robotics code holds it.

    Ground pivots A = 0 (crank, J1) and D = (0.4, 0, 0) (rocker, J3), both about z; the coupler
    on J2 at B = (0, 0.2, 0) on the crank; C = (0.4, 0.3, 0) joins coupler and rocker (revolute
    loop joint). The coupler's BODY frame is 0.1 off its joint frame, so the writer adds a link
    at the joint frame. Linkage: M = 1, GK 6 (4 − 1 − 4) + 4 = −2, redundant 3.
    """
    model = pin.Model()
    model.name = "pin_fourbar"
    model.addBodyFrame("ground", 0, pin.SE3.Identity(), 0)
    inertia = pin.Inertia(0.1, np.array([0.05, 0.0, 0.0]), np.eye(3) * 1e-4)

    def add(name, parent, xyz, body_offset=(0.0, 0.0, 0.0)):
        j = model.addJoint(parent, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array(xyz)), name)
        model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
        model.addBodyFrame(f"{name}_body", j, pin.SE3(np.eye(3), np.array(body_offset)), 0)
        return j

    j1 = add("J1", 0, [0.0, 0.0, 0.0])
    add("J2", j1, [0.0, 0.2, 0.0], body_offset=(0.1, 0.0, 0.0))
    add("J3", 0, [0.4, 0.0, 0.0])
    # C − B = (0.4, 0.1, 0) from J2's frame, i.e. (0.3, 0.1, 0) in the offset body frame.
    loop = LoopJointSpec("RC", "revolute", "J2_body", (0.3, 0.1, 0.0), (0.0, 0.0, 0.0),
                         "J3_body", (0.0, 0.3, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    return us.Mechanism.from_pinocchio(model, [loop], "ground", None, actuators=["J1"])


def test_a_mechanism_built_from_pinocchio_objects_converts():
    mech = pinocchio_four_bar()
    text = urdf_from_mechanism(mech)
    root = ET.fromstring(text)
    links = [ln.get("name") for ln in root.iter("link")]
    assert {"ground", "J1_body", "J2_frame", "J2_body", "J3_body"} <= set(links)
    back = us.Mechanism.from_urdf_string(text, "converted.urdf")
    a, b = us.analyse(mech), us.analyse(back)
    assert summary(a) == summary(b)
    k = b.linkage
    assert (k.mechanism, k.grubler_kutzbach, k.redundant_constraints, k.locked_dof) == (
        1, -2, 3, 0)


def test_write_urdf_refuses_a_wrong_extension_and_reports_unwritable_paths(tmp_path):
    with pytest.raises(us.UsageError, match=r"out\.xml: the output must be a \.urdf file"):
        write_urdf("<robot/>", tmp_path / "out.xml")
    # then the OS's reason in its own words
    with pytest.raises(us.UsageError, match=r"out\.urdf: cannot write the file \("):
        write_urdf("<robot/>", tmp_path / "missing" / "out.urdf")
    out = write_urdf("<robot/>", tmp_path / "ok.urdf")
    assert out.read_text() == "<robot/>"
    assert [p.name for p in tmp_path.iterdir()] == ["ok.urdf"]  # no temporary file left
