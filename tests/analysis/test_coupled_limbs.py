"""A geared five-bar: a mimic joint couples two limbs (urdfscrew.batch.coupled_limbs).

The bundled ``fivebar`` (models/fivebar/README.md: A1 = (-0.1, 0), A2 = (0.1, 0), l1 = 0.2,
l2 = 0.25, P = (0.03, 0.3) drawn; the platform is distal link 1, its frame at P) with its second
base joint geared to the first, ``R2_base`` = −``R1_base``, and only ``R1_base`` actuated.

Hand derivation (planar, every axis z). Proximal i turns about Ai by its base angle (q2 = −q1),
so Bi(t) = Ai + l1 e(αi + t·si), s1 = +1, s2 = −1, αi the drawn angles of Bi − Ai. P is the
intersection of the circles (B1, l2), (B2, l2): one parameter t, so the platform has **1 DOF**
(the mechanism has 4 joint rates less 1 mimic equation, 3 planar closure equations: mobility 1;
no idle freedom). The limb-wise rule (limb 1's 2-system ∩ limb 2's 3-system) gives 2: it
ignores the gear.

- **Its motion** at the drawn pose, by Kennedy's theorem (bodies 1 ground, 2 proximal 1,
  3 distal 1 = platform, 4 distal 2, 5 proximal 2): I12 = A1, I23 = B1, I34 = P, I45 = B2,
  I15 = A2. The gear (ω5 = −ω2) makes I25 the point X of line A1A2 where
  ω2 × (X − A1) = ω5 × (X − A2), X − A1 = −(X − A2): the midpoint O = (0, 0). Then I35 is on
  lines I34 I45 (P B2) and I32 I25 (B1 O); I13 on lines I12 I23 (A1 B1) and I15 I35 (A2 I35).
  The platform motion is the rotation about the z-line through I13: 0T1R.
- **Locked R1_base** locks R2_base (the gear): B1, B2 fixed, distal 1 turns about B1, distal 2
  about B2, so P is held unless B1, P, B2 are collinear: locked DOF 0 (fully actuated) except
  there. **DKS** where the distal links are aligned, |B1 B2| = 2 l2 (P their midpoint): the
  uncontrolled motion is distal 1 turning about B1.
- **Limb 2 stretched** (A2, B2, P collinear) loses a motion, an inverse singularity of the
  ungeared five-bar; geared, it is not one: with the platform held, limb 1 (two joints, both
  needed for distal 1's 2 freedoms) holds R1_base, the gear then holds R2_base, and distal 2
  between the fixed points B2 and P cannot turn. So no freedom moves an actuator with the
  platform still: no IKS.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from urdfscrew import Mechanism, analyse
from urdfscrew.analysis.many import analyse_many
from urdfscrew.analysis.performance import PerformanceSeries
from urdfscrew.analysis.singularities import generic_platform
from urdfscrew.batch.coupled_limbs import cross_limb_mimics
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.errors import AnalysisError
from urdfscrew.mechanism.mechanism import Configuration
from urdfscrew.screws.screw import line

# The fivebar as `urdfscrew convert` writes it, R2_base geared to R1_base (multiplier -1).
GEARED = """<?xml version="1.0"?>
<robot name="fivebar">
  <link name="base"/><link name="proximal1"/><link name="distal1"/><link name="platform"/>
  <link name="proximal2"/><link name="distal2"/>
  <joint name="R1_base" type="revolute"><parent link="base"/><child link="proximal1"/>
    <origin xyz="-0.1 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/>
    <limit lower="-3.14" upper="3.14" effort="100.0" velocity="10.0"/></joint>
  <joint name="platform_fixed" type="fixed"><parent link="distal1"/><child link="platform"/>
    <origin xyz="0.21886317086537857 0.12082595929166928 0" rpy="0 0 0"/></joint>
  <joint name="R1_elbow" type="revolute"><parent link="proximal1"/><child link="distal1"/>
    <origin xyz="-0.08886317086537857 0.1791740407083307 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/>
    <limit lower="-3.14" upper="3.14" effort="100.0" velocity="10.0"/></joint>
  <joint name="R2_base" type="revolute"><parent link="base"/><child link="proximal2"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/>
    <limit lower="-3.14" upper="3.14" effort="100.0" velocity="10.0"/>
    <mimic joint="R1_base" multiplier="-1" offset="0"/></joint>
  <joint name="R2_elbow" type="revolute"><parent link="proximal2"/><child link="distal2"/>
    <origin xyz="0.13090218403170706 0.15121050960739835 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/>
    <limit lower="-3.14" upper="3.14" effort="100.0" velocity="10.0"/></joint>
  <loop_joint name="R2_platform" type="revolute">
    <link1 link="distal2" xyz="-0.20090218403170707 0.14878949039260164 0" rpy="0 0 0"/>
    <link2 link="platform" xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/></loop_joint>
  <mechanism base="base" platform="platform"/>
  <actuator joint="R1_base"/>
</robot>
"""

A1, A2 = np.array([-0.1, 0.0]), np.array([0.1, 0.0])
L1, L2 = 0.2, 0.25
P0 = np.array([0.03, 0.3])
B10 = A1 + np.array([-0.08886317086537857, 0.1791740407083307])
B20 = A2 + np.array([0.13090218403170706, 0.15121050960739835])


def e(a: float) -> np.ndarray:
    return np.array([np.cos(a), np.sin(a)])


def ang(v: np.ndarray) -> float:
    return float(np.arctan2(v[1], v[0]))


AL1, AL2 = ang(B10 - A1), ang(B20 - A2)


def elbows(t: float) -> tuple[np.ndarray, np.ndarray]:
    return A1 + L1 * e(AL1 + t), A2 + L1 * e(AL2 - t)


def q_of(mech: Mechanism, t: float, p: np.ndarray) -> np.ndarray:
    """The configuration with R1_base = t (R2_base = −t) and end-effector P = p (hand geometry)."""
    b1, b2 = elbows(t)
    q = mech.reference_q()
    mech.set_joint_value(q, "R1_base", t)
    mech.set_joint_value(q, "R1_elbow", ang(p - b1) - ang(P0 - B10) - t)
    mech.set_joint_value(q, "R2_elbow", ang(p - b2) - ang(P0 - B20) + t)
    return mech.apply_mimic(q)


def meet(p1, d1, p2, d2) -> np.ndarray:
    """The intersection of the lines p1 + s d1 and p2 + u d2 (plane)."""
    s = np.linalg.solve(np.column_stack([d1, -d2]), p2 - p1)[0]
    return p1 + s * d1


def t_dks() -> float:
    """R1_base where the distal links align: |B1 B2| = 2 l2 (first root above the drawn 0)."""
    return brentq(lambda t: np.linalg.norm(np.subtract(*elbows(t))) - 2 * L2, 0.0, 1.0,
                  xtol=1e-15)


def stretched() -> tuple[float, np.ndarray]:
    """R1_base where limb 2 is stretched, |P − B1| = l2 with P = A2 + (l1 + l2) e(α2 − t)."""
    def p(t):
        return A2 + (L1 + L2) * e(AL2 - t)
    t = brentq(lambda t: np.linalg.norm(p(t) - elbows(t)[0]) - L2, 2.0, 3.0, xtol=1e-15)
    return t, p(t)


@pytest.fixture(scope="module")
def mech() -> Mechanism:
    return Mechanism.from_urdf_string(GEARED, "geared_fivebar.urdf")


def test_the_gear_couples_the_limbs(mech):
    assert cross_limb_mimics(mech) == (("R2_base", "R1_base"),)


def test_drawn_pose_has_one_dof_about_the_kennedy_centre(mech):
    a = analyse(mech, mech.assemble())
    r = a.mobility
    assert [lb.motion.order for lb in r.limbs] == [2, 3]  # the limbs as they are
    assert r.dof == 1 and r.mechanism == 1 and r.idle == 0
    assert (r.translations, r.rotations) == (0, 1)
    i35 = meet(P0, B20 - P0, B10, -B10)          # lines P B2 and B1 O
    i13 = meet(A1, B10 - A1, A2, i35 - A2)       # lines A1 B1 and A2 I35
    assert r.platform_motion.contains(line([0, 0, 1], [*i13, 0.0]))
    assert r.locked_dof == 0
    s = a.singularity
    assert not (s.underactuated or s.direct or s.inverse or s.constraint)
    assert s.generic_constraint_order == 5
    d = a.to_dict()["mobility"]
    assert (d["platform"], d["idle"], d["locked_dof"]) == (1, 0, 0)
    assert any("mimic" in w for w in a.warnings)


def test_dks_where_the_distal_links_align(mech):
    t = t_dks()
    b1, b2 = elbows(t)
    q = q_of(mech, t, (b1 + b2) / 2)
    a = analyse(mech, Configuration(q, 0.0))
    r, s = a.mobility, a.singularity
    assert r.dof == 1 and r.mechanism == 1
    assert r.locked_dof == 1
    assert r.locked_motion.contains(line([0, 0, 1], [*b1, 0.0]))  # distal 1 about B1
    assert s.direct and not s.underactuated and not s.inverse
    assert s.indices["direct"] < 1e-6
    # away from it the index is clear of zero
    assert analyse(mech, mech.assemble()).singularity.indices["direct"] > 0.1


def test_stretched_limb_is_no_inverse_singularity_when_geared(mech):
    t, p = stretched()
    a = analyse(mech, Configuration(q_of(mech, t, p), 0.0))
    r, s = a.mobility, a.singularity
    assert [lb.motion.order for lb in r.limbs] == [2, 2]  # limb 2 lost a motion
    assert r.dof == 1 and r.locked_dof == 0
    assert not (s.inverse or s.direct or s.underactuated)
    assert s.indices["inverse"] > 1e-3


def test_batch_agrees_with_analyse(mech):
    t, p = stretched()
    b1, b2 = elbows(t_dks())
    qs = np.array([mech.assemble().q, q_of(mech, t_dks(), (b1 + b2) / 2), q_of(mech, t, p)])
    b = analyse_many(mech, qs)
    assert b.generic_constraint_order == 5
    assert b.dof.tolist() == [1, 1, 1]
    assert b.locked_dof.tolist() == [0, 1, 0]
    assert b.direct.tolist() == [False, True, False]
    assert b.inverse.tolist() == [False, False, False]
    assert b.underactuated.tolist() == [False, False, False]
    for i, q in enumerate(qs):
        s = analyse(mech, Configuration(q, 0.0)).singularity
        assert b.index_direct[i] == pytest.approx(s.indices["direct"], abs=1e-12)
        assert b.index_inverse[i] == pytest.approx(s.indices["inverse"], abs=1e-12)


def test_sweep_engine_sees_one_dof_and_the_dks(mech):
    # What a sweep runs: the generic orders near its first sample, then BatchPlan.analyse.
    st = mech.assemble()
    generic = generic_platform(mech, st, 1e-9)
    assert generic.generic_constraint_order == 5
    t = t_dks()
    b1, b2 = elbows(t)
    qs = np.array([st.q, q_of(mech, t, (b1 + b2) / 2)])
    b = BatchPlan(mech, ("R1_base",)).analyse(qs, 1e-9, generic.generic_constraint_order,
                                              generic.generic_limb_orders)
    assert b.dof.tolist() == [1, 1] and b.underactuated.tolist() == [False, False]
    assert b.direct.tolist() == [False, True]


def test_transmission_series_refused(mech):
    perf = PerformanceSeries(("R1_base",), 5)
    with pytest.raises(AnalysisError, match="mimic"):
        perf.compute(mech, mech.assemble().q[None], 1e-9)


@pytest.mark.parametrize("k", [2.0, 0.5, -3.0])
def test_other_gear_ratios_rotate_about_their_kennedy_centre(k):
    # R2_base = k R1_base: I25 is the point X of line A1A2 with X − A1 = k (X − A2).
    mech = Mechanism.from_urdf_string(GEARED.replace('multiplier="-1"', f'multiplier="{k}"'))
    r = analyse(mech, mech.assemble()).mobility
    assert r.dof == 1 and r.mechanism == 1 and r.locked_dof == 0
    x = (A1 - k * A2) / (1 - k)
    i35 = meet(P0, B20 - P0, B10, x - B10)
    i13 = meet(A1, B10 - A1, A2, i35 - A2)
    assert r.platform_motion.contains(line([0, 0, 1], [*i13, 0.0]))
