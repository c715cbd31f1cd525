"""``us.analyse`` on the bundled models (and ur5), with hand-derived expectations.

Sources: Zhao, Li, Yang, Yu, Robotica 27 (2009) §4.2 (Examples 4, 5), §4.3-4.4 (6-10); the
models' READMEs for their topology and dimensions only. Grübler-Kutzbach (spatial) is
M = 6 (n - 1 - j) + sum f with n rigid bodies (base included; the massless intermediate links of
the U and S macros count, while links welded by fixed joints are one body) and j joints. A
2- or 3-DOF joint written as a chain of 1-DOF joints adds one body and one joint per extra
freedom, which leaves M unchanged (+6 - 6), so the classic counts agree with the model's.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.analysis.mobility import grubler_kutzbach
from urdfscrew.closure.freedoms import mechanism_freedoms
from urdfscrew.formats.models import example_robot_data_robots

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])
THETAS = np.radians([0.0, 120.0, 240.0])


def radial(th):
    return np.array([np.cos(th), np.sin(th), 0.0])


def tangent(th):
    return np.array([-np.sin(th), np.cos(th), 0.0])


def lvec(s, r):
    s = np.asarray(s, dtype=float)
    s = s / np.linalg.norm(s)
    return np.concatenate([s, np.cross(np.asarray(r, dtype=float), s)])


_CACHE: dict = {}


def analysed(name, args=None):
    key = (name, tuple(sorted((args or {}).items())))
    if key not in _CACHE:
        mech = us.load(name, args)
        _CACHE[key] = (mech, us.analyse(mech))
    return _CACHE[key]


def joint_position(mech, joint):
    """World position of a tree joint's frame at q = 0 (Pinocchio placements only)."""
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, pin.neutral(mech.model))
    return data.oMi[mech.model.getJointId(joint)].translation.copy()


def homogeneous_line(point, normal):
    """Planar line {X : n . X = n . P} as (n_x, n_y, -n . P)."""
    return np.array([normal[0], normal[1], -normal[:2] @ point[:2]])


# ---------------------------------------------------------------------------
# The summary table
# ---------------------------------------------------------------------------

# name: (dof, T, R, platform constraint order, redundant, mechanism, idle, GK, lie closed,
#        locked DOF with the model's actuators)
EXPECTED = {
    # 3-RPS (Examples 7, 9, 10): one force per limb, three non-concurrent coplanar forces
    # (order 3) -> 1T2R, not Lie closed. Each limb has 5 joints and a 5-system, so no idle
    # motion: mechanism = 3. GK: n = 10 (base, platform, 2 leg bodies per limb, 2 S1 links),
    # j = 11 (R1 P1 S1x S1y S1z, R2 P2 S2, R3 P3 S3), f = 15: 6 (10 - 1 - 11) + 15 = 3
    # (classic: n = 8, j = 9: 6 (-2) + 15 = 3). Locked P: 0 (six independent lines, see
    # test_3rps_with_p_locked_is_rigid in test_mobility.py, same dimensions as the defaults).
    "3rps": (3, 1, 2, 3, 0, 3, 0, 3, False, 0),
    # 3-UPU (Example 5): couples along r_i, coplanar (order 2, one redundant) -> 3T1R about z,
    # Schoenflies (Lie closed). GK: n = 12 (base, platform, Ub_link1 + lower + upper per limb,
    # Up1_link1), j = 13 (5 in limb 1, 3 + loop U in limbs 2 and 3), f = 15:
    # 6 (12 - 1 - 13) + 15 = 3 (classic n = 8, j = 9, f = 15: 3), while the true DOF is 4.
    # Locked P: a twist (w e_z; v) reciprocal to three leg lines: 3 equations, 4 unknowns: 1.
    "3upu": (4, 3, 1, 2, 1, 4, 0, 3, True, 1),
    # Rotational Delta (Example 4), parallelograms closed: limb constraint = couples normal to
    # t_i (order 2); union over t_i at 120 deg = all couples (order 3): 3T, redundant
    # 3 x 2 - 3 = 3. GK: n = 17 (base, platform, upper_arm, elbow_bar, rod_a, rod_b,
    # wrist_bar per limb), j = 21 (7 R per limb), f = 21: 6 (17 - 1 - 21) + 21 = -9.
    # Mechanism: per limb 7 joints minus rank 3 of the planar parallelogram loop = 4 freedoms
    # for a 4-system: no idle motion. Locked R1: see test_rdelta_locked_actuators_rigid.
    "rdelta": (3, 3, 0, 3, 3, 3, 0, -9, True, 0),
    # Planar 3-RRR (Example 6): each limb (three z lines) has the constraint 3-system {couples
    # along x, y; force along z}; the three limbs apply the same system: order 3, redundant
    # 3 x 3 - 3 = 6, planar motion 2T1R (Lie closed). GK: n = 8, j = 9, f = 9:
    # 6 (8 - 1 - 9) + 9 = -3 while the DOF is 3.
    "3rrr": (3, 2, 1, 3, 6, 3, 0, -3, True, 0),
    # Planar 3-RPR (Example 8): the same limb constraint 3-system (z lines + in-plane couple)
    # and the same counts.
    "3rpr": (3, 2, 1, 3, 6, 3, 0, -3, True, 0),
    # 6-UPS: six independent screws per limb -> no constraint, 6 DOF. GK: n = 22 (base,
    # platform, U link + lower + upper per leg, 2 S1 links), j = 26 (U_1 U_2 P per leg,
    # S1_x S1_y S1_z, loop S2..S6), f = 18 + 3 + 15 = 36: 6 (22 - 1 - 26) + 36 = 6 (classic
    # n = 14, j = 18, f = 36: 6 (14 - 1 - 18) + 36 = 6).
    "6ups": (6, 3, 3, 0, 0, 6, 0, 6, True, 0),
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bundled_model_mobility(name):
    mech, a = analysed(name)
    r = a.mobility
    got = (r.dof, r.translations, r.rotations, r.constraint_order, r.redundant_constraints,
           r.mechanism, r.idle, r.grubler_kutzbach, r.lie_closed, r.locked_dof)
    assert got == EXPECTED[name]
    assert r.motion_type == f"{EXPECTED[name][1]}T{EXPECTED[name][2]}R"
    assert grubler_kutzbach(mech) == EXPECTED[name][7]
    assert a.model == mech.name
    assert a.actuators == mech.actuators


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bundled_platform_models_are_finitely_mobile(name):
    # At the generic default poses every first-order freedom is a real motion.
    _, a = analysed(name)
    f = a.mobility.finite
    assert f is not None
    assert f.first_order == EXPECTED[name][5]
    assert f.finite == f.first_order
    assert f.all_finite
    assert all(x > f.threshold for x in f.ratios)


def test_gk_body_and_joint_counts_match_the_hand_counts():
    # (n bodies, j joints, sum f) from the README topologies (see EXPECTED comments).
    counts = {"3rps": (10, 11, 15), "3upu": (12, 13, 15), "rdelta": (17, 21, 21),
              "3rrr": (8, 9, 9), "3rpr": (8, 9, 9), "6ups": (22, 26, 36)}
    for name, (n, j, f) in counts.items():
        mech, _ = analysed(name)
        g = mech.graph
        assert (len(g.bodies), len(g.edges), sum(len(e.dofs) for e in g.edges)) == (n, j, f)
        assert grubler_kutzbach(mech) == 6 * (n - 1 - j) + f


# ---------------------------------------------------------------------------
# Limb and platform systems, model by model
# ---------------------------------------------------------------------------


def limb_index(lb):
    """0, 1, 2 from the digit in the limb's first joint name (R1, limb2_R1, Ub3_1, ...)."""
    digits = [c for c in lb.joints[0] if c.isdigit()]
    return int(digits[0]) - 1


def test_3rps_limb_constraint_is_a_force_through_the_s_centre_parallel_to_r():
    # README: R_i along t_i at B_i = rb u_i; S at A_i = rp u_i + h z (defaults rp 0.15,
    # h 0.35); at q = 0 the platform is at the reference pose. The constraint force is the line
    # along t_i through A_i (Example 10, first sentence).
    _, a = analysed("3rps")
    for lb in a.mobility.limbs:
        i = limb_index(lb)
        t = tangent(THETAS[i])
        s_centre = 0.15 * radial(THETAS[i]) + 0.35 * Z
        assert lb.motion.order == 5 and lb.constraint.order == 1
        assert lb.constraint.contains(us.line(t, s_centre))
        (sc,) = lb.constraint.interpretable_basis()
        assert sc.classify(length=a.mobility.length) == "line"
        assert np.linalg.norm(np.cross(sc.direction, t)) < 1e-9
        np.testing.assert_allclose(sc.point_nearest(s_centre), s_centre, atol=1e-9)
    pm = a.mobility.platform_motion
    assert pm.contains(us.couple(Z))
    assert pm.contains(us.line(X, (0.0, 0.0, 0.35)))
    assert not pm.contains(us.line(Z, (0.0, 0.0, 0.35)))


def test_3rps_constraint_singularity_reached_by_pose():
    # Example 10 with the bundled model: the flipped triangle S_i - c = rp (cos(-th_i - phi),
    # sin(-th_i - phi)) (see test_mobility.py) is the platform triangle rp u_i reflected in the
    # x axis and turned by -phi: orientation Rz(-phi) Rx(pi), i.e. rpy (pi, 0, -phi), centre
    # c + h e_z = (rp cos phi, rp sin phi, h). There the three forces meet at
    # Q = (2 rp cos phi, 2 rp sin phi, h): order 2, DOF 4 = 1T3R.
    mech = us.load("3rps")
    rp, h, phi = 0.15, 0.35, 0.3
    state = mech.assemble(pose=[rp * np.cos(phi), rp * np.sin(phi), h, np.pi, 0.0, -phi])
    r = us.analyse(mech, state, finite=False).mobility
    assert (r.constraint_order, r.redundant_constraints) == (2, 1)
    assert (r.dof, r.translations, r.rotations) == (4, 1, 3)
    q = np.array([2 * rp * np.cos(phi), 2 * rp * np.sin(phi), h])
    for lb in r.limbs:
        t = tangent(THETAS[limb_index(lb)])
        assert lb.constraint.contains(us.line(t, q))
    assert r.platform_motion.contains(us.line((0.3, -0.2, 1.0), q))
    assert r.platform_motion.contains(us.couple(Z))


def test_3upu_platform_rotation_is_about_z():
    _, a = analysed("3upu")
    r = a.mobility
    for lb in r.limbs:
        assert lb.constraint.order == 1
        assert lb.constraint.contains(us.couple(radial(THETAS[limb_index(lb)])))
    # 3T1R: every z line (any point) is a platform twist, no x or y line is.
    for p in [(0.0, 0.0, 0.3), (1.0, -2.0, 0.0)]:
        assert r.platform_motion.contains(us.line(Z, p))
    assert not r.platform_motion.contains(us.line(X, (0.0, 0.0, 0.3)))
    assert not r.platform_motion.contains(us.line(Y, (0.0, 0.0, 0.3)))
    assert r.lie_closed and r.locked_dof == 1
    assert r.locked_motion is not None and r.locked_motion.order == 1


def test_rdelta_limb_is_3t1r_with_couples_normal_to_r1():
    # Three parallel R (|| t) not coplanar: the rotation about t plus the two couples normal
    # to t. The closed parallelogram (axes n = t x d / lf, rods d normal to t at q = 0) moves
    # its far bar by n x d, parallel to (t x d) x d = -t |d|^2: a couple along t. Limb: 3T1R,
    # order 4. Constraint: (f; m) with f . v = 0 for all couples -> f = 0, and m . t = 0: the
    # couples normal to t, order 2 (it contains the seed's single couple, along t x n).
    _, a = analysed("rdelta")
    for lb in a.mobility.limbs:
        t = tangent(THETAS[limb_index(lb)])
        u = radial(THETAS[limb_index(lb)])
        assert (lb.motion.order, lb.motion.translations, lb.motion.rotations) == (4, 3, 1)
        assert (lb.constraint.order, lb.constraint.translations) == (2, 2)
        assert lb.constraint.contains(us.couple(u))
        assert lb.constraint.contains(us.couple(Z))
        assert not lb.constraint.contains(us.couple(t))
        assert lb.motion.contains(us.couple(t))
    assert a.mobility.redundant_constraints == 3 * 2 - 3


def test_rdelta_locked_actuators_rigid():
    # With R1_i locked, limb i allows (besides the forbidden rotations) translations in
    # span{couple (E - W) x t_i, couple t_i}, whose normal is the rod direction projected
    # normal to t_i. Three such rod directions (from Pinocchio's joint placements: R6 - R4 is
    # rod_a) that are independent leave no translation: locked DOF 0.
    mech, a = analysed("rdelta")
    normals = []
    for i in range(3):
        t = tangent(THETAS[i])
        d = joint_position(mech, f"limb{i + 1}_R6") - joint_position(mech, f"limb{i + 1}_R4")
        normals.append(d - t * (d @ t))
    assert abs(np.linalg.det(np.array(normals))) > 1e-3
    assert a.mobility.locked_dof == 0


def planar_checks(r):
    pm, pc = r.platform_motion, r.platform_constraint
    for p in [(0.0, 0.0, 0.0), (0.3, -0.7, 0.0)]:
        assert pm.contains(us.line(Z, p))
        assert pc.contains(us.line(Z, p))
    assert pm.contains(us.couple(X)) and pm.contains(us.couple(Y))
    assert not pm.contains(us.couple(Z))
    assert pc.contains(us.couple(X)) and pc.contains(us.couple(Y))
    assert not pc.contains(us.line(X, (0.0, 0.0, 0.0)))
    for lb in r.limbs:
        assert lb.constraint.order == 3
        assert lb.constraint.contains(us.couple(X)) and lb.constraint.contains(us.couple(Y))
        assert lb.constraint.contains(us.line(Z, (0.1, 0.2, 0.0)))


def test_3rrr_is_planar_and_rigid_with_base_rs_locked():
    # Locked base R: each RR dyad adds the in-plane force along its distal line E_i A_i (it
    # meets both remaining z axes). Those three lines are not concurrent (homogeneous-line
    # determinant below, from Pinocchio's joint placements and the README's A_i), so with the
    # out-of-plane 3-system they make 6: locked DOF 0.
    mech, a = analysed("3rrr")
    planar_checks(a.mobility)
    x, y, phi, rp_, rb, l1, l2 = 0.02, 0.01, 0.2, 0.12, 0.4, 0.25, 0.25
    lines = []
    for i, th in enumerate(THETAS):
        b = rb * radial(th)
        e = joint_position(mech, f"R{i + 1}_elbow")
        ap = np.array([x, y, 0.0]) + rp_ * radial(th + phi)
        assert abs(np.linalg.norm(e - b) - l1) < 1e-12
        assert abs(np.linalg.norm(ap - e) - l2) < 1e-12
        d = ap - e
        lines.append(homogeneous_line(ap, np.array([-d[1], d[0], 0.0])))
    assert abs(np.linalg.det(np.array(lines))) > 1e-4
    assert a.mobility.locked_dof == 0


def test_3rpr_is_planar_and_rigid_with_base_rs_locked():
    # Example 8: locked base R, each P-R dyad's in-plane constraint is the force through A_i
    # normal to the leg. DKS iff the three lines are concurrent (or parallel). At the default
    # pose (README: B_i = rb u_i, A_i = (x, y) + rp u(th_i + phi)) they are not.
    _, a = analysed("3rpr")
    planar_checks(a.mobility)
    x, y, phi, rp_, rb = 0.02, 0.01, 0.3, 0.15, 0.4
    lines = []
    for th in THETAS:
        b = rb * radial(th)
        ap = np.array([x, y, 0.0]) + rp_ * radial(th + phi)
        lines.append(homogeneous_line(ap, ap - b))
    assert abs(np.linalg.det(np.array(lines))) > 1e-4
    assert a.mobility.locked_dof == 0


def test_6ups_has_no_constraint_and_is_rigid_with_legs_locked():
    # Each U-P-S limb spans all twists: no constraint (order 0), 6 DOF. Locked P: the six leg
    # lines B_j A_j (formulas of the model's header) are independent.
    _, a = analysed("6ups")
    r = a.mobility
    assert all(lb.constraint.order == 0 and lb.motion.order == 6 for lb in r.limbs)
    assert r.constraint_order == 0 and r.dof == 6
    rb, rp_, h, db, dp = 0.3, 0.2, 0.35, 0.2, 0.25
    legs = []
    for j in range(1, 7):
        k, s = (j - 1) // 2, (1 if j % 2 == 0 else -1)
        b = rb * radial(2 * np.pi * k / 3 + s * db)
        ap = h * Z + rp_ * radial(2 * np.pi * k / 3 + s * (np.pi / 3 - dp))
        legs.append(lvec(ap - b, b))
    assert abs(np.linalg.det(np.array(legs))) > 1e-5
    assert r.locked_dof == 0


# ---------------------------------------------------------------------------
# Linkages without a platform: mechanism mobility and GK
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["fourbar", "parallelogram"])
def test_overconstrained_linkage_mobility_vs_gk(name):
    # Single loop of four z revolutes: n = 4 bodies, j = 4, f = 4:
    # spatial GK 6 (4 - 1 - 4) + 4 = -2; planar GK 3 (4 - 1) - 2 x 4 = 1 = the true mobility
    # (the loop closure of planar parallel axes has rank 3: 4 - 3 = 1).
    mech = us.load(name)
    state = mech.assemble()
    theta, _ = mechanism_freedoms(mech, state.q, us.DEFAULT_TOL)
    assert theta.shape == (1, 3)
    assert grubler_kutzbach(mech) == -2
    assert (len(mech.graph.bodies), len(mech.graph.edges)) == (4, 4)
    a = us.analyse(mech, state)  # a linkage: analysed without a platform (test_linkage.py)
    assert a.mobility is None and a.linkage.mechanism == 1


def test_parallelogram_freedom_rates():
    # Parallelogram ABCD: the crank and rocker turn alike and the coupler translates, so the
    # relative rates are RA = w, RB = -w (coupler angle RA + RB = 0), RC = w.
    mech = us.load("parallelogram")
    theta, _ = mechanism_freedoms(mech, mech.assemble().q, us.DEFAULT_TOL)
    v = theta[0] / theta[0][0]
    np.testing.assert_allclose(v, [1.0, -1.0, 1.0], atol=1e-9)


# ---------------------------------------------------------------------------
# Invariance: the same models in millimetres, and other arguments
# ---------------------------------------------------------------------------

MM_ARGS = {
    "3rps": {"rb": "300", "rp": "150", "h": "350"},
    "3upu": {"rb": "300", "rp": "150", "h": "300"},
    "rdelta": {"rb": "200", "rp": "60", "la": "200", "lf": "450", "e": "80"},
    "3rrr": {"rb": "400", "rp": "120", "l1": "250", "l2": "250", "x": "20", "y": "10"},
    "3rpr": {"rb": "400", "rp": "150", "x": "20", "y": "10"},
    "6ups": {"rb": "300", "rp": "200", "h": "350"},
}


def summary(r):
    return (r.dof, r.translations, r.rotations, r.constraint_order, r.redundant_constraints,
            r.mechanism, r.idle, r.grubler_kutzbach, r.lie_closed, r.locked_dof)


@pytest.mark.parametrize("name", sorted(MM_ARGS))
def test_models_in_millimetres_give_the_same_mobility(name):
    mech_m, _ = analysed(name)
    mech, a = analysed(name, MM_ARGS[name])
    assert mech.length == pytest.approx(1000.0 * mech_m.length, rel=1e-9)
    assert summary(a.mobility) == EXPECTED[name]
    assert [lb.constraint.order for lb in a.mobility.limbs] == \
        [lb.constraint.order for lb in analysed(name)[1].mobility.limbs]
    assert a.mobility.finite.all_finite


def test_3rps_other_heights_keep_1t2r():
    for h in ("0.25", "0.5"):
        _, a = analysed("3rps", {"h": h})
        assert summary(a.mobility) == EXPECTED["3rps"]


# ---------------------------------------------------------------------------
# analyse options
# ---------------------------------------------------------------------------


def test_analyse_without_actuators_and_without_finite_check():
    mech = us.load("3upu")
    a = us.analyse(mech, actuators=[], finite=False)
    assert a.actuators == ()
    assert a.mobility.locked_dof is None and a.mobility.finite is None
    assert a.mobility.dof == 4


def test_analyse_with_other_actuators():
    # 3-RPS with R actuation (README actuation:=R), here given by name: at the symmetric
    # default pose with R1..R3 locked each P-S limb keeps the P couple along the leg and the
    # three lines through S_i; its constraint 2-system is the force along t_i through S_i
    # and the force through S_i normal to the leg in the leg's vertical plane (both meet the
    # S lines and are normal to the leg). The six lines are independent (determinant below,
    # README dimensions rb 0.3, rp 0.15, h 0.35): locked DOF 0.
    lines = []
    for th in THETAS:
        s_centre = 0.15 * radial(th) + 0.35 * Z
        d = s_centre - 0.3 * radial(th)
        lines += [lvec(tangent(th), s_centre), lvec(np.cross(d, tangent(th)), s_centre)]
    assert abs(np.linalg.det(np.array(lines))) > 1e-4
    mech = us.load("3rps")
    a = us.analyse(mech, actuators=["R1", "R2", "R3"], finite=False)
    assert a.actuators == ("R1", "R2", "R3")
    assert a.mobility.locked_dof == 0
    with pytest.raises(us.UsageError):
        us.analyse(mech, actuators=["nope"], finite=False)
    with pytest.raises(us.UsageError):
        us.analyse(mech, actuators=["P1", "P1"], finite=False)


def test_analysis_to_dict_is_consistent():
    _, a = analysed("3upu")
    d = a.to_dict()
    assert d["model"] == a.model
    assert d["mobility"]["platform"] == 4 and d["mobility"]["type"] == "3T1R"
    assert d["mobility"]["locked_dof"] == 1 and d["mobility"]["finite"] is True
    assert len(d["limbs"]) == 3
    assert d["platform"]["constraint_order"] == 2 and d["platform"]["motion_order"] == 4
    assert len(d["platform"]["motions"]) == 4 and len(d["platform"]["constraints"]) == 2
    assert d["configuration"]["q"] == a.configuration.q.tolist()


# ---------------------------------------------------------------------------
# ur5 (example-robot-data): one serial limb
# ---------------------------------------------------------------------------

needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")


def pin_jacobian(mech, q):
    """The world joint Jacobian from Pinocchio directly (linear-first rows)."""
    model = mech.model
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    return data.J.copy()


@needs_erd
def test_ur5_generic_configuration_is_6dof():
    mech = us.load("ur5")
    assert mech.joint_names == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    rng = np.random.default_rng(2024)
    q = rng.uniform(-np.pi, np.pi, 6)
    # independent genericity check: the 6 joint twists are well conditioned
    sv = np.linalg.svd(pin_jacobian(mech, q), compute_uv=False)
    assert sv[-1] / sv[0] > 1e-3
    r = us.analyse(mech, mech.assemble(q=q)).mobility
    assert (r.dof, r.constraint_order, r.motion_type) == (6, 0, "3T3R")
    assert len(r.limbs) == 1 and r.limbs[0].motion.order == 6
    assert r.mechanism == 6 and r.idle == 0 and r.grubler_kutzbach == 6
    assert r.finite.all_finite


@needs_erd
def test_ur5_wrist_singularity_is_5dof():
    # UR wrist singularity: wrist_2 (q5) = 0 makes the wrist_1 and wrist_3 axes parallel; they
    # are also parallel to shoulder_lift and elbow, and four parallel lines span only one
    # rotation and two translations: rank 5. Rotation directions left: the pan axis z, the
    # common horizontal direction a, and the wrist_2 axis (normal to a, here not along z):
    # 3, so 5 = 2T3R. Checked on Pinocchio's own Jacobian.
    mech = us.load("ur5")
    rng = np.random.default_rng(2024)
    q = rng.uniform(-np.pi, np.pi, 6)
    q[4] = 0.0
    jac = pin_jacobian(mech, q)
    w = jac[3:, :]
    for k in (1, 2, 5):
        assert np.linalg.norm(np.cross(w[:, 3], w[:, k])) < 1e-12
    assert np.linalg.matrix_rank(w[:, [0, 3, 4]], tol=1e-6) == 3
    r = us.analyse(mech, mech.assemble(q=q)).mobility
    assert (r.dof, r.constraint_order) == (5, 1)
    assert (r.translations, r.rotations) == (2, 3)


# ---------------------------------------------------------------------------
# Away from the drawn pose
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("legs", [(0.05, -0.02, 0.08), (-0.04, 0.03, 0.0), (0.1, 0.1, 0.1)])
def test_3rps_tilted_poses_stay_1t2r(legs):
    # The R axes are fixed along t_i, so every constraint force is horizontal (along t_i)
    # through S_i. Three lines of pairwise different directions are dependent only if coplanar
    # and concurrent (the CS), which small leg changes from the non-concurrent home do not
    # reach: order 3. The only couple normal to all three t_i is e_z: 1T2R.
    mech = us.load("3rps")
    state = mech.assemble(actuators=list(legs))
    r = us.analyse(mech, state, finite=False).mobility
    assert (r.dof, r.translations, r.rotations, r.constraint_order) == (3, 1, 2, 3)
    assert r.platform_motion.contains(us.couple(Z))
    for lb in r.limbs:
        (w,) = lb.constraint.basis
        t = tangent(THETAS[limb_index(lb)])
        assert np.linalg.norm(np.cross(w[:3], t)) < 1e-9 * np.linalg.norm(w[:3])
    assert not r.lie_closed


@pytest.mark.parametrize("pose", [(0.02, -0.01, 0.32, 0.0, 0.0, 0.2),
                                  (-0.03, 0.02, 0.27, 0.0, 0.0, -0.15)])
def test_3upu_keeps_3t1r_after_translation_and_rotation_about_z(pose):
    # Seed Example 5: after any translation or rotation about z, base and platform stay
    # parallel and the two U planes of a limb stay parallel, so the constraint stays a couple
    # normal to vertical planes (horizontal): order 2, 3T1R about z, finite.
    mech = us.load("3upu")
    state = mech.assemble(pose=list(pose))
    r = us.analyse(mech, state).mobility
    assert (r.dof, r.translations, r.rotations, r.constraint_order) == (4, 3, 1, 2)
    assert r.platform_motion.contains(us.line(Z, pose[:3]))
    for lb in r.limbs:
        (w,) = lb.constraint.basis
        assert np.linalg.norm(w[:3]) < 1e-9 * np.linalg.norm(w[3:])
        assert abs(w[5]) < 1e-9 * np.linalg.norm(w[3:])
    assert r.lie_closed and r.finite.all_finite


def test_gk_counts_a_mimic_joint_as_coupled():
    # base -J1- a, base -J2- b with J2 mimicking J1: n = 3 bodies, j = 2 joints, Σf = 2, one
    # coupling c = 1: GK = 6 (3 - 1 - 2) + 2 - 1 = 1 = the true mobility (one free rate).
    from urdf_builders import joint, link, robot

    text = robot(link("base"), link("a"), link("b"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 joint("J2", "revolute", "base", "b", xyz="0.2 0 0", axis="0 0 1",
                       extra='<mimic joint="J1" multiplier="2"/>'))
    mech = us.Mechanism.from_urdf_string(text, platform="a")
    assert grubler_kutzbach(mech) == 1
    assert us.analyse(mech, finite=False).mobility.mechanism == 1


def test_gk_of_panda_counts_its_mimic_finger_once():
    # 7 arm revolutes + 2 finger prismatics, panda_finger_joint2 mimicking joint1 (its URDF):
    # a tree (n - 1 = j), so GK = Σf - c = 9 - 1 = 8.
    from urdfscrew.formats.models import example_robot_data_robots

    if example_robot_data_robots() is None:
        pytest.skip("example-robot-data is not installed")
    assert grubler_kutzbach(us.load("panda")) == 8


def test_an_open_loop_configuration_is_refused():
    # 3-RPS drawn assembled at q = 0 (models/3rps/README.md): limb 2 (R2, P2) closes on the
    # platform through the loop joint S2 and nothing else depends on P2. Lengthening P2 by
    # 0.1 moves the S2 centre on the leg 0.1 along the leg's own line while the platform (on
    # limb 1's tree) stays: S2 is then open by exactly 0.1 and S3 stays closed. A result at
    # that q would describe a mechanism that is not there.
    mech = us.load("3rps")
    q_open = mech.reference_q()
    mech.set_joint_value(q_open, "P2", mech.joint_value(q_open, "P2") + 0.1)
    with pytest.raises(us.AssemblyError, match=r"loop 'S2' is open by 0\.1 ") as err:
        us.analyse(mech, us.Configuration(q_open, 0.0), finite=False)
    assert "\n" not in str(err.value)
    assert err.value.residuals["S2"] == pytest.approx(0.1, rel=1e-9)
    assert err.value.residuals["S3"] < 1e-12
    # assembled from there, it is analysed (the documented way: mech.assemble(q=...))
    st = mech.assemble(q=q_open)
    assert us.analyse(mech, st, finite=False).mobility.dof == 3


@pytest.mark.parametrize("name", ["3rps", "3upu", "agileeye", "3rrr", "rdelta", "fivebar"])
def test_analysis_speedups_change_no_result(name, monkeypatch):
    # The per-configuration memo (Mechanism.memoised), the batched generic orders decided
    # with the limb decisions here (mechanism_analysis.generic_orders_here) and what is kept
    # on the mechanism (memo.by_mechanism) against the path they replace: every system
    # computed afresh, generic orders from singularities.generic_platform, nothing kept. The
    # JSON must be identical.
    import contextlib

    import urdfscrew.analysis.mechanism_analysis as ma
    import urdfscrew.analysis.singularities as sg
    from urdfscrew.analysis.singularities import generic_platform

    mech = us.load(name)
    rng = np.random.default_rng(5)
    acts = {a: mech.joint_value(mech.reference_q(), a) + rng.uniform(-0.02, 0.02)
            for a in mech.actuators}
    states = [mech.assemble(), mech.assemble(actuators=acts)]
    if name == "3rps":  # and at the upside-down constraint singularity (seed Example 10)
        from parallel_geometry import assemble_rps, rps_example10_pose

        states.append(assemble_rps(mech, *rps_example10_pose()[:2])[0])
    fast = [us.analyse(mech, st, finite=False).to_dict() for st in states]
    assert name != "3rps" or fast[-1]["singularity"]["constraint"]
    monkeypatch.setattr(type(mech), "memoised", lambda self: contextlib.nullcontext())
    monkeypatch.setattr(ma, "generic_orders_here",
                        lambda m, s, t, f=None: (generic_platform(m, s, t), None))
    monkeypatch.setattr(sg, "by_mechanism", lambda mech, name, key, build: build())
    slow = [us.analyse(mech, st, finite=False).to_dict() for st in states]
    assert fast == slow


def _singular_cases():
    """(model, xacro args, how to assemble, actuators, the flag expected) at singularities.

    From tests/parallel_geometry.py (the derivations are in tests/analysis/
    test_singularities.py): the 3-RPS at Example 9 (limb 2 in the platform plane: a direct
    singularity with P actuated; the plane ABC perpendicular to limb 2: one with R actuated)
    and Example 10 (the constraint singularity); the 3-RPR with the legs' perpendiculars
    concurrent at the centre (Example 8, direct) and with its legs through the centre under
    P actuation (direct); the 3-RRR with limb 1 stretched (inverse).
    """
    from parallel_geometry import (
        RRR,
        assemble_rps,
        rpr_concurrent_phi,
        rps_example9_p_pose,
        rps_example9_r_pose,
        rps_example10_pose,
    )

    def rps(pose):
        return lambda mech: assemble_rps(mech, *pose[:2])[0]

    stretched = RRR["rb"] - RRR["rp"] - (RRR["l1"] + RRR["l2"])
    return [
        ("3rps", None, rps(rps_example9_p_pose()), None, "direct"),
        ("3rps", None, rps(rps_example9_r_pose()), ["R1", "R2", "R3"], "direct"),
        ("3rps", None, rps(rps_example10_pose()), None, "constraint"),
        ("3rps", None, rps(rps_example10_pose()), ["R1", "R2", "R3"], "constraint"),
        ("3rpr", None, lambda m: m.assemble(pose=[0, 0, 0, 0, 0, rpr_concurrent_phi()]), None,
         "direct"),
        ("3rpr", None, lambda m: m.assemble(pose=[0, 0, 0, 0, 0, 0]), ["P1", "P2", "P3"],
         "direct"),
        ("3rrr", {"x": repr(stretched), "y": 0, "phi": 0}, lambda m: m.assemble(), None,
         "inverse"),
    ]


@pytest.mark.parametrize("case", range(len(_singular_cases())))
def test_round_off_shortcuts_change_no_decision_at_singularities(case, monkeypatch):
    # The shortcuts of analyse that change numbers by round-off only (the locked limb
    # systems from the limb's null space, the actuation redundancy without the whole
    # closure's SVD where its rank is certain, the limb decisions here on the mechanism's
    # own screws) against the computations they replace, at singular configurations where a
    # decision is on its edge: every flag, order, count, type and text the same, every float
    # within 1e-11 of its vector (urdfscrew.analysis.agreement: ~1e-12 at worst seen).
    import urdfscrew.analysis.actuation as ac
    import urdfscrew.analysis.mechanism_analysis as ma
    import urdfscrew.analysis.redundancy as rdy
    from urdfscrew.analysis.agreement import differences
    from urdfscrew.analysis.singularities import batch_plan

    name, args, assemble, acts, flag = _singular_cases()[case]
    mech = us.load(name, args)
    st = assemble(mech)
    fast = us.analyse(mech, st, actuators=acts, finite=False).to_dict()
    assert fast["singularity"][flag]
    monkeypatch.setattr(ac, "rates_held", lambda *a: None)
    monkeypatch.setattr(rdy, "certain_motion", lambda *a: None)
    monkeypatch.setattr(ma, "decisions_here", lambda m, s, t: batch_plan(m).limb_decisions(
        s.q[None], t))
    exact = us.analyse(mech, st, actuators=acts, finite=False).to_dict()
    assert differences(fast, exact) == []


@pytest.mark.parametrize("name", ["3rps", "3upu", "6ups", "agileeye", "rdelta", "3prs"])
def test_round_off_shortcuts_change_no_decision_at_regular_configurations(name, monkeypatch):
    # As above, at the drawn configuration and one moved by the actuators.
    import urdfscrew.analysis.actuation as ac
    import urdfscrew.analysis.mechanism_analysis as ma
    import urdfscrew.analysis.redundancy as rdy
    from urdfscrew.analysis.agreement import differences
    from urdfscrew.analysis.singularities import batch_plan

    mech = us.load(name)
    rng = np.random.default_rng(9)
    acts = {a: mech.joint_value(mech.reference_q(), a) + rng.uniform(-0.02, 0.02)
            for a in mech.actuators}
    states = [mech.assemble(), mech.assemble(actuators=acts)]
    fast = [us.analyse(mech, st, finite=False).to_dict() for st in states]
    monkeypatch.setattr(ac, "rates_held", lambda *a: None)
    monkeypatch.setattr(rdy, "certain_motion", lambda *a: None)
    monkeypatch.setattr(ma, "decisions_here", lambda m, s, t: batch_plan(m).limb_decisions(
        s.q[None], t))
    exact = [us.analyse(mech, st, finite=False).to_dict() for st in states]
    assert differences(fast, exact) == []


def seed_singular_cases() -> list:
    """(mechanism, configuration): the seed's Example 9 (a DKS of the 3-RPS with P actuated),
    Example 10 (its CS), Example 8 (the 3-RPR with concurrent legs) and a regular 3-RPR pose."""
    from parallel_geometry import (
        assemble_rps,
        rpr_concurrent_phi,
        rps_example9_p_pose,
        rps_example10_pose,
    )

    rps = us.load("3rps")
    rpr = us.load("3rpr")
    return [(rps, assemble_rps(rps, *rps_example9_p_pose())[0]),
            (rps, assemble_rps(rps, *rps_example10_pose()[:2])[0]),
            (rpr, rpr.assemble(pose=[0, 0, 0, 0, 0, rpr_concurrent_phi()])),
            (rpr, rpr.assemble(pose=[0.05, -0.03, 0, 0, 0, 0.3]))]


def test_the_singularity_does_not_depend_on_the_redundancy_search():
    # analyse(redundancy=False) (a sweep's or a map's event description) leaves the idle
    # kinds and the actuation redundancy out; the classification must be the same as the
    # full analysis's at the seed's singular configurations (Example 9: a DKS of the 3-RPS
    # with P actuated; Example 10: its CS; Example 8: the 3-RPR with concurrent legs) and at a
    # regular one.
    flagged = 0
    for mech, st in seed_singular_cases():
        full = us.analyse(mech, st, finite=False, transmission_indices=False)
        lean = us.analyse(mech, st, finite=False, transmission_indices=False,
                          redundancy=False)
        assert lean.mobility.redundancy is None and lean.mobility.idle_kinds is None
        assert lean.singularity.to_dict() == full.singularity.to_dict()
        flagged += bool(full.singularity.direct or full.singularity.constraint)
    assert flagged == 3  # the three seed examples are singular


def test_singularity_at_is_the_analysis_singularity(tmp_path):
    # singularity_at (a sweep's or a map's event description) computes the singularity
    # without the mechanism's freedoms, the transmission, the redundancy or the warnings: it
    # must be the full analysis's, bit for bit, at the seed's singular configurations
    # (Example 9: a DKS of the 3-RPS with P actuated; Example 10: its CS; Example 8: the
    # 3-RPR with concurrent legs), a regular one, with the generic orders given (as sweeps
    # give them) and found here (None), on the 6-UPS, and on a structure (the generic
    # spatial 4R of tests/structure_fixtures.py, mobility 0 by tests/analysis/
    # test_structure.py's derivation: the text says so, from the mechanism's freedoms).
    from structure_fixtures import skew_4r
    from urdfscrew.analysis.mechanism_analysis import generic_orders, singularity_at

    acts = [["P1", "P2", "P3"], None, None, ["P1", "P2", "P3"]]
    cases = [(m, st, a) for (m, st), a in zip(seed_singular_cases(), acts, strict=True)]
    ups = us.load("6ups")
    cases.append((ups, ups.assemble(), None))
    rigid = us.load(skew_4r(tmp_path), platform="L2")
    cases.append((rigid, rigid.assemble(), None))
    flagged = 0
    for mech, st, acts in cases:
        full_acts = mech.resolve_actuators(acts)
        for given in (None, generic_orders(mech, st, 1e-6)):
            gco = None if given is None else given.generic_constraint_order
            glo = None if given is None else given.generic_limb_orders
            full = us.analyse(mech, st, acts, finite=False, generic_constraint_order=gco,
                              generic_limb_orders=glo)
            lean = singularity_at(mech, st, full_acts, None, gco, glo)
            assert lean.to_dict() == full.singularity.to_dict(), mech.name
        if mech is rigid:
            assert "a structure" in lean.text
        flagged += bool(full.singularity.direct or full.singularity.constraint)
    assert flagged == 3  # the three seed examples are singular
