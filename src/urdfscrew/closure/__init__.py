"""Closing loops: the closure equations and every way of solving them.

Modules: ``equations`` (loop and pose residuals and their Jacobians), ``closing`` (damped
Newton from a guess), ``assembly`` (:func:`assemble`: actuators held, poses reached, the
nearest assembly mode), ``mounting`` (files drawn with their loops open), ``folds`` (where the
closure loses rank with the driven coordinates held), ``continuation`` (fast re-assembly along a
path), ``freedoms`` (the first-order freedoms: the closure Jacobian's null space).
"""

from .assembly import POSE_TOL, assemble
from .equations import ASSEMBLY_TOL, closure_equations

__all__ = ["ASSEMBLY_TOL", "POSE_TOL", "assemble", "closure_equations"]
