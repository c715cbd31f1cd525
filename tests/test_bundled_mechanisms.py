"""Bundled 3prs and fivebar: mobility and singular configurations from the hand derivations.

Every expected value comes from the closed forms derived in models/3prs/README.md and
models/fivebar/README.md (own kinematics, not urdfscrew's analysis).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us


def q_of(mech, state) -> dict[str, float]:
    return dict(zip(mech.joint_names, (float(v) for v in state.q), strict=True))


def continued(mech, actuators, steps=5):
    """Assemble at ``actuators`` by continuation from the drawn configuration (same mode)."""
    state = None
    for k in range(1, steps + 1):
        vals = [k / steps * float(v) for v in actuators]
        state = mech.assemble(q=None if state is None else state.q, actuators=vals)
    return state


# --------------------------------------------------------------------------- 3prs
# Defaults rb = 0.3, rp = 0.15, h = 0.2, hence leg length l = 0.25 (README).
RB, RP, H = 0.3, 0.15, 0.2
L = math.hypot(RB - RP, H)
# With P2 = P3 = 0 the platform hinges about the fixed line A2 A3 (x = -rp/2, z = h, along y);
# A1 runs on the circle of radius 3 rp / 2 about G = (-rp/2, 0, h) and R1 = (rb, 0, P1).
HINGE = 1.5 * RP
GX = -RP / 2
# Fold (DKS): G, A1, R1 collinear, |G R1| = l + 3 rp / 2.
P1_FOLD = H - math.sqrt((L + HINGE) ** 2 - (RB - GX) ** 2)          # = 0.2 - 0.05 sqrt(34)
COS_FOLD = (RB - GX) / (L + HINGE)                                    # = 15 / 19
PITCH_FOLD = math.acos(COS_FOLD)
# The platform centre C lies rp / 2 from G along the median G -> A1.
POSE_FOLD = [GX + 0.5 * RP * COS_FOLD, 0.0, H - 0.5 * RP * math.sin(PITCH_FOLD), 0.0, PITCH_FOLD,
             0.0]
# IKS: leg 1 horizontal (A1 at the height of R1, a distance l inwards): cos(pitch) = 5 / 9.
COS_IKS = (RB - L - GX) / HINGE
P1_IKS = H + HINGE * math.sqrt(1.0 - COS_IKS**2)                      # = 0.2 + 0.05 sqrt(14)


@pytest.fixture(scope="module")
def prs():
    return us.load("3prs")


def test_3prs_closed_forms_of_the_readme():
    assert P1_FOLD == pytest.approx(0.2 - 0.05 * math.sqrt(34), abs=1e-15)
    assert COS_FOLD == pytest.approx(15 / 19, abs=1e-15)
    assert P1_IKS == pytest.approx(0.2 + 0.05 * math.sqrt(14), abs=1e-15)


def test_3prs_mobility_1t2r(prs):
    r = us.analyse(prs)
    m = r.mobility
    assert (m.dof, m.translations, m.rotations) == (3, 1, 2)
    assert m.constraint_order == 3          # three horizontal forces along t_i through A_i
    assert m.redundant_constraints == 0
    assert (m.mechanism, m.idle, m.grubler_kutzbach) == (3, 0, 3)
    assert m.lie_closed is False
    assert m.locked_dof == 0
    s = r.singularity
    assert not (s.direct or s.inverse or s.constraint)


def test_3prs_fold_is_a_direct_singularity(prs):
    # The fold pose (IK is regular there), reached exactly.
    state = prs.assemble(pose=POSE_FOLD)
    q = q_of(prs, state)
    assert [q["P1"], q["P2"], q["P3"]] == pytest.approx([P1_FOLD, 0.0, 0.0], abs=1e-9)
    s = us.analyse(prs, state, finite=False).singularity
    assert s.direct and not s.inverse and not s.constraint
    # Uncontrolled motion: rotation about the hinge line A2 A3.
    (mot,) = s.motions
    assert mot.pitch == pytest.approx(0.0, abs=1e-9)
    assert abs(mot.direction @ [0.0, 1.0, 0.0]) == pytest.approx(1.0, abs=1e-9)
    np.testing.assert_allclose(mot.point_nearest([0.0, 0.0, 0.0]), [GX, 0.0, H], atol=1e-9)


def test_3prs_actuator_line_reaches_the_fold(prs):
    # Along (P1, 0, 0): a hair before the fold the direct index is small and falls as
    # sqrt(distance) (a quadratic fold); past the fold the branch cannot be assembled.
    idx = [us.analyse(prs, continued(prs, [P1_FOLD + d, 0, 0]), finite=False)
           for d in (1e-4, 1e-6)]
    assert not idx[1].singularity.direct
    ratio = idx[0].singularity.indices["direct"] / idx[1].singularity.indices["direct"]
    assert 8.0 < ratio < 12.0                 # sqrt(1e-4 / 1e-6) = 10
    with pytest.raises(us.AssemblyError):
        prs.assemble(actuators=[P1_FOLD - 1e-4, 0, 0])


def test_3prs_leg_horizontal_is_an_inverse_singularity(prs):
    state = continued(prs, [P1_IKS, 0, 0])
    s = us.analyse(prs, state, finite=False).singularity
    assert s.inverse and s.lost == ("P1",)
    assert not s.direct and not s.constraint


def test_3prs_upside_down_horizontal_platform_is_a_constraint_singularity():
    # Reachable only if rb + rp <= l (README): rb = 0.2, rp = 0.1, h = 0.35. Upside down (roll pi),
    # centre (rp cos psi, -rp sin psi): a_i = 2 rp cos(psi + th_i), sum a_i = 0, so the three
    # horizontal constraint forces are coplanar and concurrent.
    mech = us.load("3prs", args={"rb": "0.2", "rp": "0.1", "h": "0.35"})
    psi, rp = 0.3, 0.1
    state = mech.assemble(pose=[rp * math.cos(psi), -rp * math.sin(psi), 0.25, math.pi, 0, psi])
    r = us.analyse(mech, state, finite=False)
    assert r.singularity.constraint and r.singularity.generic_constraint_order == 3
    assert r.mobility.constraint_order == 2


# ------------------------------------------------------------------------ fivebar
# Defaults base = 0.2, l1 = 0.2, l2 = 0.25, P = (0.03, 0.3), elbows out (README).
BASE, L1, L2, P0 = 0.2, 0.2, 0.25, np.array([0.03, 0.3])
A1, A2 = np.array([-BASE / 2, 0.0]), np.array([BASE / 2, 0.0])


def _elbow(a, p, m):
    """B with |B - a| = l1, |p - B| = l2; m = +1: left of a -> p."""
    d = p - a
    n = float(np.linalg.norm(d))
    along = (L1**2 - L2**2 + n**2) / (2 * n)
    off = math.sqrt(L1**2 - along**2)
    return a + (along * d + m * off * np.array([-d[1], d[0]])) / n


def _ang(v):
    return math.atan2(v[1], v[0])


B1, B2 = _elbow(A1, P0, +1), _elbow(A2, P0, -1)


def _rotations(a, b_moving, b_fixed, reach):
    """Actuator angles t (from the drawn value) at which |a + l1 e(alpha) - b_fixed| is the
    target of ``reach`` (law of cosines), both roots, a = the moving limb's base pivot."""
    d = a - b_fixed
    nd = float(np.linalg.norm(d))
    a0 = _ang(b_moving - a)
    if reach == "dks":            # |B1 B2| = 2 l2 (distal links aligned, P between)
        c = (4 * L2**2 - nd**2 - L1**2) / (2 * L1 * nd)
    else:                         # moving limb stretched: |B_fixed P| = l2, P = a + (l1+l2) e
        c = (L2**2 - nd**2 - (L1 + L2) ** 2) / (2 * (L1 + L2) * nd)
    return [(_ang(d) + s * math.acos(c) - a0 + math.pi) % (2 * math.pi) - math.pi
            for s in (1, -1)]


# Line R1_base = 0, R2_base = t: the fold (DKS) at t < 0, limb 2 stretched (IKS) at t > 0.
T_DKS = max(t for t in _rotations(A2, B2, B1, "dks") if t < 0)
T_IKS = min(t for t in _rotations(A2, B2, B1, "stretched") if t > 0)
# Line R2_base = 0, R1_base = t: limb 1 stretched at t < 0 (no singularity for this platform).
T_STRETCH1 = max(t for t in _rotations(A1, B1, B2, "stretched") if t < 0)


@pytest.fixture(scope="module")
def fivebar():
    return us.load("fivebar")


def test_fivebar_event_angles_of_the_readme():
    assert (T_DKS, T_IKS, T_STRETCH1) == pytest.approx((-0.60964, 1.14704, -1.01413), abs=1e-5)


def test_fivebar_mobility_1t1r(fivebar):
    r = us.analyse(fivebar)
    m = r.mobility
    # Platform = distal link 1: the 2-system of z-rotations about points of the line A1 B1.
    assert (m.dof, m.translations, m.rotations) == (2, 1, 1)
    assert m.constraint_order == 4
    assert m.redundant_constraints == 3     # limb 2's planar 3-system lies in limb 1's 4-system
    assert (m.mechanism, m.idle, m.grubler_kutzbach) == (2, 0, -1)
    assert m.lie_closed is False
    (t,) = [b for b in m.platform_motion.interpretable_basis() if b.kind == "couple"]
    u = (B1 - A1) / L1                      # the translation is perpendicular to A1 B1
    assert abs(t.direction @ [u[1], -u[0], 0.0]) == pytest.approx(1.0, abs=1e-9)


def test_fivebar_distal_links_aligned_is_a_direct_singularity(fivebar):
    b2 = A2 + L1 * np.array([math.cos(_ang(B2 - A2) + T_DKS), math.sin(_ang(B2 - A2) + T_DKS)])
    p = (B1 + b2) / 2
    state = fivebar.assemble(pose=[p[0], p[1], 0, 0, 0, _ang(p - B1) - _ang(P0 - B1)])
    q = q_of(fivebar, state)
    assert [q["R1_base"], q["R2_base"]] == pytest.approx([0.0, T_DKS], abs=1e-9)
    s = us.analyse(fivebar, state, finite=False).singularity
    assert s.direct and not s.inverse and not s.constraint
    (mot,) = s.motions                      # distal link 1 turns about the locked elbow B1
    np.testing.assert_allclose(mot.point_nearest([0.0, 0.0, 0.0])[:2], B1, atol=1e-9)
    # On the actuator line: assembled just before the fold, not past it.
    assert not us.analyse(fivebar, continued(fivebar, [0, T_DKS + 1e-4]),
                          finite=False).singularity.direct
    with pytest.raises(us.AssemblyError):
        fivebar.assemble(actuators=[0, T_DKS - 1e-4])


def test_fivebar_limb2_stretched_is_an_inverse_singularity(fivebar):
    s = us.analyse(fivebar, continued(fivebar, [0, T_IKS]), finite=False).singularity
    assert s.inverse and s.lost == ("R2_base",)
    assert not s.direct and not s.constraint


def test_fivebar_limb1_stretched_is_not_singular_for_the_distal_link(fivebar):
    # The platform is distal link 1: held fixed, it fixes B1 and so R1_base (no IKS).
    state = continued(fivebar, [T_STRETCH1, 0])
    q = q_of(fivebar, state)
    proximal = _ang(B1 - A1) + q["R1_base"]
    distal = _ang(P0 - B1) + q["R1_base"] + q["R1_elbow"]
    assert math.cos(distal - proximal) > 0          # stretched straight, not folded
    assert math.sin(distal - proximal) == pytest.approx(0.0, abs=1e-9)
    s = us.analyse(fivebar, state, finite=False).singularity
    assert not (s.inverse or s.direct or s.constraint)
