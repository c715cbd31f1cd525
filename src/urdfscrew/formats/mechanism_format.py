"""The mechanism description: an URDF tree plus loop joints, read and validated.

The format is an ordinary URDF (or ``.urdf.xacro``) whose joint tree spans every link, plus
three top-level elements that URDF parsers ignore::

    <mechanism base="base" platform="platform"/>
    <loop_joint name="S2" type="spherical">
      <link1 link="leg2_rod" xyz="0 0 0.4" rpy="0 0 0"/>
      <link2 link="platform" xyz="0.5 0 0" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>     <!-- revolute/continuous/prismatic/cylindrical axis, planar normal -->
      <axis2 xyz="0 1 0"/>    <!-- universal only, in the link2 joint frame -->
    </loop_joint>
    <actuator joint="P1"/>

Tree joints may be revolute, continuous, prismatic or fixed (and ``mimic`` them; a ``<mimic>``
on a fixed joint, which has no coordinate, is ignored with a warning, as urdfdom does). URDF
``planar`` and ``floating`` joints are refused: Pinocchio ignores a planar joint's axis, and a
floating base has no place in a mechanism fixed to its base. Every check raises
:class:`~urdfscrew.errors.ModelError` naming the file, the element and what is accepted.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from .urdf_tree import check_link_count, check_tree, choose_ends, listed

TREE_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")
LOOP_JOINT_TYPES = (
    "revolute", "continuous", "prismatic", "cylindrical", "universal", "spherical", "planar",
    "fixed",
)
_AXIS_NEEDED = ("revolute", "continuous", "prismatic", "cylindrical", "universal", "planar")
#: Largest coordinate accepted in xyz/rpy/axis attributes (model units).
MAX_COORDINATE = 1e9
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NON_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)


@dataclass(frozen=True)
class JointSpec:
    """A tree joint of the URDF.

    Attributes:
        name, type, parent, child: as in the URDF.
        xyz, rpy: the joint origin in the parent link frame (length units, radians).
        axis: unit axis in the joint frame (``(1, 0, 0)`` where URDF omits it).
        mimic: ``(joint, multiplier, offset)`` if the joint mimics another, else None.
    """

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    mimic: tuple[str, float, float] | None = None


@dataclass(frozen=True)
class LoopJointSpec:
    """A joint closing a loop between two links (``<loop_joint>``).

    Attributes:
        name, type: the joint's name and one of :data:`LOOP_JOINT_TYPES`.
        link1, xyz1, rpy1: the link holding the first joint frame, and that frame's origin.
        link2, xyz2, rpy2: the same for the second frame.
        axis: unit axis (revolute, continuous, prismatic, cylindrical; universal's first axis;
            planar normal) in the link1 joint frame, or None.
        axis2: universal only: unit second axis in the link2 joint frame, or None.
    """

    name: str
    type: str
    link1: str
    xyz1: tuple[float, float, float]
    rpy1: tuple[float, float, float]
    link2: str
    xyz2: tuple[float, float, float]
    rpy2: tuple[float, float, float]
    axis: tuple[float, float, float] | None = None
    axis2: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class MechanismDescription:
    """A validated mechanism description.

    Attributes:
        source: the file or model name it was read from (for messages).
        urdf: the URDF text (xacro rendered), including the extension elements.
        links: link names in file order; ``root`` is the tree's root link.
        joints: the tree joints.
        base, platform: link names (platform None for a pure linkage).
        loop_joints: the loop joints.
        actuators: joint names from ``<actuator>`` elements.
        args: the xacro arguments used (recorded only).
        reader: the reader that produced it (a name in :data:`urdfscrew.formats.registry.READERS`).
        model: a Pinocchio model the reader built itself (formats that are not URDF), else
            None (the model is built from ``urdf``).
        drawn_q: the configuration the file draws (Pinocchio q), or None for neutral: the
            start of mounting.
        warnings: what the reader noticed and the user should know (one line each).
        drawn_assembled: False when the format draws its mechanisms unassembled (closure
            errors of order 1 at ``drawn_q``): the default assembly then mounts it
            (:mod:`urdfscrew.closure.mounting`) instead of a local Newton solve.
        path: the model file it was read from (its folder holds relative mesh files), or
            None (a text without a file).
        packages: the user's ROS package mappings ``(name, folder)`` it was read with (for
            ``package://`` mesh files).
        platform_default: True when neither the caller nor the file named the platform: it
            is the default leaf (:func:`urdfscrew.formats.urdf_tree.choose_ends`), which
            :func:`urdfscrew.mechanism.loading.load` gives up for a linkage when the file's
            actuators are not all in its limbs.
    """

    source: str
    urdf: str
    links: tuple[str, ...]
    root: str
    joints: tuple[JointSpec, ...]
    base: str
    platform: str | None
    loop_joints: tuple[LoopJointSpec, ...] = ()
    actuators: tuple[str, ...] = ()
    args: dict[str, str] = field(default_factory=dict)
    reader: str = "urdfscrew"
    model: object | None = None
    drawn_q: tuple[float, ...] | None = None
    warnings: tuple[str, ...] = ()
    drawn_assembled: bool = True
    path: str | None = None
    packages: tuple[tuple[str, str], ...] = ()
    platform_default: bool = False

    def joint(self, name: str) -> JointSpec:
        """The tree joint called ``name``."""
        for j in self.joints:
            if j.name == name:
                return j
        raise ModelError(f"no tree joint named '{name}'", self.source)


def number_text(x: float) -> str:
    """A number as URDF text that reads back exactly (``repr`` of the float; 0 as "0")."""
    return repr(float(x)) if x != 0 else "0"


def vector_text(values) -> str:
    """Numbers as a space-separated URDF attribute (``xyz``, ``rpy``, ``axis``), exact."""
    return " ".join(number_text(x) for x in values)


def parse_numbers(text: str | None, n: int, what: str, src: str, default=None
                  ) -> tuple[float, ...]:
    """``n`` plain, finite decimal numbers from an attribute's text, as urdfdom reads them.

    ``what`` names the attribute in the error, ``src`` the file; ``default`` is returned for a
    missing attribute (None: it is required). Raises :class:`ModelError` otherwise.
    """
    if text is None:
        if default is None:
            raise ModelError(f"{what} is missing; expected {n} numbers", src)
        return tuple(default)
    parts = text.split()
    # Plain decimal numbers only, as urdfdom reads them: Python's float() would also take
    # "1_000", non-ASCII digits or "0x1p3", which Pinocchio refuses or reads differently.
    if not all(_NUMBER.fullmatch(p) or _NON_FINITE.fullmatch(p) for p in parts):
        raise ModelError(f"{what}='{text}' is not {n} numbers", src)
    vals = tuple(float(p) for p in parts)
    if len(vals) != n:
        raise ModelError(f"{what}='{text}' must have {n} numbers, has {len(vals)}", src)
    if not all(math.isfinite(v) for v in vals):
        raise ModelError(f"{what}='{text}' must be finite (no NaN or inf)", src)
    if any(abs(v) > MAX_COORDINATE for v in vals):
        raise ModelError(f"{what}='{text}' is out of range (|value| <= {MAX_COORDINATE:g})", src)
    return vals


def parse_unit_axis(text: str | None, what: str, src: str, default=None
                    ) -> tuple[float, float, float]:
    """A direction from an ``xyz`` attribute, normalised to unit length (not a zero vector)."""
    v = np.array(parse_numbers(text, 3, what, src, default))
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise ModelError(f"{what}='{text}' is a zero vector; give a non-zero direction", src)
    return tuple(float(x) for x in v / n)


def parse_origin(el: ET.Element | None, what: str, src: str
                 ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``(xyz, rpy)`` of an ``<origin>`` element (zeros where it or an attribute is missing)."""
    if el is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    xyz = parse_numbers(el.get("xyz"), 3, f"{what} xyz", src, (0.0, 0.0, 0.0))
    rpy = parse_numbers(el.get("rpy"), 3, f"{what} rpy", src, (0.0, 0.0, 0.0))
    return xyz, rpy


def parse_xml(text: str | bytes, src: str) -> ET.Element:
    """Parse URDF text; the root must be ``<robot>``."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError:
            raise ModelError("not a text file (it is not UTF-8); expected URDF XML", src) from None
    if not text.strip():
        raise ModelError("the file is empty; expected URDF XML with a <robot> root", src)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ModelError(f"malformed XML: {exc}", src) from None
    if root.tag != "robot":
        raise ModelError(f"the root element is <{root.tag}>; expected <robot>", src)
    return root


#: Tree joint types refused with a reason (and what to write instead).
_REFUSED_TREE_TYPES = {
    "planar": "URDF planar joints are not supported (Pinocchio ignores their axis); write two"
              " prismatic joints and a revolute joint, or use a planar <loop_joint>",
    "floating": "floating joints are not supported inside the tree (a mechanism is fixed to its"
                " base); one is accepted only as the single joint of the root link (a free-flyer"
                " base, dropped with a warning): remove it or use a fixed joint",
}


def _name_and_type(el: ET.Element, names: set[str], duplicate: str, types: Sequence[str],
                   src: str, refused: Mapping[str, str] | None = None) -> tuple[str, str]:
    """The name (new: added to ``names``) and type of a ``<joint>`` or ``<loop_joint>``.

    Raises:
        ModelError: no name, a name used before (``duplicate`` formatted with it), no type, a
            type in ``refused`` (with its reason), or a type not in ``types``.
    """
    tag = el.tag
    name = el.get("name")
    if not name:
        raise ModelError(f"a <{tag}> has no name attribute", src)
    if name in names:
        raise ModelError(duplicate.format(name), src)
    names.add(name)
    kind = el.get("type")
    if kind is None:
        raise ModelError(f"{tag} '{name}' has no type attribute; expected one of "
                         + ", ".join(types), src)
    if refused and kind in refused:
        raise ModelError(f"{tag} '{name}': {refused[kind]}", src)
    if kind not in types:
        raise ModelError(f"{tag} '{name}' has type '{kind}'; expected one of "
                         + ", ".join(types), src)
    return name, kind


def _tree_joints(root: ET.Element, links: Mapping[str, None], src: str
                 ) -> tuple[list[JointSpec], list[str]]:
    """The tree joints, and a warning for each ``<mimic>`` ignored on a fixed joint."""
    joints: list[JointSpec] = []
    ignored: list[str] = []
    names: set[str] = set()
    for el in root.findall("joint"):
        name, jtype = _name_and_type(el, names, "duplicate joint name '{}'", TREE_JOINT_TYPES,
                                     src, _REFUSED_TREE_TYPES)
        parent, child = el.find("parent"), el.find("child")
        if parent is None or child is None or not parent.get("link") or not child.get("link"):
            raise ModelError(f"joint '{name}' needs <parent link=...> and <child link=...>", src)
        p, c = parent.get("link"), child.get("link")
        for role, link in (("parent", p), ("child", c)):
            if link not in links:
                raise ModelError(f"joint '{name}': {role} link '{link}' does not exist; links"
                                 " are: " + listed(list(links)), src)
        xyz, rpy = parse_origin(el.find("origin"), f"joint '{name}' origin", src)
        ax = el.find("axis")
        axis = (1.0, 0.0, 0.0)
        if jtype != "fixed":
            if ax is not None and ax.get("xyz") is None:
                # urdfdom reads <axis/> without xyz as the zero vector (not the default 1 0 0)
                raise ModelError(f"joint '{name}': <axis> has no xyz attribute; write"
                                 " <axis xyz=\"x y z\"/> (or omit <axis> for the URDF default"
                                 " 1 0 0)", src)
            axis = parse_unit_axis(None if ax is None else ax.get("xyz"), f"joint '{name}' axis",
                                   src, (1.0, 0.0, 0.0))
        mimic = None
        mel = el.find("mimic")
        if mel is not None and jtype == "fixed":  # no coordinate to set: urdfdom ignores it
            ignored.append(name)
        elif mel is not None:
            mult, off = (parse_numbers(mel.get(a), 1, f"joint '{name}' mimic {a}", src, (d,))[0]
                         for a, d in (("multiplier", 1.0), ("offset", 0.0)))
            mimic = (mel.get("joint") or "", mult, off)
        lim = el.find("limit")  # bounds that urdfdom reads as plain numbers (its default: 0)
        lo, hi = ("0" if lim is None else lim.get(k, "0").strip() for k in ("lower", "upper"))
        if _NUMBER.fullmatch(lo) and _NUMBER.fullmatch(hi) and float(lo) > float(hi):
            raise ModelError(f"joint '{name}': <limit> lower {lo} > upper {hi}; expected lower"
                             " <= upper", src)
        joints.append(JointSpec(name, jtype, p, c, xyz, rpy, axis, mimic))
    if not ignored:
        return joints, []
    many = len(ignored) > 1
    return joints, [("the <mimic> elements of fixed joints " if many else
                     "the <mimic> element of fixed joint ")
                    + listed([f"'{n}'" for n in ignored])
                    + (" are" if many else " is") + " ignored (a fixed joint has no coordinate)"]


def _loop_joints(root: ET.Element, links: Mapping[str, None], tree_names: set[str], src: str):
    out: list[LoopJointSpec] = []
    names = set(tree_names)
    for el in root.findall("loop_joint"):
        name, ltype = _name_and_type(el, names,
                                     "loop_joint name '{}' is already used by another joint",
                                     LOOP_JOINT_TYPES, src)
        frames = []
        for tag in ("link1", "link2"):
            fe = el.find(tag)
            if fe is None or not fe.get("link"):
                raise ModelError(f"loop_joint '{name}' needs <{tag} link=... xyz=... rpy=...>",
                                 src)
            link = fe.get("link")
            if link not in links:
                raise ModelError(f"loop_joint '{name}': {tag} link '{link}' does not exist;"
                                 " links are: " + listed(list(links)), src)
            frames.append((link, *parse_origin(fe, f"loop_joint '{name}' {tag}", src)))
        if frames[0][0] == frames[1][0]:
            raise ModelError(f"loop_joint '{name}' joins link '{frames[0][0]}' to itself", src)
        axis = axis2 = None
        ax = el.find("axis")
        if ltype in _AXIS_NEEDED:
            if ax is None:
                raise ModelError(f"loop_joint '{name}' of type {ltype} needs <axis xyz=...>", src)
            axis = parse_unit_axis(ax.get("xyz"), f"loop_joint '{name}' axis", src)
        if ltype == "universal":
            ax2 = el.find("axis2")
            if ax2 is None:
                raise ModelError(f"loop_joint '{name}' of type universal needs <axis2 xyz=...>",
                                 src)
            axis2 = parse_unit_axis(ax2.get("xyz"), f"loop_joint '{name}' axis2", src)
        (l1, x1, r1), (l2, x2, r2) = frames
        out.append(LoopJointSpec(name, ltype, l1, x1, r1, l2, x2, r2, axis, axis2))
    return out


def read_description(text: str | bytes, source: str, args: dict[str, str] | None = None,
                     platform: str | None = None, base: str | None = None
                     ) -> MechanismDescription:
    """Validate URDF text with the mechanism extensions.

    Args:
        text: the URDF (already xacro-rendered).
        source: the file or model name, for messages.
        args: the xacro arguments used (recorded only).
        platform: the platform link, overriding ``<mechanism platform=...>``; without either
            (and without a ``<mechanism>`` element) the leaf link with the most movable joints
            above it, with a warning naming it.
        base: the base link, overriding ``<mechanism base=...>`` (default: the tree root). It
            must be the root or a link fixed to it (see :func:`choose_ends`).

    Raises:
        ModelError: for every malformed or inconsistent element.
        UsageError: a ``platform`` or ``base`` given here that is not a link, or the same link.
    """
    root = parse_xml(text, source)
    dropped, drop_warning = _drop_floating_root(root)
    links: list[str] = []
    known: dict[str, None] = {}  # the link names in file order (for the messages)
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            raise ModelError("a <link> has no name attribute", source)
        if name in known:
            raise ModelError(f"duplicate link name '{name}'", source)
        links.append(name)
        known[name] = None
    if not links:
        raise ModelError("the robot has no <link>", source)
    check_link_count(len(links), source)
    joints, mimic_warnings = _tree_joints(root, known, source)
    tree_root = check_tree(links, joints, source)
    loops = _loop_joints(root, known, {j.name for j in joints}, source)
    mechs = root.findall("mechanism")
    if len(mechs) > 1:
        raise ModelError("more than one <mechanism> element", source)
    file_ends = None
    if mechs:
        file_ends = (mechs[0].get("base") or None, mechs[0].get("platform") or None)
    if dropped is not None:  # the dropped world link named as base: the new root
        base = None if base == dropped else base
        if file_ends is not None and file_ends[0] == dropped:
            file_ends = (None, file_ends[1])
    base, plat, warnings = choose_ends(links, joints, tree_root, file_ends, base, platform,
                                       source)
    if drop_warning:
        warnings = (drop_warning, *warnings)
    warnings = (*warnings, *mimic_warnings)
    movable = {j.name for j in joints if j.type != "fixed" and j.mimic is None}
    acts = []
    for el in root.findall("actuator"):
        jn = el.get("joint")
        if not jn:
            raise ModelError("an <actuator> has no joint attribute; write <actuator joint=NAME/>",
                             source)
        if jn not in movable:
            names = [j.name for j in joints if j.name in movable]
            raise ModelError(f"<actuator joint='{jn}'>: expected a movable, non-mimic tree joint"
                             " (revolute, continuous or prismatic): "
                             + (listed(names) or "the model has none"), source)
        if jn in acts:
            raise ModelError(f"<actuator joint='{jn}'> is listed twice", source)
        acts.append(jn)
    text_str = text.decode("utf-8") if isinstance(text, bytes) else text
    if dropped is not None:
        text_str = ET.tostring(root, encoding="unicode")
    return MechanismDescription(source, text_str, tuple(links), tree_root, tuple(joints), base,
                                plat, tuple(loops), tuple(acts), dict(args or {}),
                                warnings=warnings,
                                platform_default=(platform is None and file_ends is None
                                                  and plat is not None))


def _drop_floating_root(root: ET.Element) -> tuple[str | None, str | None]:
    """Remove a free-flyer base: a floating joint that is the single joint of the root link.

    A legged robot's URDF often starts ``world -floating- pelvis``: the six freedoms of the
    floating joint move the whole robot, which is no motion of the mechanism (every relative
    motion is the same with the pelvis held). The joint and the root link are removed from
    ``root`` (in place), so the child becomes the root and the base: the mechanism is analysed
    relative to it. Anything else (several floating joints, a root with other joints, a root
    that a loop joint or a second joint uses) is left for the tree checks to refuse.

    Returns:
        ``(dropped root link, warning)``, or ``(None, None)``.
    """
    joints = root.findall("joint")
    floating = [el for el in joints if el.get("type") == "floating"]
    if len(floating) != 1:
        return None, None
    el = floating[0]
    ends = [el.find(t) for t in ("parent", "child")]
    if any(e is None or not e.get("link") for e in ends):
        return None, None
    p, c = (e.get("link") for e in ends)
    used = [j for j in joints if j is not el and any(
        (e := j.find(t)) is not None and e.get("link") == p for t in ("parent", "child"))]
    used += [lj for lj in root.findall("loop_joint") if any(
        (e := lj.find(t)) is not None and e.get("link") == p for t in ("link1", "link2"))]
    link_el = [ln for ln in root.findall("link") if ln.get("name") == p]
    if used or len(link_el) != 1 or p == c:
        return None, None
    root.remove(el)
    root.remove(link_el[0])
    return p, (f"the floating joint '{el.get('name')}' ({p} -> {c}) is a free-flyer base: it"
               f" and '{p}' are dropped, and the mechanism is analysed relative to '{c}' (the"
               " base; a free flyer moves the whole robot, no motion of the mechanism)")
