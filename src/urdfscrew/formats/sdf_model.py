"""An SDFormat model read into links and joints at the drawn configuration.

:func:`read_sdf_model` reads ``<sdf><model>``: its ``<link>``s, ``<joint>``s and ``<frame>``s,
nested ``<model>``s and ``<include>``d ones (names scoped with ``::``, e.g. ``leg::thigh``),
and resolves every pose into the top model's frame (poses ``relative_to`` a frame; SDF ≤ 1.6
defaults: a link in its model's frame, a joint in its child's frame, a nested model in its
parent model's frame; :mod:`urdfscrew.formats.sdf_elements` for poses and joints).

``<include><uri>`` reads local files only: ``model://NAME[/path]`` is the folder ``NAME`` (its
``model.config`` names the SDF file, else ``model.sdf``) in the including file's folder, then
in the folders of ``GZ_SIM_RESOURCE_PATH``, ``SDF_PATH`` and ``GAZEBO_MODEL_PATH``; a plain
relative path is relative to the including file, ``file://`` is absolute. Whatever the URI, the
file read must lie inside the top file's folder or one of those path folders (links resolved);
anything else is refused in one line. ``<name>``, ``<pose>`` and ``<static>`` of the include
override the included model's; ``merge="true"`` merges its content into the including model.

A model marked ``<static>true</static>`` is fixed to the world: its links are part of the base.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .mechanism_format import parse_numbers
from .rigid_transforms import inverse
from .sdf_elements import WORLD, JointScope, SdfJoint, child_text, is_true, parse_pose, read_joint

#: Environment variables naming the folders ``model://`` URIs are looked up in, in order.
MODEL_PATH_VARIABLES = ("GZ_SIM_RESOURCE_PATH", "SDF_PATH", "GAZEBO_MODEL_PATH")
#: Deepest nesting of included files.
MAX_INCLUDE_DEPTH = 32
MODEL_FRAME = "__model__"


@dataclass(frozen=True)
class SdfLink:
    """A link of the model.

    Attributes:
        name: scoped name (``nested::link``).
        frame: shape (4, 4), the link frame in the top model's frame (drawn).
        mass: kg (SDF's default 1 where the link has no ``<inertial>``).
        com: shape (4, 4), the inertia frame in the link frame.
        inertia: ``(ixx, ixy, ixz, iyy, iyz, izz)`` about the centre of mass, in the inertia frame.
        static: True for a link of a ``<static>`` model (fixed to the world).
    """

    name: str
    frame: np.ndarray
    mass: float = 1.0
    com: np.ndarray | None = None
    inertia: tuple[float, ...] = (1.0, 0.0, 0.0, 1.0, 0.0, 1.0)
    static: bool = False


@dataclass(frozen=True)
class BallConstraint:
    """A ``<drake:ball_constraint>``: point P fixed in ``link1`` coincides with Q in ``link2``.

    Attributes:
        name: its name (``ball_constraint<k>`` when unnamed).
        link1, p1, link2, p2: the links and the points in their frames (shape (3,)).
    """

    name: str
    link1: str
    p1: tuple[float, float, float]
    link2: str
    p2: tuple[float, float, float]


@dataclass(frozen=True)
class SdfModel:
    """An SDF model at its drawn configuration, in the top model's frame.

    Attributes:
        name: the top model's name.
        links, joints: every link and joint, nested ones included, in file order.
        canonical: the top model's canonical link (``canonical_link``, else its first link).
        world: shape (4, 4), the world frame in the top model's frame.
        ball_constraints: Drake's ``<drake:ball_constraint>`` closures.
        warnings: what was noticed and not read.
    """

    name: str
    links: tuple[SdfLink, ...]
    joints: tuple[SdfJoint, ...]
    canonical: str
    world: np.ndarray
    ball_constraints: tuple[BallConstraint, ...] = ()
    warnings: tuple[str, ...] = ()


@dataclass(frozen=True)
class _Scope:
    """Where an element is written: its model's prefix, model frame, file and version."""

    prefix: str          # "" for the top model, "leg::" inside model leg
    frame: str           # the node of the model frame (e.g. "leg::__model__")
    model: str           # the model's scoped name, for messages
    folder: Path         # the folder of the file the element is in
    version: tuple[int, int]
    static: bool


@dataclass
class _Node:
    """A frame of the graph: its pose relative to another node (resolved lazily)."""

    scope: _Scope
    relative_to: str | None     # a name written in scope, or None for the default
    default: str | None         # the node the pose is relative to by default (None: root)
    pose: np.ndarray
    attached: Callable[[], str]  # the link (or WORLD) it moves with
    default_ref: str | None = None  # joints: the child's name, written in scope


def _version(root: ET.Element) -> tuple[int, int]:
    text = root.get("version", "")
    try:
        major, minor = text.split(".")[:2]
        return int(major), int(minor)
    except ValueError:
        return 1, 12  # no or unreadable version: today's semantics


def _parse_sdf_file(text: str, what: str, src: str) -> ET.Element:
    """The root ``<sdf>`` element of SDF text."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ModelError(f"{what}malformed XML: {exc}", src) from None
    if root.tag != "sdf":
        raise ModelError(f"{what}the root element is <{root.tag}>; expected <sdf>", src)
    return root


def _one_model(root: ET.Element, what: str, src: str) -> ET.Element:
    models = root.findall("model")
    if root.find("world") is not None and not models:
        raise ModelError(f"{what}the file holds a <world>; urdfscrew reads one <model> (give"
                         " the model's own file, <sdf><model>...</model></sdf>)", src)
    if len(models) != 1:
        raise ModelError(f"{what}expected one <model> under <sdf>, found {len(models)}", src)
    return models[0]


class _Reader:
    """Reads a model tree into the frame graph, then resolves it."""

    def __init__(self, src: str, folder: Path):
        self.src = src
        self.allowed = [folder.resolve()] + _path_folders()
        self.nodes: dict[str, _Node] = {}
        self.links: list[str] = []
        self.joint_els: list[tuple[ET.Element, str, _Scope]] = []
        self.link_els: dict[str, tuple[ET.Element, _Scope]] = {}
        self.balls: list[tuple[ET.Element, _Scope]] = []
        self.warnings: list[str] = []
        self.resolving: list[str] = []
        self.poses: dict[str, np.ndarray] = {}
        self.files: list[Path] = []
        self.children: dict[str, list[tuple[ET.Element, _Scope]]] = {}
        self.top = ""
        self.world = np.eye(4)

    def fail(self, message: str):
        raise ModelError(message, self.src)

    # -- collecting ----------------------------------------------------------------------
    def _add(self, name: str, node: _Node, kind: str) -> None:
        if name in self.nodes:
            if kind == "joint" and node.scope.version < (1, 7) and name in self.link_els:
                return  # SDF < 1.7 lets a joint share its link's name; names mean the link
            self.fail(f"model '{node.scope.model or self.top}': the name '{name}' is used"
                      " twice (links, joints, frames and models share one namespace)")
        self.nodes[name] = node

    def model(self, el: ET.Element, scope: _Scope, pose_el: ET.Element | None) -> None:
        """Collect a model's elements; its own frame node is added by the caller."""
        if el.get("placement_frame"):
            self.fail(f"model '{scope.model}': placement_frame is not read; give the model's"
                      " <pose> instead")
        p = scope.prefix
        for child in el:
            tag = child.tag
            name = child.get("name")
            if tag in ("link", "joint", "frame", "model") and not name:
                self.fail(f"model '{scope.model}': a <{tag}> has no name attribute")
            full = p + (name or "")
            if tag == "link":
                if full in self.link_els:
                    self.fail(f"model '{scope.model or self.top}': two links are called"
                              f" '{name}'")
                self._add(full, _Node(scope, _rel(child), scope.frame, self._pose(
                    child, f"link '{full}'"), lambda full=full: full), tag)
                self.links.append(full)
                self.link_els[full] = (child, scope)
            elif tag == "frame":
                attached = child.get("attached_to") or None
                self._add(full, _Node(scope, _rel(child) or attached, scope.frame, self._pose(
                    child, f"frame '{full}'"), lambda s=scope, a=attached: self.link_of(
                        s, a or MODEL_FRAME)), tag)
            elif tag == "joint":
                if any(j == full for _, j, _ in self.joint_els):
                    self.fail(f"model '{scope.model or self.top}': two joints are called"
                              f" '{name}'")
                self.joint_els.append((child, full, scope))
                ch = child_text(child, "child") or ""
                self._add(full, _Node(scope, _rel(child), None, self._pose(
                    child, f"joint '{full}'"), lambda s=scope, c=ch: self.link_of(s, c), ch),
                    tag)
            elif tag == "model":
                self.nested(child, scope, name, child.find("pose"), child, scope.folder,
                            scope.version)
            elif tag == "include":
                self.include(child, scope)
            elif tag.endswith("}ball_constraint"):
                self.balls.append((child, scope))
            elif tag.endswith("}linear_bushing_rpy"):
                self.warnings.append(f"model '{scope.model or el.get('name')}': a"
                                     " <drake:linear_bushing_rpy> is a force element, not a"
                                     " closure: not read")
            elif tag.endswith("}joint"):
                self.fail(f"model '{scope.model}': <drake:joint name='{name}'> is not read;"
                          " write an SDF <joint>")

    def _pose(self, el: ET.Element, what: str) -> np.ndarray:
        return parse_pose(el.find("pose"), what, self.src)[1]

    def nested(self, el: ET.Element, parent: _Scope, name: str, pose_el: ET.Element | None,
               pose_owner: ET.Element, folder: Path, version: tuple[int, int],
               static: bool | None = None, merge: bool = False) -> None:
        """A nested (or included) model ``name`` inside ``parent``."""
        is_static = parent.static or (is_true(child_text(el, "static")) if static is None
                                      else static)
        if merge:
            prefix, frame = parent.prefix, f"{parent.prefix}_merged__{name}__model__"
        else:
            prefix = f"{parent.prefix}{name}::"
            frame = prefix + MODEL_FRAME
        scope = _Scope(prefix, frame, prefix.rstrip(":") if not merge else parent.model, folder,
                       version, is_static)
        rel, pose = parse_pose(pose_el, f"model '{prefix}{name}'", self.src)
        self._add(frame, _Node(parent, rel, parent.frame, pose,
                               lambda s=scope, e=el: self.canonical(s, e)), "model")
        self.children.setdefault(parent.frame, []).append((el, scope))
        self.model(el, scope, pose_el)

    def include(self, el: ET.Element, parent: _Scope) -> None:
        uri = child_text(el, "uri")
        if uri is None:
            self.fail(f"model '{parent.model}': an <include> has no <uri>")
        if el.find("placement_frame") is not None:
            self.fail(f"<include> of '{uri}': placement_frame is not read; give the <pose>")
        path = self.resolve_uri(uri, parent.folder)
        if path in self.files or len(self.files) >= MAX_INCLUDE_DEPTH:
            self.fail(f"<include> of '{uri}' includes itself (or nests more than"
                      f" {MAX_INCLUDE_DEPTH} files)")
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            self.fail(f"<include> of '{uri}': cannot read {path}: {exc.strerror}")
        except UnicodeDecodeError:
            self.fail(f"<include> of '{uri}': {path} is not UTF-8 text")
        root = _parse_sdf_file(text, f"<include> of '{uri}' ({path}): ", self.src)
        model = _one_model(root, f"<include> of '{uri}' ({path}): ", self.src)
        name = child_text(el, "name") or model.get("name")
        if not name:
            self.fail(f"<include> of '{uri}': the model has no name; give <name>")
        pose_el = el.find("pose") if el.find("pose") is not None else model.find("pose")
        static = child_text(el, "static")
        self.files.append(path)
        self.nested(model, parent, name, pose_el, el, path.parent, _version(root),
                    None if static is None else is_true(static), is_true(el.get("merge")))
        self.files.pop()

    def resolve_uri(self, uri: str, folder: Path) -> Path:
        """The local file an include's URI names, confined to the allowed folders."""
        if uri.startswith("model://"):
            rest = uri[len("model://"):].strip("/")
            if not rest:
                self.fail(f"<include> of '{uri}': no model name after model://")
            bases = [folder, *self.allowed]
        elif uri.startswith("file://"):
            rest, bases = uri[len("file://"):], [Path("/")]
        elif "://" in uri:
            self.fail(f"<include> of '{uri}': only local files are read (model://NAME, a"
                      " relative path or file://); download the model and give its folder in"
                      " GZ_SIM_RESOURCE_PATH")
        else:
            rest, bases = uri, [folder]
        for base in dict.fromkeys(bases):
            cand = (base / rest).resolve()
            if not any(cand.is_relative_to(a) for a in self.allowed):
                continue  # never look outside the folders read, not even at a model.config
            if cand.is_dir():
                cand = _model_file(cand)
            if cand.is_file() and any(cand.is_relative_to(a) for a in self.allowed):
                return cand
        where = ", ".join(str(a) for a in self.allowed)
        self.fail(f"<include> of '{uri}': no such model in the folders read ({where}); set"
                  " GZ_SIM_RESOURCE_PATH (or SDF_PATH) to the folder that holds it")

    # -- resolving -----------------------------------------------------------------------
    def node_name(self, scope: _Scope, ref: str) -> str:
        """The node a name written in ``scope`` refers to."""
        if ref == WORLD:
            return WORLD
        if ref == MODEL_FRAME:
            return scope.frame
        full = scope.prefix + ref
        if full in self.nodes:
            return full
        if full + "::" + MODEL_FRAME in self.nodes:
            return full + "::" + MODEL_FRAME
        shown = [n for n in self.links if n.startswith(scope.prefix)][:12]
        self.fail(f"model '{scope.model or self.top}': no link or frame named '{ref}'; links"
                  " are: " + ", ".join(shown))

    def link_of(self, scope: _Scope, ref: str) -> str:
        """The link (or WORLD) a name written in ``scope`` moves with."""
        name = self.node_name(scope, ref)
        if name == WORLD:
            return WORLD
        if name in self.resolving:
            self.fail(f"frame '{name}' is attached to itself (attached_to cycle)")
        self.resolving.append(name)
        try:
            return self.nodes[name].attached()
        finally:
            self.resolving.pop()

    def canonical(self, scope: _Scope, el: ET.Element) -> str:
        """The link a model frame moves with: its canonical link (WORLD when static)."""
        if scope.static:
            return WORLD
        ref = el.get("canonical_link")
        if ref:
            return self.link_of(scope, ref)
        for child in el:
            if child.tag == "link":
                return scope.prefix + child.get("name")
        for sub_el, sub in self.children.get(scope.frame, []):
            return self.canonical(sub, sub_el)
        self.fail(f"model '{scope.model or self.top}' has no <link>")

    def pose(self, name: str) -> np.ndarray:
        """Shape (4, 4): the node's frame in the top model's frame."""
        if name == WORLD:
            return self.world
        if name in self.poses:
            return self.poses[name]
        node = self.nodes[name]
        if name in self.resolving:
            self.fail(f"the poses of '{name}' are relative to each other in a cycle"
                      " (relative_to)")
        self.resolving.append(name)
        try:
            if node.relative_to is not None:
                base = self.node_name(node.scope, node.relative_to)
            elif node.default_ref is not None:
                base = self.node_name(node.scope, node.default_ref)
            else:
                base = node.default
            out = (self.world if base == WORLD else np.eye(4) if base is None
                   else self.pose(base)) @ node.pose
        finally:
            self.resolving.pop()
        self.poses[name] = out
        return out


def _rel(el: ET.Element) -> str | None:
    """The frame an element's ``<pose>`` names (``relative_to``; ``frame`` before SDF 1.7)."""
    pose = el.find("pose")
    return None if pose is None else (pose.get("relative_to", pose.get("frame")) or None)


def _model_file(folder: Path) -> Path:
    """The SDF file of a model folder: what its ``model.config`` names, else ``model.sdf``."""
    config = folder / "model.config"
    if config.is_file():
        try:
            root = ET.fromstring(config.read_text(encoding="utf-8"))
            names = [e.text.strip() for e in root.findall("sdf") if (e.text or "").strip()]
        except (OSError, UnicodeDecodeError, ET.ParseError):
            names = []
        if names:
            return (folder / names[-1]).resolve()
    return (folder / "model.sdf").resolve()


def _path_folders() -> list[Path]:
    out = []
    for var in MODEL_PATH_VARIABLES:
        for part in os.environ.get(var, "").split(os.pathsep):
            if part and Path(part).is_dir():
                out.append(Path(part).resolve())
    return out


def _inertial(el: ET.Element, name: str, src: str) -> dict:
    inertial = el.find("inertial")
    if inertial is None:
        return {}
    rel, com = parse_pose(inertial.find("pose"), f"link '{name}' <inertial>", src)
    if rel is not None:
        raise ModelError(f"link '{name}' <inertial><pose relative_to='{rel}'>: the inertial"
                         " pose is in the link frame; remove relative_to", src)
    mass = child_text(inertial, "mass")
    out = {"com": com, "mass": 1.0 if mass is None else parse_numbers(
        mass, 1, f"link '{name}' <mass>", src)[0]}
    tensor = inertial.find("inertia")
    if tensor is not None:
        defaults = {"ixx": 1.0, "ixy": 0.0, "ixz": 0.0, "iyy": 1.0, "iyz": 0.0, "izz": 1.0}
        out["inertia"] = tuple(
            defaults[k] if child_text(tensor, k) is None else parse_numbers(
                child_text(tensor, k), 1, f"link '{name}' <{k}>", src)[0] for k in defaults)
    return out


def read_sdf_model(text: str, src: str, folder: Path) -> SdfModel:
    """Read SDF text (``<sdf><model>``) into links and joints in the top model's frame.

    Args:
        text: the SDF file's text.
        src: the file's name, for messages.
        folder: the file's folder (includes are resolved against it, and confined).

    Raises:
        ModelError: malformed XML, no or several models, a ``<world>`` file, a static top
            model, names used twice, unknown frames, relative_to or attached_to cycles,
            includes that cannot be resolved or read, and every joint fault
            (:func:`~urdfscrew.formats.sdf_elements.read_joint`).
    """
    root = _parse_sdf_file(text, "", src)
    el = _one_model(root, "", src)
    name = el.get("name") or "model"
    if is_true(child_text(el, "static")):
        raise ModelError(f"model '{name}' is <static>: nothing in it moves (Gazebo fixes every"
                         " link); set <static>false</static> to analyse its joints", src)
    reader = _Reader(src, folder)
    reader.top = name
    reader.world = inverse(parse_pose(el.find("pose"), f"model '{name}'", src)[1])
    top = _Scope("", MODEL_FRAME, "", folder, _version(root), False)
    reader.nodes[MODEL_FRAME] = _Node(top, None, None, np.eye(4),
                                      lambda: reader.canonical(top, el))
    reader.model(el, top, None)
    if not reader.links:
        raise ModelError(f"model '{name}' has no <link>", src)
    links = []
    for full in reader.links:
        link_el, scope = reader.link_els[full]
        links.append(SdfLink(full, reader.pose(full), static=scope.static,
                             **_inertial(link_el, full, src)))
    joints = []
    for joint_el, full, scope in reader.joint_els:
        joint_scope = JointScope(
            lambda ref, s=scope: reader.link_of(s, ref),
            lambda ref, s=scope: reader.pose(reader.node_name(s, ref)),
            reader.pose(scope.frame), scope.version < (1, 5))
        joints.append(read_joint(joint_el, full, joint_scope, src))
    balls = [_ball(reader, k, b_el, scope) for k, (b_el, scope) in enumerate(reader.balls)]
    return SdfModel(name, tuple(links), tuple(joints), reader.canonical(top, el),
                    reader.world, tuple(balls), tuple(reader.warnings))


def _ball(reader: _Reader, k: int, el: ET.Element, scope: _Scope) -> BallConstraint:
    """A ``<drake:ball_constraint>`` (its children's text, as Drake's SDF parser reads it)."""
    def part(suffix: str) -> str | None:
        found = next((c for c in el if c.tag.endswith("}ball_constraint_" + suffix)), None)
        return None if found is None else (found.text or "").strip() or None

    name = el.get("name") or f"{scope.prefix}ball_constraint{k}"
    what = f"<drake:ball_constraint> '{name}'"
    values = {s: part(s) for s in ("body_A", "body_B", "p_AP", "p_BQ")}
    missing = [s for s, v in values.items() if v is None]
    if missing:
        reader.fail(f"{what} has no <drake:ball_constraint_{missing[0]}>")
    ends = [reader.link_of(scope, values[s]) for s in ("body_A", "body_B")]
    if WORLD in ends:
        reader.fail(f"{what} names the world; a ball constraint joins two links")
    pts = [parse_numbers(values[s], 3, f"{what} {s}", reader.src) for s in ("p_AP", "p_BQ")]
    return BallConstraint(name, ends[0], pts[0], ends[1], pts[1])
