"""The MJCF reader, checked against MuJoCo's own compiled kinematics (the ``mujoco`` package).

Fixtures: the bundled 5-bar, rotational Delta and Agile Eye redrawn so that they are NOT
assembled at q = 0 (closed_chain_fixtures.unassembled), written as MJCF with one top-level
``<body>`` per limb and their closures as site ``connect``s (a revolute closure = two connects
on its axis, as onshape-to-robot writes them). Expected mobilities are derived by hand (see
closed_chain_fixtures and test_urdfplus_format): 5-bar 2 (1T1R platform), Delta 3T, Agile Eye
3R. Until mounting from the drawn configuration lands, assembly starts from an explicit q.

Pinocchio 4.1's MJCF reader parses only the first top-level body and misplaces body-anchored
connects when a body frame is not its joint frame: the cross-checks below compare every body
placement and every equality's anchor points with MuJoCo's at random configurations, on a
hand-written file with several top-level bodies, joints off their body origin, ``ref``, two
joints in one body, degrees, classes and both forms of connect and weld.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import closed_chain_fixtures as ccf
import reader_fixtures as fx
import urdfscrew as us
from urdfscrew.analysis.mechanism_analysis import analyse
from urdfscrew.cli.main import main
from urdfscrew.closure.equations import closure_residual
from urdfscrew.errors import AssemblyError, ModelError

mujoco = pytest.importorskip("mujoco")

EXPECTED = [("fivebar", 2, 1, 1), ("rdelta", 3, 3, 0), ("agileeye", 3, 0, 3)]

#: Written by hand: two top-level bodies; degrees; a class giving the joint axis; joints off
#: their body origin, with ref, two in one body, a slide; every kind of connect and weld.
CHECK_XML = """
<mujoco model="check">
  <compiler angle="degree" eulerseq="zyx"/>
  <default>
    <default class="leg"><joint axis="0 1 0" limited="false"/><geom type="capsule" size="0.02"/>
    </default>
  </default>
  <worldbody>
    <site name="ground" pos="0.3 0.1 0" euler="10 0 0"/>
    <body name="arm" pos="0 0 0.1" euler="30 10 0" childclass="leg">
      <joint name="a1" pos="0.05 0 0.02" ref="20"/>
      <geom fromto="0 0 0 0.3 0 0"/>
      <body name="fore" pos="0.3 0 0" xyaxes="0 1 0 -1 0 0">
        <joint name="a2" pos="0.04 0.03 0" axis="0 0 1"/>
        <joint name="a3" pos="0 0.1 0" axis="1 1 0" ref="-15"/>
        <geom fromto="0 0 0 0.3 0 0"/>
        <site name="tip" pos="0.3 0.02 0" quat="0.9 0.1 0.3 0"/>
      </body>
    </body>
    <body name="slider" pos="0.5 0 0" quat="0.8 0 0.6 0">
      <joint name="s1" type="slide" axis="1 0 0" pos="0 0.2 0" ref="0.05"/>
      <geom size="0.03" mass="0.5"/>
      <body name="rocker" pos="0 0 0.2">
        <joint name="r1" type="hinge" axis="0 0 1" pos="0.1 0 0"/>
        <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.01"/>
        <site name="rtip" pos="0.2 0 0" euler="0 40 0"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="c_body" body1="fore" body2="rocker" anchor="0.1 0.05 0.02"/>
    <connect name="c_site" site1="tip" site2="rtip"/>
    <weld name="w_site" site1="rtip" site2="ground"/>
    <weld name="w_rel" body1="arm" body2="slider" relpose="0.1 0 0 0.9 0 0.3 0.1"
          anchor="0 0.1 0"/>
    <weld name="w_body" body1="fore" body2="slider" anchor="0.02 0 0"/>
    <weld name="w_off" body1="arm" body2="rocker" active="false"/>
  </equality>
</mujoco>
"""


def write(tmp_path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def idx_q(mech, joint: str) -> int:
    return mech.model.joints[mech.model.getJointId(joint)].idx_q


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("mjcf")
    out = {}
    for model, *_ in EXPECTED:
        ours = ccf.unassembled(ccf.rendered(model), ccf.TURNED[model])
        out[model] = (write(d, f"{model}.urdf", ours), write(d, f"{model}.xml",
                                                             ccf.mjcf_text(ours)))
    return out


@pytest.mark.parametrize(("model", "dof", "nt", "nr"), EXPECTED)
def test_same_mechanism_same_analysis(files, model, dof, nt, nr):
    ours_path, mj_path = files[model]
    mj = us.load(mj_path, platform="platform")
    ours = us.load(ours_path)
    assert mj.reader == "mjcf"
    assert mj.actuators == ours.actuators                     # from <motor joint=..>
    assert set(mj.joint_names) == set(ours.joint_names)
    # each revolute closure was written as two coaxial connects: read back as one revolute
    assert [lj.type for lj in mj.loop_joints] == [lj.type for lj in ours.loop_joints]
    assert np.abs(closure_residual(mj, mj.reference_q())).max() > 1e-3   # unassembled
    start = mj.reference_q()
    for joint, angle in ccf.TURNED[model].items():
        start[idx_q(mj, joint)] = -0.6 * angle
    conf = mj.assemble(start)
    assert conf.residual < 1e-9
    q_ours = np.zeros(ours.model.nq)
    for name in ours.joint_names:
        q_ours[idx_q(ours, name)] = conf.q[idx_q(mj, name)]
    a_mj = analyse(mj, conf).mobility
    a_ours = analyse(ours, ours.assemble(q_ours)).mobility
    assert (a_mj.dof, a_mj.translations, a_mj.rotations) == (dof, nt, nr)
    for a, b in zip(a_mj.limbs, a_ours.limbs, strict=True):
        assert a.motion.order == b.motion.order
    assert (a_mj.mechanism, a_mj.idle, a_mj.locked_dof) == (a_ours.mechanism, a_ours.idle,
                                                           a_ours.locked_dof)
    assert a_mj.grubler_kutzbach == a_ours.grubler_kutzbach
    assert a_mj.redundant_constraints == a_ours.redundant_constraints


# -- cross-check with MuJoCo ---------------------------------------------------------------
@pytest.fixture(scope="module")
def check(tmp_path_factory):
    path = write(tmp_path_factory.mktemp("check"), "check.xml", CHECK_XML)
    return us.load(path, platform="rocker"), mujoco.MjModel.from_xml_path(path)


def mj_state(mech, m, q):
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    for name in mech.joint_names:
        d.qpos[m.joint(name).qposadr[0]] += q[idx_q(mech, name)]
    mujoco.mj_forward(m, d)
    return d


def test_every_top_level_body_is_read(check):
    mech, m = check
    assert set(mech.joint_names) == {m.joint(j).name for j in range(m.njnt)}
    for name in ("arm", "fore", "slider", "rocker"):
        assert mech.model.existBodyName(name)


def test_body_placements_match_mujoco(check):
    mech, m = check
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(-1, 1, mech.model.nq)
        d = mj_state(mech, m, q)
        mech.update(q)
        for b in range(1, m.nbody):
            om = mech.data.oMf[mech.model.getBodyId(m.body(b).name)]
            assert np.allclose(om.translation, d.xpos[b], atol=1e-12)
            assert np.allclose(om.rotation, d.xmat[b].reshape(3, 3), atol=1e-12)


def test_equality_anchors_match_mujoco(check):
    """MuJoCo's equality residual rows: position ``p1 − p2`` (world), then for welds a
    rotation error of norm sin(θ/2), θ the angle between the two frames (torquescale 1)."""
    mech, m = check
    names = [lj.name for lj in mech.loop_joints]
    assert names == ["c_body", "c_site", "w_site", "w_rel", "w_body"]   # w_off inactive
    assert [lj.type for lj in mech.loop_joints] == ["spherical"] * 2 + ["fixed"] * 3
    assert any("w_off" in w and "inactive" in w for w in mech.warnings)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = rng.uniform(-1, 1, mech.model.nq)
        d = mj_state(mech, m, q)
        mech.update(q)
        rows = {}
        for r in range(d.nefc):
            if d.efc_type[r] == mujoco.mjtConstraint.mjCNSTR_EQUALITY:
                rows.setdefault(m.equality(d.efc_id[r]).name, []).append(d.efc_pos[r])
        for k, lj in enumerate(mech.loop_joints):
            m1, m2 = mech.loop_frames(k)
            got = np.array(rows[lj.name])
            assert np.allclose(got[:3], m1.translation - m2.translation, atol=1e-12)
            if lj.type == "fixed":
                theta = np.linalg.norm(pin.log3(m1.rotation.T @ m2.rotation))
                assert np.linalg.norm(got[3:6]) == pytest.approx(np.sin(theta / 2), abs=1e-12)


def test_body_connect_is_closed_where_drawn_site_connect_is_not(check):
    mech, _ = check
    mech.update(mech.reference_q())
    (a1, a2), (s1, s2) = mech.loop_frames(0), mech.loop_frames(1)
    assert np.allclose(a1.translation, a2.translation, atol=1e-14)   # anchor2 from qpos0
    assert np.linalg.norm(s1.translation - s2.translation) > 0.01


# -- two connects on one axis --------------------------------------------------------------
PAIR = """<mujoco><worldbody>
  <body name="a"><joint name="j1" axis="0 0 1"/><geom size="0.1"/>
    <site name="a0" pos="0.3 0 0"/><site name="a1" pos="0.3 0 {za}"/></body>
  <body name="b" pos="0.5 0 0"><joint name="j2" axis="0 0 1"/><geom size="0.1"/>
    <site name="b0" pos="-0.2 0 0"/><site name="b1" pos="-0.2 0 0.1"/></body>
</worldbody><equality><connect name="p" site1="a0" site2="b0"/>
<connect name="r" site1="a1" site2="b1"/></equality></mujoco>"""


def test_two_connects_on_one_axis_are_a_revolute_closure(tmp_path):
    mech = us.load(write(tmp_path, "m.xml", PAIR.format(za="0.1")), platform="b")
    (lj,) = mech.loop_joints
    assert (lj.name, lj.type, lj.link1, lj.link2) == ("p+r", "revolute", "a", "b")
    mech.update(mech.reference_q())
    m1, m2 = mech.loop_frames(0)
    assert np.allclose(m1.translation, [0.3, 0, 0]) and np.allclose(m2.translation, [0.3, 0, 0])
    assert np.allclose(m1.rotation[:, 2], [0, 0, 1]) and np.allclose(m2.rotation[:, 2], [0, 0, 1])
    assert mech.warnings == ()


def test_rounded_axis_pair_is_read_as_revolute_with_a_warning(tmp_path):
    mech = us.load(write(tmp_path, "m.xml", PAIR.format(za="0.1000001")), platform="b")
    assert [lj.type for lj in mech.loop_joints] == ["revolute"]
    assert any("0.1000001 and 0.1 apart" in w for w in mech.warnings)


def test_connects_with_different_spacing_stay_points(tmp_path):
    mech = us.load(write(tmp_path, "m.xml", PAIR.format(za="0.12")), platform="b")
    assert [lj.type for lj in mech.loop_joints] == ["spherical", "spherical"]


# -- joint couplings, free joints, actuators -----------------------------------------------
TWO_HINGES = """<mujoco><worldbody>
  <body name="a"><joint name="j1" axis="0 0 1"/><geom size="0.1"/>
    <body name="b" pos="0.3 0 0"><joint name="j2" axis="0 0 1" pos="0.1 0 0"/>
      <geom size="0.1"/></body></body></worldbody>{extra}</mujoco>"""


def test_linear_joint_equality_is_a_mimic(tmp_path):
    text = TWO_HINGES.format(extra='<equality><joint joint1="j2" joint2="j1"'
                             ' polycoef="0.1 -2 0 0 0"/></equality>')
    mech = us.load(write(tmp_path, "m.xml", text), platform="b")
    assert mech.mimic == {"j2": ("j1", -2.0, 0.1)}


def test_joint_equality_without_joint2_locks_the_joint(tmp_path):
    text = TWO_HINGES.format(extra='<equality><joint joint1="j2" polycoef="0.4 0 0 0 0"/>'
                             "</equality>")
    mech = us.load(write(tmp_path, "m.xml", text), platform="b")
    assert list(mech.joint_names) == ["j1"]
    # b turned by 0.4 rad about z through its joint anchor (0.1 0 0) in its body frame
    mech.update(mech.reference_q())
    om = mech.data.oMf[mech.model.getBodyId("b")]
    c, s = np.cos(0.4), np.sin(0.4)
    assert np.allclose(om.rotation, [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-14)
    assert np.allclose(om.translation, [0.4 - 0.1 * c, -0.1 * s, 0], atol=1e-14)


def test_free_joint_on_the_only_body_becomes_the_base(tmp_path):
    text = TWO_HINGES.format(extra="").replace('<joint name="j1" axis="0 0 1"/>',
                                               '<freejoint name="float"/>')
    mech = us.load(write(tmp_path, "m.xml", text), platform="b")
    assert mech.base == "a" and list(mech.joint_names) == ["j2"]
    assert any("free joint 'float'" in w for w in mech.warnings)


def test_chained_joint_equalities_resolve_to_their_root(tmp_path):
    # j3 = 2 j2 + 0.1 and j2 = -0.5 j1 + 0.2 (a telescope: each stage follows the one below):
    # j3 = 2 (-0.5 j1 + 0.2) + 0.1 = -j1 + 0.5.
    text = TWO_HINGES.format(extra='<equality><joint joint1="j3" joint2="j2"'
                             ' polycoef="0.1 2 0 0 0"/><joint joint1="j2" joint2="j1"'
                             ' polycoef="0.2 -0.5 0 0 0"/></equality>').replace(
        "</geom>", "").replace('<geom size="0.1"/></body></body>',
                               '<geom size="0.1"/><body name="c" pos="0.3 0 0"><joint name="j3"'
                               ' axis="0 0 1"/><geom size="0.1"/></body></body></body>')
    mech = us.load(write(tmp_path, "m.xml", text), platform="c")
    assert mech.mimic == {"j2": ("j1", -0.5, 0.2), "j3": ("j1", pytest.approx(-1.0),
                                                         pytest.approx(0.5))}
    # ending at a locked joint locks the chain: j2 at 0.3, so j3 at 2·0.3 + 0.1 = 0.7
    locked = text.replace('joint2="j1" polycoef="0.2 -0.5 0 0 0"', 'polycoef="0.3 0 0 0 0"')
    mech = us.load(write(tmp_path, "l.xml", locked), platform="c")
    assert list(mech.joint_names) == ["j1"]
    mech.update(mech.reference_q())
    rel = mech.data.oMf[mech.model.getBodyId("b")].inverse() * \
        mech.data.oMf[mech.model.getBodyId("c")]
    assert np.arctan2(rel.rotation[1, 0], rel.rotation[0, 0]) == pytest.approx(0.7, abs=1e-13)


def test_an_actuator_on_a_follower_drives_its_leader(tmp_path, capsys):
    text = TWO_HINGES.format(extra='<equality><joint joint1="j2" joint2="j1" polycoef="0 3 0 0'
                             ' 0"/></equality><actuator><motor name="m" joint="j2"/></actuator>')
    path = write(tmp_path, "m.xml", text)
    mech = us.load(path, platform="b")
    assert mech.actuators == ("j1",)
    assert any("actuator 'm' drives joint 'j2', which follows 'j1'" in w for w in mech.warnings)
    locked = text.replace('joint2="j1" polycoef="0 3 0 0 0"', 'polycoef="0.4 0 0 0 0"')
    mech = us.load(write(tmp_path, "l.xml", locked), platform="b")
    assert mech.actuators == ()
    assert any("which a joint equality locks: not counted" in w for w in mech.warnings)
    # --actuators overrides the file's actuators
    assert main(["analyse", path, "--platform", "b", "--actuators", "j1", "--no-finite"]) == 0
    capsys.readouterr()


#: A spatial RSSR: crank (hinge z at O, tip (0.1, 0, 0)); coupler on a ball at the crank tip
#: (its body frame 0.05 above the tip: the ball's pos is (0, 0, -0.05)); rocker on a hinge x
#: through (0.35, 0.2, 0), its tip (0.35, 0.2, 0.15) closed to the coupler's far end by a
#: connect. The coupler's mass lies on the line through its two ball centres.
RSSR = """<mujoco><worldbody>
  <body name="crank"><joint name="R1" axis="0 0 1"/>
    <geom type="capsule" fromto="0 0 0 0.1 0 0" size="0.01"/>
    <body name="coupler" pos="0.1 0 0.05"><joint name="S1" type="ball" pos="0 0 -0.05"/>
      <geom type="capsule" fromto="0 0 -0.05 0.25 0.2 0.1" size="0.01"/></body></body>
  <body name="rocker" pos="0.35 0.2 0"><joint name="R2" axis="1 0 0"/>
    <geom type="capsule" fromto="0 0 0 0 0 0.15" size="0.01"/></body>
</worldbody><equality><connect name="S2" body1="coupler" body2="rocker"
  anchor="0.25 0.2 0.1"/></equality></mujoco>"""


def test_ball_joint_is_a_spherical_pair(tmp_path):
    # Spatial Grübler–Kutzbach: 6 (4 − 1) − (5 + 3 + 3 + 5) = 2; one of the two is the idle
    # spin of the S–S coupler about its axis; no closure equation is redundant.
    mech = us.load(write(tmp_path, "rssr.xml", RSSR), platform="")
    assert {"S1_X", "S1_Y", "S1_Z"} <= set(mech.joint_names)
    assert [lj.type for lj in mech.loop_joints] == ["spherical"]
    # the three revolutes turn the coupler about the crank tip (0.1, 0, 0)
    q = mech.reference_q()
    for k, name in enumerate(("S1_X", "S1_Y", "S1_Z")):
        mech.set_joint_value(q, name, 0.2 + 0.1 * k)
    mech.update(q)
    om = mech.data.oMf[mech.model.getBodyId("coupler")]
    assert np.allclose(om.act(np.array([0.0, 0.0, -0.05])), [0.1, 0, 0], atol=1e-14)
    mob = us.analyse(mech, finite=False).to_dict()["mobility"]
    assert (mob["mechanism"], mob["idle"], mob["grubler_kutzbach"],
            mob["redundant_constraints"]) == (2, 1, 2, 0)


def test_ball_joints_in_a_delta(tmp_path):
    # reader_fixtures' Delta-like (hand-derived in test_onshape: 3T, constraint order 3,
    # mechanism 9 of which six idle rod spins, GK 9), its spherical joints as MJCF balls.
    mech = fx.delta()
    m = us.load(write(tmp_path, "delta.xml", _mjcf_of(mech)), platform=mech.platform)
    a = us.analyse(m, finite=False, actuators=[]).mobility
    assert (a.dof, a.motion_type, a.platform_constraint.order, a.mechanism,
            a.grubler_kutzbach) == (3, "3T0R", 3, 9, 9)


def _mjcf_of(mech: fx.Mech) -> str:
    """A reader_fixtures mechanism as MJCF at its assembled geometry: bodies at the joint
    frames, R as hinges about z, S as balls, point closures as site connects."""
    children: dict[str, list[fx.Joint]] = {}
    for j in mech.joints:
        children.setdefault(j.parent, []).append(j)
    sites: dict[str, list[str]] = {}
    eqs = []
    for c in mech.closures:
        for k, link in ((1, c.link1), (2, c.link2)):
            xyz, _ = mech.local(link, c.frame)
            sites.setdefault(link, []).append(
                f'<site name="{c.name}_{k}" pos="{" ".join(map(repr, map(float, xyz)))}"/>')
        eqs.append(f'<connect name="{c.name}" site1="{c.name}_1" site2="{c.name}_2"/>')

    def body(j: fx.Joint) -> str:
        rel = np.linalg.inv(mech.link_frame(j.parent)) @ j.frame
        quat = ccf._quat(rel[:3, :3])
        kind = {"R": '<joint name="{}" axis="0 0 1"/>', "S": '<joint name="{}" type="ball"/>',
                "fixed": ""}[j.kind].format(j.name)
        inner = "".join(sites.get(j.child, [])) + "".join(body(c) for c in
                                                          children.get(j.child, []))
        return (f'<body name="{j.child}" pos="{" ".join(map(repr, map(float, rel[:3, 3])))}"'
                f' quat="{" ".join(map(repr, map(float, quat)))}">{kind}'
                '<inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>'
                f"{inner}</body>")

    return ('<mujoco><compiler angle="radian"/><worldbody>'
            + "".join(body(j) for j in children[mech.base]) + "</worldbody><equality>"
            + "".join(eqs) + "</equality></mujoco>")


def test_actuators_from_joint_transmissions(tmp_path):
    text = TWO_HINGES.format(extra='<actuator><motor joint="j1"/><position joint="j1"/>'
                             '<velocity joint="j2"/></actuator>')
    assert us.load(write(tmp_path, "m.xml", text), platform="b").actuators == ("j1", "j2")


# -- bad input -------------------------------------------------------------------------------
#: After "MuJoCo cannot compile the MJCF: " the words are MuJoCo's: only our prefix is matched.
MUJOCO = r"^\S*bad\.xml: MuJoCo cannot compile the MJCF: "
BAD = [
    ('<equality><connect body1="b" body2="nope" anchor="0 0 0"/></equality>', MUJOCO),
    ('<equality><joint joint1="j2" joint2="j1" polycoef="0 1 0.5 0 0"/></equality>',
     r"equality 'equality0' couples joint 'j2' by a polynomial of degree 2; only linear"),
    ('<equality><connect body1="b" anchor="0 0 0"/><joint joint1="j2" joint2="j1"/>'
     '<joint joint1="j2" joint2="j1"/></equality>', r"joint 'j2' is coupled twice"),
    ('<tendon><fixed name="t"><joint joint="j1" coef="1"/><joint joint="j2" coef="1"/></fixed>'
     '</tendon><equality><tendon tendon1="t"/></equality>',
     r"equality 'equality0' is a tendon equality"),
    ('<equality><conect body1="b"/></equality>', MUJOCO),
    ('<equality><joint joint1="j2" joint2="j1"/><joint joint1="j1" joint2="j2"/></equality>',
     r"joint equalities couple joints 'j2', 'j1' in a cycle; one of them must lead"),
]


@pytest.mark.parametrize(("extra", "message"), BAD)
def test_bad_input_is_one_line_exit_1(tmp_path, capsys, extra, message):
    path = write(tmp_path, "bad.xml", TWO_HINGES.format(extra=extra))
    with pytest.raises(ModelError, match=message):
        us.load(path)
    assert main(["analyse", path]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("urdfscrew: error: ")
    assert "bad.xml" in err


@pytest.mark.parametrize(("old", "new", "message"), [
    ('<joint name="j1" axis="0 0 1"/>', '<freejoint name="f"/>',
     r"free joint 'f' \(body 'a'\): a free joint is accepted only as the one joint"),
])
def test_unsupported_joints_refused(tmp_path, old, new, message):
    # A second top-level body on a hinge: with it the free body cannot be the base.
    text = TWO_HINGES.format(extra="").replace(
        "</worldbody>", '<body name="c" pos="1 0 0"><joint name="j3"/><geom size="0.1"/>'
        "</body></worldbody>").replace(old, new, 1)
    path = write(tmp_path, "bad.xml", text)
    with pytest.raises(ModelError, match=message):
        us.load(path)


def test_moving_body_without_mass_is_refused_by_mujoco(tmp_path):
    # A moving body with neither geom nor inertial has no mass: MuJoCo refuses to compile the
    # file. The same file with the body given a geom compiles, so the refusal is for the mass.
    body = '<worldbody><body name="m" pos="0 0 1"><joint name="jm"/>{geom}</body></worldbody>'
    massless = TWO_HINGES.format(extra="").replace("<mujoco>", "<mujoco>" + body.format(geom=""))
    with pytest.raises(ModelError, match=MUJOCO):
        us.load(write(tmp_path, "bad.xml", massless))
    massive = massless.replace('<joint name="jm"/>', '<joint name="jm"/><geom size="0.1"/>')
    try:
        us.load(write(tmp_path, "good.xml", massive))
    except ModelError as exc:
        assert "MuJoCo cannot compile" not in str(exc)


def test_closure_that_cannot_be_mounted(tmp_path, capsys):
    text = TWO_HINGES.format(extra="").replace(
        '<geom size="0.1"/></body></body>',
        '<geom size="0.1"/><site name="s"/></body></body><site name="far" pos="5 0 0"/>')
    text = text.replace("</mujoco>", '<equality><connect site1="s" site2="far"/></equality>'
                        "</mujoco>")
    path = write(tmp_path, "far.xml", text)
    with pytest.raises(AssemblyError):
        us.load(path, platform="b").assemble()
    assert main(["analyse", path]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("urdfscrew: error: ")


def test_without_the_mujoco_package(tmp_path, monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "mujoco", None)
    # an environment problem (exit 3 on the command line), naming the extra that installs it
    with pytest.raises(us.MissingDependency, match=r"needs mujoco.*'urdfscrew\[mjcf\]'"):
        us.load(write(tmp_path, "m.xml", TWO_HINGES.format(extra="")))


def test_a_urdf_named_xml_is_still_urdf(tmp_path, files):
    text = open(files["fivebar"][0]).read()
    assert us.load(write(tmp_path, "fivebar.xml", text)).reader == "urdfscrew"


def test_a_serial_arm_is_not_mounted(tmp_path, capsys):
    # MJCF draws its closures open, so a file with loops is mounted; a serial arm has no loop
    # to close, so there is nothing to mount and nothing to say about it.
    path = write(tmp_path, "arm.xml", TWO_HINGES.format(extra=""))
    mech = us.load(path, platform="b")
    assert not mech.loop_joints and not mech.needs_mounting
    assert mech.assemble().residual == 0.0 and mech.mounting is None
    assert main(["analyse", path, "--platform", "b"]) == 0
    assert "mounted" not in capsys.readouterr().out  # no "mounted: ... closes the loops"
