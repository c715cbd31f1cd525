"""Assembly: closing every loop by damped Newton (Levenberg–Marquardt) on Pinocchio Jacobians.

Unknowns are the coordinates of the free tree joints (mimic joints follow the joint they mimic;
held actuators are fixed). Equations are every loop joint's residual
(:mod:`urdfscrew.mechanism.loop_joints`) and, for inverse kinematics, a ``fixed``-type residual
between the platform's link frame and the target pose. Each step is the damped minimum-norm step
``Δ = −Jᵀ (J Jᵀ + μ I)⁻¹ r``, so from the guess the iteration converges to the **nearest
assembly mode**; the damping ``μ`` shrinks after a successful step and grows after a failed one.

It stops when every residual is below ``tol × L`` (default ``tol = 1e-10``; ``L`` the
mechanism's characteristic length; angular residuals are multiplied by ``L``), and raises
:class:`~urdfscrew.errors.AssemblyError` with the residual per loop when it cannot get there.

**Reaching a pose** is a prioritised least-squares problem (:func:`prioritised_step`): the loops
are closed exactly, and within the closure manifold the platform's *free* pose coordinates
(:mod:`urdfscrew.mechanism.poses`: as many of x, y, z, roll, pitch, yaw as the platform has
freedoms) are driven to the target, both to ``tol × L``; the *blocked* coordinates follow from them.
The remaining **pose deviation** (the norm of the six coordinate differences, angles times ``L``) is
reported in :attr:`Configuration.pose_deviation`; it is accepted up to ``pose_tol × L``
(default :data:`POSE_TOL` = 1e-6), which admits targets typed to 8 significant digits (rounding
moves a coordinate of size up to ``10 L`` by at most ``5e-7 L``) and refuses real mismatches.
Beyond it, :class:`~urdfscrew.errors.AssemblyError` names the coordinates that are off.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError, UsageError
from ..formats.mechanism_format import MAX_COORDINATE
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import RANK_TOL, PoseGoal, deviation_message, free_chart
from .closing import close_loops
from .equations import (
    ASSEMBLY_TOL,
    ClosureEquations,
    pose_equations,
    pose_residual,
)
from .folds import polish_fold
from .mounting import mount
from .overdetermined import hold_least_squares

#: Default acceptance threshold of a pose's deviation from the platform's motion, relative to
#: the characteristic length (module docstring).
POSE_TOL = 1e-6
#: Relative singular-value floor of the closure Jacobian's null space (the platform's motion).
NULL_TOL = 1e-8


@dataclass(frozen=True)
class PoseStep:
    """The prioritised Gauss-Newton step at one configuration.

    Attributes:
        operator: shape (n, m + len(free)): the step in reduced rates is
            ``operator @ [closure residual; d[free]]``.
        free: the free pose coordinates the step drives
        (:func:`~urdfscrew.mechanism.poses.free_coordinates`).
    """

    operator: np.ndarray
    free: tuple[int, ...]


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


def prioritised_step(jc: np.ndarray, g: np.ndarray, mu: float,
                     previous: tuple[int, ...] | None = None,
                     least_squares: bool = False) -> PoseStep:
    """The step that closes the loops first and drives the free pose coordinates within them.

    With the damped minimum-norm closure step ``Δc = −Jc⁺ c`` and ``Z`` an orthonormal basis of
    the closure Jacobian's null space (singular values below :data:`NULL_TOL` times the largest:
    an exact null space, so the pose step keeps the loops closed to first order), the pose rows
    ``A = G Z`` give the free coordinates ``F``; the step is
    ``Δ = Δc − Z A_F⁺ (d_F + G_F Δc)`` (``⁺``: damped by ``mu`` relative to the mean squared
    singular value, as in :func:`assemble`). The blocked coordinates are not driven: their
    value follows.

    Args:
        jc: shape (m, n), closure Jacobian in reduced rates.
        g: shape (6, n), pose-coordinate Jacobian in reduced rates.
        mu: relative damping.
        previous: the free coordinates of the previous step, kept when they still apply.
        least_squares: drive all six coordinates in the least-squares sense instead (``F`` is
            every coordinate and ``A_F⁺`` the pseudo-inverse on ``A``'s rank).
    """
    n = jc.shape[1]
    if jc.shape[0]:
        u, s, vt = np.linalg.svd(jc, full_matrices=True)
        smax = float(s[0]) if s.size else 0.0
        r = int(np.sum(s > NULL_TOL * smax)) if smax > 0.0 else 0
        inv = s[:r] / (s[:r] ** 2 + mu * max(1.0, float(np.mean(s ** 2))))
        pc = vt[:r].T @ (inv[:, None] * u[:, :r].T)
        z = vt[r:].T
    else:
        pc, z = np.zeros((n, 0)), np.eye(n)
    a = g @ z
    if least_squares:
        free = tuple(range(6))
        za = z @ _damped_pinv(a, mu, RANK_TOL)
    else:
        free, a_pinv = free_chart(a, previous, mu)
        za = z @ a_pinv
    op = np.hstack([-(pc - za @ (g[list(free)] @ pc)), -za])
    return PoseStep(op, free)


def _pose_newton(mech: Mechanism, q: np.ndarray, goal: PoseGoal, red: np.ndarray,
                 thresh: float, max_iter: int, least_squares: bool
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, ClosureEquations, PoseStep, float,
                            int]:
    """Damped prioritised Gauss-Newton from ``q``: ``(q, c, d, eq, step, err, iterations)``.

    It stops when the closure and the driven coordinates are within ``thresh`` (for
    ``least_squares``: the closure within ``thresh`` and the step's pose change below it), or
    when the damping or the iteration count runs out.
    """
    mu, it = 1e-12, 0
    eq, d, g = pose_equations(mech, q, goal)
    c = eq.residual
    step = prioritised_step(eq.jacobian @ red, g @ red, mu, None, least_squares)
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
        step = prioritised_step(eq.jacobian @ red, g @ red, mu, step.free, least_squares)
    return q, c, d, eq, step, err, it


def _reach_pose(mech: Mechanism, q: np.ndarray, goal: PoseGoal, red: np.ndarray,
                thresh: float, pose_tol: float, max_iter: int) -> Configuration:
    """The pose part of :func:`assemble` (module docstring).

    First the free coordinates are driven exactly. Unless that reaches the whole pose, all six
    coordinates are then driven in the least-squares sense from there: near a singularity the
    free coordinates alone can settle on a neighbouring point of the motion, and a pose reached
    exactly that way is returned. Otherwise the first result stands: free coordinates exact and
    the deviation within the limit, or an error. A target whose free coordinates cannot be met
    (beyond the workspace boundary) is refused however close it is, so that the boundary stays
    where assembly stops being possible; the error then gives the least-squares miss.
    """
    limit = pose_tol * mech.length
    q, c, d, eq, step, err, it = _pose_newton(mech, q, goal, red, thresh, max_iter, False)
    residuals = {name: float(np.linalg.norm(c[s])) for name, s in eq.slices.items()}
    residuals["pose"] = float(np.linalg.norm(d[list(step.free)]))
    deviation = float(np.linalg.norm(d))
    if err <= thresh and deviation <= thresh:
        return Configuration(q.copy(), err, residuals, it, pose_deviation=deviation)
    q2, c2, d2, eq2, _, err2, it2 = _pose_newton(mech, q, goal, red, thresh, max_iter, True)
    dev2 = float(np.linalg.norm(d2))
    res2 = {name: float(np.linalg.norm(c2[s])) for name, s in eq2.slices.items()}
    res2["pose"] = dev2
    exact = err2 <= thresh and float(np.abs(d2).max()) <= thresh  # every coordinate met
    if exact:
        return Configuration(q2.copy(), err2, res2, it + it2, pose_deviation=dev2)
    if err <= thresh:  # the free coordinates were met
        if deviation <= limit:
            return Configuration(q.copy(), err, residuals, it + it2, pose_deviation=deviation)
        residuals["pose"] = deviation
        raise AssemblyError(f"{mech.name}: cannot reach the pose: " + deviation_message(
            goal.names, d, step.free, mech.length, pose_tol), residuals, it + it2)
    if err2 <= thresh:  # beyond the workspace: even the free coordinates are out of reach
        raise AssemblyError(f"{mech.name}: cannot reach the pose: " + deviation_message(
            goal.names, d2, step.free, mech.length, pose_tol, nearest=True), res2, it + it2)
    worst = max(residuals, key=residuals.get)
    what = "reach the pose" if worst == "pose" else f"close loop '{worst}'"
    raise AssemblyError(
        f"{mech.name}: cannot {what}: residual {err:.3g} after {it + it2} iterations"
        f" (tolerance {thresh:.3g}); the loop may be unreachable for these values",
        residuals, it + it2)


def hold_actuators(mech: Mechanism, actuators: object, q: np.ndarray) -> list[str]:
    """Write the held actuator values into ``q`` (in place) and return the held joints.

    Args:
        mech: the mechanism.
        actuators: None (nothing held), a sequence in the order of ``mech.actuators``, or a
            mapping joint -> value (rad or length units).
        q: shape (nq,), modified in place.

    Raises:
        UsageError: wrong count, unknown or mimic joint, non-finite or out-of-range value.
    """
    if actuators is None:
        return []
    if isinstance(actuators, Mapping):
        items = list(actuators.items())
    else:
        vals = np.asarray(actuators, dtype=float).reshape(-1)
        if vals.size != len(mech.actuators):
            raise UsageError(f"{vals.size} actuator values given; the actuated joints are"
                             f" {', '.join(mech.actuators) or '(none)'}")
        items = list(zip(mech.actuators, vals, strict=True))
    held = []
    for name, val in items:
        if name not in mech.free_joints:
            raise UsageError(f"unknown or mimic joint '{name}'; free joints are: "
                             + ", ".join(mech.free_joints))
        v = float(val)
        if not np.isfinite(v):
            raise UsageError(f"actuator value for '{name}' must be finite")
        if abs(v) > MAX_COORDINATE:
            raise UsageError(f"actuator value for '{name}' must lie within ±{MAX_COORDINATE:g},"
                             f" got {v:g}")
        mech.set_joint_value(q, name, v)
        held.append(name)
    return held


def assemble(mech: Mechanism, q: object | None = None, actuators: object | None = None,
             pose: object | None = None, tol: float = ASSEMBLY_TOL, max_iter: int = 100,
             hold: Sequence[str] = (), pose_tol: float = POSE_TOL) -> Configuration:
    """Close every loop of ``mech``, starting from ``q``.

    Args:
        mech: the mechanism.
        q: the initial guess, shape (nq,) (default: the model's drawn configuration).
        actuators: values of the actuated joints to hold (forward kinematics): a sequence in
            the order of ``mech.actuators``, or a mapping joint -> value (rad or length units).
        pose: platform pose to reach (inverse kinematics): ``(x, y, z, roll, pitch, yaw)``
            (URDF rpy about the fixed axes), a 4×4 matrix or a ``pin.SE3``; see
            :func:`~urdfscrew.mechanism.poses.pose_se3`. The free pose coordinates are met to
            ``tol``, the blocked ones follow (module docstring).
        tol: closure tolerance relative to ``mech.length``.
        max_iter: Newton iteration limit.
        hold: further joints kept at their value in ``q``.
        pose_tol: largest accepted deviation of the pose from the platform's motion, relative
            to ``mech.length``.

    Returns:
        The assembled :class:`~urdfscrew.mechanism.mechanism.Configuration` (with ``pose_deviation``
        when a pose was given).

    Without ``q``, a mechanism whose drawn configuration does not close its loops
    (``mech.needs_mounting``: files of formats that draw them open) is first mounted
    (:func:`urdfscrew.closure.mounting.mount`), which makes the mounted configuration its reference;
    with no target that mounted configuration is the result.

    Raises:
        AssemblyError: when the loops cannot be closed (residual per loop in the error), or the
            pose is off the platform's motion by more than ``pose_tol × L`` (the message names
            the coordinates that cannot be reached).
        UsageError: malformed ``q``, actuator values or pose.
    """
    if q is None and getattr(mech, "needs_mounting", False):
        mounted, _ = mount(mech, tol=tol)
        if actuators is None and pose is None and not hold:
            return mounted
    q0 = mech.reference_q() if q is None else mech.check_q(q).copy()
    for name in hold:
        if name not in mech.free_joints:
            raise UsageError(f"cannot hold unknown or mimic joint '{name}'; free joints are: "
                             + ", ".join(mech.free_joints))
    held = hold_actuators(mech, actuators, q0) + list(hold)
    q0 = mech.apply_mimic(q0)
    red = mech.rate_reduction(held)
    thresh = tol * mech.length
    if pose is not None:
        goal = PoseGoal.of(pose)
        done = _reach_pose(mech, q0, goal, red, thresh, pose_tol, max_iter)
        if done.pose_deviation is not None and done.pose_deviation <= thresh:
            done = _at_fold(mech, done, held, goal.se3, tol)
        return done
    try:
        done = close_loops(mech, q0, red, thresh, max_iter)
    except AssemblyError:
        # More actuator values than the freedoms they control: met in least squares
        # (urdfscrew.closure.overdetermined); otherwise the closure error stands.
        given = {a: mech.joint_value(q0, a) for a in held if a not in hold}
        lsq = hold_least_squares(mech, q0, given, thresh, max_iter) if given else None
        if lsq is None:
            raise
        return lsq
    return _at_fold(mech, done, held, None, tol) if held else done


def _at_fold(mech: Mechanism, done: Configuration, held: Sequence[str], target: pin.SE3 | None,
             tol: float) -> Configuration:
    """``done`` moved onto the fold it converged next to, if its target lies on one.

    With joints held or a pose driven, a target on a fold (a double root of the closure) is
    reached by Newton only to ``√(tol)``: :func:`urdfscrew.closure.folds.polish_fold` locates the
    fold to machine precision, so the singularity there reads as one. Elsewhere ``done`` is kept.
    """
    fold = polish_fold(mech, done.q, held, target, tol)
    if fold is None:
        return done
    return replace(fold.state, iterations=done.iterations, pose_deviation=done.pose_deviation)
