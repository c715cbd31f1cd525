"""Benchmark: the cost the transmission indices and statics add (issue 28), on the 3-RPS.

1. ``us.analyse`` of the 3-RPS at its drawn configuration, with the transmission indices (today)
   and without them (``mechanism_analysis.transmission`` replaced by a no-op in this process);
2. a 3-RPS sweep of N samples along a smooth actuator path, without and with the transmission
   series (``performance=PerformanceSeries(...)``, the ``sweep --transmission --load`` path):
   the series-off sweep is the baseline, and the ratio (target of issue 28: ≤ 1.20) is printed;
   once, the same sweep with the series computed one configuration at a time (the reference
   path, ``PerformanceSeries.compute_reference``), for comparison;
3. ``statics`` of one configuration.

Medians over interleaved rounds are printed with the ratios. One BLAS thread.

Usage::

    python benchmarks/transmission.py           # 5 rounds; a sweep of 200 samples
    python benchmarks/transmission.py --quick   # 2 rounds; a sweep of 20 samples
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import urdfscrew as us  # noqa: E402
import urdfscrew.analysis.mechanism_analysis as ma  # noqa: E402
from urdfscrew.analysis.performance import PerformanceSeries  # noqa: E402
from urdfscrew.analysis.statics import statics  # noqa: E402


def timed(fn, repeat: int = 1) -> float:
    t0 = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - t0) / repeat


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    rounds, n, reps = (2, 20, 2) if args.quick else (5, 200, 10)
    mech = us.load("3rps")
    state = mech.assemble()
    a = us.analyse(mech, state, finite=False)
    t = np.linspace(0.0, 1.0, n)
    vals = np.array([mech.joint_value(state.q, j) for j in a.actuators])
    path = us.Path("actuators", t, vals[None, :] + 0.03 * np.sin(
        2 * np.pi * t[:, None] + np.arange(3)[None, :] * 2.1), a.actuators)
    perf = PerformanceSeries((), load=(0.0, 0.0, -30.0, 0.0, 0.0, 0.0))
    rows = {"analyse": [], "without": [], "statics": [], "sweep": [], "sweep+": []}
    real = ma.transmission
    us.sweep(mech, path, refine=False)  # warm-up (compiled kernels, caches)
    for _ in range(rounds):
        rows["analyse"].append(timed(lambda: us.analyse(mech, state, finite=False), reps))
        ma.transmission = lambda *a, **k: None
        try:
            rows["without"].append(timed(lambda: us.analyse(mech, state, finite=False), reps))
        finally:
            ma.transmission = real
        rows["statics"].append(timed(lambda: statics(mech, state, a.mobility, a.actuation,
                                                     [0, 0, -30, 0, 0, 0]), reps))
        rows["sweep"].append(timed(lambda: us.sweep(mech, path, refine=False)))
        rows["sweep+"].append(timed(lambda: us.sweep(mech, path, refine=False,
                                                     performance=perf)))
    real_compute = PerformanceSeries.compute
    PerformanceSeries.compute = PerformanceSeries.compute_reference
    try:
        one_by_one = timed(lambda: us.sweep(mech, path, refine=False, performance=perf))
    finally:
        PerformanceSeries.compute = real_compute
    med = {k: statistics.median(v) for k, v in rows.items()}
    share = med["analyse"] / med["without"] - 1.0
    print(f"analyse 3rps: {1e3 * med['analyse']:.1f} ms with the transmission indices,"
          f" {1e3 * med['without']:.1f} ms without (+{100 * share:.0f} %)")
    print(f"statics 3rps: {1e3 * med['statics']:.2f} ms")
    ratio = med["sweep+"] / med["sweep"]
    print(f"sweep 3rps N={n}: {med['sweep']:.3f} s with the series off (the baseline),"
          f" {med['sweep+']:.3f} s with --transmission --load (batched):"
          f" ratio {ratio:.3f} (+{100 * (ratio - 1.0):.0f} %; target <= 1.20)")
    print(f"  the series one configuration at a time (reference path): {one_by_one:.2f} s"
          f" (ratio {one_by_one / med['sweep']:.1f})")


if __name__ == "__main__":
    main()
