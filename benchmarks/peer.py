"""Benchmark: urdfscrew's whole sweep against toolbox-parallel-robots' closure alone, one process.

The peer (``pip install toolbox-parallel-robots casadi qpsolvers``; never a dependency of
urdfscrew or of its tests) closes the loops of the same Pinocchio model of the bundled 3-RPS
with ``closedLoopForwardKinematicsScipy`` (SLSQP: the closest configuration to the previous one
that closes the loops with the motors at their targets), sample after sample, each warm-started
from the last, along the actuator path of issue 26, ``P_i(t) = a (sin(2πt + 2πi/3) −
sin(2πi/3))``. urdfscrew runs its whole sweep (assembly, the batched analysis of every sample,
events) on the same targets. Interleaved rounds (``--rounds``): each round times the peer, then
the sweep; the ratio printed is the median of the per-round ratios (peer time per target over
ours), with its range.

Two amplitudes: the issue's ``a = 0.1``, which leaves the reachable set twice (folds at t =
0.139 and 0.671; there urdfscrew reports the samples as not assembled, after a robust assembly
that fails, while the peer's SLSQP returns a point that does not close the loops), and ``a =
0.03``, inside it. Where both assembled a sample, their platform poses are compared.

The peer imports ``pinocchio.casadi``, absent from the ``pin`` 4.1 wheel; it is stubbed here
(an empty module whose ``Model`` nothing is an instance of), only for this script: the Scipy
path does not use CasADi. Its ``q_prec == []`` test fails on an array (NumPy cannot broadcast
against an empty list), so the previous q is passed as an array that is unequal to a list.

Usage::

    python benchmarks/peer.py              # 2 000 targets, 3 rounds
    python benchmarks/peer.py --n 500 --rounds 1
    python benchmarks/peer.py --amplitudes 0.03   # inside the reachable set only
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import time
import types

import numpy as np
import pinocchio as pin

import urdfscrew as us

#: A target counts as closed by the peer when its loop residual is at most this (length units).
PEER_CLOSED = 1e-6


def stub_pinocchio_casadi() -> None:
    """Make ``from pinocchio import casadi`` import (the pin wheel has no CasADi bindings)."""
    if "pinocchio.casadi" in sys.modules:
        return
    stub = types.ModuleType("pinocchio.casadi")
    stub.Model = type("Model", (), {})  # isinstance(model, pin.casadi.Model) is False
    sys.modules["pinocchio.casadi"] = stub
    pin.casadi = stub


class PreviousQ(np.ndarray):
    """A q the peer compares with ``[]`` (``q_prec == []`` fails on an array): not equal."""

    def __eq__(self, other):
        return False if isinstance(other, list) else super().__eq__(other)

    __hash__ = None


def issue_values(n: int, amplitude: float) -> tuple[np.ndarray, np.ndarray]:
    """``t`` (n,) and the 3-RPS actuator values (n, 3) of issue 26's path."""
    t = np.linspace(0.0, 1.0, n)
    phases = 2.0 * np.pi * np.arange(3) / 3.0
    return t, amplitude * (np.sin(2.0 * np.pi * t[:, None] + phases) - np.sin(phases))


def constraint_models(mech) -> list:
    """The 3-RPS's spherical loop joints as Pinocchio CONTACT_3D constraint models."""
    model = mech.model
    out = []
    for k, lj in enumerate(mech.loop_joints):
        if lj.type != "spherical":
            raise SystemExit(f"peer.py handles spherical loop joints, not {lj.type}")
        f1, f2 = (model.frames[f] for f in mech.loop_frame_ids(k))
        out.append(pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, f1.parentJoint,
                                            f1.placement, f2.parentJoint, f2.placement,
                                            pin.ReferenceFrame.LOCAL))
    return out


def peer_run(mech, values: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """The peer's closure of every target, in order: (s per target, q (n, nq), residuals)."""
    import toolbox_parallel_robots as tpr

    model = mech.model
    data = model.createData()
    cmodels = constraint_models(mech)
    cdatas = [c.createData() for c in cmodels]
    act = tpr.ActuationModel(model, list(mech.actuators))
    q = mech.reference_q()
    qs = np.empty((len(values), model.nq))
    res = np.empty(len(values))
    t0 = time.perf_counter()
    for i, v in enumerate(values):
        with contextlib.redirect_stdout(io.StringIO()):  # SLSQP's report of every solve
            q = tpr.closedLoopForwardKinematicsScipy(model, data, cmodels, cdatas, act,
                                                     q_mot_target=np.asarray(v),
                                                     q_prec=np.asarray(q).view(PreviousQ))
        qs[i] = q
    dt = (time.perf_counter() - t0) / len(values)
    for i in range(len(values)):
        res[i] = float(np.abs(tpr.constraintsResidual(model, data, cmodels, cdatas, qs[i],
                                                       True, pin)).max())
    return dt, qs, res


def ours(mech, t: np.ndarray, values: np.ndarray):
    """urdfscrew's whole sweep of the same targets: (s per target, the SweepResult)."""
    path = us.Path("actuators", t, values, tuple(mech.actuators))
    t0 = time.perf_counter()
    result = us.sweep(mech, path)
    return (time.perf_counter() - t0) / len(t), result


def compare(n: int, amplitude: float, rounds: int) -> None:
    mech = us.load("3rps")
    t, values = issue_values(n, amplitude)
    ours(mech, t[:64], values[:64])  # warm up: the compiled kernels load on first use
    peer_t, our_t = [], []
    for _ in range(rounds):
        dt, qs, res = peer_run(mech, values)
        peer_t.append(dt)
        dt, result = ours(mech, t, values)
        our_t.append(dt)
    ratios = np.array(peer_t) / np.array(our_t)
    both = ~np.isnan(result.q[:, 0]) & (res <= PEER_CLOSED)
    dev = max((float(np.abs(mech.platform_xyzrpy(qs[i]) - result.platform_pose[i]).max())
               for i in np.flatnonzero(both)), default=float("nan"))
    print(f"3rps path a={amplitude}, {n} targets: peer closure {1e3 * np.median(peer_t):.2f}"
          f" ms/target (closes {int((res <= PEER_CLOSED).sum())}, residual up to"
          f" {res.max():.2g}); urdfscrew whole sweep {1e3 * np.median(our_t):.3f} ms/target"
          f" (assembles {int((~np.isnan(result.q[:, 0])).sum())}); ratio peer/ours"
          f" {np.median(ratios):.1f}x ({ratios.min():.1f}-{ratios.max():.1f}); platform poses"
          f" where both closed agree to {dev:.1e}", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=2000, help="targets along the path")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (medians)")
    parser.add_argument("--amplitudes", type=float, nargs="+", default=[0.1, 0.03],
                        help="path amplitudes (default 0.1, the issue's, and 0.03; the peer"
                        " takes ~1 s a target beyond the folds of 0.1)")
    args = parser.parse_args(argv)
    stub_pinocchio_casadi()
    try:
        import toolbox_parallel_robots  # noqa: F401
    except ImportError as exc:
        print(f"the peer is not installed ({exc}): pip install toolbox-parallel-robots casadi"
              " qpsolvers", file=sys.stderr)
        return 1
    print(f"urdfscrew {us.__version__}, pinocchio {pin.__version__}, toolbox-parallel-robots"
          " closedLoopForwardKinematicsScipy", flush=True)
    for amplitude in args.amplitudes:
        compare(args.n, amplitude, max(1, args.rounds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
