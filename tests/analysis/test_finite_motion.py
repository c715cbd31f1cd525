"""The finite-motion check (urdfscrew.analysis.finite_motion): first-order versus finite freedoms.

Expected values are hand-derived (comments). The key case is a planar triangle whose three
revolute joints are collinear: infinitesimally mobile (first order 1) but rigid (finite 0).
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.analysis.finite_motion import finite_motion
from urdfscrew.closure.freedoms import coordinate_scales, mechanism_freedoms
from urdfscrew.mechanism.mechanism import Mechanism

INERTIAL = ('<inertial><mass value="0.001"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6"'
            ' ixy="0" ixz="0" iyz="0"/></inertial>')
LIMIT = '<limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>'


def triangle_urdf(b, c, platform="l2"):
    """base -RA at A = 0- l1 -RB at B- l2, loop revolute RC at C between l2 and base; all z.

    b = (bx, by), c = (cx, 0): positions in the plane z = 0 (the frames of l1 and l2 sit at
    their proximal joints, parallel to the base), so the loop frames coincide at q = 0.
    """
    bx, by = b
    cx = c
    mech = f'<mechanism base="base" platform="{platform}"/>' if platform else ""
    return f"""<robot name="triangle">
  <link name="base">{INERTIAL}</link>
  <link name="l1">{INERTIAL}</link>
  <link name="l2">{INERTIAL}</link>
  <joint name="RA" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>{LIMIT}</joint>
  <joint name="RB" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="{bx} {by} 0"/><axis xyz="0 0 1"/>{LIMIT}</joint>
  <loop_joint name="RC" type="revolute">
    <link1 link="l2" xyz="{cx - bx} {-by} 0" rpy="0 0 0"/>
    <link2 link="base" xyz="{cx} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </loop_joint>
  {mech}
</robot>"""


def triangle(b, c, **kw):
    return Mechanism.from_urdf_string(triangle_urdf(b, c, **kw), "triangle")


@pytest.mark.parametrize("b, c", [((1.0, 0.0), 2.0), ((0.3, 0.0), 1.0),
                                  ((300.0, 0.0), 1000.0)])
def test_collinear_triangle_is_first_order_mobile_but_rigid(b, c):
    # First order: rates (wA, wB) of RA, RB. The velocity of C carried by l2 is
    # wA z x (C - A) + wB z x (C - B) = (0, wA c + wB (c - bx)) (C, A, B on the x axis). The
    # revolute loop joint at C (axis z) asks for zero relative velocity of the point C; the
    # x component and the out-of-plane rows vanish identically, so the closure Jacobian has
    # rank 1: 2 - 1 = 1 first-order freedom, along (wA, wB) ~ (c - bx, -c).
    # Finite: |AB| + |BC| = |AC|, so B must stay on segment AC: the triangle is rigid, the only
    # closed configuration near q = 0 is q = 0 itself: finite 0 < first order 1.
    mech = triangle(b, c)
    state = mech.assemble()
    assert state.residual == 0.0 and state.iterations == 0
    theta, _ = mechanism_freedoms(mech, state.q, us.DEFAULT_TOL)
    assert theta.shape == (1, 2)
    v = np.array([c - b[0], -c])
    v /= np.linalg.norm(v)
    assert abs(abs(theta[0] @ v) - 1.0) < 1e-9
    res = finite_motion(mech, state, us.DEFAULT_TOL)
    assert res.first_order == 1
    assert res.finite == 0
    assert res.finite < res.first_order
    assert not res.all_finite
    assert res.ratios[0] < res.threshold
    assert (res.step, res.threshold) == (1e-3, 0.5)


def test_collinear_triangle_through_analyse_reports_first_order_only():
    mech = triangle((1.0, 0.0), 2.0)
    r = us.analyse(mech).mobility
    assert r.mechanism == 1
    assert r.finite is not None and (r.finite.first_order, r.finite.finite) == (1, 0)
    assert r.to_dict()["mobility"]["finite"] is False
    # GK: n = 3 bodies, j = 3 joints, f = 3: 6 (3 - 1 - 3) + 3 = -3.
    assert r.grubler_kutzbach == -3


def test_proper_triangle_is_rigid_to_first_order():
    # B = (0.5, 0.4), C = (1, 0): wA z x C + wB z x (C - B) = wA (0, 1) + wB (0.4, 0.5):
    # x: 0.4 wB = 0, y: wA + 0.5 wB = 0 -> rank 2, no freedom at all (first order 0 = finite).
    mech = triangle((0.5, 0.4), 1.0)
    state = mech.assemble()
    theta, _ = mechanism_freedoms(mech, state.q, us.DEFAULT_TOL)
    assert theta.shape == (0, 2)
    res = finite_motion(mech, state, us.DEFAULT_TOL)
    assert (res.first_order, res.finite) == (0, 0) and res.all_finite


@pytest.mark.parametrize("name", ["fourbar", "parallelogram"])
def test_linkages_have_one_finite_freedom(name):
    # Planar four-bars away from their flat (branch) positions: 1 first-order freedom, finite.
    mech = us.load(name)
    state = mech.assemble()
    res = finite_motion(mech, state, us.DEFAULT_TOL)
    assert (res.first_order, res.finite) == (1, 1)
    assert res.ratios[0] == pytest.approx(1.0, abs=1e-3)


def test_open_chain_freedoms_are_all_finite():
    # No loop joint: every joint rate is free, 6 for a 6R arm; nothing to re-assemble.
    text = "<robot name='arm'>" + f"<link name='l0'>{INERTIAL}</link>"
    axes = ["0 0 1", "0 1 0", "0 1 0", "1 0 0", "0 1 0", "1 0 0"]
    for k, ax in enumerate(axes):
        text += (f"<link name='l{k + 1}'>{INERTIAL}</link><joint name='j{k + 1}' type='revolute'>"
                 f"<parent link='l{k}'/><child link='l{k + 1}'/><origin xyz='0.1 0 0.2'/>"
                 f"<axis xyz='{ax}'/>{LIMIT}</joint>")
    text += "</robot>"
    mech = Mechanism.from_urdf_string(text, "arm")
    state = mech.assemble()
    res = finite_motion(mech, state, us.DEFAULT_TOL)
    assert (res.first_order, res.finite) == (6, 6)
    assert res.ratios == (1.0,) * 6


@pytest.mark.parametrize("name, first_order", [("3upu", 4), ("3rpr", 3)])
def test_bundled_finite_motion_direct(name, first_order):
    # First-order counts: mechanism mobility = platform DOF (no idle motion, see
    # test_analysis.py); finite at the generic default poses (3-UPU: "the 4 DOF persist").
    mech = us.load(name)
    state = mech.assemble()
    res = finite_motion(mech, state, us.DEFAULT_TOL)
    assert res.first_order == first_order
    assert res.finite == first_order
    assert len(res.ratios) == first_order
    d = res.to_dict()
    assert set(d) == {"first_order", "finite", "ratios", "step", "threshold"}


def test_coordinate_scales_divide_prismatic_joints_by_the_length():
    # 3-RPR joints R1_base P1 R1_platform R2_base P2 R3_base P3 (README): prismatic
    # coordinates are scaled by L, revolute ones by 1.
    mech = us.load("3rpr")
    w = coordinate_scales(mech)
    expected = [1.0, mech.length, 1.0, 1.0, mech.length, 1.0, mech.length]
    np.testing.assert_allclose(w, expected)
    w_held = coordinate_scales(mech, held=("P1",))
    np.testing.assert_allclose(w_held, [1.0, 1.0, 1.0, mech.length, 1.0, mech.length])
