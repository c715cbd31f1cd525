"""``load``: from a model name or file to a :class:`~urdfscrew.mechanism.mechanism.Mechanism`.

Model name → file (:mod:`urdfscrew.formats.models`) → text (xacro rendered with ``args``) → the
format's reader (:mod:`urdfscrew.formats.registry`) → validated description
(:mod:`urdfscrew.formats.mechanism_format`) → Pinocchio model and kinematic graph.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import UsageError
from ..formats.models import read_model_text, resolve_model
from ..formats.registry import ReadOptions, read
from ..formats.ros_packages import checked_packages
from ..formats.urdf_tree import default_platform_warning
from ..formats.written_precision import WrittenPrecision, written_precision
from .mechanism import Mechanism


def load(model: str, args: Mapping[str, object] | None = None, *,
         loops: str | Path | None = None, closing: str = "point",
         platform: str | None = None, base: str | None = None,
         trust_xacro: bool = False, packages: Mapping[str, str | Path] | None = None
         ) -> Mechanism:
    """Load a bundled model, an example-robot-data robot, or a model file.

    Args:
        model: a name listed by ``urdfscrew models`` or a path.
        args: xacro arguments ``name -> value`` (``.xacro`` files only).
        loops: a closure file (example-parallel-robots YAML) when it is not beside the model.
        closing: onshape-to-robot closing frames: ``"point"`` or ``"frame"``.
        platform, base: links overriding the file's (or the default) platform and base;
            ``platform=""`` for none (the mechanism is analysed as a linkage).
        trust_xacro: let a ``.xacro`` file's expressions run as xacro runs them (Python's
            ``eval``: a file can then run any code). By default only arithmetic, comparisons,
            conditionals, property names and xacro's math functions are evaluated, and a file
            with any other expression is refused (:mod:`urdfscrew.formats.xacro_expressions`).
        packages: package name -> folder for a ``.xacro`` file's ``$(find pkg)`` (one-off
            mappings, tried first); then the model's own folder, ``ROS_PACKAGE_PATH``,
            ``AMENT_PREFIX_PATH`` and urdfscrew's packages
            (:mod:`urdfscrew.formats.ros_packages`). Includes are read only inside the folders
            found.

    Raises:
        ModelError: unreadable, malformed or invalid model.
        UsageError: bad arguments.
    """
    if args is not None and not isinstance(args, Mapping):
        raise UsageError("args must be a mapping name -> value")
    str_args = {str(k): str(v) for k, v in (args or {}).items()}
    package_dirs = checked_packages(packages)
    options = ReadOptions(str_args, Path(loops) if loops is not None else None, closing,
                          platform, base)
    source = resolve_model(model)
    text = read_model_text(source, dict(str_args), trust_xacro=bool(trust_xacro),
                           packages=package_dirs)
    description = read(source, text, options)
    if description.path is None:
        description = replace(description, path=str(source.path))
    if package_dirs:
        description = replace(description, packages=tuple(
            (k, str(v)) for k, v in sorted(package_dirs.items())))
    mech = linkage_if_actuators_outside(Mechanism.from_description(description))
    with_written_precision(mech, written_precision(text))
    return mech


#: A file's axes spread by up to this multiple of its written precision read as concurrent in
#: ``L`` (``Mechanism.round_off``): a position rounds by at most ``ε S``, a unit axis by ``ε``.
WRITTEN_ROUND_OFF = 10.0


def with_written_precision(mech: Mechanism, written: WrittenPrecision | None) -> None:
    """Record the precision ``mech``'s file writes its geometry to (once, at load).

    ``mech.written`` becomes ``written``; for a rounded file, ``L`` is computed again with axes
    that spread by at most :data:`WRITTEN_ROUND_OFF` ``× ε`` of the coordinates read as
    concurrent (otherwise a rounded spherical mechanism's ``L`` is the 1e-7 spread of its axes,
    as for a closure gap: :func:`urdfscrew.closure.mounting.close_at_file_precision`). Rank
    tolerances are not changed: a decision the rounding could have made is reported after
    the analysis (:mod:`urdfscrew.analysis.file_precision`). An exact file is left as it is.
    """
    mech.written = written
    if written is None:
        return
    round_off = max(mech.round_off, WRITTEN_ROUND_OFF * written.relative)
    if round_off != mech.round_off:
        mech.round_off = round_off
        # the reference as construction set it (mimic joints not applied, as there)
        drawn = None if mech.description is None else mech.description.drawn_q
        mech.set_reference(pin.neutral(mech.model) if drawn is None
                           else np.asarray(drawn, dtype=float))


def linkage_if_actuators_outside(mech: Mechanism) -> Mechanism:
    """``mech``, or the same file as a linkage when its default platform does not fit.

    A platform chosen by default (no ``<mechanism>`` element and none given:
    ``platform_default``) is only a guess; a legged robot's is a foot, and the other legs'
    actuators then lie in no limb between base and platform. Such a mechanism is rebuilt
    without a platform (as ``--no-platform`` reads it); its ``platform_fallback`` says why in
    one line, which replaces the default platform's warning. A platform the user or the file
    named is kept (its actuators are checked where they are used).
    """
    desc = mech.description
    if desc is None or not desc.platform_default or desc.platform is None:
        return mech
    limb_joints = {j for lb in mech.limbs for j in lb.joints}
    outside = [a for a in mech.actuators if a not in limb_joints]
    if not outside:
        return mech
    shown = ", ".join(f"'{a}'" for a in outside[:3])
    more = f" and {len(outside) - 3} more" if len(outside) > 3 else ""
    reason = (f"analysed as a linkage (no platform): the file's actuator"
              f"{'s' if len(outside) > 1 else ''} {shown}{more}"
              f" {'are' if len(outside) > 1 else 'is'} in no limb between the base"
              f" '{desc.base}' and the default platform '{desc.platform}' (the file has no"
              " <mechanism> element); name a platform with --platform LINK (platform= in load)")
    dropped = default_platform_warning(desc.platform)
    linkage = Mechanism.from_description(replace(
        desc, platform=None, platform_default=False,
        warnings=(*(w for w in desc.warnings if w != dropped), reason)))
    linkage.platform_fallback = reason
    return linkage
