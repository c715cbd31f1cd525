"""A workspace map's result: the grid-shaped arrays and the boundary points, as frozen data.

:func:`urdfscrew.maps.workspace.workspace_map` computes it, :func:`urdfscrew.maps.storage.load_map`
reads it back from a ``.npz`` or ``.zarr`` store (whose keys are :meth:`MapResult.keys`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from .boundaries import BoundaryPoint
from .cells import REASONS
from .grids import CHUNK_CELLS, Axis

#: Array names of a map, besides ``q``.
ARRAYS = ("reachable", "reason", "dof", "translations", "rotations", "constraint_order",
          "locked_dof", "lie_closed", "index_inverse", "index_direct", "index_constraint",
          "inverse", "direct", "constraint", "underactuated")


@dataclass(frozen=True)
class MapResult:
    """A workspace map: arrays shaped like the grid, and the boundary points.

    Every array has the grid's shape (``q`` one more axis of ``nq``). They are numpy arrays, or
    Zarr arrays (read lazily, same indexing) for a map kept in a ``.zarr`` store.

    Attributes:
        model: model name.
        over: "actuators", "pose" or "q".
        axes: the grid's axes.
        fixed: the held value of every coordinate not on an axis, by name (the value given,
            else the drawn configuration's); for a q map, the joints held besides the axes'.
        actuators: the actuated joints of the analysis.
        reachable: bools: the cell was assembled.
        reason: int8: 0 where reachable, else the :data:`~urdfscrew.maps.cells.REASONS` code.
        dof, translations, rotations, constraint_order, locked_dof: int16 (-1 where not
            reachable; ``locked_dof`` also -1 without actuators).
        lie_closed, inverse, direct, constraint, underactuated: bools (False where not
            reachable).
        index_inverse, index_direct, index_constraint: float64 (NaN where not reachable).
        q: float64, the assembled configurations (NaN where not reachable).
        boundaries: the singular points located on the grid's edges.
        generic_constraint_order: the platform constraint order away from CS used.
        tol: the rank tolerance used.
        length: the characteristic length.
        unreachable: per reason code, ``(count, first error message)``.
        notes: warnings in words.
        chunk_cells: cells per chunk.
        resumed_chunks: chunks read back from the output of an earlier run.
        followed: for a pose map of named coordinates, the pose coordinates not given, which
            followed the motion; for a q map, the free joints not held (solved at each cell);
            empty otherwise.
        platform_pose: grid + (6,), float64: each cell's platform pose ``x y z roll pitch
            yaw`` (the pose convention; NaN where not reachable), derived from ``q`` when the
            arrays are in memory (kept in a ``.npz``; None for a map kept in a ``.zarr``).
        pose_deviation: grid, float64: for a pose map, each cell's pose deviation (the
            given coordinates' distance to the cell's values, angles times ``L``; NaN where
            not reachable); None otherwise, or as ``platform_pose``.
        boundaries_searched: False when the grid's edges were not searched for boundary
            points (``boundaries=False``, ``--no-boundaries``): ``boundaries`` is then empty.
        read_back: True when the output already held this map complete: it was read back
            whole, nothing was computed and the file was not written again.
    """

    model: str
    over: str
    axes: tuple[Axis, ...]
    fixed: dict[str, float]
    actuators: tuple[str, ...]
    reachable: np.ndarray
    reason: np.ndarray
    dof: np.ndarray
    translations: np.ndarray
    rotations: np.ndarray
    constraint_order: np.ndarray
    locked_dof: np.ndarray
    lie_closed: np.ndarray
    index_inverse: np.ndarray
    index_direct: np.ndarray
    index_constraint: np.ndarray
    inverse: np.ndarray
    direct: np.ndarray
    constraint: np.ndarray
    underactuated: np.ndarray
    q: np.ndarray
    boundaries: tuple[BoundaryPoint, ...]
    generic_constraint_order: int | None
    tol: float
    length: float
    unreachable: dict[int, tuple[int, str]] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    chunk_cells: int = CHUNK_CELLS
    resumed_chunks: int = 0
    followed: tuple[str, ...] = ()
    platform_pose: np.ndarray | None = None
    pose_deviation: np.ndarray | None = None
    boundaries_searched: bool = True
    read_back: bool = False

    def __repr__(self) -> str:
        """A short summary (the arrays are not printed)."""
        reach = np.asarray(self.reachable)
        axes = ", ".join(f"{a.name}={a.lo:g}:{a.hi:g}:{a.n}" for a in self.axes)
        return (f"MapResult(model={self.model!r}, over={self.over!r}, axes=({axes}),"
                f" cells={reach.size}, reachable={int(reach.sum())},"
                f" boundaries={len(self.boundaries)})")

    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape."""
        return tuple(a.n for a in self.axes)

    def arrays(self) -> dict[str, np.ndarray]:
        """Every grid-shaped array by name (:data:`~urdfscrew.maps.storage.ARRAYS` and ``q``)."""
        return {name: getattr(self, name) for name in (*ARRAYS, "q")}

    def meta(self) -> dict:
        """The map's description besides its arrays (JSON-ready)."""
        return {"model": self.model, "over": self.over, "axes": [a.to_dict() for a in self.axes],
                "shape": list(self.shape), "fixed": dict(self.fixed),
                "actuators": list(self.actuators),
                "generic_constraint_order": self.generic_constraint_order,
                "tolerance": {"rank": self.tol}, "length": self.length,
                "reasons": list(REASONS),
                "unreachable": {str(k): {"cells": c, "first_error": m}
                                for k, (c, m) in self.unreachable.items()},
                "notes": list(self.notes), "chunk_cells": self.chunk_cells,
                "resumed_chunks": self.resumed_chunks, "followed": list(self.followed),
                "boundaries_searched": self.boundaries_searched}

    def to_dict(self, arrays: bool = True) -> dict:
        """JSON of ``urdfscrew map --json``.

        :meth:`meta`, the counts, the boundary points and (with ``arrays``) every array as
        nested lists (NaN as null; ``q`` left out).
        """
        out = self.meta()
        reach = np.asarray(self.reachable)
        out["cells"] = int(reach.size)
        out["reachable_cells"] = int(reach.sum())
        out["boundaries"] = [p.to_dict() for p in self.boundaries]
        out["read_back"] = self.read_back
        if arrays:
            out["arrays"] = {}
            extra = [n for n in ("platform_pose", "pose_deviation")
                     if getattr(self, n) is not None]
            for name in (*ARRAYS, *extra):
                a = np.asarray(getattr(self, name))
                if a.dtype.kind == "f":
                    a = np.where(np.isnan(a), None, a).astype(object)
                out["arrays"][name] = a.tolist()
        return out

    def keys(self, definition: dict | None = None) -> dict[str, np.ndarray]:
        """The stored keys of the map (:mod:`urdfscrew.maps.storage`), arrays read in full."""
        b = self.boundaries
        n_axes, nq = len(self.axes), int(np.asarray(self.q).shape[-1])
        meta = self.meta()
        meta["definition"] = definition
        out = {name: np.asarray(a) for name, a in self.arrays().items()}
        for name in ("platform_pose", "pose_deviation"):  # derived from q, kept when known
            if getattr(self, name) is not None:
                out[name] = np.asarray(getattr(self, name))
        out.update({
            "axis_names": np.array([a.name for a in self.axes]),
            "axis_lo": np.array([a.lo for a in self.axes]),
            "axis_hi": np.array([a.hi for a in self.axes]),
            "axis_n": np.array([a.n for a in self.axes]),
            "boundary_kind": np.array([p.kind for p in b], dtype="U3"),
            "boundary_axis": np.array([p.axis for p in b], dtype=str),
            "boundary_coordinates": np.array([p.coordinates for p in b]).reshape(-1, n_axes),
            "boundary_cell": np.array([p.cell for p in b], dtype=np.int64).reshape(-1, n_axes),
            "boundary_index": np.array([p.index for p in b], dtype=float),
            "boundary_reachable_edge": np.array([p.reachable_edge for p in b], dtype=bool),
            "boundary_q": np.array([p.q for p in b]).reshape(-1, nq),
            "boundaries_json": np.array(json.dumps([p.to_dict() for p in b])),
            "meta_json": np.array(json.dumps(meta)),
        })
        return out
