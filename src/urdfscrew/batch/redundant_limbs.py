"""Kinematically redundant limbs and their actuation wrenches (one rule for one and N samples).

A serial limb (no internal loop, no mimic joint) with more joint freedoms ``n`` than its generic
motion order ``g`` has a *self-motion*: ``n − g`` independent joint rates that leave the platform
still (a 7R arm's elbow swinging about its shoulder–wrist line). An actuated joint on it has no
elimination screw (seed §4.3: the other joints of the limb span the limb's whole motion), at every
configuration: that says nothing about a singularity. For such a limb, therefore:

- an **inverse singularity** is decided on a loss of platform motion only: its motion order
  below ``g`` (the limb motion index of :meth:`urdfscrew.batch.plan.BatchPlan.limb_motion_index`),
  whatever its actuators; their transmissions do not enter the inverse index;
- its **actuation wrenches**, the rows it adds to the direct-singularity matrix
  (:mod:`urdfscrew.batch.direct_decision`), are an orthonormal basis of
  ``E = W ⊖ C``: ``W`` the reciprocal of the span of its *passive* joints (the wrenches the limb
  exerts with its actuators locked), ``C`` its constraint system (``C ⊆ W``). For a limb with one
  actuator ``E`` is spanned by its canonical elimination screw; in general its dimension is
  ``g`` minus the order of the passive span. Of those rows, ``min(a, g)`` count (``a`` the
  limb's actuators): a limb's actuators control at most its ``g`` motions.

The generic order is the one given (nearby configurations); without it, ``min(6, n)``: the
generic rank of ``n`` screws in general position.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..mechanism.memo import by_mechanism

#: Eigenvalues of ``P_W − P_C`` above this are ``E``'s (the difference of nested projectors has
#: eigenvalues 0 and 1 up to round-off).
_HALF = 0.5


def serial_limbs(mech) -> tuple[bool, ...]:
    """Per limb: its motion system is the span of its joint screws (no internal loop, no mimic).

    Structural: kept on the mechanism (:func:`~urdfscrew.mechanism.memo.by_mechanism`).
    """
    def build() -> tuple[bool, ...]:
        g = mech.graph
        return tuple(lb.internal_loops == 0 and not any(g.edges[i].name in mech.mimic
                                                        for i in lb.edges) for lb in g.limbs)

    return by_mechanism(mech, "serial limbs", None, build)


def limb_freedoms(mech) -> tuple[int, ...]:
    """Per limb: its joint freedoms (screw rows); kept on the mechanism."""
    def build() -> tuple[int, ...]:
        g = mech.graph
        return tuple(sum(len(g.edges[i].dofs) for i in lb.edges) for lb in g.limbs)

    return by_mechanism(mech, "limb freedoms", None, build)


def redundant_limbs(mech, generic_limb_orders: Sequence[int] | None = None) -> tuple[bool, ...]:
    """Per limb: serial, with more joint freedoms than its generic motion order."""
    n = limb_freedoms(mech)
    gen = (tuple(min(6, k) for k in n) if generic_limb_orders is None
           else tuple(int(x) for x in generic_limb_orders))
    return tuple(s and k > g for s, k, g in zip(serial_limbs(mech), n, gen, strict=True))


def counted_rows(mech, limb_of_actuator: Sequence[int],
                 generic_limb_orders: Sequence[int] | None = None) -> int:
    """How many actuation rows count in the direct index.

    ``a`` per ordinary limb, ``min(a, g)`` per redundant one (``a`` its actuators, ``g`` its
    generic order).
    """
    red = redundant_limbs(mech, generic_limb_orders)
    n = limb_freedoms(mech)
    gen = (tuple(min(6, k) for k in n) if generic_limb_orders is None
           else tuple(int(x) for x in generic_limb_orders))
    count = 0
    for k in sorted(set(limb_of_actuator)):
        a = sum(1 for x in limb_of_actuator if x == k)
        count += min(a, gen[k]) if red[k] else a
    return count


def actuation_wrenches(w_rows: np.ndarray, c_rows: np.ndarray, width: int) -> np.ndarray:
    """An orthonormal basis of ``span(w_rows) ⊖ span(c_rows)`` per configuration, zero-padded.

    Args:
        w_rows: shape (N, r, 6), orthonormal rows of ``W`` (zero rows ignored), normalised frame.
        c_rows: shape (N, c, 6), orthonormal rows of ``C ⊆ W`` (zero rows ignored).
        width: rows of the result (the limb's actuators).

    Returns:
        Shape (N, width, 6): the basis of ``E`` first (largest eigenvalue of ``P_W − P_C``
        first), zero rows after.
    """
    n = w_rows.shape[0]
    dp = np.einsum("nki,nkj->nij", w_rows, w_rows)
    if c_rows.shape[1]:
        dp = dp - np.einsum("nki,nkj->nij", c_rows, c_rows)
    vals, vecs = np.linalg.eigh(dp)
    order = np.argsort(-vals, axis=1)
    vals = np.take_along_axis(vals, order, axis=1)
    vecs = np.take_along_axis(vecs, order[:, None, :], axis=2)
    keep = vals > _HALF
    rows = np.swapaxes(vecs, 1, 2) * keep[..., None]  # (N, 6, 6): eigenvectors as rows
    # A sign convention (largest component positive), so the rows do not flip between calls.
    big = np.argmax(np.abs(rows), axis=2)
    sign = np.sign(np.take_along_axis(rows, big[..., None], axis=2))
    rows = rows * np.where(sign == 0, 1.0, sign)
    out = np.zeros((n, width, 6))
    m = min(width, 6)
    out[:, :m] = rows[:, :m]
    return out
