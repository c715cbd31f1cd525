"""What the subcommands share: the one-line-error parser, option definitions and helpers.

The reader and configuration options (:func:`add_configuration_options`) are defined once here,
so every subcommand that reads a model spells them alike; :func:`configure` loads the model and
assembles the configuration they ask for. Reader warnings are collected in :data:`WARNINGS` and
printed by :func:`urdfscrew.cli.main.main` once the command has succeeded.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
import textwrap
from collections.abc import Mapping, Sequence

from ..errors import ModelError, UsageError


class Parser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line and raise :class:`UsageError`.

    Negative numbers written with an exponent (``-1e-3``) are values, not options.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(
            r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$")

    def error(self, message: str) -> None:  # type: ignore[override]
        """Raise the message as a UsageError (exit 2) instead of printing usage and exiting."""
        raise UsageError(f"{message} (see '{self.prog} --help')")


def parse_args_kv(items: Sequence[str] | None) -> dict[str, str]:
    """``--arg name:=value`` items as a mapping (a UsageError otherwise)."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise UsageError(f"--arg '{item}' must look like name:=value")
        out[name] = value
    return out


def split_joints(text: str | None) -> list[str] | None:
    """A comma-separated joint list (None when the option is absent)."""
    if text is None:
        return None
    names = [s.strip() for s in text.split(",") if s.strip()]
    if text.strip() and not names:
        raise UsageError("--actuators must be a comma-separated list of joint names")
    return names


def load_model(args: argparse.Namespace):
    """Load the model the options name (``--arg``, ``--platform``, ``--base``, ...).

    The reader's warnings are printed on stderr once the command has succeeded (an error stays
    one line).
    """
    from ..formats.ros_packages import parse_package_options
    from ..mechanism.loading import load

    platform = "" if args.no_platform else args.platform
    mech = load(args.model, parse_args_kv(args.arg), platform=platform, base=args.base,
                loops=args.loops, closing=args.closing,
                trust_xacro=getattr(args, "trust_xacro", False),
                packages=parse_package_options(getattr(args, "package", None)))
    WARNINGS.extend(mech.warnings)
    return mech


#: Warnings of the running command, printed by :func:`main` when it succeeds.
WARNINGS: list[str] = []


def _input_files(args: argparse.Namespace) -> list[tuple[str, str]]:
    """``(what, path)`` of the files the command reads: the model, its closures, a trajectory."""
    from ..formats.epr import beside
    from ..formats.models import resolve_model

    found: list[tuple[str, str]] = []
    if getattr(args, "model", None) is not None:
        try:
            model = resolve_model(args.model).path
        except ModelError:  # reported when the model is loaded
            model = None
        if model is not None:
            found.append(("the model file", str(model)))
            yaml = beside(model) if getattr(args, "loops", None) is None else None
            if yaml is not None:
                found.append(("the closure file beside the model", str(yaml)))
    if getattr(args, "loops", None):
        found.append(("the --loops file", args.loops))
    if getattr(args, "trajectory", None):
        found.append(("the trajectory", args.trajectory))
    return found


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)  # also through symbolic and hard links
    except OSError:  # one of them does not exist (yet): compare where they resolve
        return os.path.realpath(a) == os.path.realpath(b)


def refuse_overwriting_inputs(args: argparse.Namespace,
                              outputs: Mapping[str, str | None]) -> None:
    """Refuse, before any work, an output that is one of the command's inputs (or another output).

    Args:
        args: the parsed options; the inputs are the model file (a bundled model's or robot's
            file too), the closure file (``--loops``, or the YAML found beside the model) and
            ``--trajectory``.
        outputs: ``option -> path`` of the files the command writes (None: not asked for).

    Two paths are the same file when ``os.path.samefile`` says so (through symbolic and hard
    links), or, when one does not exist, when they resolve to the same path.

    Raises:
        UsageError: an output is an input, or two outputs are the same file.
    """
    given = [(opt, path) for opt, path in outputs.items() if path]
    inputs = _input_files(args)
    for i, (opt, path) in enumerate(given):
        for what, source in inputs:
            if _same_file(path, source):
                shown = "" if source == path else f" ({source})"
                raise UsageError(f"{opt} {path} is {what}{shown}: writing there would"
                                 " overwrite it; choose another output")
        for other, second in given[:i]:
            if _same_file(path, second):
                raise UsageError(f"{other} and {opt} name the same file ({path}); choose two"
                                 " outputs")


#: What an output is, by its option or else its extension, in messages ("cannot write the
#: figure").
_OUTPUT_NOUNS = {"--csv": "CSV", "--plot": "figure", "--html": "view", ".png": "figure",
                 ".html": "view", ".htm": "view", ".csv": "CSV", ".npz": "map", ".zarr": "map"}


def check_output_path(path: str, option: str = "") -> None:
    """Refuse an output path that cannot be written, before any work.

    Accepted: a path in an existing folder that is not itself a folder (a ``.zarr`` store is
    a folder: it may exist). Devices are accepted (``/dev/null``, ``/dev/stdout``); what the
    file system refuses while writing (a full disk) is reported by the writer.

    Raises:
        UsageError: ``PATH: cannot write the <what>: <why>`` (``what`` from the ``option`` that
            names the output, else from the extension).
    """
    ext = os.path.splitext(path.rstrip("/"))[1].lower()
    what = _OUTPUT_NOUNS.get(option) or _OUTPUT_NOUNS.get(ext, "file")
    fail = f"{path}: cannot write the {what}: "
    if os.path.isdir(path) and ext != ".zarr":
        raise UsageError(fail + "it is a folder; give a file name")
    if os.path.exists(path):  # replaced or written into (a device such as /dev/null too)
        if not os.access(path, os.W_OK):
            raise UsageError(fail + "no permission to write it")
        return
    folder = os.path.dirname(os.path.abspath(path.rstrip("/") or path))
    if os.path.isdir(folder):
        if not os.access(folder, os.W_OK | os.X_OK):
            raise UsageError(fail + f"no permission to write in the folder '{folder}'")
        return
    above = folder
    while not os.path.exists(above) and os.path.dirname(above) != above:
        above = os.path.dirname(above)
    if os.path.exists(above) and not os.path.isdir(above):
        raise UsageError(fail + f"'{above}' is not a folder")
    raise UsageError(fail + f"the folder '{folder}' does not exist")


def check_outputs(args: argparse.Namespace, outputs: Mapping[str, str | None]) -> None:
    """Check every output of a command before any work (``option -> path``, None: not asked).

    An output may not be one of the inputs (:func:`refuse_overwriting_inputs`) and must be
    writable as a path (:func:`check_output_path`).

    Raises:
        UsageError: the first output refused.
    """
    refuse_overwriting_inputs(args, outputs)
    for option, path in outputs.items():
        if path:
            check_output_path(path, option)


def configure(args: argparse.Namespace):
    """Load the model and assemble the configuration the options ask for."""
    mech = load_model(args)
    acts = split_joints(args.actuators)
    guess = None if args.q is None else mech.check_q(args.q)
    if args.actuator_values is not None:
        names = list(mech.actuators) if acts is None else acts
        if len(args.actuator_values) != len(names):
            raise UsageError(f"--actuator-values has {len(args.actuator_values)} values for"
                             f" {len(names)} actuators ({', '.join(names) or 'none'})")
        state = mech.assemble(q=guess, actuators=dict(zip(names, args.actuator_values,
                                                          strict=True)))
    elif args.pose is not None:
        state = mech.assemble(q=guess, pose=args.pose)
    elif guess is not None:
        state = mech.assemble(q=guess)
    else:
        state = mech.assemble()
    return mech, state, acts


WIDTH = 100


def wrap(text: str, indent: str = "", more: str = "    ") -> list[str]:
    """A line wrapped to :data:`WIDTH` columns, continuation lines indented by ``more``."""
    return textwrap.wrap(text, WIDTH, initial_indent=indent, subsequent_indent=indent + more,
                         break_on_hyphens=False) or [indent]


def bullets(lines: Sequence[str], indent: str = "    ") -> list[str]:
    """Each line as a wrapped ``- `` bullet."""
    out: list[str] = []
    for ln in lines:
        out += wrap(f"- {ln}", indent, "  ")
    return out


def progress_bar(enabled: bool):
    """A progress callback ``(i, n)`` drawing a bar on stderr, or None when disabled."""
    if not enabled:
        return None

    def show(i: int, n: int) -> None:
        width = 40
        done = int(width * i / max(n, 1))
        sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {i}/{n}")
        if i >= n:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


#: Largest accepted magnitude of a length-like option value (as for file coordinates).
MAX_VALUE = 1e9


def finite_number(text: str) -> float:
    """The type of numeric options: a finite number of magnitude at most MAX_VALUE."""
    try:
        val = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: '{text}'") from None
    if not math.isfinite(val) or abs(val) > MAX_VALUE:
        raise argparse.ArgumentTypeError(
            f"must be a finite number within ±{MAX_VALUE:g}, got '{text}'")
    return val


def tolerance(text: str) -> float:
    """The type of --tol: a number in (0, 1)."""
    try:
        val = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: '{text}'") from None
    if not 0.0 < val < 1.0:
        raise argparse.ArgumentTypeError(f"must be a number in (0, 1), got '{text}'")
    return val


MODEL_HELP = "bundled model name, robot name, or .urdf/.urdf.xacro/.xml path"

POSE_HELP = ("the platform's link frame in the base frame: six numbers X Y Z (the model's length"
             " units) ROLL PITCH YAW (radians, URDF roll-pitch-yaw about the fixed axes x, y, z:"
             " R = Rz(yaw) Ry(pitch) Rx(roll)), of which the coordinates the platform moves in"
             " are met exactly and the others may be off its motion by up to 1e-6 L (L the"
             " characteristic length; the deviation is reported); or only the coordinates the"
             " platform moves in freely, named, e.g. z=0.35 roll=0.2 pitch=0: those are met and"
             " the others follow the motion")


class PoseAction(argparse.Action):
    """Parse a pose option: six numbers, or ``NAME=VALUE`` pairs (a named pose).

    Stores a list of six floats, or a dict of the named coordinates' values.
    """

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102
        setattr(namespace, self.dest, parse_pose_tokens(values, self))


def parse_pose_tokens(tokens: Sequence[str], action: argparse.Action | None = None):
    """Six numbers (a list) or ``NAME=VALUE`` tokens (a dict; names checked by the library).

    Raises:
        argparse.ArgumentError: a mix of both forms, a count other than 6 numbers, a name
            given twice, or a value that is not a number.
    """
    def fail(msg: str):
        raise argparse.ArgumentError(action, msg)

    accepted = ("give 6 numbers X Y Z ROLL PITCH YAW, or NAME=VALUE pairs of the coordinates"
                " the platform moves in freely (x y z roll pitch yaw)")
    named = ["=" in t for t in tokens]
    if any(named) and not all(named):
        fail(f"mixes numbers and NAME=VALUE pairs; {accepted}")
    if not any(named):
        if len(tokens) != 6:
            fail(f"expected 6 numbers, got {len(tokens)}; {accepted}")
        try:
            return [float(t) for t in tokens]
        except ValueError:
            bad = next(t for t in tokens if not _is_number(t))
            fail(f"invalid number '{bad}'; {accepted}")
    out: dict[str, float] = {}
    for t in tokens:
        name, _, value = t.partition("=")
        name = name.strip()
        if name in out:
            fail(f"{name} is given twice")
        if not _is_number(value):
            fail(f"invalid value in '{t}': NAME=VALUE needs a number")
        out[name] = float(value)
    return out


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def add_reader_options(p: argparse.ArgumentParser) -> None:
    """The options of the readers of other formats (``--loops``, ``--closing``)."""
    from ..formats.registry import CLOSING_CHOICES

    p.add_argument("--loops", metavar="FILE.yaml", default=None,
                   help="closure file of an example-parallel-robots URDF (default: the model's"
                   " stem .yaml, or robot.yaml, beside it)")
    p.add_argument("--closing", choices=CLOSING_CHOICES, default="point",
                   help="how onshape-to-robot closing_<name>_1/_2 frames close: point (their"
                   " origins coincide; default) or frame (the frames coincide)")
    p.add_argument("--trust-xacro", action="store_true",
                   help="render a .xacro file you trust as xacro does: its ${...} expressions"
                   " may then run any code (default: only arithmetic, comparisons,"
                   " conditionals, property names and xacro's math functions are evaluated)")
    p.add_argument("--package", action="append", metavar="NAME=DIR",
                   help="a xacro $(find NAME) resolves to DIR (repeat for more; tried before"
                   " the model's own folder, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH)")


def add_configuration_options(p: argparse.ArgumentParser) -> None:
    """The model, reader, configuration, actuation and tolerance options."""
    p.add_argument("model", help=MODEL_HELP)
    p.add_argument("--arg", action="append", metavar="NAME:=VALUE", help="xacro argument")
    add_reader_options(p)
    p.add_argument("--q", nargs="+", type=float, metavar="V",
                   help="Pinocchio q: the loops are closed nearest it; with --pose or"
                   " --actuator-values it is the starting guess, which picks the assembly mode")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--actuator-values", nargs="+", type=float, metavar="V",
                   help="hold the actuated joints at these values (forward kinematics)")
    g.add_argument("--pose", nargs="+", action=PoseAction, metavar="X|NAME=VALUE",
                   help="drive the platform to this pose (inverse kinematics); " + POSE_HELP)
    p.add_argument("--actuators", metavar="J1,J2,...", help="actuated joints (default: model's)")
    p.add_argument("--tol", type=tolerance, default=None, help="rank tolerance (default 1e-9)")
    add_link_options(p)


def add_link_options(p: argparse.ArgumentParser) -> None:
    """The ``--platform`` / ``--no-platform`` and ``--base`` options."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--platform", metavar="LINK", help="the platform link (default: the file's"
                   " <mechanism>, else the leaf with the most movable joints above it)")
    g.add_argument("--no-platform", action="store_true", help="no platform: analyse the"
                   " mechanism as a linkage (e.g. the legs of a legged robot)")
    p.add_argument("--base", metavar="LINK", help="the base link (default: the file's"
                   " <mechanism>, else the URDF root; the root or a link fixed to it)")


