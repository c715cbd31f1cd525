"""Forward kinematics of N configurations at once, in NumPy: joint screws and frame placements.

Calling Pinocchio once per configuration and reading its placements back object by object costs
tens of microseconds per configuration in Python, more than the arithmetic. For models whose
joints all have one freedom about or along a fixed axis (revolute ``RX``/``RY``/``RZ``/unaligned,
prismatic ``PX``/``PY``/``PZ``/unaligned: every bundled model), the placements are composed here
joint after joint for the whole batch (Pinocchio's convention: ``oMi[j] = oMi[parent] ·
jointPlacement[j] · M_j(q_j)``, with ``M_j`` a rotation ``Rot(a, q)`` about the joint axis ``a``
or a translation ``a q`` along it), vectorised over N.

The joint screws come straight in ray coordinates ``(ω ; v_O)`` (no Pinocchio ``Motion``): a
revolute joint with world axis ``w = R a`` through ``p`` gives the line ``(w ; p × w)``, a
prismatic one the couple ``(0 ; R a)``; ``R, p`` are the world placement of the joint frame (the
axis does not move with its own rotation). These are the columns of Pinocchio's world-frame
joint Jacobian (``computeJointJacobians``), reordered; ``tests/test_batched_kinematics.py``
checks the two agree on every bundled model. Other joint types make :attr:`supported` False,
and callers use Pinocchio per configuration.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..screws.screw import cross
from .pinocchio_adapter import joint_kind


# NumPy's broadcasting matmul loops over the stack in C one tiny product at a time; these
# give the same products as one BLAS call on the stacked rows, or as 3 vectorised terms.
def times_fixed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for a stack ``a`` (N, 3, 3) and one matrix (3, 3) or vector (3,)."""
    n = a.shape[0]
    out = a.reshape(-1, 3) @ b
    return out.reshape(n, 3, 3) if b.ndim == 2 else out.reshape(n, 3)


def times_stack(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for stacks ``a`` (N, 3, 3) and ``b`` (N, 3, 3) or (N, 3)."""
    if b.ndim == 3:
        return (a[:, :, 0, None] * b[:, None, 0, :] + a[:, :, 1, None] * b[:, None, 1, :]
                + a[:, :, 2, None] * b[:, None, 2, :])
    return a[:, :, 0] * b[:, None, 0] + a[:, :, 1] * b[:, None, 1] + a[:, :, 2] * b[:, None, 2]


def _joint_kind(joint: pin.JointModel) -> tuple[str, np.ndarray] | None:
    """("R" or "P", local unit axis (3,)) of a one-freedom joint with a fixed axis, else None."""
    kind = joint_kind(joint)  # continuous joints (nq = 2) have no axis here: not supported
    if kind.type not in ("revolute", "prismatic") or kind.axis is None:
        return None
    return ("R" if kind.type == "revolute" else "P"), np.array(kind.axis)


class BatchedKinematics:
    """Placements and joint screws of a Pinocchio model for N configurations.

    Args:
        model: the Pinocchio model.

    Attributes:
        supported: every joint is a one-freedom revolute or prismatic joint (module docstring).
        tables: the joint structure as flat arrays indexed by joint id (joint 0, the universe,
            unused), read by :meth:`placements`, :meth:`twists` and the compiled gather
            (:mod:`urdfscrew.batch.kinematics_kernels`): ``parent`` (nj,), ``prismatic`` (nj,) bool,
            ``idx_q``, ``idx_v`` (nj,), ``axis`` (nj, 3) (local
            unit axis), ``r0`` (nj, 3, 3) and ``p0`` (nj, 3) (``jointPlacement``), ``r0k`` and
            ``r0k2`` (nj, 3, 3) (``r0 K``, ``r0 K²``, K the axis's cross-product matrix),
            ``r0a`` (nj, 3) (``r0 a``). None when not :attr:`supported`.
    """

    def __init__(self, model: pin.Model) -> None:
        self.model = model
        kinds = [_joint_kind(model.joints[j]) for j in range(1, model.njoints)]
        self.supported = all(k is not None for k in kinds)
        self.tables: dict[str, np.ndarray] | None = None
        if not self.supported:
            return
        nj = model.njoints
        t = {"parent": np.zeros(nj, np.int64), "prismatic": np.zeros(nj, np.bool_),
             "idx_q": np.zeros(nj, np.int64), "idx_v": np.zeros(nj, np.int64),
             "axis": np.zeros((nj, 3)), "r0": np.zeros((nj, 3, 3)), "p0": np.zeros((nj, 3)),
             "r0k": np.zeros((nj, 3, 3)), "r0k2": np.zeros((nj, 3, 3)), "r0a": np.zeros((nj, 3))}
        for j in range(1, nj):
            kind, axis = kinds[j - 1]
            m0 = model.jointPlacements[j]
            r0 = np.array(m0.rotation)
            k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]],
                          [-axis[1], axis[0], 0.0]])
            # r0 · Rot(a, q) = r0 + sin q (r0 K) + (1 − cos q)(r0 K²) (Rodrigues)
            t["parent"][j], t["prismatic"][j] = int(model.parents[j]), kind == "P"
            t["idx_q"][j], t["idx_v"][j] = model.joints[j].idx_q, model.joints[j].idx_v
            t["axis"][j], t["r0"][j], t["p0"][j] = axis, r0, np.array(m0.translation)
            t["r0k"][j], t["r0k2"][j], t["r0a"][j] = r0 @ k, r0 @ k @ k, r0 @ axis
        self.tables = t

    def placements(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World placements of every joint frame.

        Args:
            qs: shape (N, nq).

        Returns:
            (R, p): shapes (N, njoints, 3, 3) and (N, njoints, 3); joint 0 is the universe
            (identity).
        """
        n = qs.shape[0]
        nj = self.model.njoints
        rot = np.empty((n, nj, 3, 3))
        pos = np.empty((n, nj, 3))
        rot[:, 0] = np.eye(3)
        pos[:, 0] = 0.0
        t = self.tables
        for j in range(1, nj):
            rp, pp = rot[:, t["parent"][j]], pos[:, t["parent"][j]]
            p_fixed = pp + times_fixed(rp, t["p0"][j])
            q = qs[:, t["idx_q"][j]]
            if not t["prismatic"][j]:
                s, c = np.sin(q)[:, None, None], np.cos(q)[:, None, None]
                rot[:, j] = times_stack(rp, t["r0"][j] + s * t["r0k"][j]
                                        + (1.0 - c) * t["r0k2"][j])
                pos[:, j] = p_fixed
            else:
                rot[:, j] = times_fixed(rp, t["r0"][j])
                pos[:, j] = p_fixed + times_fixed(rp, t["r0a"][j]) * q[:, None]
        return rot, pos

    def twists(self, rot: np.ndarray, pos: np.ndarray) -> np.ndarray:
        """Joint screws (N, nv, 6) in ray coordinates, in Pinocchio's velocity order."""
        n = rot.shape[0]
        out = np.zeros((n, self.model.nv, 6))
        t = self.tables
        for j in range(1, self.model.njoints):
            iv = t["idx_v"][j]
            w = times_fixed(rot[:, j], t["axis"][j])  # fixed under the joint's own motion
            if not t["prismatic"][j]:
                out[:, iv, :3] = w
                out[:, iv, 3:] = cross(pos[:, j], w)
            else:
                out[:, iv, 3:] = w
        return out

    @staticmethod
    def act(rot: np.ndarray, pos: np.ndarray, joint: int, point: np.ndarray) -> np.ndarray:
        """World position (N, 3) of ``point`` (3,), given in joint ``joint``'s frame."""
        return pos[:, joint] + times_fixed(rot[:, joint], np.asarray(point, dtype=float))
