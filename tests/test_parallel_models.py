"""The 3prrr and agileeye bundled models against their hand derivations (models/*/README.md)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us

# 3prrr defaults (models/3prrr/README.md): l1 = 0.15, l2 = 0.3.
L1, L2 = 0.15, 0.3
#: Limb 1 is stretched on the path (0, t, 0) at t* = sqrt(l2^2 + 2 l1 l2) - l2.
T_STAR = math.sqrt(L2**2 + 2 * L1 * L2) - L2
LIMB1 = ("P1", "R1_slider", "R1_elbow", "R1_platform")


@pytest.fixture(scope="module")
def prrr():
    return us.load("3prrr")


@pytest.fixture(scope="module")
def eye():
    return us.load("agileeye")


def _limb_orders(mech, state):
    return [mech.limb_motion(state, k).order for k in range(3)]


def _platform(mech, state):
    pin.framesForwardKinematics(mech.model, mech.data, state.q)
    return mech.data.oMf[mech.model.getBodyId("platform")]


# ---------------------------------------------------------------- 3prrr

def test_3prrr_reference(prrr):
    m = us.analyse(prrr).mobility
    assert (m.dof, m.translations, m.rotations) == (3, 3, 0)
    assert m.lie_closed
    assert m.constraint_order == 3          # couples perpendicular to x, y, z: all couples
    assert m.redundant_constraints == 3     # 3 limbs x 2 couples - 3
    assert [lb.motion.order for lb in m.limbs] == [4, 4, 4]      # P + three parallel R
    assert [lb.constraint.order for lb in m.limbs] == [2, 2, 2]  # couples perpendicular to e_i
    assert m.locked_dof == 0


def test_3prrr_t_star_closed_form():
    assert T_STAR == pytest.approx((math.sqrt(2) - 1) * L2, abs=1e-15)  # l2 = 2 l1
    # limb 3 stretches later on the same path
    assert math.sqrt(L1**2 + 2 * L1 * L2) - L1 > T_STAR


def test_3prrr_just_before_the_stretch_limb1_keeps_its_4_motions(prrr):
    near = prrr.assemble(pose=[0, T_STAR - 1e-6, 0, 0, 0, 0])
    assert _limb_orders(prrr, near) == [4, 4, 4]
    # the bend angle, hence the smallest singular value of limb 1, goes like sqrt(t* - t)
    far = prrr.assemble(pose=[0, T_STAR - 1e-4, 0, 0, 0, 0])
    s_near = prrr.limb_motion(near, 0).singular_values[-1]
    s_far = prrr.limb_motion(far, 0).singular_values[-1]
    assert s_far / s_near == pytest.approx(10.0, rel=0.02)


def test_3prrr_stretched_limb1(prrr):
    """At t* the links of limb 1 are collinear: joint values from the README's closed form."""
    alpha = -math.acos(L1 / (L1 + L2))
    q = prrr.reference_q()
    for name, value in {"P1": 0.0, "R1_slider": alpha, "R1_elbow": math.pi / 2,
                        "R1_platform": -alpha - math.pi / 2}.items():
        prrr.set_joint_value(q, name, value)
    state = prrr.assemble(q=q, hold=LIMB1)
    plat = _platform(prrr, state)
    np.testing.assert_allclose(plat.translation, [0, T_STAR, 0], atol=1e-12)
    np.testing.assert_allclose(plat.rotation, np.eye(3), atol=1e-12)
    assert _limb_orders(prrr, state) == [3, 4, 4]
    r = us.analyse(prrr, state)
    m = r.mobility
    assert m.limbs[0].constraint.order == 3     # + a force along the stretched links
    assert m.constraint_order == 4
    assert (m.dof, m.translations, m.rotations) == (2, 2, 0)
    # the lost platform motion is the translation along the links u = (0, t* + l2, l1)/(l1 + l2)
    u = np.array([0.0, T_STAR + L2, L1]) / (L1 + L2)
    for tw in m.platform_motion.interpretable_basis():
        np.testing.assert_allclose(tw.s, 0, atol=1e-9)   # a translation (0 ; v)
        assert abs(np.dot(tw.s0, u)) < 1e-9
    assert r.singularity.inverse
    assert not r.singularity.direct


# ---------------------------------------------------------------- agileeye

def test_agileeye_reference(eye):
    m = us.analyse(eye).mobility
    assert (m.dof, m.translations, m.rotations) == (3, 0, 3)
    assert m.lie_closed
    assert m.constraint_order == 3          # all forces through the centre
    assert m.redundant_constraints == 6
    assert [lb.motion.order for lb in m.limbs] == [3, 3, 3]
    assert [lb.constraint.order for lb in m.limbs] == [3, 3, 3]
    assert m.locked_dof == 0


def test_agileeye_yaw_path_is_driven_by_actuator_3(eye):
    phi = 0.7
    state = eye.assemble(pose=[0, 0, 0, 0, 0, phi])
    # q = (0, phi, 0, 0, 0, phi, 0): R1_elbow and R3_base turn by phi
    np.testing.assert_allclose(state.q, [0, phi, 0, 0, 0, phi, 0], atol=1e-9)


def test_agileeye_just_before_the_singularity(eye):
    state = eye.assemble(pose=[0, 0, 0, 0, 0, math.pi / 2 - 1e-3])
    r = us.analyse(eye, state)
    assert [lb.motion.order for lb in r.mobility.limbs] == [3, 3, 3]
    assert r.mobility.dof == 3 and r.mobility.locked_dof == 0


@pytest.mark.parametrize("how", ["pose", "actuators"])
def test_agileeye_combined_singularity_at_yaw_90(eye, how):
    if how == "pose":
        state = eye.assemble(pose=[0, 0, 0, 0, 0, math.pi / 2])
    else:
        state = eye.assemble(actuators=[0, 0, math.pi / 2])
    # v1 = -x = -u1: limb 1 spans only the rotations about x and z
    r = us.analyse(eye, state)
    m = r.mobility
    assert [lb.motion.order for lb in m.limbs] == [2, 3, 3]
    assert m.limbs[0].constraint.order == 4    # forces through O + a couple along y
    assert m.constraint_order == 4
    assert (m.dof, m.translations, m.rotations) == (2, 0, 2)
    assert m.locked_dof == 1                   # rotation about x with the actuators locked
    assert r.singularity.inverse and r.singularity.direct
