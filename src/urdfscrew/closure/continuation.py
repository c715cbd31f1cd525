"""Continuation: fast re-assembly along a path of nearby samples (chord Newton).

Along a sweep, consecutive samples differ little, so the closure Jacobian barely changes. A
:class:`Continuation` keeps the damped minimum-norm step operator ``−Jᵀ (J Jᵀ + μ I)⁻¹`` of the
last Jacobian it computed and reuses it: each iteration costs one forward-kinematics residual
evaluation. After every step that converges fast, a rank-one (Broyden) update makes the operator
map the residual change just seen back to the step, so it follows the Jacobian along the path
and neighbouring samples keep reusing one factorisation (not for pose paths, whose prioritised
operator has more structure). When an iteration does not at least halve the residual, the
Jacobian is recomputed at the current point; when that does not help either, the sample falls
back to the robust :func:`urdfscrew.closure.assembly.assemble`. It stops at the same tolerance
(``tol × L``), so every returned configuration closes its loops as well as one from
:func:`~urdfscrew.closure.assembly.assemble`.

For pose paths the operator is the prioritised step of
:func:`~urdfscrew.closure.pose_solve.prioritised_step` (loops first, then the platform's free pose
coordinates within them, or the named coordinates of a path that names some: the others follow),
with the free coordinates kept from sample to sample while they apply and at most as many
closure directions as the closure manifold has
(:func:`~urdfscrew.closure.pose_solve.generic_motion`, found once at the first guess); a sample
whose pose deviation exceeds ``pose_tol × L`` goes to the robust assembly (Newton only: the
samples are close), which accepts it or raises the error naming the coordinates that cannot be
reached.

The result depends only on the sequence of calls, never on timing, so a sweep split into chunks
gives the same numbers however the chunks are distributed over processes.

**Runs of samples** (a sweep's chunk, a map's grid line): ``Continuation(mech, kind,
columns).follow(values, guess)`` assembles ``values`` (n, m) in order from ``guess`` (nq,),
each sample from the secant prediction of the last two (``secant=False``: from the last one),
and returns a :class:`Followed` (``q`` (n, nq) with NaN rows where a sample failed, ``errors``
by index, ``platform_pose`` (n, 6), ``pose_deviation``). For kinds "actuators" and "q" and runs
of at least 16 samples it runs compiled (:mod:`urdfscrew.closure.continuation_kernels`: the
same iteration in one numba loop, a few microseconds a sample; ``compiled=False`` forces this
module's reference, ``compiled=True`` the kernel whatever the run's length); pose runs use the
reference. Use one Continuation per run: its step operator carries from sample to sample.
``follow_runs(values, bounds, guesses)`` assembles several runs (a map's grid lines) in one
call of the compiled loop, each as a fresh ``follow`` would.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import RPY_NAMES, PoseGoal
from .assembly import assemble, hold_actuators
from .equations import (
    ASSEMBLY_TOL,
    closure_equations,
    closure_residual,
    pose_equations,
    pose_residual,
)
from .pose_solve import POSE_TOL, generic_motion, prioritised_step


class Continuation:
    """Re-assembles a mechanism sample after sample, reusing the closure Jacobian.

    Args:
        mech: the mechanism.
        kind: "actuators" (hold ``columns`` at the given values), "pose" (platform pose) or
            "q" (close the loops nearest the given q).
        columns: the held joints for kind "actuators"; for kind "pose", the names of the
            values (pose coordinates, :data:`~urdfscrew.mechanism.poses.RPY_NAMES`; fewer than
            six: a named pose, the others follow), default the six in order.
        tol: closure tolerance relative to ``mech.length``.
        max_chord: chord iterations before the Jacobian is recomputed.
        pose_tol: for kind "pose", the accepted deviation of a pose from the platform's motion,
            relative to ``mech.length`` (:func:`~urdfscrew.closure.assembly.assemble`).
        closure_rank: for kind "pose", the closure rank of the manifold
            (:attr:`~urdfscrew.closure.pose_solve.GenericMotion.closure_rank`); default: found
            at the first guess.
    """

    def __init__(self, mech: Mechanism, kind: str, columns: Sequence[str] = (),
                 tol: float = ASSEMBLY_TOL, max_chord: int = 6,
                 pose_tol: float = POSE_TOL, closure_rank: int | None = None) -> None:
        self.mech, self.kind, self.columns = mech, kind, tuple(columns)
        self.tol, self.max_chord, self.pose_tol = tol, max_chord, pose_tol
        self.red = mech.rate_reduction(self.columns if kind == "actuators" else ())
        # the held coordinates' places in q when each is one number (else set one by one)
        joints = [mech.model.joints[mech.model.getJointId(c)] for c in self.columns
                  if mech.model.existJointName(c)]
        #: the held coordinates' places in q (int, shape (k,)), or None (set one by one)
        self.held_q = np.array([j.idx_q for j in joints], dtype=np.int64) if (
            kind == "actuators" and len(joints) == len(self.columns)
            and all(j.nq == 1 for j in joints)) else None
        self._step_op: np.ndarray | None = None
        self._free: tuple[int, ...] | None = None  # pose kind: the free pose coordinates
        self._rank = closure_rank
        self._first = True
        #: the compiled kernel's arguments that are the same for every run (built at the
        #: first compiled run, :mod:`urdfscrew.closure.continuation_kernels`), or None
        self.compiled_args: tuple | None = None

    def pose(self, values: np.ndarray) -> object:
        """The pose of a sample's ``values``: the six numbers, or named by :attr:`columns`."""
        if not self.columns:
            return values
        named = dict(zip(self.columns, (float(v) for v in values), strict=True))
        if set(named) == set(RPY_NAMES):  # all six: the six-number form
            return np.array([named[n] for n in RPY_NAMES])
        return named

    def reset(self) -> None:
        """Forget the cached Jacobian (the next sample computes a fresh one)."""
        self._step_op = None

    def _operator(self, q: np.ndarray, goal: PoseGoal | None
                  ) -> tuple[np.ndarray, np.ndarray | None]:
        """A fresh step operator at ``q``; returns the residual it applies to (and ``d``)."""
        if goal is not None:  # the prioritised step of assemble; free coordinates kept
            eq, d, g = pose_equations(self.mech, q, goal)
            step = prioritised_step(eq.jacobian @ self.red, g @ self.red, 1e-12, self._free,
                                    driven=goal.given if goal.partial else None,
                                    rank=self._rank)
            self._step_op, self._free = step.operator, step.free
            return np.concatenate([eq.residual, d[list(step.free)]]), d
        eq = closure_equations(self.mech, q)
        jac = eq.jacobian @ self.red
        jjt = jac @ jac.T
        damp = 1e-12 * max(1.0, float(np.trace(jjt)) / max(1, jjt.shape[0]))
        self._step_op = -jac.T @ np.linalg.inv(jjt + damp * np.eye(jjt.shape[0]))
        return eq.residual, None

    def _broyden(self, dx: np.ndarray, dr: np.ndarray) -> None:
        """Rank-one update of the step operator ``G`` from a step: ``G dr = −dx`` afterwards.

        The least-change update of the inverse ("bad" Broyden, ``G += (−dx − G dr) drᵀ /
        drᵀdr``): the operator follows the Jacobian along the path from sample to sample, so a
        sample usually closes in one step instead of two. Deterministic: it depends only on
        the sequence of samples. For a pose sample ``G`` maps the closure residual and the
        driven coordinates' deviations (the free chart of the last refresh: the same rows
        until the next) to the step; the update keeps the secant condition on those rows, and
        the solution it converges to is the same isolated one (the loops closed, the driven
        coordinates met, the others following), within the assembly tolerance.
        """
        dd = float(dr @ dr)
        if dd > 0.0 and np.isfinite(dd):
            self._step_op = self._step_op + np.outer(-dx - self._step_op @ dr, dr / dd)

    def _residual(self, q: np.ndarray, goal: PoseGoal | None
                  ) -> tuple[np.ndarray, np.ndarray | None]:
        if goal is None:
            return closure_residual(self.mech, q), None
        c, d = pose_residual(self.mech, q, goal)
        return np.concatenate([c, d[list(self._free)]]), d

    def solve(self, values: np.ndarray, guess: np.ndarray) -> Configuration:
        """Assemble the sample with path ``values`` from ``guess``.

        Raises:
            AssemblyError: when even the robust assembly cannot close the loops.
        """
        mech = self.mech
        q = guess.copy()
        goal = None
        if self.kind == "actuators":
            if self._first:  # validates names and values once, with the library's messages
                self.validate(values)
            elif not np.isfinite(values).all():
                hold_actuators(mech, dict(zip(self.columns, values, strict=True)), q)  # raises
            if self.held_q is not None and len(values) == self.held_q.size:
                q[self.held_q] = values
            else:
                for joint, v in zip(self.columns, values, strict=True):
                    mech.set_joint_value(q, joint, float(v))
            q = mech.apply_mimic(q)
        elif self.kind == "pose":
            goal = PoseGoal.of(self.pose(values))
            if self._rank is None:
                self._rank = generic_motion(mech, guess, self.red).closure_rank
        else:
            q = mech.check_q(values).copy()
        thresh = self.tol * mech.length
        chord, refreshes, total = 0, 0, 0
        if goal is not None and self._free is None:  # the free coordinates come with a Jacobian
            r, d = self._operator(q, goal)
            refreshes = 1
        else:
            r, d = self._residual(q, goal)
        err = float(np.abs(r).max(initial=0.0))
        while err > thresh:
            if self._step_op is None or chord >= self.max_chord:
                if refreshes >= 2:
                    break
                r, d = self._operator(q, goal)  # the free coordinates may change: r with them
                err = float(np.abs(r).max(initial=0.0))
                refreshes, chord = refreshes + 1, 0
            dx = self._step_op @ r
            q1 = mech.apply_mimic(pin.integrate(mech.model, q, self.red @ dx))
            r1, d1 = self._residual(q1, goal)
            err1 = float(np.abs(r1).max(initial=0.0))
            chord, total = chord + 1, total + 1
            fast = bool(np.isfinite(err1) and err1 <= 0.5 * err)
            if fast:
                self._broyden(dx, r1 - r)
            if np.isfinite(err1) and err1 < err:
                q, r, d, err = q1, r1, d1, err1
            if not fast:
                self._step_op = None  # too slow or diverging: a fresh Jacobian here
        if err <= thresh:
            if d is None:
                return Configuration(q, err, {}, total)
            deviation = float(np.linalg.norm(d[list(goal.given)]))
            if deviation <= self.pose_tol * mech.length:
                return Configuration(q, err, {}, total, pose_deviation=deviation,
                                     pose_target=goal.targets())
        return self.fallback(values, guess)

    def validate(self, values: np.ndarray | None) -> None:
        """Check a first sample's held values once, with the library's messages (kind actuators).

        Raises:
            UsageError: a wrong count, an unknown or mimic joint, a value not finite or out of
                range (:func:`~urdfscrew.closure.assembly.hold_actuators`).
        """
        if self.kind == "actuators" and self._first and values is not None:
            hold_actuators(self.mech, dict(zip(self.columns, values, strict=True)),
                           self.mech.reference_q())
            self._first = False

    def fallback(self, values: np.ndarray, guess: np.ndarray,
                 compiled: bool = False) -> Configuration:
        """The robust assembly of a sample from ``guess``, when the chord steps do not converge.

        Forgets the step operator (:meth:`reset`), then
        :func:`~urdfscrew.closure.assembly.assemble` from ``guess`` holding the sample's values
        (for a pose: Newton only, the samples are close; for a q: the loops nearest it);
        ``compiled``: its damped Newton compiled (the compiled continuation calls it so).

        Raises:
            AssemblyError: when even the robust assembly cannot close the loops.
        """
        mech = self.mech
        self.reset()
        if self.kind == "actuators":
            return assemble(mech, q=guess, actuators=dict(zip(self.columns, values, strict=True)),
                            compiled=compiled, continuation=False)
        if self.kind == "pose":
            return assemble(mech, q=guess, pose=self.pose(values), pose_tol=self.pose_tol,
                            continuation=False)
        return assemble(mech, q=values, compiled=compiled)

    def follow(self, values: np.ndarray, guess: np.ndarray, secant: bool = True,
               compiled: bool | None = None, poses: bool = True) -> Followed:
        """Assemble a run of samples in order, each warm-started from the last assembled ones.

        The assembly along a line of samples shared by sweeps (each chunk) and maps (each grid
        line and each homing path): sample ``i`` is solved (:meth:`solve`) from a secant
        prediction of the last two assembled samples (uniform steps: second-order accurate;
        ``secant=False``: from the last one), or from the last one after a failed sample, or
        from ``guess`` first. A sample that cannot be assembled is recorded and skipped.

        The same iteration runs compiled when it can
        (:mod:`urdfscrew.closure.continuation_kernels`: kinds "actuators" and "q", runs of at
        least 16 samples on the compiled backend, mechanisms of one-freedom revolute and
        prismatic joints); this method is its reference.

        Args:
            values: shape (n, m): the samples' driven values, in order.
            guess: shape (nq,): the configuration the first sample starts from.
            secant: predict each guess from the last two assembled samples.
            compiled: None (the rule above), False (the reference), True (compiled whenever
                the mechanism and the kind allow, whatever ``n``).
            poses: the platform poses (False: ``platform_pose`` None, for callers that need
                only the configurations).

        Returns:
            The configurations (NaN rows where not assembled), pose deviations, errors and
            the platform poses (None without a platform or with ``poses=False``).
        """
        from . import continuation_kernels as ck  # the kernels' module imports this one's

        n = len(values)
        if compiled is not False and self.compiles(n, force=bool(compiled)):
            run = ck.follow_compiled(self, values, guess, secant, poses)
            return Followed(run.q, np.full(n, np.nan), run.errors, run.platform_pose, True)
        model = self.mech.model
        qs = np.full((n, model.nq), np.nan)
        dev = np.full(n, np.nan)
        errors: dict[int, str] = {}
        prev = None
        for i in range(n):
            try:
                st = self.solve(values[i], guess)
            except AssemblyError as exc:
                errors[i] = str(exc)
                prev = None
                continue
            qs[i] = st.q
            if st.pose_deviation is not None:
                dev[i] = st.pose_deviation
            guess = st.q if prev is None or not secant else pin.integrate(
                model, st.q, pin.difference(model, prev, st.q))
            prev = st.q
        out = None
        if poses and self.mech.platform is not None:
            out = np.full((n, 6), np.nan)
            for i in np.flatnonzero(~np.isnan(qs[:, 0]) if model.nq else np.ones(n, bool)):
                out[i] = self.mech.platform_xyzrpy(qs[i])
        return Followed(qs, dev, errors, out)

    def compiles(self, n: int, force: bool = False) -> bool:
        """Whether :meth:`follow` of ``n`` samples runs compiled.

        With ``compiled=None`` (``force``: ``compiled=True``), the rule of
        :func:`urdfscrew.closure.continuation_kernels.compiled_for`.
        """
        from . import continuation_kernels as ck

        return ck.compiled_for(self, n, force=force)

    def follow_runs(self, values: np.ndarray, bounds: np.ndarray, guesses: np.ndarray,
                    secant: bool = True, first_error_ends: bool = False) -> Followed:
        """Several runs of samples, each assembled as a fresh :meth:`follow` would assemble it.

        Run ``r`` is ``values[bounds[r]:bounds[r + 1]]`` (``values`` (n, m); ``bounds`` (runs
        + 1,) non-decreasing from 0 to n) from ``guesses[r]`` (``guesses`` (runs, nq)): its
        result is that of :meth:`reset` then ``follow(run, guesses[r], secant, compiled=True,
        poses=False)``. Compiled (one call of the kernel for every run: a map's grid lines,
        :mod:`urdfscrew.closure.continuation_kernels`) where ``follow`` would be with
        ``compiled=True``, else run by run. ``first_error_ends``: a sample not assembled ends
        its run (the rest of the run NaN and without errors: a map's homing path, of which
        only the end is used).

        Returns:
            The configurations (n, nq) (NaN rows where not assembled) and the errors by
            index in ``values``; no poses, no pose deviations (NaN).
        """
        from . import continuation_kernels as ck

        n = len(values)
        if self.compiles(n, force=True):
            run = ck.follow_runs_compiled(self, values, bounds, guesses, secant, False,
                                          first_error_ends)
            return Followed(run.q, np.full(n, np.nan), run.errors, None, True)
        qs = np.full((n, self.mech.model.nq), np.nan)
        errors: dict[int, str] = {}
        for r in range(len(bounds) - 1):
            a, b = int(bounds[r]), int(bounds[r + 1])
            if a == b:
                continue
            self.reset()
            got = self.follow(values[a:b], np.array(guesses[r], dtype=float), secant,
                              compiled=False, poses=False)
            stop = min(got.errors, default=b - a) + 1 if first_error_ends else b - a
            qs[a:a + stop] = got.q[:stop]
            errors.update({a + i: m for i, m in got.errors.items() if i < stop})
        return Followed(qs, np.full(n, np.nan), errors, None, False)


@dataclass(frozen=True)
class Followed:
    """A run of samples assembled by :meth:`Continuation.follow`.

    Attributes:
        q: shape (n, nq): the configurations, NaN rows where a sample was not assembled.
        pose_deviation: shape (n,): the pose deviation of each sample (length units; NaN
            where not assembled or not a pose sample).
        errors: the error message of each sample not assembled, by its index.
        platform_pose: shape (n, 6): the platform's ``x y z roll pitch yaw`` at each sample
            (length units, URDF roll-pitch-yaw in radians; NaN rows where not assembled), or
            None without a platform.
        compiled: True when the compiled loop assembled the run.
    """

    q: np.ndarray
    pose_deviation: np.ndarray
    errors: dict[int, str]
    platform_pose: np.ndarray | None = None
    compiled: bool = False

    @property
    def ok(self) -> np.ndarray:
        """Shape (n,): True where the sample was assembled."""
        return ~np.isnan(self.q[:, 0]) if self.q.shape[1] else np.ones(len(self.q), bool)

    def to_dict(self) -> dict:
        """JSON-ready form (NaN as null)."""
        return {"q": [None if np.isnan(r[0]) else r.tolist() for r in self.q],
                "pose_deviation": [None if np.isnan(d) else float(d)
                                   for d in self.pose_deviation],
                "errors": {str(i): m for i, m in self.errors.items()},
                "platform_pose": (None if self.platform_pose is None else
                                  [None if np.isnan(p[0]) else p.tolist()
                                   for p in self.platform_pose]),
                "compiled": self.compiled}
