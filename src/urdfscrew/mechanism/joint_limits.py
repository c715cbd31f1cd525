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


def outside_limits(mech: Mechanism, q: np.ndarray) -> tuple[OutsideLimit, ...]:
    """The one-coordinate revolute and prismatic tree joints of ``q`` beyond their limits.

    Args:
        mech: the mechanism; q: shape (nq,), a configuration.

    Returns:
        Per joint outside (module docstring), in the model's order.
    """
    model = mech.model
    lo, hi = np.asarray(model.lowerPositionLimit), np.asarray(model.upperPositionLimit)
    out = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq != 1:
            continue
        kind = joint_kind(jm).type
        if kind not in ("revolute", "prismatic"):
            continue
        a, b, v = float(lo[jm.idx_q]), float(hi[jm.idx_q]), float(q[jm.idx_q])
        if not (np.isfinite(a) and np.isfinite(b)) or a > b:
            continue
        slack = LIMIT_SLACK * (mech.length if kind == "prismatic" else 1.0)
        if kind == "revolute":
            # the turn of v nearest the interval: inside if any lies in [a, b]
            k = np.ceil((a - slack - v) / (2.0 * np.pi))
            inside = v + 2.0 * np.pi * k <= b + slack
        else:
            inside = a - slack <= v <= b + slack
        if not inside:
            out.append(OutsideLimit(model.names[j], v, a, b,
                                    "rad" if kind == "revolute" else "length"))
    return tuple(out)
