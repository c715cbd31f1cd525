"""The screw layer: screws in ray coordinates, screw systems and their rank decisions, in words.

Modules: ``screw`` (one screw: line, couple, pitch; the reciprocal product), ``systems`` (spans,
reciprocal, union, intersection), ``rank_decisions`` (the one place a singular value is judged),
``decision_frame`` (the normalised frame of those decisions), ``interpretation`` (couples and
lines inside a system), ``wording`` (the seed's geometric language), ``pairs`` (the kinematic
pairs, seed §3.1), ``motion_quotients`` (what a singular configuration gains, in simple screws).
"""

from . import pairs
from .screw import Screw, couple, lie_bracket, line, reciprocal_product, screw
from .systems import DEFAULT_TOL, Scale, ScrewSystem

__all__ = [
    "DEFAULT_TOL",
    "Scale",
    "Screw",
    "ScrewSystem",
    "couple",
    "lie_bracket",
    "line",
    "pairs",
    "reciprocal_product",
    "screw",
]
