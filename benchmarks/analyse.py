"""Benchmark: one ``us.analyse`` of the 3-RPS, today's path against the baseline, in one run.

Times ``us.analyse(mech, state, finite=False)`` of the bundled 3-RPS at its drawn configuration
and at assembled actuator values:

1. **baseline**: the path before issue 23, run in this process by switching off what replaced
   it: every screw system of the configuration computed afresh at each request
   (``Mechanism.memoised`` a no-op) and the generic orders from
   ``singularities.generic_platform`` (one screw system per limb per nearby configuration);
2. **now**: the per-configuration memo and the generic orders decided in one batch
   (``mechanism_analysis.generic_orders``);
3. **analyse_many**: ``us.analyse_many`` per configuration, for N = 1 and for a batch of N.

Rounds are interleaved (baseline, now, many, baseline, ...) and the medians are printed, with
the ratios and their range over the rounds; the JSON of both single paths is compared (it must
be identical: the speed-ups change no result). One BLAS thread: tiny SVDs on a loaded machine
are slower threaded.

Usage::

    python benchmarks/analyse.py             # 5 rounds of 20 analyses, a batch of 1000
    python benchmarks/analyse.py --quick     # 2 rounds of 3, a batch of 20 (used by the tests)
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import contextlib  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import urdfscrew as us  # noqa: E402
import urdfscrew.analysis.mechanism_analysis as ma  # noqa: E402
from urdfscrew.analysis.singularities import generic_platform  # noqa: E402


@contextlib.contextmanager
def baseline_path():
    """The analysis as before: no memo, generic orders one screw system at a time."""
    memo, generic = us.Mechanism.memoised, ma.generic_orders
    us.Mechanism.memoised = lambda self: contextlib.nullcontext()
    ma.generic_orders = lambda mech, state, tol: generic_platform(mech, state, tol)
    try:
        yield
    finally:
        us.Mechanism.memoised, ma.generic_orders = memo, generic


def per_call(fn, states, repeat: int) -> float:
    """Seconds per call of ``fn(state)``, over ``repeat`` passes of ``states``."""
    t = time.perf_counter()
    for _ in range(repeat):
        for st in states:
            fn(st)
    return (time.perf_counter() - t) / (repeat * len(states))


def main() -> int:
    """Run the benchmark; returns the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=4, help="passes over the states per round")
    ap.add_argument("--batch", type=int, default=1000, help="N of the analyse_many batch")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    rounds, repeat, n_batch = (2, 1, 20) if args.quick else (args.rounds, args.repeat,
                                                            args.batch)
    mech = us.load("3rps")
    rng = np.random.default_rng(0)
    states = [mech.assemble()] + [mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3))
                                  for _ in range(4)]
    batch = np.array([mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3)).q
                      for _ in range(n_batch)])

    def analyse(st):
        return us.analyse(mech, st, finite=False)

    now = [analyse(st).to_dict() for st in states]  # warm-up (and numba's cache)
    with baseline_path():
        before = [analyse(st).to_dict() for st in states]
    us.analyse_many(mech, batch[:2])
    us.analyse_many(mech, batch)  # the compiled kernels load on the first large batch
    times: dict[str, list[float]] = {"baseline": [], "now": [], "many1": [], "manyN": []}
    for _ in range(rounds):
        with baseline_path():
            times["baseline"].append(per_call(analyse, states, repeat))
        times["now"].append(per_call(analyse, states, repeat))
        times["many1"].append(per_call(lambda st: us.analyse_many(mech, st.q[None]), states,
                                       repeat))
        t = time.perf_counter()
        us.analyse_many(mech, batch)
        times["manyN"].append((time.perf_counter() - t) / n_batch)
    med = {k: statistics.median(v) for k, v in times.items()}
    ratios = [b / n for b, n in zip(times["baseline"], times["now"], strict=True)]
    print(f"3-RPS, us.analyse(finite=False), {len(states)} configurations, {rounds} rounds"
          f" x {repeat} passes (medians):")
    print(f"  baseline (before issue 23): {med['baseline'] * 1e3:8.2f} ms/configuration")
    print(f"  now:                        {med['now'] * 1e3:8.2f} ms/configuration"
          f"  baseline/now {statistics.median(ratios):.2f}x"
          f" (rounds {min(ratios):.2f}x .. {max(ratios):.2f}x)")
    print(f"  analyse_many, N=1:          {med['many1'] * 1e3:8.2f} ms/configuration"
          f"  baseline/many1 {med['baseline'] / med['many1']:.1f}x")
    print(f"  analyse_many, N={n_batch}:{' ' * max(0, 9 - len(str(n_batch)))}"
          f"{med['manyN'] * 1e3:8.3f} ms/configuration"
          f"  baseline/manyN {med['baseline'] / med['manyN']:.0f}x")
    print(f"  identical JSON (now vs baseline, {len(states)} configurations): {now == before}")
    return 0 if now == before else 1


if __name__ == "__main__":
    raise SystemExit(main())
