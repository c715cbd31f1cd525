"""Boundaries of a workspace map: singular points located on the edges of the grid.

Every grid line, along every axis, is a sampled path of the map's kind, and is searched as a
sweep's samples are (:func:`urdfscrew.sweeps.events.find_events`): where a flag switches on or
off between neighbouring cells, where an index dips towards 0 between them (a singular curve
crossing the edge between two cells where neither is flagged), and where the reachable set
ends (bisected, re-assembling from the reachable cell, and polished onto the fold by
:func:`urdfscrew.closure.folds.polish_fold`). Each located point is re-assembled and re-analysed; it
is reported with its kind, the motion gained (DKS: uncontrolled motions; CS: gained motions)
or lost (IKS: the actuators losing their effect), and whether it is on the reachable set's edge.

A flag that switches off is searched from the other end of the line (the line reversed), so
both ends of a flagged region are located; a flag already on at a line's end cell, and an edge
whose two cells are both flagged of that kind, hold no boundary.
Lines where nothing can happen (no flag, no change of reachability, no minimum of an index that
the sweep's rule would refine: below :data:`THRESHOLD`, or falling to it at least as fast as its
value) are skipped before any assembly, all of a slab's lines at once
(:func:`lines_candidate`).

Like a sweep's, the search sees what the cells show: a singular curve crossing an edge where the
index stays above :data:`THRESHOLD` at both cells and does not fall steeply towards it is not
seen (a finer grid finds it). Every point reported is located to the refinement's accuracy.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..batch.plan import BatchPlan
from ..closure.continuation import Continuation
from ..mechanism.mechanism import Configuration
from ..screws.screw import Screw
from ..screws.wording import screw_to_dict
from ..sweeps.events import KINDS, find_events
from ..sweeps.paths import Path
from .dip_events import dip_events
from .edge_search import LineSearch, run_lockstep, searches

#: Index minima below this are refined (the sweep's event threshold).
THRESHOLD = 0.05
#: A refined index below this is a singular point.
ZERO_TOL = 1e-6
#: The sweep's words for a path leaving / entering the reachable set (replaced by the map's).
SWEEP_LEAVES = ("; the path leaves the reachable set here: the samples beyond cannot be"
                " assembled")
SWEEP_ENTERS = ("; the path enters the reachable set here: the samples before cannot be"
                " assembled")
#: Refinement stops at this fraction of the axis span (1e-8: far inside the 1e-6 L accuracy a
#: map's points are tested to, at a third of the cost of the sweep's 1e-10).
T_TOL = 1e-8


@dataclass(frozen=True)
class BoundaryPoint:
    """A singular point located on an edge of the grid.

    Attributes:
        kind: "IKS", "DKS" or "CS".
        axis: the name of the axis along which the edge runs.
        coordinates: shape (n_axes,): the axis values of the point (the grid's axis order).
        cell: the grid index of the edge's first cell (the next is one step along ``axis``).
        index: the index of this kind at the point (0 at the singular point).
        change: "gained" (DKS, CS: the platform gains the ``motions``) or "lost" (IKS: the
            ``lost`` actuators lose their effect on the platform).
        motions: twists (ray coordinates ``(ω ; v_O)``, base frame) gained at the point.
        lost: the actuators losing their effect (IKS).
        reachable_edge: True where the point is on the edge of the reachable set.
        text: the finding in words.
        q: shape (nq,): the configuration at the point.
        accuracy: half-width of the final bracket along ``axis`` (0 when not refined).
        length: the mechanism's characteristic length (for the JSON of the motions).
    """

    kind: str
    axis: str
    coordinates: np.ndarray
    cell: tuple[int, ...]
    index: float
    change: str
    motions: tuple
    lost: tuple[str, ...]
    reachable_edge: bool
    text: str
    q: np.ndarray
    accuracy: float
    length: float = 1.0

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"kind": self.kind, "axis": self.axis,
                "coordinates": [float(c) for c in self.coordinates],
                "cell": list(self.cell), "index": self.index, "change": self.change,
                "motions": [screw_to_dict(m, "twist", self.length) for m in self.motions],
                "lost": list(self.lost), "reachable_edge": self.reachable_edge,
                "text": self.text, "configuration": {"q": self.q.tolist()},
                "accuracy": self.accuracy}

    @classmethod
    def from_dict(cls, d: dict, length: float) -> BoundaryPoint:
        """The point of :meth:`to_dict`.

        JSON numbers read back exactly; the motions from their ray coordinates.
        """
        return cls(d["kind"], d["axis"], np.array(d["coordinates"], dtype=float),
                   tuple(int(i) for i in d["cell"]), d["index"], d["change"],
                   tuple(Screw.from_vector(m["plucker"]) for m in d["motions"]),
                   tuple(d["lost"]), d["reachable_edge"], d["text"],
                   np.array(d["configuration"]["q"], dtype=float), d["accuracy"], float(length))


def lines_candidate(reachable: np.ndarray, series: dict[str, np.ndarray]) -> np.ndarray:
    """Shape (L,): whether each line can hold a boundary point (module docstring).

    ``reachable`` (L, n) and each of ``series`` (L, n): a line a row. By the sweep's rules, on
    all the lines at once: reachability changes along the line, a flag is on at a reachable
    cell, or an index has a minimum the sweep refines (:func:`~urdfscrew.sweeps.events.dips`:
    below :data:`THRESHOLD`, or falling to it from its neighbours at least as fast as its
    value, at most the line's top), a line's end cell too (below its neighbour, near 0 or
    falling to 0 within one spacing).
    """
    out = reachable.any(axis=1) & ~reachable.all(axis=1)
    for key in KINDS:
        out |= np.any(reachable & (series[key] == 1.0), axis=1)
        idx = series[f"index_{key}"]
        if idx.shape[1] >= 3:
            mid, before, after = idx[:, 1:-1], idx[:, :-2], idx[:, 2:]
            dip = (mid < before) & (mid <= after) | (mid <= before) & (mid < after)
            top = np.max(idx, axis=1, initial=-np.inf, where=np.isfinite(idx))[:, None]
            out |= np.any(dip & np.isfinite(mid) & ((mid < THRESHOLD) | (top - mid >= mid)),
                          axis=1)
        for here, nxt in ((idx[:, 0], idx[:, 1]), (idx[:, -1], idx[:, -2])):
            out |= (np.isfinite(here) & np.isfinite(nxt) & (here < nxt)
                    & ((here < THRESHOLD) | (nxt - here >= here)))
    return out


def _passes(job, axis: int, outer: tuple[int, ...], qs: np.ndarray,
            series: dict[str, np.ndarray]) -> list[tuple[Path, np.ndarray, np.ndarray, dict]]:
    """The line searched forwards, then reversed when a flag is on at a cell.

    Each pass: ``(path, qs, ok, series)`` in the pass's order (reversed: ``t`` is minus the
    axis value, so that it increases).
    """
    ax = job.grid.axes[axis]
    vals = job.line_values(outer, axis)
    ok = ~np.isnan(qs[:, 0])
    flags = [np.asarray(series[key], dtype=float) == 1.0 for key in KINDS]
    out = []
    for flip in (False, True):
        if flip and not any(f[ok].any() for f in flags):
            break
        sl = slice(None, None, -1) if flip else slice(None)
        t = -ax.values[sl] if flip else ax.values
        out.append((Path(job.over, t, vals[sl], job.columns), qs[sl], ok[sl],
                    {k: np.asarray(v, dtype=float)[sl] for k, v in series.items()}))
    return out


def lines_points(job, groups: Sequence[tuple[int, Sequence[tuple]]]
                 ) -> tuple[list[BoundaryPoint], list[str]]:
    """The boundary points of several lines, ``groups`` of ``(axis, items)``.

    Each item ``(outer, qs, series)`` is a line along its group's axis. Their refinements run
    in lockstep, all axes together, every round's points analysed in one batch
    (:mod:`urdfscrew.maps.edge_search`); then each line's points are located and described
    by :func:`line_points` from what the refinements found, in the order of ``groups``.
    """
    g = job.generic
    # The fast dip searches need the generic orders, and no generic limit (under-actuation)
    dips_ok = g.generic_constraint_order is not None and g.generic_limb_orders is not None \
        and len(job.actuators) >= 6 - g.generic_constraint_order
    # The searches' continuations: a pose map's closure rank found once, where its cells' are
    # (the drawn configuration: each line's homing starts there)
    rank = job.drawn_rank() if job.over == "pose" else None

    def continuation() -> Continuation:
        return job.continuation(rank)

    searched = []
    for axis, items in groups:
        t_tol = T_TOL * (job.grid.axes[axis].hi - job.grid.axes[axis].lo)
        for outer, qs, series in items:
            line = []
            passes = _passes(job, axis, outer, qs, series)
            for path, pq, pok, ser in passes:
                fast = dips_ok and bool(pok.all()) and not any(
                    np.any(ser[key] == 1.0) for key in KINDS)
                line.append(LineSearch(path, pq, pok, ser,
                                       searches(path.t, ser, pok, job.tol, THRESHOLD, t_tol,
                                                fast), continuation))
                line[-1].fast = fast
            searched.append((axis, t_tol, (outer, qs, series), line, passes))
    run_lockstep([s for *_, line, _ in searched for s in line],
                 BatchPlan(job.mech, job.actuators), job.tol, job.generic)
    points: list[BoundaryPoint] = []
    notes: list[str] = []
    for axis, t_tol, (outer, qs, series), line, passes in searched:
        found = [dip_events(job, s.qs, s.ok, s.results, s.known, t_tol, ZERO_TOL)
                 if s.fast else None for s in line]
        p, n = line_points(job, axis, outer, qs, series,
                           [s.known if s.found or not s.quiet else None for s in line], found,
                           passes)
        points += p
        notes += n
    return points, notes


def line_points(job, axis: int, outer: tuple[int, ...], qs: np.ndarray,
                series: dict[str, np.ndarray], known: Sequence[dict] | None = None,
                found: Sequence[tuple[list, list[str]] | None] | None = None,
                passes: list[tuple] | None = None) -> tuple[list[BoundaryPoint], list[str]]:
    """The boundary points on the line through ``outer`` along ``axis``.

    Args:
        job: the map's :class:`~urdfscrew.maps.cells.MapJob`.
        axis: the axis index.
        outer: the indices of the other axes.
        qs: shape (n, nq): the line's configurations (NaN rows where not reachable).
        series: ``index_<kind>`` and the flags along the line (floats, NaN where not reachable).
        known: per pass (forwards, reversed), the points already assembled and analysed
            (:mod:`urdfscrew.maps.edge_search`), or None for a pass with nothing to find
            (every cell reachable, no search, no flag at its first cell: the sweep's rules
            locate nothing there); default none: the refinement computes each.
        found: per pass, its events and notes already found (:mod:`urdfscrew.maps.dip_events`),
            or None where :func:`~urdfscrew.sweeps.events.find_events` finds them.
        passes: the line's passes (:func:`_passes`), when already made.

    Returns:
        (the points, sorted along the line; notes of the refinement).
    """
    grid = job.grid
    ax = grid.axes[axis]
    ok = ~np.isnan(qs[:, 0])
    out: list[BoundaryPoint] = []
    notes: list[str] = []
    t_tol = T_TOL * (ax.hi - ax.lo)
    flags = {key: np.asarray(series[key], dtype=float) == 1.0 for key in KINDS}
    if passes is None:
        passes = _passes(job, axis, outer, qs, series)
    for k, (path, pq, pok, ser) in enumerate(passes):
        flip = k == 1
        if known is not None and known[k] is None:
            continue
        if found is not None and found[k] is not None:
            events, nts = found[k]
        else:
            states = [Configuration(q, 0.0) if o else None
                      for q, o in zip(pq, pok, strict=True)]
            events, nts = find_events(job.mech, path, job.actuators, job.tol, job.generic, ser,
                                      states, True, THRESHOLD, ZERO_TOL, t_tol,
                                      None if known is None else known[k])
        notes += nts
        for e in events:
            if e.t_accuracy == 0.0:
                continue  # a flag already on at a line's end cell: no edge located
            tv = -e.t if flip else e.t
            lower = int(np.clip(np.searchsorted(ax.values, tv, side="right") - 1, 0, ax.n - 2))
            key = next(k for k, v in KINDS.items() if v == e.kind)
            both = bool(ok[lower] and ok[lower + 1])
            if e.boundary is None and both and flags[key][lower] and flags[key][lower + 1]:
                continue  # inside a region flagged at both cells: no boundary on this edge
            if flip and (e.boundary is not None or not both
                         or flags[key][lower] == flags[key][lower + 1]):
                continue  # the reversed line adds only where a flag switches off
            out.append(_point(job, axis, outer, tv, e))
    out.sort(key=lambda p: (float(p.coordinates[axis]), p.kind))
    return _unique(out, 1e-6 * (ax.hi - ax.lo)), notes


def _point(job, axis: int, outer: tuple[int, ...], t: float, e) -> BoundaryPoint:
    grid = job.grid
    ax = grid.axes[axis]
    lower = int(np.clip(np.searchsorted(ax.values, t, side="right") - 1, 0, ax.n - 2))
    cell = (*outer[:axis], lower, *outer[axis:])
    coords = grid.cell_values(cell)
    coords[axis] = t
    change = "lost" if e.kind == "IKS" else "gained"
    lost: tuple[str, ...] = ()
    if e.kind == "IKS":
        lost = _lost_actuators(e.text, job.actuators)
    text = e.text
    for phrase in (SWEEP_LEAVES, SWEEP_ENTERS):
        text = text.replace(phrase, "")
    if e.boundary is not None:
        text += f"; the reachable set ends here along {ax.name}"
    return BoundaryPoint(e.kind, ax.name, coords, tuple(int(i) for i in cell), float(e.index),
                         change, tuple(e.motions), lost, e.boundary is not None, text,
                         e.q.copy(), float(e.t_accuracy), job.mech.length)


def _lost_actuators(text: str, actuators: Sequence[str]) -> tuple[str, ...]:
    """The actuators an IKS finding names (its text names the joints losing their effect)."""
    return tuple(a for a in actuators if f"'{a}'" in text or f" {a}" in text)


def _unique(points: list[BoundaryPoint], atol: float) -> list[BoundaryPoint]:
    """Points without repeats (the same kind within ``atol``, from both passes)."""
    out: list[BoundaryPoint] = []
    for p in points:
        if any(o.kind == p.kind and np.allclose(o.coordinates, p.coordinates, rtol=0,
                                                atol=atol)
               for o in out):
            continue
        out.append(p)
    return out
