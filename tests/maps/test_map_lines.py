"""A map chunk's lines assembled together (MapJob.lines) are its lines assembled one by one.

MapJob.line is the reference: a line is homed from the drawn configuration to its cell nearest
the drawn value of the last axis (the next nearest when that homing fails), then marched
outwards from that seed, each way, by a fresh continuation. MapJob.lines runs the same runs
(every line's homing path in one call of the compiled continuation, then every march in
another; a march too short to compile by the rule of Continuation.follow as line runs it), so
the configurations, reason codes and messages must be identical, bit for bit. The grids reach
past the 3-RPS folds, so that lines whose first homing fails, lines with no seed and marches
that fail part of the way are all compared.
"""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.closure import continuation_kernels as ck
from urdfscrew.closure.continuation import Continuation
from urdfscrew.maps.workspace import make_job

pytestmark = pytest.mark.skipif(not ck.available(), reason="numba (the fast extra) is missing")

GRIDS = {
    # drawn P3 = 0 at the middle of 40 values: marches of 19 and 20 cells (compiled)
    "3rps past its folds": ("3rps", ["P1=-0.25:0.25:4", "P2=-0.25:0.25:4",
                                     "P3=-0.3:0.3:40"], "actuators"),
    # drawn P3 = 0 at cell 2 of 30: a march of 2 cells (the reference) and one of 27
    "3rps near an end": ("3rps", ["P1=-0.2:0.2:3", "P2=-0.05:0.05:3", "P3=-0.02:0.3:30"],
                         "actuators"),
    "fivebar q map": ("fivebar", ["q0=-0.3:0.3:3", "q1=-0.6:0.6:24"], "q"),
}


@pytest.mark.parametrize("grid", sorted(GRIDS))
def test_lines_together_are_the_lines_one_by_one(grid, monkeypatch):
    name, axes, over = GRIDS[grid]
    mech = us.load(name)
    job = make_job(mech, axes, over, {}, None, None, None, None, 4096)
    shape = job.grid.shape[:-1]
    outers = [tuple(int(i) for i in np.unravel_index(k, shape)) for k in range(np.prod(shape))]
    ref = [job.line(o) for o in outers]
    calls = []
    original = Continuation.follow_runs

    def counted(self, *args, **kwargs):
        calls.append(len(args[1]) - 1)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Continuation, "follow_runs", counted)
    q, reason, messages = job.lines(outers)
    # the homing rounds and the marches together: a call takes many lines' runs
    assert calls and max(calls) >= len(outers)
    for i, (rq, rr, rm) in enumerate(ref):
        np.testing.assert_array_equal(q[i], rq)
        np.testing.assert_array_equal(reason[i], rr)
        assert messages.get(i, {}) == rm
    j0 = int(job.seed_order()[0])
    reached = (reason == 0).any(axis=1)
    if grid == "3rps past its folds":  # what the comparison is meant to cover is there
        assert (~reached).any() and (reached & (reason[:, j0] != 0)).any()
        assert (reached & (reason != 0).any(axis=1)).any()
        assert messages and all(reason[i, j] != 0 for i, m in messages.items() for j in m)
    if grid == "3rps near an end":
        # a line seeded at cell 2, both marches assembled: 2 cells back, 27 on
        assert j0 == 2 and ((reason == 0).sum(axis=1) == 30).any()


def test_a_cells_numbers_do_not_depend_on_its_analysis_pass():
    # a chunk's cells are analysed in near-equal passes of at most PASS_CELLS: that is the
    # same, bit for bit, as any other split into passes that compile (at least
    # COMPILED_MIN_BATCH configurations each)
    from urdfscrew.batch.plan import BatchPlan
    from urdfscrew.maps.cells import PASS_CELLS
    from urdfscrew.screws.rank_decisions import COMPILED_MIN_BATCH

    mech = us.load("3rps")
    axes = ["P1=-0.05:0.05:9", "P2=-0.05:0.05:9", "P3=-0.05:0.05:9"]
    m = us.workspace_map(mech, axes, over="actuators", boundaries=False)
    qs = np.asarray(m.q).reshape(-1, mech.model.nq)
    job = make_job(mech, axes, "actuators", {}, None, None, None, None, 4096)
    g = job.generic
    plan = BatchPlan(mech, job.actuators)

    def analysed(chunk):
        return plan.analyse(qs, job.tol, g.generic_constraint_order, g.generic_limb_orders,
                            chunk=chunk)

    one = analysed(PASS_CELLS)
    assert len(qs) == 729 <= PASS_CELLS
    for chunk in (2048, 300, 100, 2 * COMPILED_MIN_BATCH):  # last passes of 129, 29 and 25
        assert len(qs) % chunk >= COMPILED_MIN_BATCH or len(qs) % chunk == 0
        other = analysed(chunk)
        for name, v in one.__dict__.items():
            if isinstance(v, np.ndarray):
                np.testing.assert_array_equal(v, other.__dict__[name], err_msg=name)


@pytest.mark.parametrize("model, args, axes, fixed", [
    ("3rpr", {"actuation": "P"}, ["x=-0.3:0.3:6", "y=-0.3:0.3:6"], {"yaw": 0.3}),
    ("3rps", {}, ["roll=-0.15:0.15:5", "pitch=-0.15:0.15:5"], {"z": 0.35}),
])
def test_a_pose_maps_runs_given_the_drawn_closure_rank_are_as_found_per_run(
        model, args, axes, fixed, monkeypatch):
    # Each pose run (homing path, march) is given the closure rank found once at the drawn
    # configuration (MapJob.drawn_rank) instead of finding it at its first guess: the map
    # must be the same, bit for bit, as with every run finding its own.
    from urdfscrew.maps.cells import MapJob

    mech = us.load(model, args)
    given = us.workspace_map(mech, axes, over="pose", fixed=fixed, boundaries=False)
    monkeypatch.setattr(MapJob, "drawn_rank", lambda self: None)
    found = us.workspace_map(mech, axes, over="pose", fixed=fixed, boundaries=False)
    assert np.asarray(given.reachable).sum() > 0
    np.testing.assert_array_equal(np.asarray(given.q), np.asarray(found.q))
    np.testing.assert_array_equal(np.asarray(given.reason), np.asarray(found.reason))
