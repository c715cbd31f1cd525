"""How urdfscrew hooks into the PyPI ``xacro`` package while it renders a file.

xacro has no API for confining what a file reads or bounding what it expands, so urdfscrew
replaces a few of its module functions for the duration of one render (:func:`patched`) and
restores them afterwards. Every function patched must exist: a xacro release that renamed one
would otherwise render unconfined, so a missing one is an error naming the xacro version
(fail closed). Written against xacro 2.2.0.

xacro re-wraps exceptions raised inside it (and swallows a few), so urdfscrew's own refusals
are recorded where they are raised (:class:`Refusals`) and re-raised after xacro fails.
"""

from __future__ import annotations

import builtins
import contextlib
from collections.abc import Iterator, Mapping
from types import ModuleType
from typing import Any, NoReturn

from ..errors import ModelError

_MISSING = object()


def xacro_version() -> str:
    """The installed xacro's version, or ``"unknown"``."""
    from importlib import metadata

    try:
        return metadata.version("xacro")
    except metadata.PackageNotFoundError:
        return "unknown"


class Refusals:
    """The first refusal urdfscrew raised inside xacro during one render.

    Attributes:
        first: that error, or ``None``.
    """

    def __init__(self) -> None:
        self.first: ModelError | None = None

    def refuse(self, error: ModelError) -> NoReturn:
        """Record ``error`` (unless one is recorded already) and raise it."""
        self.first = self.first or error
        raise error

    def raise_recorded(self) -> None:
        """Raise the recorded refusal, if any (after xacro failed or swallowed it)."""
        if self.first is not None:
            raise self.first


def missing_attribute(module: ModuleType, name: str, what: str, source: str | None) -> ModelError:
    """The fail-closed error for a xacro function or variable urdfscrew needs but cannot find."""
    return ModelError(
        f"xacro {xacro_version()} has no {module.__name__}.{name}, which urdfscrew {what}; it"
        " renders .xacro files with xacro 2.2 (install it: pip install 'xacro==2.2.*')", source)


@contextlib.contextmanager
def patched(patches: Mapping[tuple[ModuleType, str], tuple[Any, str]],
            source: str | None) -> Iterator[None]:
    """Set module attributes for the ``with`` block; restore them on exit.

    Args:
        patches: (module, name) -> (new value, what urdfscrew does with it, for the error: e.g.
            ``"wraps to confine includes"``). The name must exist in the module already, unless
            it is a builtin (``open``, ``print``, ``eval``...): the patch shadows it there.
        source: the file named in errors.

    Raises:
        ModelError: a patched name is missing (this xacro release differs): nothing is patched.
    """
    for (module, name), (_, what) in patches.items():
        if not hasattr(builtins, name) and not hasattr(module, name):
            raise missing_attribute(module, name, what, source)
    saved = {key: vars(key[0]).get(key[1], _MISSING) for key in patches}
    try:
        for (module, name), (value, _) in patches.items():
            setattr(module, name, value)
        yield
    finally:
        for (module, name), old in saved.items():
            if old is _MISSING:
                vars(module).pop(name, None)
            else:
                setattr(module, name, old)


@contextlib.contextmanager
def patched_items(target: dict, items: Mapping[str, Any]) -> Iterator[None]:
    """Set ``target[key] = value`` for the ``with`` block; restore (or remove) them on exit."""
    saved = {key: target.get(key, _MISSING) for key in items}
    try:
        target.update(items)
        yield
    finally:
        for key, old in saved.items():
            if old is _MISSING:
                target.pop(key, None)
            else:
                target[key] = old
