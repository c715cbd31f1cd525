"""urdfscrew.formats.rigid_transforms: URDF roll-pitch-yaw and SDF quaternions, exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from urdfscrew.formats.rigid_transforms import inverse, quaternion_matrix, rpy_matrix, rpy_of


def test_rpy_matrix_is_urdfs_convention():
    # URDF: fixed axes x, then y, then z: R = Rz(yaw) Ry(pitch) Rx(roll) (scipy's extrinsic "xyz")
    r, p, y = 0.3, -1.1, 2.6
    assert np.allclose(rpy_matrix(r, p, y), Rotation.from_euler("xyz", [r, p, y]).as_matrix(),
                       atol=1e-15)


@pytest.mark.parametrize("seed", range(4))
def test_rpy_of_reproduces_the_rotation_even_at_gimbal_lock(seed):
    rng = np.random.default_rng(seed)
    rotations = list(Rotation.random(200, random_state=seed).as_matrix())
    for _ in range(200):   # pitch within 1e-17 .. 1e-3 of ±π/2, where yaw and roll mix
        pitch = math.copysign(math.pi / 2, rng.normal()) - math.copysign(
            10 ** rng.uniform(-17, -3), rng.normal())
        rotations.append(rpy_matrix(rng.normal(), pitch, rng.normal()))
    worst = max(float(np.abs(rpy_matrix(*rpy_of(r)) - r).max()) for r in rotations)
    assert worst < 2e-15


def test_quaternion_xyzw_and_inverse():
    q = Rotation.random(random_state=3).as_quat()          # scipy's order: x, y, z, w
    assert np.allclose(quaternion_matrix(*q), Rotation.from_quat(q).as_matrix(), atol=1e-15)
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = quaternion_matrix(*q), (0.1, -2.0, 3.0)
    assert np.allclose(inverse(t) @ t, np.eye(4), atol=1e-15)
