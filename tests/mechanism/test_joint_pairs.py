"""S, U and C written as chains of 1-DOF joints are named and drawn as the pairs (issue 27 §3).

The expected pair counts of the bundled models come from their descriptions in
models/README.md ("3-RPS": per limb an R, a P and an S), not from the code.
"""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest

import urdfscrew as us
from urdf_builders import joint, link, loop_joint, robot
from urdfscrew.cli.main import main
from urdfscrew.mechanism.pairs import joint_pairs, pair_names

README = Path(__file__).resolve().parents[2] / "models" / "README.md"


def described_pairs(model: str) -> Counter:
    """The pairs of a bundled model from its README row: ``n-ABC`` is n limbs of A, B, C."""
    for row in README.read_text(encoding="utf-8").splitlines():
        if row.startswith(f"| `{model}` |"):
            n, letters = re.search(r"(\d+)-([RPSUC]+)\b", row.split("|")[2]).groups()
            return Counter({k: int(n) * v for k, v in Counter(letters).items()})
    raise AssertionError(f"{model} is not in models/README.md")


@pytest.mark.parametrize("model", ["3rps", "6ups", "3upu", "3prs"])
def test_the_pairs_of_a_bundled_model_are_those_of_its_description(model):
    assert Counter(p.kind for p in joint_pairs(us.load(model))) == described_pairs(model)


@pytest.mark.parametrize("model", ["3rps", "6ups"])
def test_each_limb_reads_as_its_pairs(model):
    # "3-RPS": every limb is R, P, S in order; "6-UPS": U, P, S (README)
    letters = re.search(r"\d+-([RPSUC]+)", next(
        r for r in README.read_text(encoding="utf-8").splitlines()
        if r.startswith(f"| `{model}` |"))).group(1)
    mech = us.load(model)
    pairs = {p.name: p for p in joint_pairs(mech)}
    for lb in mech.limbs:
        names = pair_names(lb.joints, list(pairs.values()))
        assert "".join(pairs[n].kind for n in names) == letters, names


def test_the_report_names_limb_1_of_the_3rps_as_its_pairs(capsys):
    assert main(["analyse", "3rps", "--no-finite"]) == 0
    limb_lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("limb ")]
    # each limb R, P, S (README "3-RPS"): limb 1's S written as S1_x, S1_y, S1_z reads S1
    assert limb_lines == ["limb 1 (R1, P1, S1):", "limb 2 (R2, P2, S2):",
                          "limb 3 (R3, P3, S3):"]


def test_the_html_view_draws_each_s_and_u_once():
    pytest.importorskip("plotly")
    from urdfscrew.figures.interactive import view

    fig = view(us.load("6ups"))
    points = {t.meta["system"]: len(t.x) for t in fig.data
              if t.meta and t.meta.get("part") == "joints"}
    assert points == {"universal joints": 6, "prismatic joints": 6, "spherical joints": 6}


def test_the_json_names_the_pairs(capsys):
    import json

    assert main(["analyse", "6ups", "--no-finite", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert Counter(p["kind"] for p in d["pairs"]) == described_pairs("6ups")
    u1 = next(p for p in d["pairs"] if p["name"] == "U1")
    assert u1 == {"name": "U1", "kind": "U", "type": "universal", "joints": ["U1_1", "U1_2"]}
    assert d["limbs"][0]["pairs"] == ["U1", "P1", "S1"]


@pytest.mark.parametrize("model,drawn", [("3rps", {"revolute": 3, "prismatic": 3,
                                                    "spherical": 3}),
                                         ("6ups", {"universal": 6, "prismatic": 6,
                                                   "spherical": 6})])
def test_the_pictures_draw_one_marker_per_pair(model, drawn):
    # README: 3-RPS and 6-UPS; every S (macro or loop joint) a spherical marker, every U a
    # universal one: none of them a circle (revolute)
    # (the PNG's markers and legend and the HTML's traces are drawn from the scene's joints)
    from urdfscrew.analysis.mechanism_analysis import analyse
    from urdfscrew.figures.scene import scene

    mech = us.load(model)
    state = mech.assemble()
    sc = scene(mech, state, analyse(mech, state, finite=False, singularities=False), ())
    assert Counter(j.type for j in sc.joints) == Counter(drawn)


def _chain(*joints_: str, extra: tuple[str, ...] = ()) -> str:
    names = {j.split('"')[5] for j in joints_} | {j.split('"')[7] for j in joints_}
    return robot(*(link(n) for n in sorted(names)), *joints_, *extra,
                 '<mechanism base="base" platform="c"/>')


def test_three_revolutes_at_one_point_are_an_s_whatever_their_names():
    text = _chain(joint("a", "revolute", "base", "l1", xyz="0.1 0.2 0.3", axis="1 0 0"),
                  joint("b", "revolute", "l1", "l2", axis="0 1 1"),
                  joint("c", "revolute", "l2", "c", axis="0 0 1"))
    pairs = joint_pairs(us.Mechanism.from_urdf_string(text))
    assert [(p.name, p.kind, p.joints) for p in pairs] == [("a+b+c", "S", ("a", "b", "c"))]


def test_revolutes_with_a_link_length_between_them_stay_revolutes():
    text = _chain(joint("a", "revolute", "base", "l1", axis="1 0 0"),
                  joint("b", "revolute", "l1", "c", xyz="0 0 0.1", axis="0 1 0"))
    pairs = joint_pairs(us.Mechanism.from_urdf_string(text))
    assert [p.kind for p in pairs] == ["R", "R"]


def test_a_revolute_and_a_coaxial_prismatic_at_one_point_are_a_c():
    text = _chain(joint("C1_R", "revolute", "base", "l1", axis="0 0 1"),
                  joint("C1_P", "prismatic", "l1", "c", axis="0 0 1"))
    (pair,) = joint_pairs(us.Mechanism.from_urdf_string(text))
    assert (pair.name, pair.kind, pair.type) == ("C1", "C", "cylindrical")


def test_a_body_that_carries_another_joint_breaks_the_group():
    # l1 also carries the loop joint: the body between a and b is a link of its own
    text = _chain(joint("a", "revolute", "base", "l1", axis="1 0 0"),
                  joint("b", "revolute", "l1", "c", axis="0 1 0"),
                  joint("d", "revolute", "base", "m", xyz="0.2 0 0", axis="0 0 1"),
                  extra=(loop_joint("L", "spherical", "m", "l1"),))
    pairs = joint_pairs(us.Mechanism.from_urdf_string(text))
    assert [p.kind for p in pairs if p.joints[0] in ("a", "b")] == ["R", "R"]


def test_axes_meeting_far_from_the_joints_are_no_pair():
    # The Agile Eye's revolute axes all meet at its centre, but its joints sit on links apart
    # (models/README.md: "spherical 3-RRR wrist"): 9 revolutes, no S and no U
    assert Counter(p.kind for p in joint_pairs(us.load("agileeye"))) == Counter({"R": 9})


def test_two_groups_whose_joints_share_a_prefix_keep_their_own_names():
    # A Panda-like serial arm: two U groups written as j1, j2 and j5, j6 (each pair of axes
    # meeting at one point, no link length), j3, j4 revolutes with link lengths. "j" begins
    # every joint's name, so neither group is named by it: each keeps its joints' names, and
    # every joint of the limb appears once in its report.
    text = robot(*(link(n) for n in ("base", "l1", "l2", "l3", "l4", "l5", "c")),
                 joint("j1", "revolute", "base", "l1", axis="0 0 1"),
                 joint("j2", "revolute", "l1", "l2", axis="0 1 0"),
                 joint("j3", "revolute", "l2", "l3", xyz="0 0 0.3", axis="0 1 0"),
                 joint("j4", "revolute", "l3", "l4", xyz="0 0 0.3", axis="0 1 0"),
                 joint("j5", "revolute", "l4", "l5", xyz="0 0 0.2", axis="1 0 0"),
                 joint("j6", "revolute", "l5", "c", axis="0 1 0"),
                 '<mechanism base="base" platform="c"/>')
    mech = us.Mechanism.from_urdf_string(text)
    pairs = joint_pairs(mech)
    assert [(p.name, p.kind) for p in pairs] == [("j1+j2", "U"), ("j3", "R"), ("j4", "R"),
                                                  ("j5+j6", "U")]
    assert pair_names(mech.joint_names, pairs) == ["j1+j2", "j3", "j4", "j5+j6"]
