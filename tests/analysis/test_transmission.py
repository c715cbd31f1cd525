"""Transmission and constraint indices (urdfscrew.analysis.transmission) against hand values.

Every expected value is derived here from the models' geometry (their READMEs): the index of a
force through ``p`` on a twist is ``|f · v_p| / |v_p|``, the cosine of the angle between the
force and the velocity of its application point (Wang, Wu & Liu 2010, pitch 0).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import urdfscrew as us
from parallel_geometry import (
    assemble_rps,
    rpr_concurrent_phi,
    rps_example9_p_pose,
    rps_example9_r_pose,
    rps_example10_pose,
)
from urdfscrew.analysis.transmission import power_coefficient


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def cross2(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def analysed(model: str, args: dict | None = None, **where) -> us.Analysis:
    mech = us.load(model, args or {})
    state = mech.assemble(**where) if where else None
    return us.analyse(mech, state, finite=False)


# ---------------------------------------------------------------------------------------------
# The power coefficient itself
# ---------------------------------------------------------------------------------------------
def test_power_coefficient_of_a_force_on_a_rotation_is_the_cosine_at_its_point():
    # Rotation about z through the origin; a force through p = (1, 0, 0) at 30° to y:
    # v_p = z × p = (0, 1, 0), so the index is cos 30°.
    twist = np.array([0, 0, 1, 0, 0, 0.0])
    p = np.array([1.0, 0, 0])
    f = np.array([math.sin(math.pi / 6), math.cos(math.pi / 6), 0])
    wrench = np.concatenate([f, np.cross(p, f)])
    assert power_coefficient(wrench, twist, p, 1.0) == pytest.approx(math.cos(math.pi / 6))
    # the twist leaves p still: no power and no maximum, index 0
    still = np.concatenate([[0, 0, 1.0], -np.cross([0, 0, 1.0], p)])
    assert power_coefficient(wrench, still, p, 1.0) == 0.0
    # a couple on a rotation: cosine of the angle between the couple and the axis
    assert power_coefficient(np.array([0, 0, 0, 0, 0.6, 0.8]), twist, None, 1.0) == (
        pytest.approx(0.8))


# ---------------------------------------------------------------------------------------------
# Planar five-bar (models/fivebar/README.md): A1 = (-0.1, 0), A2 = (0.1, 0), P = (0.03, 0.3),
# B1, B2 as given there; platform = distal link 1 (B1 P).
# ---------------------------------------------------------------------------------------------
A1, A2, P = np.array([-0.1, 0.0]), np.array([0.1, 0.0]), np.array([0.03, 0.3])
B1, B2 = np.array([-0.1888631709, 0.1791740407]), np.array([0.2309021840, 0.1512105096])


def test_fivebar_indices_are_sines_of_angles_between_links():
    t = analysed("fivebar").transmission
    assert t.actuators == ("R1_base", "R2_base")
    # Limb 1 drives the platform joint B1 directly: its transmission force is the one through
    # B1 perpendicular to the proximal link (the force along it is a constraint), and B1 moves
    # perpendicular to A1B1 under R1_base: λ1 = 1. With R2_base locked, B2 is fixed and the
    # platform turns about Q = (line A1B1) ∩ (line B2P); B1 moves ⊥ QB1 = ⊥ A1B1: η1 = 1.
    # Limb 2 transmits the force along distal 2 (B2P): λ2 = |sin(A2B2, B2P)|; with R1_base
    # locked the platform turns about B1, P moves ⊥ B1P: η2 = |sin(B1P, B2P)|.
    sin_in2 = abs(cross2(unit(B2 - A2), unit(P - B2)))
    sin_out2 = abs(cross2(unit(P - B1), unit(P - B2)))
    assert t.input == pytest.approx((1.0, sin_in2), abs=1e-7)
    assert t.output == pytest.approx((1.0, sin_out2), abs=1e-7)
    assert t.lti == pytest.approx(min(sin_in2, sin_out2), abs=1e-7)
    assert t.constraint is None  # planar: the limb constraints are redundant
    f2 = t.wrenches[1]
    assert abs(cross2(f2.direction[:2], unit(P - B2))) < 1e-9


def test_fivebar_zeros_at_its_documented_dks_and_iks():
    # README: DKS with the distal links aligned (B1, P, B2 collinear): η2 = sin 0 = 0.
    dks = analysed("fivebar", pose=[0.0525182126, 0.1140969502, 0, 0, 0, -0.7677662212])
    assert dks.singularity.direct
    assert dks.transmission.output[1] < 1e-6 and dks.transmission.lti < 1e-6
    # README: IKS with limb 2 stretched (A2, B2, P collinear): λ2 = 0.
    iks = analysed("fivebar", actuators=[0, 1.1470445181])
    assert iks.singularity.inverse
    assert iks.transmission.input[1] < 1e-6 and iks.transmission.lti < 1e-6


# ---------------------------------------------------------------------------------------------
# Planar 3-RPR (models/3rpr/README.md): th_i = 2π(i−1)/3, B_i = rb u(th_i),
# A_i = (x, y) + rp u(th_i + φ); defaults rb 0.4, rp 0.15, x 0.02, y 0.01, φ 0.3.
# ---------------------------------------------------------------------------------------------
def rpr_points(x=0.02, y=0.01, phi=0.3, rb=0.4, rp=0.15):
    th = [2 * math.pi * i / 3 for i in range(3)]
    b = [rb * np.array([math.cos(t), math.sin(t)]) for t in th]
    a = [np.array([x, y]) + rp * np.array([math.cos(t + phi), math.sin(t + phi)]) for t in th]
    return b, a


def meet(p1, d1, p2, d2) -> np.ndarray:
    """The intersection of the lines p1 + s d1 and p2 + u d2 (plane)."""
    s = np.linalg.solve(np.column_stack([d1, -d2]), p2 - p1)[0]
    return p1 + s * d1


def output_indices(points, dirs) -> list[float]:
    """η_i for forces along lines (points[i], dirs[i]): the platform turns about the meeting
    point Q of the two other lines, so A_i moves ⊥ (A_i − Q)."""
    out = []
    for i in range(3):
        j, k = [m for m in range(3) if m != i]
        q = meet(points[j], dirs[j], points[k], dirs[k])
        v = np.array([-(points[i] - q)[1], (points[i] - q)[0]])
        out.append(abs(float(unit(dirs[i]) @ unit(v))))
    return out


def test_3rpr_with_p_actuated_transmits_along_the_legs():
    b, a = rpr_points()
    legs = [ai - bi for ai, bi in zip(a, b, strict=True)]
    t = analysed("3rpr", {"actuation": "P"}).transmission
    assert t.input == pytest.approx((1.0, 1.0, 1.0), abs=1e-9)  # force ∥ slider
    assert t.output == pytest.approx(tuple(output_indices(a, legs)), abs=1e-7)


def test_3rpr_with_r_actuated_transmits_across_the_legs():
    # R actuated: the force through A_i perpendicular to the leg (the P joint passes no
    # force across... along the leg, which is free); A_i moves ⊥ leg under R_i: λ_i = 1.
    b, a = rpr_points()
    across = [np.array([-(ai - bi)[1], (ai - bi)[0]]) for ai, bi in zip(a, b, strict=True)]
    t = analysed("3rpr").transmission
    assert t.input == pytest.approx((1.0, 1.0, 1.0), abs=1e-9)
    assert t.output == pytest.approx(tuple(output_indices(a, across)), abs=1e-7)


def test_3rpr_zero_output_indices_at_the_seed_example_8_dks():
    # x = y = 0, cos φ = rp/rb: the three transmission forces meet at the centre.
    a = analysed("3rpr", pose=(0, 0, 0, 0, 0, rpr_concurrent_phi()))
    assert a.singularity.direct
    assert max(a.transmission.output) < 1e-6


# ---------------------------------------------------------------------------------------------
# 3-RPS (models/3rps/README.md): rb 0.3, rp 0.15, h 0.35, drawn at the symmetric home pose
# ---------------------------------------------------------------------------------------------
def test_3rps_home_pose_by_hand():
    # Legs 2 and 3 locked: the S centres A_2, A_3 keep their height and the constraint forces
    # (through A_i along t_i) hold: ω_z = 0, v_x = v_y = 0 and v_z + rp (ω × u_j)_z = 0 for
    # j = 2, 3 give ω = (0, 1, 0), v_centre = (0, 0, −rp/2), so v(A_1) = (0, 0, −3 rp / 2):
    # vertical. η_1 = the vertical component of the leg's unit vector, h / √((rb − rp)² + h²).
    # λ = 1: the force is along the slider. Removing limb 1's constraint force (along t_1 = y)
    # frees the twist ω = (2 (rb − rp)/h, 0, 1), v_centre = (0, 2 rp, 0), under which
    # v(A_1) = (0, 3 rp, 0) ∥ t_1: κ_1 = 1 (and likewise for limbs 2, 3 by symmetry).
    rb, rp, h = 0.3, 0.15, 0.35
    t = analysed("3rps").transmission
    eta = h / math.hypot(rb - rp, h)
    assert t.input == pytest.approx((1.0,) * 3, abs=1e-9)
    assert t.output == pytest.approx((eta,) * 3, abs=1e-9)
    assert t.constraint == pytest.approx((1.0,) * 3, abs=1e-9)
    assert t.constraint_limbs == ("limb 1", "limb 2", "limb 3")


def test_3rps_constraint_index_zero_at_the_seed_example_10_cs():
    mech = us.load("3rps")
    R, c, _ = rps_example10_pose()
    a = us.analyse(mech, assemble_rps(mech, R, c)[0], finite=False)
    assert a.singularity.constraint
    assert a.transmission.ci < 1e-6


# ---------------------------------------------------------------------------------------------
# 3-PRS (models/3prs/README.md): vertical sliders, legs from R_i = rb u_i to A_i = rp u_i + h z
# ---------------------------------------------------------------------------------------------
def test_3prs_home_pose_and_documented_singularities():
    # Leg unit vector ((rp − rb) u_i + h z)/l = (−0.6, 0.8) in its plane (rb 0.3, rp 0.15, h 0.2,
    # l = 0.25): λ = cos(slider, leg) = 0.8; η = its vertical component (the 3-RPS argument,
    # the same constraint and transmission lines), 0.8.
    t = analysed("3prs").transmission
    assert t.input == pytest.approx((0.8,) * 3, abs=1e-9)
    assert t.output == pytest.approx((0.8,) * 3, abs=1e-9)
    dks = analysed("3prs", pose=[-0.0157894737, 0, 0.1539661693, 0, 0.6608452958, 0])
    assert dks.singularity.direct and dks.transmission.lti < 1e-6
    iks = analysed("3prs", actuators=[0.3870828693, 0, 0])
    assert iks.singularity.inverse and iks.transmission.input[0] < 1e-6


def test_json_holds_the_indices():
    d = analysed("fivebar").to_dict()["transmission"]
    assert set(d) >= {"input", "output", "lti", "constraint", "ci", "wrenches"}
    assert d["lti"] == pytest.approx(min(d["input"] + d["output"]))


# ---------------------------------------------------------------------------------------------
# Agile Eye (models/agileeye/README.md): on the yaw path R = Rot(z, φ), actuators (0, 0, φ),
# the distal-link plane normals are n1 = (−cos φ, −sin φ, 0), n2 = −y, n3 = −z and the
# actuator axes u1 = x, u2 = y, u3 = z. Each limb transmits the couple along n_i: λ_i =
# |u_i · n_i| = (|cos φ|, 1, 1); with two actuators locked the platform turns about
# n_j × n_k: η = (|n1 · x|, |n2 · (−sin φ, cos φ, 0)|, |n3 · z|) = (|cos φ|, |cos φ|, 1).
# ---------------------------------------------------------------------------------------------
def test_agileeye_yaw_path_by_hand_and_zero_at_its_combined_singularity():
    phi = 0.6
    a = analysed("agileeye", actuators=[0, 0, phi])
    t = a.transmission
    c = math.cos(phi)
    assert t.input == pytest.approx((c, 1.0, 1.0), abs=1e-7)
    assert t.output == pytest.approx((c, c, 1.0), abs=1e-7)
    assert t.lti == pytest.approx(c, abs=1e-7)
    s = analysed("agileeye", actuators=[0, 0, math.pi / 2])  # README: IKS and DKS at φ = π/2
    assert s.singularity.inverse and s.singularity.direct
    assert s.transmission.lti < 1e-6


def test_3rps_seed_example_9_dks_zero_output_index():
    # Example 9 (parallel_geometry): P actuated, limb 2 in the platform plane; R actuated,
    # the plane of the S centres perpendicular to limb 2: both direct singularities.
    mech = us.load("3rps")
    a = us.analyse(mech, assemble_rps(mech, *rps_example9_p_pose())[0], finite=False)
    assert a.singularity.direct and min(a.transmission.output) < 1e-6
    a = us.analyse(mech, assemble_rps(mech, *rps_example9_r_pose())[0], ["R1", "R2", "R3"],
                   finite=False)
    assert a.singularity.direct and min(a.transmission.output) < 1e-6


def test_an_rssr_crank_transmits_along_its_coupler_though_the_rod_spins_idle():
    # The RSSR of tests/redundant_mechanisms.py: crank R1 about x at the origin, S1 at
    # (0, 0.2, 0); rocker R2 about y at (0.5, 0, 0), S2 at (0.5, 0, 0.3). Its limb (R1, S1, S2)
    # has 7 freedoms for 6 motions (the coupler spins about S1 S2), but with R1 locked the two
    # S span only 5: the crank keeps its elimination screw, the force along S1 S2,
    # d = (0.5, -0.2, 0.3) / √0.38. λ: S1 moves along R1's x × (0, 0.2, 0) = (0, 0, 0.2), so
    # λ = |d_z| = 0.3 / √0.38; η: S2 moves along R2's y × (0, 0, 0.3) = (0.3, 0, 0), so
    # η = |d_x| = 0.5 / √0.38. (The S written as three revolutes has its centre at S1, where
    # its axes meet: not half-way to the crank's pivot, where R1's axis meets S1x's.)
    from redundant_mechanisms import rssr

    mech = us.Mechanism.from_urdf_string(rssr())
    a = us.analyse(mech, mech.assemble(), finite=False)
    t = a.transmission
    assert t.reason is None
    assert t.input[0] == pytest.approx(0.3 / np.sqrt(0.38), abs=1e-9)
    assert t.output[0] == pytest.approx(0.5 / np.sqrt(0.38), abs=1e-9)
    assert t.lti == pytest.approx(0.3 / np.sqrt(0.38), abs=1e-9)
    centres = mech.joint_centres(mech.assemble())
    names = [e.name for e in mech.graph.edges]
    for j in ("S1x", "S1y", "S1z"):
        np.testing.assert_allclose(centres[names.index(j)], [0.0, 0.2, 0.0], atol=1e-12)


def test_restricted_twists_are_each_the_twist_the_other_five_rows_leave():
    # Six independent rows F: the twist reciprocal (x ∘ y = swap(x) · y) to every row but i
    # is swap of F⁻¹'s column i (F g = e_i), signed so that row i does positive power: the
    # one _best_twist finds from the other five rows one at a time.
    from urdfscrew.analysis.transmission import _best_twist, restricted_twists
    from urdfscrew.screws.screw import swap_halves

    rows = np.random.default_rng(4).standard_normal((6, 6))
    twists = restricted_twists(rows)
    for i in range(6):
        others = np.delete(rows, i, axis=0)
        assert np.abs(others @ swap_halves(twists[i])).max() < 1e-12  # reciprocal to them
        assert rows[i] @ swap_halves(twists[i]) > 0
        assert np.allclose(twists[i], _best_twist(others, unit(rows[i])), rtol=0, atol=1e-12)
    # dependent rows (the sixth a combination of two others): no certain answer
    rows[5] = rows[0] + 2.0 * rows[1]
    assert restricted_twists(rows) is None


def test_a_plane_of_locked_velocities_gives_its_normal_as_the_residual_does():
    # span(full) = R³ and span(locked) the plane z = 0 (tilted rows): the unit vector of
    # span(full) orthogonal to span(locked) is ±z, signed with its largest component positive.
    from urdfscrew.analysis.transmission import _orthogonal_in

    full = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, 0.2, 0.9], [1.0, 1.0, 1.0]])
    locked = np.array([[1.0, 2.0, 0.0], [0.5, -1.0, 0.0], [3.0, 1.0, 0.0]])
    assert np.allclose(_orthogonal_in(full, locked), [0.0, 0.0, 1.0], atol=1e-15)
    assert np.allclose(_orthogonal_in(full, -locked[:2] @ [[0, 1, 0], [0, 0, 1], [1, 0, 0]]),
                       [1.0, 0.0, 0.0], atol=1e-15)  # the plane x = 0
    # span(full) the plane z = 0, span(locked) the line along (2, 1, 0) in it: the unit
    # vector of the plane orthogonal to the line is ±(1, −2, 0)/√5, its largest component
    # positive: (−1, 2, 0)/√5 (the residual's SVD gives the same)
    assert np.allclose(_orthogonal_in(locked, np.array([[4.0, 2.0, 0.0]])),
                       np.array([-1.0, 2.0, 0.0]) / np.sqrt(5.0), atol=1e-15)
