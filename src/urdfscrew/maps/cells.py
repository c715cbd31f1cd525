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
reproducible. A chunk's lines are assembled together (:meth:`MapJob.lines`): where the
continuation runs compiled, every line's homing path is one run of one call of the compiled
continuation, and every march another's (the sweep's loop,
:meth:`~urdfscrew.closure.continuation.Continuation.follow_runs`), each run from a fresh
state, so the numbers are those of the lines assembled one by one (:meth:`MapJob.line`, the
reference, and the path of pose maps). Every assembled cell of a chunk is then analysed in
one batch (:class:`~urdfscrew.batch.plan.BatchPlan`) with the map's generic orders.

Unreachable cells are masked with their reason (:data:`REASONS`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis.singularities import GenericOrders
from ..batch.plan import BatchPlan
from ..closure.continuation import Continuation
from ..closure.pose_solve import generic_motion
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
#: Most cells of a chunk analysed in one batched pass; a chunk of more is analysed in passes
#: of near-equal size. Each pass has a fixed cost (about 2 ms for the 3-RPS: a chunk of 2209
#: cells in passes of 2048 and 161 cost 1 us a cell more than in one), and a cell's numbers
#: do not depend on the pass it is in while the pass compiles (at least
#: :data:`~urdfscrew.screws.rank_decisions.COMPILED_MIN_BATCH` cells).
PASS_CELLS = 4096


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

    def drawn_rank(self) -> int:
        """A pose map's closure rank at the drawn configuration, found once per job.

        What a fresh pose continuation finds at its first guess
        (:func:`~urdfscrew.closure.pose_solve.generic_motion`, the generic rank near it): every
        homing path starts there, and each march from its line's seed follows the same motion,
        so each run is given it instead of finding it again (the boundary search's
        refinements are too, :mod:`urdfscrew.maps.boundaries`).
        """
        rank = self.__dict__.get("_drawn_rank")
        if rank is None:
            rank = generic_motion(self.mech, self.drawn_q, self.mech.rate_reduction()).closure_rank
            object.__setattr__(self, "_drawn_rank", rank)
        return rank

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
            cont = self.continuation(self.drawn_rank() if self.over == "pose" else None)
        else:
            cont.reset()
        path, _ = self.homing_paths(np.asarray(target, dtype=float)[None],
                                    self.homing_scale() if scale is None else scale)
        # The sweep's run of samples (compiled where it can be, however short: one per line)
        run = cont.follow(path, self.drawn_q.copy(), compiled=None if len(path) >= 16 else True,
                          poses=False)
        if run.errors:  # the first point of the path that cannot be assembled
            raise AssemblyError(run.errors[min(run.errors)])
        return Configuration(run.q[-1], 0.0)

    def homing_paths(self, targets: np.ndarray, scale: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
        """The homing paths of :meth:`home` to ``targets`` (k, m), one after the other.

        Each is the straight path from :attr:`drawn_values` in ``ceil(max(|Δ| / scale))``
        equal steps (at least 1, at most :data:`MAX_HOMING`), its target last; ``scale``:
        :meth:`homing_scale`. Returns (the samples (N, m), bounds (k + 1,): path ``p`` is
        ``samples[bounds[p]:bounds[p + 1]]``).
        """
        steps = np.minimum(MAX_HOMING, np.maximum(1, np.ceil(np.max(
            np.abs(targets - self.drawn_values) / scale, axis=1)))).astype(np.int64)
        bounds = np.concatenate([[0], np.cumsum(steps)])
        which = np.repeat(np.arange(len(targets)), steps)
        frac = (np.arange(bounds[-1]) - bounds[which] + 1) / steps[which]
        return self.drawn_values + frac[:, None] * (targets - self.drawn_values)[which], bounds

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

    def lines_values(self, outers: np.ndarray) -> np.ndarray:
        """Shape (L, n, m): :meth:`line_values` of the lines through ``outers`` (L, axes − 1)."""
        axes = self.grid.axes
        out = np.repeat(self.base[None, None, :], len(outers) * axes[-1].n, axis=0).reshape(
            len(outers), axes[-1].n, len(self.base))
        for a, c, i in zip(axes[:-1], self.axis_columns[:-1], np.asarray(outers).T,
                           strict=True):
            out[:, :, c] = a.values[i][:, None]
        out[:, :, self.axis_columns[-1]] = axes[-1].values
        return out

    def seed_order(self) -> np.ndarray:
        """Shape (n,): a line's cells in the order their homing is tried (:meth:`line`)."""
        ax = self.grid.axes[-1]
        drawn = float(self.drawn_values[self.axis_columns[-1]])
        j0 = int(np.clip(round((drawn - ax.lo) / ax.step), 0, ax.n - 1))
        return np.array(sorted(range(ax.n), key=lambda j: (abs(j - j0), j)), dtype=np.int64)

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
        seed = None
        scale = self.homing_scale()
        # the map's one continuation, reset per run; a pose map's: a fresh one per run (its
        # free coordinates carry from sample to sample), given the map's closure rank (the
        # drawn configuration's: the generic rank of the motion the map follows)
        cont = None if self.over == "pose" else self.continuation()
        for j in self.seed_order().tolist():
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
                run = (cont or self.continuation(self.drawn_rank())).follow(
                    vals[idx], qs[seed].copy(), poses=False)
                qs[idx] = run.q
                reason[idx] = 0
                for j in idx[run.ok]:
                    messages.pop(int(j), None)  # a homing that failed there: reached now
                for i, msg in run.errors.items():
                    reason[idx[i]], messages[int(idx[i])] = reason_code(msg), msg
        return qs, reason, messages

    def lines(self, outers: Sequence[tuple[int, ...]]
              ) -> tuple[np.ndarray, np.ndarray, dict[int, dict[int, str]]]:
        """:meth:`line` of every line through ``outers``, assembled together.

        Where the map's continuation runs compiled (actuator and q maps, compiled backend),
        every line's homing path is one run of one call of the compiled continuation
        (:meth:`~urdfscrew.closure.continuation.Continuation.follow_runs`; a line whose
        homing fails tries its next cell in the next call), then every march outwards from
        the seeds is a run of another: the runs, guesses and rules of :meth:`line` (a march
        too short to compile there, below the compiled minimum, runs as there), so the same
        numbers. Else line by line.

        Returns:
            q shape (L, n, nq), reason codes shape (L, n), and the error messages of the
            lines with a cell not assembled: by line, by index on the line.
        """
        n, nq = self.grid.axes[-1].n, self.mech.model.nq
        big = len(outers)
        cont = None if self.over == "pose" else self.continuation()
        if cont is None or not cont.compiles(16):  # home(): every homing path compiled
            got = [self.line(o) for o in outers]
            return (np.array([g[0] for g in got]).reshape(big, n, nq),
                    np.array([g[1] for g in got], dtype=np.int8).reshape(big, n),
                    {i: g[2] for i, g in enumerate(got) if g[2]})
        vals = self.lines_values(np.array(outers, dtype=np.int64).reshape(big, -1))
        qs = np.full((big, n, nq), np.nan)
        reason = np.zeros((big, n), dtype=np.int8)
        messages: dict[int, dict[int, str]] = {}
        seed = self._home_lines(cont, vals, qs, reason, messages)
        # the marches, forwards then backwards from each seed: (line, first cell, step, count)
        seeded = np.flatnonzero(seed >= 0)
        runs = np.concatenate([
            np.column_stack([seeded, seed[seeded] + 1, np.ones_like(seeded),
                             n - 1 - seed[seeded]]),
            np.column_stack([seeded, seed[seeded] - 1, -np.ones_like(seeded), seed[seeded]])])
        runs = runs[runs[:, 3] > 0]
        compiles = {int(c): cont.compiles(int(c)) for c in np.unique(runs[:, 3])}
        fast = np.array([compiles[int(c)] for c in runs[:, 3]], dtype=bool)
        for line, first, step, count in runs[~fast].tolist():  # the reference, as line()
            idx = first + step * np.arange(count)
            cont.reset()
            run = cont.follow(vals[line, idx], qs[line, seed[line]].copy(), poses=False)
            self._place(line, idx, run.q, run.errors, qs, reason, messages)
        runs = runs[fast]
        if len(runs):
            bounds = np.concatenate([[0], np.cumsum(runs[:, 3])])
            which = np.repeat(np.arange(len(runs)), runs[:, 3])
            lines = runs[which, 0]
            cells = runs[which, 1] + runs[which, 2] * (np.arange(bounds[-1]) - bounds[which])
            run = cont.follow_runs(vals[lines, cells], bounds,
                                   qs[runs[:, 0], seed[runs[:, 0]]])
            qs[lines, cells] = run.q
            reason[lines, cells] = 0
            touched = set(messages) | {int(lines[i]) for i in run.errors}
            for line in sorted(touched):  # lines with a cell not assembled (rare)
                at = np.flatnonzero(lines == line)
                self._place(line, cells[at], run.q[at],
                            {int(np.searchsorted(at, i)): m for i, m in run.errors.items()
                             if lines[i] == line}, qs, reason, messages)
        return qs, reason, messages

    def _home_lines(self, cont: Continuation, vals: np.ndarray, qs: np.ndarray,
                    reason: np.ndarray, messages: dict[int, dict[int, str]]) -> np.ndarray:
        """The seeds of the lines of values ``vals`` (L, n, m) (:meth:`lines`), in place.

        Each round homes every line without a seed to its next cell of :meth:`seed_order`,
        all the paths of :meth:`home` in one call. Returns each line's seed (-1: none).
        """
        big = vals.shape[0]
        seed = np.full(big, -1, dtype=np.int64)
        scale = self.homing_scale()
        for j in self.seed_order().tolist():
            todo = np.flatnonzero(seed < 0)
            if not todo.size:
                break
            path, bounds = self.homing_paths(vals[todo, j], scale)  # home()'s paths
            which = np.repeat(np.arange(todo.size), np.diff(bounds))
            run = cont.follow_runs(path, bounds, np.repeat(self.drawn_q[None], todo.size, 0),
                                   first_error_ends=True)
            failed = {}
            for i in sorted(run.errors):  # each failed path's first (and only) error
                failed.setdefault(int(which[i]), run.errors[i])
            for p, msg in failed.items():
                line = int(todo[p])
                reason[line, j] = reason_code(msg)
                messages.setdefault(line, {})[j] = msg
            ok = np.ones(todo.size, dtype=bool)
            ok[list(failed)] = False
            qs[todo[ok], j] = run.q[bounds[1:][ok] - 1]
            reason[todo[ok], j] = 0
            seed[todo[ok]] = j
        return seed

    @staticmethod
    def _place(line: int, idx: np.ndarray, q: np.ndarray, errors: dict[int, str],
               qs: np.ndarray, reason: np.ndarray, messages: dict[int, dict[int, str]]
               ) -> None:
        """Place a march's cells ``idx`` of ``line`` as :meth:`line` does.

        ``q`` (len(idx), nq) and ``errors`` (by index in ``idx``): the march's; a cell reached
        loses the message of an earlier homing that failed there.
        """
        qs[line, idx] = q
        reason[line, idx] = 0
        msgs = messages.get(line, {})
        for j in idx[~np.isnan(q[:, 0]) if q.shape[1] else np.ones(len(idx), bool)]:
            msgs.pop(int(j), None)
        for i, msg in errors.items():
            reason[line, idx[i]], msgs[int(idx[i])] = reason_code(msg), msg
        if msgs:
            messages[line] = msgs
        else:
            messages.pop(line, None)

    def run(self, k: int) -> ChunkResult:
        """Assemble and analyse chunk ``k`` of the grid (module docstring)."""
        block = self.grid.chunk(k, self.chunk_cells)
        shape = tuple(s.stop - s.start for s in block)
        nq = self.mech.model.nq
        qs = np.full((*shape, nq), np.nan)
        reason = np.zeros(shape, dtype=np.int8)
        first: dict[int, str] = {}
        lq, lr, lm = self.lines(list(self.grid.chunk_lines(block)))
        qs[...] = lq.reshape(qs.shape)  # the lines in C order: the chunk's own
        reason[...] = lr.reshape(shape)
        for line in sorted(lm):
            for j in sorted(lm[line]):
                first.setdefault(int(lr[line, j]), lm[line][j])
        arrays = empty_arrays(shape, nq)
        arrays["q"], arrays["reason"] = qs, reason
        ok = reason == 0
        arrays["reachable"] = ok
        if ok.any():
            g = self.generic
            # one plan per mechanism and actuators, as a sweep's for all its chunks
            plan = by_mechanism(self.mech, "map plan", self.actuators,
                                lambda: BatchPlan(self.mech, self.actuators))
            n = int(ok.sum())
            passes = -(-n // PASS_CELLS)  # near-equal passes: none of a few cells
            b = plan.analyse(qs[ok], self.tol, g.generic_constraint_order, g.generic_limb_orders,
                             chunk=-(-n // passes))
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
