"""Tests of urdfscrew.mechanism.kinematic_graph: bodies, limbs as components, velocity closure."""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdf_builders import cvec, joint, link, lvec, robot, same_span
from urdfscrew.formats.models import example_robot_data_robots
from urdfscrew.mechanism.kinematic_graph import Edge, solve_motion, split_limbs

needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")


# -- limbs of the bundled models and robots -----------------------------------------------------
def test_3rps_has_three_limbs():
    mech = us.load("3rps")
    assert [lb.name for lb in mech.limbs] == ["limb 1", "limb 2", "limb 3"]
    # README table: limb 1 is the tree chain to the platform, limbs 2 and 3 close by S2, S3.
    assert [lb.joints for lb in mech.limbs] == [
        ("R1", "P1", "S1_x", "S1_y", "S1_z"), ("R2", "P2", "S2"), ("R3", "P3", "S3")]
    assert all(lb.internal_loops == 0 for lb in mech.limbs)
    assert mech.graph.appendages == ()


def test_6ups_has_six_limbs():
    mech = us.load("6ups")
    assert len(mech.limbs) == 6
    assert mech.limbs[0].joints == ("U1_1", "U1_2", "P1", "S1_x", "S1_y", "S1_z")
    for j in range(2, 7):
        assert mech.limbs[j - 1].joints == (f"U{j}_1", f"U{j}_2", f"P{j}", f"S{j}")
    assert all(lb.internal_loops == 0 for lb in mech.limbs)


def test_rdelta_limbs_each_hold_one_internal_loop():
    """Limb bodies: upper arm, elbow bar, rod a, rod b, wrist bar (5), plus base and platform:
    a spanning tree has 6 edges; the limb has 7 joints, so one independent (parallelogram)
    loop."""
    mech = us.load("rdelta")
    assert len(mech.limbs) == 3
    for i, lb in enumerate(mech.limbs, start=1):
        assert lb.internal_loops == 1
        assert sorted(lb.joints) == sorted(f"limb{i}_R{k}" for k in range(1, 8))
        assert len(lb.bodies) == 5


@needs_erd
def test_panda_has_one_limb_and_finger_appendages():
    mech = us.load("panda")
    assert len(mech.limbs) == 1
    fingers = sorted(j for app in mech.graph.appendages for j in app.joints)
    assert fingers == ["panda_finger_joint1", "panda_finger_joint2"]
    assert all(app.name.startswith("appendage ") for app in mech.graph.appendages)


def test_linkage_without_platform_is_one_appendage():
    mech = us.load("fourbar")
    assert mech.graph.platform is None
    assert mech.limbs == ()
    (app,) = mech.graph.appendages
    assert app.joints == ("RA", "RB", "RC", "RD")
    assert app.internal_loops == 1  # 3 bodies + base, 4 edges: one loop


def test_bodies_merge_links_through_fixed_joints():
    mech = us.load("3rps")
    plat = mech.graph.body_of("platform")
    assert plat == mech.graph.platform
    assert set(mech.graph.bodies[plat]) == {"leg1_tip", "platform"}  # platform_mount is fixed
    assert mech.graph.body_of("base") == mech.graph.base == 0
    with pytest.raises(KeyError):
        mech.graph.body_of("nope")


def test_limb_to_dict():
    d = us.load("3rps").limbs[1].to_dict()
    assert d == {"name": "limb 2", "joints": ["R2", "P2", "S2"], "internal_loops": 0}


def test_inline_mechanism_with_an_appendage_on_the_platform_and_on_the_base():
    text = robot(link("base"), link("a"), link("top"), link("finger"), link("flag"),
                 joint("A", "revolute", "base", "a"), joint("B", "revolute", "a", "top"),
                 joint("F", "prismatic", "top", "finger"), joint("G", "revolute", "base", "flag"),
                 '<mechanism base="base" platform="top"/>')
    mech = us.Mechanism.from_urdf_string(text)
    assert [lb.joints for lb in mech.limbs] == [("A", "B")]
    assert sorted(app.joints for app in mech.graph.appendages) == [("F",), ("G",)]


# -- split_limbs on hand-made graphs ------------------------------------------------------------
def e(name, parent, child, loop=False):
    return Edge(name, parent, child, (name,), ((0, 1.0),), loop)


def test_direct_base_platform_edge_is_a_limb_of_its_own():
    # bodies: 0 base, 1 platform, 2 middle. Edges: 0-1 direct, 0-2, 2-1.
    limbs, apps = split_limbs(3, [e("d", 0, 1), e("x", 0, 2), e("y", 2, 1)], 0, 1)
    assert [lb.joints for lb in limbs] == [("d",), ("x", "y")]
    assert limbs[0].bodies == () and limbs[1].bodies == (2,)
    assert apps == []


def test_internal_loops_count_edges_beyond_a_spanning_tree():
    # One limb of bodies 2, 3 with edges 0-2, 2-3, 2-3 (twice), 3-1: nodes 0,1,2,3 -> 3 tree
    # edges, 5 edges -> 2 loops.
    edges = [e("a", 0, 2), e("b", 2, 3), e("c", 2, 3), e("d", 2, 3), e("f", 3, 1)]
    limbs, _ = split_limbs(4, edges, 0, 1)
    (lb,) = limbs
    assert lb.internal_loops == 2
    assert lb.edges == (0, 1, 2, 3, 4)


def test_components_touching_one_side_are_appendages():
    edges = [e("a", 0, 2), e("b", 2, 1), e("c", 1, 3), e("d", 0, 4)]
    limbs, apps = split_limbs(5, edges, 0, 1)
    assert [lb.joints for lb in limbs] == [("a", "b")]
    assert [ap.joints for ap in apps] == [("c",), ("d",)]
    assert [ap.name for ap in apps] == ["appendage 1", "appendage 2"]


def test_a_branch_off_a_limbs_body_is_an_appendage_not_part_of_the_limb():
    # bodies 0 base, 1 platform; the limb 0-2-3-1; off body 2 a chain 2-4-5 and off body 3 a
    # closed loop 3-6, 6-7, 7-3 (three edges on one cycle through 3 only). No simple path from
    # 0 to 1 passes through 4, 5, 6 or 7 (each is reached from the limb through one body, and
    # a simple path cannot leave and re-enter at the same body): the limb is a, b, c; the
    # branches are appendages, the loop one with its internal loop (3 edges, 2 bodies + the
    # body 3 it hangs from: 3 - (2 + 1 - 1) = 1).
    edges = [e("a", 0, 2), e("b", 2, 3), e("c", 3, 1), e("d", 2, 4), e("f", 4, 5),
             e("g", 3, 6), e("h", 6, 7), e("k", 7, 3)]
    limbs, apps = split_limbs(8, edges, 0, 1)
    assert [(lb.joints, lb.bodies, lb.internal_loops) for lb in limbs] == [
        (("a", "b", "c"), (2, 3), 0)]
    assert [(ap.joints, ap.bodies, ap.internal_loops) for ap in apps] == [
        (("d", "f"), (4, 5), 0), (("g", "h", "k"), (6, 7), 1)]


def test_a_loop_on_the_path_stays_in_the_limb_with_its_parallel_edges():
    # 0-2, then two routes 2-3 (edges b, c: parallel) and 2-4-3 (d, f), then 3-1: every edge
    # is on a simple path from 0 to 1 (through b, through c, or through d and f).
    edges = [e("a", 0, 2), e("b", 2, 3), e("c", 2, 3), e("d", 2, 4), e("f", 4, 3),
             e("g", 3, 1)]
    (lb,), apps = split_limbs(5, edges, 0, 1)
    assert lb.joints == ("a", "b", "c", "d", "f", "g") and apps == []
    assert lb.internal_loops == 2  # 6 edges, 3 bodies + base + platform: 6 - (5 - 1)


def test_a_side_branch_s_freedom_is_an_appendage_in_the_analysis():
    # A planar 2R arm (j1 at the origin, j2 at x = 0.3, both about z) to the platform 'tip',
    # and a revolute j3 about x on the first link carrying a side link: the platform moves
    # with the 2R alone (2 DOF); j3 moves only the side link: 1 idle freedom, an appendage.
    lim = 'lower="-3" upper="3"'
    text = robot(*(link(n) for n in ("base", "l1", "tip", "side")),
                 joint("j1", "revolute", "base", "l1", axis="0 0 1").replace(
                     'lower="-6.3" upper="6.3"', lim),
                 joint("j2", "revolute", "l1", "tip", xyz="0.3 0 0", axis="0 0 1"),
                 joint("j3", "revolute", "l1", "side", xyz="0.1 0 0", axis="1 0 0"),
                 '<mechanism base="base" platform="tip"/>')
    mech = us.Mechanism.from_urdf_string(text)
    (lb,) = mech.graph.limbs
    assert lb.joints == ("j1", "j2")
    assert [ap.joints for ap in mech.graph.appendages] == [("j3",)]
    a = us.analyse(mech, mech.assemble(), finite=False)
    assert a.mobility.platform_motion.order == 2 and a.mobility.mechanism == 3
    assert a.mobility.idle_kinds.to_dict() == {"self_motion": 0, "appendage": 1,
                                               "loop_spin": 0}


def test_no_platform_every_component_is_an_appendage():
    limbs, apps = split_limbs(3, [e("a", 0, 1), e("b", 1, 2), e("c", 2, 0)], 0, None)
    assert limbs == []
    (ap,) = apps
    assert ap.joints == ("a", "b", "c") and ap.internal_loops == 1


# -- solve_motion on hand-made graphs -----------------------------------------------------------
S_Z = lvec([0, 0, 1], [1, 0, 0])
S_Z2 = lvec([0, 0, 1], [0, 1, 0])
C_X = cvec([1, 0, 0])


def edge(name, parent, child, rate, mult=1.0):
    return Edge(name, parent, child, (name,), ((rate, mult),))


def test_single_joint_body_twist_is_its_screw():
    sol = solve_motion(2, [edge("r", 0, 1, 0)], [S_Z[None, :]], 0, 1, 1e-9)
    assert sol.twists.shape == (1, 2, 6)
    assert same_span(sol.twists[:, 1, :], [S_Z])
    np.testing.assert_allclose(sol.twists[:, 0, :], 0)
    # The rate and the twist agree: twist = rate * screw.
    np.testing.assert_allclose(sol.twists[0, 1], sol.rates[0, 0] * S_Z, atol=1e-14)


def test_serial_pair_spans_both_screws():
    sol = solve_motion(3, [edge("r", 0, 1, 0), edge("p", 1, 2, 1)], [S_Z[None], C_X[None]],
                       0, 2, 1e-9)
    assert sol.rates.shape[0] == 2
    assert same_span(sol.twists[:, 2, :], [S_Z, C_X])
    assert same_span(sol.twists[:, 1, :], [S_Z])


def test_two_parallel_different_joints_lock_the_body():
    sol = solve_motion(2, [edge("r1", 0, 1, 0), edge("r2", 0, 1, 1)],
                       [S_Z[None], S_Z2[None]], 0, 2, 1e-9)
    assert np.abs(sol.twists[:, 1, :]).max(initial=0.0) < 1e-12


def test_two_parallel_identical_joints_leave_one_motion():
    sol = solve_motion(2, [edge("r1", 0, 1, 0), edge("r2", 0, 1, 1)], [S_Z[None], S_Z[None]],
                       0, 2, 1e-9)
    assert same_span(sol.twists[:, 1, :], [S_Z])


def test_mimic_multiplier_shares_a_rate():
    # Both edges are driven by rate 0; the second with multiplier 2: V2 = w (S_Z + 2 C_X).
    sol = solve_motion(3, [edge("a", 0, 1, 0), edge("b", 1, 2, 0, mult=2.0)],
                       [S_Z[None], C_X[None]], 0, 1, 1e-9)
    assert sol.rates.shape == (1, 1)
    assert same_span(sol.twists[:, 2, :], [S_Z + 2 * C_X])


def test_triangle_of_parallel_revolutes_is_rigid():
    # base -r1- 1 -r2- 2, and 2 -r3- base: three parallel z lines (planar triangle, rigid).
    s1, s2, s3 = lvec([0, 0, 1], [0, 0, 0]), lvec([0, 0, 1], [1, 0, 0]), lvec([0, 0, 1],
                                                                               [0, 1, 0])
    sol = solve_motion(3, [edge("r1", 0, 1, 0), edge("r2", 1, 2, 1), edge("r3", 2, 0, 2)],
                       [s1[None], s2[None], s3[None]], 0, 3, 1e-9)
    assert np.abs(sol.twists).max(initial=0.0) < 1e-12  # a triangle does not move


def test_two_freedoms_of_one_edge_on_one_rate_add_up():
    # An edge whose two screws share rate 0 (the screws add, one entry of the closure matrix):
    # the body moves along S_Z + C_X, one motion, as with the sum written as one screw.
    two = Edge("c", 0, 1, ("c1", "c2"), ((0, 1.0), (0, 1.0)))
    sol = solve_motion(2, [two], [np.array([S_Z, C_X])], 0, 1, 1e-9)
    one = solve_motion(2, [edge("c", 0, 1, 0)], [(S_Z + C_X)[None]], 0, 1, 1e-9)
    assert sol.rates.shape == (1, 1)
    assert same_span(sol.twists[:, 1, :], [S_Z + C_X])
    np.testing.assert_allclose(np.abs(sol.twists), np.abs(one.twists), atol=1e-15)


def test_screws_written_at_once_are_the_loop_bit_for_bit(monkeypatch):
    # solve_motion writes every screw into its closure matrix in one indexed step where no
    # two share an entry; the matrix, hence its SVD, is the one of writing them one by one
    # (the same products and differences). Compared on the bundled 3-RPS and rdelta.
    import urdfscrew.mechanism.kinematic_graph as kg

    template = kg._closure_template.__wrapped__
    meches = [us.load(name) for name in ("3rps", "rdelta")]
    states = [m.assemble() for m in meches]

    def solve(m, st):
        return m.motion_solution(st, list(range(len(m.graph.edges))), 1e-9)[0]

    fast = [solve(m, st) for m, st in zip(meches, states, strict=True)]
    monkeypatch.setattr(kg, "_closure_template", lambda *args: (*template(*args)[:2], None))
    slow = [solve(m, st) for m, st in zip(meches, states, strict=True)]
    for a, b in zip(fast, slow, strict=True):
        assert np.array_equal(a.twists, b.twists)
        assert np.array_equal(a.singular_values, b.singular_values)
