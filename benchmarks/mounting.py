"""Benchmark: mounting mechanisms drawn unassembled, against a naive baseline, in one run.

The mechanisms are the test fixtures (tests/reader_fixtures.py) written in the
example-parallel-robots format, open at their neutral configuration: a 5-bar, a Delta-like, a
spherical 3-RRR, and ``many_legs`` (two Delta-like and six 5-bars on one base: 72 velocity
coordinates, 16 closures). For each it times

1. :func:`urdfscrew.closure.mounting.mount` (homotopy from the drawing, restarts),
2. a naive baseline written plainly here: ``scipy.optimize.least_squares`` on the stacked
   closure residual from the drawing (finite-difference Jacobian),

and prints both times, their ratio, each closure residual and each distance from the drawing
``‖q ⊖ q₀‖`` (a mounting should stay near the drawing). Ratios are measured in the same run.

Usage::

    python benchmarks/mounting.py           # every mechanism, 3 repetitions
    python benchmarks/mounting.py --quick   # 5-bar and many_legs once (used by the tests)
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import tempfile
import time

import numpy as np
import pinocchio as pin
import scipy.optimize

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

import reader_fixtures as fx  # noqa: E402
import urdfscrew as us  # noqa: E402
from urdfscrew.closure.equations import closure_residual  # noqa: E402
from urdfscrew.closure.mounting import mount  # noqa: E402


def load(spec: fx.Mech, folder: pathlib.Path) -> us.Mechanism:
    files = fx.write(folder / spec.name, fx.epr_files(spec))
    return us.load(str(files["robot.urdf"]), platform=spec.platform)


def baseline(mech: us.Mechanism) -> tuple[np.ndarray, float]:
    """scipy least squares over the free joint velocities, from the drawing."""
    q0 = mech.reference_q()
    red = mech.rate_reduction()

    def fun(x):
        return closure_residual(mech, mech.apply_mimic(pin.integrate(mech.model, q0, red @ x)))

    sol = scipy.optimize.least_squares(fun, np.zeros(red.shape[1]), xtol=1e-15, ftol=1e-15,
                                       gtol=1e-15, max_nfev=200 * red.shape[1])
    q = mech.apply_mimic(pin.integrate(mech.model, q0, red @ sol.x))
    return q, float(np.abs(fun(sol.x)).max())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    specs = [fx.five_bar(), fx.many_legs()] if args.quick else [
        fx.five_bar(), fx.delta(), fx.spherical_3rrr(), fx.many_legs()]
    reps = 1 if args.quick else 3
    with tempfile.TemporaryDirectory() as tmp:
        for spec in specs:
            t_mount, t_base = [], []
            for _ in range(reps):
                mech = load(spec, pathlib.Path(tmp))
                q0 = mech.reference_q()
                t = time.perf_counter()
                state, info = mount(mech)
                t_mount.append(time.perf_counter() - t)
                mech = load(spec, pathlib.Path(tmp))
                t = time.perf_counter()
                qb, rb = baseline(mech)
                t_base.append(time.perf_counter() - t)
            db = float(np.linalg.norm(pin.difference(mech.model, q0, qb)))
            tm, tb = min(t_mount), min(t_base)
            print(f"{spec.name}: nv={mech.model.nv} closures={len(mech.loop_joints)}"
                  f" mount {tm:.3f}s residual {state.residual:.1e} distance {info.distance:.3f}"
                  f" | baseline {tb:.3f}s residual {rb:.1e} distance {db:.3f}"
                  f" | baseline/mount {tb / tm:.1f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
