"""First-order freedoms of a mechanism: the null space of its scaled closure Jacobian.

Joint coordinates are scaled so that every one is an angle: prismatic coordinates are divided by
the characteristic length ``L`` (:func:`coordinate_scales`), and the closure residual (length
units) by ``L``. The rows of ``Θ`` (:func:`mechanism_freedoms`) are then an orthonormal basis of
the mechanism's first-order motions in those coordinates, decided with the absolute rank rule of
:mod:`urdfscrew.screws.rank_decisions` on the scaled Jacobian's singular values.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..mechanism.mechanism import Mechanism
from ..mechanism.pinocchio_adapter import joint_kind
from ..screws import rank_decisions as rd
from .equations import closure_equations


def coordinate_scales(mech: Mechanism, held: Sequence[str] = ()) -> np.ndarray:
    """Per free (non-held) joint: ``L`` for prismatic joints, 1 for revolute ones."""
    model = mech.model
    out = []
    for name in mech.free_joints:
        if name in held:
            continue
        prismatic = joint_kind(model.joints[model.getJointId(name)]).type == "prismatic"
        out.append(mech.length if prismatic else 1.0)
    return np.array(out)


def mechanism_freedoms(mech: Mechanism, q: np.ndarray, tol: float, held: Sequence[str] = ()
                       ) -> tuple[np.ndarray, np.ndarray]:
    """First-order freedoms of the mechanism at ``q``.

    Returns:
        (Θ, σ): Θ shape (m, n_free), orthonormal rows in scaled coordinates (module docstring);
        σ the singular values of the scaled closure Jacobian behind ``m``.
    """
    red = mech.rate_reduction(held)
    w = coordinate_scales(mech, held)
    eq = closure_equations(mech, q)
    n = red.shape[1]
    if eq.residual.size == 0 or n == 0:
        return np.eye(n), np.zeros(0)
    jac = eq.jacobian @ red * w[None, :] / mech.length
    sv, vt = rd.svd(jac)
    rank = int(rd.rank(sv, tol, absolute=True))
    return vt[rank:], sv
