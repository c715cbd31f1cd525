"""The batched transmission indices and largest effort against the per-configuration path.

urdfscrew.batch.transmission_batch must give what urdfscrew.analysis.performance.
PerformanceSeries.at (the single-configuration path of ``analyse``: transmission.transmission
and statics.statics) gives at each configuration, to round-off: on the samples of a sweep of
every bundled model with actuators (computed by the batch, none left to the fallback), at the
documented singularities (zeros; those configurations go through the fallback or the batch,
the values must be the same), and where an index is not defined (NaN).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import assemble_rps, rps_example9_p_pose, rps_example10_pose
from urdfscrew.analysis import statics as statics_module
from urdfscrew.analysis import transmission as transmission_module
from urdfscrew.analysis.performance import PerformanceSeries
from urdfscrew.batch import transmission_batch as tb
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.screws.systems import DEFAULT_TOL

LOAD = (1.0, -2.0, -30.0, 0.3, 0.1, -0.2)  # N, N·m: every component, so no effort vanishes


def sweep_samples(mech: us.Mechanism, n: int) -> np.ndarray:
    """The assembled samples (n, nq) of a smooth actuator path about the drawn configuration."""
    state = mech.assemble()
    acts = mech.resolve_actuators(None)
    t = np.linspace(0.0, 1.0, n)
    vals = np.array([mech.joint_value(state.q, j) for j in acts])
    path = us.Path("actuators", t, vals[None, :] + 0.05 * np.sin(
        2 * np.pi * t[:, None] + 2.1 * np.arange(len(acts))[None, :]), acts)
    q = us.sweep(mech, path, refine=False).q
    return q[np.all(np.isfinite(q), axis=1)]


def reference(perf: PerformanceSeries, mech: us.Mechanism, qs: np.ndarray) -> dict:
    return perf.compute_reference(mech, qs, DEFAULT_TOL)


def assert_same(got: dict, want: dict, names) -> None:
    for name in names:
        g, w = np.asarray(got[name]), np.asarray(want[name])
        assert np.array_equal(np.isnan(g), np.isnan(w)), name
        assert np.array_equal(np.isinf(g), np.isinf(w)), name
        fin = np.isfinite(w)
        assert g[fin] == pytest.approx(w[fin], abs=1e-9, rel=1e-9), name


def batch_series(b: tb.TransmissionBatch) -> dict:
    return {"lti": b.lti, "transmission_input": np.fmin.reduce(b.input, axis=1),
            "transmission_output": np.fmin.reduce(b.output, axis=1),
            "constraint_index": b.constraint_index, "max_effort": b.max_effort}


MODELS = [("3rps", 8), ("3prs", 8), ("3upu", 8), ("6ups", 4), ("3rrr", 8), ("3rpr", 8),
          ("fivebar", 8), ("agileeye", 8), ("3prrr", 8)]


@pytest.mark.parametrize(("model", "n"), MODELS)
def test_batch_equals_the_per_configuration_path_on_a_sweeps_samples(model, n):
    mech = us.load(model)
    qs = sweep_samples(mech, n)
    assert qs.shape[0] == n
    acts = mech.resolve_actuators(None)
    perf = PerformanceSeries(acts, load=LOAD)
    b = tb.transmission_batch(BatchPlan(mech, acts), qs, DEFAULT_TOL, None, LOAD)
    assert not b.fallback.any()  # generic samples: every one computed by the batch
    assert_same(batch_series(b), reference(perf, mech, qs), perf.names)
    # per actuator too (the series keep only the smallest): what analyse reports
    t = us.analyse(mech, us.Configuration(qs[0], 0.0), finite=False).transmission
    want_in = [math.nan if v is None else v for v in t.input]
    want_out = [math.nan if v is None else v for v in t.output]
    assert np.allclose(b.input[0], want_in, atol=1e-9, equal_nan=True)
    assert np.allclose(b.output[0], want_out, atol=1e-9, equal_nan=True)


def test_batch_equals_the_per_configuration_path_on_the_rotational_delta():
    # Limbs with internal loops (closed parallelograms: velocity closure, not a span of
    # screws); two configurations along its first actuator (its sweep compiles for seconds).
    mech = us.load("rdelta")
    acts = mech.resolve_actuators(None)
    q0 = mech.assemble().q
    drawn = np.array([mech.joint_value(q0, j) for j in acts])
    qs = np.array([mech.assemble(q0, actuators=drawn + [v, 0.0, 0.0]).q for v in (0.05, -0.08)])
    perf = PerformanceSeries(acts, load=LOAD)
    b = tb.transmission_batch(BatchPlan(mech, acts), qs, DEFAULT_TOL, None, LOAD)
    assert not b.fallback.any()
    assert_same(batch_series(b), reference(perf, mech, qs), perf.names)


def test_undefined_indices_are_nan_in_the_batch_as_none_in_the_reference():
    # Planar 3-RRR: the limb constraint orders add up to more than the platform's (9 > 3), so
    # the constraint index is not defined (docs/analysis.md); 3-RPS with R1 driven beside the
    # three sliders: redundant actuation, locking the other three leaves no platform motion,
    # so no output index is defined.
    for model, acts in (("3rrr", None), ("3rps", ["P1", "P2", "P3", "R1"])):
        mech = us.load(model)
        acts = mech.resolve_actuators(acts)
        qs = sweep_samples(mech, 4)
        b = tb.transmission_batch(BatchPlan(mech, acts), qs, DEFAULT_TOL, None, LOAD)
        assert not b.fallback.any()
        perf = PerformanceSeries(tuple(acts), load=LOAD)
        assert_same(batch_series(b), reference(perf, mech, qs), perf.names)
        if model == "3rrr":
            assert np.isnan(b.constraint_index).all()
        else:
            assert np.isnan(b.output).all() and np.isfinite(b.input).all()


def singular_states():
    """Documented singular configurations (tests/analysis/test_transmission.py's hand cases)."""
    fivebar = us.load("fivebar")
    yield fivebar, fivebar.assemble(pose=[0.0525182126, 0.1140969502, 0, 0, 0, -0.7677662212])
    yield fivebar, fivebar.assemble(actuators=[0, 1.1470445181])
    rps = us.load("3rps")
    yield rps, assemble_rps(rps, *rps_example9_p_pose())[0]
    R, c, _ = rps_example10_pose()
    yield rps, assemble_rps(rps, R, c)[0]
    eye = us.load("agileeye")
    yield eye, eye.assemble(actuators=[0, 0, math.pi / 2])
    prs = us.load("3prs")
    yield prs, prs.assemble(pose=[-0.0157894737, 0, 0.1539661693, 0, 0.6608452958, 0])
    yield prs, prs.assemble(actuators=[0.3870828693, 0, 0])


def test_zeros_at_documented_singularities_as_the_per_configuration_path():
    # Each configuration is singular (an index vanishes there by its definition: the wrench
    # does no work on the actuator at an IKS, on the locked motion at a DKS, on the restricted
    # twist at a CS), beside a generic sample; the series of the sweep/map path
    # (PerformanceSeries.compute: the batch, the fallback where it leaves one) equal the
    # reference and show the zero.
    for mech, state in singular_states():
        acts = mech.resolve_actuators(None)
        generic = sweep_samples(mech, 2)[:1]
        qs = np.vstack([generic, state.q[None]])
        # the generic platform constraint order, as a sweep gives it (decides the CS)
        order = int(BatchPlan(mech, acts).analyse(generic).constraint_order[0])
        perf = PerformanceSeries(acts, order, load=LOAD)
        got = perf.compute(mech, qs, DEFAULT_TOL)
        want = reference(perf, mech, qs)
        assert_same(got, want, perf.names)
        smallest = np.nanmin([got["lti"][1], got["constraint_index"][1]])
        assert smallest < 1e-6
        assert got["lti"][0] > 1e-3


def test_the_batch_uses_the_reference_thresholds():
    assert tb.SPAN_TOL == transmission_module.SPAN_TOL
    assert tb.STATICS_TOL == statics_module.STATICS_TOL


def test_a_load_point_given_and_the_no_load_case():
    mech = us.load("3rps")
    acts = mech.resolve_actuators(None)
    qs = sweep_samples(mech, 4)
    plan = BatchPlan(mech, acts)
    point = (0.05, -0.02, 0.4)
    b = tb.transmission_batch(plan, qs, DEFAULT_TOL, 3, LOAD, point)
    perf = PerformanceSeries(acts, 3, LOAD, point)
    assert_same(batch_series(b), reference(perf, mech, qs), perf.names)
    b = tb.transmission_batch(plan, qs, DEFAULT_TOL, 3)
    assert b.max_effort is None
    assert b.to_dict()["max_effort"] is None and len(b.to_dict()["lti"]) == 4
