"""Rendering ``.xacro`` files with the PyPI ``xacro`` package, confined to known folders.

xacro can include other files (``<xacro:include>``), read environment variables
(``$(env VAR)``, ``$(optenv VAR)``) and locate ROS packages (``$(find pkg)``). Without ROS,
urdfscrew resolves ``$(find pkg)`` itself, and **only** to, in this order: a folder the user
mapped to ``pkg`` (``--package NAME=DIR``), the model's own folder (when ``pkg`` is that
folder's name or its parent folder's name), a package of that name on ``ROS_PACKAGE_PATH`` or
``AMENT_PREFIX_PATH`` (:mod:`urdfscrew.formats.ros_packages`), and the packages the caller
passes in (:func:`urdfscrew.formats.models.package_map`: the bundled models folder as
``urdfscrew`` or ``urdfscrew_models``, each bundled model by its name, and installed
example-robot-data as ``example-robot-data`` / ``example_robot_data`` or one of its
``*_description`` packages). Any other package is an error naming the accepted ones.

xacro reads only files inside those folders (of the environment's packages, only those the
file named): every include (and, in a trusted file, every YAML file ``xacro.load_yaml`` opens)
is resolved to its real path, symbolic links followed, and one outside every package folder is
refused with its path (never its text), trusted file or not.
Environment variables are read as xacro reads them. Rendering is bounded in time and memory
(:mod:`urdfscrew.formats.xacro_limits`) and, unless the file is trusted, evaluates only the
expressions :mod:`urdfscrew.formats.xacro_expressions` accepts.
"""

from __future__ import annotations

import contextlib
import os
import re
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from ..errors import ModelError, UsageError, one_line
from .ros_packages import PackageSearch
from .xacro_expressions import guarded_evaluation
from .xacro_limits import bounded_rendering
from .xacro_patching import Refusals, missing_attribute, patched, patched_items, xacro_version


def _own_packages(model_path: Path) -> dict[str, Path]:
    """The model's own folder, by its name and (if not taken) by its parent's."""
    folder = model_path.resolve().parent
    pkgs = {folder.name: folder}
    if folder.parent != folder:
        pkgs.setdefault(folder.parent.name, folder.parent)
    return pkgs


class _Confinement:
    """What xacro may find, read and substitute while it renders one file (module docstring)."""

    def __init__(self, model_path: Path, packages: Mapping[str, Path], refusals: Refusals,
                 search: PackageSearch | None = None) -> None:
        self.source, self.refusals = str(model_path), refusals
        self.search = search if search is not None else PackageSearch()
        self.own = _own_packages(model_path)
        self.known = {str(k): Path(v) for k, v in packages.items()}
        self.roots = sorted({Path(os.path.realpath(v)) for v in (
            *self.search.given.values(), *self.own.values(), *self.known.values())})

    def _resolve(self, pkg: str) -> Path | None:
        """The package's folder: the user's, the model's own, the environment's, urdfscrew's."""
        for table in (self.search.given, self.own):
            if pkg in table:
                return table[pkg]
        found = self.search.find_in_environment(pkg)
        if found is not None:
            real = Path(os.path.realpath(found))
            if real not in self.roots:  # a package named is readable from now on
                self.roots.append(real)
            return found
        return self.known.get(pkg)

    def find(self, pkg: str) -> str:
        """``$(find pkg)``: the package's folder, or a refusal naming the accepted ones."""
        found = self._resolve(pkg)
        if found is None:
            names = {*self.own, *self.known, *self.search.given}
            accepted = ", ".join(sorted(k for k in names if not k.endswith("_description")))
            self.refusals.refuse(ModelError(
                f"$(find {_clip(pkg)}): unknown package '{_clip(pkg)}'; urdfscrew resolves only"
                f" {accepted}, a --package NAME=DIR mapping (packages= in the library),"
                f" {self.search.describe()} and example-robot-data's *_description packages",
                self.source))
        return str(found)

    def check_read(self, filename: object, root_dir: object) -> None:
        """Refuse ``filename`` (as xacro opens it, under ``root_dir``) outside every root."""
        if not isinstance(filename, str | bytes | os.PathLike):
            self.refusals.refuse(ModelError(
                "xacro opens a file by a handle urdfscrew cannot check, so it renders no file"
                f" (xacro {xacro_version()}; urdfscrew is written for xacro 2.2)", self.source))
        name = os.fsdecode(filename)
        real = Path(os.path.realpath(os.path.join(os.fsdecode(root_dir), name)))
        shown = f"{name} (real path {real})" if str(real) != name else name
        if not any(real.is_relative_to(root) for root in self.roots):
            self.refusals.refuse(ModelError(
                f"the file includes {shown}, which is outside the model's folder and the"
                " packages $(find) resolves; urdfscrew reads no other file: copy it into the"
                " model's package", self.source))
        if real.exists() and not real.is_file():  # a FIFO or a device would block or not end
            self.refusals.refuse(ModelError(
                f"the file includes {shown}, which is not a regular file", self.source))

    @contextlib.contextmanager
    def installed(self) -> Iterator[None]:
        """Patch xacro's resolvers and file opening for the ``with`` block.

        Includes are checked twice over: ``xacro.parse`` (which xacro 2.2 calls with each
        include's file name) is wrapped, and ``open`` is shadowed in the ``xacro`` module, so a
        release that opened files another way within that module is still confined; one that
        renamed ``parse`` fails closed (:func:`~urdfscrew.formats.xacro_patching.patched`).
        ``$(find)``, ``$(arg)`` and ``$(env)`` are answered by our resolvers.
        """
        import builtins

        import xacro
        from xacro import substitution_args as sa

        original_parse, original_arg = getattr(xacro, "parse", None), getattr(
            sa, "_eval_arg", None)

        def parse(inp: Any, filename: Any = None) -> Any:
            if inp is None:
                self.check_read(filename, xacro.root_dir)
            return original_parse(inp, filename)

        def confined_open(file: Any, mode: str = "r", *args: Any, **kwargs: Any) -> Any:
            if not isinstance(mode, str) or set(mode) & set("wax+"):
                self.refusals.refuse(ModelError(
                    f"xacro would write the file {file}; urdfscrew lets it only read",
                    self.source))
            self.check_read(file, "")
            return builtins.open(file, mode, *args, **kwargs)

        def eval_arg(name: Any, args: Any) -> Any:
            if isinstance(args, Mapping) and name not in args:
                self.refusals.refuse(ModelError(
                    f"undefined xacro argument '{_clip(name)}': pass it as"
                    f" {_clip(name)}:=VALUE", self.source))
            return original_arg(name, args)

        def eval_env(name: Any) -> str:
            if name not in os.environ:
                unset = _clip(name)
                self.refusals.refuse(ModelError(
                    f"environment variable '{unset}' is not set; the file reads it with"
                    f" $(env {unset}): set it, or write $(optenv {unset} DEFAULT) in the file",
                    self.source))
            return os.environ[name]

        table = getattr(sa, "_eval_dict", None)
        if not isinstance(table, dict):
            raise missing_attribute(sa, "_eval_dict", "patches to confine $(find)", self.source)
        for name, what in _NEEDED.items():
            if not hasattr(xacro, name):
                raise missing_attribute(xacro, name, what, self.source)
        confine = "wraps to confine what a file reads"
        with patched({(sa, "_eval_find"): (self.find, confine),
                      (sa, "_eval_arg"): (eval_arg, "wraps to name a missing $(arg)"),
                      (sa, "_eval_env"): (eval_env, "wraps to name an unset $(env)"),
                      (xacro, "parse"): (parse, confine),
                      (xacro, "open"): (confined_open, confine)}, self.source), \
                patched_items(table, {"find": self.find}):
            yield


def declared_args(path: Path) -> list[str]:
    """Arguments the file at ``path`` knows: its ``<xacro:arg>`` names and ``$(arg NAME)`` uses."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return []
    names = set(re.findall(r"<xacro:arg\s[^>]*?name\s*=\s*[\"']([^\"']+)[\"']", text))
    names |= set(re.findall(r"\$\(arg\s+([^\s)]+)\s*\)", text))
    return sorted(names)


def render_xacro(path: str | os.PathLike, args: Mapping[str, str] | None = None,
                 packages: Mapping[str, Path] | None = None, trust_xacro: bool = False,
                 messages: list[str] | None = None, search: PackageSearch | None = None
                 ) -> str:
    """Render the xacro file at ``path`` with ``name:=value`` arguments ``args``.

    Args:
        path: the ``.xacro`` file.
        args: xacro arguments (values are turned into strings).
        packages: package name -> folder that ``$(find pkg)`` may resolve to, besides the
            model's own folder (:func:`urdfscrew.formats.models.package_map` gives urdfscrew's set:
            the bundled models and example-robot-data).
        trust_xacro: render every expression as xacro would (Python's ``eval``). By default
            only the expressions :mod:`urdfscrew.formats.xacro_expressions` accepts are
            evaluated (arithmetic, comparisons, conditionals, property names, xacro's math
            functions), in the file and in everything it includes; any other is refused
            before it runs. Trusted or not, the folders read and the structural limits of
            :mod:`urdfscrew.formats.xacro_limits` hold.
        search: the user's package mappings and the environment's packages
            (:class:`~urdfscrew.formats.ros_packages.PackageSearch`: ``ROS_PACKAGE_PATH``,
            ``AMENT_PREFIX_PATH``); ``$(find pkg)`` tries the user's mappings, the model's own
            folder, the environment, then ``packages``. None: only the model's own folder and
            ``packages``.
        messages: receives what xacro would print (its warnings, a file's ``xacro.message``
            calls), a line each with control characters escaped; without it they are dropped
            (the library prints nothing).

    Returns:
        The URDF text.

    Raises:
        ModelError: naming the file, on one line: xacro's message (syntax error, undefined
            property or macro); in our words a missing ``$(arg)``, an unset ``$(env)``, an
            unknown package, an include outside the package folders (its path, never its
            text), a limit exceeded; an expression refused (not ``trust_xacro``), naming it
            and the option that renders it anyway; or a xacro release without a function
            urdfscrew hooks (naming its version).
        UsageError: an argument the file does not declare with ``<xacro:arg>``.
    """
    import xacro

    p = Path(path)
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    given = dict(mappings)
    refusals = Refusals()
    try:
        confinement = _Confinement(p, packages or {}, refusals, search)
        guard = contextlib.nullcontext() if trust_xacro else guarded_evaluation(str(p))
        console = _captured_console([] if messages is None else messages, str(p))
        with console, confinement.installed(), bounded_rendering(str(p), refusals,
                                                                 trust_xacro), guard:
            doc = xacro.process_file(str(p), mappings=mappings)
            text = doc.toprettyxml(indent="  ")
        refusals.raise_recorded()  # a refusal xacro swallowed
    except Exception as exc:  # xacro raises many exception types, all input errors here
        if refusals.first is not None:  # ours, raised inside xacro and re-wrapped by it
            raise refusals.first from None
        if isinstance(exc, ModelError):
            raise
        raise ModelError(f"xacro error: {_xacro_message(exc)}", str(p)) from exc
    finally:
        _reset_xacro_state()
    declared = declared_args(p)
    unknown = sorted(set(given) - set(declared))
    if unknown:
        raise UsageError(f"{p}: unknown xacro argument '{unknown[0]}'; the model declares: "
                         + (", ".join(declared) or "none"))
    return text


_ANSI_COLOUR = re.compile(r"\x1b\[[0-9;]*m")


@contextlib.contextmanager
def _captured_console(lines: list[str], source: str) -> Iterator[None]:
    """Hand every ``print`` of xacro (its module and its ``color`` module) to ``lines``."""
    import xacro

    colour = getattr(xacro, "color", None)
    if colour is None:
        raise missing_attribute(xacro, "color", "silences (its messages go to the caller)",
                                source)

    def captured(*args: Any, sep: str | None = " ", **_: Any) -> None:
        text = _ANSI_COLOUR.sub("", (" " if sep is None else sep).join(map(str, args)))
        if text.strip():
            lines.append(_clip(one_line(text), 300))

    silenced = "shadows print in, so that the library prints nothing"
    with patched({(xacro, "print"): (captured, silenced),
                  (colour, "print"): (captured, silenced)}, source):
        yield


def _xacro_message(exc: BaseException) -> str:
    """The message of xacro's ``exc`` on one line, its doubled parts undone."""
    msg = " ".join(str(exc).split()) or type(exc).__name__
    e: BaseException | None = exc
    for _ in range(20):  # xacro writes "<class '...'>: message message" for wrapped errors
        e = getattr(e, "exc", None)
        if e is None:
            break
        doubled = " ".join(f"{type(e)}: {e} {e}".split())
        msg = msg.replace(doubled, " ".join(str(e).split()))
    return _clip(msg, 300)


def _clip(text: object, width: int = 80) -> str:
    """``text`` on one line, cut to ``width`` characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= width else text[:width - 3] + "..."


#: The other xacro names urdfscrew relies on (checked to exist before rendering).
_NEEDED = {"process_file": "calls to render", "root_dir": "reads to resolve includes",
           **dict.fromkeys(("substitution_args_context", "filestack", "macrostack"),
                           "resets after rendering")}


def _reset_xacro_state() -> None:
    import xacro

    with contextlib.suppress(Exception):  # checked to exist before rendering
        xacro.substitution_args_context["arg"] = {}
        xacro.filestack = []
        xacro.macrostack = []
