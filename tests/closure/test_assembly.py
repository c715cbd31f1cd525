"""Tests of urdfscrew.closure.assembly: closing loops, forward and inverse kinematics, errors.

Closure is checked independently of the residual code: with a fresh Pinocchio data, the two
frames of each loop joint must share their origin, and their joint axes must agree as the joint
type requires. Poses are checked with Pinocchio forward kinematics against rotations built here.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdf_builders import joint, link, loop_joint, robot, rpy_matrix, two_chain_loop
from urdfscrew.closure.assembly import POSE_TOL
from urdfscrew.closure.equations import closure_equations
from urdfscrew.formats.models import bundled_model_names, example_robot_data_robots
from urdfscrew.mechanism.poses import pose_se3

needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")
BUNDLED = bundled_model_names()


def fk(mech, q):
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, q)
    return data


def assert_loops_closed(mech, q, tol=None):
    tol = 1e-8 * mech.length if tol is None else tol
    data = fk(mech, q)
    for k, lj in enumerate(mech.loop_joints):
        f1, f2 = mech.loop_frame_ids(k)
        m1, m2 = data.oMf[f1], data.oMf[f2]
        # Every bundled loop type (spherical, revolute, universal) joins the frame origins.
        assert lj.type in ("spherical", "revolute", "continuous", "universal", "fixed")
        np.testing.assert_allclose(m1.translation, m2.translation, atol=tol, err_msg=lj.name)
        if lj.type in ("revolute", "continuous"):  # the axis is common to both frames
            np.testing.assert_allclose(m1.rotation @ lj.axis, m2.rotation @ lj.axis, atol=tol)
        if lj.type == "universal":  # the cross keeps its two axes perpendicular
            assert abs((m1.rotation @ lj.axis) @ (m2.rotation @ lj.axis2)) < tol


def assert_platform_at(mech, q, xyz, rpy, tol=1e-8):
    m = fk(mech, q).oMf[mech.model.getFrameId(mech.platform)]
    np.testing.assert_allclose(m.translation, xyz, atol=tol)
    np.testing.assert_allclose(m.rotation, rpy_matrix(*rpy), atol=tol)


# -- every bundled model ------------------------------------------------------------------------
@pytest.mark.parametrize("name", BUNDLED)
def test_drawn_configuration_is_assembled(name):
    mech = us.load(name)
    conf = mech.assemble()
    assert conf.residual < us.ASSEMBLY_TOL * mech.length
    assert conf.iterations == 0  # the models are drawn closed exactly at q = 0
    np.testing.assert_array_equal(conf.q, mech.reference_q())
    assert set(conf.residuals) == {lj.name for lj in mech.loop_joints}
    assert_loops_closed(mech, conf.q)


@pytest.mark.parametrize("name", BUNDLED)
def test_assembly_with_actuator_values_keeps_them(name):
    mech = us.load(name)
    q0 = mech.reference_q()
    deltas = [0.02, -0.015, 0.01, -0.01, 0.015, -0.02]
    values = [mech.joint_value(q0, a) + deltas[k] for k, a in enumerate(mech.actuators)]
    conf = mech.assemble(actuators=values)
    assert conf.residual < us.ASSEMBLY_TOL * mech.length
    assert conf.iterations > 0
    for a, v in zip(mech.actuators, values, strict=True):
        assert mech.joint_value(conf.q, a) == pytest.approx(v, abs=1e-14)
    assert_loops_closed(mech, conf.q)
    # The same as a mapping.
    conf2 = mech.assemble(actuators=dict(zip(mech.actuators, values, strict=True)))
    np.testing.assert_allclose(conf2.q, conf.q, atol=1e-9)


def _3rps_pose(z, roll, pitch, rp=0.15):
    """A reachable 3-RPS pose: each S centre A_i = p + R rp u_i stays in the plane through the
    base centre spanned by u_i and z (the R axis t_i is normal to it), so t_i . A_i = 0.
    Given z, roll, pitch, solve those 3 equations for x, y, yaw (Newton, numerical Jacobian)."""
    ths = 2 * np.pi * np.arange(3) / 3
    us_ = [np.array([np.cos(t), np.sin(t), 0.0]) for t in ths]
    ts = [np.array([-np.sin(t), np.cos(t), 0.0]) for t in ths]

    def g(v):
        p = np.array([v[0], v[1], z])
        r = rpy_matrix(roll, pitch, v[2])
        return np.array([t @ (p + r @ (rp * u)) for t, u in zip(ts, us_, strict=True)])

    v = np.zeros(3)
    for _ in range(30):
        jac = np.array([(g(v + 1e-7 * e) - g(v - 1e-7 * e)) / 2e-7 for e in np.eye(3)]).T
        v = v - np.linalg.solve(jac, g(v))
    assert np.abs(g(v)).max() < 1e-14
    return (v[0], v[1], z), (roll, pitch, v[2])


def _rdelta_zp():
    rb, rp, la, lf, alpha = 0.2, 0.06, 0.2, 0.45, 0.5
    return -la * np.sin(alpha) - np.sqrt(lf**2 - (rb + la * np.cos(alpha) - rp) ** 2)


#: Drawn platform pose (README) -> a nearby pose within the mechanism's freedoms.
IK_TARGETS = {
    # 3-RRR / 3-RPR: planar 2T1R; drawn (x, y, phi) = (0.02, 0.01, 0.2) / (0.02, 0.01, 0.3).
    "3rrr": ((0.03, 0.0, 0.0), (0.0, 0.0, 0.25)),
    "3rpr": ((0.03, 0.0, 0.0), (0.0, 0.0, 0.35)),
    # 3-UPU: 3T1R about z; drawn at (0, 0, 0.3).
    "3upu": ((0.01, -0.02, 0.32), (0.0, 0.0, 0.05)),
    # 6-UPS: 6 DOF; drawn at (0, 0, 0.35).
    "6ups": ((0.01, -0.01, 0.36), (0.02, -0.03, 0.04)),
    # rdelta: 3T; drawn at (0, 0, zp).
    "rdelta": ((0.01, 0.02, _rdelta_zp() - 0.01), (0.0, 0.0, 0.0)),
    # 3-RPS: 1T2R with parasitic x, y, yaw; drawn at (0, 0, 0.35).
    "3rps": _3rps_pose(0.37, 0.03, -0.02),
    # 3-PRRR: 3T, platform at the origin at q = 0 (models/3prrr/README.md).
    "3prrr": ((0.02, -0.01, 0.015), (0.0, 0.0, 0.0)),
    # Agile Eye: 3R about O, the platform frame at O (models/agileeye/README.md).
    "agileeye": ((0.0, 0.0, 0.0), (0.05, -0.03, 0.02)),
    # 3-PRS (rb 0.3, rp 0.15, h 0.2; 1T2R, x and yaw parasitic): pitch 0.1 about y, the centre
    # raised by 0.01 and shifted along x by the parasitic -rp/2 (1 - cos 0.1).
    "3prs": ((-0.075 * (1.0 - math.cos(0.1)), 0.0, 0.21), (0.0, 0.1, 0.0)),
    # Five-bar: distal link 1 turned about B1 by psi = 0.05 (models/fivebar/README.md).
    "fivebar": ((0.0236877, 0.3107876, 0.0), (0.0, 0.0, 0.05)),
}


def test_ik_targets_cover_the_models_with_a_platform():
    with_platform = [n for n in BUNDLED if us.load(n).platform is not None]
    assert sorted(IK_TARGETS) == sorted(with_platform)


@pytest.mark.parametrize("name", sorted(IK_TARGETS))
def test_inverse_kinematics_reaches_a_nearby_pose(name):
    xyz, rpy = IK_TARGETS[name]
    mech = us.load(name)
    conf = mech.assemble(pose=(*xyz, *rpy))
    assert conf.residual < us.ASSEMBLY_TOL * mech.length
    assert "pose" in conf.residuals
    assert_platform_at(mech, conf.q, xyz, rpy)
    assert_loops_closed(mech, conf.q)


@pytest.mark.parametrize("name", ["fourbar", "parallelogram"])
def test_pose_for_a_linkage_without_platform(name):
    mech = us.load(name)
    with pytest.raises(us.UsageError, match="a pose was given but the mechanism has no platform"):
        mech.assemble(pose=(0, 0, 0, 0, 0, 0))


def test_fourbar_forward_kinematics_by_hand():
    """Crank at theta + d: B = a (cos, sin); C is the intersection of circles (B, coupler) and
    (D, rocker) above the ground line (the drawn branch, mode +1); the rocker frame is at C."""
    g, a, b, c, theta = 0.4, 0.15, 0.35, 0.3, 1.0
    mech = us.load("fourbar")
    for d in (0.1, -0.3, 0.5):
        conf = mech.assemble(actuators=[d])
        pb = a * np.array([np.cos(theta + d), np.sin(theta + d)])
        pd = np.array([g, 0.0])
        dist = np.linalg.norm(pd - pb)
        along = (b**2 - c**2 + dist**2) / (2 * dist)
        e = (pd - pb) / dist
        pc = pb + along * e + np.sqrt(b**2 - along**2) * np.array([-e[1], e[0]])
        assert pc[1] > 0
        data = fk(mech, conf.q)
        np.testing.assert_allclose(data.oMf[mech.model.getFrameId("coupler")].translation[:2],
                                   pb, atol=1e-12)
        np.testing.assert_allclose(data.oMf[mech.model.getFrameId("rocker")].translation[:2],
                                   pc, atol=1e-9)


def test_parallelogram_keeps_the_coupler_parallel():
    mech = us.load("parallelogram")
    conf = mech.assemble(actuators=[0.4])
    # Coupler translates: RB + RA = 0 keeps its orientation; rocker parallel to crank: RC = -RB.
    ra, rb, rc = (mech.joint_value(conf.q, j) for j in ("RA", "RB", "RC"))
    assert ra == 0.4
    assert rb == pytest.approx(-0.4, abs=1e-9)
    assert rc == pytest.approx(0.4, abs=1e-9)


# -- serial robots ------------------------------------------------------------------------------
@needs_erd
def test_ur5_inverse_kinematics_from_a_generic_guess():
    mech = us.load("ur5")
    rng = np.random.default_rng(5)
    q0 = rng.uniform(-1.5, 1.5, mech.model.nq)
    m0 = fk(mech, q0).oMf[mech.model.getFrameId("tool0")]
    target = np.eye(4)
    target[:3, :3] = m0.rotation @ rpy_matrix(0.03, -0.02, 0.04)
    target[:3, 3] = m0.translation + [0.01, -0.02, 0.015]
    conf = mech.assemble(q=q0, pose=target)
    got = fk(mech, conf.q).oMf[mech.model.getFrameId("tool0")]
    np.testing.assert_allclose(got.homogeneous, target, atol=1e-8)


@needs_erd
def test_panda_inverse_kinematics_keeps_the_mimic_finger():
    mech = us.load("panda")
    q0 = mech.reference_q()
    for k, v in enumerate([0.1, -0.4, 0.2, -2.0, 0.1, 1.6, 0.5]):
        mech.set_joint_value(q0, f"panda_joint{k + 1}", v)
    mech.set_joint_value(q0, "panda_finger_joint1", 0.02)
    m0 = fk(mech, q0).oMf[mech.model.getFrameId("panda_hand")]
    target = pin.SE3(m0.rotation @ rpy_matrix(0.0, 0.02, -0.03), m0.translation + [0.02, 0, 0])
    conf = mech.assemble(q=q0, pose=target)
    got = fk(mech, conf.q).oMf[mech.model.getFrameId("panda_hand")]
    np.testing.assert_allclose(got.homogeneous, target.homogeneous, atol=1e-8)
    f1 = mech.joint_value(conf.q, "panda_finger_joint1")
    assert mech.joint_value(conf.q, "panda_finger_joint2") == pytest.approx(f1, abs=1e-15)


# -- closure equations vs finite differences ----------------------------------------------------
def central_differences(f, model, q, h=1e-6):
    cols = []
    for k in range(model.nv):
        dq = np.zeros(model.nv)
        dq[k] = h
        cols.append((f(pin.integrate(model, q, dq)) - f(pin.integrate(model, q, -dq))) / (2 * h))
    return np.array(cols).T


COUNTS = {"fixed": 6, "revolute": 5, "continuous": 5, "prismatic": 5, "cylindrical": 4,
          "universal": 4, "spherical": 3, "planar": 3}
PAIRS = [("fixed", "planar"), ("revolute", "universal"), ("continuous", "spherical"),
         ("prismatic", "cylindrical"), ("cylindrical", "revolute"), ("universal", "fixed"),
         ("spherical", "prismatic"), ("planar", "continuous")]


@pytest.mark.parametrize(("t1", "t2"), PAIRS)
def test_closure_equations_jacobian_matches_central_differences(t1, t2):
    mech = us.Mechanism.from_urdf_string(two_chain_loop(t1, second=t2))
    rng = np.random.default_rng(100 + PAIRS.index((t1, t2)))
    target = pin.SE3(rpy_matrix(0.1, -0.2, 0.3), np.array([0.1, 0.2, 0.5]))
    for _ in range(2):
        q = pin.neutral(mech.model)
        for name in mech.joint_names:
            mech.set_joint_value(q, name, rng.uniform(-1.0, 1.0))
        eq = closure_equations(mech, q, target)
        assert eq.slices == {"L": slice(0, COUNTS[t1]),
                             "L2": slice(COUNTS[t1], COUNTS[t1] + COUNTS[t2]),
                             "pose": slice(COUNTS[t1] + COUNTS[t2], COUNTS[t1] + COUNTS[t2] + 6)}
        assert eq.jacobian.shape == (COUNTS[t1] + COUNTS[t2] + 6, mech.model.nv)
        fd = central_differences(lambda x: closure_equations(mech, x, target).residual,
                                 mech.model, q)
        np.testing.assert_allclose(eq.jacobian, fd, atol=1e-7 * max(1.0, np.abs(fd).max()))


def test_closure_equations_without_loops():
    text = robot(link("base"), link("a"), joint("J", "revolute", "base", "a", axis="0 0 1"))
    mech = us.Mechanism.from_urdf_string(text)
    eq = closure_equations(mech, mech.reference_q())
    assert eq.residual.shape == (0,) and eq.jacobian.shape == (0, 1) and eq.slices == {}


def test_pose_residual_is_the_platform_offset():
    # Platform a at (1, 0, 0) at J = 0; target (1, 0, 0.2), not rotated: the position rows are
    # the platform seen from the target frame, (0, 0, -0.2); the angular rows are zero.
    text = robot(link("base"), link("a"),
                 joint("J", "revolute", "base", "a", xyz="1 0 0", axis="0 0 1"),
                 '<mechanism base="base" platform="a"/>')
    mech = us.Mechanism.from_urdf_string(text)
    eq = closure_equations(mech, mech.reference_q(), pin.SE3(np.eye(3), np.array([1, 0, 0.2])))
    np.testing.assert_allclose(eq.residual, [0, 0, -0.2, 0, 0, 0], atol=1e-15)


# -- single-DOF models (nv = 1) -----------------------------------------------------------------
def test_one_joint_model_with_a_loop_assembles():
    # base -J (rev z at 0)- arm ; revolute loop (axis z) between arm at (1,0,0) and base at
    # (1,0,0): closed at J = 0 only, as the arm's end must sit at (1, 0, 0).
    text = robot(link("base"), link("arm"),
                 joint("J", "revolute", "base", "arm", axis="0 0 1"),
                 loop_joint("L", "revolute", "arm", "base", xyz1="1 0 0", xyz2="1 0 0",
                            axis="0 0 1"),
                 '<mechanism base="base"/>')
    mech = us.Mechanism.from_urdf_string(text)
    conf = mech.assemble(q=[0.3])
    assert abs(conf.q[0]) < 1e-9
    assert conf.residual < us.ASSEMBLY_TOL * mech.length


# -- options ------------------------------------------------------------------------------------
def test_hold_keeps_further_joints():
    mech = us.load("fourbar")
    q = mech.reference_q()
    mech.set_joint_value(q, "RA", 0.2)
    conf = mech.assemble(q=q, hold=["RA"])
    assert mech.joint_value(conf.q, "RA") == 0.2
    assert_loops_closed(mech, conf.q)


def test_assembly_converges_to_the_nearest_mode():
    """From the drawn crank-rocker (C above AD), a small crank change stays on that branch."""
    mech = us.load("fourbar")
    conf = mech.assemble(actuators=[0.05])
    c = fk(mech, conf.q).oMf[mech.model.getFrameId("rocker")].translation
    assert c[1] > 0


def test_configuration_to_dict():
    mech = us.load("fourbar")
    d = mech.assemble(actuators=[0.1]).to_dict()
    assert set(d) == {"q", "residual", "residuals", "iterations", "pose_deviation",
                      "pose_target", "actuator_deviation", "pose_held", "note"}
    assert len(d["q"]) == 3 and set(d["residuals"]) == {"RD"}
    assert d["pose_deviation"] is None and d["pose_target"] is None  # not assembled to a pose
    assert d["pose_held"] is None


def test_pose_forms():
    m = pose_se3((0.1, 0.2, 0.3, 0.4, -0.5, 0.6))
    np.testing.assert_allclose(m.rotation, rpy_matrix(0.4, -0.5, 0.6), atol=1e-14)
    np.testing.assert_allclose(m.translation, [0.1, 0.2, 0.3])
    h = np.eye(4)
    h[:3, 3] = [1, 2, 3]
    np.testing.assert_allclose(pose_se3(h).translation, [1, 2, 3])
    se3 = pin.SE3.Random()
    assert pose_se3(se3) is se3


# -- bad inputs ---------------------------------------------------------------------------------
def unreachable_fourbar() -> us.Mechanism:
    """Links 0.2 + 0.3 + 0.3 = 0.8 cannot span the 2.0 between the ground pivots."""
    text = robot(link("ground"), link("crank"), link("coupler"), link("rocker"),
                 joint("RA", "revolute", "ground", "crank", axis="0 0 1"),
                 joint("RB", "revolute", "crank", "coupler", xyz="0.2 0 0", axis="0 0 1"),
                 joint("RC", "revolute", "coupler", "rocker", xyz="0 0.3 0", axis="0 0 1"),
                 loop_joint("RD", "revolute", "rocker", "ground", xyz1="-0.3 0 0",
                            xyz2="2.0 0 0", axis="0 0 1"),
                 '<mechanism base="ground"/>', '<actuator joint="RA"/>')
    return us.Mechanism.from_urdf_string(text, source="far.urdf")


def test_unreachable_loop_raises_with_per_loop_residuals():
    mech = unreachable_fourbar()
    with pytest.raises(us.AssemblyError,
                       match=r"far\.urdf: cannot close loop 'RD': residual .* iterations") as info:
        mech.assemble()
    err = info.value
    assert set(err.residuals) == {"RD"}
    # Every configuration leaves the rocker end at least 2.0 - 0.8 = 1.2 from D.
    assert err.residuals["RD"] >= 1.2 - 1e-9
    # ... and the solver got closer than the drawn |(-0.1, 0.3) - (2, 0)| = 2.12.
    assert err.residuals["RD"] < 2.0
    assert err.iterations >= 1


def test_unreachable_pose_names_the_pose():
    mech = us.load("3rrr")
    with pytest.raises(us.AssemblyError, match="cannot reach the pose") as info:
        mech.assemble(pose=(0.02, 0.01, 0.5, 0, 0, 0.2))  # a planar mechanism cannot lift
    assert info.value.residuals["pose"] > 0.4


def test_wrong_q_length():
    mech = us.load("fourbar")
    with pytest.raises(us.UsageError, match=r"q has 2 values; this model needs 3 \(joints: RA,"
                                            r" RB, RC\)"):
        mech.assemble(q=[0.0, 0.0])


def test_nan_in_q():
    mech = us.load("fourbar")
    with pytest.raises(us.UsageError, match="q must be finite"):
        mech.assemble(q=[0.0, np.nan, 0.0])


def test_pose_with_nan():
    mech = us.load("3rps")
    with pytest.raises(us.UsageError, match="pose must be finite"):
        mech.assemble(pose=(0, 0, np.nan, 0, 0, 0))


def test_pose_wrong_shape():
    mech = us.load("3rps")
    with pytest.raises(us.UsageError, match=r"pose must be 6 numbers x y z roll pitch yaw, got"
                                            r" shape \(3,\)"):
        mech.assemble(pose=(0, 0, 0.35))


def test_wrong_number_of_actuator_values():
    mech = us.load("fourbar")
    with pytest.raises(us.UsageError, match="2 actuator values given; the actuated joints are RA"):
        mech.assemble(actuators=[0.1, 0.2])


def test_actuator_mapping_with_unknown_joint():
    mech = us.load("fourbar")
    with pytest.raises(us.UsageError, match="unknown or mimic joint 'RX'; free joints are: RA,"):
        mech.assemble(actuators={"RX": 0.1})


def test_actuator_value_nan():
    mech = us.load("fourbar")
    with pytest.raises(us.UsageError, match="actuator value for 'RA' must be finite"):
        mech.assemble(actuators=[np.nan])


def test_module_level_assemble_is_the_method():
    mech = us.load("fourbar")
    np.testing.assert_allclose(us.assemble(mech, actuators=[0.1]).q,
                               mech.assemble(actuators=[0.1]).q)


def test_hold_unknown_joint():
    mech = us.load("fourbar")
    with pytest.raises(us.UsageError, match="cannot hold unknown or mimic joint 'RZ'; free"
                                            " joints are: RA, RB, RC"):
        mech.assemble(hold=["RZ"])


def test_pose_matrix_that_is_not_rigid():
    mech = us.load("3rps")
    for bad in (np.ones((4, 4)), np.diag([1.0, 1.0, -1.0, 1.0]), 2 * np.eye(4)):
        with pytest.raises(us.UsageError, match="a 4x4 pose must be a rigid transform"):
            mech.assemble(pose=bad)


# -- the platform pose and poses off the platform's motion ------------------------------------
# A pose typed to 8 significant digits is off a lower-mobility platform's motion by the rounding
# of its blocked coordinates. Assembly meets the free coordinates exactly and reports the rest
# as pose_deviation, accepted up to POSE_TOL × L; each expected value is derived here.
def sig8(values) -> np.ndarray:
    return np.array([float(f"{v:.8g}") for v in values])


def test_platform_pose_and_xyzrpy_are_the_forward_kinematics():
    mech = us.load("3rps")
    xyz, rpy = _3rps_pose(0.3712345678901, 0.2712345678901, -0.1812345678901)
    state = mech.assemble(pose=(*xyz, *rpy))
    h = mech.platform_pose(state)
    m = fk(mech, state.q).oMf[mech.model.getFrameId(mech.platform)]
    assert h.shape == (4, 4)
    np.testing.assert_allclose(h[:3, 3], m.translation, atol=1e-15)
    np.testing.assert_allclose(h[:3, :3], m.rotation, atol=1e-15)
    np.testing.assert_array_equal(h[3], [0, 0, 0, 1])
    p = mech.platform_xyzrpy(state.q)
    assert p.shape == (6,)
    np.testing.assert_allclose(p[:3], xyz, atol=1e-12)
    np.testing.assert_allclose(rpy_matrix(*p[3:]), m.rotation, atol=1e-14)  # Rz Ry Rx
    np.testing.assert_allclose(p[3:], rpy, atol=1e-12)
    with pytest.raises(us.UsageError, match="no platform"):
        us.load("fourbar").platform_pose(us.load("fourbar").reference_q())


@pytest.mark.parametrize("name", ["3rps", "3rrr", "6ups", "agileeye"])
def test_pose_of_an_assembled_state_round_trips(name):
    mech = us.load(name)
    q0 = mech.reference_q()
    deltas = [0.0123456789, -0.0213456, 0.017654321, 0.011, -0.012, 0.013]
    state = mech.assemble(actuators=[mech.joint_value(q0, a) + deltas[k]
                                     for k, a in enumerate(mech.actuators)])
    for pose in (mech.platform_xyzrpy(state), mech.platform_pose(state)):
        back = mech.assemble(q=q0, pose=pose)
        np.testing.assert_allclose(pin.difference(mech.model, state.q, back.q), 0, atol=1e-9)
        assert back.pose_deviation <= us.ASSEMBLY_TOL * mech.length


def test_3rps_pose_typed_to_8_digits_meets_z_roll_pitch_exactly():
    # Free: z, roll, pitch; x, y, yaw follow from t_i . A_i = 0 (_3rps_pose, derived above).
    mech = us.load("3rps")
    xyz, rpy = _3rps_pose(0.3712345678901, 0.4712345678901, -0.3812345678901)
    state = mech.assemble(pose=(*xyz, *rpy))
    target = sig8(mech.platform_xyzrpy(state))
    got = mech.assemble(q=state.q, pose=target)
    length = mech.length
    p = mech.platform_xyzrpy(got)
    np.testing.assert_allclose(p[[2, 3, 4]], target[[2, 3, 4]], atol=1e-12 * length)
    # The blocked coordinates are those of the motion at the rounded z, roll, pitch ...
    ref_xyz, ref_rpy = _3rps_pose(*target[[2, 3, 4]])
    np.testing.assert_allclose(p[[0, 1, 5]], [ref_xyz[0], ref_xyz[1], ref_rpy[2]], atol=1e-12)
    # ... and the deviation is how far the typed x, y, yaw are from them (angles times L).
    off = np.array([ref_xyz[0] - target[0], ref_xyz[1] - target[1],
                    length * (ref_rpy[2] - target[5])])
    assert got.pose_deviation == pytest.approx(np.linalg.norm(off), rel=1e-3)
    # Above the closure tolerance (the old exact-pose solver failed here), below the limit.
    assert us.ASSEMBLY_TOL * length < got.pose_deviation < POSE_TOL * length
    assert_loops_closed(mech, got.q)
    assert got.to_dict()["pose_deviation"] == got.pose_deviation


# The limit is POSE_TOL relative to L: in length units for a position (1e-6 L), in rad for an
# angle (an angle times L is a length, so the same relative limit is 1e-6 rad).
@pytest.mark.parametrize(("coord", "text"), [
    (0, "x is off the platform's motion by 0.01 (limit 1e-06 L = "),
    (1, "y is off the platform's motion by 0.01 (limit 1e-06 L = "),
    (5, "yaw is off the platform's motion by 0.01 rad (limit 1e-06 rad)")])
def test_3rps_blocked_coordinate_off_by_1e_2_is_named(coord, text):
    mech = us.load("3rps")
    xyz, rpy = _3rps_pose(0.3712345678901, 0.4712345678901, -0.3812345678901)
    target = np.array([*xyz, *rpy])
    target[coord] += 1e-2
    with pytest.raises(us.AssemblyError, match=re.escape(text) + r".*; the"
                       r" platform moves in z, roll, pitch here \(name only z, roll, pitch and"
                       r" the others follow the motion\)$") as info:
        mech.assemble(pose=target)
    assert info.value.residuals["pose"] == pytest.approx(1e-2 * (mech.length if coord == 5
                                                                 else 1.0), rel=1e-6)


def test_3rrr_pose_off_its_plane_by_rounding_is_met_in_the_plane():
    # Planar: free x, y, yaw; z, roll, pitch are 0 on the motion. Typed to 8 digits they are
    # exact, so an off-plane z = 4e-9 (rounding of a typed height) plays the blocked rounding.
    mech = us.load("3rrr")
    state = mech.assemble(pose=(0.0212345678901, 0.0112345678901, 0, 0, 0, 0.2312345678901))
    target = sig8(mech.platform_xyzrpy(state))
    exact = mech.assemble(q=state.q, pose=target)
    np.testing.assert_allclose(mech.platform_xyzrpy(exact), target, atol=1e-12 * mech.length)
    assert exact.pose_deviation <= us.ASSEMBLY_TOL * mech.length
    target[2] = 4e-9
    got = mech.assemble(q=state.q, pose=target)
    p = mech.platform_xyzrpy(got)
    np.testing.assert_allclose(p[[0, 1, 5]], target[[0, 1, 5]], atol=1e-12 * mech.length)
    assert abs(p[2]) < 1e-15 and abs(p[3]) < 1e-15 and abs(p[4]) < 1e-15
    assert got.pose_deviation == pytest.approx(4e-9, rel=1e-6)


@pytest.mark.parametrize(("coord", "name"), [(2, "z"), (3, "roll"), (4, "pitch")])
def test_3rrr_blocked_coordinate_off_by_1e_2_is_named(coord, name):
    mech = us.load("3rrr")
    target = np.array([0.0212345678901, 0.0112345678901, 0, 0, 0, 0.2312345678901])
    target[coord] += 1e-2
    with pytest.raises(us.AssemblyError, match=rf"3rrr: cannot reach the pose: {name} is off"
                       r" the platform's motion by 0\.01.*; the platform moves in x, y, yaw here"):
        mech.assemble(pose=target)


def test_free_coordinates_out_of_reach_are_refused_however_close():
    # 3-RRR limb 1 stretched at x* = rb - rp - (l1 + l2) = -0.22 (y = yaw = 0): x is free, so
    # 1e-7 beyond it (below the limit 1e-6 L) is still out of the workspace, not a deviation.
    mech = us.load("3rrr")
    assert mech.assemble(pose=(-0.22 + 1e-4, 0, 0, 0, 0, 0)).pose_deviation < 1e-12
    with pytest.raises(us.AssemblyError, match=r"x is out of the platform's reach by 1e-07"):
        mech.assemble(pose=(-0.22 - 1e-7, 0, 0, 0, 0, 0))


# Planar 5-bar, platform = distal link 1 with its frame at P (models/fivebar/README.md): A1 =
# (-0.1, 0), l1 = 0.2, l2 = 0.25, drawn P0 = (0.03, 0.3); elbow 1 (+1) puts B1 left of A1 -> P.
# Free: x, y (P); yaw = angle(P - B1) - angle(P0 - B1(P0)) follows.
FIVEBAR_A1, FIVEBAR_L1, FIVEBAR_L2, FIVEBAR_P0 = np.array([-0.1, 0.0]), 0.2, 0.25, (0.03, 0.3)
needs_fivebar = pytest.mark.skipif("fivebar" not in BUNDLED, reason="no fivebar model")


def fivebar_yaw(x: float, y: float) -> float:
    def b1(p):
        d = np.linalg.norm(p - FIVEBAR_A1)
        a = (FIVEBAR_L1**2 - FIVEBAR_L2**2 + d**2) / (2 * d)
        u = (p - FIVEBAR_A1) / d
        return FIVEBAR_A1 + a * u + math.sqrt(FIVEBAR_L1**2 - a**2) * np.array([-u[1], u[0]])

    def ang(v):
        return math.atan2(v[1], v[0])

    p, p0 = np.array([x, y]), np.array(FIVEBAR_P0)
    return ang(p - b1(p)) - ang(p0 - b1(p0))


@needs_fivebar
def test_fivebar_pose_typed_to_8_digits_meets_the_point_exactly():
    mech = us.load("fivebar")
    x, y = 0.0412345678901, 0.2912345678901
    state = mech.assemble(pose=(x, y, 0, 0, 0, fivebar_yaw(x, y)))
    target = sig8(mech.platform_xyzrpy(state))
    got = mech.assemble(q=state.q, pose=target)
    p = mech.platform_xyzrpy(got)
    np.testing.assert_allclose(p[:2], target[:2], atol=1e-12 * mech.length)
    assert p[5] == pytest.approx(fivebar_yaw(*target[:2]), abs=1e-12)
    off = mech.length * abs(fivebar_yaw(*target[:2]) - target[5])
    assert got.pose_deviation == pytest.approx(off, rel=1e-3)
    assert us.ASSEMBLY_TOL * mech.length < got.pose_deviation < POSE_TOL * mech.length
    target[5] += 1e-2
    with pytest.raises(us.AssemblyError, match=r"yaw is off the platform's motion by 0\.01 rad"
                       r" .*; the platform moves in x, y here"):
        mech.assemble(q=state.q, pose=target)
