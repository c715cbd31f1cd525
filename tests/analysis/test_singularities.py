"""Singularities (seed §4.4, Examples 8-10): IKS, DKS, CS, under-actuation, invariance.

Every singular configuration is constructed analytically (derivations in the comments and in
tests/parallel_geometry.py); flags, indices and motions are then checked against that geometry.
"""

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import (
    RPR,
    RPS,
    RRR,
    TH,
    WRIST,
    Z,
    assemble_rps,
    couple,
    is_line_through,
    line,
    planar_base,
    planar_platform,
    rigid_transform,
    rpr_concurrent_phi,
    rps_example9_p_pose,
    rps_example9_r_pose,
    rps_example10_pose,
    rps_symmetric_pose,
    rps_vertices,
    same_screw,
    tangent,
    transform_twist,
    wrap_in_world,
    wrist_urdf,
)
from urdfscrew.formats.models import read_model_text, resolve_model

R_ACT = ["R1", "R2", "R3"]
P_ACT = ["P1", "P2", "P3"]


def flags(s):
    return (s.inverse, s.direct, s.constraint, s.underactuated)


# --------------------------------------------------------------------------------------------
# Example 8: planar 3-RPR, base R actuated
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rpr():
    return us.load("3rpr")


def test_rpr_generic_pose_is_not_singular(rpr):
    a = us.analyse(rpr, finite=False)
    s = a.singularity
    assert flags(s) == (False, False, False, False)
    assert s.indices["direct"] > 1e-2
    assert s.indices["inverse"] > 1e-2
    assert s.motions == ()


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_example8_concurrent_perpendiculars_give_a_rotation_about_the_centre(rpr, sign):
    # x = y = 0, cos φ = rp/rb: A_i ⊥ (A_i − B_i) (derivation in rpr_concurrent_phi), so the
    # three lines through A_i perpendicular to the legs all pass through the centre O; with the
    # base R locked each P-R dyad resists only wrenches in its plane x_i z_i (⊥ leg through A_i)
    # and z-parallel forces / in-plane couples, all reciprocal to the rotation about the
    # vertical line through O: the platform can rotate about it (seed Example 8, case 1).
    phi = sign * rpr_concurrent_phi()
    for a_i, b_i in zip(planar_platform(0, 0, phi, RPR["rp"]), planar_base(RPR["rb"]),
                        strict=True):
        assert abs(a_i @ (a_i - b_i)) < 1e-15
    state = rpr.assemble(pose=[0, 0, 0, 0, 0, phi])
    s = us.analyse(rpr, state, finite=False).singularity
    assert s.direct is True
    assert s.inverse is False and s.constraint is False and s.underactuated is False
    assert s.indices["direct"] < 1e-6
    assert len(s.motions) == 1
    # Rotation about the vertical line through O: the twist (z ; 0). The assembled pose is exact
    # only to the closure tolerance (1e-10 L), hence the looser tolerance.
    assert same_screw(s.motions[0].vector, line(Z, [0, 0, 0]), tol=1e-6)
    assert "rotation" in s.text and "direct kinematic singularity" in s.text


def test_example8_concurrency_drawn_exactly_via_xacro_args():
    phi = rpr_concurrent_phi()
    mech = us.load("3rpr", {"x": 0, "y": 0, "phi": repr(phi)})
    s = us.analyse(mech, finite=False).singularity
    assert s.direct is True
    assert s.indices["direct"] < 1e-9
    assert same_screw(s.motions[0].vector, line(Z, [0, 0, 0]), tol=1e-9)


def test_example8_parallel_legs_give_a_translation():
    # Case 2 (planes x_i z_i parallel) needs the three legs parallel. With equilateral base and
    # platform, A_i − B_i = p + μ ω^i in complex notation (μ = rp e^{iφ} − rb, ω = e^{2πi/3}):
    # three vertices of an equilateral triangle translated by p, which can all be real
    # multiples of one direction only if μ = 0, i.e. rb = rp and φ = 0. So we use rb = rp = 0.3
    # with φ = 0: every leg is A_i − B_i = p = (x, y). With the base R locked, each leg can
    # only slide along itself; the common slide translates the platform along p (the couple
    # perpendicular to the three parallel planes, seed Example 8, case 2).
    x, y = 0.1, 0.05
    mech = us.load("3rpr", {"rb": 0.3, "rp": 0.3, "x": x, "y": y, "phi": 0})
    for a_i, b_i in zip(planar_platform(x, y, 0, 0.3), planar_base(0.3), strict=True):
        assert np.allclose(a_i - b_i, [x, y, 0])
    s = us.analyse(mech, finite=False).singularity
    assert s.direct is True and s.inverse is False and s.constraint is False
    assert s.indices["direct"] < 1e-6
    assert len(s.motions) == 1
    assert same_screw(s.motions[0].vector, couple([x, y, 0]), tol=1e-9)
    assert "translation" in s.text


def test_example8_parallel_legs_reached_by_pose_assembly():
    mech = us.load("3rpr", {"rb": 0.3, "rp": 0.3})
    state = mech.assemble(pose=[0.08, -0.06, 0, 0, 0, 0])
    s = us.analyse(mech, state, finite=False).singularity
    assert s.direct is True and s.indices["direct"] < 1e-6
    assert same_screw(s.motions[0].vector, couple([0.08, -0.06, 0]), tol=1e-6)
    # Turning the platform (φ ≠ 0) breaks the parallelism: not singular.
    state = mech.assemble(pose=[0.08, -0.06, 0, 0, 0, 0.3])
    s = us.analyse(mech, state, finite=False).singularity
    assert s.direct is False and s.indices["direct"] > 1e-3


def test_rpr_p_actuated_legs_through_the_centre_is_direct_singular(rpr):
    # README: at x = y = φ = 0 every leg passes through the centre O. With P locked each leg is
    # an R-R dyad whose reciprocal system contains the line through both R centres (the leg):
    # three forces through O, all reciprocal to the rotation about the z-line through O.
    # Under R actuation the same pose is regular (perpendicular lines meet pairwise elsewhere).
    state = rpr.assemble(pose=[0, 0, 0, 0, 0, 0])
    s = us.analyse(rpr, state, actuators=P_ACT, finite=False).singularity
    assert s.direct is True and s.indices["direct"] < 1e-6
    assert same_screw(s.motions[0].vector, line(Z, [0, 0, 0]), tol=1e-6)
    s = us.analyse(rpr, state, finite=False).singularity
    assert s.direct is False and s.indices["direct"] > 1e-2


# --------------------------------------------------------------------------------------------
# Example 9: 3-RPS, R or P actuated
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rps():
    return us.load("3rps")


def test_rps_analytic_inverse_kinematics_closes_the_loops(rps):
    # Check of the test helper itself: the analytic q is already assembled (0 Newton steps) and
    # puts the platform where asked.
    R, c = rps_symmetric_pose(0.2, 0.33)
    state, q = assemble_rps(rps, R, c)
    assert state.iterations == 0 or np.abs(state.q - q).max() < 1e-9
    rps.update(state.q)
    m = rps.data.oMf[rps.model.getBodyId("platform")]
    assert np.allclose(m.rotation, R, atol=1e-12) and np.allclose(m.translation, c, atol=1e-12)


def test_example9_r_actuated_plane_abc_perpendicular_to_limb2(rps):
    # With R locked, limb i resists the planar pencil through A_i in the plane ⊥ leg i. If plane
    # ABC ⊥ leg 2 it *is* limb 2's pencil plane, so line AC (A = A_1, C = A_3) lies in it and
    # meets every line of all three pencils: the platform can rotate about AC (seed Fig. 15(a)).
    # Pose: the symmetric family, height chosen so that leg 2 ∥ platform normal
    # (rps_example9_r_pose); by the symmetry AC ∥ t_2.
    R, c = rps_example9_r_pose()
    a1, a2, a3 = rps_vertices(R, c)
    leg2 = a2 - RPS["rb"] * np.array([np.cos(TH[1]), np.sin(TH[1]), 0])
    assert np.linalg.norm(np.cross(leg2, R @ Z)) < 1e-12 * np.linalg.norm(leg2)
    state, _ = assemble_rps(rps, R, c)
    s = us.analyse(rps, state, actuators=R_ACT, finite=False).singularity
    assert s.direct is True
    assert s.indices["direct"] < 1e-6
    assert len(s.motions) == 1
    assert is_line_through(s.motions[0].vector, a1, a3 - a1, length=rps.length)
    assert is_line_through(s.motions[0].vector, a3, length=rps.length)
    assert np.linalg.norm(np.cross(a3 - a1, tangent(TH[1]))) < 1e-12
    # "For different actuators, different DKS": with P actuation this pose is regular.
    s = us.analyse(rps, state, actuators=P_ACT, finite=False).singularity
    assert s.direct is False and s.indices["direct"] > 1e-3


def test_example9_p_actuated_limb2_in_the_platform_plane(rps):
    # With P locked, limb i resists the planar pencil through A_i in the plane of the R axis and
    # A_i. With leg 2 in plane ABC and AC ∥ t_2 (symmetry), plane ABC contains the leg and the
    # R_2 axis direction: it is limb 2's pencil plane, and AC meets every line of all three
    # pencils: rotation about AC (seed Fig. 15(b)). Pose from rps_example9_p_pose.
    R, c = rps_example9_p_pose()
    a1, a2, a3 = rps_vertices(R, c)
    leg2 = a2 - RPS["rb"] * np.array([np.cos(TH[1]), np.sin(TH[1]), 0])
    assert abs(leg2 @ (R @ Z)) < 1e-12 * np.linalg.norm(leg2)
    state, _ = assemble_rps(rps, R, c)
    s = us.analyse(rps, state, finite=False).singularity  # default actuators: P
    assert s.direct is True
    assert s.indices["direct"] < 1e-6
    assert len(s.motions) == 1
    assert is_line_through(s.motions[0].vector, a1, a3 - a1, length=rps.length)
    s = us.analyse(rps, state, actuators=R_ACT, finite=False).singularity
    assert s.direct is False


@pytest.mark.parametrize("actuators", [R_ACT, P_ACT])
def test_rps_symmetric_but_generic_pose_is_regular(rps, actuators):
    R, c = rps_symmetric_pose(-0.1, 0.3)
    state, _ = assemble_rps(rps, R, c)
    s = us.analyse(rps, state, actuators=actuators, finite=False).singularity
    assert flags(s) == (False, False, False, False)
    assert s.indices["direct"] > 1e-3


# --------------------------------------------------------------------------------------------
# Example 10: 3-RPS upside-down constraint singularity
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def upside_down(rps):
    R, c, p0 = rps_example10_pose()
    state, _ = assemble_rps(rps, R, c)
    return state, R, c, p0


def test_example10_pose_is_upside_down_with_vertices_on_the_thales_circle(rps, upside_down):
    state, R, c, p0 = upside_down
    assert (R @ Z) @ Z == pytest.approx(-1.0)
    phi = 0.3
    for th, a_i in zip(TH, rps_vertices(R, c), strict=True):
        expect = 2 * RPS["rp"] * np.cos(th - phi) * np.array([np.cos(th), np.sin(th), 0])
        assert np.allclose(a_i, expect + RPS["h"] * Z, atol=1e-12)


@pytest.mark.parametrize("generic", [3, None])
def test_example10_constraint_singularity(rps, upside_down, generic):
    # The three constraint forces (lines through A_i along t_i) are coplanar (z = h) and meet at
    # P0: a planar pencil has only 2 independent lines, so the platform constraint order drops
    # from 3 to 2 (the platform gains a DOF). generic=None: urdfscrew must find 3 by itself.
    state, R, c, p0 = upside_down
    a = us.analyse(rps, state, finite=False, generic_constraint_order=generic)
    s = a.singularity
    assert s.constraint is True
    assert s.generic_constraint_order == 3
    assert a.mobility.constraint_order == 2
    assert a.mobility.dof == 4
    assert s.indices["constraint"] < 1e-6
    assert "constraint singularity" in s.text
    # Every platform constraint wrench is a force through P0 in the plane z = h.
    for v in a.mobility.platform_constraint.basis:
        assert abs(v[2]) < 1e-9 * np.linalg.norm(v[:3])
        assert is_line_through(v, p0, length=rps.length, tol=1e-7)


def test_example10_generic_3rps_is_not_constraint_singular(rps):
    a = us.analyse(rps, finite=False)
    assert a.singularity.constraint is False
    assert a.singularity.generic_constraint_order == 3
    assert a.singularity.indices["constraint"] > 0.1


def test_example10_gains_exactly_one_motion_when_the_generic_order_is_given(rps, upside_down):
    # The order drops by one (3 → 2), so the platform gains one motion; singularity.motions
    # ("the gained (CS) platform motions") should hold generic − here = 1 screw, as it does
    # when the generic order is found automatically. (Regression: with the order given, the
    # whole 4-system used to be listed as gained.)
    state = upside_down[0]
    s = us.analyse(rps, state, finite=False, generic_constraint_order=3).singularity
    assert len(s.motions) == 1


def test_example10_gains_one_motion_when_detected_automatically(rps, upside_down):
    s = us.analyse(rps, upside_down[0], finite=False).singularity
    assert len(s.motions) == 1


# --------------------------------------------------------------------------------------------
# Inverse kinematic singularity and under-actuation
# --------------------------------------------------------------------------------------------
def rrr_stretched_args():
    # Limb 1 fully stretched: |A_1 − B_1| = l1 + l2 = 0.5. With y = φ = 0, A_1 = (x + rp, 0) and
    # B_1 = (rb, 0): x = rb − rp − (l1 + l2) = 0.4 − 0.12 − 0.5 = −0.22 (limbs 2, 3 are then
    # 0.256 from their bases, reachable). E_1 is on segment B_1 A_1, so the elimination screw,
    # the line E_1 A_1, passes through B_1: Sa ∘ Se = 0, an IKS of R1_base only.
    x = RRR["rb"] - RRR["rp"] - (RRR["l1"] + RRR["l2"])
    return {"x": repr(x), "y": 0, "phi": 0}


def test_rrr_stretched_limb_is_an_inverse_kinematic_singularity():
    mech = us.load("3rrr", rrr_stretched_args())
    s = us.analyse(mech, finite=False).singularity
    assert s.inverse is True
    assert s.lost == ("R1_base",)
    assert s.indices["inverse"] < 1e-6
    assert s.direct is False
    assert "inverse kinematic singularity" in s.text


def test_rrr_generic_constraint_order_at_an_iks_is_the_ordinary_one():
    # A planar 3-RRR has platform constraint order 3 at ordinary configurations; at the
    # stretched limb the limb constraint gains the force along the limb (order 4), which is
    # not "the platform constraint order away from a CS". (Regression: the generic order used to
    # be the maximum over this and nearby configurations, which gave 4 here.)
    mech = us.load("3rrr", rrr_stretched_args())
    s = us.analyse(mech, finite=False).singularity
    assert s.generic_constraint_order == 3


def test_rrr_stretched_limb_reached_by_pose_assembly_is_an_iks():
    # The same configuration as above, assembled from the drawn pose by inverse kinematics. The
    # platform pose (−0.22, 0, 0) admits only the stretched limb 1 (|A_1 − B_1| = l1 + l2), so
    # this is the same IKS; the closure equations have a double root here, and a position
    # residual ε leaves an elbow angle error δ with l δ² / 2 ≈ ε: assembly polishes the
    # configuration onto the fold (urdfscrew.closure.folds), where the index is 0 to round-off.
    mech = us.load("3rrr")
    x = float(rrr_stretched_args()["x"])
    state = mech.assemble(pose=[x, 0, 0, 0, 0, 0])
    s = us.analyse(mech, state, finite=False).singularity
    assert s.inverse is True
    assert s.lost == ("R1_base",)
    assert s.indices["inverse"] < 1e-12


def test_3upu_with_three_p_actuators_is_underactuated_not_singular():
    # Seed Example 5: 4 DOF (3T1R), three P actuators: one motion is uncontrolled by design.
    mech = us.load("3upu")
    a = us.analyse(mech, finite=False)
    s = a.singularity
    assert a.mobility.dof == 4
    assert s.underactuated is True
    assert s.inverse is False and s.direct is False and s.constraint is False
    assert "under-actuated" in s.text


def test_no_actuators_gives_constraint_classification_only():
    mech = us.load("3rps")
    a = us.analyse(mech, actuators=[], finite=False)
    assert a.actuation is None
    assert a.singularity is not None
    assert a.singularity.constraint is False
    assert a.singularity.underactuated is False


def test_singularity_to_dict_keys():
    mech = us.load("3rpr", {"x": 0, "y": 0, "phi": repr(rpr_concurrent_phi())})
    d = us.analyse(mech, finite=False).singularity.to_dict()
    for key in ("inverse", "direct", "constraint", "underactuated", "indices", "motions",
                "lost", "text", "generic_constraint_order"):
        assert key in d
    assert set(d["indices"]) == {"inverse", "direct", "constraint"}
    assert d["motions"][0]["kind"] == "line"


# --------------------------------------------------------------------------------------------
# Invariance: length unit and rigid motion of the whole mechanism
# --------------------------------------------------------------------------------------------
# Length arguments from each README ("Arguments (m...)"); angles (phi) and flags are not scaled.
CASES = [
    ("3rpr", None, {"rb": 0.4, "rp": 0.15, "x": 0.02, "y": 0.01}, {}),
    ("3rpr", None, {"rb": 0.4, "rp": 0.15, "x": 0.0, "y": 0.0},
     {"phi": repr(rpr_concurrent_phi())}),
    ("3rps", None, {"rb": 0.3, "rp": 0.15, "h": 0.35}, {}),
    ("3rps", R_ACT, {"rb": 0.3, "rp": 0.15, "h": 0.35}, {}),
    ("3rrr", None, {"rb": 0.4, "rp": 0.12, "l1": 0.25, "l2": 0.25, "x": 0.02, "y": 0.01}, {}),
    ("3upu", None, {"rb": 0.3, "rp": 0.15, "h": 0.3}, {}),
]
IDS = ["3rpr", "3rpr-dks", "3rps-P", "3rps-R", "3rrr", "3upu"]


def compare(s1, s2):
    assert flags(s1) == flags(s2)
    assert s1.generic_constraint_order == s2.generic_constraint_order
    assert set(s1.indices) == set(s2.indices)
    for k, v in s1.indices.items():
        if v < 1e-6:  # singular: both ≈ 0 (relative comparison is meaningless)
            assert s2.indices[k] < 1e-6, k
        else:
            assert s2.indices[k] == pytest.approx(v, rel=1e-6), k


@pytest.mark.parametrize(("model", "acts", "lengths", "other"), CASES, ids=IDS)
def test_indices_do_not_depend_on_the_length_unit(model, acts, lengths, other):
    m1 = us.load(model, {**{k: repr(v) for k, v in lengths.items()}, **other})
    mm = us.load(model, {**{k: repr(v * 1000.0) for k, v in lengths.items()}, **other})
    assert mm.length == pytest.approx(1000.0 * m1.length, rel=1e-9)
    a1 = us.analyse(m1, actuators=acts, finite=False)
    a2 = us.analyse(mm, actuators=acts, finite=False)
    compare(a1.singularity, a2.singularity)
    assert a2.mobility.dof == a1.mobility.dof


@pytest.mark.parametrize(("model", "acts", "lengths", "other"), CASES, ids=IDS)
def test_indices_do_not_depend_on_where_the_mechanism_sits(model, acts, lengths, other):
    args = {**{k: repr(v) for k, v in lengths.items()}, **other}
    m1 = us.load(model, args)
    rng = np.random.default_rng(sum(map(ord, model + str(acts))))
    xyz, rpy = rng.uniform(-2.0, 2.0, 3), rng.uniform(-np.pi, np.pi, 3)
    text = read_model_text(resolve_model(model), dict(args))
    m2 = us.Mechanism.from_urdf_string(wrap_in_world(text, xyz, rpy))
    assert m2.base == "world"
    assert m2.length == pytest.approx(m1.length, rel=1e-9)
    a1 = us.analyse(m1, actuators=acts, finite=False)
    a2 = us.analyse(m2, actuators=acts, finite=False)
    compare(a1.singularity, a2.singularity)
    # The uncontrolled motions move with the mechanism: twist' = Ad_T twist.
    T = rigid_transform(xyz, rpy)
    assert len(a1.singularity.motions) == len(a2.singularity.motions)
    for t1, t2 in zip(a1.singularity.motions, a2.singularity.motions, strict=True):
        assert same_screw(t2.vector, transform_twist(T, t1.vector), tol=1e-6)


def test_rigid_motion_moves_the_example8_rotation_axis():
    # The concurrency point O of Example 8 moves to T·O and the vertical to R z.
    args = {"x": 0, "y": 0, "phi": repr(rpr_concurrent_phi())}
    xyz, rpy = [0.7, -1.2, 0.4], [0.3, -0.5, 2.0]
    text = read_model_text(resolve_model("3rpr"), dict(args))
    mech = us.Mechanism.from_urdf_string(wrap_in_world(text, xyz, rpy))
    s = us.analyse(mech, finite=False).singularity
    T = rigid_transform(xyz, rpy)
    assert s.direct is True
    assert is_line_through(s.motions[0].vector, T.translation, T.rotation @ Z,
                           length=mech.length, tol=1e-7)


# --------------------------------------------------------------------------------------------
# Gained and uncontrolled motions are quotients (issue 12, item 8)
# --------------------------------------------------------------------------------------------
# A 3-UPU spherical wrist, built inline. Limb i (azimuth th_i, radial u_i, tangent t_i = z × u_i):
# base U centre B_i = rb u_i, first axis along B_i -> O (O = (0, 0, h0), the wrist centre), second
# axis t_i; P along B_i -> A_i (A_i = rp u_i + hA z); platform U at A_i, first axis t_i (parallel to
# the base U's second axis), second axis along A_i -> O. The two parallel axes and the P (⊥ them)
# form a planar chain, so the limb's constraint is the force parallel to t_i that meets both
# axes through O: the force through O along t_i (it meets the t_i axes at infinity). Three forces
# through O in independent directions: the platform turns about O (3 rotations).
# At the drawn configuration all three t_i are horizontal: the forces are a planar pencil
# through O in the plane z = h0 (a 2-system), so the platform gains what is reciprocal to the
# pencil and outside the rotations about O: the translation along z (a couple ⊥ the plane is
# reciprocal to every force in it; no rotation about O is missing). With the legs (P) locked,
# each limb also resists the force along its leg (the line through B_i and A_i meets all four U
# axes). Every leg lies in the vertical plane of u_i and z, which contains the vertical through
# O: each leg line meets it (or is parallel), and so does every force through O. So the
# rotation about the vertical through O, a motion the wrist always has, is left free by the
# locked legs: a DKS, coinciding with the CS.


@pytest.fixture(scope="module")
def wrist():
    mech = us.Mechanism.from_urdf_string(wrist_urdf())
    return mech, us.analyse(mech, finite=False)


def test_wrist_constraint_singularity_gains_the_vertical_translation(wrist):
    mech, a = wrist
    o = WRIST["h0"] * Z
    s = a.singularity
    assert a.mobility.dof == 4 and s.generic_constraint_order == 3
    assert s.constraint is True
    # The generic motion (its limit here): the three rotations about O.
    assert s.generic_motion is not None and s.generic_motion.order == 3
    for e in np.eye(3):
        assert s.generic_motion.contains(line(e, o))
    # Gained: the translation along z, not a rotation the wrist already has.
    assert len(s.gained) == 1
    assert s.gained[0].kind == "couple"
    assert same_screw(s.gained[0].vector, couple(Z), tol=1e-9)
    assert s.motions[0] is s.gained[0]
    assert "gains" in s.text and "translation along (0, 0, 1)" in s.text


def test_wrist_direct_singularity_coincides_with_the_constraint_singularity(wrist):
    mech, a = wrist
    o = WRIST["h0"] * Z
    s = a.singularity
    assert s.direct is True
    assert s.indices["direct"] < 1e-9
    assert len(s.uncontrolled) == 1
    assert is_line_through(s.uncontrolled[0].vector, o, Z, length=mech.length, tol=1e-9)
    assert s.motions == s.gained + s.uncontrolled
    # The locked motion here is that rotation too (5 independent wrenches: the pencil and the
    # three legs), and it lies in the generic motion: a motion the wrist normally has.
    assert a.mobility.locked_dof == 1
    assert s.generic_motion.contains(s.uncontrolled[0].vector)


def test_wrist_direct_index_goes_to_zero_at_the_cs_point(wrist):
    # Turning the platform about the vertical through O by δ (the spherical mode) turns each
    # platform U out of its leg plane, so the legs no longer meet the vertical: away from the
    # DKS (and the CS). The index grows linearly from 0, with no jump at the CS point (where it
    # was 0.43 when the decision used the constraint order here). (Turning about a horizontal
    # axis instead keeps every first base-U angle 0, the forces horizontal: still CS and DKS.)
    mech, a = wrist
    assert a.singularity.indices["direct"] < 1e-9  # at the CS point itself
    ratios = []
    for delta in (1e-2, 1e-3, 1e-4):
        st = mech.assemble(pose=[0, 0, WRIST["h0"], 0, 0, delta])
        s = us.analyse(mech, st, finite=False).singularity
        assert s.constraint is False and s.direct is False
        ratios.append(s.indices["direct"] / delta)
    assert max(ratios) / min(ratios) < 1.05


def test_wrist_lie_closure_at_the_singular_configuration_is_not_called_parasitic(wrist, tmp_path,
                                                                                 capsys):
    # Rotations about O and the translation along z: [rotation about x, translation z] is the
    # translation along x × z = −y, not in the system; the failure comes from the gained motion.
    mech, a = wrist
    assert a.mobility.lie_closed is False
    assert a.lie_reason == "singular"
    assert a.to_dict()["mobility"]["lie_reason"] == "singular"
    from urdfscrew.cli.main import main

    path = tmp_path / "wrist.urdf"
    path.write_text(wrist_urdf())
    assert main(["analyse", str(path), "--no-finite"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "Lie closed: no, at a singular configuration" in out
    assert "parasitic motion)" not in out


def test_generic_3rps_lie_failure_is_parasitic(rps):
    a = us.analyse(rps, finite=False)
    assert a.singularity.constraint is False and a.mobility.lie_closed is False
    assert a.lie_reason == "parasitic"
    assert us.analyse(us.load("3upu"), finite=False).lie_reason is None  # Schoenflies: closed


def test_example10_gained_motion_is_a_rotation_about_a_line_through_p0(rps, upside_down):
    # Hand derivation. Constraint lines f_i = (t_i ; A_i × t_i), all through P0 = (p, h) in the
    # plane z = h, with A_i − P0 = −(p · t_i) t_i. Here: H = {lines through P0} ⊕ {translation z}
    # (reciprocal to the pencil). The generic 3-system always holds the translation along z
    # (every constraint force is horizontal), so no translation is gained: the gained freedom
    # is a rotation about a line through P0. Which one: with Σ f_i = 0 here (Σ t_i = 0), the
    # nearby constraint systems tend to the pencil plus the couple μ = Σ Ȧ_i × t_i, so the
    # generic motion tends to M* = {x in H : s · μ = 0}. Along a generic motion, a rotation
    # about the horizontal line through P0 with direction a (plus Rz, Tz parts, which give
    # nothing): Ȧ_i = a × (A_i − P0) = (p · t_i)(a · u_i) z, hence μ = Σ (p · t_i)(a · u_i) u_i
    # (with z × t_i = −u_i). The motion must lie in M*: a · μ = Σ (p · t_i)(a · u_i)² = 0; with
    # p = 2 rp (cos φ, sin φ), a = (cos α, sin α): Σ sin(φ − θ_i)(1 + cos 2(α − θ_i)) / 2 =
    # (3/2) sin(φ + 2α) ⇒ α = −φ/2 or π/2 − φ/2. Two motion modes meet here, tilting about
    # a_1 = (cos φ/2, −sin φ/2, 0) or a_2 = z × a_1; on mode j, M*_j = span{rotations about the
    # lines through P0 along a_j and z, translation z}, and μ_j ⊥ a_j, z is along the other a.
    # The simplest representative of the gained class (direction ⊥ the generic directions, zero
    # pitch, through the common point P0): the rotation about the line through P0 along the
    # other mode's tilt axis.
    state, R, c, p0 = upside_down
    phi = 0.3
    a1 = np.array([np.cos(phi / 2), -np.sin(phi / 2), 0.0])
    a2 = np.cross(Z, a1)
    s = us.analyse(rps, state, finite=False).singularity
    assert s.constraint is True and len(s.gained) == 1
    g = s.motions[0]
    assert g.kind == "line"
    assert is_line_through(g.vector, p0, length=rps.length, tol=1e-6)
    d = g.direction
    along = [np.linalg.norm(np.cross(d, ax)) < 1e-6 for ax in (a1, a2)]
    assert sum(along) == 1
    mode_axis = a2 if along[0] else a1
    gm = s.generic_motion
    for x in (couple(Z), line(Z, p0), line(mode_axis, p0)):
        assert gm.residual(x) < 1e-6
    assert gm.residual(g.vector) > 0.5


@pytest.mark.parametrize("name", ["3rps", "agileeye", "fivebar"])
def test_nearby_configurations_are_what_assemble_gives(name, monkeypatch):
    # A nearby sample that Gauss-Newton left closed (to 1e-13 L) is taken as it is, without
    # assemble's second evaluation of the same equations: it must be exactly what assemble
    # returns for it (q to the bit, residuals, no iteration).
    from urdfscrew.analysis import singularities as sg

    mech = us.load(name)
    st = mech.assemble()
    taken = sg.nearby_configurations(mech, st, 1e-6)
    monkeypatch.setattr(sg, "_closed_as_is", lambda m, q, eq: None)  # assemble every one
    assembled = sg.nearby_configurations(mech, st, 1e-6)
    assert len(taken) == len(assembled) == 4
    for a, b in zip(taken, assembled, strict=True):
        assert np.array_equal(a.q, b.q)
        assert (a.residual, a.residuals, a.iterations) == (b.residual, b.residuals, b.iterations)
        assert a.residual <= 1e-10 * mech.length
