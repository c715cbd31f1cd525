"""One configuration's edge screws without the batch: loop-joint rows, q checks, memo hits.

``loop_joints.loop_screw_rows`` (one configuration, Python floats) against the batched
``screw_rows`` (bit for bit, every loop-joint type) and against lines and couples written by
hand; ``configuration.checked_q``'s one-reduction path refusing what the full checks refuse;
``Mechanism.memoised`` hits that stay right when the configuration changes (q1, q2, q1 against
fresh analyses) and leave Pinocchio's data at the configuration asked for.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.errors import UsageError
from urdfscrew.formats.mechanism_format import LOOP_JOINT_TYPES, LoopJointSpec
from urdfscrew.mechanism import loop_joints as lj_mod
from urdfscrew.mechanism.configuration import checked_q
from urdfscrew.mechanism.pinocchio_adapter import twists_from_jacobian

AXIS = (0.2, -0.3, 0.9)
AXIS2 = (0.0, 0.9, 0.3)


def spec(t: str) -> LoopJointSpec:
    needs_axis = t not in ("fixed", "spherical")
    a = np.asarray(AXIS) / np.linalg.norm(AXIS)
    a2 = np.asarray(AXIS2) / np.linalg.norm(AXIS2)
    return LoopJointSpec("L", t, "l1", (0, 0, 0), (0, 0, 0), "l2", (0, 0, 0), (0, 0, 0),
                         tuple(a) if needs_axis else None, tuple(a2) if t == "universal" else None)


@pytest.mark.parametrize("jtype", sorted(LOOP_JOINT_TYPES))
def test_one_configuration_rows_are_the_batched_rows_bit_for_bit(jtype):
    rng = np.random.default_rng(7)
    s = spec(jtype)
    for _ in range(5):
        r1 = pin.SE3.Random().rotation
        r2 = pin.SE3.Random().rotation
        p1 = rng.normal(size=3)
        one = lj_mod.loop_screw_rows(s, r1, p1, r2)
        batched = lj_mod.screw_rows(s, r1[None], p1[None], r2[None])[0]
        assert one.shape == batched.shape == (len(lj_mod.dof_labels(s)) if jtype != "fixed"
                                              else 0, 6)
        assert one.tobytes() == batched.tobytes()


def test_one_configuration_rows_by_hand():
    # A revolute joint with axis a (F1 frame) at F1's origin p: the line (R a ; p × R a).
    # A prismatic one: the couple (0 ; R a). A spherical one: three lines along the world axes
    # through p, (e_i ; p × e_i).
    r1 = pin.rpy.rpyToMatrix(0.3, -0.2, 0.5)
    p1 = np.array([0.4, -0.1, 0.25])
    a = np.asarray(AXIS) / np.linalg.norm(AXIS)
    w = r1 @ a
    rev = lj_mod.loop_screw_rows(spec("revolute"), r1, p1, np.eye(3))
    assert np.allclose(rev, [np.concatenate([w, np.cross(p1, w)])], atol=1e-15)
    pri = lj_mod.loop_screw_rows(spec("prismatic"), r1, p1, np.eye(3))
    assert np.allclose(pri, [np.concatenate([np.zeros(3), w])], atol=1e-15)
    sph = lj_mod.loop_screw_rows(spec("spherical"), r1, p1, np.eye(3))
    assert np.allclose(sph, [np.concatenate([e, np.cross(p1, e)]) for e in np.eye(3)],
                       atol=1e-15)


@pytest.mark.parametrize("model", ["3rps", "3rpr", "3upu", "6ups", "fivebar"])
def test_edge_screws_are_the_jacobian_columns_and_loop_rows(model):
    # Tree joints: Pinocchio's joint Jacobian columns (v ; w) reordered to (w ; v), one row per
    # joint at its velocity index; loop joints: the rows of their frames (screw_rows).
    mech = us.load(model)
    q = mech.assemble().q
    got = mech.edge_screws(q)
    pin.computeJointJacobians(mech.model, mech.data, q)
    pin.updateFramePlacements(mech.model, mech.data)
    tw = twists_from_jacobian(np.asarray(mech.data.J).reshape(6, mech.model.nv))
    want = [tw[[mech.model.joints[j].idx_v]] for j in range(1, mech.model.njoints)]
    for k, lj in enumerate(mech.loop_joints):
        m1, m2 = mech.loop_frames(k)
        want.append(lj_mod.screw_rows(lj, m1.rotation[None], m1.translation[None],
                                      m2.rotation[None])[0])
    assert len(got) == len(want) == len(mech.graph.edges)
    for g, w in zip(got, want, strict=True):
        assert g.tobytes() == w.tobytes() and g.shape == w.shape


def test_checked_q_fast_path_refuses_what_the_checks_refuse():
    names = ("a", "b", "c")
    q = np.array([0.1, -0.2, 0.3])
    assert checked_q(q, 3, names) is q  # the float64 vector as it is
    assert np.array_equal(checked_q([0.1, -0.2, 0.3], 3, names), q)
    for bad, words in ((np.array([0.1, np.nan, 0.3]), "finite"),
                       (np.array([0.1, np.inf, 0.3]), "finite"),
                       (np.array([0.1, -2e9, 0.3]), "within"),
                       (np.array([0.1, 0.2]), "3")):
        with pytest.raises(UsageError, match=words):
            checked_q(bad, 3, names)


def _placements(mech):
    return [np.array(m.homogeneous) for m in mech.data.oMi] + [
        np.array(m.homogeneous) for m in mech.data.oMf]


def test_memo_hit_leaves_data_at_the_configuration_asked_for():
    mech = us.load("3rps")
    rng = np.random.default_rng(3)
    q1 = mech.assemble().q
    q2 = mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3)).q
    mech.update(q1)
    at_q1 = _placements(mech)
    mech.update(q2)
    at_q2 = _placements(mech)
    with mech.memoised():
        mech.edge_screws(q1)
        mech.edge_screws(q2)
        mech.edge_screws(q1)  # a hit: data back at q1
        assert all(np.array_equal(a, b) for a, b in zip(_placements(mech), at_q1, strict=True))
        mech.edge_screws(q2.reshape(1, -1))  # the same bytes, another shape: a hit at q2
        assert all(np.array_equal(a, b) for a, b in zip(_placements(mech), at_q2, strict=True))


def test_memoised_analyses_q1_q2_q1_equal_fresh_analyses():
    mech = us.load("3rps")
    rng = np.random.default_rng(4)
    s1 = mech.assemble()
    s2 = mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3))
    fresh = [us.analyse(us.load("3rps"), s, finite=False).to_dict() for s in (s1, s2, s1)]
    with mech.memoised():  # one scope across the three: every later call hits the memo
        again = [us.analyse(mech, s, finite=False).to_dict() for s in (s1, s2, s1)]
    assert again == fresh
    assert fresh[0] != fresh[1]  # the two configurations differ (the test can fail)


def test_memo_keys_of_lists_and_tuples():
    # A list argument and the tuple of the same items are one key; other items another.
    mech = us.load("3rps")
    q = mech.assemble().q
    plat = mech.graph.platform
    edges = list(mech.limbs[0].edges)
    with mech.memoised():
        a = mech.body_motion(q, plat, edges, 1e-9)
        assert mech.body_motion(q, plat, tuple(edges), 1e-9) is a
        assert mech.body_motion(q, plat, edges, 1e-9, locked=[mech.limbs[0].joints[0]]) is not a
        assert mech.body_motion(q, plat, edges[:-1], 1e-9) is not a
        with pytest.raises(TypeError):  # an array is no key part (as before)
            mech.body_motion(q, plat, [np.arange(2)], 1e-9)
