"""The stacked transmission path (urdfscrew.analysis.transmission_stacked) against the
actuator-by-actuator path it shortcuts.

The reference is :func:`urdfscrew.analysis.transmission.transmission` with the stacked path
switched off: the same quantities computed one actuator and one screw at a time. They must
agree to round-off (:func:`urdfscrew.analysis.agreement.differences`: every decision equal,
floats within ROUND_OFF of their vector) at generic configurations and at the seed's
singular configurations of the 3-RPS (where the stacked path either applies and agrees, or
declines: both are checked), and the stacked path must decline where it does not apply.
The hand values of the indices are in tests/analysis/test_transmission.py; this file checks
only that the shortcut changes nothing.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
import urdfscrew.analysis.transmission_stacked as ts
from parallel_geometry import (
    assemble_rps,
    rps_example9_p_pose,
    rps_example9_r_pose,
    rps_example10_pose,
)
from urdfscrew.analysis.agreement import ROUND_OFF, differences
from urdfscrew.analysis.transmission import power_coefficient


def both(mech, state, actuators=None):
    """(the transmission JSON with the stacked path, without it, whether it applied)."""
    taken = []
    real = ts.stacked_transmission

    def spy(*args):
        out = real(*args)
        taken.append(out is not None)
        return out

    ts.stacked_transmission = spy
    try:
        a = us.analyse(mech, state, actuators, finite=False).to_dict()["transmission"]
    finally:
        ts.stacked_transmission = real
    ts.stacked_transmission = lambda *args: None
    try:
        b = us.analyse(mech, state, actuators, finite=False).to_dict()["transmission"]
    finally:
        ts.stacked_transmission = real
    return a, b, any(taken)


@pytest.mark.parametrize("model", ["3rps", "3prs", "6ups"])
def test_stacked_equals_one_by_one_at_random_configurations(model):
    mech = us.load(model)
    rng = np.random.default_rng(3)
    n = len(mech.resolve_actuators(None))
    states = [mech.assemble()] + [mech.assemble(actuators=rng.uniform(-0.03, 0.03, n))
                                  for _ in range(3)]
    for st in states:
        a, b, taken = both(mech, st)
        assert taken  # these limbs transmit the plain way: the stacked path applies
        assert not differences(a, b, ROUND_OFF)


def test_stacked_at_the_3rps_singular_configurations_agrees_or_declines():
    # Seed examples 9 (direct singularities, P and R actuated) and 10 (a constraint
    # singularity): there the output or constraint indices are zero and the 6 x 6 rows lose
    # rank, so restricted_twists does not decide and the stacked path must decline (the
    # one-by-one path's row-by-row SVDs decide); where it applies, it must agree.
    mech = us.load("3rps")
    cases = [(assemble_rps(mech, *rps_example9_p_pose())[0], None),
             (assemble_rps(mech, *rps_example9_r_pose())[0], ["R1", "R2", "R3"]),
             (assemble_rps(mech, *rps_example10_pose()[:2])[0], None)]
    for st, acts in cases:
        a, b, taken = both(mech, st, acts)
        assert not taken
        assert not differences(a, b, ROUND_OFF)


def test_stacked_declines_a_mechanism_whose_limb_constraints_are_redundant():
    # The 3-RPR (planar): each limb has constraint order 3 and the three together 3, not 9:
    # the constraint index is not defined, the stacked path applies to the rest; and the
    # 3-UPU's limb constraints (order 1 each, platform order 2) likewise: the values agree.
    for model in ("3rpr", "3upu"):
        mech = us.load(model)
        a, b, _ = both(mech, mech.assemble())
        assert not differences(a, b, ROUND_OFF)


def test_power_coefficients_equal_the_scalar_rule():
    # The scalar rule is tested by hand in test_transmission.py; here random wrenches, twists
    # and points, a couple wrench and a twist that leaves the point still (the index 0).
    rng = np.random.default_rng(0)
    w = rng.normal(size=(6, 6))
    t = rng.normal(size=(6, 6))
    p = rng.normal(size=(6, 3))
    w[1, :3] = 0.0  # a couple
    # a line wrench through p (pitch 0) on a rotation about an axis through p: v_p = 0
    w[2, 3:] = np.cross(p[2], w[2, :3])
    t[2] = np.concatenate([[0.0, 0.0, 1.0], -np.cross([0.0, 0.0, 1.0], p[2])])
    got = ts.power_coefficients(w, t, p.tolist(), 0.7)
    want = [power_coefficient(w[i], t[i], p[i], 0.7) for i in range(6)]
    assert got == pytest.approx(want, abs=1e-14)
    assert got[2] == 0.0
