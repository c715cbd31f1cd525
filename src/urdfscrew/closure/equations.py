"""The closure equations: every loop joint's residual and its Jacobian, and a pose target's.

A loop joint's residual (:mod:`urdfscrew.mechanism.loop_joints`) is in length units, angular
parts multiplied by the characteristic length ``L``; the Jacobians are with respect to
Pinocchio's joint velocities (shape ``(m, nv)``). A pose target adds a ``fixed``-type residual
between the platform's link frame and the target. Everything that closes loops (assembly,
mounting, folds, continuation) and the first-order freedoms of :mod:`urdfscrew.closure.freedoms`
solve or differentiate these equations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError, UsageError
from ..formats.mechanism_format import LoopJointSpec
from ..mechanism.loop_joints import EQUATIONS, residual_and_jacobian
from ..mechanism.mechanism import Mechanism
from ..mechanism.poses import PoseGoal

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


def local_jacobian(mech: Mechanism, frame: int) -> np.ndarray:
    """Shape (6, nv): LOCAL frame Jacobian (Eigen-to-numpy gives shape (6,) when nv = 1)."""
    jac = pin.getFrameJacobian(mech.model, mech.data, frame, pin.ReferenceFrame.LOCAL)
    return np.asarray(jac).reshape(6, mech.model.nv)


def closure_equations(mech: Mechanism, q: np.ndarray,
                      target: pin.SE3 | PoseGoal | None = None,
                      jacobian: bool = True) -> ClosureEquations:
    """The loop residuals (and pose residual if ``target``) and their Jacobian at ``q``.

    A ``target`` placement adds the six rows of a ``fixed`` joint between it and the platform's
    frame; a named pose (a partial :class:`~urdfscrew.mechanism.poses.PoseGoal`) adds the rows
    of its given coordinates (``d``, angles times ``L``). With ``jacobian=False`` only forward
    kinematics runs and ``jacobian`` is None.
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
            j1, j2 = local_jacobian(mech, f1), local_jacobian(mech, f2)
        r, jac = residual_and_jacobian(lj, data.oMf[f1], data.oMf[f2], j1, j2, mech.length)
        rows.append(r)
        jacs.append(jac)
        slices[lj.name] = slice(start, start + EQUATIONS[lj.type])
        start += EQUATIONS[lj.type]
    if isinstance(target, PoseGoal) and not target.partial:
        target = target.se3
    if target is not None:
        if mech.platform is None:
            raise UsageError("a pose was given but the mechanism has no platform")
        fp = model.getBodyId(mech.platform)
        j2 = local_jacobian(mech, fp) if jacobian else None
        if isinstance(target, PoseGoal):  # the given coordinates of a named pose
            given = list(target.given)
            r = target.error(data.oMf[fp], mech.length)[given]
            jac = None if j2 is None else target.jacobian(data.oMf[fp], j2, mech.length)[given]
        else:
            r, jac = residual_and_jacobian(_POSE_SPEC, target, data.oMf[fp],
                                           None if j2 is None else np.zeros_like(j2), j2,
                                           mech.length)
        rows.append(r)
        jacs.append(jac)
        slices["pose"] = slice(start, start + r.size)
    if not rows:
        return ClosureEquations(np.zeros(0), np.zeros((0, model.nv)), slices)
    return ClosureEquations(np.concatenate(rows), np.vstack(jacs) if jacobian else None, slices)


def closure_residual(mech: Mechanism, q: np.ndarray, target: pin.SE3 | PoseGoal | None = None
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
    if isinstance(target, PoseGoal) and not target.partial:
        target = target.se3
    if target is not None:
        fp = model.getBodyId(mech.platform)
        mp = pin.updateFramePlacement(model, data, fp)
        if isinstance(target, PoseGoal):
            rows.append(target.error(mp, mech.length)[list(target.given)])
        else:
            rows.append(residual_and_jacobian(_POSE_SPEC, target, mp, None, None,
                                              mech.length)[0])
    return np.concatenate(rows) if rows else np.zeros(0)


def check_closed(mech: Mechanism, q: np.ndarray, tol: float = ASSEMBLY_TOL,
                 what: str = "the configuration") -> float:
    """The largest closure residual at ``q`` (length units), checked against ``tol × L``.

    Args:
        mech: the mechanism.
        q: shape (nq,), a configuration that should close every loop.
        tol: the accepted residual relative to ``mech.length`` (that of assembly).
        what: how the message names the configuration.

    Raises:
        AssemblyError: a loop is open by more than ``tol × L`` (or the mechanism's
            ``closure_floor``, for a file accepted at its precision:
            :mod:`urdfscrew.closure.mounting`); the message names the worst loop and its
            residual (the largest entry of its residual, as assembly measures it).
    """
    eq = closure_equations(mech, q, jacobian=False)
    per_loop = {name: float(np.abs(eq.residual[s]).max(initial=0.0))
                for name, s in eq.slices.items()}
    worst = max(per_loop, key=per_loop.get) if per_loop else None
    err = per_loop[worst] if worst is not None else 0.0
    thresh = max(tol * mech.length, mech.closure_floor)  # a file's precision, if accepted
    if not err <= thresh:  # also NaN
        raise AssemblyError(
            f"{mech.name}: {what} is not assembled: loop '{worst}' is open by"
            f" {err:.3g} (tolerance {thresh:.3g}); close the loops first (mech.assemble(q=...)"
            " assembles nearest a q)",
            {name: float(np.linalg.norm(eq.residual[s])) for name, s in eq.slices.items()})
    return err


def platform_frame(mech: Mechanism) -> int:
    """The Pinocchio frame of the platform's link (a UsageError without a platform)."""
    if mech.platform is None:
        raise UsageError("a pose was given but the mechanism has no platform")
    return mech.model.getBodyId(mech.platform)


def pose_equations(mech: Mechanism, q: np.ndarray, goal: PoseGoal, jacobian: bool = True
                   ) -> tuple[ClosureEquations, np.ndarray, np.ndarray | None]:
    """The loop equations and the platform's pose coordinates at ``q``.

    Returns:
        ``(eq, d, g)``: the closure equations, ``d`` shape (6,) (see
        :class:`~urdfscrew.mechanism.poses.PoseGoal`) and ``g = ∂d/∂v`` shape (6, nv), None without
        ``jacobian``.
    """
    fp = platform_frame(mech)
    eq = closure_equations(mech, q, None, jacobian)
    m = mech.data.oMf[fp]
    d = goal.error(m, mech.length)
    g = goal.jacobian(m, local_jacobian(mech, fp), mech.length) if jacobian else None
    return eq, d, g


def pose_residual(mech: Mechanism, q: np.ndarray, goal: PoseGoal
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The loop residual and the pose coordinates ``d`` at ``q``, computed lean (no Jacobian)."""
    fp = platform_frame(mech)
    r = closure_residual(mech, q)  # runs the forward kinematics the platform frame needs
    return r, goal.error(pin.updateFramePlacement(mech.model, mech.data, fp), mech.length)
