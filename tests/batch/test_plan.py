"""Batched analysis equals the per-configuration analysis, and sweeps do not depend on workers."""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.batch.plan import BatchPlan, analyse_batch
from urdfscrew.formats.models import SERIAL_ROBOTS, example_robot_data_robots

MODELS = ["3rps", "3upu", "rdelta", "3rrr", "3rpr", "6ups", "ur5"]
needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")
#: MODELS, the example-robot-data robots skipped when it is not installed.
PARAMS = [pytest.param(n, marks=needs_erd) if n in SERIAL_ROBOTS else n for n in MODELS]


def random_configurations(mech, n, seed):
    """Assembled configurations near the drawn one (serial robots: random joint angles)."""
    rng = np.random.default_rng(seed)
    q0 = mech.assemble().q
    out = []
    while len(out) < n:
        q = q0 + (0.05 if mech.loop_joints else 0.8) * rng.normal(size=q0.size)
        try:
            out.append(mech.assemble(q=q).q if mech.loop_joints else q)
        except us.AssemblyError:
            continue
    return np.array(out)


@pytest.mark.parametrize("name", PARAMS)
def test_batched_equals_per_configuration(name):
    mech = us.load(name)
    qs = random_configurations(mech, 5, seed=MODELS.index(name))
    b = analyse_batch(mech, qs)
    for i, q in enumerate(qs):
        a = us.analyse(mech, us.Configuration(q, 0.0), finite=False,
                       generic_constraint_order=b.generic_constraint_order)
        m, s = a.mobility, a.singularity
        assert (b.dof[i], b.translations[i], b.rotations[i]) == (m.dof, m.translations,
                                                                  m.rotations)
        assert b.constraint_order[i] == m.constraint_order
        assert b.redundant_constraints[i] == m.redundant_constraints
        assert bool(b.lie_closed[i]) == m.lie_closed
        if mech.actuators:
            assert b.locked_dof[i] == m.locked_dof
        for key in ("inverse", "direct", "constraint"):
            assert bool(getattr(b, key)[i]) == getattr(s, key)
            if key in s.indices:
                assert getattr(b, f"index_{key}")[i] == pytest.approx(s.indices[key], abs=1e-8)


def test_batched_at_a_known_singularity():
    # 3-RPR, x = y = 0: the lines through A_i perpendicular to the legs pass through the centre
    # when A_i ⊥ (A_i − B_i), i.e. rp² = rp rb cos φ: φ* = arccos(rp / rb) (seed Ex. 8, DKS).
    mech = us.load("3rpr")
    rp, rb = 0.15, 0.4  # models/3rpr/README.md defaults
    phi = np.arccos(rp / rb)
    qs = np.array([mech.assemble(pose=(0, 0, 0, 0, 0, phi + d)).q for d in (0.2, 0.0)])
    b = analyse_batch(mech, qs)
    assert not b.direct[0] and b.direct[1]
    assert b.index_direct[1] < 1e-9 < b.index_direct[0]


def test_chunked_batch_equals_one_pass():
    mech = us.load("3rps")
    qs = random_configurations(mech, 7, seed=3)
    plan = BatchPlan(mech)
    one, chunked = plan.analyse(qs), plan.analyse(qs, chunk=2)
    for f in ("dof", "constraint_order", "index_inverse", "index_direct", "index_constraint"):
        np.testing.assert_allclose(getattr(one, f), getattr(chunked, f), rtol=0, atol=1e-12)


def test_bad_batch_input():
    plan = BatchPlan(us.load("3rps"))
    with pytest.raises(us.UsageError, match=r"shape \(N, 9\)"):
        plan.analyse(np.zeros((2, 3)))
    with pytest.raises(us.UsageError, match="finite"):
        plan.analyse(np.full((1, 9), np.nan))
    with pytest.raises(us.AnalysisError, match="no platform"):
        BatchPlan(us.load("fourbar"))


def test_sweep_results_identical_for_any_number_of_workers():
    mech = us.load("3rpr")
    rp, rb = 0.15, 0.4
    phi = np.arccos(rp / rb)
    path = us.linear_path("pose", [0, 0, 0, 0, 0, phi - 0.3], [0, 0, 0, 0, 0, phi + 0.2],
                          steps=99)
    serial = us.sweep(mech, path, chunk=32)
    parallel = us.sweep(mech, path, chunk=32, workers=2)
    for k in serial.series:
        np.testing.assert_array_equal(serial.series[k], parallel.series[k])
    np.testing.assert_array_equal(serial.q, parallel.q)
    assert [(e.kind, e.t) for e in serial.events] == [(e.kind, e.t) for e in parallel.events]
    # The event is the DKS at φ*: t* = (φ* − (φ* − 0.3)) / 0.5 = 0.6.
    assert [e.kind for e in serial.events] == ["DKS"]
    assert serial.events[0].t == pytest.approx(0.6, abs=1e-6)


def test_streamed_csv_has_every_sample(tmp_path):
    mech = us.load("3rpr")
    path = us.linear_path("pose", [0, 0, 0, 0, 0, 0.5], [0, 0, 0, 0, 0, 0.6], steps=40)
    out = tmp_path / "s.csv"
    us.sweep(mech, path, chunk=16, csv_path=str(out))
    lines = out.read_text().splitlines()
    # the documented order (sweeps.series_files.SeriesCsv): t, each actuator by its joint's
    # name, the pose and its deviation, then the series
    acts = list(mech.resolve_actuators(None))
    head = ["t", *acts, "x", "y", "z", "roll", "pitch", "yaw", "pose_deviation", "dof",
            "translations"]
    assert lines[0].split(",")[:len(head)] == head
    assert len(lines) == 1 + 41


def test_locked_dof_where_an_actuator_does_not_transmit_in_a_mixed_batch():
    # 3-RRR with φ = 0, y = 0: limb 1 is stretched (|A1 − B1| = l1 + l2 = 0.5) when
    # x + rp − rb = −0.5, i.e. x = −0.22 (models/3rrr/README.md: rb 0.4, rp 0.12, l1 = l2 =
    # 0.25): its base actuator's elimination screw (the line E1 A1) passes through B1, so it
    # transmits nothing (IKS). The locked DOF there comes from the locked limbs, decided only
    # for the configurations that need it; it must match the analysis at each configuration.
    mech = us.load("3rrr")
    poses = [(0.0, 0, 0, 0, 0, 0), (-0.22, 0, 0, 0, 0, 0), (0.01, 0.02, 0, 0, 0, 0.1)]
    qs = np.array([mech.assemble(pose=p).q for p in poses])
    b = analyse_batch(mech, qs)
    assert b.inverse.tolist() == [False, True, False]
    for i, q in enumerate(qs):
        a = us.analyse(mech, us.Configuration(q, 0.0), finite=False)
        assert b.locked_dof[i] == a.mobility.locked_dof
        assert b.direct[i] == a.singularity.direct
