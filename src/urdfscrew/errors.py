"""The exception tree of urdfscrew.

Every error the library raises derives from :class:`UrdfScrewError`, so callers can catch the
library as a whole. Each subclass keeps the data behind its message as attributes.

The command line maps :class:`UsageError` to exit code 2, :class:`MissingDependency` (an optional
dependency not installed: the environment, not the input) to exit code 3 and every other
:class:`UrdfScrewError` to exit code 1.

Every message is one line: :func:`one_line` escapes the line breaks and terminal controls a
name read from a file may hold, in ``str()`` of every error and in each line the command line
prints.
"""

from __future__ import annotations

import importlib.util
import unicodedata

#: Escapes Python writes itself (``repr``) for the commonest controls.
_SHORT = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def one_line(text: object) -> str:
    r"""``text`` with every line break and terminal control written as an escape.

    Escaped: control characters (C0, DEL, C1: newline as ``\n``, ESC as ``\x1b``), line
    and paragraph separators (``\u2028``) and the bidirectional formatting characters that
    reorder what a terminal shows (``\u202e``...). Printable text, backslashes included, is
    kept, so escaping twice changes nothing. The result holds no character on which
    ``str.splitlines`` splits.
    """
    text = str(text)
    if text.isprintable():
        return text
    return "".join(_escaped(c) for c in text)


def _escaped(char: str) -> str:
    if char in _SHORT:
        return _SHORT[char]
    if char.isprintable() or char == " ":
        return char
    category = unicodedata.category(char)
    if category in ("Cc", "Zl", "Zp") or (category == "Cf" and unicodedata.bidirectional(char)
                                          in _BIDI_CONTROLS):
        code = ord(char)
        return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"
    return char  # other format characters (e.g. zero-width joiners in names) are harmless


#: Bidirectional classes of the embeddings, overrides and isolates (U+202A-E, U+2066-9).
_BIDI_CONTROLS = frozenset({"LRE", "RLE", "LRO", "RLO", "PDF", "LRI", "RLI", "FSI", "PDI"})


class UrdfScrewError(Exception):
    """Base class of every error raised by urdfscrew.

    ``str()`` of every error is one line (:func:`one_line`); ``args`` keep the message as given.
    """

    def __str__(self) -> str:
        return one_line(super().__str__())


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


#: The optional dependencies: import name -> the extra of urdfscrew that installs it.
EXTRAS = {"plotly": "view", "zarr": "dask", "dask": "dask", "distributed": "dask",
          "mujoco": "mjcf", "numba": "fast"}


class MissingDependency(UrdfScrewError, ImportError):
    """An optional dependency (an extra of urdfscrew) is not installed.

    Also an :class:`ImportError`, so code catching that keeps working.

    Attributes:
        module: the import name (``"plotly"``).
        extra: the extra that installs it (``"view"``), or None.
        purpose: what needed it (``"the view (--html)"``).
    """

    def __init__(self, module: str, purpose: str) -> None:
        self.module, self.purpose = module, purpose
        self.extra = EXTRAS.get(module.partition(".")[0])
        how = (f"pip install 'urdfscrew[{self.extra}]' (or pip install {module})"
               if self.extra else f"pip install {module}")
        super().__init__(f"{purpose} needs {module}, which is not installed: {how}")


def require(module: str, purpose: str) -> None:
    """Check that an optional dependency can be imported, without importing it.

    Meant to run before any work, so that a missing extra fails at once rather than after a
    long computation. A module set to None in ``sys.modules`` counts as missing.

    Raises:
        MissingDependency: ``module`` is not installed.
    """
    try:
        found = importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):  # a parent package missing, or a module without spec
        found = False
    if not found:
        raise MissingDependency(module, purpose)
