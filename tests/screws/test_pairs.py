"""Tests of urdfscrew.screws.pairs: the seed's §3.1 pairs and the helical pair, placed anywhere."""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew import pairs


@pytest.mark.parametrize(
    "pair, dof, t, r",
    [
        # constraint orders 5,5,4,4,3,3 (seed §3.1); (moments, force directions) by hand:
        (
            pairs.revolute([0, 0, 1], [1, 2, 3]),
            1,
            2,
            3,
        ),  # moments ⊥ axis; forces of every direction
        (pairs.prismatic([0, 0, 1]), 1, 3, 2),  # every moment; forces ⊥ axis
        (pairs.cylindrical([0, 0, 1], [1, 0, 0]), 2, 2, 2),  # moments ⊥ axis; forces ⊥ axis
        (pairs.universal([1, 0, 0], [0, 1, 0], [0, 0, 0]), 2, 1, 3),  # moment ⊥ U plane
        (pairs.spherical([0, 0, 0]), 3, 0, 3),  # forces through the centre only
        (pairs.planar([0, 0, 1]), 3, 2, 1),  # forces ∥ normal; moments in the plane
        (pairs.helical([0, 0, 1], [0, 0, 0], 0.1), 1, 2, 3),
    ],
)
def test_pair_constraint_counts(pair, dof, t, r):
    assert pair.dof == dof
    c = pair.constraint
    assert c.order == 6 - dof
    assert (c.translations, c.rotations) == (t, r)
    for tw in pair.twists:
        for w in c.basis:
            assert abs(us.reciprocal_product(tw, w)) < 1e-12


def test_helical_constraint_relates_force_and_moment_by_pitch():
    # Twist (z ; h z) about the z axis through O. A wrench (f ; m) is reciprocal iff
    # f·(h z) + z·m = 0, i.e. m_z = -h f_z: a force along z comes with the moment -h f_z.
    h = 0.25
    c = pairs.helical([0, 0, 1], [0, 0, 0], h).constraint
    assert c.contains([0, 0, 1, 0, 0, -h])
    assert not c.contains([0, 0, 1, 0, 0, 0])


def test_universal_rejects_parallel_axes():
    with pytest.raises(us.ScrewError, match="parallel"):
        pairs.universal([1, 0, 0], [2, 0, 0], [0, 0, 0])


def test_standard_pairs_are_the_seven():
    assert [p.symbol for p in pairs.standard_pairs()] == list("RPCUSEH")
    d = pairs.standard_pairs()[0].to_dict()
    assert d["constraint"]["order"] == 5 and d["motion"]["order"] == 1


def test_moved_pair_has_moved_constraint():
    rot = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0.0]])
    p = np.array([0.3, -2, 5])
    moved = pairs.revolute([0, 0, 1], [0, 0, 0]).constraint.transformed(rot, p)
    assert moved == pairs.revolute(rot @ [0, 0, 1], p).constraint
