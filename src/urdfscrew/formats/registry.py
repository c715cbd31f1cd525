"""Which reader reads a model file: the readers, their options, and format detection.

Every reader maps its format into the same
:class:`~urdfscrew.formats.mechanism_format.MechanismDescription` (loop closures as
:class:`~urdfscrew.formats.mechanism_format.LoopJointSpec`), so everything downstream is
format-blind. The urdfscrew format (``<mechanism>``, ``<loop_joint>``, ``<actuator>``) is the
reference; :func:`detect` picks the first reader in :data:`READERS` whose test accepts the file.

A reader is registered with a name (reported in the analysis and its JSON), a test
``accepts(source, text, options) -> bool`` and a function
``read(source, text, options) -> MechanismDescription``, both given as ``"module:function"``
so a reader's module is imported only when it is used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

from .mechanism_format import MechanismDescription
from .models import ModelSource
from .translation import CLOSING_CHOICES, ReadOptions

__all__ = ["CLOSING_CHOICES", "READERS", "ReadOptions", "Reader", "detect", "read"]


@dataclass(frozen=True)
class Reader:
    """A registered reader.

    Attributes:
        name: reported as ``reader`` in the analysis.
        accepts: ``"module:function"`` of the test ``(source, text, options) -> bool``.
        read: ``"module:function"`` of ``(source, text, options) -> MechanismDescription``.
        summary: one line for docs and ``--help``.
    """

    name: str
    accepts: str
    read: str
    summary: str


def _resolve(ref: str) -> Callable:
    module, _, func = ref.partition(":")
    return getattr(importlib.import_module(module, __package__), func)


#: The readers in detection order; the last one accepts everything.
READERS: tuple[Reader, ...] = (
    Reader("urdfplus", ".urdfplus:accepts", ".urdfplus:read",
           "URDF+ (Chignoli et al. 2024): URDF with <loop> and <coupling>"),
    Reader("mjcf", ".mjcf:accepts", ".mjcf:read",
           "MJCF (MuJoCo): <equality> connect/weld as loop joints, linear joint couplings"),
    Reader("sdf", ".sdf:accepts", ".sdf:read",
           "SDFormat (Gazebo, Drake): <sdf><model>, joints off the spanning tree as loop joints"),
    Reader("example-parallel-robots", ".epr:accepts_epr", ".epr:read_epr",
           "URDF tree + YAML closed_loop/type/name_mot (Gepetto example-parallel-robots)"),
    Reader("onshape-to-robot", ".onshape:accepts_onshape", ".onshape:read_onshape",
           "URDF tree with closing_<name>_1/_2 frame links (Rhoban onshape-to-robot)"),
    Reader("urdfscrew", ".native_reader:accepts_urdfscrew", ".native_reader:read_urdfscrew",
           "URDF with <mechanism>, <loop_joint>, <actuator> (plain URDF trees too)"),
)


def detect(source: ModelSource, text: str, options: ReadOptions) -> Reader:
    """The first reader whose test accepts the file."""
    for reader in READERS:
        if _resolve(reader.accepts)(source, text, options):
            return reader
    raise AssertionError("the last reader accepts every file")  # pragma: no cover


def read(source: ModelSource, text: str, options: ReadOptions) -> MechanismDescription:
    """Detect the format and read the file into a mechanism description."""
    return _resolve(detect(source, text, options).read)(source, text, options)
