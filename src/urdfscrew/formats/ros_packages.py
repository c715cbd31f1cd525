"""ROS packages by name, as ``$(find pkg)`` finds them: the user's mappings and the environment.

Three sources, in this order:

1. the user's one-off mappings ``name -> folder`` (``packages=`` in :func:`urdfscrew.load`,
   ``--package NAME=DIR`` on the command line), checked by :func:`checked_packages`;
2. ``ROS_PACKAGE_PATH`` (ROS 1): each folder on it (``os.pathsep``-separated, earlier first)
   is searched, breadth first, for a package: a folder holding a ``package.xml`` whose
   ``<name>`` is the package's name, or a folder of that name holding a ``package.xml`` or a
   ``manifest.xml`` (rosbuild). As rospack does, a package's own folder is not searched further
   and folders holding ``CATKIN_IGNORE`` (``AMENT_IGNORE``, ``COLCON_IGNORE``) or starting with
   ``.`` are skipped. The search is bounded (:data:`MAX_SEARCHED_FOLDERS` folders per entry,
   :data:`MAX_DEPTH` levels, links followed once);
3. ``AMENT_PREFIX_PATH`` (ROS 2): ``<prefix>/share/<name>`` for each prefix on it.

Only the packages a file names are looked up, and only their folders are then readable
(:mod:`urdfscrew.formats.xacro_rendering`).
"""

from __future__ import annotations

import os
import re
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import UsageError

#: Folders looked at per ``ROS_PACKAGE_PATH`` entry before the search gives up.
MAX_SEARCHED_FOLDERS = 20_000
#: Levels below a ``ROS_PACKAGE_PATH`` entry searched.
MAX_DEPTH = 12
#: Files that keep a folder (and what is below it) out of the search.
IGNORE_MARKERS = ("CATKIN_IGNORE", "AMENT_IGNORE", "COLCON_IGNORE")
#: Largest ``package.xml`` whose name is read (bytes).
MAX_MANIFEST_BYTES = 1_000_000
_NAME = re.compile(rb"<name>\s*([^<\s]+)\s*</name>")
_PACKAGE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*")


def checked_packages(packages: Mapping[str, object] | None) -> dict[str, Path]:
    """The user's package mappings ``name -> folder``, checked.

    Raises:
        UsageError: not a mapping, a name that is not a package name (letters, digits,
            ``_ . -``), or a folder that does not exist or is not a folder.
    """
    if packages is None:
        return {}
    if not isinstance(packages, Mapping):
        raise UsageError("packages must be a mapping package name -> folder")
    out: dict[str, Path] = {}
    for name, folder in packages.items():
        name = str(name)
        if not _PACKAGE_NAME.fullmatch(name):
            raise UsageError(f"package name '{_clip(name)}' is not a package name (letters,"
                             " digits, '_', '.', '-', not starting with '.' or '-'); give"
                             " NAME=DIR")
        path = Path(os.fsdecode(folder) if isinstance(folder, bytes | os.PathLike)
                    else str(folder))
        if not path.exists():
            raise UsageError(f"package '{name}': the folder '{_clip(path, 200)}' does not exist;"
                             " give NAME=DIR with an existing folder")
        if not path.is_dir():
            raise UsageError(f"package '{name}': '{_clip(path, 200)}' is not a folder; give"
                             " NAME=DIR with the package's folder")
        out[name] = path
    return out


def parse_package_options(items: list[str] | None) -> dict[str, str]:
    """``--package NAME=DIR`` items as a mapping (the folders are checked on loading).

    Raises:
        UsageError: an item without ``=``, or with an empty name or folder.
    """
    out: dict[str, str] = {}
    for item in items or []:
        name, sep, folder = item.partition("=")
        if not sep or not name.strip() or not folder:
            raise UsageError(f"--package '{_clip(item)}' must look like NAME=DIR (a package name"
                             " and its folder)")
        out[name.strip()] = folder
    return out


def _paths(value: str | None) -> tuple[Path, ...]:
    return tuple(Path(p) for p in (value or "").split(os.pathsep) if p)


@dataclass
class PackageSearch:
    """Where ``$(find pkg)`` looks beyond the model's own folder and urdfscrew's packages.

    Attributes:
        given: the user's mappings (:func:`checked_packages`), consulted first.
        ros_package_path: the folders of ``ROS_PACKAGE_PATH``.
        ament_prefix_path: the prefixes of ``AMENT_PREFIX_PATH``.
    """

    given: dict[str, Path] = field(default_factory=dict)
    ros_package_path: tuple[Path, ...] = ()
    ament_prefix_path: tuple[Path, ...] = ()
    _found: dict[str, Path | None] = field(default_factory=dict, repr=False)

    @classmethod
    def from_environment(cls, given: Mapping[str, Path] | None = None,
                         environ: Mapping[str, str] | None = None) -> PackageSearch:
        """The search with ``given`` mappings and the environment's (``os.environ`` default)."""
        env = os.environ if environ is None else environ
        return cls(dict(given or {}), _paths(env.get("ROS_PACKAGE_PATH")),
                   _paths(env.get("AMENT_PREFIX_PATH")))

    def describe(self) -> str:
        """The environment's part, for messages: which variables are set."""
        set_ = [n for n, v in (("ROS_PACKAGE_PATH", self.ros_package_path),
                               ("AMENT_PREFIX_PATH", self.ament_prefix_path)) if v]
        return ("a package on ROS_PACKAGE_PATH or AMENT_PREFIX_PATH ("
                + (" and ".join(set_) + " searched" if set_ else "neither is set") + ")")

    def find_in_environment(self, name: str) -> Path | None:
        """The folder of package ``name`` on ``ROS_PACKAGE_PATH``, else ``AMENT_PREFIX_PATH``."""
        if name not in self._found:
            self._found[name] = self._search(name)
        return self._found[name]

    def _search(self, name: str) -> Path | None:
        if not _PACKAGE_NAME.fullmatch(name):
            return None
        for root in self.ros_package_path:
            found = _crawl(root, name)
            if found is not None:
                return found
        for prefix in self.ament_prefix_path:
            share = prefix / "share" / name
            if share.is_dir():
                return share
        return None


def _manifest_name(folder: Path) -> str | None:
    """The ``<name>`` of ``folder/package.xml`` (None if it has none that can be read)."""
    try:
        with open(folder / "package.xml", "rb") as fh:
            data = fh.read(MAX_MANIFEST_BYTES)
    except OSError:
        return None
    m = _NAME.search(data)
    return m.group(1).decode("utf-8", "replace") if m else None


def _crawl(root: Path, name: str) -> Path | None:
    """Package ``name`` below ``root`` (module docstring), or None."""
    queue: deque[tuple[Path, int]] = deque([(root, 0)])
    seen: set[str] = set()
    while queue and len(seen) < MAX_SEARCHED_FOLDERS:
        folder, depth = queue.popleft()
        real = os.path.realpath(folder)
        if real in seen or not os.path.isdir(real):
            continue
        seen.add(real)
        if any((folder / marker).exists() for marker in IGNORE_MARKERS):
            continue
        if (folder / "package.xml").is_file():
            if _manifest_name(folder) == name or folder.name == name:
                return folder
            continue  # a package: not searched further
        if (folder / "manifest.xml").is_file():
            if folder.name == name:
                return folder
            continue
        if depth >= MAX_DEPTH:
            continue
        try:
            children = sorted(os.scandir(folder), key=lambda e: e.name)
        except OSError:
            continue
        for entry in children:
            if not entry.name.startswith(".") and entry.is_dir():
                queue.append((folder / entry.name, depth + 1))
    return None


def _clip(text: object, width: int = 80) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= width else text[:width - 3] + "..."
