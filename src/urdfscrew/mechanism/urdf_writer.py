"""Writing a mechanism in the urdfscrew format: the tree, loop joints, actuators, one pose baked in.

:func:`urdf_from_mechanism` works from the :class:`~urdfscrew.mechanism.mechanism.Mechanism` alone
(its Pinocchio model, loop joints, mimic couplings, base, platform and actuators), so it writes what
any reader produced, a reader that built the Pinocchio model itself included, and mechanisms
built from Pinocchio objects.

What is written, per Pinocchio joint body:

- one link whose frame is the joint frame, named after the body's link (the ``BODY`` frame
  at the joint frame; a link ``<joint>_frame`` when the body has none there), carrying the
  body's inertia (Pinocchio's, which merges the links fixed to it);
- every other link of the body as a massless link on a fixed joint, at its placement in the
  joint frame (so every link frame, and every loop-joint frame fixed in it, is where it was);
- the joint from the parent body: type (revolute, continuous, prismatic) and axis from its
  motion subspace, ``<limit>``, ``<mimic>`` from the mechanism's couplings.

**The configuration ``q`` is baked in**: each joint origin is the joint placement composed with
the joint's motion at ``q`` (Pinocchio's ``liMi``), so the written file's neutral configuration
is ``q`` (the mounted one, by default), its joint limits are shifted by ``−q`` and mimic
offsets become ``offset + multiplier · q_leader − q_mimic``. Visual and collision geometry is
not written (the analysis does not use it).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import UsageError
from ..formats.mechanism_format import number_text, vector_text
from ..formats.output_files import atomic_write, missing_folder
from .mechanism import Mechanism

#: Bound written for an infinite joint limit (position, effort or velocity).
UNBOUNDED = 1e9


def _origin(parent: ET.Element, m: pin.SE3) -> None:
    ET.SubElement(parent, "origin", xyz=vector_text(m.translation),
                  rpy=vector_text(pin.rpy.matrixToRpy(m.rotation)))


def _bounded(x: float) -> float:
    return float(np.clip(x, -UNBOUNDED, UNBOUNDED)) if np.isfinite(x) else float(
        np.sign(x) * UNBOUNDED)


def _link_names(mech: Mechanism) -> tuple[list[str], list[list[pin.Frame]]]:
    """Per joint body: the name of its joint-frame link, and its other links (BODY frames)."""
    model = mech.model
    used = {f.name for f in model.frames} | set(model.names)
    primary, others = [], []
    for j in range(model.njoints):
        bodies = [f for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint == j]
        at_joint = [f for f in bodies if f.placement.isIdentity(1e-12)]
        if at_joint:
            name = at_joint[0].name
        else:
            name = f"{model.names[j]}_frame" if j else "world"
            while name in used:
                name += "_"
            used.add(name)
        primary.append(name)
        others.append([f for f in bodies if f.name != name])
    return primary, others


def _inertial(link: ET.Element, inertia: pin.Inertia) -> None:
    if inertia.mass <= 0:
        return
    el = ET.SubElement(link, "inertial")
    ET.SubElement(el, "origin", xyz=vector_text(inertia.lever), rpy="0 0 0")
    ET.SubElement(el, "mass", value=number_text(inertia.mass))
    i = np.asarray(inertia.inertia)
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    cells = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))
    ET.SubElement(el, "inertia", {k: number_text(i[c]) for k, c in zip(names, cells, strict=True)})


def urdf_from_mechanism(mech: Mechanism, q: np.ndarray | None = None,
                        actuators: Sequence[str] | None = None) -> str:
    """The mechanism as urdfscrew-format URDF text, with ``q`` as its neutral configuration.

    Args:
        mech: the mechanism.
        q: shape (nq,), the configuration to bake in (default: the reference configuration;
            pass the assembled one, e.g. ``mech.assemble().q``, for a file drawn mounted).
        actuators: the ``<actuator>`` joints (default: the mechanism's).

    Returns:
        The URDF text (``<robot>`` with links, joints, ``<loop_joint>``, ``<mechanism>``,
        ``<actuator>``), readable by :func:`urdfscrew.load`.
    """
    model = mech.model
    q = mech.reference_q() if q is None else mech.check_q(q)
    acts = mech.resolve_actuators(actuators)
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)
    robot = ET.Element("robot", name=model.name or Path(mech.name).stem or "mechanism")
    primary, others = _link_names(mech)
    links, joints = [], []
    fixed_names = set(model.names) | {lj.name for lj in mech.loop_joints}
    for j in range(model.njoints):
        link = ET.Element("link", name=primary[j])
        _inertial(link, model.inertias[j])
        links.append(link)
        for f in others[j]:
            links.append(ET.Element("link", name=f.name))
            name = f"{f.name}_fixed"
            while name in fixed_names:
                name += "_"
            fixed_names.add(name)
            el = ET.Element("joint", name=name, type="fixed")
            ET.SubElement(el, "parent", link=primary[j])
            ET.SubElement(el, "child", link=f.name)
            _origin(el, f.placement)
            joints.append(el)
        if j == 0:
            continue
        joints.append(_tree_joint(mech, data, q, j, primary))
    robot.extend(links)
    robot.extend(joints)
    for lj in mech.loop_joints:
        el = ET.SubElement(robot, "loop_joint", name=lj.name, type=lj.type)
        ET.SubElement(el, "link1", link=lj.link1, xyz=vector_text(lj.xyz1),
                      rpy=vector_text(lj.rpy1))
        ET.SubElement(el, "link2", link=lj.link2, xyz=vector_text(lj.xyz2),
                      rpy=vector_text(lj.rpy2))
        if lj.axis is not None:
            ET.SubElement(el, "axis", xyz=vector_text(lj.axis))
        if lj.axis2 is not None:
            ET.SubElement(el, "axis2", xyz=vector_text(lj.axis2))
    mel = ET.SubElement(robot, "mechanism", base=mech.base)
    if mech.platform is not None:
        mel.set("platform", mech.platform)
    for a in acts:
        ET.SubElement(robot, "actuator", joint=a)
    ET.indent(robot)
    return ('<?xml version="1.0"?>\n<!-- written by urdfscrew convert from '
            f"{_comment(mech.name)}; neutral = the configuration it was written at -->\n"
            + ET.tostring(robot, encoding="unicode") + "\n")


def _comment(text: str) -> str:
    return text.replace("--", "- -")


def _tree_joint(mech: Mechanism, data: pin.Data, q: np.ndarray, j: int,
                primary: list[str]) -> ET.Element:
    model = mech.model
    jm = model.joints[j]
    name = model.names[j]
    # The joint's motion in its own (moving) frame: linear first, (v ; ω).
    s = np.asarray(pin.getJointJacobian(model, data, j, pin.ReferenceFrame.LOCAL)).reshape(
        6, model.nv)[:, jm.idx_v]
    rotates = float(np.linalg.norm(s[3:])) > 0.5
    axis = s[3:] if rotates else s[:3]
    axis = axis / np.linalg.norm(axis)
    kind = ("continuous" if jm.nq == 2 else "revolute") if rotates else "prismatic"
    el = ET.Element("joint", name=name, type=kind)
    ET.SubElement(el, "parent", link=primary[int(model.parents[j])])
    ET.SubElement(el, "child", link=primary[j])
    _origin(el, data.liMi[j])
    ET.SubElement(el, "axis", xyz=vector_text(axis))
    value = mech.joint_value(q, name)
    iq, iv = jm.idx_q, jm.idx_v
    lim = {"effort": number_text(_bounded(model.effortLimit[iv])),
           "velocity": number_text(_bounded(model.velocityLimit[iv]))}
    if kind != "continuous":
        lim = {"lower": number_text(_bounded(model.lowerPositionLimit[iq] - value)),
               "upper": number_text(_bounded(model.upperPositionLimit[iq] - value)), **lim}
    ET.SubElement(el, "limit", **lim)
    if name in mech.mimic:
        leader, mult, off = mech.mimic[name]
        offset = off + mult * mech.joint_value(q, leader) - value
        ET.SubElement(el, "mimic", joint=leader, multiplier=number_text(mult),
                      offset=number_text(offset if abs(offset) > 1e-12 else 0.0))
    return el


def write_urdf(text: str, path: str | Path) -> Path:
    """Write ``text`` to ``path`` atomically (a temporary file in the same folder, replaced).

    Raises:
        UsageError: ``path`` does not end in ``.urdf``, or it cannot be written (the message
            says why).
    """
    out = Path(path)
    if out.suffix.lower() != ".urdf":
        raise UsageError(f"{out}: the output must be a .urdf file")
    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    folder = missing_folder(out)
    if folder is not None:
        raise UsageError(f"{out}: cannot write the file (the folder '{folder}' does not exist)")
    try:
        atomic_write(out, write)  # the umask's mode, as every output
    except OSError as exc:
        raise UsageError(f"{out}: cannot write the file ({exc.strerror or exc})") from None
    return out
