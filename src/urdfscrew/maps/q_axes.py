"""The joints a map over q holds: its axes named as joints or ``q<i>``, and a chart completing them.

A q map (:mod:`urdfscrew.maps.workspace`, ``over="q"``) holds its axis joints and its fixed ones
exactly, as an actuator map holds the actuators, and solves the others; :func:`q_joint` reads a
name, :func:`q_chart` completes the named joints to as many independent ones as the mechanism
has freedoms near the drawn configuration (the generic motion's: a drawn configuration at a
change point, with a freedom more than the configurations around it, does not hold one joint
too many).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import numpy as np

from ..analysis.singularities import nearby_configurations
from ..closure.freedoms import mechanism_freedoms
from ..errors import UsageError
from ..mechanism.mechanism import Configuration, Mechanism


def one_coordinate_joints(mech: Mechanism) -> list[str]:
    """The free joints of one freedom (revolute, prismatic, continuous), in q order."""
    model = mech.model
    ones = [j for j in mech.free_joints if model.joints[model.getJointId(j)].nv == 1]
    return sorted(ones, key=lambda j: model.joints[model.getJointId(j)].idx_q)


def q_joint(mech: Mechanism, name: str, what: str) -> str:
    """The joint a q map's axis or fixed value ``name`` holds: a joint name or ``q<i>``.

    Raises:
        UsageError: not a free joint of one coordinate, nor the ``q<i>`` of one.
    """
    model = mech.model
    ones = one_coordinate_joints(mech)
    if name in ones:
        return name
    m = re.fullmatch(r"q(0|[1-9][0-9]*)", name)
    for j in ones if m else ():
        jm = model.joints[model.getJointId(j)]
        if jm.nq == 1 and jm.idx_q == int(m.group(1)):
            return j
    accepted = ", ".join(j + (f" (q{model.joints[model.getJointId(j)].idx_q})"
                              if model.joints[model.getJointId(j)].nq == 1 else "")
                         for j in ones)
    raise UsageError(f"{what} '{name}' is not a coordinate of the map (--over q); accepted: a"
                     f" joint of one coordinate that is not a mimic joint, by name or as q<i>:"
                     f" {accepted or 'none'}")


#: Least share of a joint's rate in the mechanism's remaining freedoms for it to be held
#: independently of the joints already held (:func:`q_chart`; the shares are in [0, 1]).
CHART_MIN = 1e-9


def q_chart(mech: Mechanism, q: np.ndarray, named: Sequence[str],
            actuators: Sequence[str], tol: float) -> tuple[str, ...]:
    """The joints a q map holds: ``named``, completed to a chart of the motion near ``q``.

    The first-order freedoms near ``q`` (:func:`~urdfscrew.closure.freedoms.mechanism_freedoms`,
    orthonormal in coordinates scaled to angles: at ``q``, or at the configuration nearby with
    the fewest of them, :func:`~urdfscrew.analysis.singularities.nearby_configurations`, where
    ``q`` is singular with freedoms the motion around it does not have) give each free joint's
    share of the motion left once the joints already chosen are held (its leverage, in
    [0, 1]). The ``named``
    joints are held whatever their share (a dependent one can make cells unreachable); while
    the chosen ones are fewer than the freedoms, the ``actuators`` are added first (in order)
    then, greedily, the joint of largest share, each only if its share exceeds
    :data:`CHART_MIN`. Returns the held joints in q order.
    """
    theta, _ = mechanism_freedoms(mech, q, tol)  # (m, n_free)
    if theta.shape[0] and mech.loop_joints:  # the generic count, not a change point's
        for near in nearby_configurations(mech, Configuration(q, 0.0), tol, freedoms=theta):
            other, _ = mechanism_freedoms(mech, near.q, tol)
            if other.shape[0] < theta.shape[0]:
                theta = other
    free = list(mech.free_joints)
    lev = theta.T @ theta  # the projector onto the freedoms, in free-joint coordinates
    chosen: list[str] = []
    independent = 0

    def take(j: str) -> bool:
        nonlocal lev, independent
        i = free.index(j)
        if lev[i, i] <= CHART_MIN:
            return False
        col = lev[:, i] / math.sqrt(lev[i, i])
        lev = lev - np.outer(col, col)
        independent += 1
        return True

    for j in named:
        take(j)
        chosen.append(j)
    ones = one_coordinate_joints(mech)
    for j in [a for a in actuators if a in ones]:
        if independent >= theta.shape[0]:
            break
        if j not in chosen and take(j):
            chosen.append(j)
    while independent < theta.shape[0]:
        rest = [j for j in ones if j not in chosen]
        if not rest:
            break
        j = max(rest, key=lambda j: lev[free.index(j), free.index(j)])
        if not take(j):
            break
        chosen.append(j)
    model = mech.model
    return tuple(sorted(chosen, key=lambda j: model.joints[model.getJointId(j)].idx_q))
