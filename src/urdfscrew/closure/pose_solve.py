"""Reaching a platform pose: the prioritised step, the generic motion, continuation and restarts.

**The prioritised step** (:func:`prioritised_step`). Reaching a pose is a prioritised
least-squares problem: the loops are closed exactly, and within the closure manifold the
platform's *driven* pose coordinates are met, both to ``tol × L``; the other coordinates follow.
For a six-number pose the driven ones are its free coordinates
(:func:`~urdfscrew.mechanism.poses.free_coordinates`: as many of x, y, z, roll, pitch, yaw as the
platform has freedoms; the blocked ones must then lie on the motion, within ``pose_tol × L``);
for a named pose (``{"z": 0.35, "roll": 0.2}``) they are the named ones and the free coordinates
not named, *held* at their value in the start configuration (:func:`held_goal`: completed as
:func:`~urdfscrew.mechanism.poses.complete_chart` does, the rule of maps too); the others follow.

**The generic motion** (:func:`generic_motion`). Which coordinates are free, and how many
independent closure equations there are, is decided at the start configuration *and* at two
assembled configurations a small random step (``1e-2`` rad, prismatic joints scaled by ``L``)
away along its first-order freedoms: the closure rank is the largest of the three and the
platform's tangent the one of largest rank. So a start at a singular configuration (a SCARA drawn
straight) does not decide which coordinates are free, and the closure rank is that of the
closure manifold. The step keeps at most that many closure directions: near (not on) the
manifold, redundant closure equations (a spherical linkage's revolute loop joints: ten
equations, rank four) show singular values of the size of the residual, which would otherwise
be taken for constraints, shrink the null space the pose is driven in, and stall the iteration.

**Reaching** (:func:`reach_pose`). Damped prioritised Gauss–Newton from the start first. When it
does not converge (the driven coordinates are not met), the target is followed by
**continuation** from the start along the straight path of the driven coordinates,
``d_F(q) = (1 − t) d_F(q₀)`` (and, for a start that does not close its loops,
``c(q) = (1 − t) c(q₀)``: the Newton homotopy of :mod:`urdfscrew.closure.mounting`), ``t`` from 0
to 1 in steps that double after a good correction and halve after a bad one (one that does not
converge, or moves a joint more than :data:`MAX_JOINT_STEP`); its end is polished by the Newton
iteration. When that path cannot be followed, it is restarted from seeded random perturbations of
the start of growing size (:data:`RESTART_SCALES`); of the poses reached from the first size that
reaches any, the one nearest the start is kept. The start (the guess) thus picks the assembly
mode. When nothing reaches the target, the Newton iteration's error stands: the worst
coordinate or loop named in one line. A target whose free coordinates are met but whose blocked
ones are off the motion is refused at once (no path can change that).

The result depends only on the inputs (a fixed seed).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError, UsageError
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import (
    INDEPENDENT,
    RANK_TOL,
    RPY_NAMES,
    PoseGoal,
    complete_chart,
    deviation_message,
    free_chart,
    free_coordinates,
    independent,
    tangent_basis,
)
from .closing import close_loops
from .equations import closure_residual, pose_equations, pose_residual
from .freedoms import coordinate_scales

#: Default acceptance threshold of a pose's deviation from the platform's motion, relative to
#: the characteristic length (:mod:`urdfscrew.closure.assembly`).
POSE_TOL = 1e-6
#: Relative singular-value floor of the closure Jacobian's null space (the platform's motion).
NULL_TOL = 1e-8
#: Step (rad, or length units over L) of the probes of the generic motion.
PROBE_STEP = 1e-2
#: Largest joint step (rad, or length units over L) of one correction on a path.
MAX_JOINT_STEP = 0.5
#: Corrections per continuation step, and the smallest step in t.
MAX_CORRECTIONS = 8
MIN_DT = 1.0 / 1024
#: Accuracy of the corrections on the path, relative to the driven distance to the target.
PATH_TOL = 1e-3
#: Sizes of the restart perturbations (rad, or length units over L), two starts each.
RESTART_SCALES = (0.1, 0.4, 1.2)
#: Gauss–Newton corrections allowed over all paths of one target.
MAX_PATH_ITERATIONS = 800


@dataclass(frozen=True)
class PoseStep:
    """The prioritised Gauss-Newton step at one configuration.

    Attributes:
        operator: shape (n, m + len(free)): the step in reduced rates is
            ``operator @ [closure residual; d[free]]``.
        free: the pose coordinates the step drives
            (:func:`~urdfscrew.mechanism.poses.free_coordinates`, or a named pose's).
    """

    operator: np.ndarray
    free: tuple[int, ...]


@dataclass(frozen=True)
class GenericMotion:
    """The platform's motion away from singularities, near a configuration.

    Attributes:
        closure_rank: the rank of the closure Jacobian in reduced rates at generic nearby
            configurations (the number of independent closure equations).
        tangent: shape (6, k): the platform velocities in pose coordinates (rpy form) spanning
            the generic motion.
        free: its free coordinates (:func:`~urdfscrew.mechanism.poses.free_coordinates`).
    """

    closure_rank: int
    tangent: np.ndarray
    free: tuple[int, ...]

    @property
    def free_names(self) -> tuple[str, ...]:
        """The names of :attr:`free`."""
        return tuple(RPY_NAMES[i] for i in self.free)


def _damped_pinv(a: np.ndarray, mu: float, rank_tol: float) -> np.ndarray:
    """Shape (n, m): the damped pseudo-inverse ``a⁺`` of a wide ``a`` (m ≤ 6 rows).

    On the eigenvalues of ``a aᵀ`` above ``rank_tol²`` times the largest, each damped by
    ``mu`` times the largest (at least ``mu``).
    """
    w, u = np.linalg.eigh(a @ a.T)
    top = float(w[-1]) if w.size else 0.0
    keep = w > rank_tol ** 2 * top if top > 0.0 else np.zeros(w.size, bool)
    inv = 1.0 / (w[keep] + mu * max(1.0, top))
    return a.T @ (u[:, keep] * inv) @ u[:, keep].T


def closure_rank(jc: np.ndarray) -> int:
    """The numerical rank of a closure Jacobian (singular values above :data:`NULL_TOL`)."""
    if not jc.size:
        return 0
    s = np.linalg.svd(jc, compute_uv=False)
    return int(np.sum(s > NULL_TOL * float(s[0]))) if s[0] > 0.0 else 0


def prioritised_step(jc: np.ndarray, g: np.ndarray, mu: float,
                     previous: tuple[int, ...] | None = None,
                     least_squares: bool = False, driven: Sequence[int] | None = None,
                     rank: int | None = None) -> PoseStep:
    """The step that closes the loops first and drives the pose coordinates within them.

    With the damped minimum-norm closure step ``Δc = −Jc⁺ c`` and ``Z`` an orthonormal basis of
    the closure Jacobian's null space (singular values below :data:`NULL_TOL` times the largest,
    and at most ``rank`` closure directions: an exact null space, so the pose step keeps the
    loops closed to first order), the pose rows ``A = G Z`` give the driven coordinates ``F``;
    the step is ``Δ = Δc − Z A_F⁺ (d_F + G_F Δc)`` (``⁺``: damped by ``mu`` relative to the
    mean squared singular value, as in :func:`~urdfscrew.closure.assembly.assemble`). The other
    coordinates are not driven: their value follows.

    Args:
        jc: shape (m, n), closure Jacobian in reduced rates.
        g: shape (6, n), pose-coordinate Jacobian in reduced rates.
        mu: relative damping.
        previous: the free coordinates of the previous step, kept when they still apply.
        least_squares: drive the coordinates in the least-squares sense instead (``F`` every
            coordinate, or ``driven``, and ``A_F⁺`` the pseudo-inverse on ``A_F``'s rank).
        driven: the coordinates to drive whatever the tangent (a named pose's); default: the
            free coordinates.
        rank: the closure rank of the manifold (:attr:`GenericMotion.closure_rank`), at most
            this many closure directions; default: the numerical rank.
    """
    n = jc.shape[1]
    if jc.shape[0]:
        u, s, vt = np.linalg.svd(jc, full_matrices=True)
        smax = float(s[0]) if s.size else 0.0
        r = int(np.sum(s > NULL_TOL * smax)) if smax > 0.0 else 0
        if rank is not None:
            r = min(r, int(rank))
        inv = s[:r] / (s[:r] ** 2 + mu * max(1.0, float(np.mean(s ** 2))))
        pc = vt[:r].T @ (inv[:, None] * u[:, :r].T)
        z = vt[r:].T
    else:
        pc, z = np.zeros((n, 0)), np.eye(n)
    a = g @ z
    if least_squares:
        free = tuple(range(6)) if driven is None else tuple(driven)
        za = z @ _damped_pinv(a[list(free)], mu, RANK_TOL)
    else:
        free, a_pinv = free_chart(a, previous, mu, driven)
        za = z @ a_pinv
    op = np.hstack([-(pc - za @ (g[list(free)] @ pc)), -za])
    return PoseStep(op, free)


def pose_tangent(mech: Mechanism, q: np.ndarray, red: np.ndarray
                 ) -> tuple[int, np.ndarray, np.ndarray]:
    """The closure rank, the platform's tangent in rpy pose coordinates and the null space at q.

    Returns:
        ``(rank, T, Z)``: the numerical rank of the closure Jacobian in reduced rates (singular
        values above :data:`NULL_TOL`), ``Z`` shape (n, n − rank) an orthonormal basis of its
        null space and ``T = G Z`` shape (6, n − rank).
    """
    here = PoseGoal.of(np.zeros(6))  # the rpy rows' Jacobian depends only on the rotation
    eq, _, g = pose_equations(mech, q, here)
    jc = eq.jacobian @ red
    n = jc.shape[1]
    if jc.shape[0]:
        _, s, vt = np.linalg.svd(jc, full_matrices=True)
        r = int(np.sum(s > NULL_TOL * float(s[0]))) if s.size and s[0] > 0.0 else 0
        z = vt[r:].T
    else:
        r, z = 0, np.eye(n)
    return r, (g @ red) @ z, z


def generic_motion(mech: Mechanism, q: np.ndarray, red: np.ndarray,
                   held: Sequence[str] = (), probes: int = 2, seed: int = 0) -> GenericMotion:
    """The generic motion near an assembled ``q`` (module docstring).

    Args:
        mech: the mechanism (with a platform).
        q: shape (nq,), a configuration closing the loops.
        red: shape (nv, n): the rate reduction (held joints fixed).
        held: the held joints (for the scales of the probe steps).
        probes: nearby configurations probed.
        seed: seed of the probe directions.
    """
    rank, tangent, z = pose_tangent(mech, q, red)
    best_rank, best_t, t_rank = rank, tangent, _tangent_rank(tangent)
    w = coordinate_scales(mech, held)  # per reduced rate: L (prismatic) or 1 (revolute)
    thresh = 1e-10 * mech.length
    rng = np.random.default_rng(seed)
    for _ in range(probes if z.shape[1] else 0):
        step = z @ (z.T @ (rng.standard_normal(red.shape[1]) * w))
        norm = float(np.linalg.norm(step / w))
        if norm == 0.0:
            continue
        q1 = mech.apply_mimic(pin.integrate(mech.model, q, red @ (step * (PROBE_STEP / norm))))
        if mech.loop_joints:
            try:
                q1 = close_loops(mech, q1, red, thresh, 30).q
            except AssemblyError:
                continue
        r1, t1, _ = pose_tangent(mech, q1, red)
        best_rank = max(best_rank, r1)
        k1 = _tangent_rank(t1)
        if k1 > t_rank:
            best_t, t_rank = t1, k1
    return GenericMotion(best_rank, best_t, free_coordinates(best_t))


def _tangent_rank(tangent: np.ndarray) -> int:
    if not tangent.size:
        return 0
    s = np.linalg.svd(tangent, compute_uv=False)
    return int(np.sum(s > RANK_TOL * float(s[0]))) if s[0] > 0.0 else 0


def _join(words: Sequence[str]) -> str:
    words = list(words)
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def check_given(mech: Mechanism, goal: PoseGoal, motion: GenericMotion) -> None:
    """Refuse a named pose that gives a coordinate the platform does not move in freely.

    Raises:
        UsageError: more coordinates than freedoms, or one that depends on the others (it
            follows the motion); the message names the free coordinates (as ``2 of x, y, yaw``
            when the platform moves in more coordinates than it has freedoms, any independent
            ones of which may be given).
    """
    if not goal.partial:
        return
    k = len(motion.free)
    basis = tangent_basis(motion.tangent)
    moving = [RPY_NAMES[i] for i in range(6)
              if float(np.linalg.norm(basis[i])) >= INDEPENDENT]  # it moves in these at all
    free = (", ".join(moving) if len(moving) == k else f"{k} of {', '.join(moving)}") or "none"
    given = list(goal.given)
    if len(given) > k:
        names = ", ".join(goal.names[i] for i in given)
        raise UsageError(
            f"{mech.name}: {len(given)} pose coordinates given ({names}) but the platform moves"
            f" freely in {free}; give only free coordinates, the others follow the motion")
    kept: list[int] = []
    dependent = []
    for i in given:
        if independent(motion.tangent, [*kept, i]):
            kept.append(i)
        else:
            dependent.append(goal.names[i])
    if dependent:
        verb = "is not a free coordinate" if len(dependent) == 1 else "are not free coordinates"
        raise UsageError(
            f"{mech.name}: {_join(dependent)} {verb} of the platform (it follows the motion of"
            f" the others); give values only to coordinates the platform moves in freely:"
            f" {free}")


def chart_of(goal: PoseGoal, motion: GenericMotion) -> tuple[int, ...]:
    """The coordinates a goal drives: a named pose's, else the generic free coordinates."""
    return goal.given if goal.partial else motion.free


def held_goal(mech: Mechanism, goal: PoseGoal, motion: GenericMotion, q: np.ndarray
              ) -> PoseGoal:
    """A named pose with the free coordinates it does not name held at their values at ``q``.

    The held coordinates complete the named ones to a set of free coordinates of ``motion``
    (:func:`~urdfscrew.mechanism.poses.complete_chart`: greedy pivoting after the named ones);
    their values are the platform's pose at ``q`` (shape (nq,), the start). A six-number pose,
    or a named pose already naming as many coordinates as the platform has freedoms, is
    returned unchanged.
    """
    if not goal.partial:
        return goal
    chart = complete_chart(motion.tangent, goal.given)
    return goal.holding(chart, mech.platform_xyzrpy(q))


def _with_held(done: Configuration, goal: PoseGoal) -> Configuration:
    """``done`` recording the coordinates ``goal`` held (a named pose's), if any."""
    if not goal.held:
        return done
    return replace(done, pose_target=goal.targets(), pose_held=goal.held_targets())


def pose_newton(mech: Mechanism, q: np.ndarray, goal: PoseGoal, red: np.ndarray,
                thresh: float, max_iter: int, least_squares: bool,
                motion: GenericMotion | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, object, PoseStep, float, int]:
    """Damped prioritised Gauss-Newton from ``q``: ``(q, c, d, eq, step, err, iterations)``.

    It stops when the closure and the driven coordinates are within ``thresh`` (for
    ``least_squares``: the closure within ``thresh`` and the step's pose change below it), or
    when the damping or the iteration count runs out. With ``motion``, its free coordinates
    start the chart and its closure rank bounds the closure directions.
    """
    driven = goal.given if goal.partial else None
    chart = None if motion is None else chart_of(goal, motion)
    rank = None if motion is None else motion.closure_rank
    mu, it = 1e-12, 0
    eq, d, g = pose_equations(mech, q, goal)
    c = eq.residual
    step = prioritised_step(eq.jacobian @ red, g @ red, mu, chart, least_squares, driven, rank)
    while True:
        rows = list(step.free)
        r = np.concatenate([c, d[rows]])
        delta = step.operator @ r
        err = float(np.abs(c).max(initial=0.0))
        if least_squares:
            pose_change = float(np.abs((g @ red)[rows] @ delta).max(initial=0.0))
            done = err <= thresh and pose_change <= thresh
        else:
            err = max(err, float(np.abs(d[rows]).max(initial=0.0)))
            done = err <= thresh
        if done or it >= max_iter:
            break
        it += 1
        q1 = mech.apply_mimic(pin.integrate(mech.model, q, red @ delta))
        c1, d1 = pose_residual(mech, q1, goal)
        r1 = np.concatenate([c1, d1[rows]])
        if np.linalg.norm(r1) < np.linalg.norm(r):
            q, c, d = q1, c1, d1
            mu = max(mu / 10.0, 1e-15)
            if not least_squares and float(np.abs(r1).max(initial=0.0)) <= thresh:
                continue  # converged: no Jacobian needed
            eq, d, g = pose_equations(mech, q, goal)
        elif least_squares and err <= thresh and np.linalg.norm(r1) <= np.linalg.norm(r):
            break  # stationary to rounding
        else:
            mu *= 10.0
            if mu > 1e8:
                break
        step = prioritised_step(eq.jacobian @ red, g @ red, mu, step.free, least_squares,
                                driven, rank)
    return q, c, d, eq, step, err, it


def _residuals(eq, c: np.ndarray) -> dict[str, float]:
    return {name: float(np.linalg.norm(c[s])) for name, s in eq.slices.items()}


def newton_reach(mech: Mechanism, q: np.ndarray, goal: PoseGoal, red: np.ndarray,
                 thresh: float, pose_tol: float, max_iter: int, motion: GenericMotion | None
                 ) -> tuple[Configuration | None, AssemblyError | None, bool]:
    """The pose reached by the Newton iteration from ``q``, or why not.

    First the driven coordinates are met exactly. For a six-number pose, unless that reaches
    the whole pose, all six coordinates are then driven in the least-squares sense from there:
    near a singularity the free coordinates alone can settle on a neighbouring point of the
    motion, and a pose reached exactly that way is returned. Otherwise the first result stands:
    free coordinates exact and the deviation within the limit, or an error. A target whose free
    coordinates cannot be met (beyond the workspace boundary) is refused however close it is,
    so that the boundary stays where assembly stops being possible; the error then gives the
    least-squares miss.

    Returns:
        ``(configuration, None, _)`` when reached; else ``(None, error, definitive)``, with
        ``definitive`` True when the free coordinates were met and the blocked ones are off
        the platform's motion (no other start changes that).
    """
    limit = pose_tol * mech.length
    given = list(goal.given)
    q, c, d, eq, step, err, it = pose_newton(mech, q, goal, red, thresh, max_iter, False, motion)
    residuals = _residuals(eq, c)
    residuals["pose"] = float(np.linalg.norm(d[list(step.free)]))
    deviation = float(np.linalg.norm(d[given]))
    if err <= thresh and deviation <= thresh:
        return Configuration(q.copy(), err, residuals, it, pose_deviation=deviation,
                             pose_target=goal.targets()), None, False
    q2, c2, d2, eq2, _, err2, it2 = pose_newton(mech, q, goal, red, thresh, max_iter, True,
                                                motion)
    dev2 = float(np.linalg.norm(d2[given]))
    res2 = _residuals(eq2, c2)
    res2["pose"] = dev2
    exact = err2 <= thresh and float(np.abs(d2[given]).max()) <= thresh
    if exact:  # every coordinate given met
        return Configuration(q2.copy(), err2, res2, it + it2, pose_deviation=dev2,
                             pose_target=goal.targets()), None, False
    if err <= thresh and not goal.partial:  # the free coordinates were met
        if deviation <= limit:
            return Configuration(q.copy(), err, residuals, it + it2, pose_deviation=deviation,
                                 pose_target=goal.targets()), None, False
        residuals["pose"] = deviation
        return None, AssemblyError(f"{mech.name}: cannot reach the pose: " + deviation_message(
            goal.names, d, step.free, mech.length, pose_tol), residuals, it + it2), True
    if err2 <= thresh:  # beyond the workspace: even the driven coordinates are out of reach
        full = d2 if not goal.partial else np.where(np.isin(np.arange(6), given), d2, 0.0)
        return None, AssemblyError(f"{mech.name}: cannot reach the pose: " + deviation_message(
            goal.names, full, step.free, mech.length, pose_tol, nearest=True), res2,
            it + it2), False
    worst = max(residuals, key=residuals.get)
    what = "reach the pose" if worst == "pose" else f"close loop '{worst}'"
    return None, AssemblyError(
        f"{mech.name}: cannot {what}: residual {err:.3g} after {it + it2} iterations"
        f" (tolerance {thresh:.3g}); the loop may be unreachable for these values",
        residuals, it + it2), False


class _Path:
    """The straight path of the driven coordinates from one start (module docstring)."""

    def __init__(self, mech: Mechanism, goal: PoseGoal, red: np.ndarray, motion: GenericMotion,
                 scales: np.ndarray, thresh: float) -> None:
        self.mech, self.goal, self.red, self.motion = mech, goal, red, motion
        self.scales, self.thresh = scales, thresh
        self.driven = goal.given if goal.partial else None
        self.budget = MAX_PATH_ITERATIONS

    def _correct(self, q: np.ndarray, c_t: np.ndarray, d_t: np.ndarray,
                 free: tuple[int, ...], eps: float) -> tuple[np.ndarray, tuple[int, ...], bool]:
        """Prioritised Gauss–Newton from ``q`` towards ``c(q) = c_t``, ``d_F(q) = d_t[F]``."""
        mech, red = self.mech, self.red
        prev = np.inf
        for _ in range(MAX_CORRECTIONS + 1):
            eq, d, g = pose_equations(mech, q, self.goal)
            step = prioritised_step(eq.jacobian @ red, g @ red, 1e-12, free, False,
                                    self.driven, self.motion.closure_rank)
            free = step.free
            r = np.concatenate([eq.residual - c_t, (d - d_t)[list(free)]])
            if not np.all(np.isfinite(r)):
                return q, free, False
            size = float(np.abs(r).max(initial=0.0))
            if size <= eps:
                return q, free, True
            if size > 0.7 * prev or self.budget <= 0:
                return q, free, False
            prev = size
            self.budget -= 1
            delta = step.operator @ r
            if float(np.abs(delta * self.scales).max(initial=0.0)) > MAX_JOINT_STEP:
                return q, free, False
            q = mech.apply_mimic(pin.integrate(mech.model, q, red @ delta))
        return q, free, False

    def follow(self, q0: np.ndarray) -> np.ndarray | None:
        """The end of the path from ``q0`` (None when it cannot be followed to ``t = 1``)."""
        eq, d0, _ = pose_equations(self.mech, q0, self.goal, jacobian=False)
        c0 = eq.residual
        driven = list(chart_of(self.goal, self.motion))
        eps = max(PATH_TOL * float(np.abs(d0[driven]).max(initial=0.0)), self.thresh)
        free = chart_of(self.goal, self.motion)
        q, t, dt = q0.copy(), 0.0, 0.125
        while t < 1.0:
            t1 = min(1.0, t + dt)
            q1, free1, ok = self._correct(q, (1.0 - t1) * c0, (1.0 - t1) * d0, free, eps)
            if ok:
                q, t, free = q1, t1, free1
                dt = min(0.5, 2.0 * dt)
            else:
                dt *= 0.5
                if dt < MIN_DT or self.budget <= 0:
                    return None
        return q


def reach_pose(mech: Mechanism, q0: np.ndarray, goal: PoseGoal, red: np.ndarray,
               held: Sequence[str], thresh: float, pose_tol: float, max_iter: int,
               continuation: bool = True, seed: int = 0) -> Configuration:
    """The pose part of :func:`~urdfscrew.closure.assembly.assemble` (module docstring).

    Args:
        mech: the mechanism (with a platform).
        q0: shape (nq,), the start (the guess), mimic joints applied.
        goal: the target.
        red: shape (nv, n), the rate reduction (held joints fixed).
        held: the held joints.
        thresh: closure and pose tolerance (length units: ``tol × L``).
        pose_tol: accepted deviation of a six-number pose from the motion, relative to ``L``.
        max_iter: Newton iteration limit.
        continuation: follow a path from the start (and restarts) when Newton alone does not
            reach the target, and check that a named pose names free coordinates only; False:
            Newton only (the samples of a sweep or map after its first, close to each other
            and checked at it).
        seed: seed of the restarts.

    Raises:
        UsageError: a named pose gives a coordinate the platform does not move in freely.
        AssemblyError: the target is not reached (the worst coordinate or loop named).
    """
    start = q0
    if mech.loop_joints and float(np.abs(closure_residual(mech, q0)).max()) > thresh:
        try:  # the guess picks the assembly mode: close its loops first
            start = close_loops(mech, q0, red, thresh, max_iter).q
        except AssemblyError:
            start = q0
    motion = generic_motion(mech, start, red, held)
    if continuation:  # a sweep's or map's later samples were checked at their first
        check_given(mech, goal, motion)
    goal = held_goal(mech, goal, motion, start)  # the free ones not named: held at the start
    done, error, definitive = newton_reach(mech, start, goal, red, thresh, pose_tol, max_iter,
                                           motion)
    if done is not None:
        return _with_held(done, goal)
    assert error is not None
    if definitive or not continuation:
        raise error
    scales = 1.0 / coordinate_scales(mech, held)
    path = _Path(mech, goal, red, motion, scales, thresh)
    rng = np.random.default_rng(seed)
    found: list[tuple[float, Configuration]] = []
    level: float | None = None
    starts: list[tuple[float | None, np.ndarray | None]] = [(None, start)]
    starts += [(s, None) for s in RESTART_SCALES for _ in range(2)]
    for scale, q in starts:
        if found and scale != level:
            break
        if q is None:
            dv = red @ (rng.standard_normal(red.shape[1]) * scale / scales)
            q = mech.apply_mimic(pin.integrate(mech.model, start, dv))
            if mech.loop_joints:
                try:
                    q = close_loops(mech, q, red, thresh, max_iter).q
                except AssemblyError:
                    continue
        if path.budget <= 0:
            break
        end = path.follow(q)
        if end is None:
            continue
        done, _, _ = newton_reach(mech, end, goal, red, thresh, pose_tol, max_iter, motion)
        if done is None:
            continue
        found.append((float(np.linalg.norm(pin.difference(mech.model, start, done.q))), done))
        level = scale
        if scale is None:
            break
    if not found:
        raise error
    return _with_held(min(found, key=lambda f: f[0])[1], goal)
