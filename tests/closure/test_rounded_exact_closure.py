"""Rounded axes in a file whose loops close exactly (issue 25 §4, the gap left by the gap path).

Fixture (written here): the spherical 3-RRR of ``test_file_precision`` (the Agile Eye turned by
a generic rotation ``R0``, centre ``O`` off the origin, joint frames at ``O + R a``), in MJCF
with its closures as ``connect``s **anchored on bodies only** (``body1``, ``body2``,
``anchor``): MuJoCo computes the second point from the first at ``qpos0``, so the loops close
exactly whatever the digits, and no closure gap reveals the rounding. Written to 6 significant
digits, the nine axes miss ``O`` by up to about ``5e-7`` (positions ``|x| < 0.2`` rounded by
half a unit of their 6th digit, unit axes by ``5e-7`` per component): a few ``1e-6 L``
(``L = R = 0.1``).

Hand derivation (exact geometry, as in ``test_file_precision``): every limb's motion is the
rotations about lines through ``O`` (3-system), its constraint the forces through ``O``; the
platform constraint is that 3-system: 3 DOF, 0T3R, rotations about ``O``; mechanism mobility 3;
Grübler–Kutzbach ``6 (8 − 1 − 9) + 9 = −3``.

Where rounding puts singular values (the band of :mod:`urdfscrew.analysis.file_precision`).
In the frame at ``O``, the unit rows of lines through ``O + δ_i`` are ``(s_i ; δ_i × s_i / L)``;
with ``δ_i = 0`` they span 3 dimensions, and the rounding adds ``E`` with ``‖E‖ ≲ |δ| / L``.
By Weyl's bound every singular value moves by at most ``‖E‖``: the three that are 0 become
``O(ε_L)``, ``ε_L = ε max(S, L) / L`` (``ε = 5e-6`` the relative rounding of 6 digits, ``S``
the size of the coordinates), far above the default tolerance 1e-9, so at 1e-9 the platform
constraint reads order 6 (DOF 0) and the closure Jacobian 3 ranks more (mobility 0): wrong,
and silent before the digits were read.
At a configuration solved from the rounded closure near a fold, the configuration moves by
``√ε`` and the values by up to ``√ε_L``: the band ``[ε_L, √ε_L]``.

The counterpart not meant to be concurrent: limb 2 moved by ``0.05 R`` along ``n``, so that its
three axes pass through ``O' = O + 0.05 R n``. By hand: limbs 1 and 3 are constrained by the
forces through ``O``, limb 2 by those through ``O'``; the two 3-systems share one force (along
``O O'``), so their union is a 5-system and the platform has 1 DOF: the rotation about the line
``O O'``; mechanism mobility 1. Its deciding singular value (~0.05) is far above the band: a
tolerance above the rounding must not read it as concurrent.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.analysis.mechanism_analysis import analyse
from urdfscrew.cli.main import main

pytest.importorskip("mujoco")

CENTRE = np.array([0.0123, -0.0456, 0.0789])
R = 0.1


def _rotation(axis, angle) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


_R0 = _rotation((0.3, -0.5, 0.8), 0.7)
U = [_R0 @ e for e in np.eye(3)]
W = [U[2], U[0], U[1]]
V = [U[1], U[2], U[0]]
SHIFT = np.cross(U[1], W[1]) * 0.05 * R  # limb 2's move in the counterpart (|n| = 1)
INERTIAL = '<inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>'


def _f(v, digits: int) -> str:
    return " ".join(f"{float(x):.{digits}g}" for x in v)


def mjcf(digits: int = 6, shifted: bool = False) -> str:
    """The MJCF: body frames parallel to the world at qpos0 = 0, connects on bodies only."""
    bodies = []
    for i in range(3):
        base = CENTRE + R * U[i] + (SHIFT if shifted and i == 1 else 0.0)
        inner = (f'<body name="platform" pos="{_f(R * (V[0] - W[0]), digits)}">'
                 f'<joint name="top1" type="hinge" axis="{_f(V[0], digits)}"/>{INERTIAL}</body>'
                 if i == 0 else "")
        bodies.append(
            f'<body name="prox{i + 1}" pos="{_f(base, digits)}">'
            f'<joint name="mot{i + 1}" type="hinge" axis="{_f(U[i], digits)}"/>{INERTIAL}'
            f'<body name="dist{i + 1}" pos="{_f(R * (W[i] - U[i]), digits)}">'
            f'<joint name="mid{i + 1}" type="hinge" axis="{_f(W[i], digits)}"/>{INERTIAL}'
            f"{inner}</body></body>")
    # two anchors on limb i's last axis (through dist_i's frame origin O + R w_i: O + k R v_i)
    connects = "".join(
        f'<connect name="top{i + 1}_{k}" body1="dist{i + 1}" body2="platform"'
        f' anchor="{_f(k * R * V[i] - R * W[i], digits)}"/>' for i in (1, 2) for k in (1, 2))
    motors = "".join(f'<motor joint="mot{i}"/>' for i in (1, 2, 3))
    return ('<mujoco model="spm_on_bodies"><compiler angle="radian"/><worldbody>'
            + "".join(bodies) + f"</worldbody><equality>{connects}</equality>"
            f"<actuator>{motors}</actuator></mujoco>")


def _load(tmp_path, text: str):
    path = tmp_path / "spm.xml"
    path.write_text(text)
    return us.load(str(path)), str(path)


def _rotations_about(a, point) -> bool:
    """Every platform twist a rotation about a line through ``point`` (its velocity 0)."""
    return all(np.linalg.norm(np.asarray(tw[3:]) + np.cross(tw[:3], point))
               <= 1e-4 * R * np.linalg.norm(tw[:3]) for tw in a.mobility.platform_motion.basis)


def _hand_answer(a) -> None:
    r = a.mobility
    assert (r.dof, r.motion_type, r.mechanism, r.grubler_kutzbach) == (3, "0T3R", 3, -3)
    assert _rotations_about(a, CENTRE)


def test_rounded_axes_closed_exactly_are_reported(tmp_path):
    mech, _ = _load(tmp_path, mjcf(6))
    state = mech.assemble()
    assert state.residual < 1e-14  # the loops close exactly: no gap to see
    assert mech.mounting is None or mech.mounting.precision is None
    # L is the mechanism's size, not the 1e-6 spread of its rounded axes
    assert mech.length == pytest.approx(R, rel=1e-4)
    a = analyse(mech, state, finite=False)
    fp = a.file_precision
    assert fp is not None and fp.digits == 6 and fp.relative == pytest.approx(5e-6)
    lo, hi = fp.band
    assert hi == pytest.approx(math.sqrt(lo)) and 5e-6 <= lo <= 5e-6 * 0.3 / R
    # at 1e-9 the rounding's singular values are kept: the platform constraint and the
    # closure Jacobian decisions lie in the band, and say so
    keys = {d.key for d in fp.decisions}
    assert {"platform", "mobility"} <= keys
    assert all(d.kept and 1e-9 <= d.value < hi for d in fp.decisions)
    warned = [w for w in a.warnings if "within the file's precision" in w]
    assert len(warned) == 1 and "\n" not in warned[0]
    assert "platform constraint" in warned[0] and "--tol" in warned[0]
    assert "digits beyond the file's precision" in warned[0]


def test_above_the_rounding_the_hand_answer_and_no_warning(tmp_path):
    mech, _ = _load(tmp_path, mjcf(6))
    a = analyse(mech, finite=False)
    a = analyse(mech, a.configuration, tol=a.file_precision.remedy_tol, finite=False)
    _hand_answer(a)
    assert a.file_precision.decisions == ()
    assert not any("within the file's precision" in w for w in a.warnings)


def test_a_finite_motion_count_the_rounding_decides_is_reported(tmp_path):
    # By hand the exact mechanism's 3 freedoms are finite (rotations about O); the rounded one
    # is rigid at second order (its axes miss O), so a re-assembly after a step closes only to
    # the rounding: a count below 3 must come with the flag, never silently.
    mech, _ = _load(tmp_path, mjcf(6))
    a = analyse(mech, finite=False)
    a = analyse(mech, a.configuration, tol=a.file_precision.remedy_tol, finite=True)
    fm = a.mobility.finite
    assert fm.first_order == 3
    if fm.finite < 3:
        assert "finite" in {d.key for d in a.file_precision.decisions}
        d = a.to_dict()
        assert d["finite_motion"]["within_file_precision"] is True
        assert d["file_precision"]["digits"] == 6


def test_the_exact_file_is_unchanged(tmp_path):
    mech, _ = _load(tmp_path, mjcf(17))
    assert mech.written is None and mech.round_off == us.load(  # defaults: nothing changed
        "3rps").round_off
    a = analyse(mech, finite=False)
    _hand_answer(a)
    assert a.file_precision is None and a.mobility.tol == us.DEFAULT_TOL
    assert not any("precision" in w for w in a.warnings)


def test_not_meant_concurrent_is_not_read_concurrent(tmp_path):
    # Its L is the spread of its axes (~0.002: the rule for nearly concurrent axes), so its
    # rounding (5e-7) is up to ~2.5e-4 L, and at 1e-9 the rounding's values are kept (DOF 0):
    # reported, and the tolerance the warning suggests keeps the shift's values.
    mech, _ = _load(tmp_path, mjcf(6, shifted=True))
    a = analyse(mech, finite=False)
    assert a.mobility.dof == 0 and a.file_precision.decisions
    a = analyse(mech, a.configuration, tol=a.file_precision.remedy_tol, finite=False)
    r = a.mobility
    assert (r.dof, r.motion_type, r.mechanism) == (1, "0T1R", 1)
    assert r.platform_constraint.order == 5
    # the rotation about the line O O': zero velocity at O and at O'
    assert _rotations_about(a, CENTRE) and _rotations_about(a, CENTRE + SHIFT)
    # the shift's own closure-Jacobian value (~3e-4 of the largest, L being small) is still in
    # the band: reported, and no larger tolerance is suggested (it would drop it)
    assert {d.key for d in a.file_precision.decisions} <= {"mobility"}
    assert a.file_precision.remedy_tol is None
    assert all("more digits" in w for w in a.warnings if "file's precision" in w)


def test_cli_text_and_json(tmp_path, capsys):
    _, path = _load(tmp_path, mjcf(6))
    assert main(["analyse", path, "--no-finite"]) == 0
    out, err = capsys.readouterr()
    assert "warning: rank decisions within the file's precision" in out
    warned = [ln for ln in err.splitlines() if "within the file's precision" in ln]
    assert len(warned) == 1 and warned[0].startswith("urdfscrew: warning: ")
    assert main(["analyse", path, "--no-finite", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert any("within the file's precision" in w for w in d["warnings"])
    assert d["platform"]["within_file_precision"] is True
    assert d["mobility"]["within_file_precision"] is True
    assert d["file_precision"]["digits"] == 6
    kept = [x["singular_value"] for x in d["file_precision"]["decisions"] if x["kept"]]
    tol = f"{10.0 ** math.ceil(math.log10(2 * max(kept))):.0e}"
    assert f"--tol {tol}" in warned[0]
    assert main(["analyse", path, "--no-finite", "--json", "--tol", tol]) == 0
    d = json.loads(capsys.readouterr().out)
    assert (d["mobility"]["platform"], d["mobility"]["type"], d["mobility"]["mechanism"]) == (
        3, "0T3R", 3)
    assert "within_file_precision" not in d["platform"] and "file_precision" not in d


def test_the_suggested_tolerance_only_for_rounding_sized_values():
    from urdfscrew.analysis.file_precision import PrecisionDecision, PrecisionReport

    def report(*values, tol=1e-9):
        ds = tuple(PrecisionDecision("s", "platform", 6, v, True) for v in values)
        return PrecisionReport(5e-6, 6, (1e-5, math.sqrt(1e-5)), tol, ds)

    # kept values of rounding size (<= eps_L = 1e-5): the power of ten at or above twice 3e-6
    assert report(3e-6, 1e-7).remedy_tol == pytest.approx(1e-5)
    # a value between eps_L and sqrt(eps_L) may be the geometry's: no tolerance suggested
    assert report(3e-6, 7e-4).remedy_tol is None
    assert "more digits" in report(7e-4).warning() and "--tol" not in report(7e-4).warning()
    # a tolerance already near the rounding's bound: none either
    assert report(3e-6, tol=5e-6).remedy_tol is None
    assert report().warning() is None
