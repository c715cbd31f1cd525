"""Continuation: fast re-assembly along a path of nearby samples (chord Newton).

Along a sweep, consecutive samples differ little, so the closure Jacobian barely changes. A
:class:`Continuation` keeps the damped minimum-norm step operator ``−Jᵀ (J Jᵀ + μ I)⁻¹`` of the
last Jacobian it computed and reuses it: each iteration costs one forward-kinematics residual
evaluation. When an iteration does not at least halve the residual, the Jacobian is recomputed
at the current point; when that does not help either, the sample falls back to the robust
:func:`urdfscrew.assembly.assemble`. It stops at the same tolerance (``tol × L``), so every
returned configuration closes its loops as well as one from :func:`~urdfscrew.assembly.assemble`.

The result depends only on the sequence of calls, never on timing, so a sweep split into chunks
gives the same numbers however the chunks are distributed over processes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from .assembly import (
    ASSEMBLY_TOL,
    assemble,
    closure_equations,
    closure_residual,
    hold_actuators,
)
from .mechanism import Configuration, Mechanism
from .poses import pose_se3


class Continuation:
    """Re-assembles a mechanism sample after sample, reusing the closure Jacobian.

    Args:
        mech: the mechanism.
        kind: "actuators" (hold ``columns`` at the given values), "pose" (platform pose) or
            "q" (close the loops nearest the given q).
        columns: the held joints for kind "actuators".
        tol: closure tolerance relative to ``mech.length``.
        max_chord: chord iterations before the Jacobian is recomputed.
    """

    def __init__(self, mech: Mechanism, kind: str, columns: Sequence[str] = (),
                 tol: float = ASSEMBLY_TOL, max_chord: int = 6) -> None:
        self.mech, self.kind, self.columns = mech, kind, tuple(columns)
        self.tol, self.max_chord = tol, max_chord
        self.red = mech.rate_reduction(self.columns if kind == "actuators" else ())
        self._step_op: np.ndarray | None = None
        self._first = True

    def reset(self) -> None:
        """Forget the cached Jacobian (the next sample computes a fresh one)."""
        self._step_op = None

    def _operator(self, q: np.ndarray, target) -> tuple[np.ndarray, np.ndarray]:
        eq = closure_equations(self.mech, q, target)
        jac = eq.jacobian @ self.red
        jjt = jac @ jac.T
        damp = 1e-12 * max(1.0, float(np.trace(jjt)) / max(1, jjt.shape[0]))
        op = -jac.T @ np.linalg.inv(jjt + damp * np.eye(jjt.shape[0]))
        self._step_op = op
        return op, eq.residual

    def solve(self, values: np.ndarray, guess: np.ndarray) -> Configuration:
        """Assemble the sample with path ``values`` from ``guess``.

        Raises:
            AssemblyError: when even the robust assembly cannot close the loops.
        """
        mech = self.mech
        q = guess.copy()
        target = None
        if self.kind == "actuators":
            if self._first:  # validates names and values once, with the library's messages
                hold_actuators(mech, dict(zip(self.columns, values, strict=True)), q)
                self._first = False
            elif not np.all(np.isfinite(values)):
                hold_actuators(mech, dict(zip(self.columns, values, strict=True)), q)  # raises
            for joint, v in zip(self.columns, values, strict=True):
                mech.set_joint_value(q, joint, float(v))
            q = mech.apply_mimic(q)
        elif self.kind == "pose":
            target = pose_se3(values)
        else:
            q = mech.check_q(values).copy()
        thresh = self.tol * mech.length
        r = closure_residual(mech, q, target)
        err = float(np.abs(r).max(initial=0.0))
        chord, refreshes, total = 0, 0, 0
        while err > thresh:
            if self._step_op is None or chord >= self.max_chord:
                if refreshes >= 2:
                    break
                _, r = self._operator(q, target)
                refreshes, chord = refreshes + 1, 0
            q1 = mech.apply_mimic(pin.integrate(mech.model, q, self.red @ (self._step_op @ r)))
            r1 = closure_residual(mech, q1, target)
            err1 = float(np.abs(r1).max(initial=0.0))
            chord, total = chord + 1, total + 1
            fast = bool(np.isfinite(err1) and err1 <= 0.5 * err)
            if np.isfinite(err1) and err1 < err:
                q, r, err = q1, r1, err1
            if not fast:
                self._step_op = None  # too slow or diverging: a fresh Jacobian here
        if err <= thresh:
            return Configuration(q, err, {}, total)
        self.reset()
        if self.kind == "actuators":
            return assemble(mech, q=guess, actuators=dict(zip(self.columns, values, strict=True)))
        if self.kind == "pose":
            return assemble(mech, q=guess, pose=values)
        return assemble(mech, q=values)
