"""urdfscrew.closure.folds: a fold located to machine precision, a near miss declined fast.

Two planar cases with their geometry by hand (every axis z):

- **on a fold** — the 3-RRR of models/3rrr (rb = 0.4, rp = 0.12, l1 = l2 = 0.25) at the pose
  (x, 0, 0) with x = rb − rp − (l1 + l2) = −0.22: limb 1's platform joint A_1 = (x + rp, 0)
  is l1 + l2 = 0.5 from its base joint B_1 = (rb, 0), so the limb is stretched and its elbow
  angle has a double root (the closure loses rank: a fold of the pose-driven closure).
  Newton stops O(√ε) from it; the fold polished has the elbow straight to round-off.
- **next to a fold, not on one** — the 3-RPR of models/3rpr (rb = 0.4, rp = 0.15) driven by
  the pose at yaw φ = 0.3, 1e-3 from the pose where leg 1 passes through its base joint:
  A_1 = (x, y) + rp (cos φ, sin φ) = B_1 = (rb, 0) at (x, y) = (rb − rp cos φ, −rp sin φ).
  There the two revolute axes of leg 1 are 1e-3 apart, so the held Jacobian's smallest
  singular value is of that order relative to its largest (below NEAR_FOLD = 1e-3: a fold is
  looked for), but
  the solution is regular: the leg's direction is that of A_1 − B_1 and its length |A_1 − B_1|
  (the other root, the direction reversed with a negative length, is π away). No fold is
  near, so None; the extended system has no solution, its residual stalls, and the search
  ends within a few Gauss–Newton iterations (STALL) instead of all ``max_iter``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

import urdfscrew as us
from urdfscrew.closure import folds
from urdfscrew.mechanism.poses import PoseGoal


def _counting(monkeypatch) -> list[int]:
    calls = [0]
    inner = folds.closure_equations

    def counted(*a, **k):
        calls[0] += 1
        return inner(*a, **k)

    monkeypatch.setattr(folds, "closure_equations", counted)
    return calls


def _bent(mech, q) -> float:
    """|B_1E_1| + |E_1A_1| − |B_1A_1| (0 when limb 1 is straight), from its joints' origins."""
    model = mech.model
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    b, e, a = (data.oMi[model.getJointId(n)].translation
               for n in ("R1_base", "R1_elbow", "R1_platform"))
    return float(np.linalg.norm(e - b) + np.linalg.norm(a - e) - np.linalg.norm(a - b))


def test_a_stretched_limb_is_polished_onto_its_fold(monkeypatch):
    mech = us.load("3rrr")
    x = 0.4 - 0.12 - (0.25 + 0.25)
    pose = [x, 0, 0, 0, 0, 0]
    # Newton alone (the assembly's own polishing left out): the elbow O(√ε) from straight
    monkeypatch.setattr("urdfscrew.closure.assembly.polish_fold", lambda *a, **k: None)
    rough = mech.assemble(pose=pose)
    monkeypatch.undo()
    fold = folds.polish_fold(mech, rough.q, (), PoseGoal.of(pose))
    assert fold is not None
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, fold.state.q)
    a = data.oMi[mech.model.getJointId("R1_platform")].translation
    b = data.oMi[mech.model.getJointId("R1_base")].translation
    assert abs(np.linalg.norm(a - b) - 0.5) < 1e-12  # the pose is met: |A_1 − B_1| = l1 + l2
    assert _bent(mech, fold.state.q) < 1e-13 < _bent(mech, rough.q)


def test_next_to_a_fold_the_search_ends_fast_with_none(monkeypatch):
    mech = us.load("3rpr", {"actuation": "P"})
    phi, rb, rp = 0.3, 0.4, 0.15
    x0, y0 = rb - rp * math.cos(phi), -rp * math.sin(phi)
    pose = {"x": x0 - 1e-3, "y": y0, "yaw": phi}
    state = mech.assemble(pose=pose)
    a1 = np.array([pose["x"], pose["y"]]) + rp * np.array([math.cos(phi), math.sin(phi)])
    assert abs(np.linalg.norm(a1 - [rb, 0.0]) - 1e-3) < 1e-12  # leg 1 is 1e-3 long
    calls = _counting(monkeypatch)
    assert folds.polish_fold(mech, state.q, (), PoseGoal.of(pose)) is None
    n = mech.rate_reduction(()).shape[1]  # free coordinates: 2n + 1 Jacobians an iteration
    assert calls[0] > 1  # near enough for the search to start
    assert calls[0] <= 1 + (folds.STALL + 1) * (2 * n + 1) < 1 + 30 * (2 * n + 1)
