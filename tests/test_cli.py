"""Tests of the command line: urdfscrew.cli and python -m urdfscrew."""

import json
import subprocess
import sys

from urdfscrew.cli import main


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
