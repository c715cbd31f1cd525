"""analyse with the generic orders given (a sweep's, a map's boundary point): its limb decisions.

Given the generic orders, ``analyse`` decides the limb motion orders and indices at the
configuration on the mechanism's own joint screws (``mechanism_analysis.decisions_here``:
Pinocchio's forward kinematics, already computed for the analysis) instead of letting
``classify`` run a forward-kinematics pass of the batch (``BatchPlan.limb_motions``). The two
are the same joint screws to round-off, so every decision must be the same and every float
equal to round-off (``analysis.agreement.differences``), at singular configurations, where a
decision is on its edge, as at regular ones.

The configurations, from tests/parallel_geometry.py (derivations in
tests/analysis/test_singularities.py): the 3-RPS at Example 9 (limb 2 in the platform plane:
a direct singularity with P actuated) and Example 10 (the three constraint forces coplanar
and concurrent: a constraint singularity); the 3-RPR with the legs' perpendiculars
concurrent at the centre (Example 8, cos φ = rp / rb: direct) and with its legs through the
centre (φ = 0 under P actuation: direct); the 3-RRR with limb 1 stretched (inverse); and each
model drawn and moved (regular).
"""

import numpy as np
import pytest

import urdfscrew as us
import urdfscrew.analysis.mechanism_analysis as ma
import urdfscrew.analysis.singularities as si
from parallel_geometry import (
    RRR,
    assemble_rps,
    rpr_concurrent_phi,
    rps_example9_p_pose,
    rps_example10_pose,
)
from urdfscrew.analysis.agreement import differences

TOL = 1e-9


def _cases():
    """(model, xacro args, how to assemble, actuators, the flag expected or None: regular)."""
    stretched = RRR["rb"] - RRR["rp"] - (RRR["l1"] + RRR["l2"])
    return [
        ("3rps", None, lambda m: assemble_rps(m, *rps_example9_p_pose()[:2])[0], None, "direct"),
        ("3rps", None, lambda m: assemble_rps(m, *rps_example10_pose()[:2])[0], None,
         "constraint"),
        ("3rps", None, lambda m: m.assemble(), None, None),
        ("3rpr", None, lambda m: m.assemble(pose=[0, 0, 0, 0, 0, rpr_concurrent_phi()]), None,
         "direct"),
        ("3rpr", None, lambda m: m.assemble(pose=[0, 0, 0, 0, 0, 0]), ["P1", "P2", "P3"],
         "direct"),
        ("3rpr", {"actuation": "P"}, lambda m: m.assemble(pose=[0.05, -0.03, 0, 0, 0, 0.3]),
         None, None),
        ("3rrr", {"x": repr(stretched), "y": 0, "phi": 0}, lambda m: m.assemble(), None,
         "inverse"),
        ("3rrr", None, lambda m: m.assemble(), None, None),
    ]


@pytest.mark.parametrize("case", range(len(_cases())))
def test_limb_decisions_here_agree_with_the_batch_pass(case, monkeypatch):
    name, args, assemble, acts, flag = _cases()[case]
    mech = us.load(name, args)
    st = assemble(mech)
    generic = ma.generic_orders(mech, st, TOL)
    kw = {"actuators": acts, "tol": TOL, "finite": False, "transmission_indices": False,
          "generic_constraint_order": generic.generic_constraint_order,
          "generic_limb_orders": generic.generic_limb_orders}
    fast = us.analyse(mech, st, **kw).to_dict()
    sing = fast["singularity"]
    if flag is None:
        assert not (sing["inverse"] or sing["direct"] or sing["constraint"])
    else:
        assert sing[flag]
    calls = []

    def classify_alone(*a, **k):  # classify deciding the limbs itself: the batch's pass
        calls.append(k.get("limb_here"))
        return si.classify(*a, **{**k, "limb_here": None})

    monkeypatch.setattr(ma, "classify", classify_alone)
    exact = us.analyse(mech, st, **kw).to_dict()
    assert calls and calls[0] is not None  # the decisions here were made and handed over
    assert differences(fast, exact) == []
    # and the limb decisions are the batch's: the same orders, indices to round-off
    orders, idx = si.batch_plan(mech).limb_motions(st.q[None], generic.generic_limb_orders,
                                                   TOL)
    assert np.array_equal(calls[0][0], orders[0])
    assert np.allclose(calls[0][1], idx[0], rtol=1e-12, atol=1e-15)
