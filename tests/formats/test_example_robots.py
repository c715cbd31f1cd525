"""Every robot example-robot-data ships can be named (urdfscrew.formats.example_robots).

The naming rule (the module docstring) is checked on a folder laid out like
example-robot-data's, written here, with the names worked out by hand from the rule; then every
robot of the installed package is loaded (loaded only, not analysed): each loads, or fails with
one line of our own (a ModelError naming the robot).
"""

from __future__ import annotations

import json

import pytest

import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.formats.example_robots import (
    LOADER_NAMES,
    example_robot_data_robots,
    example_robots,
    robot_name,
    robots_in,
)
from urdfscrew.formats.models import model_names, resolve_model

ROBOTS = example_robots()
needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")
LINK = '<robot name="r"><link name="a"/></robot>'


@pytest.mark.parametrize(("stem", "name"), [
    ("ur5_robot", "ur5"),                                  # _robot dropped
    ("ur5_joint_limited_robot", "ur5_limited"),            # _joint_limited_robot -> _limited
    ("anymal-kinova", "anymal_kinova"),                    # '-' -> '_'
    ("alexander_v1.lowerBodyOnly", "alexander_v1_lowerbodyonly"),   # '.' -> '_', lower case
    ("TwoDofs", "twodofs"),
    ("solo12", "solo12"),
    ("_robot", "_robot"),                                  # nothing would be left
])
def test_robot_name_rule(stem, name):
    assert robot_name(stem) == name


def test_names_of_a_robots_folder(tmp_path):
    files = {
        "ur_description/urdf/ur5_robot.urdf": LINK,
        "ur_description/urdf/ur5_joint_limited_robot.urdf": LINK,
        "ur_description/urdf/ur3.urdf": '<robot name="empty"></robot>',    # no link: not a robot
        "ur_description/srdf/ur5.srdf": LINK,                               # SRDF: not a robot
        "hector_description/robots/quadrotor_base.urdf.xacro": LINK,        # xacro: not a robot
        "hector_description/robots/quadrotor_base.urdf": LINK,
        "anymal_b_simple_description/robots/anymal.urdf": LINK,             # the same stem twice
        "anymal_c_simple_description/urdf/anymal.urdf": LINK,
        "talos_data/robots/talos_reduced.urdf": LINK,
        "cassie_description/robots/cassie_v2.sdf": '<sdf><model><link name="a"/></model></sdf>',
    }
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    robots = dict(robots_in(str(tmp_path)))
    own = {"ur5": "ur_description/urdf/ur5_robot.urdf",
           "ur5_limited": "ur_description/urdf/ur5_joint_limited_robot.urdf",
           "quadrotor_base": "hector_description/robots/quadrotor_base.urdf",
           "anymal_b": "anymal_b_simple_description/robots/anymal.urdf",
           "anymal_c": "anymal_c_simple_description/urdf/anymal.urdf",
           "talos_reduced": "talos_data/robots/talos_reduced.urdf",
           "cassie_v2": "cassie_description/robots/cassie_v2.sdf"}
    # example-robot-data's loader names for files that are here (and only those)
    aliases = {"anymal": "anymal_b", "hector": "quadrotor_base", "talos": "talos_reduced"}
    assert set(robots) == set(own) | set(aliases)
    for name, rel in own.items():
        assert robots[name].path == rel and robots[name].alias_of is None
    for alias, name in aliases.items():
        assert robots[alias].path == own[name] and robots[alias].alias_of == name
    assert robots["ur5"].platform == "tool0" and robots["ur5_limited"].platform == "tool0"
    assert robots["cassie_v2"].is_sdf and robots["anymal_b"].platform is None


@needs_erd
def test_the_loader_names_point_at_files_that_exist():
    robots = example_robot_data_robots()
    for alias, rel in LOADER_NAMES.items():
        assert (robots / rel).is_file(), alias


@needs_erd
def test_the_robots_the_issue_names_can_be_named():
    names = model_names()
    for name in ("ur3", "ur5", "ur10", "panda", "solo12", "talos", "cassie", "cassie_v2"):
        assert names[name].startswith("example-robot-data ("), name
    assert resolve_model("talos").path.name == "talos_reduced.urdf"
    assert resolve_model("cassie_v2").path.suffix == ".sdf"


@needs_erd
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_every_robot_loads_or_fails_in_one_line(name):
    try:
        mech = us.load(name)
    except us.ModelError as exc:
        message = str(exc)
        assert message.startswith(f"{name}: ") and "\n" not in message
        return
    assert mech.model.nq >= 0 and mech.name


@needs_erd
def test_at_least_twenty_robots_load():
    loaded = 0
    for name in sorted(ROBOTS)[::3]:  # a third of them, spread over the list
        try:
            us.load(name)
            loaded += 1
        except us.ModelError:
            pass
    assert len(ROBOTS) >= 60 and loaded >= 20


@needs_erd
def test_models_lists_every_robot_with_its_loops(capsys):
    assert main(["models", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(ROBOTS) <= set(doc["models"])
    # cassie_v2.sdf has 23 links and 26 joints, none to the world, in one model: a spanning
    # tree holds 22 of the joints, so 26 - 23 + 1 = 4 close loops (two per leg).
    assert len(doc["loops"]["cassie_v2"]) == 4
    assert "ur5" not in doc["loops"]                  # a serial arm declares none
    assert main(["models"]) == 0
    lines = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()}
    assert "4 loops" in lines["cassie_v2"] and "loop" not in lines["ur5"]


@needs_erd
@pytest.mark.parametrize("name", ["talos", "talos_reduced", "talos_reduced_box", "talos_arm",
                                  "talos_reduced_corrected"])
def test_the_talos_models_give_their_drawn_configuration(name):
    # talos_reduced.urdf writes <mimic> on fixed gripper joints (which Pinocchio's model does
    # not hold): ignored with one warning, so the drawn configuration is Pinocchio's neutral q
    # (all talos joints are revolute, so all zeros) instead of an "unknown joint" UsageError.
    mech = us.load(name)
    q = mech.reference_q()
    assert q.shape == (mech.model.nq,) and not q.any()
    (warning,) = [w for w in mech.warnings if "<mimic>" in w]
    assert "'gripper_left_inner_double_joint'" in warning and "\n" not in warning
