"""The refinement of a map's boundary points, run for many grid edges at once.

A sweep's event search (:func:`urdfscrew.sweeps.events.find_events`) refines each candidate
between two samples on its own: a bisection on a flag (a flag region's onset), a golden-section
search on an index (a dip, an isolated flag) and the bisection of both edges of the floor where
the index reads 0. Each step re-assembles one point robustly and analyses it alone. On a map
the same searches run on hundreds of grid edges, so here they run **in lockstep**: every
search is a generator that asks for the index or flag at its next point; each round assembles
the asked points by continuation (:meth:`~urdfscrew.closure.continuation.Continuation.solve`,
from the nearest point the search has assembled) and analyses all of them in **one batch**
(:class:`~urdfscrew.batch.plan.BatchPlan`, the decisions of the cells). The searches are the
sweep's, step for step (the same arithmetic on the same values), so the points they visit are
the ones :func:`~urdfscrew.sweeps.events.find_events` visits: what they found is handed to it
(its ``known`` points) and it reads them instead of assembling again; it then describes each
point (a full analysis) as for a sweep. A point it asks for that is not known is computed by it
as before, so the result never depends on this module but on the sweep's rules.

Only candidates the sweep's rules refine are searched: a flag switching on (or off, on the
line reversed) between two cells, and an index dipping (:func:`~urdfscrew.sweeps.events.dips`).
Where the reachable set ends, the sweep's own bisection runs (robust assembly: rarer edges).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Generator, Sequence

import numpy as np
import pinocchio as pin

from ..batch.batch_result import BatchResult
from ..batch.plan import BatchPlan
from ..closure.continuation import Continuation
from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration
from ..sweeps.events import KINDS, candidate_samples, dips
from ..sweeps.paths import Path

#: A search asks for ``(t, key, what)`` (``what``: "index" or "flag") and is sent the value.
Search = Generator[tuple[float, str, str], float, None]


def _golden(a: float, b: float, key: str, t_tol: float) -> Search:
    """:func:`urdfscrew.sweeps.events.golden_section` on the index ``key``, step for step."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc = yield c, key, "index"
    fd = yield d, key, "index"
    while b - a > t_tol:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = yield c, key, "index"
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = yield d, key, "index"
    return 0.5 * (a + b)


def _bisect(inside: float, outside: float, key: str, tol: float, t_tol: float) -> Search:
    """Bisect between ``inside`` (index below ``tol``) and ``outside`` (not) to ``t_tol``.

    Returns the last point inside.
    """
    while abs(outside - inside) > t_tol:
        mid = 0.5 * (inside + outside)
        v = yield mid, key, "index"
        if v < tol:
            inside = mid
        else:
            outside = mid
    return inside


def _dip(lo: float, hi: float, key: str, tol: float, t_tol: float) -> Search:
    """A dip's refinement, as :func:`~urdfscrew.sweeps.events.find_events` runs it.

    Golden section, then the centre of the floor where the index reads below ``tol``, and
    that point.
    """
    t = yield from _golden(lo, hi, key, t_tol)
    val = yield t, key, "index"
    if not val < tol:
        return

    def edge(inside: float, outside: float) -> Search:
        v = yield outside, key, "index"
        if v < tol:
            return outside
        return (yield from _bisect(inside, outside, key, tol, t_tol))

    left = yield from edge(t, lo)
    right = yield from edge(t, hi)
    yield 0.5 * (left + right), key, "index"


def _onset(lo: float, hi: float, key: str, t_tol: float) -> Search:
    """:func:`urdfscrew.sweeps.events` ``_onset``'s bisection on the flag ``key``."""
    while hi - lo > t_tol:
        mid = 0.5 * (lo + hi)
        on = yield mid, key, "flag"
        if on != 0.0:  # on, or not assembled (NaN): the onset is before
            hi = mid
        else:
            lo = mid


#: A refinement point is guessed on the line through the two assembled points nearest it only
#: when both are at most this many cell spacings from it (else solved from the nearest).
INTERPOLATE = 1e-2
#: Most points a fast dip search asks for (its safeguards make it shrink far sooner).
MAX_FAST_STEPS = 80
#: A dip whose lowest index is above this, and above ``FLAT ×`` (the steepest secant to its
#: neighbours) ``×`` (the bracket's width), is not singular: the search ends there. A zero
#: inside the bracket would need the index to fall ``FLAT`` times more steeply than it does
#: either side (an index is smooth away from its zero, where it falls linearly: a V).
FLAT_ABOVE = 1e-4
FLAT = 100.0


def _line(t0: float, f0: float, t1: float, f1: float) -> tuple[float, float]:
    """Slope and intercept of the line through two points."""
    k = (f1 - f0) / (t1 - t0)
    return k, f0 - k * t0


def _tip(ts: Sequence[float], fs: Sequence[float], j: int) -> list[float]:
    """Where the V through the points nearest the lowest, ``j`` (not at an end), has its tip.

    The lowest point is on the branch whose secant to it is the steeper; that branch's line
    (through the lowest point and its neighbour on the branch) reaches 0 at the singular point
    of an index that falls to 0 (first guess). Where the index does not reach 0 that guess
    overshoots the minimum; the second is where that line meets the other branch's (through
    its two points nearest the tip). Empty if the slopes do not fall then rise.
    """
    sl = (fs[j] - fs[j - 1]) / (ts[j] - ts[j - 1])
    sr = (fs[j + 1] - fs[j]) / (ts[j + 1] - ts[j])
    if not (sl < 0.0 < sr and np.isfinite(sl) and np.isfinite(sr)):
        return []
    if abs(sl) >= abs(sr):  # the lowest on the falling branch
        own = _line(ts[j - 1], fs[j - 1], ts[j], fs[j])
        other = (_line(ts[j + 1], fs[j + 1], ts[j + 2], fs[j + 2])
                 if j + 2 < len(ts) and np.isfinite(fs[j + 2]) else None)
    else:
        own = _line(ts[j], fs[j], ts[j + 1], fs[j + 1])
        other = (_line(ts[j - 2], fs[j - 2], ts[j - 1], fs[j - 1])
                 if j >= 2 and np.isfinite(fs[j - 2]) else None)
    out = [-own[1] / own[0]]
    if other is not None and own[0] * other[0] < 0.0:
        out.append((other[1] - own[1]) / (own[0] - other[0]))
    return out


def _fast_dip(cells: Sequence[tuple[float, float]], key: str, tol: float, t_tol: float
              ) -> Search:
    """The singular point of a dip in few points: V-fit steps, safeguarded; returns its ``t``.

    ``cells``: the cells bracketing the dip, ``(t, index)`` sorted by ``t`` (two or three:
    the dip's cell and its neighbours on the line; the index there is the cells' own).

    Near a singular point an index falls linearly to 0 from both sides (a V), so each step
    fits the V to the lowest point ``c`` and its neighbours ``a < c < b``: the side whose
    secant is steeper holds two points of one branch; its slope, mirrored through the point
    on the other side, puts the V's tip (its minimum, 0 or not). The tip is asked for, kept
    inside the bracket and at least ``t_tol / 4`` from the points known; a step that does not
    halve the bracket within three is replaced by a golden-section one, so the search never
    does worse than the sweep's golden section. A minimum well above 0 (:data:`FLAT_ABOVE`,
    :data:`FLAT`) ends the search at once. Else it stops when the points either side of the
    lowest are at most ``t_tol`` apart (the tip located to ``t_tol / 2``: closed by asking
    ``c ± t_tol / 2`` once the fit lands on ``c``). Where the index reads below ``tol`` (a
    floor, of a rank decision), the floor's edges are bisected to ``t_tol`` and its centre is
    the point (:func:`~urdfscrew.sweeps.events.find_events`' rule). The point returned has
    been asked for (its value is known).
    """
    g2 = (3.0 - math.sqrt(5.0)) / 2.0  # the golden section's inner fraction
    pts = dict(cells)
    quarter = 0.25 * t_tol
    width0 = max(pts) - min(pts)
    stalls, best_width = 0, width0
    for _ in range(MAX_FAST_STEPS):
        ts = sorted(pts)
        j = min(range(len(ts)), key=lambda k: (pts[ts[k]], k))
        c, fc = ts[j], pts[ts[j]]
        a = ts[j - 1] if j > 0 else None
        b = ts[j + 1] if j + 1 < len(ts) else None
        lo_t, hi_t = (c if a is None else a), (c if b is None else b)
        width = hi_t - lo_t
        if width <= t_tol or not np.isfinite(fc):
            break
        if width <= 0.5 * best_width:
            best_width, stalls = width, 0
        else:
            stalls += 1
        if a is not None and b is not None and fc > FLAT_ABOVE:
            steepest = max(abs(fc - pts[a]) / (c - a), abs(pts[b] - fc) / (b - c))
            if fc > FLAT * steepest * width:
                break  # a minimum well above 0: not a singular point
        x = None
        if a is not None and b is not None and stalls < 3:
            for guess in _tip(ts, [pts[t] for t in ts], j):
                if abs(guess - c) < 0.5 * t_tol:  # the fit lands on c: close the bracket
                    x = c - 0.5 * t_tol if c - lo_t > hi_t - c else c + 0.5 * t_tol
                elif np.isfinite(guess) and lo_t + quarter <= guess <= hi_t - quarter \
                        and min(abs(guess - t) for t in ts) >= quarter:
                    x = guess
                if x is not None:
                    break
        if x is None or not lo_t + quarter <= x <= hi_t - quarter \
                or min(abs(x - t) for t in ts) < quarter:
            stalls = 0  # a golden step into the larger side of the bracket
            x = c + g2 * (hi_t - c) if hi_t - c >= c - lo_t else c - g2 * (c - lo_t)
        pts[x] = yield x, key, "index"
    ts = sorted(pts)
    j = min(range(len(ts)), key=lambda k: (pts[ts[k]], k))
    t = ts[j]
    if pts[t] < tol:  # a floor: its centre, each edge bisected to t_tol

        def edge(k: int, step: int) -> Search:
            inside = ts[k]
            while 0 <= k + step < len(ts) and pts[ts[k + step]] < tol:
                k += step
                inside = ts[k]
            if not 0 <= k + step < len(ts):
                return inside  # the floor reaches the bracket's end
            outside, reach = ts[k + step], t_tol
            while abs(outside - inside) > 2.0 * reach:  # outwards, doubling, to the edge
                probe = inside + step * reach
                v = yield probe, key, "index"
                if not v < tol:
                    outside = probe
                    break
                inside, reach = probe, 2.0 * reach
            return (yield from _bisect(inside, outside, key, tol, t_tol))

        left = yield from edge(j, -1)
        right = yield from edge(j, 1)
        t = 0.5 * (left + right)
    yield t, key, "index"
    return t


def searches(ts: np.ndarray, series: dict[str, np.ndarray], ok: np.ndarray, tol: float,
             threshold: float, t_tol: float, fast: bool = False) -> list[Search]:
    """The searches :func:`~urdfscrew.sweeps.events.find_events` runs on a sampled line.

    Args:
        ts: shape (n,): the line's parameter values.
        series: ``index_<kind>`` and the flags along the line, shape (n,) each.
        ok: shape (n,): the assembled samples.
        tol, threshold, t_tol: the rank tolerance, the dip threshold and the refinement's
            tolerance on ``t``.
        fast: dips searched by :func:`_fast_dip` (each returns its point: ``(i, key,
            search)``, ``i`` the dip's cell) rather than the sweep's golden section.
    """
    n = ts.size
    okl = [bool(x) for x in ok]
    out: list[Search] = []
    for key in KINDS:
        idx, flag = series[f"index_{key}"], series[key]

        def on(i: int, flag=flag) -> bool:
            return okl[i] and flag[i] == 1.0

        for i in candidate_samples(idx, flag, ok):
            starts = on(i) and (i == 0 or not on(i - 1))
            dip = dips(idx, okl, i, threshold)
            prev_ok = i > 0 and okl[i - 1]
            if not (starts or dip) or (starts and not prev_ok and not dip):
                continue
            if starts and prev_ok and i + 1 < n and on(i + 1):
                out.append(_onset(float(ts[i - 1]), float(ts[i]), key, t_tol))
                continue
            lo = float(ts[i - 1]) if prev_ok else float(ts[i])
            hi = float(ts[i + 1]) if i + 1 < n else float(ts[i])
            if hi > lo and fast:
                near = [j for j in (i - 1, i, i + 1) if 0 <= j < n and okl[j]
                        and lo <= float(ts[j]) <= hi]
                cells = [(float(ts[j]), float(idx[j]) if np.isfinite(idx[j]) else np.inf)
                         for j in near]
                out.append((i, key, _fast_dip(cells, key, tol, t_tol)))
            elif hi > lo:
                out.append(_dip(lo, hi, key, tol, t_tol))
    return out


class LineSearch:
    """The searches of one sampled line (a :class:`~urdfscrew.sweeps.paths.Path`).

    ``known`` holds what they found: the points assembled and analysed, by ``t`` (``known``
    of :func:`~urdfscrew.sweeps.events.find_events`). ``found`` (of :func:`searches`): the
    searches, or ``(i, key, search)`` for a fast dip search, whose point ``t`` is kept in
    ``results`` as ``(i, key, t)`` when it ends.
    """

    def __init__(self, path: Path, qs: np.ndarray, ok: np.ndarray, series: dict[str, np.ndarray],
                 found: list, continuation: Callable[[], Continuation]) -> None:
        self.path, self.qs, self.ok = path, qs, ok
        #: dips searched fast (:mod:`urdfscrew.maps.dip_events` describes them)
        self.fast = False
        self.found: list[Search] = [f[2] if isinstance(f, tuple) else f for f in found]
        self._tags = {id(f[2]): f[:2] for f in found if isinstance(f, tuple)}
        self.results: list[tuple[int, str, float]] = []
        #: Every cell reachable and no flag on at the first: with no search, nothing to find.
        self.quiet = bool(ok.all()) and not any(
            bool(ok[0]) and series[key][0] == 1.0 for key in KINDS)
        self.known: dict[float, tuple[Configuration, BatchResult] | None] = {}
        # the points assembled, sorted by t: the cells', then the searches'
        self._t = [float(t) for t, o in zip(path.t, ok, strict=True) if o]
        self._q = [q for q, o in zip(qs, ok, strict=True) if o]
        self._new = continuation
        self._model = continuation().mech.model
        self._spacing = float(np.min(np.diff(path.t))) if path.t.size > 1 else np.inf
        # One continuation per search: its operator stays where that search's bracket shrinks.
        self._conts: dict[int, Continuation] = {}

    def guess(self, t: float) -> np.ndarray:
        """A guess at ``t``: the assembled point nearest it (a continuation step from it).

        Where the two assembled points nearest ``t`` are both within :data:`INTERPOLATE` cell
        spacings of it, the line through them (interpolated or extrapolated: second-order
        accurate). Not from farther points: where the configuration turns fast between two
        cells (a leg passing close to its base anchor swings through a large angle), a
        configuration interpolated between them can lead the solve onto another assembly
        branch than the cells' (the other sign of that leg's length).
        """
        ts, qs = self._t, self._q
        i = bisect.bisect_left(ts, t)
        if i < len(ts) and ts[i] == t:
            return qs[i]
        near = sorted((k for k in range(i - 2, i + 2) if 0 <= k < len(ts)),
                      key=lambda k: abs(ts[k] - t))[:2]
        reach = INTERPOLATE * self._spacing
        if len(near) == 2 and all(abs(ts[k] - t) <= reach for k in near):
            a, b = near
            return pin.interpolate(self._model, qs[a], qs[b], (t - ts[a]) / (ts[b] - ts[a]))
        return qs[near[0]]

    def assemble(self, t: float, search: int) -> Configuration | None:
        """The configuration at ``t`` by continuation from the nearest one (None: not reached).

        ``search``: the search asking (its own continuation).
        """
        cont = self._conts.get(search)
        if cont is None:
            cont = self._conts[search] = self._new()
        try:
            st = cont.solve(self.path.at(t), self.guess(t))
        except AssemblyError:
            return None
        i = bisect.bisect_left(self._t, t)
        self._t.insert(i, t)
        self._q.insert(i, st.q)
        return st


def _value(row: tuple[Configuration, BatchResult] | None, key: str, what: str) -> float:
    """What a search is sent: the index or the flag at a point.

    The index is inf where not assembled or NaN; the flag 1.0 or 0.0, NaN where not assembled.
    """
    if row is None:
        return np.inf if what == "index" else np.nan
    b = row[1]
    if what == "flag":
        return 1.0 if bool(getattr(b, key)[0]) else 0.0
    val = float(getattr(b, f"index_{key}")[0])
    return np.inf if np.isnan(val) else val


class BatchRow:
    """Configuration ``i`` of a batched result, read as a result of one configuration.

    ``row.name`` is ``b.name[i:i + 1]`` for the per-configuration arrays of ``b`` (the
    others as they are), sliced when read: a search reads two or three of the result's
    fields at a point, not all of them.
    """

    __slots__ = ("_b", "_i", "_n")

    def __init__(self, b: BatchResult, i: int) -> None:
        self._b, self._i, self._n = b, i, len(b.dof)

    def __getattr__(self, name: str):
        v = getattr(self._b, name)
        if isinstance(v, np.ndarray) and v.ndim and v.shape[0] == self._n:
            return v[self._i:self._i + 1]
        return v


def run_lockstep(lines: Sequence[LineSearch], plan: BatchPlan, tol: float, generic) -> None:
    """Run every search of ``lines`` to its end, each round's points analysed in one batch.

    Fills each line's ``known`` points. A point asked twice (by two searches of one line, or
    again by one) is assembled and analysed once.
    """
    active: list[tuple[LineSearch, Search, tuple[float, str, str]]] = []
    for ln in lines:
        for s in ln.found:
            try:
                active.append((ln, s, next(s)))
            except StopIteration:
                continue
    while active:
        new: dict[tuple[int, float], Configuration] = {}
        for ln, s, (t, _, _) in active:
            if t not in ln.known and (id(ln), t) not in new:
                st = ln.assemble(t, id(s))
                if st is None:
                    ln.known[t] = None
                else:
                    new[(id(ln), t)] = st
        if new:
            g = generic
            b = plan.analyse(np.array([st.q for st in new.values()]), tol,
                             g.generic_constraint_order, g.generic_limb_orders)
            by_id = {id(ln): ln for ln, _, _ in active}
            for i, ((lid, t), st) in enumerate(new.items()):
                by_id[lid].known[t] = (st, BatchRow(b, i))
        nxt = []
        for ln, s, (t, key, what) in active:
            try:
                nxt.append((ln, s, s.send(_value(ln.known[t], key, what))))
            except StopIteration as end:
                tag = ln._tags.get(id(s))
                if tag is not None:
                    ln.results.append((tag[0], tag[1], float(end.value)))
        active = nxt
