"""The fast dip search of map boundaries (maps.edge_search._fast_dip) and the points it finds.

Expected values are independent of the code: the minimisers of functions written here, and for
the planar 3-RPR with prismatic actuation (models/3rpr/README.md: B_i = rb (cos th_i, sin th_i),
A_i = (x, y) + rp (cos(th_i + phi), sin(th_i + phi)), th_i = 2 pi (i - 1) / 3, rb = 0.4,
rp = 0.15) the direct singularity derived by hand: with P_i actuated, locking the actuators
leaves each leg R-P-R with its P locked, an R-R dyad whose constraint is the force along the
leg line B_i A_i (the elimination force of leg i). The platform moves uncontrolled exactly
where the three leg lines meet in one point (or are parallel): with the lines in homogeneous
coordinates l_i = (B_i, 1) x (A_i, 1), where det [l_1; l_2; l_3] = 0.
"""

import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.maps import edge_search
from urdfscrew.maps.workspace import workspace_map

RB, RP, PHI = 0.4, 0.15, 0.3
T_TOL = 1e-8
TOL = 1e-9


def drive(search, f):
    """Run a search on ``f`` to its end: (the point it returns, the points it asked for)."""
    asked = []
    try:
        t, _, _ = next(search)
        while True:
            asked.append(t)
            t, _, _ = search.send(f(t))
    except StopIteration as end:
        return end.value, asked


def cells(f, ts):
    return [(t, f(t)) for t in ts]


def test_a_v_with_unequal_slopes_is_located_in_few_points():
    tip = 0.107  # the cell at 0.1 is the lowest: 3 * 0.007 < 0.4 * 0.093

    def f(t):
        return 3.0 * (tip - t) if t < tip else 0.4 * (t - tip)

    t, asked = drive(edge_search._fast_dip(cells(f, [0.0, 0.1, 0.2]), "direct", TOL, T_TOL), f)
    assert abs(t - tip) <= T_TOL
    assert len(asked) <= 10  # the golden section asks for about 30, then bisects the floor


def test_a_curved_v_is_located():
    tip = 0.0731  # |g| with g curved: g(t) = (t - tip) (1 + 4 (t - tip)) / (1 + t)

    def f(t):
        return abs((t - tip) * (1.0 + 4.0 * (t - tip)) / (1.0 + t))

    t, asked = drive(edge_search._fast_dip(cells(f, [0.05, 0.07, 0.09]), "direct", TOL, T_TOL),
                     f)
    assert abs(t - tip) <= T_TOL
    assert len(asked) <= 12


def test_a_dip_well_above_zero_ends_early():
    low = 0.0123

    def f(t):
        return 0.01 + 5.0 * (t - low) ** 2

    t, asked = drive(edge_search._fast_dip(cells(f, [0.0, 0.01, 0.02]), "direct", TOL, T_TOL),
                     f)
    assert 0.0 <= t <= 0.02 and f(t) >= 0.01  # not a singular point
    assert len(asked) <= 6  # not refined to t_tol


def test_a_dip_just_above_zero_is_refined_to_its_minimum():
    low, floor = 0.0123, 2e-4  # a V that misses 0 by little: refined until it is clear

    def f(t):
        return floor + abs(t - low)

    t, _ = drive(edge_search._fast_dip(cells(f, [0.0, 0.01, 0.02]), "direct", TOL, T_TOL), f)
    assert abs(t - low) <= T_TOL


def test_a_floor_is_located_at_its_centre():
    centre, half = 0.0414, 2e-6  # an index read through a rank decision: 0 on a floor

    def f(t):
        return 0.0 if abs(t - centre) < half else 2.0 * (abs(t - centre) - half) + 5e-9

    t, asked = drive(edge_search._fast_dip(cells(f, [0.03, 0.04, 0.05]), "direct", TOL, T_TOL),
                     f)
    assert abs(t - centre) <= T_TOL
    assert len(asked) <= 40


def test_a_minimum_at_a_line_end_is_the_end():
    def f(t):
        return 0.02 + t  # the line starts at its lowest cell

    t, _ = drive(edge_search._fast_dip(cells(f, [0.0, 0.1]), "direct", TOL, T_TOL), f)
    assert abs(t - 0.0) <= T_TOL


def leg_lines_meet(x, y, phi=PHI):
    """det [l_1; l_2; l_3] of the unit leg lines (length units): 0 at the direct singularity."""
    rows = []
    for i in range(3):
        th = 2.0 * math.pi * i / 3.0
        b = np.array([RB * math.cos(th), RB * math.sin(th), 1.0])
        a = np.array([x + RP * math.cos(th + phi), y + RP * math.sin(th + phi), 1.0])
        line = np.cross(b, a)
        rows.append(line / np.linalg.norm(line[:2]))
    return float(np.linalg.det(np.array(rows)))


@pytest.fixture(scope="module")
def rpr_map():
    mech = us.load("3rpr", {"actuation": "P"})
    asked = []
    assemble = edge_search.LineSearch.assemble

    def counted(self, t, search):
        asked.append(t)
        return assemble(self, t, search)

    starts = []
    fast_dip = edge_search._fast_dip

    def counted_dip(*args):
        starts.append(args)
        return fast_dip(*args)

    mp = pytest.MonkeyPatch()
    mp.setattr(edge_search.LineSearch, "assemble", counted)
    mp.setattr(edge_search, "_fast_dip", counted_dip)
    try:
        m = workspace_map(mech, ["x=-0.3:0.3:9", "y=-0.3:0.3:9"], over="pose",
                          fixed={"yaw": PHI})
    finally:
        mp.undo()
    return m, len(asked), len(starts)


def test_the_direct_singular_points_are_where_the_leg_lines_meet(rpr_map):
    m, _, _ = rpr_map
    dks = [p for p in m.boundaries if p.kind == "DKS"]
    assert len(dks) >= 8  # the curve crosses many edges of the 9 x 9 grid
    for p in dks:
        x, y = (float(c) for c in p.coordinates)
        assert abs(leg_lines_meet(x, y)) <= 1e-7
        # the edge's two cells lie on either side of the curve (the test discriminates)
        step = (0.6 / 8, 0.0) if p.axis == "x" else (0.0, 0.6 / 8)
        lo = [float(v) for v in m.axes[0].values], [float(v) for v in m.axes[1].values]
        c0 = (lo[0][p.cell[0]], lo[1][p.cell[1]])
        c1 = (c0[0] + step[0], c0[1] + step[1])
        assert leg_lines_meet(*c0) * leg_lines_meet(*c1) < 0.0
        assert abs(leg_lines_meet(x + 1e-4 * (step[0] > 0), y + 1e-4 * (step[1] > 0))) > 1e-6
        # and the configuration reported is that pose
        mech_pose = us.load("3rpr", {"actuation": "P"}).platform_xyzrpy(p.q)
        assert np.allclose([mech_pose[0], mech_pose[1], mech_pose[5]], [x, y, PHI], atol=1e-9)


def test_a_dip_is_refined_in_few_points(rpr_map):
    _, asked, searches = rpr_map
    assert searches >= 8
    assert asked <= 15 * searches  # the sweep's golden section and floor: about 64 a dip


def wrapped_distance(model, q0, q1):
    """Joint-space distance with revolute angles compared modulo 2 pi."""
    d = np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float)
    for j in model.joints[1:]:
        if j.shortname().startswith("JointModelR") and j.nq == 1:
            d[j.idx_q] = (d[j.idx_q] + math.pi) % (2.0 * math.pi) - math.pi
    return float(np.linalg.norm(d))


def test_the_refinement_stays_on_the_branch_of_the_edge_cells(rpr_map):
    # Near a leg passing close to its base anchor the leg swings fast between two cells; a
    # guess interpolated between them led the solve onto the leg's other branch (its length
    # of the other sign), and the point was dropped with a note
    m, _, _ = rpr_map
    model = us.load("3rpr", {"actuation": "P"}).model
    assert not any("assembly branch" in n for n in m.notes)
    q = np.asarray(m.q)
    for p in m.boundaries:
        c0 = tuple(p.cell)
        c1 = tuple(c + (k == (0 if p.axis == "x" else 1)) for k, c in enumerate(c0))
        edge = wrapped_distance(model, q[c0], q[c1])
        assert min(wrapped_distance(model, q[c0], p.q),
                   wrapped_distance(model, q[c1], p.q)) <= edge + 1e-9
