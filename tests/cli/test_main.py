"""Tests of the command line: urdfscrew.cli.main and python -m urdfscrew."""

import json
import subprocess
import sys

import pytest

from urdfscrew.cli.main import main


def run(*args):
    return subprocess.run(
        [sys.executable, "-m", "urdfscrew", *args], capture_output=True, text=True, timeout=120
    )


def test_pairs_human_output_lists_the_seven_pairs(capsys):
    assert main(["pairs"]) == 0
    out = capsys.readouterr().out
    for word in [
        "revolute",
        "prismatic",
        "cylindrical",
        "universal",
        "spherical",
        "planar",
        "helical",
    ]:
        assert word in out
    # Spherical pair: all forces through its centre (seed §3.1.5).
    assert "all forces through (0, 0, 0)" in out
    assert "H pitch 0.1)" in out.splitlines()[0]  # the default pitch, said in the header


def test_pairs_pitch_zero_prints_without_a_sign(capsys):
    assert main(["pairs", "--pitch", "-0"]) == 0
    assert "H pitch 0)" in capsys.readouterr().out.splitlines()[0]


def test_pairs_json_orders():
    res = run("pairs", "--json")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    orders = {p["symbol"]: p["constraint"]["order"] for p in data["pairs"]}
    assert orders == {"R": 5, "P": 5, "C": 4, "U": 4, "S": 3, "E": 3, "H": 5}


def test_usage_errors_are_one_line_exit_2():
    for args in (["nonsense"], ["pairs", "--pitch", "abc"], []):
        res = run(*args)
        assert res.returncode == 2
        assert res.stdout == ""
        lines = res.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("urdfscrew: error:")
        assert "Traceback" not in res.stderr


def test_pose_options_document_the_convention_and_the_deviation(capsys):
    for cmd, opt in (("analyse", "--pose"), ("sweep", "--from-pose")):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        out = " ".join(capsys.readouterr().out.split())
        assert opt in out
        assert "URDF roll-pitch-yaw about the fixed axes x, y, z" in out
        assert "R = Rz(yaw) Ry(pitch) Rx(roll)" in out and "1e-6 L" in out
    # An 8-digit pose of the tilted 3-RPS: accepted, the deviation printed with the residual.
    assert main(["analyse", "3rps", "--pose", "0.00172039", "0.00445752", "0.37", "0.3", "-0.2",
                 "-0.03032588", "--no-finite"]) == 0
    assert "pose deviation" in capsys.readouterr().out.splitlines()[0]


@pytest.mark.parametrize("argv", [["analyse", "3rps"], ["pairs"],
                                  ["sweep", "3rps", "--from-actuators", "0", "0", "0",
                                   "--to-actuators", "0.01", "0", "0", "--steps", "3"]])
def test_an_unknown_kernel_backend_fails_every_command(argv, monkeypatch, capsys):
    # Checked before any work: a sweep of 4 samples (below the compiled batch size) and a
    # single analysis never reach the SVD backend, and must not pass silently.
    monkeypatch.setenv("URDFSCREW_KERNELS", "fast")
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["urdfscrew: error: URDFSCREW_KERNELS='fast' is not a backend; use one of:"
                   " numpy, compiled"]


def test_control_characters_in_a_name_do_not_break_the_error_line(tmp_path, capsys):
    # a link name holding &#10; (newline), a right-to-left override and a line separator that
    # the error names: one line, a fake "Traceback" line impossible, nothing reordered
    p = tmp_path / "nl.urdf"
    p.write_text('<robot name="r"><link name="base"/><link name="x&#10;Traceback (most recent'
                 ' call last):&#10;y&#x202e;gnp&#x2028;z"/></robot>')
    assert main(["analyse", str(p)]) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"urdfscrew: error: {p}: ")
    assert err.count("\n") == 1 and len(err.splitlines()) == 1
    assert "x\\nTraceback (most recent call last):\\ny\\u202egnp\\u2028z" in err
    assert "\u202e" not in err and "\u2028" not in err


def test_control_characters_in_a_warning_do_not_break_its_line(tmp_path, capsys):
    import reader_fixtures as fx

    files = fx.epr_files(fx.five_bar())
    files["robot.yaml"] += '"odd\\nkey\\e[31m": 1\n'  # an unknown key: a warning naming it
    paths = fx.write(tmp_path, files)
    assert main(["analyse", str(paths["robot.urdf"]), "--no-finite"]) == 0
    warnings = [ln for ln in capsys.readouterr().err.splitlines() if "unknown keys" in ln]
    assert len(warnings) == 1 and warnings[0].startswith("urdfscrew: warning: ")
    assert warnings[0].endswith("ignored unknown keys odd key\\x1b[31m")  # names: one line


@pytest.mark.parametrize("argv", [["analyse", "3rps", "--no-finite", "--json"],
                                  ["analyse", "3rps", "--no-finite"], ["pairs"]])
def test_a_standard_output_that_refuses_the_report_is_one_line(argv):
    # Issue 22: `analyse --json > /dev/full` ended in a traceback (OSError ENOSPC from print).
    with open("/dev/full", "w") as full:
        res = subprocess.run([sys.executable, "-m", "urdfscrew", *argv], stdout=full,
                             stderr=subprocess.PIPE, text=True, timeout=120)
    assert res.returncode == 2
    lines = res.stderr.splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("urdfscrew: error: cannot write the standard output: ")


def test_a_closed_reader_still_ends_quietly():
    # `urdfscrew ... | head -1`: the reader goes away (EPIPE); that stays exit 0, silent.
    res = subprocess.run(f"{sys.executable} -m urdfscrew pairs | head -c 1 > /dev/null",
                         shell=True, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and res.stderr == ""


def test_a_file_error_no_command_reported_names_the_file(monkeypatch, capsys):
    # A map resumed onto a finished store wrote into a folder that was gone, and the user read
    # "cannot write the standard output: No such file or directory": the file, not stdout.
    from urdfscrew.cli import pairs_command

    def fails(args):
        raise FileNotFoundError(2, "No such file or directory", "/gone/m.npz.partial/x.json")

    monkeypatch.setattr(pairs_command, "run", fails)  # looked up when the parser is built
    assert main(["pairs"]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert line == "urdfscrew: error: /gone/m.npz.partial/x.json: No such file or directory"


def _blas_threads() -> list[int]:
    from threadpoolctl import threadpool_info

    return [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


def test_a_command_runs_blas_on_one_thread_and_gives_the_callers_setting_back(monkeypatch,
                                                                            capsys):
    from threadpoolctl import threadpool_limits

    cli_main = sys.modules["urdfscrew.cli.main"]  # the module (the package exports main)

    for v in cli_main.BLAS_THREAD_VARIABLES:
        monkeypatch.delenv(v, raising=False)
    seen = []
    monkeypatch.setattr(cli_main, "_run", lambda *a: seen.append(_blas_threads()) or 0)
    with threadpool_limits(limits=2, user_api="blas"):  # the caller's setting
        before = _blas_threads()
        assert main(["models"]) == 0
        assert _blas_threads() == before
    assert seen and seen[0] and set(seen[0]) == {1}


def test_the_environments_blas_threads_are_left_as_set(monkeypatch):
    from threadpoolctl import threadpool_limits

    cli_main = sys.modules["urdfscrew.cli.main"]  # the module (the package exports main)

    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    seen = []
    monkeypatch.setattr(cli_main, "_run", lambda *a: seen.append(_blas_threads()) or 0)
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        assert main(["models"]) == 0
    assert seen == [before]
