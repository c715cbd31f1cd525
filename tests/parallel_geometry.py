"""Hand-derived geometry of the bundled parallel models, shared by the actuation, singularity,
sweep and CLI-sweep tests.

Nothing here calls urdfscrew's analysis: positions come from the model READMEs (models/*/README.md)
and the poses of the seed's singular configurations (Zhao et al., Robotica 27 (2009), Examples
6-10) are derived in the comments. Screws are in ray coordinates: a line is ``(s ; r × s)``, a
couple ``(0 ; s)``, a twist ``(ω ; v_O)``, a wrench ``(f ; m_O)``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

Z = np.array([0.0, 0.0, 1.0])
TH = tuple(2.0 * np.pi * i / 3.0 for i in range(3))  # limb azimuths th_i = 2 pi (i - 1) / 3


def radial(th: float) -> np.ndarray:
    """u = (cos th, sin th, 0)."""
    return np.array([np.cos(th), np.sin(th), 0.0])


def tangent(th: float) -> np.ndarray:
    """t = z × u = (-sin th, cos th, 0)."""
    return np.array([-np.sin(th), np.cos(th), 0.0])


def rotation(axis, angle: float) -> np.ndarray:
    """Rotation matrix about ``axis`` (any length) by ``angle``."""
    a = np.asarray(axis, dtype=float)
    return pin.exp3(a / np.linalg.norm(a) * angle)


# --------------------------------------------------------------------------------------------
# Screw helpers (ray coordinates)
# --------------------------------------------------------------------------------------------
def line(direction, point) -> np.ndarray:
    """The zero-pitch line (s ; r × s)."""
    s = np.asarray(direction, dtype=float)
    return np.concatenate([s, np.cross(np.asarray(point, dtype=float), s)])


def couple(direction) -> np.ndarray:
    """The couple / translation (0 ; s)."""
    return np.concatenate([np.zeros(3), np.asarray(direction, dtype=float)])


def reciprocal(a, b) -> float:
    """a ∘ b = a_s · b_0 + b_s · a_0."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(a[:3] @ b[3:] + b[:3] @ a[3:])


def same_screw(a, b, tol: float = 1e-7) -> bool:
    """True if the 6-vectors are parallel (equal up to a non-zero factor, either sign)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    return min(np.linalg.norm(a - b), np.linalg.norm(a + b)) < tol


def is_line_through(v, point, direction=None, length: float = 1.0, tol: float = 1e-7) -> bool:
    """True if ``v`` is a zero-pitch line through ``point`` (and along ``direction`` if given).

    A line (s ; s0) passes through r iff s0 = r × s; it then also has zero pitch (s · s0 = 0).
    Moments are compared relative to ``|s| × length``.
    """
    v = np.asarray(v, dtype=float)
    s, s0 = v[:3], v[3:]
    ns = float(np.linalg.norm(s))
    if ns < 1e-12:
        return False
    if np.linalg.norm(s0 - np.cross(np.asarray(point, dtype=float), s)) > tol * ns * length:
        return False
    if direction is not None:
        d = np.asarray(direction, dtype=float)
        if np.linalg.norm(np.cross(s / ns, d / np.linalg.norm(d))) > tol:
            return False
    return True


def in_span(v, rows, tol: float = 1e-7) -> bool:
    """True if ``v`` lies in the row span of ``rows`` (relative least-squares residual)."""
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    v = np.asarray(v, dtype=float)
    coef, *_ = np.linalg.lstsq(rows.T, v, rcond=None)
    return float(np.linalg.norm(rows.T @ coef - v)) <= tol * float(np.linalg.norm(v))


# --------------------------------------------------------------------------------------------
# Platform motion from placements
# --------------------------------------------------------------------------------------------
def platform_placement(mech, q) -> pin.SE3:
    """World placement of the platform link frame at ``q``."""
    mech.update(np.asarray(q, dtype=float))
    return mech.data.oMf[mech.model.getBodyId(mech.platform)].copy()


def world_twist(m_plus: pin.SE3, m_minus: pin.SE3, m0: pin.SE3, dt: float) -> np.ndarray:
    """Central-difference platform twist (ω ; v_O) in ray coordinates.

    ω from the relative rotation R+ R-ᵀ ≈ exp([ω] dt); the platform origin p moves with
    ṗ = v_O + ω × p, so the velocity of the body point at the world origin is v_O = ṗ − ω × p.
    """
    w = pin.log3(m_plus.rotation @ m_minus.rotation.T) / dt
    pdot = (m_plus.translation - m_minus.translation) / dt
    return np.concatenate([w, pdot - np.cross(w, m0.translation)])


# --------------------------------------------------------------------------------------------
# 3-RPS (models/3rps/README.md): B_i = rb u_i (R axis t_i), leg B_i -> A_i in the plane of u_i
# and z, S centre A_i = c + rp R u_i for a platform pose (R, c). Defaults rb 0.3, rp 0.15,
# h 0.35.
# --------------------------------------------------------------------------------------------
RPS = {"rb": 0.3, "rp": 0.15, "h": 0.35}


def rps_vertices(R: np.ndarray, c: np.ndarray, rp: float = RPS["rp"]) -> list[np.ndarray]:
    """The S centres A_i = c + rp R u_i."""
    return [np.asarray(c, dtype=float) + rp * R @ radial(th) for th in TH]


def rps_q(mech, R: np.ndarray, c: np.ndarray, rb: float = RPS["rb"], rp: float = RPS["rp"],
          h: float = RPS["h"]) -> np.ndarray:
    """Analytic inverse kinematics of the 3-RPS model: the Pinocchio q of platform pose (R, c).

    From the xacro: joint R_i sits at B_i with rpy (0, tilt0, th_i), tilt0 = atan2(rp − rb, h),
    and turns about its local y (= t_i); so the leg (local z) has direction
    Rz(th_i) Ry(β_i) e_z = sin β_i u_i + cos β_i z with β_i = tilt0 + R_i. P_i slides along it
    from B_i and the S centre is leg0 = |(rb − rp, h)| further: |A_i − B_i| = leg0 + P_i.
    Limb 1: the tip frame is Ry(β_1) Rx(a) Ry(b) Rz(c) (S1_x, S1_y, S1_z) and platform_mount
    turns it by Ry(−tilt0), so Rx(a) Ry(b) Rz(c) = Ry(−β_1) R Ry(tilt0) =: M, whence
    b = asin M02, a = atan2(−M12, M22), c = atan2(−M01, M00).
    """
    tilt0 = np.arctan2(rp - rb, h)
    leg0 = np.hypot(rb - rp, h)
    q = np.zeros(mech.model.nq)
    betas = []
    for i, (th, a_i) in enumerate(zip(TH, rps_vertices(R, c, rp), strict=True), start=1):
        d = a_i - rb * radial(th)
        assert abs(d @ tangent(th)) < 1e-12 * np.linalg.norm(d), "A_i off the limb plane"
        beta = np.arctan2(d @ radial(th), d @ Z)
        betas.append(beta)
        mech.set_joint_value(q, f"R{i}", beta - tilt0)
        mech.set_joint_value(q, f"P{i}", np.linalg.norm(d) - leg0)
    m = rotation([0, 1, 0], -betas[0]) @ R @ rotation([0, 1, 0], tilt0)
    b = np.arcsin(np.clip(m[0, 2], -1.0, 1.0))
    mech.set_joint_value(q, "S1_x", np.arctan2(-m[1, 2], m[2, 2]))
    mech.set_joint_value(q, "S1_y", b)
    mech.set_joint_value(q, "S1_z", np.arctan2(-m[0, 1], m[0, 0]))
    return q


def rps_followed(z: float, roll: float, pitch: float, rp: float = RPS["rp"]) -> np.ndarray:
    """The 3-RPS's x, y, yaw at z, roll, pitch (the coordinates that follow its motion).

    Each S centre A_i = p + R rp u_i stays in the plane through the base centre spanned by u_i
    and z (the R axis t_i is normal to it), so t_i · A_i = 0: three equations in x, y, yaw,
    solved by Newton with a central-difference Jacobian; R = Rz(yaw) Ry(pitch) Rx(roll).
    """
    def g(v):
        p = np.array([v[0], v[1], z])
        r = (rotation(Z, v[2]) @ rotation([0, 1, 0], pitch) @ rotation([1, 0, 0], roll))
        return np.array([tangent(th) @ (p + rp * r @ radial(th)) for th in TH])

    v = np.zeros(3)
    for _ in range(30):
        jac = np.array([(g(v + 1e-7 * e) - g(v - 1e-7 * e)) / 2e-7 for e in np.eye(3)]).T
        v = v - np.linalg.solve(jac, g(v))
    assert np.abs(g(v)).max() < 1e-14
    return v


def rps_symmetric_pose(gamma: float, height: float, rp: float = RPS["rp"]):
    """A pose symmetric about the vertical plane of limb 2, (R, c).

    The reflection in the plane span(u_2, z) swaps limbs 1 and 3 (azimuths 0 and 240° are
    symmetric about 120°). Take R = rotation by γ about t_2 (the plane's normal) and the centre
    c = a u_2 + height z in the plane. With t_2 × z = u_2 and t_2 × u_2 = −z:
    R u_2 = cos γ u_2 − sin γ z, R z = cos γ z + sin γ u_2 (the platform normal n).
    Limb 1 needs A_1 · t_1 = 0 (t_1 = e_y); with u_1 = −½ u_2 − (√3/2) t_2,
    A_1 = (a − (rp/2) cos γ) u_2 + (height + (rp/2) sin γ) z − (√3/2) rp t_2, and
    u_2 · e_y = √3/2, t_2 · e_y = −½ give (√3/2)(a − (rp/2) cos γ + rp/2) = 0:
    a = (rp/2)(cos γ − 1). Limb 3 follows by symmetry and A_2 is in its plane by construction.
    """
    u2 = radial(TH[1])
    a = 0.5 * rp * (np.cos(gamma) - 1.0)
    return rotation(tangent(TH[1]), gamma), a * u2 + height * Z


def rps_leg2_parts(gamma: float, rb: float = RPS["rb"], rp: float = RPS["rp"]):
    """In the symmetric family, A_2 − B_2 = e u_2 + (height − rp sin γ) z with
    e = a + rp cos γ − rb = 1.5 rp cos γ − rp/2 − rb."""
    return 1.5 * rp * np.cos(gamma) - 0.5 * rp - rb


def rps_example9_r_pose(gamma: float = -0.4):
    """Example 9, R actuated: plane ABC ⊥ limb 2, i.e. A_2 − B_2 ∥ n = sin γ u_2 + cos γ z.

    e cos γ − (height − rp sin γ) sin γ = 0 ⇒ height = rp sin γ + e cos γ / sin γ
    (γ = −0.4 gives height ≈ 0.338, close to the drawn 0.35).
    """
    e = rps_leg2_parts(gamma)
    rp = RPS["rp"]
    return rps_symmetric_pose(gamma, rp * np.sin(gamma) + e * np.cos(gamma) / np.sin(gamma))


def rps_example9_p_pose(gamma: float = 0.6):
    """Example 9, P actuated: limb 2 in the platform plane, i.e. (A_2 − B_2) · n = 0.

    e sin γ + (height − rp sin γ) cos γ = 0 ⇒ height = rp sin γ − e tan γ
    (γ = 0.6 gives height ≈ 0.214). Here AC ∥ t_2 (by the symmetry), so plane ABC contains
    the leg and the R_2 axis direction: it is the plane of limb 2's locked-P pencil.
    """
    e = rps_leg2_parts(gamma)
    rp = RPS["rp"]
    return rps_symmetric_pose(gamma, rp * np.sin(gamma) - e * np.tan(gamma))


def rps_example10_pose(phi: float = 0.3, rp: float = RPS["rp"], h: float = RPS["h"]):
    """Example 10: the upside-down constraint singularity.

    Limb i's constraint force is the line through A_i along t_i (the R axis direction), and A_i
    lies in the plane of u_i: A_i = ρ_i u_i + h z. All three lines lie in the plane z = h; they
    pass through one point P0 = (p, h) iff (P0 − A_i) · u_i = 0, i.e. ρ_i = p · u_i. With
    p = 2 rp (cos φ, sin φ): ρ_i = 2 rp cos(th_i − φ). These feet of perpendiculars lie on the
    circle with diameter O P0 (centre c = rp (cos φ, sin φ), radius rp):
    A_i − c = rp (cos(2 th_i − φ), sin(2 th_i − φ)), angles −φ, 240° − φ, 120° − φ — an
    equilateral triangle of circumradius rp with the vertex order reversed. The platform maps its
    local vertex angle th → −th − φ, a reflection of the plane, realised by the half turn about
    the horizontal axis at angle −φ/2 (it maps angle θ to 2α − θ and z to −z): upside down.

    Returns:
        (R, c, P0).
    """
    c = rp * radial(phi) + h * Z
    R = rotation([np.cos(phi / 2.0), -np.sin(phi / 2.0), 0.0], np.pi)
    p0 = 2.0 * rp * radial(phi) + h * Z
    return R, c, p0


def assemble_rps(mech, R, c, **kw):
    """Assemble the 3-RPS at pose (R, c) from its analytic q; returns (Configuration, q_ik)."""
    q = rps_q(mech, R, c, **kw)
    return mech.assemble(q=q), q


# --------------------------------------------------------------------------------------------
# Planar 3-RPR / 3-RRR (models/3rpr/README.md, models/3rrr/README.md)
# --------------------------------------------------------------------------------------------
RPR = {"rb": 0.4, "rp": 0.15, "x": 0.02, "y": 0.01, "phi": 0.3}
RRR = {"rb": 0.4, "rp": 0.12, "l1": 0.25, "l2": 0.25, "x": 0.02, "y": 0.01, "phi": 0.2}


def planar_base(rb: float) -> list[np.ndarray]:
    """B_i = rb (cos th_i, sin th_i, 0)."""
    return [rb * radial(th) for th in TH]


def planar_platform(x: float, y: float, phi: float, rp: float) -> list[np.ndarray]:
    """A_i = (x, y, 0) + rp (cos(th_i + φ), sin(th_i + φ), 0)."""
    return [np.array([x, y, 0.0]) + rp * radial(th + phi) for th in TH]


def rpr_concurrent_phi(rb: float = RPR["rb"], rp: float = RPR["rp"]) -> float:
    """Example 8: at x = y = 0, A_i · (A_i − B_i) = rp² − rp rb cos φ = 0 iff cos φ = rp / rb.

    Then the vector A_i (from the centre) is perpendicular to leg i, so the line through A_i
    perpendicular to the leg is the line O A_i: the three lines meet at the centre O.
    """
    return float(np.arccos(rp / rb))


# --------------------------------------------------------------------------------------------
# Rigid motion of a whole mechanism
# --------------------------------------------------------------------------------------------
def wrap_in_world(urdf: str, xyz, rpy) -> str:
    """The URDF with a new root link "world" and a fixed joint world -> base at (xyz, rpy);
    the <mechanism> base becomes "world" (the base link is rigidly fixed to it)."""
    root = ET.fromstring(urdf)
    mech = root.find("mechanism")
    base = mech.get("base")
    mech.set("base", "world")
    root.insert(0, ET.Element("link", name="world"))
    j = ET.SubElement(root, "joint", name="world_to_base", type="fixed")
    ET.SubElement(j, "parent", link="world")
    ET.SubElement(j, "child", link=base)
    ET.SubElement(j, "origin", xyz=" ".join(repr(float(v)) for v in xyz),
                  rpy=" ".join(repr(float(v)) for v in rpy))
    return ET.tostring(root, encoding="unicode")


def rigid_transform(xyz, rpy) -> pin.SE3:
    """The placement of the fixed joint written by :func:`wrap_in_world` (URDF rpy)."""
    return pin.SE3(pin.rpy.rpyToMatrix(*[float(v) for v in rpy]),
                   np.asarray(xyz, dtype=float))


def transform_twist(T: pin.SE3, tw) -> np.ndarray:
    """A twist (ω ; v_O) moved by T: ω' = R ω, v'_O = R v_O + p × R ω."""
    tw = np.asarray(tw, dtype=float)
    w = T.rotation @ tw[:3]
    return np.concatenate([w, T.rotation @ tw[3:] + np.cross(T.translation, w)])


#: The 3-UPU wrist of the CS/DKS tests (test_singularities): base radius, centre height,
#: platform radius, height of the platform U joints.
WRIST = {"rb": 0.3, "h0": 0.3, "rp": 0.15, "hA": 0.35}


def wrist_urdf() -> str:
    """The 3-UPU wrist of tests/analysis/test_singularities.py as URDF text (WRIST sizes)."""
    from urdf_builders import joint, link, loop_joint, robot

    def v(x):
        return " ".join(repr(float(c)) for c in x)

    def unit(x):
        return np.asarray(x, dtype=float) / np.linalg.norm(x)

    rb, h0, rp, ha = WRIST["rb"], WRIST["h0"], WRIST["rp"], WRIST["hA"]
    o = h0 * Z
    parts = [link("base"), link("platform"), '<mechanism base="base" platform="platform"/>']
    for i, th in enumerate(TH, start=1):
        u = np.array([np.cos(th), np.sin(th), 0.0])
        t = np.cross(Z, u)
        b, a = rb * u, rp * u + ha * Z
        parts += [link(f"l{i}a"), link(f"l{i}lo"), link(f"l{i}up"),
                  joint(f"Ub{i}_1", "revolute", "base", f"l{i}a", xyz=v(b), axis=v(unit(o - b))),
                  joint(f"Ub{i}_2", "revolute", f"l{i}a", f"l{i}lo", axis=v(t)),
                  joint(f"P{i}", "prismatic", f"l{i}lo", f"l{i}up", axis=v(unit(a - b))),
                  f'<actuator joint="P{i}"/>']
        if i == 1:  # limb 1 carries the platform (frame at O, world-aligned)
            parts += [link("l1b"), link("l1tip"),
                      joint("Up1_1", "revolute", "l1up", "l1b", xyz=v(a - b), axis=v(t)),
                      joint("Up1_2", "revolute", "l1b", "l1tip", axis=v(unit(o - a))),
                      joint("mount", "fixed", "l1tip", "platform", xyz=v(o - a))]
        else:
            parts.append(loop_joint(f"Up{i}", "universal", f"l{i}up", "platform",
                                    xyz1=v(a - b), xyz2=v(a - o), axis=v(t),
                                    axis2=v(unit(o - a))))
    return robot(*parts, name="upu_wrist")
