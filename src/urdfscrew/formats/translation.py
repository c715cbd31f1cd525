"""What every reader shares: the user's read options and the validation of a translation.

A reader of another format translates its file into the urdfscrew format (URDF text with
``<loop_joint>``, ``<actuator>`` and ``<mechanism>`` elements) and hands it to
:func:`read_translated`, which validates it as the reference reader does and records the reader.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from ..errors import UsageError
from .gazebo import with_gazebo_closures
from .mechanism_format import MechanismDescription, read_description
from .models import ModelSource

#: Ways of closing an onshape-to-robot ``closing_<name>_1/_2`` frame pair.
CLOSING_CHOICES = ("point", "frame")


@dataclass(frozen=True)
class ReadOptions:
    """What the user told the readers, beside the file itself.

    Attributes:
        args: xacro arguments ``name -> value`` (recorded).
        loops: a closure file given explicitly (example-parallel-robots YAML), or None to look
            beside the model file.
        closing: how onshape-to-robot closing frame pairs close: ``"point"`` (their origins
            coincide, a spherical closure) or ``"frame"`` (the frames coincide, a weld).
        platform, base: link names overriding the file's (or the defaults); ``platform=""``
            asks for no platform (the mechanism is analysed as a linkage).
    """

    args: dict[str, str] = field(default_factory=dict)
    loops: Path | None = None
    closing: str = "point"
    platform: str | None = None
    base: str | None = None

    def __post_init__(self) -> None:
        if self.closing not in CLOSING_CHOICES:
            raise UsageError(f"closing '{self.closing}' is not one of: "
                             + ", ".join(CLOSING_CHOICES))


def platform_choice(options: ReadOptions, source: ModelSource) -> str | None:
    """The user's platform ("" for none), else the model's (serial robots), else None."""
    return options.platform if options.platform is not None else source.platform


def read_translated(urdf: str, source: ModelSource, options: ReadOptions, reader: str,
                    warnings: tuple[str, ...] = (), drawn_assembled: bool = False
                    ) -> MechanismDescription:
    """Validate URDF text a reader translated into the urdfscrew format, with the user's options.

    Args:
        urdf: the translation (tree, ``<loop_joint>``, ``<actuator>`` elements).
        source, options: as given to the reader (platform and base overrides applied here).
        reader: the reader's name, recorded in the description.
        warnings: the reader's own warnings, put before the validation's.
        drawn_assembled: False for formats whose files are drawn open (they are mounted).

    Joints inside ``<gazebo>`` elements close loops here too, whichever reader translated the
    file (:mod:`urdfscrew.formats.gazebo`).
    """
    urdf, gazebo_warnings = with_gazebo_closures(urdf, source.name)
    desc = read_description(urdf, source.name, dict(options.args),
                            platform=platform_choice(options, source), base=options.base)
    return replace(desc, reader=reader, warnings=(*warnings, *gazebo_warnings, *desc.warnings),
                   drawn_assembled=drawn_assembled)


