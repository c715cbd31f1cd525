"""The direct-singularity (DKS) decision, shared by :func:`urdfscrew.analyse` and the batch.

With the actuators locked the platform is held by its constraint wrenches and the canonical
elimination screws ``Se⊥`` (:mod:`urdfscrew.analysis.actuation`): ``W`` = [platform constraint;
``Se⊥``] (normalised frame), and its locked motion is the reciprocal of ``W``. Index:
``σ_k / σ_1`` of ``W``, ``k = min(6, constraint rows + actuators)``: an actuator without an
elimination screw (zero row) still counts, so the index is 0 there. A kinematically redundant
limb adds its actuation wrenches instead of elimination screws, of which ``min(a, g)`` count
(:mod:`urdfscrew.batch.redundant_limbs`). Under-actuation allows ``max(0, DOF − actuators)``
locked freedoms; a DKS is a locked motion beyond that. With more actuators than DOF (redundant
actuation: a planar 4-RRR) that is 0, so a DKS is ``rank W < 6``: the actuation wrenches and the
constraints no longer span every wrench on the platform (the four elimination lines of the
4-RRR meeting in one point).

At a constraint singularity (CS) the DOF itself rises and the gained motion is left free by the
CS, not by the actuators; what matters is whether the actuators still control the motion the
platform *generically* has. So where the generic motion's limit at the CS is known
(:func:`urdfscrew.analysis.singularities.generic_limit`, in :func:`urdfscrew.analyse`), ``W`` holds
the generic platform constraint (the reciprocal of that limit, ``g`` wrenches), its reciprocal is
the locked motion within the generic motion, and

- DKS ⇔ ``6 − rank W > max(0, generic DOF − actuators)`` (motion spaces compared: the locked
  motion inside the generic one against what under-actuation leaves free);
- the rank threshold is ``√tol`` rather than ``tol``: the limit is known only to about
  ``ε_machine / σ_g`` of the nearby systems (ill-conditioned so close to the CS), ~1e-9. The
  index, from the same matrix, goes to 0 as a DKS is approached along the generic mode, and
  is ~1e-9 at a DKS that coincides with the CS.

Elsewhere, or without the limit (an actuator that does not transmit clearly, transmission
≤ ``100 × tol``), ``W`` holds the constraint here and DKS ⇔ locked DOF ``> max(0, DOF −
actuators)`` (the two agree off a CS, where the locked DOF is ``6 − rank W``). The batch has no
nearby configurations, so it decides with the constraint here everywhere: it agrees with
:func:`urdfscrew.analyse` except at an exact CS (measure zero on a path; near one, the constraint
here already tends to the generic limit, and so does the index). The limit is extrapolated from
nearby configurations, so at an exact CS the index repeats to ~1e-7 (relative) near the world
origin and ~1e-5 for a mechanism 1000 m away (rounding of the closure, amplified near the CS).
"""

from __future__ import annotations

import numpy as np

from ..screws import rank_decisions as rd


def direct_decision(constraint_rows: np.ndarray, perps: np.ndarray, clear: np.ndarray,
                    locked_dof: np.ndarray, dof: np.ndarray, generic_dof: int, n_act: int,
                    tol: float, limit: np.ndarray | None = None,
                    singular_values: np.ndarray | None = None, counted: int | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The direct index and flag of ``N`` configurations (module docstring).

    Args:
        constraint_rows: shape (N, c, 6), the platform constraint (orthonormal rows in the
            normalised frame; zero rows are ignored): the generic limit where ``limit``.
        perps: shape (N, a, 6), unit canonical elimination screws (zero rows: none exists).
        clear: shape (N,), every actuator transmits clearly.
        locked_dof: shape (N,), the locked DOF here (velocity closure or the wrench matrix).
        dof: shape (N,), the platform DOF here.
        generic_dof: ``6 −`` the generic constraint order.
        n_act: the number of actuators.
        tol: rank tolerance.
        limit: shape (N,), ``constraint_rows`` is the generic limit at a CS (default: nowhere).
        singular_values: those of ``W`` = [constraint_rows; perps] when the caller has them
            already (the same matrix; default: computed here).
        counted: how many of the ``a`` actuation rows count in ``k`` (default ``a``); fewer
            where a kinematically redundant limb's actuators hold at most its generic motion
            order (:func:`urdfscrew.batch.redundant_limbs.counted_rows`).

    Returns:
        (index (N,), flag (N,)).
    """
    rows = np.concatenate([constraint_rows, perps], axis=1)
    n = rows.shape[0]
    limit = np.zeros(n, bool) if limit is None else np.asarray(limit, bool)
    dof, locked_dof = np.asarray(dof), np.asarray(locked_dof)
    old = locked_dof > np.maximum(0, dof - n_act)
    if rows.shape[1] == 0:
        return np.zeros(n), old
    sv = rd.svd(rows, compute_uv=False) if singular_values is None else singular_values
    # Every actuator counts, also one whose Se⊥ does not exist (zero row): locking it then adds
    # no constraint, the platform keeps a motion the actuators should control, and σ_k = 0
    # (the index is 0 where that DKS is flagged, not 1).
    k = np.minimum(6, (np.linalg.norm(constraint_rows, axis=-1) > 0).sum(axis=1)
                   + (perps.shape[1] if counted is None else int(counted)))
    index = np.where(k > 0, rd.index_ratio(sv, k), 0.0)
    rank = np.where(limit, rd.rank(sv, np.sqrt(tol)), rd.rank(sv, tol))
    within = (6 - rank) > max(0, generic_dof - n_act)
    return index, np.where(limit & np.asarray(clear, bool), within, old)

