"""Every robot example-robot-data ships, by name (``urdfscrew models``, ``us.load("talos")``).

example-robot-data installs through cmeel: its files lie under ``cmeel.prefix/share/
example-robot-data/robots`` and it has no Python loader there, so the robots are found through
``importlib.metadata`` and named from the files (:func:`example_robots`):

- every ``.urdf`` and ``.sdf`` file under ``robots/<package>/`` is a robot, except a file
  without any ``<link>`` (``ur_description/urdf/ur3.urdf`` is an empty ``<robot>``); xacro
  sources and SRDF files are not (example-robot-data ships each xacro rendered as URDF, and
  an SRDF only adds poses and collision pairs);
- its name is the file's stem in lower case, ``-`` and ``.`` written ``_``, a trailing
  ``_joint_limited_robot`` written ``_limited`` and a trailing ``_robot`` dropped
  (``ur5_robot.urdf`` → ``ur5``, ``ur5_joint_limited_robot.urdf`` → ``ur5_limited``,
  ``anymal-kinova.urdf`` → ``anymal_kinova``, ``cassie_v2.sdf`` → ``cassie_v2``);
- a name two files would take is given to neither: each is named after its package, the
  package folder without ``_simple_description``, ``_description`` or ``_data``, followed by
  ``_<name>`` unless the package's name already starts with it (the two ``anymal.urdf`` →
  ``anymal_b``, ``anymal_c``);
- example-robot-data's own loader names (``example_robot_data.load("talos")``) are kept as
  aliases where they differ (:data:`LOADER_NAMES`: ``talos`` = ``talos_reduced``,
  ``solo8`` = ``solo``, ``hyq`` = ``hyq_no_sensors``, ...), never over a file's own name.

The end effector (platform) of the arms is known (:data:`PLATFORMS`); every other robot is read
as a plain URDF (or SDF) tree, with the default platform and its warning.
"""

from __future__ import annotations

import functools
import importlib.metadata
import re
from dataclasses import dataclass
from pathlib import Path

#: The platform (end-effector link) of the arms, by robot name.
PLATFORMS: dict[str, str] = {
    **dict.fromkeys(("ur3", "ur5", "ur10", "ur3_limited", "ur5_limited", "ur10_limited",
                     "ur3_gripper", "ur5_gripper"), "tool0"),
    "panda": "panda_hand", "panda_collision": "panda_hand",
}
#: example-robot-data's loader names (its ``robots_loader.ROBOTS``) -> the file each loads,
#: relative to the robots folder, where the name differs from the file's own.
LOADER_NAMES: dict[str, str] = {
    "anymal": "anymal_b_simple_description/robots/anymal.urdf",
    "asr_twodof": "asr_twodof_description/urdf/TwoDofs.urdf",
    "hector": "hector_description/robots/quadrotor_base.urdf",
    "hyq": "hyq_description/robots/hyq_no_sensors.urdf",
    "solo8": "solo_description/robots/solo.urdf",
    "talos": "talos_data/robots/talos_reduced.urdf",
    "talos_box": "talos_data/robots/talos_reduced_box.urdf",
    "talos_full": "talos_data/robots/talos_full_v2.urdf",
    "talos_full_box": "talos_data/robots/talos_full_v2_box.urdf",
    "talos_arm": "talos_data/robots/talos_left_arm.urdf",
}
_SUFFIXES = (("_joint_limited_robot", "_limited"), ("_robot", ""))
_PACKAGE_SUFFIXES = ("_simple_description", "_description", "_data")
_LINK = re.compile(rb"<link[\s>/]")
_GAZEBO_JOINT = re.compile(r"<gazebo\b[^>]*>(?:(?!</gazebo>).)*?<joint\b", re.S)


@dataclass(frozen=True)
class ExampleRobot:
    """A robot of example-robot-data.

    Attributes:
        name: the name urdfscrew knows it by.
        path: the file, relative to example-robot-data's ``robots`` folder.
        platform: the end-effector link of an arm (:data:`PLATFORMS`), else None (default).
        alias_of: for an example-robot-data loader name, the robot's own name; else None.
    """

    name: str
    path: str
    platform: str | None = None
    alias_of: str | None = None

    @property
    def is_sdf(self) -> bool:
        """True for an SDFormat file."""
        return self.path.endswith(".sdf")


@functools.lru_cache(maxsize=1)
def example_robot_data_robots() -> Path | None:
    """example-robot-data's ``robots`` folder, or None if the package is not installed.

    Cached: listing the distribution's files takes ~0.1 s, and an installed package does not
    move while a process runs.
    """
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in dist.files or []:
        parts = Path(str(f)).parts
        if "robots" in parts and "example-robot-data" in parts:
            i = parts.index("robots")
            return Path(str(dist.locate_file(Path(*parts[: i + 1]))))
    return None


def robot_name(stem: str) -> str:
    """A file's robot name from its stem (module docstring)."""
    name = re.sub(r"[-.\s]+", "_", stem.lower())
    for suffix, replacement in _SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return name[: -len(suffix)] + replacement
    return name


def _package_name(package: str, name: str) -> str:
    short = package
    for suffix in _PACKAGE_SUFFIXES:
        if short.endswith(suffix):
            short = short[: -len(suffix)]
            break
    return short if short == name or short.startswith(name + "_") else f"{short}_{name}"


def _has_link(path: Path) -> bool:
    try:
        with open(path, "rb") as fh:
            return _LINK.search(fh.read(4_000_000)) is not None
    except OSError:
        return False


def example_robots() -> dict[str, ExampleRobot]:
    """Every robot of the installed example-robot-data, by name, sorted (empty if absent)."""
    robots = example_robot_data_robots()
    return {} if robots is None else dict(robots_in(str(robots)))


@functools.lru_cache(maxsize=4)
def robots_in(folder: str) -> tuple[tuple[str, ExampleRobot], ...]:
    """The robots of an example-robot-data ``robots`` folder, ``(name, robot)`` sorted by name.

    Cached per folder: an installed package does not change while a process runs.
    """
    root = Path(folder)
    files = sorted(p for ext in ("*.urdf", "*.sdf") for p in root.glob(f"*/**/{ext}")
                   if p.is_file() and _has_link(p))
    by_name: dict[str, list[Path]] = {}
    for p in files:
        by_name.setdefault(robot_name(p.stem), []).append(p)
    named: dict[str, Path] = {}
    for name, paths in by_name.items():
        if len(paths) == 1:
            named[name] = paths[0]
            continue
        for p in paths:
            qualified = _package_name(p.relative_to(root).parts[0], name)
            if qualified in named or qualified in by_name:  # no rule left: the stem itself
                qualified = re.sub(r"[-.\s]+", "_", p.stem.lower())
            named.setdefault(qualified, p)
    out = {name: ExampleRobot(name, p.relative_to(root).as_posix(), PLATFORMS.get(name))
           for name, p in named.items()}
    own = {r.path: r.name for r in out.values()}
    for alias, rel in LOADER_NAMES.items():
        if alias not in out and rel in own:
            out[alias] = ExampleRobot(alias, rel, PLATFORMS.get(own[rel]), own[rel])
    return tuple(sorted(out.items()))


def declares_loops(text: str, sdf: bool) -> bool:
    """Whether a robot file may declare closed loops.

    Any SDF may; a URDF does when it has a ``<loop_joint>`` or a joint inside ``<gazebo>``
    (Gazebo's loop closures).
    """
    return sdf or "<loop_joint" in text or _GAZEBO_JOINT.search(text) is not None
