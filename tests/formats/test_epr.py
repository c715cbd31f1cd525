"""The example-parallel-robots reader (epr_format): URDF + closure YAML.

Expected mobilities are derived by hand in each test (independent of the code); the same
mechanism written in the urdfscrew format must give the same analysis.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import bad_inputs as bi
import bounded_run
import reader_fixtures as fx
import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.closure.equations import closure_residual

READER = "example-parallel-robots"


def _summary(a: us.Analysis) -> tuple:
    r = a.mobility
    return r.dof, r.motion_type, r.platform_constraint.order, r.mechanism, r.grubler_kutzbach


def _both(tmp_path, mech: fx.Mech, **epr):
    files = fx.write(tmp_path / "epr", fx.epr_files(mech, **epr))
    ref = tmp_path / "ref.urdf"
    ref.write_text(fx.urdfscrew_text(mech))
    m_epr = us.load(str(files["robot.urdf"]), platform=mech.platform)
    m_ref = us.load(str(ref))
    return m_epr, m_ref


def _unassembled(mech: us.Mechanism) -> float:
    """The largest closure error at the drawn configuration, relative to L."""
    return float(np.abs(closure_residual(mech, mech.reference_q())).max()) / mech.length


def _check_same(m_epr, m_ref, expected):
    assert m_epr.reader == READER and m_ref.reader == "urdfscrew"
    assert _unassembled(m_epr) > 0.3  # drawn open by order-1 errors: it must be mounted
    a_epr = us.analyse(m_epr, finite=False)
    a_ref = us.analyse(m_ref, finite=False)
    assert a_epr.configuration.residual <= 1e-9 * m_epr.length
    assert _summary(a_epr) == expected
    assert _summary(a_ref) == expected
    assert a_epr.reader == READER


def test_five_bar_point_closure(tmp_path):
    # Planar 5-bar, the coupler revolute replaced by a point closure at P (spherical, as in
    # the format's *_iso3d files). Bodies base, prox1, dist1, prox2, dist2; in the plane the
    # closure acts as a revolute, so planar Grübler gives 3 (5 - 1 - 5) + 5 = 2. The platform
    # dist1 (with effector) moves in the plane with 2 DOF: a 2-system inside the 3-system of
    # planar twists meets the 2-system of in-plane translations in one translation: 1T1R;
    # constraint order 6 - 2 = 4. Spatial GK: 6 (5 - 1 - 5) + 4 + 3 = 1.
    m_epr, m_ref = _both(tmp_path, fx.five_bar())
    _check_same(m_epr, m_ref, (2, "1T1R", 4, 2, 1))
    assert [lj.type for lj in m_epr.loop_joints] == ["spherical"]
    assert m_epr.actuators == ("mot1", "mot2")


def test_five_bar_revolute_closure_is_a_real_joint(tmp_path):
    # As in the format's own 5-bar: frame A is the joint frame of a dummy revolute joint at P
    # (about z) and the closure is 6d (a weld) onto dist2. The dummy revolute is the coupler
    # revolute: bodies base, prox1, dist1, coupler = dist2 (welded), prox2: planar
    # 3 (6 - 1 - 6) + 5 = 2 with the weld counted as a joint of no freedom; platform as above.
    # Spatial GK: 6 (6 - 1 - 6) + 5 = -1.
    mech = fx.five_bar()
    m_epr, _ = _both(tmp_path, mech, revolute_closures={"coupler": "closedloop1_A"})
    a = us.analyse(m_epr, finite=False)
    assert m_epr.loop_joints[0].type == "fixed"
    assert "closedloop1_A" in m_epr.joint_names
    assert _summary(a) == (2, "1T1R", 4, 2, -1)


def test_five_bar_two_coaxial_closure_revolutes_give_an_idle_freedom(tmp_path):
    # Both closure frames on dummy revolutes about the same axis at P, welded together (the
    # format's 5bar_linkage): the welded pair spins about the axis without moving anything
    # else, so the mechanism mobility is 3 with one idle freedom; the platform keeps 2 DOF.
    mech = fx.five_bar()
    m_epr, _ = _both(tmp_path, mech, revolute_closures={"coupler": "closedloop1_A"},
                     revolute_b={"coupler": "closedloop1_B"})
    a = us.analyse(m_epr, finite=False)
    assert (a.mobility.dof, a.mobility.mechanism, a.mobility.idle) == (2, 3, 1)


def test_delta_with_spherical_substitutions(tmp_path):
    # Delta-like: 3 actuated arms (R), each with a parallelogram of two S-S rods of equal
    # length; the platform keeps its orientation (each parallelogram blocks two rotations, the
    # three legs together all three): 3T, constraint 3-system of couples. Each S-S rod spins
    # idly about its axis: mechanism mobility 3 + 6 = 9. GK: 11 bodies, 3 R + 12 S joints:
    # 6 (11 - 1 - 15) + 3 + 36 = 9. The rods' spherical joints are written as revolute joints
    # substituted by joint_type SPHERICAL.
    mech = fx.delta()
    m_epr, m_ref = _both(tmp_path, mech)
    _check_same(m_epr, m_ref, (3, "3T0R", 3, 9, 9))
    assert {"top11_X", "top11_Y", "top11_Z"} <= set(m_epr.joint_names)
    assert "top11" not in m_epr.joint_names
    assert all(lj.type == "spherical" for lj in m_epr.loop_joints)


def test_spherical_3rrr(tmp_path):
    # Every axis through the centre O. Limb 1 R-R-R: the 3-system of rotations about O,
    # constraint the three forces through O. Limbs 2, 3 are R-R-S (the last revolute replaced
    # by a point closure at P_i on its axis): the force along O P_i, which passes through O.
    # Union: the forces through O (order 3): the platform has 3R about O, DOF 3. No idle
    # freedom (each R-R-S limb is determined by P_i). GK: 8 bodies, 7 R + 2 S joints:
    # 6 (8 - 1 - 9) + 7 + 6 = 1.
    m_epr, m_ref = _both(tmp_path, fx.spherical_3rrr())
    _check_same(m_epr, m_ref, (3, "0T3R", 3, 3, 1))


def test_yaml_found_by_stem_by_robot_yaml_or_given(tmp_path):
    files = fx.epr_files(fx.five_bar())
    urdf, yaml = files["robot.urdf"], files["robot.yaml"]
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "fivebar.urdf").write_text(urdf)
    (tmp_path / "a" / "fivebar.yaml").write_text(yaml)
    assert us.load(str(tmp_path / "a" / "fivebar.urdf")).reader == READER
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "other.urdf").write_text(urdf)
    (tmp_path / "b" / "robot.yaml").write_text(yaml)
    assert us.load(str(tmp_path / "b" / "other.urdf")).reader == READER
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "fivebar.urdf").write_text(urdf)
    (tmp_path / "loops.yaml").write_text(yaml)
    plain = us.load(str(tmp_path / "c" / "fivebar.urdf"))
    assert plain.reader == "urdfscrew" and not plain.loop_joints
    given = us.load(str(tmp_path / "c" / "fivebar.urdf"), loops=tmp_path / "loops.yaml")
    assert given.reader == READER and len(given.loop_joints) == 1
    # a YAML beside that says nothing about closures is not a closure file
    (tmp_path / "c" / "robot.yaml").write_text("controller: {rate: 100}\n")
    assert us.load(str(tmp_path / "c" / "fivebar.urdf")).reader == "urdfscrew"


def _chain_urdf() -> str:
    def link(n):
        return f'<link name="{n}">{fx.INERTIAL}</link>'

    lim = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'
    return ('<robot name="c">' + "".join(link(n) for n in ("base", "a", "b", "c")) +
            f'<joint name="j1" type="revolute"><parent link="base"/><child link="a"/>'
            f'<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>{lim}</joint>'
            f'<joint name="u" type="revolute"><parent link="a"/><child link="b"/>'
            f'<origin xyz="0.2 0 0" rpy="0 0 0.5"/><axis xyz="1 0 0"/>{lim}</joint>'
            f'<joint name="j3" type="prismatic"><parent link="b"/><child link="c"/>'
            f'<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>{lim}</joint></robot>')


def test_ujoint_and_fixed_substitutions(tmp_path):
    (tmp_path / "robot.urdf").write_text(_chain_urdf())
    (tmp_path / "robot.yaml").write_text(
        "closed_loop: []\ntype: []\nname_mot: [j3]\njoint_name: [u, j1]\n"
        "joint_type: [UJOINT_ZY, FIXED]\n")
    m = us.load(str(tmp_path / "robot.urdf"))
    d = m.description
    assert d.reader == READER
    assert d.joint("j1").type == "fixed"
    uz, uy = d.joint("u_Z"), d.joint("u_Y")
    # the loader's UJOINT_ZY: a rotation about the joint frame's z, then about its y
    assert (uz.parent, uz.axis, uz.xyz, uz.rpy) == ("a", (0, 0, 1), (0.2, 0, 0), (0, 0, 0.5))
    assert (uy.parent, uy.child, uy.axis, uy.xyz) == (uz.child, "b", (0, 1, 0), (0, 0, 0))
    assert m.actuators == ("j3",)
    assert m.joint_names == ["u_Z", "u_Y", "j3"]


def test_missing_type_defaults_to_6d_with_a_warning(tmp_path):
    files = fx.epr_files(fx.five_bar(), revolute_closures={"coupler": "closedloop1_A"})
    files["robot.yaml"] = "\n".join(ln for ln in files["robot.yaml"].splitlines()
                                    if not ln.startswith("type:")) + "\nextra: 1\n"
    paths = fx.write(tmp_path, files)
    m = us.load(str(paths["robot.urdf"]), platform="effector")
    assert m.loop_joints[0].type == "fixed"
    assert any("no 'type' list" in w for w in m.warnings)
    assert any("ignored unknown keys extra" in w for w in m.warnings)
    a = us.analyse(m, finite=False)
    assert a.warnings == m.warnings


def test_cli_reports_the_reader(tmp_path, capsys):
    paths = fx.write(tmp_path, fx.epr_files(fx.five_bar()))
    assert main(["analyse", str(paths["robot.urdf"]), "--no-finite"]) == 0
    out = capsys.readouterr().out
    assert "  reader: example-parallel-robots" in out.splitlines()
    assert main(["analyse", str(paths["robot.urdf"]), "--no-finite", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reader"] == READER and isinstance(data["warnings"], list)


def test_converted_file_beside_its_yaml_is_read_in_our_format(tmp_path, capsys):
    # `urdfscrew convert robot.urdf out.urdf` in the robot's folder writes a file with its own
    # <loop_joint>s next to robot.yaml: analysing it must read the loop joints (the 5-bar's
    # hand-derived result, test_five_bar_point_closure) and say that the YAML is not used.
    paths = fx.write(tmp_path, fx.epr_files(fx.five_bar()))
    out = tmp_path / "out.urdf"
    assert main(["convert", str(paths["robot.urdf"]), str(out)]) == 0
    capsys.readouterr()
    mech = us.load(str(out), platform=fx.five_bar().platform)
    assert mech.reader == "urdfscrew"
    assert any("robot.yaml beside the file is not used" in w for w in mech.warnings)
    assert _summary(us.analyse(mech, finite=False)) == (2, "1T1R", 4, 2, 1)
    # Given explicitly, the YAML and the file's own loop joints conflict: one line, exit 1.
    assert main(["analyse", str(out), "--loops", str(paths["robot.yaml"])]) == 1
    assert "lists closures too" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------
# Bad input: one line, exit 1 (file faults) or 2 (usage)
# ------------------------------------------------------------------------------------------
def _bad(tmp_path, capsys, yaml_edit, argv_extra=(), urdf_edit=None):
    files = fx.epr_files(fx.five_bar())
    files["robot.yaml"] = yaml_edit(files["robot.yaml"])
    if urdf_edit is not None:
        files["robot.urdf"] = urdf_edit(files["robot.urdf"])
    paths = fx.write(tmp_path, files)
    code = main(["analyse", str(paths["robot.urdf"]), "--no-finite", *argv_extra])
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("urdfscrew: error: ")
    return code, err


@pytest.mark.parametrize(("edit", "phrase"), [
    (lambda y: y.replace("closedloop1_B", "closedloop9_B"),
     "no frame 'closedloop9_B'"),
    (lambda y: y.replace("'3d'", "'4d'"), "unknown type '4d'; expected one of 3d, 3D, 6d, 6D"),
    (lambda y: y.replace("type: ['3d']", "type: ['3d', '6d']"),
     "'type' has 2 entries and 'closed_loop' 1 pairs"),
    (lambda y: y + "joint_name: [free1, free2]\njoint_type: [SPHERICAL]\n",
     "'joint_name' has 2 entries and 'joint_type' 1"),
    (lambda y: y + "joint_name: [free1]\njoint_type: [BALL]\n", "unknown joint_type 'BALL'"),
    (lambda y: y + "joint_name: [nope]\njoint_type: [FIXED]\n", "no joint 'nope'"),
    (lambda y: y.replace("'mot2'", "'mot3'"), "name_mot 'mot3' is not a movable"),
    (lambda y: y + "joint_name: [mot1]\njoint_type: [SPHERICAL]\n",
     "name_mot 'mot1' is substituted by joint_type SPHERICAL"),
    (lambda y: y.replace("[['closedloop1_A', 'closedloop1_B']]", "[['closedloop1_A']]"),
     "closed_loop entry 1 is a list of 1 item; expected a pair"),
    (lambda y: "closed_loop: [[a, b]\n", "robot.yaml: malformed YAML"),  # then PyYAML's words
    (lambda y: "- closed_loop\n", "expected a YAML mapping"),
])
def test_bad_yaml_is_one_line_exit_1(tmp_path, capsys, edit, phrase):
    code, err = _bad(tmp_path, capsys, edit)
    assert code == 1
    assert phrase in err and "robot.yaml" in err


def test_closure_that_cannot_be_mounted(tmp_path, capsys):
    # frame B moved 10 m away from where the legs (0.45 m long at most) can reach
    def far(urdf):
        return re.sub(r'(<child link="closedloop1_B"/><origin xyz=")[^"]*', r"\g<1>10 0 0", urdf)

    code, err = _bad(tmp_path, capsys, lambda y: y, urdf_edit=far)
    assert code == 1
    assert "closedloop1_A~closedloop1_B" in err


def test_loops_file_missing_is_a_usage_error(tmp_path, capsys):
    code, err = _bad(tmp_path, capsys, lambda y: y, ("--loops", str(tmp_path / "none.yaml")))
    assert code == 2 and "none.yaml: no such file" in err


# ------------------------------------------------------------------------------------------
# Hostile YAML: bounded, one line, nothing of the expanded structure echoed (issue 22)
# ------------------------------------------------------------------------------------------
#: Bounds stated for every hostile YAML: seconds, peak resident memory, address-space cap.
YAML_SECONDS, YAML_RSS_MB, YAML_ADDRESS_SPACE_GB = 20.0, 400, 3


laughs = bi.yaml_laughs  # the corpus's billion laughs: 9^9 names from under 1 KB


def _hostile(tmp_path, yaml_text: str, given: bool = False):
    files = fx.epr_files(fx.five_bar())
    files["robot.yaml"] = yaml_text
    paths = fx.write(tmp_path, files)
    argv = ["analyse", str(paths["robot.urdf"])]
    if given:
        argv += ["--loops", str(paths["robot.yaml"])]
    return paths, bounded_run.run_bounded(argv, YAML_SECONDS, YAML_ADDRESS_SPACE_GB)


@pytest.mark.parametrize("given", [False, True])
def test_a_billion_laughs_yaml_is_refused_in_bounded_time_and_memory(tmp_path, given):
    assert len(laughs()) < 1024
    paths, run = _hostile(tmp_path, laughs(), given)
    assert run.code == 1 and run.out == "", run.err[-300:]
    assert run.err.startswith(f"urdfscrew: error: {paths['robot.yaml']}: ")
    assert run.err.count("\n") == 1 and len(run.err) < 400, run.err[:400]
    assert "lol" not in run.err and "aliases expand" in run.err
    assert run.seconds < YAML_SECONDS and run.peak_mb < YAML_RSS_MB, run


@pytest.mark.parametrize(("text", "phrase"), [
    ("closed_loop: &a [*a]\n", "refers to itself"),
    ("closed_loop: " + "[" * 3000 + "]" * 3000 + "\n", "nested more than"),
    ("closed_loop: [[a, b]]\n#" + "x" * (2 * 2**20) + "\n", "larger than"),
])
def test_other_hostile_yaml_is_one_line(tmp_path, text, phrase):
    paths, run = _hostile(tmp_path, text)
    assert run.code == 1 and "Traceback" not in run.err, run.err[-300:]
    assert run.err.startswith(f"urdfscrew: error: {paths['robot.yaml']}: ")
    assert run.err.count("\n") == 1 and phrase in run.err and len(run.err) < 400, run.err[:400]
    assert run.seconds < YAML_SECONDS and run.peak_mb < YAML_RSS_MB, run


def test_loops_that_is_not_a_regular_file_is_refused_without_reading_it(tmp_path):
    files = fx.write(tmp_path, {"robot.urdf": fx.epr_files(fx.five_bar())["robot.urdf"]})
    run = bounded_run.run_bounded(["analyse", str(files["robot.urdf"]), "--loops", "/dev/zero"],
                                  YAML_SECONDS, YAML_ADDRESS_SPACE_GB)
    assert run.code == 1 and run.err.count("\n") == 1, run.err[-300:]
    assert run.err.startswith("urdfscrew: error: /dev/zero: ") and "regular file" in run.err
    assert run.seconds < YAML_SECONDS and run.peak_mb < YAML_RSS_MB, run


@pytest.mark.parametrize(("edit", "phrase", "absent"), [
    (lambda y: y.replace("['mot1', 'mot2']", "{secret_key: secret_value}"),
     "'name_mot' must be a list of names, got a mapping", "secret"),
    (lambda y: y.replace("['mot1', 'mot2']", "[mot1, [secret_a, secret_b]]"),
     "'name_mot' item 2 is a list of 2 items; expected a name", "secret"),
    (lambda y: y.replace("[['closedloop1_A', 'closedloop1_B']]", "{secret: 1}"),
     "'closed_loop' must be a list of frame-name pairs, got a mapping", "secret"),
    (lambda y: y.replace("'closedloop1_B'", "'" + "z" * 5000 + "'"), "no frame 'zzz", "z" * 200),
])
def test_messages_describe_values_without_echoing_them(tmp_path, capsys, edit, phrase, absent):
    code, err = _bad(tmp_path, capsys, edit)
    assert code == 1 and phrase in err and absent not in err, err[:300]
