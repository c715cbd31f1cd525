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

**Reaching a pose** is a prioritised least-squares problem
(:mod:`urdfscrew.closure.pose_solve`: the loops are closed exactly, and within the closure
manifold the platform's *free* pose coordinates (:mod:`urdfscrew.mechanism.poses`: as many of
x, y, z, roll, pitch, yaw as the platform has freedoms), or the coordinates a named pose gives,
are driven to the target, both to ``tol × L``; the other coordinates follow from them), reached
by Newton from the guess, else by continuation from it, else from restarts. For a six-number
pose the remaining **pose deviation** (the norm of the six coordinate differences, angles times
``L``) is reported in :attr:`Configuration.pose_deviation`; it is accepted up to
``pose_tol × L`` (default :data:`POSE_TOL` = 1e-6), which admits targets typed to 8 significant
digits (rounding moves a coordinate of size up to ``10 L`` by at most ``5e-7 L``) and refuses
real mismatches. Beyond it, :class:`~urdfscrew.errors.AssemblyError` names the coordinates that
are off.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError, UsageError
from ..formats.mechanism_format import MAX_COORDINATE
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import PoseGoal
from .actuator_walk import walk_actuators
from .closing import close_loops
from .equations import ASSEMBLY_TOL
from .folds import polish_fold
from .mounting import mount, record_file_precision
from .overdetermined import hold_least_squares
from .pose_solve import POSE_TOL, prioritised_step, reach_pose

__all__ = ["ASSEMBLY_TOL", "POSE_TOL", "assemble", "hold_actuators", "prioritised_step"]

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
             hold: Sequence[str] = (), pose_tol: float = POSE_TOL,
             continuation: bool = True, compiled: bool = False) -> Configuration:
    """Close every loop of ``mech``, starting from ``q``.

    Args:
        mech: the mechanism.
        q: the initial guess, shape (nq,) (default: the model's drawn configuration).
        actuators: values of the actuated joints to hold (forward kinematics): a sequence in
            the order of ``mech.actuators``, or a mapping joint -> value (rad or length units).
        pose: platform pose to reach (inverse kinematics): ``(x, y, z, roll, pitch, yaw)``
            (URDF rpy about the fixed axes), a 4×4 matrix or a ``pin.SE3``
            (:func:`~urdfscrew.mechanism.poses.pose_se3`): the free pose coordinates are met to
            ``tol``, the blocked ones follow within ``pose_tol``; or a named pose, a mapping of
            some of ``x y z roll pitch yaw`` to values, e.g. ``{"z": 0.35, "roll": 0.2}``: those
            (free coordinates of the platform's generic motion only) are met to ``tol``, the
            free coordinates not named are held at their value in the starting configuration
            (``q``, or the drawn one: :func:`~urdfscrew.closure.pose_solve.held_goal`) and the
            others follow the motion. ``q`` (the guess) picks the assembly mode (module
            docstring).
        tol: closure tolerance relative to ``mech.length``.
        max_iter: Newton iteration limit.
        hold: further joints kept at their value in ``q``.
        pose_tol: largest accepted deviation of the pose from the platform's motion, relative
            to ``mech.length``.
        continuation: when Newton from ``q`` does not reach the pose, follow the straight path
            of the driven pose coordinates from ``q``, then from perturbed starts
            (:mod:`urdfscrew.closure.pose_solve`), and check that a named pose names free
            coordinates; actuator values more than a step from ``q``'s are walked to along the
            straight path of values (:mod:`urdfscrew.closure.actuator_walk`: the assembly mode
            a sweep from ``q`` ends in), Newton from ``q`` only where that path leaves its
            mode (said in ``note``); False: Newton only, unchecked (a sweep's samples after its
            first).
        compiled: close the loops (no pose given) with the compiled iteration
            (:func:`~urdfscrew.closure.closing.close_loops`'s ``compiled``), for callers
            already running compiled kernels.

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
        UsageError: malformed ``q``, actuator values or pose, or a named pose giving a
            coordinate the platform does not move in freely (the message names the free ones).
    """
    if q is None and getattr(mech, "needs_mounting", False):
        mounted, _ = mount(mech, tol=tol)
        if actuators is None and pose is None and not hold:
            return mounted
    q0 = mech.reference_q() if q is None else mech.check_q(q).copy()
    q_start = mech.apply_mimic(q0.copy())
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
        if mech.platform is None:
            raise UsageError("a pose was given but the mechanism has no platform")
        done = reach_pose(mech, q0, goal, red, held, thresh, pose_tol, max_iter, continuation)
        if done.pose_deviation is not None and done.pose_deviation <= thresh:
            if done.pose_held and goal.se3 is None:  # the named and the held coordinates
                goal = PoseGoal.of({**done.pose_target, **done.pose_held})
            done = _at_fold(mech, done, held, goal.se3 if goal.se3 is not None else goal, tol)
        return done
    walked, left_at = (walk_actuators(mech, q_start, {a: mech.joint_value(q0, a) for a in held},
                                      red, thresh, max_iter)
                       if continuation and held and actuators is not None else (None, None))
    try:
        done = walked or close_loops(mech, q0, red, thresh, max_iter, compiled)
    except AssemblyError:
        if q is None and not held and mech.mounting is None:
            # The drawn configuration of a file closing only to its rounding
            # (urdfscrew.closure.mounting.close_at_file_precision).
            state = record_file_precision(mech, q0, tol)
            if state is None:
                raise
            return state
        # More actuator values than the freedoms they control: met in least squares
        # (urdfscrew.closure.overdetermined); otherwise the closure error stands.
        given = {a: mech.joint_value(q0, a) for a in held if a not in hold}
        lsq = hold_least_squares(mech, q0, given, thresh, max_iter, compiled) if given else None
        if lsq is None:
            raise
        return lsq
    if left_at is not None:
        done = replace(done, note=(
            "the straight path of actuator values from the start leaves the reachable set of"
            f" its assembly mode {100 * left_at:.0f} % of the way (a fold: a sweep from the"
            " start stops there); these values were reached by Newton from the start instead,"
            " in whichever assembly mode it converged to"))
    return _at_fold(mech, done, held, None, tol) if held else done


def _at_fold(mech: Mechanism, done: Configuration, held: Sequence[str],
             target: pin.SE3 | PoseGoal | None, tol: float) -> Configuration:
    """``done`` moved onto the fold it converged next to, if its target lies on one.

    With joints held or a pose driven, a target on a fold (a double root of the closure) is
    reached by Newton only to ``√(tol)``: :func:`urdfscrew.closure.folds.polish_fold` locates the
    fold to machine precision, so the singularity there reads as one. Elsewhere ``done`` is kept.
    """
    fold = polish_fold(mech, done.q, held, target, tol)
    if fold is None:
        return done
    return replace(fold.state, iterations=done.iterations, pose_deviation=done.pose_deviation,
                   pose_target=done.pose_target, pose_held=done.pose_held)
