"""Benchmark: one ``us.analyse`` of the 3-RPS, today's path against two baselines, in one run.

Times ``us.analyse(mech, state, finite=False)`` of the bundled 3-RPS at its drawn configuration
and at assembled actuator values, on three paths run in this process by switching off, around
the calls, what replaced the older ones:

1. **before issue 23**: every screw system of the configuration computed afresh at each request
   (``Mechanism.memoised`` a no-op) and the generic orders from
   ``singularities.generic_platform`` (one screw system per limb per nearby configuration), with
   nothing kept on the mechanism or on a screw system (as in 2);
2. **issue 23 start** (the baseline of this round, 23 ms when it began): the per-configuration
   memo and the generic orders decided in a batch of their own, but nothing kept on the
   mechanism (``memo.by_mechanism`` builds every time: the batch plan twice per call), nothing
   kept on a screw system (its reciprocal, interpretable basis, ... computed at each request),
   ``edge_screws`` and their normalisation computed at each request, the limb decisions at the
   configuration in a second batched pass (the batch's N-configuration path, not
   ``batch.limb_decisions.decisions_of_one``), and every nearby configuration re-assembled after
   its Gauss-Newton closure. The changes that cannot be switched off (the same bits by
   construction: the closure template of ``solve_motion``, the axes of the joint centres in one
   pass, ``screws.screw.cross`` for ``numpy.cross``, a screw's kind decided once,
   ``index_ratio`` reading ``σ_g`` directly, flat memo keys as they are, the edge screws of one
   configuration without the batched loop-joint rows, the fixed-point levers kept, the closure
   matrix built on its kept columns, a memo hit without a second check of q) are in both, so
   this baseline is a little faster than the code it stands for; what ``analyse`` has
   gained since (the transmission indices of issue 28, about 3 ms) is in all three paths;
3. **now**; and ``us.analyse_many`` per configuration, for N = 1 and for a batch of N.
   Its generic orders are the orders here where those are at their bounds with a clear
   margin (``mechanism_analysis.orders_at_bounds``: no nearby configuration closed); the
   JSON of "now" with that shortcut refused (the nearby probes always) is checked too;
4. the shortcuts of "now" that change numbers by round-off (switched off in 1 and 2 as
   well, which did not have them), whose JSON is checked against "now": the locked limb
   systems of the elimination screws and transmission wrenches from the limb's null space
   (``actuation.rates_held``) instead of a locked closure each, the actuators' redundancy
   without the SVD of the whole closure where its rank is certain
   (``redundancy.certain_motion``), and the limb decisions here on the mechanism's own
   screws (``mechanism_analysis.decisions_here``) instead of a batched forward kinematics,
   and the transmission indices with the actuators stacked
   (``transmission_stacked.stacked_transmission``) instead of one actuator at a time.

Rounds are interleaved (before, start, now, many, ...) and the medians are printed, with the
ratios and their range over the rounds; the JSON of "now" is compared with the other single
paths on the configurations (``urdfscrew.analysis.agreement.differences``): every decision
(flag, order, count, type, text) must be equal and every float equal to round-off
(``ROUND_OFF`` = 1e-11 of the vector it is in, at least 1); the largest difference is printed,
and whether they are bit-identical. The tests compare the paths at singular configurations
too (``tests/analysis/test_mechanism_analysis.py``). ``--stages``
adds the time of each stage of ``analyse`` (µs per configuration, inclusive, from timers
wrapped around the stage functions in a separate instrumented run) for the start and now. One
BLAS thread: tiny SVDs on a loaded machine are slower threaded. Times are process CPU times
(``time.process_time``): on a shared machine the wall clock counts other processes' turns.

Usage::

    python benchmarks/analyse.py             # 5 rounds of 4 passes, a batch of 1000
    python benchmarks/analyse.py --stages    # and the per-stage breakdown
    python benchmarks/analyse.py --quick     # 2 rounds of 1, a batch of 20 (used by the tests)
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import collections  # noqa: E402
import contextlib  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import urdfscrew as us  # noqa: E402
import urdfscrew.analysis.actuation as ac  # noqa: E402
import urdfscrew.analysis.mechanism_analysis as ma  # noqa: E402
import urdfscrew.analysis.redundancy as rdy  # noqa: E402
import urdfscrew.analysis.singularities as sg  # noqa: E402
import urdfscrew.analysis.transmission as tr  # noqa: E402
import urdfscrew.analysis.transmission_stacked as ts  # noqa: E402
import urdfscrew.batch.plan as bplan  # noqa: E402
import urdfscrew.screws.systems as systems  # noqa: E402
from urdfscrew.analysis.agreement import ROUND_OFF, differences, largest_difference  # noqa: E402

#: The stages of ``analyse`` timed by ``--stages`` (functions of mechanism_analysis).
STAGES = ("check_closed", "mechanism_freedoms", "combine_limbs", "idle_and_redundancy",
          "generic_orders_here", "actuation", "locked_motion", "classify", "transmission")


class _NothingKept(dict):
    """A cache that finds nothing (a screw system's, on the baseline paths).

    Every look-up misses, so each request computes; what is stored can be read back at once
    (``cache[k] = v; return cache[k]``), as the code that fills it does.
    """

    def __contains__(self, key) -> bool:
        return False

    def get(self, key, default=None):
        return default


@contextlib.contextmanager
def round_off_shortcuts_off():
    """Today's analysis without the shortcuts equal to round-off (module docstring, 4)."""
    saved = ac.rates_held, rdy.certain_motion, ma.decisions_here, ts.stacked_transmission
    ac.rates_held = rdy.certain_motion = ts.stacked_transmission = lambda *args: None
    ma.decisions_here = lambda mech, state, tol: sg.batch_plan(mech).limb_decisions(
        state.q[None], tol)
    try:
        yield
    finally:
        ac.rates_held, rdy.certain_motion, ma.decisions_here, ts.stacked_transmission = saved


@contextlib.contextmanager
def issue23_start():
    """The analysis as this round found it (module docstring, 2)."""
    mech_cls, screw_cls = us.Mechanism, systems.ScrewSystem
    saved = (sg.by_mechanism, tr.by_mechanism, ma.generic_orders_here, mech_cls.edge_screws,
             mech_cls.normalised_edge_screws, screw_cls._derived, sg._closed_as_is,
             bplan.decisions_of_one)
    derived = screw_cls._derived

    def derived_nothing_kept(self) -> None:
        derived(self)
        self._cache = _NothingKept()

    sg.by_mechanism = tr.by_mechanism = lambda mech, name, key, build: build()
    ma.generic_orders_here = lambda mech, state, tol, freedoms=None: (
        ma.generic_orders(mech, state, tol), None)
    mech_cls.edge_screws = mech_cls.edge_screws.__wrapped__
    mech_cls.normalised_edge_screws = mech_cls.normalised_edge_screws.__wrapped__
    screw_cls._derived = derived_nothing_kept
    sg._closed_as_is = lambda mech, q, eq: None
    bplan.decisions_of_one = lambda plan, rows, tol: None  # the batch, for N = 1 too
    try:
        with round_off_shortcuts_off():
            yield
    finally:
        (sg.by_mechanism, tr.by_mechanism, ma.generic_orders_here, mech_cls.edge_screws,
         mech_cls.normalised_edge_screws, screw_cls._derived, sg._closed_as_is,
         bplan.decisions_of_one) = saved


@contextlib.contextmanager
def before_issue23():
    """The analysis before issue 23 (module docstring, 1)."""
    memo, here = us.Mechanism.memoised, ma.generic_orders_here
    with issue23_start():
        us.Mechanism.memoised = lambda self: contextlib.nullcontext()
        ma.generic_orders_here = lambda mech, state, tol, freedoms=None: (
            sg.generic_platform(mech, state, tol), None)
        try:
            yield
        finally:
            us.Mechanism.memoised, ma.generic_orders_here = memo, here


@contextlib.contextmanager
def probes_always():
    """Today's analysis with the generic orders always from the nearby probes."""
    saved = ma.orders_at_bounds
    ma.orders_at_bounds = lambda *args: False
    try:
        yield
    finally:
        ma.orders_at_bounds = saved


def per_call(fn, states, repeat: int) -> float:
    """CPU seconds per call of ``fn(state)``, over ``repeat`` passes of ``states``."""
    t = time.process_time()
    for _ in range(repeat):
        for st in states:
            fn(st)
    return (time.process_time() - t) / (repeat * len(states))


def stage_times(fn, states, repeat: int) -> dict[str, float]:
    """Seconds per configuration in each of :data:`STAGES` (inclusive), and in total."""
    acc: dict[str, float] = collections.defaultdict(float)
    saved = {name: getattr(ma, name) for name in STAGES if hasattr(ma, name)}

    def timed(name, f):
        def wrapper(*args, **kwargs):
            t = time.process_time()
            try:
                return f(*args, **kwargs)
            finally:
                acc[name] += time.process_time() - t
        return wrapper

    for name, f in saved.items():
        setattr(ma, name, timed(name, f))
    try:
        total = per_call(fn, states, repeat)
    finally:
        for name, f in saved.items():
            setattr(ma, name, f)
    n = repeat * len(states)
    out = {name: acc[name] / n for name in saved}
    out["rest"] = total - sum(out.values())
    out["total"] = total
    return out


def main() -> int:
    """Run the benchmark; returns the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=4, help="passes over the states per round")
    ap.add_argument("--batch", type=int, default=1000, help="N of the analyse_many batch")
    ap.add_argument("--stages", action="store_true", help="print the per-stage breakdown")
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

    checked = states
    now = [analyse(st).to_dict() for st in checked]  # warm-up (and numba's cache)
    with issue23_start():
        start = [analyse(st).to_dict() for st in checked]
    with before_issue23():
        before = [analyse(st).to_dict() for st in checked]
    with probes_always():
        probed = [analyse(st).to_dict() for st in checked]
    with round_off_shortcuts_off():
        exact = [analyse(st).to_dict() for st in checked]
    us.analyse_many(mech, batch[:2])
    us.analyse_many(mech, batch)  # the compiled kernels load on the first large batch
    times: dict[str, list[float]] = {"before": [], "start": [], "now": [], "many1": [],
                                     "manyN": []}
    for _ in range(rounds):
        with before_issue23():
            times["before"].append(per_call(analyse, states, repeat))
        with issue23_start():
            times["start"].append(per_call(analyse, states, repeat))
        times["now"].append(per_call(analyse, states, repeat))
        times["many1"].append(per_call(lambda st: us.analyse_many(mech, st.q[None]), states,
                                       repeat))
        t = time.process_time()
        us.analyse_many(mech, batch)
        times["manyN"].append((time.process_time() - t) / n_batch)
    med = {k: statistics.median(v) for k, v in times.items()}

    def ratio(a: str, b: str) -> str:
        r = [x / y for x, y in zip(times[a], times[b], strict=True)]
        return (f"{a}/{b} {statistics.median(r):.2f}x (rounds {min(r):.2f}x .."
                f" {max(r):.2f}x)")

    print(f"3-RPS, us.analyse(finite=False), {len(states)} configurations, {rounds} rounds"
          f" x {repeat} passes (medians of CPU time):")
    print(f"  before issue 23:            {med['before'] * 1e3:8.2f} ms/configuration")
    print(f"  issue 23 start (baseline):  {med['start'] * 1e3:8.2f} ms/configuration")
    print(f"  now:                        {med['now'] * 1e3:8.2f} ms/configuration"
          f"  {ratio('start', 'now')}; {ratio('before', 'now')}")
    print(f"  analyse_many, N=1:          {med['many1'] * 1e3:8.2f} ms/configuration"
          f"  before/many1 {med['before'] / med['many1']:.1f}x")
    print(f"  analyse_many, N={n_batch}:{' ' * max(0, 9 - len(str(n_batch)))}"
          f"{med['manyN'] * 1e3:8.3f} ms/configuration"
          f"  before/manyN {med['before'] / med['manyN']:.0f}x")
    if args.stages:
        with issue23_start():
            at_start = stage_times(analyse, states, repeat)
        at_now = stage_times(analyse, states, repeat)
        print("  stages (µs per configuration, inclusive):   start      now")
        for name in at_now:
            print(f"    {name:<40s} {at_start.get(name, 0.0) * 1e6:8.0f} {at_now[name] * 1e6:8.0f}")
    others = {"probes always": probed, "round-off shortcuts off": exact, "start": start,
              "before": before}
    diff = [line for other in others.values() for line in differences(now, other, ROUND_OFF)]
    print(f"  JSON of now against {', '.join(others)} ({len(checked)} configurations): same"
          f" decisions, floats within {ROUND_OFF:g}: {not diff}; largest difference"
          f" {max(largest_difference(now, o) for o in others.values()):.1e};"
          f" bit-identical: {all(now == o for o in others.values())}")
    for line in diff[:10]:
        print(f"    {line}")
    return 0 if not diff else 1


if __name__ == "__main__":
    raise SystemExit(main())
