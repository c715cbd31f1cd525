"""``us.analyse_many``: N configurations at once, the fields of ``us.analyse`` at each.

Expected values: the 3-RPS is 3 DOF 1T2R (one translation, two rotations) with a 3-system of
constraint forces and its actuators controlling it (seed Examples 7, 9, 10); each batched value
is also compared with ``us.analyse`` at the same configuration (the same decision rules).
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us


@pytest.fixture(scope="module")
def rps_states():
    mech = us.load("3rps")
    rng = np.random.default_rng(3)
    states = [mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3)) for _ in range(6)]
    return mech, states


def test_analyse_many_gives_the_fields_of_analyse(rps_states):
    mech, states = rps_states
    qs = np.array([st.q for st in states])
    many = us.analyse_many(mech, qs)
    assert list(many.dof) == [3] * 6 and list(many.translations) == [1] * 6
    assert list(many.rotations) == [2] * 6 and list(many.constraint_order) == [3] * 6
    assert list(many.locked_dof) == [0] * 6 and many.generic_constraint_order == 3
    for i, st in enumerate(states):
        one = us.analyse(mech, st, finite=False)
        assert many.lie_closed[i] == one.mobility.lie_closed
        for kind in ("inverse", "direct", "constraint"):
            assert many.__dict__[f"index_{kind}"][i] == pytest.approx(
                one.singularity.indices[kind], abs=1e-12)
            assert bool(many.__dict__[kind][i]) == getattr(one.singularity, kind)
        np.testing.assert_allclose(many.platform_pose[i], one.platform_pose, atol=1e-15)
    # read-only arrays, and JSON-ready
    assert not many.dof.flags.writeable
    with pytest.raises(ValueError):
        many.dof[0] = 5
    d = many.to_dict()
    assert d["dof"] == [3] * 6 and len(d["platform_pose"]) == 6


def test_analyse_many_refuses_an_open_loop_configuration(rps_states):
    # Lengthening P2 by 0.05 at the drawn 3-RPS opens its loop joint S2 by 0.05 (the S centre
    # slides along the leg's own line; see test_mechanism_analysis).
    mech, states = rps_states
    q_open = mech.reference_q()
    mech.set_joint_value(q_open, "P2", 0.05)
    qs = np.array([states[0].q, q_open])
    with pytest.raises(us.AssemblyError, match=r"configuration 1 \(of 2\) is not assembled: loop"
                       r" 'S2' is open by 0\.05 "):
        us.analyse_many(mech, qs)
    # the caller who assembled the q's may skip the check (its cost: one residual per q)
    assert us.analyse_many(mech, qs[:1], check=False).dof[0] == 3


@pytest.mark.parametrize("qs", [np.zeros((0, 9)), np.zeros((2, 4)), np.full((1, 9), np.nan)])
def test_analyse_many_bad_shapes(qs):
    with pytest.raises(us.UsageError, match="qs must"):
        us.analyse_many(us.load("3rps"), qs)
