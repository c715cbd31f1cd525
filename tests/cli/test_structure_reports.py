"""``analyse`` on a rigid structure, ``--load`` on a linkage, and counted nouns in messages.

The structure is the generic spatial 4R of tests/structure_fixtures.py (the docstring of
tests/analysis/test_structure.py derives mobility 0: every joint rate is zero in every motion,
so the actuator R1 cannot move).
"""

from __future__ import annotations

import pytest

from structure_fixtures import skew_4r
from urdfscrew.cli.main import main


def cli(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_a_structure_with_a_platform_is_not_reported_as_good(capsys, tmp_path):
    rc, out, _ = cli(capsys, "analyse", skew_4r(tmp_path), "--no-finite", "--platform", "L2")
    assert rc == 0
    assert "no singularity" not in out and "(good)" not in out and "LTI" not in out
    assert "transmission: not defined (the platform cannot move: 0 DOF)" in out
    assert "actuators (R1): locked DOF 0 (cannot move: the structure locks it)" in out
    assert "1 actuators" not in out and "1 actuator for 0 DOF" in out


def test_a_structure_as_a_linkage_says_the_actuators_cannot_move(capsys, tmp_path):
    rc, out, _ = cli(capsys, "analyse", skew_4r(tmp_path), "--no-finite", "--no-platform")
    assert rc == 0
    assert "the actuators drive it" not in out
    assert "actuators (R1): locked mobility 0 (cannot move: the linkage is a structure" in out


def test_load_on_a_linkage_names_the_missing_platform(capsys):
    rc, out, err = cli(capsys, "analyse", "fivebar", "--no-finite", "--no-platform", "--load",
                       "0", "0", "-30", "0", "0", "0")
    assert rc == 2 and out == ""
    lines = err.strip().splitlines()
    assert lines == ["urdfscrew: error: --load needs a platform (the load acts on it): name one"
                     " with --platform LINK"]


def test_actuator_values_count_one_actuator_in_the_singular(capsys):
    rc, _, err = cli(capsys, "analyse", "fivebar", "--no-finite", "--actuators", "R1_base",
                     "--actuator-values", "0.1", "0.2")
    assert rc == 2
    assert "for 1 actuator (R1_base)" in err and "1 actuators" not in err


@pytest.mark.parametrize("over", ["actuators"])
def test_map_axis_message_has_no_a_actuators(capsys, over):
    rc, _, err = cli(capsys, "map", "3rps", "--over", over, "--axis", "bogus=0:1:3")
    assert rc == 2
    assert "a actuators" not in err and "'bogus' is not a coordinate of the map" in err


def test_the_transmission_line_says_which_actuator_cannot_move(capsys, tmp_path):
    from structure_fixtures import locked_r1

    rc, out, _ = cli(capsys, "analyse", locked_r1(tmp_path), "--no-finite", "--platform", "P")
    assert rc == 0
    assert "n/a for R1: cannot move in the mechanism" in " ".join(out.split())


def test_under_actuation_by_one_actuator_is_singular(capsys):
    # the five-bar has 2 DOF (models/fivebar/README.md): one actuator leaves one uncontrolled
    rc, out, _ = cli(capsys, "analyse", "fivebar", "--no-finite", "--actuators", "R1_base")
    assert rc == 0
    assert "under-actuated: 1 actuator for 2 DOF" in " ".join(out.split())


def test_one_actuator_value_on_a_structure_is_counted_in_the_singular(capsys, tmp_path):
    # the structure has 0 freedoms: R1's value, off its drawn 0, cannot be reached
    rc, out, err = cli(capsys, "analyse", skew_4r(tmp_path), "--no-finite", "--platform", "L2",
                       "--actuator-values", "0.1")
    assert rc == 1 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error: ")
    assert "the actuator value over-determines the 0 freedoms it controls (1 relation)" in err
