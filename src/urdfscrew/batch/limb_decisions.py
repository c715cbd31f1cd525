"""The limb decisions of N configurations: what :meth:`BatchPlan.limb_decisions` returns.

The limb motion orders and the platform constraint order of each configuration, with the
singular values behind each limb's order, so that its motion index (``σ_g / σ_1``, the rule of
:meth:`urdfscrew.batch.plan.BatchPlan.limb_motion_index`) can be read at any generic order
``g`` found afterwards (among some of the same configurations) without a second pass.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ..screws import rank_decisions as rd
from ..screws.screw import swap_halves


def limb_index(sv: np.ndarray, generic: int, serial: bool) -> np.ndarray:
    """Shape (N,): a limb's motion index at generic order ``generic`` from its σ (N, m).

    The absolute rank rule for a limb through velocity closure, the relative one for a serial
    limb (unit joint screws); 1 where ``generic`` is 0.
    """
    n = sv.shape[0]
    if generic <= 0:
        return np.ones(n)
    return np.broadcast_to(rd.index_ratio(sv, generic, absolute=not serial), (n,)).copy()


class LimbDecisions(NamedTuple):
    """The limb decisions of N configurations (:meth:`BatchPlan.limb_decisions`).

    Attributes:
        limb_orders: shape (N, limbs): each limb's motion order.
        constraint_order: shape (N,): the platform constraint order.
        singular_values: per limb, shape (N, m): the singular values behind its motion order.
        serial: per limb, whether it is serial (the relative or the absolute rank rule).
    """

    limb_orders: np.ndarray
    constraint_order: np.ndarray
    singular_values: tuple[np.ndarray, ...]
    serial: tuple[bool, ...]

    def indices(self, generic_limb_orders: Sequence[int]) -> np.ndarray:
        """Shape (N, limbs): the limb motion indices at the generic limb orders given."""
        return np.stack([limb_index(sv, int(g), serial) for sv, g, serial in zip(
            self.singular_values, generic_limb_orders, self.serial, strict=True)], axis=1)


def orthonormal_block(rows: np.ndarray) -> np.ndarray:
    """Modified Gram–Schmidt on a few rows (d, 6): orthonormal rows (d, 6) of the same span.

    :func:`urdfscrew.batch.kinematics_kernels.orthonormal_rows` of one configuration: the same
    operations on one row at a time (its dot products by the same ``einsum`` kernel, over the
    6 entries of a row), hence the same bits.
    """
    out = np.array(rows, dtype=float)
    for i in range(out.shape[0]):
        for j in range(i):
            out[i] -= np.einsum("k,k->", out[j], out[i]) * out[j]
        out[i] /= np.sqrt(np.einsum("k,k->", out[i], out[i]))
    return out


def decisions_of_one(plan, normalised: np.ndarray, tol: float) -> LimbDecisions | None:
    """:meth:`BatchPlan.normalised_limb_decisions` of one configuration, without the batch.

    Args:
        plan: the :class:`~urdfscrew.batch.plan.BatchPlan`.
        normalised: shape (rows, 6), the configuration's normalised screw rows.
        tol: rank tolerance.

    Returns:
        The decisions (N = 1): the same joint bases (the spherical loop joints' rows
        orthonormalised by :func:`orthonormal_block`, the other multi-freedom loop joints'
        replaced by their leading right singular vectors), the same SVDs of the limbs' swapped
        unit rows and of the stacked limb constraints, the same rank rules: the batch's
        orders and singular values, bit for bit. None where a limb is not serial (its
        velocity closure is the batch's to decide).
    """
    if not all(lp.serial for lp in plan.limbs):
        return None
    nrows = np.array(normalised, dtype=float)
    starts, sizes = plan.spherical_blocks
    for start, size in zip(starts.tolist(), sizes.tolist(), strict=True):
        nrows[start: start + size] = orthonormal_block(nrows[start: start + size])
    for k, lj in enumerate(plan.mech.loop_joints):
        sl = plan.edge_rows[plan.n_tree + k]
        d = sl.stop - sl.start
        if d > 1 and lj.type != "spherical":  # the leading right singular vectors
            nrows[sl] = rd.svd(nrows[sl])[1][:d]
    orders, values, constraints = [], [], []
    for lp in plan.limbs:
        unit = rd.unit_rows(nrows[lp.rows])
        sv, vt = rd.svd(swap_halves(unit))
        rank = int(rd.rank(sv, tol))
        orders.append(rank)
        values.append(sv[None])
        constraints.append(vt[rank:])
    stack = np.concatenate(constraints, axis=0)
    if stack.shape[0] == 0:
        c_order = 0
    else:
        c_order = int(rd.span(stack, tol, swap=True)[2])  # the order of their union
    return LimbDecisions(np.array([orders], dtype=np.int64), np.array([c_order], dtype=np.int64),
                         tuple(values), tuple(lp.serial for lp in plan.limbs))
