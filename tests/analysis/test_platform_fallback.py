"""A legged robot without ``<mechanism>`` (issue 25 §5): its default platform is given up.

Fixture (written here, in example-parallel-robots form: an URDF tree and ``robot.yaml``
beside it, as battobot and digit-like robots are): a biped on a pelvis (the root), two
planar legs in the planes y = ±0.1. Leg s: ``hipz_s`` (pelvis → hip, axis z at (0, ±0.1,
0)), ``hipy_s`` (hip → thigh, axis y, 0.05 below), ``knee_s`` (thigh → shin, axis y, at
K = (0, 0, −0.4) in the thigh), ``ankle_s`` (shin → foot, axis y, 0.4 below the knee); the
knee is driven by a four-bar on the thigh: ``knee_motor_s`` at P = (0.06, 0, −0.02) (thigh →
crank), ``crank_rod_s`` at R = P + (0.05, 0, −0.03) (crank → rod), and the rod's end
E = K + (0.05, 0, 0.04) closed to the shin by a ``3d`` closure (closure frames
``closedloop<k>_A`` on the rod at E − R = (−0.06, 0, −0.31), ``closedloop<k>_B`` on the shin at
E − K = (0.05, 0, 0.04)), drawn closed. ``name_mot``: hipz, hipy, knee_motor, ankle of both
legs.

Without ``<mechanism>`` the default platform is a foot (the leaf with the most movable joints
above it); the other leg's actuators lie in no limb between the pelvis and it, which was
exit 2 ("actuator 'hipz_right' is not in a limb between base and platform").

Hand derivation (the linkage, as ``--no-platform`` reads it). Per leg, the cycle thigh –
crank – rod – shin is a planar four-bar: its joints knee, knee_motor, crank_rod (3
coordinates) and a point closure whose 3 equations have rank 2 (the closure point lies in
the leg's plane on both bodies: the equation across the plane holds identically), so the loop
group has mobility 3 − 2 = 1, 1 redundant equation of 3, and Grübler–Kutzbach
6 (4 − 1 − 4) + 3 + 3 = 0 (4 bodies, 3 R and the S closure). hipz, hipy and ankle lie on no
cycle: one freedom each. Mechanism mobility 2 · (1 + 3) = 8; redundant 2 of 6; GK of the
whole 6 (13 − 1 − 14) + 18 = 6 (13 bodies: pelvis and 6 per leg; 14 joints: 12 R and 2 S).
With the eight actuators held: each four-bar is driven by its motor (not at a dead point:
(P→R) × (R→E) = 0.05·(−0.31) − (−0.03)(−0.06) ≠ 0, and (K→E) × (R→E) ≠ 0 likewise), and
hipz, hipy, ankle are actuated: locked mobility 0.
"""

from __future__ import annotations

import json

import urdfscrew as us
from urdfscrew.cli.main import main

INERTIAL = ('<inertial><mass value="0.1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0"'
            ' ixz="0" iyz="0"/></inertial>')


def _joint(name, parent, child, xyz, axis=None, kind="revolute") -> str:
    ax = f'<axis xyz="{axis}"/>' if axis else ""
    limit = ('<limit lower="-3" upper="3" effort="10" velocity="10"/>' if kind == "revolute"
             else "")
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="0 0 0"/>{ax}{limit}</joint>')


def biped(tmp_path, sides=("left", "right")) -> str:
    """The fixture's robot.urdf and robot.yaml (module docstring); ``sides``: whose joints
    ``name_mot`` lists. Returns the URDF's path."""
    parts = [f'<link name="pelvis">{INERTIAL}</link>']
    loops, motors = [], []
    for k, (side, y) in enumerate((("left", 0.1), ("right", -0.1)), start=1):
        n = {x: f"{x}_{side}" for x in ("hip", "thigh", "shin", "foot", "crank", "rod")}
        parts += [f'<link name="{v}">{INERTIAL}</link>' for v in n.values()]
        parts += [_joint(f"hipz_{side}", "pelvis", n["hip"], f"0 {y} 0", "0 0 1"),
                  _joint(f"hipy_{side}", n["hip"], n["thigh"], "0 0 -0.05", "0 1 0"),
                  _joint(f"knee_{side}", n["thigh"], n["shin"], "0 0 -0.4", "0 1 0"),
                  _joint(f"ankle_{side}", n["shin"], n["foot"], "0 0 -0.4", "0 1 0"),
                  _joint(f"knee_motor_{side}", n["thigh"], n["crank"], "0.06 0 -0.02", "0 1 0"),
                  _joint(f"crank_rod_{side}", n["crank"], n["rod"], "0.05 0 -0.03", "0 1 0"),
                  f'<link name="closedloop{k}_A"/>', f'<link name="closedloop{k}_B"/>',
                  _joint(f"cl{k}A", n["rod"], f"closedloop{k}_A", "-0.06 0 -0.31", kind="fixed"),
                  _joint(f"cl{k}B", n["shin"], f"closedloop{k}_B", "0.05 0 0.04", kind="fixed")]
        loops.append(f"[closedloop{k}_A, closedloop{k}_B]")
        if side in sides:
            motors += [f"hipz_{side}", f"hipy_{side}", f"knee_motor_{side}", f"ankle_{side}"]
    (tmp_path / "robot.urdf").write_text('<robot name="biped">' + "".join(parts) + "</robot>")
    (tmp_path / "robot.yaml").write_text(
        f"closed_loop: [{', '.join(loops)}]\ntype: ['3d', '3d']\n"
        f"name_mot: [{', '.join(motors)}]\n")
    return str(tmp_path / "robot.urdf")


def _check_linkage(d: dict) -> None:
    """The hand-derived linkage (module docstring) in analyse's JSON."""
    assert d["mobility"]["platform"] is None
    assert (d["mobility"]["mechanism"], d["mobility"]["grubler_kutzbach"]) == (8, 6)
    assert (d["mobility"]["redundant_constraints"], d["mobility"]["closure_equations"]) == (
        2, 6)
    assert [(g["mobility"], g["redundant_constraints"], g["equations"], g["grubler_kutzbach"])
            for g in d["loop_groups"]] == [(1, 1, 3, 0), (1, 1, 3, 0)]
    assert d["mobility"]["locked_dof"] == 0
    assert sorted(d["open_joints"]) == sorted(f"{j}_{s}" for j in ("hipz", "hipy", "ankle")
                                              for s in ("left", "right"))


def test_legs_without_mechanism_are_analysed_as_a_linkage_and_say_why(tmp_path, capsys):
    path = biped(tmp_path)
    assert main(["analyse", path, "--no-finite", "--json"]) == 0
    out, err = capsys.readouterr()
    d = json.loads(out)
    _check_linkage(d)
    why = d["platform_fallback"]
    assert why.startswith("analysed as a linkage") and "'hipz_right'" in why and "\n" not in why
    assert why in d["warnings"]
    assert not any("the platform is" in w for w in d["warnings"])  # the default's warning
    assert main(["analyse", path, "--no-finite"]) == 0
    out, err = capsys.readouterr()
    flowing = " ".join(out.split())  # the text wraps lines at 100 columns
    assert flowing.count(why) == 1 and max(len(ln) for ln in out.splitlines()) <= 100
    assert err.count("urdfscrew: warning: analysed as a linkage") == 1


def test_the_fallback_reads_as_no_platform_does(tmp_path, capsys):
    path = biped(tmp_path)
    assert main(["analyse", path, "--no-finite", "--no-platform", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    _check_linkage(d)
    assert d["platform_fallback"] is None  # the user asked for it: nothing to explain


def test_a_platform_the_user_names_stays_a_usage_error(tmp_path, capsys):
    path = biped(tmp_path)
    assert main(["analyse", path, "--no-finite", "--platform", "foot_left"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("urdfscrew: error: ") and "hipz_right" in err[0]
    mech = us.load(path, platform="foot_left")
    assert mech.platform == "foot_left" and mech.platform_fallback is None


def test_actuators_that_fit_the_default_platform_keep_it(tmp_path):
    # Only the left leg's joints actuated: all of them lie on the limb pelvis -> foot_left.
    mech = us.load(biped(tmp_path, sides=("left",)))
    assert mech.platform == "foot_left" and mech.platform_fallback is None
    assert any("the platform is 'foot_left'" in w for w in mech.warnings)
