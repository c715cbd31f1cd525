"""Tests of urdfscrew.mechanism.loading: ``us.load`` from names and files, errors, serial robots."""

from __future__ import annotations

import io
import logging
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

import urdfscrew as us
from urdf_builders import joint, link, loop_joint, robot
from urdfscrew.formats.models import bundled_model_names, example_robot_data_robots

needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")

# From the model READMEs: Pinocchio nq, platform link, actuators, loop joints (name: type).
README = {
    "3prrr": (10, "platform", ("P1", "P2", "P3"),
              {"R2_platform": "revolute", "R3_platform": "revolute"}),
    "3prs": (9, "platform", ("P1", "P2", "P3"), {"S2": "spherical", "S3": "spherical"}),
    "agileeye": (7, "platform", ("R1_base", "R2_base", "R3_base"),
                 {"R2_platform": "revolute", "R3_platform": "revolute"}),
    "fivebar": (4, "platform", ("R1_base", "R2_base"), {"R2_platform": "revolute"}),
    "3rps": (9, "platform", ("P1", "P2", "P3"), {"S2": "spherical", "S3": "spherical"}),
    "3upu": (11, "platform", ("P1", "P2", "P3"), {"Up2": "universal", "Up3": "universal"}),
    "rdelta": (16, "platform", ("limb1_R1", "limb2_R1", "limb3_R1"),
               {"limb1_R7": "revolute", "limb2_R7": "revolute", "limb2_R3": "revolute",
                "limb3_R7": "revolute", "limb3_R3": "revolute"}),
    "3rrr": (7, "platform", ("R1_base", "R2_base", "R3_base"),
             {"R2_platform": "revolute", "R3_platform": "revolute"}),
    "3rpr": (7, "platform", ("R1_base", "R2_base", "R3_base"),
             {"R2_platform": "revolute", "R3_platform": "revolute"}),
    "6ups": (21, "platform", tuple(f"P{j}" for j in range(1, 7)),
             {f"S{j}": "spherical" for j in range(2, 7)}),
    "fourbar": (3, None, ("RA",), {"RD": "revolute"}),
    "parallelogram": (3, None, ("RA",), {"RD": "revolute"}),
}


def test_readme_table_covers_every_bundled_model():
    assert sorted(README) == bundled_model_names()


@pytest.mark.parametrize("name", sorted(README))
def test_bundled_model_loads_as_described(name):
    nq, platform, actuators, loops = README[name]
    mech = us.load(name)
    assert isinstance(mech, us.Mechanism)
    assert mech.name == name
    assert mech.model.nq == nq
    assert mech.base == mech.description.base
    assert mech.platform == platform
    assert mech.actuators == actuators
    assert {lj.name: lj.type for lj in mech.loop_joints} == loops


def test_readme_joint_orders():
    assert us.load("3rps").joint_names == ["R1", "P1", "S1_x", "S1_y", "S1_z", "R2", "P2",
                                           "R3", "P3"]
    assert us.load("rdelta").joint_names == (
        "limb1_R1 limb1_R2 limb1_R4 limb1_R6 limb1_R3 limb1_R5 limb2_R1 limb2_R2"
        " limb2_R4 limb2_R6 limb2_R5 limb3_R1 limb3_R2 limb3_R4 limb3_R6 limb3_R5").split()


def test_actuation_argument_switches_actuators():
    assert us.load("3rps", args={"actuation": "R"}).actuators == ("R1", "R2", "R3")
    assert us.load("3rpr", args={"actuation": "P"}).actuators == ("P1", "P2", "P3")


def test_args_change_the_geometry():
    # 3rps: the platform is at (0, 0, h) at q = 0 (README); numbers are passed as strings.
    mech = us.load("3rps", args={"h": 0.5})
    assert mech.description.args == {"h": "0.5"}
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, mech.reference_q())
    np.testing.assert_allclose(data.oMf[mech.model.getFrameId("platform")].translation,
                               [0, 0, 0.5], atol=1e-12)


def test_args_must_be_a_mapping():
    with pytest.raises(us.UsageError, match="args must be a mapping"):
        us.load("3rps", args=["h:=0.5"])


def test_load_plain_urdf_file(tmp_path):
    p = tmp_path / "arm.urdf"
    p.write_text(robot(link("base"), link("a"), joint("J", "revolute", "base", "a")))
    mech = us.load(str(p))
    assert mech.joint_names == ["J"]
    assert mech.platform == "a"  # the only movable leaf


def test_args_for_plain_urdf_refused(tmp_path):
    p = tmp_path / "arm.urdf"
    p.write_text(robot(link("base"), link("a"), joint("J", "revolute", "base", "a")))
    with pytest.raises(us.UsageError, match="args were given but the model is not a .xacro"):
        us.load(str(p), args={"h": 1})


# -- bad files ----------------------------------------------------------------------------------
def test_file_missing(tmp_path):
    with pytest.raises(us.ModelError, match=r"nothere\.urdf: no such file"):
        us.load(str(tmp_path / "nothere.urdf"))


def test_directory(tmp_path):
    with pytest.raises(us.ModelError, match="is a directory"):
        us.load(str(tmp_path))


def test_malformed_xml_file(tmp_path):
    p = tmp_path / "bad.urdf"
    p.write_text('<robot name="r"><link name="a"><link></robot>')
    with pytest.raises(us.ModelError, match=r"bad\.urdf: malformed XML"):
        us.load(str(p))


def test_empty_file(tmp_path):
    p = tmp_path / "empty.urdf"
    p.write_text("")
    with pytest.raises(us.ModelError, match=r"empty\.urdf: the file is empty"):
        us.load(str(p))


def test_binary_garbage_file(tmp_path):
    p = tmp_path / "garbage.urdf"
    p.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(us.ModelError, match=r"garbage\.urdf: not a text file"):
        us.load(str(p))


def test_wrong_root_file(tmp_path):
    p = tmp_path / "world.urdf"
    p.write_text("<world/>")
    with pytest.raises(us.ModelError, match=r"root element is <world>; expected <robot>"):
        us.load(str(p))


XNS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'


def xacro_file(tmp_path, body: str):
    p = tmp_path / "m.urdf.xacro"
    p.write_text(f'<robot name="r" {XNS}>{body}</robot>')
    return p


def test_xacro_syntax_error(tmp_path):
    # our contract: the file, "xacro error: ", one line (the rest is xacro's or expat's text)
    p = xacro_file(tmp_path, '<link name="a"><joint></link>')
    with pytest.raises(us.ModelError) as info:
        us.load(str(p), args={})
    assert str(info.value).startswith(f"{p}: xacro error: ") and "\n" not in str(info.value)


def test_xacro_undefined_property(tmp_path):
    p = xacro_file(tmp_path, '<link name="${undefined_thing}"/>')
    with pytest.raises(us.ModelError) as info:
        us.load(str(p), args={})
    msg = str(info.value)
    assert msg.startswith(f"{p}: xacro error: ") and "\n" not in msg
    assert "undefined_thing" in msg  # the property the file names


def test_xacro_missing_arg(tmp_path):
    p = xacro_file(tmp_path, '<link name="$(arg size)"/>')
    with pytest.raises(us.ModelError,
                       match="undefined xacro argument 'size': pass it as size:=VALUE"):
        us.load(str(p), args={"other": "1"})
    # Given, it renders and loads.
    assert us.load(str(p), args={"size": "base"}).description.links == ("base",)


def test_xacro_find_unknown_package(tmp_path):
    p = xacro_file(tmp_path, '<link name="$(find unknownpkg)/x"/>')
    with pytest.raises(us.ModelError, match=r"\$\(find unknownpkg\): unknown package"):
        us.load(str(p), args={})


def test_xacro_with_invalid_mechanism_is_checked_after_rendering(tmp_path):
    p = xacro_file(tmp_path, '<xacro:arg name="b" default="ground"/>'
                   + link("base") + '<mechanism base="$(arg b)"/>')
    with pytest.raises(us.ModelError, match="<mechanism> base link 'ground' does not exist"):
        us.load(str(p))
    assert us.load(str(p), args={"b": "base"}).base == "base"


# -- serial robots ------------------------------------------------------------------------------
@needs_erd
def test_ur5_is_a_one_limb_mechanism():
    mech = us.load("ur5")
    assert mech.platform == "tool0"
    assert mech.loop_joints == () and mech.actuators == ()
    assert mech.model.nq == 6
    (limb,) = mech.limbs
    assert limb.joints == ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                           "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
    assert limb.internal_loops == 0
    assert mech.graph.appendages == ()


@needs_erd
def test_panda_is_a_one_limb_mechanism_with_a_mimic_finger():
    mech = us.load("panda")
    assert mech.platform == "panda_hand"
    (limb,) = mech.limbs
    assert limb.joints == tuple(f"panda_joint{k}" for k in range(1, 8))
    # The URDF: panda_finger_joint2 mimics panda_finger_joint1 (multiplier 1, offset 0).
    assert mech.mimic == {"panda_finger_joint2": ("panda_finger_joint1", 1.0, 0.0)}
    assert "panda_finger_joint2" not in mech.free_joints
    q = mech.reference_q()
    mech.set_joint_value(q, "panda_finger_joint1", 0.03)
    mech.apply_mimic(q)
    assert mech.joint_value(q, "panda_finger_joint2") == pytest.approx(0.03)
    conf = mech.assemble(q=q)
    assert mech.joint_value(conf.q, "panda_finger_joint2") == pytest.approx(0.03)


# -- the extension elements are invisible to Pinocchio and yourdfpy ------------------------------
EXTENSIONS = ("mechanism", "loop_joint", "actuator")


def _strip(text: str) -> str:
    root = ET.fromstring(text)
    for tag in EXTENSIONS:
        for el in root.findall(tag):
            root.remove(el)
    return ET.tostring(root, encoding="unicode")


def _yourdfpy(text: str) -> tuple[yourdfpy.URDF, list[str]]:
    """yourdfpy's model of ``text`` and the warnings it logged meanwhile."""
    records: list[logging.LogRecord] = []

    class Rec(logging.Handler):
        def emit(self, record):
            records.append(record)

    h = Rec(level=logging.WARNING)
    logging.getLogger("yourdfpy").addHandler(h)
    try:
        urdf = yourdfpy.URDF.load(io.BytesIO(text.encode()), load_meshes=False,
                                  build_scene_graph=True)
    finally:
        logging.getLogger("yourdfpy").removeHandler(h)
    assert urdf.validate()
    return urdf, [r.getMessage() for r in records]


@pytest.mark.parametrize("name", ["3rps", "rdelta"])
def test_extension_elements_are_ignored_by_pinocchio_and_yourdfpy(name):
    text = us.load(name).description.urdf
    root = ET.fromstring(text)
    assert all(root.findall(tag) for tag in EXTENSIONS)
    plain = _strip(text)

    m_ext, m_plain = pin.buildModelFromXML(text), pin.buildModelFromXML(plain)
    assert list(m_ext.names) == list(m_plain.names)
    assert [f.name for f in m_ext.frames] == [f.name for f in m_plain.frames]
    rng = np.random.default_rng(7)
    q = rng.uniform(-0.3, 0.3, m_ext.nq)
    d_ext, d_plain = m_ext.createData(), m_plain.createData()
    pin.framesForwardKinematics(m_ext, d_ext, q)
    pin.framesForwardKinematics(m_plain, d_plain, q)
    for a, b in zip(d_ext.oMf, d_plain.oMf, strict=True):
        np.testing.assert_allclose(a.homogeneous, b.homogeneous, atol=1e-14)

    (u_ext, w_ext), (u_plain, w_plain) = _yourdfpy(text), _yourdfpy(plain)
    # Our elements add no warning (whatever a yourdfpy release warns about in plain URDF).
    assert w_ext == w_plain
    assert sorted(u_ext.link_map) == sorted(u_plain.link_map)
    assert sorted(u_ext.joint_map) == sorted(u_plain.joint_map)
    loop_names = {el.get("name") for el in root.findall("loop_joint")}
    assert not loop_names & set(u_ext.joint_map)
    # yourdfpy's forward kinematics agrees with Pinocchio's at the same joint values.
    cfg = {m_ext.names[j]: q[m_ext.joints[j].idx_q] for j in range(1, m_ext.njoints)}
    u_ext.update_cfg(cfg)
    base = root.find("mechanism").get("base")
    for ln in u_ext.link_map:
        np.testing.assert_allclose(u_ext.get_transform(ln, base),
                                   d_ext.oMf[m_ext.getFrameId(ln)].homogeneous, atol=1e-12,
                                   err_msg=ln)


def test_loop_joint_in_a_user_file_does_not_reach_pinocchio(tmp_path):
    p = tmp_path / "m.urdf"
    p.write_text(robot(link("base"), link("a"), joint("J", "revolute", "base", "a"),
                       loop_joint("S", "spherical", "a", "base"), '<mechanism base="base"/>'))
    mech = us.load(str(p))
    assert mech.joint_names == ["J"]
    assert [lj.name for lj in mech.loop_joints] == ["S"]
