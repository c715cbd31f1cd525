"""The exception tree of urdfscrew.

Every error the library raises derives from :class:`UrdfScrewError`, so callers can catch the
library as a whole. Each subclass keeps the data behind its message as attributes.

The command line maps :class:`UsageError` to exit code 2 and every other
:class:`UrdfScrewError` to exit code 1.
"""

from __future__ import annotations


class UrdfScrewError(Exception):
    """Base class of every error raised by urdfscrew."""


class ScrewError(UrdfScrewError, ValueError):
    """A screw, a screw system or one of their arguments is malformed (shape, NaN, zero axis)."""


class UsageError(UrdfScrewError):
    """A command-line or API argument is malformed, unknown or in conflict with another."""


class ModelError(UrdfScrewError):
    """A mechanism description (URDF, xacro, loop joints, actuators) cannot be read or is invalid.

    Attributes:
        source: the file or bundled-model name at fault, or ``None``.
    """

    def __init__(self, message: str, source: str | None = None) -> None:
        self.source = source
        super().__init__(f"{source}: {message}" if source else message)


class AssemblyError(UrdfScrewError):
    """The loops of a mechanism could not be closed.

    Attributes:
        residuals: the closure residual of each loop joint, by name (length units of the model,
            with angles multiplied by the characteristic length).
        iterations: Newton iterations performed.
    """

    def __init__(
        self, message: str, residuals: dict[str, float] | None = None, iterations: int = 0
    ) -> None:
        self.residuals = dict(residuals or {})
        self.iterations = iterations
        super().__init__(message)


class AnalysisError(UrdfScrewError):
    """An analysis cannot be carried out on the given data (e.g. no platform, bad actuation)."""
