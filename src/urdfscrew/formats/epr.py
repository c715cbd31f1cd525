"""The example-parallel-robots reader: an URDF tree plus a YAML file of closures.

Gepetto's example-parallel-robots ("extended URDF") describes a closed-chain robot as a plain
URDF tree ``robot.urdf`` and a YAML file beside it::

    closed_loop: [[frameA, frameB], ...]   # pairs of frame names (links or joints)
    type: ['3d' | '6d', ...]               # one per pair ('3D', '6D' also)
    name_mot: [joint, ...]                 # the actuated joints
    joint_name: [joint, ...]               # optional substitutions of tree joints ...
    joint_type: [SPHERICAL | FIXED | UJOINT_AB, ...]  # ... by these (A, B in X, Y, Z)

The YAML file is the model's stem with ``.yaml`` / ``.yml``, else ``robot.yaml`` in the same
folder, else the one given with ``--loops`` (that one always wins). An auto-detected YAML file
is used only when it mentions ``closed_loop``.

The mapping (as Pinocchio and the format's own loader read it):

- a frame name is a link (its link frame) or a joint (its joint frame, which is the frame of
  its child link); a dummy revolute joint carrying a closure frame stays a real joint;
- ``3d`` (the frames' origins coincide) is a ``spherical`` loop joint, ``6d`` (the frames
  coincide) a ``fixed`` loop joint, named ``frameA~frameB``;
- ``SPHERICAL`` replaces a joint by three concurrent revolute joints ``<name>_X``, ``_Y``,
  ``_Z`` about the joint frame's axes (urdfscrew's tree joints have one freedom each; the
  chain is a spherical joint away from ``<name>_Y = ±π/2``), ``UJOINT_AB`` by two revolute
  joints ``<name>_A`` then ``<name>_B`` (the loader's names), ``FIXED`` by a fixed joint at
  the joint's zero;
- ``name_mot`` become the actuators.

The result is the same URDF with ``<loop_joint>`` and ``<actuator>`` elements (the urdfscrew
format), read by :func:`urdfscrew.formats.mechanism_format.read_description`. The drawn (neutral)
configuration of these files is usually not assembled: the description says so, and the
default assembly mounts the mechanism (:mod:`urdfscrew.closure.mounting`).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

from ..errors import ModelError, UsageError
from .bounded_yaml import MAX_BYTES, load_bounded, read_text_bounded
from .mechanism_format import MechanismDescription, parse_xml
from .models import ModelSource
from .translation import read_translated

READER_NAME = "example-parallel-robots"
#: Closure types and the loop joint each becomes.
CLOSURE_TYPES = {"3d": "spherical", "3D": "spherical", "6d": "fixed", "6D": "fixed"}
#: The substitutions ``joint_type`` may ask for (UJOINT_AB: A, B distinct in X, Y, Z).
SUBSTITUTIONS = ("SPHERICAL", "FIXED", "UJOINT_XY", "UJOINT_XZ", "UJOINT_YX", "UJOINT_YZ",
                 "UJOINT_ZX", "UJOINT_ZY")
_KNOWN_KEYS = ("closed_loop", "type", "name_mot", "joint_name", "joint_type")
_AXES = {"X": "1 0 0", "Y": "0 1 0", "Z": "0 0 1"}
_MOVABLE = ("revolute", "continuous", "prismatic")


def _model_stem(path: Path) -> str:
    name = path.name
    for suffix in (".urdf.xacro", ".xacro", ".urdf", ".xml"):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return path.stem


def beside(path: Path) -> Path | None:
    """The closure YAML found beside a model file, or None.

    Same stem with ``.yaml`` or ``.yml``, else ``robot.yaml`` in the same folder; used only
    when its text mentions ``closed_loop``.
    """
    stem = _model_stem(path)
    for cand in (path.with_name(stem + ".yaml"), path.with_name(stem + ".yml"),
                 path.with_name("robot.yaml")):
        try:
            if cand.is_file():
                with cand.open("rb") as f:  # a closure file is small: read no more
                    if b"closed_loop" in f.read(MAX_BYTES + 1):
                        return cand
        except OSError:
            continue
    return None


def _is_urdf(text: str) -> bool:
    return re.search(r"<robot[\s>]", text) is not None


def loops_file(source: ModelSource, options) -> Path | None:
    """The YAML file this reader would use for ``source``, or None."""
    if options.loops is not None:
        return Path(options.loops)
    if source.path is None:
        return None
    return beside(Path(source.path))


def accepts_epr(source: ModelSource, text: str, options) -> bool:
    """An URDF with a closure YAML (given with ``--loops`` or found beside the file).

    A YAML found beside a file that closes its own loops (``<loop_joint>``, as ``urdfscrew
    convert`` writes) is not used: that file is read in the urdfscrew format, with a warning.
    """
    if not _is_urdf(text) or loops_file(source, options) is None:
        return False
    return options.loops is not None or not closes_itself(text)


def closes_itself(text: str) -> bool:
    """True when URDF text has ``<loop_joint>`` elements of its own."""
    return _LOOP_JOINT.search(text) is not None


_LOOP_JOINT = re.compile(r"<\s*loop_joint[\s>/]")


def _read_yaml(path: Path) -> dict:
    """The closure file as a mapping, read within :mod:`urdfscrew.formats.bounded_yaml`'s limits."""
    where = str(path)
    try:
        data = read_text_bounded(path, where)
    except FileNotFoundError:
        raise UsageError(f"--loops {where}: no such file; expected an example-parallel-robots"
                         " YAML file") from None
    content = load_bounded(data, where)
    if not isinstance(content, dict):
        raise ModelError("expected a YAML mapping with closed_loop, type and name_mot",
                         where)
    return content


def _strings(content: dict, key: str, where: str, required: bool = True) -> list[str] | None:
    value = content.get(key)
    if value is None:
        if required:
            raise ModelError(f"'{key}' is missing; expected a list of names", where)
        return None
    if not isinstance(value, list):
        raise ModelError(f"'{key}' must be a list of names, got {_kind(value)}", where)
    for k, item in enumerate(value, start=1):
        if not (isinstance(item, str) and item):
            raise ModelError(f"'{key}' item {k} is {_kind(item)}; expected a name", where)
    return list(value)


def _kind(value: object) -> str:
    """What ``value`` is, in words, without its content (it may be huge or private)."""
    if isinstance(value, bool) or value is None:
        return {True: "true", False: "false", None: "empty"}[value]
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "an empty name" if not value else "a name"
    if isinstance(value, list):
        return f"a list of {len(value)} item" + ("" if len(value) == 1 else "s")
    return "a mapping" if isinstance(value, dict) else f"a {type(value).__name__}"


def _shown(name: object) -> str:
    """A name from the YAML as it appears in a message: one line, at most 60 characters."""
    text = " ".join(str(name).split())
    return text if len(text) <= 60 else text[:57] + "..."


def _pairs(content: dict, where: str) -> list[tuple[str, str]]:
    value = content.get("closed_loop")
    if value is None:
        raise ModelError("'closed_loop' is missing; expected a list of frame-name pairs"
                         " [[frameA, frameB], ...]", where)
    if not isinstance(value, list):
        raise ModelError("'closed_loop' must be a list of frame-name pairs, got"
                         f" {_kind(value)}", where)
    out = []
    for k, pair in enumerate(value, start=1):
        if (not isinstance(pair, list) or len(pair) != 2
                or not all(isinstance(n, str) and n for n in pair)):
            raise ModelError(f"closed_loop entry {k} is {_kind(pair)}; expected a pair of"
                             " frame names [frameA, frameB]", where)
        out.append((pair[0], pair[1]))
    return out


class _Tree:
    """The URDF's links and joints by name (the elements themselves, edited in place)."""

    def __init__(self, root: ET.Element, src: str) -> None:
        self.root, self.src = root, src
        self.links = {el.get("name"): el for el in root.findall("link") if el.get("name")}
        self.joints = {el.get("name"): el for el in root.findall("joint") if el.get("name")}

    def child(self, joint: ET.Element) -> str | None:
        c = joint.find("child")
        return None if c is None else c.get("link")

    def frame_link(self, name: str, what: str, where: str) -> str:
        """The link whose frame is the frame ``name`` (a link, or a joint's child link)."""
        as_link = name if name in self.links else None
        as_joint = self.child(self.joints[name]) if name in self.joints else None
        if as_link and as_joint and as_link != as_joint:
            raise ModelError(f"{what}: frame '{_shown(name)}' names both a link and a joint"
                             f" (whose child is '{_shown(as_joint)}'); rename one of them", where)
        link = as_link or as_joint
        if link is None or link not in self.links:
            raise ModelError(f"{what}: no frame '{_shown(name)}' in {self.src}; expected a"
                             " link or a joint name" + _near(name, [*self.links, *self.joints]),
                             where)
        return link

    def fresh(self, name: str) -> str:
        """``name``, or ``name`` with a numeric suffix, not used by any link or joint."""
        out, k = name, 1
        while out in self.links or out in self.joints:
            k += 1
            out = f"{name}{k}"
        return out


def _near(name: str, names: list[str]) -> str:
    import difflib

    close = difflib.get_close_matches(name, names, n=3, cutoff=0.6)
    return f" (did you mean {', '.join(map(_shown, close))}?)" if close else ""


def _substitute(tree: _Tree, joint_names: list[str], joint_types: list[str], where: str
                ) -> list[str]:
    """Apply the ``joint_name``/``joint_type`` substitutions; returns the removed joints."""
    removed = []
    mimicked = {m.get("joint") for el in tree.joints.values() for m in el.findall("mimic")}
    for name, kind in zip(joint_names, joint_types, strict=True):
        what = f"joint_name '{_shown(name)}' ({_shown(kind)})"
        if kind not in SUBSTITUTIONS:
            raise ModelError(f"{what}: unknown joint_type '{_shown(kind)}'; expected one of "
                             + ", ".join(SUBSTITUTIONS), where)
        el = tree.joints.get(name)
        if el is None:
            raise ModelError(f"{what}: no joint '{_shown(name)}' in {tree.src}"
                             + _near(name, list(tree.joints)), where)
        if el.get("type") not in _MOVABLE:
            raise ModelError(f"{what}: joint '{_shown(name)}' is {_shown(el.get('type'))};"
                             " substitutions apply"
                             " to revolute, continuous and prismatic joints", where)
        if name in mimicked or el.find("mimic") is not None:
            raise ModelError(f"{what}: joint '{_shown(name)}' is a mimic joint or mimicked;"
                             " substitute"
                             " a joint without <mimic>", where)
        if kind == "FIXED":
            el.set("type", "fixed")
            for tag in ("axis", "limit", "dynamics", "safety_controller", "calibration"):
                for sub in el.findall(tag):
                    el.remove(sub)
            continue
        axes = "XYZ" if kind == "SPHERICAL" else kind[-2:]
        _split_joint(tree, el, name, axes)
        removed.append(name)
    return removed


def _split_joint(tree: _Tree, el: ET.Element, name: str, axes: str) -> None:
    """Replace joint ``el`` by revolute joints ``<name>_<A>`` ... about the given frame axes."""
    parent = el.find("parent").get("link")
    child = tree.child(el)
    origin = el.find("origin")
    index = list(tree.root).index(el)
    tree.root.remove(el)
    del tree.joints[name]
    new = []
    for k, a in enumerate(axes):
        jname = tree.fresh(f"{name}_{a}")
        last = k == len(axes) - 1
        target = child if last else tree.fresh(f"{name}_{a}_link")
        if not last:
            ln = ET.Element("link", name=target)
            tree.links[target] = ln
            new.append(ln)
        j = ET.Element("joint", name=jname, type="continuous")
        ET.SubElement(j, "parent", link=parent)
        ET.SubElement(j, "child", link=target)
        if k == 0 and origin is not None:
            j.append(origin)
        ET.SubElement(j, "axis", xyz=_AXES[a])
        tree.joints[jname] = j
        new.append(j)
        parent = target
    for offset, e in enumerate(new):
        tree.root.insert(index + offset, e)


def read_epr(source: ModelSource, text: str, options) -> MechanismDescription:
    """Read an example-parallel-robots URDF and its closure YAML (module docstring).

    Raises:
        ModelError: malformed YAML, lists of unequal length, a pair naming a missing frame,
            an unknown closure or joint type, an actuator that is not a movable joint.
        UsageError: ``--loops`` names a file that does not exist.
    """
    path = loops_file(source, options)
    where = str(path)
    content = _read_yaml(path)
    warnings: list[str] = []
    pairs = _pairs(content, where)
    types = _strings(content, "type", where, required=False)
    if types is None:
        types = ["6d"] * len(pairs)
        if pairs:
            warnings.append(f"{where}: no 'type' list; every closure is taken as 6d (the"
                            " frames coincide)")
    if len(types) != len(pairs):
        raise ModelError(f"'type' has {len(types)} entries and 'closed_loop' {len(pairs)}"
                         " pairs; give one type per pair", where)
    for k, (pair, t) in enumerate(zip(pairs, types, strict=True), start=1):
        if t not in CLOSURE_TYPES:
            raise ModelError(f"closed_loop entry {k} [{', '.join(map(_shown, pair))}]: unknown"
                             f" type '{_shown(t)}';"
                             " expected one of " + ", ".join(CLOSURE_TYPES), where)
    motors = _strings(content, "name_mot", where, required=False) or []
    joint_names = _strings(content, "joint_name", where, required=False) or []
    joint_types = _strings(content, "joint_type", where, required=False) or []
    if len(joint_names) != len(joint_types):
        raise ModelError(f"'joint_name' has {len(joint_names)} entries and 'joint_type'"
                         f" {len(joint_types)}; give one type per substituted joint", where)
    twice = sorted({n for n in joint_names if joint_names.count(n) > 1})
    if twice:
        raise ModelError(f"joint_name '{_shown(twice[0])}' is listed twice", where)
    unknown = [k for k in content if k not in _KNOWN_KEYS]
    if unknown:
        warnings.append(f"{where}: ignored unknown keys " + ", ".join(map(_shown, unknown[:5]))
                        + (f" and {len(unknown) - 5} more" if len(unknown) > 5 else ""))
    if not _is_urdf(text):
        raise ModelError("the closure file applies to URDF models; this file has no <robot>"
                         " root", source.name)
    root = parse_xml(text, source.name)
    if root.find("loop_joint") is not None:
        raise ModelError(f"the file has <loop_joint> elements and {where} lists closures too;"
                         " give the closures in one place", source.name)
    tree = _Tree(root, source.name)
    frames = []
    for k, (a, b) in enumerate(pairs, start=1):
        what = f"closed_loop entry {k} [{_shown(a)}, {_shown(b)}]"
        la, lb = tree.frame_link(a, what, where), tree.frame_link(b, what, where)
        if la == lb:
            raise ModelError(f"{what}: both frames are on link '{_shown(la)}'", where)
        frames.append((la, lb))
    removed = _substitute(tree, joint_names, joint_types, where)
    names = set(tree.joints)
    seen: set[str] = set()
    for (a, b), (la, lb), t in zip(pairs, frames, types, strict=True):
        name = f"{a}~{b}"
        if name in seen or f"{b}~{a}" in seen:
            raise ModelError(f"closed_loop pair [{_shown(a)}, {_shown(b)}] is listed twice",
                             where)
        if name in names:
            raise ModelError(f"closure name '{_shown(name)}' is already a joint name", where)
        seen.add(name)
        lj = ET.SubElement(root, "loop_joint", name=name, type=CLOSURE_TYPES[t])
        ET.SubElement(lj, "link1", link=la, xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(lj, "link2", link=lb, xyz="0 0 0", rpy="0 0 0")
    movable = [n for n, el in tree.joints.items()
               if el.get("type") in _MOVABLE and el.find("mimic") is None]
    for m in motors:
        if m in removed:
            raise ModelError(f"name_mot '{_shown(m)}' is substituted by joint_type"
                             f" {joint_types[joint_names.index(m)]}; actuate one of the joints"
                             " it becomes", where)
        if m not in movable:
            raise ModelError(f"name_mot '{_shown(m)}' is not a movable, non-mimic joint of"
                             f" {source.name}" + _near(m, movable), where)
        if motors.count(m) > 1:
            raise ModelError(f"name_mot '{_shown(m)}' is listed twice", where)
        ET.SubElement(root, "actuator", joint=m)
    urdf = ET.tostring(root, encoding="unicode")
    return read_translated(urdf, source, options, READER_NAME, tuple(warnings))
