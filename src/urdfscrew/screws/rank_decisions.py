"""Rank decisions: the one place where a singular value is judged, for one matrix or a batch.

Every order, count and index in urdfscrew comes from the rules below, applied to singular values
of rows in a normalised frame (:class:`~urdfscrew.screws.systems.Scale`). They take arrays with
any leading batch axes: ``rows`` of shape ``(..., k, n)``, singular values ``(..., m)``.

- **Unit rows** (:func:`unit_rows`): each row divided by its norm (a screw's amplitude does not
  change its span); zero rows stay zero.
- **Relative rank** (:func:`rank`): the number of ``σ > tol · σ₁``; 0 when ``σ₁ = 0``. For unit
  rows, where magnitudes carry no meaning.
- **Absolute rank** (``absolute=True``): the number of ``σ > tol · max(1, σ₁)``. For rows whose
  magnitudes carry meaning (projections of orthonormal bases, closure matrices): rows of pure
  round-off give rank 0.
- **Conditioning** (:func:`conditioning`): ``σ₁ / σ_r`` of a decision of rank ``r`` (1 for
  ``r = 0``), and the **direction threshold** it implies (:func:`direction_threshold`):
  ``max(tol, 100 ε κ)``, below which a direction part is round-off of the basis (a couple).
- **Index ratios** (:func:`index_ratio`): ``σ_g / ref`` (``ref`` = ``σ₁``, or ``max(1, σ₁)`` for
  the absolute rule), 1 for ``g ≤ 0``, 0 when fewer than ``g`` values or ``ref = 0``.
- **Marginal** (:func:`marginal`): a singular value within :data:`MARGIN_FACTOR` of its
  threshold, so that the decision could flip with small noise.
- **Lie closure** (:func:`lie_closed`): every bracket of two basis members lies in the span.

The singular value decompositions behind them (:func:`svd`) run on one of two backends:
``"numpy"`` (LAPACK through :func:`numpy.linalg.svd`: the reference) and ``"compiled"``
(:mod:`urdfscrew.linalg.small_svd`, one-sided Jacobi compiled with numba, for matrices of at most 6
columns, in batches of at least :data:`COMPILED_MIN_BATCH`). The default is ``"compiled"`` when
numba imports, else ``"numpy"``; the environment variable ``URDFSCREW_KERNELS`` (``numpy`` or
``compiled``) or :func:`set_backend` choose. Both
feed the same rules here, so the two paths cannot decide differently by construction of the
rule, only by the last bits of a singular value.
"""

from __future__ import annotations

import os

import numpy as np

from ..errors import UsageError
from ..linalg.lapack_svd import svd as lapack_svd
from .screw import swap_halves

#: Default relative tolerance of rank decisions (on singular values of unit-normalised rows).
DEFAULT_TOL = 1e-9

#: A decision is *marginal* when a singular value lies within this factor of the tolerance.
MARGIN_FACTOR = 100.0

#: Translation counts treat a direction part below this multiple of the basis's round-off
#: error (machine epsilon × the condition number of the decision that made the basis) as zero.
DIRECTION_ERROR_FACTOR = 100.0

#: A Lie bracket leaves the span when its residual exceeds this multiple of ``tol · max(1, |b|)``.
LIE_RESIDUAL_FACTOR = 10.0

#: The largest number of columns the compiled kernels handle (screw rows have 6).
COMPILED_MAX_COLUMNS = 6

BACKENDS = ("numpy", "compiled")

#: Batches of fewer matrices than this go to NumPy even on the compiled backend: one matrix
#: gains nothing from compiling, and a single analysis then never imports numba (~0.7 s).
COMPILED_MIN_BATCH = 16

_EPS = float(np.finfo(float).eps)
_state = {"backend": None, "min_batch": COMPILED_MIN_BATCH}


def _compiled_available() -> bool:
    from ..linalg import small_svd

    return small_svd.available()


def set_backend(name: str | None, min_batch: int = COMPILED_MIN_BATCH) -> str:
    """Choose the SVD backend: ``"numpy"``, ``"compiled"`` or None (the default rule).

    Args:
        name: the backend.
        min_batch: on the compiled backend, batches of fewer matrices use NumPy (1: none).

    Returns:
        the backend now in use (``"numpy"`` when ``"compiled"`` was asked for but numba is
        missing: never a wrong answer, only a slower one).

    Raises:
        UsageError: an unknown name.
    """
    if name is not None and name not in BACKENDS:
        raise UsageError(f"unknown kernel backend {name!r}; use one of: {', '.join(BACKENDS)}")
    if name is None:
        name = environment_backend() or "compiled"
    if name == "compiled" and not _compiled_available():
        name = "numpy"
    _state["backend"] = name
    _state["min_batch"] = max(1, int(min_batch))
    return name


def environment_backend() -> str | None:
    """The backend ``URDFSCREW_KERNELS`` asks for (None when unset); imports nothing.

    Raises:
        UsageError: a value that is not a backend.
    """
    env = os.environ.get("URDFSCREW_KERNELS", "").strip().lower()
    if env and env not in BACKENDS:
        raise UsageError(f"URDFSCREW_KERNELS={env!r} is not a backend; use one of: "
                         + ", ".join(BACKENDS))
    return env or None


def backend() -> str:
    """The SVD backend in use (see :func:`set_backend`)."""
    if _state["backend"] is None:
        set_backend(None)
    return _state["backend"]


def compiled_for(count: int) -> bool:
    """Whether a batch of ``count`` items runs on the compiled backend (:func:`set_backend`).

    The size is checked first: below the minimum batch, numba is never imported.
    """
    return count >= _state["min_batch"] and backend() == "compiled"


def svd(a: np.ndarray, compute_uv: bool = True, compute_u: bool = False):
    """Singular values (and vectors) of ``a`` (..., k, n), largest first.

    Args:
        a: the matrices.
        compute_uv: also ``vt`` (..., n, n) (the full right factor: its rows past the rank span
            the null space).
        compute_u: also ``u`` (..., k, min(k, n)); only with ``compute_uv``. Columns of ``u``
            whose singular value is zero are not meaningful (zero in the compiled backend).

    Returns:
        ``s`` (..., min(k, n)); or ``(s, vt)``; or ``(u, s, vt)`` with ``compute_u``.
    """
    a = np.asarray(a, dtype=float)
    k, n = a.shape[-2], a.shape[-1]
    if k == 0 or n == 0:
        lead = a.shape[:-2]
        s = np.zeros((*lead, 0))
        if not compute_uv:
            return s
        vt = np.broadcast_to(np.eye(n), (*lead, n, n)).copy()
        return (np.zeros((*lead, k, 0)), s, vt) if compute_u else (s, vt)
    count = a.size // (k * n)
    if n <= COMPILED_MAX_COLUMNS and compiled_for(count):
        from ..linalg import small_svd

        flat = a.reshape(-1, k, n)
        u, s, vt = small_svd.svd(flat, compute_uv, compute_u)
        lead = a.shape[:-2]
        s = s.reshape(*lead, -1)
        if not compute_uv:
            return s
        vt = vt.reshape(*lead, n, n)
        return (u.reshape(*lead, k, -1), s, vt) if compute_u else (s, vt)
    if not compute_uv:
        return lapack_svd(a, compute_uv=False)
    u, s, vt = lapack_svd(a, full_matrices=True)
    return (u[..., : min(k, n)], s, vt) if compute_u else (s, vt)


def unit_rows(rows: np.ndarray) -> np.ndarray:
    """Rows (..., k, n) divided by their norms; zero rows stay zero."""
    rows = np.asarray(rows, dtype=float)
    # numpy.linalg.norm(rows, axis=-1, keepdims=True), as it computes it, without its dispatch
    norms = np.sqrt(np.add.reduce(rows * rows, axis=-1, keepdims=True))
    return np.divide(rows, norms, out=np.zeros(rows.shape), where=norms > 0)


def rank(sv: np.ndarray, tol: float, absolute: bool = False) -> np.ndarray:
    """The rank decision (module docstring) on singular values (..., m), largest first.

    Returns:
        int array of shape (...,) (a NumPy integer for one matrix).
    """
    if type(sv) is np.ndarray and sv.dtype == np.float64 and (
            sv.ndim == 1 or sv.ndim == 2 and sv.shape[0] == 1):
        # one matrix: the same comparisons, without the broadcasting machinery
        one = sv if sv.ndim == 1 else sv[0]
        if one.shape[0] == 0:
            r = 0
        else:
            top = one[0]
            ref = (1.0 if top <= 1.0 else top) if absolute else top  # np.maximum(1, top)
            r = int(np.count_nonzero(one > tol * ref)) if top > 0 else 0
        return np.int64(r) if sv.ndim == 1 else np.array([r], dtype=np.int64)
    sv = np.asarray(sv, dtype=float)
    if sv.shape[-1] == 0:
        return np.zeros(sv.shape[:-1], dtype=np.int64)[()]
    top = sv[..., :1]
    ref = np.maximum(1.0, top) if absolute else top
    count = np.sum(sv > tol * ref, axis=-1)
    return np.where(sv[..., 0] > 0, count, 0)[()]


def span(rows: np.ndarray, tol: float, absolute: bool = False, swap: bool = False,
         compute_u: bool = False):
    """One decision on rows (..., k, 6): unit rows (unless ``absolute``), SVD, rank.

    Args:
        rows: the rows.
        tol: rank tolerance.
        absolute: the absolute rule, on the rows as given (not unit).
        swap: decompose ``swap_halves(rows)``: then ``vt[rank:]`` spans the reciprocal of the
            rows (``x ∘ y = swap(x) · y``) and ``swap(vt[:rank])`` their span.
        compute_u: also return ``u``.

    Returns:
        ``(s, vt, rank)``, or ``(u, s, vt, rank)`` with ``compute_u``.
    """
    a = rows if absolute else unit_rows(rows)
    if swap:
        a = swap_halves(a)
    out = svd(a, compute_uv=True, compute_u=compute_u)
    r = rank(out[-2], tol, absolute)
    return (*out, r)


def complement(basis: np.ndarray) -> np.ndarray:
    """Full right factor ``vt`` (..., 6, 6) of ``swap(basis)`` (..., k, 6).

    For an orthonormal basis of order ``r`` (zero rows past it), ``vt[r:]`` spans its
    reciprocal.
    """
    return svd(swap_halves(basis), compute_uv=True)[1]


def conditioning(sv: np.ndarray, order: np.ndarray | int) -> np.ndarray:
    """``σ₁ / σ_order`` (..., ) of a decision; 1 for order 0 or without values."""
    if (type(sv) is np.ndarray and sv.ndim == 1 and sv.dtype == np.float64
            and isinstance(order, (int, np.integer))):  # one decision: the same division
        m = sv.shape[0]
        if m == 0:
            return np.float64(1.0)
        top, smallest = sv[0], sv[min(max(int(order) - 1, 0), m - 1)]
        return top / smallest if 0 < order <= m and top > 0 and smallest > 0 else np.float64(1.0)
    sv = np.asarray(sv, dtype=float)
    order = np.asarray(order)
    if sv.shape[-1] == 0:
        return np.ones(np.broadcast_shapes(sv.shape[:-1], order.shape))[()]
    idx = np.clip(order - 1, 0, sv.shape[-1] - 1)
    smallest = np.take_along_axis(sv, np.broadcast_to(idx, sv.shape[:-1])[..., None],
                                  axis=-1)[..., 0]
    ok = (order > 0) & (order <= sv.shape[-1]) & (sv[..., 0] > 0) & (smallest > 0)
    return np.where(ok, sv[..., 0] / np.where(ok, smallest, 1.0), 1.0)[()]


def direction_threshold(tol: float, cond: np.ndarray | float) -> np.ndarray:
    """``max(tol, 100 ε κ)``: direction singular values at or below it are couples."""
    return np.maximum(tol, DIRECTION_ERROR_FACTOR * _EPS * np.asarray(cond, dtype=float))[()]


def count_above(values: np.ndarray, threshold: np.ndarray | float) -> np.ndarray:
    """The number of ``values`` (..., m) above ``threshold`` (...,)."""
    return np.sum(np.asarray(values) > np.asarray(threshold)[..., None], axis=-1)[()]


def direction_counts(basis: np.ndarray, mask: np.ndarray | None, tol: float,
                     cond: np.ndarray | float) -> np.ndarray:
    """Rotations (directions) of masked orthonormal bases (..., 6, 6) (or (..., k, 6)).

    The number of singular values of the bases' direction parts above
    :func:`direction_threshold`.
    """
    b = basis if mask is None else basis * mask[..., None]
    if b.shape[-2] == 0:
        return np.zeros(b.shape[:-2], dtype=np.int64)[()]
    return count_above(svd(b[..., :3], compute_uv=False), direction_threshold(tol, cond))


def index_ratio(sv: np.ndarray, g: int | np.ndarray, absolute: bool = False) -> np.ndarray:
    """``σ_g / ref`` (...,) with ``ref = σ₁`` (or ``max(1, σ₁)`` when ``absolute``).

    1 where ``g ≤ 0``; 0 where fewer than ``g`` values or ``ref = 0``. ``g`` may vary per
    matrix (an int array broadcasting against ``sv.shape[:-1]``).
    """
    if (type(sv) is np.ndarray and sv.ndim == 1 and sv.dtype == np.float64
            and isinstance(g, (int, np.integer)) and 0 < g <= sv.shape[0]):
        top = sv[0]  # one matrix: the same division
        ref = (1.0 if top <= 1.0 else top) if absolute else top  # np.maximum(1, top)
        return sv[g - 1] / ref if ref > 0 else np.float64(0.0)
    sv = np.asarray(sv, dtype=float)
    lead = sv.shape[:-1]
    m = sv.shape[-1]
    if isinstance(g, (int, np.integer)) and 0 < g <= m:
        # one order for every matrix: the same values divided (the same bits), read directly
        ref = np.maximum(1.0, sv[..., 0]) if absolute else sv[..., 0]
        return np.divide(sv[..., g - 1], ref, out=np.zeros(lead), where=ref > 0)[()]
    g = np.broadcast_to(np.asarray(g), lead)
    if m == 0:
        return np.where(g <= 0, 1.0, 0.0)[()]
    ref = np.maximum(1.0, sv[..., 0]) if absolute else sv[..., 0]
    idx = np.clip(g - 1, 0, m - 1)
    val = np.take_along_axis(sv, idx[..., None], axis=-1)[..., 0]
    ratio = np.divide(val, ref, out=np.zeros(lead), where=ref > 0)
    ratio = np.where(g > m, 0.0, ratio)
    return np.where(g <= 0, 1.0, ratio)[()]


def marginal(sv: np.ndarray, tol: float, direction_sv: np.ndarray | None = None,
             direction_thr: float | np.ndarray | None = None) -> np.ndarray:
    """True where a decision could flip with small noise (module docstring).

    Args:
        sv: (..., m) singular values of a relative decision (judged against ``σ₁``).
        tol: its tolerance.
        direction_sv: (..., d) direction singular values of the basis, with
        direction_thr: (...,) their threshold (:func:`direction_threshold`).
    """
    sv = np.asarray(sv, dtype=float)
    lo, hi = tol / MARGIN_FACTOR, tol * MARGIN_FACTOR
    if sv.shape[-1]:
        top = sv[..., :1]
        rel = np.where(top > 0, sv / np.where(top > 0, top, 1.0), sv)
    else:
        rel = sv
    out = np.any((rel > lo) & (rel < hi), axis=-1)
    if direction_sv is not None:
        d = np.asarray(direction_sv, dtype=float)
        t = np.asarray(direction_thr, dtype=float)[..., None]
        out = out | np.any((d > t / MARGIN_FACTOR) & (d < t * MARGIN_FACTOR), axis=-1)
    return out[()]


def clearly_above(values: np.ndarray, tol: float) -> np.ndarray:
    """``values > 100 tol`` (the margin of a clear decision, e.g. an actuator transmitting)."""
    return np.asarray(values) > MARGIN_FACTOR * tol


#: Per order k < 6, the pairs ``i < j`` of rows :func:`lie_closed` brackets (read-only).
_PAIRS = {k: tuple(ix.copy() for ix in np.triu_indices(k, 1)) for k in range(2, 6)}
for _ix in (ix for pair in _PAIRS.values() for ix in pair):
    _ix.setflags(write=False)


def lie_closed(basis: np.ndarray, mask: np.ndarray | None, tol: float) -> np.ndarray:
    """Whether the span of orthonormal rows (..., k, 6) is closed under the Lie bracket.

    A bracket ``b`` of two members (rows ``i < j`` kept by ``mask`` (..., k)) with
    ``|b| > tol`` leaves the span when its residual exceeds ``10 tol max(1, |b|)``. A span of
    order 6 is all twists, closed without a bracket. All pairs are bracketed in one step.
    """
    from .screw import lie_bracket

    b = np.asarray(basis, dtype=float)
    k = b.shape[-2]
    if mask is None and b.ndim == 2:  # one system, every row kept: the same steps, fewer
        if k < 2 or k >= 6:
            return np.True_
        first, second = _PAIRS[k]
        br = lie_bracket(b[first], b[second])
        nb = np.sqrt(np.add.reduce(br * br, axis=-1))  # numpy.linalg.norm(br, axis=-1)
        d = br - np.einsum("...pk,...kd->...pd", np.einsum("...kd,...pd->...pk", b, br), b)
        res = np.sqrt(np.add.reduce(d * d, axis=-1))
        leaves = res > LIE_RESIDUAL_FACTOR * tol * np.maximum(1.0, nb)
        return np.bool_(not np.any((nb > tol) & leaves))
    if mask is None:
        mask = np.ones(b.shape[:-1], dtype=bool)
    closed = np.ones(b.shape[:-2], dtype=bool)
    first, second = np.triu_indices(k, 1)
    if first.size == 0:
        return closed[()]
    valid = mask[..., first] & mask[..., second]  # (..., P)
    valid &= (mask.sum(axis=-1) < 6)[..., None]
    if not np.any(valid):
        return closed[()]
    span_rows = b * mask[..., None]
    br = lie_bracket(b[..., first, :], b[..., second, :])  # (..., P, 6)
    nb = np.linalg.norm(br, axis=-1)
    proj = np.einsum("...kd,...pd->...pk", span_rows, br)
    res = np.linalg.norm(br - np.einsum("...pk,...kd->...pd", proj, span_rows), axis=-1)
    leaves = res > LIE_RESIDUAL_FACTOR * tol * np.maximum(1.0, nb)
    closed &= ~np.any(valid & (nb > tol) & leaves, axis=-1)
    return closed[()]
