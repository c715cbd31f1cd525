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


def limit_masks(mech: Mechanism, qs: np.ndarray) -> dict[str, np.ndarray]:
    """Per joint beyond its limits at some row of ``qs`` (N, nq), the rows where it is (N,).

    The rule of :func:`outside_limits` (module docstring); rows of NaN (samples not
    assembled) are never outside. Joints within their limits everywhere are left out.
    """
    model = mech.model
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    lo, hi = np.asarray(model.lowerPositionLimit), np.asarray(model.upperPositionLimit)
    out = {}
    for j in range(1, model.njoints):
        jm = model.joints[j]
        kind = joint_kind(jm).type
        if jm.nq != 1 or kind not in ("revolute", "prismatic"):
            continue
        a, b = float(lo[jm.idx_q]), float(hi[jm.idx_q])
        if not (np.isfinite(a) and np.isfinite(b)) or a > b:
            continue
        v = qs[:, jm.idx_q]
        slack = LIMIT_SLACK * (mech.length if kind == "prismatic" else 1.0)
        with np.errstate(invalid="ignore"):
            if kind == "revolute":  # the turn of v nearest above a: inside if it is <= b
                k = np.ceil((a - slack - v) / (2.0 * np.pi))
                beyond = v + 2.0 * np.pi * k > b + slack
            else:
                beyond = (v < a - slack) | (v > b + slack)
        beyond &= np.isfinite(v)
        if beyond.any():
            out[model.names[j]] = beyond
    return out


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
