"""Tests of urdfscrew.analysis.linkage: mechanisms analysed without a platform.

Expected values are hand derivations written next to each fixture. Throughout, for a URDF tree
closed by loop joints, ``n − 1 − j = −(number of loop joints)``, and counting unknowns (the
independent tree coordinates) against closure equations gives ``M = GK + redundant``.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdf_builders import joint, link, loop_joint, robot
from urdfscrew.cli.main import main


def _rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _rx(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _tx(a):
    m = np.eye(4)
    m[0, 3] = a
    return m


def bennett(theta1: float = 0.7) -> str:
    """A Bennett linkage, closed at q = 0.

    Denavit–Hartenberg links (a, α) = (a, α), (b, β), (a, α), (b, β) with a / sin α = b / sin β
    (α = 60°, β = 90°, a = 0.2). Its one-parameter motion: tan(θ1/2) tan(θ2/2) =
    sin((β + α)/2) / sin((β − α)/2), θ3 = −θ1, θ4 = −θ2 (checked below: the product of the four
    DH transforms is the identity). The tree ground -J1- l1 -J2- l2 -J3- l3 carries θ1..θ3 in
    its origins; the revolute loop joint J4 closes l3 to the ground.
    """
    al, be, a = np.radians(60.0), np.radians(90.0), 0.2
    b = a * np.sin(be) / np.sin(al)
    k = np.sin((be + al) / 2) / np.sin((be - al) / 2)
    t1 = theta1
    t2 = 2 * np.arctan(k / np.tan(t1 / 2))
    t3, t4 = -t1, -t2
    chain = (_rz(t1) @ _tx(a) @ _rx(al) @ _rz(t2) @ _tx(b) @ _rx(be) @ _rz(t3) @ _tx(a)
             @ _rx(al) @ _rz(t4) @ _tx(b) @ _rx(be))
    assert np.allclose(chain, np.eye(4), atol=1e-12)
    return robot(
        *(link(n) for n in ("ground", "l1", "l1t", "l2", "l2t", "l3")),
        '<mechanism base="ground"/>',
        joint("J1", "revolute", "ground", "l1", rpy=f"0 0 {t1}", axis="0 0 1"),
        joint("F1", "fixed", "l1", "l1t", xyz=f"{a} 0 0", rpy=f"{al} 0 0"),
        joint("J2", "revolute", "l1t", "l2", rpy=f"0 0 {t2}", axis="0 0 1"),
        joint("F2", "fixed", "l2", "l2t", xyz=f"{b} 0 0", rpy=f"{be} 0 0"),
        joint("J3", "revolute", "l2t", "l3", rpy=f"0 0 {t3}", axis="0 0 1"),
        # F1 Rz(θ4) = (Tx(b) Rx(β))⁻¹ = Rx(−β) Tx(−b): origin (−b, 0, 0), rotation Rx(−β)
        loop_joint("J4", "revolute", "l3", "ground", xyz1=f"{a} 0 0", rpy1=f"{al} 0 0",
                   xyz2=f"{-b} 0 0", rpy2=f"{-be} 0 0", axis="0 0 1"),
        '<actuator joint="J1"/>', name="bennett")


def rssr() -> str:
    """A spatial RSSR four-bar, closed at q = 0.

    Crank about z through A = 0 with its S centre at B = (0.1, 0, 0); rocker about x through
    D = (0, 0.4, 0) with its S centre at C = D + (0, 0, 0.15); the rod B–C. The S at B is three
    revolutes x, y, z about B with massless-at-B links s1, s2; the S at C is a spherical loop
    joint. Bodies n = 6 (ground, crank, s1, s2, rod, rocker), joints j = 6 (RA, Sx, Sy, Sz, RD,
    SC), Σf = 5 + 3 = 8: GK = 6 (6 − 1 − 6) + 8 = 2. The true mobility is 2: the input–output
    motion and the idle spin of the rod about B–C, which moves no joint centre (A's axis, B, C,
    D's axis) and no mass centre (all at B, on the spin axis, except the crank's and rocker's,
    which stay still). Redundant constraints M − GK = 0.
    """
    return robot(
        *(link(n) for n in ("ground", "crank", "s1", "s2", "rod", "rocker")),
        '<mechanism base="ground"/>',
        joint("RA", "revolute", "ground", "crank", axis="0 0 1"),
        joint("Sx", "revolute", "crank", "s1", xyz="0.1 0 0", axis="1 0 0"),
        joint("Sy", "revolute", "s1", "s2", axis="0 1 0"),
        joint("Sz", "revolute", "s2", "rod", axis="0 0 1"),
        joint("RD", "revolute", "ground", "rocker", xyz="0 0.4 0", axis="1 0 0"),
        loop_joint("SC", "spherical", "rod", "rocker", xyz1="-0.1 0.4 0.15",
                   xyz2="0 0 0.15"),
        name="rssr")


def double_parallelogram() -> str:
    """Two parallelograms sharing the coupler: planar ground pivots A = 0, D = (0.4, 0),
    E = (0.8, 0), three parallel cranks of length 0.2 at θ = 1.2, the coupler B–C–F.

    n = 5 bodies (ground, three cranks, coupler), j = 6 revolutes: planar GK 3 (5 − 1) − 2·6
    = 0 and spatial GK 6 (5 − 1 − 6) + 6 = −6, yet the coupler still translates on a circle:
    M = 1 (each extra crank parallel and equal to the first adds no constraint in the motion).
    Redundant = M − GK = 7. Tree: ground -RA- c1 -RB- coupler -RC- c2, coupler -RF- c3; loop
    joints RD (c2 to ground at D) and RE (c3 to ground at E). One loop group: both loops pass
    through the coupler.
    """
    bx, by = 0.2 * np.cos(1.2), 0.2 * np.sin(1.2)
    return robot(
        *(link(n) for n in ("ground", "c1", "coupler", "c2", "c3")),
        '<mechanism base="ground"/>',
        joint("RA", "revolute", "ground", "c1", axis="0 0 1"),
        joint("RB", "revolute", "c1", "coupler", xyz=f"{bx} {by} 0", axis="0 0 1"),
        joint("RC", "revolute", "coupler", "c2", xyz="0.4 0 0", axis="0 0 1"),
        joint("RF", "revolute", "coupler", "c3", xyz="0.8 0 0", axis="0 0 1"),
        loop_joint("RD", "revolute", "c2", "ground", xyz1=f"{-bx} {-by} 0", xyz2="0.4 0 0",
                   axis="0 0 1"),
        loop_joint("RE", "revolute", "c3", "ground", xyz1=f"{-bx} {-by} 0", xyz2="0.8 0 0",
                   axis="0 0 1"),
        '<actuator joint="RA"/>', name="double_parallelogram")


def linkage_of(text: str, **kw) -> us.Analysis:
    mech = us.Mechanism.from_urdf_string(text, "fixture.urdf")
    return us.analyse(mech, **kw)


def check_counts(k, mechanism, idle, gk, redundant):
    assert (k.mechanism, k.idle, k.grubler_kutzbach, k.redundant_constraints) == (
        mechanism, idle, gk, redundant)
    assert k.mechanism == k.grubler_kutzbach + k.redundant_constraints


@pytest.mark.parametrize("name", ["fourbar", "parallelogram"])
def test_bundled_planar_four_bars(name):
    # One loop of four z revolutes: 3 tree coordinates, 5 closure equations of rank 2 (planar:
    # the z translation and the x, y rotations vanish identically): M = 1, redundant 3,
    # spatial GK 6 (4 − 1 − 4) + 4 = −2 = M − redundant. (Planar GK 3 (4 − 1) − 2·4 = 1 = M.)
    # Driven by the crank RA: locked mobility 0. At the default crank angles M is 1 nearby too.
    a = us.analyse(us.load(name))
    assert a.mobility is None
    k = a.linkage
    check_counts(k, 1, 0, -2, 3)
    assert k.equations == 5 and k.nearby == 1 and not k.mobility_changes
    assert k.finite.finite == k.finite.first_order == 1
    assert k.locked_dof == 0 and k.actuators == ("RA",)
    (g,) = k.groups
    assert g.loop_joints == ("RD",) and g.joints == ("RA", "RB", "RC", "RD")
    assert (g.mobility, g.grubler_kutzbach, g.redundant, g.locked) == (1, -2, 3, 0)
    assert k.open_joints == ()


def test_parallelogram_folded_flat_is_where_the_mobility_changes():
    # θ = 0: A, B, C, D on the x axis. The planar closure loses rank (the coupler direction
    # equals the ground's): 2 first-order freedoms, the parallelogram and the
    # anti-parallelogram branches crossing; nearby, on either branch, M = 1.
    k = us.analyse(us.load("parallelogram", {"theta": 0.0})).linkage
    assert (k.mechanism, k.nearby, k.mobility_changes) == (2, 1, True)
    assert k.redundant_constraints == 4 and k.grubler_kutzbach == -2
    assert k.locked_dof == 1  # the crank held, the branch switch still moves RB, RC


def test_bennett_is_mobile_where_grubler_kutzbach_says_rigid():
    # Spatial, not planar: n = 4, j = 4 revolutes, GK = 6 (4 − 1 − 4) + 4 = −2, yet Bennett's
    # condition a / sin α = b / sin β gives a one-parameter motion: M = 1 (finite), so 3 of
    # the 5 closure equations are redundant.
    k = linkage_of(bennett()).linkage
    check_counts(k, 1, 0, -2, 3)
    assert k.finite.first_order == k.finite.finite == 1
    assert k.locked_dof == 0


def test_a_4r_loop_off_bennetts_condition_is_rigid():
    # The second twist angle β changed from 90° to 1.4 rad (≈ 80°) in both places it enters:
    # a / sin α ≠ b / sin β, an ordinary spatial 4R: 5 closure equations in 3 coordinates.
    # Its alternating (a, α, b, β) links still close where θ1 = θ3 = 0 (absolute angles: the
    # two halves mirror each other), an isolated assembly: M = 0, the Jacobian of full rank 3,
    # redundant 5 − 3 = 2, GK −2 = M − redundant; no finite motion, no nearby configuration.
    text = bennett().replace("1.5707963267948966 0 0", "1.4 0 0")  # F2 and J4's link2 frame
    assert text.count("1.4 0 0") == 2
    a = us.analyse(us.Mechanism.from_urdf_string(text, "bent.urdf"))
    k = a.linkage
    assert abs(a.configuration.q[0] + 0.7) < 1e-9 and abs(a.configuration.q[2] - 0.7) < 1e-9
    check_counts(k, 0, 0, -2, 2)
    assert k.nearby is None and k.finite.first_order == 0


def test_rssr_has_one_idle_freedom():
    k = linkage_of(rssr()).linkage
    check_counts(k, 2, 1, 2, 0)
    assert k.finite.finite == 2


def test_double_parallelogram_planar_count_fails_too():
    k = linkage_of(double_parallelogram()).linkage
    check_counts(k, 1, 0, -6, 7)
    (g,) = k.groups
    assert g.loop_joints == ("RD", "RE")
    assert (g.mobility, g.equations, g.redundant, g.grubler_kutzbach) == (1, 10, 7, -6)


def test_linkage_report_on_the_command_line(capsys):
    rc = main(["analyse", "fourbar"])
    out, err = capsys.readouterr()
    assert rc == 0 and err == ""
    assert "fourbar: a linkage (no platform), 1 loop group;" in out
    assert ("mechanism mobility: 1 (idle 0); Grübler–Kutzbach: -2; redundant closure"
            " constraints: 3 of 5") in out
    assert "loop group 1 (RD): mobility 1; Grübler–Kutzbach -2; redundant 3 of 5" in out
    assert "actuators: RA; locked mobility 0" in out
    assert max(len(ln) for ln in out.splitlines()) <= 100


def test_linkage_json(capsys):
    import json

    rc = main(["analyse", "parallelogram", "--json", "--no-finite"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0
    m = d["mobility"]
    assert m["platform"] is None
    assert (m["mechanism"], m["idle"], m["grubler_kutzbach"], m["redundant_constraints"],
            m["closure_equations"], m["mobility_changes"]) == (1, 0, -2, 3, 5, False)
    assert d["loop_groups"][0]["loop_joints"] == ["RD"]
    assert d["finite_motion"] is None


def test_nothing_to_analyse():
    mech = us.Mechanism.from_urdf_string(robot(link("a")), "one.urdf")
    with pytest.raises(us.AnalysisError, match="nothing to analyse: no movable joint and no"
                       " platform"):
        us.analyse(mech)


def two_legs(floating: bool = True) -> str:
    """A biped's legs, each with two planar four-bar closures, on a floating pelvis.

    Per leg (side s = ±1, all axes y, in the plane y = 0.1 s; points relative to the hip H):
    hip (pelvis -> thigh, at H), knee K = (0, 0, −0.4) (thigh -> shin), ankle A = K + (0, 0,
    −0.4) (shin -> foot). The knee is driven by a four-bar on the thigh: motor pivot
    P1 = (0.06, 0, −0.02) (thigh -> crank1), crank tip R1 = P1 + (0.05, 0, −0.03)
    (crank1 -> rod1), the rod's lower end E1 = K + (0.05, 0, 0.04) closed to the shin by the
    revolute loop joint; the ankle likewise from the shin: P2 = K + (−0.05, 0, −0.05),
    R2 = P2 + (−0.03, 0, −0.04), E2 = A + (−0.06, 0, 0.03) on the foot. Actuators: hip and both
    motors. ``world -floating- pelvis`` is the free flyer (dropped: the legs are analysed
    relative to the pelvis).

    Hand counts. Both cycles of a leg contain the shin, and no cycle contains the other leg's
    bodies except the pelvis (the base): one loop group per leg. A group has 6 tree
    coordinates (knee, motor, rod joint; ankle, motor, rod joint) and 2 revolute loop joints:
    GK_g = 6 + 2 − 6·2 = −4; each planar four-bar moves with one freedom: M_g = 2, so
    redundant_g = 6 (10 equations of rank 4); the motors held: locked 0. The hips lie on no
    cycle (open). Whole: M = 2 + 2 + 2 = 6, GK = −4 − 4 + 2 = −6 (= 6 (15 − 1 − 18) + 18 with
    15 bodies, 18 joints), redundant 12, idle 0, locked 0.
    """
    parts = [] if not floating else [
        link("world"),
        '<joint name="free_flyer" type="floating"><parent link="world"/>'
        '<child link="pelvis"/><origin xyz="0 0 0.9"/></joint>']
    parts += [link("pelvis"), '<mechanism base="pelvis"/>']
    for side, y in (("L", 0.1), ("R", -0.1)):
        n = {k: f"{k}_{side}" for k in ("thigh", "shin", "foot", "crank1", "rod1", "crank2",
                                         "rod2")}
        parts += [link(v) for v in n.values()]
        parts += [
            joint(f"hip_{side}", "revolute", "pelvis", n["thigh"], xyz=f"0 {y} 0", axis="0 1 0"),
            joint(f"knee_{side}", "revolute", n["thigh"], n["shin"], xyz="0 0 -0.4",
                  axis="0 1 0"),
            joint(f"ankle_{side}", "revolute", n["shin"], n["foot"], xyz="0 0 -0.4",
                  axis="0 1 0"),
            joint(f"knee_motor_{side}", "revolute", n["thigh"], n["crank1"], xyz="0.06 0 -0.02",
                  axis="0 1 0"),
            joint(f"knee_rod_{side}", "revolute", n["crank1"], n["rod1"], xyz="0.05 0 -0.03",
                  axis="0 1 0"),
            # E1 − R1 = (0.05, 0, −0.36) − (0.11, 0, −0.05) = (−0.06, 0, −0.31)
            loop_joint(f"knee_close_{side}", "revolute", n["rod1"], n["shin"],
                       xyz1="-0.06 0 -0.31", xyz2="0.05 0 0.04", axis="0 1 0"),
            joint(f"ankle_motor_{side}", "revolute", n["shin"], n["crank2"], xyz="-0.05 0 -0.05",
                  axis="0 1 0"),
            joint(f"ankle_rod_{side}", "revolute", n["crank2"], n["rod2"], xyz="-0.03 0 -0.04",
                  axis="0 1 0"),
            # E2 − R2 = (−0.06, 0, −0.37) − (−0.08, 0, −0.09) = (0.02, 0, −0.28) from the shin
            loop_joint(f"ankle_close_{side}", "revolute", n["rod2"], n["foot"],
                       xyz1="0.02 0 -0.28", xyz2="-0.06 0 0.03", axis="0 1 0"),
            f'<actuator joint="hip_{side}"/>', f'<actuator joint="knee_motor_{side}"/>',
            f'<actuator joint="ankle_motor_{side}"/>']
    return robot(*parts, name="two_legs")


def test_two_legs_one_block_per_leg_and_the_free_flyer_dropped():
    desc = us.read_description(two_legs(), "two_legs.urdf")
    assert desc.base == desc.root == "pelvis"
    assert any("free-flyer base" in w for w in desc.warnings)
    mech = us.Mechanism.from_description(desc)
    a = us.analyse(mech)
    assert a.configuration.residual < 1e-12 and a.configuration.iterations == 0
    k = a.linkage
    check_counts(k, 6, 0, -6, 12)
    assert k.locked_dof == 0 and k.open_joints == ("hip_L", "hip_R")
    assert [g.loop_joints for g in k.groups] == [("knee_close_L", "ankle_close_L"),
                                                 ("knee_close_R", "ankle_close_R")]
    for g, side in zip(k.groups, "LR", strict=True):
        assert set(g.joints) == {f"{j}_{side}" for j in (
            "knee", "ankle", "knee_motor", "knee_rod", "ankle_motor", "ankle_rod",
            "knee_close", "ankle_close")}
        assert g.actuators == (f"knee_motor_{side}", f"ankle_motor_{side}")
        assert (g.mobility, g.equations, g.redundant, g.grubler_kutzbach, g.locked) == (
            2, 10, 6, -4, 0)
    # The same legs without the free flyer: the same analysis (it was no mechanism motion).
    k2 = us.analyse(us.Mechanism.from_urdf_string(two_legs(floating=False), "fixed.urdf")).linkage
    assert (k2.mechanism, k2.grubler_kutzbach, k2.redundant_constraints) == (6, -6, 12)


def test_two_legs_report_is_one_block_per_leg(capsys, tmp_path):
    f = tmp_path / "two_legs.urdf"
    f.write_text(two_legs())
    rc = main(["analyse", str(f), "--no-finite"])
    out, err = capsys.readouterr()
    assert rc == 0
    assert "urdfscrew: warning: the floating joint 'free_flyer' (world -> pelvis)" in err
    assert "a linkage (no platform), 2 loop groups" in " ".join(out.split())
    assert ("loop group 1 (knee_close_L, ankle_close_L): mobility 2; Grübler–Kutzbach -4;"
            " redundant 6 of 10") in out
    assert "loop group 2 (knee_close_R, ankle_close_R)" in out
    assert "actuators: knee_motor_R, ankle_motor_R; locked mobility 0" in out
    assert "joints on no loop (one freedom each): hip_L, hip_R" in out
    assert max(len(ln) for ln in out.splitlines()) <= 100


def test_no_platform_option_on_legs_without_a_mechanism_element(capsys, tmp_path):
    # Real legged-robot URDFs have no <mechanism>: the default platform would be a foot (a
    # one-limb mechanism with the other leg an appendage); --no-platform gives the linkage.
    f = tmp_path / "legs.urdf"
    f.write_text(two_legs().replace('<mechanism base="pelvis"/>', ""))
    rc = main(["analyse", str(f), "--no-finite", "--no-platform", "--json"])
    out, err = capsys.readouterr()
    import json

    d = json.loads(out)
    assert rc == 0 and d["mobility"]["platform"] is None
    assert [g["mobility"] for g in d["loop_groups"]] == [2, 2]
    assert "the platform is" not in err  # no default-platform warning
