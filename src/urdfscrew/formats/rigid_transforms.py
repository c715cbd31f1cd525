"""Rigid transforms as the file formats write them: URDF origins, SDF poses, 4 × 4 matrices.

A transform is a 4 × 4 homogeneous matrix ``T = [[R, p], [0, 1]]`` (``R`` shape (3, 3), ``p``
shape (3,) in length units): ``T_AB`` is frame B seen from frame A, so ``T_AC = T_AB @ T_BC``.
Roll-pitch-yaw angles are URDF's and SDF's: ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (radians).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .mechanism_format import vector_text


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Shape (3, 3): ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def rpy_of(rot: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw of a rotation matrix (shape (3, 3)), exact near pitch = ±π/2 too.

    Pitch and yaw are read from the first column; roll is then read from what remains,
    ``(Rz(yaw) Ry(pitch))ᵀ R``, so that ``rpy_matrix(*rpy_of(R))`` reproduces ``R`` to round-off
    even where yaw itself is ill-defined (gimbal lock: roll takes the whole turn about x).
    """
    r = np.asarray(rot, dtype=float)
    m = math.hypot(r[0, 0], r[1, 0])
    pitch = math.atan2(-r[2, 0], m)
    yaw = math.atan2(r[1, 0], r[0, 0]) if m > 1e-300 else 0.0
    rest = rpy_matrix(0.0, pitch, yaw).T @ r
    return math.atan2(rest[2, 1], rest[2, 2]), pitch, yaw


def quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """Shape (3, 3): the rotation of the quaternion ``w + xi + yj + zk`` (normalised here)."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def transform(xyz: Sequence[float] = (0.0, 0.0, 0.0), rot: np.ndarray | None = None
              ) -> np.ndarray:
    """Shape (4, 4): the transform with translation ``xyz`` and rotation ``rot`` (default I)."""
    t = np.eye(4)
    if rot is not None:
        t[:3, :3] = rot
    t[:3, 3] = np.asarray(xyz, dtype=float)
    return t


def from_xyz_rpy(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    """Shape (4, 4): an URDF origin (or SDF pose) as a transform."""
    return transform(xyz, rpy_matrix(*rpy))


def inverse(t: np.ndarray) -> np.ndarray:
    """Shape (4, 4): the inverse of a rigid transform."""
    out = np.eye(4)
    out[:3, :3] = t[:3, :3].T
    out[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return out


def relative(t_wa: np.ndarray, t_wb: np.ndarray) -> np.ndarray:
    """Shape (4, 4): frame B seen from frame A, ``T_AB = T_WA⁻¹ T_WB``."""
    return inverse(t_wa) @ t_wb


def origin_attributes(t: np.ndarray) -> dict[str, str]:
    """``{"xyz": ..., "rpy": ...}`` of a transform, as exact URDF attribute text."""
    return {"xyz": vector_text(t[:3, 3]), "rpy": vector_text(rpy_of(t[:3, :3]))}
