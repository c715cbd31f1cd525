"""mechanism.joint_limits: joints beyond their file's limits, found and said (not imposed).

The slider-crank of tests/slider_crank.py (crank A = 0.1 at θ = TH0 + RA, TH0 = 0.7, rod
B = 0.25, slider on the x axis), its rod joint RB given the limits [-0.5, 0.5]. The rod's
absolute angle is ``φ = −asin(A sin θ / B)`` (its far end on the x axis), RB the angle from the
crank to it: ``RB = φ − θ``. At RA = 0 (θ = 0.7): RB = −asin(0.1 sin 0.7 / 0.25) − 0.7 =
−0.9606, and −0.9606 + 2πk is never in [−0.5, 0.5]: outside. At the dead point RA = −0.7
(θ = 0): φ = 0, RB = 0: inside.
"""

from __future__ import annotations

import math

import pytest

import urdfscrew as us
from slider_crank import SLIDER_CRANK, TH0, A, B
from urdfscrew.mechanism.joint_limits import outside_limits

LIMITED = SLIDER_CRANK.replace('<limit lower="-6.3" upper="6.3"', '<limit lower="-0.5" upper="0.5"')


@pytest.fixture(scope="module")
def crank():
    assert LIMITED != SLIDER_CRANK
    return us.Mechanism.from_urdf_string(LIMITED)


def rb_of(ra: float) -> float:
    th = TH0 + ra
    return -math.asin(A * math.sin(th) / B) - th


def test_a_joint_beyond_its_limits_is_found(crank):
    st = crank.assemble(actuators=[0.0])
    (off,) = outside_limits(crank, st.q)
    assert off.joint == "RB" and off.unit == "rad" and (off.lower, off.upper) == (-0.5, 0.5)
    assert math.remainder(off.value - rb_of(0.0), 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    a = us.analyse(crank, st, finite=False)
    assert any("joint RB at" in w and "is outside its limits [-0.5, 0.5]" in w
               and "not imposed" in w for w in a.warnings)


def test_inside_and_whole_turns_are_not_reported(crank):
    st = crank.assemble(actuators=[-TH0])  # RB = 0
    assert outside_limits(crank, st.q) == ()
    q = st.q.copy()
    q[crank.model.joints[crank.model.getJointId("RB")].idx_q] += 2 * math.pi  # a whole turn
    assert outside_limits(crank, q) == ()
