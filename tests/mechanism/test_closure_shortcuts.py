"""``mechanism.closure_shortcuts``: null spaces of the velocity closure without its SVD.

Each shortcut is checked against ``kinematic_graph.solve_motion`` (the closure's own SVD) on the
same configuration: the same dimension and the same span (equal orthogonal projectors), and it
must refuse where its argument does not hold. Expected dimensions come from the models' joint
counts (models/*/README.md) and the seed paper's singular configurations
(tests/parallel_geometry.py).
"""

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import assemble_rps, rps_example10_pose
from urdfscrew.mechanism.closure_shortcuts import certain_motion, rates_held
from urdfscrew.mechanism.kinematic_graph import MotionSolution, closure_matrix
from urdfscrew.screws.rank_decisions import MARGIN_FACTOR

TOL = 1e-9


def _space(sol):
    """The orthogonal projector on the span of a solution's rows (twists and rates)."""
    rows = np.hstack([sol.twists.reshape(sol.twists.shape[0], -1), sol.rates])
    return rows.T @ rows


def _whole(mech, st):
    g = mech.graph
    with mech.memoised():
        rows = mech.normalised_edge_screws(st)
        exact = mech.motion_solution(st, list(range(len(g.edges))), TOL)[0]
    fast = certain_motion(len(g.bodies), list(g.edges), rows, g.base, g.n_rates, TOL)
    return fast, exact, rows


def test_a_limb_with_its_prismatic_joint_held_is_the_locked_closure():
    # 3-RPS limb 1: R1, P1, S1 (x, y, z): 5 rates, 5 freedoms (serial). Holding P1 leaves R1
    # and the three S lines: 4 freedoms, the same space as the closure solved with P1 locked.
    mech = us.load("3rps")
    st = mech.assemble(actuators=[0.01, -0.02, 0.03])
    lb = mech.limbs[0]
    p1 = next(mech.graph.edges[i] for i in lb.edges if mech.graph.edges[i].name == "P1")
    with mech.memoised():
        full = mech.motion_solution(st, list(lb.edges), TOL)[0]
        locked = mech.motion_solution(st, list(lb.edges), TOL, ["P1"])[0]
    coeffs = rates_held(full, [p1.rates[0][0]])
    held = MotionSolution(coeffs @ full.rates, np.einsum("kn,nbd->kbd", coeffs, full.twists),
                          full.singular_values)
    assert full.rates.shape[0] == 5 and held.rates.shape[0] == locked.rates.shape[0] == 4
    assert np.allclose(held.rates[:, p1.rates[0][0]], 0.0, atol=1e-15)
    assert np.allclose(held.rates @ held.rates.T + np.einsum(
        "kbd,jbd->kj", held.twists, held.twists), np.eye(4), atol=1e-14)  # orthonormal
    assert np.abs(_space(held) - _space(locked)).max() < 1e-13


def test_rates_held_refuses_a_rate_that_never_moves():
    # Two freedoms, the second rate zero in both: holding it cannot take a freedom away.
    rates = np.array([[1.0, 0.0], [0.0, 0.0]])
    sol = MotionSolution(rates, np.zeros((2, 1, 6)), np.zeros(0))
    assert rates_held(sol, [1]) is None
    assert np.array_equal(rates_held(sol, []), np.eye(2))
    # the first column, [1, 0], is held: the second row is left, [0, 0] (a zero freedom)
    assert np.allclose(np.abs(rates_held(sol, [0])), [[0.0, 1.0]])


def test_rates_held_of_two_columns_keeps_their_complement():
    # Three orthonormal freedoms over three rates (the identity): holding rates 0 and 2
    # leaves the second freedom alone.
    sol = MotionSolution(np.eye(3), np.zeros((3, 1, 6)), np.zeros(0))
    keep = rates_held(sol, [0, 2])
    assert keep.shape == (1, 3) and np.allclose(np.abs(keep), [[0.0, 1.0, 0.0]])


@pytest.mark.parametrize(("name", "dim"), [
    ("3rps", 3),  # 3 serial limbs of 5 freedoms, GK 3; the three limb forces independent
    ("6ups", 6),  # 6 serial limbs of 6 freedoms, no constraint
    ("3prs", 3),  # as the 3-RPS, the P at the base
    ("ur5", 6),  # a serial arm: no loop, so the closure has full row rank everywhere
])
def test_certain_null_space_is_the_closures_where_no_constraint_is_redundant(name, dim):
    mech = us.load(name)
    fast, exact, _ = _whole(mech, mech.assemble())
    assert fast is not None and fast.rates.shape[0] == exact.rates.shape[0] == dim
    assert np.abs(_space(fast) - _space(exact)).max() < 1e-13


@pytest.mark.parametrize("name", ["3rrr", "3rpr", "3upu", "rdelta", "agileeye"])
def test_no_certainty_where_the_constraints_are_redundant(name):
    # A planar 3-RRR / 3-RPR: each limb applies the same 3-system (couples about x, y and
    # the force along z), 6 redundant constraints; the 3-UPU's three horizontal couples span 2
    # directions (1 redundant); rdelta's parallelograms and limbs repeat couples; the
    # agile eye's spherical limbs all constrain the same point. A redundant constraint is a
    # set of edge wrenches in equilibrium that every joint transmits: the closure matrix
    # loses row rank, so no bound can certify full row rank.
    mech = us.load(name)
    fast, exact, rows = _whole(mech, mech.assemble())
    assert fast is None
    g = mech.graph
    a, _ = closure_matrix(len(g.bodies), list(g.edges), rows, g.base, g.n_rates)
    assert np.linalg.matrix_rank(a, tol=1e-9) < a.shape[0]


def test_no_certainty_at_the_3rps_constraint_singularity():
    # Example 10: the three limb forces in one plane through one point span 2 dimensions, so
    # the closure loses a row and the mechanism gains a freedom (4 instead of 3).
    mech = us.load("3rps")
    st = assemble_rps(mech, *rps_example10_pose()[:2])[0]
    fast, exact, _ = _whole(mech, st)
    assert fast is None and exact.rates.shape[0] == 4


def test_where_certain_the_closure_has_full_row_rank_with_margin():
    # The claim behind the shortcut: wherever it certifies, the closure's own smallest
    # singular value is above MARGIN_FACTOR times the rank threshold, so its SVD decides
    # full row rank too (here on 3-RPS configurations up to 0.04 of stroke away).
    mech = us.load("3rps")
    g = mech.graph
    rng = np.random.default_rng(11)
    certified = 0
    for _ in range(12):
        st = mech.assemble(actuators=rng.uniform(-0.04, 0.04, 3))
        fast, _, rows = _whole(mech, st)
        a, _ = closure_matrix(len(g.bodies), list(g.edges), rows, g.base, g.n_rates)
        sv = np.linalg.svd(a, compute_uv=False)
        if fast is not None:
            certified += 1
            assert sv[-1] > MARGIN_FACTOR * TOL * max(1.0, sv[0])
    assert certified == 12
