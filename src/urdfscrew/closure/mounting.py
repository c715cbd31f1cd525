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

**Closures at the file's precision** (:func:`close_at_file_precision`). A file that writes its
numbers to a few digits (CAD exports: 6 significant digits) may close its loops only to its
rounding: where joint axes should meet they pass ~1e-7 apart, and no joint motion closes the
last gap (a spherical mechanism's loops close in position only if its axes are concurrent).
When the drawn configuration cannot be closed to ``tol × L``, the closure is solved in least
squares from it (Gauss–Newton in scaled coordinates, singular values below
:data:`CLOSURE_PRECISION` of the Jacobian's largest dropped: the directions the rounding
opened); a gap that remains, of at most :data:`CLOSURE_PRECISION` ``× S``, is accepted as the
file's rounding, with a warning. ``S`` is the size of the numbers the file writes (rounding
is relative to them): the larger of ``L`` and the largest coordinate of a frame of the model
at that configuration (a mechanism drawn 5 L from the origin rounds 5 times coarser than one
at it). ``L`` is then computed with axes spread by at most
:data:`CLOSURE_PRECISION` of the coordinates read as concurrent
(:func:`urdfscrew.screws.decision_frame.characteristic_length`), so the gap is judged against the
mechanism's size, not against the spread of its rounded axes. From then on the mechanism is
analysed as if closed (:class:`FilePrecision`): residuals up to
``max(10 × gap, tol × L)`` (at most :data:`CLOSURE_PRECISION` ``× S``) count as closed, and
every rank decision uses a tolerance of at least ``√(gap / L)`` (:data:`RANK_FLOOR_MIN` at
least): singular values of the rounding's size (≈ gap / L) then lie a factor ``√(L / gap)``
(over 300) below it, so the screws of axes that the file makes concurrent read as concurrent,
while generic singular values (≈ 1) stay far above it. A file that closes to ``tol × L`` is
never changed by this; a loop open by more than :data:`CLOSURE_PRECISION` ``× S`` is refused.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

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
#: The largest closure gap, relative to the size ``S`` of the file's coordinates (module
#: docstring), accepted as its rounding: 6 significant digits round each number by up to 5e-6
#: of its size (5e-7 for most), and a loop adds several of them up.
CLOSURE_PRECISION = 1e-5
#: Least-squares iterations of :func:`close_at_file_precision`, and step halvings in each.
PRECISION_ITERATIONS = 30
PRECISION_HALVINGS = 8
#: A file accepted at its precision counts residuals up to this multiple of its gap as closed.
PRECISION_CLOSURE_FACTOR = 10.0
#: The smallest rank tolerance of a file accepted at its precision.
RANK_FLOOR_MIN = 1e-6


@dataclass(frozen=True)
class FilePrecision:
    """A closure gap accepted as the file's rounding (module docstring).

    Attributes:
        gap: the least closure error joint motion leaves near the drawn configuration (the
            largest residual entry: length units, angles times ``L``).
        length: ``L`` (axes concurrent to the file's precision).
        size: ``S``, the size of the file's coordinates (module docstring; length units).
        bound: the largest gap accepted, :data:`CLOSURE_PRECISION` ``× S`` (length units).
        closure_tol: residuals up to this count as closed from then on (length units).
        rank_tol: the least rank tolerance of every decision (relative, unit-free).
        worst: the loop joint with the largest gap.
    """

    gap: float
    length: float
    size: float
    bound: float
    closure_tol: float
    rank_tol: float
    worst: str

    @property
    def relative(self) -> float:
        """``gap / L``."""
        return self.gap / self.length

    def warning(self) -> str:
        """The one-line warning of an accepted gap."""
        return (f"the loops close only to {self.gap:.3g} ({self.relative:.2g} L, worst at loop"
                f" '{self.worst}'): the file's precision (at most {self.bound:.2g} accepted,"
                f" {CLOSURE_PRECISION:g} of its coordinates' size {self.size:.3g});"
                f" analysed as closed, rank decisions at tolerance {self.rank_tol:.2g}")

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"gap": self.gap, "relative_gap": self.relative, "length": self.length,
                "size": self.size, "bound": self.bound, "closure_tol": self.closure_tol,
                "rank_tol": self.rank_tol, "worst_loop": self.worst}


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
        precision: the closure gap accepted as the file's rounding, or None (closed to
            ``tol × L``).
    """

    drawn_residual: float
    residual: float
    distance: float
    steps: int
    iterations: int
    restarts: int
    precision: FilePrecision | None = None

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"drawn_residual": self.drawn_residual, "residual": self.residual,
                "distance": self.distance, "steps": self.steps,
                "iterations": self.iterations, "restarts": self.restarts,
                "precision": None if self.precision is None else self.precision.to_dict()}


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


def _least_squares(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """``q`` moved to the least-squares closure nearby (:func:`close_at_file_precision`).

    Gauss–Newton in scaled coordinates (prismatic rates over ``L``, residual over ``L``), the
    Jacobian's singular values up to :data:`CLOSURE_PRECISION` of its largest dropped, each step
    at most :data:`MAX_JOINT_STEP` and halved until the residual norm decreases (at most
    :data:`PRECISION_HALVINGS` times); it stops when a step gains less than 0.1 %.
    """
    red = mech.rate_reduction()
    w = coordinate_scales(mech)
    best = float(np.linalg.norm(closure_residual(mech, q)))
    for _ in range(PRECISION_ITERATIONS):
        eq = closure_equations(mech, q)
        if eq.residual.size == 0 or not np.all(np.isfinite(eq.residual)):
            break
        jac = eq.jacobian @ red * w[None, :] / mech.length
        u, sv, vt = np.linalg.svd(jac, full_matrices=False)
        keep = sv > CLOSURE_PRECISION * max(float(sv[0]) if sv.size else 0.0, 1e-300)
        dx = -vt[keep].T @ ((u[:, keep].T @ eq.residual) / mech.length / sv[keep])
        big = float(np.abs(dx).max(initial=0.0))
        if big > MAX_JOINT_STEP:
            dx *= MAX_JOINT_STEP / big
        for _ in range(PRECISION_HALVINGS + 1):
            q1 = mech.apply_mimic(pin.integrate(mech.model, q, red @ (w * dx)))
            norm = float(np.linalg.norm(closure_residual(mech, q1)))
            if norm < best:
                break
            dx = 0.5 * dx
        else:
            break
        done = norm > 0.999 * best
        q, best = q1, norm
        if done:
            break
    return q


def close_at_file_precision(mech: Mechanism, q0: np.ndarray, tol: float = ASSEMBLY_TOL
                            ) -> tuple[Configuration, FilePrecision] | None:
    """The loops closed near ``q0`` to the file's precision (module docstring), or None.

    When the least-squares closure near ``q0`` leaves a gap of at most
    :data:`CLOSURE_PRECISION` ``× S`` (``S`` the larger of ``L``, with axes concurrent to
    that precision, and the largest frame coordinate; angles weighted by ``S`` in the
    solution and the judgement, and by ``L`` too), the
    mechanism is set to analyse as closed: its reference becomes that configuration, and its
    ``round_off``, ``closure_floor`` and ``rank_floor`` those of the returned
    :class:`FilePrecision`. Otherwise the mechanism is left as it was and None returned.

    Args:
        mech: the mechanism.
        q0: shape (nq,), the drawn configuration (mimic joints applied).
        tol: the closure tolerance relative to ``L`` that could not be met.
    """
    saved_q, saved_round_off = mech.reference_q(), mech.round_off
    mech.round_off = max(saved_round_off, CLOSURE_PRECISION)
    mech.set_reference(q0)  # L with axes concurrent to the file's precision
    closure_residual(mech, q0)
    size = max(mech.length, max((float(np.abs(m.translation).max()) for m in mech.data.oMf),
                                default=0.0))
    # Solved and judged with angles times S: an L set by axes that nearly meet (a real gap
    # across a nearly spherical mechanism) would make angular errors look small.
    mech.length = size
    q = _least_squares(mech, mech.apply_mimic(q0))
    judged = float(np.abs(closure_residual(mech, q)).max(initial=0.0))
    mech.set_reference(q)  # the mechanism's L again, at q
    eq = closure_equations(mech, q, jacobian=False)
    per_loop = {name: float(np.abs(eq.residual[s]).max(initial=0.0))
                for name, s in eq.slices.items()}
    worst = max(per_loop, key=per_loop.get) if per_loop else "?"
    gap = per_loop.get(worst, 0.0)
    length = mech.length
    bound = CLOSURE_PRECISION * size
    if not (judged <= bound and gap <= bound):  # also NaN
        mech.round_off = saved_round_off
        mech.set_reference(saved_q)
        return None
    closure_tol = min(bound, max(PRECISION_CLOSURE_FACTOR * gap, tol * length))
    rank_tol = max(RANK_FLOOR_MIN, float(np.sqrt(gap / length)))
    precision = FilePrecision(gap, length, size, bound, closure_tol, rank_tol, worst)
    mech.closure_floor, mech.rank_floor = closure_tol, rank_tol
    if mech.description is not None:  # with the reader's warnings (Mechanism.warnings)
        mech.description = replace(mech.description,
                                   warnings=(*mech.description.warnings, precision.warning()))
    residuals = {name: float(np.linalg.norm(eq.residual[s])) for name, s in eq.slices.items()}
    return Configuration(q.copy(), gap, residuals, 0), precision


def settle_drawn(mech: Mechanism, tol: float = ASSEMBLY_TOL) -> None:
    """Find out, once, whether a file drawn assembled closes only to its precision.

    For callers that start from the drawn configuration without assembling it (a sweep's
    first samples): when Newton from it does not close the loops to ``tol × L``,
    :func:`close_at_file_precision` decides (and, when it accepts, sets the mechanism's
    precision and :attr:`~urdfscrew.mechanism.mechanism.Mechanism.mounting`, as
    :func:`urdfscrew.closure.assembly.assemble` does). Nothing is raised: a configuration
    that stays open is refused where it is assembled. Files drawn open are mounted instead
    (:func:`mount`); a mechanism already mounted or without loops is left alone.
    """
    if mech.needs_mounting or mech.mounting is not None or not mech.loop_joints:
        return
    q0 = mech.apply_mimic(mech.reference_q())
    try:
        close_loops(mech, q0, mech.rate_reduction(), tol * mech.length)
    except AssemblyError:
        record_file_precision(mech, q0, tol)


def record_file_precision(mech: Mechanism, q0: np.ndarray, tol: float = ASSEMBLY_TOL
                          ) -> Configuration | None:
    """:func:`close_at_file_precision` from a drawn ``q0``, recorded as its mounting.

    The result is also the mechanism's
    :attr:`~urdfscrew.mechanism.mechanism.Mechanism.mounting` (no homotopy: 0 steps); None
    when refused.
    """
    closed = close_at_file_precision(mech, q0, tol)
    if closed is None:
        return None
    state, precision = closed
    drawn = float(np.abs(closure_residual(mech, q0)).max(initial=0.0))
    dist = float(np.linalg.norm(pin.difference(mech.model, q0, state.q)))
    mech.mounting = Mounting(drawn, state.residual, dist, 0, 0, 0, precision)
    return state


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
        closed = close_at_file_precision(mech, q0, tol)
        if closed is not None:
            state, precision = closed
            dist = float(np.linalg.norm(pin.difference(mech.model, q0, state.q)))
            info = Mounting(drawn, state.residual, dist, 0, path.iterations, restarts,
                            precision)
            mech.needs_mounting, mech.mounting = False, info
            return state, info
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
