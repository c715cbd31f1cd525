"""What ``analyse`` and ``sweep`` print about redundancy and idle freedoms (issue 24).

Expected values are derived in ``tests/analysis/test_redundancy.py`` (the same mechanisms): the
planar 4-RRR has 3 DOF and 4 actuated base joints (one relation among their rates, c ∝
(1, −1, 1, −1) at the drawn configuration by symmetry); the Panda at a regular configuration has
a 6-DOF hand, one arm self-motion and one finger freedom; the 7R with all joints driven has one
actuated self-motion.
"""

from __future__ import annotations

import json

import pytest

from redundant_mechanisms import planar_rrr, srs7
from urdfscrew.cli.main import main

HEADLINE = "actuation redundant: 4 actuators for 3 DOF (1 redundant)"


def cli(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture
def rrr4(tmp_path):
    path = tmp_path / "4rrr.urdf"
    path.write_text(planar_rrr(4))
    return str(path)


def test_planar_4rrr_text_names_the_redundant_actuator(capsys, rrr4):
    rc, out, _ = cli(capsys, "analyse", rrr4, "--no-finite")
    assert rc == 0
    lines = out.splitlines()
    assert "  " + HEADLINE in lines
    i = lines.index("  " + HEADLINE)
    assert lines[i + 1].startswith("    - over-determined: the 4 actuator values must satisfy 1")
    assert "θ̇(RA1) - θ̇(RA2) + θ̇(RA3) - θ̇(RA4) = 0" in " ".join(lines[i + 1: i + 3])


def test_planar_4rrr_json_names_the_redundant_actuator(capsys, rrr4):
    rc, out, _ = cli(capsys, "analyse", rrr4, "--no-finite", "--json")
    assert rc == 0
    red = json.loads(out)["mobility"]["actuation_redundancy"]
    assert (red["actuators"], red["dof"], red["redundant"], red["over_determined"]) == (4, 3, 1, 1)
    assert red["text"] == HEADLINE
    assert red["relations"][0] == pytest.approx({"RA1": 1, "RA2": -1, "RA3": 1, "RA4": -1},
                                                abs=1e-9)
    assert red["self_motions"] == []


def test_panda_idle_split_in_text_and_json(capsys):
    q = ["0.3", "0.5", "-0.4", "-1.1", "0.2", "1.7", "-0.3", "0.01", "0.01"]
    rc, out, _ = cli(capsys, "analyse", "panda", "--q", *q, "--no-finite")
    assert rc == 0
    assert "  mechanism mobility: 8 (idle 2: 1 self-motion, 1 appendage); Grübler–Kutzbach: 8" \
        in out.splitlines()
    rc, out, _ = cli(capsys, "analyse", "panda", "--q", *q, "--no-finite", "--json")
    mob = json.loads(out)["mobility"]
    assert mob["idle"] == 2
    assert mob["idle_kinds"] == {"self_motion": 1, "appendage": 1, "loop_spin": 0}


def test_srs7_text_gives_the_self_motion(capsys, tmp_path):
    path = tmp_path / "srs7.urdf"
    path.write_text(srs7(actuators="J1,J2,J3,J4,J5,J6,J7"))
    rc, out, _ = cli(capsys, "analyse", str(path), "--q", "0.3", "0.5", "-0.4", "1.1", "0.2",
                     "0.7", "-0.3", "--no-finite")
    assert rc == 0
    assert "  actuation redundant: 7 actuators for 6 DOF (1 redundant)" in out.splitlines()
    assert "self-motion of the actuated joints (the platform stays still)" in out
    assert "singularity: no singularity" in out
    assert "has lost a motion" not in out


def test_sweep_help_documents_the_trajectory_columns(capsys):
    with pytest.raises(SystemExit):
        main(["sweep", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "x,y,z,roll,pitch,yaw" in text
    assert "the actuated joints by name" in text
    assert "q0,q1,...,q<nq-1>" in text
