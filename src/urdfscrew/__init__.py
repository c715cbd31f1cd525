"""urdfscrew: screw-theory analysis of URDF mechanisms, backed by Pinocchio.

Conventions (used everywhere): ray coordinates, direction first. A line is ``(s ; r × s)``, a
couple ``(0 ; s)``, a twist ``(ω ; v_O)``, a wrench ``(f ; m_O)``; the reciprocal product is
``a ∘ b = a_s · b_0 + b_s · a_0``. Pinocchio's linear-first ``Motion`` is converted in
:mod:`urdfscrew.pinocchio_adapter` only.
"""

from . import pairs
from .analysis import Analysis, analyse
from .assembly import ASSEMBLY_TOL, assemble
from .description import LoopJointSpec, MechanismDescription, read_description
from .errors import (
    AnalysisError,
    AssemblyError,
    ModelError,
    ScrewError,
    UrdfScrewError,
    UsageError,
)
from .loading import load
from .mechanism import Configuration, JointScrew, Mechanism
from .mobility import LimbMobility, MobilityResult, lie_bracket, platform_mobility
from .screw_systems import DEFAULT_TOL, Scale, ScrewSystem
from .screws import Screw, couple, line, reciprocal_product, screw

__version__ = "0.1.0"

__all__ = [
    "ASSEMBLY_TOL",
    "DEFAULT_TOL",
    "Analysis",
    "AnalysisError",
    "AssemblyError",
    "Configuration",
    "JointScrew",
    "LimbMobility",
    "LoopJointSpec",
    "Mechanism",
    "MechanismDescription",
    "MobilityResult",
    "ModelError",
    "Scale",
    "Screw",
    "ScrewError",
    "ScrewSystem",
    "UrdfScrewError",
    "UsageError",
    "analyse",
    "assemble",
    "couple",
    "lie_bracket",
    "line",
    "load",
    "pairs",
    "platform_mobility",
    "read_description",
    "reciprocal_product",
    "screw",
]
