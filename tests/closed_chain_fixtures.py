"""Fixtures in other closed-chain formats, written from independent geometry (no urdfscrew).

Three mechanisms whose mobility is known by hand (bundled models, rendered once):

- ``fivebar``: planar 5-bar, 5 revolute joints, 5 bodies: planar Grübler 3(5 − 1) − 2·5 = 2.
- ``rdelta``: rotational Delta with parallelograms (seed Example 4): 3 translations.
- ``agileeye``: spherical 3-RRR: spherical Grübler 3(8 − 1) − 2·9 = 3 rotations about the
  common centre.

:func:`unassembled` redraws a URDF so that it is **not** assembled at q = 0: the origins of the
given joints are turned by ``delta`` about their own axes, so the drawn configuration is the
assembled one with those joints at ``+delta`` and the loops close at ``q_j = −delta``.

:func:`urdfplus_text` and :func:`mjcf_text` write the same mechanism (tree and loop joints) as
URDF+ and as MJCF. Rotations are computed here with numpy only.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET

import numpy as np

from urdf_builders import rot_axis, rpy_matrix

#: The joints redrawn (turned) in each mechanism, and by how much (rad).
TURNED = {
    "fivebar": ({"R1_base": 0.25, "R1_elbow": -0.2}),
    "rdelta": ({"limb2_R1": 0.15, "limb3_R2": -0.1}),
    "agileeye": ({"R2_base": 0.2, "R3_base": -0.15}),
}


@functools.cache
def rendered(model: str) -> str:
    """The bundled model's URDF text (urdfscrew format, assembled at q = 0)."""
    from urdfscrew.formats.models import read_model_text, resolve_model

    return read_model_text(resolve_model(model))


def _vec(text: str | None, default=(0.0, 0.0, 0.0)) -> np.ndarray:
    return np.array([float(v) for v in text.split()]) if text else np.array(default, float)


def _rpy_from_matrix(r: np.ndarray) -> tuple[float, float, float]:
    """URDF rpy with R = Rz(y) Ry(p) Rx(r) (away from pitch ±π/2)."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    roll = math.atan2(r[2, 1], r[2, 2])
    yaw = math.atan2(r[1, 0], r[0, 0])
    return roll, pitch, yaw


def _fmt(v) -> str:
    return " ".join(repr(float(x)) for x in v)


def unassembled(text: str, turned: dict[str, float]) -> str:
    """The URDF with each named joint's origin turned by its angle about the joint axis."""
    root = ET.fromstring(text)
    for j in root.findall("joint"):
        if j.get("name") not in turned:
            continue
        org = j.find("origin")
        if org is None:
            org = ET.SubElement(j, "origin")
        axis = _vec(j.find("axis").get("xyz"), (1, 0, 0))
        r = rpy_matrix(*_vec(org.get("rpy"))) @ rot_axis(axis, turned[j.get("name")])
        org.set("rpy", _fmt(_rpy_from_matrix(r)))
    return ET.tostring(root, encoding="unicode")


def urdfplus_text(text: str, misspelt: bool = False) -> str:
    """URDF+: every ``<loop_joint>`` as a ``<loop>``; ``<mechanism>``/``<actuator>`` dropped.

    ``misspelt`` writes ACDC4Robot's dialect (``<predecessor name=..>``, ``<sucessor>``).
    """
    root = ET.fromstring(text)
    for el in root.findall("mechanism") + root.findall("actuator"):
        root.remove(el)
    for lj in root.findall("loop_joint"):
        root.remove(lj)
        loop = ET.SubElement(root, "loop", {"name": lj.get("name"), "type": lj.get("type")})
        for side, tag in (("link1", "predecessor"), ("link2", "successor")):
            s = lj.find(side)
            if misspelt:
                tag = "sucessor" if tag == "successor" else tag
                el = ET.SubElement(loop, tag, {"name": s.get("link")})
            else:
                el = ET.SubElement(loop, tag, {"link": s.get("link")})
            ET.SubElement(el, "origin", {"xyz": s.get("xyz", "0 0 0"),
                                         "rpy": s.get("rpy", "0 0 0")})
        if lj.find("axis") is not None:
            ET.SubElement(loop, "axis", {"xyz": lj.find("axis").get("xyz")})
    return ET.tostring(root, encoding="unicode")


def _quat(r: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix."""
    w = math.sqrt(max(0.0, 1 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def mjcf_text(text: str, arm: float = 0.05, actuators: bool = True) -> str:
    """MJCF of a URDF tree with loop joints (revolute/continuous, spherical, fixed).

    Tree joints become hinge/slide joints of nested bodies (each body at its URDF joint frame;
    links merged by fixed joints become bodies without joints). Each top-level chain is its own
    ``<body>`` under ``<worldbody>``. A spherical loop joint becomes one site ``<connect>``; a
    revolute one two site connects on its axis (at the frame origin and ``arm`` along the
    axis); a fixed one a site ``<weld>``. ``<actuator>`` elements become ``<motor>``s.
    """
    root = ET.fromstring(text)
    base = root.find("mechanism").get("base")
    joints = {j.find("child").get("link"): j for j in root.findall("joint")}
    children: dict[str, list[ET.Element]] = {}
    for j in root.findall("joint"):
        children.setdefault(j.find("parent").get("link"), []).append(j)
    sites: dict[str, list[str]] = {}
    equalities = []
    for lj in root.findall("loop_joint"):
        name, kind = lj.get("name"), lj.get("type")
        f1, f2 = lj.find("link1"), lj.find("link2")
        pts = [(0.0, "")]
        if kind in ("revolute", "continuous"):
            pts.append((arm, "_b"))
        elif kind not in ("spherical", "fixed"):
            raise ValueError(kind)
        axis = _vec(lj.find("axis").get("xyz")) if lj.find("axis") is not None else np.zeros(3)
        for offset, suffix in pts:
            names = []
            for k, f in ((1, f1), (2, f2)):
                r = rpy_matrix(*_vec(f.get("rpy")))
                pos = _vec(f.get("xyz")) + r @ (offset * axis)
                sname = f"{name}{suffix}_s{k}"
                sites.setdefault(f.get("link"), []).append(
                    f'<site name="{sname}" pos="{_fmt(pos)}" quat="{_fmt(_quat(r))}"/>')
                names.append(sname)
            tag = "weld" if kind == "fixed" else "connect"
            equalities.append(f'<{tag} name="{name}{suffix}" site1="{names[0]}"'
                              f' site2="{names[1]}"/>')

    def body(link: str, via: ET.Element | None) -> str:
        inner = "".join(sites.get(link, []))
        if via is not None:
            inner += '<inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>'
        if via is not None and via.get("type") != "fixed":
            kind = "slide" if via.get("type") == "prismatic" else "hinge"
            axis = via.find("axis").get("xyz") if via.find("axis") is not None else "1 0 0"
            inner += f'<joint name="{via.get("name")}" type="{kind}" axis="{axis}"/>'
        inner += "".join(body(j.find("child").get("link"), j) for j in children.get(link, []))
        if via is None:
            return inner
        org = via.find("origin")
        xyz = _vec(None if org is None else org.get("xyz"))
        r = rpy_matrix(*_vec(None if org is None else org.get("rpy")))
        return (f'<body name="{link}" pos="{_fmt(xyz)}" quat="{_fmt(_quat(r))}">'
                f"{inner}</body>")

    assert base not in joints
    acts = "".join(f'<motor joint="{a.get("joint")}"/>' for a in root.findall("actuator"))
    return ("<mujoco model=\"fixture\"><compiler angle=\"radian\"/><worldbody>"
            + body(base, None) + "</worldbody><equality>" + "".join(equalities)
            + "</equality>" + (f"<actuator>{acts}</actuator>" if actuators and acts else "")
            + "</mujoco>")


def robot_text(loop: str = "") -> str:
    """A small URDF: links a and b on revolute joints j1, j2 (axis z) from base, 0.2 apart,
    with ``loop`` (URDF+ elements) appended."""
    def link(n):
        return (f'<link name="{n}"><inertial><mass value="0.001"/><inertia ixx="1e-6"'
                ' iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>')

    def joint(n, child, x):
        return (f'<joint name="{n}" type="revolute"><parent link="base"/><child link="{child}"/>'
                f'<origin xyz="{x} 0 0"/><axis xyz="0 0 1"/>'
                '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>')

    return ('<robot name="small">' + link("base") + link("a") + link("b")
            + joint("j1", "a", 0.0) + joint("j2", "b", 0.2) + loop + "</robot>")
