"""Transmission and effort options of sweep and map: usage errors in one line (exit 2)."""

from __future__ import annotations

import pytest

from urdfscrew.cli.main import main


@pytest.mark.parametrize("extra", [["--index", "effort"], ["--good-transmission", "1.5"]])
def test_map_performance_usage_errors(capsys, extra):
    rc = main(["map", "3rpr", "--over", "pose", "--axis", "x=-0.1:0.1:3", *extra])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error: --")


def test_sweep_load_point_without_load_is_a_usage_error(capsys):
    rc = main(["sweep", "3prs", "--from-actuators", "0", "0", "0", "--to-actuators", "0.1", "0",
               "0", "--load-point", "0", "0", "0"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == "" and err.strip().startswith("urdfscrew: error: --load-point")
