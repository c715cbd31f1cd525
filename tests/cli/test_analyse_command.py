"""The ``analyse`` command: JSON keys and values, the human report, and error handling.

Expected numbers are hand-derived (see test_mobility.py / test_analysis.py for the
derivations): 3-RPS 3 DOF 1T2R, one constraint force per limb along t_i through the S centre
A_i = rp u_i + h z (defaults rp 0.15, h 0.35); 3-UPU 4 DOF 3T1R, locked DOF 1; rotational
Delta 3T with GK -9.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.formats.models import example_robot_data_robots

THETAS = np.radians([0.0, 120.0, 240.0])
SCREW_KEYS = {"kind", "direction", "point", "pitch", "plucker", "text"}


def run(*args):
    return subprocess.run([sys.executable, "-m", "urdfscrew", *args], capture_output=True,
                          text=True, timeout=300)


def cli(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def check_screw(sc):
    assert set(sc) >= SCREW_KEYS
    assert sc["kind"] in ("line", "couple", "screw")
    assert isinstance(sc["text"], str) and sc["text"]
    pl = np.array(sc["plucker"], dtype=float)
    d = np.array(sc["direction"], dtype=float)
    assert pl.shape == (6,) and d.shape == (3,)
    assert abs(np.linalg.norm(d) - 1.0) < 1e-9
    if sc["kind"] == "couple":
        assert sc["point"] is None and sc["pitch"] is None
        assert np.linalg.norm(pl[:3]) < 1e-9 * np.linalg.norm(pl[3:])
        assert np.linalg.norm(np.cross(pl[3:], d)) < 1e-9 * np.linalg.norm(pl[3:])
    else:
        p = np.array(sc["point"], dtype=float)
        assert np.linalg.norm(np.cross(pl[:3], d)) < 1e-9 * np.linalg.norm(pl[:3])
        h = float(sc["pitch"])
        if sc["kind"] == "line":
            assert h == 0.0
        # (s ; p x s + h s)
        np.testing.assert_allclose(pl[3:], np.cross(p, pl[:3]) + h * pl[:3], atol=1e-9)


def check_analysis_json(data):
    assert {"model", "configuration", "mobility", "limbs", "platform", "tolerance"} <= set(data)
    assert {"q", "residual"} <= set(data["configuration"])
    assert {"platform", "translations", "rotations", "mechanism", "idle",
            "redundant_constraints", "grubler_kutzbach", "lie_closed",
            "finite"} <= set(data["mobility"])
    for lb in data["limbs"]:
        assert {"name", "joints", "motion_order", "constraint_order", "constraints"} <= set(lb)
        assert len(lb["constraints"]) == lb["constraint_order"]
        for sc in lb["constraints"]:
            check_screw(sc)
    pl = data["platform"]
    assert {"constraint_order", "constraints", "motion_order", "motions"} <= set(pl)
    assert len(pl["constraints"]) == pl["constraint_order"]
    assert len(pl["motions"]) == pl["motion_order"] == data["mobility"]["platform"]
    for sc in pl["constraints"] + pl["motions"]:
        check_screw(sc)


# ---------------------------------------------------------------------------
# Through a real subprocess: python -m urdfscrew
# ---------------------------------------------------------------------------


def test_subprocess_json_3rps():
    res = run("analyse", "3rps", "--json", "--no-finite")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    check_analysis_json(data)
    m = data["mobility"]
    assert (m["platform"], m["translations"], m["rotations"]) == (3, 1, 2)
    assert (m["mechanism"], m["idle"], m["redundant_constraints"]) == (3, 0, 0)
    assert m["grubler_kutzbach"] == 3
    assert m["lie_closed"] is False
    assert m["finite"] is None  # --no-finite
    assert len(data["configuration"]["q"]) == 9
    assert data["configuration"]["residual"] < 1e-9
    assert data["tolerance"]["rank"] == us.DEFAULT_TOL
    # Each limb: one force along t_i through A_i = 0.15 u_i + 0.35 z; A_i . t_i = 0, so the
    # foot of the perpendicular from the origin ("point") is A_i itself.
    for lb in data["limbs"]:
        i = int(lb["joints"][0][1]) - 1
        t = np.array([-np.sin(THETAS[i]), np.cos(THETAS[i]), 0.0])
        a = np.array([0.15 * np.cos(THETAS[i]), 0.15 * np.sin(THETAS[i]), 0.35])
        assert (lb["motion_order"], lb["constraint_order"]) == (5, 1)
        (sc,) = lb["constraints"]
        assert sc["kind"] == "line" and sc["pitch"] == 0.0
        assert np.linalg.norm(np.cross(sc["direction"], t)) < 1e-9
        np.testing.assert_allclose(sc["point"], a, atol=1e-9)
    # the platform motion holds exactly one couple: the translation along z
    couples = [sc for sc in data["platform"]["motions"] if sc["kind"] == "couple"]
    assert len(couples) == 1
    assert abs(abs(couples[0]["direction"][2]) - 1.0) < 1e-9


def test_subprocess_human_3rps():
    res = run("analyse", "3rps")
    assert res.returncode == 0, res.stderr
    assert res.stderr == ""
    out = res.stdout
    assert "3 DOF: 1T2R" in out
    assert "redundant constraints: 0" in out
    assert "Grübler–Kutzbach: 3" in out
    assert "Lie closed: no" in out
    assert "finite motion: 3 of 3" in out
    assert "locked DOF 0" in out
    assert max(len(line) for line in out.splitlines()) <= 100


def test_subprocess_errors_exit_codes():
    res = run("analyse", "3rps", "--bogus")
    assert res.returncode == 2
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error:")
    res = run("analyse", "no_such_model_xyz")
    assert res.returncode == 1
    assert res.stdout == "" and "Traceback" not in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error:")


# ---------------------------------------------------------------------------
# In process: urdfscrew.cli.main.main
# ---------------------------------------------------------------------------

HUMAN_FACTS = {
    "3rps": ["3 DOF: 1T2R", "redundant constraints: 0", "Grübler–Kutzbach: 3",
             "Lie closed: no"],
    "3upu": ["4 DOF: 3T1R", "redundant constraints: 1", "Grübler–Kutzbach: 3",
             "Lie closed: yes", "locked DOF 1", "the motion left free by under-actuation"],
    "rdelta": ["3 DOF: 3T0R", "redundant constraints: 3", "Grübler–Kutzbach: -9",
               "Lie closed: yes", "locked DOF 0"],
    "3rrr": ["3 DOF: 2T1R", "redundant constraints: 6", "Grübler–Kutzbach: -3"],
    "3rpr": ["3 DOF: 2T1R", "redundant constraints: 6", "Grübler–Kutzbach: -3"],
    "6ups": ["6 DOF: 3T3R", "redundant constraints: 0", "Grübler–Kutzbach: 6"],
}


@pytest.mark.parametrize("name", sorted(HUMAN_FACTS))
def test_human_report_key_facts_and_width(capsys, name):
    rc, out, err = cli(capsys, "analyse", name, "--no-finite")
    assert rc == 0, err
    for fact in HUMAN_FACTS[name]:
        assert fact in out, fact
    assert "mechanism mobility:" in out and "(idle 0)" in out
    too_long = [line for line in out.splitlines() if len(line) > 100]
    assert not too_long


@pytest.mark.parametrize("name", sorted(HUMAN_FACTS))
def test_json_structure_of_every_bundled_platform_model(capsys, name):
    rc, out, err = cli(capsys, "analyse", name, "--json", "--no-finite")
    assert rc == 0, err
    data = json.loads(out)
    check_analysis_json(data)
    fact = HUMAN_FACTS[name][0]  # "<dof> DOF: <type>"
    dof, typ = fact.split(" DOF: ")
    assert data["mobility"]["platform"] == int(dof)
    assert f"{data['mobility']['translations']}T{data['mobility']['rotations']}R" == typ


def test_finite_flag_in_json(capsys):
    rc, out, _ = cli(capsys, "analyse", "3upu", "--json")
    assert rc == 0
    data = json.loads(out)
    assert data["mobility"]["finite"] is True
    assert data["mobility"]["locked_dof"] == 1
    assert data["finite_motion"]["first_order"] == data["finite_motion"]["finite"] == 4


def test_analyze_alias_and_tol(capsys):
    rc, out, _ = cli(capsys, "analyze", "3rps", "--json", "--no-finite", "--tol", "1e-8")
    assert rc == 0
    assert json.loads(out)["tolerance"]["rank"] == 1e-8


def test_pose_option_reaches_the_constraint_singularity(capsys):
    # Flipped platform, phi = 0: centre (rp, 0, h) = (0.15, 0, 0.35), rpy (pi, 0, 0); the three
    # constraint forces meet at Q = (0.3, 0, 0.35): order 2, DOF 4 = 1T3R (test_mobility.py).
    rc, out, err = cli(capsys, "analyse", "3rps", "--pose", "0.15", "0", "0.35",
                       repr(math.pi), "0", "0", "--no-finite", "--json")
    assert rc == 0, err
    data = json.loads(out)
    assert data["platform"]["constraint_order"] == 2
    m = data["mobility"]
    assert (m["platform"], m["translations"], m["rotations"]) == (4, 1, 3)
    assert m["redundant_constraints"] == 1


def test_actuator_values_hold_the_legs(capsys):
    # Pinocchio q order R1 P1 S1_x S1_y S1_z R2 P2 R3 P3: the P joints are q[1], q[6], q[8].
    rc, out, err = cli(capsys, "analyse", "3rps", "--actuator-values", "0.05", "0.05", "0.05",
                       "--json", "--no-finite")
    assert rc == 0, err
    data = json.loads(out)
    q = data["configuration"]["q"]
    np.testing.assert_allclose([q[1], q[6], q[8]], 0.05, atol=1e-12)
    assert data["mobility"]["platform"] == 3


def test_arg_changes_the_geometry(capsys):
    # h := 0.5 puts the S centres at height 0.5: every limb's constraint force is at z = 0.5.
    rc, out, err = cli(capsys, "analyse", "3rps", "--arg", "h:=0.5", "--json", "--no-finite")
    assert rc == 0, err
    data = json.loads(out)
    for lb in data["limbs"]:
        assert abs(lb["constraints"][0]["point"][2] - 0.5) < 1e-9
    assert data["mobility"]["type"] == "1T2R"


def test_actuators_option(capsys):
    rc, out, err = cli(capsys, "analyse", "3rps", "--actuators", "R1,R2,R3", "--json",
                       "--no-finite")
    assert rc == 0, err
    data = json.loads(out)
    assert data["actuators"] == ["R1", "R2", "R3"]
    assert data["mobility"]["locked_dof"] == 0


@pytest.mark.skipif(example_robot_data_robots() is None, reason="needs example-robot-data")
def test_q_option_on_ur5_wrist_singularity(capsys):
    # q5 (wrist_2) = 0: wrist_1 and wrist_3 parallel -> 5 DOF (test_analysis.py).
    q = ["0.3", "-1.0", "1.2", "-0.7", "0", "0.4"]
    rc, out, err = cli(capsys, "analyse", "ur5", "--q", *q, "--json", "--no-finite")
    assert rc == 0, err
    data = json.loads(out)
    assert data["mobility"]["platform"] == 5
    assert data["platform"]["constraint_order"] == 1
    np.testing.assert_allclose(data["configuration"]["q"], [float(v) for v in q])
    q[4] = "0.6"
    rc, out, _ = cli(capsys, "analyse", "ur5", "--q", *q, "--json", "--no-finite")
    assert rc == 0 and json.loads(out)["mobility"]["platform"] == 6


TRIANGLE = """<robot name="triangle">
  <link name="base"/><link name="l1"/><link name="l2"/>
  <joint name="RA" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
  <joint name="RB" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
  <loop_joint name="RC" type="revolute">
    <link1 link="l2" xyz="1 0 0" rpy="0 0 0"/><link2 link="base" xyz="2 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </loop_joint>
  <mechanism base="base" platform="l2"/>
</robot>
"""


def test_file_model_with_first_order_only_freedom(capsys, tmp_path):
    # Collinear triangle (test_finite_motion.py): first order 1, finite 0.
    path = tmp_path / "triangle.urdf"
    path.write_text(TRIANGLE)
    rc, out, err = cli(capsys, "analyse", str(path))
    assert rc == 0, err
    assert "finite motion: 0 of 1 first-order freedoms are finite" in out
    assert "first order only" in out
    rc, out, _ = cli(capsys, "analyse", str(path), "--json")
    data = json.loads(out)
    assert data["mobility"]["finite"] is False
    assert data["finite_motion"]["first_order"] == 1 and data["finite_motion"]["finite"] == 0


# ---------------------------------------------------------------------------
# Errors: one line on stderr, nothing on stdout, exit 2 (usage) or 1 (input/analysis)
# ---------------------------------------------------------------------------

USAGE_ERRORS = {
    "unknown flag": ["analyse", "3rps", "--bogus"],
    "q not a number": ["analyse", "3rps", "--q", "abc"],
    "pose and actuator values together": ["analyse", "3rps", "--pose", "0", "0", "0.3", "0",
                                          "0", "0", "--actuator-values", "0"],
    "arg without :=": ["analyse", "3rps", "--arg", "h=0.4"],
    "arg without name": ["analyse", "3rps", "--arg", ":=0.4"],
    "wrong q length": ["analyse", "3rps", "--q", "0", "0"],
    "NaN in q": ["analyse", "3rps", "--q", "0", "0", "0", "0", "0", "0", "0", "0", "nan"],
    "NaN in pose": ["analyse", "3rps", "--pose", "0", "0", "nan", "0", "0", "0"],
    "inf in pose": ["analyse", "3rps", "--pose", "0", "0", "inf", "0", "0", "0"],
    "pose with 3 numbers": ["analyse", "3rps", "--pose", "0", "0", "0.3"],
    "wrong number of actuator values": ["analyse", "3rps", "--actuator-values", "0.1", "0.1"],
    "NaN actuator value": ["analyse", "3rps", "--actuator-values", "nan", "0", "0"],
    "unknown actuator": ["analyse", "3rps", "--actuators", "Q1,Q2"],
    "empty actuator list": ["analyse", "3rps", "--actuators", ","],
    "no model": ["analyse"],
    "no command": [],
}

FAILURES = {
    "missing file": ["analyse", "/nonexistent/dir/robot.urdf"],
    "unknown model name": ["analyse", "no_such_model_xyz"],
    # 3-RPS legs 10 m, 0 and 0 longer than drawn: a 0.26 m platform cannot span them.
    "unreachable actuator values": ["analyse", "3rps", "--actuator-values", "10", "0", "0",
                                    "--no-finite"],
    # 6-UPS with one leg 5 m longer: unreachable.
    "unreachable 6ups": ["analyse", "6ups", "--actuator-values", "5", "0", "0", "0", "0", "0",
                         "--no-finite"],
    # Far outside the workspace (legs ~0.4 m).
    "unreachable pose": ["analyse", "3rps", "--pose", "5", "5", "5", "0", "0", "0",
                         "--no-finite"],
    "linkage swept without platform": ["sweep", "fourbar", "--from-actuators", "0",
                                       "--to-actuators", "0.1", "--steps", "2", "--quiet"],
    "bad xacro value": ["analyse", "3rps", "--arg", "h:=abc"],
}


def assert_one_line_error(out, err):
    assert out == ""
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("urdfscrew: error:")


@pytest.mark.parametrize("case", sorted(USAGE_ERRORS))
def test_usage_errors_exit_2(capsys, case):
    rc, out, err = cli(capsys, *USAGE_ERRORS[case])
    assert rc == 2
    assert_one_line_error(out, err)


@pytest.mark.parametrize("case", sorted(FAILURES))
def test_input_and_analysis_failures_exit_1(capsys, case):
    rc, out, err = cli(capsys, *FAILURES[case])
    assert rc == 1
    assert_one_line_error(out, err)


def test_missing_file_message_names_the_file(capsys):
    rc, _, err = cli(capsys, "analyse", "/nonexistent/dir/robot.urdf")
    assert rc == 1 and "/nonexistent/dir/robot.urdf" in err


def test_bad_urdf_file_is_an_input_failure(capsys, tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text("<robot name='x'><link name='a'></robot>")
    rc, out, err = cli(capsys, "analyse", str(path))
    assert rc == 1
    assert_one_line_error(out, err)


def test_debug_shows_the_exception():
    with pytest.raises(us.UsageError):
        main(["--debug", "analyse", "3rps", "--q", "0", "0"])
    with pytest.raises(us.UrdfScrewError):
        main(["--debug", "analyse", "no_such_model_xyz"])


@pytest.mark.parametrize("tol", ["0", "5", "nan"])
def test_tol_out_of_range_is_a_usage_error(capsys, tol):
    # A bad option value is a usage error (exit 2), like --q nan. (Exited 1 at 4be9dca.)
    rc, out, err = cli(capsys, "analyse", "3rps", "--tol", tol, "--no-finite")
    assert_one_line_error(out, err)
    assert rc == 2


# ---------------------------------------------------------------------------
# Report width (format_analysis promises <= 100 columns)
# ---------------------------------------------------------------------------


def test_report_header_fits_100_columns_for_a_long_path(capsys, tmp_path):
    # The first line holds the model name, the full path for a file (unwrapped at 4be9dca).
    d = tmp_path / ("a_directory_with_a_rather_long_name_" * 2)
    d.mkdir()
    path = d / "triangle.urdf"
    path.write_text(TRIANGLE)
    rc, out, err = cli(capsys, "analyse", str(path), "--no-finite")
    assert rc == 0, err
    assert max(len(line) for line in out.splitlines()) <= 100


@pytest.mark.skipif(example_robot_data_robots() is None, reason="needs example-robot-data")
def test_report_actuator_line_fits_100_columns(capsys):
    # The "actuators (...): locked DOF" line (144 columns, unwrapped, at 4be9dca).
    joints = ("shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,"
              "wrist_2_joint,wrist_3_joint")
    rc, out, err = cli(capsys, "analyse", "ur5", "--actuators", joints, "--q", "0.3", "-1.0",
                       "1.2", "-0.7", "0.6", "0.4", "--no-finite")
    assert rc == 0, err
    assert "locked DOF 0" in out
    assert max(len(line) for line in out.splitlines()) <= 100


# -- --platform / --base on a plain serial URDF ----------------------------------------------
def test_platform_option_on_an_so101_like_arm(capsys, tmp_path):
    # The arm of urdf_builders.so101_like: pan about z, then lift, elbow and flex about
    # parallel y axes, then roll about the forearm's x axis; the jaw about z on the gripper.
    # Platform = gripper (5 joints): 5 DOF. The three parallel y axes give the rotation about y
    # and the 2 translations perpendicular to y; pan (z) and roll (x at the neutral pose) add
    # two more rotation directions: 3 independent directions, so 2T3R.
    # Default platform = the jaw (6 joints above it): a 6-DOF "platform", with a warning.
    from urdf_builders import so101_like

    f = tmp_path / "so101.urdf"
    f.write_text(so101_like())
    rc, out, err = cli(capsys, "analyse", str(f), "--json", "--no-finite")
    assert rc == 0
    assert "urdfscrew: warning: no <mechanism> element: the platform is 'jaw'" in err
    assert json.loads(out)["mobility"]["platform"] == 6
    rc, out, err = cli(capsys, "analyse", str(f), "--json", "--no-finite", "--platform",
                       "gripper", "--q", "0", "0.3", "-0.5", "0.4", "0.2", "0")
    assert rc == 0 and err == ""
    m = json.loads(out)["mobility"]
    assert (m["platform"], m["type"], m["mechanism"], m["idle"]) == (5, "2T3R", 6, 1)
    assert m["grubler_kutzbach"] == 6


# ---------------------------------------------------------------------------
# The platform pose: printed, in the JSON, and named poses (issue 23)
# ---------------------------------------------------------------------------

def test_analyse_reports_the_drawn_platform_pose(capsys):
    # models/3rps: drawn with the platform frame at (0, 0, h = 0.35), parallel to the base.
    rc, out, _ = cli(capsys, "analyse", "3rps", "--no-finite", "--json")
    c = json.loads(out)["configuration"]
    assert rc == 0 and set(c["platform_pose"]) == {"x", "y", "z", "roll", "pitch", "yaw"}
    np.testing.assert_allclose([c["platform_pose"][k] for k in ("x", "y", "z", "roll", "pitch",
                                                                   "yaw")],
                               [0, 0, 0.35, 0, 0, 0], atol=1e-12)
    assert c["pose_deviation"] is None and c["pose_given"] is None and c["pose_followed"] is None
    rc, out, _ = cli(capsys, "analyse", "3rps", "--no-finite")
    assert "platform pose: x 0, y 0, z 0.35, roll 0, pitch 0, yaw 0" in out


def test_analyse_named_pose_reports_given_and_followed(capsys):
    # z, roll, pitch given; x, y, yaw follow from t_i . A_i = 0 (parallel_geometry.rps_followed).
    from parallel_geometry import rps_followed

    rc, out, _ = cli(capsys, "analyse", "3rps", "--no-finite", "--json",
                     "--pose", "z=0.35", "roll=0.2", "pitch=-0.1")
    c = json.loads(out)["configuration"]
    assert rc == 0
    assert c["pose_given"] == {"z": 0.35, "roll": 0.2, "pitch": -0.1}
    x, y, yaw = rps_followed(0.35, 0.2, -0.1)
    assert set(c["pose_followed"]) == {"x", "y", "yaw"}
    np.testing.assert_allclose([c["pose_followed"][k] for k in ("x", "y", "yaw")], [x, y, yaw],
                               atol=1e-10)
    np.testing.assert_allclose([c["platform_pose"][k] for k in ("z", "roll", "pitch")],
                               [0.35, 0.2, -0.1], atol=1e-12)
    assert c["pose_deviation"] < 1e-10
    rc, out, _ = cli(capsys, "analyse", "3rps", "--no-finite",
                     "--pose", "z=0.35", "roll=0.2", "pitch=-0.1")
    line = next(ln for ln in out.splitlines() if "platform pose:" in ln)
    assert "z 0.35, roll 0.2, pitch -0.1 given" in line
    assert f"x {x:.6g}" in out and f"yaw {yaw:.6g}" in out and "followed the motion" in out


def test_analyse_six_number_pose_reports_its_deviation(capsys):
    rc, out, _ = cli(capsys, "analyse", "3rpr", "--no-finite", "--json",
                     "--pose", "0.02", "0.01", "0", "0", "0", "0.35")
    c = json.loads(out)["configuration"]
    assert rc == 0 and c["pose_followed"] == {} and len(c["pose_given"]) == 6
    assert 0.0 <= c["pose_deviation"] < 1e-6 * 0.31


@pytest.mark.parametrize(("argv", "words"), [
    (["--pose", "x=0.01", "z=0.35", "roll=0.1"], ["x is not a free coordinate",
                                                  "moves in freely: z, roll, pitch"]),
    (["--pose", "z=0.35", "0.1"], ["argument --pose", "mixes numbers and NAME=VALUE"]),
    (["--pose", "z=0.35", "z=0.3"], ["argument --pose", "z is given twice"]),
    (["--pose", "height=0.3"], ["unknown pose coordinate 'height'"]),
])
def test_analyse_bad_named_pose_is_one_usage_line(capsys, argv, words):
    rc, out, err = cli(capsys, "analyse", "3rps", "--no-finite", *argv)
    assert rc == 2 and out == ""
    assert err.startswith("urdfscrew: error: ") and err.count("\n") == 1
    for w in words:
        assert w in err


def test_analyse_q_with_pose_picks_the_assembly_mode(tmp_path, capsys):
    # SCARA (a1 = 0.4, a2 = 0.3; R1, R2 about z, P3 along z, R4 about z), tool at (0.5, 0):
    # x² + y² = 0.25 = a1² + a2² + 2 a1 a2 cos q2, so cos q2 = 0: the elbow at +π/2 or -π/2.
    # The guess --q picks which.
    from urdf_builders import joint, link, robot

    text = robot(link("base"), link("l1"), link("l2"), link("l3"), link("tool"),
                 joint("R1", "revolute", "base", "l1", axis="0 0 1"),
                 joint("R2", "revolute", "l1", "l2", xyz="0.4 0 0", axis="0 0 1"),
                 joint("P3", "prismatic", "l2", "l3", xyz="0.3 0 0.3", axis="0 0 1"),
                 joint("R4", "revolute", "l3", "tool", axis="0 0 1"),
                 '<mechanism base="base" platform="tool"/>', name="scara")
    path = tmp_path / "scara.urdf"
    path.write_text(text)
    for sign in (1, -1):
        rc, out, _ = cli(capsys, "analyse", str(path), "--no-finite", "--json",
                         "--q", "0", str(sign * 1.2), "0", "0", "--pose", "x=0.5", "y=0")
        assert rc == 0
        q = json.loads(out)["configuration"]["q"]
        assert q[1] == pytest.approx(sign * math.pi / 2, abs=1e-9)


def test_values_past_a_fold_from_the_start_are_reached_by_newton_with_a_note(capsys):
    # tests/closure/test_actuator_walk.py: the four-bar with rocker 0.1 closes only where
    # cos θ >= -1/6; from the drawn θ = 1.0 to θ = 2π - 1.2 the values cross the unreachable
    # arc (1.7382, 4.5450) at (1.7382 - 1) / (2π - 2.2) = 18 % of the way.
    value = 2 * math.pi - 2.2
    assert main(["analyse", "fourbar", "--arg", "rocker:=0.1", "--actuator-values",
                 repr(value)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "note: the straight path of actuator values from the start leaves the reachable" \
        " set of its assembly mode 18 % of the way" in out


def test_a_one_dof_platform_is_lie_closed_only_trivially(capsys):
    # The four-bar's coupler turns about its instantaneous centre, where the crank and rocker
    # lines meet: a 1-system, closed under the bracket whatever it is, though the centre moves
    # as the crank turns (not a persistent motion type). The report must not claim it persists.
    assert main(["analyse", "fourbar", "--platform", "coupler"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "1 DOF: 0T1R" in out
    assert "Lie closed: trivially (one screw: whether it persists as the platform moves is" \
        " not tested)" in out
    assert "persists)" not in out


def test_the_constraint_index_at_a_dks_says_what_it_measures_there(capsys):
    # The 3-PRS at its fold (models/3prs/README.md: P1 = 0.2 - 0.05 √34, the others 0), a DKS:
    # with one constraint dropped, the rest and the transmission wrenches are reciprocal to the
    # locked motion, so κ is 0 for a limb whose constraint that motion also satisfies, though
    # no constraint singularity is flagged (docs/analysis.md).
    p1 = 0.2 - 0.05 * math.sqrt(34.0)
    assert main(["analyse", "3prs", "--actuator-values", repr(p1), "0", "0"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "direct kinematic singularity" in out and "constraint singularity" not in out
    assert "constraint index: 0 (" in out
    assert "at a DKS it vanishes with the locked motion, whatever the constraints" in out


def test_a_configuration_next_to_a_dks_is_said_to_be_near_one(capsys):
    # The 3-RPR at x = y = 0 turned 1e-7 rad past φ* = arccos(rp / rb), its DKS (seed Example 8;
    # tests/parallel_geometry.py): the direct index is of the order of the offset, above the
    # rank tolerance, so no DKS is flagged; the report says the point is next to one.
    from parallel_geometry import rpr_concurrent_phi

    phi = rpr_concurrent_phi() + 1e-7
    assert main(["analyse", "3rpr", "--pose", "0", "0", "0", "0", "0", repr(phi)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "singularity: no singularity" in out
    assert "near a singularity: direct index" in out
    assert main(["analyse", "3rpr", "--pose", "0", "0", "0", "0", "0", "0.3"]) == 0
    assert "near a singularity" not in capsys.readouterr().out
