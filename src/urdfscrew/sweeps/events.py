"""Events of a sweep: singularities located between samples, refined, and described.

Three things raise a candidate, for each kind (inverse, direct, constraint):

- **a flag switches on** between two assembled samples (or is on at the first sample, or at
  the first sample after failed ones);
- **an index has a local minimum** below ``threshold`` (a singularity crossed between samples,
  with the flag on at no sample);
- **the path leaves the reachable set**: an assembled sample is followed by one that cannot be
  assembled. The boundary is located by bisection (re-assembling warm-started from the last
  good point) and, where it is a fold, polished onto the fold itself
  (:func:`urdfscrew.closure.folds.polish_fold`); the kinds whose index is zero there are reported,
  marked ``boundary``. A DKS fold of an actuator path and a limb stretched to its reach on a pose
  path are the usual cases.

Refinement (with ``refine``): a flag that switches on and stays on is bisected to its onset; an
isolated flag or a dip is refined by golden-section search on the index over the bracketing
samples, to ``t_tol``. An event is reported when its flag is on at the refined point or its
index there is below ``zero_tol``. Refinement can stop a hair off the singular point (an index of
``1e-9`` where the exact point has 0), so the event is **described at the limit approached**:
its flags, motions and text are read with the rank tolerance raised to
``max(tol, min(1e-4, 100 × index))`` (``describe_tol`` in the event). Each event's text is the
finding of its own kind.

A flag region is reported once, at its onset. Where re-assembling between the samples does not
show the singularity the samples show (the samples may have switched assembly branch, as onto a
folded limb), the event is reported at the first flagged sample, one spacing accurate, with a
note. A dip of another index inside the region (flagged samples on both sides) adds no second
event of the region's kind.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..analysis.mechanism_analysis import singularity_at
from ..analysis.singularities import (
    GenericOrders,
    Singularity,
    platform_constraint,
    scaled_distance,
)
from ..batch.batch_result import BatchResult
from ..batch.plan import BatchPlan
from ..closure.equations import ASSEMBLY_TOL
from ..closure.folds import polish_fold
from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.poses import PoseGoal, pose_se3
from ..screws.wording import screw_to_dict
from .paths import Path, assemble_at

#: Singularity kinds: the flag and index name, and its abbreviation in events.
KINDS = {"inverse": "IKS", "direct": "DKS", "constraint": "CS"}
#: Describing an event at the limit approached: the rank tolerance is raised to
#: ``max(tol, min(DESCRIBE_MAX, DESCRIBE_FACTOR × index))``.
DESCRIBE_FACTOR = 100.0
DESCRIBE_MAX = 1e-4
#: Scaled joint-space distance of the path point a CS's generic limit is extrapolated from.
NEAR_STEP = 1e-2


@dataclass(frozen=True)
class SweepEvent:
    """A located singularity.

    Attributes:
        kind: "IKS", "DKS" or "CS".
        t: the refined parameter value.
        q: shape (nq,), the configuration there.
        index: the index of this kind there (0 at the singular point).
        motions: the uncontrolled (DKS) / gained (CS) motions (twists), read at the limit.
        text: the finding of this kind, in words.
        length: the mechanism's characteristic length (for the JSON of the motions).
        t_accuracy: half-width of the final bracket (0 when not refined).
        boundary: "leaves" or "enters" where the path leaves or enters the reachable set here,
            else None.
        describe_tol: the rank tolerance the flags, motions and text were read with.
    """

    kind: str
    t: float
    q: np.ndarray
    index: float
    motions: tuple
    text: str
    length: float = 1.0
    t_accuracy: float = 0.0
    boundary: str | None = None
    describe_tol: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"kind": self.kind, "t": self.t, "configuration": {"q": self.q.tolist()},
                "index": self.index,
                "motions": [screw_to_dict(m, "twist", self.length) for m in self.motions],
                "text": self.text, "t_accuracy": self.t_accuracy, "boundary": self.boundary,
                "describe_tol": self.describe_tol}


def evaluate(mech: Mechanism, state: Configuration, acts: Sequence[str], tol: float,
             generic: GenericOrders) -> Singularity | None:
    """The singularity at a sweep sample (the sweep's generic orders).

    :func:`~urdfscrew.analysis.mechanism_analysis.singularity_at`: the analysis' singularity
    without the rest of it (the finite-motion check, the transmission indices, the
    redundancy, the mechanism's freedoms): an event's description and location read only the
    singularity (its series come from the batch).
    """
    return singularity_at(mech, state, acts, tol, generic.generic_constraint_order,
                          generic.generic_limb_orders)


def golden_section(f: Callable[[float], float], a: float, b: float, t_tol: float
                   ) -> tuple[float, float]:
    """The minimiser of ``f`` on ``[a, b]`` by golden-section search, to ``t_tol``: (t, f(t))."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    while b - a > t_tol:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    t = 0.5 * (a + b)
    return t, f(t)


class _Probe:
    """Assembles and analyses points of the path, warm-started, and remembers them."""

    def __init__(self, mech: Mechanism, path: Path, acts: Sequence[str], tol: float,
                 generic: GenericOrders) -> None:
        self.mech, self.path, self.acts, self.tol, self.generic = mech, path, acts, tol, generic
        self.plan = BatchPlan(mech, acts)
        self.seen: dict[float, tuple[Configuration, Singularity]] = {}
        self.quick: dict[float, tuple[Configuration, BatchResult] | None] = {}

    def batched(self, t: float, guess: np.ndarray) -> tuple[Configuration, BatchResult] | None:
        """The state at ``t`` and its batched analysis (the sweep's decisions, N = 1)."""
        if t not in self.quick:
            st = self.state(t, guess)
            self.quick[t] = None if st is None else (st, self.plan.analyse(
                st.q[None], self.tol, self.generic.generic_constraint_order,
                self.generic.generic_limb_orders))
        return self.quick[t]

    def state(self, t: float, guess: np.ndarray) -> Configuration | None:
        try:
            return assemble_at(self.mech, self.path, t, guess)
        except AssemblyError:
            return None

    def analysis(self, t: float, guess: np.ndarray) -> tuple[Configuration, Singularity] | None:
        """The state at ``t`` and its singularity (the state of :meth:`batched` reused)."""
        if t not in self.seen:
            quick = self.quick.get(t)
            st = quick[0] if quick is not None else self.state(t, guess)
            if st is None:
                return None
            self.seen[t] = (st, evaluate(self.mech, st, self.acts, self.tol,
                                         self.local_generic(t, st)))
        return self.seen[t]

    def local_generic(self, t: float, st: Configuration) -> GenericOrders:
        """The sweep's generic orders with their nearby configuration on the path next to ``t``.

        A generic limit at a CS is extrapolated from a configuration about ``0.01`` away
        (:func:`urdfscrew.analysis.singularities.generic_limit`). Where assembly modes meet (a
        parallelogram's change point) random steps can land on another mode than the path's;
        the path's own point that far before ``t`` (after it, at the start) is on its mode.
        Without one of the generic order, the sweep's (the analysis then steps at random).
        """
        g, ts = self.generic, self.path.t
        if g.generic_constraint_order is None or ts.size < 2:
            return g
        dt = float(ts[1] - ts[0])
        h = -dt if t - dt >= float(ts[0]) else dt
        near = None
        for _ in range(3):  # the step that moves the configuration about NEAR_STEP
            near = self.state(t + h, st.q)
            d = 0.0 if near is None else scaled_distance(self.mech, st, near)
            if near is None or d == 0.0:
                return g
            if 0.5 * NEAR_STEP <= d <= 2.0 * NEAR_STEP:
                break
            h *= NEAR_STEP / d
        pc, _ = platform_constraint(self.mech, near, self.tol)
        if pc.order != g.generic_constraint_order:
            return g
        return g._replace(generic_motion=pc.reciprocal(), nearby=near)

    def index(self, key: str, guess: np.ndarray) -> Callable[[float], float]:
        """The index ``key`` along the path (batched: the same values as the sweep's series)."""
        def f(t: float) -> float:
            got = self.batched(t, guess)
            if got is None:
                return np.inf
            val = float(getattr(got[1], f"index_{key}")[0])
            return np.inf if np.isnan(val) else val
        return f

    def flag(self, key: str, t: float, guess: np.ndarray) -> tuple[Configuration, bool] | None:
        """The state at ``t`` and whether the flag ``key`` is on there (batched)."""
        got = self.batched(t, guess)
        return None if got is None else (got[0], bool(getattr(got[1], key)[0]))

    def polished(self, t: float, st: Configuration, max_dt: float
                 ) -> tuple[float, Configuration]:
        """``(t, st)`` moved onto the fold of the path next to it, when there is one.

        The path parameter is an unknown of the fold system (moving at most ``max_dt``): the
        bisection leaves ``t`` a hair off the fold, where the driven values are not on it.
        """
        path = self.path
        if path.kind == "q":
            return t, st
        cols = tuple(path.columns) if path.kind == "actuators" else ()

        def drive(tv: float) -> tuple[dict[str, float], pin.SE3 | PoseGoal | None]:
            vals = path.at(tv)
            if path.kind == "actuators":
                return dict(zip(cols, vals, strict=True)), None
            if path.named:  # the given coordinates held, the others follow
                return {}, PoseGoal.of(path.pose(vals))
            return {}, pose_se3(path.pose(vals))

        fold = polish_fold(self.mech, st.q, cols, drive=drive, t=t, max_dt=max_dt)
        return (t, st) if fold is None else (fold.t, fold.state)


def _describe(probe: _Probe, key: str, kind: str, t: float, st: Configuration,
              sing: Singularity, accuracy: float, boundary: str | None, zero_tol: float
              ) -> SweepEvent | None:
    """The event of kind ``key`` at ``t`` if it is singular there (or in the limit)."""
    val = float(sing.indices.get(key, np.inf))
    if not (getattr(sing, key) or val < zero_tol):
        return None
    dtol = probe.tol
    if not getattr(sing, key):
        dtol = max(probe.tol, min(DESCRIBE_MAX, DESCRIBE_FACTOR * val))
        sing = evaluate(probe.mech, st, probe.acts, dtol, probe.local_generic(t, st))
        if not getattr(sing, key):
            # The index dips without the singularity in the limit (e.g. the direct index of a
            # serial robot at its inverse singularity, where elimination screws degenerate).
            return None
    text = kind_text(sing, key)
    if boundary == "leaves":
        text += "; the path leaves the reachable set here: the samples beyond cannot be assembled"
    elif boundary == "enters":
        text += "; the path enters the reachable set here: the samples before cannot be assembled"
    motions = {"constraint": getattr(sing, "gained", sing.motions),
               "direct": getattr(sing, "uncontrolled", sing.motions)}.get(key, ())
    return SweepEvent(kind, float(t), st.q.copy(), val, tuple(motions), text,
                      probe.mech.length, float(accuracy), boundary, float(dtol))


def _describe_all(probe: _Probe, key: str, t: float, st: Configuration, sing: Singularity,
                  accuracy: float, zero_tol: float, inside: frozenset[str] = frozenset()
                  ) -> list[SweepEvent]:
    """The event of kind ``key`` at ``t``, and of every other kind whose flag is on there.

    A singularity of another kind can coincide with this one (a DKS at a CS point, an IKS and a
    DKS at a combined singularity) while the samples around it, on either side, show only one:
    the analysis at the located point is the authority. Kinds in ``inside`` are flagged on the
    samples on both sides: the point lies inside their flag region, reported at its onset.
    """
    out = []
    for other, kind in KINDS.items():
        if other == key or (getattr(sing, other) and other not in inside):
            ev = _describe(probe, other, kind, t, st, sing, accuracy, None, zero_tol)
            if ev is not None:
                out.append(ev)
    return out


def _unconfirmed(kind: str, ts: np.ndarray, i: int, prev_ok: bool) -> str:
    """The note on a flag region the refinement did not find again, reported at sample ``i``."""
    t = float(ts[i])
    if not prev_ok:  # the path starts there (or resumes there after failed samples)
        where = "starts" if i == 0 else f"resumes (after failed samples) at t = {t:.10g}"
        return (f"the path {where} at a singular configuration: the {kind} is reported at"
                f" t = {t:.10g}, where the sample is singular; just after it the path is"
                " regular already (as where a pose path starts at the edge of the workspace,"
                " a limb stretched straight); to sweep from a regular configuration, start"
                " the path a little inside")
    return (f"the {kind} flagged at the samples from t = {t:.10g} on was not found when the"
            f" path was re-assembled between t = {float(ts[i - 1]):.10g} and {t:.10g}: the"
            " samples there may lie on another assembly mode than the points between them"
            " (compare their q in --json or --csv; more --steps, or --q, can keep one"
            f" mode); it is reported at t = {t:.10g}, one sample spacing accurate")


def kind_text(sing: Singularity, key: str) -> str:
    """The finding of kind ``key`` in a singularity's findings (its sentences of that kind)."""
    parts = [s for k, s in sing.findings if k == key]
    return "; ".join(parts) if parts else f"{key} singularity"


def dips(idx: np.ndarray, ok: Sequence[bool], i: int, threshold: float) -> bool:
    """Whether sample ``i`` is a local minimum of the index that may hide a zero.

    A minimum counts when it is below ``threshold``, or when the index falls to it at least as
    fast as its own value: the V through it and its neighbours, extended, reaches 0 within one
    sample spacing (an index that goes linearly to 0 between samples can read well above any
    fixed threshold at the nearest sample). A plateau counts once, at its first sample, and a
    plateau at 0 is a flag region, found at its onset instead.
    """
    here = idx[i]
    if np.isnan(here):
        return False
    n = idx.size

    def value(j: int) -> float:
        return float(idx[j]) if 0 <= j < n and ok[j] and not np.isnan(idx[j]) else np.inf

    left = value(i - 1)
    if left == here:  # inside a plateau: counted at its first sample
        return False
    j = i + 1
    while j < n and value(j) == here:  # a plateau: look past it (each scanned once)
        j += 1
    right = value(j)
    if not (here < left and here < right):
        return False
    if here == 0.0 and j > i + 1:
        return False
    finite = [v for v in (left, right) if np.isfinite(v)]
    if not finite:  # no assembled neighbour (or one plateau over the whole path)
        return False
    return here < threshold or max(finite) - here >= here


def candidate_samples(idx: np.ndarray, flag: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """Samples where a flag region starts or :func:`dips` may hold, in increasing order.

    A superset of both, computed at once: a flag switching on after a sample that is not on,
    and a sample whose index is below its left neighbour's and not above its right one's
    (invalid neighbours read as +inf, as in :func:`dips`); :func:`dips` decides each.
    """
    on = ok & (flag == 1.0)
    starts = on & ~np.concatenate([[False], on[:-1]])
    valid = ok & ~np.isnan(idx)
    val = np.where(valid, idx, np.inf)
    left = np.concatenate([[np.inf], val[:-1]])
    right = np.concatenate([val[1:], [np.inf]])
    dips = valid & (val < left) & (val <= right)
    return np.flatnonzero(ok & (starts | dips))


def _centre_of_floor(f: Callable[[float], float], lo: float, t: float, hi: float, tol: float,
                     t_tol: float) -> float:
    """The middle of the interval around ``t`` where ``f < tol``.

    An index read through a rank decision is exactly 0 wherever the decision says singular
    (a width of about ``tol`` over the index's slope), so the minimiser found there can be
    anywhere in that floor; the singular point is its centre (the index is symmetric about
    the point to first order). Bisects both edges to ``t_tol``.
    """
    def edge(inside: float, outside: float) -> float:
        if f(outside) < tol:
            return outside
        while abs(outside - inside) > t_tol:
            mid = 0.5 * (inside + outside)
            if f(mid) < tol:
                inside = mid
            else:
                outside = mid
        return inside

    return 0.5 * (edge(t, lo) + edge(t, hi))


def _onset(probe: _Probe, key: str, lo: float, hi: float, st_lo: Configuration,
           t_tol: float) -> tuple[float, np.ndarray, float] | None:
    """Bisect to where the flag ``key`` switches on in ``(lo, hi]`` (on at ``hi``).

    Returns:
        (t where it is on, a guess there, the half-width of the last bracket), or None.
    """
    guess = st_lo.q
    while hi - lo > t_tol:
        mid = 0.5 * (lo + hi)
        got = probe.flag(key, mid, guess)
        if got is None:
            hi = mid
            continue
        st, on = got
        if on:
            hi = mid
        else:
            lo, guess = mid, st.q
    return hi, guess, 0.5 * (hi - lo)


def _boundary(probe: _Probe, lo: float, hi: float, st_lo: Configuration, t_tol: float
              ) -> tuple[float, Configuration, float]:
    """Bisect to the last point from ``lo`` towards ``hi`` that assembles.

    ``lo`` assembles and ``hi`` does not; either may be the larger (leaving and entering the
    reachable set).

    A pose a hair beyond the reach is met in the least-squares sense (deviation up to the pose
    tolerance): past the boundary the deviation grows with the distance, so a point counts as
    reached only while its deviation stays that of ``lo`` (plus the closure tolerance).
    """
    def dev(st: Configuration) -> float:
        return 0.0 if st.pose_deviation is None else float(st.pose_deviation)

    limit = ASSEMBLY_TOL * probe.mech.length + 2.0 * dev(st_lo)
    while abs(hi - lo) > t_tol:
        mid = 0.5 * (lo + hi)
        st = probe.state(mid, st_lo.q)
        if st is None or dev(st) > limit:
            hi = mid
        else:
            lo, st_lo = mid, st
    t_f, st_f = probe.polished(lo, st_lo, max(abs(hi - lo), t_tol))
    return t_f, st_f, 0.5 * abs(hi - lo)


class AssembledStates(Sequence):
    """Per sample of a sweep, its assembled configuration, or None where it failed.

    Built from the sweep's ``qs`` (N, nq) (a row of NaN where assembly failed); a sample's
    :class:`Configuration` (residual 0) is made when read, so a sweep of N samples does not
    build N objects to read the few where events are.

    Attributes:
        assembled: shape (N,), bool: where a configuration exists.
    """

    def __init__(self, qs: np.ndarray) -> None:
        self._qs = qs
        self.assembled = ~np.isnan(qs[:, 0])

    def __len__(self) -> int:
        return int(self._qs.shape[0])

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        if not self.assembled[i]:
            return None
        return Configuration(self._qs[i], 0.0)


def find_events(mech: Mechanism, path: Path, acts: Sequence[str], tol: float,
                generic: GenericOrders, series: dict[str, np.ndarray],
                states: Sequence[Configuration | None], refine: bool, threshold: float,
                zero_tol: float, t_tol: float,
                known: Mapping[float, tuple[Configuration, BatchResult] | None] | None = None
                ) -> tuple[list[SweepEvent], list[str]]:
    """The located singularities of a sweep (module docstring), and notes on what was not.

    Args:
        series: the sweep's series (``index_<kind>`` and the flags), shape (N,) each.
        states: per sample, its assembled configuration or None where it failed.
        known: points of the path already assembled and analysed in a batch, by ``t`` (None
            where not assemblable): the refinement reads them instead of assembling again.

    Returns:
        (events sorted by ``t``, notes: refinements that left the samples' assembly branch).
    """
    notes: list[str] = []
    probe = _Probe(mech, path, acts, tol, generic)
    probe.quick.update(known or {})
    ts = path.t
    n = ts.size
    ok_arr = (states.assembled.copy() if isinstance(states, AssembledStates)
              else np.array([s is not None for s in states], dtype=bool))
    ok = ok_arr.tolist()
    events: list[SweepEvent] = []

    def add(ev: SweepEvent | None) -> None:
        if ev is None:
            return
        for e in events:
            if e.kind == ev.kind and abs(e.t - ev.t) <= max(1e3 * t_tol, e.t_accuracy,
                                                            ev.t_accuracy):
                if ev.boundary and not e.boundary:  # the boundary event says more
                    events[events.index(e)] = ev
                return
        events.append(ev)

    for key in KINDS:
        idx, flag = series[f"index_{key}"], series[key]

        def on(i: int, flag=flag) -> bool:
            return ok[i] and flag[i] == 1.0

        for i in candidate_samples(idx, flag, ok_arr):
            starts = on(i) and (i == 0 or not on(i - 1))
            dip = dips(idx, ok, i, threshold)
            if not (starts or dip):
                continue
            st_i = states[i]
            assert st_i is not None
            prev_ok = i > 0 and ok[i - 1]
            where: tuple[float, np.ndarray, float] | None  # (t, guess, accuracy)
            if not refine or (starts and not prev_ok and not dip):
                where = (float(ts[i]), st_i.q, 0.0)
            elif starts and prev_ok and i + 1 < n and on(i + 1):
                st_prev = states[i - 1]
                assert st_prev is not None
                where = _onset(probe, key, float(ts[i - 1]), float(ts[i]), st_prev, t_tol)
            else:
                lo = float(ts[i - 1]) if prev_ok else float(ts[i])
                hi = float(ts[i + 1]) if i + 1 < n else float(ts[i])
                where = (float(ts[i]), st_i.q, 0.0)
                if hi > lo:
                    f = probe.index(key, st_i.q)
                    t_star, val = golden_section(f, lo, hi, t_tol)
                    if val < tol:
                        t_star = _centre_of_floor(f, lo, t_star, hi, tol, t_tol)
                    where = (t_star, st_i.q, 0.5 * t_tol)
            got = None if where is None else probe.analysis(where[0], where[1])
            if got is not None and not _on_branch(mech, got[0].q, states, i):
                notes.append(f"near t = {where[0]:.10g} the refinement reached another assembly"
                             f" branch (the configuration jumps away from the samples'); a"
                             f" {KINDS[key]} found there is not reported")
                got = None
            # Kinds flagged on this sample and both neighbours: the point is inside their flag
            # region, reported at its onset (not again at each dip of another index in it).
            inside = frozenset(
                other for other in KINDS if other != key
                and all(ok[j] and series[other][j] == 1.0 for j in (i - 1, i, i + 1)
                        if 0 <= j < n))
            found = []
            if where is not None and got is not None:
                found = _describe_all(probe, key, where[0], got[0], got[1], where[2], zero_tol,
                                      inside)
            if starts and not any(ev.kind == KINDS[key] for ev in found):
                # The sample says singular but the refinement did not confirm it (re-assembled
                # between the samples, the mechanism is not singular there): never drop a flag
                # region; report it at the sample, one spacing accurate, and say why.
                a_i = evaluate(mech, st_i, acts, tol, generic)
                spacing = float(ts[i] - ts[i - 1]) if prev_ok else 0.0
                ev = _describe(probe, key, KINDS[key], float(ts[i]), st_i, a_i, spacing, None,
                               zero_tol)
                if ev is not None:
                    found.append(ev)
                    notes.append(_unconfirmed(KINDS[key], ts, i, prev_ok))
            for ev in found:
                add(ev)
    # Leaving (an assembled sample, then a failed one) and entering the reachable set.
    for i in range(n):
        for j, side in ((i + 1, "leaves"), (i - 1, "enters")):
            if not (0 <= j < n and ok[i] and not ok[j]):
                continue
            st_i = states[i]
            assert st_i is not None
            if refine:
                t_b, st_b, acc = _boundary(probe, float(ts[i]), float(ts[j]), st_i, t_tol)
            else:
                t_b, st_b = probe.polished(float(ts[i]), st_i, abs(float(ts[j] - ts[i])))
                acc = 0.0
            a_b = evaluate(mech, st_b, acts, tol, generic)
            for key, kind in KINDS.items():
                add(_describe(probe, key, kind, t_b, st_b, a_b, acc, side, zero_tol))
    events.sort(key=lambda e: (e.t, e.kind))
    return events, notes


def _on_branch(mech: Mechanism, q: np.ndarray, states: Sequence[Configuration | None],
               i: int) -> bool:
    """Whether ``q``, found while refining next to sample ``i``, is on the samples' branch.

    Refinement re-assembles between samples; near a bifurcation it can land on another
    branch, where what it finds is not on the path swept. ``q`` is on the branch when it is no
    farther from sample ``i`` than twice the distance to its neighbours (joint space).
    """
    base = states[i]
    assert base is not None
    near = [s.q for j in (i - 1, i + 1) if 0 <= j < len(states)
            for s in (states[j],) if s is not None]
    spacing = max((float(np.linalg.norm(pin.difference(mech.model, base.q, qj)))
                   for qj in near), default=0.0)
    return float(np.linalg.norm(pin.difference(mech.model, base.q, q))) <= 2.0 * spacing + 1e-9
