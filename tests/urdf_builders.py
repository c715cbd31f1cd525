"""Small builders of inline URDF text for the mechanism-layer tests (no urdfscrew involved).

Also independent rotation helpers, so that expected values never go through the code under
test: ``rot_x``, ``rot_y``, ``rot_z``, ``rpy_matrix`` (URDF: R = Rz(yaw) Ry(pitch) Rx(roll)) and
``rot_axis`` (Rodrigues).
"""

from __future__ import annotations

import numpy as np

LIMIT = '<limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>'


def link(name: str) -> str:
    """A link with a small inertia at its origin."""
    return (f'<link name="{name}"><inertial><mass value="0.001"/>'
            '<inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/>'
            "</inertial></link>")


def joint(name: str, jtype: str, parent: str, child: str, xyz: str = "0 0 0",
          rpy: str = "0 0 0", axis: str | None = "1 0 0", extra: str = "") -> str:
    """A tree joint; ``axis=None`` omits the <axis> element."""
    ax = "" if axis is None or jtype == "fixed" else f'<axis xyz="{axis}"/>'
    lim = LIMIT if jtype in ("revolute", "prismatic") else ""
    return (f'<joint name="{name}" type="{jtype}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/>{ax}{lim}{extra}</joint>')


def loop_joint(name: str, jtype: str, link1: str, link2: str, xyz1: str = "0 0 0",
               rpy1: str = "0 0 0", xyz2: str = "0 0 0", rpy2: str = "0 0 0",
               axis: str | None = None, axis2: str | None = None) -> str:
    """A <loop_joint> element."""
    ax = "" if axis is None else f'<axis xyz="{axis}"/>'
    ax2 = "" if axis2 is None else f'<axis2 xyz="{axis2}"/>'
    return (f'<loop_joint name="{name}" type="{jtype}">'
            f'<link1 link="{link1}" xyz="{xyz1}" rpy="{rpy1}"/>'
            f'<link2 link="{link2}" xyz="{xyz2}" rpy="{rpy2}"/>{ax}{ax2}</loop_joint>')


def robot(*parts: str, name: str = "t") -> str:
    """A <robot> holding the given elements."""
    return f'<robot name="{name}">' + "\n".join(parts) + "</robot>"


def two_chain_loop(t: str, second: str | None = None) -> str:
    """Two 3-joint chains from the base (with a continuous joint and a fixed offset link),
    closed by one loop joint ``L`` of type t between their ends at generic frames (not closed
    at q = 0), and optionally a second loop joint ``L2`` of type ``second`` between a2 and b2.
    The platform is b3."""
    parts = [
        link("base"), link("a1"), link("a2"), link("a3"), link("a3tip"),
        link("b1"), link("b2"), link("b3"),
        joint("ja1", "revolute", "base", "a1", xyz="0.1 0 0", axis="0 0 1"),
        joint("ja2", "prismatic", "a1", "a2", xyz="0 0.2 0.1", rpy="0.2 0 0", axis="1 1 0"),
        joint("ja3", "continuous", "a2", "a3", xyz="0.2 0 0.3", axis="1 0 0"),
        joint("fa", "fixed", "a3", "a3tip", xyz="0.05 0.1 -0.05", rpy="0.3 -0.2 0.6"),
        joint("jb1", "revolute", "base", "b1", xyz="-0.2 0.1 0", axis="0 1 0"),
        joint("jb2", "revolute", "b1", "b2", xyz="0 0 0.3", rpy="0 0.4 0", axis="1 0 0"),
        joint("jb3", "prismatic", "b2", "b3", xyz="0.1 0.1 0.1", rpy="0.3 0.2 0.1",
              axis="0 1 1"),
        loop_joint("L", t, "a3tip", "b3", xyz1="0.05 -0.02 0.1", rpy1="0.1 0.2 0.3",
                   xyz2="0 0.03 -0.05", rpy2="-0.2 0.1 0.4", axis="0.2 0.3 0.9",
                   axis2="0.9 -0.1 0.2"),
        '<mechanism base="base" platform="b3"/>',
    ]
    if second is not None:
        parts.append(loop_joint("L2", second, "a2", "b2", xyz1="-0.1 0.05 0", rpy1="0 0.3 0",
                                xyz2="0.02 0 0.04", rpy2="0.5 0 -0.2", axis="1 0.2 -0.3",
                                axis2="0 1 0.4"))
    return robot(*parts)


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def rot_axis(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit vector along ``axis`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def lvec(s, r) -> np.ndarray:
    """Line (s ; r x s) with unit direction along s through r."""
    s = np.asarray(s, dtype=float)
    s = s / np.linalg.norm(s)
    return np.concatenate([s, np.cross(np.asarray(r, dtype=float), s)])


def cvec(s) -> np.ndarray:
    """Couple (0 ; s) with s unit."""
    s = np.asarray(s, dtype=float)
    return np.concatenate([np.zeros(3), s / np.linalg.norm(s)])


def rank(rows, rtol: float = 1e-9) -> int:
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    if rows.size == 0:
        return 0
    sv = np.linalg.svd(rows, compute_uv=False)
    return int(np.sum(sv > rtol * max(sv[0], 1e-300)))


def same_span(a_rows, b_rows, rtol: float = 1e-8) -> bool:
    """True if the two sets of 6-vectors span the same space."""
    a = np.asarray(a_rows, dtype=float).reshape(-1, 6)
    b = np.asarray(b_rows, dtype=float).reshape(-1, 6)
    ra, rb = rank(a, rtol), rank(b, rtol)
    return ra == rb == rank(np.vstack([a, b]), rtol)


def parallel(u, v, tol: float = 1e-9) -> bool:
    """True if 6-vectors (or 3-vectors) u and v are proportional."""
    return rank(np.vstack([u, v]), tol) == 1


def so101_like() -> str:
    """An SO-101-like 5-DOF arm with a gripper jaw, no <mechanism> element.

    base -pan(z)- shoulder -lift(y)- upper -elbow(y)- lower -flex(y)- wrist -roll(x)- gripper
    -jaw(z)- jaw. The jaw is the leaf with the most movable joints above it (6), so it is the
    default platform; the hand (``gripper``) has 5 above it.
    """
    return robot(*(link(n) for n in ("base", "shoulder", "upper", "lower", "wrist", "gripper",
                                      "jaw")),
                 joint("pan", "revolute", "base", "shoulder", xyz="0 0 0.05", axis="0 0 1"),
                 joint("lift", "revolute", "shoulder", "upper", xyz="0 0 0.05", axis="0 1 0"),
                 joint("elbow", "revolute", "upper", "lower", xyz="0.11 0 0.03", axis="0 1 0"),
                 joint("flex", "revolute", "lower", "wrist", xyz="0.13 0 -0.02", axis="0 1 0"),
                 joint("roll", "revolute", "wrist", "gripper", xyz="0.05 0 0", axis="1 0 0"),
                 joint("jaw", "revolute", "gripper", "jaw", xyz="0.02 0.02 0", axis="0 0 1"))
