"""Benchmark: workspace-map throughput, serial against local processes and Dask, in one run.

On a 3-RPS actuator grid (``P1 P2 P3``, each from -0.05 to 0.05: all of it reachable) it
measures the cells per second of the map's cells (assembly by continuation and batched
analysis; boundary points off, as their cost depends on the singularities met, not the grid):

1. serial, in this process;
2. ``workers=2``: two forked processes;
3. a 2-worker Dask ``LocalCluster`` (processes, one thread each), cluster start-up excluded;

then the Dask overhead against the local pool, ``(t_dask − t_pool) / t_pool`` (target ≤ 25 %),
and checks that the three maps are identical. ``--million`` adds a 10^6-cell map (two local
processes, kept in a .npz) and reports the peak resident memory of the process that holds the
map and of the largest worker (target: under 1 GB). Ratios come from the same run, so a noisy
shared machine affects every side alike.

Then the **phases**, serial, with boundary points on: the cell phase (assembly and analysis)
and the boundary phase (the search of the grid's edges), each as cells/s and µs per cell of
process CPU time (the machine is shared), and their ratio (target: boundaries / cells <= 1): the
boundary phase from the cells' end to the search's last progress report (the lines to search
chosen, then searched; the code before issue 26 had no such report: then all after the cells),
the finish (the cells' platform poses, the result) apart, and each phase's stages
(:data:`STAGES`, µs per cell); on
the same 3-RPS grid and on the README's 3-RPR pose map (``x, y`` in [-0.3, 0.3] at yaw 0.3,
40 × 40), now and for the code before issue 26's map work (:data:`BASELINE`, extracted with
``git archive`` and run in a subprocess in the same run; ``--no-baseline`` skips it). Each
phase run first makes a small map of its case, large enough that its batches load the compiled
kernels (numba's import and cache load, about a second, is not a phase's cost). Each
measurement runs ``--repeat`` times (default 3), interleaved with the baseline's, and each phase
is reported from its least-disturbed run (a shared machine only ever slows a run down: the
3-RPR ratio of one code read 0.60 to 1.31 over single runs of one session), with every run's
own ratio beside it.

Beside the 3-RPS cell phase, the same process times a 3-RPS **sweep** (N = 10^4, the path of
``benchmarks/sweep.py``, kernels warm; twice before the map and twice after it, the median of
the four in process CPU time) and prints the cell phase's µs per cell over the sweep's µs per
sample (target: cells / sweep sample <= 1: a map's configuration costs no more than a sweep's).

One BLAS thread (as ``benchmarks/analyse.py``; a caller's setting is kept): on a loaded
machine OpenBLAS's threads make a mid-sized SVD (the 3-RPR's 54 × 51 velocity closure in each
boundary point's analysis: 0.43 ms alone) take 1.5 to 70 ms of CPU time, which turned the
3-RPR boundaries / cells ratio into noise (0.9 to 4.9 between runs of the same code).

Usage::

    python benchmarks/map.py            # 47^3 = 103 823 cells
    python benchmarks/map.py --quick    # 6^3 cells (used by the tests so the script cannot rot)
    python benchmarks/map.py --million  # also the 10^6-cell map's memory
    python benchmarks/map.py --phases-only  # only the phases (now and baseline)
    python benchmarks/map.py --phases-only --repeat 5  # each phase the least of 5 runs
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import urdfscrew as us  # noqa: E402


def peak_mb(who: int = resource.RUSAGE_SELF) -> float:
    """Peak resident memory (MB) of this process or of its largest waited-for child."""
    return resource.getrusage(who).ru_maxrss / 1024.0


def axes(n: int) -> list[str]:
    return [f"P{i}=-0.05:0.05:{n}" for i in (1, 2, 3)]


def timed(label: str, mech, n: int, **kwargs):
    t0 = time.perf_counter()
    m = us.workspace_map(mech, axes(n), over="actuators", boundaries=False, **kwargs)
    dt = time.perf_counter() - t0
    cells = n ** 3
    print(f"  {label:<22} {cells} cells in {dt:8.2f} s: {cells / dt:9.1f} cells/s"
          f" ({int(np.asarray(m.reachable).sum())} reachable)")
    return m, dt


#: The commit before issue 26's map work (the baseline of the phases).
BASELINE = "29d1f938699c5e2f6ba67cfd285801e4672e72a1"

PHASES_SCRIPT = r"""
import importlib.util, json, sys, time
import numpy as np
import urdfscrew as us
case, n, sweep_py, n_sweep = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
if case == "3rps":
    mech = us.load("3rps")
    axes, kw = [f"P{i}=-0.05:0.05:{n}" for i in (1, 2, 3)], {"over": "actuators"}
    small = [f"P{i}=-0.05:0.05:4" for i in (1, 2, 3)]
else:
    mech = us.load("3rpr", {"actuation": "P"})
    axes = [f"x=-0.3:0.3:{n}", f"y=-0.3:0.3:{n}"]
    kw = {"over": "pose", "fixed": {"yaw": 0.3}}
    small = ["x=-0.3:0.3:5", "y=-0.3:0.3:5"]
# compiled kernels warm: chunks of at least 16 cells (a 3^3 grid's are lines of 3 x 3 = 9,
# too few: the batched gather's kernels then loaded in the cell phase timed, ~0.1 s)
us.workspace_map(mech, small, **kw)
sweeps = []
if n_sweep:  # benchmarks/sweep.py's path and warm-up
    spec = importlib.util.spec_from_file_location("sweep_benchmark", sweep_py)
    sweep_benchmark = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(sweep_benchmark)
    path = sweep_benchmark.actuator_path(mech, n_sweep)
    us.sweep(mech, sweep_benchmark.actuator_path(mech, 64))

def sweep_cpu():
    t = time.process_time()
    us.sweep(mech, path)
    sweeps.append((time.process_time() - t) / n_sweep)

for _ in range(2 if n_sweep else 0):
    sweep_cpu()
cells = int(np.prod([int(a.rsplit(":", 1)[1]) for a in axes]))
mark = {}
# the stages: CPU time of the outermost stage call (one whose caller is in no stage), so
# that what a stage calls is its own; what no stage holds is "other"
import urdfscrew.analysis.mechanism_analysis as ma
import urdfscrew.batch.plan as bp
import urdfscrew.closure.continuation as cc
spent, depth, undo = {}, [0], []

def wrap(owner, attr, stage):
    f = getattr(owner, attr, None)
    if f is None:  # code without it (the baseline)
        return

    def timed(*a, **k):
        if depth[0]:
            return f(*a, **k)
        depth[0], t = 1, time.process_time()
        try:
            return f(*a, **k)
        finally:
            spent[stage] = spent.get(stage, 0.0) + time.process_time() - t
            depth[0] = 0

    setattr(owner, attr, timed)
    undo.append((owner, attr, f))

for owner, attr, stage in ((cc.Continuation, "follow", "assembly"),
                           (cc.Continuation, "follow_runs", "assembly"),
                           (cc.Continuation, "solve", "assembly"),
                           (bp.BatchPlan, "analyse", "batch analysis"),
                           (ma, "_analyse", "point analyses"),
                           (ma, "_singularity", "point analyses")):
    wrap(owner, attr, stage)

def progress(done, total):
    now = time.process_time()
    if "cells" not in mark:
        if done == cells and total == cells:
            mark["cells"], mark["s_cells"] = now, dict(spent)
        return
    if done == 0 and "b0" not in mark:  # the boundary search starts (counted in lines)
        mark["b0"] = now
    mark["b1"], mark["s_b1"] = now, dict(spent)

t0 = time.process_time()
m = us.workspace_map(mech, axes, progress=progress, **kw)
t1 = time.process_time()
for owner, attr, f in undo:
    setattr(owner, attr, f)
for _ in range(2 if n_sweep else 0):
    sweep_cpu()
tc = mark.get("cells", t1)
if "b0" in mark:  # the search (its lines chosen, then searched) to its last progress
    tb, tf = mark["b1"] - tc, t1 - mark["b1"]
else:  # no progress of the search (none to search, or code before it had one)
    tb, tf = t1 - tc, 0.0
print(json.dumps({"cells": cells, "t_cells": tc - t0, "t_boundaries": tb, "t_finish": tf,
                  "points": len(m.boundaries), "reachable": int(np.asarray(m.reachable).sum()),
                  "sweep_sample": float(np.median(sweeps)) if sweeps else None,
                  "n_sweep": n_sweep, "stages_cells": mark.get("s_cells", dict(spent)),
                  "stages_boundaries": {k: v - mark.get("s_cells", {}).get(k, 0.0)
                                        for k, v in mark.get("s_b1", {}).items()}}))
"""

#: The stages of the phases (process CPU time of each, the rest of a phase is "other"):
#: assembly (the continuation: the cells' lines, the refinements' points, with their robust
#: fallbacks), the batched analysis (cells, refinement rounds), the analyses of the points
#: found (their descriptions: the singularity of each, ``singularity_at``; in older code a
#: full ``analyse``).
STAGES = ("assembly", "batch analysis", "point analyses")

#: Samples of the 3-RPS sweep timed beside the map's cell phase (``--quick``: 1 000).
SWEEP_N = 10_000


def phases(case: str, n: int, src: str | None, n_sweep: int = 0) -> dict | None:
    """The phases of one serial map with boundaries, run on ``src`` (None: this tree).

    ``n_sweep``: also the CPU time per sample of a sweep of that many samples (0: none).
    """
    import json
    import subprocess

    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    sweep_py = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sweep.py")
    res = subprocess.run([sys.executable, "-c", PHASES_SCRIPT, case, str(n), sweep_py,
                          str(n_sweep)],
                         capture_output=True, text=True, env=env, timeout=7200)
    if res.returncode:
        print(f"  {case}: failed ({(res.stderr.strip().splitlines() or ['?'])[-1]})")
        return None
    return json.loads(res.stdout.strip().splitlines()[-1])


def baseline_source(d: str) -> str | None:
    """The baseline's ``src`` folder, extracted into ``d`` (None without git or the commit)."""
    import subprocess

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    arch = subprocess.run(["git", "-C", root, "archive", BASELINE, "src", "models"],
                          capture_output=True)
    if arch.returncode:
        return None
    subprocess.run(["tar", "-x", "-C", d], input=arch.stdout, check=True)
    return os.path.join(d, "src")


def fastest(runs: list[dict]) -> dict:
    """One phases record from several runs of the same code: each phase's least-disturbed run.

    The cell phase, its stages and the sweep from the run with the smallest cell time; the
    boundary phase and its stages from the run with the smallest boundary time (on a shared
    machine a run is only ever slowed down: the minimum is the cost, as ``timeit`` reports);
    ``ratios``: every run's own boundaries / cells.
    """
    c = min(runs, key=lambda r: r["t_cells"])
    b = min(runs, key=lambda r: r["t_boundaries"])
    out = dict(c)
    out.update(t_boundaries=b["t_boundaries"], stages_boundaries=b["stages_boundaries"],
               t_finish=min(r["t_finish"] for r in runs),
               ratios=[r["t_boundaries"] / r["t_cells"] for r in runs])
    return out


def show_phases(cases: list[tuple[str, int]], baseline: bool, n_sweep: int = SWEEP_N,
                repeat: int = 1) -> None:
    print("phases, serial, boundary points on (process CPU time; cells/s and µs per cell of"
          " each phase; boundaries / cells: the boundary phase's time over the cells'"
          + (f"; each phase the least of {repeat} runs, interleaved with the baseline's, and"
             " every run's own ratio" if repeat > 1 else "") + "):")
    with tempfile.TemporaryDirectory() as d:
        base = baseline_source(d) if baseline else None
        if baseline and base is None:
            print(f"  baseline {BASELINE[:10]}: not available (git archive failed)")
        for case, n in cases:
            ns = n_sweep if case == "3rps" else 0
            sources = [("now", None)]
            if base is not None:
                sources.append((f"baseline {BASELINE[:7]}", base))
            got: dict[str, list[dict]] = {label: [] for label, _ in sources}
            for _ in range(repeat):
                for label, src in sources:
                    r = phases(case, n, src, ns)
                    if r is not None:
                        got[label].append(r)
            runs = [(label, fastest(rs)) for label, rs in got.items() if rs]
            for label, r in runs:
                c = r["cells"]
                tb = max(r["t_boundaries"], 1e-9)
                each = (" (runs: " + ", ".join(f"{x:.2f}" for x in r["ratios"]) + ")"
                        if len(r["ratios"]) > 1 else "")
                print(f"  {case} {c} cells, {label:<17} cells {r['t_cells']:8.2f} s"
                      f" ({c / r['t_cells']:8.1f} cells/s, {1e6 * r['t_cells'] / c:7.0f} µs),"
                      f" boundaries {tb:8.2f} s ({c / tb:8.1f} cells/s,"
                      f" {1e6 * tb / c:7.0f} µs), boundaries / cells {tb / r['t_cells']:5.2f}"
                      f"{each}, finish {r['t_finish']:5.2f} s, whole map"
                      f" {c / (r['t_cells'] + tb + r['t_finish']):8.1f} cells/s;"
                      f" {r['points']} points, {r['reachable']} reachable")
                text = []
                for phase, total in (("cells", r["t_cells"]), ("boundaries", tb)):
                    st = r.get(f"stages_{phase}", {})
                    parts = [f"{k} {1e6 * st[k] / c:.1f}" for k in STAGES if k in st]
                    parts.append(f"other {1e6 * (total - sum(st.values())) / c:.1f}")
                    text.append(f"{phase}: " + ", ".join(parts))
                print(f"  {case} {'':<{len(str(c)) + 6}} {label:<17} stages (µs per cell): "
                      + "; ".join(text))
                if r.get("sweep_sample"):
                    us_cell, us_sample = 1e6 * r["t_cells"] / c, 1e6 * r["sweep_sample"]
                    print(f"  {case} {'':<{len(str(c)) + 6}} {label:<17} sweep N={r['n_sweep']}"
                          f" {us_sample:7.1f} µs a sample (same process, median of 4),"
                          f" map cells {us_cell:7.1f} µs a cell:"
                          f" cells / sweep sample {us_cell / us_sample:5.2f} (target <= 1)")


def same(a, b) -> bool:
    return all(np.array_equal(np.asarray(x), np.asarray(b.arrays()[k]), equal_nan=True)
               for k, x in a.arrays().items())


MEMORY_SCRIPT = r"""
import json, resource, sys, tempfile, os
import numpy as np
import urdfscrew as us
from urdfscrew.maps.storage import ARRAYS, open_store
from dataclasses import replace
small = us.load_map(sys.argv[1])
reps = [-(-100 // n) for n in small.shape]
big = {k: np.tile(np.asarray(getattr(small, k)), reps + [1] * (k == "q"))[
    (slice(0, 100),) * 3] for k in (*ARRAYS, "q")}
axes = tuple(replace(a, n=100) for a in small.axes)
m = replace(small, axes=axes, **big)
with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "m.npz")
    store = open_store(out, {"benchmark": 1})
    store.finish(m.keys({"benchmark": 1}))
    back = us.load_map(out)
    size = os.path.getsize(out)
print(json.dumps({"cells": int(np.asarray(back.reachable).size), "file_mb": size / 2**20,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}))
"""


def million_cell_memory(small) -> str:
    """Peak memory of a process holding, writing and reading back a 10^6-cell map.

    The map's arrays are the measured map's, tiled to 100^3 cells (the memory of a map does not
    depend on how its cells were computed; computing 10^6 cells is the --million run).
    """
    import json
    import subprocess

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "small.npz")
        from urdfscrew.maps.storage import open_store

        store = open_store(path, {"benchmark": 0})
        store.finish(small.keys({"benchmark": 0}))
        res = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT, path], capture_output=True,
                             text=True, timeout=600)
    if res.returncode:
        return f"10^6-cell map memory: failed ({res.stderr.strip().splitlines()[-1]})"
    got = json.loads(res.stdout)
    return (f"10^6-cell map held, written to .npz and read back: peak resident memory"
            f" {got['peak_mb']:.0f} MB (target < 1024 MB), {got['cells']} cells,"
            f" file {got['file_mb']:.0f} MB")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a 6^3 grid")
    ap.add_argument("--million", action="store_true", help="also a 10^6-cell map's memory")
    ap.add_argument("--no-baseline", action="store_true", help="phases without the baseline")
    ap.add_argument("--phases-only", action="store_true", help="only the phases")
    ap.add_argument("--repeat", type=int, default=None,
                    help="runs of each phase measurement, the least taken (default 3; --quick 1)")
    args = ap.parse_args(argv)
    repeat = args.repeat if args.repeat is not None else (1 if args.quick else 3)
    if repeat < 1:
        ap.error("--repeat must be at least 1")
    n = 6 if args.quick else 47
    cases = [("3rps", n), ("3rpr", 6 if args.quick else 40)]
    n_sweep = 1000 if args.quick else SWEEP_N
    if args.phases_only:
        show_phases(cases, not args.no_baseline, n_sweep, repeat)
        return 0
    mech = us.load("3rps")
    print(f"3rps actuator map, grid {n}^3 = {n ** 3} cells (boundary points off)")
    serial, t_serial = timed("serial", mech, n)
    pool, t_pool = timed("workers=2", mech, n, workers=2)
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("  dask: not installed (pip install 'urdfscrew[dask]')")
        return 0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        dask, t_dask = timed("dask LocalCluster(2)", mech, n, executor=client)
    overhead = (t_dask - t_pool) / t_pool
    agree = same(serial, pool) and same(serial, dask)
    print(f"  speed-up workers=2 / serial: {t_serial / t_pool:.2f}x;"
          f" dask overhead vs workers=2: {100 * overhead:+.1f} % (target <= 25 %);"
          f" identical arrays: {agree}")
    print(f"  peak resident memory: {peak_mb():.0f} MB here")
    show_phases(cases, not (args.no_baseline or args.quick), n_sweep, repeat)
    print("  " + million_cell_memory(serial))
    if args.million:
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "m.npz")
            t0 = time.perf_counter()
            m = us.workspace_map(mech, axes(100), over="actuators", boundaries=False,
                                 workers=2, out=out)
            dt = time.perf_counter() - t0
            print(f"  10^6 cells (workers=2, .npz): {dt:.0f} s, {1e6 / dt:.1f} cells/s;"
                  f" peak resident memory {peak_mb():.0f} MB (map holder),"
                  f" {peak_mb(resource.RUSAGE_CHILDREN):.0f} MB (largest worker);"
                  f" file {os.path.getsize(out) / 2**20:.0f} MB;"
                  f" {int(np.asarray(m.reachable).sum())} reachable")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
