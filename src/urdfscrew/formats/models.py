"""Where models come from: bundled mechanisms, example-robot-data robots, and user files.

A *model name* is either a bundled model (a folder of ``models/`` holding ``<name>.urdf.xacro``)
or a robot of example-robot-data (every URDF and SDF it ships, named by
:mod:`urdfscrew.formats.example_robots`; located through ``importlib.metadata``, that package
has no Python loader here). Anything else is taken as a path to a ``.urdf`` or ``.xacro`` file, an
SDF ``.sdf`` or an MJCF ``.xml`` file (the format is detected from the content,
:mod:`urdfscrew.formats.registry`).
"""

from __future__ import annotations

import os
import stat
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ..errors import ModelError, UsageError
from .example_robots import ExampleRobot, example_robot_data_robots, example_robots
from .example_robots import ExampleRobot as SerialRobot

__all__ = ["MAX_FILE_BYTES", "SERIAL_ROBOTS", "ExampleRobot", "ModelSource", "SerialRobot",
           "bundled_model_names", "bundled_models_dir", "example_robot_data_robots",
           "example_robots", "input_file_problem", "model_names", "package_map",
           "read_input_bytes", "read_model_text", "resolve_model"]

#: Largest input file read (a model, a trajectory), in bytes: 64 MB.
MAX_FILE_BYTES = 64_000_000
#: What a model file may be, for messages.
_MODEL_FILES = "a .urdf, .urdf.xacro, SDF .sdf or MJCF .xml file"


def input_file_problem(path: str | os.PathLike, expected: str) -> str | None:
    """Why the file at ``path`` is not read as an input (``expected`` says what is), or None.

    Only regular files of at most :data:`MAX_FILE_BYTES` are read: a device (``/dev/zero``),
    a pipe or a socket could be read forever. None too for a path that cannot be looked at
    (the reader reports that).
    """
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    if not stat.S_ISREG(st.st_mode):
        kind = ("a directory" if stat.S_ISDIR(st.st_mode) else "a pipe"
                if stat.S_ISFIFO(st.st_mode) else "a socket" if stat.S_ISSOCK(st.st_mode)
                else "a device")
        return f"is {kind}, not a regular file; expected {expected}"
    if st.st_size > MAX_FILE_BYTES:
        return (f"is {st.st_size:,} bytes; files of at most {MAX_FILE_BYTES:,} bytes"
                f" ({MAX_FILE_BYTES / 1e6:.0f} MB) are read")
    return None


def read_input_bytes(path: str | os.PathLike) -> bytes | None:
    """The bytes of the file at ``path``, or None when it holds more than :data:`MAX_FILE_BYTES`.

    At most ``MAX_FILE_BYTES + 1`` bytes are read, whatever the file says its size is.

    Raises:
        OSError: the file cannot be opened or read.
    """
    with open(path, "rb") as fh:
        data = fh.read(MAX_FILE_BYTES + 1)
    return None if len(data) > MAX_FILE_BYTES else data


#: The arms of example-robot-data whose end effector is known, as one-limb mechanisms (every
#: robot it ships can be named: :func:`example_robots`).
SERIAL_ROBOTS: dict[str, SerialRobot] = {
    r.name: r
    for r in (
        SerialRobot("ur3", "ur_description/urdf/ur3_robot.urdf", "tool0"),
        SerialRobot("ur5", "ur_description/urdf/ur5_robot.urdf", "tool0"),
        SerialRobot("ur10", "ur_description/urdf/ur10_robot.urdf", "tool0"),
        SerialRobot("panda", "panda_description/urdf/panda.urdf", "panda_hand"),
    )
}


def bundled_models_dir() -> Path:
    """The folder of the bundled models (installed copy first, then the source tree)."""
    package = Path(__file__).resolve().parents[1]  # the urdfscrew package folder
    for cand in (package / "bundled_models", package.parents[1] / "models"):
        if (cand / "macros.urdf.xacro").is_file():
            return cand
    raise ModelError("the bundled models folder is missing from this installation")


def package_map() -> dict[str, Path]:
    """The packages ``$(find pkg)`` may name in a model: package name -> folder.

    The bundled models folder (``urdfscrew``, ``urdfscrew_models``), each bundled model by its
    name, and, when installed, example-robot-data's ``robots`` folder
    (``example-robot-data``, ``example_robot_data``) and its ``*_description`` packages.
    """
    pkgs: dict[str, Path] = {}
    erd = example_robot_data_robots()
    if erd is not None:
        pkgs["example-robot-data"] = erd
        pkgs["example_robot_data"] = erd
        for child in sorted(erd.iterdir()):
            if child.is_dir():
                pkgs[child.name] = child
    models = bundled_models_dir()
    pkgs["urdfscrew"] = models
    pkgs["urdfscrew_models"] = models
    for child in sorted(models.iterdir()):
        if child.is_dir() and not child.name.startswith(("_", ".")):
            pkgs[child.name] = child
    return pkgs


def bundled_model_names() -> list[str]:
    """Names of the bundled models, sorted."""
    root = bundled_models_dir()
    return sorted(
        d.name for d in root.iterdir() if d.is_dir() and (d / f"{d.name}.urdf.xacro").is_file()
    )


def robot_origin(robot: ExampleRobot) -> str:
    """One line saying where an example-robot-data robot comes from."""
    text = f"example-robot-data ({robot.path})"
    if robot.alias_of is not None:
        text += f", example-robot-data's name for {robot.alias_of}"
    if robot.platform is not None:
        text += f", platform {robot.platform}"
    return text


def model_names() -> dict[str, str]:
    """Every nameable model: name -> one-line origin (bundled first, then example-robot-data)."""
    out = {n: "bundled" for n in bundled_model_names()}
    for name, robot in example_robots().items():
        out.setdefault(name, robot_origin(robot))
    return out


@dataclass(frozen=True)
class ModelSource:
    """A resolved model: the file, its kind and (for serial robots) the platform link.

    Attributes:
        name: what the user asked for.
        path: the file.
        is_xacro: True if it must be rendered with xacro.
        platform: platform link for files without ``<mechanism>``, or None.
    """

    name: str
    path: Path
    is_xacro: bool
    platform: str | None = None


def resolve_model(name_or_path: str) -> ModelSource:
    """Find the file behind a model name or path.

    Raises:
        ModelError: if it is neither a known name nor a readable file.
    """
    text = str(name_or_path)
    if not text:
        raise ModelError("empty model name; give a bundled model, a robot name or a file path")
    p = Path(text)
    if p.suffix or "/" in text or p.exists():
        if p.is_dir():
            raise ModelError("is a directory; expected a .urdf, .urdf.xacro, SDF .sdf or MJCF .xml"
                             " file", text)
        if not p.exists():
            for parent in p.parents:
                if parent.exists() and not parent.is_dir():
                    raise ModelError(f"cannot read the file: '{parent}' is not a directory",
                                     text)
            raise ModelError("no such file; expected a .urdf, .urdf.xacro, SDF .sdf or MJCF .xml"
                             " file, or a model name (see 'urdfscrew models')", text)
        problem = input_file_problem(p, _MODEL_FILES)
        if problem is not None:
            raise ModelError(problem, text)
        return ModelSource(text, p, p.suffix == ".xacro")
    if text in bundled_model_names():
        path = bundled_models_dir() / text / f"{text}.urdf.xacro"
        return ModelSource(text, path, True)
    robots = example_robots()
    if text in robots:
        r = robots[text]
        return ModelSource(text, example_robot_data_robots() / r.path, False, r.platform)
    if not robots and text in SERIAL_ROBOTS:
        raise ModelError("example-robot-data is not installed (pip install"
                         " example-robot-data)", text)
    import difflib

    bundled = ", ".join(bundled_model_names())
    close = difflib.get_close_matches(text, [*bundled_model_names(), *robots], n=1)
    erd = (f", or one of example-robot-data's {len(robots)} robots (see 'urdfscrew models')"
           if robots else "")
    raise ModelError(f"unknown model; expected a file path, a bundled model ({bundled}){erd}"
                     + (f"; did you mean '{close[0]}'?" if close else ""), text)


def read_model_text(source: ModelSource, args: dict[str, str] | None = None,
                    trust_xacro: bool = False, packages: Mapping[str, Path] | None = None
                    ) -> str:
    """The URDF text of a resolved model (xacro rendered with ``args``).

    ``trust_xacro`` lets a xacro file's expressions run unchecked
    (:func:`urdfscrew.formats.xacro_rendering.render_xacro`). ``packages`` maps package names
    to folders for ``$(find pkg)``, before the model's own folder, ``ROS_PACKAGE_PATH`` and
    ``AMENT_PREFIX_PATH`` (:mod:`urdfscrew.formats.ros_packages`; checked folders).

    Raises:
        ModelError: unreadable file, or xacro failure; or ``args`` given for a plain URDF.
    """
    if source.is_xacro:
        from .ros_packages import PackageSearch, checked_packages
        from .xacro_rendering import render_xacro

        search = PackageSearch.from_environment(checked_packages(packages))
        return render_xacro(source.path, args, package_map(), trust_xacro=trust_xacro,
                            search=search)
    if args:
        raise UsageError(f"{source.name}: --arg/args were given but the model is not a .xacro"
                         " file; xacro arguments apply to .urdf.xacro models only")
    problem = input_file_problem(source.path, _MODEL_FILES)
    if problem is not None:
        raise ModelError(problem, source.name)
    try:
        data = read_input_bytes(source.path)
    except OSError as exc:
        raise ModelError(f"cannot read the file: {exc.strerror}", source.name) from None
    if data is None:
        raise ModelError(f"holds more than {MAX_FILE_BYTES:,} bytes; files of at most"
                         f" {MAX_FILE_BYTES:,} bytes ({MAX_FILE_BYTES / 1e6:.0f} MB) are read",
                         source.name)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelError("not a text file (it is not UTF-8); expected URDF XML",
                         source.name) from None
