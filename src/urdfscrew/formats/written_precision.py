"""The precision a model file writes its geometry to, read from the digits it writes.

A file that closes its loops exactly may still write its axes and positions rounded (an MJCF
``connect`` anchored on bodies, whose second point MuJoCo computes from the first; a URDF loop
joint placed by a computed frame): axes meant to meet then miss each other by the rounding, and
no closure gap shows it (:mod:`urdfscrew.closure.mounting` sees none). This module reads the
rounding from the text, once, at load.

**The numbers read** are those that place the kinematics, in every format: the attributes
``xyz``, ``rpy``, ``pos``, ``quat``, ``axis``, ``euler``, ``axisangle``, ``xyaxes``, ``zaxis``,
``anchor``, ``relpose`` and the text of ``<pose>`` and ``<xyz>`` elements (SDF), except inside
``<inertial>``, ``<inertia>``, ``<visual>``, ``<collision>`` and ``<geom>`` (mass and looks
place no axis).

**The digits rule.** A number's significant digits ``d`` are counted from its first to its last
non-zero digit (``0.350000`` and ``1500`` have 2). A number with ``d <`` :data:`ROUNDED_DIGITS`
(``0.35``, ``1``, ``-0.0254``) is taken as exact: a designer's value, which rounding to 5 or
more digits leaves as written. A number with ``d ≥`` :data:`FULL_DIGITS` is a double written in
full (``repr``): exact to the double. Every other number is rounded: its relative rounding is
at most ``½ · 10^(1 − p)`` of its size, ``p`` its written digits, except that a number one digit
shorter than other rounded numbers of the file is read at their digits (``%g`` drops a last
digit 0: in a file written to 6 digits one number in ten shows 5). The file's precision
``ε`` is the largest of these: a position is then rounded by at most ``ε S`` (``S`` the size of
the file's coordinates), a unit axis by at most ``ε`` per component.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

#: Fewer significant digits than this: a number taken as exact (a designer's value).
ROUNDED_DIGITS = 5
#: This many significant digits or more: a double written in full, exact.
FULL_DIGITS = 15
#: The attributes whose numbers place the kinematics (module docstring).
GEOMETRY_ATTRIBUTES = frozenset({"xyz", "rpy", "pos", "quat", "axis", "euler", "axisangle",
                                 "xyaxes", "zaxis", "anchor", "relpose"})
#: Elements whose text holds such numbers (SDF).
GEOMETRY_TEXTS = frozenset({"pose", "xyz"})
#: Elements whose subtree places no axis.
SKIPPED = frozenset({"inertial", "inertia", "visual", "collision", "geom"})

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


@dataclass(frozen=True)
class WrittenPrecision:
    """The rounding of a file's geometry (module docstring).

    Attributes:
        relative: ``ε``, the largest relative rounding of a number (unit-free).
        digits: the fewest significant digits of a rounded number (after the ``%g`` rule).
        rounded: how many geometry numbers are rounded.
        numbers: how many geometry numbers were read.
    """

    relative: float
    digits: int
    rounded: int
    numbers: int

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"relative": self.relative, "digits": self.digits, "rounded": self.rounded,
                "numbers": self.numbers}


def significant_digits(token: str) -> tuple[int, int]:
    """``(d, p)`` of a number's text: digits without trailing zeros, and as written.

    Leading zeros never count; ``p`` keeps the trailing zeros of a fractional part
    (``0.123450``: ``(5, 6)``), ``d`` drops them (and an integer's: ``1500``: ``(2, 2)``).
    """
    mantissa = re.split(r"[eE]", token.lstrip("+-"))[0]
    digits = mantissa.replace(".", "").lstrip("0")
    stripped = digits.rstrip("0")
    written = len(digits) if "." in mantissa else len(stripped)
    return len(stripped), written


def geometry_numbers(text: str) -> list[str]:
    """The number tokens of a file's geometry (module docstring); [] if it is not XML."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError:
        return []
    out: list[str] = []
    stack = [root]
    while stack:
        el = stack.pop()
        tag = el.tag.rsplit("}", 1)[-1] if isinstance(el.tag, str) else ""
        if tag in SKIPPED:
            continue
        for name, value in el.attrib.items():
            if name in GEOMETRY_ATTRIBUTES:
                out += _NUMBER.findall(value)
        if tag in GEOMETRY_TEXTS and el.text:
            out += _NUMBER.findall(el.text)
        stack.extend(el)
    return out


def written_precision(text: str) -> WrittenPrecision | None:
    """The precision of the geometry a model file writes, or None when it is exact.

    Args:
        text: the file's text as read (xacro rendered): URDF, SDF or MJCF.
    """
    tokens = geometry_numbers(text)
    written = []
    for token in tokens:
        d, p = significant_digits(token)
        if ROUNDED_DIGITS <= d < FULL_DIGITS:
            written.append(p)
    if not written:
        return None
    present = set(written)
    digits = [p + 1 if p + 1 in present else p for p in written]
    fewest = min(digits)
    return WrittenPrecision(0.5 * 10.0 ** (1 - fewest), fewest, len(written), len(tokens))


__all__ = ["WrittenPrecision", "geometry_numbers", "significant_digits", "written_precision"]
