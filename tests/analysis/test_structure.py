"""A rigid structure (a generic spatial 4R loop): no transmission index, no "no singularity".

Hand derivation. Four revolutes with generic skew axes (no two parallel, none meeting, not the
Bennett conditions) close one loop: the loop's closure imposes 6 equations on 4 joint rates,
and for generic axes the four joint twists are linearly independent (four lines in general
position span a 4-system), so the only solution of ``Σ θ̇_i $_i = 0`` is ``θ̇ = 0``: mobility
0, every joint rate zero in every motion (Grübler–Kutzbach 6 (4 − 1 − 4) + 4 = −2, 2
redundant). Any link (L2 here) as the platform has 0 DOF, and the actuator R1 cannot move:
the transmission indices (powers of wrenches on twists of an actuator that cannot move) are
not defined, and no singularity can be told.
"""

from __future__ import annotations

import numpy as np
import pytest

from structure_fixtures import AXES, POINTS, skew_4r


def test_the_four_joint_twists_are_independent():
    # the premise of the module docstring, checked from the geometry alone
    twists = [np.r_[w, np.cross(np.asarray(pt, dtype=float), w)]
              for pt, w in ((POINTS[i], np.asarray(AXES[i]) / np.linalg.norm(AXES[i]))
                            for i in range(4))]
    assert np.linalg.matrix_rank(np.array(twists), tol=1e-6) == 4


def test_transmission_is_not_defined_on_a_structure(tmp_path):
    from urdfscrew.analysis.mechanism_analysis import analyse
    from urdfscrew.mechanism.loading import load

    a = analyse(load(skew_4r(tmp_path), platform="L2"), finite=False)
    assert a.mobility.dof == 0 and a.mobility.mechanism == 0
    t = a.transmission
    assert t.lti is None and t.input == (None,) and t.output == (None,)
    assert t.reason == "the platform cannot move: 0 DOF"
    assert t.immobile == ("R1",)
    assert not t.good()
    assert t.to_dict()["reason"] == t.reason and t.to_dict()["lti"] is None
    s = a.singularity
    assert "no singularity" not in s.text and "cannot move (0 DOF)" in s.text


def test_immobile_actuators_on_a_mobile_mechanism_is_empty():
    # the 3-RPS (3 DOF): each actuated prismatic moves the platform
    from urdfscrew.analysis.transmission import immobile_actuators
    from urdfscrew.mechanism.loading import load

    mech = load("3rps")
    state = mech.assemble()
    assert immobile_actuators(mech, state, mech.actuators, 1e-9) == ()


@pytest.mark.parametrize("platform", ["L2", "L3"])
def test_redundancy_headline_of_a_structure(tmp_path, platform):
    from urdfscrew.analysis.mechanism_analysis import analyse
    from urdfscrew.mechanism.loading import load

    r = analyse(load(skew_4r(tmp_path), platform=platform), finite=False).mobility.redundancy
    assert r.headline.startswith("actuation redundant: 1 actuator for 0 DOF (")
    assert "cannot move" in r.headline and "1 actuators" not in r.headline


def test_an_actuator_locked_by_a_structure_has_no_index(tmp_path):
    # structure_fixtures.locked_r1: R1 cannot move (held by the 4R), Pz moves the platform
    from structure_fixtures import locked_r1
    from urdfscrew.analysis.mechanism_analysis import analyse
    from urdfscrew.mechanism.loading import load

    a = analyse(load(locked_r1(tmp_path), platform="P"), finite=False)
    assert a.mobility.dof == 1
    t = a.transmission
    assert t.immobile == ("R1",) and t.reason is None
    assert t.input[0] is None and t.output[0] is None
    assert t.input[1] is not None and t.output[1] is not None
    assert t.lti == min(t.input[1], t.output[1])
