"""Kinematic redundancy, redundant actuation and idle freedoms by kind (issue 24, items 1-3).

Expected values are derived here from the geometry of ``tests/redundant_mechanisms.py``, with the
test's own forward kinematics and screws (``urdf_builders.rot_y``/``rot_z``, ray coordinates
``(ω ; v_O)``), never from urdfscrew's output.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from redundant_mechanisms import planar_rrr, planar_rrr_geometry, rssr, srs7
from urdf_builders import rank, rot_y, rot_z

Q7 = [0.3, 0.5, -0.4, 1.1, 0.2, 0.7, -0.3]
ALL7 = ["J1", "J2", "J3", "J4", "J5", "J6", "J7"]


def srs7_screws(q, upper=0.4, fore=0.4) -> np.ndarray:
    """Shape (7, 6): the 7R's joint twists (z y z y z y z axes; J1-J3 at the origin, J4 at
    height ``upper`` of link 3, J5-J7 ``fore`` further along link 4's z axis)."""
    axes = [np.array([0, 0, 1.0]), np.array([0, 1.0, 0])] * 3 + [np.array([0, 0, 1.0])]
    offsets = [np.zeros(3)] * 3 + [np.array([0, 0, upper]), np.array([0, 0, fore])] + \
        [np.zeros(3)] * 2
    rot, pos, out = np.eye(3), np.zeros(3), []
    for i in range(7):
        pos = pos + rot @ offsets[i]
        rot = rot @ (rot_z(q[i]) if i % 2 == 0 else rot_y(q[i]))
        s = rot @ axes[i]  # the joint's axis is fixed in its child frame
        out.append(np.concatenate([s, np.cross(pos, s)]))
    return np.array(out)


def test_srs7_every_joint_actuated_is_redundant_not_singular():
    # 7 revolutes span all 6 twists at a regular configuration (rank 6, checked on the test's
    # own screws), so the arm has 7 freedoms, a 6-DOF end effector and one self-motion: the
    # null vector of the 7 screws. An actuator on it has no elimination screw (the other six
    # joints span every twist), which is redundancy, not a lost motion. J4's rate in it is 0:
    # the distance shoulder-wrist depends on the elbow angle alone, and the self-motion keeps
    # the wrist (the platform) still.
    screws = srs7_screws(Q7)
    assert rank(screws) == 6
    null = np.linalg.svd(screws.T)[2][-1]
    null = null / null[np.argmax(np.abs(null))]
    assert abs(null[3]) < 1e-12
    mech = us.Mechanism.from_urdf_string(srs7(actuators=",".join(ALL7)))
    a = us.analyse(mech, mech.assemble(q=Q7), finite=False)
    s, m = a.singularity, a.mobility
    assert not s.inverse and not s.direct and not s.constraint
    assert s.indices["inverse"] > 1e-3
    # Locked, no joint is passive: the arm is rigid, every wrench is held (direct index 1).
    assert m.locked_dof == 0 and s.indices["direct"] == pytest.approx(1.0, abs=1e-9)
    assert (m.dof, m.mechanism, m.idle) == (6, 7, 1)
    assert m.idle_kinds.to_dict() == {"self_motion": 1, "appendage": 0, "loop_spin": 0}
    r = m.redundancy
    assert (r.redundant, r.over_determined, len(r.self_motions)) == (1, 0, 1)
    assert r.headline == "actuation redundant: 7 actuators for 6 DOF (1 redundant)"
    got = np.array([r.self_motions[0][j] for j in ALL7])
    assert np.allclose(got, null, atol=1e-9)


def test_srs7_straight_elbow_is_an_inverse_singularity_with_every_joint_actuated():
    # Elbow straight (J4 = 0): shoulder, elbow and wrist on one line. The shoulder's three lines
    # through O and the wrist's through W span the 5-system reciprocal to the force along OW;
    # the elbow axis meets OW, so it adds nothing: rank 5, the limb loses a motion (the
    # translation along OW), whatever is actuated.
    q = list(Q7)
    q[3] = 0.0
    assert rank(srs7_screws(q)) == 5
    mech = us.Mechanism.from_urdf_string(srs7(actuators=",".join(ALL7)))
    s = us.analyse(mech, mech.assemble(q=q), finite=False).singularity
    assert s.inverse
    assert "limb 1 loses 1 motion (its motion order drops from 6 to 5)" in s.text
    assert s.indices["inverse"] < 1e-12
    # 7 joints, rank 5: two idle freedoms, both self-motions of the (serial) arm: the elbow
    # swing and the straight arm turning about its own line, which moves no joint centre but
    # closes no loop (it is no spin in a loop).
    m = us.analyse(mech, mech.assemble(q=q), finite=False).mobility
    assert (m.mechanism, m.dof, m.idle) == (7, 5, 2)
    assert m.idle_kinds.to_dict() == {"self_motion": 2, "appendage": 0, "loop_spin": 0}
    assert m.idle_kinds.words() == "2 self-motions"
    # At this IKS the platform has 5 freedoms, so 7 actuators read as 2 redundant: a count of
    # this point only (at a regular pose: 1 redundant, the test above). The report says so.
    red = m.redundancy
    assert (red.dof, red.redundant, red.at_singularity) == (5, 2, True)
    assert red.headline.endswith("(2 redundant) here, at a singular configuration (first-order"
                                 " counts of this point, not the generic redundancy)")
    assert red.to_dict()["at_singularity"] is True


RB, RP, H = 1.0, 0.3, 0.4


def elimination_rows(geom):
    """Shape (limbs, 3): the actuator rates per planar platform twist ``(v_x, v_y, ω)``.

    ``θ̇_i = (Se_i ∘ ẋ) / (Sa_i ∘ Se_i)`` (seed §4.3) with ``Se_i = (f ; B_i × f)`` the unit
    force along B_i C_i (reciprocal to the passive joints at B_i and C_i) and ``Sa_i`` the z
    line at A_i: ``Se ∘ ẋ = f · v_O + (B × f)_z ω`` and ``Sa ∘ Se = ((B − A) × f)_z``.
    """
    rows = []
    for a, b, c, _ in geom:
        f = (c - b) / np.linalg.norm(c - b)
        m_o = np.cross(b, f)[2]  # moment about O of the force along B C
        m_a = np.cross(b - a, f)[2]  # about A: the actuator's reciprocal product
        # Se ∘ twist (ω ; v_O) = f · v_O + m_O ω; Sa ∘ Se = m_A (Sa the z line at A).
        rows.append(np.array([f[0], f[1], m_o]) / m_a)
    return np.array(rows)


def test_planar_4rrr_names_its_redundant_actuator():
    # 3 DOF (planar), 4 actuated base revolutes: the rate map θ̇ = E (v_x, v_y, ω) is 4 × 3 of
    # rank 3 (its rows are the elimination lines B_i C_i over their transmissions), so one
    # relation c · θ̇ = 0 holds, c the left null vector of E: 1 redundant actuator. By the
    # 4-fold symmetry of the drawn configuration, c ∝ (1, −1, 1, −1).
    e = elimination_rows(planar_rrr_geometry(4, [H] * 4))
    c = np.linalg.svd(e.T)[2][-1]
    c = c / c[0]  # (the report scales its first largest coefficient to 1)
    assert np.allclose(c, [1, -1, 1, -1], atol=1e-9)
    mech = us.Mechanism.from_urdf_string(planar_rrr(4))
    a = us.analyse(mech, mech.assemble(), finite=False)
    r = a.mobility.redundancy
    assert r.headline == "actuation redundant: 4 actuators for 3 DOF (1 redundant)"
    assert (r.redundant, r.over_determined, r.self_motions) == (1, 1, ())
    assert np.allclose([r.relations[0][f"RA{i}"] for i in range(1, 5)], c, atol=1e-9)
    d = a.to_dict()["mobility"]["actuation_redundancy"]
    assert (d["actuators"], d["dof"], d["redundant"]) == (4, 3, 1)
    assert d["text"] == "actuation redundant: 4 actuators for 3 DOF (1 redundant)"
    assert not a.singularity.direct and a.mobility.locked_dof == 0


def concurrent_phi(h):
    """The platform rotation (about its centre, at the origin) that puts the line B C of a limb
    with elbow offset ``h`` through the centre: B on the ray of C, |B| = rp + l, |B − A| = l:
    (rp + l)² + rb² − 2 rb (rp + l) cos φ = l²."""
    ell = np.hypot(0.5 * (RB - RP), h)
    return float(np.arccos(((RP + ell) ** 2 + RB**2 - ell**2) / (2 * RB * (RP + ell))))


def test_planar_4rrr_direct_singularity_needs_all_four_lines_concurrent():
    # DKS of a redundantly actuated mechanism: rank [constraints; actuation wrenches] < 6. The
    # planar constraints give 3 (out of plane); the 4 elimination lines B_i C_i the other 3
    # unless they all meet in one point. Limbs 1-3 have h = 0.4, limb 4 h = 0.5: at
    # φ* = concurrent_phi(0.4) the lines of limbs 1-3 pass through the platform centre and limb
    # 4's does not (its φ* differs), so with RA1..RA4 driven there is no DKS, and with RA1..RA3
    # only (limb 4 passive, exerting no in-plane wrench) there is one: the rotation about the
    # centre, with the actuators locked.
    hs = [H, H, H, 0.5]
    phi = concurrent_phi(H)
    assert abs(phi - concurrent_phi(0.5)) > 0.01
    geom = planar_rrr_geometry(4, hs, phi=phi)
    for _, b, c, _ in geom[:3]:
        assert abs(np.cross(b, c)[2]) < 1e-12  # B, C and the centre collinear
    assert abs(np.cross(geom[3][1], geom[3][2])[2]) > 1e-3
    assert np.linalg.matrix_rank(elimination_rows(geom), tol=1e-9) == 3
    assert np.linalg.matrix_rank(elimination_rows(geom[:3]), tol=1e-9) == 2
    mech = us.Mechanism.from_urdf_string(planar_rrr(4, h=hs))
    st = mech.assemble(pose=[RP * np.cos(phi), RP * np.sin(phi), 0, 0, 0, phi])  # frame at C_1
    for i, (a_, b, _, b0) in enumerate(geom, start=1):  # the derived assembly (RA: A B turned)
        turned = np.arctan2(*(b - a_)[1::-1]) - np.arctan2(*(b0 - a_)[1::-1])
        assert mech.joint_value(st.q, f"RA{i}") == pytest.approx(turned, abs=1e-8)
    four = us.analyse(mech, st, finite=False)
    assert not four.singularity.direct and four.singularity.indices["direct"] > 1e-3
    three = us.analyse(mech, st, ["RA1", "RA2", "RA3"], finite=False)
    assert three.singularity.direct and three.singularity.indices["direct"] < 1e-9
    (turn,) = three.singularity.uncontrolled
    foot = np.cross(turn.vector[:3], turn.vector[3:]) / (turn.vector[:3] @ turn.vector[:3])
    assert np.linalg.norm(foot[:2]) < 1e-7  # about the z line through the centre


def test_panda_idle_freedoms_split_into_self_motion_and_appendage():
    # example-robot-data's Panda: 7 arm revolutes to the hand (the platform: the leaf with the
    # most movable joints above it), two finger joints, the second mimicking the first. At a
    # regular arm configuration the hand has 6 DOF; the mechanism 7 + 1 = 8: one self-motion of
    # the arm (7 − 6) and one freedom of the fingers, which hang off the arm-to-hand chain.
    mech = us.load("panda")
    q = [0.3, 0.5, -0.4, -1.1, 0.2, 1.7, -0.3, 0.01, 0.01]
    m = us.analyse(mech, mech.assemble(q=q), finite=False).mobility
    assert (m.dof, m.mechanism, m.idle) == (6, 8, 2)
    assert m.idle_kinds.to_dict() == {"self_motion": 1, "appendage": 1, "loop_spin": 0}


def test_rssr_coupler_spin_is_an_idle_spin_in_a_loop():
    # RSSR (tests/redundant_mechanisms.py): Grübler–Kutzbach 6 (6 − 1 − 6) + 8 = 2; the output
    # rocker turns about R2 (1 DOF) and the coupler spins about its S1-S2 line, moving no joint
    # centre (S1, S2 on the line, the R axes still) and no centre of mass (the coupler's and the
    # S1 links' at S1): 1 idle freedom, a spin in the loop.
    mech = us.Mechanism.from_urdf_string(rssr())
    m = us.analyse(mech, mech.assemble(), finite=False).mobility
    assert (m.dof, m.mechanism, m.idle, m.grubler_kutzbach) == (1, 2, 1, 2)
    assert m.idle_kinds.to_dict() == {"self_motion": 0, "appendage": 0, "loop_spin": 1}
    assert m.redundancy is None  # one actuator for one DOF


def test_a_platform_without_motion_at_a_dead_point_is_not_said_to_lock_its_actuator(tmp_path):
    # The slider-crank of tests/closure/test_actuator_walk.py at its dead point (θ = 0: crank
    # and rod in line, the slider at its farthest, x = a + b): to first order the crank turns
    # with the slider still (dx/dθ = -a sin θ (1 + a cos θ / √(b² - a² sin² θ)) = 0), so the
    # platform (the slider) has 0 DOF there while the actuator still moves: it drives no motion
    # of the platform, it is not locked.
    from slider_crank_loop import SLIDER_CRANK, TH0

    path = tmp_path / "slider_crank.urdf"
    path.write_text(SLIDER_CRANK)
    mech = us.load(str(path))
    st = mech.assemble(actuators=[-TH0])
    a = us.analyse(mech, st)
    assert a.mobility.dof == 0 and a.mobility.mechanism == 1
    head = a.mobility.redundancy.headline
    assert "locked" not in head
    assert "the platform cannot move here, so the actuator drives no motion of it" in head
