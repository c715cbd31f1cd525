"""Memoisation: per configuration inside a block, per mechanism across calls (mechanism.memo)."""

import numpy as np
import pinocchio as pin

import urdfscrew as us
import urdfscrew.mechanism.mechanism as mechanism_module
import urdfscrew.mechanism.memo as memo


def test_by_mechanism_builds_once_per_key_and_again_after_a_change():
    mech = us.load("3rrr")
    built = []

    def build(tag):
        built.append(tag)
        return tag

    assert memo.by_mechanism(mech, "thing", 1e-6, lambda: build("a")) == "a"
    assert memo.by_mechanism(mech, "thing", 1e-6, lambda: build("b")) == "a"  # reused
    assert memo.by_mechanism(mech, "thing", 1e-8, lambda: build("c")) == "c"  # another key (a tol)
    assert memo.by_mechanism(mech, "other", 1e-6, lambda: build("d")) == "d"  # another name
    assert built == ["a", "c", "d"]
    # another reference configuration gives another L: nothing of the old state is reused
    q = mech.reference_q().copy()
    mech.set_joint_value(q, mech.actuators[0], mech.joint_value(q, mech.actuators[0]) + 0.3)
    length = mech.length
    mech.set_reference(mech.assemble(q=q).q)
    assert mech.length != length
    assert memo.by_mechanism(mech, "thing", 1e-6, lambda: build("e")) == "e"
    # so do other actuators, and a value is never shared between two mechanisms
    mech.actuators = mech.actuators[:2]
    assert memo.by_mechanism(mech, "thing", 1e-6, lambda: build("f")) == "f"
    other = us.load("3rrr")
    assert memo.fingerprint(other) != memo.fingerprint(mech)
    assert memo.by_mechanism(other, "thing", 1e-6, lambda: build("g")) == "g"
    assert built == ["a", "c", "d", "e", "f", "g"]


def test_batch_plan_is_made_once_per_mechanism_and_actuators(monkeypatch):
    from urdfscrew.analysis import singularities

    made = []
    real = singularities.BatchPlan

    def counting(mech, actuators=None):
        made.append(tuple(actuators))
        return real(mech, actuators)

    monkeypatch.setattr(singularities, "BatchPlan", counting)
    mech = us.load("3rps")
    st = mech.assemble()
    for _ in range(3):
        us.analyse(mech, st, finite=False)
    us.analyse_many(mech, st.q[None])
    # one plan without actuators (generic orders, limb decisions), one with the model's
    assert sorted(made) == [(), tuple(mech.actuators)]
    mech.actuators = mech.actuators[:2]
    us.analyse(mech, st, finite=False)
    assert len(made) == 3


def test_edge_screws_are_computed_once_per_configuration_and_leave_data_there(monkeypatch):
    mech = us.load("3rps")
    a, b = mech.assemble(), mech.assemble(actuators={"P1": 0.02, "P2": -0.01, "P3": 0.0})
    calls = []
    real = mechanism_module.twists_from_jacobian

    def counting(jac):
        calls.append(1)
        return real(jac)

    monkeypatch.setattr(mechanism_module, "twists_from_jacobian", counting)
    fresh_a = mech.edge_screws(a)
    with mech.memoised():
        first = mech.edge_screws(a)
        mech.edge_screws(b)
        again = mech.edge_screws(a)  # a hit
        # the hit leaves Pinocchio's data at a, as a computed call does
        m1, _ = mech.loop_frames(0)
        data = mech.model.createData()
        pin.framesForwardKinematics(mech.model, data, a.q)
        expected = data.oMf[mech.loop_frame_ids(0)[0]]
        assert np.allclose(m1.homogeneous, expected.homogeneous, atol=1e-14)
    assert len(calls) == 3  # a outside the block, then a and b once each inside it
    for x, y, z in zip(fresh_a, first, again, strict=True):
        assert np.array_equal(x, y) and np.array_equal(y, z)
        assert not z.flags.writeable  # shared values are read-only


def test_normalised_edge_screws_are_the_edge_screws_in_the_decision_frame():
    # (s ; (s0 − c × s) / L) per row, c and L those of mech.scale: written out here
    mech = us.load("3rps")
    st = mech.assemble(actuators={"P1": 0.01, "P2": 0.0, "P3": -0.02})
    scale = mech.scale(st)
    c = np.asarray(scale.centre)
    with mech.memoised():
        normalised = mech.normalised_edge_screws(st)
        assert all(x is y for x, y in zip(normalised, mech.normalised_edge_screws(st),
                                          strict=True))
    for rows, world in zip(normalised, mech.edge_screws(st), strict=True):
        assert rows.shape == world.shape
        for n, w in zip(rows, world, strict=True):
            s, s0 = w[:3], w[3:]
            assert np.allclose(n, np.concatenate([s, (s0 - np.cross(c, s)) / scale.length]),
                               rtol=0, atol=1e-15)
