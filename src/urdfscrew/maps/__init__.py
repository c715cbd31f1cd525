"""Workspace maps: singularity fields over grids of actuator values, poses or q.

Modules: ``grids`` (axes and chunks), ``cells`` (assembling and analysing a chunk),
``boundaries`` (singular points on the grid's edges), ``execution`` (here, local processes or
Dask), ``map_result`` (the result as frozen data), ``storage`` (``.npz``/``.zarr``, resuming),
``workspace`` (:func:`workspace_map`).
"""

from .boundaries import BoundaryPoint
from .grids import Axis
from .map_result import MapResult
from .storage import load_map
from .workspace import workspace_map

__all__ = ["Axis", "BoundaryPoint", "MapResult", "load_map", "workspace_map"]
