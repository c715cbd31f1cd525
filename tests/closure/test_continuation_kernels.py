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


def alone(mech, kind, columns, values, bounds, guesses, compiled):
    """Each run by a fresh continuation of its own: the reference of follow_runs."""
    q = np.full((len(values), mech.model.nq), np.nan)
    errors = {}
    for r in range(len(bounds) - 1):
        a, b = bounds[r], bounds[r + 1]
        if a < b:
            run = Continuation(mech, kind, columns).follow(values[a:b], guesses[r],
                                                           compiled=compiled, poses=False)
            q[a:b] = run.q
            errors.update({a + i: m for i, m in run.errors.items()})
    return q, errors


@pytest.mark.parametrize("first_error_ends", [False, True])
def test_runs_followed_together_are_the_runs_followed_alone(first_error_ends):
    # one kernel call for several runs (a map's grid lines) must give each run exactly what
    # a fresh continuation gives it alone, failures included: the issue's path fails past
    # its folds (t = 0.139 and 0.671), so the runs cut from it start inside and outside the
    # reachable set, each from its own guess; one run is empty
    mech = us.load("3rps")
    values = issue_path(90)
    bounds = [0, 30, 30, 47, 90]
    guesses = [mech.reference_q(), mech.reference_q(), mech.reference_q() + 0.01,
               mech.reference_q()]
    ref_q, ref_errors = alone(mech, "actuators", mech.actuators, values, bounds, guesses, True)
    assert ref_errors and (~np.isnan(ref_q[:, 0])).any()
    cont = Continuation(mech, "actuators", mech.actuators)
    for _ in range(2):  # and again from the same continuation
        run = cont.follow_runs(values, np.array(bounds), np.array(guesses),
                               first_error_ends=first_error_ends)
        assert run.compiled
        if not first_error_ends:
            np.testing.assert_array_equal(run.q, ref_q)
            assert run.errors == ref_errors
            continue
        # a run's first failure ends it: its samples up to that one as alone, NaN after
        firsts = {}
        for i in sorted(ref_errors):
            r = int(np.searchsorted(bounds, i, side="right")) - 1
            firsts.setdefault(r, i)
        assert len(firsts) >= 2 and run.errors == {i: ref_errors[i] for i in firsts.values()}
        for r in range(len(bounds) - 1):
            a, b = bounds[r], bounds[r + 1]
            stop = firsts.get(r, b - 1) + 1
            np.testing.assert_array_equal(run.q[a:stop], ref_q[a:stop])
            assert np.isnan(run.q[stop:b]).all()


def test_runs_of_pose_samples_follow_the_reference_run_by_run():
    # a pose continuation has no compiled loop: follow_runs is then reset + follow per run
    mech = us.load("3rpr", {"actuation": "P"})
    q0 = mech.assemble().q
    x0, y0, yaw0 = (mech.platform_xyzrpy(q0)[i] for i in (0, 1, 5))
    t = np.linspace(0.0, 1.0, 12)[:, None]
    values = np.hstack([x0 + 0.05 * t, y0 - 0.03 * t, np.full_like(t, yaw0)])
    bounds, guesses = [0, 5, 12], [q0, q0]
    cont = Continuation(mech, "pose", ("x", "y", "yaw"))
    run = cont.follow_runs(values, np.array(bounds), np.array(guesses))
    assert not run.compiled
    ref_q, ref_errors = alone(mech, "pose", ("x", "y", "yaw"), values, bounds, guesses, False)
    np.testing.assert_array_equal(run.q, ref_q)
    assert run.errors == ref_errors == {}
