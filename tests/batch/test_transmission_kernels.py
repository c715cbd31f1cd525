"""The compiled transmission series against the NumPy batch and the per-configuration path.

urdfscrew.batch.transmission_kernels computes the clear configurations of a batch in one
compiled loop (closed forms and small eliminations where the NumPy path of
urdfscrew.batch.transmission_batch takes SVDs) and declines the others, which that path then
takes (and from there the per-configuration reference, PerformanceSeries.at, where it leaves
them). Checked here: where the kernel accepts, its numbers equal the NumPy path's to round-off
and the reference's; on generic, random and near-singular configurations; that it declines
the singular ones (an index 0 at the IKS/DKS/CS, from the reference) and the series there are
the reference's; its small linear algebra against NumPy's.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import (
    RPS,
    assemble_rps,
    rps_example9_p_pose,
    rps_example10_pose,
    rps_leg2_parts,
    rps_symmetric_pose,
)
from urdfscrew.analysis.performance import PerformanceSeries
from urdfscrew.batch import transmission_batch as tb
from urdfscrew.batch import transmission_kernels as tk
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.screws.systems import DEFAULT_TOL

pytestmark = pytest.mark.skipif(not tk.available(), reason="the kernel needs numba")

LOAD = (1.0, -2.0, -30.0, 0.3, 0.1, -0.2)  # N, N·m: every component, so no effort vanishes
NAMES = ("input", "output", "lti", "constraint_index", "max_effort")


def drawn_values(mech: us.Mechanism) -> tuple[list[str], np.ndarray, np.ndarray]:
    acts = mech.resolve_actuators(None)
    q0 = mech.assemble().q
    return acts, q0, np.array([mech.joint_value(q0, j) for j in acts])


def path_samples(mech: us.Mechanism, n: int, amplitude: float = 0.05) -> np.ndarray:
    """Assembled samples (≤ n, nq) of a smooth actuator path about the drawn configuration."""
    acts, _, vals = drawn_values(mech)
    t = np.linspace(0.0, 1.0, n)
    path = us.Path("actuators", t, vals[None, :] + amplitude * np.sin(
        2 * np.pi * t[:, None] + 2.1 * np.arange(len(acts))[None, :]), acts)
    q = us.sweep(mech, path, refine=False).q
    return q[np.all(np.isfinite(q), axis=1)]


def random_samples(mech: us.Mechanism, n: int, spread: float, seed: int) -> np.ndarray:
    """Configurations assembled at random actuator values about the drawn ones."""
    _, q0, vals = drawn_values(mech)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        try:
            out.append(mech.assemble(q0, actuators=vals + rng.uniform(-spread, spread,
                                                                      vals.size)).q)
        except Exception:  # noqa: BLE001 - a draw outside the workspace: another one
            continue
    return np.array(out)


def both(mech: us.Mechanism, qs: np.ndarray, generic=None, load=LOAD, point=None):
    plan = BatchPlan(mech, mech.resolve_actuators(None))
    fast = tb.transmission_batch(plan, qs, DEFAULT_TOL, generic, load, point, compiled=True)
    slow = tb.transmission_batch(plan, qs, DEFAULT_TOL, generic, load, point, compiled=False)
    return plan, fast, slow


def assert_same(got, want, tol: float) -> None:
    for name in NAMES:
        g, w = getattr(got, name), getattr(want, name)
        if w is None:
            assert g is None
            continue
        assert np.array_equal(np.isnan(g), np.isnan(w)), name
        assert np.array_equal(np.isinf(g), np.isinf(w)), name
        fin = np.isfinite(w)
        assert g[fin] == pytest.approx(w[fin], abs=tol, rel=tol), name
    assert np.array_equal(got.fallback, want.fallback)


def test_the_kernel_equals_the_numpy_path_on_every_bundled_models_sweep():
    # Where the kernel's structure applies (serial limbs, C and W six rows: the 3-RPS, the
    # 3-PRS, whose R centre is the foot of its S centre, and the 6-UPS), it takes every
    # generic sample; on the others it declines and the NumPy path gives the same numbers.
    takes = {"3rps", "3prs", "6ups"}
    for model in ("3rps", "6ups", "3prs", "3upu", "3rrr", "3rpr", "fivebar", "agileeye",
                  "3prrr"):
        mech = us.load(model)
        qs = path_samples(mech, 40)
        plan, fast, slow = both(mech, qs)
        assert_same(fast, slow, 1e-12)
        assert fast.compiled.all() == (model in takes), model
        assert slow.compiled is None
        assert not slow.fallback.any(), model


def test_the_kernel_equals_the_reference_at_random_configurations():
    for model, spread in (("3rps", 0.08), ("3prs", 0.08), ("6ups", 0.03)):
        mech = us.load(model)
        qs = random_samples(mech, 40, spread, seed=7)
        assert len(qs) >= 20
        plan, fast, slow = both(mech, qs)
        assert_same(fast, slow, 1e-11)
        assert fast.compiled.mean() > 0.9  # the random draws are mostly clear
        perf = PerformanceSeries(tuple(mech.resolve_actuators(None)), load=LOAD)
        want = perf.compute_reference(mech, qs, DEFAULT_TOL)
        got = perf.compute(mech, qs, DEFAULT_TOL, plan)
        for name in perf.names:
            fin = np.isfinite(want[name])
            assert np.array_equal(fin, np.isfinite(got[name])), name
            assert got[name][fin] == pytest.approx(want[name][fin], abs=1e-9, rel=1e-9), name


def test_the_load_point_given_and_no_load():
    mech = us.load("3rps")
    qs = path_samples(mech, 20)
    for load, point in ((LOAD, (0.05, -0.02, 0.4)), (None, None)):
        plan, fast, slow = both(mech, qs, 3, load, point)
        assert_same(fast, slow, 1e-12)
        assert fast.compiled.all()
    assert fast.max_effort is None


def rps_singular_states(mech):
    """3-RPS: example 9 (limb 2 in the platform plane: DKS) and 10 (upside down: CS)."""
    yield assemble_rps(mech, *rps_example9_p_pose())[0].q
    R, c, _ = rps_example10_pose()
    yield assemble_rps(mech, R, c)[0].q


def test_the_kernel_declines_singular_configurations_and_the_series_are_the_references():
    # At a DKS the output index and at a CS the constraint index vanish (the reference: the
    # wrench does no work on the locked motion / the restricted twist). Such a configuration
    # lies within every margin of a decision: the kernel declines it, and the series
    # (PerformanceSeries.compute on a batch with generic samples, compiled) are the reference's.
    mech = us.load("3rps")
    acts = tuple(mech.resolve_actuators(None))
    generic = path_samples(mech, 20)
    singular = np.array(list(rps_singular_states(mech)))
    qs = np.vstack([generic, singular])
    plan, fast, _ = both(mech, qs, 3)
    ok = fast.compiled
    assert ok[: len(generic)].all() and not ok[len(generic):].any()
    perf = PerformanceSeries(acts, 3, load=LOAD)
    got = perf.compute(mech, qs, DEFAULT_TOL, plan)
    want = perf.compute_reference(mech, qs, DEFAULT_TOL)
    for name in perf.names:
        g, w = got[name], want[name]
        assert np.array_equal(np.isnan(g), np.isnan(w)), name
        fin = np.isfinite(w)
        assert g[fin] == pytest.approx(w[fin], abs=1e-9, rel=1e-9), name
    dks, cs = len(generic), len(generic) + 1
    assert got["transmission_output"][dks] < 1e-6 and got["lti"][dks] < 1e-6
    assert got["constraint_index"][cs] < 1e-6
    assert np.all(got["lti"][:dks] > 1e-3)


@pytest.mark.parametrize("offset", [3e-2, 1e-3, 1e-5, 1e-7, 1e-9])
def test_approaching_a_dks_the_kernel_agrees_or_declines(offset):
    # Example 9's family: symmetric poses whose height makes limb 2 lie in the platform plane
    # at height = rp sin γ − e tan γ; just off it the output index is small but not zero. The
    # kernel either takes a configuration (and agrees with the reference) or leaves it.
    mech = us.load("3rps")
    acts = tuple(mech.resolve_actuators(None))
    gamma = 0.6
    height = RPS["rp"] * np.sin(gamma) - rps_leg2_parts(gamma) * np.tan(gamma)
    qs = np.array([assemble_rps(mech, *rps_symmetric_pose(gamma, height + s * offset))[0].q
                   for s in (1.0, -1.0)])
    qs = np.vstack([path_samples(mech, 20), qs])
    plan, fast, slow = both(mech, qs, 3)
    assert_same(fast, slow, 1e-9)
    perf = PerformanceSeries(acts, 3, load=LOAD)
    got = perf.compute(mech, qs, DEFAULT_TOL, plan)
    want = perf.compute_reference(mech, qs, DEFAULT_TOL)
    for name in perf.names:
        fin = np.isfinite(want[name])
        assert np.array_equal(fin, np.isfinite(got[name])), name
        assert got[name][fin] == pytest.approx(want[name][fin], abs=1e-9, rel=1e-9), name
    assert np.all(got["transmission_output"][-2:] < 0.5)  # near the DKS: small
    # the kernel takes them while its decisions are clear, leaves the closest to NumPy
    assert fast.compiled[:-2].all()
    if offset >= 1e-2:
        assert fast.compiled[-2:].all()
    if offset <= 1e-5:
        assert not fast.compiled[-2:].any()


def test_small_svd_and_inverse_against_numpy():
    from urdfscrew.batch import transmission_kernels_numba as kn

    rng = np.random.default_rng(3)
    for r, rank in ((5, 3), (5, 2), (4, 1), (6, 3), (3, 2)):
        a = rng.normal(size=(r, rank)) @ rng.normal(size=(rank, 3))
        w, jm, sig = np.zeros((6, 3)), np.zeros((3, 3)), np.zeros(3)
        w[:r] = a
        kn._svd3(w, r, jm, sig)
        want = np.linalg.svd(a, compute_uv=False)
        assert np.sort(sig)[::-1] == pytest.approx(want, abs=1e-14 * want[0])
        assert jm @ jm.T == pytest.approx(np.eye(3), abs=1e-14)
        # w = a · jm: its columns orthogonal, of the singular values' lengths
        assert a @ jm == pytest.approx(w[:r], abs=1e-13)
        gram = w[:r].T @ w[:r]
        assert gram - np.diag(np.diag(gram)) == pytest.approx(np.zeros((3, 3)), abs=1e-13)
    m = rng.normal(size=(6, 6))
    x = np.zeros((6, 6))
    assert kn._invert6(m.copy(), x)
    assert x @ m == pytest.approx(np.eye(6), abs=1e-12)
    assert not kn._invert6(np.zeros((6, 6)), x)


def test_prepare_announces_the_transmission_kernels_compile(monkeypatch):
    from urdfscrew.batch import kinematics_kernels as kk

    heard = []
    monkeypatch.setattr(kk, "compile_pending", lambda: False)
    monkeypatch.setattr(tk, "compile_pending", lambda: True)  # as with an empty numba cache
    assert kk.prepare(heard.append)  # a sweep without the series: nothing of theirs
    assert heard == []
    assert kk.prepare(heard.append, transmission=True)
    assert heard == [tk.COMPILE_SECONDS]
    monkeypatch.undo()
    assert kk.prepare(transmission=True)
    assert tk.compile_pending() is False  # loaded: in the cache
