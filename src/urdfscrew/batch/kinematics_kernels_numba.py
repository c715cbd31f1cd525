"""The numba kernels of :mod:`urdfscrew.batch.kinematics_kernels` (imports numba: load lazily).

Kept apart from :mod:`urdfscrew.batch.kinematics_kernels` so that the package imports without numba,
and at module level so that numba's on-disk cache can key them (closures are recompiled every
run). What they compute is described there. Helpers take whole arrays and indices: a slice
would be a new array object per call, whose reference counting costs more than the arithmetic.
"""

from __future__ import annotations

import numba
import numpy as np

from ..mechanism.loop_joints import FRAME1, WORLD

_JACOBI_SWEEPS = 30  # cyclic Jacobi on 3 × 3 converges in 3-5 sweeps (quadratically)


@numba.njit(inline="always")
def _matmul3(a, ia, b, ib, out, io):  # pragma: no cover - compiled
    """out[io] = a[ia] @ b[ib], all (3, 3)."""
    for r in range(3):
        for c in range(3):
            out[io, r, c] = (a[ia, r, 0] * b[ib, 0, c] + a[ia, r, 1] * b[ib, 1, c]
                             + a[ia, r, 2] * b[ib, 2, c])


@numba.njit(inline="always")
def _matvec3(a, ia, v, iv, out, io):  # pragma: no cover - compiled
    """out[io] = a[ia] @ v[iv] (3,)."""
    for r in range(3):
        out[io, r] = a[ia, r, 0] * v[iv, 0] + a[ia, r, 1] * v[iv, 1] + a[ia, r, 2] * v[iv, 2]


@numba.njit(inline="always")
def _put_row(rows, i, r, is_line, d, idx, p, ip):  # pragma: no cover - compiled
    """rows[i, r] = the line (d ; p × d) through p[ip], or the couple (0 ; d), d = d[idx]."""
    d0, d1, d2 = d[idx, 0], d[idx, 1], d[idx, 2]
    if is_line:
        rows[i, r, 0], rows[i, r, 1], rows[i, r, 2] = d0, d1, d2
        rows[i, r, 3] = p[ip, 1] * d2 - p[ip, 2] * d1
        rows[i, r, 4] = p[ip, 2] * d0 - p[ip, 0] * d2
        rows[i, r, 5] = p[ip, 0] * d1 - p[ip, 1] * d0
    else:
        rows[i, r, 0] = rows[i, r, 1] = rows[i, r, 2] = 0.0
        rows[i, r, 3], rows[i, r, 4], rows[i, r, 5] = d0, d1, d2


@numba.njit(inline="always")
def _eigh3(m, w, v):  # pragma: no cover - compiled
    """Symmetric m (3, 3) = v diag(w) vᵀ by cyclic Jacobi rotations (m is overwritten)."""
    for r in range(3):
        for c in range(3):
            v[r, c] = 1.0 if r == c else 0.0
    for _ in range(_JACOBI_SWEEPS):  # cyclic Jacobi rotations
        rotated = False
        for p in range(2):
            for q in range(p + 1, 3):
                apq = m[p, q]
                # below this the off-diagonal entry is round-off of the diagonal ones
                if abs(apq) <= 1e-18 * (abs(m[p, p]) + abs(m[q, q])):
                    continue
                rotated = True
                theta = (m[q, q] - m[p, p]) / (2.0 * apq)
                t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / np.sqrt(t * t + 1.0)
                s = t * c
                for k in range(3):  # m <- Gᵀ m G, v <- v G
                    x, y = m[k, p], m[k, q]
                    m[k, p], m[k, q] = c * x - s * y, s * x + c * y
                for k in range(3):
                    x, y = m[p, k], m[q, k]
                    m[p, k], m[q, k] = c * x - s * y, s * x + c * y
                for k in range(3):
                    x, y = v[k, p], v[k, q]
                    v[k, p], v[k, q] = c * x - s * y, s * x + c * y
                m[p, q] = m[q, p] = 0.0  # what the rotation annihilates (round-off)
        if not rotated:
            break
    for k in range(3):
        w[k] = m[k, k]


@numba.njit(inline="always")
def _centre(rows, i, anchor, degenerate, out, a, m, v, w):  # pragma: no cover - compiled
    """out[i] = the decision centre of rows[i] with anchor (3,) (decision_centres)."""
    bx = by = bz = 0.0
    for r in range(3):
        for c in range(3):
            a[r, c] = 0.0
    lines = 0
    for r in range(rows.shape[1]):
        s0, s1, s2 = rows[i, r, 0], rows[i, r, 1], rows[i, r, 2]
        m0, m1, m2 = rows[i, r, 3], rows[i, r, 4], rows[i, r, 5]
        ns2 = s0 * s0 + s1 * s1 + s2 * s2
        nm2 = m0 * m0 + m1 * m1 + m2 * m2
        if not (ns2 > 1e-24 * nm2 and ns2 > 0.0):
            continue  # a couple (or zero): not a line
        lines += 1
        inv = 1.0 / np.sqrt(ns2)
        inv2 = inv * inv
        u0, u1, u2 = s0 * inv, s1 * inv, s2 * inv
        f0 = (s1 * m2 - s2 * m1) * inv2
        f1 = (s2 * m0 - s0 * m2) * inv2
        f2 = (s0 * m1 - s1 * m0) * inv2
        uf = u0 * f0 + u1 * f1 + u2 * f2
        bx += f0 - u0 * uf
        by += f1 - u1 * uf
        bz += f2 - u2 * uf
        a[0, 0] -= u0 * u0
        a[0, 1] -= u0 * u1
        a[0, 2] -= u0 * u2
        a[1, 1] -= u1 * u1
        a[1, 2] -= u1 * u2
        a[2, 2] -= u2 * u2
    for r in range(3):
        a[r, r] += lines
    a[1, 0], a[2, 0], a[2, 1] = a[0, 1], a[0, 2], a[1, 2]
    rhs0 = bx - (a[0, 0] * anchor[0] + a[0, 1] * anchor[1] + a[0, 2] * anchor[2])
    rhs1 = by - (a[1, 0] * anchor[0] + a[1, 1] * anchor[1] + a[1, 2] * anchor[2])
    rhs2 = bz - (a[2, 0] * anchor[0] + a[2, 1] * anchor[1] + a[2, 2] * anchor[2])
    for r in range(3):
        for c in range(3):
            m[r, c] = a[r, c]
    _eigh3(m, w, v)
    top = max(w[0], max(w[1], w[2]))
    for c in range(3):
        out[i, c] = anchor[c]
    for k in range(3):
        if w[k] > degenerate * top and top > 0.0:
            coef = (v[0, k] * rhs0 + v[1, k] * rhs1 + v[2, k] * rhs2) / w[k]
            for c in range(3):
                out[i, c] += v[c, k] * coef


@numba.njit(cache=True, error_model="numpy", nogil=True)
def gather(qs, parent, prismatic, idx_q, axis, r0, p0, r0k, r0k2, r0a, frame_joint,
           frame_rot, frame_pos, loop_row, loop_frame, loop_line, loop_source, loop_dir,
           anchor_joint, anchor_point, n_rows, degenerate):  # pragma: no cover - compiled
    """World rows (N, n_rows, 6) and decision centres (N, 3) at qs (N, nq) (GatherTables)."""
    n = qs.shape[0]
    nj = parent.shape[0]
    nf = frame_joint.shape[0]
    na = anchor_joint.shape[0]
    rows = np.zeros((n, n_rows, 6))
    centres = np.empty((n, 3))
    frot = frame_rot.reshape(2 * nf, 3, 3)  # F1 of loop k at 2k, F2 at 2k + 1
    rot = np.zeros((nj, 3, 3))
    pos = np.zeros((nj, 3))
    for k in range(3):
        rot[0, k, k] = 1.0
    local = np.empty((1, 3, 3))
    tmp = np.empty((2, 3))  # tmp[0]: a lever arm, tmp[1]: a direction
    r12 = np.empty((2 * nf, 3, 3))  # world rotations of F1 (2k) and F2 (2k + 1)
    p1 = np.empty((nf, 3))
    anchor = np.empty(3)
    a = np.empty((3, 3))
    m = np.empty((3, 3))
    v = np.empty((3, 3))
    w = np.empty(3)
    for i in range(n):
        for j in range(1, nj):
            pj = parent[j]
            _matvec3(rot, pj, p0, j, tmp, 0)
            q = qs[i, idx_q[j]]
            if prismatic[j]:
                _matmul3(rot, pj, r0, j, rot, j)
                _matvec3(rot, pj, r0a, j, tmp, 1)
                for c in range(3):
                    pos[j, c] = pos[pj, c] + tmp[0, c] + tmp[1, c] * q
            else:
                sq, cq = np.sin(q), 1.0 - np.cos(q)
                for r in range(3):
                    for c in range(3):
                        local[0, r, c] = r0[j, r, c] + sq * r0k[j, r, c] + cq * r0k2[j, r, c]
                _matmul3(rot, pj, local, 0, rot, j)
                for c in range(3):
                    pos[j, c] = pos[pj, c] + tmp[0, c]
            _matvec3(rot, j, axis, j, tmp, 1)  # the axis is fixed under the joint's motion
            _put_row(rows, i, j - 1, not prismatic[j], tmp, 1, pos, j)
        for k in range(nf):
            j1 = frame_joint[k, 0]
            _matmul3(rot, j1, frot, 2 * k, r12, 2 * k)
            _matmul3(rot, frame_joint[k, 1], frot, 2 * k + 1, r12, 2 * k + 1)
            _matvec3(rot, j1, frame_pos, k, tmp, 0)
            for c in range(3):
                p1[k, c] = pos[j1, c] + tmp[0, c]
        for e in range(loop_row.shape[0]):
            k = loop_frame[e]
            if loop_source[e] == WORLD:
                _put_row(rows, i, loop_row[e], loop_line[e], loop_dir, e, p1, k)
            else:
                side = 2 * k if loop_source[e] == FRAME1 else 2 * k + 1
                _matvec3(r12, side, loop_dir, e, tmp, 1)
                _put_row(rows, i, loop_row[e], loop_line[e], tmp, 1, p1, k)
        for c in range(3):
            anchor[c] = 0.0
        for e in range(na):
            ja = anchor_joint[e]
            _matvec3(rot, ja, anchor_point, e, tmp, 0)
            for c in range(3):
                anchor[c] += pos[ja, c] + tmp[0, c]
        for c in range(3):
            anchor[c] /= na
        _centre(rows, i, anchor, degenerate, centres, a, m, v, w)
    return rows, centres


@numba.njit(cache=True, error_model="numpy", nogil=True)
def normalise(rows, centres, length):  # pragma: no cover - compiled
    """(s ; (s0 − c × s) / length) of rows (N, k, 6), centres (N, 3)."""
    n, k = rows.shape[0], rows.shape[1]
    out = np.empty((n, k, 6))
    for i in range(n):
        c0, c1, c2 = centres[i, 0], centres[i, 1], centres[i, 2]
        for r in range(k):
            s0, s1, s2 = rows[i, r, 0], rows[i, r, 1], rows[i, r, 2]
            out[i, r, 0], out[i, r, 1], out[i, r, 2] = s0, s1, s2
            out[i, r, 3] = (rows[i, r, 3] - (c1 * s2 - c2 * s1)) / length
            out[i, r, 4] = (rows[i, r, 4] - (c2 * s0 - c0 * s2)) / length
            out[i, r, 5] = (rows[i, r, 5] - (c0 * s1 - c1 * s0)) / length
    return out


@numba.njit(cache=True, error_model="numpy", nogil=True)
def orthonormalise(rows, starts, sizes):  # pragma: no cover - compiled
    """A copy of rows (N, k, 6), blocks [start, start + size) by modified Gram–Schmidt."""
    out = rows.copy()
    for i in range(out.shape[0]):
        for b in range(starts.shape[0]):
            s0 = starts[b]
            for r in range(s0, s0 + sizes[b]):
                for p in range(s0, r):  # modified Gram–Schmidt: against each earlier row
                    dot = 0.0
                    for c in range(6):
                        dot += out[i, p, c] * out[i, r, c]
                    for c in range(6):
                        out[i, r, c] -= dot * out[i, p, c]
                nrm = 0.0
                for c in range(6):
                    nrm += out[i, r, c] * out[i, r, c]
                nrm = np.sqrt(nrm)
                for c in range(6):
                    out[i, r, c] /= nrm
    return out
