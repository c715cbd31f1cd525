"""Closures at the file's precision (issue 25 §4): a file whose loops close only to its rounding.

Fixture (written here, not a copy of another project's file): a spherical 3-RRR, the Agile Eye
(Gosselin, St-Pierre and Gagné 1996) turned by a generic rotation ``R0`` and moved to a centre
``O`` off the origin, so that its axis directions and joint positions are irrational numbers.
In the exact geometry (``R0 e_k`` for the Agile Eye's axes x, y, z) all nine revolute axes
pass through ``O``; limb i has base axis ``u_i``, elbow axis ``w_i`` and platform axis
``v_i`` (Agile Eye labels: u = (x, y, z), w = (z, x, y), v = (y, z, x)), every joint frame at
``O + r a`` on its axis. Limb 1 carries the platform in the tree; limbs 2 and 3 close on it by
revolute closures about ``v_2``, ``v_3`` (MJCF: two site connects on the axis, as CAD exports
write them; URDF: a revolute ``<loop_joint>``).

Written with every number to 6 significant digits (``%.6g``), the axes no longer meet exactly:
they pass ~1e-7 apart, the loops close only to ~1e-7 at the drawn configuration, and no joint
motion closes them (a spherical chain's position closure holds only at concurrent axes).

Hand derivation of the answer (the exact mechanism): a chain of revolutes whose axes all pass
through ``O`` moves its end in rotations about ``O`` only, and three non-coplanar such axes
give all of them: each limb's motion is the 3-system of rotations about lines through ``O``,
its constraint the 3-system of forces through ``O``; the platform constraint (their union) is
that 3-system, so the platform has 3 DOF, 0T3R, rotations about every line through ``O``;
the mechanism mobility is 3 (the platform's rotations, no idle motion) and Grübler–Kutzbach
gives ``6 (n − 1 − j) + Σf = 6 (8 − 1 − 9) + 9 = −3`` (8 bodies: base, 6 limb links,
platform; 9 revolutes).
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

import reader_fixtures as fx
import urdfscrew as us
from urdfscrew.analysis.mechanism_analysis import analyse
from urdfscrew.cli.main import main
from urdfscrew.errors import AssemblyError
from urdfscrew.screws.decision_frame import DEGENERATE

CENTRE = np.array([0.0123, -0.0456, 0.0789])
R = 0.1  # distance of the joint frames from the centre


def _rotation(axis, angle) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


_R0 = _rotation((0.3, -0.5, 0.8), 0.7)
_E = np.eye(3)
U = [_R0 @ _E[0], _R0 @ _E[1], _R0 @ _E[2]]
W = [_R0 @ _E[2], _R0 @ _E[0], _R0 @ _E[1]]
V = [_R0 @ _E[1], _R0 @ _E[2], _R0 @ _E[0]]
INERTIAL_MJCF = '<inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>'
INERTIAL_URDF = ('<inertial><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5"'
                 ' ixy="0" ixz="0" iyz="0"/></inertial>')


def _f(v, digits: int) -> str:
    return " ".join(f"{float(x):.{digits}g}" for x in v)


def mjcf(digits: int = 6, open_by: float = 0.0) -> str:
    """The MJCF (body frames parallel to the world at the drawn qpos0 = 0).

    ``open_by``: the platform's site of the second connect of limb 3 moved by this much
    (length units) across the axis ``v_3``, leaving that loop open by about as much.
    """
    bodies, platform_sites = [], []
    across = np.cross(V[2], U[2])
    across /= np.linalg.norm(across)
    for i in range(3):
        u, w, v = U[i], W[i], V[i]
        if i == 0:
            inner = (f'<body name="platform" pos="{_f(R * (v - w), digits)}">'
                     f'<joint name="top1" type="hinge" axis="{_f(v, digits)}"/>'
                     f"{INERTIAL_MJCF}%SITES%</body>")
        else:
            inner = "".join(f'<site name="d{i + 1}_{k}" pos="{_f(k * R * v - R * w, digits)}"/>'
                            for k in (1, 2))
            for k in (1, 2):
                shift = open_by * across if (i, k) == (2, 2) else 0.0
                platform_sites.append(f'<site name="p{i + 1}_{k}"'
                                      f' pos="{_f(k * R * v - R * V[0] + shift, digits)}"/>')
        bodies.append(
            f'<body name="prox{i + 1}" pos="{_f(CENTRE + R * u, digits)}">'
            f'<joint name="mot{i + 1}" type="hinge" axis="{_f(u, digits)}"/>{INERTIAL_MJCF}'
            f'<body name="dist{i + 1}" pos="{_f(R * (w - u), digits)}">'
            f'<joint name="mid{i + 1}" type="hinge" axis="{_f(w, digits)}"/>{INERTIAL_MJCF}'
            + inner + "</body></body>")
    connects = "".join(f'<connect name="top{i}_{k}" site1="d{i}_{k}" site2="p{i}_{k}"/>'
                       for i in (2, 3) for k in (1, 2))
    motors = "".join(f'<motor joint="mot{i}"/>' for i in (1, 2, 3))
    return ('<mujoco model="spherical_3rrr"><compiler angle="radian"/><worldbody>'
            + "".join(bodies).replace("%SITES%", "".join(platform_sites))
            + f"</worldbody><equality>{connects}</equality><actuator>{motors}</actuator>"
            "</mujoco>")


def urdf(digits: int = 6, open_by: float = 0.0) -> str:
    """The same mechanism in the urdfscrew format (loop joints ``top2``, ``top3``).

    ``open_by``: ``top3``'s platform frame moved by this much across its axis.
    """
    def joint(name, parent, child, xyz, axis):
        return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="{_f(xyz, digits)}"/>'
                f'<axis xyz="{_f(axis, digits)}"/>'
                '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>')

    across = np.cross(V[2], U[2])
    across /= np.linalg.norm(across)
    parts = ['<mechanism base="base" platform="platform"/>', '<link name="base"/>',
             f'<link name="platform">{INERTIAL_URDF}</link>']
    for i in range(3):
        u, w, v = U[i], W[i], V[i]
        parts += [f'<link name="prox{i + 1}">{INERTIAL_URDF}</link>',
                  f'<link name="dist{i + 1}">{INERTIAL_URDF}</link>',
                  joint(f"mot{i + 1}", "base", f"prox{i + 1}", CENTRE + R * u, u),
                  joint(f"mid{i + 1}", f"prox{i + 1}", f"dist{i + 1}", R * (w - u), w),
                  f'<actuator joint="mot{i + 1}"/>']
        if i == 0:
            parts.append(joint("top1", "dist1", "platform", R * (v - w), v))
        else:
            shift = open_by * across if i == 2 else 0.0
            parts.append(f'<loop_joint name="top{i + 1}" type="revolute">'
                         f'<link1 link="dist{i + 1}" xyz="{_f(R * (v - w), digits)}" rpy="0 0 0"/>'
                         f'<link2 link="platform" xyz="{_f(R * (v - V[0]) + shift, digits)}"'
                         f' rpy="0 0 0"/><axis xyz="{_f(v, digits)}"/></loop_joint>')
    return '<robot name="spherical_3rrr">' + "".join(parts) + "</robot>"


def _write(tmp_path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def _check_spherical(a, centre=CENTRE) -> None:
    """The hand-derived answer (module docstring) on an analysis."""
    r = a.mobility
    assert (r.dof, r.motion_type, r.mechanism, r.grubler_kutzbach) == (3, "0T3R", 3, -3)
    assert r.platform_constraint.order == 3
    assert all(lb.motion.order == 3 for lb in r.limbs)
    # every platform twist a rotation about a line through the centre: v_O = O × ω ... i.e.
    # the velocity of the centre point, v_O + ω × O, is zero
    for tw in r.platform_motion.basis:
        w, v = np.asarray(tw[:3]), np.asarray(tw[3:])
        assert np.linalg.norm(v + np.cross(w, centre)) <= 1e-5 * R * np.linalg.norm(w)
    assert not a.singular
    assert not r.marginal


def _loaders():
    return [("mjcf", "spm.xml", mjcf), ("urdf", "spm.urdf", urdf)]


@pytest.mark.parametrize("kind,name,writer", _loaders(), ids=["mjcf", "urdf"])
def test_rounded_spherical_3rrr_is_analysed_as_closed(kind, name, writer, tmp_path):
    if kind == "mjcf":
        pytest.importorskip("mujoco")
    mech = us.load(_write(tmp_path, name, writer(6)))
    a = analyse(mech, finite=True)
    _check_spherical(a)
    assert a.mobility.finite.finite == 3
    fp = a.mounting.precision
    # the gap is the rounding: well above assembly's 1e-10 L, within the accepted 1e-5 of the
    # size of the coordinates (the largest here: a platform site, |x| < 0.2)
    assert 1e-9 < fp.relative and fp.gap <= fp.bound == pytest.approx(1e-5 * fp.size)
    assert mech.length <= fp.size < 0.2
    assert fp.rank_tol == pytest.approx(math.sqrt(fp.relative))
    assert a.mobility.tol == fp.rank_tol  # every decision at the tolerance that covers it
    assert any("the file's precision" in w and f"{fp.gap:.3g}" in w for w in a.warnings)
    # L is the mechanism's size (joint frames at R = 0.1 from the centre), not the 1e-7
    # spread of the rounded axes
    assert mech.length == pytest.approx(R, rel=1e-3)


def test_point_closures_where_the_axes_meet_far_from_the_origin(tmp_path):
    # The Orbita-like spherical 3-RRR of reader_fixtures (limbs 2 and 3 close on the platform
    # by a point closure at a point of their last axis, as onshape-to-robot's orbita does;
    # centre (0.02, -0.01, 0.25), about 5 L from the origin, drawn open by order-1 turns),
    # every number rounded to 6 digits. By hand: limb 1 (RRR through O) is constrained by the
    # forces through O, limbs 2 and 3 (RR through O, then S at a point P_i ≠ O of the axis
    # through O) by the force along O P_i; their union is the forces through O: 3 DOF, 0T3R
    # about O, mechanism 3; GK = 6 (8 − 1 − 9) + 7 + 2·3 = 1.
    m = fx.spherical_3rrr()
    text = re.sub(r"-?\d+\.\d+(e-?\d+)?", lambda mt: f"{float(mt.group(0)):.6g}",
                  fx.urdfscrew_text(m))
    mech = us.load(_write(tmp_path, "orbita.urdf", text))
    a = analyse(mech, finite=False)
    r = a.mobility
    assert (r.dof, r.motion_type, r.mechanism, r.grubler_kutzbach) == (3, "0T3R", 3, 1)
    centre = np.array([0.02, -0.01, 0.25])
    for tw in r.platform_motion.basis:
        w, v = np.asarray(tw[:3]), np.asarray(tw[3:])
        assert np.linalg.norm(v + np.cross(w, centre)) <= 1e-4 * np.linalg.norm(w)
    fp = a.mounting.precision
    assert fp.size > 4 * fp.length and fp.gap <= fp.bound  # judged against the coordinates


def test_drawn_open_and_rounded_is_mounted_to_its_precision(tmp_path):
    # The same Orbita-like mechanism as example-parallel-robots writes it (closure frames as
    # links, a YAML of 3d closures, drawn open by order-1 turns), every number to 6 digits:
    # mounting's homotopy cannot close the last gap; the least squares from the drawing does.
    m = fx.spherical_3rrr()
    for name, text in fx.epr_files(m).items():
        _write(tmp_path, name, re.sub(r"-?\d+\.\d+(e-?\d+)?",
                                      lambda mt: f"{float(mt.group(0)):.6g}", text))
    mech = us.load(str(tmp_path / "robot.urdf"))
    a = analyse(mech, finite=False)
    assert (a.mobility.dof, a.mobility.motion_type, a.mobility.mechanism) == (3, "0T3R", 3)
    assert a.mounting.precision is not None and a.mounting.drawn_residual > 1e-3


@pytest.mark.parametrize("kind,name,writer", _loaders(), ids=["mjcf", "urdf"])
def test_the_same_mechanism_written_exactly_is_unaffected(kind, name, writer, tmp_path):
    if kind == "mjcf":
        pytest.importorskip("mujoco")
    mech = us.load(_write(tmp_path, name, writer(17)))
    a = analyse(mech, finite=False)
    _check_spherical(a)
    assert a.mounting is None or a.mounting.precision is None
    assert a.mobility.tol == us.DEFAULT_TOL
    assert (mech.round_off, mech.closure_floor, mech.rank_floor) == (DEGENERATE, 0.0, 0.0)


def test_a_regular_mechanism_keeps_its_tolerances():
    mech = us.load("3rps")
    a = analyse(mech, finite=False)
    assert a.mounting is None and a.mobility.tol == us.DEFAULT_TOL
    assert (mech.closure_floor, mech.rank_floor) == (0.0, 0.0)


@pytest.mark.parametrize("kind,name,writer", _loaders(), ids=["mjcf", "urdf"])
def test_a_loop_open_by_1e_3_L_is_still_refused(kind, name, writer, tmp_path):
    if kind == "mjcf":
        pytest.importorskip("mujoco")
    mech = us.load(_write(tmp_path, name, writer(6, open_by=1e-3 * R)))
    # (the load reads the written digits: round_off is then 10 x 5e-6, the L of a rounded file)
    before = (mech.round_off, mech.closure_floor, mech.rank_floor)
    with pytest.raises(AssemblyError) as err:
        mech.assemble()
    assert "\n" not in str(err.value) and "top3" in str(err.value)
    # refused without changing the mechanism's tolerances
    assert (mech.round_off, mech.closure_floor, mech.rank_floor) == before
    assert before[1:] == (0.0, 0.0) and before[0] >= DEGENERATE


def test_a_loop_open_by_1e_4_L_is_refused_too(tmp_path):
    # ten times the accepted bound (1e-5 L): a real gap, not the file's rounding
    mech = us.load(_write(tmp_path, "spm.urdf", urdf(6, open_by=1e-4 * R)))
    with pytest.raises(AssemblyError):
        mech.assemble()


def test_cli_says_so_in_text_and_json(tmp_path, capsys):
    path = _write(tmp_path, "spm.urdf", urdf(6))
    assert main(["analyse", path, "--no-finite"]) == 0
    out, err = capsys.readouterr()
    assert "closed at the file's precision" in out
    assert "3 DOF: 0T3R" in out
    warned = [ln for ln in err.splitlines() if "the file's precision" in ln]
    assert len(warned) == 1 and warned[0].startswith("urdfscrew: warning: ")
    assert main(["analyse", path, "--no-finite", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    fp = d["configuration"]["mounting"]["precision"]
    assert set(fp) >= {"gap", "relative_gap", "size", "bound", "rank_tol", "closure_tol",
                       "worst_loop"}
    assert d["tolerance"]["rank"] == fp["rank_tol"]
    assert (d["mobility"]["platform"], d["mobility"]["type"], d["mobility"]["mechanism"]) == (
        3, "0T3R", 3)


@pytest.mark.parametrize("kind,name,writer", _loaders(), ids=["mjcf", "urdf"])
def test_a_sweep_decides_above_the_rounding_too(kind, name, writer, tmp_path, capsys):
    # Turning the three base joints moves the platform in rotations about O (the hand
    # derivation holds at every configuration of the exact mechanism): 3 DOF, 0T3R throughout.
    if kind == "mjcf":
        pytest.importorskip("mujoco")
    path = _write(tmp_path, name, writer(6))
    assert main(["sweep", path, "--from-actuators", "0", "0", "0", "--to-actuators", "0.2",
                 "0.1", "-0.1", "--steps", "4", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["complete"] and d["generic_constraint_order"] == 3
    assert d["series"]["dof"] == [3] * 5 and d["series"]["rotations"] == [3] * 5
    assert d["tolerance"]["rank"] > 1e-6 and d["events"] == []


def test_analyse_many_decides_as_analyse(tmp_path):
    mech = us.load(_write(tmp_path, "spm.urdf", urdf(6)))
    state = mech.assemble()
    b = us.analyse_many(mech, state.q[None])
    assert b.tol == mech.rank_floor
    assert (int(b.dof[0]), int(b.constraint_order[0])) == (3, 3)
