"""The compiled transmission series: the clear configurations of a batch in one loop.

:func:`urdfscrew.batch.transmission_batch.transmission_batch` in NumPy spends its time on
a dozen batched SVDs per configuration (spans of velocities, the platform's 6 × 6 systems) and
on hundreds of small NumPy calls. Where every decision is clear, the same numbers follow from
less: one compiled loop over the configurations (numba, cached on disk:
:mod:`urdfscrew.batch.transmission_kernels_numba`, imported only when it runs) computes, for a
mechanism whose limbs are all serial, from the arrays the batch analysis already holds (the
world joint rows, the centres, each limb's decomposition
:meth:`~urdfscrew.batch.plan.BatchPlan.serial_decomposition`):

1. the joint centres the indices use, by :mod:`urdfscrew.batch.joint_centres_batch`'s rules
   (:mod:`urdfscrew.batch.joint_centres_numba`, a kernel of its own);
2. per actuator ``Se⊥`` from its limb's pseudo-inverse (as ``BatchPlan.dual``: ``e`` with
   ``swap(unit rows) e = δ_actuator``, checked to 1e-10); the force of the transmission
   wrench along ``g``, the velocity of the output point under ``Se⊥``'s twist, less its part
   in the span of the velocities under the locked limb. With ``V'`` (r × 3) the velocities of
   the locked basis (the limb's motion basis projected off ``Se⊥``), ``V = V' + c gᵀ`` and
   ``Vᵀ V = V'ᵀ V' + g gᵀ``: one one-sided Jacobi SVD of ``V'`` (accurate small singular
   values, as the rank rule needs) decides both spans: in its right singular basis ``J'``,
   ``V``'s singular values are those of ``M = [[σ'_kept, 0], [γ_keptᵀ, |γ_off|]]`` (``γ =
   J'ᵀ g``; the smallest at least ``1 / |M⁻¹|_F``) and others no larger than ``V'``'s
   dropped ones; the direction the NumPy path takes from a third SVD is ``g`` projected off
   ``span V'``;
3. ``F = [C ; W]`` (the limbs' constraint rows and the normalised transmission wrenches, 6 × 6
   when their numbers add up to 6) inverted by Gauss-Jordan with partial pivoting: column
   ``j`` of ``F⁻¹`` is reciprocal to every row but ``j``. Where ``F`` is invertible, ``span C``
   is the platform constraint (its rank is the rows' number), so the columns of the wrenches
   are the output twists of the NumPy path (its pseudo-inverse of ``[span C ; W]``) and the
   columns of the constraints the restricted twists of the constraint index;
4. the largest effort by virtual work on those columns: each ``W_i = α_i Se⊥_i + β_i C_i``
   (its limb's locked reciprocal, checked to 1e-10), so ``v_i = F⁻¹ e_W_i`` is reciprocal to
   every constraint and every other ``Se⊥_j``, and the equilibrium ``[Se⊥ d, C] x = b``
   (``b`` the load normalised, negated; ``d = units / gain``) gives ``x_i = α_i (b · v_i) /
   d_i``; the load point (the platform frame's origin) from its chain's placements.

The powers are ``transmission_batch._power``'s. A configuration is **declined** (left to the
NumPy path, and from there to the per-configuration reference where that path leaves it) when
a decision is not clear: a value within :data:`BAND` of a threshold the NumPy path uses without
a margin, or within ``MARGIN × BAND`` of one it uses with its margin ``MARGIN``; a span whose
ranks do not differ by one (the couple rule); a limb constraint of order two or more, or of an
order not shared with the batch's order-one limbs; ``C`` and ``W`` not six rows; ``F`` or
``A = [Se⊥ d, C]`` not clearly invertible, by ``σ₆ ≥ 1 / |M⁻¹|_F`` and ``σ₁ ≤ |M|_F`` (``F``:
``σ₆ > BAND × 1e-4 max(1, σ₁)``, the NumPy path's clear duals ×10, and above the platform
rank's tolerance; ``A``: ``σ₆ / σ₁ > BAND × 1e-5`` with ``|A⁻¹|_F ≤ |F⁻¹ T|_F max(1, 1 /
min |d|)``, ``F = T [C ; Se⊥]``, far from the statics' rank and residual thresholds); a joint
row not of the kind it has at the batch's first configuration. Elsewhere the values equal the
NumPy path's to round-off (``tests/batch/test_transmission_kernels.py``: generic, random,
near-singular and singular configurations of the bundled models). The bundled 3-RPS, 3-PRS and
6-UPS are the kernel's; mechanisms with redundant limb constraints (planar, spherical, the
3-UPU), limbs with internal loops and wrenches that are couples stay on the NumPy path.

Which path runs: :func:`wanted` (the compiled backend's minimum batch, then numba available).
"""

from __future__ import annotations

import weakref
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ..mechanism.pairs import centre_structure
from ..screws import rank_decisions as rd
from ..screws.decision_frame import MEET_ANGLE, MEET_DISTANCE

#: The kernel's own margin: a value within this factor of a threshold is declined (on top of
#: the NumPy path's ``MARGIN`` where it has one).
BAND = 10.0

_kernel: dict = {"fn": None, "tried": False}
# per mechanism (and its graph), per actuation and pattern of line rows: the kernels' structure
# tables, built once, not per batch nor per plan (a sweep makes its own plan); per plan: the
# platform's chain (read from the model as the plan's kinematics is)
_structure: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_chains: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


class ClearBatch(NamedTuple):
    """The kernel's values where ``ok`` (NaN elsewhere).

    input, output: shape (N, actuators); lti, constraint_index, max_effort: shape (N,)
    (max_effort NaN without a load); ok: shape (N,), bool.
    """

    input: np.ndarray
    output: np.ndarray
    lti: np.ndarray
    constraint_index: np.ndarray
    max_effort: np.ndarray
    ok: np.ndarray


def _get():
    if not _kernel["tried"]:
        _kernel["tried"] = True
        try:
            from . import joint_centres_numba as jn
            from . import transmission_kernels_numba as kn

            _warm(jn.joint_centres, kn.transmission_clear)
            _kernel["fn"] = (jn.joint_centres, kn.transmission_clear)
        except Exception:  # noqa: BLE001 - any failure of numba means: the NumPy path
            _kernel["fn"] = None
    return _kernel["fn"]


def _warm(centres, fn) -> None:
    """Compile (or load from the cache) now, on empty batches of the right types."""
    z, i, b = np.zeros, np.int64, np.bool_
    pts, ok = centres(z((0, 1, 6)), z((0, 3)), 1.0, z(1, i), z(1, i), z(2, i), z(1, i),
                      z(2, i), z(1, i), z(1, i), z(2, i), z(1, i), z(2, i), MEET_ANGLE,
                      MEET_DISTANCE, BAND)
    fn(z((0, 1)), z((0, 1, 6)), z((0, 1, 6)), z((0, 3)), 1.0, 1e-9, z((0, 1, 6, 6)),
       z((0, 1, 6)), z((0, 1), i), z(1, i), z(2, i), z(1, i), z(1, i), z(1, i), z(1, i),
       z(1, i), z(1, i), z(1, b), z(1, b), pts, ok, -1, True, z(6), False, z(3), z(1, i),
       z(1, b), z(1, i), z((1, 3, 3)), z((1, 3)), z((1, 3, 3)), z((1, 3, 3)), z((1, 3)), z(3),
       BAND)


#: About how long numba takes to compile the two kernels here on a first use (s, on 2
#: shared cores; announced by :func:`urdfscrew.batch.kinematics_kernels.prepare`).
COMPILE_SECONDS = 30.0


def compile_pending() -> bool:
    """True when a kernel here is not in numba's on-disk cache (its first use compiles it).

    False when both load from the cache, or neither will run (numba missing, or
    ``URDFSCREW_KERNELS=numpy``); compiles nothing.
    """
    if rd.environment_backend() == "numpy":
        return False
    try:
        from ..closure.continuation_kernels import numba_cached
        from . import joint_centres_numba as jn
        from . import transmission_kernels_numba as kn
    except Exception:  # noqa: BLE001 - no numba: nothing compiles
        return False
    return any(numba_cached(k) is False for k in (jn.joint_centres, kn.transmission_clear))


def available() -> bool:
    """True when the compiled kernel can run (numba importable and compiling)."""
    return _get() is not None


def wanted(n: int) -> bool:
    """True when a batch of ``n`` configurations should use the kernel (as the gather's rule)."""
    return rd.compiled_for(n) and available()


class _Tables(NamedTuple):
    """The fixed arguments of the kernels for one mechanism and actuation."""

    limb_rows: np.ndarray
    limb_r0: np.ndarray
    act_limb: np.ndarray
    act_pos: np.ndarray
    act_row: np.ndarray
    act_out: np.ndarray
    act_in: np.ndarray
    limb_out: np.ndarray
    centres: tuple  # the arguments of joint_centres_numba.joint_centres after rows, c, L


def _centre_tables(mech, edge_rows, line0: np.ndarray, wanted: list[int]) -> tuple | None:
    """:func:`~urdfscrew.batch.joint_centres_numba.joint_centres`' tables for ``wanted``.

    None when a wanted joint has no centre (neither located nor with an axis).
    """
    n_tree = mech.model.njoints - 1
    lines = [np.flatnonzero(line0[sl]) + sl.start for sl in edge_rows]
    located = [False] * n_tree + [lj.type in ("spherical", "universal") for lj in mech.loop_joints]
    has_axis = [True] * n_tree + [lj.type in ("revolute", "continuous", "cylindrical")
                                  for lj in mech.loop_joints]
    groups, adjacent = centre_structure(mech)

    def kind(e: int) -> int | None:  # step 1's rule of joint e (None: it has no centre)
        return 0 if located[e] else 1 if has_axis[e] and lines[e].size else None

    if any(kind(e) is None for e in wanted):
        return None
    steps = list(wanted)  # every joint whose step 1 is needed: the wanted and their mates
    for e in wanted:
        steps += [j for j in groups[e] if j != e and kind(j) is not None and j not in steps]
    at = {e: j for j, e in enumerate(steps)}
    lrows, lrow0, arows, ar0 = [], [0], [], [0]
    for e in steps:
        lrows += list(lines[e])
        lrow0.append(len(lrows))
        if kind(e) == 1:
            for j in adjacent[e]:
                arows += list(lines[j])
        ar0.append(len(arows))
    mates, mate0, mrows, mrow0 = [], [0], [], [0]
    for e in wanted:
        others = [j for j in groups[e] if j != e]
        mates += [at[j] for j in others if kind(j) is not None]
        mate0.append(len(mates))
        for j in others:
            mrows += list(lines[j])
        mrow0.append(len(mrows))
    i64 = np.int64
    return (np.array([kind(e) for e in steps], i64), np.array(lrows, i64),
            np.array(lrow0, i64), np.array(arows, i64), np.array(ar0, i64),
            np.arange(len(wanted), dtype=i64), np.array(mates, i64), np.array(mate0, i64),
            np.array(mrows, i64), np.array(mrow0, i64))


def _tables(plan, line0: np.ndarray, refs, limb_out) -> _Tables | None:
    """The kernels' structure tables, or None when a wanted joint has no centre."""
    wanted = sorted({e for r in refs for e in r if e is not None}
                    | {e for e in limb_out if e is not None})
    centres = _centre_tables(plan.mech, plan.edge_rows, line0, wanted)
    if centres is None:
        return None
    slot = {e: s for s, e in enumerate(wanted)}
    i64 = np.int64
    act_limb, act_pos, act_row = [], [], []
    for ap in plan.actuator_plans:
        row = plan.edge_rows[ap.edge].start
        act_limb.append(ap.limb)
        act_pos.append(list(plan.limbs[ap.limb].rows).index(row))
        act_row.append(row)
    sizes = [len(lp.rows) for lp in plan.limbs]
    return _Tables(np.concatenate([np.asarray(lp.rows, i64) for lp in plan.limbs]),
                   np.concatenate([[0], np.cumsum(sizes)]).astype(i64), np.array(act_limb, i64),
                   np.array(act_pos, i64), np.array(act_row, i64),
                   np.array([slot[o] for o, _ in refs], i64),
                   np.array([slot[o if i is None else i] for o, i in refs], i64),
                   np.array([-1 if e is None else slot[e] for e in limb_out], i64), centres)


def _platform_chain(plan):
    """(chain of joints from the root, the platform frame's joint, its translation there)."""
    model = plan.mech.model
    frame = model.frames[model.getBodyId(plan.mech.platform)]
    j = int(frame.parentJoint)
    chain = []
    while j > 0:
        chain.append(j)
        j = int(model.parents[j])
    return (np.array(chain[::-1], np.int64), int(frame.parentJoint),
            np.array(frame.placement.translation, dtype=float))


def transmission_clear(plan, q: np.ndarray, rows: np.ndarray, centres: np.ndarray,
                       nrows: np.ndarray, tol: float, generic: int | None,
                       load: Sequence[float] | None, load_point: Sequence[float] | None,
                       refs: Sequence[tuple[int, int | None]], limb_out: Sequence[int | None],
                       line0: np.ndarray) -> ClearBatch | None:
    """The transmission indices (and largest effort) of ``q`` (N, nq) where they are clear.

    Args:
        plan: the batch plan (every limb serial; no kinematically redundant limb).
        q: shape (N, nq); rows (N, rows, 6), centres (N, 3), nrows: the plan's pass at ``q``
            (:meth:`~urdfscrew.batch.plan.BatchPlan.start_pass`).
        tol: the rank tolerance; generic: the generic platform constraint order, or None.
        load: shape (6,) or None; load_point: shape (3,) or None (the platform frame's origin).
        refs: per actuator, its output and input reference edges (the input None: the
            output's); limb_out: per limb, its output edge (or None).
        line0: shape (rows,), bool: which rows are lines at the batch's first configuration.

    Returns:
        The values and ``ok`` (module docstring), or None where the structure is not the
        kernel's (a limb that is not serial, a wanted centre of another rule, a load about
        the platform's origin without batched kinematics).
    """
    fns = _get()
    mech = plan.mech
    if fns is None or not all(lp.serial for lp in plan.limbs):
        return None
    kin = plan.kinematics
    if load is not None and load_point is None and not kin.supported:
        return None
    graph, memo = _structure.get(mech, (None, None))
    if graph is not mech.graph:
        memo = {}
        _structure[mech] = (mech.graph, memo)
    key = (tuple(plan.actuators), line0.tobytes(), tuple(refs), tuple(limb_out))
    if key not in memo:
        memo[key] = _tables(plan, line0, refs, limb_out)
    tab = memo[key]
    if tab is None:
        return None
    if kin.supported and plan not in _chains:
        _chains[plan] = _platform_chain(plan)
    chain = _chains.get(plan)
    n, nl = q.shape[0], len(plan.limbs)
    facs = [plan.serial_decomposition(k, nrows, tol) for k in range(nl)]
    lvt = np.stack([f[0] for f in facs], axis=1)
    lsv = np.zeros((n, nl, 6))
    for k, f in enumerate(facs):
        lsv[:, k, : f[3].shape[1]] = f[3]
    lrank = np.ascontiguousarray(np.stack([f[4] for f in facs], axis=1), dtype=np.int64)
    single = np.any(lrank == 5, axis=0)
    if kin.supported:
        t = kin.tables
        fk = (chain[0], t["prismatic"], t["idx_q"], t["r0"], t["p0"], t["r0k"], t["r0k2"],
              t["r0a"], chain[2])
    else:
        fk = (np.zeros(0, np.int64), np.zeros(1, np.bool_), np.zeros(1, np.int64),
              np.zeros((1, 3, 3)), np.zeros((1, 3)), np.zeros((1, 3, 3)), np.zeros((1, 3, 3)),
              np.zeros((1, 3)), np.zeros(3))
    has_load = load is not None
    lv = np.asarray(load if has_load else np.zeros(6), dtype=float).reshape(6)
    pt = np.asarray(load_point if load_point is not None else np.zeros(3), dtype=float)
    rows = np.ascontiguousarray(rows)
    centres = np.ascontiguousarray(centres)
    pts, pts_ok = fns[0](rows, centres, float(mech.length), *tab.centres, MEET_ANGLE,
                         MEET_DISTANCE, BAND)
    out = fns[1](np.ascontiguousarray(q, dtype=float), rows, np.ascontiguousarray(nrows),
                 centres, float(mech.length), float(tol), lvt, lsv, lrank,
                 tab.limb_rows, tab.limb_r0, tab.act_limb, tab.act_pos, tab.act_row,
                 tab.act_out, tab.act_in, tab.limb_out, single,
                 np.ascontiguousarray(line0, dtype=np.bool_), pts, pts_ok,
                 -1 if generic is None else int(generic), has_load, lv, load_point is not None,
                 pt.reshape(3), *fk, BAND)
    return ClearBatch(*out)
