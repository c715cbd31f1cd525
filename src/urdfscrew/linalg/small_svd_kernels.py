"""The compiled kernel behind :mod:`urdfscrew.linalg.small_svd` (imports numba; load it lazily).

Kept apart from :mod:`urdfscrew.linalg.small_svd` so that the package imports without numba, and at
module level so that numba's on-disk cache can key it (closures are recompiled every run).
The algorithm is described in :mod:`urdfscrew.linalg.small_svd`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

eps = float(np.finfo(float).eps)
_SWEEPS = 60  # far more than needed: quadratic convergence takes 4-7 sweeps for 6 columns
_BLOCK = 32  # matrices decomposed in step (the SIMD lanes' batch; fits the L1 cache)
# Reassociation and contraction only: NaN and infinity keep their IEEE meaning (an overflowing
# rotation parameter must still give the identity rotation).
_FAST_MATH = {"nsz", "arcp", "contract", "reassoc"}
# Column norms² at or below this (after scaling the largest entry to [0.5, 1)) are taken as
# zero by the Householder step: reflecting them would divide by an underflowed norm.
_NEGLIGIBLE = 1e-290



@numba.njit(inline="always", fastmath=_FAST_MATH)
def _householder(mt, p, k, vs, betas, nb, acc):
    """QR (no pivoting) of mt[:p, :k, :nb] in place: R above the diagonal, reflectors in vs."""
    for j in range(k):
        for b in range(nb):
            acc[b] = 0.0
        for t in range(j, p):
            for b in range(nb):
                acc[b] += mt[t, j, b] * mt[t, j, b]
        for b in range(nb):
            x0 = mt[j, j, b]
            if acc[b] <= _NEGLIGIBLE:  # nothing left to reflect (entries ≤ 1e-145 of the max)
                betas[j, b] = 0.0
                vs[j, j, b] = 0.0
                continue
            norm = np.sqrt(acc[b])
            alpha = -norm if x0 >= 0.0 else norm
            vj = x0 - alpha
            vv = acc[b] - x0 * x0 + vj * vj
            betas[j, b] = 2.0 / vv
            vs[j, j, b] = vj
            mt[j, j, b] = alpha
        for t in range(j + 1, p):
            for b in range(nb):
                vs[t, j, b] = mt[t, j, b]
                mt[t, j, b] = 0.0
        for c in range(j + 1, k):
            for b in range(nb):
                acc[b] = 0.0
            for t in range(j, p):
                for b in range(nb):
                    acc[b] += vs[t, j, b] * mt[t, c, b]
            for b in range(nb):
                acc[b] *= betas[j, b]
            for t in range(j, p):
                for b in range(nb):
                    mt[t, c, b] -= acc[b] * vs[t, j, b]


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _form_q(q, p, ncols, k, vs, betas, nb, acc):
    """q[:p, :ncols] = H_0 ... H_{k-1} times the first ncols columns of the identity."""
    for a in range(p):
        for c in range(ncols):
            for b in range(nb):
                q[a, c, b] = 1.0 if a == c else 0.0
    for j in range(k - 1, -1, -1):
        for c in range(ncols):
            for b in range(nb):
                acc[b] = 0.0
            for t in range(j, p):
                for b in range(nb):
                    acc[b] += vs[t, j, b] * q[t, c, b]
            for b in range(nb):
                acc[b] *= betas[j, b]
            for t in range(j, p):
                for b in range(nb):
                    q[t, c, b] -= acc[b] * vs[t, j, b]


@numba.njit(cache=True, error_model="numpy", nogil=True, fastmath=_FAST_MATH)
def block_svd(a, want_u, want_v):  # pragma: no cover - compiled; tested via small_svd
    """``(u, s, vt)`` of ``a`` (N, m, n) as :func:`urdfscrew.linalg.small_svd.svd` describes.

    ``want_u``: fill ``u`` (N, m, min(m, n)); else it is empty. ``want_v``: fill ``vt``
    (N, n, n); else it is the identity.
    """
    nmat, m, n = a.shape
    r = min(m, n)
    k = r
    wide = m < n
    tall = m > n
    s_out = np.empty((nmat, r))
    vt_out = np.empty((nmat, n, n))
    u_out = np.zeros((nmat, m, r)) if want_u else np.zeros((nmat, 0, 0))
    dim = max(m, n)
    mt = np.empty((dim, dim, _BLOCK))
    vs = np.zeros((dim, dim, _BLOCK))
    betas = np.zeros((dim, _BLOCK))
    q = np.empty((dim, dim, _BLOCK))
    x = np.empty((k, k, _BLOCK))
    v = np.empty((k, k, _BLOCK))
    big = np.empty(_BLOCK)
    expo = np.zeros(_BLOCK, np.int64)
    scale = np.ones(_BLOCK)
    alpha = np.empty(_BLOCK)
    beta = np.empty(_BLOCK)
    gamma = np.empty(_BLOCK)
    cs = np.empty(_BLOCK)
    sn = np.empty(_BLOCK)
    norms = np.empty((k, _BLOCK))
    order = np.empty(k, np.int64)
    rot_tol = k * eps
    for s0 in range(0, nmat, _BLOCK):
        nb = min(_BLOCK, nmat - s0)
        for b in range(nb):  # a power of two brings the largest entry into [0.5, 1): exact
            top = 0.0
            for t in range(m):
                for c in range(n):
                    top = max(top, abs(a[s0 + b, t, c]))
            expo[b] = math.frexp(top)[1] if top > 0.0 and np.isfinite(top) else 0
            scale[b] = math.ldexp(1.0, -expo[b])
        # -- reduce to a k x k matrix x with the same singular values ---------------------
        if wide:  # a^T = Q R (n x m); a = R^T Q^T: x = R^T, right vectors Q [V, complement]
            for t in range(n):
                for c in range(m):
                    for b in range(nb):
                        mt[t, c, b] = a[s0 + b, c, t] * scale[b]
            _householder(mt, n, m, vs, betas, nb, gamma)
            for t in range(k):
                for c in range(k):
                    for b in range(nb):
                        x[t, c, b] = mt[c, t, b] if c <= t else 0.0
            if want_v:
                _form_q(q, n, n, m, vs, betas, nb, gamma)
        elif tall:  # a = Q R (m x n): x = R, left vectors Q U
            for t in range(m):
                for c in range(n):
                    for b in range(nb):
                        mt[t, c, b] = a[s0 + b, t, c] * scale[b]
            _householder(mt, m, n, vs, betas, nb, gamma)
            for t in range(k):
                for c in range(k):
                    for b in range(nb):
                        x[t, c, b] = mt[t, c, b] if t <= c else 0.0
            if want_u:
                _form_q(q, m, n, n, vs, betas, nb, gamma)
        else:
            for t in range(k):
                for c in range(k):
                    for b in range(nb):
                        x[t, c, b] = a[s0 + b, t, c] * scale[b]
        # -- one-sided Jacobi on the columns of x, all nb matrices in step ---------------
        for p_ in range(k):
            for q_ in range(k):
                for b in range(nb):
                    v[p_, q_, b] = 1.0 if p_ == q_ else 0.0
        for b in range(nb):
            big[b] = 0.0
        for c in range(k):
            for b in range(nb):
                alpha[b] = 0.0
            for t in range(k):
                for b in range(nb):
                    alpha[b] += x[t, c, b] * x[t, c, b]
            for b in range(nb):
                big[b] = max(big[b], alpha[b])
        for b in range(nb):
            big[b] = (n * eps) ** 2 * big[b]  # the floor
        for _ in range(_SWEEPS):
            rotated = 0
            for p_ in range(k - 1):
                for q_ in range(p_ + 1, k):
                    before = rotated
                    for b in range(nb):
                        alpha[b] = 0.0
                        beta[b] = 0.0
                        gamma[b] = 0.0
                    for t in range(k):
                        for b in range(nb):
                            wp = x[t, p_, b]
                            wq = x[t, q_, b]
                            alpha[b] += wp * wp
                            beta[b] += wq * wq
                            gamma[b] += wp * wq
                    for b in range(nb):
                        g = gamma[b]
                        skip = (alpha[b] <= big[b]) or (beta[b] <= big[b]) or (
                            abs(g) <= rot_tol * np.sqrt(alpha[b]) * np.sqrt(beta[b]))
                        gs = 1.0 if skip else g
                        zeta = (beta[b] - alpha[b]) / (2.0 * gs)
                        tt = 1.0 / (abs(zeta) + np.sqrt(1.0 + zeta * zeta))
                        tt = tt if zeta >= 0.0 else -tt
                        c_ = 1.0 / np.sqrt(1.0 + tt * tt)
                        cs[b] = 1.0 if skip else c_
                        sn[b] = 0.0 if skip else c_ * tt
                        rotated += 0 if skip else 1
                    if rotated == before:
                        continue
                    for t in range(k):
                        for b in range(nb):
                            x1 = x[t, p_, b]
                            y1 = x[t, q_, b]
                            x[t, p_, b] = cs[b] * x1 - sn[b] * y1
                            x[t, q_, b] = sn[b] * x1 + cs[b] * y1
                    if want_v:
                        for t in range(k):
                            for b in range(nb):
                                x1 = v[t, p_, b]
                                y1 = v[t, q_, b]
                                v[t, p_, b] = cs[b] * x1 - sn[b] * y1
                                v[t, q_, b] = sn[b] * x1 + cs[b] * y1
            if rotated == 0:
                break
        for c in range(k):
            for b in range(nb):
                norms[c, b] = 0.0
            for t in range(k):
                for b in range(nb):
                    norms[c, b] += x[t, c, b] * x[t, c, b]
            for b in range(nb):
                norms[c, b] = np.sqrt(norms[c, b])
        # -- per matrix: sort, and map the factors back --------------------------------
        for b in range(nb):
            i = s0 + b
            for c in range(k):
                order[c] = c
            for c in range(1, k):
                key = order[c]
                t = c - 1
                while t >= 0 and norms[order[t], b] < norms[key, b]:
                    order[t + 1] = order[t]
                    t -= 1
                order[t + 1] = key
            for j in range(r):
                s_out[i, j] = math.ldexp(norms[order[j], b], expo[b])
            if want_v:
                if wide:
                    for j in range(k):
                        col = order[j]
                        for t in range(n):
                            acc = 0.0
                            for c in range(k):
                                acc += q[t, c, b] * v[c, col, b]
                            vt_out[i, j, t] = acc
                    for j in range(k, n):
                        for t in range(n):
                            vt_out[i, j, t] = q[t, j, b]
                else:
                    for j in range(n):
                        col = order[j]
                        for t in range(n):
                            vt_out[i, j, t] = v[t, col, b]
            else:
                for j in range(n):
                    for t in range(n):
                        vt_out[i, j, t] = 1.0 if j == t else 0.0
            if want_u:
                for j in range(k):
                    col = order[j]
                    sg = norms[col, b]
                    inv = 1.0 / sg if sg > 0.0 else 0.0
                    if tall:
                        for t in range(m):
                            acc = 0.0
                            for c in range(k):
                                acc += q[t, c, b] * x[c, col, b]
                            u_out[i, t, j] = acc * inv
                    else:
                        for t in range(m):
                            u_out[i, t, j] = x[t, col, b] * inv
    return u_out, s_out, vt_out
