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
from .kinematics_kernels import orthonormal_rows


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


class OneLayout(NamedTuple):
    """Where :func:`decisions_of_one` finds its rows (a plan's structure, made once).

    Attributes:
        spherical: the rows of the spherical loop joints, 3 each, in order (int array).
        other_loops: the row slices of the other loop joints of several freedoms.
        groups: the limbs with one row count, and their rows stacked (limbs, rows) per group.
        serial: every limb is serial.
    """

    spherical: np.ndarray
    other_loops: tuple[slice, ...]
    groups: tuple[tuple[tuple[int, ...], np.ndarray], ...]
    serial: bool


def one_layout(plan) -> OneLayout:
    """The :class:`OneLayout` of a :class:`~urdfscrew.batch.plan.BatchPlan`."""
    starts, _ = plan.spherical_blocks  # a spherical joint has 3 rows (loop_joints.row_table)
    others = []
    for k, lj in enumerate(plan.mech.loop_joints):
        sl = plan.edge_rows[plan.n_tree + k]
        if sl.stop - sl.start > 1 and lj.type != "spherical":
            others.append(sl)
    by_count: dict[int, list[int]] = {}
    for k, lp in enumerate(plan.limbs):
        by_count.setdefault(len(lp.rows), []).append(k)
    groups = tuple((tuple(ks), np.stack([plan.limbs[k].rows for k in ks]))
                   for ks in by_count.values())
    return OneLayout((starts[:, None] + np.arange(3)[None, :]).ravel(), tuple(others), groups,
                     all(lp.serial for lp in plan.limbs))


def decisions_of_one(plan, normalised: np.ndarray, tol: float) -> LimbDecisions | None:
    """:meth:`BatchPlan.normalised_limb_decisions` of one configuration, without the batch.

    Args:
        plan: the :class:`~urdfscrew.batch.plan.BatchPlan`.
        normalised: shape (rows, 6), the configuration's normalised screw rows.
        tol: rank tolerance.

    Returns:
        The decisions (N = 1): the same joint bases (the spherical loop joints' rows
        orthonormalised by :func:`~urdfscrew.batch.kinematics_kernels.orthonormal_rows`, all
        at once, the other multi-freedom loop joints' replaced by their leading right
        singular vectors), the same SVDs of the limbs' swapped unit rows (the limbs of one row
        count in one call) and of the stacked limb constraints, the same rank rules: the
        batch's orders and singular values, bit for bit (each row's products and each
        matrix's decomposition are those of the batch). None where a limb is not serial (its
        velocity closure is the batch's to decide).
    """
    layout = plan.one_layout
    if not layout.serial:
        return None
    nrows = np.array(normalised, dtype=float)
    rows = layout.spherical
    if rows.size:
        nrows[rows] = orthonormal_rows(nrows[rows].reshape(-1, 3, 6)).reshape(-1, 6)
    for sl in layout.other_loops:  # the leading right singular vectors
        nrows[sl] = rd.svd(nrows[sl])[1][: sl.stop - sl.start]
    n = len(plan.limbs)
    orders, values, bases = [0] * n, [None] * n, [None] * n
    for ks, stacked in layout.groups:
        sv, vt = rd.svd(swap_halves(rd.unit_rows(nrows[stacked])))
        for i, k in enumerate(ks):
            orders[k] = r = int(rd.rank(sv[i], tol))
            values[k] = sv[i: i + 1]
            bases[k] = vt[i, r:]
    stack = np.concatenate(bases, axis=0)
    c_order = int(rd.span(stack, tol, swap=True)[2]) if stack.shape[0] else 0  # their union's
    return LimbDecisions(np.array([orders], dtype=np.int64), np.array([c_order], dtype=np.int64),
                         tuple(values), tuple(lp.serial for lp in plan.limbs))
