"""The ``sweep`` command (and ``analyse --json`` with actuators): output and error handling."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from parallel_geometry import Z, line, rpr_concurrent_phi, same_screw
from urdfscrew.cli.main import main


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "urdfscrew", *args], capture_output=True,
                          text=True, timeout=300, cwd=cwd)


def crossing_args():
    # x = y = 0, φ from φ* − 0.15 to φ* + 0.25 in 20 steps: the DKS is at t* = 0.375.
    phs = rpr_concurrent_phi()
    return (["--from-pose", "0", "0", "0", "0", "0", repr(phs - 0.15),
             "--to-pose", "0", "0", "0", "0", "0", repr(phs + 0.25)], 0.375)


@pytest.fixture(scope="module")
def sweep_json(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "series.csv"
    args, t_star = crossing_args()
    res = run("sweep", "3rpr", *args, "--steps", "20", "--json", "--csv", str(out))
    return res, out, t_star


def test_sweep_json_keys_and_event(sweep_json):
    res, _, t_star = sweep_json
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    for key in ("model", "actuators", "samples", "t", "series", "events", "failed",
                "generic_constraint_order", "tolerance"):
        assert key in d, key
    assert d["samples"] == 21 and len(d["t"]) == 21
    assert d["actuators"] == ["R1_base", "R2_base", "R3_base"]
    for key in ("dof", "constraint_order", "locked_dof", "index_inverse", "index_direct",
                "index_constraint", "inverse", "direct", "constraint", "underactuated"):
        assert len(d["series"][key]) == 21, key
    assert d["failed"] == []
    events = d["events"]
    assert [e["kind"] for e in events] == ["DKS"]
    e = events[0]
    for key in ("kind", "t", "configuration", "index", "motions", "text"):
        assert key in e, key
    assert abs(e["t"] - t_star) < 1e-6
    # the path moves yaw alone: the event's coordinate is yaw there, φ* = arccos(rp / rb)
    assert d["coordinate"]["name"] == "yaw"
    assert abs(e["coordinate"] - rpr_concurrent_phi()) < 1e-6
    assert len(e["configuration"]["q"]) == 7
    assert e["motions"][0]["kind"] == "line"
    assert same_screw(e["motions"][0]["plucker"], line(Z, [0, 0, 0]), tol=1e-6)
    assert isinstance(e["text"], str) and "direct kinematic singularity" in e["text"]


def test_sweep_csv_file_has_a_header_and_a_row_per_sample(sweep_json):
    res, out, _ = sweep_json
    assert res.returncode == 0, res.stderr
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][0] == "t"
    assert {"dof", "index_direct", "direct"} <= set(rows[0])
    assert len(rows) == 22
    assert np.allclose([float(r[0]) for r in rows[1:]], np.linspace(0, 1, 21))


def test_sweep_human_output_names_the_event(capsys):
    args, t_star = crossing_args()
    assert main(["sweep", "3rpr", *args, "--steps", "6", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("3rpr: 7 samples, 7 assembled, 0 failed")
    assert "DKS at t = 0.375" in out
    # and at the path's own coordinate (the plot's abscissa): yaw = φ* = arccos(rp / rb)
    where = out.split("DKS at t = ")[1].split(", index")[0]
    assert abs(float(where.split("yaw = ")[1]) - rpr_concurrent_phi()) < 1e-8


def test_sweep_without_singularity_says_so(capsys):
    assert main(["sweep", "3rpr", "--from-pose", "0.02", "0.01", "0", "0", "0", "0.3",
                 "--to-pose", "0.01", "0.02", "0", "0", "0", "0.35", "--steps", "3",
                 "--quiet"]) == 0
    assert "no singularity found along the path" in capsys.readouterr().out


def test_sweep_trajectory_file(tmp_path, capsys):
    f = tmp_path / "traj.csv"
    f.write_text("t,x,y,z,roll,pitch,yaw\n0,0.02,0.01,0,0,0,0.3\n0.5,0.02,0.01,0,0,0,0.31\n"
                 "1,0.02,0.01,0,0,0,0.32\n", encoding="utf-8")
    assert main(["sweep", "3rpr", "--trajectory", str(f), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["t"] == [0.0, 0.5, 1.0]


# --------------------------------------------------------------------------------------------
# Errors: one line on stderr, nothing on stdout, exit 2 (usage) or 1 (model/analysis)
# --------------------------------------------------------------------------------------------
def check_error(capsys, argv, code):
    assert main(argv) == code
    cap = capsys.readouterr()
    assert cap.out == ""
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith("urdfscrew: error:")
    assert "Traceback" not in cap.err
    return lines[0]


POSE6 = ["0.02", "0.01", "0", "0", "0", "0.3"]


@pytest.mark.parametrize(
    "argv",
    [["sweep", "3rpr", "--from-pose", *POSE6],                       # only --from-pose
     ["sweep", "3rpr", "--to-pose", *POSE6],                         # only --to-pose
     ["sweep", "3rpr", "--from-pose", "0", "0", "0", "--to-pose", *POSE6],  # 3 numbers
     ["sweep", "3rpr", "--from-actuators", "0", "0", "--to-actuators", "0", "0"],  # 2 of 3
     ["sweep", "3rpr", "--from-actuators", "0", "0", "0"],           # only from
     ["sweep", "3rpr"],                                               # no path
     ["sweep", "3rpr", "--from-pose", "nan", *POSE6[1:], "--to-pose", *POSE6],  # NaN
     ["sweep", "3rpr", "--from-pose", *POSE6, "--to-pose", *POSE6, "--steps", "0"],
     ["sweep", "3rpr", "--from-pose", "a", *POSE6[1:], "--to-pose", *POSE6],  # not a number
     ["sweep", "3rpr", "--from-pose", *POSE6, "--to-pose", *POSE6, "--actuators", "nope"]],
)
def test_sweep_usage_errors_exit_2(capsys, argv):
    check_error(capsys, argv, 2)


def test_missing_trajectory_file_exits_2(capsys, tmp_path):
    msg = check_error(capsys, ["sweep", "3rpr", "--trajectory", str(tmp_path / "no.csv")], 2)
    assert "no.csv" in msg


@pytest.mark.parametrize(
    ("text", "word"),
    [("t,x,y,bogus\n0,0,0,0\n1,0,0,0\n", "bogus"),                          # unknown columns
     ("t,x,y,z,roll,pitch,yaw\n0,0.02,0.01,0,0,0,0.3\n0,0.02,0.01,0,0,0,0.3\n", "increasing"),
     ("t,x,y,z,roll,pitch,yaw\n1,0.02,0.01,0,0,0,0.3\n0,0.02,0.01,0,0,0,0.3\n", "increasing"),
     ("t,x,y,z,roll,pitch,yaw\n0,0.02,0.01,0,0,0,0.3\n1,nan,0.01,0,0,0,0.3\n", "finite")],
)
def test_bad_trajectory_files_exit_2(capsys, tmp_path, text, word):
    f = tmp_path / "bad.csv"
    f.write_text(text, encoding="utf-8")
    msg = check_error(capsys, ["sweep", "3rpr", "--trajectory", str(f)], 2)
    assert word in msg


def test_unknown_model_exits_1(capsys, tmp_path):
    check_error(capsys, ["sweep", str(tmp_path / "missing.urdf"), "--from-pose", *POSE6,
                         "--to-pose", *POSE6], 1)


def test_usage_error_through_python_m_has_empty_stdout():
    res = run("sweep", "3rpr", "--from-pose", *POSE6)
    assert res.returncode == 2
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error:")
    assert "--to-pose" in lines[0]


# --------------------------------------------------------------------------------------------
# analyse --json with actuators
# --------------------------------------------------------------------------------------------
def test_analyse_json_with_actuators_has_jacobian_and_singularity():
    res = run("analyse", "3rps", "--actuators", "R1,R2,R3", "--json", "--no-finite")
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert d["actuators"] == ["R1", "R2", "R3"]
    jac = d["jacobian"]
    for key in ("Jx", "Jtheta", "elimination_screws"):
        assert key in jac, key
    assert np.array(jac["Jx"]).shape == (6, 6)
    assert np.array(jac["Jtheta"]).shape == (6, 3)
    assert len(jac["elimination_screws"]) == 3
    assert all(s["kind"] == "line" for s in jac["elimination_screws"])
    sing = d["singularity"]
    for key in ("inverse", "direct", "constraint", "underactuated", "indices", "motions", "text"):
        assert key in sing, key
    assert sing["direct"] is False and sing["text"] == "no singularity"
    assert set(sing["indices"]) == {"inverse", "direct", "constraint"}


def test_analyse_json_at_a_dks_lists_the_motion(capsys):
    phs = rpr_concurrent_phi()
    assert main(["analyse", "3rpr", "--pose", "0", "0", "0", "0", "0", repr(phs), "--json",
                 "--no-finite"]) == 0
    d = json.loads(capsys.readouterr().out)
    sing = d["singularity"]
    assert sing["direct"] is True
    assert sing["indices"]["direct"] < 1e-6
    assert len(sing["motions"]) == 1
    assert same_screw(sing["motions"][0]["plucker"], line(Z, [0, 0, 0]), tol=1e-6)


def test_mixed_path_kinds_and_loop_joint_actuators_are_usage_errors(capsys):
    assert main(["sweep", "3rps", "--from-actuators", "0", "0", "0",
                 "--to-pose", "0", "0", "0.4", "0", "0", "0"]) == 2
    err = capsys.readouterr().err
    assert "give one kind of path" in err and err.count("\n") == 1
    # S2 is a loop joint of the 3-RPS (models/3rps/README.md): not a joint one can actuate.
    assert main(["analyse", "3rps", "--actuators", "P1,P2,S2", "--no-finite"]) == 2
    err = capsys.readouterr().err
    assert "actuator 'S2' is a loop joint" in err and err.count("\n") == 1


# --------------------------------------------------------------------------------------------
# Named poses: only the free coordinates given, the others follow the motion (issue 23)
# --------------------------------------------------------------------------------------------
def test_3rps_roll_sweep_at_z_035_assembles_every_sample_and_reports_the_followed(tmp_path,
                                                                                    capsys):
    # The 3-RPS moves freely in z, roll, pitch; x, y, yaw follow from t_i . A_i = 0
    # (parallel_geometry.rps_followed). Rolling 0 -> 0.2 at z = 0.35, pitch 0 stays inside the
    # workspace (the legs change by a few cm), so every sample assembles.
    from parallel_geometry import rps_followed

    out_csv = tmp_path / "s.csv"
    argv = ["sweep", "3rps", "--from-pose", "z=0.35", "roll=0", "pitch=0", "--to-pose",
            "z=0.35", "roll=0.2", "pitch=0", "--steps", "10", "--quiet"]
    assert main([*argv, "--json", "--csv", str(out_csv)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["complete"] and d["failed"] == []
    assert d["pose"] == {"given": ["z", "roll", "pitch"], "held": {},
                         "followed": ["x", "y", "yaw"]}
    for t, pose, dev in zip(d["t"], d["platform_pose"], d["pose_deviation"], strict=True):
        x, y, yaw = rps_followed(0.35, 0.2 * t, 0.0)
        np.testing.assert_allclose(pose, [x, y, 0.35, 0.2 * t, 0.0, yaw], atol=1e-9)
        assert dev < 1e-10
    with open(out_csv, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert {"x", "y", "z", "roll", "pitch", "yaw", "pose_deviation"} <= set(rows[0])
    assert float(rows[-1]["roll"]) == pytest.approx(0.2, abs=1e-12)
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "11 samples, 11 assembled, 0 failed" in out
    assert "pose: z, roll, pitch given; x, y, yaw followed the motion" in out


def test_trajectory_of_the_free_coordinates_only(tmp_path, capsys):
    from parallel_geometry import rps_followed

    f = tmp_path / "traj.csv"
    f.write_text("t,z,roll,pitch\n0,0.35,0,0\n0.5,0.35,0.05,0.02\n1,0.34,0.1,0.04\n",
                 encoding="utf-8")
    assert main(["sweep", "3rps", "--trajectory", str(f), "--json", "--quiet"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["complete"] and d["pose"]["followed"] == ["x", "y", "yaw"]
    x, y, yaw = rps_followed(0.34, 0.1, 0.04)
    np.testing.assert_allclose(d["platform_pose"][-1], [x, y, 0.34, 0.1, 0.04, yaw],
                               atol=1e-9)


def test_3rps_analyse_sweep_and_map_agree_on_a_partial_named_pose(capsys):
    # Issue 23 §1: z=0.3 alone names one of the 3-RPS's free coordinates (z, roll, pitch); the
    # other two are held at the drawn pose's 0 by every command, and x, y, yaw follow. By hand
    # at zero tilt (R = Rz(yaw)) the three plane constraints t_i . A_i = t_i . p + rp sin(yaw)
    # = 0 sum to 3 rp sin(yaw) = 0: yaw = 0, then x = y = 0. So all three read (0, 0, 0.3, 0,
    # 0, 0), and none tilts.
    want = [0.0, 0.0, 0.3, 0.0, 0.0, 0.0]
    names = ("x", "y", "z", "roll", "pitch", "yaw")
    assert main(["analyse", "3rps", "--no-finite", "--json", "--pose", "z=0.3"]) == 0
    c = json.loads(capsys.readouterr().out)["configuration"]
    np.testing.assert_allclose([c["platform_pose"][k] for k in names], want, atol=1e-10)
    assert c["pose_given"] == {"z": 0.3} and set(c["pose_held"]) == {"roll", "pitch"}
    assert set(c["pose_followed"]) == {"x", "y", "yaw"}
    assert main(["sweep", "3rps", "--from-pose", "z=0.3", "--to-pose", "z=0.4", "--steps",
                 "4", "--json", "--quiet"]) == 0
    d = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(np.array(d["platform_pose"])[:, [0, 1, 3, 4, 5]], 0.0,
                               atol=1e-10)  # a pure z move: no tilt at any sample
    np.testing.assert_allclose(d["platform_pose"][0], want, atol=1e-10)
    assert d["pose"]["given"] == ["z"] and set(d["pose"]["held"]) == {"roll", "pitch"}
    assert main(["map", "3rps", "--over", "pose", "--axis", "z=0.3:0.4:3", "--json",
                 "--quiet"]) == 0
    m = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(m["arrays"]["platform_pose"][0], want, atol=1e-10)
    assert set(m["fixed"]) == {"roll", "pitch"} and m["followed"] == ["x", "y", "yaw"]
    assert main(["analyse", "3rps", "--no-finite", "--pose", "z=0.3"]) == 0
    line = " ".join(capsys.readouterr().out.split())
    assert "z 0.3 given; roll 0, pitch 0 held" in line
    assert "x 0, y 0, yaw 0 followed the motion" in line
    assert main(["sweep", "3rps", "--from-pose", "z=0.3", "--to-pose", "z=0.4", "--steps",
                 "4"]) == 0
    line = " ".join(capsys.readouterr().out.split())
    assert "pose: z given; roll 0, pitch 0 held" in line
    assert "x, y, yaw followed the motion (x 0, y 0, yaw 0)" in line


def test_named_pose_ends_must_name_the_same_coordinates(capsys):
    check_error(capsys, ["sweep", "3rps", "--from-pose", "z=0.35", "roll=0", "--to-pose",
                         "z=0.35", "pitch=0.1"], 2)


def test_a_first_use_of_the_compiled_kernels_says_so_on_stderr(capsys, monkeypatch):
    from urdfscrew.batch import kinematics_kernels as kk

    monkeypatch.setattr(kk, "compile_pending", lambda: True)  # as with an empty numba cache
    argv = ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.01", "0",
            "0", "--quiet"]
    assert main([*argv, "--steps", "20"]) == 0
    err = capsys.readouterr().err
    assert err.count("urdfscrew: compiling kernels, once: ~") == 1
    assert main([*argv, "--steps", "4"]) == 0  # too few samples to compile anything
    assert "compiling" not in capsys.readouterr().err


def test_the_text_report_names_the_files_written(tmp_path, capsys):
    from urdfscrew.cli.main import main

    csv, png = tmp_path / "s.csv", tmp_path / "s.png"
    assert main(["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.01",
                 "0", "0", "--steps", "3", "--csv", str(csv), "--plot", str(png)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-2:] == [f"wrote {csv}", f"wrote {png}"]
    assert csv.exists() and png.exists()


def test_steps_with_a_trajectory_is_a_usage_error(tmp_path, capsys):
    # A trajectory's samples are its rows: --steps (the intervals of a linear path) would be
    # silently ignored.
    from urdfscrew.cli.main import main

    tr = tmp_path / "t.csv"
    tr.write_text("t,P1,P2,P3\n0,0,0,0\n1,0.01,0,0\n")
    assert main(["sweep", "3rps", "--trajectory", str(tr), "--steps", "5"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--steps sets the intervals of a linear path" in err
