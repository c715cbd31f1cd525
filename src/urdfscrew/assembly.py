"""Assembly: closing every loop by damped Newton (Levenberg–Marquardt) on Pinocchio Jacobians.

Unknowns are the coordinates of the free tree joints (mimic joints follow the joint they mimic;
held actuators are fixed). Equations are every loop joint's residual
(:mod:`urdfscrew.loop_joints`) and, for inverse kinematics, a ``fixed``-type residual between the
platform's link frame and the target pose. Each step is the damped minimum-norm step
``Δ = −Jᵀ (J Jᵀ + μ I)⁻¹ r``, so from the guess the iteration converges to the **nearest
assembly mode**; the damping ``μ`` shrinks after a successful step and grows after a failed one.

It stops when every residual is below ``tol × L`` (default ``tol = 1e-10``; ``L`` the
mechanism's characteristic length; angular residuals are multiplied by ``L``), and raises
:class:`~urdfscrew.errors.AssemblyError` with the residual per loop when it cannot get there.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .errors import AssemblyError, UsageError
from .loop_joints import EQUATIONS, residual_and_jacobian
from .mechanism import Configuration, Mechanism
from .mechanism_format import MAX_COORDINATE, LoopJointSpec

#: Default closure tolerance, relative to the characteristic length.
ASSEMBLY_TOL = 1e-10

_POSE_SPEC = LoopJointSpec("pose", "fixed", "", (0, 0, 0), (0, 0, 0), "", (0, 0, 0), (0, 0, 0))


@dataclass(frozen=True)
class ClosureEquations:
    """Stacked closure equations at a configuration.

    Attributes:
        residual: shape (m,), length units.
        jacobian: shape (m, nv), with respect to Pinocchio's joint velocities (None when not
            asked for).
        slices: per loop joint name (and "pose"), its rows.
    """

    residual: np.ndarray
    jacobian: np.ndarray | None
    slices: dict[str, slice]


def _local_jacobian(mech: Mechanism, frame: int) -> np.ndarray:
    """Shape (6, nv): LOCAL frame Jacobian (Eigen-to-numpy gives shape (6,) when nv = 1)."""
    jac = pin.getFrameJacobian(mech.model, mech.data, frame, pin.ReferenceFrame.LOCAL)
    return np.asarray(jac).reshape(6, mech.model.nv)


def closure_equations(mech: Mechanism, q: np.ndarray, target: pin.SE3 | None = None,
                      jacobian: bool = True) -> ClosureEquations:
    """The loop residuals (and pose residual if ``target``) and their Jacobian at ``q``.

    With ``jacobian=False`` only forward kinematics runs and ``jacobian`` is None.
    """
    model, data = mech.model, mech.data
    if jacobian:
        mech.update(q)
    else:
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
    rows, jacs, slices, start = [], [], {}, 0
    for k, lj in enumerate(mech.loop_joints):
        f1, f2 = mech.loop_frame_ids(k)
        j1 = j2 = None
        if jacobian:
            j1, j2 = _local_jacobian(mech, f1), _local_jacobian(mech, f2)
        r, jac = residual_and_jacobian(lj, data.oMf[f1], data.oMf[f2], j1, j2, mech.length)
        rows.append(r)
        jacs.append(jac)
        slices[lj.name] = slice(start, start + EQUATIONS[lj.type])
        start += EQUATIONS[lj.type]
    if target is not None:
        if mech.platform is None:
            raise UsageError("a pose was given but the mechanism has no platform")
        fp = model.getBodyId(mech.platform)
        j2 = _local_jacobian(mech, fp) if jacobian else None
        r, jac = residual_and_jacobian(_POSE_SPEC, target, data.oMf[fp],
                                       None if j2 is None else np.zeros_like(j2), j2, mech.length)
        rows.append(r)
        jacs.append(jac)
        slices["pose"] = slice(start, start + 6)
    if not rows:
        return ClosureEquations(np.zeros(0), np.zeros((0, model.nv)), slices)
    return ClosureEquations(np.concatenate(rows), np.vstack(jacs) if jacobian else None, slices)


def closure_residual(mech: Mechanism, q: np.ndarray, target: pin.SE3 | None = None
                     ) -> np.ndarray:
    """Shape (m,): the stacked closure residual of :func:`closure_equations`, computed lean.

    Only forward kinematics and the loop-joint frames (and the platform frame for a pose
    target) are updated; no Jacobian.
    """
    model, data = mech.model, mech.data
    pin.forwardKinematics(model, data, q)
    rows = []
    for k, lj in enumerate(mech.loop_joints):
        f1, f2 = mech.loop_frame_ids(k)
        m1 = pin.updateFramePlacement(model, data, f1)
        m2 = pin.updateFramePlacement(model, data, f2)
        rows.append(residual_and_jacobian(lj, m1, m2, None, None, mech.length)[0])
    if target is not None:
        fp = model.getBodyId(mech.platform)
        mp = pin.updateFramePlacement(model, data, fp)
        rows.append(residual_and_jacobian(_POSE_SPEC, target, mp, None, None, mech.length)[0])
    return np.concatenate(rows) if rows else np.zeros(0)


def pose_se3(pose: object) -> pin.SE3:
    """A platform pose: ``pin.SE3``, a 4×4 matrix, or ``(x, y, z, roll, pitch, yaw)``.

    Raises:
        UsageError: for any other shape, or non-finite values.
    """
    if isinstance(pose, pin.SE3):
        return pose
    arr = np.asarray(pose, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise UsageError("pose must be finite (no NaN or inf)")
    if arr.size and float(np.abs(arr).max()) > MAX_COORDINATE:
        raise UsageError(f"pose values must lie within ±{MAX_COORDINATE:g} (length units and"
                         f" radians), got {float(np.abs(arr).max()):g}")
    if arr.shape == (4, 4):
        rot = arr[:3, :3]
        if (not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9)
                or not np.allclose(rot.T @ rot, np.eye(3), atol=1e-9)
                or np.linalg.det(rot) < 0):
            raise UsageError("a 4x4 pose must be a rigid transform: rotation block orthonormal"
                             " with determinant +1, last row 0 0 0 1")
        return pin.SE3(arr)
    if arr.shape == (6,):
        return pin.SE3(pin.rpy.rpyToMatrix(*arr[3:]), arr[:3])
    raise UsageError(f"pose must be 6 numbers x y z roll pitch yaw, got shape {arr.shape}")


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
             hold: Sequence[str] = ()) -> Configuration:
    """Close every loop of ``mech``, starting from ``q``.

    Args:
        mech: the mechanism.
        q: the initial guess, shape (nq,) (default: the model's drawn configuration).
        actuators: values of the actuated joints to hold (forward kinematics): a sequence in
            the order of ``mech.actuators``, or a mapping joint -> value (rad or length units).
        pose: platform pose to reach (inverse kinematics); see :func:`pose_se3`.
        tol: closure tolerance relative to ``mech.length``.
        max_iter: Newton iteration limit.
        hold: further joints kept at their value in ``q``.

    Returns:
        The assembled :class:`~urdfscrew.mechanism.Configuration`.

    Raises:
        AssemblyError: when the loops cannot be closed (residual per loop in the error).
        UsageError: malformed ``q``, actuator values or pose.
    """
    q0 = mech.reference_q() if q is None else mech.check_q(q).copy()
    for name in hold:
        if name not in mech.free_joints:
            raise UsageError(f"cannot hold unknown or mimic joint '{name}'; free joints are: "
                             + ", ".join(mech.free_joints))
    held = hold_actuators(mech, actuators, q0) + list(hold)
    q0 = mech.apply_mimic(q0)
    target = None if pose is None else pose_se3(pose)
    red = mech.rate_reduction(held)
    thresh = tol * mech.length
    eq = closure_equations(mech, q0, target)
    err = float(np.abs(eq.residual).max(initial=0.0))
    mu, it = 1e-12, 0
    while err > thresh and it < max_iter:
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
        eq1 = closure_equations(mech, q1, target, jacobian=False)
        err1 = float(np.abs(eq1.residual).max(initial=0.0))
        if np.linalg.norm(eq1.residual) < np.linalg.norm(eq.residual):
            q0, err = q1, err1
            # The Jacobian is needed only if another step follows.
            eq = eq1 if err1 <= thresh else closure_equations(mech, q1, target)
            mu = max(mu / 10.0, 1e-15)
        else:
            mu *= 10.0
            if mu > 1e8:
                break
    residuals = {name: float(np.linalg.norm(eq.residual[s])) for name, s in eq.slices.items()}
    if not err <= thresh:  # also a NaN residual: never return it as assembled
        worst = max(residuals, key=residuals.get) if residuals else "?"
        what = "reach the pose" if worst == "pose" else f"close loop '{worst}'"
        raise AssemblyError(
            f"{mech.name}: cannot {what}: residual {err:.3g} after {it} iterations"
            f" (tolerance {thresh:.3g}); the loop may be unreachable for these values",
            residuals, it)
    return Configuration(q0.copy(), err, residuals, it)
