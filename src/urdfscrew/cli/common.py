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
from ..screws.wording import counted
from .conventions import NamesAction, split_names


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

    def parse_args(self, args=None, namespace=None):  # type: ignore[override]
        """As argparse's, but words left over point to the subcommand's own help."""
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            command = getattr(parsed, "command", None)
            prog = f"{self.prog} {command}" if command else self.prog
            raise UsageError(f"unrecognized arguments: {' '.join(extras)} (see '{prog} --help')")
        return parsed


def prepare_kernels(count: int, transmission: bool = False) -> None:
    """Load the compiled kernels before a sweep or map of ``count`` samples or cells.

    A first use compiles them and says so on stderr ("no silent compile"); fewer than
    :data:`~urdfscrew.screws.rank_decisions.COMPILED_MIN_BATCH` run without them, so nothing
    is loaded. ``transmission``: also the transmission series' kernels.
    """
    from ..screws.rank_decisions import COMPILED_MIN_BATCH

    if count < COMPILED_MIN_BATCH:
        return
    from ..batch.kinematics_kernels import prepare

    prepare(lambda s: print(f"urdfscrew: compiling kernels, once: ~{s:.0f} s", file=sys.stderr,
                            flush=True), transmission=transmission)


def parse_args_kv(items: Sequence[str] | None) -> dict[str, str]:
    """``--arg name:=value`` items as a mapping (a UsageError otherwise)."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition(":=")
        if not sep or not name:
            raise UsageError(f"--arg '{item}' must look like name:=value")
        out[name] = value
    return out


def split_joints(names: str | Sequence[str] | None) -> list[str] | None:
    """The joint names of ``--actuators`` (None when the option is absent).

    ``names`` is the list :class:`~urdfscrew.cli.conventions.NamesAction` stores (names
    separated by spaces), or one comma-separated string (the old form, as the library takes).

    Raises:
        UsageError: text that names no joint (``--actuators ,``); ``''`` alone means none.
    """
    if names is None:
        return None
    items = [names] if isinstance(names, str) else list(names)
    out = split_names(items)
    if not out and any(v.strip() for v in items):
        raise UsageError("--actuators must name joints, separated by spaces (--actuators R1 R2"
                         " R3), or be '' for none")
    return out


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
    if getattr(args, "model_name", None):  # MODEL '-': named <stdin>, not its temporary file
        mech.name = args.model_name
    WARNINGS.extend(mech.warnings)
    return mech


#: Warnings of the running command, printed by :func:`main` when it succeeds.
WARNINGS: list[str] = []

#: The name of a model read from the standard input (MODEL ``-``), in messages.
STDIN_NAME = "<stdin>"


def model_from_stdin(folder: str) -> str:
    """Write the model on the standard input (MODEL ``-``) to a file in ``folder``; its path.

    The file is named ``stdin`` plus the extension of its format, told from its root element
    (:func:`urdfscrew.formats.root_element.model_suffix`). At most
    :data:`~urdfscrew.formats.models.MAX_FILE_BYTES` are read, as from a file. The model has no
    folder of its own: relative includes, meshes and ``model://`` URIs are not found, and an
    example-parallel-robots YAML must be given with ``--loops``.

    Raises:
        UsageError: the standard input is a terminal (nothing piped in).
        ModelError: empty, too large, not UTF-8 XML, or a root element of no format.
    """
    from ..formats.models import MAX_FILE_BYTES
    from ..formats.root_element import model_suffix

    stream = sys.stdin
    if stream is None or stream.isatty():
        raise UsageError("MODEL '-' reads the model from the standard input, which is a"
                         " terminal: pipe or redirect a file (urdfscrew analyse - < robot.urdf)")
    data = stream.buffer.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise ModelError(f"holds more than {MAX_FILE_BYTES:,} bytes; models of at most"
                         f" {MAX_FILE_BYTES:,} bytes are read", STDIN_NAME)
    path = os.path.join(folder, "stdin" + model_suffix(data, STDIN_NAME))
    with open(path, "wb") as fh:
        fh.write(data)
    return path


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
    """Load the model and assemble the configuration the options ask for.

    Returns:
        ``(mechanism, configuration, actuators)``: the actuators as ``--actuators`` names them
        (None: the model's).
    """
    mech = load_model(args)
    acts = split_joints(args.actuators)
    return mech, assemble_configuration(args, mech, acts), acts


def start_configuration(args: argparse.Namespace, mech):
    """What a sweep or a map starts from: shape (nq,) Pinocchio q, or None (the drawn one).

    ``--q`` alone is the guess itself (closed by the command); with ``--actuator-values`` or
    ``--pose`` the configuration is assembled first and its q returned.
    """
    if args.actuator_values is None and args.pose is None:
        return None if args.q is None else mech.check_q(args.q)
    return assemble_configuration(args, mech, split_joints(args.actuators)).q


def assemble_configuration(args: argparse.Namespace, mech, acts: list[str] | None):
    """The configuration of ``--q``, ``--actuator-values`` or ``--pose`` (default: the drawn)."""
    guess = None if args.q is None else mech.check_q(args.q)
    if args.actuator_values is not None:
        names = list(mech.actuators) if acts is None else acts
        if len(args.actuator_values) != len(names):
            raise UsageError(f"--actuator-values has {len(args.actuator_values)} values for"
                             f" {counted(len(names), 'actuator')} ({', '.join(names) or 'none'})")
        state = mech.assemble(q=guess, actuators=dict(zip(names, args.actuator_values,
                                                          strict=True)))
    elif args.pose is not None:
        state = mech.assemble(q=guess, pose=args.pose)
    elif guess is not None:
        state = mech.assemble(q=guess)
    else:
        state = mech.assemble()
    return state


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


def show_system(text: str) -> str:
    """The type of ``--show`` (draw, view): a system key, or several separated by commas.

    The keys are :data:`urdfscrew.figures.scene.SHOW_KEYS` and ``all``.
    """
    from ..figures.scene import SHOW_KEYS

    for key in (k.strip() for k in text.split(",")):
        if key not in (*SHOW_KEYS, "all"):
            raise argparse.ArgumentTypeError(f"unknown system '{key}'; accepted: "
                                             + ", ".join((*SHOW_KEYS, "all")))
    return text


def tolerance(text: str) -> float:
    """The type of --tol: a number in (0, 1)."""
    try:
        val = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: '{text}'") from None
    if not 0.0 < val < 1.0:
        raise argparse.ArgumentTypeError(f"must be a number in (0, 1), got '{text}'")
    return val


MODEL_HELP = ("the model: a bundled name or an example-robot-data robot name (see 'urdfscrew"
              " models'), or a file: URDF .urdf (the urdfscrew format with <loop_joint> and"
              " <mechanism>, URDF+, onshape-to-robot closing_* frames, <gazebo> joints), xacro"
              " .urdf.xacro, an example-parallel-robots URDF with its YAML (beside it, or"
              " --loops), SDFormat .sdf, MJCF .xml (needs urdfscrew[mjcf]); '-' reads the"
              " model from the standard input, its format told by its root element (<robot>:"
              " URDF, or xacro when it declares the xacro namespace; <sdf>; <mujoco>)")

POSE_HELP = ("the platform's link frame in the base frame: six numbers X Y Z (the model's length"
             " units) ROLL PITCH YAW (radians, URDF roll-pitch-yaw about the fixed axes x, y, z:"
             " R = Rz(yaw) Ry(pitch) Rx(roll)), of which the coordinates the platform moves in"
             " are met exactly and the others may be off its motion by up to 1e-6 L (L the"
             " characteristic length; the deviation is reported); or only the coordinates the"
             " platform moves in freely, named, e.g. z=0.35 roll=0.2 pitch=0: those are met, the"
             " free ones not named are held at their values in the starting configuration and"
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
        odd = [t for t, n in zip(tokens, named, strict=True) if not n and not _is_number(t)]
        if odd:  # e.g. an output file after the pose: the option took the words up to the next
            fail(f"{odd[0]!r} is neither a number nor NAME=VALUE (an option given a list takes"
                 f" the words up to the next option: put the positional arguments first);"
                 f" {accepted}")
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
    """The model and every option of its readers (every command that reads a model takes them).

    ``MODEL``, ``--arg``, ``--trust-xacro``, ``--package``, ``--loops``, ``--closing``,
    ``--platform`` / ``--no-platform`` and ``--base``, in the help's "reader options" group.
    """
    from ..formats.registry import CLOSING_CHOICES

    p.add_argument("model", help=MODEL_HELP)
    r = p.add_argument_group("reader options (every command that reads a model)")
    r.add_argument("--arg", action="append", metavar="NAME:=VALUE",
                   help="xacro argument (repeat for more)")
    r.add_argument("--loops", metavar="FILE.yaml", default=None,
                   help="closure file of an example-parallel-robots URDF (default: the model's"
                   " stem .yaml, or robot.yaml, beside it)")
    r.add_argument("--closing", choices=CLOSING_CHOICES, default="point",
                   help="how onshape-to-robot closing_<name>_1/_2 frames close: point (their"
                   " origins coincide; default) or frame (the frames coincide)")
    r.add_argument("--trust-xacro", action="store_true",
                   help="render a .xacro file you trust as xacro does: its ${...} expressions"
                   " may then run any code (default: only arithmetic, comparisons,"
                   " conditionals, property names and xacro's math functions are evaluated)")
    r.add_argument("--package", action="append", metavar="NAME=DIR",
                   help="a xacro $(find NAME) resolves to DIR (repeat for more; tried before"
                   " the model's own folder, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH)")
    add_link_options(r)


def add_configuration_options(p: argparse.ArgumentParser, start: str | None = None) -> None:
    """The model and reader options, then the configuration, actuation and tolerance options.

    ``--q``, ``--actuator-values`` | ``--pose``, ``--actuators`` and ``--tol``, the same in
    every command that reads a model (the help's "configuration options" group).

    Args:
        p: the subcommand's parser.
        start: None for a command analysing the configuration (analyse, draw, view, convert);
            else what starts from it (``"the sweep"``, ``"the map"``), for the help text.
    """
    add_reader_options(p)
    c = p.add_argument_group("configuration options (every command that reads a model)")
    if start is None:
        c.add_argument("--q", nargs="+", type=float, metavar="V",
                       help="Pinocchio q: the loops are closed nearest it; with --pose or"
                       " --actuator-values it is the starting guess, which picks the assembly"
                       " mode")
        values = "hold the actuated joints at these values (forward kinematics)"
        pose = "drive the platform to this pose (inverse kinematics); "
    else:
        c.add_argument("--q", nargs="+", type=float, metavar="V",
                       help=f"Pinocchio q that {start} starts from (the loops closed nearest it;"
                       " with --pose or --actuator-values the starting guess): it picks the"
                       " assembly mode followed (default: the drawn configuration)")
        values = f"{start} starts from the assembly at these actuator values"
        pose = f"{start} starts from the assembly at this pose; "
    g = c.add_mutually_exclusive_group()
    g.add_argument("--actuator-values", nargs="+", type=float, metavar="V", help=values)
    g.add_argument("--pose", nargs="+", action=PoseAction, metavar="X|NAME=VALUE",
                   help=pose + POSE_HELP)
    c.add_argument("--actuators", nargs="+", action=NamesAction, metavar="JOINT",
                   help="the actuated joints, separated by spaces (default: the model's; ''"
                   " for none)")
    c.add_argument("--tol", type=tolerance, default=None, help="rank tolerance (default 1e-9)")


def add_link_options(p) -> None:
    """The ``--platform`` / ``--no-platform`` and ``--base`` options (on a parser or group)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--platform", metavar="LINK", help="the platform link (default: the file's"
                   " <mechanism>, else the leaf with the most movable joints above it)")
    g.add_argument("--no-platform", action="store_true", help="no platform: analyse the"
                   " mechanism as a linkage (e.g. the legs of a legged robot)")
    p.add_argument("--base", metavar="LINK", help="the base link (default: the file's"
                   " <mechanism>, else the URDF root; the root or a link fixed to it)")
