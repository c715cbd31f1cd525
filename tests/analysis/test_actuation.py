"""Elimination screws and the Jacobians J_x ẋ = J_θ θ̇ (seed §4.3, Examples 6 and 7).

Expected values are derived from the model geometry in the READMEs (tests/parallel_geometry.py),
not taken from the code's output.
"""

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import (
    RPS,
    RRR,
    TH,
    Z,
    couple,
    in_span,
    is_line_through,
    line,
    planar_base,
    planar_platform,
    platform_placement,
    radial,
    reciprocal,
    same_screw,
    tangent,
    world_twist,
)
from urdfscrew.errors import UsageError


@pytest.fixture(scope="module")
def rrr():
    mech = us.load("3rrr")
    state = mech.assemble()
    return mech, state, us.analyse(mech, state, finite=False)


@pytest.fixture(scope="module")
def rps():
    mech = us.load("3rps")
    state = mech.assemble()
    return mech, state


# --------------------------------------------------------------------------------------------
# Example 6: 3-RRR
# --------------------------------------------------------------------------------------------
def rrr_centres(mech, state):
    """(B_i, E_i, A_i): B and A from the README, E from Pinocchio's elbow joint placements."""
    g = RRR
    bs = planar_base(g["rb"])
    as_ = planar_platform(g["x"], g["y"], g["phi"], g["rp"])
    mech.update(state.q)
    es = [mech.data.oMi[mech.model.getJointId(f"R{i}_elbow")].translation.copy()
          for i in (1, 2, 3)]
    return bs, es, as_


def test_rrr_elbow_placements_match_the_readme_link_lengths(rrr):
    # Sanity of the reference geometry: |E − B| = l1, |A − E| = l2 (README), all in z = 0.
    mech, state, _ = rrr
    for b, e, a in zip(*rrr_centres(mech, state), strict=True):
        assert np.linalg.norm(e - b) == pytest.approx(RRR["l1"], abs=1e-9)
        assert np.linalg.norm(a - e) == pytest.approx(RRR["l2"], abs=1e-9)
        assert abs(e[2]) < 1e-12


def test_example6_elimination_screw_is_the_line_through_both_passive_centres(rrr):
    # Seed Example 6: lock the base R; of the 4-system reciprocal to the elbow and platform
    # z-lines, "we can choose the line vector passing through the two joint centers". Se is
    # defined only up to the limb constraints (z-forces, x/y couples), but urdfscrew documents
    # exactly this choice (actuation.py rule 1, docs/analysis.md), so we check the strict form:
    # Se ∝ (A − E ; E × (A − E)), a zero-pitch line through E and through A.
    mech, state, a = rrr
    ses = a.actuation.elimination_screws
    assert list(a.actuation.actuators) == ["R1_base", "R2_base", "R3_base"]
    for se, _b, e, p in zip(ses, *rrr_centres(mech, state), strict=True):
        assert se is not None
        v = se.vector
        assert is_line_through(v, e, p - e, length=mech.length)
        assert is_line_through(v, p, length=mech.length)
        assert same_screw(v, line(p - e, e))
        assert abs(v[:3] @ v[3:]) < 1e-12 * (v[:3] @ v[:3])  # pitch 0


def test_example6_elimination_screw_lies_in_line_plus_limb_constraints(rrr):
    # The representative-free statement: Se ∈ {line EA} ⊕ C, C the limb constraint 3-system
    # {(0,0,1 ; a,b,0), (0 ; x), (0 ; y)} of three parallel z-axes (seed Fig. 4). It must be
    # reciprocal to both passive joints, z-lines through E and A, but not to the actuated z-line
    # through B (else the actuator could not be eliminated).
    mech, state, a = rrr
    for se, b, e, p in zip(a.actuation.elimination_screws, *rrr_centres(mech, state),
                           strict=True):
        v = se.vector
        span = np.array([line(p - e, e), line(Z, e), couple([1, 0, 0]), couple([0, 1, 0])])
        assert in_span(v, span)
        assert abs(reciprocal(v, line(Z, e))) < 1e-12
        assert abs(reciprocal(v, line(Z, p))) < 1e-12
        assert abs(reciprocal(v, line(Z, b))) > 1e-3 * np.linalg.norm(v) * mech.length


def test_example6_jtheta_diagonal_is_sa_reciprocal_se(rrr):
    # J_θ[i, i] = Sa_i ∘ Se_i with Sa_i = (z ; B_i × z) the actuated base joint; by hand, for
    # Se = k (s ; E × s): Sa ∘ Se = k z · ((E − B) × s). Off-diagonal and constraint rows are 0.
    mech, state, a = rrr
    jt = a.actuation.jtheta
    assert jt.shape == (6, 3)
    bs, es, as_ = rrr_centres(mech, state)
    for i, se in enumerate(a.actuation.elimination_screws):
        v = se.vector
        s = v[:3]
        assert jt[i, i] == pytest.approx(float(Z @ np.cross(es[i] - bs[i], s)), abs=1e-12)
        assert jt[i, i] == pytest.approx(reciprocal(line(Z, bs[i]), v), abs=1e-12)
    off = jt.copy()
    off[np.arange(3), np.arange(3)] = 0.0
    assert np.abs(off).max() < 1e-15


def test_example6_jx_rows_are_swapped_elimination_screws_then_constraints(rrr):
    # J_x row i = swap(Se_i) = (Se_0 ; Se_s), so that J_x ẋ = Se ∘ ẋ; the last rows are the
    # platform constraint wrenches (planar: z-forces and x/y couples), each annihilating every
    # planar twist (z-rotations and x/y translations).
    mech, state, a = rrr
    jx = a.actuation.jx
    assert jx.shape == (6, 6)
    for i, se in enumerate(a.actuation.elimination_screws):
        assert np.allclose(jx[i], np.concatenate([se.vector[3:], se.vector[:3]]))
    planar = np.array([line(Z, [0.1, 0.2, 0]), couple([1, 0, 0]), couple([0, 1, 0])])
    assert np.abs(jx[3:] @ planar.T).max() < 1e-12


# --------------------------------------------------------------------------------------------
# Example 7: 3-RPS
# --------------------------------------------------------------------------------------------
def rps_drawn():
    """(B_i, A_i, t_i) of the drawn 3-RPS (README: B = rb u, A = rp u + h z, R axis t)."""
    g = RPS
    return [(g["rb"] * radial(th), g["rp"] * radial(th) + g["h"] * Z, tangent(th)) for th in TH]


def test_example7_p_actuated_elimination_screw_is_the_line_along_the_leg(rps):
    # Seed Example 7: with P locked, the R-S dyad leaves the 2-system of lines through the S
    # centre A coplanar with the R axis; the constraint (the line through A along the R axis t)
    # excluded, "we choose the one along the prismatic joint": the line through A along A − B.
    mech, state = rps
    a = us.analyse(mech, state, finite=False)
    assert list(a.actuation.actuators) == ["P1", "P2", "P3"]
    for se, (b, p, t) in zip(a.actuation.elimination_screws, rps_drawn(), strict=True):
        v = se.vector
        assert is_line_through(v, p, p - b, length=mech.length)
        assert is_line_through(v, b, length=mech.length)  # the leg line passes through B too
        # Not the limb constraint (the line through A along t): it transmits the P force.
        assert not same_screw(v, line(t, p), tol=1e-3)
        # Sa = (0 ; d) for the prismatic joint, d the unit leg: Sa ∘ Se = k d · d ≠ 0.
        d = (p - b) / np.linalg.norm(p - b)
        assert abs(reciprocal(couple(d), v)) == pytest.approx(np.linalg.norm(v[:3]), rel=1e-9)


def test_example7_r_actuated_elimination_screw_is_a_force_through_s_perpendicular_to_leg(rps):
    # With R locked the P-S dyad's reciprocal screws are the planar pencil through A in the plane
    # perpendicular to the leg (seed Example 9, Fig. 15(a)); a planar pencil is closed under
    # linear combination, so W \ C is exactly: lines through A ⊥ leg, except the one along t.
    mech, state = rps
    a = us.analyse(mech, state, actuators=["R1", "R2", "R3"], finite=False)
    for se, (b, p, t) in zip(a.actuation.elimination_screws, rps_drawn(), strict=True):
        v = se.vector
        d = (p - b) / np.linalg.norm(p - b)
        assert is_line_through(v, p, length=mech.length)
        assert abs(v[:3] @ d) < 1e-9 * np.linalg.norm(v[:3])
        assert np.linalg.norm(np.cross(v[:3], t)) > 1e-3 * np.linalg.norm(v[:3])
        # Sa = (t ; B × t): Sa ∘ Se ≠ 0 (the R torque is transmitted).
        assert abs(reciprocal(line(t, b), v)) > 1e-3 * np.linalg.norm(v[:3]) * mech.length


@pytest.mark.parametrize("actuators", [None, ["R1", "R2", "R3"]])
def test_rps_elimination_screw_is_reciprocal_to_every_other_joint_of_its_limb(rps, actuators):
    # Definition (§4.3): Se ∘ S_j = 0 for every passive joint j of the limb, Se ∘ Sa ≠ 0.
    mech, state = rps
    a = us.analyse(mech, state, actuators=actuators, finite=False)
    screws = mech.joint_screws(state)
    limb_of = {j: lb for lb in mech.limbs for j in lb.joints}
    for act, se in zip(a.actuation.actuators, a.actuation.elimination_screws, strict=True):
        joints = set(limb_of[act].joints) - {act}
        others = [js.screw.vector for js in screws if js.joint in joints]
        assert len(others) == 4  # P or R, plus three S rotations
        for s in others:
            assert abs(reciprocal(s, se.vector)) < 1e-9 * mech.length
        sa = next(js.screw.vector for js in screws if js.joint == act)
        assert abs(reciprocal(sa, se.vector)) > 1e-3 * mech.length


# --------------------------------------------------------------------------------------------
# Jacobian: J_x ẋ = J_θ θ̇ against a finite-difference platform twist
# --------------------------------------------------------------------------------------------
def fd_platform_twist(mech, state, actuators, i, h):
    """Central difference of the platform pose for actuator i stepped by ±h (others held)."""
    values = {a: mech.joint_value(state.q, a) for a in actuators}
    placements = []
    for sign in (1.0, -1.0):
        v = dict(values)
        v[actuators[i]] += sign * h
        c = mech.assemble(q=state.q, actuators=v)
        for a in actuators:
            assert mech.joint_value(c.q, a) == pytest.approx(v[a], abs=1e-14)
        placements.append(platform_placement(mech, c.q))
    m0 = platform_placement(mech, state.q)
    return world_twist(placements[0], placements[1], m0, 2.0 * h)


@pytest.mark.parametrize(
    ("model", "actuators"),
    [("3rps", None), ("3rps", ["R1", "R2", "R3"]), ("3rrr", None), ("3rpr", None),
     ("3rpr", ["P1", "P2", "P3"])],
)
def test_jacobian_relation_holds_for_finite_difference_twists(model, actuators):
    # For each actuator i: ẋ_i = d(platform)/dθ_i by central differences (h = 1e-6, error
    # O(h²)); then J_x ẋ_i = J_θ e_i: the actuator rows give Se_i ∘ ẋ = θ̇_i (Sa_i ∘ Se_i) and
    # the constraint rows give c ∘ ẋ = 0.
    mech = us.load(model)
    state = mech.assemble()
    a = us.analyse(mech, state, actuators=actuators, finite=False)
    acts = list(a.actuators)
    jx, jt = a.actuation.jx, a.actuation.jtheta
    assert jx.shape == (6, 6)
    assert jt.shape == (6, 3)
    assert np.linalg.matrix_rank(jx) == 6  # fully actuated, generic pose
    h = 1e-6
    for i in range(len(acts)):
        xdot = fd_platform_twist(mech, state, acts, i, h)
        scale = np.abs(jx).max() * np.linalg.norm(xdot)
        assert np.abs(jx @ xdot - jt[:, i]).max() < 1e-7 * max(scale, 1.0)
        assert abs(jt[i, i]) > 1e-3 * np.abs(jx[i]).max() * max(mech.length, 1e-3)


def test_rps_jacobian_is_square_and_predicts_the_twist(rps):
    # The 3-RPS fully actuated (P): J_x is 6 × 6 (3 actuators + 3 constraint forces) and
    # ẋ = J_x⁻¹ J_θ θ̇ matches the finite-difference twist.
    mech, state = rps
    a = us.analyse(mech, state, finite=False)
    jx, jt = a.actuation.jx, a.actuation.jtheta
    assert jx.shape == (6, 6)
    assert len(a.actuation.constraint_wrenches) == 3
    for i in range(3):
        pred = np.linalg.solve(jx, jt[:, i])
        fd = fd_platform_twist(mech, state, list(a.actuators), i, 1e-6)
        assert np.allclose(pred, fd, atol=1e-7 * np.linalg.norm(fd))


def test_actuation_to_dict_has_the_documented_keys(rps):
    mech, state = rps
    a = us.analyse(mech, state, finite=False)
    d = a.actuation.to_dict()
    for key in ("Jx", "Jtheta", "elimination_screws", "actuation_screws", "transmission"):
        assert key in d
    assert np.array(d["Jx"]).shape == (6, 6)
    assert all(s["kind"] == "line" for s in d["elimination_screws"])


def test_unknown_actuator_is_a_usage_error():
    mech = us.load("3rpr")
    with pytest.raises(UsageError):
        us.analyse(mech, actuators=["nonexistent"], finite=False)


@pytest.mark.parametrize("model,args,pose", [
    ("3rps", None, None),
    ("3rpr", {"actuation": "P"}, [0.05, -0.03, 0, 0, 0, 0.3]),
    ("3rpr", None, "concurrent"),  # Example 8: a direct singularity
    ("3rrr", None, None),
])
def test_jacobians_are_made_when_first_read_from_the_platform_constraint(model, args, pose,
                                                                         monkeypatch):
    # A sweep's or a map's event reads only the elimination screws and transmissions: the
    # constraint rows of the Jacobians (the interpretable basis of the platform constraint)
    # are made when first read. Read then, they are the definition of the module docstring:
    # J_x = [swap(Se_i) ; swap(c_j)], J_θ[i, i] = Sa_i ∘ Se_i, zero elsewhere, with c_j the
    # interpretable basis of the analysis's own platform constraint system.
    from parallel_geometry import rpr_concurrent_phi
    from urdfscrew.screws.systems import ScrewSystem

    mech = us.load(model, args)
    if pose == "concurrent":
        pose = [0, 0, 0, 0, 0, rpr_concurrent_phi()]
    state = mech.assemble() if pose is None else mech.assemble(pose=pose)
    asked = []
    basis = ScrewSystem.interpretable_basis

    def counted(self):
        asked.append(self)
        return basis(self)

    monkeypatch.setattr(ScrewSystem, "interpretable_basis", counted)
    a = us.analyse(mech, state, finite=False, transmission_indices=False)
    act, pc = a.actuation, a.mobility.platform_constraint
    assert act.platform_constraint is pc
    assert not any(s is pc for s in asked)  # not made by the analysis
    cw = act.constraint_wrenches
    assert any(s is pc for s in asked) and len(cw) == pc.order
    n = len(act.actuators)
    assert act.jx.shape == (n + pc.order, 6) and act.jtheta.shape == (n + pc.order, n)
    for i, (sa, se) in enumerate(zip(act.actuation_screws, act.elimination_screws,
                                     strict=True)):
        assert np.array_equal(act.jx[i], np.concatenate([se.vector[3:], se.vector[:3]]))
        assert act.jtheta[i, i] == float(sa.vector @ np.concatenate([se.vector[3:],
                                                                     se.vector[:3]]))
    for j, c in enumerate(cw):
        assert np.array_equal(act.jx[n + j], np.concatenate([c.vector[3:], c.vector[:3]]))
    off = act.jtheta.copy()
    off[np.arange(n), np.arange(n)] = 0.0
    assert not off.any()
    assert act.jx is act.jx and act.constraint_wrenches is cw  # made once


def test_performance_actuation_has_no_jacobians():
    # performance indices build an Actuation without Jacobians: no constraint rows, no rows.
    from urdfscrew.analysis.actuation import Actuation

    act = Actuation(("P1",), ("leg1",), (), (None,), (0.0,), np.zeros((1, 6)), None, 1.0)
    assert act.constraint_wrenches == ()
    assert act.jx.shape == (0, 6) and act.jtheta.shape == (0, 1)
