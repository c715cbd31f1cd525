"""Sweeps: singularities along a path of poses, actuator values or configurations.

A :class:`Path` holds samples ``t`` with, per sample, a platform pose ``(x, y, z, roll, pitch,
yaw)``, actuator values, or a full Pinocchio ``q``; between samples values are interpolated
linearly. Each sample is assembled warm-started from the previous one, so the sweep follows one
assembly mode. A sample that fails to assemble is recorded in ``failed`` with its message, its
series entries are NaN, and the sweep goes on from the last good sample.

Per sample: platform DOF, platform constraint order, the singularity indices and flags of
:mod:`urdfscrew.singularities` (the generic constraint order is found once, near the first
sample, unless given). **Events**: where a flag switches on, or an index has a local minimum
below ``event_threshold``, the parameter is refined by golden-section search on the index over
the bracketing samples (re-assembling at every trial, warm-started), to ``t_tol``; an event is
reported when the flag is on there (DKS, CS) or, for an IKS, the refined index is below
``zero_tol``, with ``t*``, the configuration, the kind and the motions in words.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .analysis import analyse, resolve_actuators
from .continuation import Continuation
from .errors import AssemblyError, UsageError
from .mechanism import Configuration, Mechanism
from .singularities import generic_platform
from .wording import screw_to_dict

KINDS = {"inverse": "IKS", "direct": "DKS", "constraint": "CS"}
#: Largest number of intervals of a linear path.
MAX_STEPS = 10_000_000
POSE_COLUMNS = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class Path:
    """Samples of a path.

    Attributes:
        kind: "pose", "actuators" or "q".
        t: shape (N,), increasing parameter values.
        values: shape (N, m): poses (m = 6), actuator values, or q.
        columns: names of the value columns (pose names, actuator joints, or "q0".. ).
    """

    kind: str
    t: np.ndarray
    values: np.ndarray
    columns: tuple[str, ...]

    def __post_init__(self) -> None:
        if self.kind not in ("pose", "actuators", "q"):
            raise UsageError(f"path kind must be pose, actuators or q, got {self.kind!r}")
        t = np.asarray(self.t, dtype=float)
        v = np.asarray(self.values, dtype=float).reshape(t.size, -1)
        if t.size < 2:
            raise UsageError("a path needs at least 2 samples")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            raise UsageError("path values must be finite (no NaN or inf)")
        if np.any(np.diff(t) <= 0):
            raise UsageError("path parameter t must be strictly increasing")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "values", v)

    def at(self, t: float) -> np.ndarray:
        """Values at parameter ``t`` (linear interpolation; clamped to the ends)."""
        ts = self.t
        i = int(np.searchsorted(ts, t, side="right")) - 1
        if i < 0:
            return self.values[0].copy()
        if i >= ts.size - 1:
            return self.values[-1].copy()
        if t == ts[i]:
            return self.values[i].copy()
        w = (t - ts[i]) / (ts[i + 1] - ts[i])
        return (1.0 - w) * self.values[i] + w * self.values[i + 1]


def linear_path(kind: str, start: Sequence[float], end: Sequence[float], steps: int = 50,
                columns: Sequence[str] | None = None) -> Path:
    """``steps + 1`` samples from ``start`` to ``end``, ``t`` from 0 to 1."""
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    if a.shape != b.shape:
        raise UsageError(f"start has {a.size} values and end {b.size}; they must match")
    if int(steps) < 1:
        raise UsageError(f"steps must be at least 1, got {steps}")
    if int(steps) > MAX_STEPS:
        raise UsageError(f"steps must be at most {MAX_STEPS:,}, got {steps}; sweep longer paths"
                         " as several paths or a --trajectory file")
    t = np.linspace(0.0, 1.0, int(steps) + 1)
    cols = tuple(columns) if columns is not None else (
        POSE_COLUMNS if kind == "pose" else tuple(f"v{i}" for i in range(a.size)))
    return Path(kind, t, a[None, :] + t[:, None] * (b - a)[None, :], cols)


def read_trajectory(path: str, mech: Mechanism, actuators: Sequence[str]) -> Path:
    """A CSV with a header: ``t`` plus pose columns, actuator columns, or q columns.

    Pose columns are ``x,y,z,roll,pitch,yaw``; actuator columns are named by joint; q columns
    are ``q0, q1, ...`` (all of them).

    Raises:
        UsageError: unreadable file, missing ``t``, unknown or mixed columns, bad numbers.
    """
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise UsageError(f"{path}: cannot read the trajectory: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise UsageError(f"{path}: not a text CSV file") from None
    if len(rows) < 3:
        raise UsageError(f"{path}: a trajectory needs a header and at least 2 rows")
    header = [h.strip() for h in rows[0]]
    if "t" not in header:
        raise UsageError(f"{path}: the header needs a 't' column, got {', '.join(header)}")
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise UsageError(f"{path}: column '{dup[0]}' appears more than once in the header")
    cols = [h for h in header if h != "t"]
    if set(cols) == set(POSE_COLUMNS):
        kind, order = "pose", list(POSE_COLUMNS)
    elif cols and set(cols) <= set(mech.free_joints):
        kind, order = "actuators", cols
    elif cols == [f"q{i}" for i in range(mech.model.nq)]:
        kind, order = "q", cols
    else:
        nq = mech.model.nq
        raise UsageError(f"{path}: columns {', '.join(cols)} are neither"
                         f" {','.join(POSE_COLUMNS)}, joint names, nor q0..q{nq - 1}"
                         f" (all {nq} of them)")
    idx = [header.index(c) for c in ["t", *order]]
    data = []
    for k, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        try:
            data.append([float(row[i]) for i in idx])
        except (ValueError, IndexError):
            raise UsageError(f"{path}: line {k}: expected {len(idx)} numbers") from None
    arr = np.array(data).reshape(-1, len(idx))
    try:
        return Path(kind, arr[:, 0], arr[:, 1:], tuple(order))
    except UsageError as exc:
        raise UsageError(f"{path}: {exc}") from None


@dataclass(frozen=True)
class SweepEvent:
    """A located singularity.

    Attributes:
        kind: "IKS", "DKS" or "CS".
        t: the refined parameter value.
        q: the configuration there.
        index: the index value there.
        motions: the uncontrolled / gained motions (twists).
        text: the classification in words.
    """

    kind: str
    t: float
    q: np.ndarray
    index: float
    motions: tuple
    text: str
    length: float = 1.0

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"kind": self.kind, "t": self.t, "configuration": {"q": self.q.tolist()},
                "index": self.index,
                "motions": [screw_to_dict(m, "twist", self.length) for m in self.motions],
                "text": self.text}


@dataclass(frozen=True)
class SweepResult:
    """A sweep's series and events.

    Attributes:
        model: model name.
        actuators: actuated joints.
        t: shape (N,).
        series: "dof", "constraint_order", the index names, and flag names, each shape (N,).
        events: the located singularities.
        failed: ``(t, message)`` of samples that did not assemble.
        q: shape (N, nq), the assembled configurations (NaN rows where failed).
        generic_constraint_order: used for constraint singularities.
    """

    model: str
    actuators: tuple[str, ...]
    t: np.ndarray
    series: dict[str, np.ndarray]
    events: tuple[SweepEvent, ...]
    failed: tuple[tuple[float, str], ...]
    q: np.ndarray
    generic_constraint_order: int
    tol: float = 0.0
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON of ``urdfscrew sweep --json``."""
        def clean(a):
            return [None if (isinstance(x, float) and math.isnan(x)) else x for x in a.tolist()]

        return {"model": self.model, "actuators": list(self.actuators),
                "samples": int(self.t.size), "t": self.t.tolist(),
                "series": {k: clean(v) for k, v in self.series.items()},
                "events": [e.to_dict() for e in self.events],
                "failed": [{"t": t, "message": m} for t, m in self.failed],
                "generic_constraint_order": self.generic_constraint_order,
                "tolerance": {"rank": self.tol}}

    def write_csv(self, path: str) -> None:
        """Write the series to CSV (``t`` then every series)."""
        names = list(self.series)
        try:
            with open(path, "w", newline="", encoding="utf-8") as fh:
                w = csv.writer(fh)
                w.writerow(["t", *names])
                for i, t in enumerate(self.t):
                    w.writerow([repr(float(t))] + [repr(float(self.series[n][i])) for n in names])
        except OSError as exc:
            raise UsageError(f"{path}: cannot write the CSV: {exc.strerror}") from None


def _assemble_at(mech: Mechanism, path: Path, t: float, guess: np.ndarray) -> Configuration:
    v = path.at(t)
    if path.kind == "pose":
        return mech.assemble(q=guess, pose=v)
    if path.kind == "actuators":
        return mech.assemble(q=guess, actuators=dict(zip(path.columns, v, strict=True)))
    return mech.assemble(q=v)


def _evaluate(mech, state, acts, tol, generic):
    return analyse(mech, state, acts, tol=tol, finite=False, singularities=True,
                   generic_constraint_order=generic[0], generic_limb_orders=generic[2])


SERIES = ("dof", "translations", "rotations", "constraint_order", "locked_dof", "lie_closed",
          "index_inverse", "index_direct", "index_constraint", "inverse", "direct", "constraint",
          "underactuated")

#: Samples per chunk, and the stride of the continuation pass that seeds the chunks.
CHUNK = 256
STRIDE = 16

_JOB: dict = {}


def _anchors(mech, path, n_chunks, chunk, stride):
    """Sequential continuation over every ``stride``-th sample; the guess at each chunk start."""
    guess = mech.reference_q()
    anchors = []
    last = guess
    for i in range(0, path.t.size, stride):
        if i % chunk == 0:
            anchors.append(last.copy())
        try:
            last = _assemble_at(mech, path, float(path.t[i]), last).q
        except AssemblyError:
            continue
        if i % chunk == 0:
            anchors[-1] = last.copy()
    while len(anchors) < n_chunks:  # pragma: no cover - stride divides chunk
        anchors.append(last.copy())
    return anchors


def _run_chunk(k: int):
    """Assemble and analyse chunk ``k`` (uses the job set up by :func:`sweep`)."""
    mech, path, plan = _JOB["mech"], _JOB["path"], _JOB["plan"]
    lo = k * _JOB["chunk"]
    hi = min(path.t.size, lo + _JOB["chunk"])
    guess = _JOB["anchors"][k]
    qs = np.full((hi - lo, mech.model.nq), np.nan)
    failed = []
    prev = None
    cont = Continuation(mech, path.kind, path.columns if path.kind == "actuators" else ())
    for i in range(lo, hi):
        try:
            st = cont.solve(path.values[i], guess)
        except AssemblyError as exc:
            failed.append((float(path.t[i]), str(exc)))
            prev = None
            continue
        qs[i - lo] = st.q
        # Secant predictor from the last two samples (uniform steps): the next guess is
        # second-order accurate, so one Newton step usually closes the loops.
        guess = st.q if prev is None else pin.integrate(
            mech.model, st.q, pin.difference(mech.model, prev, st.q))
        prev = st.q
    ok = ~np.isnan(qs[:, 0]) if qs.shape[1] else np.ones(hi - lo, bool)
    series = {name: np.full(hi - lo, np.nan) for name in SERIES}
    if ok.any():
        g = _JOB["generic"]
        b = plan.analyse(qs[ok], _JOB["tol"], g[0], g[2])
        for name in SERIES:
            series[name][ok] = np.asarray(getattr(b, name), dtype=float)
    return k, qs, series, failed


def sweep(mech: Mechanism, path: Path, actuators: Sequence[str] | None = None,
          tol: float | None = None, generic_constraint_order: int | None = None,
          refine: bool = True, event_threshold: float = 0.05, zero_tol: float = 1e-6,
          t_tol: float = 1e-10, progress: Callable[[int, int], None] | None = None,
          workers: int = 1, chunk: int = CHUNK, csv_path: str | None = None) -> SweepResult:
    """Sweep ``mech`` along ``path`` (module docstring).

    Samples are processed in chunks of ``chunk``: a continuation pass over every 16th sample
    seeds each chunk, then every chunk is assembled sample by sample (warm-started) and analysed
    in one batch (:mod:`urdfscrew.batch`). The arithmetic does not depend on ``workers``
    (processes sharing the chunks), so results are identical for any number of workers.

    Args:
        mech: the mechanism.
        path: the samples.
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
    """
    acts = resolve_actuators(mech, actuators)
    if path.kind == "actuators":
        for c in path.columns:
            if c not in mech.free_joints:
                raise UsageError(f"path column '{c}' is not a joint; joints: "
                                 + ", ".join(mech.free_joints))
    if int(workers) < 1:
        raise UsageError(f"workers must be at least 1, got {workers}")
    chunk = int(chunk)
    if chunk < STRIDE or chunk % STRIDE:
        raise UsageError(f"chunk must be a positive multiple of {STRIDE}, got {chunk}")
    from .batch import BatchPlan
    from .screw_systems import DEFAULT_TOL

    tol = DEFAULT_TOL if tol is None else float(tol)
    plan = BatchPlan(mech, acts)
    n = path.t.size
    n_chunks = (n + chunk - 1) // chunk
    anchors = _anchors(mech, path, n_chunks, chunk, STRIDE)
    generic = (generic_constraint_order, None, None)
    if generic_constraint_order is None:
        try:
            st0 = _assemble_at(mech, path, float(path.t[0]), anchors[0])
            generic = generic_platform(mech, st0, tol)
        except AssemblyError:
            generic = (None, None, None)
    _JOB.update(mech=mech, path=path, plan=plan, anchors=anchors, chunk=chunk, tol=tol,
                generic=generic)
    qs = np.full((n, mech.model.nq), np.nan)
    series = {name: np.full(n, np.nan) for name in SERIES}
    failed: list[tuple[float, str]] = []
    writer = _CsvStream(csv_path) if csv_path else None
    try:
        results = _map_chunks(n_chunks, int(workers))
        done = 0
        for k, cq, cs, cf in results:
            lo = k * chunk
            qs[lo: lo + cq.shape[0]] = cq
            for name in SERIES:
                series[name][lo: lo + cq.shape[0]] = cs[name]
            failed += cf
            done += cq.shape[0]
            if writer:
                writer.write(path.t[lo: lo + cq.shape[0]], cs)
            if progress:
                progress(done, n)
    finally:
        if writer:
            writer.close()
        _JOB.clear()
    states = [None if np.isnan(qs[i, 0]) else Configuration(qs[i], 0.0) for i in range(n)]
    events = _events(mech, path, acts, tol, generic, series, states, refine, event_threshold,
                     zero_tol, t_tol)
    return SweepResult(mech.name, acts, path.t.copy(), series, tuple(events), tuple(failed), qs,
                       int(generic[0]) if generic[0] is not None else -1, tol)


def _map_chunks(n_chunks: int, workers: int):
    if workers == 1 or n_chunks == 1:
        return (_run_chunk(k) for k in range(n_chunks))
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    pool = ctx.Pool(min(workers, n_chunks))

    def gen():
        try:
            yield from pool.imap(_run_chunk, range(n_chunks))
        finally:
            pool.close()
            pool.join()

    return gen()


class _CsvStream:
    def __init__(self, path: str) -> None:
        try:
            self.fh = open(path, "w", newline="", encoding="utf-8")  # noqa: SIM115
        except OSError as exc:
            raise UsageError(f"{path}: cannot write the CSV: {exc.strerror}") from None
        self.w = csv.writer(self.fh)
        self.w.writerow(["t", *SERIES])

    def write(self, t, series) -> None:
        for i, tv in enumerate(t):
            self.w.writerow([repr(float(tv))] + [repr(float(series[s][i])) for s in SERIES])

    def close(self) -> None:
        self.fh.close()


def _golden(f, a: float, b: float, t_tol: float) -> tuple[float, float]:
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    while b - a > t_tol:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    t = 0.5 * (a + b)
    return t, f(t)


def _events(mech, path, acts, tol, generic, series, states, refine, threshold, zero_tol, t_tol):
    events: list[SweepEvent] = []
    n = path.t.size
    for key, kind in KINDS.items():
        idx = series[f"index_{key}"]
        flag = series[key]
        if np.all(np.isnan(idx)):
            continue
        cands = set()
        for i in range(n):
            if np.isnan(idx[i]):
                continue
            left = idx[i - 1] if i > 0 else np.inf
            right = idx[i + 1] if i + 1 < n else np.inf
            left = np.inf if np.isnan(left) else left
            right = np.inf if np.isnan(right) else right
            if idx[i] <= left and idx[i] <= right and idx[i] < threshold:
                cands.add(i)
            if i > 0 and flag[i] == 1.0 and flag[i - 1] == 0.0:
                cands.add(i)
        for i in sorted(cands):
            lo, hi = max(0, i - 1), min(n - 1, i + 1)
            base = states[i] if states[i] is not None else None
            if base is None:
                continue
            cache: dict[float, tuple] = {}

            def f(t, base=base, cache=cache, key=key):
                try:
                    st = _assemble_at(mech, path, t, base.q)
                except AssemblyError:
                    return np.inf
                a = _evaluate(mech, st, acts, tol, generic)
                cache[t] = (st, a)
                return a.singularity.indices.get(key, np.inf)

            if refine and hi > lo:
                t_star, val = _golden(f, float(path.t[lo]), float(path.t[hi]), t_tol)
                if t_star not in cache:
                    continue
                st, a = cache[t_star]
            else:
                t_star, val = float(path.t[i]), float(idx[i])
                st = states[i]
                a = _evaluate(mech, st, acts, tol, generic)
            sing = a.singularity
            # DKS and CS need their flag on at t* (their indices can also dip where an
            # elimination screw is ill-defined, e.g. at a serial robot's IKS); an IKS is its
            # index reaching zero.
            if getattr(sing, key) or (key == "inverse" and val < zero_tol):
                if events and events[-1].kind == kind and abs(events[-1].t - t_star) < 1e3 * t_tol:
                    continue
                motions = sing.motions
                events.append(SweepEvent(kind, float(t_star), st.q.copy(), float(val),
                                         tuple(motions), sing.text, mech.length))
    events.sort(key=lambda e: e.t)
    return events

