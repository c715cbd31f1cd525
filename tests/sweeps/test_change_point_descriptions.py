"""A constraint singularity at a change point is described alike everywhere (issue 24, item 4).

The parallelogram four-bar of ``tests/redundant_mechanisms.py`` (ground ``g = 0.4``, crank
``a = 0.2``, drawn with the crank at ``theta = 0.7`` rad, the coupler as platform, the crank joint
RA actuated; its value is the crank angle minus ``theta``). Derivation:

- Crank angle ``φ = 0.7 + RA``. The path ``RA = −0.5 → −0.9`` turns ``φ`` from 0.2 to −0.2 rad and
  crosses ``φ = 0`` (all links on the x axis: the change point, where the parallelogram can
  switch to the anti-parallelogram) at ``t* = (−0.7 + 0.5) / (−0.9 + 0.5) = 0.5``.
- There the joint axes (all along z) pass through ``A = (0, 0, 0)``, ``B = (0.2, 0, 0)``,
  ``C = (0.6, 0, 0)``, ``D = (0.4, 0, 0)``. Each limb (RA, RB and RC, RD) spans the z lines
  through two points of the x axis, i.e. the rotations about z lines through the x axis and
  their difference, the translation ``(0 ; (B − A) × z)`` along −y: both limbs allow the same
  2-system, so the platform has 2 DOF (1T1R) there.
- On the parallelogram mode the coupler translates (it stays parallel to the ground) with the
  velocity of B, perpendicular to AB: at ``φ = 0`` along y. The generic motion's limit is the
  translation along (0, 1, 0). What is gained is what that limit lacks: a rotation about z. The
  rotation about the z line through ``(x0, y0, 0)`` is ``(z ; (y0, −x0, 0))``; modulo the
  translation along y its class is fixed by ``y0``, and the platform's rotations here are about
  z lines through the x axis (``y0 = 0``): the reported axis passes through the x axis.
"""

from __future__ import annotations

import numpy as np

import urdfscrew as us
from redundant_mechanisms import parallelogram

GENERIC = "beyond its generic motion (translation along (0, 1, 0))"


def _mech():
    return us.Mechanism.from_urdf_string(parallelogram(), source="pgram.urdf")


def _exact(mech):
    return mech.assemble(q=[-0.7, 0.7, -0.7])  # φ = 0: RB keeps the coupler at 0, RC = −φ


def _check_gained(screws):
    (g,) = screws
    s = g.vector[:3] / np.linalg.norm(g.vector[:3])
    assert abs(abs(s[2]) - 1.0) < 1e-9  # a rotation about z
    foot = np.cross(g.vector[:3], g.vector[3:]) / (g.vector[:3] @ g.vector[:3])
    assert abs(foot[1]) < 1e-9 and abs(foot[2]) < 1e-9  # its axis through the x axis


def test_analyse_at_the_change_point_and_next_to_it_agree():
    mech = _mech()
    exact = us.analyse(mech, _exact(mech), finite=False)
    assert exact.mobility.dof == 2 and exact.mobility.motion_type == "1T1R"
    assert exact.singularity.constraint and GENERIC in exact.singularity.text
    _check_gained(exact.singularity.gained)
    # 1e-11 off along the anti-parallelogram's tangent (RA, RB, RC) ∝ (1, −2, 0): the closure
    # error is of second order there, so this is an assembled configuration next to the CS.
    d = 4.87e-12
    near = us.analyse(mech, mech.assemble(q=[-0.7 + d, 0.7 - 2 * d, -0.7]), finite=False)
    assert near.singularity.constraint
    assert near.singularity.text == exact.singularity.text
    _check_gained(near.singularity.gained)


def test_sweep_event_text_equals_analyse_at_the_exact_point():
    mech = _mech()
    res = us.sweep(mech, us.linear_path("actuators", [-0.5], [-0.9], steps=20))
    (cs,) = [e for e in res.events if e.kind == "CS"]
    assert abs(cs.t - 0.5) < 1e-9
    exact = us.analyse(mech, _exact(mech), ["RA"], finite=False)
    (sentence,) = [s for k, s in exact.singularity.findings if k == "constraint"]
    assert cs.text == sentence
    assert GENERIC in cs.text
    _check_gained(cs.motions)


def test_map_boundary_point_text_equals_analyse_at_the_exact_point():
    mech = _mech()
    res = us.workspace_map(mech, ["RA=-0.9:-0.5:9"], over="actuators")
    (cs,) = [b for b in res.boundaries if b.kind == "CS"]
    assert abs(cs.coordinates[0] + 0.7) < 1e-8
    exact = us.analyse(mech, _exact(mech), ["RA"], finite=False)
    (sentence,) = [s for k, s in exact.singularity.findings if k == "constraint"]
    assert cs.text == sentence
    _check_gained(cs.motions)
