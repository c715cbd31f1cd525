"""An assembled configuration of a mechanism, and a labelled joint screw."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import UsageError
from ..formats.mechanism_format import MAX_COORDINATE
from ..screws.screw import Screw


@dataclass(frozen=True)
class Configuration:
    """An assembled configuration.

    Attributes:
        q: shape (nq,), Pinocchio configuration vector.
        residual: largest loop-closure residual (length units, angles times ``L``).
        residuals: per loop joint, the norm of its residual.
        iterations: Newton iterations used to assemble it (0 if given as is).
        pose_deviation: after assembling to a pose, how far the target is off the platform's
            motion (length units: the norm of the x, y, z, roll, pitch, yaw differences, angles
            times ``L``; see :mod:`urdfscrew.closure.assembly`), only the given coordinates
            counted for a named pose; None otherwise.
        pose_target: after assembling to a pose, the coordinates given and their target values
            by name (``x y z roll pitch yaw``: length units, radians; all six for a six-number
            pose, the named ones for a named pose); None otherwise.
        pose_held: after assembling to a named pose, the free coordinates it did not name,
            held at their value in the starting configuration, by name (length units,
            radians; the others followed the motion); None otherwise.
        actuator_deviation: after holding actuator values that over-determine the mechanism
            (more actuators than the freedoms they control), per actuator the value reached
            minus the value given (rad or length units; :mod:`urdfscrew.closure.overdetermined`);
            None otherwise.
        note: how actuator values were reached when it is not along the straight path of
            values from the start (:mod:`urdfscrew.closure.actuator_walk`: that path leaves the
            start's assembly mode, so Newton from the start decided the mode), in words; None
            otherwise.
    """

    q: np.ndarray
    residual: float
    residuals: dict[str, float] = field(default_factory=dict)
    iterations: int = 0
    pose_deviation: float | None = None
    pose_target: dict[str, float] | None = None
    actuator_deviation: dict[str, float] | None = None
    pose_held: dict[str, float] | None = None
    note: str | None = None

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"q": self.q.tolist(), "residual": self.residual,
                "residuals": dict(self.residuals), "iterations": self.iterations,
                "pose_deviation": self.pose_deviation,
                "pose_target": None if self.pose_target is None else dict(self.pose_target),
                "actuator_deviation": (None if self.actuator_deviation is None
                                       else dict(self.actuator_deviation)),
                "pose_held": None if self.pose_held is None else dict(self.pose_held),
                "note": self.note}


@dataclass(frozen=True)
class JointScrew:
    """A labelled world-frame joint screw.

    Attributes:
        label: the joint name, with the freedom in brackets for multi-DOF loop joints.
        joint: the joint name.
        screw: the twist of the joint's child relative to its parent per unit rate.
        loop: True for a loop joint.
        mimics: for a mimic joint, the joint it follows and the multiplier.
    """

    label: str
    joint: str
    screw: Screw
    loop: bool = False
    mimics: tuple[str, float] | None = None


def checked_q(q: object, nq: int, joint_names: Sequence[str]) -> np.ndarray:
    """A configuration vector validated: shape (nq,), finite, within ±MAX_COORDINATE.

    ``q``: numbers, or a :class:`Configuration` (its q); ``joint_names`` are named in the error.

    Raises:
        UsageError: not numbers, the wrong count, NaN or inf, or a value out of range.
    """
    if isinstance(q, Configuration):
        q = q.q
    if type(q) is np.ndarray and q.dtype == np.float64 and q.shape == (nq,) and nq:
        # the usual case in one reduction: NaN fails the comparison, inf exceeds the bound
        if float(np.abs(q).max()) <= MAX_COORDINATE:
            return q
    try:
        arr = np.asarray(q, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise UsageError(f"q must be {nq} numbers, got {q!r}") from None
    if arr.shape != (nq,):
        raise UsageError(f"q has {arr.size} values; this model needs {nq}"
                         f" (joints: {', '.join(joint_names)})")
    if not np.all(np.isfinite(arr)):
        raise UsageError("q must be finite (no NaN or inf)")
    if arr.size and float(np.abs(arr).max()) > MAX_COORDINATE:
        raise UsageError(f"q values must lie within ±{MAX_COORDINATE:g} (radians and length"
                         f" units), got {float(np.abs(arr).max()):g}")
    return arr
