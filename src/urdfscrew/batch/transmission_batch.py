"""Transmission indices and the largest actuator effort of N configurations at once.

The numbers of :func:`urdfscrew.analysis.transmission.transmission` (input and output
transmission indices, LTI, constraint index) and of :func:`urdfscrew.analysis.statics.statics`
(the largest ``|effort|`` for a platform load), vectorised over a batch of assembled
configurations from the arrays of a :class:`~urdfscrew.batch.plan.BatchPlan` (world and
normalised joint screws, the limb constraint and locked-limb systems), with the same rules
(docs/analysis.md, "Transmission and constraint indices"; "Statics"):

- ``Se⊥`` per actuator: the unit member of ``W`` (reciprocal of the limb with the actuator
  locked) orthogonal to ``C`` (the limb's constraint), as
  :func:`urdfscrew.analysis.actuation.canonical_elimination`;
- the transmission wrench: the force through the output point (the centre of the limb's joint
  nearest the platform, :mod:`urdfscrew.batch.joint_centres_batch`) with its direction in the
  velocities of that point under the limb's motion and orthogonal to those under the locked
  limb, else the couple chosen the same way;
- input index at the point of its axis nearest the first joint centre after the actuator, output
  index on the twist reciprocal to the platform constraint and the other wrenches with the most
  power of the wrench, constraint index on the restricted twist, the normalised power
  ``|w ∘ t| / max`` (the maximum over the wrench's direction through its point);
- efforts: the minimum-norm solution of the platform's equilibrium in the normalised frame
  (elimination screws and limb constraint bases as columns), ``inf`` where the load leaves a
  residual (no finite balance).

**What is left to the per-configuration path** (``fallback``, values NaN there): a
configuration where one of those decisions lies within a factor :data:`MARGIN` of its threshold
(an actuator with transmission below :data:`CLEAR`, or without ``Se⊥``; a wrench found by
neither the force nor the couple rule, or near the limit of either; a rank decision of the
output twist, the restricted twist or the equilibrium near its threshold; a vanishing
projection), a limb constraint of order two or more where the constraint index is defined (its
interpretable basis decides the index), and a joint whose rows are not of its kind. Every
configuration of a mechanism with a kinematically redundant limb (its wrench an unknown of the
equilibrium) or without actuators. Near singularities, therefore, and at them (the zeros and
the undefined indices) the values are those of the per-configuration path, which stays the
reference; elsewhere they agree with it to round-off (tests/batch/test_transmission_batch.py).

On the compiled backend (batches of at least its minimum) the configurations whose decisions
are all clear go through one compiled loop instead (:mod:`.transmission_kernels`: closed forms
and 6 × 6 eliminations for the SVDs here, the same numbers to round-off); what it declines is
done here.
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..screws import rank_decisions as rd
from ..screws.screw import cross, swap_halves
from . import transmission_kernels as tk
from .joint_centres_batch import joint_centres_batch
from .plan import BatchPlan
from .redundant_limbs import redundant_limbs

#: The share of the maximum below which a direction is dropped from a span (as
#: :data:`urdfscrew.analysis.transmission.SPAN_TOL`).
SPAN_TOL = 1e-9
#: Relative size below which a singular value of the equilibrium counts as zero (as
#: :data:`urdfscrew.analysis.statics.STATICS_TOL`).
STATICS_TOL = 1e-9
#: A decision within this factor of its threshold is left to the per-configuration path.
MARGIN = 100.0
#: An actuator transmitting less than this (``|Sa ∘ Se⊥|``, unit screws) is near an IKS.
CLEAR = 1e-6


@dataclass(frozen=True)
class TransmissionBatch:
    """Per configuration, the transmission indices and the largest effort.

    Attributes:
        input, output: shape (N, actuators): ``λ_i`` and ``η_i`` (NaN where not defined).
        lti: shape (N,): the LTI; constraint_index: shape (N,): the smallest ``κ`` (NaN where
            not defined).
        max_effort: shape (N,): the largest ``|effort|`` for the load (``inf`` where it cannot be
            balanced), or None without a load.
        fallback: shape (N,), bool: configurations this batch leaves to the per-configuration
            path (module docstring); every value above is NaN there.
        compiled: shape (N,), bool: configurations the compiled kernel computed
            (:mod:`.transmission_kernels`; the others NumPy, or the fallback); None: all False.
    """

    input: np.ndarray
    output: np.ndarray
    lti: np.ndarray
    constraint_index: np.ndarray
    max_effort: np.ndarray | None
    fallback: np.ndarray
    compiled: np.ndarray | None = None

    def to_dict(self) -> dict:
        """JSON-ready form (lists; NaN as None)."""
        def clean(a):
            return None if a is None else np.where(np.isnan(a), None, a).tolist()
        return {"input": clean(self.input), "output": clean(self.output), "lti": clean(self.lti),
                "constraint_index": clean(self.constraint_index),
                "max_effort": clean(self.max_effort), "fallback": self.fallback.tolist(),
                "compiled": (np.zeros_like(self.fallback) if self.compiled is None
                             else self.compiled).tolist()}


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _near(value: np.ndarray, threshold: float | np.ndarray) -> np.ndarray:
    """Within :data:`MARGIN` of ``threshold`` (either side)."""
    return (value > threshold / MARGIN) & (value < threshold * MARGIN)


def _denormalise(rows: np.ndarray, centres: np.ndarray, length: float) -> np.ndarray:
    """Normalised rows (N, ..., 6) about ``centres`` (N, 3) back to world ray coordinates."""
    c = centres.reshape(centres.shape[:1] + (1,) * (rows.ndim - 2) + (3,))
    s = rows[..., :3]
    return np.concatenate([s, rows[..., 3:] * length + cross(np.broadcast_to(c, s.shape), s)],
                          axis=-1)


def _normalise(rows: np.ndarray, centres: np.ndarray, length: float) -> np.ndarray:
    c = centres.reshape(centres.shape[:1] + (1,) * (rows.ndim - 2) + (3,))
    s = rows[..., :3]
    return np.concatenate([s, (rows[..., 3:] - cross(np.broadcast_to(c, s.shape), s)) / length],
                          axis=-1)


def _span(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal rows (N, d, d) spanning rows (N, k, d), zero rows past the rank; marginal."""
    sv, vt = rd.svd(rows)
    top = np.maximum(1.0, sv[:, :1])
    keep = (sv > SPAN_TOL * top) & (sv[:, :1] > 0)
    out = np.zeros_like(vt)
    m = sv.shape[1]
    out[:, :m] = vt[:, :m] * keep[..., None]
    return out, np.any(_near(sv, SPAN_TOL * top), axis=1)


def _orthogonal_in(full: np.ndarray, locked: np.ndarray):
    """The unit vector (N, 3) of span(full) orthogonal to span(locked); found, marginal (N,)."""
    q, m1 = _span(locked)
    b, m2 = _span(full)
    resid = b - (b @ np.swapaxes(q, 1, 2)) @ q
    sv, vt = rd.svd(resid)
    d = vt[:, 0]
    big = np.take_along_axis(d, np.argmax(np.abs(d), axis=1)[:, None], axis=1)
    d = np.where(big > 0, d, -d)
    return d, sv[:, 0] > 1e-6, m1 | m2 | _near(sv[:, 0], 1e-6)


def _best_twist(rows: np.ndarray, wrench_n: np.ndarray):
    """The unit twist (N, 6) reciprocal to rows (N, r, 6) with the most power of ``wrench_n``.

    Normalised frame, as :func:`urdfscrew.analysis.transmission._best_twist`. Returns (twist,
    exists (N,), marginal (N,)).
    """
    n = rows.shape[0]
    if rows.shape[1] == 0:
        null_mask, sv_m = np.ones((n, 6), bool), np.zeros(n, bool)
        vt = np.broadcast_to(np.eye(6), (n, 6, 6))
    else:
        sv, vt = rd.svd(rows)
        thr = SPAN_TOL * np.maximum(1.0, sv[:, :1]) * 1e3
        rank = np.sum(sv > thr, axis=1)
        null_mask = np.arange(6)[None, :] >= rank[:, None]
        sv_m = np.any(_near(sv, thr), axis=1)
    null = vt * null_mask[..., None]
    proj = (np.swapaxes(null, 1, 2) @ (null @ wrench_n[:, :, None]))[:, :, 0]
    nn = np.linalg.norm(proj, axis=1)
    t = swap_halves(np.divide(proj, nn[:, None], out=np.zeros_like(proj),
                              where=nn[:, None] > 0))
    return t, null_mask.any(axis=1), sv_m | (null_mask.any(axis=1) & (nn < 1e-10))


def _duals(full: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row ``j`` of ``full`` (N, m, 6), a twist (dot) reciprocal to every other row.

    Where ``full`` has six non-zero rows and ``σ_6 > MARGIN × 1e-6 × max(1, σ_1)``, leaving
    row ``j`` out leaves five rows of rank 5 clearly (``σ_5`` of a submatrix is at least
    ``σ_6``), whose one null direction :func:`_best_twist` would find: column ``j`` of the
    pseudo-inverse. Returns (columns (N, 6, m), clear (N,)).
    """
    n, m = full.shape[:2]
    if m < 6:
        return np.zeros((n, 6, m)), np.zeros(n, bool)
    u, sv, vt = rd.svd(full, compute_u=True)
    clear = ((np.linalg.norm(full, axis=2) > 0).sum(axis=1) == 6) & (
        sv[:, 5] > MARGIN * 1e-6 * np.maximum(1.0, sv[:, 0]))
    inv = np.divide(1.0, sv, out=np.zeros_like(sv), where=sv > 0)
    return (np.swapaxes(vt[:, :6], 1, 2) * inv[:, None, :]) @ np.swapaxes(u[:, :, :6], 1, 2), clear


def _reciprocal_twist(full, duals, clear, j, rows, target):
    """:func:`_best_twist` of ``rows`` (``full`` without row ``j``), from ``duals`` where clear."""
    v = duals[:, :, j]
    t = swap_halves(v / np.where(clear, np.linalg.norm(v, axis=1), 1.0)[:, None])
    exists, marg = np.ones(t.shape[0], bool), np.zeros(t.shape[0], bool)
    rest = np.flatnonzero(~clear)
    if rest.size:
        t[rest], exists[rest], marg[rest] = _best_twist(rows[rest], target[rest])
    return t, exists, marg


def _power(wrench: np.ndarray, twist: np.ndarray, point: np.ndarray | None,
           length: float) -> np.ndarray:
    """Shape (N,): :func:`urdfscrew.analysis.transmission.power_coefficient` of N pairs.

    ``point`` (N, 3), NaN rows where the wrench has none (a couple), or None for none at all.
    """
    f, m = wrench[:, :3], wrench[:, 3:]
    w, v = twist[:, :3], twist[:, 3:]
    power = np.abs(_dot(f, v) + _dot(m, w))
    nf, nm = np.linalg.norm(f, axis=1), np.linalg.norm(m, axis=1)
    nw, nv = np.linalg.norm(w, axis=1), np.linalg.norm(v, axis=1)
    pt = np.full(f.shape, np.nan) if point is None else point
    is_couple = (nf <= 1e-12 * nm / length) | np.isnan(pt[:, 0])
    p = np.where(np.isnan(pt), 0.0, pt)
    h = _dot(f, m) / np.where(nf > 0, nf, 1.0) ** 2
    vp = v + cross(w, p) + h[:, None] * w
    nvp = np.linalg.norm(vp, axis=1)
    top = np.where(is_couple, nm * nw, nf * nvp)
    scale = np.where(is_couple, nm * (nw + nv / length), nf * (nvp + nw * length))
    zero = (top <= 1e-12 * scale) | (top == 0.0)
    return np.where(zero, 0.0, np.minimum(1.0, power / np.where(zero, 1.0, top)))


def _platform_distances(mech, edges: Sequence[int]) -> dict[int, int]:
    """Per limb edge, the joints between it and the platform (as the per-configuration path)."""
    g = mech.graph
    dist = {g.platform: 0}
    frontier = [g.platform]
    while frontier:
        nxt = []
        for b in frontier:
            for i in edges:
                e = g.edges[i]
                for u, v in ((e.parent, e.child), (e.child, e.parent)):
                    if u == b and v not in dist and v != g.base:
                        dist[v] = dist[b] + 1
                        nxt.append(v)
        frontier = nxt
    far = len(edges) + 1
    return {i: min(dist.get(g.edges[i].parent, far), dist.get(g.edges[i].child, far))
            for i in edges}


def _points(mech, edges: Sequence[int], actuator: int | None, has_centre: Sequence[bool]
            ) -> tuple[int | None, int | None]:
    """The output and input reference edges of a limb (its joint centres; structure only)."""
    dist = _platform_distances(mech, edges)
    located = sorted((dist[i], i) for i in edges if has_centre[i] and i != actuator)
    out = located[0][1] if located else None
    after = [(d, i) for d, i in located if actuator in dist and d < dist[actuator]]
    return out, (max(after)[1] if after else out)


def _nearest_on(wrench: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """Shape (N, 3): the point of the axis of line wrenches (N, 6) nearest ``ref`` (N, 3)."""
    s, s0 = wrench[:, :3], wrench[:, 3:]
    ss = _dot(s, s)
    foot = cross(s, s0) / ss[:, None]
    d = s / np.sqrt(ss)[:, None]
    return foot + d * _dot(ref - foot, d)[:, None]


def _rows(basis: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Rows of ``basis`` (N, 6, 6) kept by ``mask`` (N, 6), the others zero: (N, r, 6).

    Rows no configuration keeps are left out (they change no span, projection or non-zero
    singular value).
    """
    used = mask.any(axis=0)
    return basis[:, used] * mask[:, used, None]


def _elimination(w: np.ndarray, c: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit ``Se⊥`` (N, 6) of W (N, 6, 6) and C ⊆ W (orthonormal rows, zero rows ignored).

    :func:`urdfscrew.analysis.actuation.canonical_elimination` per configuration; (Se⊥, found).
    """
    if w.shape[1] == 0:
        return np.zeros((w.shape[0], 6)), np.zeros(w.shape[0], bool)
    resid = w - (w @ np.swapaxes(c, 1, 2)) @ c
    sv, vt = rd.svd(resid)
    v = vt[:, 0]
    big = np.take_along_axis(v, np.argmax(np.abs(v), axis=1)[:, None], axis=1)
    return np.where(big >= 0, v, -v), sv[:, 0] > max(tol, 1e-12) * 10.0


def _load_points(plan: BatchPlan, q: np.ndarray, point) -> np.ndarray:
    """Shape (N, 3): the load point given, else the platform frame's origin per configuration."""
    if point is not None:
        return np.broadcast_to(np.asarray(point, dtype=float).reshape(3), (q.shape[0], 3))
    mech, kin = plan.mech, plan.kinematics
    if not kin.supported:
        return np.array([mech.platform_pose(qi)[:3, 3] for qi in q]).reshape(-1, 3)
    frame = mech.model.frames[mech.model.getBodyId(mech.platform)]
    rot, pos = kin.placements(q)
    return kin.act(rot, pos, frame.parentJoint, np.array(frame.placement.translation))


def transmission_batch(plan: BatchPlan, qs: np.ndarray, tol: float,
                       generic_constraint_order: int | None = None,
                       load: Sequence[float] | None = None,
                       load_point: Sequence[float] | None = None, *,
                       compiled: bool | None = None) -> TransmissionBatch:
    """The transmission indices (and the largest effort for ``load``) of ``qs`` (N, nq).

    Args:
        plan: the batch plan of the mechanism and its actuators.
        qs: shape (N, nq), assembled configurations.
        tol: rank tolerance of the limb systems.
        generic_constraint_order: the platform constraint order away from a CS (whether the
            limb constraints are redundant); None: each configuration's.
        load: shape (6,), ``(f ; m_p)`` about ``load_point`` (world frame), or None.
        load_point: shape (3,), or None: the platform frame's origin at each configuration.
        compiled: the compiled kernel for the clear configurations
            (:mod:`urdfscrew.batch.transmission_kernels`, the others here); None: where
            :func:`~urdfscrew.batch.transmission_kernels.wanted`; False: NumPy only.

    Returns:
        The indices; ``fallback`` marks what is left to the per-configuration path (module
        docstring).
    """
    mech = plan.mech
    q = np.asarray(qs, dtype=float).reshape(-1, mech.model.nq)
    n, na = q.shape[0], len(plan.actuator_plans)
    if n == 0 or na == 0 or any(redundant_limbs(mech)) or mech.graph.platform is None:
        return _undecided(n, na, load)
    rows, centres, nrows = plan.start_pass(q, tol)
    line0 = _line_rows(rows[0])
    refs, limb_out = _references(plan, line0)
    if any(r[0] is None for r in refs):  # no output point: the elimination screw, one by one
        return _undecided(n, na, load)
    use = tk.wanted(n) if compiled is None else bool(compiled) and tk.available()
    clear = tk.transmission_clear(plan, q, rows, centres, nrows, tol, generic_constraint_order,
                                  load, load_point, refs, limb_out, line0) if use else None
    if clear is None:
        return _transmission_numpy(plan, q, tol, generic_constraint_order, load, load_point,
                                   (rows, centres, nrows), refs, limb_out, line0)
    fb = np.zeros(n, bool)
    out = TransmissionBatch(clear.input, clear.output, clear.lti, clear.constraint_index,
                            clear.max_effort if load is not None else None, fb, clear.ok)
    rest = np.flatnonzero(~clear.ok)
    if rest.size:  # the declined ones in NumPy (a new pass: the plan's cache is the batch's)
        sub = transmission_batch(plan, q[rest], tol, generic_constraint_order, load,
                                 load_point, compiled=False)
        for name in ("input", "output", "lti", "constraint_index", "max_effort", "fallback"):
            if getattr(out, name) is not None:
                getattr(out, name)[rest] = getattr(sub, name)
    return out


def _line_rows(rows: np.ndarray) -> np.ndarray:
    """Shape (k,), bool: which of rows (k, 6) are lines (``axes``' rule, without the axes)."""
    s2 = np.einsum("...i,...i->...", rows[:, :3], rows[:, :3])
    m2 = np.einsum("...i,...i->...", rows[:, 3:], rows[:, 3:])
    return (s2 > 1e-24 * m2) & (s2 > 0)


def _undecided(n: int, na: int, load) -> TransmissionBatch:
    """Every configuration left to the per-configuration path."""
    nan = np.full(n, np.nan)
    return TransmissionBatch(np.full((n, na), np.nan), np.full((n, na), np.nan), nan,
                             nan.copy(), None if load is None else nan.copy(),
                             np.ones(n, bool))


def _references(plan: BatchPlan, line0: np.ndarray):
    """Per actuator its (output, input) reference edges, per limb its output edge.

    Which joints have a centre: S and U loop joints, and joints with an axis line (at the
    batch's first configuration, ``line0`` (rows,)).
    """
    mech = plan.mech
    graph, memo = _references_memo.get(mech, (None, None))
    if graph is not mech.graph:
        memo = {}
        _references_memo[mech] = (mech.graph, memo)
    key = (tuple(plan.actuators), line0.tobytes())
    if key not in memo:
        memo[key] = _find_references(plan, line0)
    return memo[key]


# per mechanism (and its graph), per actuation and pattern of line rows: the reference edges
# (structure, found once, not per batch nor per plan)
_references_memo: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _find_references(plan: BatchPlan, line0: np.ndarray):
    mech = plan.mech
    n_tree = mech.model.njoints - 1
    kinds = [None] * n_tree + [lj.type for lj in mech.loop_joints]
    has_centre = [t in ("spherical", "universal") or (
        t in (None, "revolute", "continuous", "cylindrical") and bool(line0[sl].any()))
        for t, sl in zip(kinds, plan.edge_rows, strict=True)]
    refs = [_points(mech, plan.limbs[ap.limb].limb.edges, ap.edge, has_centre)
            for ap in plan.actuator_plans]
    limb_out = [_points(mech, lp.limb.edges, None, has_centre)[0] for lp in plan.limbs]
    return refs, limb_out


def _transmission_numpy(plan, q, tol, generic_constraint_order, load, load_point, passed,
                        refs, limb_out, line0) -> TransmissionBatch:
    """:func:`transmission_batch` in NumPy, on the plan's pass ``passed`` at ``q``."""
    mech = plan.mech
    n, na = q.shape[0], len(plan.actuator_plans)
    fb = np.zeros(n, bool)
    rows, centres, nrows = passed
    L = mech.length
    nl = len(plan.limbs)
    cons = [plan.limb_constraint(k, nrows, tol) for k in range(nl)]
    c_rows = [_rows(b, m) for b, m in cons]
    motions = [swap_halves(_rows(b, ~m)) for b, m in cons]
    wanted = sorted({e for r in refs for e in r if e is not None}
                    | {e for e in limb_out if e is not None})
    pts, irregular = joint_centres_batch(mech, plan.edge_rows, rows, centres, wanted)
    fb |= irregular
    sas, perps, wrenches, inputs, points = [], [], [], [], []
    for ap, (e_out, e_in) in zip(plan.actuator_plans, refs, strict=True):
        k, r = ap.limb, plan.edge_rows[ap.edge].start
        if plan.limbs[k].serial:
            # W = C ⊕ Se⊥ (Se⊥ from the limb's own decomposition, BatchPlan.dual), its
            # reciprocal the limb's motion without the direction dual to Se⊥: one row fewer
            # (a spanning set with the singular values of an orthonormal basis, and a zero)
            perp = plan.dual(k, r, nrows, tol)
            found = np.linalg.norm(perp, axis=1) > 0.5
            m = swap_halves(motions[k])
            locked = swap_halves(m - (m @ perp[:, :, None]) * perp[:, None, :])
        else:
            wb, wm = plan.limb_constraint(k, nrows, tol, locked=[r])
            perp, found = _elimination(_rows(wb, wm), c_rows[k], tol)
            found &= wm.sum(axis=1) > cons[k][1].sum(axis=1)
            locked = swap_halves(_rows(wb, ~wm))
        sa = rows[:, r]
        sa_n = _normalise(sa[:, None], centres, L)[:, 0]
        sa_n = sa_n / np.linalg.norm(sa_n, axis=1, keepdims=True)
        trans = np.abs(_dot(sa_n, swap_halves(perp)))
        fb |= ~found | (trans < CLEAR)
        p_out = pts[e_out]
        p_in = pts[e_in] if e_in is not None else p_out
        rel = (p_out - centres)[:, None, :] / L

        def velocities(m: np.ndarray, rel=rel) -> np.ndarray:
            return m[..., 3:] + cross(m[..., :3], np.broadcast_to(rel, m[..., :3].shape))
        f, fok, fmarg = _orthogonal_in(velocities(motions[k]), velocities(locked))
        mo = np.zeros_like(f)
        if not fok.all():  # the couple rule, where no force transmits
            mo, mok, mmarg = _orthogonal_in(motions[k][..., :3], locked[..., :3])
            fb |= ~fok & (mmarg | ~mok)
        fb |= fmarg
        line = np.concatenate([f, cross(p_out, f)], axis=1)
        cpl = np.concatenate([np.zeros_like(mo), mo], axis=1)
        wrench = np.where(fok[:, None], line, cpl)
        point = np.where(fok[:, None], _nearest_on(np.where(fok[:, None], line, 1.0), p_out),
                         np.nan)
        p = np.where(fok[:, None], _nearest_on(np.where(fok[:, None], line, 1.0), p_in), np.nan)
        inputs.append(p)  # the input point; the powers of every actuator below, at once
        sas.append(sa)
        perps.append(perp)
        wrenches.append(wrench)
        points.append(point)
    w_rows = [_normalise(w[:, None], centres, L)[:, 0] for w in wrenches]
    # the platform constraint: one decision over every limb's constraint (combine_limbs)
    stack = np.concatenate(c_rows, axis=1)
    if stack.shape[1]:
        _, vt_p, rank_p = rd.span(stack, tol, swap=True)
        pc = swap_halves(_rows(vt_p, np.arange(6)[None, :] < rank_p[:, None]))
    else:
        pc, rank_p = np.zeros((n, 0, 6)), np.zeros(n, dtype=np.int64)
    outputs = []
    full = np.concatenate([pc, np.stack(w_rows, axis=1)], axis=1)
    duals, clear = _duals(full)
    for i in range(na):
        others = [w_rows[j] for j in range(na) if j != i]
        rows_i = np.concatenate([pc, *(o[:, None] for o in others)], axis=1)
        wn = w_rows[i] / np.linalg.norm(w_rows[i], axis=1, keepdims=True)
        t, exists, marg = _reciprocal_twist(full, duals, clear, pc.shape[1] + i, rows_i, wn)
        fb |= marg
        outputs.append((_denormalise(t[:, None], centres, L)[:, 0], exists))
    # the powers of every actuator in one pass: (actuators × N) pairs
    w_all = np.concatenate(wrenches)
    inp = _power(w_all, np.concatenate(sas), np.concatenate(inputs), L).reshape(na, n).T
    out = _power(w_all, np.concatenate([tw for tw, _ in outputs]), np.concatenate(points),
                 L).reshape(na, n).T
    out = np.where(np.stack([e for _, e in outputs], axis=1), out, np.nan)
    lti = np.fmin.reduce(np.concatenate([inp, out], axis=1), axis=1)
    ci, cfb = _constraint_index(mech, cons, c_rows, w_rows, rank_p, generic_constraint_order,
                                [None if e is None else pts[e] for e in limb_out], centres, L)
    fb |= cfb
    effort = None
    if load is not None:
        effort, sfb = _largest_effort(plan, q, sas, perps, c_rows, centres, load, load_point)
        fb |= sfb
        effort = np.where(fb, np.nan, effort)
    return TransmissionBatch(np.where(fb[:, None], np.nan, inp),
                             np.where(fb[:, None], np.nan, out), np.where(fb, np.nan, lti),
                             np.where(fb, np.nan, ci), effort, fb)


def _constraint_index(mech, cons, c_rows, w_rows, rank_p, generic, points, centres, L):
    """Per configuration the smallest ``κ`` (NaN where not defined), and what to fall back."""
    n = centres.shape[0]
    orders = np.stack([m.sum(axis=1) for _, m in cons], axis=1)
    target = rank_p if generic is None else np.full(n, int(generic))
    defined = orders.sum(axis=1) == target
    fb = defined & np.any(orders > 1, axis=1)
    singles = [k for k in range(len(cons)) if np.any(orders[:, k] == 1)]
    if any(points[k] is None for k in singles):
        return np.full(n, np.nan), defined & np.any(orders > 0, axis=1)
    c_n = {k: c_rows[k].sum(axis=1) for k in singles}  # the one row where order 1
    kappa = np.full(n, np.inf)
    masked = [c_n[j] * (orders[:, j] == 1)[:, None] for j in singles]
    full = np.stack([*masked, *w_rows], axis=1) if masked or w_rows else np.zeros((n, 0, 6))
    duals, clear = _duals(full)
    for pos, k in enumerate(singles):
        one = orders[:, k] == 1
        others = [c_n[j] * (orders[:, j] == 1)[:, None] for j in singles if j != k]
        rows = np.stack([*others, *w_rows], axis=1) if others or w_rows else np.zeros((n, 0, 6))
        t, exists, marg = _reciprocal_twist(full, duals, clear, pos, rows, c_n[k])
        c = _denormalise(c_n[k][:, None], centres, L)[:, 0]
        ns, nm = np.linalg.norm(c[:, :3], axis=1), np.linalg.norm(c[:, 3:], axis=1)
        ratio = ns / np.where(nm > 0, nm, 1.0)
        is_couple = ns <= 1e-9 * nm
        safe = np.where(is_couple[:, None], np.array([1.0, 0, 0, 0, 0, 0]), c)
        pt = np.where(is_couple[:, None], np.nan, _nearest_on(safe, points[k]))
        tw = _denormalise(t[:, None], centres, L)[:, 0]
        value = np.where(exists, _power(c, tw, pt, L), 0.0)
        kappa = np.where(defined & one, np.minimum(kappa, value), kappa)
        fb |= defined & one & (marg | _near(ratio, 1e-9))
    return np.where(np.isfinite(kappa) & defined, kappa, np.nan), fb


def _largest_effort(plan, q, sas, perps, c_rows, centres, load, load_point):
    """The largest ``|effort|`` (N,) for ``load`` (``inf``: no balance), and what to fall back.

    :func:`urdfscrew.analysis.statics.statics` in the normalised frame: columns the
    elimination screws over their gain (revolute efforts over ``L``) and the limb constraint
    bases; the minimum-norm efforts of the equilibrium (its preload removed).
    """
    n, L = q.shape[0], plan.mech.length
    f = np.asarray(load, dtype=float).reshape(6)
    p = _load_points(plan, q, load_point)
    w = np.concatenate([np.broadcast_to(f[:3], (n, 3)), f[3:] + cross(p, np.broadcast_to(
        f[:3], (n, 3)))], axis=1)
    b = -_normalise(w[:, None], centres, L)[:, 0]
    units = np.stack([np.where(np.linalg.norm(sa[:, :3], axis=1) > 0, L, 1.0) for sa in sas],
                     axis=1)
    cols = []
    for i, (sa, perp) in enumerate(zip(sas, perps, strict=True)):
        se = _denormalise(perp[:, None], centres, L)[:, 0]
        gain = _dot(sa, swap_halves(se))
        cols.append(perp * (units[:, i] / np.where(gain != 0, gain, 1.0))[:, None])
    a = np.concatenate([np.stack(cols, axis=2), *(np.swapaxes(c, 1, 2) for c in c_rows)], axis=2)
    na, m = len(sas), a.shape[2]
    u, sv, vt = rd.svd(a, compute_u=True)
    top = np.maximum(sv[:, :1], 1e-300)
    keep = sv > STATICS_TOL * top
    rank = keep.sum(axis=1)
    fb = np.any(_near(sv / top, STATICS_TOL), axis=1)
    inv = np.divide(1.0, sv, out=np.zeros_like(sv), where=keep)
    coef = (b[:, None, :] @ u[:, :, : sv.shape[1]])[:, 0] * inv
    x0 = (coef[:, None, :] @ vt[:, : sv.shape[1]])[:, 0]
    resid = np.linalg.norm(b - (a @ x0[:, :, None])[:, :, 0], axis=1)
    bnorm = np.maximum(np.linalg.norm(b, axis=1), 1e-300)
    unbalanced = resid > 1e-7 * bnorm
    fb |= _near(resid / bnorm, 1e-7)
    tau = tau0 = x0[:, :na]
    if np.any(rank < m):  # a null space: the efforts' share of it (the preload) removed
        null = vt * (np.arange(m)[None, :] >= rank[:, None])[..., None]
        sv2, vt2 = rd.svd(null[:, :, :na])
        thr = 1e-6 * np.maximum(1.0, sv2[:, :1])
        span = vt2[:, : sv2.shape[1]] * (sv2 > thr)[..., None]
        fb |= np.any(_near(sv2, thr), axis=1) & ~unbalanced
        tau = tau0 - (np.swapaxes(span, 1, 2) @ (span @ tau0[:, :, None]))[:, :, 0]
    largest = np.max(np.abs(tau * units), axis=1)
    return np.where(unbalanced, np.inf, largest), fb
