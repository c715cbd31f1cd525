"""closure.actuator_walk: actuator values reached along the straight path from the start.

A slider-crank (written here): crank a = 0.1 about the origin, drawn at θ0 = 60°; rod b = 0.3;
the slider on the x axis (a prismatic loop joint). With the crank at θ the slider is at
``x = a cos θ ± √(b² − a² sin² θ)``; the file draws the + branch (x = 0.05 + √0.0825 at θ0).
Both branches exist for every θ (b > a), and the + branch never meets the − one (their gap
``2√(b² − a² sin² θ) ≥ 2√(b² − a²) > 0``), so the continuous motion from the drawing stays on
it: a sweep of the crank from 0 keeps x = a cos θ + √(b² − a² sin² θ).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us
from slider_crank_loop import SLIDER_CRANK, TH0, branch_x
from urdfscrew.closure.actuator_walk import WALK_STEP, walk_steps


@pytest.fixture(scope="module")
def crank(tmp_path_factory):
    path = tmp_path_factory.mktemp("walk") / "slider_crank.urdf"
    path.write_text(SLIDER_CRANK)
    return us.load(str(path))


def test_the_drawing_is_on_the_plus_branch(crank):
    assert crank.platform_xyzrpy(crank.assemble().q)[0] == pytest.approx(branch_x(TH0), abs=1e-9)


@pytest.mark.parametrize("turn", [2.0, -1.0, 0.5, 3.5, -2.9])
def test_actuator_values_far_from_the_start_stay_on_its_branch(crank, turn):
    # Newton from the drawing in one go landed on the - branch at +2.0 and -1.0 (x = -0.3994
    # at 2.0); the walk ends where a sweep of the crank from the drawing does.
    state = crank.assemble(actuators=[turn])
    x = crank.platform_xyzrpy(state.q)[0]
    assert x == pytest.approx(branch_x(TH0 + turn), abs=1e-9)
    assert state.note is None
    values = np.linspace(0.0, turn, 41)[:, None]
    sweep = us.sweep(crank, us.Path("actuators", np.linspace(0, 1, 41), values, ("RA",)),
                     refine=False)
    assert sweep.platform_pose[-1][0] == pytest.approx(x, abs=1e-9)


def test_the_step_count(crank):
    # 2 rad in steps of at most WALK_STEP rad; a value within one step is Newton's alone
    q = crank.assemble().q
    assert walk_steps(crank, q, {"RA": 2.0}) == math.ceil(2.0 / WALK_STEP)
    assert walk_steps(crank, q, {"RA": 0.5 * WALK_STEP}) == 1


def test_a_path_through_a_fold_falls_back_to_newton_and_says_so():
    # The four-bar of tests/closure/test_closing.py (rocker 0.1): the loop closes only where
    # |B - D| <= 0.45, i.e. cos θ >= -1/6: θ outside (1.7382, 4.5450). Drawn at θ = 1.0, the
    # crank turned to θ = 2π - 1.2 (cos θ = cos 1.2 > -1/6: reachable) by increasing values
    # crosses the unreachable arc: the walk stops there, Newton from the start decides.
    mech = us.load("fourbar", args={"rocker": "0.1"})
    target = 2 * math.pi - 1.2 - 1.0  # crank angle 2π - 1.2, as a value from the drawing
    state = mech.assemble(actuators=[target])
    assert state.residual <= 1e-10 * mech.length
    assert state.note is not None and "assembly mode" in state.note
