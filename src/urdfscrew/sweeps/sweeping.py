"""Sweeps: singularities along a path of poses, actuator values or configurations.

Each sample of a :class:`~urdfscrew.sweeps.paths.Path` is assembled warm-started from the previous
one, so the sweep follows one assembly mode. A sample that fails to assemble is recorded in
``failed`` with its message, its series entries are NaN, and the sweep goes on from the last
good sample.

Per sample: platform DOF, platform constraint order, the singularity indices and flags of
:mod:`urdfscrew.analysis.singularities` (the generic constraint order is found once, near the first
sample, unless given). Events are located and refined by :mod:`urdfscrew.sweeps.events`.

Samples are processed in chunks (:data:`CHUNK`), each seeded by a continuation pass over every
:data:`STRIDE`-th sample, assembled sample by sample and analysed in one batch
(:mod:`urdfscrew.batch.plan`); chunks may run in worker processes, which get the job through the
pool's initializer. The arithmetic does not depend on the number of workers.
"""

from __future__ import annotations

import math
import signal
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..analysis.mechanism_analysis import generic_orders_here
from ..analysis.performance import PerformanceSeries
from ..analysis.redundancy import over_determined
from ..analysis.singularities import GenericOrders
from ..batch.plan import BatchPlan
from ..closure.continuation import Continuation
from ..errors import AssemblyError, UsageError
from ..mechanism.joint_limits import limit_masks
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws.systems import DEFAULT_TOL
from ..screws.wording import counted
from .events import AssembledStates, SweepEvent, find_events
from .failures import FailedRun, failed_runs
from .paths import Path, assemble_at
from .series_files import (  # noqa: F401 - the series' names and types, shared with callers
    COUNT_SERIES,
    FLAG_SERIES,
    POSE_SERIES,
    SERIES,
    SeriesCsv,
    actuator_columns,
    commanded,
    csv_cells,
    series_kind,
    typed_series,
)

#: Samples per chunk, and the stride of the continuation pass that seeds the chunks.
CHUNK = 256
STRIDE = 16
#: Chunks analysed in one batch (each still assembled from its own anchor): the batched
#: analysis's fixed cost per call (about 2 ms on the 3-RPS) is shared by more samples. The
#: same for any number of workers: a batch's size picks its backend (compiled from 16).
GROUP = 4


@dataclass(frozen=True)
class SweepResult:
    """A sweep's series and events.

    Attributes:
        model: model name.
        actuators: actuated joints.
        t: shape (N,).
        series: "dof", "constraint_order", the index names, and flag names, each shape (N,),
            in its type (:func:`typed_series`): counts ``int64`` and flags ``bool`` masked
            arrays (masked where a sample failed), indices floats (NaN there).
        events: the located singularities.
        failed: ``(t, message)`` of samples that did not assemble.
        q: shape (N, nq), the assembled configurations (NaN rows where failed).
        generic_constraint_order: used for constraint singularities (None when no sample
            assembled and none was given).
        tol: the rank tolerance used.
        failed_runs: the failed samples as runs of consecutive samples, each with its likely
            cause.
        notes: warnings in words (a degenerate starting branch, a refinement that left the
            samples' branch).
        platform_pose: shape (N, 6): the platform pose of each sample, ``x y z roll pitch
            yaw`` (the pose convention; NaN rows where failed), or None.
        pose_deviation: shape (N,): for a pose path, each sample's pose deviation
            (:attr:`~urdfscrew.mechanism.configuration.Configuration.pose_deviation`; NaN where
            failed), else None.
        pose_given: for a pose path, the coordinates it gives (all six, or those of a named
            pose path); else empty.
        length: the mechanism's characteristic length (0 when not recorded).
        actuator_values: shape (N, len(actuators)): each actuator's value at each sample (rad
            or length units; NaN rows where failed), or None.
        path_kind: the path's kind ("pose", "actuators" or "q"; empty when not recorded).
        path_columns: the names of the path's value columns.
        path_values: shape (N, m): the path's values (given, failed samples included), or None.
        q_names: the name of each entry of q (``pinocchio_adapter.q_names``).
        pose_held: for a named pose path, the free coordinates it does not name, held at
            their value in the starting configuration at every sample (name to value: length
            units, radians); else empty. The coordinates neither given nor held followed the
            motion (:attr:`pose_followed`).
    """

    model: str
    actuators: tuple[str, ...]
    t: np.ndarray
    series: dict[str, np.ndarray]
    events: tuple[SweepEvent, ...]
    failed: tuple[tuple[float, str], ...]
    q: np.ndarray
    generic_constraint_order: int | None
    tol: float = 0.0
    failed_runs: tuple[FailedRun, ...] = ()
    notes: tuple[str, ...] = ()
    platform_pose: np.ndarray | None = None
    pose_deviation: np.ndarray | None = None
    pose_given: tuple[str, ...] = ()
    length: float = 0.0
    actuator_values: np.ndarray | None = None
    path_kind: str = ""
    path_columns: tuple[str, ...] = ()
    path_values: np.ndarray | None = None
    q_names: tuple[str, ...] = ()
    pose_held: dict[str, float] = field(default_factory=dict)

    def __repr__(self) -> str:
        """A short summary (the arrays are not printed)."""
        kinds = ", ".join(e.kind for e in self.events[:6]) + (", ..." if len(self.events) > 6
                                                              else "")
        return (f"SweepResult(model={self.model!r}, samples={self.t.size},"
                f" failed={len(self.failed)}, events={len(self.events)}"
                + (f" ({kinds})" if kinds else "") + f", actuators={self.actuators!r},"
                f" coordinate={self.coordinate[0]!r})")

    @property
    def coordinate(self) -> tuple[str, np.ndarray]:
        """The path's own coordinate: ``(name, values shape (N,))``.

        The one column of the path that changes (the crank angle of a one-actuator path, the
        ``z`` of a path in z only), given at every sample, failed ones included; ``("t", t)``
        when several columns change (or none is recorded).
        """
        v = self.path_values
        if v is not None and v.ndim == 2 and len(self.path_columns) == v.shape[1]:
            moving = [j for j in range(v.shape[1]) if np.ptp(v[:, j]) > 0]
            if len(moving) == 1:
                return self.path_columns[moving[0]], v[:, moving[0]]
        return "t", self.t

    def coordinate_at(self, t: object) -> np.ndarray:
        """The path's own coordinate (:attr:`coordinate`) at parameter values ``t``.

        Linear between samples, as the path itself; shape of ``t``.
        """
        return np.interp(np.asarray(t, dtype=float), self.t, self.coordinate[1])

    def failed_intervals(self) -> tuple[tuple[float, float], ...]:
        """Each run of failed samples as ``(t_lo, t_hi)``, the stretch the series miss.

        From the last assembled sample before the run to the first after it (or the path's
        first or last sample).
        """
        ok = ~np.isnan(self.q[:, 0]) if self.q.ndim == 2 and self.q.shape[1] else None
        if ok is None or ok.all():
            return ()
        out = []
        i, n = 0, ok.size
        while i < n:
            if ok[i]:
                i += 1
                continue
            j = i
            while j + 1 < n and not ok[j + 1]:
                j += 1
            out.append((float(self.t[max(i - 1, 0)]), float(self.t[min(j + 1, n - 1)])))
            i = j + 1
        return tuple(out)

    @property
    def pose_followed(self) -> tuple[str, ...]:
        """For a named pose path, the pose coordinates that followed the motion."""
        if not self.pose_given:
            return ()
        return tuple(c for c in POSE_SERIES[:6]
                     if c not in self.pose_given and c not in self.pose_held)

    @property
    def complete(self) -> bool:
        """True when every sample was assembled (``urdfscrew sweep`` exits 0 only then)."""
        return not self.failed

    def to_dict(self) -> dict:
        """JSON of ``urdfscrew sweep --json``."""
        def clean(a):
            return [None if (isinstance(x, float) and math.isnan(x)) else x for x in a.tolist()]

        name, values = self.coordinate
        acts = (None if self.actuator_values is None else
                {a: clean(self.actuator_values[:, k]) for k, a in enumerate(self.actuators)})
        return {"model": self.model, "actuators": list(self.actuators),
                "samples": int(self.t.size), "t": self.t.tolist(),
                "coordinate": {"name": name, "values": values.tolist()},
                "actuator_values": acts,
                "series": {k: clean(v) for k, v in self.series.items()},
                "events": [{**e.to_dict(), "coordinate": float(self.coordinate_at(e.t))}
                           for e in self.events],
                "failed": [{"t": t, "message": m} for t, m in self.failed],
                "failed_runs": [r.to_dict() for r in self.failed_runs],
                "complete": self.complete, "notes": list(self.notes),
                "generic_constraint_order": self.generic_constraint_order,
                "tolerance": {"rank": self.tol},
                "platform_pose": (None if self.platform_pose is None else
                                  [None if np.isnan(p[0]) else p.tolist()
                                   for p in self.platform_pose]),
                "pose_deviation": (None if self.pose_deviation is None
                                   else clean(self.pose_deviation)),
                "pose": ({"given": list(self.pose_given), "held": dict(self.pose_held),
                          "followed": list(self.pose_followed)} if self.pose_given else None),
                "q_names": list(self.q_names),
                "q": [None if np.isnan(r).any() else r.tolist() for r in self.q]}

    def write_csv(self, path: str) -> None:
        """Write the series to CSV (the columns of :class:`SeriesCsv`, as ``sweep --csv``)."""
        ok = ~np.isnan(self.q).any(axis=1)
        poses, acts = np.asarray(self.platform_pose), np.asarray(self.actuator_values)
        poses, acts = commanded(self.path_kind, self.path_columns, self.path_values,
                                self.actuators, ok, poses, acts)
        with SeriesCsv(path, self.actuators, tuple(self.series)) as out:
            out.write(self.t, self.series, poses, self.pose_deviation, acts, ok)


def _anchors(mech: Mechanism, path: Path, n_chunks: int, chunk: int, stride: int,
             guess: np.ndarray) -> tuple[list[np.ndarray], Configuration | None, Path]:
    """Sequential continuation over every ``stride``-th sample.

    The first sample that assembles is closed by the robust assembly from ``guess`` (it picks
    the assembly mode, and for a named pose path the values of the free coordinates not named,
    held from then on: :meth:`~urdfscrew.sweeps.paths.Path.holding`); the others by the chord
    continuation from the previous one (which falls back to the robust assembly when its steps
    do not converge).

    Returns:
        (the guess at each chunk start, the first of those samples that assembled or None,
        the path with the held coordinates).
    """
    anchors = []
    last = guess
    first = None
    idx = np.arange(0, path.t.size, stride)
    j = 0
    while first is None and j < idx.size:
        i = int(idx[j])
        j += 1
        if i % chunk == 0:
            anchors.append(last.copy())
        try:
            # the first sample from the guess: by continuation when Newton does not get there
            first = assemble_at(mech, path, float(path.t[i]), last, continuation=True)
        except AssemblyError:
            continue
        last = first.q
        if path.named and first.pose_held:  # the same held values at every sample
            path = path.holding(first.pose_held)
        if i % chunk == 0:
            anchors[-1] = last.copy()
    rest = idx[j:]
    # the others one after another from the previous one (compiled when it can)
    run = continuation_of(mech, path).follow(path.values[rest], last, secant=False) \
        if rest.size else None
    for s, i in enumerate(rest):
        if i % chunk == 0:
            anchors.append(last.copy())
        if s not in run.errors:
            last = run.q[s]
            if i % chunk == 0:
                anchors[-1] = last.copy()
    while len(anchors) < n_chunks:  # pragma: no cover - stride divides chunk
        anchors.append(last.copy())
    return anchors, first, path


@dataclass(frozen=True)
class _ChunkJob:
    """What every chunk of one sweep needs: run chunk ``k`` with :meth:`run`."""

    mech: Mechanism
    path: Path
    plan: BatchPlan
    anchors: list[np.ndarray]
    chunk: int
    tol: float
    generic: GenericOrders
    actuators: tuple[str, ...] = ()
    performance: PerformanceSeries | None = None  # transmission / effort series (opt-in)
    group: int = GROUP  # chunks per unit of work, analysed in one batch

    def units(self) -> int:
        """How many units of work (groups of chunks) the path makes."""
        return (self.path.t.size + self.chunk * self.group - 1) // (self.chunk * self.group)

    def run(self, k: int) -> tuple[int, np.ndarray, dict[str, np.ndarray],
                                   list[tuple[float, str]], np.ndarray, np.ndarray,
                                   np.ndarray]:
        """Assemble the chunks of unit ``k`` (``group`` chunks), and analyse them in one batch.

        Returns:
            ``(first chunk's index, q (n, nq), series, failed, platform poses (n, 6), pose
            deviations (n,), actuator values (n, actuators))``, n the unit's samples.
        """
        mech, path, plan = self.mech, self.path, self.plan
        lo = k * self.chunk * self.group
        hi = min(path.t.size, lo + self.chunk * self.group)
        parts, failed = [], []
        for a in range(lo, hi, self.chunk):  # each chunk from its anchor, as in any grouping
            b = min(hi, a + self.chunk)
            # The samples in order, each from a secant prediction of the last two (uniform
            # steps: second-order accurate, so one Newton step usually closes the loops).
            run = continuation_of(mech, path).follow(path.values[a:b],
                                                     self.anchors[a // self.chunk])
            failed += [(float(path.t[a + i]), m) for i, m in sorted(run.errors.items())]
            parts.append((run.q, run.pose_deviation, run.ok, run.platform_pose if
                          run.platform_pose is not None else np.full((b - a, 6), np.nan)))
        qs, devs, ok, poses = (np.concatenate([p[c] for p in parts]) for c in range(4))
        acts = np.full((hi - lo, len(self.actuators)), np.nan)
        for c, a in enumerate(self.actuators):  # a joint of one coordinate: a column of q
            jm = mech.model.joints[mech.model.getJointId(a)]
            acts[ok, c] = qs[ok, jm.idx_q] if jm.nq == 1 else [
                mech.joint_value(q, a) for q in qs[ok]]
        extra = () if self.performance is None else self.performance.names
        series = {name: np.full(hi - lo, np.nan) for name in (*SERIES, *extra)}
        if ok.any():
            g = self.generic
            b = plan.analyse(qs[ok], self.tol, g.generic_constraint_order,
                             g.generic_limb_orders)
            for name in SERIES:
                series[name][ok] = np.asarray(getattr(b, name), dtype=float)
            if self.performance is not None:
                for name, v in self.performance.compute(mech, qs[ok], self.tol, plan).items():
                    series[name][ok] = v
        return k * self.group, qs, series, failed, poses, devs, acts


def continuation_of(mech: Mechanism, path: Path) -> Continuation:
    """The continuation of a path's kind (its held joints, or the coordinates it names)."""
    columns = path.columns if path.kind == "actuators" or path.named else ()
    return Continuation(mech, path.kind, columns)


_WORKER_JOB: _ChunkJob | None = None  # set in each worker process by the pool's initializer


def _init_worker(job: _ChunkJob) -> None:
    # Ctrl-C reaches every process of the terminal's group: a worker ignores it (no traceback
    # of its own) and the parent, interrupted, terminates the pool (_map_chunks).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    global _WORKER_JOB
    _WORKER_JOB = job


def _run_in_worker(k: int):
    assert _WORKER_JOB is not None, "the pool initializer sets the job"
    return _WORKER_JOB.run(k)


def sweep(mech: Mechanism, path: Path, actuators: Sequence[str] | None = None,
          tol: float | None = None, generic_constraint_order: int | None = None,
          refine: bool = True, event_threshold: float = 0.05, zero_tol: float = 1e-6,
          t_tol: float = 1e-10, progress: Callable[[int, int], None] | None = None,
          workers: int = 1, chunk: int = CHUNK, csv_path: str | None = None,
          start: Configuration | np.ndarray | None = None,
          performance: PerformanceSeries | None = None) -> SweepResult:
    """Sweep ``mech`` along ``path`` (module docstring).

    Samples are processed in chunks of ``chunk``: a continuation pass over every 16th sample
    seeds each chunk, then every chunk is assembled sample by sample (warm-started) and analysed
    in one batch (:mod:`urdfscrew.batch.plan`). The arithmetic does not depend on ``workers``
    (processes sharing the chunks), so results are identical for any number of workers.

    Args:
        mech: the mechanism.
        path: the samples; an actuator path without columns drives ``actuators`` in order
            (:meth:`~urdfscrew.sweeps.paths.Path.for_actuators`).
        actuators: actuated joints (default: the model's).
        tol: rank tolerance.
        generic_constraint_order: platform constraint order away from constraint singularities
            (default: found near the first sample).
        refine: refine events by golden-section search.
        event_threshold, zero_tol, t_tol: event detection (module docstring).
        progress: called with (samples done, total).
        workers: processes (1: in this process).
        chunk: samples per chunk (a multiple of 16).
        csv_path: stream the series to this CSV file as chunks finish.
        start: the initial guess of the first sample, shape (nq,) (default: the drawn
            configuration, mounted first when the file draws it open); it picks the assembly
            mode the sweep follows.
        performance: also the transmission series (and with its load the largest effort) of
            :mod:`urdfscrew.analysis.performance` at every assembled sample (slower: the
            single-configuration path per sample); its actuators must be the sweep's.
    """
    acts = mech.resolve_actuators(actuators)
    path = path.for_actuators(acts)  # an actuator path without columns: these actuators
    if path.kind == "actuators":
        for c in path.columns:
            if c not in mech.free_joints:
                raise UsageError(f"path column '{c}' is not a joint; joints: "
                                 + ", ".join(mech.free_joints))
        if set(path.columns) != set(acts):
            # Holding other joints than the actuators (or only some of them) would analyse
            # joints left free as actuated, or actuators whose values the path does not give.
            raise UsageError(
                f"the actuator path drives {', '.join(path.columns)} but the actuators are"
                f" {', '.join(acts) or '(none)'}; give one column per actuator, or name the"
                " driven joints as the actuators (--actuators / actuators=)")
    if int(workers) < 1:
        raise UsageError(f"workers must be at least 1, got {workers}")
    chunk = int(chunk)
    if chunk < STRIDE or chunk % STRIDE:
        raise UsageError(f"chunk must be a positive multiple of {STRIDE}, got {chunk}")
    tol = DEFAULT_TOL if tol is None else float(tol)
    plan = BatchPlan(mech, acts)
    n = path.t.size
    n_chunks = (n + chunk - 1) // chunk
    if start is None:  # a file drawn open starts from its mounting
        from ..closure.mounting import mount, settle_drawn

        if mech.needs_mounting:
            mount(mech)
        else:  # a file that closes only to its precision (closure.mounting)
            settle_drawn(mech)
    tol = max(tol, mech.rank_floor)  # decisions above a file's rounding (closure.mounting)
    guess = mech.reference_q() if start is None else mech.check_q(start).copy()
    given = path  # the path as given (a named pose path without its held coordinates)
    anchors, first, path = _anchors(mech, path, n_chunks, chunk, STRIDE, guess)
    generic = GenericOrders(generic_constraint_order)
    if generic_constraint_order is None and first is not None:
        # Near the first sample that assembles (the generic limb orders too: a limb losing
        # motion is an inverse singularity with or without actuators), as analyse decides them
        # (batched; no probe where the orders there are at their bounds). The generic motion
        # is found again by an event that needs it (a constraint singularity).
        generic = generic_orders_here(mech, first, tol)[0]
    if performance is not None:
        from dataclasses import replace

        performance = replace(performance, actuators=tuple(acts),
                              generic_constraint_order=generic.generic_constraint_order)
    job = _ChunkJob(mech, path, plan, anchors, chunk, tol, generic, tuple(acts), performance)
    names = (*SERIES, *(() if performance is None else performance.names))
    qs = np.full((n, mech.model.nq), np.nan)
    poses = np.full((n, 6), np.nan)
    devs = np.full(n, np.nan)
    act_values = np.full((n, len(acts)), np.nan)
    series = {name: np.full(n, np.nan) for name in names}
    failed: list[tuple[float, str]] = []
    writer = SeriesCsv(csv_path, acts, names) if csv_path else None
    results = None
    try:
        results = _map_chunks(job, job.units(), int(workers))
        done = 0
        for k, cq, cs, cf, cp, cd, ca in results:
            lo = k * chunk
            qs[lo: lo + cq.shape[0]] = cq
            poses[lo: lo + cq.shape[0]] = cp
            devs[lo: lo + cq.shape[0]] = cd
            act_values[lo: lo + cq.shape[0]] = ca
            for name in names:
                series[name][lo: lo + cq.shape[0]] = cs[name]
            failed += cf
            done += cq.shape[0]
            if writer:
                rows = slice(lo, lo + cq.shape[0])
                ok = ~np.isnan(cq).any(axis=1)
                cp, ca = commanded(path.kind, path.columns, path.values[rows], acts, ok, cp, ca)
                writer.write(path.t[rows], cs, cp, cd if path.kind == "pose" else None, ca, ok)
            if progress:
                progress(done, n)
    except BaseException:  # an interruption or an error: the rows written stay whole
        if results is not None:
            results.close()  # worker processes stopped now, not when garbage-collected
        if writer:
            writer.close(quiet=True)
        raise
    if writer:
        writer.close()
    states = AssembledStates(qs)  # a sample's Configuration made when read
    events, notes = find_events(mech, path, acts, tol, generic, series, states, refine,
                                event_threshold, zero_tol, t_tol)
    if first is not None and generic.generic_constraint_order is not None and int(
            generic.generic_constraint_order) >= 6:
        notes.insert(0, "the platform cannot move at the first assembled sample, nor at"
                     " configurations near it: the path may follow a degenerate assembly branch"
                     " (start it from another configuration with start=/--q)")
    over = over_determined(mech, first, acts, tol) if first is not None and acts else 0
    if path.kind == "actuators" and over:
        notes.append(f"the {len(acts)} actuators over-determine the freedoms they control ("
                     f"{counted(over, 'relation')} among their values): a path linear in their"
                     " values keeps to the relations only where they are linear, and samples off"
                     " them by more than 1e-6 are refused; sweep a --trajectory of consistent"
                     " values, a pose path, or fewer actuators")
    beyond = limit_masks(mech, qs)
    if beyond:  # not imposed: said, with where
        notes.append("joints beyond their file's limits (limits are not imposed: the sweep"
                     " follows the kinematics): " + "; ".join(
                         f"{name} at {counted(int(m.sum()), 'sample')} (t = {path.t[m].min():.6g}"
                         f" to {path.t[m].max():.6g})" for name, m in beyond.items()))
    gco = generic.generic_constraint_order
    from ..mechanism.pinocchio_adapter import q_names

    typed = {name: typed_series(name, v) for name, v in series.items()}
    return SweepResult(mech.name, acts, path.t.copy(), typed, tuple(events), tuple(failed), qs,
                       None if gco is None else int(gco), tol,
                       failed_runs(path, failed, events), tuple(notes), poses,
                       devs if path.kind == "pose" else None,
                       path.given if path.kind == "pose" else (), float(mech.length),
                       act_values, given.kind, tuple(given.columns), given.values.copy(),
                       tuple(q_names(mech.model)),
                       {c: float(path.values[0, path.columns.index(c)]) for c in path.held})


def _map_chunks(job: _ChunkJob, n_chunks: int, workers: int) -> Iterator[tuple]:
    if workers == 1 or n_chunks == 1:
        return (job.run(k) for k in range(n_chunks))
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    pool = ctx.Pool(min(workers, n_chunks), initializer=_init_worker, initargs=(job,))

    def gen():
        finished = False
        try:
            yield from pool.imap(_run_in_worker, range(n_chunks))
            finished = True
        finally:  # interrupted, failed or abandoned: the workers are stopped at once
            if finished:
                pool.close()
            else:
                pool.terminate()
            pool.join()

    return gen()
