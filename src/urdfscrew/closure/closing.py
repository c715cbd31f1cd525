"""Closing every loop from a guess: damped Newton (Levenberg–Marquardt) on the closure equations.

Each step is the damped minimum-norm step ``Δ = −Jᵀ (J Jᵀ + μ I)⁻¹ r`` in the free rates (the
columns of a rate reduction: held joints fixed, mimic joints following), so from the guess the
iteration converges to the nearest assembly mode; ``μ`` shrinks after a successful step and
grows after a failed one. :func:`urdfscrew.closure.assembly.assemble` (actuators, poses,
mounting, folds) and :func:`urdfscrew.closure.mounting.mount` both close their loops here.

**A target out of reach** (a sweep or map past a fold, a loop that cannot close) makes the
iteration settle on the least-squares minimum of the residual, where it is not zero: ``|r|``
then converges linearly to that minimum, each accepted step taking a smaller fraction of it,
and the iteration ran to its limit (about 95 of 100 iterations, 140 evaluations of the closure,
for each such sample). It stops instead after :data:`STALL_STEPS` accepted steps in a row that
each reduce ``|r|`` by less than :data:`STALL_DECREASE` of itself, each by less than the one
before. An iteration converging to a closure does the opposite: Newton reduces ``|r|`` by a
growing fraction (quadratic convergence), or by about half at each step next to a fold (a
double root, where it converges linearly to zero); a heavily damped step after rejected ones
is followed by larger ones as the damping falls tenfold per accepted step. Decreases that are
small and shrinking step after step are those of a limit above zero, which no further step
reaches (a run that kept its last rate for the rest of the 100 steps would take off under 10 %
of ``|r|``, never the factor of ``10⁹`` to the threshold).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from .equations import closure_equations

#: Accepted steps in a row each reducing ``|r|`` by less than :data:`STALL_DECREASE` of
#: itself and by less than the step before, with the residual above the threshold: the
#: iteration is settling on a least-squares minimum that is not a closure (module docstring),
#: and stops.
STALL_STEPS = 3
#: The relative decrease of ``|r|`` below which an accepted step counts towards a stall.
STALL_DECREASE = 1e-3


def close_loops(mech: Mechanism, q0: np.ndarray, red: np.ndarray, thresh: float,
                max_iter: int = 100, compiled: bool = False) -> Configuration:
    """Close every loop of ``mech`` from ``q0``, moving only along the columns of ``red``.

    Args:
        mech: the mechanism.
        q0: shape (nq,), the guess (mimic joints applied).
        red: shape (nv, n), the rate reduction (:meth:`Mechanism.rate_reduction`).
        thresh: the largest accepted residual (length units: ``tol × L``); at least the
            mechanism's ``closure_floor`` (a file accepted at its precision:
            :mod:`urdfscrew.closure.mounting`).
        max_iter: Newton iteration limit.
        compiled: run the iteration compiled
            (:func:`~urdfscrew.closure.continuation_kernels.close_compiled`: the same steps
            and rules, the residual to round-off), where the kernel takes the mechanism and
            numba is loaded; for callers already running the compiled continuation (a sweep
            or map's robust assembly of a sample), so no first use compiles here.

    Returns:
        The assembled configuration (residual per loop joint, iterations used).

    Raises:
        AssemblyError: the residual stays above ``thresh`` (or is NaN); names the worst loop.
    """
    thresh = max(thresh, mech.closure_floor)
    got = None
    if compiled:
        from .continuation_kernels import close_compiled

        got = close_compiled(mech, q0, red, thresh, max_iter, STALL_STEPS, STALL_DECREASE)
    if got is not None:
        q, _, it = got  # the residual decided as the reference evaluates it (round-off apart)
        eq = closure_equations(mech, q, jacobian=False)
        return _closed(mech, eq, q, float(np.abs(eq.residual).max(initial=0.0)), thresh, it)
    eq = closure_equations(mech, q0)
    err = float(np.abs(eq.residual).max(initial=0.0))
    mu, it, stalled, last = 1e-12, 0, 0, 1.0
    while err > thresh and it < max_iter and stalled < STALL_STEPS:
        it += 1
        jac = eq.jacobian @ red
        jjt = jac @ jac.T
        damp = mu * max(1.0, float(np.trace(jjt)) / max(1, jjt.shape[0]))
        try:
            y = np.linalg.solve(jjt + damp * np.eye(jjt.shape[0]), eq.residual)
        except np.linalg.LinAlgError:
            mu *= 100.0
            continue
        step = -(jac.T @ y)
        q1 = mech.apply_mimic(pin.integrate(mech.model, q0, red @ step))
        eq1 = closure_equations(mech, q1, jacobian=False)
        err1 = float(np.abs(eq1.residual).max(initial=0.0))
        norm0, norm1 = np.linalg.norm(eq.residual), np.linalg.norm(eq1.residual)
        if norm1 < norm0:
            rel = (norm0 - norm1) / norm0
            stalled = stalled + 1 if rel < min(STALL_DECREASE, last) else 0
            last = rel
            q0, err = q1, err1
            # The Jacobian is needed only if another step follows.
            eq = eq1 if err1 <= thresh else closure_equations(mech, q1)
            mu = max(mu / 10.0, 1e-15)
        else:
            mu *= 10.0
            if mu > 1e8:
                break
    return _closed(mech, eq, q0, err, thresh, it)


def _closed(mech: Mechanism, eq, q0: np.ndarray, err: float, thresh: float,
            it: int) -> Configuration:
    """The configuration ``q0`` closed to ``err``, or the AssemblyError naming its worst loop."""
    residuals = {name: float(np.linalg.norm(eq.residual[s])) for name, s in eq.slices.items()}
    if not err <= thresh:  # also a NaN residual: never return it as assembled
        worst = max(residuals, key=residuals.get) if residuals else "?"
        raise AssemblyError(
            f"{mech.name}: cannot close loop '{worst}': residual {err:.3g} after {it} iterations"
            f" (tolerance {thresh:.3g}); the loop may be unreachable for these values",
            residuals, it)
    return Configuration(q0.copy(), err, residuals, it)
