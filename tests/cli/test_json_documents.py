"""Every JSON document the CLI writes starts with the version keys (issue 27 §2).

``urdfscrew_version`` is the installed package's version (its metadata, read independently of
the code that writes it) and ``schema`` the JSON layout version documented in docs/analysis.md.
"""

from __future__ import annotations

import json
import re
from importlib.metadata import version
from pathlib import Path

import pytest

from urdfscrew.cli.main import main

DOC = Path(__file__).resolve().parents[2] / "docs" / "analysis.md"

COMMANDS = {
    "analyse": ["analyse", "3rpr", "--no-finite", "--json"],
    "sweep": ["sweep", "3rpr", "--from-actuators", "0.3", "0.3", "0.3", "--to-actuators",
              "0.31", "0.3", "0.3", "--steps", "2", "--json", "--quiet"],
    "map": ["map", "3rpr", "--over", "actuators", "--axis", "R1_base=0.3:0.31:2", "--json",
            "--quiet"],
    "models": ["models", "--json"],
    "pairs": ["pairs", "--json"],
}


def documented_schema() -> int:
    """The schema number docs/analysis.md gives (``"schema": N``)."""
    return int(re.search(r'"schema":\s*(\d+)', DOC.read_text(encoding="utf-8")).group(1))


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_json_document_starts_with_the_version_and_the_schema(command, capsys):
    assert main(COMMANDS[command]) in (0, 1)
    d = json.loads(capsys.readouterr().out)
    assert list(d)[:2] == ["urdfscrew_version", "schema"]
    assert d["urdfscrew_version"] == version("urdfscrew")
    assert d["schema"] == documented_schema()


def test_analyse_gives_q_with_its_joint_names(capsys):
    # the 3-RPR: three R-P-R limbs; limb 1 in the tree (3 joints), limbs 2 and 3 close at the
    # platform through loop revolutes (2 tree joints each): 7 coordinates, one per joint
    assert main(COMMANDS["analyse"]) == 0
    conf = json.loads(capsys.readouterr().out)["configuration"]
    assert len(conf["q_names"]) == len(conf["q"]) == 3 + 2 + 2
    assert {"R1_base", "P1", "R1_platform", "R2_base", "P2", "R3_base", "P3"} == set(
        conf["q_names"])
