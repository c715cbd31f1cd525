"""The batched analysis of limbs coupled by mimic joints: one configuration at a time.

The engine of :class:`~urdfscrew.batch.plan.BatchPlan` decides the platform from the limb systems
(their union and its reciprocal), which is wrong where a mimic joint couples limbs
(:mod:`urdfscrew.batch.coupled_limbs`). For such a mechanism :meth:`BatchPlan.analyse` comes
here: each configuration goes through :func:`~urdfscrew.batch.coupled_limbs.coupled_platform`,
the very rule :func:`urdfscrew.analyse` uses for it, so the DOF, type, Lie closure, locked DOF,
flags and the direct and inverse indices agree with ``analyse`` (at the same generic order).
The limb constraint orders and limb motion indices are the batch's own, limb by limb (the limbs
are what they are). ``index_constraint`` is NaN (not defined for coupled limbs) and
``stack_singular_values`` holds the singular values of the platform twists of the freedoms
(normalised frame) instead of the stacked limb constraints. Speed: one velocity closure (two with
actuators) per configuration, as a single analysis.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..screws import rank_decisions as rd
from .batch_result import BatchResult
from .coupled_limbs import coupled_platform, cross_limb_mimics

__all__ = ["analyse_coupled", "cross_limb_mimics"]


def analyse_coupled(plan, q: np.ndarray, tol: float, generic_constraint_order: int | None,
                    generic_limb_orders: Sequence[int] | None) -> BatchResult:
    """:meth:`BatchPlan.analyse` of ``q`` (N, nq) for a mechanism with coupled limbs.

    ``generic_constraint_order``: ``6 −`` the generic DOF (default: the largest constraint
    order in the batch, as the engine's default).
    """
    mech, acts = plan.mech, tuple(plan.actuators)
    n = q.shape[0]
    couplings = len(cross_limb_mimics(mech))
    free = [coupled_platform(mech, row, tol) for row in q]
    dof = np.array([c.dof for c in free], dtype=np.int64)
    c_order = 6 - dof
    generic = int(c_order.max()) if generic_constraint_order is None \
        else int(generic_constraint_order)
    gdof = 6 - generic
    full = [coupled_platform(mech, row, tol, acts, gdof) for row in q] if acts else free
    decisions = plan.limb_decisions(q, tol)
    limb_c = 6 - np.asarray(decisions.limb_orders, dtype=np.int64).reshape(n, -1)
    limb_idx = np.ones(limb_c.shape)
    if generic_limb_orders is not None:
        limb_idx = np.asarray(plan.limb_motions(q, generic_limb_orders, tol)[1],
                              dtype=float).reshape(limb_c.shape)
    rotations = np.array([c.motion.rotations for c in free], dtype=np.int64)
    lie = np.array([bool(rd.lie_closed(c.motion.normalised_basis, None, tol)) for c in free])
    nan = np.full(n, np.nan)
    locked = np.full(n, -1, dtype=np.int64)
    inverse = direct = under = np.zeros(n, bool)
    i_inv, i_dir = nan.copy(), nan.copy()
    if acts:
        locked = np.array([c.locked.order for c in full], dtype=np.int64)
        inverse = np.array([c.idle_actuated for c in full])
        direct = locked > np.maximum(0, dof - len(acts))
        under = np.full(n, len(acts) < gdof)
        i_inv = np.array([c.index_inverse for c in full])
        i_dir = np.array([c.index_direct for c in full])
    sv = np.zeros((n, 6))
    for i, c in enumerate(free):
        s = c.motion.singular_values[:6]
        sv[i, : s.size] = s
    return BatchResult(dof, dof - rotations, rotations, c_order,
                       limb_c.sum(axis=1) + couplings - c_order, lie, locked, i_inv, i_dir,
                       nan.copy(), inverse, direct, c_order < generic, under, limb_c, limb_idx,
                       generic, tol, sv)
