"""Sweeps of a kinematically redundant arm, and of a path that starts singular (issue 24)."""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from redundant_mechanisms import scara, srs7
from urdf_builders import rot_y, rot_z

Q_FROM = [0.3, 0.5, -0.4, 0.6, 0.2, 0.7, -0.3]
Q_TO = [-0.1, 0.9, 0.2, -0.2, -0.4, 0.3, 0.5]
ALL7 = "J1,J2,J3,J4,J5,J6,J7"


def srs7_sigma6(q, upper=0.4, fore=0.4) -> float:
    """σ_6 / σ_1 of the 7R's unit joint twists, from the test's own forward kinematics."""
    axes = [np.array([0, 0, 1.0]), np.array([0, 1.0, 0])] * 3 + [np.array([0, 0, 1.0])]
    offsets = [np.zeros(3)] * 3 + [np.array([0, 0, upper]), np.array([0, 0, fore])] + \
        [np.zeros(3)] * 2
    rot, pos, rows = np.eye(3), np.zeros(3), []
    for i in range(7):
        pos = pos + rot @ offsets[i]
        rot = rot @ (rot_z(q[i]) if i % 2 == 0 else rot_y(q[i]))
        s = rot @ axes[i]
        rows.append(np.concatenate([s, np.cross(pos, s)]))
    sv = np.linalg.svd(np.array(rows), compute_uv=False)
    return float(sv[5] / sv[0])


def test_srs7_straight_elbow_found_at_t_075_with_every_joint_actuated():
    # The joint path is linear: J4(t) = 0.6 − 0.8 t = 0 at t* = 0.75, the straight elbow (rank
    # 5: see tests/analysis/test_redundancy.py). J2 ∈ [0.5, 0.9] and J6 ∈ [0.3, 0.7] never
    # vanish (shoulder and wrist stay regular); the test's own screws confirm that the rank
    # drops nowhere else on the path (σ_6 sampled finely falls to its only zero at t* and
    # rises after it).
    ts = np.linspace(0, 1, 401)
    sig = np.array([srs7_sigma6(np.array(Q_FROM) + t * (np.array(Q_TO) - Q_FROM)) for t in ts])
    assert ts[np.argmin(sig)] == pytest.approx(0.75) and sig.min() < 1e-12
    assert np.all(np.diff(sig[ts <= 0.75]) < 0) and np.all(np.diff(sig[ts >= 0.75]) > 0)
    mech = us.Mechanism.from_urdf_string(srs7(actuators=ALL7))
    res = us.sweep(mech, us.linear_path("actuators", Q_FROM, Q_TO, steps=20))
    assert [e.kind for e in res.events] == ["IKS"]
    assert abs(res.events[0].t - 0.75) < 1e-8
    assert "limb 1 loses 1 motion" in res.events[0].text
    # the direct index stays 1: locked, the arm is rigid at every sample
    assert np.allclose(res.series["index_direct"], 1.0)
    free = us.sweep(us.Mechanism.from_urdf_string(srs7()),
                    us.linear_path("q", Q_FROM, Q_TO, steps=20))
    assert [e.kind for e in free.events] == ["IKS"]
    assert abs(free.events[0].t - res.events[0].t) < 1e-8


def test_a_path_starting_at_a_singular_configuration_says_so():
    # SCARA (l1 = 0.4, l2 = 0.3) drawn straight: at x = l1 + l2 = 0.7 the arm is at full reach,
    # R1, R2 and R4 are z lines through three collinear points: the limb's motion order drops
    # from 4 to 3 (an IKS). The pose path starts there and moves inside the workspace.
    mech = us.Mechanism.from_urdf_string(scara())
    res = us.sweep(mech, us.linear_path("pose", [0.7, 0, 0, 0, 0, 0], [0.5, 0.1, 0, 0, 0, 0.3],
                                        steps=10))
    iks = [e for e in res.events if e.kind == "IKS"]
    assert len(iks) == 1 and iks[0].t == 0.0
    (note,) = res.notes
    assert "the path starts at a singular configuration" in note
    assert "start the path a little inside" in note
    assert "switched" not in note


def test_an_actuator_path_that_over_determines_says_so():
    # The bundled five-bar (models/fivebar/README.md) has 2 DOF; with a third actuator (an
    # elbow) the 3 actuator values obey one relation. A path linear in the three values leaves
    # the (curved) set of consistent values between its consistent ends: its inner samples are
    # refused, and the note says why and what to sweep instead.
    mech = us.load("fivebar")
    acts = ["R1_base", "R2_base", "R1_elbow"]
    ends = []
    for q in ([0.1, -0.05, 0.02, 0.03], [0.3, -0.2, 0.1, 0.1]):
        st = mech.assemble(q=q)
        ends.append([mech.joint_value(st.q, j) for j in acts])
    res = us.sweep(mech, us.linear_path("actuators", ends[0], ends[1], steps=4), acts)
    assert any("the 3 actuators over-determine the freedoms they control (1 relation among" in n
               for n in res.notes)
    assert all("over-determine" in m for _, m in res.failed)
