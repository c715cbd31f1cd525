"""The transmission and effort fields of a map, and the good-transmission share, by hand.

The planar 3-RPR with P actuated (models/3rpr/README.md): B_i = rb u(th_i), th_i = 2π(i−1)/3,
A_i = (x, y) + rp u(th_i + φ), rb 0.4, rp 0.15. Each leg transmits the force along itself
(λ_i = 1, the slider along the force); with the other two legs locked the platform turns about
the meeting point Q of their lines, so η_i = |û_i · v̂(A_i)| with v(A_i) ⊥ (A_i − Q)
(tests/analysis/test_transmission.py). LTI = min η_i.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.maps.performance_map import performance_map


def hand_lti(x: float, y: float, phi: float, rb=0.4, rp=0.15) -> float:
    th = [2 * math.pi * i / 3 for i in range(3)]
    b = [rb * np.array([math.cos(t), math.sin(t)]) for t in th]
    a = [np.array([x, y]) + rp * np.array([math.cos(t + phi), math.sin(t + phi)]) for t in th]
    u = [(ai - bi) / np.linalg.norm(ai - bi) for ai, bi in zip(a, b, strict=True)]
    out = []
    for i in range(3):
        j, k = [m for m in range(3) if m != i]
        s = np.linalg.solve(np.column_stack([u[j], -u[k]]), a[k] - a[j])[0]
        q = a[j] + s * u[j]
        r = a[i] - q
        v = np.array([-r[1], r[0]]) / np.linalg.norm(r)
        out.append(abs(float(u[i] @ v)))
    return min(out)


@pytest.fixture(scope="module")
def rpr_map():
    mech = us.load("3rpr", {"actuation": "P"})
    result = us.workspace_map(mech, ["x=-0.1:0.1:3", "y=-0.1:0.1:3"], over="pose",
                              fixed={"yaw": 0.3}, boundaries=False)
    return mech, result


def test_map_lti_and_good_transmission_share_by_hand(rpr_map):
    mech, result = rpr_map
    perf = performance_map(mech, result, threshold=0.7)
    xs, ys = result.axes[0].values, result.axes[1].values
    expected = np.array([[hand_lti(x, y, 0.3) for y in ys] for x in xs])
    np.testing.assert_allclose(perf.lti, expected, atol=1e-7)
    assert perf.reachable == 9
    assert perf.good == int(np.sum(expected >= 0.7))
    assert perf.share == pytest.approx(perf.good / 9)


def test_map_largest_effort_by_hand_free_body(rpr_map):
    # In-plane load F = (3, 1) N, M = 0.5 N·m about the platform origin: Σ τ_i û_i + F = 0,
    # Σ τ_i ((A_i − c) × û_i) + M = 0 at each cell; the field is max |τ_i|.
    mech, result = rpr_map
    perf = performance_map(mech, result, load=[3, 1, 0, 0, 0, 0.5])
    x, y, phi, rb, rp = 0.1, -0.1, 0.3, 0.4, 0.15
    th = [2 * math.pi * i / 3 for i in range(3)]
    c = np.array([x, y])
    a = [c + rp * np.array([math.cos(t + phi), math.sin(t + phi)]) for t in th]
    u = [(ai - rb * np.array([math.cos(t), math.sin(t)])) for ai, t in zip(a, th, strict=True)]
    u = [ui / np.linalg.norm(ui) for ui in u]
    m = np.array([[ui[0] for ui in u], [ui[1] for ui in u],
                  [float((ai - c)[0] * ui[1] - (ai - c)[1] * ui[0]) for ai, ui in
                   zip(a, u, strict=True)]])
    tau = np.linalg.solve(m, -np.array([3.0, 1.0, 0.5]))
    assert perf.max_effort[2, 0] == pytest.approx(float(np.abs(tau).max()), rel=1e-8)
