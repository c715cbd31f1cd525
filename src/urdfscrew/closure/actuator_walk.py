"""Actuator values reached from the start along the straight actuator path (continuation).

Damped Newton from the start (:func:`urdfscrew.closure.closing.close_loops`) converges to *an*
assembly mode, not necessarily the start's: with the crank of a slider-crank turned by 2 rad
in one go, it lands on the other branch (the slider on the far side of the crank's pivot),
where a sweep from the same start, following the values continuously, stays on the start's.
So ``assemble(actuators=...)`` walks there as a sweep would: the held values stepped from the
start's own values to the targets in steps of at most :data:`WALK_STEP` (rad, or ``× L`` for a
prismatic joint), the loops closed at each from the last, so the result lies on the assembly
mode connected to the start by that path (the mode ``sweep --from-actuators START
--to-actuators TARGET`` ends in). Where the path leaves the start's mode (a fold of the
forward kinematics on the way), the walk gives up and the caller falls back to Newton from the
start, saying so (:attr:`~urdfscrew.mechanism.configuration.Configuration.note`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.pinocchio_adapter import joint_kind
from .closing import close_loops

#: Largest step of a walked actuator value: rad, or times ``L`` for a prismatic joint.
WALK_STEP = 0.05


def walk_steps(mech: Mechanism, q_start: np.ndarray, targets: Mapping[str, float]) -> int:
    """How many steps of at most :data:`WALK_STEP` take the held values from ``q_start``."""
    model = mech.model
    worst = 0.0
    for name, value in targets.items():
        jm = model.joints[model.getJointId(name)]
        unit = mech.length if joint_kind(jm).type == "prismatic" else 1.0
        worst = max(worst, abs(float(value) - mech.joint_value(q_start, name)) / unit)
    return int(np.ceil(worst / WALK_STEP)) if np.isfinite(worst) else 0


def walk_actuators(mech: Mechanism, q_start: np.ndarray, targets: Mapping[str, float],
                   red: np.ndarray, thresh: float, max_iter: int
                   ) -> tuple[Configuration | None, float | None]:
    """The held values ``targets`` reached from ``q_start`` along the straight path of values.

    Args:
        mech: the mechanism.
        q_start: shape (nq,), the start (mimic joints applied); its loops are closed first,
            holding its own values.
        targets: actuated joint -> value (rad or length units).
        red: shape (nv, n): the rate reduction with the actuators (and any other held joints)
            held.
        thresh: closure tolerance (length units).
        max_iter: Newton iteration limit of each step.

    Returns:
        (the configuration, None), or (None, the fraction of the path where the loops could not
        be closed: 0 when the start itself cannot be closed holding its own values), or (None,
        None) when one step is enough (Newton from the start is the walk).
    """
    n = walk_steps(mech, q_start, targets)
    if n <= 1:
        return None, None
    names = list(targets)
    start = np.array([mech.joint_value(q_start, a) for a in names])
    goal = np.array([float(targets[a]) for a in names])
    q = np.array(q_start, dtype=float)
    total = 0
    for k in range(n + 1):
        values = start + (k / n) * (goal - start)
        for a, v in zip(names, values, strict=True):
            mech.set_joint_value(q, a, float(v))
        try:
            done = close_loops(mech, mech.apply_mimic(q), red, thresh, max_iter)
        except AssemblyError:
            return None, k / n
        q, total = done.q.copy(), total + done.iterations
    return Configuration(q, done.residual, done.residuals, total), None
