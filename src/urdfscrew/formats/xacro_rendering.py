"""Rendering ``.xacro`` files with the PyPI ``xacro`` package, confined to known folders.

xacro can include other files (``<xacro:include>``), read environment variables
(``$(env VAR)``, ``$(optenv VAR)``) and locate ROS packages (``$(find pkg)``). Without ROS,
urdfscrew resolves ``$(find pkg)`` itself, and **only** to the model's own folder (when ``pkg``
is that folder's name or its parent folder's name) and to the packages the caller passes in
(:func:`urdfscrew.formats.models.package_map`: the bundled models folder as ``urdfscrew`` or
``urdfscrew_models``, each bundled model by its name, and installed example-robot-data as
``example-robot-data`` / ``example_robot_data`` or one of its ``*_description`` packages).

Any other package is an error naming the accepted ones. Includes and environment variables are
processed as xacro does; render only files you trust.
"""

from __future__ import annotations

import contextlib
import os
import re
from collections.abc import Iterator, Mapping
from pathlib import Path

from ..errors import ModelError, UsageError
from .xacro_expressions import guarded_evaluation


def _packages(model_path: Path, packages: Mapping[str, Path]) -> dict[str, Path]:
    """The given packages plus the model's own folder (by its name and its parent's)."""
    pkgs = {str(k): Path(v) for k, v in packages.items()}
    folder = model_path.resolve().parent
    pkgs[folder.name] = folder
    if folder.parent != folder:
        pkgs.setdefault(folder.parent.name, folder.parent)
    return pkgs


@contextlib.contextmanager
def _confined_find(model_path: Path, packages: Mapping[str, Path]) -> Iterator[None]:
    from xacro import substitution_args as sa

    pkgs = _packages(model_path, packages)

    def find(pkg: str) -> str:
        if pkg not in pkgs:
            accepted = ", ".join(sorted(k for k in pkgs if not k.endswith("_description")))
            raise ModelError(
                f"$(find {pkg}): unknown package '{pkg}'; urdfscrew resolves only {accepted}"
                " and example-robot-data's *_description packages",
                str(model_path),
            )
        return str(pkgs[pkg])

    old_find, old_dict = sa._eval_find, sa._eval_dict.get("find")
    sa._eval_find = find
    sa._eval_dict["find"] = find
    try:
        yield
    finally:
        sa._eval_find = old_find
        sa._eval_dict["find"] = old_dict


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
                 packages: Mapping[str, Path] | None = None, trust_xacro: bool = False) -> str:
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
            before it runs.

    Returns:
        The URDF text.

    Raises:
        ModelError: naming the file and xacro's message (syntax error, undefined property or
            macro, missing ``$(arg)``, unknown package), on one line; or an expression refused
            (not ``trust_xacro``), naming it and the option that renders it anyway.
        UsageError: an argument the file does not declare with ``<xacro:arg>``.
    """
    import xacro

    p = Path(path)
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    given = dict(mappings)
    try:
        guard = contextlib.nullcontext() if trust_xacro else guarded_evaluation(str(p))
        with _confined_find(p, packages or {}), guard:
            doc = xacro.process_file(str(p), mappings=mappings)
        text = doc.toprettyxml(indent="  ")
    except ModelError:
        raise
    except Exception as exc:  # xacro raises many exception types, all input errors here
        inner = _wrapped_cause(exc)
        if isinstance(inner, ModelError):  # our $(find) refusal, wrapped by xacro
            raise inner from None
        msg = " ".join(str(exc).split()) or type(exc).__name__
        e: BaseException | None = exc
        for _ in range(20):  # xacro writes "<class '...'>: message message" for $(env) etc.
            e = getattr(e, "exc", None)
            if e is None:
                break
            doubled = " ".join(f"{type(e)}: {e} {e}".split())
            msg = msg.replace(doubled, " ".join(str(e).split()))
        if inner is not None:  # xacro wraps ArgException in XacroException(exc=...)
            msg = f"undefined xacro argument '{inner}': pass it as {inner}:=VALUE"
            raise ModelError(f"xacro error: {msg}", str(p)) from exc
        unset = _unset_environment_variable(p, str(exc))
        if unset is not None:  # our words, not xacro's (its wording changes between releases)
            raise ModelError(
                f"environment variable '{unset}' is not set; the file reads it with"
                f" $(env {unset}): set it, or write $(optenv {unset} DEFAULT) in the file",
                str(p)) from exc
        raise ModelError(f"xacro error: {msg}", str(p)) from exc
    finally:
        _reset_xacro_state()
    declared = declared_args(p)
    unknown = sorted(set(given) - set(declared))
    if unknown:
        raise UsageError(f"{p}: unknown xacro argument '{unknown[0]}'; the model declares: "
                         + (", ".join(declared) or "none"))
    return text


def _unset_environment_variable(path: Path, message: str) -> str | None:
    """The variable of a ``$(env NAME)`` in ``path`` that is unset and named in ``message``."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None
    for name in dict.fromkeys(re.findall(r"\$\(env\s+([^\s)]+)\s*\)", text)):
        if name not in os.environ and name in message:
            return name
    return None


def _wrapped_cause(exc: BaseException) -> BaseException | None:
    """The ModelError or xacro ArgException behind ``exc`` (xacro re-wraps errors), if any."""
    seen: set[int] = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        seen.add(id(e))
        if isinstance(e, ModelError) or type(e).__name__ == "ArgException":
            return e
        e = getattr(e, "exc", None) or e.__cause__ or e.__context__
    return None


def _reset_xacro_state() -> None:
    import xacro

    with contextlib.suppress(Exception):
        xacro.substitution_args_context["arg"] = {}
        xacro.filestack = []
        xacro.macrostack = []
