"""Statics (urdfscrew.analysis.statics): efforts against hand free-body equilibrium, virtual work.

Sign convention: an effort is what the actuator exerts, positive along its joint's positive
motion; the limbs' wrenches on the platform balance the load: ``Σ F_i + w = 0``, so the virtual
work reads ``τ · θ̇ + w ∘ ẋ = 0``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import platform_placement, world_twist
from urdfscrew.analysis.statics import statics
from urdfscrew.formats.models import bundled_model_names


def balance(model: str, load, args: dict | None = None, point=None):
    mech = us.load(model, args or {})
    a = us.analyse(mech, finite=False)
    return mech, a, statics(mech, a.configuration, a.mobility, a.actuation, load, point)


def test_3rps_vertical_load_by_hand():
    # Symmetric home pose (rb 0.3, rp 0.15, h 0.35): the weight 30 N on the centre is shared
    # by the three legs; each leg is pushed along itself (the constraint forces are horizontal
    # and tangential, and by symmetry carry nothing): 3 τ sin β = 30 with sin β the leg's
    # vertical component h / √((rb − rp)² + h²).
    _, _, s = balance("3rps", [0, 0, -30, 0, 0, 0])
    sin_b = 0.35 / math.hypot(0.15, 0.35)
    assert s.balanced and s.kinds == ("force",) * 3
    assert s.efforts == pytest.approx((10 / sin_b,) * 3, rel=1e-9)
    for _, mags, w in s.limbs:
        assert mags == pytest.approx((0.0,), abs=1e-9)
        assert w[2] == pytest.approx(10.0, rel=1e-9)


def rpr_geometry(x=0.02, y=0.01, phi=0.3, rb=0.4, rp=0.15):
    th = [2 * math.pi * i / 3 for i in range(3)]
    b = [rb * np.array([math.cos(t), math.sin(t)]) for t in th]
    a = [np.array([x, y]) + rp * np.array([math.cos(t + phi), math.sin(t + phi)]) for t in th]
    return b, a


def test_3rpr_with_p_actuated_in_plane_load_by_hand():
    # Each leg (R-P-R, P actuated) is a two-force member: it pushes on the platform with its
    # actuator force τ_i along û_i = (A_i − B_i)/|A_i − B_i| through A_i. Free body of the
    # platform under F = (3, 1) N and M = 0.5 N·m about the platform origin (x, y):
    #   Σ τ_i û_i + F = 0,   Σ τ_i ((A_i − c) × û_i) + M = 0.
    b, a = rpr_geometry()
    c = np.array([0.02, 0.01])
    u = [(ai - bi) / np.linalg.norm(ai - bi) for ai, bi in zip(a, b, strict=True)]
    m = np.array([[ui[0] for ui in u], [ui[1] for ui in u],
                  [float((ai - c)[0] * ui[1] - (ai - c)[1] * ui[0]) for ai, ui in
                   zip(a, u, strict=True)]])
    tau = np.linalg.solve(m, -np.array([3.0, 1.0, 0.5]))
    _, _, s = balance("3rpr", [3, 1, 0, 0, 0, 0.5], {"actuation": "P"})
    assert s.balanced
    assert s.efforts == pytest.approx(tuple(tau), rel=1e-8)
    assert s.indeterminate  # the three limbs hold the same planar constraints


def test_3rpr_vertical_load_is_carried_by_the_constraints_alone():
    # A force along z does no work on any planar motion: zero efforts, the three limbs carry
    # it through their (redundant) constraints, whose reactions add up to the load.
    _, _, s = balance("3rpr", [0, 0, -30, 0, 0, 0], {"actuation": "P"})
    assert s.balanced and s.indeterminate
    assert s.efforts == pytest.approx((0.0,) * 3, abs=1e-9)
    assert sum(w[2] for _, _, w in s.limbs) == pytest.approx(30.0, rel=1e-9)


def test_6ups_pure_torque_by_hand():
    # README geometry: leg j (k = (j−1)//2, s = −1 for odd j, +1 for even j) from
    # B_j = rb u(2πk/3 + s db) to A_j = (0, 0, h) + rp u(2πk/3 + s(π/3 − dp)); each leg a
    # two-force member along d_j = (A_j − B_j)/|.|: Σ τ_j (d_j ; A_j × d_j) + (0 ; M) = 0.
    rb, rp, h, db, dp = 0.3, 0.2, 0.35, 0.2, 0.25
    cols = []
    for j in range(1, 7):
        k, sg = (j - 1) // 2, (-1 if j % 2 else 1)
        ab, ap = 2 * math.pi * k / 3 + sg * db, 2 * math.pi * k / 3 + sg * (math.pi / 3 - dp)
        bj = np.array([rb * math.cos(ab), rb * math.sin(ab), 0.0])
        aj = np.array([rp * math.cos(ap), rp * math.sin(ap), h])
        d = (aj - bj) / np.linalg.norm(aj - bj)
        cols.append(np.concatenate([d, np.cross(aj, d)]))
    load = np.array([0, 0, 0, 0.3, -0.2, 2.0])
    tau = np.linalg.solve(np.array(cols).T, -load)
    _, _, s = balance("6ups", load.tolist(), point=[0, 0, 0])
    assert s.balanced and s.preload.shape == (0, 6)
    assert s.efforts == pytest.approx(tuple(tau), rel=1e-8, abs=1e-9)


def test_load_point_moves_the_moment():
    # The same force given about two points differs by p × f in the moment.
    _, _, s1 = balance("3rps", [1, 0, -30, 0, 0, 0], point=[0, 0, 0.35])
    _, _, s2 = balance("3rps", [1, 0, -30, 0, 0.35 * 1 - 0.0, 0], point=[0, 0, 0])
    assert s1.efforts == pytest.approx(s2.efforts, rel=1e-9)


ACTUATED = [m for m in bundled_model_names()
            if us.load(m).platform is not None and us.load(m).resolve_actuators(None)]


@pytest.mark.parametrize("model", ACTUATED)
def test_virtual_work_on_every_bundled_model(model):
    # τ · θ̇ + w ∘ ẋ = 0 with ẋ from central differences of the assembled platform placement
    # (actuators moved by ±ε θ̇), not from the screws.
    mech = us.load(model)
    a = us.analyse(mech, finite=False)
    rng = np.random.default_rng(7)
    load = rng.normal(size=6)
    s = statics(mech, a.configuration, a.mobility, a.actuation, load)
    if not s.balanced:  # under-actuated: the load works on the free motion
        assert a.singularity.underactuated and s.unbalanced
        return
    q0 = a.configuration.q
    vals = np.array([mech.joint_value(q0, j) for j in a.actuators])
    rate = rng.normal(size=len(vals))
    eps = 1e-6
    qp = mech.assemble(q=q0, actuators=vals + eps * rate).q
    qm = mech.assemble(q=q0, actuators=vals - eps * rate).q
    twist = world_twist(platform_placement(mech, qp), platform_placement(mech, qm),
                        platform_placement(mech, q0), 2 * eps)
    w = s.load
    power_load = float(w[:3] @ twist[3:] + w[3:] @ twist[:3])
    power_act = float(np.dot(s.efforts, rate))
    assert power_act + power_load == pytest.approx(0.0, abs=1e-6 * (abs(power_load) + 1e-3))


def test_fivebar_at_its_dks_cannot_hold_a_load_on_the_uncontrolled_rotation():
    # README: at the DKS (B1, P, B2 collinear) the platform turns about B1 with both actuators
    # locked; a force at P across B1P does work on that turn: no finite efforts, said so.
    mech = us.load("fivebar")
    a = us.analyse(mech, mech.assemble(pose=[0.0525182126, 0.1140969502, 0, 0, 0,
                                             -0.7677662212]), finite=False)
    s = statics(mech, a.configuration, a.mobility, a.actuation, [1, 0, 0, 0, 0, 0])
    assert not s.balanced and s.efforts is None and len(s.unbalanced) == 1
    (turn,) = s.unbalanced
    b1 = np.array([-0.1888631709, 0.1791740407, 0.0])
    assert abs(abs(turn.direction[2]) - 1) < 1e-9
    assert np.linalg.norm(turn.point_nearest(b1) - b1) < 1e-7
    assert set(s.unbounded) == {"R1_base", "R2_base"}


def test_a_kinematically_redundant_arm_gets_the_serial_statics():
    # The panda (7R) holding 10 N down at its end-effector frame: one serial limb, every joint
    # actuated, so its wrench on the platform is F = −w and each joint carries τ_k = F ∘ S_k
    # (τ = Jᵀ F), with S_k the joint twists (unique: no preload, although 7 > 6 joints).
    mech = us.load("panda")
    acts = [f"panda_joint{k}" for k in range(1, 8)]
    a = us.analyse(mech, actuators=acts, finite=False)
    s = statics(mech, a.configuration, a.mobility, a.actuation, [0, 0, -10, 0, 0, 0])
    p = mech.platform_xyzrpy(a.configuration.q)[:3]
    f = np.concatenate([[0, 0, 10.0], np.cross(p, [0, 0, 10.0])])
    sk = [sa.vector for sa in a.actuation.actuation_screws]
    expected = [float(f[:3] @ t[3:] + f[3:] @ t[:3]) for t in sk]
    assert s.balanced and s.preload.shape == (0, 7)
    assert s.efforts == pytest.approx(tuple(expected), abs=1e-9)
    assert a.transmission.lti is None  # redundancy, not a singularity
