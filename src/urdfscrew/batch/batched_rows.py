"""Batched operations on screw rows: a span's reciprocal, masked bases, index ratios.

Shared by the batch plan (:mod:`urdfscrew.batch.plan`): every array has a leading batch axis
of N configurations; screw rows are in ray coordinates ``(s ; s0)``, in the decision frame.
"""

from __future__ import annotations

import numpy as np

from ..screws import rank_decisions as rd


def reciprocal_of_rows(rows: np.ndarray, tol: float, absolute: bool = False):
    """Batched reciprocal of span(rows) in one SVD of swap(rows) (:func:`rank_decisions.span`).

    Returns (vt (N, 6, 6), reciprocal mask (N, 6), span mask (N, 6), σ (N, m)): the span's
    basis is ``swap(vt[span mask])``, the reciprocal's ``vt[reciprocal mask]``.
    """
    n = rows.shape[0]
    if rows.shape[1] == 0:
        return np.broadcast_to(np.eye(6), (n, 6, 6)).copy(), np.ones((n, 6), bool), \
            np.zeros((n, 6), bool), np.zeros((n, 0))
    sv, vt, rank = rd.span(rows, tol, absolute=absolute, swap=True)
    span = np.arange(6)[None, :] < rank[:, None]
    return vt, ~span, span, sv


def masked_rows(basis, mask):
    """Rows of ``basis`` (N, 6, 6) kept by ``mask`` (N, 6), others zero: shape (N, r, 6).

    Rows no configuration keeps are left out (zero rows change no span, rank or non-zero
    singular value), so the SVDs that follow see r ≤ 6 rows.
    """
    used = mask.any(axis=0)
    return basis[:, used] * mask[:, used, None]


def cs_index(sv: np.ndarray, generic: int) -> np.ndarray:
    """``σ_g / σ_1`` per row of ``sv`` (N, m); 1 for g = 0, 0 when fewer than g values."""
    return np.broadcast_to(rd.index_ratio(sv, generic), sv.shape[:1]).copy()


def padded(sv: np.ndarray, width: int) -> np.ndarray:
    """Singular values padded with zeros to ``width`` columns (at least 6)."""
    width = max(6, width)
    out = np.zeros((sv.shape[0], width))
    out[:, : min(width, sv.shape[1])] = sv[:, :width]
    return out
