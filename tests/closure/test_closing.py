"""closure.closing: the damped Newton closure, and its stop on a target out of reach.

The four-bar of models/fourbar with ``rocker:=0.1``: ground pivots A = (0, 0), D = (0.4, 0),
crank 0.15, coupler 0.35, rocker 0.1. With the crank at absolute angle θ, the loop closes iff
``|coupler − rocker| ≤ |B − D| ≤ coupler + rocker`` (the circles about B and D meet), with
``|B − D|² = 0.15² + 0.4² − 2·0.15·0.4 cos θ = 0.1825 − 0.12 cos θ``. At θ = π, ``|B − D| = 0.55``
and ``coupler + rocker = 0.45``: out of reach, and the least-squares closest the chain comes
is the coupler and the rocker stretched in line towards D, a gap of ``0.55 − 0.45 = 0.1``
(the loop joint's position residual; its axes stay parallel, all along z). The fold of the
forward kinematics is at ``|B − D| = 0.45``: ``cos θ* = (0.1825 − 0.2025) / 0.12 = −1/6``.
The model draws the crank at θ = 1.0, so the actuator value is ``θ − 1``.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
import urdfscrew.closure.closing as closing
from urdfscrew.errors import AssemblyError


@pytest.fixture(scope="module")
def short_rocker():
    return us.load("fourbar", args={"rocker": "0.1"})


def crank_for(distance: float) -> float:
    """The actuator value (θ − 1) putting B at ``distance`` from D (θ in (0, π))."""
    return float(np.arccos((0.1825 - distance**2) / 0.12)) - 1.0


def test_a_target_out_of_reach_stops_on_its_least_squares_gap(short_rocker, monkeypatch):
    calls = []
    real = closing.closure_equations
    monkeypatch.setattr(closing, "closure_equations",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    with pytest.raises(AssemblyError) as err:  # Newton from the drawing (no walk to it)
        short_rocker.assemble(actuators=[np.pi - 1.0], continuation=False)
    # the gap of the module docstring, to the precision the stop leaves (decreases < 1e-3)
    assert err.value.residuals["RD"] == pytest.approx(0.1, rel=0.02)
    # stopped on the stall, well before the 100-iteration limit it used to run to (about 90
    # iterations and 140 evaluations of the closure, with the mechanism's free closure after)
    assert err.value.iterations < 50
    assert len(calls) < 80


@pytest.mark.parametrize("inside", [1e-3, 1e-6, 1e-9, 0.0])
def test_targets_up_to_the_fold_still_close(short_rocker, inside):
    # Next to the fold Newton converges linearly (a double root): it must not read as a stall.
    state = short_rocker.assemble(actuators=[crank_for(0.45 * (1.0 - inside))])
    assert state.residual <= 1e-10 * short_rocker.length
    # B at the distance asked: the crank held, and the loop closed through C
    q = state.q
    assert float(q[0]) == pytest.approx(crank_for(0.45 * (1.0 - inside)), abs=1e-12)


def test_a_target_just_past_the_fold_is_refused(short_rocker):
    # 1e-9 of 0.45 outside: a gap of 4.5e-10, above the closure tolerance 1e-10 L
    with pytest.raises(AssemblyError):
        short_rocker.assemble(actuators=[crank_for(0.45 * (1.0 + 1e-9))])


def test_the_stall_rule_changes_no_closure(short_rocker, monkeypatch):
    # The same targets with the stop switched off: the same configurations, bit for bit.
    values = [crank_for(d) for d in (0.3, 0.44, 0.45 * (1 - 1e-6))]
    now = [short_rocker.assemble(actuators=[v]).q for v in values]
    monkeypatch.setattr(closing, "STALL_STEPS", 10**9)
    before = [short_rocker.assemble(actuators=[v]).q for v in values]
    for a, b in zip(now, before, strict=True):
        assert np.array_equal(a, b)
