"""The coupled platform rule (urdfscrew.batch.coupled_limbs) on independent limbs.

For limbs with no mimic coupling, the image of the mechanism's first-order freedoms on the
platform is the intersection of the limb motion systems (platform_mobility's docstring: every
twist of ∩ M_i is reached by rates of each limb independently, and every solution of the closure
gives such a twist). So on the bundled mechanisms the coupled rule must give the very system the
limb-wise rule gives, and the same locked motion (the actuated joints held): a check of the rule
itself, independent of the geared case.
"""

from __future__ import annotations

import pytest

from urdfscrew import analyse
from urdfscrew.batch.coupled_limbs import coupled_platform, cross_limb_mimics
from urdfscrew.mechanism.loading import load


@pytest.mark.parametrize("name", ["fivebar", "3rps", "3upu", "rdelta", "agileeye"])
def test_coupled_rule_equals_limb_wise_rule_without_coupling(name):
    mech = load(name)
    assert cross_limb_mimics(mech) == ()
    a = analyse(mech, mech.assemble(), finite=False)
    r = a.mobility
    cp = coupled_platform(mech, a.configuration.q, r.tol, a.actuators)
    assert cp.dof == r.dof
    assert cp.mechanism == r.mechanism and cp.idle == r.idle
    for s in r.platform_motion.interpretable_basis():
        assert cp.motion.contains(s)
    assert cp.locked.order == r.locked_dof
    for s in r.locked_motion.interpretable_basis():
        assert cp.locked.contains(s)
