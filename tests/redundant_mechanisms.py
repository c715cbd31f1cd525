"""Small mechanisms with redundancy, idle freedoms and change points, as inline URDF text.

Built with :mod:`tests.urdf_builders` (no urdfscrew involved). Each builder documents the
geometry the tests derive their expected values from.

- :func:`srs7`: a 7R arm in the S-R-S layout (shoulder J1 z, J2 y, J3 z at the origin; elbow J4
  y at height ``upper``; wrist J5 z, J6 y, J7 z at height ``upper + fore``). Every link frame is
  parallel to the world frame at q = 0, where the arm stands straight up the z axis.
- :func:`planar_rrr`: a planar n-RRR parallel manipulator (all axes along z): base pivots
  ``A_i = rb u_i``, platform pivots ``C_i = rp u_i`` (``u_i`` at azimuths ``2π i / n`` plus
  ``offset``), passive elbows ``B_i = (rb + rp)/2 u_i + h_i t_i`` (``t_i = z × u_i``), drawn closed
  at q = 0 with the platform centred at the origin, unrotated; the platform's link frame sits at
  ``C_1`` (at pose ``(rp cos φ, rp sin φ, 0, 0, 0, φ)`` when turned by φ about the origin). Limb 1
  carries the platform in the tree;
  the other limbs close on it with revolute loop joints. The base revolutes ``RA_i`` are the
  actuators. Both links of limb i have the length ``l_i = √(((rb − rp)/2)² + h_i²)``.
- :func:`parallelogram`: the planar parallelogram four-bar with its coupler as the platform:
  ``A = (0, 0)``, ``D = (g, 0)``, crank ``A → B`` of length ``a`` at angle ``theta`` when drawn,
  coupler ``B → C = B + (g, 0)``, rocker ``C → D``; the crank joint RA is actuated (its value is
  the crank angle minus ``theta``).
- :func:`rssr`: a spatial RSSR four-bar whose output rocker is the platform; the first S is
  written as three concurrent revolutes (x, y, z) whose links carry their (small) mass at the S
  centre, the second as a spherical loop joint.
- :func:`scara`: a SCARA arm drawn straight (full reach).
"""

from __future__ import annotations

import numpy as np

from urdf_builders import joint, link, loop_joint, robot, rot_z


def _v(x) -> str:
    return " ".join(f"{float(c):.17g}" for c in x)


def srs7(upper: float = 0.4, fore: float = 0.4, actuators: str = "") -> str:
    """The S-R-S 7R arm (module docstring); ``actuators``: comma-separated joints."""
    axes = ["0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1", "0 1 0", "0 0 1"]
    offsets = ["0 0 0", "0 0 0", "0 0 0", f"0 0 {upper}", f"0 0 {fore}", "0 0 0", "0 0 0"]
    parts = [link("base")] + [link(f"l{i}") for i in range(1, 8)]
    parent = "base"
    for i in range(7):
        parts.append(joint(f"J{i + 1}", "revolute", parent, f"l{i + 1}", xyz=offsets[i],
                           axis=axes[i]))
        parent = f"l{i + 1}"
    parts.append('<mechanism base="base" platform="l7"/>')
    parts += [f'<actuator joint="{a}"/>' for a in actuators.split(",") if a]
    return robot(*parts, name="srs7")


def planar_rrr(n: int = 4, rb: float = 1.0, rp: float = 0.3, h: float | list[float] = 0.4,
               offset: float = 0.0) -> str:
    """The planar n-RRR (module docstring); ``h`` per limb when a list."""
    z = np.array([0.0, 0.0, 1.0])
    hs = list(h) if isinstance(h, (list, tuple)) else [h] * n
    parts = [link("base"), link("platform")]
    c1 = None
    for i in range(n):
        th = offset + 2.0 * np.pi * i / n
        u = np.array([np.cos(th), np.sin(th), 0.0])
        t = np.cross(z, u)
        a, c = rb * u, rp * u
        b = 0.5 * (rb + rp) * u + hs[i] * t
        parts += [link(f"prox{i + 1}"), link(f"dist{i + 1}")]
        parts.append(joint(f"RA{i + 1}", "revolute", "base", f"prox{i + 1}", xyz=_v(a),
                           axis="0 0 1"))
        parts.append(joint(f"RB{i + 1}", "revolute", f"prox{i + 1}", f"dist{i + 1}",
                           xyz=_v(b - a), axis="0 0 1"))
        if i == 0:
            c1 = c
            parts.append(joint("RC1", "revolute", "dist1", "platform", xyz=_v(c - b),
                               axis="0 0 1"))
        else:
            parts.append(loop_joint(f"RC{i + 1}", "revolute", f"dist{i + 1}", "platform",
                                    xyz1=_v(c - b), xyz2=_v(c - c1), axis="0 0 1"))
        parts.append(f'<actuator joint="RA{i + 1}"/>')
    parts.append('<mechanism base="base" platform="platform"/>')
    return robot(*parts, name=f"planar{n}rrr")


def parallelogram(ground: float = 0.4, crank: float = 0.2, theta: float = 0.7) -> str:
    """The parallelogram four-bar with its coupler as the platform (module docstring)."""
    b = crank * np.array([np.cos(theta), np.sin(theta), 0.0])
    parts = [link("ground"), link("crank"), link("coupler"), link("rocker"),
             joint("RA", "revolute", "ground", "crank", axis="0 0 1"),
             joint("RB", "revolute", "crank", "coupler", xyz=_v(b), axis="0 0 1"),
             joint("RC", "revolute", "coupler", "rocker", xyz=f"{ground} 0 0", axis="0 0 1"),
             loop_joint("RD", "revolute", "rocker", "ground", xyz1=_v(-b),
                        xyz2=f"{ground} 0 0", axis="0 0 1"),
             '<mechanism base="ground" platform="coupler"/>', '<actuator joint="RA"/>']
    return robot(*parts, name="pgram")


def rssr() -> str:
    """An RSSR four-bar (input crank R1 about x at the origin, output rocker R2 about y at
    (0.5, 0, 0); S1 at (0, 0.2, 0) on the crank, S2 at (0.5, 0, 0.3) on the rocker; the coupler
    S1-S2 and the rocker as platform). Each S is three revolutes x, y, z at its centre; the
    second S closes as a spherical loop joint."""
    s1, s2 = np.array([0.0, 0.2, 0.0]), np.array([0.5, 0.0, 0.3])
    parts = [link("base"), link("crank"), link("s1a"), link("s1b"), link("coupler"),
             link("rocker"),
             joint("R1", "revolute", "base", "crank", axis="1 0 0"),
             joint("S1x", "revolute", "crank", "s1a", xyz=_v(s1), axis="1 0 0"),
             joint("S1y", "revolute", "s1a", "s1b", axis="0 1 0"),
             joint("S1z", "revolute", "s1b", "coupler", axis="0 0 1"),
             joint("R2", "revolute", "base", "rocker", xyz="0.5 0 0", axis="0 1 0"),
             loop_joint("S2", "spherical", "coupler", "rocker", xyz1=_v(s2 - s1),
                        xyz2=_v(s2 - np.array([0.5, 0.0, 0.0]))),
             '<mechanism base="base" platform="rocker"/>', '<actuator joint="R1"/>']
    return robot(*parts, name="rssr")


def scara(l1: float = 0.4, l2: float = 0.3) -> str:
    """A SCARA arm drawn straight along x: R1 (z) at the origin, R2 (z) at ``(l1, 0, 0)``, P3
    along −z at ``(l1 + l2, 0, 0)``, R4 (z) at the end of P3; the tool (R4's link) as platform.
    Straight (R2 = 0) the arm is at full reach, ``x = l1 + l2``: an inverse singularity."""
    parts = [link("base"), link("upper"), link("fore"), link("quill"), link("tool"),
             joint("R1", "revolute", "base", "upper", axis="0 0 1"),
             joint("R2", "revolute", "upper", "fore", xyz=f"{l1} 0 0", axis="0 0 1"),
             joint("P3", "prismatic", "fore", "quill", xyz=f"{l2} 0 0", axis="0 0 -1"),
             joint("R4", "revolute", "quill", "tool", axis="0 0 1"),
             '<mechanism base="base" platform="tool"/>']
    return robot(*parts, name="scara")


def planar_rrr_geometry(n, hs, x=0.0, y=0.0, phi=0.0, rb=1.0, rp=0.3):
    """Per limb of :func:`planar_rrr` with the platform centre at (x, y) turned by φ: (A, B, C,
    drawn B) as 3-vectors; the elbow B is the intersection of the circles of radius ``l_i``
    about A and C nearer the drawn elbow (the drawn assembly mode)."""
    z = np.array([0.0, 0.0, 1.0])
    out = []
    for i in range(n):
        th = 2.0 * np.pi * i / n
        u = np.array([np.cos(th), np.sin(th), 0.0])
        t = np.cross(z, u)
        a = rb * u
        b0 = 0.5 * (rb + rp) * u + hs[i] * t
        ell = np.hypot(0.5 * (rb - rp), hs[i])
        c = np.array([x, y, 0.0]) + rp * (rot_z(phi) @ u)
        mid, half = 0.5 * (a + c), 0.5 * np.linalg.norm(c - a)
        nrm = np.cross(z, (c - a) / np.linalg.norm(c - a))
        off = np.sqrt(ell**2 - half**2)
        b = min((mid + off * nrm, mid - off * nrm), key=lambda p: np.linalg.norm(p - b0))
        out.append((a, b, c, b0))
    return out
