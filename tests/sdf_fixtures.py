"""Test mechanisms written as SDFormat, from their own geometry (no urdfscrew code).

- :func:`sdf_from_urdf` writes a urdfscrew-format URDF assembled at q = 0 (the bundled models)
  as an SDF model: forward kinematics at q = 0 give every link's frame; the SDF link frames are
  those turned and shifted by :data:`OFFSET` (the root's excepted, so that both files express
  results in one frame), so every joint ``<pose>`` (in its child's frame) is a real transform;
  tree joints become SDF joints (axes in the joint frame), loop joints SDF joints closing the
  loops (revolute, ball, universal, fixed), their frames the loop joints' second frames.
- :func:`mech_sdf` writes a :class:`reader_fixtures.Mech` (assembled geometry) as SDF, with
  options for the SDF features under test: joints written child-to-parent, links in nested
  models, poses ``relative_to`` other frames (SDF 1.9), ``<frame>`` elements, a world joint.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from reader_fixtures import Mech, rpy_of
from urdf_builders import rpy_matrix

INERTIAL = ("<inertial><mass>0.001</mass><inertia><ixx>1e-6</ixx><iyy>1e-6</iyy><izz>1e-6"
            "</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>")


def tf(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rpy_matrix(*rpy)
    t[:3, 3] = xyz
    return t


#: Where each SDF link frame sits in the link's own (URDF or joint) frame.
OFFSET = tf((0.03, -0.02, 0.05), (0.4, -0.3, 1.1))


def pose(t: np.ndarray, relative_to: str | None = None) -> str:
    """An SDF ``<pose>`` element of a 4x4 transform."""
    attr = f' relative_to="{relative_to}"' if relative_to else ""
    vals = [*t[:3, 3], *rpy_of(t[:3, :3])]
    return f"<pose{attr}>" + " ".join(repr(float(v)) for v in vals) + "</pose>"


def xyz(v) -> str:
    return " ".join(repr(float(x)) for x in v)


def _vec(text, default=(0.0, 0.0, 0.0)) -> np.ndarray:
    return np.array([float(v) for v in text.split()]) if text else np.array(default, float)


def _origin(el) -> np.ndarray:
    if el is None:
        return np.eye(4)
    return tf(_vec(el.get("xyz")), _vec(el.get("rpy")))


def _joint(name, kind, parent, child, pose_text, axes=()) -> str:
    body = f"<parent>{parent}</parent><child>{child}</child>{pose_text}"
    for tag, a in zip(("axis", "axis2"), axes, strict=False):
        body += f"<{tag}><xyz>{xyz(a)}</xyz></{tag}>"
    return f'<joint name="{name}" type="{kind}">{body}</joint>'


def sdf_from_urdf(text: str, version: str = "1.9") -> str:
    """The urdfscrew-format URDF (assembled at q = 0) as an SDF model (module docstring)."""
    root = ET.fromstring(text)
    links = [el.get("name") for el in root.findall("link")]
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}
    world: dict[str, np.ndarray] = {}

    def frame(link):
        if link not in world:
            j = by_child.get(link)
            world[link] = np.eye(4) if j is None else frame(j.find("parent").get("link")) @ \
                _origin(j.find("origin"))
        return world[link]

    tree_root = next(ln for ln in links if ln not in by_child)
    sdf_frame = {ln: frame(ln) if ln == tree_root else frame(ln) @ OFFSET for ln in links}
    # the root first: it is the canonical link
    parts = [f'<link name="{ln}">{pose(sdf_frame[ln])}{INERTIAL}</link>'
             for ln in [tree_root] + [x for x in links if x != tree_root]]
    for j in root.findall("joint"):
        p, c, kind = j.find("parent").get("link"), j.find("child").get("link"), j.get("type")
        jf = frame(c)
        in_child = np.linalg.inv(sdf_frame[c]) @ jf
        axes = [] if kind == "fixed" else [_vec(j.find("axis").get("xyz"), (1, 0, 0))]
        parts.append(_joint(j.get("name"), kind, p, c, pose(in_child), axes))
    kinds = {"revolute": "revolute", "continuous": "continuous", "prismatic": "prismatic",
             "spherical": "ball", "universal": "universal", "fixed": "fixed"}
    for lj in root.findall("loop_joint"):
        l1, l2 = lj.find("link1"), lj.find("link2")
        f1 = frame(l1.get("link")) @ tf(_vec(l1.get("xyz")), _vec(l1.get("rpy")))
        f2 = frame(l2.get("link")) @ tf(_vec(l2.get("xyz")), _vec(l2.get("rpy")))
        in_child = np.linalg.inv(sdf_frame[l2.get("link")]) @ f2
        axes = []
        if lj.find("axis") is not None:   # in F1; the SDF joint frame is F2
            axes.append(f2[:3, :3].T @ f1[:3, :3] @ _vec(lj.find("axis").get("xyz")))
        if lj.find("axis2") is not None:  # already in F2
            axes.append(_vec(lj.find("axis2").get("xyz")))
        parts.append(_joint(lj.get("name"), kinds[lj.get("type")], l1.get("link"),
                            l2.get("link"), pose(in_child), axes))
    return (f'<?xml version="1.0"?>\n<sdf version="{version}"><model name="{root.get("name")}">'
            + "".join(parts) + "</model></sdf>\n")


def mech_sdf(m: Mech, *, swap=(), nested: dict[str, tuple[list[str], np.ndarray]] | None = None,
             relative: bool = False, world: bool = False, version: str = "1.9") -> str:
    """A :class:`Mech` (at its assembled geometry) as SDF.

    Args:
        swap: joints written with parent and child exchanged (the tree must reverse them).
        nested: model name -> (its links, its pose in the top model frame): those links are
            written in a nested ``<model>`` (poses in its frame), and the joints between two of
            them inside it; the others name them ``model::link``.
        relative: link poses ``relative_to`` their tree parent, joint poses ``relative_to``
            ``__model__``, axes ``expressed_in`` ``__model__``, closures whose parent is a
            ``<frame>`` attached to it.
        world: a fixed joint from ``world`` to the base.
    """
    nested = nested or {}
    home = {ln: name for name, (lns, _) in nested.items() for ln in lns}
    frame_of = {ln: m.link_frame(ln) @ OFFSET for ln in m.links}
    parent_of = {j.child: j.parent for j in m.joints}

    def ref(ln, scope=None):
        """A link's name as written in ``scope`` (None: the top model)."""
        return ln if home.get(ln) == scope else (f"{home[ln]}::{ln}" if ln in home else ln)

    def link_el(ln, scope):
        t = frame_of[ln]
        if scope is not None:
            t = np.linalg.inv(nested[scope][1]) @ t
            text = pose(t)
        elif relative and ln in parent_of and home.get(parent_of[ln]) is None:
            text = pose(np.linalg.inv(frame_of[parent_of[ln]]) @ frame_of[ln], parent_of[ln])
        else:
            text = pose(t)
        return f'<link name="{ln}">{text}{INERTIAL}</link>'

    bodies: dict[str | None, list[str]] = {None: [], **{n: [] for n in nested}}
    for ln in m.links:
        bodies[home.get(ln)].append(link_el(ln, home.get(ln)))
    frames = []
    joints = [(j.name, {"R": "revolute", "S": "ball", "fixed": "fixed"}[j.kind], j.parent,
               j.child, j.frame, j.kind == "R") for j in m.joints]
    joints += [(c.name, "ball" if c.kind == "point" else "fixed", c.link1, c.link2, c.frame,
                False) for c in m.closures]
    closure_names = {c.name for c in m.closures}
    for name, kind, parent, child, jf, has_axis in joints:
        if name in swap:
            parent, child = child, parent
        scope = home.get(parent) if home.get(parent) == home.get(child) else None
        axis_world = jf[:3, 2]
        if relative and scope is None:
            text = pose(jf, "__model__")
            axes = (f'<axis><xyz expressed_in="__model__">{xyz(axis_world)}</xyz></axis>'
                    if has_axis else "")
        else:
            text = pose(np.linalg.inv(frame_of[child]) @ jf)
            # SDF 1.4: the axis in the model frame; later: in the joint frame
            axes = (f"<axis><xyz>{xyz(axis_world) if version == '1.4' else '0 0 1'}</xyz></axis>"
                    if has_axis else "")
        parent_ref = ref(parent, scope)
        if relative and scope is None and name in closure_names:
            fname = f"{name}_at"
            frames.append(f'<frame name="{fname}" attached_to="{parent_ref}">'
                          + pose(np.linalg.inv(frame_of[parent]) @ jf, parent_ref) + "</frame>")
            parent_ref = fname
        bodies[scope].append(f'<joint name="{name}" type="{kind}"><parent>{parent_ref}</parent>'
                             f"<child>{ref(child, scope)}</child>{text}{axes}</joint>")
    if world:
        bodies[None].append(f'<joint name="to_world" type="fixed"><parent>world</parent>'
                            f"<child>{m.base}</child></joint>")
    inner = "".join(f'<model name="{n}">{pose(nested[n][1])}' + "".join(bodies[n]) + "</model>"
                    for n in nested)
    return (f'<?xml version="1.0"?>\n<sdf version="{version}"><model name="{m.name}">'
            + "".join(bodies[None]) + inner + "".join(frames) + "</model></sdf>\n")
