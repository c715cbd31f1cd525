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
