"""Folds: configurations where the closure, with the driven coordinates held, loses rank.

At a fold (a limb stretched to its reach when a pose is driven, a direct singularity when the
actuators are driven) the closure equations ``r(q) = 0`` have a double root. Newton's method
converges there only linearly, and a residual ``ε`` leaves the coordinates ``O(√(ε / L))`` off
the singular point: with the closure tolerance ``1e-10 L`` an index that is 0 at the fold reads
about ``1e-5`` at the configuration Newton returns, far above the rank tolerance.

:func:`polish_fold` locates the fold itself. It solves the extended (Moore–Spence) system

    r(q) = 0,    J(q) v = 0,    N₀ᵀ v = 0,    vᵀ v = 1,

for the configuration ``q`` and the lost direction ``v`` of the free coordinates, where ``J`` is
the closure Jacobian with the held joints removed and ``N₀`` spans its exact null space at the
start (idle freedoms, which have nothing to do with the fold). A fold is a regular solution of
this system, so Gauss–Newton converges quadratically, to machine precision. Where the target is
not on a fold (two nearby solutions rather than a double root) the system has no solution
within the closure tolerance and the configuration is returned unchanged (None).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import PoseGoal
from .equations import ASSEMBLY_TOL, closure_equations

#: Singular values of the held closure Jacobian below this fraction of the largest are exact
#: zeros (idle or undriven freedoms); between it and :data:`NEAR_FOLD` they mark a nearby fold.
EXACT_NULL = 1e-11
NEAR_FOLD = 1e-3
#: Largest move from ``q`` to the fold (free coordinates, rad or length / L): Newton stops
#: ``O(√(tol))`` from a fold, so anything farther is another singular point.
MAX_MOVE = 1e-3
#: Gauss–Newton iterations without the extended residual halving, while it is still far from
#: an accepted fold, after which there is no fold to find: at a regular solution (a fold) the
#: iteration converges quadratically; it stalls only at a least-squares point with a nonzero
#: residual, where the target lies next to a fold but not on it (two close solutions).
STALL = 3
#: "Far": the closure residual above this many times the tolerance, or the lost direction's
#: image ``|J v| / σ₁`` above this many times the accepted ``1e-9``.
FAR = 1e3


class FoldPoint(NamedTuple):
    """A located fold: the configuration and, on a path, its parameter."""

    state: Configuration
    t: float


#: The driven values of a path at ``t``: held joint values, and the target pose or None.
Drive = Callable[[float], tuple[Mapping[str, float], "pin.SE3 | PoseGoal | None"]]


def polish_fold(mech: Mechanism, q: np.ndarray, held: Sequence[str] = (),
                target: pin.SE3 | PoseGoal | None = None, tol: float = ASSEMBLY_TOL,
                max_iter: int = 30, drive: Drive | None = None, t: float = 0.0,
                max_dt: float = 0.0) -> FoldPoint | None:
    """The fold next to an assembled ``q``, or None if ``q``'s target is not on a fold.

    Args:
        mech: the mechanism.
        q: shape (nq,), an assembled configuration (held joints at their values).
        held: joints held at their value in ``q`` (e.g. the actuators of an actuator path).
        target: the platform pose held (a pose path; a named pose holds its given
            coordinates), or None.
        tol: closure tolerance relative to ``mech.length`` (that of :func:`assemble`).
        max_iter: Gauss–Newton iteration limit.
        drive: on a path, the held values and target as functions of the path parameter; the
            parameter is then an unknown too (the fold is where the *path* meets it), started
            at ``t`` and allowed to move by ``max_dt``.
        t: the path parameter of ``q`` (with ``drive``).
        max_dt: the largest move of the parameter (with ``drive``).

    Returns:
        The fold (residuals below ``tol × L``, the held Jacobian's lost singular value below
        ``1e-9`` of the largest) and its parameter, or None when the held Jacobian is not near
        a fold (:data:`NEAR_FOLD`) or the extended system has no solution near ``q`` (also
        when its iteration stalls far from one: :data:`STALL`).
    """
    red = mech.rate_reduction(held)
    n = red.shape[1]
    if n == 0:
        return None

    def at(x: np.ndarray, tv: float) -> tuple[np.ndarray, pin.SE3 | None]:
        if drive is None:
            return x, target
        values, goal = drive(tv)
        y = x.copy()
        for name, val in values.items():
            mech.set_joint_value(y, name, float(val))
        return mech.apply_mimic(y), goal

    eq = closure_equations(mech, *at(q, t))
    jac = eq.jacobian @ red
    if jac.shape[0] == 0:
        return None
    _, sv, vt = np.linalg.svd(jac, full_matrices=True)
    full = np.zeros(n)
    full[: sv.size] = sv
    top = float(full[0])
    if top <= 0:
        return None
    null0 = vt[full <= EXACT_NULL * top]
    live = np.flatnonzero(full > EXACT_NULL * top)
    if live.size == 0 or full[live[-1]] >= NEAR_FOLD * top:
        return None
    v = vt[live[-1]].copy()
    thresh = tol * mech.length
    m = jac.shape[0]
    k0 = null0.shape[0]
    nt = 0 if drive is None else 1
    h, ht = 1e-7, 1e-7 * max(1.0, abs(t))
    x, tv = at(q, t)[0], float(t)
    sizes: list[float] = []  # the extended residual's norm at each iteration
    for _ in range(max_iter):
        xt, goal = at(x, tv)
        eq = closure_equations(mech, xt, goal)
        jac = eq.jacobian @ red
        jv = jac @ v
        # d(J v)/dq by central differences along each free coordinate (and along t).
        djv = np.empty((m, n))
        for i in range(n):
            step = red[:, i] * h
            jp = closure_equations(mech, mech.apply_mimic(pin.integrate(mech.model, xt, step)),
                                   goal).jacobian @ red
            jm = closure_equations(mech, mech.apply_mimic(pin.integrate(mech.model, xt, -step)),
                                   goal).jacobian @ red
            djv[:, i] = (jp - jm) @ v / (2.0 * h)
        big = np.zeros((2 * m + 2 * k0 + 1, 2 * n + nt))
        big[:m, :n] = jac
        big[m:2 * m, :n] = djv
        big[m:2 * m, n:2 * n] = jac
        if nt:
            ep = closure_equations(mech, *at(xt, tv + ht))
            em = closure_equations(mech, *at(xt, tv - ht))
            big[:m, -1] = (ep.residual - em.residual) / (2.0 * ht)
            big[m:2 * m, -1] = ((ep.jacobian - em.jacobian) @ red @ v) / (2.0 * ht)
        big[2 * m:2 * m + k0, n:2 * n] = null0
        # No sliding along the exact null space (idle or undriven freedoms): the fold is
        # sought across it, next to q.
        big[2 * m + k0:2 * m + 2 * k0, :n] = null0
        big[-1, n:2 * n] = 2.0 * v
        rhs = np.concatenate([eq.residual, jv / top, null0 @ v, np.zeros(k0), [v @ v - 1.0]])
        big[m:2 * m] /= top
        size = float(np.linalg.norm(rhs))
        sizes.append(size)
        if (len(sizes) > STALL and size > 0.5 * sizes[-1 - STALL]
                and (float(np.abs(eq.residual).max(initial=0.0)) > FAR * thresh
                     or float(np.linalg.norm(jv)) > FAR * 1e-9 * top)):
            return None
        step = np.linalg.lstsq(big, -rhs, rcond=None)[0]
        x = mech.apply_mimic(pin.integrate(mech.model, xt, red @ step[:n]))
        v = v + step[n:2 * n]
        if nt:
            tv += float(step[-1])
        if np.linalg.norm(step) < 1e-15 * max(1.0, float(np.linalg.norm(x))):
            break
    xt, goal = at(x, tv)
    eq = closure_equations(mech, xt, goal)
    jac = eq.jacobian @ red
    err = float(np.abs(eq.residual).max(initial=0.0))
    lost = float(np.linalg.norm(jac @ v) / max(np.linalg.norm(v), 1e-300))
    moved = float(np.linalg.norm(pin.difference(mech.model, q, xt)))
    if not (err <= thresh and lost <= 1e-9 * top and moved <= MAX_MOVE
            and abs(tv - t) <= max_dt):
        return None
    residuals = {name: float(np.linalg.norm(eq.residual[s])) for name, s in eq.slices.items()}
    return FoldPoint(Configuration(xt, err, residuals, 0), tv)
