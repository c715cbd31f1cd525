"""The URDF+ reader (Chignoli, Slotine, Wensing, Kim, arXiv 2411.19753).

URDF+ is a URDF tree plus two top-level elements (the parser is mit_urdfdom)::

    <loop name="L" type="revolute">            <!-- revolute continuous prismatic fixed planar -->
      <predecessor link="A"><origin xyz="..." rpy="..."/></predecessor>
      <successor link="B"><origin xyz="..." rpy="..."/></successor>
      <axis xyz="0 0 1"/>                        <!-- in the loop-joint frame; default 1 0 0 -->
    </loop>
    <coupling name="C">
      <predecessor link="A"/><successor link="B"/><ratio value="2"/>
    </coupling>

A ``<loop>`` is a joint between a frame fixed in the predecessor link (the ``<origin>`` in
that link's frame; identity when omitted) and a frame fixed in the successor link; the two
frames coincide up to the joint's motion about or along ``<axis>``, as for a URDF joint. It maps
onto a :class:`~urdfscrew.formats.mechanism_format.LoopJointSpec` with ``link1`` = predecessor and
``link2`` = successor, the axis in the predecessor frame (where the two frames coincide, the
axis is the same in both). The Fusion 360 exporter ACDC4Robot writes ``<predecessor name=..>``
and ``<sucessor>``: both are accepted.

A ``<coupling>`` ties joint rates along the tree: with N the links' nearest common ancestor, the
reference implementation (grbda) imposes ``ratio · Σ q̇(N → predecessor) = Σ q̇(N → successor)``
over the movable joints of each path. When each path holds exactly one movable joint this is the
mimic joint ``q_successor = ratio · q_predecessor`` (both zero as drawn), which is how it is read;
other couplings (sums of joints, e.g. belts over several pulleys) are refused.

Every check raises :class:`~urdfscrew.errors.ModelError` naming the element and what is accepted.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from ..errors import ModelError
from .mechanism_format import (
    MechanismDescription,
    parse_numbers,
    parse_origin,
    parse_unit_axis,
    parse_xml,
    read_description,
    vector_text,
)
from .translation import read_translated

#: The loop types URDF+ defines.
URDFPLUS_LOOP_TYPES = ("revolute", "continuous", "prismatic", "fixed", "planar")
_SUCCESSOR_TAGS = ("successor", "sucessor")  # ACDC4Robot misspells it
_HINT = re.compile(r"<\s*(loop|coupling)[\s>/]")


def _top_level(text: str) -> ET.Element | None:
    try:
        root = ET.fromstring(text)
    except ET.ParseError:
        return None
    return root if root.tag == "robot" else None


def accepts(source, text: str, options) -> bool:
    """True for a ``<robot>`` with a top-level ``<loop>`` or ``<coupling>`` element."""
    if not _HINT.search(text):
        return False
    root = _top_level(text)
    return root is not None and (root.find("loop") is not None
                                 or root.find("coupling") is not None)


def _side_link(el: ET.Element, tag: str, links: list[str], src: str) -> tuple[str, ET.Element]:
    """The link a ``<predecessor>``/``<successor>`` child names (``link=``, or ``name=``)."""
    what = f"<{el.tag} name='{el.get('name')}'>"
    found = [c for c in el if c.tag == tag] if tag != "successor" else \
        [c for c in el if c.tag in _SUCCESSOR_TAGS]
    if not found:
        raise ModelError(f"{what} has no <{tag} link=...>", src)
    if len(found) > 1:
        raise ModelError(f"{what} has {len(found)} <{tag}> elements; expected one", src)
    side = found[0]
    link, name = side.get("link"), side.get("name")
    if link and name and link != name:
        raise ModelError(f"{what}: <{side.tag}> names link '{link}' and name '{name}'; give"
                         " one link", src)
    link = link or name
    if not link:
        raise ModelError(f"{what}: <{side.tag}> has no link attribute; write"
                         f" <{tag} link=\"LINK\">", src)
    if link not in links:
        raise ModelError(f"{what}: {tag} link '{link}' does not exist; links are: "
                         + ", ".join(links[:12]) + (" ..." if len(links) > 12 else ""), src)
    return link, side


def _loop(el: ET.Element, links: list[str], names: set[str], src: str) -> ET.Element:
    """The ``<loop_joint>`` element equivalent to a URDF+ ``<loop>``."""
    name = el.get("name")
    if not name:
        raise ModelError("a <loop> has no name attribute", src)
    if name in names:
        raise ModelError(f"<loop name='{name}'>: the name is already used by another joint", src)
    names.add(name)
    kind = el.get("type")
    if kind not in URDFPLUS_LOOP_TYPES:
        got = "has no type attribute" if kind is None else f"has type '{kind}'"
        raise ModelError(f"<loop name='{name}'> {got}; URDF+ loop types are "
                         + ", ".join(URDFPLUS_LOOP_TYPES), src)
    out = ET.Element("loop_joint", {"name": name, "type": kind})
    sides = []
    for tag, role in (("predecessor", "link1"), ("successor", "link2")):
        link, side = _side_link(el, tag, links, src)
        origins = side.findall("origin")
        if len(origins) > 1:
            raise ModelError(f"<loop name='{name}'>: <{side.tag}> has {len(origins)} <origin>"
                             " elements; expected at most one", src)
        xyz, rpy = parse_origin(origins[0] if origins else None,
                           f"<loop name='{name}'> {tag} origin", src)
        ET.SubElement(out, role, {"link": link, "xyz": vector_text(xyz), "rpy": vector_text(rpy)})
        sides.append(link)
    if sides[0] == sides[1]:
        raise ModelError(f"<loop name='{name}'> joins link '{sides[0]}' to itself", src)
    if kind != "fixed":
        ax = el.find("axis")
        if ax is not None and ax.get("xyz") is None:
            raise ModelError(f"<loop name='{name}'>: <axis> has no xyz attribute; write"
                             " <axis xyz=\"x y z\"/> (or omit <axis> for the default 1 0 0)", src)
        axis = parse_unit_axis(None if ax is None else ax.get("xyz"), f"<loop name='{name}'> axis",
                          src, (1.0, 0.0, 0.0))
        ET.SubElement(out, "axis", {"xyz": vector_text(axis)})
    return out


def _path_joints(link: str, ancestor: str, parent_of: dict[str, ET.Element]) -> list[str]:
    """Movable joints from ``ancestor`` down to ``link`` (tree joint elements by child)."""
    out = []
    while link != ancestor:
        j = parent_of[link]
        if j.get("type") != "fixed":
            out.append(j.get("name"))
        link = j.find("parent").get("link")
    return out


def _ancestors(link: str, parent_of: dict[str, ET.Element]) -> list[str]:
    chain = [link]
    while chain[-1] in parent_of and len(chain) <= len(parent_of) + 1:
        chain.append(parent_of[chain[-1]].find("parent").get("link"))
    return chain


def _coupling(el: ET.Element, links: list[str], joints: dict[str, ET.Element],
              names: set[str], src: str) -> tuple[str, str, float]:
    """``(successor joint, predecessor joint, ratio)`` of a ``<coupling>``."""
    name = el.get("name")
    if not name:
        raise ModelError("a <coupling> has no name attribute", src)
    if name in names:
        raise ModelError(f"<coupling name='{name}'>: the name is already used", src)
    names.add(name)
    pred, _ = _side_link(el, "predecessor", links, src)
    succ, _ = _side_link(el, "successor", links, src)
    ratio_el = el.find("ratio")
    if ratio_el is None or ratio_el.get("value") is None:
        raise ModelError(f"<coupling name='{name}'> needs <ratio value=\"NUMBER\"/>", src)
    ratio = parse_numbers(ratio_el.get("value"), 1, f"<coupling name='{name}'> ratio", src)[0]
    parent_of = {j.find("child").get("link"): j for j in joints.values()}
    up_pred, up_succ = _ancestors(pred, parent_of), _ancestors(succ, parent_of)
    nca = next((ln for ln in up_pred if ln in up_succ), None)
    if nca is None:  # pragma: no cover - read_description checked the tree first
        raise ModelError(f"<coupling name='{name}'>: links '{pred}' and '{succ}' are not in"
                         " one tree", src)
    jp = _path_joints(pred, nca, parent_of)
    js = _path_joints(succ, nca, parent_of)
    if len(jp) != 1 or len(js) != 1:
        joints = f"{len(jp)} movable joint" + ("" if len(jp) == 1 else "s")
        raise ModelError(
            f"<coupling name='{name}'> couples {joints} on the predecessor side and {len(js)}"
            f" on the successor side (from their common ancestor '{nca}'); only one joint on"
            " each side maps onto a mimic joint", src)
    return js[0], jp[0], ratio


def read(source, text: str, options) -> MechanismDescription:
    """Read a URDF+ file into a mechanism description (``reader="urdfplus"``).

    Raises:
        ModelError: malformed or inconsistent ``<loop>``/``<coupling>`` elements, and every
            error of the URDF tree (:func:`~urdfscrew.formats.mechanism_format.read_description`).
    """
    src = source.name
    root = parse_xml(text, src)
    links = [el.get("name") for el in root.findall("link") if el.get("name")]
    tree = {el.get("name"): el for el in root.findall("joint") if el.get("name")}
    # The tree alone first, so that its errors come in the urdfscrew reader's words.
    bare = ET.fromstring(text)
    for el in bare.findall("loop") + bare.findall("coupling"):
        bare.remove(el)
    platform = options.platform if options.platform is not None else source.platform
    read_description(ET.tostring(bare, encoding="unicode"), src, dict(options.args),
                     platform=platform, base=options.base)
    names = set(tree) | {el.get("name") for el in root.findall("loop_joint")}
    loops = [_loop(el, links, names, src) for el in root.findall("loop")]
    mimics: dict[str, tuple[str, float]] = {}
    for el in root.findall("coupling"):
        follower, leader, ratio = _coupling(el, links, tree, names, src)
        if follower in mimics or tree[follower].find("mimic") is not None:
            raise ModelError(f"<coupling name='{el.get('name')}'>: joint '{follower}' is"
                             " already coupled to another joint", src)
        mimics[follower] = (leader, ratio)
    for el in root.findall("loop") + root.findall("coupling"):
        root.remove(el)
    root.extend(loops)
    for follower, (leader, ratio) in mimics.items():
        ET.SubElement(tree[follower], "mimic",
                      {"joint": leader, "multiplier": repr(ratio), "offset": "0"})
    return read_translated(ET.tostring(root, encoding="unicode"), source, options, "urdfplus")
