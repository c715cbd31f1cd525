"""One configuration's limb decisions without the batch (batch.limb_decisions.decisions_of_one).

The same limb motion orders, platform constraint order and singular values (bit for bit) as
the batch (``BatchPlan.batched_limb_decisions``), at regular and
singular configurations of the 3-RPS, 3-RPR, 3-UPU and 6-UPS (the seed's singular poses of
tests/parallel_geometry.py), and where a limb loses an order by construction (a joint screw
repeated: the limb's rows then span one dimension less).
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import (
    RPS,
    assemble_rps,
    rpr_concurrent_phi,
    rps_example9_r_pose,
    rps_example10_pose,
    rps_symmetric_pose,
)
from urdfscrew.analysis.singularities import batch_plan
from urdfscrew.batch.limb_decisions import decisions_of_one

TOL = us.DEFAULT_TOL


def configurations(model: str):
    mech = us.load(model)
    rng = np.random.default_rng(11)
    states = [mech.assemble()]
    if model == "3rps":
        for pose in (rps_example10_pose()[:2], rps_example9_r_pose(),
                     rps_symmetric_pose(np.pi, RPS["h"])):
            states.append(assemble_rps(mech, *pose)[0])
        states.append(mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3)))
    elif model == "3rpr":
        states.append(mech.assemble(pose=(0, 0, 0, 0, 0, rpr_concurrent_phi())))
        states.append(mech.assemble(pose=(0.02, 0.01, 0, 0, 0, 0.3)))
    else:
        q0 = states[0].q
        for _ in range(2):
            states.append(mech.assemble(q=q0 + rng.normal(0.0, 0.03, q0.shape)))
    return mech, states


def check_equal(one, batched):
    assert one.limb_orders.shape == batched.limb_orders.shape
    assert one.limb_orders.tolist() == batched.limb_orders.tolist()
    assert one.constraint_order.tolist() == batched.constraint_order.tolist()
    assert one.serial == batched.serial
    for a, b in zip(one.singular_values, batched.singular_values, strict=True):
        assert a.shape == b.shape and a.tobytes() == b.tobytes()
    g = tuple(int(o) for o in batched.limb_orders[0])
    assert one.indices(g).tobytes() == batched.indices(g).tobytes()


@pytest.mark.parametrize("model", ["3rps", "3rpr", "3upu", "6ups"])
def test_decisions_of_one_equal_the_batch(model):
    mech, states = configurations(model)
    plan = batch_plan(mech)
    seen = set()
    for st in states:
        rows = np.concatenate(mech.normalised_edge_screws(st))
        one = decisions_of_one(plan, rows, TOL)
        assert one is not None  # every limb of these is serial
        batched = plan.batched_limb_decisions(rows[None], TOL)
        check_equal(one, batched)
        # the dispatching entry takes the one-configuration path for N = 1
        check_equal(plan.normalised_limb_decisions(rows[None], TOL), batched)
        seen.add(int(batched.constraint_order[0]))
    if model == "3rps":
        # the seed's Example 10 (constraint singularity): the union of the three constraint
        # forces (lines in the plane z = h through one point) has order 2, generically 3
        assert seen == {2, 3}


@pytest.mark.parametrize("model", ["3rps", "3rpr", "3upu", "6ups"])
def test_a_repeated_joint_screw_loses_one_order_on_both_paths(model):
    mech = us.load(model)
    plan = batch_plan(mech)
    rows = np.concatenate(mech.normalised_edge_screws(mech.assemble()))
    lp = plan.limbs[0]
    tree = [r for r in lp.rows.tolist() if r < plan.n_tree]
    bound = min(6, len(lp.rows))
    rows[tree[1]] = rows[tree[0]]  # two equal screws: the limb's rows span one less
    one = decisions_of_one(plan, rows, TOL)
    batched = plan.batched_limb_decisions(rows[None], TOL)
    check_equal(one, batched)
    assert int(one.limb_orders[0, 0]) == min(bound, len(lp.rows) - 1)


def test_a_limb_with_an_internal_loop_is_left_to_the_batch():
    mech = us.load("rdelta")
    plan = batch_plan(mech)
    rows = np.concatenate(mech.normalised_edge_screws(mech.assemble()))
    assert not all(lp.serial for lp in plan.limbs)
    assert decisions_of_one(plan, rows, TOL) is None
    check_equal(plan.normalised_limb_decisions(rows[None], TOL),
                plan.batched_limb_decisions(rows[None], TOL))
