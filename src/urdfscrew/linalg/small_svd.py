"""Compiled singular value decompositions of many small matrices (at most 6 columns).

NumPy's batched :func:`numpy.linalg.svd` calls LAPACK once per matrix; for 6-column matrices
the per-call cost, not the arithmetic, dominates. Here one compiled loop (numba, cached on
disk: :mod:`urdfscrew.linalg.small_svd_kernels`) decomposes the matrices in blocks of 32, the
block's index innermost in memory, so that each arithmetic step runs on the whole block in SIMD
lanes:

1. **Reduction to a square factor.** A wide matrix ``A`` (m < n) is replaced by ``X = Rᵀ``
   (m × m) from the Householder QR ``Aᵀ = Q R``: ``A = X Qᵀ``, so ``X`` has the singular values
   of ``A``, its right singular vectors map back through ``Q[:, :m]`` and the columns
   ``Q[:, m:]`` span the null space of ``A``. A tall matrix (m > n) is replaced by ``R``
   (n × n) from ``A = Q R`` (same right vectors; left vectors map back through ``Q``).
   Householder QR is backward stable, so this costs no accuracy.
2. **One-sided Jacobi** (Hestenes) on the columns of ``X``: plane rotations of pairs of
   columns of ``W = X V`` until every pair is orthogonal to working precision (below
   ``k ε |wp| |wq|`` for ``k`` rows, the rounding error of the dot product itself), sweeping
   until no matrix of the block rotates. A pair that no matrix of the block needs to rotate is
   skipped; a matrix that does not need it gets the identity rotation (``c = 1, s = 0``: an
   exact no-op). Then ``σ_j = |w_j|`` (sorted, largest first), ``V`` the accumulated rotations
   (orthogonal to round-off) and ``u_j = w_j / σ_j``.

One-sided Jacobi is backward stable and computes small singular values to high relative
accuracy (Demmel and Veselić 1992), at least as well as LAPACK's bidiagonalisation. A column
whose norm falls to round-off of the largest (``≤ n ε``: what a rank-deficient matrix leaves in
its null directions) takes part in no further rotation; its singular value is then reported as
that round-off, as LAPACK reports ~ε σ₁ for an exact zero. The compiler may reassociate sums
and contract multiply-adds (``fastmath`` without the no-NaN/no-infinity assumptions), which
moves results by a few ulps only. The rank rules themselves live in
:mod:`urdfscrew.screws.rank_decisions` and do not change with the backend.

:func:`available` is False when numba cannot be imported (or fails to compile); callers then
use NumPy (:func:`urdfscrew.screws.rank_decisions.set_backend`).
"""

from __future__ import annotations

import numpy as np

_kernel = {"fn": None, "tried": False}


def _get():
    if not _kernel["tried"]:
        _kernel["tried"] = True
        try:
            from .small_svd_kernels import block_svd

            block_svd(np.eye(2)[None], False, True)  # compile (or load the cache) now
            _kernel["fn"] = block_svd
        except Exception:  # noqa: BLE001 - any failure of numba means: use NumPy
            _kernel["fn"] = None
    return _kernel["fn"]


def available() -> bool:
    """True when the compiled kernel can run (numba importable and compiling)."""
    return _get() is not None


def svd(a: np.ndarray, compute_uv: bool = True, compute_u: bool = False
        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(u, s, vt)`` of ``a`` (N, m, n), n ≤ 6.

    ``u`` (N, m, min(m, n)) (zeros unless ``compute_u``), ``s`` (N, min(m, n)) largest first,
    ``vt`` (N, n, n) (the identity unless ``compute_uv``).

    Raises:
        RuntimeError: when the kernel is not :func:`available`.
    """
    fn = _get()
    if fn is None:
        raise RuntimeError("the compiled SVD needs numba; use the numpy backend")
    a = np.ascontiguousarray(a, dtype=float)
    return fn(a, bool(compute_uv and compute_u), bool(compute_uv))
