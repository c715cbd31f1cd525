"""Velocity-closure null spaces found without another SVD of the closure matrix.

:func:`~urdfscrew.mechanism.kinematic_graph.solve_motion` decides the rank of the closure
matrix ``A = [B | C]`` (body twists ``B``, joint screws ``C``; one block row per edge) on its
singular values and takes the null space from its full SVD: for the whole 3-RPS that is a
66 x 69 matrix, the largest decomposition of an analysis. Two of its uses need less:

- :func:`rates_held`: the null space with some joints locked is the part of a null space
  already known where their rates are zero (a reflector's rows away from them);
- :func:`certain_motion`: where the rank decision is certain to find full row rank (from a
  lower bound on ``A``'s smallest singular value, built from the graph and a small matrix),
  the null space follows from that small matrix.

Both give the span :func:`~urdfscrew.mechanism.kinematic_graph.solve_motion` gives (another
orthonormal basis of it, equal to round-off up to a rotation of the rows), so they serve
callers that use the span only (orders, projections, ranks of its rate columns).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

from ..linalg.lapack_qr import qr_q
from ..linalg.lapack_svd import svd as lapack_svd
from ..screws.rank_decisions import MARGIN_FACTOR
from ..screws.screw import vector_norm
from .kinematic_graph import Edge, MotionSolution, closure_matrix

#: :func:`rates_held` refuses rate columns whose smallest singular value is below this (the
#: rows of a solution are orthonormal, so the columns' singular values are at most 1).
HELD_RATES_MIN = 1e-6


def rates_held(sol: MotionSolution, columns: Sequence[int]) -> np.ndarray | None:
    """Coefficients of ``sol``'s rows spanning the part of its space where ``columns`` are 0.

    Locking the joints of those rates (:func:`~urdfscrew.mechanism.kinematic_graph.solve_motion`
    with their edges' screws left out) deletes their columns from the closure matrix, so its
    null space is exactly the members of ``sol``'s with those rates zero: ``y · c = 0`` for the
    coefficients ``y`` of its rows, ``c = sol.rates[:, columns]``. The rows ``N`` returned, shape
    (n − m, n) for n rows and m columns, are an orthonormal basis of the complement of the
    columns of ``c`` (the rows of a Householder reflector past the first for one column, of a
    complete QR's ``Q`` for several), so ``N @ sol.rates`` and ``N @ sol.twists`` are an
    orthonormal basis of the space the locked closure spans.

    Valid where the null-space dimension of the locked closure is that of ``sol`` less
    ``len(columns)``: where the closure matrix keeps full row rank (a serial limb: its
    body-twist block is invertible, so it always does) and the columns are independent,
    checked here (None when their smallest singular value, a single column's norm, is below
    :data:`HELD_RATES_MIN`; the caller then solves the locked closure itself).
    """
    cols = list(columns)
    c = sol.rates[:, cols]
    n, m = c.shape
    if m == 0:
        return np.eye(n)
    if n < m:
        return None
    if m == 1:
        v = c[:, 0]
        nv = vector_norm(v)
        if nv < HELD_RATES_MIN:
            return None
        u = v / nv
        u[0] += 1.0 if u[0] >= 0 else -1.0  # H = I − 2 u uᵀ / (u·u) sends v to ∓|v| e₁
        h = np.eye(n) - np.outer(u, u) * (2.0 / float(u @ u))
        return h[1:]
    if float(lapack_svd(c, compute_uv=False)[-1]) < HELD_RATES_MIN:
        return None
    q, _ = np.linalg.qr(c, mode="complete")
    return q[:, m:].T


@functools.lru_cache(maxsize=64)
def _body_block(n_bodies: int, edges: tuple[Edge, ...], fixed: int, n_rates: int):
    """What the bound of :func:`certain_motion` needs of the body block ``B`` (the graph's).

    Returns (body columns, Z, β, ‖B‖₂, B⁺) with Z (rows, z) an orthonormal basis of the left
    null space of ``B`` (one 6-vector per edge in equilibrium at every free body), β its
    smallest non-zero singular value; None where ``B`` has not full column rank (a body twist
    the edges leave free). ``B`` holds only 0 and ±1: its rank is exact.
    """
    a, keep = closure_matrix(n_bodies, list(edges), [np.zeros((len(e.rates), 6)) for e in edges],
                             fixed, n_rates)
    nbk = int(keep[: 6 * n_bodies].sum())
    b = a[:, :nbk]
    if b.shape[0] == 0 or nbk == 0:
        return None
    u, sv, vt = lapack_svd(b, full_matrices=True)
    rank = int(np.sum(sv > 1e-9 * sv[0]))
    if rank < nbk:
        return None
    pinv = (vt.T / sv) @ u[:, :nbk].T
    return nbk, u[:, rank:], float(sv[rank - 1]), float(sv[0]), pinv


def certain_motion(n_bodies: int, edges: list[Edge], edge_screws: list[np.ndarray], fixed: int,
                   n_rates: int, tol: float) -> MotionSolution | None:
    """:func:`~urdfscrew.mechanism.kinematic_graph.solve_motion`'s null space, if full row rank.

    Where that solve's rank decision (the absolute rule at ``tol``) is certain to find full row
    rank, its null space is found here without its SVD. With ``A = [B | C]``, any unit ``y``
    splits into ``y₀`` in the left null space of ``B`` (orthonormal basis ``Z``) and ``y₁``
    orthogonal to it: ``|Bᵀy| ≥ β |y₁|`` and ``|Cᵀy| ≥ μ |y₀| − s |y₁|``, with ``β`` the
    smallest non-zero singular value of ``B``, ``μ`` the smallest of ``Zᵀ C`` (z x rates, z the
    left null dimension) and ``s = ‖C‖_F``. Taking ``|y₁| = t = μ / (β + s + μ)`` as the split
    (and ``√(1 − t²) ≥ 1 − t``), ``σ_min(A) ≥ β μ / (β + s + μ)``, while ``σ_1(A) ≤ ‖B‖₂ + s``.
    Where that lower bound exceeds :data:`~urdfscrew.screws.rank_decisions.MARGIN_FACTOR` times
    the threshold ``tol max(1, ‖B‖₂ + s)``, the rule decides full row rank: the null space has
    dimension ``rates − z`` (``B`` has full column rank) and is ``{(t, r) : Zᵀ C r = 0, t = −B⁺
    C r}``, from the SVD of ``Zᵀ C`` and orthonormalised by a QR. Otherwise (a redundant
    constraint, at or near which ``A`` loses rank, or a bound too weak) None: solve the closure.

    Args:
        as :func:`~urdfscrew.mechanism.kinematic_graph.solve_motion`.

    Returns:
        The solution (rates, twists: another orthonormal basis of the same space; no
        ``singular_values``: an empty array), or None.
    """
    block = _body_block(n_bodies, tuple(edges), fixed, n_rates)
    if block is None:
        return None
    nbk, z, beta, bnorm, pinv = block
    a, keep = closure_matrix(n_bodies, edges, edge_screws, fixed, n_rates)
    c = a[:, nbk:]
    nz, nr = z.shape[1], c.shape[1]
    if nr <= nz:
        return None  # no free rate left, or A has more rows than the bound can certify
    s = float(np.sqrt(np.sum(c * c)))
    _, sv, vt = lapack_svd(z.T @ c, full_matrices=True) if nz else (None, None, np.eye(nr))
    mu = float(sv[nz - 1]) if nz else np.inf
    lower = beta if not nz else beta * mu / (beta + s + mu)
    if not lower > MARGIN_FACTOR * tol * max(1.0, bnorm + s):
        return None
    r0 = vt[nz:]
    basis = np.hstack([-(pinv @ (c @ r0.T)).T, r0])
    q = qr_q(basis.T)  # numpy.linalg.qr's Q without its wrapper (the same bits)
    nb = 6 * n_bodies
    full = np.zeros((q.shape[1], nb + n_rates))
    full[:, keep] = q.T
    return MotionSolution(full[:, nb:], full[:, :nb].reshape(-1, n_bodies, 6), np.zeros(0))
