"""Axes computed once: decision_frame.axes without pitches, and the centres given them.

``axes(rows, pitches=False)`` is ``axes(rows)`` less the pitches; ``decision_centres`` and
``joint_centres`` given the axes of their rows return what they find themselves, bit for bit;
a row's axis does not depend on the leading shape it is given in. Hand case: a line along z
through (1, 2, 0) has u = (0, 0, 1), foot (1, 2, 0) and pitch 0.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.mechanism.pairs import centre_structure
from urdfscrew.screws.decision_frame import axes, decision_centres, joint_centres


def test_axes_without_pitches_by_hand():
    rows = np.array([[0.0, 0.0, 2.0, 4.0, -2.0, 0.0],  # 2 (z ; (1, 2, 0) x z)
                     [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]])  # a couple
    u, f, pitch, line = axes(rows, pitches=False)
    assert pitch is None
    assert np.allclose(u, [[0, 0, 1], [0, 0, 0]]) and np.allclose(f, [[1, 2, 0], [0, 0, 0]])
    assert line.tolist() == [True, False]
    full = axes(rows)
    assert np.allclose(full[2], [0.0, 0.0])
    for a, b in zip((u, f, line), (full[0], full[1], full[3]), strict=True):
        assert a.tobytes() == b.tobytes()


@pytest.mark.parametrize("model", ["3rps", "3rpr", "3upu", "6ups", "agileeye", "fivebar"])
def test_centres_given_the_axes_are_the_centres(model):
    mech = us.load(model)
    q = mech.assemble().q
    screws = mech.edge_screws(q)
    rows = np.concatenate(screws)
    lines = axes(rows, pitches=False)
    batched = axes(rows[None], pitches=False)
    for a, b in zip((lines[0], lines[1], lines[3]), (batched[0], batched[1], batched[3]),
                    strict=True):
        assert a.tobytes() == b[0].tobytes()  # the leading shape changes no row
    anchor = mech.frame_anchor()
    given = tuple(None if x is None else x[None] for x in lines)
    assert (decision_centres(rows[None], anchor[None], given).tobytes()
            == decision_centres(rows[None], anchor[None]).tobytes())
    centre = np.array(mech.scale(q).centre)
    n_tree = mech.model.njoints - 1
    points = [None] * n_tree + [mech.loop_frames(k)[0].translation.copy()
                                if lj.type in ("spherical", "universal") else None
                                for k, lj in enumerate(mech.loop_joints)]
    axial = [True] * n_tree + [lj.type in ("revolute", "continuous", "cylindrical")
                               for lj in mech.loop_joints]
    groups, adjacent = centre_structure(mech)
    own = joint_centres(screws, points, axial, groups, adjacent, centre, mech.length)
    got = joint_centres(screws, points, axial, groups, adjacent, centre, mech.length, lines)
    assert [None if c is None else c.tobytes() for c in got] == [
        None if c is None else c.tobytes() for c in own]
    assert [None if c is None else c.tobytes() for c in mech.joint_centres(q)] == [
        None if c is None else c.tobytes() for c in own]
