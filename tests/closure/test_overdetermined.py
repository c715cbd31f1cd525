"""Actuator values that over-determine a mechanism (issue 24, item 2).

The planar 4-RRR of ``tests/redundant_mechanisms.py`` has 3 DOF and 4 actuated base revolutes.
Its inverse kinematics is solved here by hand (:func:`planar_rrr_geometry`: each elbow on the
circles about A_i and C_i, on the drawn side), the actuator values are the proximal links' turns
``RA_i = angle(B_i − A_i) − angle(B_i⁰ − A_i)``, typed to 8 significant digits as a user would.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from redundant_mechanisms import planar_rrr, planar_rrr_geometry

POSE = (0.05, 0.02, 0.1)  # platform centre (x, y) and its turn φ


def typed_values(x, y, phi) -> list[float]:
    out = []
    for a, b, _, b0 in planar_rrr_geometry(4, [0.4] * 4, x, y, phi):
        turn = np.arctan2(b[1] - a[1], b[0] - a[0]) - np.arctan2(b0[1] - a[1], b0[0] - a[0])
        out.append(float(f"{turn:.8g}"))
    return out


def test_values_typed_to_8_digits_are_met_in_least_squares():
    # 4 values for 3 DOF: consistent only to their rounding (≤ 5e-9 each), never exactly.
    mech = us.Mechanism.from_urdf_string(planar_rrr(4), source="4rrr.urdf")
    vals = typed_values(*POSE)
    st = mech.assemble(actuators=vals)
    dev = st.actuator_deviation
    assert set(dev) == {"RA1", "RA2", "RA3", "RA4"}
    assert max(abs(v) for v in dev.values()) < 1e-8
    for name, v in zip(mech.actuators, vals, strict=True):  # reached = given + deviation
        assert mech.joint_value(st.q, name) == pytest.approx(v + dev[name], abs=1e-13)
    x, y, phi = POSE  # the platform where the hand solution puts it (frame at C_1)
    xyz = mech.platform_xyzrpy(st)
    assert xyz[0] == pytest.approx(x + 0.3 * np.cos(phi), abs=1e-7)
    assert xyz[1] == pytest.approx(y + 0.3 * np.sin(phi), abs=1e-7)
    assert xyz[5] == pytest.approx(phi, abs=1e-7)
    assert st.to_dict()["actuator_deviation"] == dev


def test_inconsistent_values_say_how_far_from_consistent():
    # RA4 off by 0.01 rad: no configuration holds all four; the least-squares miss is of that
    # order (the relation among the rates spreads it over the four) and is refused, by name.
    mech = us.Mechanism.from_urdf_string(planar_rrr(4), source="4rrr.urdf")
    vals = typed_values(*POSE)
    vals[3] += 0.01
    with pytest.raises(us.AssemblyError) as err:
        mech.assemble(actuators=vals)
    msg = str(err.value)
    assert "4 actuator values over-determine the 3 freedoms" in msg
    assert "from consistent" in msg and "RA4" in msg
    assert "unreachable" not in msg


def test_cli_reports_the_deviation_and_refuses_inconsistent_values(tmp_path):
    path = tmp_path / "4rrr.urdf"
    path.write_text(planar_rrr(4))
    vals = typed_values(*POSE)
    run = [sys.executable, "-m", "urdfscrew", "analyse", str(path), "--no-finite",
           "--actuator-values"]
    ok = subprocess.run(run + [repr(v) for v in vals], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert "actuator values: 4 values over-determine the 3 freedoms they control" in ok.stdout
    assert "actuation redundant: 4 actuators for 3 DOF (1 redundant)" in ok.stdout
    vals[3] += 0.01
    bad = subprocess.run(run + [repr(v) for v in vals], capture_output=True, text=True)
    assert bad.returncode == 1
    lines = bad.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("urdfscrew: error: ")
    assert "over-determine" in lines[0] and "Traceback" not in bad.stderr


def test_no_more_actuators_than_rates_less_equations_needs_no_closure(monkeypatch):
    # The 3-RPS: 9 free rates (R, P per limb, the S of limb 1 as three revolutes) and two
    # spherical loop joints (3 equations each): at least 9 - 6 = 3 freedoms everywhere, so its
    # 3 actuators never over-determine it; the values past its reach are refused without the
    # closures of the start (a sweep past a fold asked this at every sample).
    import urdfscrew.closure.overdetermined as od

    mech = us.load("3rps")
    calls = []
    monkeypatch.setattr(od, "close_loops", lambda *a, **k: calls.append(1))
    q0 = mech.reference_q()
    got = od.hold_least_squares(mech, q0, {"P1": 0.3, "P2": -0.3, "P3": 0.3}, 1e-11)
    assert got is None and calls == []
