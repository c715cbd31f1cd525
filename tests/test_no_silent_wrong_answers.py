"""No silent wrong answers: residuals and singular values behind every decision, the marginal
flag, and the approach to a singularity.

Singular configurations are built analytically (tests/parallel_geometry.py):

- 3-RPR direct singularity (seed Example 8): x = y = 0, φ* = arccos(rp/rb) (rp 0.15, rb 0.4,
  models/3rpr/README.md): the lines through A_i perpendicular to the legs all pass through the
  centre, so with the base R joints locked the platform can turn about z. Along φ = φ* + δ the
  platform stays regular for δ ≠ 0 and the direct index is ≈ 0.68 |δ|.
- 3-RPS constraint singularity (seed Example 10): the symmetric family rps_symmetric_pose(γ, h)
  with γ = π is the upside-down pose of Example 10 with φ = −π/3 (half turn about the
  horizontal axis at −φ/2 = 30°, the direction of t_2): the three constraint forces are coplanar
  and concurrent. Along γ = π − δ the vertices leave the plane z = h by O(δ), the forces are
  independent, and the constraint index is ≈ 0.26 δ.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import RPS, assemble_rps, rpr_concurrent_phi, rps_q, rps_symmetric_pose
from urdfscrew.cli.main import main

PLATFORM_MODELS = ["3rps", "3upu", "rdelta", "3rrr", "3rpr", "6ups"]
TOL = us.DEFAULT_TOL


def count(sv, tol: float = TOL, absolute: bool = False) -> int:
    sv = np.asarray(sv, dtype=float)
    if sv.size == 0:
        return 0
    ref = max(1.0, sv[0]) if absolute else sv[0]
    return int(np.sum(sv > tol * ref))


# --------------------------------------------------------------------------------------------
# Every result carries the residual and the singular values behind each rank decision
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", PLATFORM_MODELS)
def test_json_carries_the_residual_and_the_singular_values_behind_the_orders(capsys, model):
    assert main(["analyse", model, "--json", "--no-finite"]) == 0
    data = json.loads(capsys.readouterr().out)
    mech = us.load(model)
    conf = data["configuration"]
    assert 0.0 <= conf["residual"] <= us.ASSEMBLY_TOL * mech.length
    assert isinstance(conf["iterations"], int)
    assert isinstance(data["mobility"]["marginal"], bool)
    tol = data["tolerance"]
    assert tol["rank"] == TOL and tol["length"] == pytest.approx(mech.length)
    # Each decision can be re-derived from the singular values the result carries.
    for lb in data["limbs"]:
        assert lb["motion_order"] == count(lb["singular_values"], absolute=True), lb["name"]
        assert lb["constraint_order"] == 6 - lb["motion_order"]
    pc = tol["platform_constraint_singular_values"]
    assert data["platform"]["constraint_order"] == count(pc)
    dirs = tol["platform_motion_direction_singular_values"]
    assert len(dirs) == data["mobility"]["platform"]
    assert data["mobility"]["rotations"] == int(np.sum(np.asarray(dirs) > TOL))
    msv = tol["mechanism_singular_values"]
    assert data["mobility"]["mechanism"] == len(mech.free_joints) - count(msv, absolute=True)
    # Generic bundled configurations are clean decisions.
    assert data["mobility"]["marginal"] is False


def test_singular_values_are_unit_free():
    a1 = us.analyse(us.load("3rps"), finite=False)
    a2 = us.analyse(us.load("3rps", {"rb": "300", "rp": "150", "h": "350"}), finite=False)
    t1, t2 = a1.to_dict()["tolerance"], a2.to_dict()["tolerance"]
    for key in ("platform_constraint_singular_values",
                "platform_motion_direction_singular_values", "mechanism_singular_values"):
        np.testing.assert_allclose(t2[key], t1[key], rtol=1e-6, atol=1e-12)


# --------------------------------------------------------------------------------------------
# The marginal flag
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("angle", "order", "marginal"), [
    (1e-3, 2, False),   # clean: σ2/σ1 ≈ 7e-4
    (1e-8, 2, True),    # counted (7e-9 > 1e-9) but within a factor 100
    (1e-10, 1, True),   # dropped (7e-11 < 1e-9) but within a factor 100
    (1e-14, 1, False),  # clean: round-off level
])
def test_two_lines_at_a_small_angle(angle, order, marginal):
    a = us.line([1, 0, 0], [0, 0, 0])
    b = us.line([np.cos(angle), np.sin(angle), 0], [0, 0, 0])
    s = us.ScrewSystem([a, b])
    assert s.order == order
    assert s.marginal is marginal
    sv = s.singular_values
    assert sv[1] / sv[0] == pytest.approx(np.sin(angle / 2) / np.cos(angle / 2), rel=1e-3,
                                          abs=1e-15)


def rps_near_cs(delta: float) -> np.ndarray:
    """Analytic q of the 3-RPS at γ = π − δ in the symmetric family (module docstring)."""
    mech = us.load("3rps")
    R, c = rps_symmetric_pose(np.pi - delta, RPS["h"])
    return rps_q(mech, R, c)


def test_3rps_1e9_from_its_constraint_singularity_is_marginal():
    mech = us.load("3rps")
    R, c = rps_symmetric_pose(np.pi - 1e-9, RPS["h"])
    state, _ = assemble_rps(mech, R, c)
    a = us.analyse(mech, state, finite=False)
    # The constraint index goes to 0 linearly in the distance δ from the singularity
    # (test_3rps_approaching_its_constraint_singularity): 1e-9 away it is 1e-9 times the slope
    # seen 1e-4 away, below tol, so the order is decided as 2 (a CS) ...
    R4, c4 = rps_symmetric_pose(np.pi - 1e-4, RPS["h"])
    slope = us.analyse(mech, assemble_rps(mech, R4, c4)[0], finite=False).singularity.indices[
        "constraint"] / 1e-4
    assert a.singularity.indices["constraint"] == pytest.approx(slope * 1e-9, rel=1e-3)
    assert a.singularity.indices["constraint"] < TOL
    assert a.mobility.constraint_order == 2
    # ... and the result says the decision is not clean.
    assert a.mobility.marginal is True
    assert a.to_dict()["mobility"]["marginal"] is True
    sv = np.asarray(a.to_dict()["tolerance"]["platform_constraint_singular_values"])
    assert np.any((sv / sv[0] > TOL / 100) & (sv / sv[0] < TOL * 100))


def test_marginal_decision_prints_a_warning_line(capsys):
    q = [repr(float(v)) for v in rps_near_cs(1e-9)]
    assert main(["analyse", "3rps", "--q", *q, "--no-finite"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    warnings = [ln for ln in out.splitlines() if ln.startswith("warning:")]
    assert len(warnings) == 1
    assert "marginal" in warnings[0] and "factor 100" in warnings[0]
    assert main(["analyse", "3rps", "--q", *q, "--no-finite", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["mobility"]["marginal"] is True
    assert data["configuration"]["iterations"] == 0  # the analytic q is already closed


def test_clean_decision_prints_no_warning(capsys):
    q = [repr(float(v)) for v in rps_near_cs(0.3)]
    assert main(["analyse", "3rps", "--q", *q, "--no-finite"]) == 0
    out = capsys.readouterr().out
    assert "warning:" not in out
    assert "3 DOF: 1T2R" in out


@pytest.mark.parametrize("delta", [1e-8, 1e-10])
def test_3rpr_near_its_direct_singularity_is_marginal(delta):
    mech = us.load("3rpr")
    state = mech.assemble(pose=(0, 0, 0, 0, 0, rpr_concurrent_phi() + delta))
    a = us.analyse(mech, state, finite=False)
    assert a.singularity.indices["direct"] < 100 * TOL
    assert a.mobility.marginal is True


# --------------------------------------------------------------------------------------------
# Approaching a singularity: generic orders and types until the singular point, indices → 0
# linearly
# --------------------------------------------------------------------------------------------
def summary(a: us.Analysis) -> tuple:
    m, s = a.mobility, a.singularity
    return (m.dof, m.motion_type, m.constraint_order, m.redundant_constraints, m.locked_dof,
            tuple(lb.motion.order for lb in m.limbs), m.mechanism,
            (s.inverse, s.direct, s.constraint, s.underactuated), s.generic_constraint_order)


@pytest.fixture(scope="module")
def rpr():
    return us.load("3rpr")


def rpr_at(mech, delta: float, sign: float = 1.0) -> us.Analysis:
    state = mech.assemble(pose=(0, 0, 0, 0, 0, sign * (rpr_concurrent_phi() + delta)))
    return us.analyse(mech, state, finite=False)


@pytest.fixture(scope="module")
def rps():
    return us.load("3rps")


def rps_at(mech, delta: float) -> us.Analysis:
    R, c = rps_symmetric_pose(np.pi - delta, RPS["h"])
    state, _ = assemble_rps(mech, R, c)
    return us.analyse(mech, state, finite=False)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_3rpr_approaching_its_direct_singularity(rpr, sign):
    generic = rpr_at(rpr, 0.1, sign)
    assert summary(generic) == (3, "2T1R", 3, 6, 0, (3, 3, 3), 3, (False,) * 4, 3)
    ratios = []
    for delta in [1e-2, 1e-4, 1e-6]:
        for d in (delta, -delta):  # from both sides
            a = rpr_at(rpr, d, sign)
            assert summary(a) == summary(generic), d
            assert a.mobility.marginal is False
            ratios.append(a.singularity.indices["direct"] / abs(d))
    # the index goes to zero linearly: index / |δ| is the same constant on both sides
    assert max(ratios) / min(ratios) < 1.01
    # a unit-free slope of order one (its value depends on the normalised frame, see
    # docs/analysis.md; its invariance is tested in test_invariance.py)
    assert 0.1 < ratios[0] < 10.0
    # at the singular point itself the platform can turn: DKS, locked DOF 1
    a = rpr_at(rpr, 0.0, sign)
    s = summary(a)
    assert s[:4] == summary(generic)[:4] and s[4] == 1
    assert (a.singularity.direct, a.singularity.inverse, a.singularity.constraint) == (
        True, False, False)
    assert a.singularity.indices["direct"] < TOL
    # the other two indices do not see this singularity
    assert a.singularity.indices["inverse"] > 1e-2 and a.singularity.indices["constraint"] > 0.1


def test_3rpr_1e8_from_its_direct_singularity_is_still_generic(rpr):
    a = rpr_at(rpr, 1e-8)
    assert a.singularity.indices["direct"] > TOL
    assert summary(a) == summary(rpr_at(rpr, 0.1))


def test_3rps_approaching_its_constraint_singularity(rps):
    generic = rps_at(rps, 0.3)
    assert summary(generic) == (3, "1T2R", 3, 0, 0, (5, 5, 5), 3, (False,) * 4, 3)
    ratios = []
    for delta in [1e-2, 1e-4, 1e-6]:
        a = rps_at(rps, delta)
        assert summary(a) == summary(generic), delta
        ratios.append(a.singularity.indices["constraint"] / delta)
    assert max(ratios) / min(ratios) < 1.01
    assert 0.1 < ratios[0] < 10.0  # unit-free, of order one (as for the 3-RPR above)
    # at γ = π: the forces are a planar pencil, the order drops to 2, the platform gains a DOF
    a = rps_at(rps, 0.0)
    m, s = a.mobility, a.singularity
    assert (m.dof, m.motion_type, m.constraint_order, m.redundant_constraints) == (4, "1T3R", 2,
                                                                                  1)
    assert s.constraint is True and s.generic_constraint_order == 3
    assert s.indices["constraint"] < TOL
    # One freedom is gained. (Two motion modes meet at this CS; along one of them the direct
    # index also goes to 0, so a DKS may be reported too, its uncontrolled motion listed
    # after the gained one: singularity.uncontrolled.)
    assert len(s.gained) == 1
    assert len(s.motions) == 1 + len(s.uncontrolled)


def test_3rps_1e8_from_its_constraint_singularity_is_still_generic(rps):
    a = rps_at(rps, 1e-8)
    assert a.singularity.indices["constraint"] > TOL
    assert a.mobility.marginal is True
    assert summary(a) == summary(rps_at(rps, 0.3))


def limb_exerting(force_dir, point) -> np.ndarray:
    """The 5 joint twists of a limb whose only constraint is the force along ``force_dir``."""
    return us.ScrewSystem([us.line(force_dir, point)]).reciprocal().basis


def test_marginal_flag_does_not_depend_on_the_limb_order():
    # Limbs 1 and 2 exert forces through the origin at an angle of 1e-10 (dropped: order 1,
    # within a factor 100 of tol); limb 3 a force along z elsewhere.
    a = 1e-10
    limbs = [limb_exerting([1, 0, 0], [0, 0, 0]),
             limb_exerting([np.cos(a), np.sin(a), 0], [0, 0, 0]),
             limb_exerting([0, 0, 1], [1, 0, 0])]
    flags = []
    for order in ([0, 1, 2], [2, 0, 1]):
        r = us.platform_mobility([limbs[i] for i in order], length=1.0)
        assert r.constraint_order == 2
        flags.append(r.marginal)
    assert flags == [True, True]
