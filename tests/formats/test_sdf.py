"""The SDFormat reader: <sdf><model>, joints off the spanning tree as loop joints.

Fixtures are written here and in tests/sdf_fixtures.py from independent geometry. Expected
values are derived by hand:

- four-bar (below): planar Grübler 3 (4 − 1) − 2·4 = 1; spatial GK 6·3 − 5·4 = −2, so 3
  redundant closure equations;
- reader_fixtures' 5-bar (2 DOF, 1T1R, constraint order 4; mechanism 2, GK 1), Delta-like
  (3T, order 3; mechanism 9 with six idle rod spins, GK 9) and spherical 3-RRR (0T3R, order 3;
  mechanism 3, GK 1), derived in tests/formats/test_onshape.py;
- the bundled models written as SDF must give exactly the analysis of their urdfscrew files.

The hand-written four-bar, as Gazebo models draw them: each link frame at its bar's middle
along the bar, the pivots A = (0, 0), B = 0.2 (cos 60°, sin 60°), C = (0.45, 0.3),
D = (0.5, 0); joints D and A from the world, B from crank to coupler, C from coupler to
rocker (the spanning tree, depth first from the world in file order, reaches the rocker
through D first: C closes the loop); every joint pose is in its child's frame, at ∓ half the
bar along the bar's x axis; every axis is z.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pinocchio as pin
import pytest

import closed_chain_fixtures as ccf
import reader_fixtures as fx
import sdf_fixtures as sf
import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.errors import ModelError

A, B, C, D = (np.array(p) for p in ((0.0, 0.0), (0.1, 0.2 * math.sin(math.pi / 3)),
                                    (0.45, 0.3), (0.5, 0.0)))


def _bar(p, q):
    """(middle, yaw, length) of the bar from p to q."""
    d = q - p
    return tuple(map(float, (p + q) / 2)), math.atan2(d[1], d[0]), float(np.hypot(*d))


CRANK, COUPLER, ROCKER = _bar(A, B), _bar(B, C), _bar(D, C)


def _link(name, bar) -> str:
    (x, y), yaw, _ = bar
    return (f'<link name="{name}"><pose>{x!r} {y!r} 0 0 0 {yaw!r}</pose>'
            f"{sf.INERTIAL}</link>")


def _joint(name, parent, child, x, axis="<axis><xyz>0 0 1</xyz></axis>") -> str:
    return (f'<joint name="{name}" type="revolute"><parent>{parent}</parent><child>{child}'
            f"</child><pose>{x!r} 0 0 0 0 0</pose>{axis}</joint>")


def four_bar(version: str = "1.6", joint_b: str | None = None, joint_c: str | None = None,
             extra: str = "") -> str:
    return (f'<?xml version="1.0"?><sdf version="{version}"><model name="fourbar">'
            "<pose>0 0 0.04 0 0 0</pose>"
            + _link("crank", CRANK) + _link("coupler", COUPLER) + _link("rocker", ROCKER)
            + _joint("D", "world", "rocker", -ROCKER[2] / 2)
            + _joint("A", "world", "crank", -CRANK[2] / 2)
            + (joint_b or _joint("B", "crank", "coupler", -COUPLER[2] / 2))
            + (joint_c or _joint("C", "coupler", "rocker", ROCKER[2] / 2)) + extra
            + "</model></sdf>")


def write(tmp_path, text: str, name: str = "model.sdf") -> str:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return str(path)


def mobility(m: us.Mechanism) -> dict:
    return us.analyse(m, finite=False, actuators=[]).to_dict()["mobility"]


def summary(m: us.Mechanism) -> tuple:
    r = us.analyse(m, finite=False, actuators=[]).mobility
    return r.dof, r.motion_type, r.platform_constraint.order, r.mechanism, r.grubler_kutzbach


def one_line_error(capsys, path: str, *phrases: str, code: int = 1) -> None:
    with pytest.raises(ModelError, match=path.split("/")[-1]):
        us.load(path)
    assert main(["analyse", path, "--no-finite"]) == code
    err = capsys.readouterr().err
    assert err.startswith("urdfscrew: error: ") and err.count("\n") == 1, err
    for phrase in phrases:
        assert phrase in err, err


# -- the four-bar ------------------------------------------------------------------------
def test_four_bar_mobility_and_closure(tmp_path):
    m = us.load(write(tmp_path, four_bar()), platform="")
    assert m.reader == "sdf" and m.base == "world"
    (lj,) = m.loop_joints
    assert (lj.name, lj.type, lj.link1, lj.link2) == ("C", "revolute", "coupler", "rocker")
    # C seen from the coupler's middle, along the coupler: half its length on x; the joint
    # frame is the rocker's, turned by the rockers' yaw minus the coupler's about z.
    assert np.allclose(lj.xyz1, (COUPLER[2] / 2, 0, 0), atol=1e-15)
    assert np.allclose(lj.rpy1, (0, 0, ROCKER[1] - COUPLER[1]), atol=1e-15)
    assert np.allclose(lj.xyz2, (ROCKER[2] / 2, 0, 0), atol=1e-15)
    assert np.allclose(lj.axis, (0, 0, 1), atol=1e-15)
    mob = mobility(m)
    assert (mob["mechanism"], mob["grubler_kutzbach"], mob["redundant_constraints"]) == (1, -2, 3)
    # the world frame is the root: the model's <pose> lifts everything by 0.04
    pin.forwardKinematics(m.model, m.data, m.reference_q())
    pin.updateFramePlacements(m.model, m.data)
    crank = m.data.oMf[m.model.getFrameId("crank")].translation
    assert np.allclose(crank, (*CRANK[0], 0.04), atol=1e-15)


def test_a_joint_reached_from_its_child_keeps_its_sign(tmp_path):
    # B written from coupler (parent) to crank (child, pose in the crank frame: B is at +half
    # the crank). The tree reaches the crank first (through A), and the coupler only through
    # B's child side, so B is written crank -> coupler. SDF: the
    # child (crank) turns by +q about +z relative to the parent (coupler).
    joint_b = _joint("B", "coupler", "crank", CRANK[2] / 2)
    m = us.load(write(tmp_path, four_bar(joint_b=joint_b)), platform="")
    assert mobility(m)["mechanism"] == 1

    def crank_in_coupler(q):
        pin.forwardKinematics(m.model, m.data, q)
        pin.updateFramePlacements(m.model, m.data)
        r = m.data.oMf[m.model.getFrameId("coupler")].rotation.T \
            @ m.data.oMf[m.model.getFrameId("crank")].rotation
        return math.atan2(r[1, 0], r[0, 0])

    q = m.reference_q()
    before = crank_in_coupler(q)
    assert before == pytest.approx(CRANK[1] - COUPLER[1], abs=1e-14)
    m.set_joint_value(q, "B", 0.3)
    assert crank_in_coupler(q) == pytest.approx(before + 0.3, abs=1e-14)


def test_axis_frame_follows_the_version(tmp_path):
    # Joint C's frame turned by roll π/2 (its z is the world's −y): its axis, the world z,
    # is (0, 1, 0) in the joint frame. SDF 1.4 reads <axis> in the model frame: written there
    # as 0 0 1 it closes the four-bar; the same text read as SDF 1.6 (joint frame) is an axis
    # along the world's −y, across the other three, and the linkage locks (mobility 0).
    turned = (f'<joint name="C" type="revolute"><parent>coupler</parent><child>rocker</child>'
              f"<pose>{ROCKER[2] / 2!r} 0 0 {math.pi / 2!r} 0 0</pose>"
              "<axis><xyz>0 0 1</xyz></axis></joint>")
    old = us.load(write(tmp_path, four_bar("1.4", joint_c=turned), "old.sdf"), platform="")
    assert np.allclose(old.loop_joints[0].axis, (0, 1, 0), atol=1e-15)
    assert mobility(old)["mechanism"] == 1
    new = us.load(write(tmp_path, four_bar("1.6", joint_c=turned), "new.sdf"), platform="")
    assert mobility(new)["mechanism"] == 0
    # use_parent_model_frame (1.5, 1.6) and expressed_in="__model__" (1.7+) say "model frame"
    for version, axis in (("1.6", "<axis><xyz>0 0 1</xyz><use_parent_model_frame>1"
                                  "</use_parent_model_frame></axis>"),
                          ("1.9", '<axis><xyz expressed_in="__model__">0 0 1</xyz></axis>')):
        text = four_bar(version, joint_c=turned.replace("<axis><xyz>0 0 1</xyz></axis>", axis))
        m = us.load(write(tmp_path, text, f"m{version}.sdf"), platform="")
        assert mobility(m)["mechanism"] == 1


# -- the same mechanism in every format ------------------------------------------------------
@pytest.mark.parametrize(("model", "hand"), [
    ("fivebar", (2, 1, 1)), ("rdelta", (3, 3, 0)), ("agileeye", (3, 0, 3)),
    ("3rps", (3, 1, 2)), ("3upu", None), ("fourbar", None)])
def test_same_mechanism_same_analysis(tmp_path, model, hand):
    ours = us.load(model)
    sdf = us.load(write(tmp_path, sf.sdf_from_urdf(ccf.rendered(model))), platform=ours.platform
                  or "")
    assert sdf.reader == "sdf"
    # depth first in file order: the URDF's own tree, its loop joints the SDF's loops
    assert [lj.name for lj in sdf.loop_joints] == [lj.name for lj in ours.loop_joints]
    got = mobility(sdf)
    assert got == mobility(ours)
    if hand is not None:
        nt, nr = got["translations"], got["rotations"]
        assert (nt + nr, nt, nr) == hand
    if model == "fourbar":
        assert got["mechanism"] == 1


@pytest.mark.parametrize(("make", "expected"), [
    (fx.five_bar, (2, "1T1R", 4, 2, 1)),
    (fx.delta, (3, "3T0R", 3, 9, 9)),
    (fx.spherical_3rrr, (3, "0T3R", 3, 3, 1)),
])
@pytest.mark.parametrize("variant", ["plain", "reversed", "relative_to", "world", "sdf1.4"])
def test_closed_chains_with_ball_joints(tmp_path, make, expected, variant):
    mech = make()
    kw = {"reversed": {"swap": [j.name for j in mech.joints][1::2]},
          "relative_to": {"relative": True}, "world": {"world": True},
          "sdf1.4": {"version": "1.4"}}.get(variant, {})
    text = sf.mech_sdf(mech, **kw)
    m = us.load(write(tmp_path, text), platform=mech.platform)
    assert summary(m) == expected
    assert m.base == ("world" if variant == "world" else "base")
    if variant == "plain":   # the urdfscrew twin (drawn open, mounted) agrees
        ref = tmp_path / "ref.urdf"
        ref.write_text(fx.urdfscrew_text(mech))
        assert summary(us.load(str(ref))) == expected


def test_nested_models(tmp_path):
    # The Delta-like with each leg (arm and two rods) in its own nested model, turned and
    # shifted: link poses are in the nested model's frame, names scoped leg<i>::...
    mech = fx.delta()
    legs = {f"leg{i}": ([f"arm{i}", f"rod{i}1", f"rod{i}2"],
                        sf.tf((0.1 * i, -0.05, 0.2), (0.3, 0.2 * i, -0.7))) for i in (1, 2, 3)}
    m = us.load(write(tmp_path, sf.mech_sdf(mech, nested=legs)), platform="platform")
    assert "leg2::rod21" in m.description.links
    assert {"leg1::top11_X", "mot1"} <= set(m.joint_names)
    assert summary(m) == (3, "3T0R", 3, 9, 9)


# -- includes -------------------------------------------------------------------------------
def _leg_model(name: str = "leg") -> str:
    """A one-link model with a revolute from its canonical link: a crank of the four-bar."""
    return (f'<?xml version="1.0"?><sdf version="1.7"><model name="{name}">'
            '<link name="base"/>' + _link("crank", CRANK)
            + _joint("A", "base", "crank", -CRANK[2] / 2) + "</model></sdf>")


def _host(uri: str, pose: str = "") -> str:
    """The four-bar with its ground and crank included as model ``g``."""
    return ('<?xml version="1.0"?><sdf version="1.7"><model name="host"'
            ' canonical_link="g::base">'
            f"<include><uri>{uri}</uri><name>g</name>{pose}</include>"
            + _link("coupler", COUPLER) + _link("rocker", ROCKER)
            + _joint("B", "g::crank", "coupler", -COUPLER[2] / 2)
            + _joint("C", "coupler", "rocker", ROCKER[2] / 2)
            + _joint("D", "g::base", "rocker", -ROCKER[2] / 2) + "</model></sdf>")


def test_include_from_the_files_folder(tmp_path):
    write(tmp_path, _leg_model(), "leg/model.sdf")
    write(tmp_path, "<model><sdf version='1.7'>model.sdf</sdf></model>", "leg/model.config")
    m = us.load(write(tmp_path, _host("model://leg"), "host.sdf"), platform="")
    assert {"g::base", "g::crank", "coupler"} <= set(m.description.links)
    assert m.base == "g::base"   # the canonical link
    assert mobility(m)["mechanism"] == 1


def test_include_from_the_resource_path_with_a_pose(tmp_path, monkeypatch):
    # The included model is drawn 1 m along x; the include's <pose> puts it back at the origin.
    far = _leg_model().replace('<model name="leg">', '<model name="leg"><pose>1 0 0 0 0 0</pose>')
    write(tmp_path / "lib", far, "leg/model.sdf")
    monkeypatch.setenv("GZ_SIM_RESOURCE_PATH", str(tmp_path / "nowhere") + ":"
                       + str(tmp_path / "lib"))
    host = write(tmp_path / "work", _host("model://leg", "<pose>0 0 0 0 0 0</pose>"), "h.sdf")
    m = us.load(host, platform="")
    assert mobility(m)["mechanism"] == 1
    # B's frame (fixed in the coupler, at B) seen from the crank's middle: half the crank on x
    assert np.allclose(m.description.joint("B").xyz, (CRANK[2] / 2, 0, 0), atol=1e-15)
    # Without the include's pose the crank sits 1 m further along x: B is then seen at
    # (half the crank, 0, 0) − Rz(−60°) (1, 0, 0) = (half − 0.5, sin 60°, 0) from it.
    moved = us.load(write(tmp_path / "work", _host("model://leg"), "h2.sdf"), platform="")
    assert np.allclose(moved.description.joint("B").xyz,
                       (CRANK[2] / 2 - 0.5, math.sin(math.pi / 3), 0), atol=1e-14)
    monkeypatch.delenv("GZ_SIM_RESOURCE_PATH")
    monkeypatch.setenv("SDF_PATH", str(tmp_path / "lib"))
    assert us.load(host, platform="").reader == "sdf"


def test_include_cannot_leave_the_folders(tmp_path, capsys):
    # model.config names a file outside every folder read: refused, though it exists
    write(tmp_path, _leg_model(), "outside/secret.sdf")
    write(tmp_path / "proj", "<model><sdf version='1.7'>../../outside/secret.sdf</sdf></model>",
          "leg/model.config")
    host = write(tmp_path / "proj", _host("model://leg"), "host.sdf")
    one_line_error(capsys, host, "<include> of 'model://leg': no such model in the folders read",
                   "GZ_SIM_RESOURCE_PATH")
    for uri in ("../outside/secret.sdf", f"file://{tmp_path}/outside/secret.sdf"):
        host = write(tmp_path / "proj", _host(uri), "host.sdf")
        one_line_error(capsys, host, f"<include> of '{uri}': no such model")


def test_include_errors(tmp_path, capsys):
    host = write(tmp_path, _host("model://nope"), "host.sdf")
    one_line_error(capsys, host, "<include> of 'model://nope': no such model in the folders read")
    host = write(tmp_path, _host("https://fuel.gazebosim.org/1.0/x/models/leg"), "web.sdf")
    one_line_error(capsys, host, "only local files are read")
    write(tmp_path, _host("model://loop"), "loop/model.sdf")   # includes itself
    host = write(tmp_path, _host("model://loop"), "self.sdf")
    one_line_error(capsys, host, "includes itself")


# -- static models, screws, Drake closures ----------------------------------------------------
def test_static_nested_model_is_the_base(tmp_path):
    # The ground pivots as a static nested model: its link is welded to the world.
    ground = ('<model name="ground"><static>true</static><link name="frame"/>'
              '<joint name="inside" type="revolute"><parent>frame</parent><child>frame2</child>'
              '</joint><link name="frame2"/></model>')
    text = four_bar().replace("<parent>world</parent>", "<parent>ground::frame</parent>")
    m = us.load(write(tmp_path, text.replace("</model></sdf>", ground + "</model></sdf>")),
                platform="")
    assert m.base == "world"
    assert mobility(m)["mechanism"] == 1
    assert any("joint 'ground::inside' joins links fixed to the world" in w for w in m.warnings)


@pytest.mark.parametrize(("pitch", "per_rad"), [
    ("<screw_thread_pitch>0.01</screw_thread_pitch>", 0.01 / (2 * math.pi)),   # m per turn
    ("<thread_pitch>-200</thread_pitch>", 1 / 200),    # rad per m, positive = left-handed
    ("<thread_pitch>200</thread_pitch><screw_thread_pitch>-0.02</screw_thread_pitch>",
     -0.02 / (2 * math.pi)),                           # the newer element wins
])
def test_screw_joint_pitch(tmp_path, pitch, per_rad):
    text = ('<sdf version="1.10"><model name="jack"><link name="base"/><link name="nut">'
            '<pose>0 0 0.1 0 0 0</pose></link><joint name="H" type="screw"><parent>base'
            f"</parent><child>nut</child><axis><xyz>0 0 1</xyz></axis>{pitch}</joint>"
            "</model></sdf>")
    m = us.load(write(tmp_path, text), platform="nut")
    assert m.mimic == {"H__slide": ("H", pytest.approx(per_rad), 0.0)}
    q = m.reference_q()
    m.set_joint_value(q, "H", 2 * math.pi)
    q = m.apply_mimic(q)
    pin.forwardKinematics(m.model, m.data, q)
    pin.updateFramePlacements(m.model, m.data)
    nut = m.data.oMf[m.model.getFrameId("nut")]
    assert nut.translation == pytest.approx((0, 0, 0.1 + 2 * math.pi * per_rad), abs=1e-14)
    assert np.allclose(nut.rotation, np.eye(3), atol=1e-14)   # a whole turn


def test_a_screw_on_a_loop_stays_in_the_tree(tmp_path):
    # C as a screw: depth first, C would close the loop (the rocker is reached through D);
    # a screw joint can only be a tree joint, so the loop is closed at B instead.
    screw = ('<joint name="C" type="screw"><parent>coupler</parent><child>rocker</child>'
             f"<pose>{ROCKER[2] / 2!r} 0 0 0 0 0</pose><axis><xyz>0 0 1</xyz></axis></joint>")
    m = us.load(write(tmp_path, four_bar("1.10", joint_c=screw)), platform="")
    assert [lj.name for lj in m.loop_joints] == ["B"]
    assert m.mimic["C__slide"][0] == "C"


def test_drake_ball_constraint_closes_the_five_bar(tmp_path):
    # The 5-bar's point closure as Drake writes it: a ball constraint, not a joint.
    mech = fx.five_bar()
    text = sf.mech_sdf(mech)
    start = text.index('<joint name="coupler"')
    end = text.index("</joint>", start) + len("</joint>")
    x1, _ = mech.local("dist1", mech.closures[0].frame)
    x1 = np.linalg.inv(sf.OFFSET) @ np.append(x1, 1.0)
    x2 = np.linalg.inv(sf.OFFSET) @ np.append(mech.local("dist2", mech.closures[0].frame)[0], 1)
    ball = ("<drake:ball_constraint><drake:ball_constraint_body_A>dist1"
            "</drake:ball_constraint_body_A><drake:ball_constraint_body_B>dist2"
            f"</drake:ball_constraint_body_B><drake:ball_constraint_p_AP>{sf.xyz(x1[:3])}"
            f"</drake:ball_constraint_p_AP><drake:ball_constraint_p_BQ>{sf.xyz(x2[:3])}"
            "</drake:ball_constraint_p_BQ></drake:ball_constraint>")
    text = (text[:start] + ball + text[end:]).replace(
        "<sdf ", '<sdf xmlns:drake="http://drake.mit.edu" ')
    m = us.load(write(tmp_path, text), platform=mech.platform)
    assert [(lj.type, lj.link1, lj.link2) for lj in m.loop_joints] == [
        ("spherical", "dist1", "dist2")]
    assert summary(m) == (2, "1T1R", 4, 2, 1)


# -- the command line -------------------------------------------------------------------------
def test_cli_platform_json_and_convert(tmp_path, capsys):
    path = write(tmp_path, four_bar())
    assert main(["analyse", path, "--platform", "coupler", "--actuators", "A", "--no-finite",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reader"] == "sdf" and data["mobility"]["mechanism"] == 1
    assert data["mobility"]["translations"] + data["mobility"]["rotations"] == 1
    out = tmp_path / "converted.urdf"
    assert main(["convert", path, str(out)]) == 0
    capsys.readouterr()
    back = us.load(str(out), platform="coupler")
    assert back.reader == "urdfscrew"
    assert mobility(back) == mobility(us.load(path, platform="coupler"))


# -- bad inputs -------------------------------------------------------------------------------
BAD = {
    "gearbox": (four_bar(joint_c='<joint name="C" type="gearbox"><parent>coupler</parent>'
                                 "<child>rocker</child></joint>"),
                ("joint 'C' has type 'gearbox'", "urdfscrew reads no such coupling")),
    "unknown-type": (four_bar(joint_c='<joint name="C" type="hinge"><parent>coupler</parent>'
                                      "<child>rocker</child></joint>"),
                     ("joint 'C' has type 'hinge'", "the SDF joint types read are revolute")),
    "missing-link": (four_bar(joint_c=_joint("C", "coupler", "nope", 0.1)),
                     ("model 'fourbar': no link or frame named 'nope'", "links are: crank")),
    "screw-loop": ('<sdf version="1.10"><model name="twin"><link name="base"/><link name="a"/>'
                   + "".join(f'<joint name="{n}" type="screw"><parent>base</parent><child>a'
                             "</child></joint>" for n in ("H1", "H2")) + "</model></sdf>",
                   ("joint 'H2' (screw) closes a loop", "can only be a tree joint",
                    "no other joint of the loop can close it")),
    "revolute2-loop": ('<sdf version="1.10"><model name="twin"><link name="base"/>'
                       '<link name="a"/>' + "".join(
                           f'<joint name="{n}" type="revolute2"><parent>base</parent><child>a'
                           "</child><axis><xyz>1 0 0</xyz></axis><axis2><xyz>1 1 0</xyz></axis2>"
                           "</joint>" for n in ("U1", "U2")) + "</model></sdf>",
                       ("joint 'U2' (revolute2) closes a loop", "not perpendicular")),
    "free-body": (four_bar(extra='<link name="loose"/>'),
                  ("link 'loose' is joined to the base 'world' by no chain of joints",)),
    "world-file": ('<sdf version="1.7"><world name="w"><include><uri>model://x</uri></include>'
                   "</world></sdf>", ("the file holds a <world>",)),
    "two-models": ('<sdf version="1.7"><model name="a"/><model name="b"/></sdf>',
                   ("expected one <model> under <sdf>, found 2",)),
    "static": (four_bar().replace("<pose>0 0 0.04", "<static>1</static><pose>0 0 0.04"),
               ("model 'fourbar' is <static>: nothing in it moves",)),
    "relative-cycle": (four_bar("1.9", extra='<frame name="f1"><pose relative_to="f2"/></frame>'
                                             '<frame name="f2"><pose relative_to="f1"/></frame>'
                                             '<link name="l"><pose relative_to="f1"/></link>'
                                             '<joint name="E" type="fixed"><parent>rocker'
                                             "</parent><child>l</child></joint>"),
                       ("relative to each other in a cycle",)),
    "duplicate-name": (four_bar("1.9", extra='<frame name="crank"/>'),
                       ("the name 'crank' is used twice",)),
    "bad-pose": (four_bar(joint_c=_joint("C", "coupler", "rocker", 0.1).replace(
        " 0 0 0 0 0</pose>", " 0 0</pose>")), ("joint 'C' <pose>", "must have 6 numbers")),
    "placement-frame": (four_bar().replace('<model name="fourbar">',
                                           '<model name="fourbar" placement_frame="crank">'),
                        ("placement_frame is not read",)),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_one_line_exit_1(tmp_path, capsys, case):
    text, phrases = BAD[case]
    one_line_error(capsys, write(tmp_path, text), *phrases)


def slider_crank_sdf(slide_first: bool) -> str:
    """An in-line slider-crank: crank a = 0.1 about z at the origin, drawn at 60°; coupler
    b = 0.3 from the crank tip (0.05, 0.1·sin 60°) to the slider pin on the x axis at
    x₀ = 0.05 + √(0.3² − 0.0075) = 0.3372281323; the slider on a prismatic joint along x
    from the world. Its joints are ordered so that the spanning tree (depth first from the
    world, in file order) cuts the loop at the slide (last) or at the crank (slide first)."""
    h = 0.1 * math.sin(math.pi / 3)
    x0 = 0.05 + math.sqrt(0.3 ** 2 - h ** 2)
    links = (f'<link name="crank"/><link name="coupler"><pose>0.05 {h!r} 0 0 0 0</pose></link>'
             f'<link name="slider"><pose>{x0!r} 0 0 0 0 0</pose></link>')
    lim = "<limit><lower>-3</lower><upper>3</upper></limit>"
    crank = (f'<joint name="crank_joint" type="revolute"><parent>world</parent><child>crank'
             f"</child><axis><xyz>0 0 1</xyz>{lim}</axis></joint>")
    slide = (f'<joint name="slide" type="prismatic"><parent>world</parent><child>slider'
             f"</child><axis><xyz>1 0 0</xyz>{lim}</axis></joint>")
    pins = "".join(f'<joint name="{n}" type="revolute"><parent>{p}</parent><child>{c}</child>'
                   "<axis><xyz>0 0 1</xyz></axis></joint>"
                   for n, p, c in (("pin_a", "crank", "coupler"), ("pin_b", "coupler", "slider")))
    joints = slide + pins + crank if slide_first else crank + pins + slide
    return f'<sdf version="1.9"><model name="slider_crank">{links}{joints}</model></sdf>'


def test_an_actuated_loop_joint_is_refused_with_how_to_cut_the_loop_elsewhere(tmp_path, capsys):
    # The slide written last closes the loop: not a joint the tree holds, so it cannot be an
    # actuator. The one-line usage error says how to make it one in an SDF file.
    path = write(tmp_path, slider_crank_sdf(slide_first=False))
    assert main(["sweep", path, "--actuators", "slide", "--from-actuators", "0",
                 "--to-actuators", "0.05", "--steps", "4"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "actuator 'slide' is a loop joint" in err and "write 'slide' before" in err


def test_the_slide_written_first_is_actuated_and_meets_the_dead_centre(tmp_path, capsys):
    # Written first, the slide is a tree joint and the crank joint closes the loop. Driving the
    # slider out from x₀ meets the dead centre where crank and coupler line up: x = a + b = 0.4,
    # slide = 0.4 − x₀; there, with the slide locked, the coupler turns about the slider pin
    # (0.4, 0, 0): a DKS, after which the samples cannot be assembled.
    h = 0.1 * math.sin(math.pi / 3)
    x0 = 0.05 + math.sqrt(0.3 ** 2 - h ** 2)
    path = write(tmp_path, slider_crank_sdf(slide_first=True))
    assert main(["sweep", path, "--actuators", "slide", "--from-actuators", "0",
                 "--to-actuators", "0.07", "--steps", "40", "--json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    dks = [e for e in doc["events"] if e["kind"] == "DKS"]
    assert len(dks) == 1
    assert dks[0]["coordinate"] == pytest.approx(0.4 - x0, abs=1e-8)  # the path's slide value
    (motion,) = dks[0]["motions"]
    assert motion["kind"] == "line"
    assert np.allclose(motion["point"], (0.4, 0.0, 0.0), atol=1e-8)
    assert np.allclose(np.abs(motion["direction"]), (0.0, 0.0, 1.0), atol=1e-8)
