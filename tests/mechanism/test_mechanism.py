"""Tests of urdfscrew.mechanism.mechanism: joint twists, loop-joint screws, coordinates, motion
systems.

Expected screws are Plücker lines (s ; r x s) and couples (0 ; s) derived by hand from the URDF
geometry written in each test (derivations in comments), or from the model READMEs.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdf_builders import (
    cvec,
    joint,
    link,
    loop_joint,
    lvec,
    parallel,
    robot,
    rot_axis,
    rot_z,
    rpy_matrix,
    same_span,
)
from urdfscrew.formats.models import example_robot_data_robots

needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")
HALF_PI = np.pi / 2

# base -J1 (rev z @ (0.1,0,0.2))- l1 -J2 (rev y @ (0.3,0,0))- l2 -J3 (pri x @ (0,0,0.4))- l3
#      -J4 (continuous z, origin rpy (pi/2, 0, 0))- l4
CHAIN = robot(
    link("base"), link("l1"), link("l2"), link("l3"), link("l4"),
    joint("J1", "revolute", "base", "l1", xyz="0.1 0 0.2", axis="0 0 1"),
    joint("J2", "revolute", "l1", "l2", xyz="0.3 0 0", axis="0 1 0"),
    joint("J3", "prismatic", "l2", "l3", xyz="0 0 0.4", axis="1 0 0"),
    joint("J4", "continuous", "l3", "l4", rpy=f"{HALF_PI!r} 0 0", axis="0 0 1"),
    '<mechanism base="base" platform="l4"/>',
)


def chain() -> us.Mechanism:
    return us.Mechanism.from_urdf_string(CHAIN)


def q_of(mech, **values) -> np.ndarray:
    q = mech.reference_q()
    for name, v in values.items():
        mech.set_joint_value(q, name, v)
    return q


def rows(screws) -> np.ndarray:
    return np.array([js.screw.vector for js in screws]).reshape(-1, 6)


# -- tree-joint twists --------------------------------------------------------------------------
def test_chain_twists_are_the_hand_computed_lines():
    """At J1 = J2 = pi/2, J3 = 0.25, J4 = 0.7.

    J1: axis z through (0.1, 0, 0.2).                             S1 = line(z, (0.1, 0, 0.2))
    l1 is turned Rz(90): J2 sits at (0.1,0,0.2) + Rz90 (0.3,0,0) = (0.1, 0.3, 0.2), its axis
    is Rz90 y = -x.                                                S2 = line(-x, (0.1,0.3,0.2))
    l2 is Rz90 Ry90: J3's origin is (0.1,0.3,0.2) + Rz90 Ry90 (0,0,0.4) = (0.1, 0.7, 0.2) and
    its axis Rz90 Ry90 x = Rz90 (-z) = -z.                         S3 = couple(-z)
    l3 slides 0.25 along -z: J4 at (0.1, 0.7, -0.05), axis Rz90 Ry90 Rx90 z = Rz90 Ry90 (-y)
    = Rz90 (-y) = x.                                               S4 = line(x, (0.1,0.7,-0.05))
    """
    mech = chain()
    q = q_of(mech, J1=HALF_PI, J2=HALF_PI, J3=0.25, J4=0.7)
    assert mech.model.nq == 5 and mech.model.nv == 4  # J4 is continuous: (cos, sin)
    expected = [lvec([0, 0, 1], [0.1, 0, 0.2]), lvec([-1, 0, 0], [0.1, 0.3, 0.2]),
                cvec([0, 0, -1]), lvec([1, 0, 0], [0.1, 0.7, -0.05])]
    np.testing.assert_allclose(rows(mech.joint_screws(q)), expected, atol=1e-12)


def test_chain_twists_match_an_independent_forward_kinematics():
    """At random q, the same lines from my own composition of URDF origins and joint motions."""
    mech = chain()
    rng = np.random.default_rng(3)
    # (origin xyz, origin rpy, axis, kind) of J1..J4, as in CHAIN.
    origins = [((0.1, 0, 0.2), (0, 0, 0), (0, 0, 1), "R"),
               ((0.3, 0, 0), (0, 0, 0), (0, 1, 0), "R"),
               ((0, 0, 0.4), (0, 0, 0), (1, 0, 0), "P"),
               ((0, 0, 0), (HALF_PI, 0, 0), (0, 0, 1), "R")]
    for _ in range(3):
        vals = rng.uniform(-2, 2, 4)
        q = q_of(mech, **{f"J{k + 1}": v for k, v in enumerate(vals)})
        rot, pos, expected = np.eye(3), np.zeros(3), []
        for (xyz, rpy, axis, kind), v in zip(origins, vals, strict=True):
            pos = pos + rot @ np.array(xyz)
            rot = rot @ rpy_matrix(*rpy)
            a = rot @ np.array(axis, dtype=float)
            expected.append(lvec(a, pos) if kind == "R" else cvec(a))
            if kind == "R":
                rot = rot @ rot_axis(axis, v)
            else:
                pos = pos + v * a
        np.testing.assert_allclose(rows(mech.joint_screws(q)), expected, atol=1e-12)


def test_unnormalised_urdf_axes_give_unit_screws():
    text = robot(link("base"), link("a"), link("b"),
                 joint("R", "revolute", "base", "a", xyz="0 1 0", axis="0 0 2"),
                 joint("P", "prismatic", "a", "b", axis="3 4 0"))
    mech = us.Mechanism.from_urdf_string(text)
    got = rows(mech.joint_screws(mech.reference_q()))
    np.testing.assert_allclose(got, [lvec([0, 0, 1], [0, 1, 0]), cvec([0.6, 0.8, 0])],
                               atol=1e-12)


def test_joint_screw_labels_and_flags():
    mech = chain()
    screws = mech.joint_screws(mech.reference_q())
    assert [s.label for s in screws] == ["J1", "J2", "J3", "J4"]
    assert [s.joint for s in screws] == ["J1", "J2", "J3", "J4"]
    assert not any(s.loop for s in screws)
    assert all(s.mimics is None for s in screws)


def test_mimic_joint_screw_names_its_leader():
    mimic = '<mimic joint="A" multiplier="-0.5" offset="0.1"/>'
    text = robot(link("base"), link("a"), link("b"),
                 joint("A", "revolute", "base", "a", axis="0 0 1"),
                 joint("B", "revolute", "a", "b", xyz="1 0 0", axis="0 0 1", extra=mimic))
    mech = us.Mechanism.from_urdf_string(text)
    assert mech.free_joints == ["A"]
    q = q_of(mech, A=0.4)
    mech.apply_mimic(q)
    assert mech.joint_value(q, "B") == pytest.approx(-0.5 * 0.4 + 0.1)
    a, b = mech.joint_screws(q)
    assert a.mimics is None and b.mimics == ("A", -0.5)
    # B's rate is A's, scaled: the edge shares A's rate index with multiplier -0.5.
    ea, eb = mech.graph.edges
    assert eb.rates == ((ea.rates[0][0], -0.5),)
    assert mech.graph.n_rates == mech.model.nv


def test_continuous_mimic_joint_follows_its_leader():
    # Both continuous (nq = 2 each): B = 2 A + 0.1 must hold on the angles.
    mimic = '<mimic joint="A" multiplier="2" offset="0.1"/>'
    text = robot(link("base"), link("a"), link("b"),
                 joint("A", "continuous", "base", "a", axis="0 0 1"),
                 joint("B", "continuous", "a", "b", xyz="1 0 0", axis="0 0 1", extra=mimic))
    mech = us.Mechanism.from_urdf_string(text)
    assert mech.joint_value(mech.reference_q(), "B") == pytest.approx(0.1)
    q = q_of(mech, A=0.3)
    mech.apply_mimic(q)
    assert mech.joint_value(q, "B") == pytest.approx(0.7)


def test_single_joint_model_screw():
    # nv = 1: Pinocchio hands back the 6 x 1 Jacobian as a vector; still one line.
    text = robot(link("base"), link("a"),
                 joint("J", "revolute", "base", "a", xyz="0 2 0", axis="1 0 0"))
    mech = us.Mechanism.from_urdf_string(text)
    (js,) = mech.joint_screws(mech.reference_q())
    np.testing.assert_allclose(js.screw.vector, lvec([1, 0, 0], [0, 2, 0]), atol=1e-14)


# -- loop-joint screws --------------------------------------------------------------------------
XYZ, RPY = (0.3, 0.1, 0.2), (0.2, 0.3, 0.4)


def closed_loop(t: str, axis="0 0 1", axis2="1 0 0") -> us.Mechanism:
    """base -J1 (rev z at the origin)- a, loop joint L (type t) between a and base, both frames
    at XYZ/RPY: they coincide at q = 0 (J1 at the origin, a's frame is the base frame)."""
    xyz, rpy = " ".join(map(str, XYZ)), " ".join(map(str, RPY))
    text = robot(link("base"), link("a"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 loop_joint("L", t, "a", "base", xyz1=xyz, rpy1=rpy, xyz2=xyz, rpy2=rpy,
                            axis=axis, axis2=axis2),
                 '<mechanism base="base"/>')
    return us.Mechanism.from_urdf_string(text)


def loop_screws(mech):
    q = mech.reference_q()
    out = [s for s in mech.joint_screws(q) if s.loop]
    assert all(s.joint == "L" for s in out)
    return [s.label for s in out], rows(out)


R_F = rpy_matrix(*RPY)  # the loop frames' orientation in the world at q = 0


def test_spherical_loop_joint_is_three_lines_through_the_centre():
    labels, got = loop_screws(closed_loop("spherical"))
    assert labels == ["L[x]", "L[y]", "L[z]"]
    np.testing.assert_allclose(got, [lvec(e, XYZ) for e in np.eye(3)], atol=1e-12)


def test_universal_loop_joint_is_two_lines_through_the_centre():
    labels, got = loop_screws(closed_loop("universal", axis="0 0 1", axis2="1 0 0"))
    assert labels == ["L[1]", "L[2]"]
    np.testing.assert_allclose(got, [lvec(R_F[:, 2], XYZ), lvec(R_F[:, 0], XYZ)], atol=1e-12)


@pytest.mark.parametrize("t", ["revolute", "continuous"])
def test_revolute_loop_joint_is_one_line(t):
    labels, got = loop_screws(closed_loop(t, axis="0 1 0"))
    assert labels == ["L"]
    np.testing.assert_allclose(got, [lvec(R_F[:, 1], XYZ)], atol=1e-12)


def test_prismatic_loop_joint_is_one_couple():
    labels, got = loop_screws(closed_loop("prismatic", axis="1 0 0"))
    assert labels == ["L"]
    np.testing.assert_allclose(got, [cvec(R_F[:, 0])], atol=1e-12)


def test_cylindrical_loop_joint_is_a_line_and_a_couple():
    labels, got = loop_screws(closed_loop("cylindrical", axis="0 0 1"))
    assert labels == ["L[R]", "L[P]"]
    np.testing.assert_allclose(got, [lvec(R_F[:, 2], XYZ), cvec(R_F[:, 2])], atol=1e-12)


def test_planar_loop_joint_is_two_couples_and_the_normal_line():
    labels, got = loop_screws(closed_loop("planar", axis="0 0 1"))
    assert labels == ["L[Tb]", "L[Tc]", "L[R]"]
    assert same_span(got[:2], [cvec(R_F[:, 0]), cvec(R_F[:, 1])])
    np.testing.assert_allclose(got[2], lvec(R_F[:, 2], XYZ), atol=1e-12)


def test_fixed_loop_joint_has_no_screws():
    mech = closed_loop("fixed")
    assert loop_screws(mech)[0] == []
    assert mech.graph.edges[-1].dofs == ()


def test_loop_frame_on_a_link_merged_through_a_fixed_joint():
    # base -J1 (rev z)- a -F (fixed, (0.5,0,0), yaw pi/2)- tip ; frame 1 at (0.1,0,0) in tip.
    # World at J1 = th: Rz(th) [(0.5,0,0) + Rz(pi/2) (0.1,0,0)] = Rz(th) (0.5, 0.1, 0).
    text = robot(link("base"), link("a"), link("tip"),
                 joint("J1", "revolute", "base", "a", axis="0 0 1"),
                 joint("F", "fixed", "a", "tip", xyz="0.5 0 0", rpy=f"0 0 {HALF_PI!r}"),
                 loop_joint("L", "spherical", "tip", "base", xyz1="0.1 0 0",
                            xyz2="0.5 0.1 0"),
                 '<mechanism base="base"/>')
    mech = us.Mechanism.from_urdf_string(text)
    th = 0.6
    mech.update(q_of(mech, J1=th))
    m1, m2 = mech.loop_frames(0)
    np.testing.assert_allclose(m1.translation, rot_z(th) @ [0.5, 0.1, 0], atol=1e-14)
    np.testing.assert_allclose(m1.rotation, rot_z(th + HALF_PI), atol=1e-14)
    np.testing.assert_allclose(m2.translation, [0.5, 0.1, 0], atol=1e-14)


def test_bundled_loop_joint_screws_3rps_3upu_3rrr():
    # 3rps README: S2 at A2 = rp u2 + h z, rp = 0.15, h = 0.35, u2 at 120 degrees.
    u2 = np.array([np.cos(2 * np.pi / 3), np.sin(2 * np.pi / 3), 0.0])
    t2 = np.array([-u2[1], u2[0], 0.0])
    a2 = 0.15 * u2 + [0, 0, 0.35]
    mech = us.load("3rps")
    s2 = [s for s in mech.joint_screws(mech.reference_q()) if s.joint == "S2"]
    assert [s.label for s in s2] == ["S2[x]", "S2[y]", "S2[z]"]
    assert same_span(rows(s2), [lvec(e, a2) for e in np.eye(3)])
    # 3upu README: Up2 at A2 (rp = 0.15, h = 0.3), axes t2 then z.
    mech = us.load("3upu")
    up2 = [s for s in mech.joint_screws(mech.reference_q()) if s.joint == "Up2"]
    assert [s.label for s in up2] == ["Up2[1]", "Up2[2]"]
    a2 = 0.15 * u2 + [0, 0, 0.3]
    assert parallel(up2[0].screw.vector, lvec(t2, a2))
    assert parallel(up2[1].screw.vector, lvec([0, 0, 1], a2))
    # 3rrr README: R2_platform: axis z through A2 = (x, y) + rp u(th2 + phi).
    mech = us.load("3rrr")
    (r2,) = [s for s in mech.joint_screws(mech.reference_q()) if s.joint == "R2_platform"]
    ang = 2 * np.pi / 3 + 0.2
    assert parallel(r2.screw.vector,
                    lvec([0, 0, 1], [0.02 + 0.12 * np.cos(ang), 0.01 + 0.12 * np.sin(ang), 0]))


# -- coordinates and validation -----------------------------------------------------------------
def test_check_q_wrong_length():
    mech = chain()
    with pytest.raises(us.UsageError, match=r"q has 3 values; this model needs 5 \(joints: J1,"):
        mech.check_q(np.zeros(3))


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_check_q_non_finite(bad):
    mech = chain()
    q = mech.reference_q()
    q[0] = bad
    with pytest.raises(us.UsageError, match="q must be finite"):
        mech.check_q(q)


def test_analysis_entry_points_validate_q():
    mech = chain()
    bad = mech.reference_q()
    bad[1] = np.nan
    for call in (mech.joint_screws, mech.scale, mech.edge_screws,
                 lambda q: mech.body_motion(q, 1), lambda q: mech.limb_motion(q, 0)):
        with pytest.raises(us.UsageError, match="q has 2 values"):
            call(np.zeros(2))
        with pytest.raises(us.UsageError, match="q must be finite"):
            call(bad)


def test_continuous_joint_value_round_trip():
    mech = chain()
    q = mech.reference_q()
    mech.set_joint_value(q, "J4", 2.5)
    jm = mech.model.joints[mech.model.getJointId("J4")]
    np.testing.assert_allclose(q[jm.idx_q: jm.idx_q + 2], [np.cos(2.5), np.sin(2.5)])
    assert mech.joint_value(q, "J4") == pytest.approx(2.5)
    mech.set_joint_value(q, "J3", -0.3)
    assert mech.joint_value(q, "J3") == -0.3


def test_unknown_joint_name():
    mech = chain()
    with pytest.raises(us.UsageError, match="unknown joint 'J9'; joints are: J1, J2, J3, J4"):
        mech.joint_value(mech.reference_q(), "J9")


def test_characteristic_length_by_hand():
    # Two parallel z-axes through (0,0,0) and (1,0,0): the point nearest both is (0.5, 0, z)
    # (z free: taken from the mean of the centres of mass, all at z = 0), 0.5 from each axis.
    text = robot(link("base"), link("a"), link("b"),
                 joint("A", "revolute", "base", "a", axis="0 0 1"),
                 joint("B", "revolute", "a", "b", xyz="1 0 0", axis="0 0 1"))
    assert us.Mechanism.from_urdf_string(text).length == pytest.approx(0.5)
    # Plus a spherical loop joint with both frames at P = (1,0,0): three more lines, along x,
    # y, z through P. Σ (I − u uᵀ) = 3 diag(1,1,0) + diag(0,1,1) + diag(1,0,1) = diag(4,4,2),
    # Σ (I − u uᵀ) f = (3,0,0) (the B, S_y and S_z lines through P), so c = (0.75, 0, 0), at
    # distances 0.75, 0.25, 0 (the x-line through P contains c), 0.25, 0.25 from the five axes:
    # L = sqrt((0.75² + 3 · 0.25²) / 5) = sqrt(0.15).
    text2 = text.replace("</robot>", loop_joint("S", "spherical", "b", "base", xyz2="1 0 0")
                         + "</robot>")
    mech = us.Mechanism.from_urdf_string(text2)
    assert mech.length == pytest.approx(np.sqrt(0.15))
    np.testing.assert_allclose(mech.scale(mech.reference_q()).centre, [0.75, 0, 0], atol=1e-14)
    # The reference can be moved: at A = pi (about z) B and the S lines (through loop frame 1,
    # on b) go through (-1,0,0): the mirror image, c = (-0.75, 0, 0) and the same L.
    q = q_of(mech, A=np.pi)
    mech.set_reference(q)
    assert mech.length == pytest.approx(np.sqrt(0.15))
    np.testing.assert_allclose(mech.scale(q).centre, [-0.75, 0, 0], atol=1e-14)


def test_characteristic_length_without_spread_between_the_axes():
    # One axis (the x-axis, the joint at (2,0,0) on it): its points are all nearest to it, so c
    # is on it, at the x of the anchor: the mean of the centres of mass 0 (base) and (2,0,0)
    # (link a, at its origin): c = (1,0,0). The axes give no length; the centres of mass do:
    # L = their RMS distance from c = 1.
    one = robot(link("base"), link("a"), joint("A", "revolute", "base", "a", xyz="2 0 0"))
    mech = us.Mechanism.from_urdf_string(one)
    assert mech.length == pytest.approx(1.0)
    np.testing.assert_allclose(mech.scale(mech.reference_q()).centre, [1, 0, 0], atol=1e-14)
    # Without masses the anchor is the base origin, c = 0, and only the joint frame's origin
    # is left: L = its distance 2 from c.
    massless = one.replace(link("base"), '<link name="base"/>').replace(link("a"),
                                                                        '<link name="a"/>')
    assert us.Mechanism.from_urdf_string(massless).length == pytest.approx(2.0)
    # Nothing anywhere but the origin: L = 1 model unit.
    at_origin = robot(link("base"), link("a"), joint("A", "revolute", "base", "a"))
    assert us.Mechanism.from_urdf_string(at_origin).length == 1.0


def test_prismatic_only_chain_takes_centre_and_length_from_its_centres_of_mass():
    # Couples carry no location: c is the anchor, the mean of the centres of mass 0 (base),
    # (1,0,0) and (1,2,0) (links at their frames): (2/3, 2/3, 0); L is their RMS distance
    # from it: sqrt((8/9 + 5/9 + 17/9) / 3) = sqrt(10/9).
    text = robot(link("base"), link("a"), link("b"),
                 joint("X", "prismatic", "base", "a", xyz="1 0 0", axis="1 0 0"),
                 joint("Y", "prismatic", "a", "b", xyz="0 2 0", axis="0 1 0"))
    mech = us.Mechanism.from_urdf_string(text)
    np.testing.assert_allclose(mech.scale(mech.reference_q()).centre, [2 / 3, 2 / 3, 0],
                               atol=1e-14)
    assert mech.length == pytest.approx(np.sqrt(10 / 9))
    assert mech.joint_centres(mech.reference_q()) == [None, None]


def test_characteristic_length_of_a_spherical_mechanism_comes_from_its_centres_of_mass():
    # Agile Eye (models/agileeye/README.md): all nine axes through O, so c = O and the axes give
    # no length. Its bodies' centres of mass (each link's inertial at its frame, the frames at
    # distance r from O on their axes): the base at O, proximal_i at r u_i, distal_i at r w_i,
    # and tip1 (at r v_1) merged with the platform (at O) by a fixed joint, equal masses: at
    # r v_1 / 2. L = r sqrt((6 + 1/4) / 8).
    mech = us.load("agileeye")
    np.testing.assert_allclose(mech.scale(mech.assemble()).centre, [0, 0, 0], atol=1e-14)
    assert mech.length == pytest.approx(0.1 * np.sqrt(6.25 / 8), rel=1e-12)


def test_scale_centre_is_the_point_nearest_the_joint_axes():
    # Two z-axes, B's moved to (0,1,0) by A = pi/2: c = (0, 0.5, 0) (z from the centres of mass)
    text = robot(link("base"), link("a"), link("b"),
                 joint("A", "revolute", "base", "a", axis="0 0 1"),
                 joint("B", "revolute", "a", "b", xyz="1 0 0", axis="0 0 1"))
    mech = us.Mechanism.from_urdf_string(text)
    sc = mech.scale(q_of(mech, A=HALF_PI))
    np.testing.assert_allclose(sc.centre, [0, 0.5, 0], atol=1e-14)
    assert sc.length == pytest.approx(0.5)


def test_joint_centres_come_from_the_axes():
    # A U joint written as two revolutes meeting at U = (0,0,1) (frames drawn elsewhere on
    # their axes), then a prismatic joint, then a revolute R whose axis (y, through
    # (0.5,0,3)) meets neither: its centre is its point (0.5, t, 3) nearest the limb's other
    # centre U: t = 0. The prismatic joint has none.
    text = robot(link("base"), link("a"), link("b"), link("c"), link("d"),
                 joint("U1", "revolute", "base", "a", xyz="0 0 0.4", axis="0 0 1"),
                 joint("U2", "revolute", "a", "b", xyz="0.7 0 0.6", axis="1 0 0"),
                 joint("P", "prismatic", "b", "c", xyz="-0.7 0 0.5", axis="0 0 1"),
                 joint("R", "revolute", "c", "d", xyz="0.5 0.9 1.5", axis="0 1 0"))
    mech = us.Mechanism.from_urdf_string(text)
    centres = mech.joint_centres(mech.reference_q())
    names = [e.name for e in mech.graph.edges]
    np.testing.assert_allclose(centres[names.index("U1")], [0, 0, 1], atol=1e-14)
    np.testing.assert_allclose(centres[names.index("U2")], [0, 0, 1], atol=1e-14)
    assert centres[names.index("P")] is None
    np.testing.assert_allclose(centres[names.index("R")], [0.5, 0, 3], atol=1e-14)
    # drawn: the prismatic joint midway between the centres of its neighbours U2 and R
    np.testing.assert_allclose(mech.edge_points(mech.reference_q())[names.index("P")],
                               [0.25, 0, 2], atol=1e-14)
    # U1 also meets an axis that is not next to it (R', along x through (0,0,3)): only its
    # neighbour's axis counts (meeting non-neighbours is an accident of the configuration).
    text2 = text.replace('axis="0 1 0"', 'axis="1 0 0"').replace("0.5 0.9 1.5", "0 0 1.5")
    mech2 = us.Mechanism.from_urdf_string(text2)
    centres2 = mech2.joint_centres(mech2.reference_q())
    np.testing.assert_allclose(centres2[names.index("U1")], [0, 0, 1], atol=1e-14)
    np.testing.assert_allclose(centres2[names.index("R")], [0, 0, 3], atol=1e-14)


# -- construction errors ------------------------------------------------------------------------
def test_from_pinocchio_and_its_link_checks():
    model = pin.buildModelFromXML(CHAIN)
    mech = us.Mechanism.from_pinocchio(model, [], "base", "l4")
    assert mech.joint_names == ["J1", "J2", "J3", "J4"]
    assert len(mech.limbs) == 1
    with pytest.raises(us.ModelError, match="unknown link 'ground'"):
        us.Mechanism.from_pinocchio(model, [], "ground", "l4")
    with pytest.raises(us.ModelError, match="unknown link 'top'"):
        us.Mechanism.from_pinocchio(model, [], "base", "top")
    with pytest.raises(us.ModelError, match="actuator 'J7' is not a joint of the model"):
        us.Mechanism.from_pinocchio(model, [], "base", "l4", actuators=["J7"])


def test_platform_rigidly_fixed_to_the_base():
    text = robot(link("base"), link("a"), link("top"), joint("A", "revolute", "base", "a"),
                 joint("F", "fixed", "base", "top"), '<mechanism base="base" platform="top"/>')
    with pytest.raises(us.ModelError, match="the platform 'top' is rigidly fixed to the base"):
        us.Mechanism.from_urdf_string(text)


def test_limb_lookup_errors():
    mech = chain()
    with pytest.raises(us.UsageError, match="unknown limb 'limb 9'; limbs are: limb 1"):
        mech.limb_motion(mech.reference_q(), "limb 9")
    linkage = us.load("fourbar")
    with pytest.raises(us.UsageError, match="no platform"):
        linkage.limb_motion(linkage.reference_q(), 0)


# -- motion systems -----------------------------------------------------------------------------
def test_parallelogram_coupler_translates_perpendicular_to_the_crank():
    """Crank A->B at angle th, coupler B->C parallel to the ground, rocker C->D parallel to the
    crank (models/parallelogram/README.md). The coupler keeps its orientation; its points move
    as B does, i.e. along z x (cos th, sin th, 0) = (-sin th, cos th, 0): one couple."""
    th = 0.9
    mech = us.load("parallelogram", args={"theta": th})
    state = mech.assemble()
    body = mech.graph.body_of("coupler")
    ms = mech.body_motion(state, body)
    assert ms.order == 1 and ms.translations == 1 and ms.rotations == 0
    assert ms.contains(cvec([-np.sin(th), np.cos(th), 0]))
    assert not ms.contains(cvec([np.cos(th), np.sin(th), 0]))
    # The crank and the rocker turn about their ground pivots A = 0 and D = (ground, 0).
    crank = mech.body_motion(state, mech.graph.body_of("crank"))
    assert crank.order == 1 and crank.contains(lvec([0, 0, 1], [0, 0, 0]))
    rocker = mech.body_motion(state, mech.graph.body_of("rocker"))
    assert rocker.order == 1 and rocker.contains(lvec([0, 0, 1], [0.4, 0, 0]))
    # With the crank locked nothing moves.
    assert mech.body_motion(state, body, locked=["RA"]).order == 0


def _circle_intersection_above(p, r1, d, r2):
    """The intersection of circles (p, r1) and (d, r2) with the larger y."""
    p, d = np.asarray(p, dtype=float), np.asarray(d, dtype=float)
    dist = np.linalg.norm(d - p)
    along = (r1**2 - r2**2 + dist**2) / (2 * dist)
    h = np.sqrt(r1**2 - along**2)
    e = (d - p) / dist
    n = np.array([-e[1], e[0]])
    cands = [p + along * e + h * n, p + along * e - h * n]
    return max(cands, key=lambda c: c[1])


def test_fourbar_coupler_turns_about_the_instantaneous_centre():
    """Kennedy: the coupler's instantaneous centre is where lines AB and DC meet."""
    g, a, b, c, th = 0.4, 0.15, 0.35, 0.3, 1.0  # models/fourbar/README.md defaults
    pa, pd = np.zeros(2), np.array([g, 0.0])
    pb = a * np.array([np.cos(th), np.sin(th)])
    pc = _circle_intersection_above(pb, b, pd, c)
    mech = us.load("fourbar")
    state = mech.assemble()
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, state.q)
    np.testing.assert_allclose(data.oMf[mech.model.getFrameId("rocker")].translation[:2], pc,
                               atol=1e-12)  # the model is drawn at mode +1, C above AD
    # Solve pa + s (pb - pa) = pd + t (pc - pd).
    s, _ = np.linalg.solve(np.column_stack([pb - pa, pd - pc]), pd - pa)
    ic = pa + s * (pb - pa)
    ms = mech.body_motion(state, mech.graph.body_of("coupler"))
    assert ms.order == 1
    assert ms.contains(lvec([0, 0, 1], [ic[0], ic[1], 0]))


@needs_erd
def test_serial_limb_motion_is_the_span_of_its_joint_screws():
    mech = us.load("ur5")
    rng = np.random.default_rng(11)
    q = rng.uniform(-2.0, 2.0, mech.model.nq)
    screws = rows(mech.joint_screws(q))
    assert np.linalg.matrix_rank(screws) == 6  # generic
    lm = mech.limb_motion(q, 0)
    assert lm.order == 6
    assert lm == us.ScrewSystem(screws)
    # Locking the first joint leaves the span of the other five.
    lm5 = mech.limb_motion(q, "limb 1", locked=["shoulder_pan_joint"])
    assert lm5.order == 5
    assert lm5 == us.ScrewSystem(screws[1:])


def test_inline_chain_limb_motion_is_the_span_of_the_hand_screws():
    mech = chain()
    q = q_of(mech, J1=HALF_PI, J2=HALF_PI, J3=0.25, J4=0.7)
    expected = [lvec([0, 0, 1], [0.1, 0, 0.2]), lvec([-1, 0, 0], [0.1, 0.3, 0.2]),
                cvec([0, 0, -1]), lvec([1, 0, 0], [0.1, 0.7, -0.05])]
    lm = mech.limb_motion(q, 0)
    assert lm.order == 4
    assert same_span(lm.basis, expected)


def _rdelta_geometry(i):
    """README: limb i at th = 2 pi (i-1)/3; B = rb u; W = rp u + zp z with |W - E| = lf,
    E = B + la (cos alpha u - sin alpha z) (the upper arm points alpha below horizontal)."""
    rb, rp, la, lf, alpha = 0.2, 0.06, 0.2, 0.45, 0.5
    th = 2 * np.pi * (i - 1) / 3
    u = np.array([np.cos(th), np.sin(th), 0.0])
    t = np.array([-np.sin(th), np.cos(th), 0.0])
    zp = -la * np.sin(alpha) - np.sqrt(lf**2 - (rb + la * np.cos(alpha) - rp) ** 2)
    return u, t, rb * u, rp * u + [0, 0, zp], zp


def test_rdelta_platform_height_by_hand():
    zp = _rdelta_geometry(1)[4]
    assert zp == pytest.approx(-0.4167, abs=1e-4)  # README value
    mech = us.load("rdelta")
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, mech.reference_q())
    np.testing.assert_allclose(data.oMf[mech.model.getFrameId("platform")].translation,
                               [0, 0, zp], atol=1e-12)


@pytest.mark.parametrize("i", [1, 2, 3])
def test_rdelta_limb_with_closed_parallelogram_is_3t1r(i):
    """Limb i: R1, R2, R3 are lines parallel to t (at B, E, W, not collinear in the plane of u
    and z), so they span the t-lines of that plane: one rotation (t) and the two couples
    perpendicular to t. The closed parallelogram (axes n = t x d / lf, rods d in the plane of
    u and z at q = 0) lets the wrist bar translate along n x d, which is parallel to t. Sum:
    the 4-system of one rotation about t and three translations (3T1R)."""
    u, t, pb, pw, _ = _rdelta_geometry(i)
    mech = us.load("rdelta")
    state = mech.assemble()
    lm = mech.limb_motion(state, i - 1)
    assert lm.order == 4
    assert (lm.rotations, lm.translations) == (1, 3)
    for s in (lvec(t, pb), lvec(t, pw), cvec(t), cvec(u), cvec([0, 0, 1])):
        assert lm.contains(s)
    assert not lm.contains(lvec(u, pw)) and not lm.contains(lvec([0, 0, 1], pw))
    # Opening the parallelogram (dropping its loop joint R7) gives the seed's 5-system.
    limb = mech.limbs[i - 1]
    r7 = [k for k in limb.edges if mech.graph.edges[k].name == f"limb{i}_R7"]
    assert len(r7) == 1
    opened = mech.body_motion(state, mech.graph.platform, [k for k in limb.edges if k not in r7])
    assert opened.order == 5


def test_rdelta_platform_translates():
    mech = us.load("rdelta")
    ms = mech.body_motion(mech.assemble(), mech.graph.platform)
    assert ms.order == 3 and ms.translations == 3
    assert same_span(ms.basis, [cvec(e) for e in np.eye(3)])


@pytest.mark.parametrize("i", [1, 2, 3])
def test_3rps_limb_constraint_is_a_force_along_the_r_axis_through_s(i):
    """Limb R-P-S: its 5 screws leave one reciprocal screw, the force through the S centre
    A = rp u + h z parallel to the R axis t (README; seed Example 7)."""
    th = 2 * np.pi * (i - 1) / 3
    u = np.array([np.cos(th), np.sin(th), 0.0])
    t = np.array([-np.sin(th), np.cos(th), 0.0])
    mech = us.load("3rps")
    state = mech.assemble()
    lm = mech.limb_motion(state, i - 1)
    assert lm.order == 5
    cons = lm.reciprocal()
    assert cons.order == 1
    assert cons.contains(lvec(t, 0.15 * u + [0, 0, 0.35]))
    plat = mech.body_motion(state, mech.graph.platform)
    assert plat.order == 3 and plat.rotations == 2  # 1T2R


@needs_erd
def test_panda_mimic_finger_screw():
    mech = us.load("panda")
    screws = {s.joint: s for s in mech.joint_screws(mech.reference_q())}
    assert screws["panda_finger_joint2"].mimics == ("panda_finger_joint1", 1.0)
    assert screws["panda_finger_joint1"].mimics is None
