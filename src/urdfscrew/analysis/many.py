"""``analyse_many``: the analysis of many assembled configurations at the engine's speed.

The batched engine (:class:`urdfscrew.batch.plan.BatchPlan`: every span, reciprocal and union of
N configurations as batched SVDs, decided by the rules of one configuration) behind sweeps and
maps, as a library call: numpy in, read-only arrays out. Each configuration's loops are checked
closed first (as :func:`~urdfscrew.analysis.mechanism_analysis.analyse` does), and the generic
orders are found once, near the first configuration (as a sweep does, with the batched rule of
:func:`~urdfscrew.analysis.mechanism_analysis.generic_orders`), unless given, so the flags and
indices are those ``analyse`` decides at each configuration of that region.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from ..batch.batch_result import BatchResult
from ..closure.equations import ASSEMBLY_TOL, check_closed
from ..errors import UsageError
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws.systems import DEFAULT_TOL, check_tol
from .mechanism_analysis import generic_orders
from .singularities import batch_plan


def analyse_many(mech: Mechanism, qs: object, actuators: Sequence[str] | None = None,
                 tol: float | None = None, generic_constraint_order: int | None = None,
                 generic_limb_orders: Sequence[int] | None = None,
                 check: bool = True) -> BatchResult:
    """Mobility and singularity indices of N assembled configurations at once.

    Args:
        mech: the mechanism (with a platform).
        qs: shape (N, nq), assembled Pinocchio configurations (e.g. ``SweepResult.q`` rows,
            ``mech.assemble(...).q`` stacked).
        actuators: actuated joints (default: the model's).
        tol: rank tolerance (default :data:`~urdfscrew.screws.systems.DEFAULT_TOL`).
        generic_constraint_order: the platform constraint order away from constraint
            singularities; default, with ``generic_limb_orders``: found near the first
            configuration (nearby assembled configurations, as ``analyse`` does).
        generic_limb_orders: per limb, its motion order away from singularities.
        check: check that every configuration closes its loops (to ``1e-10 L``, as
            ``analyse``); about 10 µs per configuration.

    Returns:
        A frozen :class:`~urdfscrew.batch.batch_result.BatchResult` of read-only arrays, one
        entry per configuration: ``dof``, ``translations``, ``rotations``, ``constraint_order``,
        ``redundant_constraints``, ``lie_closed``, ``locked_dof`` (as
        :class:`~urdfscrew.analysis.mobility.MobilityResult`), ``index_inverse``,
        ``index_direct``, ``index_constraint`` and the flags ``inverse``, ``direct``,
        ``constraint``, ``underactuated`` (as ``Singularity.indices`` and its flags),
        ``platform_pose`` shape (N, 6) (as ``Analysis.platform_pose``), and the generic order
        and tolerance used. ``to_dict()`` gives lists.

    Raises:
        UsageError: ``qs`` not of shape (N, nq), empty, or not finite.
        AssemblyError: a configuration does not close its loops (its index and the worst loop
            named).
        AnalysisError: no platform.
    """
    tol = check_tol(DEFAULT_TOL if tol is None else tol)
    tol = max(tol, mech.rank_floor)  # decisions above a file's rounding (closure.mounting)
    q = np.asarray(qs, dtype=float)
    nq = mech.model.nq
    if q.ndim == 1 and q.size == nq:
        q = q[None, :]
    if q.ndim != 2 or q.shape[1] != nq or q.shape[0] == 0:
        raise UsageError(f"qs must have shape (N, {nq}) with N at least 1, got {q.shape}")
    if not np.all(np.isfinite(q)):
        raise UsageError("qs must be finite (no NaN or inf)")
    plan = batch_plan(mech, actuators)
    if check:
        for i, row in enumerate(q):
            check_closed(mech, row, ASSEMBLY_TOL, f"configuration {i} (of {q.shape[0]})")
    limbs = generic_limb_orders
    if generic_constraint_order is None:
        generic = generic_orders(mech, Configuration(q[0].copy(), 0.0), tol)
        generic_constraint_order = generic.generic_constraint_order
        limbs = generic.generic_limb_orders if limbs is None else limbs
    result = plan.analyse(q, tol, generic_constraint_order, limbs)
    poses = np.array([mech.platform_xyzrpy(row) for row in q])
    result = replace(result, platform_pose=poses)
    for value in result.__dict__.values():
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return result
