"""``load``: from a model name or file to a :class:`~urdfscrew.mechanism.Mechanism`.

Model name → file (:mod:`urdfscrew.models`) → URDF text (xacro rendered with ``args``) →
validated description (:mod:`urdfscrew.mechanism_format`) → Pinocchio model and kinematic graph.
"""

from __future__ import annotations

from collections.abc import Mapping

from .errors import UsageError
from .mechanism import Mechanism
from .mechanism_format import read_description
from .models import read_model_text, resolve_model


def load(model: str, args: Mapping[str, object] | None = None) -> Mechanism:
    """Load a bundled model, an example-robot-data robot, or a ``.urdf`` / ``.urdf.xacro`` file.

    Args:
        model: a name listed by ``urdfscrew models`` or a path.
        args: xacro arguments ``name -> value`` (``.xacro`` files only).

    Raises:
        ModelError: unreadable, malformed or invalid model.
    """
    if args is not None and not isinstance(args, Mapping):
        raise UsageError("args must be a mapping name -> value")
    str_args = {str(k): str(v) for k, v in (args or {}).items()}
    source = resolve_model(model)
    text = read_model_text(source, dict(str_args))
    desc = read_description(text, source.name, str_args, platform=source.platform)
    return Mechanism.from_description(desc)
