"""urdfscrew: screw-theory analysis of URDF mechanisms, backed by Pinocchio.

Conventions (used everywhere): ray coordinates, direction first. A line is ``(s ; r × s)``, a
couple ``(0 ; s)``, a twist ``(ω ; v_O)``, a wrench ``(f ; m_O)``; the reciprocal product is
``a ∘ b = a_s · b_0 + b_s · a_0``. Pinocchio's linear-first ``Motion`` is converted in
:mod:`urdfscrew.mechanism.pinocchio_adapter` only.
"""

from .analysis.many import analyse_many
from .analysis.mechanism_analysis import Analysis, analyse
from .analysis.mobility import LimbMobility, MobilityResult, lie_bracket, platform_mobility
from .closure.assembly import ASSEMBLY_TOL, assemble
from .errors import (
    AnalysisError,
    AssemblyError,
    MissingDependency,
    ModelError,
    ScrewError,
    UrdfScrewError,
    UsageError,
)
from .figures.map_plot import plot_map
from .figures.pictures import draw, plot_sweep
from .formats.mechanism_format import LoopJointSpec, MechanismDescription, read_description
from .maps.boundaries import BoundaryPoint
from .maps.grids import Axis
from .maps.map_result import MapResult
from .maps.storage import load_map
from .maps.workspace import workspace_map
from .mechanism.loading import load
from .mechanism.mechanism import Configuration, JointScrew, Mechanism
from .mechanism.urdf_writer import urdf_from_mechanism, write_urdf
from .screws import pairs
from .screws.screw import Screw, couple, line, reciprocal_product, screw
from .screws.systems import DEFAULT_TOL, Scale, ScrewSystem
from .sweeps.events import SweepEvent
from .sweeps.paths import Path, linear_path, read_trajectory
from .sweeps.sweeping import SweepResult, sweep


def view(mech, state_or_sweep=None, *args, **kwargs):
    """The interactive view (:func:`urdfscrew.figures.view`); plotly is imported on first use.

    The module :mod:`urdfscrew.figures.interactive` is loaded on the first call, not with the
    package; its function then replaces this one as ``urdfscrew.view``.
    """
    import sys

    from .figures.interactive import view as _view

    sys.modules[__name__].view = _view
    return _view(mech, state_or_sweep, *args, **kwargs)


__version__ = "0.1.0"

__all__ = [
    "ASSEMBLY_TOL",
    "DEFAULT_TOL",
    "Analysis",
    "AnalysisError",
    "AssemblyError",
    "Axis",
    "BoundaryPoint",
    "Configuration",
    "JointScrew",
    "LimbMobility",
    "LoopJointSpec",
    "MapResult",
    "Mechanism",
    "MechanismDescription",
    "MissingDependency",
    "MobilityResult",
    "ModelError",
    "Path",
    "Scale",
    "Screw",
    "ScrewError",
    "ScrewSystem",
    "SweepEvent",
    "SweepResult",
    "UrdfScrewError",
    "UsageError",
    "analyse",
    "analyse_many",
    "assemble",
    "couple",
    "draw",
    "lie_bracket",
    "line",
    "linear_path",
    "load",
    "load_map",
    "pairs",
    "platform_mobility",
    "plot_map",
    "plot_sweep",
    "read_description",
    "read_trajectory",
    "reciprocal_product",
    "screw",
    "sweep",
    "urdf_from_mechanism",
    "view",
    "workspace_map",
    "write_urdf",
]
