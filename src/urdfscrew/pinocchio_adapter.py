"""The one place where Pinocchio's component order meets the screw layer's.

Pinocchio writes a spatial motion as ``(v ; ω)`` (linear first) and a spatial force as
``(f ; τ)``. The screw layer uses ray coordinates: a twist is ``(ω ; v_O)`` and a wrench
``(f ; m_O)``. So a Motion is reordered and a Force keeps its order. Both must be expressed in
the world frame about the world origin (``pinocchio.ReferenceFrame.WORLD``) for the result to be
a world-frame screw; :func:`twists_from_jacobian` expects such a Jacobian (e.g. ``data.J`` after
``computeJointJacobians``, or ``getFrameJacobian(..., WORLD)``).

No other module reorders components.
"""

from __future__ import annotations

import numpy as np

from .errors import ScrewError
from .screws import Screw, check_vector


def twist_from_motion(motion: object) -> Screw:
    """A world-frame ``pinocchio.Motion`` (or a linear-first 6-vector) as a twist Screw."""
    vec = getattr(motion, "vector", motion)
    v = check_vector(vec, 6, "motion (v ; ω)")
    return Screw(v[3:], v[:3])


def motion_vector_from_twist(twist: Screw) -> np.ndarray:
    """Shape (6,): the linear-first ``(v ; ω)`` vector of a twist (for ``pinocchio.Motion``)."""
    return np.concatenate([twist.s0, twist.s])


def wrench_from_force(force: object) -> Screw:
    """A world-frame ``pinocchio.Force`` (or a 6-vector ``(f ; τ)``) as a wrench Screw."""
    vec = getattr(force, "vector", force)
    v = check_vector(vec, 6, "force (f ; τ)")
    return Screw(v[:3], v[3:])


def force_vector_from_wrench(wrench: Screw) -> np.ndarray:
    """Shape (6,): the ``(f ; τ)`` vector of a wrench (for ``pinocchio.Force``)."""
    return np.concatenate([wrench.s, wrench.s0])


def twists_from_jacobian(jacobian: object) -> np.ndarray:
    """Linear-first Jacobian columns to twist rows.

    Args:
        jacobian: array-like (6, n), world frame about the origin, rows ``(v ; ω)``; or a
            batch (N, 6, n).

    Returns:
        shape (n, 6) (or (N, n, 6)): one twist ``(ω ; v_O)`` per column.
    """
    jac = np.asarray(jacobian, dtype=float)
    if jac.ndim not in (2, 3) or jac.shape[-2] != 6:
        raise ScrewError(f"jacobian must have shape (6, n) or (N, 6, n), got {jac.shape}")
    cols = np.swapaxes(jac, -1, -2)
    return np.concatenate([cols[..., 3:], cols[..., :3]], axis=-1)


def jacobian_from_twists(twists: object) -> np.ndarray:
    """Inverse of :func:`twists_from_jacobian`: shape (n, 6) twist rows -> (6, n) linear first."""
    rows = np.asarray(twists, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != 6:
        raise ScrewError(f"twists must have shape (n, 6), got {rows.shape}")
    return np.concatenate([rows[:, 3:], rows[:, :3]], axis=1).T
