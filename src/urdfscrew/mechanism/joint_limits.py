"""Joint limits: which joints of a configuration lie outside the limits the file gives.

The analysis is of the kinematics: assembly, sweeps and maps never impose joint limits (a
closed loop solved within limits is another problem), so a configuration can hold a joint
beyond the ``<limit>`` of its file. :func:`outside_limits` finds those, for the one-coordinate
revolute and prismatic tree joints with finite limits (continuous joints have none). A revolute
joint's angle is a turn: it is outside only when no whole number of turns brings it inside
(4.95 rad within ±3.14 is −1.33 rad, the same configuration of the mechanism).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .memo import by_mechanism
from .pinocchio_adapter import joint_kind

if TYPE_CHECKING:
    from .mechanism import Mechanism

#: Slack on a limit (rad, or times ``L`` for a prismatic joint): values typed to the limit.
LIMIT_SLACK = 1e-9


class OutsideLimit(NamedTuple):
    """A joint beyond its limits: name, value, lower, upper, and their unit (rad, or length)."""

    joint: str
    value: float
    lower: float
    upper: float
    unit: str

    def words(self) -> str:
        """``"joint R2 at 2.1 rad is outside its limits [-1.57, 1.57]"``."""
        u = "" if self.unit == "length" else f" {self.unit}"
        return (f"joint {self.joint} at {self.value:.4g}{u} is outside its limits"
                f" [{self.lower:.4g}, {self.upper:.4g}]")


def _limit_table(mech: Mechanism) -> tuple[tuple[str, ...], np.ndarray, np.ndarray,
                                             np.ndarray, np.ndarray, np.ndarray]:
    """The joints with finite limits: names, q indices, lower, upper, slack, revolute mask.

    The one-coordinate revolute and prismatic tree joints with finite ``lower <= upper``, in
    the model's order; the slack is :data:`LIMIT_SLACK` (times ``L`` for a prismatic joint).
    It depends on the mechanism alone (kept on it by
    :func:`~urdfscrew.mechanism.memo.by_mechanism`).
    """
    model = mech.model
    lo, hi = np.asarray(model.lowerPositionLimit), np.asarray(model.upperPositionLimit)
    names, idx, lower, upper, slack, revolute = [], [], [], [], [], []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        kind = joint_kind(jm).type
        if jm.nq != 1 or kind not in ("revolute", "prismatic"):
            continue
        a, b = float(lo[jm.idx_q]), float(hi[jm.idx_q])
        if not (np.isfinite(a) and np.isfinite(b)) or a > b:
            continue
        names.append(model.names[j])
        idx.append(jm.idx_q)
        lower.append(a)
        upper.append(b)
        slack.append(LIMIT_SLACK * (mech.length if kind == "prismatic" else 1.0))
        revolute.append(kind == "revolute")
    return (tuple(names), np.array(idx, dtype=np.intp), np.array(lower), np.array(upper),
            np.array(slack), np.array(revolute, dtype=bool))


def limit_masks(mech: Mechanism, qs: np.ndarray) -> dict[str, np.ndarray]:
    """Per joint beyond its limits at some row of ``qs`` (N, nq), the rows where it is (N,).

    The rule of :func:`outside_limits` (module docstring); rows of NaN (samples not
    assembled) are never outside. Joints within their limits everywhere are left out.
    """
    names, idx, a, b, slack, revolute = by_mechanism(mech, "joint limits", None,
                                                     lambda: _limit_table(mech))
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    if not names:
        return {}
    v = qs[:, idx]
    with np.errstate(invalid="ignore"):
        # revolute: the turn of v nearest above a, inside if it is <= b; prismatic: as it is
        k = np.ceil((a - slack - v) / (2.0 * np.pi))
        beyond = np.where(revolute, v + 2.0 * np.pi * k > b + slack,
                          (v < a - slack) | (v > b + slack))
    beyond &= np.isfinite(v)
    return {name: beyond[:, j] for j, name in enumerate(names) if beyond[:, j].any()}


def outside_limits(mech: Mechanism, q: np.ndarray) -> tuple[OutsideLimit, ...]:
    """The one-coordinate revolute and prismatic tree joints of ``q`` beyond their limits.

    Args:
        mech: the mechanism; q: shape (nq,), a configuration.

    Returns:
        Per joint outside (module docstring), in the model's order.
    """
    model = mech.model
    out = []
    for name in limit_masks(mech, np.asarray(q, dtype=float)[None]):
        jm = model.joints[model.getJointId(name)]
        kind = joint_kind(jm).type
        out.append(OutsideLimit(name, float(q[jm.idx_q]), float(model.lowerPositionLimit[jm.idx_q]),
                                float(model.upperPositionLimit[jm.idx_q]),
                                "rad" if kind == "revolute" else "length"))
    return tuple(out)
