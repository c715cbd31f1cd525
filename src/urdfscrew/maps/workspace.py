"""Workspace maps: singularity fields over a grid of actuator values, platform poses or q.

:func:`workspace_map` assembles every cell of a :class:`~urdfscrew.maps.grids.Grid` (by continuation
along the grid's lines, one assembly mode: :mod:`urdfscrew.maps.cells`), analyses the cells in
batches (:mod:`urdfscrew.batch.plan`), and locates the singular points on the grid's edges
(:mod:`urdfscrew.maps.boundaries`). Chunks run here, in local processes or as Dask tasks
(:mod:`urdfscrew.maps.execution`) and can be kept in a ``.npz`` or ``.zarr`` output that a re-run
resumes (:mod:`urdfscrew.maps.storage`). The numbers never depend on the scheduling.

Grids of the three kinds (``over``):

- ``"pose"``: axes among ``x y z roll pitch yaw`` (the pose convention of
  :mod:`urdfscrew.sweeps.paths`: length units; URDF roll-pitch-yaw in radians about the fixed
  axes). Unless the axes and fixed values name all six, the cells are named poses
  (:func:`urdfscrew.closure.assembly.assemble`): the axes and fixed coordinates must be free
  coordinates of the platform, the free coordinates named by neither are held at the drawn
  configuration's values, and the others follow the motion (``followed``);
- ``"actuators"``: axes named by actuated joints (radians or length units);
- ``"q"``: axes named by joints of one coordinate (by name, or as ``q<i>``: the joint whose
  coordinate is ``q[i]``). The axis joints and the ``fixed`` ones are held exactly at their
  values (as actuators are: the other joints are solved, a cell whose loops cannot close is
  not reachable); when they are fewer than the freedoms of the mechanism near the drawn
  configuration, more joints are held at the drawn values (the actuators first, then the
  joints the motion moves most: :func:`~urdfscrew.maps.q_axes.q_chart`), and the others
  follow (``followed``).

Coordinates not on an axis are held at ``fixed`` values, else at the drawn configuration's.
A q map is assembled as an actuator map of the joints it holds (:class:`MapJob` ``over``
"actuators", ``asked`` "q").

A map kept in an output remembers its definition (:func:`map_definition`: everything its
numbers depend on, the mechanism by its :func:`mechanism_fingerprint`); a re-run resumes it
only when the definition is the same (:mod:`urdfscrew.maps.storage`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pinocchio as pin

from ..analysis.mechanism_analysis import generic_orders_here
from ..analysis.singularities import GenericOrders
from ..closure.continuation_kernels import xyzrpy
from ..closure.pose_solve import check_given, generic_motion
from ..errors import AnalysisError, UsageError
from ..mechanism.batched_kinematics import BatchedKinematics
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import PoseGoal, complete_chart
from ..screws.systems import DEFAULT_TOL
from ..sweeps.paths import POSE_COLUMNS
from .boundaries import BoundaryPoint, lines_candidate
from .cell_limits import is_limits_note, limits_note
from .cells import BOOL_SERIES, FLOAT_SERIES, INT_SERIES, REASONS, MapJob, empty_arrays
from .execution import run_tasks
from .grids import CHUNK_CELLS, Axis, Grid, parse_axis
from .map_result import ARRAYS, MapResult
from .q_axes import q_chart, q_joint
from .storage import lines_digest, open_store

OVER = ("actuators", "pose", "q")


def _columns(mech: Mechanism, over: str, acts: tuple[str, ...]) -> tuple[str, ...]:
    if over == "pose":
        return POSE_COLUMNS
    if over == "actuators":
        if not acts:
            raise UsageError(f"{mech.name} has no actuators: name them with --actuators (or"
                             " map over pose or q)")
        return acts
    raise UsageError(f"over must be one of {', '.join(OVER)}, got {over!r}")  # q: q_chart


def _column_of(mech: Mechanism, over: str, columns: tuple[str, ...], name: str,
               what: str) -> int:
    if name in columns:
        return columns.index(name)
    accepted = {"pose": "the pose coordinates " + " ".join(POSE_COLUMNS),
                "actuators": "the actuators " + ", ".join(columns) + " (name others with"
                             " --actuators, or map over q)"}[over]
    raise UsageError(f"{what} '{name}' is not a coordinate of the map (--over {over}); accepted:"
                     f" {accepted}")


def _pose_columns(mech: Mechanism, q: np.ndarray, named: Sequence[str]) -> tuple[str, ...]:
    """The pose coordinates a pose map gives: all six, or ``named`` and the free ones held.

    ``named`` (the axes and fixed coordinates) must be free coordinates of the platform's
    generic motion near ``q`` (:func:`~urdfscrew.closure.pose_solve.check_given`); they are
    completed by the other free coordinates (greedy pivoting), held at the drawn values.
    """
    idx = sorted({POSE_COLUMNS.index(n) for n in named})
    if len(idx) == 6:
        return POSE_COLUMNS
    motion = generic_motion(mech, q, mech.rate_reduction())
    check_given(mech, PoseGoal.of({POSE_COLUMNS[i]: 0.0 for i in idx}), motion)
    chart = set(complete_chart(motion.tangent, idx)) | set(idx)
    return tuple(POSE_COLUMNS[i] for i in sorted(chart))


def _drawn_values(mech: Mechanism, over: str, columns: tuple[str, ...], q: np.ndarray
                  ) -> np.ndarray:
    if over == "pose":
        pose = mech.platform_xyzrpy(q)
        return np.array([pose[POSE_COLUMNS.index(c)] for c in columns])
    return np.array([mech.joint_value(q, c) for c in columns])  # actuators, or q's joints


def make_job(mech: Mechanism, axes: Sequence[Axis | str], over: str = "pose",
             fixed: Mapping[str, float] | None = None, actuators: Sequence[str] | None = None,
             tol: float | None = None, generic_constraint_order: int | None = None,
             start: Configuration | np.ndarray | None = None,
             chunk_cells: int = CHUNK_CELLS) -> MapJob:
    """The resolved definition of a map (the arguments of :func:`workspace_map`).

    Raises:
        UsageError: an unknown kind, axis or fixed name, a name both on an axis and fixed, or
            (a pose map naming fewer than six coordinates) a coordinate the platform does not
            move in freely.
        AnalysisError: the mechanism has no platform (a linkage: the cells' batched analysis
            follows a platform).
    """
    if over not in OVER:
        raise UsageError(f"over must be one of {', '.join(OVER)}, got {over!r}")
    grid = Grid(tuple(a if isinstance(a, Axis) else parse_axis(a) for a in axes))
    if int(chunk_cells) < 1:
        raise UsageError(f"chunk_cells must be at least 1, got {chunk_cells}")
    if mech.platform is None:  # the cells' batched analysis follows a platform
        raise AnalysisError(f"{mech.name}: no platform; a map's cells are analysed in batches,"
                            " which follow a platform (name one with --platform LINK, or"
                            " analyse the linkage at one configuration)")
    acts = mech.resolve_actuators(actuators)
    if over == "q":  # the joints held: named by the axes and fixed values (q<i> or names)
        axis_joints = [q_joint(mech, a.name, "axis") for a in grid.axes]
        if len(set(axis_joints)) < len(axis_joints):
            raise UsageError("two axes name the same coordinate")
        fixed_joints = {}
        for name, val in (fixed or {}).items():
            joint = q_joint(mech, name, "fixed value")
            if joint in axis_joints or joint in fixed_joints:
                raise UsageError(f"'{name}' is both on an axis and fixed; give it one or the"
                                 " other" if joint in axis_joints else
                                 f"'{name}' is fixed twice (as {joint} and q<i>)")
            fixed_joints[joint] = val
        fixed = fixed_joints
        columns = ()
    else:
        columns = _columns(mech, over, acts)
        axis_cols = tuple(_column_of(mech, over, columns, a.name, "axis") for a in grid.axes)
        if len(set(axis_cols)) < len(axis_cols):
            raise UsageError("two axes name the same coordinate")
        for name in fixed or {}:
            if columns[_column_of(mech, over, columns, name, "fixed value")] in grid.names:
                raise UsageError(f"'{name}' is both on an axis and fixed; give it one or the"
                                 " other")
    if start is None:  # the drawn configuration (mounted first when the file draws it open)
        state = mech.assemble()
    else:
        q0 = start.q if isinstance(start, Configuration) else mech.check_q(start)
        state = mech.assemble(q=q0)
    tol = DEFAULT_TOL if tol is None else float(tol)
    tol = max(tol, mech.rank_floor)  # decisions above a file's rounding (closure.mounting)
    asked = "q" if over == "q" else ""
    if over == "pose":  # the coordinates given; the others follow the motion
        columns = _pose_columns(mech, state.q, [a.name for a in grid.axes] + list(fixed or {}))
        axis_cols = tuple(columns.index(a.name) for a in grid.axes)
    if over == "q":  # held joints: assembled as an actuator map of them
        columns = q_chart(mech, state.q, [*axis_joints, *fixed], acts, tol)
        axis_cols = tuple(columns.index(j) for j in axis_joints)
        over = "actuators"
    drawn = _drawn_values(mech, over, columns, state.q)
    base = drawn.copy()
    for name, val in (fixed or {}).items():
        c = _column_of(mech, over, columns, name, "fixed value")
        if c in axis_cols:
            raise UsageError(f"'{name}' is both on an axis and fixed; give it one or the other")
        if not math.isfinite(float(val)):
            raise UsageError(f"fixed value {name} must be finite, got {val}")
        base[c] = float(val)
    generic = (GenericOrders(generic_constraint_order) if generic_constraint_order is not None
               else generic_orders_here(mech, state, tol)[0])  # as analyse and sweeps
    return MapJob(mech, over, grid, columns, axis_cols, base, drawn, state.q.copy(), acts, tol,
                  generic, int(chunk_cells), asked)


def mechanism_fingerprint(mech: Mechanism) -> str:
    """The SHA-256 (hex) of what a map's numbers depend on in ``mech``.

    Hashed: the Pinocchio model in Pinocchio's own serialisation (every joint, placement, axis,
    limit, inertia and frame: what the file, its xacro arguments and the reader options made
    of it), the loop joints, base, platform, mimic joints and default actuators, and the
    configuration the file draws. What the model does not hold (visuals, collisions,
    comments) does not change it; neither does assembling or mounting ``mech``.
    """
    desc = mech.description
    rest = {"loop_joints": [dataclasses.asdict(lj) for lj in mech.loop_joints],
            "base": mech.base, "platform": mech.platform, "actuators": list(mech.actuators),
            "mimic": {k: list(v) for k, v in sorted(mech.mimic.items())},
            "drawn": None if desc is None else [desc.drawn_q, desc.drawn_assembled]}
    h = hashlib.sha256(mech.model.saveToString().encode())
    h.update(json.dumps(rest, sort_keys=True,
                        default=lambda v: np.asarray(v, dtype=float).tolist()).encode())
    return h.hexdigest()


def software_versions() -> dict[str, str]:
    """The versions of urdfscrew and Pinocchio (a map's numbers depend on both)."""
    from importlib.metadata import PackageNotFoundError, version

    import pinocchio as pin

    try:
        ours = version("urdfscrew")
    except PackageNotFoundError:  # run from a source tree that is not installed
        ours = "unknown"
    return {"urdfscrew": ours, "pinocchio": str(pin.__version__)}


def map_definition(job: MapJob, fixed: Mapping[str, float]) -> dict:
    """What the numbers of the map ``job`` depend on, as JSON-ready data (kept in its store).

    The mechanism (:func:`mechanism_fingerprint`; its name and xacro arguments are kept to
    explain a difference), the kind, axes, held values, actuators, tolerance, chunk size,
    drawn configuration, generic order and the software versions (:func:`software_versions`);
    for a q map, the joints it holds (``held``: a store of a q map made before q maps held
    their axes, which closed the loops nearest each q, is not resumed).
    """
    g = job.generic.generic_constraint_order
    desc = job.mech.description
    held = {"held": list(job.columns)} if job.asked == "q" else {}  # a q map's joints held
    return {"model": job.mech.name, "mechanism": mechanism_fingerprint(job.mech),
            "xacro_args": dict(desc.args) if desc is not None else {},
            "over": job.asked or job.over,
            "axes": [a.to_dict() for a in job.grid.axes],
            "fixed": {k: float(v) for k, v in sorted(fixed.items())},
            "actuators": list(job.actuators), "tol": job.tol, "chunk_cells": job.chunk_cells,
            "nq": int(job.mech.model.nq), "drawn_q": [float(x) for x in job.drawn_q],
            "generic_constraint_order": None if g is None else int(g),
            "software": software_versions(), **held}


def _line_series(arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The sweep-style float series of lines (rows; flags 1.0 / 0.0, NaN where not reachable)."""
    ok = np.asarray(arrays["reachable"])
    out = {}
    for name in (*FLOAT_SERIES, *BOOL_SERIES):
        v = np.asarray(arrays[name], dtype=float).copy()
        v[~ok] = np.nan
        out[name] = v
    return out


def _boundary_tasks(job: MapJob, arrays: Mapping[str, np.ndarray]) -> list[tuple]:
    """Tasks locating the boundary points on the candidate lines along every axis.

    Each task ``("lines", groups)`` holds up to ``job.chunk_cells`` cells of lines, ``(axis,
    items)`` per axis it reaches: the lines of consecutive axes share a task (their searches
    then share the batched analyses of each refinement round).
    """
    grid = job.grid
    tasks: list[tuple] = []
    names = ("reachable", *FLOAT_SERIES, *BOOL_SERIES, "q")
    groups: list[tuple[int, list]] = []
    cells = 0

    def task() -> tuple:  # the lines gathered so far, by axis
        return ("lines", tuple((a, tuple(it)) for a, it in groups if it))

    for axis in range(len(grid.axes)):
        other = [i for i in range(len(grid.axes)) if i != axis]
        slab_axis = other[0] if other else None
        items: list = []
        groups.append((axis, items))
        for s in range(grid.shape[slab_axis] if slab_axis is not None else 1):
            if slab_axis is None:
                slab = {n: np.asarray(arrays[n][...]) for n in names}
            else:
                idx = (slice(None),) * slab_axis + (s,)
                slab = {n: np.asarray(arrays[n][idx]) for n in names}
            # In the slab the slab axis is gone: the line axis moves down by one if after it.
            ax_in = axis - (1 if slab_axis is not None and slab_axis < axis else 0)
            rest = [grid.shape[i] for i in other[1:]]
            # the slab's lines as rows, in the order of np.ndindex(*rest), chosen at once
            n = grid.shape[axis]
            lines = {nm: np.moveaxis(a, ax_in, -1).reshape(-1, n) for nm, a in slab.items()
                     if nm != "q"}
            lines["q"] = np.moveaxis(slab["q"], ax_in, -2).reshape(-1, n, slab["q"].shape[-1])
            series = _line_series(lines)
            for j in np.flatnonzero(lines_candidate(lines["reachable"], series)).tolist():
                sub = np.unravel_index(j, rest) if rest else ()
                outer = (s, *sub) if slab_axis is not None else ()
                items.append((tuple(int(i) for i in outer), lines["q"][j].copy(),  # not the
                              {k: v[j].copy() for k, v in series.items()}))  # slab's arrays
                cells += n
                if cells >= job.chunk_cells:
                    tasks.append(task())
                    items, cells = [], 0
                    groups = [(axis, items)]
    if any(it for _, it in groups):
        tasks.append(task())
    return tasks


def _task_lines(task: tuple) -> int:
    """The number of grid lines a boundary task searches."""
    return sum(len(items) for _, items in task[1])


#: Most memory (bytes) a map may hold: 4 GB. A larger map is kept in a Zarr store.
MAX_MAP_MEMORY = 4_000_000_000


def map_memory(grid: Grid, nq: int, zarr_store: bool = False) -> int:
    """About how many bytes :func:`workspace_map` holds for a map of ``grid``, ``nq`` coordinates.

    Held in memory (no output, or a ``.npz`` one, written when the map is complete): every
    array of the map (:func:`~urdfscrew.maps.cells.empty_arrays`: 41 bytes a cell, and 8 per
    coordinate of ``q``), the platform poses and pose deviations (56 bytes) and the summary's
    temporaries (24 bytes). Kept in a Zarr store (``zarr_store``), the arrays stay there: only
    the reachability and the reasons are read whole (2 bytes a cell).
    """
    if zarr_store:
        per_cell = 2
    else:
        per_cell = sum(a.nbytes for a in empty_arrays((1,), int(nq)).values()) + 7 * 8 + 3 * 8
    return per_cell * grid.size


def check_map_memory(grid: Grid, nq: int, out: str | None) -> None:
    """Refuse a map that would hold more than :data:`MAX_MAP_MEMORY` (:func:`map_memory`).

    Raises:
        UsageError: too much memory, with the estimate and the way out (a ``.zarr`` output).
    """
    zarr_store = out is not None and str(out).lower().rstrip("/").endswith(".zarr")
    need = map_memory(grid, nq, zarr_store)
    if need <= MAX_MAP_MEMORY:
        return
    held = " until the .npz is written" if out is not None and not zarr_store else ""
    raise UsageError(f"the map would hold about {need / 1e9:,.3g} GB in memory{held}"
                     f" ({grid.size:,} cells of {need // grid.size} bytes); at most"
                     f" {MAX_MAP_MEMORY / 1e9:g} GB are held: keep it in a Zarr store instead"
                     " (--out MAP.zarr; out= in workspace_map), written and read chunk by chunk")


def workspace_map(mech: Mechanism, axes: Sequence[Axis | str], over: str = "pose",
                  fixed: Mapping[str, float] | None = None,
                  actuators: Sequence[str] | None = None, executor=None, *, workers: int = 1,
                  tol: float | None = None, out: str | None = None, boundaries: bool = True,
                  progress: Callable[[int, int], None] | None = None,
                  chunk_cells: int = CHUNK_CELLS, generic_constraint_order: int | None = None,
                  start: Configuration | np.ndarray | None = None) -> MapResult:
    """The map of ``mech`` over a grid (module docstring).

    Args:
        mech: the mechanism.
        axes: the grid's axes, as :class:`~urdfscrew.maps.grids.Axis` or ``"NAME=LO:HI:N"``.
        over: "pose", "actuators" or "q".
        fixed: held values of coordinates not on an axis, by name.
        actuators: actuated joints (default: the model's).
        executor: run the chunks on this (a ``dask.distributed.Client`` or a
            ``concurrent.futures`` executor; default: here, or ``workers`` processes).
        workers: local processes when no executor is given.
        tol: rank tolerance (default 1e-9).
        out: keep the map in this ``.npz`` or ``.zarr``; a re-run with the same map resumes.
        boundaries: locate the singular points on the grid's edges.
        progress: called with (cells done, total cells) as chunks finish; then, when the
            boundary search has lines to search, with ``(0, lines)`` as it starts and
            (lines searched, lines) as they finish.
        chunk_cells: cells per chunk (the work and storage unit; the numbers do not depend on
            it).
        generic_constraint_order: the platform constraint order away from CS (default: found
            near the drawn configuration).
        start: the drawn configuration to follow (default: the model's).

    Raises:
        UsageError: bad axes, names or outputs (:func:`make_job`, :func:`open_store`), or a map
            held in memory larger than :data:`MAX_MAP_MEMORY` (:func:`check_map_memory`).
        AssemblyError: the drawn configuration cannot be assembled.
    """
    fixed = dict(fixed or {})
    check_map_memory(Grid(tuple(a if isinstance(a, Axis) else parse_axis(a) for a in axes)),
                     mech.model.nq, out)  # before any work
    job = make_job(mech, axes, over, fixed, actuators, tol, generic_constraint_order, start,
                   chunk_cells)
    definition = map_definition(job, fixed) if out else None  # kept in a store only
    store = open_store(out, definition) if out else None
    grid = job.grid
    blocks = grid.chunks(job.chunk_cells)
    zarr_store = store is not None and store.streams
    nq = mech.model.nq
    arrays = None if zarr_store else empty_arrays(grid.shape, nq)
    done = store.done_chunks(len(blocks)) if store is not None else set()
    messages: dict[int, str] = {}
    complete = getattr(store, "complete", False) and not zarr_store
    reused = None  # a complete map's boundary points and meta, read back
    if complete:
        arrays = store.read_complete()
        reused = store.read_boundaries() if boundaries else None
        meta = reused[1] if reused is not None else store.meta
        messages = {int(r): str(u.get("first_error", ""))
                    for r, u in dict(meta.get("unreachable", {})).items()}
    n_done = 0

    def place(k: int, arr, msgs) -> None:
        nonlocal n_done
        if arrays is not None and arr is not None:
            for name, a in arr.items():
                arrays[name][blocks[k]] = a
        for r, m in sorted(msgs.items()):
            messages.setdefault(int(r), m)
        n_done += int(np.prod([s.stop - s.start for s in blocks[k]]))
        if progress:
            progress(n_done, grid.size)

    damaged = 0
    for k in sorted(done):
        if complete:
            place(k, None, {})
            continue
        got = store.read_chunk(k)
        if got is None:  # not whole (an array missing, truncated or changed): computed again
            done.discard(k)
            damaged += 1
            continue
        place(k, None if zarr_store else got[0], got[1])
    tasks = [("chunk", k, store) for k in range(len(blocks)) if k not in done]
    for i, res in run_tasks(job, tasks, workers, executor):
        place(tasks[i][1], res.arrays, res.messages)
    if zarr_store:
        arrays = store.arrays()
    assert arrays is not None
    points: list[BoundaryPoint] = []
    notes: list[str] = []
    note_out: list[str] = []
    searched = False  # the boundary search ran (else a complete map's points are read back)
    if reused is not None:
        points = [BoundaryPoint.from_dict(p, mech.length) for p in reused[0]]
        note_out = [n for n in reused[1].get("notes", ()) if not _cell_note(n)]
    elif boundaries:
        searched = True
        btasks = _boundary_tasks(job, arrays)
        found: dict[int, tuple[list[BoundaryPoint], list[str]]] = {}
        digests = [lines_digest(t) for t in btasks] if store is not None else []
        for i in range(len(digests)):  # resumed: the boundary tasks an earlier run finished
            kept = store.read_lines(i, digests[i])
            if kept is not None:
                found[i] = ([BoundaryPoint.from_dict(p, mech.length) for p in kept["points"]],
                            list(kept["notes"]))
        n_lines = sum(_task_lines(t) for t in btasks)
        lines_done = sum(_task_lines(btasks[i]) for i in found)
        if progress and n_lines:
            progress(0, n_lines)  # the boundary search starts: counted in lines searched
            if lines_done:
                progress(lines_done, n_lines)
        todo = [i for i in range(len(btasks)) if i not in found]
        for j, res in run_tasks(job, [btasks[i] for i in todo], workers, executor):
            i = todo[j]
            found[i] = res
            if store is not None:
                store.write_lines(i, digests[i], {"points": [p.to_dict() for p in res[0]],
                                                  "notes": list(res[1])})
            lines_done += _task_lines(btasks[i])
            if progress:
                progress(lines_done, n_lines)
        for i in range(len(btasks)):
            points += found[i][0]
            notes += found[i][1]
        note_out = _summarise_notes(notes)
    points.sort(key=lambda p: (grid.names.index(p.axis), p.cell, p.kind))
    reason = np.asarray(arrays["reason"][...])
    unreachable = {r: (int(np.sum(reason == r)), messages.get(r, ""))
                   for r in range(1, len(REASONS)) if np.any(reason == r)}
    if damaged:
        note_out.insert(0, DAMAGED_NOTE.format(damaged=damaged, out=out))
    if not np.asarray(arrays["reachable"][...]).any():
        note_out.insert(0, NO_CELL_NOTE)
    beyond = limits_note(mech, grid, arrays["q"], arrays["reachable"], blocks)
    if beyond is not None:
        note_out.insert(0, beyond)
    gco = job.generic.generic_constraint_order
    held = {job.columns[c]: float(job.base[c]) for c in range(len(job.columns))
            if c not in job.axis_columns}
    followed = (tuple(c for c in POSE_COLUMNS if c not in job.columns) if over == "pose" else
                tuple(j for j in mech.free_joints if j not in job.columns) if over == "q" else ())
    poses, deviations = (None, None) if zarr_store else pose_arrays(job, arrays)
    result = MapResult(mech.name, over, grid.axes, held, job.actuators,
                       *(arrays[name] for name in ARRAYS), arrays["q"], tuple(points),
                       None if gco is None else int(gco), job.tol, float(mech.length),
                       unreachable, tuple(note_out), job.chunk_cells, len(done), followed,
                       poses, deviations, bool(boundaries), complete and not searched)
    if not result.read_back and store is not None:  # a complete map: nothing new to write
        store.finish(result.keys(definition))
    return result


def pose_arrays(job: MapJob, arrays: Mapping[str, np.ndarray]
                ) -> tuple[np.ndarray, np.ndarray | None]:
    """Each reachable cell's platform pose (grid + (6,)) and, for a pose map, pose deviation.

    From the cells' ``q`` (forward kinematics): the pose in the convention of
    :func:`urdfscrew.mechanism.poses.pose_se3`, and the deviation as assembly measures it
    (:class:`~urdfscrew.mechanism.poses.PoseGoal`: the given coordinates' differences from the
    cell's values, angles times ``L``). NaN where a cell is not reachable.
    """
    mech = job.mech
    reach = np.asarray(arrays["reachable"])
    qs = np.asarray(arrays["q"])
    poses = np.full((*reach.shape, 6), np.nan)
    devs = np.full(reach.shape, np.nan) if job.over == "pose" else None
    named = len(job.columns) < 6
    batched = platform_poses(mech, qs[reach])
    if batched is not None:
        poses[reach] = batched
    cells = zip(*np.nonzero(reach), strict=True) if batched is None or devs is not None else ()
    for index in cells:  # what the batch did not give (none for an actuator or q map)
        q = qs[index]
        if batched is None:
            poses[index] = mech.platform_xyzrpy(q)
        if devs is not None:
            values = job.values(index)
            target = (dict(zip(job.columns, values, strict=True)) if named else
                      np.array([values[job.columns.index(c)] for c in POSE_COLUMNS]))
            goal = PoseGoal.of(target)
            d = goal.error(pin.SE3(mech.platform_pose(q)), mech.length)
            devs[index] = float(np.linalg.norm(d[list(goal.given)]))
    return poses, devs


#: Configurations per block of :func:`platform_poses` (the placements of every joint are held).
POSE_BLOCK = 4096


def platform_poses(mech: Mechanism, qs: np.ndarray) -> np.ndarray | None:
    """Shape (N, 6): the platform's ``x y z roll pitch yaw`` at ``qs`` (N, nq), batched.

    :meth:`~urdfscrew.mechanism.mechanism.Mechanism.platform_xyzrpy` for many configurations
    (forward kinematics of :class:`~urdfscrew.mechanism.batched_kinematics.BatchedKinematics`
    in blocks of :data:`POSE_BLOCK`, the convention of
    :func:`urdfscrew.closure.continuation_kernels.xyzrpy`). None without a platform or where
    the batched kinematics do not apply (joints other than one-freedom revolute or prismatic).
    """
    if mech.platform is None:
        return None
    kin = BatchedKinematics(mech.model)
    if not kin.supported:
        return None
    frame = mech.model.frames[mech.model.getBodyId(mech.platform)]
    j = int(frame.parentJoint)
    f_rot = np.asarray(frame.placement.rotation, dtype=float)
    f_pos = np.asarray(frame.placement.translation, dtype=float)
    out = np.empty((len(qs), 6))
    for lo in range(0, len(qs), POSE_BLOCK):
        rot, pos = kin.placements(qs[lo:lo + POSE_BLOCK])
        r = rot[:, j]
        out[lo:lo + POSE_BLOCK] = xyzrpy(r @ f_rot, pos[:, j] + r @ f_pos)
    return out


#: The notes :func:`workspace_map` adds about the cells (the others are the boundary search's).
NO_CELL_NOTE = ("no cell could be assembled (is the grid reachable from the drawn"
                " configuration?)")
DAMAGED_NOTE = ("{damaged} chunk(s) kept in {out} were not whole (an array missing, truncated"
                " or changed) and were computed again")
_DAMAGED_RE = re.compile(re.escape(DAMAGED_NOTE).replace(re.escape("{damaged}"), r"\d+")
                         .replace(re.escape("{out}"), ".+"))


def _cell_note(note: str) -> bool:
    """Whether a stored note is one about the cells (recomputed on a re-run, not read back)."""
    return (note == NO_CELL_NOTE or _DAMAGED_RE.fullmatch(note) is not None
            or is_limits_note(note))


def _summarise_notes(notes: Sequence[str]) -> list[str]:
    """The notes of the boundary search, each kind once, with a count."""
    counts: dict[str, int] = {}
    for n in notes:
        key = n
        if n.startswith("near "):
            key = ("a refinement reached another assembly branch (the configuration jumps away"
                   " from the cells'); what it found there is not reported")
        counts[key] = counts.get(key, 0) + 1
    return [n if c == 1 else f"{n} ({c} times)" for n, c in counts.items()]


__all__ = ["INT_SERIES", "MAX_MAP_MEMORY", "OVER", "MapResult", "check_map_memory", "make_job",
           "map_definition", "map_memory", "mechanism_fingerprint", "software_versions",
           "workspace_map"]
