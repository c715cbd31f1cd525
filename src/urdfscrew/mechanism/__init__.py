"""The mechanism: a Pinocchio model of the URDF tree plus its loop joints, and its kinematics.

Modules: ``mechanism`` (the :class:`Mechanism`), ``configuration`` (an assembled
configuration), ``kinematic_graph`` (bodies, joints, limbs, velocity-level closure),
``loop_joints`` (closure residuals and screws), ``pinocchio_adapter`` (the one reordering of
Pinocchio's ``(v ; ω)``), ``batched_kinematics`` (forward kinematics of N configurations),
``poses`` (the pose convention), ``free_flyer``, ``constraint_models`` (Pinocchio's own closure
constraints), ``loading`` (:func:`load`: a name or file to a mechanism) and ``urdf_writer``.
"""

from .configuration import Configuration, JointScrew
from .loading import load
from .mechanism import Mechanism
from .urdf_writer import urdf_from_mechanism, write_urdf

__all__ = ["Configuration", "JointScrew", "Mechanism", "load", "urdf_from_mechanism", "write_urdf"]
