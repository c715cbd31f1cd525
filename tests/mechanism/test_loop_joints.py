"""Tests of urdfscrew.mechanism.loop_joints: closure residuals, their Jacobians, loop-joint screws.

Residuals are checked on frames displaced by hand along / across each joint's freedom, the
Jacobians against central differences along ``pin.integrate``, and the screws against lines and
couples built from the frames in the test.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdf_builders import (
    cvec,
    lvec,
    rot_axis,
    rpy_matrix,
    same_span,
    two_chain_loop,
)
from urdfscrew.formats.mechanism_format import LOOP_JOINT_TYPES, LoopJointSpec
from urdfscrew.mechanism import loop_joints as lj_mod

#: Closure equations per type (6 minus the joint's degrees of freedom).
COUNTS = {"fixed": 6, "revolute": 5, "continuous": 5, "prismatic": 5, "cylindrical": 4,
          "universal": 4, "spherical": 3, "planar": 3}

AXIS = np.array([0.2, -0.3, 0.9]) / np.linalg.norm([0.2, -0.3, 0.9])
# A second axis perpendicular to AXIS (universal joints are drawn with perpendicular axes).
AXIS2 = np.cross(AXIS, [1.0, 0.0, 0.0])
AXIS2 /= np.linalg.norm(AXIS2)


def spec(t: str, axis=AXIS, axis2=AXIS2) -> LoopJointSpec:
    needs_axis = t not in ("fixed", "spherical")
    return LoopJointSpec("L", t, "l1", (0, 0, 0), (0, 0, 0), "l2", (0, 0, 0), (0, 0, 0),
                         tuple(axis) if needs_axis else None,
                         tuple(axis2) if t == "universal" else None)


def perp_pair(a):
    """Two unit vectors completing a to an orthonormal basis (built here, not by triad)."""
    helper = np.array([0.0, 1.0, 0.0]) if abs(a[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    b = np.cross(a, helper)
    b /= np.linalg.norm(b)
    return b, np.cross(a, b)


M1 = pin.SE3(rpy_matrix(0.4, -0.7, 1.1), np.array([0.3, -0.2, 0.5]))
LENGTH = 0.7


def res(t, d: pin.SE3, **kw) -> np.ndarray:
    """Residual of a type-t joint whose F2 is F1 displaced by d (in F1 coordinates)."""
    return lj_mod.residual(spec(t, **kw), M1, M1 * d, LENGTH)


def rot(axis, angle) -> pin.SE3:
    return pin.SE3(rot_axis(axis, angle), np.zeros(3))


def trans(v) -> pin.SE3:
    return pin.SE3(np.eye(3), np.asarray(v, dtype=float))


# -- equation counts ----------------------------------------------------------------------------
def test_equation_counts():
    assert lj_mod.EQUATIONS == COUNTS
    assert set(COUNTS) == set(LOOP_JOINT_TYPES)
    assert [COUNTS[t] for t in ("fixed", "revolute", "continuous", "prismatic", "cylindrical",
                                "universal", "spherical", "planar")] == [6, 5, 5, 5, 4, 4, 3, 3]


@pytest.mark.parametrize("t", sorted(COUNTS))
def test_residual_length_and_screw_count(t):
    assert res(t, pin.SE3.Identity()).shape == (COUNTS[t],)
    assert len(lj_mod.joint_screws(spec(t), M1, M1)) == 6 - COUNTS[t]


# -- helpers ------------------------------------------------------------------------------------
def test_triad_is_right_handed_orthonormal_with_a_along_the_axis():
    for axis in ([0, 0, 1], [1, 0, 0], [0, -2, 0], AXIS, [1, 1, 1]):
        a, b, c = lj_mod.triad(np.asarray(axis, dtype=float))
        m = np.vstack([a, b, c])
        np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-14)
        np.testing.assert_allclose(np.cross(a, b), c, atol=1e-14)
        np.testing.assert_allclose(a, np.asarray(axis) / np.linalg.norm(axis), atol=1e-14)


def test_placement_follows_urdf_rpy():
    m = lj_mod.placement((0.1, 0.2, 0.3), (0.3, -0.5, 1.2))
    np.testing.assert_allclose(m.rotation, rpy_matrix(0.3, -0.5, 1.2), atol=1e-14)
    np.testing.assert_allclose(m.translation, [0.1, 0.2, 0.3])


# -- closure semantics --------------------------------------------------------------------------
B, C = perp_pair(AXIS)
N3 = np.cross(AXIS, AXIS2)  # universal: the direction the cross does not allow to turn about


def free_moves(t):
    """Displacements of F2 (in F1) along the joint's freedom: the residual must vanish."""
    a = AXIS
    moves = {
        "fixed": [pin.SE3.Identity()],
        "revolute": [rot(a, 0.3), rot(a, -1.2), rot(a, 2.5)],
        "prismatic": [trans(0.4 * a), trans(-1.5 * a)],
        "cylindrical": [rot(a, 0.8) * trans(0.3 * a), trans(-0.2 * a) * rot(a, -2.0)],
        "universal": [rot(a, 0.5) * rot(AXIS2, -0.9), rot(a, -1.3) * rot(AXIS2, 0.4),
                      rot(a, 0.7)],
        "spherical": [rot([1, 2, 3], 0.9), rot(B, -2.0), rot(a, 1.0)],
        "planar": [trans(0.3 * B - 0.7 * C) * rot(a, 1.1), rot(a, -0.4) * trans(0.2 * C)],
    }
    moves["continuous"] = moves["revolute"]
    return moves[t]


def blocked_moves(t):
    """(displacement, |residual| by hand) across the freedom (angular rows are times L)."""
    a, d, g = AXIS, 0.05, 0.1
    tr = [(trans(d * v), d) for v in (a, B, C)]
    ro = [(rot(v, g), LENGTH * g) for v in (a, B, C)]
    moves = {
        "fixed": tr + ro,
        "revolute": tr + ro[1:],
        "prismatic": tr[1:] + ro,
        "cylindrical": tr[1:] + ro[1:],
        # universal: |a . R a2| = sin g for a rotation g about a x a2 (a . a2 = 0).
        "universal": tr + [(rot(N3, g), LENGTH * np.sin(g))],
        "spherical": tr,
        "planar": tr[:1] + ro[1:],
    }
    moves["continuous"] = moves["revolute"]
    return moves[t]


@pytest.mark.parametrize("t", sorted(COUNTS))
def test_residual_vanishes_along_the_freedom(t):
    for d in free_moves(t):
        np.testing.assert_allclose(res(t, d), 0.0, atol=1e-12)


@pytest.mark.parametrize("t", sorted(COUNTS))
def test_residual_measures_motion_across_the_freedom(t):
    for d, expected in blocked_moves(t):
        assert np.linalg.norm(res(t, d)) == pytest.approx(expected, rel=1e-9)


def test_revolute_residual_components_by_hand():
    # Rotation g about B: w = g B; the rows are (p ; L b.w, L c.w) with (b, c) from triad.
    _, b, c = lj_mod.triad(AXIS)
    r = res("revolute", rot(B, 0.1) * trans([0.01, 0.02, 0.03]))
    np.testing.assert_allclose(r[:3], rot_axis(B, 0.1) @ [0.01, 0.02, 0.03], atol=1e-14)
    np.testing.assert_allclose(r[3:], LENGTH * 0.1 * np.array([b @ B, c @ B]), atol=1e-14)


def test_residual_is_independent_of_the_common_placement():
    d = rot(B, 0.2) * trans([0.1, -0.05, 0.02])
    for t in COUNTS:
        other = pin.SE3(rpy_matrix(-1.0, 0.2, 2.9), np.array([-1.0, 4.0, 2.0]))
        np.testing.assert_allclose(lj_mod.residual(spec(t), other, other * d, LENGTH),
                                   res(t, d), atol=1e-12)


# -- loop-joint screws --------------------------------------------------------------------------
R1 = M1.rotation
P1 = M1.translation


def screw_rows(t, m2=None):
    out = lj_mod.joint_screws(spec(t), M1, M1 if m2 is None else m2)
    return [lab for lab, _ in out], np.array([s.vector for _, s in out]).reshape(-1, 6)


def test_fixed_has_no_screws():
    assert screw_rows("fixed")[0] == []


@pytest.mark.parametrize("t", ["revolute", "continuous"])
def test_revolute_screw_is_the_axis_line_through_the_frame(t):
    labels, rows = screw_rows(t)
    assert labels == ["L"]
    np.testing.assert_allclose(rows[0], lvec(R1 @ AXIS, P1), atol=1e-14)


def test_prismatic_screw_is_a_couple_along_the_axis():
    labels, rows = screw_rows("prismatic")
    assert labels == ["L"]
    np.testing.assert_allclose(rows[0], cvec(R1 @ AXIS), atol=1e-14)


def test_cylindrical_screws():
    labels, rows = screw_rows("cylindrical")
    assert labels == ["L[R]", "L[P]"]
    np.testing.assert_allclose(rows, [lvec(R1 @ AXIS, P1), cvec(R1 @ AXIS)], atol=1e-14)


def test_universal_screws_are_two_lines_through_the_centre():
    # F2 turned about the first axis: the second axis is taken in F2 (it moved with link2).
    m2 = M1 * rot(AXIS, 0.6)
    labels, rows = screw_rows("universal", m2)
    assert labels == ["L[1]", "L[2]"]
    a2_world = R1 @ rot_axis(AXIS, 0.6) @ AXIS2
    np.testing.assert_allclose(rows, [lvec(R1 @ AXIS, P1), lvec(a2_world, P1)], atol=1e-14)


def test_spherical_screws_are_three_lines_through_the_centre():
    labels, rows = screw_rows("spherical")
    assert labels == ["L[x]", "L[y]", "L[z]"]
    np.testing.assert_allclose(rows, [lvec(e, P1) for e in np.eye(3)], atol=1e-14)


def test_planar_screws_two_couples_in_the_plane_and_the_normal_line():
    labels, rows = screw_rows("planar")
    assert labels == ["L[Tb]", "L[Tc]", "L[R]"]
    n = R1 @ AXIS
    for row in rows[:2]:
        assert np.allclose(row[:3], 0) and abs(row[3:] @ n) < 1e-14
    np.testing.assert_allclose(rows[2], lvec(n, P1), atol=1e-14)
    assert same_span(rows[:2], [cvec(R1 @ B), cvec(R1 @ C)])


@pytest.mark.parametrize("t", sorted(COUNTS))
def test_screws_are_the_velocities_the_residual_allows(t):
    """Each screw, applied to link2 for a short time, keeps the residual zero to first order.

    A world twist (ω ; v_O) moves F2 to exp(ε twist) M2; the residual must stay O(ε²).
    """
    eps = 1e-6
    for _, s in lj_mod.joint_screws(spec(t), M1, M1):
        motion = pin.Motion(s.s0, s.s)  # Pinocchio is linear first
        m2 = pin.exp6(motion * eps) * M1
        assert np.linalg.norm(lj_mod.residual(spec(t), M1, m2, LENGTH)) < 1e-10


# -- Jacobians vs finite differences ------------------------------------------------------------
def random_q(mech: us.Mechanism, rng) -> np.ndarray:
    q = pin.neutral(mech.model)
    for name in mech.joint_names:
        mech.set_joint_value(q, name, rng.uniform(-1.0, 1.0))
    return q


def residual_at(mech, q):
    mech.update(q)
    m1, m2 = mech.loop_frames(0)
    return lj_mod.residual(mech.loop_joints[0], m1, m2, mech.length)


def jacobian_at(mech, q):
    mech.update(q)
    f1, f2 = mech.loop_frame_ids(0)
    j1 = pin.getFrameJacobian(mech.model, mech.data, f1, pin.ReferenceFrame.LOCAL)
    j2 = pin.getFrameJacobian(mech.model, mech.data, f2, pin.ReferenceFrame.LOCAL)
    m1, m2 = mech.loop_frames(0)
    return lj_mod.residual_and_jacobian(mech.loop_joints[0], m1, m2, j1, j2, mech.length)


def central_differences(f, model, q, h=1e-6):
    cols = []
    for k in range(model.nv):
        dq = np.zeros(model.nv)
        dq[k] = h
        cols.append((f(pin.integrate(model, q, dq)) - f(pin.integrate(model, q, -dq))) / (2 * h))
    return np.array(cols).T


@pytest.mark.parametrize("t", sorted(COUNTS))
def test_residual_jacobian_matches_central_differences(t):
    mech = us.Mechanism.from_urdf_string(two_chain_loop(t))
    assert mech.model.nq == 7 and mech.model.nv == 6  # the continuous joint has nq 2
    rng = np.random.default_rng(1234 + sorted(COUNTS).index(t))
    for _ in range(3):
        q = random_q(mech, rng)
        mech.update(q)
        m1, m2 = mech.loop_frames(0)
        angle = np.linalg.norm(pin.log3((m1.inverse() * m2).rotation))
        assert angle < 3.0  # away from the log's cut at pi
        r, jac = jacobian_at(mech, q)
        np.testing.assert_allclose(r, residual_at(mech, q), atol=1e-15)
        assert jac.shape == (COUNTS[t], 6)
        fd = central_differences(lambda x: residual_at(mech, x), mech.model, q)
        np.testing.assert_allclose(jac, fd, atol=1e-7 * max(1.0, np.abs(fd).max()))
