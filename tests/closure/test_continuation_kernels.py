"""Tests of urdfscrew.closure.continuation_kernels: the compiled continuation assembles alike.

The reference is Continuation.follow's per-sample chord Newton through Pinocchio's bindings
(compiled=False); the compiled loop computes its own forward kinematics, loop residuals and
Jacobians, so these are checked against Pinocchio's closure equations first, then whole runs
of samples against the reference: the same samples assembled, the same ones failed, the same
q to the closure tolerance (both stop anywhere below tol x L, so q agree to about that over
the closure's smallest singular value), every q closing its loops and holding its actuators.
"""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.closure import continuation_kernels as ck
from urdfscrew.closure.continuation import Continuation
from urdfscrew.closure.equations import ASSEMBLY_TOL, closure_equations

pytestmark = pytest.mark.skipif(not ck.available(), reason="numba (the fast extra) is missing")


@pytest.mark.parametrize("name", ["3rps", "6ups", "3upu", "3rpr", "rdelta", "agileeye",
                                  "fivebar", "parallelogram"])
def test_residual_and_jacobian_are_those_of_the_closure_equations(name):
    from urdfscrew.closure import continuation_kernels_numba as kn

    mech = us.load(name)
    t = ck.continuation_tables(mech)
    assert t is not None
    rng = np.random.default_rng(7)
    for scale in (0.05, 1.0, 3.0):  # large relative rotations too (log3 near pi)
        q = mech.reference_q() + scale * rng.uniform(-1.0, 1.0, mech.model.nq)
        r, jac = kn.closure_at(q, *t[:21], float(mech.length), t.m, mech.model.nv)
        eq = closure_equations(mech, q)
        np.testing.assert_allclose(r, eq.residual, rtol=0, atol=1e-12 * mech.length)
        scale_j = max(1.0, float(np.abs(eq.jacobian).max()))
        np.testing.assert_allclose(jac, eq.jacobian, rtol=0, atol=1e-9 * scale_j)


def issue_path(n: int, amplitude: float = 0.1) -> np.ndarray:
    """The curved 3-RPS path of issue 26: P_i(t) = a (sin(2 pi t + 2 pi i/3) - sin(2 pi i/3))."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    phase = 2.0 * np.pi * np.arange(3)[None, :] / 3.0
    return amplitude * (np.sin(2.0 * np.pi * t + phase) - np.sin(phase))


def straight(mech, n: int, end) -> np.ndarray:
    return np.linspace(0.0, 1.0, n)[:, None] * np.asarray(end, dtype=float)[None, :]


CASES = {
    "3rps straight": ("3rps", lambda m: straight(m, 48, [0.03, -0.02, 0.01])),
    "6ups straight": ("6ups", lambda m: straight(m, 32, 0.02 * np.cos(np.arange(6)))),
    # the issue's path leaves the reachable set twice (folds at t = 0.139 and 0.671)
    "3rps curved": ("3rps", lambda m: issue_path(30)),
    "3rps curved, inside": ("3rps", lambda m: issue_path(64, 0.03)),
    # the README's 3-PRS path through its fold: the last 8 of 21 samples fail
    "3prs fold": ("3prs", lambda m: straight(m, 21, [-0.15, 0.0, 0.0])),
}


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("secant", [True, False])
def test_compiled_and_reference_assemble_alike(case, secant):
    name, values_of = CASES[case]
    mech = us.load(name)
    values = values_of(mech)
    guess = mech.reference_q()
    ref = Continuation(mech, "actuators", mech.actuators).follow(values, guess, secant,
                                                                 compiled=False)
    run = Continuation(mech, "actuators", mech.actuators).follow(values, guess, secant,
                                                                 compiled=True)
    assert run.compiled and not ref.compiled
    assert sorted(run.errors) == sorted(ref.errors)
    np.testing.assert_array_equal(run.ok, ref.ok)
    if case in ("3rps curved", "3prs fold"):
        assert run.errors  # the failures are part of what is compared
    ok = run.ok
    np.testing.assert_allclose(run.q[ok], ref.q[ok], rtol=0, atol=1e-8)
    np.testing.assert_allclose(run.platform_pose[ok], ref.platform_pose[ok], rtol=0, atol=1e-8)
    idx = [mech.model.joints[mech.model.getJointId(a)].idx_q for a in mech.actuators]
    for i in np.flatnonzero(ok):
        r = closure_equations(mech, run.q[i], jacobian=False).residual
        assert np.abs(r).max() <= ASSEMBLY_TOL * mech.length
        np.testing.assert_array_equal(run.q[i, idx], values[i])
        np.testing.assert_allclose(run.platform_pose[i], mech.platform_xyzrpy(run.q[i]),
                                   rtol=0, atol=1e-12)


@pytest.mark.parametrize("compiled", [True, False])
def test_runs_without_poses_assemble_the_same_configurations(compiled):
    # poses=False only leaves the platform poses out: the same samples, iteration and errors
    # (the issue's path fails past its folds), also when one continuation runs again after
    # reset() (its compiled arguments kept) as a fresh one would
    mech = us.load("3rps")
    values, guess = issue_path(30), mech.reference_q()
    ref = Continuation(mech, "actuators", mech.actuators).follow(values, guess,
                                                                 compiled=compiled)
    cont = Continuation(mech, "actuators", mech.actuators)
    for _ in range(2):
        cont.reset()
        run = cont.follow(values, guess, compiled=compiled, poses=False)
        assert run.platform_pose is None and ref.platform_pose is not None
        assert run.compiled == compiled and run.errors == ref.errors and ref.errors
        np.testing.assert_array_equal(run.q, ref.q)


def test_q_paths_close_the_loops_nearest_each_q():
    mech = us.load("3rpr")
    rng = np.random.default_rng(3)
    start = mech.reference_q()
    qs = start[None, :] + 0.02 * np.linspace(0, 1, 24)[:, None] * rng.normal(size=start.size)
    ref = Continuation(mech, "q").follow(qs, start, compiled=False)
    run = Continuation(mech, "q").follow(qs, start, compiled=True)
    assert run.compiled and not run.errors and not ref.errors
    np.testing.assert_allclose(run.q, ref.q, rtol=0, atol=1e-8)


def test_follow_picks_the_compiled_loop_by_the_rule():
    mech = us.load("3rps")
    values = straight(mech, 20, [0.01, 0.0, 0.0])
    cont = Continuation(mech, "actuators", mech.actuators)
    assert cont.follow(values, mech.reference_q()).compiled  # 20 samples: compiled
    assert not cont.follow(values[:3], mech.reference_q()).compiled  # too few to compile
    pose = Continuation(mech, "pose")  # pose goals: the reference
    assert not ck.compiled_for(pose, 1000, force=True)


def test_the_cache_state_is_known_once_compiled():
    assert ck.available()
    assert ck.kernels_cached() is True


@pytest.mark.parametrize(("name", "args", "values"), [
    ("fourbar", {"rocker": "0.1"}, [np.pi - 1.0]),  # out of reach (tests/closure/test_closing)
    ("fourbar", {"rocker": "0.1"}, [0.5]),
    ("3rps", None, [0.1, -0.1, 0.05]),
    ("3rps", None, [0.3, -0.3, 0.3]),  # past its folds
    ("6ups", None, list(0.05 * np.sin(np.arange(6)))),
    ("3prs", None, [-0.15, 0.0, 0.0]),  # past the fold of models/3prs/README.md
])
def test_the_compiled_damped_newton_closes_as_the_reference(name, args, values):
    # close_loops(compiled=True) runs the same iteration in the kernel: the same outcome from
    # the same guess, q to the closure tolerance, and a failure naming the same loop.
    from urdfscrew.closure.assembly import hold_actuators
    from urdfscrew.closure.closing import close_loops
    from urdfscrew.errors import AssemblyError

    mech = us.load(name, args=args)
    q0 = mech.reference_q()
    held = hold_actuators(mech, dict(zip(mech.actuators, values, strict=True)), q0)
    q0 = mech.apply_mimic(q0)
    red, thresh = mech.rate_reduction(held), ASSEMBLY_TOL * mech.length
    out = []
    for compiled in (False, True):
        try:
            out.append(close_loops(mech, q0.copy(), red, thresh, 100, compiled=compiled))
        except AssemblyError as exc:
            out.append(exc)
    ref, run = out
    assert type(run) is type(ref)
    if isinstance(ref, AssemblyError):
        # every loop's residual alike (the worst may be a tie: the 3-PRS's S2 and S3 are
        # symmetric past its fold, and round-off names one or the other)
        assert run.residuals.keys() == ref.residuals.keys()
        for loop, r in ref.residuals.items():
            assert run.residuals[loop] == pytest.approx(r, rel=1e-3, abs=1e-12), loop
        assert abs(run.iterations - ref.iterations) <= 2
    else:
        assert run.residual <= thresh and run.iterations == ref.iterations
        np.testing.assert_allclose(run.q, ref.q, rtol=0, atol=1e-8)
