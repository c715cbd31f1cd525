"""The result of a batched analysis: one array per quantity, one entry per configuration."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BatchResult:
    """Per-configuration results as arrays, shape (N,) each.

    Attributes:
        dof, translations, rotations, constraint_order, redundant_constraints: ints.
        lie_closed: bools.
        locked_dof: ints (-1 without actuators).
        index_inverse, index_direct, index_constraint: floats (NaN where not defined).
        inverse, direct, constraint, underactuated: bools.
        limb_constraint_orders: shape (N, limbs).
        limb_motion_indices: shape (N, limbs): per limb, its motion index
            (:meth:`BatchPlan.limb_motion_index`; 1 where the generic limb orders are not known).
        generic_constraint_order: the value used.
        tol: the rank tolerance used.
        stack_singular_values: shape (N, m): singular values of the stacked limb constraint
            bases (normalised frame), behind the platform constraint order and the CS index.
        platform_pose: shape (N, 6): the platform pose ``x y z roll pitch yaw`` of each
            configuration (:func:`urdfscrew.analysis.many.analyse_many`), or None.
    """

    dof: np.ndarray
    translations: np.ndarray
    rotations: np.ndarray
    constraint_order: np.ndarray
    redundant_constraints: np.ndarray
    lie_closed: np.ndarray
    locked_dof: np.ndarray
    index_inverse: np.ndarray
    index_direct: np.ndarray
    index_constraint: np.ndarray
    inverse: np.ndarray
    direct: np.ndarray
    constraint: np.ndarray
    underactuated: np.ndarray
    limb_constraint_orders: np.ndarray
    limb_motion_indices: np.ndarray
    generic_constraint_order: int
    tol: float
    stack_singular_values: np.ndarray
    platform_pose: np.ndarray | None = None

    def to_dict(self) -> dict:
        """JSON-ready form (lists)."""
        out = {}
        for k, v in self.__dict__.items():
            out[k] = v.tolist() if isinstance(v, np.ndarray) else v
        return out
