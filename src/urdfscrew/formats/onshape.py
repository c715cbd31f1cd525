"""The onshape-to-robot reader: closing frame pairs in an URDF tree.

onshape-to-robot (Rhoban) exports a CAD assembly as an URDF tree; a mate named
``closing_<name>`` that would close a loop becomes two frames instead, the links
``closing_<name>_1`` and ``closing_<name>_2``, each on a fixed joint (``closing_<name>_1_frame``)
of the bodies the mate joined. Its MuJoCo export closes each pair with a ``<connect>`` (a
point constraint), as PlaCo's examples (planar-2dof, orbita, spm) do; so by default each pair is
a ``spherical`` loop joint named ``closing_<name>`` (the frames' origins coincide), and with
``--closing frame`` a ``fixed`` one (the frames coincide).

The tree carries no actuators (give ``--actuators``). The result is the same URDF with
``<loop_joint>`` elements (the urdfscrew format), read by
:func:`urdfscrew.formats.mechanism_format.read_description`.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from ..errors import ModelError
from .mechanism_format import MechanismDescription, parse_xml
from .models import ModelSource
from .translation import read_translated

READER_NAME = "onshape-to-robot"
_CLOSING = re.compile(r"closing_(.+)_([12])")
_LINK_NAME = re.compile(r"<link\s[^>]*name\s*=\s*[\"']closing_[^\"']+_[12][\"']")


def accepts_onshape(source: ModelSource, text: str, options) -> bool:
    """An URDF with ``closing_<name>_1``/``_2`` links and no ``<loop_joint>``."""
    return (re.search(r"<robot[\s>]", text) is not None and _LINK_NAME.search(text) is not None
            and re.search(r"<loop_joint[\s>]", text) is None)


def closing_pairs(links: list[str]) -> tuple[dict[str, tuple[str, str]], list[str]]:
    """The closing pairs ``name -> (closing_<name>_1, closing_<name>_2)`` and lone frames."""
    halves: dict[str, dict[str, str]] = {}
    for ln in links:
        m = _CLOSING.fullmatch(ln)
        if m:
            halves.setdefault(m.group(1), {})[m.group(2)] = ln
    pairs = {n: (h["1"], h["2"]) for n, h in halves.items() if len(h) == 2}
    lone = [ln for n, h in halves.items() if len(h) == 1 for ln in h.values()]
    return pairs, lone


def _body_of(root: ET.Element) -> dict[str, str]:
    """Link -> the link it is welded to by fixed joints up the tree (its rigid body's top)."""
    parent: dict[str, tuple[str, str]] = {}
    for j in root.findall("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is not None and c is not None:
            parent[c.get("link")] = (p.get("link"), j.get("type"))
    out = {}
    for el in root.findall("link"):
        ln = el.get("name")
        top, seen = ln, set()
        while top in parent and parent[top][1] == "fixed" and top not in seen:
            seen.add(top)
            top = parent[top][0]
        out[ln] = top
    return out


def read_onshape(source: ModelSource, text: str, options) -> MechanismDescription:
    """Read an onshape-to-robot URDF (module docstring).

    A closing frame without its partner is left unclosed, with a warning.

    Raises:
        ModelError: a pair on one rigid body, or a closure named like a joint.
    """
    root = parse_xml(text, source.name)
    links = [el.get("name") for el in root.findall("link") if el.get("name")]
    pairs, lone = closing_pairs(links)
    warnings = []
    if lone:
        warnings.append("closing frames without a partner are not closed: " + ", ".join(
            f"{ln} (no {_partner(ln)})" for ln in lone))
    body = _body_of(root)
    names = {j.get("name") for j in root.findall("joint")}
    kind = "spherical" if options.closing == "point" else "fixed"
    for name, (a, b) in sorted(pairs.items()):
        if body[a] == body[b]:
            raise ModelError(f"closing frames '{a}' and '{b}' are on the same rigid body"
                             f" ('{body[a]}'); they cannot close a loop", source.name)
        ljname = f"closing_{name}"
        if ljname in names:
            raise ModelError(f"closure name '{ljname}' is already a joint name", source.name)
        lj = ET.SubElement(root, "loop_joint", name=ljname, type=kind)
        ET.SubElement(lj, "link1", link=a, xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(lj, "link2", link=b, xyz="0 0 0", rpy="0 0 0")
    urdf = ET.tostring(root, encoding="unicode")
    return read_translated(urdf, source, options, READER_NAME, tuple(warnings))


def _partner(link: str) -> str:
    m = _CLOSING.fullmatch(link)
    return f"closing_{m.group(1)}_{'2' if m.group(2) == '1' else '1'}"
