"""The cells of a workspace map: assembling and analysing one chunk of a grid.

A :class:`MapJob` holds what every chunk needs (picklable: it is sent to worker processes and
Dask workers). Each **line** of the grid (the cells along the last axis) is assembled on its own:

1. **seed**: the line's cell nearest the drawn configuration's value of the last axis is reached
   by continuation along the straight path from the drawn configuration's values to that cell's
   (:data:`HOMING_SPACING` grid spacings per step), so the line follows the drawn
   configuration's assembly mode; if that cell cannot be reached, the next nearest is tried;
2. **march**: from the seed outwards in both directions, each cell warm-started from the last
   assembled one with a secant predictor (:class:`~urdfscrew.closure.continuation.Continuation`).

A cell's numbers depend only on its line, never on another line's result, on how lines are
grouped into chunks, on the number of processes or on the scheduler: maps are bit-for-bit
reproducible. Every assembled cell of a chunk is then analysed in one batch
(:class:`~urdfscrew.batch.plan.BatchPlan`) with the map's generic orders.

Unreachable cells are masked with their reason (:data:`REASONS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis.singularities import GenericOrders
from ..batch.plan import BatchPlan
from ..closure.continuation import Continuation
from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.memo import by_mechanism
from ..mechanism.pinocchio_adapter import joint_kind
from .grids import Grid

#: Why a cell is not reachable: its ``reason`` code is the index here (0: it is reachable).
REASONS = ("reachable", "the loops cannot be closed at these values",
           "the pose is not reached: outside the platform's motion or reach")
#: The per-cell series of a map (as the sweep's), besides ``reachable``, ``reason`` and ``q``.
INT_SERIES = ("dof", "translations", "rotations", "constraint_order", "locked_dof")
FLOAT_SERIES = ("index_inverse", "index_direct", "index_constraint")
BOOL_SERIES = ("lie_closed", "inverse", "direct", "constraint", "underactuated")
#: Grid spacings per step of the homing path from the drawn configuration to a line's seed,
#: and the largest step: this fraction of ``L`` (lengths) or of a radian (angles).
HOMING_SPACING = 2.0
HOMING_MAX = 0.05
#: Largest number of steps of a homing path.
MAX_HOMING = 400


def reason_code(message: str) -> int:
    """The :data:`REASONS` code of an assembly error message."""
    return 2 if "reach the pose" in message else 1


@dataclass(frozen=True)
class MapJob:
    """What every chunk of one map needs.

    Attributes:
        mech: the mechanism.
        over: how the cells are assembled: "actuators" (``columns`` are joints held at the
            cells' values: the actuators, or the joints a q map holds) or "pose".
        grid: the grid.
        columns: the names of the driven values (the held joints, or the pose names).
        axis_columns: per axis, its index in ``columns``.
        base: shape (m,): the driven values of every cell before its axis values are set (the
            ``fixed`` values, else the drawn configuration's).
        drawn_values: shape (m,): the drawn configuration's driven values (homing starts there).
        drawn_q: shape (nq,): the drawn configuration.
        actuators: the actuated joints of the analysis.
        tol: rank tolerance.
        generic: the map's generic orders.
        chunk_cells: cells per chunk (:meth:`~urdfscrew.maps.grids.Grid.chunks`).
        asked: the kind the map was asked over when not ``over`` ("q": a q map, assembled as
            an actuator map of the joints it holds); empty otherwise.
    """

    mech: Mechanism
    over: str
    grid: Grid
    columns: tuple[str, ...]
    axis_columns: tuple[int, ...]
    base: np.ndarray
    drawn_values: np.ndarray
    drawn_q: np.ndarray
    actuators: tuple[str, ...]
    tol: float
    generic: GenericOrders
    chunk_cells: int
    asked: str = ""

    def values(self, index: tuple[int, ...]) -> np.ndarray:
        """Shape (m,): the driven values of the cell at ``index``."""
        v = self.base.copy()
        for a, c, i in zip(self.grid.axes, self.axis_columns, index, strict=True):
            v[c] = a.values[i]
        return v

    def line_values(self, outer: tuple[int, ...], axis: int = -1) -> np.ndarray:
        """Shape (n, m): the driven values along the line through ``outer`` along ``axis``.

        ``outer`` holds the indices of every other axis, in order.
        """
        axis = axis % len(self.grid.axes)
        ax = self.grid.axes[axis]
        idx = [*outer[:axis], 0, *outer[axis:]]
        v = self.values(tuple(idx))
        out = np.repeat(v[None, :], ax.n, axis=0)
        out[:, self.axis_columns[axis]] = ax.values
        return out

    def continuation(self, closure_rank: int | None = None) -> Continuation:
        """A fresh continuation of the map's kind (a pose map's: its given coordinates).

        ``closure_rank``: a pose map's closure rank, when known (default: found at the first
        guess, :class:`~urdfscrew.closure.continuation.Continuation`).
        """
        named = self.over == "pose" and len(self.columns) < 6
        cols = self.columns if self.over == "actuators" or named else ()
        if self.over == "pose" or closure_rank is not None:
            return Continuation(self.mech, self.over, cols, closure_rank=closure_rank)
        # one per mechanism and kind, its cached Jacobian forgotten: a line's runs start as a
        # fresh one's (its set-up and the first value's check, ~0.1 ms, once per map, not
        # three times per line)
        cont = by_mechanism(self.mech, "map continuation", (self.over, cols),
                            lambda: Continuation(self.mech, self.over, cols))
        cont.reset()
        return cont

    def home(self, target: np.ndarray, cont: Continuation | None = None,
             scale: np.ndarray | None = None) -> Configuration:
        """The cell with driven values ``target`` (m,), reached from the drawn configuration.

        Continuation along the straight path from :attr:`drawn_values`, in steps of at most
        :data:`HOMING_SPACING` grid spacings of every axis and at most :data:`HOMING_MAX` ``L``
        (lengths) or radians (angles) of every value.

        ``cont``, ``scale``: the map's shared continuation (:meth:`continuation`, reset here;
        default: :meth:`continuation`) and :meth:`homing_scale`, when the caller has them.

        Raises:
            AssemblyError: a point of the path cannot be assembled.
        """
        if cont is None:
            cont = self.continuation()
        else:
            cont.reset()
        delta = np.abs(target - self.drawn_values)
        if scale is None:
            scale = self.homing_scale()
        steps = int(min(MAX_HOMING, max(1, math.ceil(float(np.max(delta / scale))))))
        frac = np.arange(1, steps + 1)[:, None] / steps
        path = self.drawn_values + frac * (target - self.drawn_values)
        # The sweep's run of samples (compiled where it can be, however short: one per line)
        run = cont.follow(path, self.drawn_q.copy(), compiled=None if steps >= 16 else True,
                          poses=False)
        if run.errors:  # the first point of the path that cannot be assembled
            raise AssemblyError(run.errors[min(run.errors)])
        return Configuration(run.q[-1], 0.0)

    def homing_scale(self) -> np.ndarray:
        """Shape (m,): per driven value, the largest step of a homing path (:meth:`home`)."""
        scale = HOMING_MAX * self.units()
        for a, c in zip(self.grid.axes, self.axis_columns, strict=True):
            scale[c] = min(scale[c], HOMING_SPACING * a.step)
        return scale

    def units(self) -> np.ndarray:
        """Shape (m,): per driven value, ``L`` for a length and 1 for an angle (radians)."""
        length = max(self.mech.length, 1e-12)
        if self.over == "pose":  # x y z lengths, roll pitch yaw angles
            return np.array([length if c in ("x", "y", "z") else 1.0 for c in self.columns])
        model = self.mech.model
        out = np.ones(len(self.columns))
        if self.over == "actuators":
            for i, c in enumerate(self.columns):
                kind = joint_kind(model.joints[model.getJointId(c)]).type
                out[i] = length if kind == "prismatic" else 1.0
        return out

    def line(self, outer: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, dict[int, str]]:
        """Assemble the line through ``outer`` (along the last axis; module docstring).

        Returns:
            (q shape (n, nq) with NaN rows where not assembled, reason codes shape (n,),
            the error message of each cell not assembled, by its index on the line).
        """
        vals = self.line_values(outer)
        n, nq = vals.shape[0], self.mech.model.nq
        qs = np.full((n, nq), np.nan)
        reason = np.zeros(n, dtype=np.int8)
        messages: dict[int, str] = {}
        ax = self.grid.axes[-1]
        drawn = float(self.drawn_values[self.axis_columns[-1]])
        j0 = int(np.clip(round((drawn - ax.lo) / ax.step), 0, n - 1))
        order = sorted(range(n), key=lambda j: (abs(j - j0), j))
        seed = None
        scale = self.homing_scale()
        # the map's one continuation, reset per run; a pose map's: a fresh one per run (its
        # free coordinates and closure rank carry from sample to sample)
        cont = None if self.over == "pose" else self.continuation()
        for j in order:
            try:
                st = self.home(vals[j], cont, scale)
            except AssemblyError as exc:
                reason[j], messages[j] = reason_code(str(exc)), str(exc)
                continue
            qs[j], reason[j], seed = st.q, 0, j
            messages.pop(j, None)
            break
        if seed is not None:  # outwards from the seed: the sweep's run of samples, each way
            for idx in (np.arange(seed + 1, n), np.arange(seed - 1, -1, -1)):
                if not idx.size:
                    continue
                if cont is not None:
                    cont.reset()
                run = (cont or self.continuation()).follow(vals[idx], qs[seed].copy(),
                                                           poses=False)
                qs[idx] = run.q
                reason[idx] = 0
                for j in idx[run.ok]:
                    messages.pop(int(j), None)  # a homing that failed there: reached now
                for i, msg in run.errors.items():
                    reason[idx[i]], messages[int(idx[i])] = reason_code(msg), msg
        return qs, reason, messages

    def run(self, k: int) -> ChunkResult:
        """Assemble and analyse chunk ``k`` of the grid (module docstring)."""
        block = self.grid.chunks(self.chunk_cells)[k]
        shape = tuple(s.stop - s.start for s in block)
        nq = self.mech.model.nq
        qs = np.full((*shape, nq), np.nan)
        reason = np.zeros(shape, dtype=np.int8)
        first: dict[int, str] = {}
        starts = tuple(s.start for s in block[:-1])
        for outer in self.grid.chunk_lines(block):
            local = tuple(i - s for i, s in zip(outer, starts, strict=True))
            lq, lr, lm = self.line(outer)
            qs[local] = lq
            reason[local] = lr
            for j in sorted(lm):
                first.setdefault(int(lr[j]), lm[j])
        arrays = empty_arrays(shape, nq)
        arrays["q"], arrays["reason"] = qs, reason
        ok = reason == 0
        arrays["reachable"] = ok
        if ok.any():
            g = self.generic
            plan = BatchPlan(self.mech, self.actuators)
            b = plan.analyse(qs[ok], self.tol, g.generic_constraint_order, g.generic_limb_orders)
            for name in (*INT_SERIES, *FLOAT_SERIES, *BOOL_SERIES):
                arrays[name][ok] = np.asarray(getattr(b, name))
        return ChunkResult(k, arrays, first)


def empty_arrays(shape: tuple[int, ...], nq: int) -> dict[str, np.ndarray]:
    """The arrays of a map (or chunk) of ``shape`` before any cell is known.

    ``reachable`` False, ``reason`` 1, integers -1, indices NaN, flags False, ``q`` NaN.
    """
    out: dict[str, np.ndarray] = {"reachable": np.zeros(shape, bool),
                                  "reason": np.ones(shape, np.int8)}
    for name in INT_SERIES:
        out[name] = np.full(shape, -1, np.int16)
    for name in FLOAT_SERIES:
        out[name] = np.full(shape, np.nan)
    for name in BOOL_SERIES:
        out[name] = np.zeros(shape, bool)
    out["q"] = np.full((*shape, nq), np.nan)
    return out


@dataclass(frozen=True)
class ChunkResult:
    """One chunk's arrays (shaped like its block of the grid) and first error per reason."""

    k: int
    arrays: dict[str, np.ndarray] | None
    messages: dict[int, str]
