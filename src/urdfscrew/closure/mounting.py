"""Mounting: the assembly nearest a drawn configuration that does not close its loops.

Files of other formats (example-parallel-robots, onshape-to-robot) draw their mechanisms
open: at the neutral configuration the closure errors are of the order of the links. A plain
Newton solve from there may wander off by whole turns (or stop at a local minimum of the
residual), so mounting follows the **Newton homotopy** from the drawn configuration ``q₀``:

    c(q) = (1 − t) c(q₀),    t: 0 → 1,

where ``c`` is the stacked closure residual (:func:`urdfscrew.closure.assembly.closure_equations`).
At ``t = 0`` the drawn configuration solves it; each step raises ``t`` and corrects ``q`` with
damped minimum-norm Gauss–Newton steps ``Δ = −Jᵀ (J Jᵀ + μ I)⁻¹ (c(q) − (1 − t) c(q₀))``,
so the path shrinks every closure error in proportion and stays near ``q₀``. The step in ``t``
doubles after a good step and halves after a bad one (a correction that does not converge, or
a joint step above :data:`MAX_JOINT_STEP` rad: the path turns sharply, e.g. at a fold). At
``t = 1`` the robust :func:`urdfscrew.closure.assembly.assemble` polishes the result to ``tol × L``.

When the path from ``q₀`` cannot be followed to ``t = 1``, it is restarted from seeded random
perturbations of ``q₀`` of growing size (:data:`RESTART_SCALES`, radians and length units
over ``L``); of the assemblies found at the first size that finds any, the one nearest ``q₀``
is kept. When none is found, :class:`~urdfscrew.errors.AssemblyError` says so in one line with
the drawn and the best residual.

The result is deterministic (a fixed seed). :func:`mount` also makes the mounted configuration
the mechanism's reference (:meth:`~urdfscrew.mechanism.mechanism.Mechanism.set_reference`), so the
characteristic length and every later assembly start from an assembled configuration, as for
a file drawn assembled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from .closing import close_loops
from .equations import ASSEMBLY_TOL, closure_equations, closure_residual
from .freedoms import coordinate_scales

#: Largest joint step (rad, or length units over L) of one Gauss–Newton correction.
MAX_JOINT_STEP = 0.5
#: Sizes of the restart perturbations (rad, or length units over L), two starts each.
RESTART_SCALES = (0.1, 0.4, 1.2)
#: Corrections per homotopy step.
MAX_CORRECTIONS = 6
#: Smallest homotopy step before the path is given up.
MIN_DT = 1.0 / 2048
#: Closure error accepted on the path, relative to the drawn error.
PATH_TOL = 1e-3
#: Gauss–Newton corrections allowed over all starts.
MAX_ITERATIONS = 800


@dataclass(frozen=True)
class Mounting:
    """How a mechanism was mounted.

    Attributes:
        drawn_residual: the largest closure error at the drawn configuration (length units,
            angles times ``L``).
        residual: the largest closure error of the mounted configuration.
        distance: ``‖q ⊖ q₀‖`` (joint velocities: rad and length units).
        steps: homotopy steps taken on the successful path (0: the drawing was closed).
        iterations: Gauss–Newton corrections over all starts.
        restarts: perturbed starts tried after the drawn one.
    """

    drawn_residual: float
    residual: float
    distance: float
    steps: int
    iterations: int
    restarts: int

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"drawn_residual": self.drawn_residual, "residual": self.residual,
                "distance": self.distance, "steps": self.steps,
                "iterations": self.iterations, "restarts": self.restarts}


class _Path:
    """The homotopy from one start (see the module docstring)."""

    def __init__(self, mech: Mechanism, red: np.ndarray, scales: np.ndarray, floor: float):
        self.mech, self.red, self.scales, self.floor = mech, red, scales, floor
        self.iterations = 0
        self.budget = MAX_ITERATIONS

    def _correct(self, q: np.ndarray, target: np.ndarray, eps: float
                 ) -> tuple[np.ndarray, bool]:
        """Gauss–Newton from ``q`` towards ``c(q) = target``.

        Converged when the part of the error the step can remove (``‖J Δ‖``, the error
        projected on the range of ``J``) is below ``eps``: with redundant closure equations
        an intermediate target may lie a little off the residual's image, and only the end
        ``t = 1`` (target 0) must be met exactly.
        """
        mech, red = self.mech, self.red
        prev = np.inf
        for _ in range(MAX_CORRECTIONS + 1):
            eq = closure_equations(mech, q)
            e = eq.residual - target
            if not np.all(np.isfinite(e)):
                return q, False
            if float(np.linalg.norm(e)) <= eps:
                return q, True
            jac = eq.jacobian @ red
            jjt = jac @ jac.T
            damp = 1e-10 * max(1.0, float(np.trace(jjt)) / max(1, jjt.shape[0]))
            try:
                step = -(jac.T @ np.linalg.solve(jjt + damp * np.eye(jjt.shape[0]), e))
            except np.linalg.LinAlgError:
                return q, False
            removable = float(np.linalg.norm(jac @ step))
            if removable <= eps:
                return q, True
            if removable > 0.7 * prev or self.iterations >= self.budget:
                return q, False
            prev = removable
            self.iterations += 1
            if float(np.abs(step * self.scales).max(initial=0.0)) > MAX_JOINT_STEP:
                return q, False
            q = mech.apply_mimic(pin.integrate(mech.model, q, red @ step))
        return q, False

    def follow(self, q0: np.ndarray) -> tuple[np.ndarray | None, int, float]:
        """The end of the path from ``q0`` (None if it fails), its steps, the least error."""
        c0 = closure_residual(self.mech, q0)
        n0 = float(np.linalg.norm(c0))
        if n0 <= self.floor:
            return q0.copy(), 0, 0.0
        eps = max(PATH_TOL * n0, self.floor)
        q, t, dt, steps, best = q0.copy(), 0.0, 0.25, 0, n0
        while t < 1.0:
            t1 = min(1.0, t + dt)
            q1, ok = self._correct(q, (1.0 - t1) * c0, eps)
            if ok:
                q, t, steps = q1, t1, steps + 1
                best = min(best, (1.0 - t) * n0)
                dt = min(0.5, 2.0 * dt)
            else:
                dt *= 0.5
                if dt < MIN_DT:
                    return None, steps, best
        return q, steps, 0.0


def mount(mech: Mechanism, q: np.ndarray | None = None, tol: float = ASSEMBLY_TOL,
          seed: int = 0) -> tuple[Configuration, Mounting]:
    """The assembly nearest the drawn configuration (module docstring).

    Args:
        mech: the mechanism; its reference becomes the mounted configuration.
        q: the drawn configuration, shape (nq,) (default: the mechanism's reference).
        tol: closure tolerance relative to ``mech.length``.
        seed: seed of the restart perturbations.

    Returns:
        The assembled configuration and how it was found.

    Raises:
        AssemblyError: no assembly was found from the drawn configuration or the restarts.
    """
    q0 = mech.reference_q() if q is None else mech.check_q(q).copy()
    q0 = mech.apply_mimic(q0)
    red = mech.rate_reduction()
    scales = 1.0 / coordinate_scales(mech)  # per free rate: 1 for angles, 1/L for lengths
    c0 = closure_residual(mech, q0)
    drawn = float(np.abs(c0).max(initial=0.0))
    path = _Path(mech, red, scales, tol * mech.length)
    rng = np.random.default_rng(seed)
    found: list[tuple[float, Configuration, int]] = []
    best_left, restarts = np.inf, 0
    starts = [(None, q0)]
    for scale in RESTART_SCALES:
        for _ in range(2):
            starts.append((scale, None))
    level = None
    for scale, start in starts:
        if found and scale != level:
            break
        if start is None:
            restarts += 1
            dv = red @ (rng.standard_normal(red.shape[1]) * scale / scales)
            start = mech.apply_mimic(pin.integrate(mech.model, q0, dv))
        end, steps, left = path.follow(start)
        best_left = min(best_left, left)
        if end is None:
            continue
        try:
            done = close_loops(mech, mech.apply_mimic(end), mech.rate_reduction(),
                               tol * mech.length)
        except AssemblyError:
            continue
        dist = float(np.linalg.norm(pin.difference(mech.model, q0, done.q)))
        found.append((dist, done, steps))
        level = scale
        if scale is None:
            break
    if not found:
        loops = {lj.name: float(np.linalg.norm(c0[s])) for lj, s in
                 zip(mech.loop_joints, closure_equations(mech, q0, jacobian=False).slices.values(),
                     strict=False)}
        worst = max(loops, key=loops.get) if loops else "?"
        raise AssemblyError(
            f"{mech.name}: cannot mount the mechanism: no assembly found near the drawn"
            f" configuration (closure residual {drawn:.3g} there, worst at loop '{worst}'),"
            f" from it or from {restarts} perturbed starts; the loops may not be closable",
            loops, path.iterations)
    dist, done, steps = min(found, key=lambda f: f[0])
    mech.set_reference(done.q)
    final = close_loops(mech, mech.apply_mimic(done.q), mech.rate_reduction(),
                        tol * mech.length)
    info = Mounting(drawn, final.residual, dist, steps, path.iterations + done.iterations,
                    restarts)
    mech.needs_mounting, mech.mounting = False, info
    return Configuration(final.q, final.residual, final.residuals,
                         info.iterations + final.iterations), info
