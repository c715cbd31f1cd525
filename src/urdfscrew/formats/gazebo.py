"""Closures written for Gazebo: SDF joints inside an URDF's ``<gazebo>`` elements.

Gazebo converts an URDF to SDFormat and copies the content of its top-level ``<gazebo>``
elements into the model; an SDF ``<joint>`` there is how Gazebo users close a loop that the
URDF tree cannot hold (osrf gazebo_tutorials, ``kinematic_loop``)::

    <gazebo>
      <joint name="joint_E" type="fixed">        <!-- or revolute, ball, universal, ... -->
        <parent>link_BE</parent><child>link_EC</child>
        <pose>-0.1 -0.01 0 0 0 0</pose>            <!-- the joint frame in the CHILD link -->
        <axis><xyz>0 0 1</xyz></axis>              <!-- in the joint frame -->
      </joint>
    </gazebo>

Each such joint is read as a ``<loop_joint>`` (:func:`~urdfscrew.formats.sdf_elements.
loop_joint_element`): the joint frame is fixed in the child at its ``<pose>`` and in the
parent where it is drawn (the URDF at q = 0), so the loop is closed as drawn. Link frames are
the URDF's; ``relative_to``/``expressed_in`` may name links, and ``__model__`` (or
``use_parent_model_frame``) is the root link's frame.

A joint whose type urdfscrew cannot close a loop with (``gearbox``, ``screw``, an unknown type,
universal axes that are not perpendicular) is left out with a warning naming it; a joint to a
link the URDF lacks is an error. A ``world`` parent without a ``world`` link fixes its child
to the world: the root link's body is the base already, so a fixed joint of it is read as
that; any other world joint is left out with a warning.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from ..errors import ModelError
from .mechanism_format import parse_origin, parse_xml
from .rigid_transforms import from_xyz_rpy
from .sdf_elements import (
    WORLD,
    JointScope,
    joint_type,
    loop_joint_element,
    loop_refusal,
    read_joint,
    type_refusal,
)

_IGNORED_LOOP = "is not read: {}; the loop it would close is left open"


def gazebo_joint_elements(root: ET.Element) -> list[ET.Element]:
    """The ``<joint>`` elements of the top-level ``<gazebo>`` elements, in file order."""
    return [j for g in root.findall("gazebo") for j in g.findall("joint")]


def _drawn_frames(root: ET.Element) -> tuple[dict[str, np.ndarray], str | None, set[str]]:
    """URDF link frames at q = 0 in the root link's frame, the root, and the root's body.

    Links the tree does not reach (several roots, two parents, a cycle) are absent; the
    reference reader refuses such trees.
    """
    links = [el.get("name") for el in root.findall("link") if el.get("name")]
    children: dict[str, list[tuple[str, str, np.ndarray]]] = {}
    has_parent = set()
    for j in root.findall("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is None or c is None or not p.get("link") or not c.get("link"):
            continue
        xyz, rpy = parse_origin(j.find("origin"), f"joint '{j.get('name')}' origin", "")
        children.setdefault(p.get("link"), []).append((c.get("link"), j.get("type"),
                                                       from_xyz_rpy(xyz, rpy)))
        has_parent.add(c.get("link"))
    roots = [ln for ln in links if ln not in has_parent]
    if not roots:
        return {}, None, set()
    frames, body, stack = {roots[0]: np.eye(4)}, {roots[0]}, [roots[0]]
    while stack:
        link = stack.pop()
        for child, kind, origin in children.get(link, []):
            if child in frames:
                continue
            frames[child] = frames[link] @ origin
            if kind == "fixed" and link in body:
                body.add(child)
            stack.append(child)
    return frames, roots[0], body


def _scope(frames: dict[str, np.ndarray], shown: str, what: str, src: str) -> JointScope:
    """Names in a ``<gazebo>`` joint: URDF links; ``__model__`` is the root link's frame."""
    def link_of(name: str) -> str:
        if name not in frames:
            raise ModelError(f"{what}: link '{name}' does not exist; links are: {shown}", src)
        return name

    def pose_of(name: str) -> np.ndarray:
        return np.eye(4) if name == "__model__" else frames[link_of(name)]

    return JointScope(link_of, pose_of, np.eye(4))


def with_gazebo_closures(text: str, src: str) -> tuple[str, tuple[str, ...]]:
    """The URDF with each readable ``<gazebo>`` joint added as a ``<loop_joint>``.

    Args:
        text: URDF text (xacro rendered).
        src: the file, for messages.

    Returns:
        ``(text, warnings)``: the text unchanged when it has no ``<gazebo>`` joint (or a tree
        the reference reader will refuse), else with the loop joints appended.

    Raises:
        ModelError: a ``<gazebo>`` joint without a name, with a name already used, to a link
            that does not exist, or with malformed numbers.
    """
    if "<gazebo" not in text:
        return text, ()
    root = parse_xml(text, src)
    elements = gazebo_joint_elements(root)
    if not elements:
        return text, ()
    links = [el.get("name") for el in root.findall("link") if el.get("name")]
    frames, tree_root, root_body = _drawn_frames(root)
    if any(ln not in frames for ln in links):
        return text, ()  # not one tree: the reference reader says why
    names = {el.get("name") for el in root.findall("joint")} | {
        el.get("name") for el in root.findall("loop_joint")}
    shown = ", ".join(links[:12]) + (" ..." if len(links) > 12 else "")
    warnings: list[str] = []
    for el in elements:
        current = el.get("name")
        if not current:
            raise ModelError("a <gazebo> <joint> has no name attribute", src)
        if current in names:
            raise ModelError(f"<gazebo> joint '{current}': the name is already used by a joint",
                             src)
        names.add(current)
        what = f"<gazebo> joint '{current}'"
        refusal = type_refusal(joint_type(el))
        if refusal is not None:
            warnings.append(f"{what} " + _IGNORED_LOOP.format(f"it has {refusal}"))
            continue
        joint = read_joint(el, current, _scope(frames, shown, what, src), src, what)
        if joint.parent == WORLD and WORLD not in frames:
            if joint.type == "fixed" and joint.child in root_body:
                continue  # fixes the root's body, the base: nothing to close
            warnings.append(f"{what} " + _IGNORED_LOOP.format(
                f"it joins '{joint.child}' to the world, and the URDF has no world link; the"
                f" base is the root link '{tree_root}'"))
            continue
        refusal = loop_refusal(joint)
        if refusal is not None:
            warnings.append(f"{what} " + _IGNORED_LOOP.format(refusal))
            continue
        root.append(loop_joint_element(joint, frames))
    return ET.tostring(root, encoding="unicode"), tuple(warnings)
