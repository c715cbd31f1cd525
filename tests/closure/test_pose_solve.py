"""Tests of urdfscrew.closure.pose_solve: named poses, poses reached from any drawing.

Expected values are derived here, independently of the solver: the 3-RPS's followed
coordinates from its three plane constraints, the spherical 3-RRR's joint angles from the
closed-form inverse kinematics of each limb, the SCARA's from its planar two-link geometry.
Poses reached are checked with a fresh Pinocchio forward kinematics against rotations built
here (``urdf_builders.rpy_matrix``).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from parallel_geometry import rps_followed
from urdf_builders import joint, link, loop_joint, robot, rpy_matrix

# -- helpers ---------------------------------------------------------------------------------------


def platform_placement(mech, q) -> pin.SE3:
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, q)
    return data.oMf[mech.model.getFrameId(mech.platform)]


def loops_closed(mech, q) -> float:
    """The largest gap between the two frames' origins of any loop joint (fresh FK)."""
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, q)
    gaps = [0.0]
    for k in range(len(mech.loop_joints)):
        f1, f2 = mech.loop_frame_ids(k)
        gaps.append(float(np.linalg.norm(data.oMf[f1].translation - data.oMf[f2].translation)))
    return max(gaps)


# -- 1. named poses: only the free coordinates are given -------------------------------------------


def test_3rps_named_pose_meets_z_roll_pitch_and_x_y_yaw_follow():
    mech = us.load("3rps")
    st = mech.assemble(pose={"z": 0.35, "roll": 0.2, "pitch": -0.1})
    m = platform_placement(mech, st.q)
    x, y, yaw = rps_followed(0.35, 0.2, -0.1)
    np.testing.assert_allclose(m.translation, [x, y, 0.35], atol=1e-10)
    np.testing.assert_allclose(m.rotation, rpy_matrix(0.2, -0.1, yaw), atol=1e-10)
    assert loops_closed(mech, st.q) < 1e-9 * mech.length
    assert st.pose_target == {"z": 0.35, "roll": 0.2, "pitch": -0.1}
    assert st.pose_deviation <= us.ASSEMBLY_TOL * mech.length
    # the parasitic motion is not nothing: the followed values differ from the drawn ones
    assert abs(yaw) > 1e-4


def test_3rps_partial_pose_holds_the_free_coordinates_not_named():
    # Issue 23 §1: {"z": 0.3} names one of the 3-RPS's three free coordinates (z, roll, pitch);
    # roll and pitch are held at the drawn pose's 0 (models/3rps/README.md: drawn parallel to
    # the base), not left to drift. By hand at zero tilt, R = Rz(yaw): A_i = p + rp R u_i with
    # R u_i = cos(yaw) u_i + sin(yaw) t_i, and each S centre stays in the plane of u_i and z
    # (t_i . A_i = 0): t_i . p + rp sin(yaw) = 0 for i = 1, 2, 3. Summing (sum t_i = 0):
    # 3 rp sin(yaw) = 0, so yaw = 0; then t_i . p = 0 for two independent t_i: x = y = 0.
    # So the three legs are equal (|A_i - B_i|² = (rb - rp)² + z² each, by symmetry).
    mech = us.load("3rps")
    st = mech.assemble(pose={"z": 0.3})
    m = platform_placement(mech, st.q)
    np.testing.assert_allclose(m.translation, [0.0, 0.0, 0.3], atol=1e-10)
    np.testing.assert_allclose(m.rotation, np.eye(3), atol=1e-10)
    assert st.pose_target == {"z": 0.3}
    assert set(st.pose_held) == {"roll", "pitch"}
    np.testing.assert_allclose(list(st.pose_held.values()), [0.0, 0.0], atol=1e-12)
    legs = [mech.joint_value(st.q, p) for p in ("P1", "P2", "P3")]
    np.testing.assert_allclose(legs, [legs[0]] * 3, atol=1e-10)
    assert loops_closed(mech, st.q) < 1e-9 * mech.length


def test_3rps_partial_pose_holds_the_guess_values():
    # The held values are the start's: from a guess tilted to roll 0.1, pitch -0.05, z = 0.3
    # keeps that tilt, and x, y, yaw follow it (parallel_geometry.rps_followed, t_i . A_i = 0).
    mech = us.load("3rps")
    tilted = mech.assemble(pose={"z": 0.35, "roll": 0.1, "pitch": -0.05})
    st = mech.assemble(q=tilted.q, pose={"z": 0.3})
    m = platform_placement(mech, st.q)
    x, y, yaw = rps_followed(0.3, 0.1, -0.05)
    np.testing.assert_allclose(m.translation, [x, y, 0.3], atol=1e-10)
    np.testing.assert_allclose(m.rotation, rpy_matrix(0.1, -0.05, yaw), atol=1e-10)
    assert st.pose_held == pytest.approx({"roll": 0.1, "pitch": -0.05}, abs=1e-10)


def test_6ups_one_named_coordinate_holds_the_other_five():
    # A 6-UPS platform moves freely in all six coordinates: naming z alone holds x, y, roll,
    # pitch, yaw at the drawn pose's values, so the pose reached is the drawn one raised by
    # 0.01 (the six-number form of those values), every loop closed.
    mech = us.load("6ups")
    drawn = mech.platform_xyzrpy(mech.assemble())
    st = mech.assemble(pose={"z": float(drawn[2]) + 0.01})
    want = drawn + [0.0, 0.0, 0.01, 0.0, 0.0, 0.0]
    np.testing.assert_allclose(mech.platform_xyzrpy(st), want, atol=1e-10)
    assert set(st.pose_held) == {"x", "y", "roll", "pitch", "yaw"}
    assert st.pose_target == pytest.approx({"z": float(drawn[2]) + 0.01})
    assert loops_closed(mech, st.q) < 1e-9 * mech.length


@pytest.mark.parametrize("pose", [{"x": 0.01, "z": 0.35, "roll": 0.1},
                                  {"yaw": 0.0, "roll": 0.1}])
def test_3rps_a_dependent_coordinate_is_refused_naming_the_free_ones(pose):
    # 1T2R: the platform moves freely in z, roll, pitch; x, y, yaw follow (seed Example 10).
    mech = us.load("3rps")
    with pytest.raises(us.UsageError, match=r"(x|yaw) is not a free coordinate of the platform"
                       r".*moves in freely: z, roll, pitch$") as err:
        mech.assemble(pose=pose)
    assert "\n" not in str(err.value)


def test_3rps_more_coordinates_than_freedoms_are_refused():
    mech = us.load("3rps")
    with pytest.raises(us.UsageError, match=r"4 pose coordinates given \(z, roll, pitch, yaw\)"
                       r" but the platform moves freely in z, roll, pitch;"):
        mech.assemble(pose={"z": 0.35, "roll": 0.1, "pitch": 0.0, "yaw": 0.0})


@pytest.mark.parametrize(("pose", "text"), [
    ({"height": 0.3}, "unknown pose coordinate 'height'; the coordinates are x y z roll pitch"
                      " yaw"),
    ({}, "a named pose needs at least one coordinate"),
    ({"z": float("nan")}, "pose must be finite"),
    ({"pitch": 2.0}, r"pitch must lie in \[-pi/2, pi/2\]"),
])
def test_malformed_named_poses(pose, text):
    with pytest.raises(us.UsageError, match=text):
        us.load("3rps").assemble(pose=pose)


def test_all_six_names_are_the_six_number_form():
    mech = us.load("3rpr")
    six = [0.02, 0.01, 0.0, 0.0, 0.0, 0.35]
    a = mech.assemble(pose=six)
    b = mech.assemble(pose=dict(zip(["x", "y", "z", "roll", "pitch", "yaw"], six, strict=True)))
    np.testing.assert_array_equal(a.q, b.q)


# -- 2. a spherical 3-RRR drawn at home ------------------------------------------------------------

# An Agile-Eye-like spherical wrist written as a new user would: every axis through the centre
# O (the origin), base axes u_i symmetric about -z at 1 rad from it, platform axes v_i symmetric
# about +z at 0.5 rad, turned by 0.3 rad; link angles 1.4 rad (u, w) and 1.5 rad (w, v). At home
# the platform frame is the base frame; the elbow axis w_i is the intersection of the two cones
# (angle 1.4 from u_i, 1.5 from v_i) on the side of u_i × v_i.
BETA_U, BETA_V, TWIST, A1, A2 = 1.0, 0.5, 0.3, 1.4, 1.5


def rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def cone_pair(u, v, a1, a2):
    """Both unit w with w · u = cos a1 and w · v = cos a2 (the + one on the side of u × v)."""
    n = np.cross(u, v)
    n /= np.linalg.norm(n)
    c = np.linalg.solve([[1.0, u @ v], [u @ v, 1.0]], [math.cos(a1), math.cos(a2)])
    w0 = c[0] * u + c[1] * v
    h = math.sqrt(1.0 - w0 @ w0)
    return w0 + h * n, w0 - h * n


def wrist_axes():
    th = 2 * np.pi * np.arange(3) / 3
    u = [rz(t) @ np.array([math.sin(BETA_U), 0.0, -math.cos(BETA_U)]) for t in th]
    v = [rz(t + TWIST) @ np.array([math.sin(BETA_V), 0.0, math.cos(BETA_V)]) for t in th]
    w = [cone_pair(u[i], v[i], A1, A2)[0] for i in range(3)]
    return u, w, v


def vec(a):
    return " ".join(f"{x:.17g}" for x in a)


def wrist_urdf(r=0.1):
    u, w, v = wrist_axes()
    parts = [link("base"), link("platform")]
    for i in range(3):
        n = i + 1
        pu, pw, pv = r * u[i], r * w[i], r * v[i]  # joint frames drawn on their axes
        parts += [link(f"prox{n}"), link(f"dist{n}"),
                  joint(f"R{n}a", "revolute", "base", f"prox{n}", xyz=vec(pu), axis=vec(u[i])),
                  joint(f"R{n}b", "revolute", f"prox{n}", f"dist{n}", xyz=vec(pw - pu),
                        axis=vec(w[i]))]
        if i == 0:
            parts.append(joint("R1c", "revolute", "dist1", "platform", xyz=vec(-pw),
                               axis=vec(v[0])))
        else:
            parts.append(loop_joint(f"R{n}c", "revolute", f"dist{n}", "platform",
                                    xyz1=vec(pv - pw), xyz2=vec(pv), axis=vec(v[i])))
    parts += ['<mechanism base="base" platform="platform"/>',
              '<actuator joint="R1a"/>', '<actuator joint="R2a"/>', '<actuator joint="R3a"/>']
    return robot(*parts, name="wrist")


def wrist_ik_along(rpy, samples=41):
    """Closed-form IK of every limb along the straight rpy path from home to ``rpy``.

    Limb i: v_i = R v_i0 and the elbow axis w_i is one of the two cone intersections
    (:func:`cone_pair`), followed continuously from home; the base angle turns w_i0 into w_i
    about u_i. Returns the base angles at the end, the smallest inverse-singularity measure
    |(u_i × w_i) · v_i| (0 when a limb folds) and the smallest direct one |det[w_i × v_i]| (0 at
    a direct singularity) met on the way.
    """
    u, w0, v0 = wrist_axes()
    w = list(w0)
    iks, dks = np.inf, np.inf
    for s in np.linspace(0.0, 1.0, samples):
        rot = rpy_matrix(*(s * np.asarray(rpy)))
        for i in range(3):
            cands = cone_pair(u[i], rot @ v0[i], A1, A2)
            w[i] = min(cands, key=lambda c, wi=w[i]: float(np.linalg.norm(c - wi)))
        iks = min(iks, min(abs(np.cross(u[i], w[i]) @ (rot @ v0[i])) for i in range(3)))
        dks = min(dks, abs(np.linalg.det([np.cross(w[i], rot @ v0[i]) for i in range(3)])))
    angles = []
    for i in range(3):
        a = w0[i] - (w0[i] @ u[i]) * u[i]
        b = w[i] - (w[i] @ u[i]) * u[i]
        angles.append(math.atan2(u[i] @ np.cross(a, b), a @ b))
    return np.array(angles), iks, dks


@pytest.fixture(scope="module")
def wrist():
    return us.Mechanism.from_urdf_string(wrist_urdf(), source="wrist.urdf")


@pytest.mark.parametrize("form", ["six", "named"])
def test_spherical_3rrr_drawn_at_home_reaches_a_regular_orientation(wrist, form):
    rpy = (0.2, -0.3, 0.4)
    angles, iks, dks = wrist_ik_along(rpy)
    # Reachable and regular all the way (the independent check the test stands on): every limb
    # keeps clear of folding, and no direct singularity is crossed.
    assert iks > 0.5 and dks > 0.5
    pose = [0.0, 0.0, 0.0, *rpy] if form == "six" else dict(zip(("roll", "pitch", "yaw"), rpy,
                                                                strict=True))
    st = wrist.assemble(pose=pose)
    m = platform_placement(wrist, st.q)
    np.testing.assert_allclose(m.rotation, rpy_matrix(*rpy), atol=1e-9)
    np.testing.assert_allclose(m.translation, 0.0, atol=1e-9)
    assert loops_closed(wrist, st.q) < 1e-9 * wrist.length
    got = [wrist.joint_value(st.q, f"R{i}a") for i in (1, 2, 3)]
    np.testing.assert_allclose(got, angles, atol=1e-8)  # the branch followed from home


def test_spherical_3rrr_named_pose_leaves_xyz_to_follow(wrist):
    # A spherical wrist moves in roll, pitch, yaw; its frame origin (the centre) stays put.
    with pytest.raises(us.UsageError, match="x is not a free coordinate.*roll, pitch, yaw$"):
        wrist.assemble(pose={"x": 0.0, "roll": 0.1})


# -- 2. a SCARA drawn straight (a singular configuration) ------------------------------------------

# R1 about z at the origin, R2 about z at (a1, 0, 0) of link 1, a prismatic P3 along z at
# (a2, 0, 0) of link 2, R4 about z: the tool frame at
#   x = a1 cos q1 + a2 cos(q1 + q2), y = a1 sin q1 + a2 sin(q1 + q2), z = z0 + d3,
#   yaw = q1 + q2 + q4 (roll = pitch = 0).
# Drawn at q = 0 the arm is straight (x = a1 + a2 = 0.7): x is at its largest, a singular
# configuration where the platform moves in y, z, yaw only.
A_1, A_2, Z0 = 0.4, 0.3, 0.3


def scara():
    text = robot(link("base"), link("l1"), link("l2"), link("l3"), link("tool"),
                 joint("R1", "revolute", "base", "l1", axis="0 0 1"),
                 joint("R2", "revolute", "l1", "l2", xyz=f"{A_1} 0 0", axis="0 0 1"),
                 joint("P3", "prismatic", "l2", "l3", xyz=f"{A_2} 0 {Z0}", axis="0 0 1"),
                 joint("R4", "revolute", "l3", "tool", axis="0 0 1"),
                 '<mechanism base="base" platform="tool"/>', name="scara")
    return us.Mechanism.from_urdf_string(text, source="scara.urdf")


def scara_tool(mech, q):
    q1, q2, d3, q4 = (mech.joint_value(q, j) for j in ("R1", "R2", "P3", "R4"))
    return np.array([A_1 * math.cos(q1) + A_2 * math.cos(q1 + q2),
                     A_1 * math.sin(q1) + A_2 * math.sin(q1 + q2), Z0 + d3, q1 + q2 + q4])


@pytest.mark.parametrize("form", ["six", "named"])
def test_scara_drawn_straight_reaches_x_half(form):
    # (x, y) = (0.5, 0): x² + y² = 0.25 = a1² + a2² + 2 a1 a2 cos q2 = 0.25 + 0.24 cos q2, so
    # cos q2 = 0: q2 = ±π/2 (the elbow bent a quarter turn either way).
    mech = scara()
    target = {"x": 0.5, "y": 0.0, "z": Z0, "yaw": 0.0}
    pose = ([0.5, 0.0, Z0, 0.0, 0.0, 0.0] if form == "six" else target)
    st = mech.assemble(pose=pose)
    assert abs(math.cos(mech.joint_value(st.q, "R2"))) < 1e-9
    np.testing.assert_allclose(scara_tool(mech, st.q)[:3], [0.5, 0.0, Z0], atol=1e-10)
    assert math.cos(scara_tool(mech, st.q)[3]) == pytest.approx(1.0, abs=1e-12)


def test_scara_singular_drawing_does_not_decide_the_free_coordinates():
    # The generic motion of the SCARA moves in x, y, z, yaw; at the drawn (straight) q it moves
    # in y, z, yaw only. Giving roll is refused naming the generic free coordinates.
    with pytest.raises(us.UsageError, match=r"moves in freely: x, y, z, yaw$"):
        scara().assemble(pose={"x": 0.5, "roll": 0.0})


def test_scara_pose_sweep_from_the_straight_drawing_assembles_every_sample():
    # From (0.5, 0) to (0.5, 0.1): x² + y² from 0.25 to 0.26, between (a1 - a2)² = 0.01 and
    # (a1 + a2)² = 0.49, inside the annulus of reach, so every sample is reachable.
    mech = scara()
    path = us.linear_path("pose", {"x": 0.5, "y": 0.0}, {"x": 0.5, "y": 0.1}, steps=5)
    res = us.sweep(mech, path, actuators=[])
    assert res.complete
    for q, t in zip(res.q, res.t, strict=True):
        np.testing.assert_allclose(scara_tool(mech, q)[:2], [0.5, 0.1 * t], atol=1e-9)


def test_a_guess_picks_the_assembly_mode():
    # The two elbows of the SCARA at (0.5, 0): q2 = +π/2 or q2 = -π/2; a guess with the elbow
    # bent either way lands on that elbow.
    mech = scara()
    target = {"x": 0.5, "y": 0.0}
    for sign in (1.0, -1.0):
        guess = mech.reference_q()
        mech.set_joint_value(guess, "R2", sign * 1.2)
        st = mech.assemble(q=guess, pose=target)
        assert mech.joint_value(st.q, "R2") == pytest.approx(sign * math.pi / 2, abs=1e-9)


def test_an_unreachable_pose_still_fails_in_one_line():
    # x = 0.8 > a1 + a2 = 0.7: out of reach whatever the elbow.
    with pytest.raises(us.AssemblyError, match="cannot reach the pose") as err:
        scara().assemble(pose={"x": 0.8, "y": 0.0})
    assert "\n" not in str(err.value)
