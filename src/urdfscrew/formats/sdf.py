"""The SDFormat reader: an ``<sdf><model>`` (Gazebo, Drake) as a mechanism.

SDFormat holds closed loops natively: its joints form a graph, not a tree. The model is read
into links and joints at the drawn configuration (:mod:`urdfscrew.formats.sdf_model`), then:

- **the spanning tree** grows depth-first from the base, each link's joints to its children
  in file order (a file written from an URDF tree gives that tree back); a link reached only as
  a joint's parent is reached through that joint, written reversed (axes negated, so that q
  keeps SDF's sign). The base is ``world`` when a joint has the world as parent or a
  ``<static>`` model is nested (its links are welded to the world), else the model's canonical
  link (``canonical_link``, else its first link). Every joint left over closes a loop: a
  ``<loop_joint>`` (:func:`~urdfscrew.formats.sdf_elements.loop_joint_element`). A link no
  joint reaches is a free body, refused.
- **links** keep their SDF frames and inertials (SDF's defaults where a link has none: 1 kg,
  unit inertia). A tree joint whose axis misses its child's origin goes through a massless link
  ``<child>__<joint>`` at the joint frame and a fixed joint ``<child>__<joint>__fixed``.
- **joint types**: revolute, continuous (a revolute without limits), prismatic and fixed as
  themselves; ``ball`` as three revolutes ``<joint>_X``, ``_Y``, ``_Z`` about the joint frame's
  axes (a spherical pair away from ``_Y`` = ±π/2), ``universal`` and ``revolute2`` as two
  revolutes ``<joint>_axis``, ``<joint>_axis2``; ``screw`` as a revolute ``<joint>`` and a
  prismatic ``<joint>__slide`` that mimics it (translation = pitch × rotation). In a loop: ball
  → spherical, universal/revolute2 → universal (perpendicular axes only); a screw joint must be
  a tree joint. ``gearbox`` is refused.
- ``<drake:ball_constraint>`` closures are spherical loop joints (drawn open: mounted).

The file names no actuators and no platform: give ``--actuators`` and ``--platform`` (the
default platform is the plain-URDF one).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .mechanism_format import MAX_COORDINATE, MechanismDescription, number_text, vector_text
from .rigid_transforms import origin_attributes, relative, transform
from .sdf_elements import WORLD, SdfJoint, loop_joint_element, loop_refusal
from .sdf_model import SdfLink, SdfModel, read_sdf_model
from .translation import read_translated

READER_NAME = "sdf"
_FIRST_TAG = re.compile(r"<([^?!/\s>][^\s>/]*)")
#: Distance (relative to the joint frame's distance from the origin, at least 1) below which
#: a point counts as on a joint's axis.
ON_AXIS_RTOL = 1e-12


def accepts(source, text: str, options) -> bool:
    """True when the file's root element is ``<sdf>``."""
    m = _FIRST_TAG.search(re.sub(r"<!--.*?-->", "", text[:200000], flags=re.S))
    return m is not None and m.group(1) == "sdf"


class _Writer:
    """The SDF model written as urdfscrew URDF elements."""

    def __init__(self, model: SdfModel, src: str):
        self.model, self.src = model, src
        self.robot = ET.Element("robot", {"name": model.name})
        self.frames: dict[str, np.ndarray] = {ln.name: ln.frame for ln in model.links}
        self.frames[WORLD] = model.world
        self.written_links: set[str] = set()
        self.written_joints: set[str] = set()

    def fail(self, message: str):
        raise ModelError(message, self.src)

    def link(self, name: str, link: SdfLink | None = None) -> None:
        """One URDF link (massless without ``link``); the model's links come first."""
        if name in self.written_links:
            self.fail(f"two links would be called '{name}'; rename the joint or link")
        self.written_links.add(name)
        el = ET.SubElement(self.robot, "link", {"name": name})
        if link is not None:
            inertial = ET.SubElement(el, "inertial")
            com = np.eye(4) if link.com is None else link.com
            ET.SubElement(inertial, "origin", origin_attributes(com))
            ET.SubElement(inertial, "mass", {"value": number_text(link.mass)})
            ET.SubElement(inertial, "inertia", dict(zip(
                ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
                (number_text(v) for v in link.inertia), strict=True)))

    def joint(self, name: str, kind: str, parent: str, child: str, origin: np.ndarray,
              axis: np.ndarray | None = None, limits=None, mimic=None) -> None:
        """One URDF joint; ``axis`` in the child (joint) frame."""
        if name in self.written_joints:
            self.fail(f"two joints would be called '{name}'; rename the joint or link")
        self.written_joints.add(name)
        el = ET.SubElement(self.robot, "joint", {"name": name, "type": kind})
        ET.SubElement(el, "parent", {"link": parent})
        ET.SubElement(el, "child", {"link": child})
        ET.SubElement(el, "origin", origin_attributes(origin))
        if axis is not None:
            ET.SubElement(el, "axis", {"xyz": vector_text(axis / np.linalg.norm(axis))})
            lo, hi = limits if limits is not None else (-MAX_COORDINATE, MAX_COORDINATE)
            ET.SubElement(el, "limit", {"lower": number_text(lo), "upper": number_text(hi),
                                        "effort": "1", "velocity": "1"})
        if mimic is not None:
            ET.SubElement(el, "mimic", {"joint": mimic[0], "multiplier": number_text(mimic[1]),
                                        "offset": "0"})

    def tree_joint(self, j: SdfJoint, parent: str, child: str) -> None:
        """Write ``j`` from the tree parent ``parent`` to ``child`` (reversed if needed)."""
        t_parent, t_child = self.frames[parent], self.frames[child]
        if j.type == "fixed":
            self.joint(j.name, "fixed", parent, child, relative(t_parent, t_child))
            return
        sign = 1.0 if j.parent == parent else -1.0
        centre = j.frame[:3, 3]
        offset = t_child[:3, 3] - centre
        scale = ON_AXIS_RTOL * max(1.0, float(np.linalg.norm(centre)))
        if j.type in ("prismatic", "revolute", "continuous"):
            axis = sign * j.axis
            along = offset - (offset @ j.axis) * j.axis
            at_child = j.type == "prismatic" or float(np.linalg.norm(along)) <= scale
            steps = [(j.name, "prismatic" if j.type == "prismatic" else "revolute", axis,
                      j.limits, None)]
        elif j.type == "screw":
            at_child = False  # the revolute's frame on the axis, then the slide to the child
            steps = [(j.name, "revolute", sign * j.axis, j.limits, None),
                     (f"{j.name}__slide", "prismatic", sign * j.axis, None, (j.name, j.pitch))]
        else:
            at_child = float(np.linalg.norm(offset)) <= scale
            rot = t_child[:3, :3] if at_child else j.frame[:3, :3]
            if j.type == "ball":
                steps = [(f"{j.name}_{a}", "revolute", rot[:, k], None, None)
                         for k, a in enumerate("XYZ")]
            else:
                pair = [(f"{j.name}_axis", sign * j.axis), (f"{j.name}_axis2", sign * j.axis2)]
                steps = [(n, "revolute", a, None, None)
                         for n, a in (pair if sign > 0 else pair[::-1])]
        frame = t_child if at_child else transform(centre, j.frame[:3, :3])
        prev, prev_frame = parent, t_parent
        for k, (name, kind, axis, limits, mimic) in enumerate(steps):
            last = k == len(steps) - 1
            here = t_child if (last and kind == "prismatic" and j.type == "screw") else frame
            link = child if last and (at_child or j.type == "screw") else f"{child}__{name}"
            if link != child:
                self.link(link)
            self.joint(name, kind, prev, link, relative(prev_frame, here),
                       here[:3, :3].T @ axis, limits, mimic)
            prev, prev_frame = link, here
        if prev != child:
            self.joint(f"{prev}__fixed", "fixed", prev, child, relative(prev_frame, t_child))


def _spanning_tree(model: SdfModel, root: str, joints: list[SdfJoint], src: str
                   ) -> tuple[list[tuple[SdfJoint, str, str]], list[SdfJoint]]:
    """Tree joints ``(joint, tree parent, tree child)`` from ``root``, and the loop joints.

    Depth first from ``root``, each link's joints as its child's parent in file order first
    (so a file written from an URDF tree gives that tree back); a link reached only through a
    joint's child side is then reached from there (the joint reversed), and so on.
    """
    forward: dict[str, list[int]] = {}
    backward: dict[str, list[int]] = {}
    for k, j in enumerate(joints):
        forward.setdefault(j.parent, []).append(k)
        backward.setdefault(j.child, []).append(k)
    reached, used, tree = {root}, set(), []

    def grow(start: str) -> None:
        stack = [(start, iter(forward.get(start, [])))]
        while stack:
            link, it = stack[-1]
            k = next((k for k in it if k not in used and joints[k].child not in reached), None)
            if k is None:
                stack.pop()
                continue
            child = joints[k].child
            used.add(k)
            reached.add(child)
            tree.append((joints[k], link, child))
            stack.append((child, iter(forward.get(child, []))))

    grow(root)
    while True:
        k = next((k for k in range(len(joints)) if k not in used
                  and joints[k].child in reached and joints[k].parent not in reached), None)
        if k is None:
            break
        j = joints[k]
        used.add(k)
        reached.add(j.parent)
        tree.append((j, j.child, j.parent))
        grow(j.parent)
    free = [ln.name for ln in model.links if ln.name not in reached]
    if free:
        raise ModelError(f"link '{free[0]}' is joined to the base '{root}' by no chain of"
                         " joints (in SDF it is a free body); urdfscrew reads one connected"
                         " mechanism", src)
    for k in range(len(joints)):
        if k not in used and loop_refusal(joints[k]) is not None:
            used = _into_tree(k, joints, used, tree, src)
            tree = _oriented(root, joints, used)
    return tree, [j for k, j in enumerate(joints) if k not in used]


def _into_tree(k: int, joints: list[SdfJoint], used: set[int],
               tree: list[tuple[SdfJoint, str, str]], src: str) -> set[int]:
    """Tree joints with joint ``k`` (which cannot close a loop) in place of one of its loop's."""
    up = {child: (parent, j.name) for j, parent, child in tree}
    index = {j.name: i for i, j in enumerate(joints)}

    def chain(link: str) -> list[str]:
        out = []
        while link in up:
            link, name = up[link]
            out.append(name)
        return out

    a, b = chain(joints[k].parent), chain(joints[k].child)
    cycle = [n for n in a if n not in b] + [n for n in b if n not in a]
    swap = next((index[n] for n in cycle if loop_refusal(joints[index[n]]) is None), None)
    if swap is None:
        j = joints[k]
        raise ModelError(f"joint '{j.name}' ({j.type}) closes a loop, and "
                         f"{loop_refusal(j)}; no other joint of the loop can close it", src)
    return (used - {swap}) | {k}


def _oriented(root: str, joints: list[SdfJoint], used: set[int]
              ) -> list[tuple[SdfJoint, str, str]]:
    """The tree joints ``used`` as ``(joint, tree parent, tree child)``, depth first."""
    adjacent: dict[str, list[int]] = {}
    for k in sorted(used):
        adjacent.setdefault(joints[k].parent, []).append(k)
        adjacent.setdefault(joints[k].child, []).append(k)
    out, seen, stack = [], {root}, [root]
    while stack:
        link = stack.pop()
        for k in reversed(adjacent.get(link, [])):
            j = joints[k]
            other = j.child if j.parent == link else j.parent
            if other not in seen:
                seen.add(other)
                out.append((j, link, other))
                stack.append(other)
    return out


def urdf_of(model: SdfModel, src: str) -> tuple[str, tuple[str, ...]]:
    """The urdfscrew URDF text of an SDF model, and the reader's warnings (module docstring).

    Raises:
        ModelError: a free body, a loop closed by a joint that cannot close it, a name clash
            between the links or joints written and the model's.
    """
    warnings = list(model.warnings)
    static = {ln.name for ln in model.links if ln.static}
    joints = []
    for j in model.joints:
        if j.child in static and (j.parent in static or j.parent == WORLD):
            warnings.append(f"joint '{j.name}' joins links fixed to the world (a <static>"
                            " model): not read")
            continue
        joints.append(j)
    joints = [SdfJoint(f"{ln}__static", "fixed", WORLD, ln, model.world) for ln in
              sorted(static, key=[x.name for x in model.links].index)] + joints
    uses_world = any(j.parent == WORLD for j in joints)
    root = WORLD if uses_world else model.canonical
    out = _Writer(model, src)
    if any(ln.name == WORLD for ln in model.links):
        out.fail("a link is called 'world', a name SDF reserves for the world frame")
    if uses_world:
        out.link(WORLD)
    for ln in model.links:
        out.link(ln.name, ln)
    tree, loops = _spanning_tree(model, root, joints, src)
    for j, parent, child in tree:
        out.tree_joint(j, parent, child)
    for j in loops:
        refusal = loop_refusal(j)
        if refusal is not None:
            out.fail(f"joint '{j.name}' ({j.type}) closes a loop, and {refusal}")
        out.robot.append(loop_joint_element(j, out.frames))
    for b in model.ball_constraints:
        if b.name in out.written_joints or b.name in {j.name for j in loops}:
            out.fail(f"<drake:ball_constraint> name '{b.name}' is already used")
        lj = ET.SubElement(out.robot, "loop_joint", {"name": b.name, "type": "spherical"})
        ET.SubElement(lj, "link1", {"link": b.link1, "xyz": vector_text(b.p1), "rpy": "0 0 0"})
        ET.SubElement(lj, "link2", {"link": b.link2, "xyz": vector_text(b.p2), "rpy": "0 0 0"})
    return ET.tostring(out.robot, encoding="unicode"), tuple(warnings)


def read(source, text: str, options) -> MechanismDescription:
    """Read an SDF file into a mechanism description (``reader="sdf"``).

    Raises:
        ModelError: every fault of the file (:func:`~urdfscrew.formats.sdf_model.read_sdf_model`,
            :func:`urdf_of`), then of the translation as the reference reader checks it.
    """
    folder = Path(source.path).parent if getattr(source, "path", None) else Path.cwd()
    model = read_sdf_model(text, source.name, folder)
    urdf, warnings = urdf_of(model, source.name)
    return read_translated(urdf, source, options, READER_NAME, warnings,
                           drawn_assembled=not model.ball_constraints)
