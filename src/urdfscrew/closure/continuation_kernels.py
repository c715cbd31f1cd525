"""The compiled continuation: a run of path samples assembled one after another in one loop.

:class:`~urdfscrew.closure.continuation.Continuation` re-assembles a sample from the previous
one with a chord Newton through Pinocchio's bindings: each residual evaluation is a few Python
calls, tens of microseconds, for a few hundred floating-point operations. Here the same chord
Newton runs in one compiled loop over the samples of a *strand* (consecutive samples, each
warm-started from the last: :mod:`urdfscrew.closure.continuation_kernels_numba`):

1. the held coordinates (actuator values) written into the guess, mimic joints set
   (``q_m = mult · q_leader + offset``);
2. the closure residual of every loop joint (:mod:`urdfscrew.mechanism.loop_joints`: ``M = M1⁻¹
   M2 = (R, p)``, rows ``sel · (p ; L log3 R)``, universal ``L a·R a2``) from forward kinematics
   composed joint after joint as in
   :class:`~urdfscrew.mechanism.batched_kinematics.BatchedKinematics`;
3. when a Jacobian is needed, its columns from the world joint screws ``(ω ; v_O)`` (``ṗ = R1ᵀ
   (v_O + ω × p2)``, ``ẇ = Jlog3(R) R2ᵀ ω``, with the sign of the side the joint moves), reduced to
   the free rates (:meth:`~urdfscrew.Mechanism.rate_reduction`) and made the damped minimum-norm
   step operator ``−Jᵀ (J Jᵀ + μ I)⁻¹`` (Cholesky);
4. chord steps with the "bad" Broyden update after each step that at least halves the residual,
   a fresh Jacobian when one does not, at most two per sample; exactly the iteration of
   :meth:`Continuation.solve <urdfscrew.closure.continuation.Continuation.solve>`, to the same
   tolerance (``tol × L``);
5. the platform placement at the assembled q (from the forward kinematics of its residual,
   the last one evaluated), and the next guess: the secant predictor ``q + (q − q_prev)``
   (``secant=True``, uniform steps), else the assembled q.

One call takes several strands (runs, :func:`follow_runs_compiled`: a map's grid lines), each
from its own guess and a fresh state, as separate calls would.

A sample that does not converge returns to Python: the robust assembly of
:meth:`Continuation.fallback <urdfscrew.closure.continuation.Continuation.fallback>` takes it
(or records why it fails), and the loop resumes at the next sample with a fresh Jacobian. Its
damped Newton iterations run compiled too (:func:`close_compiled`: the iteration of
:func:`urdfscrew.closure.closing.close_loops`, the same steps, damping and stop rules): a path
that leaves the reachable set costs a robust attempt per sample there.

The API is :meth:`Continuation.follow <urdfscrew.closure.continuation.Continuation.follow>`
(its docstring and the module docstring of :mod:`urdfscrew.closure.continuation`), which calls
:func:`follow_compiled` when :func:`compiled_for` says so: kinds ``"actuators"`` and ``"q"``
on mechanisms whose tree joints are all one-freedom revolute or prismatic joints (every
bundled model), with held and mimic joints of one coordinate, for runs of at least the
compiled minimum batch on the compiled backend
(:func:`urdfscrew.screws.rank_decisions.compiled_for`: ``URDFSCREW_KERNELS=numpy`` turns it
off) when numba imports (:func:`available`). Else the reference runs:
:meth:`Continuation.solve <urdfscrew.closure.continuation.Continuation.solve>` sample by
sample through Pinocchio, with the same predictor. ``tests/closure/test_continuation_kernels.py``
checks the two assemble alike (the same q to the closure tolerance, the same failures) on a
straight and a curved path, and the residual and Jacobian against
:func:`~urdfscrew.closure.equations.closure_equations` to round-off.

The result depends only on the values and the guess, never on timing or on which process
runs it. :func:`kernels_cached` says whether numba will load the kernel from its on-disk cache
(else the first use compiles it, :data:`COMPILE_SECONDS`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError
from ..mechanism.batched_kinematics import BatchedKinematics
from ..mechanism.loop_joints import EQUATIONS, residual_selection, triad
from ..mechanism.mechanism import MAX_COORDINATE, Mechanism
from ..mechanism.memo import by_mechanism
from ..screws import rank_decisions as rd

_kernel: dict = {"fn": None, "tried": False}

#: About how long numba takes to compile the strand kernel on a first use (s, one core).
COMPILE_SECONDS = 20.0

#: Loop-joint types whose residual needs the rotation's logarithm (not spherical, universal).
_LOG_TYPES = ("fixed", "revolute", "continuous", "prismatic", "cylindrical", "planar")


class ContinuationTables(NamedTuple):
    """The fixed structure of a mechanism's closure as flat arrays, read by the kernel.

    Attributes:
        parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a: the joint tables of
            :attr:`~urdfscrew.mechanism.batched_kinematics.BatchedKinematics.tables`.
        frame_joint: (nl, 2) the joints of each loop joint's frames F1, F2; ``frame_rot``
            (nl, 2, 3, 3), ``frame_pos`` (nl, 2, 3) their placements in those joints.
        support: (nl, 2, nj) bool: joint ``j`` moves frame F1 (F2).
        loop_start, loop_nsel: (nl,) each loop's first residual row and its selected rows of
            ``(p ; L w)``; ``loop_sel`` (nl, 6, 6) those rows (padded); ``loop_log`` (nl,)
            bool: the rows need ``log3 R``; ``loop_universal`` (nl,) bool with ``loop_a``,
            ``loop_a2`` (nl, 3) the axes of its extra row ``L a·R a2``.
        m: residual rows.
        mimic_q, mimic_src: (nm,) q indices of each mimic joint and of its leader;
            ``mimic_mult``, ``mimic_off`` (nm,).
        v_to_q: (nv,) the q index of each velocity index.
        platform_joint: the platform frame's joint (0 without a platform), ``platform_rot``
            (3, 3) and ``platform_pos`` (3,) its placement there.
    """

    parent: np.ndarray
    prismatic: np.ndarray
    idx_q: np.ndarray
    idx_v: np.ndarray
    axis: np.ndarray
    r0: np.ndarray
    p0: np.ndarray
    r0k: np.ndarray
    r0k2: np.ndarray
    r0a: np.ndarray
    frame_joint: np.ndarray
    frame_rot: np.ndarray
    frame_pos: np.ndarray
    support: np.ndarray
    loop_start: np.ndarray
    loop_nsel: np.ndarray
    loop_sel: np.ndarray
    loop_log: np.ndarray
    loop_universal: np.ndarray
    loop_a: np.ndarray
    loop_a2: np.ndarray
    m: int
    mimic_q: np.ndarray
    mimic_src: np.ndarray
    mimic_mult: np.ndarray
    mimic_off: np.ndarray
    v_to_q: np.ndarray
    platform_joint: int
    platform_rot: np.ndarray
    platform_pos: np.ndarray


def continuation_tables(mech: Mechanism) -> ContinuationTables | None:
    """The :class:`ContinuationTables` of ``mech``, or None when the kernel cannot take it.

    It can when every tree joint is a one-freedom revolute or prismatic joint
    (:attr:`BatchedKinematics.supported <urdfscrew.mechanism.batched_kinematics.BatchedKinematics>`)
    and every loop joint's type is known.
    """
    model = mech.model
    kin = BatchedKinematics(model)
    if not kin.supported or model.nq != model.nv or any(
            lj.type not in EQUATIONS for lj in mech.loop_joints):
        return None
    t = kin.tables
    nj, nl = model.njoints, len(mech.loop_joints)
    frame_joint = np.zeros((nl, 2), np.int64)
    frame_rot = np.zeros((nl, 2, 3, 3))
    frame_pos = np.zeros((nl, 2, 3))
    support = np.zeros((nl, 2, nj), np.bool_)
    start = np.zeros(nl, np.int64)
    nsel = np.zeros(nl, np.int64)
    sel = np.zeros((nl, 6, 6))
    uses_log = np.zeros(nl, np.bool_)
    universal = np.zeros(nl, np.bool_)
    a1, a2 = np.zeros((nl, 3)), np.zeros((nl, 3))
    row = 0
    for k, lj in enumerate(mech.loop_joints):
        for side, fid in enumerate(mech.loop_frame_ids(k)):
            f = model.frames[fid]
            j = int(f.parentJoint)
            frame_joint[k, side] = j
            frame_rot[k, side] = np.asarray(f.placement.rotation)
            frame_pos[k, side] = np.asarray(f.placement.translation)
            while j > 0:
                support[k, side, j] = True
                j = int(model.parents[j])
        s = residual_selection(lj.type, lj.axis)
        start[k], nsel[k] = row, s.shape[0]
        sel[k, : s.shape[0]] = s
        uses_log[k] = lj.type in _LOG_TYPES
        if lj.type == "universal":
            universal[k] = True
            a1[k], a2[k] = triad(np.asarray(lj.axis))[0], np.asarray(lj.axis2, dtype=float)
        row += EQUATIONS[lj.type]
    mimic = []
    for name, (target, mult, off) in mech.mimic.items():
        jm, jt = (model.joints[model.getJointId(x)] for x in (name, target))
        mimic.append((jm.idx_q, jt.idx_q, float(mult), float(off)))
    v_to_q = np.zeros(model.nv, np.int64)
    for j in range(1, nj):
        v_to_q[model.joints[j].idx_v] = model.joints[j].idx_q
    pj, prot, ppos = 0, np.eye(3), np.zeros(3)
    if mech.platform is not None:
        f = model.frames[model.getBodyId(mech.platform)]
        pj = int(f.parentJoint)
        prot = np.ascontiguousarray(f.placement.rotation, dtype=float)  # C: one signature
        ppos = np.array(f.placement.translation, dtype=float)
    return ContinuationTables(
        *(np.ascontiguousarray(t[k]) for k in
          ("parent", "prismatic", "idx_q", "idx_v", "axis", "r0", "p0", "r0k", "r0k2", "r0a")),
        frame_joint, frame_rot, frame_pos, support, start, nsel, sel, uses_log, universal,
        a1, a2, int(row),
        np.array([x[0] for x in mimic], np.int64), np.array([x[1] for x in mimic], np.int64),
        np.array([x[2] for x in mimic], float), np.array([x[3] for x in mimic], float),
        v_to_q, pj, prot, ppos)


def xyzrpy(rot: np.ndarray, pos: np.ndarray) -> np.ndarray:
    """Shape (n, 6): ``x y z roll pitch yaw`` of placements rot (n, 3, 3), pos (n, 3).

    URDF roll-pitch-yaw, ``R = Rz(yaw) Ry(pitch) Rx(roll)``: ``pitch = atan2(−R20, √(R21² +
    R22²))``, ``yaw = atan2(R10, R00)``, ``roll = atan2(R21, R22)``; within 1e-3 of gimbal lock
    (where roll and yaw share one angle) Pinocchio's ``matrixToRpy`` decides.
    """
    c = np.sqrt(rot[:, 2, 1] ** 2 + rot[:, 2, 2] ** 2)
    out = np.column_stack([pos, np.arctan2(rot[:, 2, 1], rot[:, 2, 2]),
                           np.arctan2(-rot[:, 2, 0], c), np.arctan2(rot[:, 1, 0], rot[:, 0, 0])])
    for i in np.flatnonzero(~(c > 1e-3)):
        if np.isfinite(rot[i]).all():
            out[i, 3:] = pin.rpy.matrixToRpy(rot[i])
    return out


class Compiled(NamedTuple):
    """A run of samples assembled by :func:`follow_compiled`.

    Attributes:
        q: shape (n, nq), NaN rows where a sample was not assembled.
        errors: the message of each sample not assembled, by its index.
        platform_pose: shape (n, 6): the platform's ``x y z roll pitch yaw`` (NaN rows where
            not assembled), or None without a platform.
    """

    q: np.ndarray
    errors: dict[int, str]
    platform_pose: np.ndarray | None


def tables_of(mech: Mechanism) -> ContinuationTables | None:
    """:func:`continuation_tables`, built once per mechanism state (``memo.by_mechanism``)."""
    return by_mechanism(mech, "continuation_tables", (), lambda: continuation_tables(mech))


def compiled_for(cont, n: int, force: bool = False) -> bool:
    """Whether ``cont.follow`` of ``n`` samples runs the compiled loop (module docstring).

    Args:
        cont: the :class:`~urdfscrew.closure.continuation.Continuation`.
        n: the number of samples.
        force: whatever ``n`` and the backend, when the kind and the mechanism allow.
    """
    if cont.kind == "pose" or (cont.kind == "actuators" and cont.held_q is None):
        return False
    if not (force or rd.compiled_for(n)):
        return False
    return tables_of(cont.mech) is not None and available()


def follow_compiled(cont, values: np.ndarray, guess: np.ndarray, secant: bool,
                    poses: bool = True) -> Compiled:
    """The samples ``values`` (n, k) of ``cont`` (a Continuation), in order, from ``guess``.

    The compiled loop of the module docstring; a sample it cannot close goes to
    ``cont.fallback`` (the robust assembly), and the loop resumes after it. ``poses=False``:
    no platform poses (``platform_pose`` None), for callers that need only q.

    Raises:
        UsageError: a held value out of range (the first sample's check of
            :func:`~urdfscrew.closure.assembly.hold_actuators`).
    """
    values = np.ascontiguousarray(values, dtype=float).reshape(len(values), -1)
    return follow_runs_compiled(cont, values, np.array([0, len(values)], np.int64),
                                np.asarray(guess, dtype=float)[None], secant, poses)


def follow_runs_compiled(cont, values: np.ndarray, bounds: np.ndarray, guesses: np.ndarray,
                         secant: bool, poses: bool = True, first_error_ends: bool = False
                         ) -> Compiled:
    """Runs of samples of ``cont``, each as :func:`follow_compiled` assembles it alone.

    Run ``r`` is ``values[bounds[r]:bounds[r + 1]]`` (``values`` (n, k), ``bounds`` (runs + 1,)
    non-decreasing from 0 to n), from ``guesses[r]`` (``guesses`` (runs, nq)): one compiled
    call takes them all, each from a fresh state (no step operator, no secant before its
    second sample), so the result is that of a :func:`follow_compiled` per run. A sample the
    loop cannot close goes to ``cont.fallback``; ``first_error_ends``: a sample not assembled
    ends its run (the rest of it is left NaN, without errors).

    Returns:
        q (n, nq), the errors by sample index (of ``values``), the platform poses.

    Raises:
        UsageError: a held value out of range (the first sample's check of
            :func:`~urdfscrew.closure.assembly.hold_actuators`).
    """
    mech, fn = cont.mech, _get()
    head, tail = _arguments(cont)
    values = np.ascontiguousarray(values, dtype=float).reshape(len(values), -1)
    bounds = np.ascontiguousarray(bounds, dtype=np.int64)
    guesses = np.ascontiguousarray(guesses, dtype=float)
    n, nq = values.shape[0], mech.model.nq
    if cont.kind == "q" and n:  # each q checked as the reference checks it (check_q raises)
        bad = ~(np.isfinite(values).all(axis=1) & (np.abs(values).max(axis=1) <= MAX_COORDINATE)
                & (values.shape[1] == nq))
        if bad.any():
            mech.check_q(values[int(np.argmax(bad))])
    qs = np.full((n, nq), np.nan)
    # written by the kernel at each assembled sample (only those are read)
    err, iters = np.empty(n), np.empty(n, np.int64)
    rot, pos = np.empty((n, 3, 3)), np.empty((n, 3))
    if n:
        cont.validate(values[0])
    state_q, state_prev = np.empty(nq), np.empty(nq)  # set by the kernel at each run's start
    flags = np.zeros(2, np.int64)  # flags[1] = 0: a fresh step operator first
    op = np.zeros((cont.red.shape[1], head[0]))  # per call: threads may share a continuation
    platform = poses and mech.platform is not None
    errors: dict[int, str] = {}
    i = 0
    while i < n:
        i = int(fn(values, bounds, guesses, i, state_q, state_prev, flags, op, *head, secant,
                   *tail, qs, err, iters, rot, pos))
        if i >= n:
            break
        # the chord steps did not converge: the robust assembly from the same guess
        try:
            st = cont.fallback(values[i], state_q.copy(), compiled=True)
        except AssemblyError as exc:
            errors[i] = str(exc)
            flags[0] = 0
            if first_error_ends:  # on at the next run's first sample
                i = int(bounds[np.searchsorted(bounds, i, side="right")]) - 1
        else:
            qs[i] = st.q
            if platform:
                m = mech.platform_pose(st.q)
                rot[i], pos[i] = m[:3, :3], m[:3, 3]
            state_q[:] = st.q + (st.q - state_prev) if (secant and flags[0]) else st.q
            state_prev[:] = st.q
            flags[0] = 1
        flags[1] = 0
        i += 1
    out = None
    if platform:
        out = np.full((n, 6), np.nan)
        done = ~np.isnan(qs[:, 0]) if nq else np.ones(n, bool)
        out[done] = xyzrpy(rot[done], pos[done])
    return Compiled(qs, errors, out)


def _arguments(cont) -> tuple[tuple, tuple]:
    """The strand kernel's arguments that do not change from run to run of ``cont``.

    ``(m, kind_q)`` and ``(held_q, mimic tables, red, v_to_q, joint and loop tables, length,
    thresh, max_chord, platform frame)`` (the kernel takes ``secant`` between them), built at
    its first compiled run and kept in :attr:`Continuation.compiled_args`.
    """
    if cont.compiled_args is None:
        mech, t = cont.mech, tables_of(cont.mech)
        red = np.array(cont.red, dtype=float)  # writable: numba types read-only arrays apart
        held = cont.held_q if cont.held_q is not None else np.zeros(0, np.int64)
        head = (t.m, cont.kind == "q")
        cont.compiled_args = (
            head, (np.asarray(held, np.int64), t.mimic_q, t.mimic_src, t.mimic_mult,
                   t.mimic_off, red, t.v_to_q, *t[:21], float(mech.length),
                   float(cont.tol * mech.length), int(cont.max_chord), t.platform_joint,
                   t.platform_rot, t.platform_pos))
    head, tail = cont.compiled_args
    return head, tail


def available() -> bool:
    """True when the compiled continuation can run (numba importable and compiling)."""
    return _get() is not None


def kernels_cached() -> bool | None:
    """Whether numba will load the strand kernel from its on-disk cache (False: compile).

    Imports numba (not the kernel's compiled code). None when numba is missing or the cache
    cannot be read (:func:`numba_cached`).
    """
    try:
        from . import continuation_kernels_numba as kn
    except Exception:  # noqa: BLE001 - no numba: nothing will compile
        return None
    cached = [numba_cached(k) for k in (kn.strand, kn.close_damped)]
    return None if None in cached else all(cached)


def close_compiled(mech: Mechanism, q0: np.ndarray, red: np.ndarray, thresh: float,
                   max_iter: int, stall_steps: int, stall_decrease: float
                   ) -> tuple[np.ndarray, float, int] | None:
    """:func:`~urdfscrew.closure.closing.close_loops`'s iteration compiled, from ``q0`` (nq,).

    Args: those of ``close_loops`` (``red`` (nv, n) the rate reduction, ``thresh`` in length
    units), and its stall rule (:data:`~urdfscrew.closure.closing.STALL_STEPS`,
    :data:`~urdfscrew.closure.closing.STALL_DECREASE`).

    Returns:
        (q, the largest ``|r|`` there, iterations), or None when the kernel cannot take the
        mechanism (:func:`continuation_tables`) or numba is not available: the caller iterates.
    """
    t = tables_of(mech)
    fn = _close_kernel()
    if t is None or fn is None:
        return None
    q = np.array(q0, dtype=float)
    err, it = fn(q, t.m, t.mimic_q, t.mimic_src, t.mimic_mult, t.mimic_off,
                 np.ascontiguousarray(red, dtype=float), t.v_to_q, *t[:21], float(mech.length),
                 float(thresh), int(max_iter), int(stall_steps), float(stall_decrease))
    return q, float(err), int(it)


def _close_kernel():
    """The compiled close_damped, once :func:`_get` has compiled (or loaded) the kernels."""
    if _get() is None:
        return None
    from . import continuation_kernels_numba as kn

    return kn.close_damped


def numba_cached(dispatcher) -> bool | None:
    """True when numba's cache index of ``dispatcher`` (``cache=True``) holds a compiled version.

    The index is keyed by the source file's stamp (time and size): after an edit or an
    upgrade, or on first use, it is empty and the first call compiles. None when the cache
    cannot be read (another numba version's layout).
    """
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:  # noqa: BLE001 - numba's internals moved: cannot tell
        return None


def _get():
    if not _kernel["tried"]:
        _kernel["tried"] = True
        try:
            from . import continuation_kernels_numba as kn

            _warm(kn.strand)
            _warm_close(kn.close_damped)
            _kernel["fn"] = kn.strand
        except Exception:  # noqa: BLE001 - any failure of numba means: the reference
            _kernel["fn"] = None
    return _kernel["fn"]


def _warm(fn) -> None:
    """Compile (or load the cache of) ``fn`` now, on a one-joint chain with one loop joint."""
    i64 = np.int64
    eye = np.eye(3)
    fn(np.zeros((1, 1)), np.array([0, 1], i64), np.zeros((1, 1)), 0, np.zeros(1), np.zeros(1),
       np.zeros(2, i64), np.zeros((1, 3)), 3, False, False, np.zeros(0, i64),
       np.zeros(0, i64), np.zeros(0, i64), np.zeros(0),
       np.zeros(0), np.eye(1), np.zeros(1, i64), np.array([0, 0], i64),
       np.array([False, True]), np.array([0, 0], i64), np.array([0, 0], i64), eye[:2].copy(),
       np.stack([eye, eye]), np.zeros((2, 3)), np.zeros((2, 3, 3)), np.zeros((2, 3, 3)),
       eye[:2].copy(), np.array([[0, 1]], i64), np.stack([eye, eye])[None],
       np.zeros((1, 2, 3)), np.array([[[False, False], [False, True]]]),
       np.zeros(1, i64), np.array([3], i64), np.eye(6)[None], np.array([True]),
       np.array([False]), np.zeros((1, 3)), np.zeros((1, 3)), 1.0, 1e-10, 6, 0, eye,
       np.zeros(3), np.zeros((1, 1)), np.zeros(1), np.zeros(1, i64), np.zeros((1, 3, 3)),
       np.zeros((1, 3)))


def _warm_close(fn) -> None:
    """Compile (or load the cache of) ``fn``, close_damped, on the chain of :func:`_warm`."""
    i64 = np.int64
    eye = np.eye(3)
    fn(np.zeros(1), 3, np.zeros(0, i64), np.zeros(0, i64), np.zeros(0), np.zeros(0), np.eye(1),
       np.zeros(1, i64), np.array([0, 0], i64), np.array([False, True]), np.array([0, 0], i64),
       np.array([0, 0], i64), eye[:2].copy(), np.stack([eye, eye]), np.zeros((2, 3)),
       np.zeros((2, 3, 3)), np.zeros((2, 3, 3)), eye[:2].copy(), np.array([[0, 1]], i64),
       np.stack([eye, eye])[None], np.zeros((1, 2, 3)),
       np.array([[[False, False], [False, True]]]), np.zeros(1, i64), np.array([3], i64),
       np.eye(6)[None], np.array([True]), np.array([False]), np.zeros((1, 3)),
       np.zeros((1, 3)), 1.0, 1e-10, 5, 3, 1e-3)
