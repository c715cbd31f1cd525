"""Tests of urdfscrew.mechanism.pinocchio_adapter against Pinocchio's own Jacobians."""

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.mechanism import pinocchio_adapter as pa

INERTIAL = (
    '<inertial><mass value="1"/>'
    '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>'
)
LIMIT = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'
URDF = f"""<robot name="two">
  <link name="base"/>
  <link name="a">{INERTIAL}</link>
  <link name="b">{INERTIAL}</link>
  <joint name="r" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.5 0.2 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    {LIMIT}</joint>
  <joint name="p" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 1 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    {LIMIT}</joint>
</robot>"""


def test_jacobian_columns_are_plucker_lines_and_couples():
    model = pin.buildModelFromXML(URDF)
    data = model.createData()
    q = np.array([np.pi / 2, 0.3])
    pin.computeJointJacobians(model, data, q)
    twists = pa.twists_from_jacobian(data.J)
    # Revolute about z through (0.5, 0.2, 0): the line (0,0,1 ; r×s) = (0,0,1 ; 0.2,-0.5,0).
    np.testing.assert_allclose(twists[0], us.line([0, 0, 1], [0.5, 0.2, 0]).vector, atol=1e-12)
    # Prismatic along the joint's x, rotated by 90° about z: a couple along y.
    np.testing.assert_allclose(twists[1], us.couple([0, 1, 0]).vector, atol=1e-12)


def test_motion_round_trip_and_force_order():
    m = pin.Motion(np.array([1.0, 2, 3]), np.array([4.0, 5, 6]))  # linear (1,2,3), angular (4,5,6)
    tw = pa.twist_from_motion(m)
    np.testing.assert_allclose(tw.s, [4, 5, 6])
    np.testing.assert_allclose(tw.s0, [1, 2, 3])
    np.testing.assert_allclose(pa.motion_vector_from_twist(tw), m.vector)
    f = pin.Force(np.array([1.0, 0, 0]), np.array([0.0, 0, 2]))
    w = pa.wrench_from_force(f)
    np.testing.assert_allclose(w.vector, [1, 0, 0, 0, 0, 2])
    np.testing.assert_allclose(pa.force_vector_from_wrench(w), f.vector)


def test_virtual_power_matches_reciprocal_product():
    # Pinocchio's Force·Motion (power) equals the reciprocal product of wrench and twist.
    rng = np.random.default_rng(3)
    for _ in range(20):
        m, f = pin.Motion(rng.normal(size=6)), pin.Force(rng.normal(size=6))
        power = float(f.vector @ m.vector)
        rp = us.reciprocal_product(pa.wrench_from_force(f), pa.twist_from_motion(m))
        assert rp == pytest.approx(power)


def test_batch_and_inverse():
    rng = np.random.default_rng(0)
    jac = rng.normal(size=(6, 4))
    tw = pa.twists_from_jacobian(jac)
    np.testing.assert_allclose(pa.jacobian_from_twists(tw), jac)
    batch = pa.twists_from_jacobian(rng.normal(size=(3, 6, 4)))
    assert batch.shape == (3, 4, 6)
    with pytest.raises(us.ScrewError, match=r"shape \(6, n\)"):
        pa.twists_from_jacobian(np.zeros((5, 3)))
