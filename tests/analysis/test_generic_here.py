"""The generic orders taken as the orders here where those are at their bounds (issue 23 §5).

``mechanism_analysis.orders_at_bounds`` lets ``generic_orders_here`` skip the nearby
configurations where every limb is serial, every order is at its structural bound and every
decision has a clear margin. Each test states the orders it expects from the geometry of the
model (models/*/README.md, tests/parallel_geometry.py) and checks that the shortcut is taken
exactly where that argument holds, and that the analysis is the one of the nearby probes.
"""

import numpy as np
import pytest

import urdfscrew as us
import urdfscrew.analysis.mechanism_analysis as ma
from parallel_geometry import assemble_rps, rps_example9_p_pose, rps_example10_pose
from urdfscrew.analysis.agreement import differences
from urdfscrew.analysis.singularities import batch_plan
from urdfscrew.closure.freedoms import mechanism_freedoms

TOL = 1e-9


def _at_bounds(mech, st) -> bool:
    b = batch_plan(mech).limb_decisions(st.q[None], TOL)
    limbs = tuple(int(o) for o in b.limb_orders[0])
    return ma.orders_at_bounds(mech, st, b, b.indices(limbs)[0], TOL)


def _probed(mech, st):
    """The generic orders and the limb decisions here from the nearby probes (no shortcut)."""
    theta = mechanism_freedoms(mech, st.q, TOL)[0]
    return ma._generic_orders(mech, st, TOL, theta, True)


def _same(a, b) -> bool:
    """The same orders, and limb indices equal to round-off.

    The shortcut decides on the mechanism's own screws at the configuration (Pinocchio's
    forward kinematics), the probes on the batch's (its batched forward kinematics): the
    same joint screws to round-off, so the same decisions and indices to ~1e-16 relative
    (the indices are ratios of singular values of unit rows, well conditioned).
    """
    (ga, ha), (gb, hb) = a, b
    return (ga.generic_constraint_order == gb.generic_constraint_order
            and ga.generic_limb_orders == gb.generic_limb_orders
            and np.array_equal(ha[0], hb[0]) and np.allclose(ha[1], hb[1], rtol=1e-12, atol=0))


def _rps_states(mech):
    """3-RPS: drawn, moved, at Example 9 (DKS, P actuated), Example 10 (CS), and 1e-4 from it."""
    rng = np.random.default_rng(3)
    drawn = mech.assemble()
    moved = mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3))
    dks = assemble_rps(mech, *rps_example9_p_pose())[0]
    cs = assemble_rps(mech, *rps_example10_pose()[:2])[0]
    p = [mech.joint_value(cs.q, a) for a in mech.actuators]
    near_cs = mech.assemble(q=cs.q, actuators=[v + 1e-4 for v in p])
    return {"drawn": drawn, "moved": moved, "dks": dks, "cs": cs, "near_cs": near_cs}


def test_3rps_shortcut_where_the_orders_are_at_their_bounds():
    # Each 3-RPS limb is serial (R, P, S: 5 joint freedoms), so its motion order is at most 5,
    # and 5 wherever the S centre is off the R axis (always: the leg runs from the R axis to
    # the S centre at the leg length): its constraint is 1 force (through the S centre along
    # the R axis). The platform constraint order is at most 1 + 1 + 1 = 3, and 3 where the
    # three forces are independent: every configuration but a CS (Example 10: the three lines
    # in one plane through one point span a 2-system). Example 9 (P actuated: limb 2 in the
    # platform plane) is a direct singularity, with every order at its bound. So: the
    # shortcut at the drawn, the moved and the DKS configuration, with generic orders
    # (3, (5, 5, 5)); not at the CS (platform order 2 below 3) nor 1e-4 from it (order 3 but
    # the constraint index there is of the order of 1e-4, below the margin), where the
    # probes find (3, (5, 5, 5)) too.
    mech = us.load("3rps")
    states = _rps_states(mech)
    taken = {k: _at_bounds(mech, st) for k, st in states.items()}
    assert taken == {"drawn": True, "moved": True, "dks": True, "cs": False, "near_cs": False}
    for k, st in states.items():
        fast = ma.generic_orders_here(mech, st, TOL)
        probed = _probed(mech, st)
        assert fast[0].generic_constraint_order == 3, k
        assert fast[0].generic_limb_orders == (5, 5, 5), k
        assert _same(fast, probed), k
    # the orders here at the CS: the platform constraint drops to 2
    here = batch_plan(mech).limb_decisions(states["cs"].q[None], TOL)
    assert int(here.constraint_order[0]) == 2
    assert int(batch_plan(mech).limb_decisions(states["near_cs"].q[None], TOL)
               .constraint_order[0]) == 3


def test_6ups_shortcut_with_no_platform_constraint():
    # Each 6-UPS limb is serial with 6 joint freedoms (U 2, P 1, S 3): motion order 6 (all
    # twists) away from a limb singularity, limb constraint order 0, so the platform
    # constraint order is at most 0: generic (0, (6,) * 6), taken here.
    mech = us.load("6ups")
    rng = np.random.default_rng(4)
    for st in (mech.assemble(), mech.assemble(actuators=rng.uniform(-0.02, 0.02, 6))):
        assert _at_bounds(mech, st)
        fast = ma.generic_orders_here(mech, st, TOL)
        assert fast[0].generic_constraint_order == 0
        assert fast[0].generic_limb_orders == (6,) * 6
        assert _same(fast, _probed(mech, st))


@pytest.mark.parametrize(("name", "generic"), [
    # 3-UPU (models/3upu/README.md): serial U-P-U limbs, 5 freedoms, order 5, each
    # constrained by one couple along u_i; the three couples are horizontal, so they span
    # 2 directions: platform constraint order 2, below the bound 3. The probes decide.
    ("3upu", (2, (5, 5, 5))),
    # rdelta (models/rdelta/README.md): each limb closes a parallelogram (an internal loop),
    # so no structural bound is used. Limb motion: R1, R2, R3 parallel to t_i and the
    # parallelogram's translation, a 4-system (constraint: the 2 couples normal to t_i); the
    # three limbs' couples span all 3 directions: platform constraint order 3 (3T).
    ("rdelta", (3, (4, 4, 4))),
])
def test_no_shortcut_below_the_bounds_or_with_internal_loops(name, generic):
    mech = us.load(name)
    rng = np.random.default_rng(6)
    acts = {a: mech.joint_value(mech.reference_q(), a) + rng.uniform(-0.02, 0.02)
            for a in mech.actuators}
    for st in (mech.assemble(), mech.assemble(actuators=acts)):
        assert not _at_bounds(mech, st)
        fast = ma.generic_orders_here(mech, st, TOL)
        assert (fast[0].generic_constraint_order, fast[0].generic_limb_orders) == generic
        assert _same(fast, _probed(mech, st))


@pytest.mark.parametrize("name", ["3rps", "6ups", "3upu", "rdelta"])
def test_analysis_with_the_shortcut_is_the_analysis_with_the_probes(name, monkeypatch):
    # The whole JSON, regular and singular (3-RPS: the DKS of Example 9, the CS of
    # Example 10 and a configuration 1e-4 from it), with the shortcut and with it refused.
    mech = us.load(name)
    if name == "3rps":
        states = list(_rps_states(mech).values())
    else:
        rng = np.random.default_rng(7)
        acts = {a: mech.joint_value(mech.reference_q(), a) + rng.uniform(-0.02, 0.02)
                for a in mech.actuators}
        states = [mech.assemble(), mech.assemble(actuators=acts)]
    fast = [us.analyse(mech, st, finite=False).to_dict() for st in states]
    if name == "3rps":
        assert fast[2]["singularity"]["direct"] and fast[3]["singularity"]["constraint"]
        assert not fast[0]["singularity"]["direct"] and not fast[0]["singularity"]["constraint"]
    monkeypatch.setattr(ma, "orders_at_bounds", lambda *args: False)
    slow = [us.analyse(mech, st, finite=False).to_dict() for st in states]
    # the same decisions; the limb indices here to round-off (the shortcut decides on the
    # mechanism's own screws, the probes' batch on its batched forward kinematics)
    assert differences(fast, slow) == []
