"""Kinematically redundant limbs: the batch decides exactly like the single analysis (issue 24)."""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from redundant_mechanisms import planar_rrr, srs7
from urdf_builders import cvec, lvec, same_span
from urdfscrew.analysis.singularities import generic_platform
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.batch.redundant_limbs import actuation_wrenches, counted_rows, redundant_limbs

ALL7 = "J1,J2,J3,J4,J5,J6,J7"


def test_actuation_wrenches_are_w_minus_c():
    # W = span{force along x through O, force along y through O, couple about z}, C = its
    # first member: E = W ⊖ C is spanned by the other two (orthonormal rows, here exact).
    w = np.array([lvec([1, 0, 0], [0, 0, 0]), lvec([0, 1, 0], [0, 0, 0]), cvec([0, 0, 1])])
    c = w[:1]
    e = actuation_wrenches(w[None], c[None], 3)[0]
    assert np.allclose(e[2], 0.0)
    assert same_span(e[:2], w[1:])
    assert np.allclose(e[:2] @ e[:2].T, np.eye(2))


def test_which_limbs_are_redundant_and_how_many_rows_count():
    # The 7R is one serial limb of 7 joints, generic order 6: redundant; its 7 actuators hold
    # at most 6 motions. The 4-RRR's limbs have 3 joints, generic order 3: none is redundant,
    # each actuator counts.
    arm = us.Mechanism.from_urdf_string(srs7(actuators=ALL7))
    assert redundant_limbs(arm, [6]) == (True,) and redundant_limbs(arm) == (True,)
    assert counted_rows(arm, [0] * 7, [6]) == 6
    rrr = us.Mechanism.from_urdf_string(planar_rrr(4))
    assert redundant_limbs(rrr, [3, 3, 3, 3]) == (False,) * 4
    assert counted_rows(rrr, [0, 1, 2, 3], [3, 3, 3, 3]) == 4


@pytest.mark.parametrize("text,acts", [
    (srs7(actuators=ALL7), None),
    (srs7(actuators="J1,J2,J3,J4,J5,J6"), None),  # J7 passive: it spins the hand, locked or not
    (srs7(actuators="J4"), None),
    (planar_rrr(4), None),
    (planar_rrr(4), ["RA1", "RA2", "RA3"]),
])
def test_batched_equals_per_configuration_on_redundant_mechanisms(text, acts):
    mech = us.Mechanism.from_urdf_string(text)
    rng = np.random.default_rng(7)
    q0 = mech.assemble().q
    qs = []
    while len(qs) < 5:
        q = q0 + (0.05 if mech.loop_joints else 0.8) * rng.normal(size=q0.size)
        try:
            qs.append(mech.assemble(q=q).q)
        except us.AssemblyError:
            continue
    qs = np.array(qs)
    g = generic_platform(mech, mech.assemble(q=qs[0]), 1e-9)
    b = BatchPlan(mech, acts).analyse(qs, 1e-9, g.generic_constraint_order,
                                      g.generic_limb_orders)
    for i, q in enumerate(qs):
        a = us.analyse(mech, us.Configuration(q, 0.0), acts, finite=False,
                       generic_constraint_order=g.generic_constraint_order,
                       generic_limb_orders=g.generic_limb_orders)
        assert b.locked_dof[i] == a.mobility.locked_dof
        for key in ("inverse", "direct", "constraint"):
            assert bool(getattr(b, key)[i]) == getattr(a.singularity, key)
            assert getattr(b, f"index_{key}")[i] == pytest.approx(a.singularity.indices[key],
                                                                  abs=1e-8)
