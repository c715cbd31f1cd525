"""The events of a map's line found by its fast dip searches, described as a sweep's.

On a line every cell of which is reachable and flagged of no kind, the only candidates are
dips of an index (:func:`~urdfscrew.sweeps.events.dips`); the fast searches of
:func:`urdfscrew.maps.edge_search.searches` locate each dip's point in a few batched points
instead of the sweep's golden section. Here each point found is described by the sweep's
rules (:func:`~urdfscrew.sweeps.events.find_events`): on the cells' assembly branch, or not
reported (with the sweep's note); reported where its flag is on or its index below
``zero_tol``, read at the limit approached (the rank tolerance raised to ``max(tol,
min(DESCRIBE_MAX, DESCRIBE_FACTOR × index))``); every other kind flagged at the point is
reported with it.

A point whose batched analysis shows no flag and an index above ``SKIP × zero_tol`` is not
singular and is dropped without its full analysis; one with no flag and an index below
``zero_tol`` is analysed once, at the raised tolerance (the indices do not depend on it). Where
a full analysis shows a constraint singularity, or the actuation is under the generic freedoms,
the description needs the sweep's nearby configuration on the path (the generic limit):
:func:`dip_events` returns None and the line is searched by the sweep's own rules instead.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from ..batch.batch_result import BatchResult
from ..mechanism.mechanism import Configuration
from ..sweeps.events import DESCRIBE_FACTOR, DESCRIBE_MAX, KINDS, SweepEvent, evaluate, kind_text

#: A dip point whose batched index exceeds this multiple of ``zero_tol`` (and no flag on) is not
#: singular: the full analysis's index is the batched one's to rounding.
SKIP = 10.0


def on_branch(model, q: np.ndarray, qs: np.ndarray, ok: np.ndarray, i: int) -> bool:
    """Whether ``q``, found next to cell ``i``, is on the cells' branch (the sweep's rule).

    No farther from cell ``i`` than twice the distance to its neighbours (joint space).
    """
    near = [qs[j] for j in (i - 1, i + 1) if 0 <= j < len(qs) and ok[j]]
    spacing = max((float(np.linalg.norm(pin.difference(model, qs[i], qj))) for qj in near),
                  default=0.0)
    return float(np.linalg.norm(pin.difference(model, qs[i], q))) <= 2.0 * spacing + 1e-9


def _describe(job, key: str, t: float, st: Configuration, sing, accuracy: float,
              zero_tol: float, dtol: float) -> SweepEvent | None | bool:
    """The event of kind ``key`` at ``t``, None if not singular, False if it needs the path.

    ``sing`` was read with the rank tolerance ``dtol`` (``job.tol``, or already raised).
    """
    val = float(sing.indices.get(key, np.inf))
    if not (getattr(sing, key) or val < zero_tol):
        return None
    if not getattr(sing, key) and dtol == job.tol:
        dtol = max(job.tol, min(DESCRIBE_MAX, DESCRIBE_FACTOR * val))
        sing = evaluate(job.mech, st, job.actuators, dtol, job.generic)
        if sing.constraint:
            return False
    if not getattr(sing, key):
        return None
    motions = {"constraint": getattr(sing, "gained", sing.motions),
               "direct": getattr(sing, "uncontrolled", sing.motions)}.get(key, ())
    return SweepEvent(KINDS[key], float(t), st.q.copy(), val, tuple(motions),
                      kind_text(sing, key), job.mech.length, float(accuracy), None, float(dtol))


def dip_events(job, qs: np.ndarray, ok: np.ndarray, results: Sequence[tuple[int, str, float]],
               known: Mapping[float, tuple[Configuration, BatchResult] | None], t_tol: float,
               zero_tol: float) -> tuple[list[SweepEvent], list[str]] | None:
    """The events of a line's fast dip searches (module docstring), and notes; or None.

    Args:
        job: the map's :class:`~urdfscrew.maps.cells.MapJob`.
        qs: shape (n, nq): the pass's cells; ``ok`` shape (n,): the reachable ones.
        results: per search, ``(i, key, t)``: the dip's cell, its index kind, its point.
        known: the points the searches assembled and analysed, by ``t``.
        t_tol: the refinement's tolerance on ``t`` (accuracy ``t_tol / 2``).
        zero_tol: a refined index below this is a singular point.

    Returns:
        (events sorted by ``t``, notes), or None where the sweep's rules must search the line.
    """
    model = job.mech.model
    events: list[SweepEvent] = []
    notes: list[str] = []
    order = {k: n for n, k in enumerate(KINDS)}
    for i, key, t in sorted(results, key=lambda r: (order[r[1]], r[0])):
        row = known.get(t)
        if row is None:
            continue
        st, b = row
        if not on_branch(model, st.q, qs, ok, i):
            notes.append(f"near t = {t:.10g} the refinement reached another assembly branch (the"
                         " configuration jumps away from the samples'); a"
                         f" {KINDS[key]} found there is not reported")
            continue
        flagged = any(bool(getattr(b, k)[0]) for k in KINDS)
        idx = float(getattr(b, f"index_{key}")[0])
        if not flagged and not idx < SKIP * zero_tol:
            continue
        tol = job.tol
        if not flagged and idx < zero_tol:  # read at the limit at once (the index is the same)
            tol = max(job.tol, min(DESCRIBE_MAX, DESCRIBE_FACTOR * idx))
        sing = evaluate(job.mech, st, job.actuators, tol, job.generic)
        if sing.constraint:
            return None
        for other in KINDS:
            if other != key and (tol != job.tol or not getattr(sing, other)):
                continue
            ev = _describe(job, other, t, st, sing, 0.5 * t_tol, zero_tol, tol)
            if ev is False:
                return None
            if ev is None:
                continue
            if not any(e.kind == ev.kind and abs(e.t - ev.t) <= max(1e3 * t_tol, e.t_accuracy,
                                                                   ev.t_accuracy)
                       for e in events):
                events.append(ev)
    events.sort(key=lambda e: (e.t, e.kind))
    return events, notes
