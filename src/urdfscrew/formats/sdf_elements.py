"""SDFormat elements both SDF readers need: poses, joints, and joints as loop joints.

Two readers meet SDFormat: the SDF reader (:mod:`urdfscrew.formats.sdf`) and Gazebo's URDF
extension, whose ``<gazebo><joint>`` elements are SDF joints inside an URDF
(:mod:`urdfscrew.formats.gazebo`). Both resolve a joint to an :class:`SdfJoint`: its links and
its geometry at the drawn configuration, in one frame of the reader's choice (the *model
frame*: the SDF model's frame, or the URDF root link's frame).

Conventions (sdformat.org, "pose frame semantics"; checked against libsdformat):

- ``<pose>x y z roll pitch yaw</pose>`` (radians; ``degrees="true"``; or 7 numbers with
  ``rotation_format="quat_xyzw"``) places a frame in the frame ``relative_to`` names (SDF 1.7+;
  ``frame=`` before 1.7), by default in the element's default frame: a joint's pose is in its
  **child** frame.
- ``<axis><xyz>`` (default ``0 0 1``) is in the joint frame; in the joint's model frame for
  SDF 1.4 and with ``<use_parent_model_frame>true</use_parent_model_frame>`` (1.5, 1.6); in the
  frame ``expressed_in`` names (1.7+).
- A joint frame is fixed in its child; its place in the parent is where it is drawn, so an SDF
  joint is closed at the drawn configuration by construction.
- Screw joints: ``<screw_thread_pitch>`` (metres per revolution, positive right-handed) wins
  over the deprecated ``<thread_pitch>`` (radians per metre, positive left-handed), as in
  libsdformat; without either the pitch is 1 m per revolution.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .mechanism_format import MAX_COORDINATE, parse_numbers, vector_text
from .rigid_transforms import (
    from_xyz_rpy,
    origin_attributes,
    quaternion_matrix,
    relative,
    transform,
)

#: The joint name SDF reserves for the world frame (a joint's parent only).
WORLD = "world"
#: SDF joint types read (lower case, as libsdformat compares them).
SDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "ball", "universal",
                   "revolute2", "screw")
#: SDF joint types refused, with the reason.
REFUSED_SDF_TYPES = {
    "gearbox": "a gearbox joint couples two joints' angles through a reference body; urdfscrew"
               " reads no such coupling (write the two joints with a <mimic> in the urdfscrew"
               " format)",
}
#: Loop-joint type of each SDF type that can close a loop (universal and revolute2 only with
#: perpendicular axes; screw joints only in the tree).
LOOP_TYPE = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic",
             "fixed": "fixed", "ball": "spherical", "universal": "universal",
             "revolute2": "universal"}
#: |cos| of the angle between the two axes below which they count as perpendicular.
PERPENDICULAR_TOL = 1e-9
_TRUE = ("true", "1")


def child_text(el: ET.Element, tag: str) -> str | None:
    """The stripped text of ``el``'s first ``tag`` child, or None when it is absent or empty."""
    c = el.find(tag)
    if c is None or c.text is None or not c.text.strip():
        return None
    return c.text.strip()


def is_true(text: str | None) -> bool:
    """An SDF boolean (``true``/``1``, any case)."""
    return text is not None and text.strip().lower() in _TRUE


def parse_pose(el: ET.Element | None, what: str, src: str) -> tuple[str | None, np.ndarray]:
    """``(relative_to or None, T)`` of a ``<pose>`` element (None: the identity, default frame).

    ``T`` (shape (4, 4)) places the element's frame in the ``relative_to`` frame.
    """
    if el is None:
        return None, np.eye(4)
    rel = el.get("relative_to", el.get("frame")) or None
    fmt = el.get("rotation_format", "euler_rpy")
    text = el.text if el.text is not None and el.text.strip() else "0 0 0 0 0 0"
    if fmt == "quat_xyzw":
        v = parse_numbers(text, 7, f"{what} <pose>", src)
        return rel, transform(v[:3], quaternion_matrix(*v[3:]))
    if fmt != "euler_rpy":
        raise ModelError(f"{what} <pose rotation_format='{fmt}'>: expected euler_rpy or"
                         " quat_xyzw", src)
    v = parse_numbers(text, 6, f"{what} <pose>", src)
    rpy = [math.radians(a) for a in v[3:]] if is_true(el.get("degrees")) else v[3:]
    return rel, from_xyz_rpy(v[:3], rpy)


@dataclass(frozen=True)
class SdfJoint:
    """An SDF joint at the drawn configuration, in the reader's model frame.

    Attributes:
        name, type: the joint's (scoped) name and its SDF type (lower case).
        parent, child: the links (scoped names) it joins; ``parent`` may be :data:`WORLD`.
        frame: shape (4, 4), the joint frame in the model frame.
        axis, axis2: shape (3,), unit axes in the model frame (None where the type has none).
        limits: ``(lower, upper)`` of the first axis (rad or length units), clipped to
            ±MAX_COORDINATE.
        pitch: screw joints: translation per rotation (length units per rad; positive: a
            right-handed thread), else None.
    """

    name: str
    type: str
    parent: str
    child: str
    frame: np.ndarray
    axis: np.ndarray | None = None
    axis2: np.ndarray | None = None
    limits: tuple[float, float] = (-MAX_COORDINATE, MAX_COORDINATE)
    pitch: float | None = None


@dataclass(frozen=True)
class JointScope:
    """What a joint's names mean where it is written.

    Attributes:
        link_of: a parent/child name -> the link it is (or is attached to), or :data:`WORLD`;
            raises :class:`ModelError` for a name that is neither.
        pose_of: a frame name (``relative_to``, ``expressed_in``) -> its transform in the model
            frame, shape (4, 4); raises :class:`ModelError` for an unknown name.
        model_frame: shape (4, 4), the frame of the model the joint belongs to.
        axis_in_model: True where ``<axis><xyz>`` defaults to the model frame (SDF 1.4).
    """

    link_of: Callable[[str], str]
    pose_of: Callable[[str], np.ndarray]
    model_frame: np.ndarray
    axis_in_model: bool = False


def type_refusal(kind: str) -> str | None:
    """Why urdfscrew cannot read an SDF joint type (lower case), or None when it can."""
    if not kind:
        return "no type attribute; expected one of " + ", ".join(SDF_JOINT_TYPES)
    if kind in REFUSED_SDF_TYPES:
        return f"type '{kind}': {REFUSED_SDF_TYPES[kind]}"
    if kind not in SDF_JOINT_TYPES:
        return f"type '{kind}'; the SDF joint types read are " + ", ".join(SDF_JOINT_TYPES)
    return None


def joint_type(el: ET.Element) -> str:
    """The SDF type of a ``<joint>``, lower case (libsdformat compares it so)."""
    return (el.get("type") or "").strip().lower()


def _axis(el: ET.Element, tag: str, joint_frame: np.ndarray, scope: JointScope, what: str,
          src: str) -> tuple[np.ndarray, tuple[float, float]]:
    """The unit axis of ``<axis>``/``<axis2>`` in the model frame, and its limits."""
    ax = el.find(tag)
    xyz_el = None if ax is None else ax.find("xyz")
    text = None if xyz_el is None or not (xyz_el.text or "").strip() else xyz_el.text
    v = np.array(parse_numbers(text, 3, f"{what} <{tag}><xyz>", src, (0.0, 0.0, 1.0)))
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise ModelError(f"{what} <{tag}><xyz> is a zero vector; give a non-zero direction",
                         src)
    frame = joint_frame
    expressed = None if xyz_el is None else (xyz_el.get("expressed_in") or None)
    if expressed is not None:
        frame = scope.model_frame if expressed == "__model__" else scope.pose_of(expressed)
    elif scope.axis_in_model or (ax is not None and is_true(
            child_text(ax, "use_parent_model_frame"))):
        frame = scope.model_frame
    lower, upper = -MAX_COORDINATE, MAX_COORDINATE
    lim = None if ax is None else ax.find("limit")
    if lim is not None:
        for k, key in enumerate(("lower", "upper")):
            t = child_text(lim, key)
            if t is None or t.lower() in ("inf", "-inf", "+inf"):
                continue
            val = parse_numbers(t, 1, f"{what} <{tag}><limit><{key}>", src)[0]
            val = max(-MAX_COORDINATE, min(MAX_COORDINATE, val))
            lower, upper = (val, upper) if k == 0 else (lower, val)
    return frame[:3, :3] @ (v / n), (lower, upper)


def _pitch(el: ET.Element, what: str, src: str) -> float:
    """A screw joint's translation per rotation (length per rad, right-handed positive)."""
    drake = next((c for c in el if c.tag.endswith("}screw_thread_pitch")), None)
    for tag, found in (("screw_thread_pitch", el.find("screw_thread_pitch")),
                       ("drake:screw_thread_pitch", drake)):
        if found is not None:
            p = parse_numbers((found.text or "").strip() or None, 1, f"{what} <{tag}>", src)[0]
            return p / (2 * math.pi)
    legacy = el.find("thread_pitch")
    if legacy is not None:
        tau = parse_numbers((legacy.text or "").strip() or None, 1, f"{what} <thread_pitch>",
                            src)[0]
        if tau == 0:
            raise ModelError(f"{what} <thread_pitch> is 0 (radians per metre): the thread would"
                             " not advance; give <screw_thread_pitch>", src)
        return -1.0 / tau
    return 1.0 / (2 * math.pi)


def read_joint(el: ET.Element, name: str, scope: JointScope, src: str,
               what: str | None = None) -> SdfJoint:
    """Resolve an SDF ``<joint>`` element (its name already scoped) in ``scope``.

    Raises:
        ModelError: no type or a type urdfscrew lacks, no parent or child, a name that is no
            link or frame, a joint joining a link to itself, malformed numbers.
    """
    what = what or f"joint '{name}'"
    kind = joint_type(el)
    refusal = type_refusal(kind)
    if refusal is not None:
        raise ModelError(f"{what} has {refusal}", src)
    ends = []
    for tag in ("parent", "child"):
        text = child_text(el, tag)
        if text is None:
            raise ModelError(f"{what} has no <{tag}>; write <{tag}>LINK</{tag}>", src)
        ends.append(text)
    if ends[1] == WORLD:
        raise ModelError(f"{what}: the child cannot be the world; the world is a parent only",
                         src)
    parent = WORLD if ends[0] == WORLD else scope.link_of(ends[0])
    child = scope.link_of(ends[1])
    if parent == child:
        raise ModelError(f"{what} joins link '{child}' to itself", src)
    rel, pose = parse_pose(el.find("pose"), what, src)
    base = scope.pose_of(ends[1] if rel is None else rel)
    frame = base @ pose
    axis = axis2 = pitch = None
    limits = (-MAX_COORDINATE, MAX_COORDINATE)
    if kind in ("revolute", "continuous", "prismatic", "screw", "universal", "revolute2"):
        axis, limits = _axis(el, "axis", frame, scope, what, src)
    if kind in ("universal", "revolute2"):
        axis2, _ = _axis(el, "axis2", frame, scope, what, src)
    if kind == "continuous":
        limits = (-MAX_COORDINATE, MAX_COORDINATE)
    if kind == "screw":
        pitch = _pitch(el, what, src)
    return SdfJoint(name, kind, parent, child, frame, axis, axis2, limits, pitch)


def loop_refusal(joint: SdfJoint) -> str | None:
    """Why an SDF joint cannot close a loop (a ``<loop_joint>``), or None when it can."""
    if joint.type not in LOOP_TYPE:
        return (f"a {joint.type} joint can only be a tree joint here (the loop joints are "
                + ", ".join(sorted(LOOP_TYPE)) + ")")
    if joint.type in ("universal", "revolute2") and abs(
            float(joint.axis @ joint.axis2)) > PERPENDICULAR_TOL:
        return (f"its {joint.type} axes are not perpendicular, and a universal loop joint needs"
                " them perpendicular (make this joint a tree joint)")
    return None


def loop_joint_element(joint: SdfJoint, link_frames: dict[str, np.ndarray]) -> ET.Element:
    """The ``<loop_joint>`` of an SDF joint closing a loop (:func:`loop_refusal` is None).

    The joint frame, fixed in the child, is placed in the parent where it is drawn: link1 is
    the parent, link2 the child, both frames the joint frame; axes in that frame.

    Args:
        joint: the joint (model frame).
        link_frames: link name -> its frame in the model frame (shape (4, 4)), at the drawing.
    """
    rot = joint.frame[:3, :3]
    out = ET.Element("loop_joint", {"name": joint.name, "type": LOOP_TYPE[joint.type]})
    for tag, link in (("link1", joint.parent), ("link2", joint.child)):
        ET.SubElement(out, tag, {"link": link,
                                 **origin_attributes(relative(link_frames[link], joint.frame))})
    if joint.axis is not None:
        ET.SubElement(out, "axis", {"xyz": vector_text(rot.T @ joint.axis)})
    if joint.axis2 is not None:
        ET.SubElement(out, "axis2", {"xyz": vector_text(rot.T @ joint.axis2)})
    return out
