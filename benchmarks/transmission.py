"""Benchmark: the cost the transmission indices and statics add (issue 28), on the 3-RPS.

1. ``us.analyse`` of the 3-RPS at its drawn configuration, with the transmission indices (today)
   and without them (``mechanism_analysis.transmission`` replaced by a no-op in this process);
2. 3-RPS sweeps along a smooth actuator path, without and with the transmission series
   (``performance=PerformanceSeries(...)``, the ``sweep --transmission --load`` path), at two
   lengths: N = 200 (where the sweep's fixed cost, the generic orders and the anchors, is most
   of it) and N = 10 000 (the length of benchmarks/sweep.py, where the per-sample costs
   decide): the series-off sweep is the baseline, and the ratio (target of issue 28: ≤ 1.20)
   is printed for each (with the range over the rounds), with the series' own cost per sample
   and how many samples the compiled kernel took (batch.transmission_kernels); once, the short
   sweep with the series computed one configuration at a time (the reference path,
   ``PerformanceSeries.compute_reference``), for comparison;
3. ``statics`` of one configuration.

Medians over interleaved rounds are printed with the ratios, of process CPU time (on a shared
machine the wall clock counts other processes' turns). One BLAS thread.

Usage::

    python benchmarks/transmission.py           # 5 rounds; sweeps of 200 and 10 000 samples
    python benchmarks/transmission.py --quick   # 2 rounds; sweeps of 20 and 200 samples
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import collections  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import urdfscrew as us  # noqa: E402
import urdfscrew.analysis.mechanism_analysis as ma  # noqa: E402
from urdfscrew.analysis.performance import PerformanceSeries  # noqa: E402
from urdfscrew.analysis.statics import statics  # noqa: E402
from urdfscrew.batch.plan import BatchPlan  # noqa: E402
from urdfscrew.batch.transmission_batch import transmission_batch  # noqa: E402
from urdfscrew.screws.systems import DEFAULT_TOL  # noqa: E402


def timed(fn, repeat: int = 1) -> float:
    t0 = time.process_time()
    for _ in range(repeat):
        fn()
    return (time.process_time() - t0) / repeat


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    rounds, lengths, reps = (2, (20, 200), 2) if args.quick else (5, (200, 10_000), 10)
    mech = us.load("3rps")
    state = mech.assemble()
    a = us.analyse(mech, state, finite=False)
    vals = np.array([mech.joint_value(state.q, j) for j in a.actuators])

    def path_of(n: int) -> us.Path:
        t = np.linspace(0.0, 1.0, n)
        return us.Path("actuators", t, vals[None, :] + 0.03 * np.sin(
            2 * np.pi * t[:, None] + np.arange(3)[None, :] * 2.1), a.actuators)

    paths = {n: path_of(n) for n in lengths}
    perf = PerformanceSeries((), load=(0.0, 0.0, -30.0, 0.0, 0.0, 0.0))
    rows: dict[str, list[float]] = collections.defaultdict(list)
    real = ma.transmission
    us.sweep(mech, paths[lengths[0]], refine=False, performance=perf)  # warm-up (kernels)
    for _ in range(rounds):
        rows["analyse"].append(timed(lambda: us.analyse(mech, state, finite=False), reps))
        ma.transmission = lambda *a, **k: None
        try:
            rows["without"].append(timed(lambda: us.analyse(mech, state, finite=False), reps))
        finally:
            ma.transmission = real
        rows["statics"].append(timed(lambda: statics(mech, state, a.mobility, a.actuation,
                                                     [0, 0, -30, 0, 0, 0]), reps))
        for n, path in paths.items():
            rows[f"sweep{n}"].append(timed(lambda p=path: us.sweep(mech, p, refine=False)))
            rows[f"sweep+{n}"].append(timed(lambda p=path: us.sweep(
                mech, p, refine=False, performance=perf)))
    real_compute = PerformanceSeries.compute
    PerformanceSeries.compute = PerformanceSeries.compute_reference
    try:
        one_by_one = timed(lambda: us.sweep(mech, paths[lengths[0]], refine=False,
                                            performance=perf))
    finally:
        PerformanceSeries.compute = real_compute
    med = {k: statistics.median(v) for k, v in rows.items()}
    share = med["analyse"] / med["without"] - 1.0
    print(f"analyse 3rps: {1e3 * med['analyse']:.1f} ms with the transmission indices,"
          f" {1e3 * med['without']:.1f} ms without (+{100 * share:.0f} %)")
    print(f"statics 3rps: {1e3 * med['statics']:.2f} ms")
    for n in lengths:
        off, on = med[f"sweep{n}"], med[f"sweep+{n}"]
        ratio = on / off
        each = [b / a for a, b in zip(rows[f"sweep{n}"], rows[f"sweep+{n}"], strict=True)]
        print(f"sweep 3rps N={n}: {off:.3f} s with the series off (the baseline),"
              f" {on:.3f} s with --transmission --load (batched): ratio {ratio:.3f}"
              f" (+{100 * (ratio - 1.0):.0f} %; target <= 1.20; rounds {min(each):.2f}"
              f"-{max(each):.2f}); the series {1e6 * (on - off) / n:.1f} us a sample, the sweep"
              f" {1e6 * off / n:.1f}")
    r = us.sweep(mech, paths[lengths[-1]], refine=False, performance=perf)
    plan = BatchPlan(mech, a.actuators)
    b = transmission_batch(plan, r.q, DEFAULT_TOL, r.generic_constraint_order, perf.load)
    print(f"  N={lengths[-1]}: the compiled kernel took {int(b.compiled.sum())} samples"
          f" (batch.transmission_kernels), NumPy {int((~b.compiled).sum())}")
    print(f"  N={lengths[0]}, the series one configuration at a time (reference path):"
          f" {one_by_one:.2f} s (ratio {one_by_one / med[f'sweep{lengths[0]}']:.1f})")

if __name__ == "__main__":
    main()
