"""Kinematic pairs (seed §3.1, plus the helical pair): motion and constraint systems.

Each constructor places a pair in space and returns a :class:`KinematicPair` whose ``motion`` is
the span of its joint twists and whose ``constraint`` is the reciprocal system of wrenches it
can transmit. Orders of the constraint systems: R 5, P 5, H 5, C 4, U 4, S 3, E 3.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ScrewError
from .screw import Screw, check_vector, couple, line, screw, unit_vector
from .systems import ScrewSystem


@dataclass(frozen=True)
class KinematicPair:
    """A kinematic pair placed in space.

    Attributes:
        symbol: one letter: R, P, C, U, S, E (planar) or H.
        name: e.g. "revolute".
        twists: the joint's elementary twists (one per DOF), ray coordinates.
        motion: the span of ``twists`` (order = DOF).
        constraint: the reciprocal system (order 6 - DOF): wrenches the pair transmits.
    """

    symbol: str
    name: str
    twists: tuple[Screw, ...]
    motion: ScrewSystem
    constraint: ScrewSystem

    @property
    def dof(self) -> int:
        """Degrees of freedom of the pair."""
        return self.motion.order

    def to_dict(self) -> dict:
        """JSON-ready summary of the pair's motion and constraint systems."""
        return {
            "symbol": self.symbol,
            "name": self.name,
            "dof": self.dof,
            "motion": self.motion.to_dict("twist"),
            "constraint": self.constraint.to_dict("wrench"),
        }


def _make(symbol: str, name: str, twists: list[Screw], length: float | None) -> KinematicPair:
    motion = ScrewSystem([t.vector for t in twists], length=length)
    return KinematicPair(symbol, name, tuple(twists), motion, motion.reciprocal())


def _perpendicular_pair(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    a = np.cross(n, helper)
    a /= np.linalg.norm(a)
    return a, np.cross(n, a)


def revolute(axis: object, point: object, length: float | None = None) -> KinematicPair:
    """Revolute pair R: a rotation about the line through ``point`` along ``axis``."""
    return _make("R", "revolute", [line(axis, point)], length)


def prismatic(axis: object, length: float | None = None) -> KinematicPair:
    """Prismatic pair P: a translation along ``axis``."""
    return _make("P", "prismatic", [couple(axis)], length)


def helical(
    axis: object, point: object, pitch: float, length: float | None = None
) -> KinematicPair:
    """Helical pair H of ``pitch`` (length per radian) about the line through ``point``."""
    return _make("H", "helical", [screw(axis, point, pitch)], length)


def cylindrical(axis: object, point: object, length: float | None = None) -> KinematicPair:
    """Cylindrical pair C: rotation about and translation along one line."""
    return _make("C", "cylindrical", [line(axis, point), couple(axis)], length)


def universal(
    axis1: object, axis2: object, point: object, length: float | None = None
) -> KinematicPair:
    """Universal pair U: rotations about two intersecting axes through ``point``.

    Raises:
        ScrewError: if the axes are parallel.
    """
    a1, a2 = unit_vector(axis1, "first axis"), unit_vector(axis2, "second axis")
    if np.linalg.norm(np.cross(a1, a2)) < 1e-9:
        raise ScrewError("universal pair axes must not be parallel")
    return _make("U", "universal", [line(a1, point), line(a2, point)], length)


def spherical(point: object, length: float | None = None) -> KinematicPair:
    """Spherical pair S: rotations about every line through ``point``."""
    p = check_vector(point, 3, "point")
    return _make("S", "spherical", [line(e, p) for e in np.eye(3)], length)


def planar(
    normal: object, point: object = (0.0, 0.0, 0.0), length: float | None = None
) -> KinematicPair:
    """Planar pair E: two translations in the plane normal to ``normal`` and a rotation about it.

    ``point`` places the rotation axis; the span does not depend on it.
    """
    n = unit_vector(normal, "plane normal")
    a, b = _perpendicular_pair(n)
    return _make("E", "planar", [couple(a), couple(b), line(n, point)], length)


#: Symbol -> (name, constructor) of every pair of the catalogue.
CATALOGUE = {
    "R": ("revolute", revolute),
    "P": ("prismatic", prismatic),
    "C": ("cylindrical", cylindrical),
    "U": ("universal", universal),
    "S": ("spherical", spherical),
    "E": ("planar", planar),
    "H": ("helical", helical),
}


def standard_pairs(pitch: float = 0.1) -> list[KinematicPair]:
    """The seven pairs in a standard placement: axes along z through the origin (U: x then y).

    Args:
        pitch: the helical pair's pitch (length units per radian).
    """
    z, o = (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)
    return [
        revolute(z, o),
        prismatic(z),
        cylindrical(z, o),
        universal((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), o),
        spherical(o),
        planar(z, o),
        helical(z, o, pitch),
    ]
