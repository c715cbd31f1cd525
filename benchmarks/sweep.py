"""Benchmark: urdfscrew's batched analysis and sweeps against a naive baseline, in one run.

For each model (bundled 3-RPS and 6-UPS) and each N, on the same configurations:

1. urdfscrew's batched analysis of pre-assembled configurations (configurations/s);
2. urdfscrew's full sweep including assembly (configurations/s), serial and with 2 workers;
3. a naive baseline written plainly here: per configuration, Pinocchio
   ``computeJointJacobians``, then per limb ``scipy.linalg.null_space`` of the limb's screw
   matrix (with the reciprocal swap), stack, ``null_space`` again, ``numpy.linalg.matrix_rank``
   for the counts (every rank cut explicit: ``RCOND``).

It prints each throughput, the ratios (1)/(3) and (2)/(3), the peak resident memory, and checks
that (1) and (3) agree on every configuration (DOF, translations, platform constraint order).
Ratios are measured in the same run, in interleaved rounds (``--rounds``, default 5: each
round times the sweep, the batched analysis and the baseline on a different slice of 2 000
configurations, back to back), so a noisy shared machine affects both sides alike; the rates
printed are medians over rounds and each ratio the median of the per-round ratios, with its
range in brackets.

Usage::

    python benchmarks/sweep.py            # N = 1e3, 1e4, 1e5
    python benchmarks/sweep.py --n 10000  # one N
    python benchmarks/sweep.py --quick    # N = 200 (used by the tests so the script cannot rot)
    python benchmarks/sweep.py --million  # also a streamed 1e6-sample 3-RPS sweep (peak memory)
    python benchmarks/sweep.py --workers  # also a 2-worker sweep (identical results checked)
    python benchmarks/sweep.py --rounds 9 # more interleaved rounds (medians)
    python benchmarks/sweep.py --first-use  # also the first use (compiling) against a warm one

For the 3-RPS it also sweeps the curved path of issue 26 at an amplitude that stays reachable
(:func:`curved_path`, ``CURVED_INSIDE``), in the same rounds, and (not with ``--quick``) the
issue's path itself once, whose samples beyond its two folds fail.

Each model's line is followed by a per-stage breakdown (µs per configuration, exclusive wall
time of the batched analysis and of the sweep, from timers wrapped around the stages' methods
in a second, instrumented run).
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
import pinocchio as pin
import scipy.linalg

import urdfscrew as us
from urdfscrew.batch.plan import BatchPlan


def peak_mb() -> float:
    """Peak resident memory of this process (MB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def actuator_path(mech, n: int, amplitude: float = 0.03) -> us.Path:
    """A smooth closed path of the actuators (one loop of a Lissajous curve), N samples."""
    k = len(mech.actuators)
    t = np.linspace(0.0, 1.0, n)
    phases = np.arange(k) * 2.0 * np.pi / k
    values = amplitude * np.sin(2.0 * np.pi * t[:, None] + phases[None, :])
    return us.Path("actuators", t, values, tuple(mech.actuators))


def curved_path(mech, n: int, amplitude: float = 0.1) -> us.Path:
    """The curved 3-RPS path of issue 26: ``P_i(t) = a (sin(2πt + 2πi/3) − sin(2πi/3))``.

    At ``a = 0.1`` (the issue's) it leaves the reachable set twice (folds at t = 0.139 and
    0.671: about half its samples cannot be assembled, each costing a robust assembly that
    fails); at ``a = 0.03`` (:data:`CURVED_INSIDE`) it stays inside, and compares with the
    straight benchmark path sample for sample.
    """
    k = len(mech.actuators)
    t = np.linspace(0.0, 1.0, n)
    phases = np.arange(k) * 2.0 * np.pi / k
    values = amplitude * (np.sin(2.0 * np.pi * t[:, None] + phases[None, :])
                          - np.sin(phases)[None, :])
    return us.Path("actuators", t, values, tuple(mech.actuators))


#: The amplitude of the curved path that stays inside the 3-RPS's reachable set.
CURVED_INSIDE = 0.03


# -- the naive baseline, written as a careful user would, without thinking of speed ----------
#: The baseline's rank cut: singular values below RCOND × the largest are zero, in both null
#: spaces, as in its matrix_rank calls (1e-9); given explicitly, since scipy's default
#: (max(M, N) × machine epsilon) is scipy's to change.
RCOND = 1e-9


def naive_limb_screws(mech, data, limb):
    """The limb's joint screws (ray coordinates) from Pinocchio, one row per joint freedom."""
    model = mech.model
    rows = []
    for joint in limb.joints:
        if model.existJointName(joint):
            j = model.joints[model.getJointId(joint)]
            col = np.asarray(data.J)[:, j.idx_v]
            rows.append(np.concatenate([col[3:], col[:3]]))  # (v ; w) -> (w ; v)
        else:  # a loop joint: spherical (3 lines) or universal (2 lines) at frame 1
            k = [lj.name for lj in mech.loop_joints].index(joint)
            lj = mech.loop_joints[k]
            f1, f2 = mech.loop_frame_ids(k)
            p = data.oMf[f1].translation
            if lj.type == "spherical":
                axes = list(np.eye(3))
            else:
                axes = [data.oMf[f1].rotation @ np.array(lj.axis),
                        data.oMf[f2].rotation @ np.array(lj.axis2)]
            for a in axes:
                rows.append(np.concatenate([a, np.cross(p, a)]))
    return np.array(rows)


def naive_analysis(mech, q):
    """(dof, translations, constraint order) of one configuration, plainly."""
    model, data = mech.model, mech.data
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    constraints = []
    for limb in mech.limbs:
        screws = naive_limb_screws(mech, data, limb)
        swapped = np.hstack([screws[:, 3:], screws[:, :3]])
        # wrenches reciprocal to the limb
        constraints.append(scipy.linalg.null_space(swapped, rcond=RCOND).T)
    stacked = np.vstack(constraints)
    if stacked.shape[0] == 0:  # no constraint at all (e.g. 6-UPS): every twist is allowed
        return 6, 3, 0
    order = np.linalg.matrix_rank(stacked, tol=1e-9 * max(1.0, np.abs(stacked).max()))
    motion = scipy.linalg.null_space(np.hstack([stacked[:, 3:], stacked[:, :3]]), rcond=RCOND).T
    rot = np.linalg.matrix_rank(motion[:, :3], tol=1e-9) if motion.size else 0
    return motion.shape[0], motion.shape[0] - rot, order


class StageTimer:
    """Exclusive wall time per stage: a stage entered inside another pauses the outer one."""

    def __init__(self) -> None:
        self.times: dict[str, float] = {}
        self.stack: list[str] = []
        self.mark = 0.0

    def _charge(self) -> None:
        now = time.perf_counter()
        if self.stack:
            top = self.stack[-1]
            self.times[top] = self.times.get(top, 0.0) + now - self.mark
        self.mark = now

    def wrap(self, owner, attr: str, stage: str):
        """Replace ``owner.attr`` by a timed wrapper charged to ``stage``; returns an undo."""
        original = getattr(owner, attr)

        def timed(*args, **kwargs):
            self._charge()
            self.stack.append(stage)
            try:
                return original(*args, **kwargs)
            finally:
                self._charge()
                self.stack.pop()

        setattr(owner, attr, timed)
        return lambda: setattr(owner, attr, original)


#: Which BatchPlan methods make up which stage (exclusive times; what is not listed is charged
#: to the stage of its caller, "unions" for the body of _analyse_chunk: the stacked limb
#: constraints' SVD that gives the platform constraint (union) and motion (its reciprocal)).
STAGES = (
    ("_analyse_chunk", "unions"),
    ("gather", "gather"), ("normalise", "gather"), ("joint_bases", "gather"),
    ("limb_constraint", "spans"), ("_serial", "spans"), ("_graph_constraint", "spans"),
    ("_lie_closed", "counts"), ("_actuated", "actuation"), ("_dual", "actuation"),
    ("limb_motion_index", "indices"),
)
ORDER = ("assembly", "gather", "spans", "unions", "counts", "actuation", "indices", "events",
         "rest")
STAGE_NOTE = ("stages (us/config): gather = Pinocchio + screw rows + normalised frame;"
              " spans = limb systems (span and reciprocal, one SVD);"
              " unions = platform constraint and motion (union and reciprocal, one SVD);"
              " counts = translations + Lie closure; actuation = elimination screws,"
              " transmission, DKS; indices = limb motion indices; assembly = sweep closure (the"
              " continuation, compiled or not, with its robust fallbacks); events = locating"
              " events between samples; rest = the sweep's own bookkeeping")


def instrument(timer: StageTimer) -> list:
    from urdfscrew.closure import continuation
    undo = [timer.wrap(BatchPlan, attr, stage) for attr, stage in STAGES
            if hasattr(BatchPlan, attr)]
    from urdfscrew.sweeps import sweeping
    undo.append(timer.wrap(continuation.Continuation, "solve", "assembly"))
    undo.append(timer.wrap(continuation.Continuation, "follow", "assembly"))
    undo.append(timer.wrap(sweeping, "find_events", "events"))
    return undo


def stage_text(times: dict[str, float], n: int) -> str:
    parts = [f"{k} {1e6 * times[k] / n:.1f}" for k in ORDER if k in times]
    parts += [f"{k} {1e6 * v / n:.1f}" for k, v in times.items() if k not in ORDER]
    return ", ".join(parts)


def bench_model(name: str, sizes: list[int], workers: bool, rounds: int = 5,
                naive_per_round: int = 2000) -> list[dict]:
    """Throughputs and ratios of one model, in ``rounds`` interleaved rounds per N.

    Each round times the sweep, the batched analysis of its configurations and the naive
    baseline on ``naive_per_round`` of them (a different slice each round), one after the
    other, so that the three see the same state of a shared machine. The printed rates are
    the medians over rounds, the ratios the medians of the per-round ratios, with their range.
    """
    mech = us.load(name)
    us.sweep(mech, actuator_path(mech, 64))  # warm up: first-use costs are not throughput
    out = []
    for n in sizes:
        path = actuator_path(mech, n)
        plan = BatchPlan(mech)
        curved = curved_path(mech, n, CURVED_INSIDE) if name == "3rps" else None
        t_sweeps, t_batches, t_naives, t_curved = [], [], [], []
        naive_at: dict[int, tuple] = {}
        for r in range(rounds):
            t0 = time.perf_counter()
            sw = us.sweep(mech, path)
            t_sweeps.append((time.perf_counter() - t0) / n)
            if curved is not None:
                t0 = time.perf_counter()
                sc = us.sweep(mech, curved)
                t_curved.append((time.perf_counter() - t0) / n)
            qs = sw.q[~np.isnan(sw.q[:, 0])]
            if r == 0:
                plan.analyse(qs[:64])  # warm up (the compiled kernels load on first use)
            t0 = time.perf_counter()
            b = plan.analyse(qs)
            t_batches.append((time.perf_counter() - t0) / len(qs))
            m = min(len(qs), naive_per_round)
            first = (r * m) % max(1, len(qs) - m + 1)
            t0 = time.perf_counter()
            for i in range(first, first + m):
                naive_at[i] = naive_analysis(mech, qs[i])
            t_naives.append((time.perf_counter() - t0) / m)
        m_naive = len(naive_at)
        agree = all((b.dof[i], b.translations[i], b.constraint_order[i]) == v
                    for i, v in naive_at.items())
        t_batch, t_sweep, t_naive = (float(np.median(x)) for x in (t_batches, t_sweeps, t_naives))
        r_batch = np.array(t_naives) / np.array(t_batches)
        r_sweep = np.array(t_naives) / np.array(t_sweeps)
        # the same two runs again, instrumented, for the per-stage breakdown
        timer = StageTimer()
        undo = instrument(timer)
        try:
            plan.analyse(qs)
            analysis_stages = dict(timer.times)
            timer.times = {}
            t0 = time.perf_counter()
            us.sweep(mech, path)
            sweep_stages = dict(timer.times)
            sweep_stages["rest"] = time.perf_counter() - t0 - sum(sweep_stages.values())
            curved_stages = None
            if curved is not None:
                timer.times = {}
                t0 = time.perf_counter()
                us.sweep(mech, curved)
                curved_stages = dict(timer.times)
                curved_stages["rest"] = (time.perf_counter() - t0
                                         - sum(curved_stages.values()))
        finally:
            for u in reversed(undo):
                u()
        rate_b, rate_s, rate_n = 1.0 / t_batch, 1.0 / t_sweep, 1.0 / t_naive
        line = (f"{name:5s} N={n:>7d}  batched {rate_b:9.0f}/s  sweep {rate_s:8.0f}/s  "
                f"naive {rate_n:7.0f}/s  batched/naive {np.median(r_batch):6.1f}x"
                f" ({r_batch.min():.1f}-{r_batch.max():.1f})  "
                f"sweep/naive {np.median(r_sweep):5.2f}x ({r_sweep.min():.2f}-{r_sweep.max():.2f})"
                f"  agree({m_naive})={agree}  failed {len(sw.failed)}  peak {peak_mb():.0f} MB")
        if workers and n >= 1000:
            t0 = time.perf_counter()
            sw2 = us.sweep(mech, path, workers=2)
            t2 = (time.perf_counter() - t0) / n
            same = all(np.array_equal(sw.series[k], sw2.series[k], equal_nan=True)
                       for k in sw.series)
            line += f"  workers=2 {1.0 / t2:8.0f}/s ({t_sweep / t2:.2f}x, identical={same})"
        print(line, flush=True)
        print(f"      analysis stages: {stage_text(analysis_stages, len(qs))}", flush=True)
        print(f"      sweep stages:    {stage_text(sweep_stages, n)}", flush=True)
        if curved is not None:
            rate_c = 1.0 / float(np.median(t_curved))
            print(f"      curved path (issue 26, amplitude {CURVED_INSIDE}): sweep {rate_c:8.0f}/s"
                  f" = {rate_c / rate_s:.2f} x the straight path's, failed {len(sc.failed)}",
                  flush=True)
            print(f"      curved stages:   {stage_text(curved_stages, n)}", flush=True)
        out.append(dict(name=name, n=n, batched=rate_b, sweep=rate_s, naive=rate_n,
                        us_per_config=1e6 * t_batch, agree=agree))
    return out


def issue_path(n: int = 2000) -> None:
    """The issue's curved path itself (amplitude 0.1, through two folds), one sweep, staged."""
    mech = us.load("3rps")
    path = curved_path(mech, n)
    timer = StageTimer()
    undo = instrument(timer)
    try:
        t0 = time.perf_counter()
        res = us.sweep(mech, path)
        dt = time.perf_counter() - t0
    finally:
        for u in reversed(undo):
            u()
    times = dict(timer.times)
    times["rest"] = dt - sum(times.values())
    print(f"3rps  issue-26 path (amplitude 0.1) N={n}: {n / dt:.0f}/s ({1e3 * dt / n:.2f} ms a"
          f" sample), failed {len(res.failed)} (beyond its folds), events {len(res.events)}",
          flush=True)
    print(f"      stages: {stage_text(times, n)}", flush=True)


#: A first use of the compiled kernels, timed in a fresh process (its CLI and its stderr).
FIRST_USE = ("sweep", "6ups", "--from-actuators", "0", "0", "0", "0", "0", "0",
             "--to-actuators", "0.02", "-0.02", "0.01", "0", "0.01", "-0.01", "--steps", "255",
             "--quiet")


def first_use() -> None:
    """``urdfscrew sweep 6ups`` in a fresh process, with an empty numba cache, then warm."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        times, notes = [], []
        for _ in range(2):
            t0 = time.perf_counter()
            res = subprocess.run([sys.executable, "-m", "urdfscrew", *FIRST_USE], env=env,
                                 capture_output=True, text=True, timeout=1200)
            times.append(time.perf_counter() - t0)
            notes.append(next((ln for ln in res.stderr.splitlines() if "compiling" in ln),
                              "(no notice)"))
    print(f"first use of the compiled kernels (empty numba cache): {times[0]:.1f} s, stderr"
          f" '{notes[0]}'; warm (cache filled): {times[1]:.1f} s, stderr '{notes[1]}'"
          f" (urdfscrew {' '.join(FIRST_USE[:2])}, 256 samples)", flush=True)


def million(n: int = 1_000_000) -> None:
    mech = us.load("3rps")
    path = actuator_path(mech, n)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweep.csv")
        t0 = time.perf_counter()
        res = us.sweep(mech, path, csv_path=out)
        dt = time.perf_counter() - t0
        size = os.path.getsize(out) / 1e6
    print(f"3rps  streamed sweep N={n}: {n / dt:.0f}/s, {dt:.0f} s, CSV {size:.0f} MB,"
          f" events {len(res.events)}, failed {len(res.failed)}, peak {peak_mb():.0f} MB"
          " (peak resident memory of this process so far)", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 200 only (for tests)")
    parser.add_argument("--n", type=int, default=None, help="one N only (e.g. 10000)")
    parser.add_argument("--million", action="store_true",
                        help="also a streamed 1e6-sample 3-RPS sweep and its peak memory (slow)")
    parser.add_argument("--workers", action="store_true", help="also time a 2-worker sweep")
    parser.add_argument("--first-use", action="store_true",
                        help="also time a first use of the compiled kernels (an empty numba"
                        " cache: they compile) against a warm one, in fresh processes")
    parser.add_argument("--rounds", type=int, default=5,
                        help="interleaved timing rounds per N (medians are printed; default 5)")
    args = parser.parse_args(argv)
    if args.n is not None and args.n < 16:
        parser.error(f"--n must be at least 16, got {args.n}")
    sizes = [200] if args.quick else [args.n] if args.n else [1_000, 10_000, 100_000]
    print(f"urdfscrew {us.__version__}, numpy {np.__version__}, pinocchio {pin.__version__},"
          f" {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}", flush=True)
    t0 = time.perf_counter()
    from urdfscrew.screws import rank_decisions
    kernels = rank_decisions.backend()  # imports numba and loads (or compiles) its kernel
    print(f"kernels: {kernels} (numba import + kernel load {time.perf_counter() - t0:.2f} s)",
          flush=True)
    print(STAGE_NOTE, flush=True)
    rows = []
    for name in ("3rps", "6ups"):
        rows += bench_model(name, sizes, workers=args.workers,
                            rounds=1 if args.quick else max(1, args.rounds))
    for n in sizes:
        per = {r["name"]: r for r in rows if r["n"] == n}
        if {"3rps", "6ups"} <= set(per):
            ratio = per["6ups"]["us_per_config"] / per["3rps"]["us_per_config"]
            print(f"6-UPS / 3-RPS cost per configuration (batched analysis, {n} samples):"
                  f" {ratio:.2f}", flush=True)
    if not args.quick:
        issue_path()
        if args.first_use:
            first_use()
    if args.million:
        million()
    return 0


if __name__ == "__main__":
    sys.exit(main())
