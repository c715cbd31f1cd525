"""File formats: every reader turns a model file into one mechanism description.

Modules: ``mechanism_format`` (the urdfscrew dialect: URDF plus ``<loop_joint>``,
``<mechanism>``, ``<actuator>``; the description), ``registry`` (which reader reads a file),
``translation`` (what readers share: the user's options, validating a translation),
``native_reader`` (the dialect itself), ``epr``, ``onshape``, ``mjcf``, ``urdfplus``, ``sdf``
(the readers of other formats; ``sdf_model`` and ``sdf_elements`` read SDFormat, also for
``gazebo``, the Gazebo joints of an URDF; ``rigid_transforms`` their frames; ``mjcf_assets``
an MJCF whose mesh files are missing), ``models`` (where model files come from;
``example_robots`` names every robot of example-robot-data), ``xacro_rendering``,
``xacro_expressions``, ``xacro_limits`` and ``xacro_patching`` (rendering xacro, confined and
bounded; ``ros_packages`` finds the packages ``$(find)`` names). Nothing here knows of screws
or Pinocchio models of the mechanism: a reader only translates.
"""

from .mechanism_format import LoopJointSpec, MechanismDescription, read_description
from .models import ModelSource, resolve_model
from .registry import READERS, ReadOptions, detect, read

__all__ = [
    "LoopJointSpec",
    "MechanismDescription",
    "ModelSource",
    "READERS",
    "ReadOptions",
    "detect",
    "read",
    "read_description",
    "resolve_model",
]
