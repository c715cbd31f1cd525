"""The ``map`` command: its report, outputs and bad input (one-line errors, exit codes)."""

import json
import subprocess
import sys
import time

import numpy as np
import pytest

from urdfscrew.cli.main import main

RPS = ["map", "3rps", "--over", "actuators", "--axis", "P1=-0.12:0.0:5", "--axis",
       "P2=0.0:0.15:4"]


def run(*args, cwd=None, timeout=300):
    return subprocess.run([sys.executable, "-m", "urdfscrew", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd)


@pytest.fixture(scope="module")
def rps_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("map")
    res = run(*RPS, "--out", str(d / "m.npz"), "--plot", str(d / "m.png"), "--quiet")
    return res, d


def test_report_outputs_and_stored_keys(rps_run):
    res, d = rps_run
    assert res.returncode == 0, res.stderr
    out = res.stdout
    assert "20 cells, 11 reachable" in out
    # P3 is on no axis and not --fix'ed: held at the drawn value, which the report says (the
    # bundled 3-RPS is drawn assembled at q = 0, so P3 = 0).
    assert "held P3 = 0;" in out
    assert "not reachable: 9 cells: the loops cannot be closed" in out
    assert "boundary points: 6 DKS (6 on the reachable set's edge)" in out
    assert "the reachable set ends here along P" in out
    assert f"wrote {d / 'm.npz'}" in out and f"wrote {d / 'm.png'}" in out
    assert (d / "m.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with np.load(d / "m.npz") as data:
        assert data["reachable"].shape == (5, 4) and data["q"].shape[:2] == (5, 4)
        assert data["reachable"].sum() == 11
        assert list(data["axis_names"]) == ["P1", "P2"]
        assert list(data["boundary_kind"]) == ["DKS"] * 6
        assert data["boundary_coordinates"].shape == (6, 2)
        meta = json.loads(str(data["meta_json"]))
        assert meta["over"] == "actuators" and meta["shape"] == [5, 4]
    assert not (d / "m.npz.partial").exists()


def test_json(tmp_path):
    res = run(*RPS[:6], "--json", "--quiet", "--axis", "P2=0.0:0.05:2")
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    for key in ("model", "over", "axes", "shape", "cells", "reachable_cells", "boundaries",
                "arrays", "generic_constraint_order", "tolerance", "unreachable", "reasons"):
        assert key in d
    assert d["shape"] == [5, 2] and len(d["arrays"]["index_direct"]) == 5
    assert all(p["kind"] == "DKS" for p in d["boundaries"])


@pytest.mark.parametrize("extra, match", [
    (["--axis", "P1=0:1"], "NAME=LO:HI:N"),
    (["--axis", "bogus=0:1:3"], "'bogus' is not a coordinate of the map (--over actuators)"),
    (["--axis", "P1=0:0.1:3", "--fix", "P1=0"], "both on an axis and fixed"),
    (["--axis", "P1=0:0.1:3", "--fix", "P2"], "NAME=VALUE"),
    (["--axis", "P1=0:0.1:3", "--out", "m.csv"], "must end in .npz or .zarr"),
    (["--axis", "P1=0:0.1:3", "--plot", "m.jpg"], "must be a .png"),
    (["--axis", "P1=0:0.1:3", "--slice", "P1=0"], "--slice goes with --plot"),
    (["--axis", "P1=0:0.1:3", "--axis", "P2=0:0.1:3", "--axis", "P3=0:0.1:3", "--plot",
      "m.png"], "give --slice NAME=VALUE for all but two"),
    (["--axis", "P1=0:0.1:3", "--workers", "0"], "--workers must be at least 1"),
    (["--axis", "P1=0:0.1:3", "--over", "q", "--axis", "q99=0:1:3"],
     "'q99' is not a coordinate of the map (--over q); accepted: a joint of one coordinate"),
    ([], "--axis"),  # required (argparse's words; the option named)
])
def test_usage_errors(tmp_path, capsys, extra, match):
    code = main(["map", "3rps", "--over", "actuators", *extra])
    err = capsys.readouterr().err
    assert code == 2
    assert match in err and err.count("\n") == 1 and "Traceback" not in err


def test_unreachable_scheduler_fails_fast():
    pytest.importorskip("distributed")
    start = time.monotonic()
    res = run(*RPS[:4], "--axis", "P1=0:0.01:2", "--dask", "tcp://127.0.0.1:9", "--quiet",
              timeout=120)
    assert time.monotonic() - start < 60
    assert res.returncode == 2
    assert "cannot reach a Dask scheduler" in res.stderr
    assert res.stderr.count("\n") == 1 and "Traceback" not in res.stderr


@pytest.mark.parametrize("over", ["actuators", "q", "pose"])
def test_a_linkage_without_platform_is_one_line_exit_1(capsys, over):
    axis = "x=0:0.1:3" if over == "pose" else "RA=0:0.5:3"
    code = main(["map", "fourbar", "--over", over, "--axis", axis, "--quiet"])
    err = capsys.readouterr().err
    assert code == 1
    assert "fourbar: no platform" in err and "--platform" in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_a_q_map_report_holds_only_what_is_held(capsys):
    # The fivebar moves in two freedoms: an axis over R1_base (q0) holds one more joint, the
    # other actuator R2_base, at its drawn value (0); the elbows follow.
    code = main(["map", "fivebar", "--over", "q", "--axis", "q0=-0.3:0.3:5", "--quiet"])
    out = " ".join(capsys.readouterr().out.split())
    assert code == 0
    assert "held R2_base = 0;" in out and "R1_elbow, R2_elbow follow" in out
    assert "held q" not in out


def test_no_reachable_cell_exits_1(capsys):
    code = main([*RPS[:4], "--axis", "P1=-0.3:-0.25:2", "--fix", "P2=0.3", "--quiet"])
    out = capsys.readouterr().out
    assert code == 1
    assert "no cell could be assembled" in out


def test_rerun_with_the_same_out_resumes(rps_run):
    res, d = rps_run
    with np.load(d / "m.npz") as data:
        before = {k: data[k] for k in ("reachable", "index_direct", "q")}
    again = run(*RPS, "--out", str(d / "m.npz"), "--quiet")
    assert again.returncode == 0, again.stderr
    assert "resumed: 1 finished chunk read back from the output" in again.stdout
    # the file held the map complete: nothing was written, and the report says so
    assert "wrote" not in again.stdout
    assert f"{d / 'm.npz'} already held this map complete: read back, not written again" \
        in again.stdout
    with np.load(d / "m.npz") as data:
        for k, v in before.items():
            assert np.array_equal(data[k], v, equal_nan=True)


def test_json_of_a_large_map_leaves_the_arrays_to_out(monkeypatch, capsys):
    import urdfscrew.cli.map_command as cli_map

    monkeypatch.setattr(cli_map, "JSON_ARRAYS_MAX", 3)
    code = main([*RPS[:6], "--axis", "P2=0.0:0.05:2", "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["arrays"] is None and d["cells"] == 10
    assert any("--out" in n for n in d["notes"])


def test_3rps_roll_pitch_pose_map_has_every_cell_reachable(capsys):
    # The 3-RPS moves freely in z, roll, pitch (x, y, yaw follow: parallel_geometry.rps_followed).
    # A map over roll and pitch gives those two; z, the remaining free coordinate, is held at
    # the drawn configuration's 0.35, and x, y, yaw follow. |roll|, |pitch| ≤ 0.2 at z = 0.35
    # keeps every leg within its stroke, so every cell is reachable.
    from parallel_geometry import rps_followed

    argv = ["map", "3rps", "--over", "pose", "--axis", "roll=-0.2:0.2:5", "--axis",
            "pitch=-0.2:0.2:5", "--quiet"]
    assert main([*argv, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["reachable_cells"] == d["cells"] == 25
    assert d["fixed"] == {"z": pytest.approx(0.35, abs=1e-12)}
    assert d["followed"] == ["x", "y", "yaw"]
    poses = np.array(d["arrays"]["platform_pose"], dtype=float)
    for i, roll in enumerate(np.linspace(-0.2, 0.2, 5)):
        for j, pitch in enumerate(np.linspace(-0.2, 0.2, 5)):
            x, y, yaw = rps_followed(0.35, roll, pitch)
            np.testing.assert_allclose(poses[i, j], [x, y, 0.35, roll, pitch, yaw], atol=1e-9)
    assert np.nanmax(np.array(d["arrays"]["pose_deviation"], dtype=float)) < 1e-10
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "25 cells, 25 reachable; held z = 0.35; x, y, yaw follow the motion" in out.replace(
        "\n    ", " ")


def test_pose_map_over_a_dependent_coordinate_is_refused(capsys):
    assert main(["map", "3rps", "--over", "pose", "--axis", "x=-0.01:0.01:3", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "x is not a free coordinate" in err and "z, roll, pitch" in err
    assert err.count("\n") == 1


def test_held_pose_coordinate_at_zero_prints_without_a_sign(capsys):
    # The 3-RPS is drawn with its platform parallel to the base (models/3rps/README.md): pitch
    # 0, held on a z × roll map. Its roll-pitch-yaw may come out as -0.0: it prints as 0.
    argv = ["map", "3rps", "--over", "pose", "--axis", "z=0.3:0.4:2", "--axis",
            "roll=-0.1:0.1:2", "--no-boundaries", "--quiet"]
    assert main(argv) == 0
    out = capsys.readouterr().out.replace("\n    ", " ")
    assert "; held pitch = 0; x, y, yaw follow the motion" in out


def test_an_index_equal_at_every_cell_names_no_smallest_cell(capsys):
    # The planar 3-RPR's constraint index is that of a plane-bound platform: its constraint
    # wrenches (two moments and a force out of the plane) are the same at every pose, so it is
    # one value over the map: "at every reachable cell", not a cell picked by round-off.
    from urdfscrew.cli.main import main

    assert main(["map", "3rpr", "--over", "pose", "--axis", "x=-0.1:0.1:3", "--fix",
                 "yaw=0.3"]) == 0
    out = capsys.readouterr().out
    (line,) = [ln for ln in out.splitlines() if "constraint index (CS)" in ln]
    assert "at every reachable cell" in line and "smallest at" not in line
    assert "smallest at x =" in next(ln for ln in out.splitlines() if "direct index" in ln)


def test_a_slice_between_grid_values_says_which_value_is_drawn(tmp_path, capsys):
    # P3 over 8 values from -0.05 to 0.05 (spacing 0.1/7): 0 is not one of them; the nearest
    # are ±0.05/7 = ±0.00714286 (argmin takes the first, the negative one).
    from urdfscrew.cli.main import main

    assert main(["map", "3rps", "--over", "actuators", "--axis", "P1=-0.05:0.05:2", "--axis",
                 "P2=-0.05:0.05:2", "--axis", "P3=-0.05:0.05:8", "--slice", "P3=0",
                 "--no-boundaries", "--plot", str(tmp_path / "m.png")]) == 0
    err = capsys.readouterr().err
    assert "--slice P3=0: drawn at the nearest grid value, P3 = -0.00714286" in err


def test_a_first_use_of_the_compiled_kernels_in_a_map_says_so_on_stderr(capsys, monkeypatch):
    from urdfscrew.batch import kinematics_kernels as kk
    from urdfscrew.cli.main import main

    monkeypatch.setattr(kk, "compile_pending", lambda: True)  # as with an empty numba cache
    argv = ["map", "3rpr", "--over", "pose", "--fix", "yaw=0.3", "--no-boundaries", "--quiet"]
    assert main([*argv, "--axis", "x=-0.1:0.1:4", "--axis", "y=-0.1:0.1:4"]) == 0
    assert capsys.readouterr().err.count("urdfscrew: compiling kernels, once: ~") == 1
    assert main([*argv, "--axis", "x=-0.1:0.1:3"]) == 0  # too few cells to compile anything
    assert "compiling" not in capsys.readouterr().err
