"""The numba kernel of :mod:`urdfscrew.closure.continuation_kernels` (imports numba: load lazily).

Kept apart so that the package imports without numba, and at module level so that numba's
on-disk cache can key it. What it computes is described in
:mod:`urdfscrew.closure.continuation_kernels`; the arithmetic of every step is written next to the
line that does it. Helpers take whole arrays and indices (no slices: a slice is a new array
object per call).
"""

from __future__ import annotations

import numba
import numpy as np

_SMALL_ANGLE = 1e-4  # below this, θ/sin θ and the Jlog3 coefficients by their series
_NEAR_PI = np.pi - 1e-2  # above this, the axis of a rotation from its symmetric part


@numba.njit(inline="always")
def _fk(q, parent, prismatic, idx_q, r0, p0, r0k, r0k2, r0a, rot, pos):  # pragma: no cover
    """World placements (rot (nj, 3, 3), pos (nj, 3)) of every joint at q (joint 0: identity).

    Pinocchio's ``oMi[j] = oMi[parent] · jointPlacement[j] · M_j(q_j)``: a revolute joint's
    rotation by Rodrigues ``r0 + sin q (r0 K) + (1 − cos q)(r0 K²)``, a prismatic joint's
    translation ``r0 a q``.
    """
    for j in range(1, parent.shape[0]):
        pj = parent[j]
        x = q[idx_q[j]]
        for r in range(3):
            pos[j, r] = pos[pj, r] + (rot[pj, r, 0] * p0[j, 0] + rot[pj, r, 1] * p0[j, 1]
                                      + rot[pj, r, 2] * p0[j, 2])
        if prismatic[j]:
            for r in range(3):
                for c in range(3):
                    rot[j, r, c] = (rot[pj, r, 0] * r0[j, 0, c] + rot[pj, r, 1] * r0[j, 1, c]
                                    + rot[pj, r, 2] * r0[j, 2, c])
                pos[j, r] += (rot[pj, r, 0] * r0a[j, 0] + rot[pj, r, 1] * r0a[j, 1]
                              + rot[pj, r, 2] * r0a[j, 2]) * x
        else:
            s, c1 = np.sin(x), 1.0 - np.cos(x)
            for c in range(3):  # column c of the joint's rotation, once for the three rows
                a0 = r0[j, 0, c] + s * r0k[j, 0, c] + c1 * r0k2[j, 0, c]
                a1 = r0[j, 1, c] + s * r0k[j, 1, c] + c1 * r0k2[j, 1, c]
                a2 = r0[j, 2, c] + s * r0k[j, 2, c] + c1 * r0k2[j, 2, c]
                for r in range(3):
                    acc = 0.0
                    acc += rot[pj, r, 0] * a0
                    acc += rot[pj, r, 1] * a1
                    acc += rot[pj, r, 2] * a2
                    rot[j, r, c] = acc


@numba.njit(inline="always")
def _frame(rot, pos, joint, frot, fpos, k, side, fr, fp):  # pragma: no cover - compiled
    """Set fr (3, 3), fp (3,) to the world placement of frame ``(k, side)`` in joint ``joint``."""
    for r in range(3):
        for c in range(3):
            fr[r, c] = (rot[joint, r, 0] * frot[k, side, 0, c]
                        + rot[joint, r, 1] * frot[k, side, 1, c]
                        + rot[joint, r, 2] * frot[k, side, 2, c])
        fp[r] = pos[joint, r] + (rot[joint, r, 0] * fpos[k, side, 0]
                                 + rot[joint, r, 1] * fpos[k, side, 1]
                                 + rot[joint, r, 2] * fpos[k, side, 2])


@numba.njit(inline="always")
def _log3(m, w):  # pragma: no cover - compiled
    """Set w (3,) to log3(m) (rad, |w| ≤ π); returns θ = |w|.

    ``θ = atan2(|vee(m − mᵀ)| / 2, (tr m − 1) / 2)`` (accurate at every angle), ``w = θ /
    (2 sin θ) vee(m − mᵀ)``; near π the axis from the symmetric part ``(m + mᵀ)/2 − cos θ I =
    (1 − cos θ) u uᵀ``, signed along ``vee(m − mᵀ)``.
    """
    vx, vy, vz = m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]
    c = 0.5 * (m[0, 0] + m[1, 1] + m[2, 2] - 1.0)
    s = 0.5 * np.sqrt(vx * vx + vy * vy + vz * vz)
    theta = np.arctan2(s, c)
    if theta < _NEAR_PI:
        f = 0.5 * (1.0 + theta * theta / 6.0) if theta < _SMALL_ANGLE else 0.5 * theta / s
        w[0], w[1], w[2] = f * vx, f * vy, f * vz
        return theta
    d = 1.0 - c
    k = 0
    for i in range(1, 3):
        if m[i, i] > m[k, k]:
            k = i
    uk = np.sqrt(max(m[k, k] - c, 0.0) / d)
    for i in range(3):
        w[i] = uk if i == k else 0.5 * (m[i, k] + m[k, i]) / (d * uk)
    if w[0] * vx + w[1] * vy + w[2] * vz < 0.0:
        uk = -uk
        for i in range(3):
            w[i] = -w[i]
    nrm = np.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    for i in range(3):
        w[i] *= theta / nrm
    return theta


@numba.njit(inline="always")
def _jlog3(theta, w, jl):  # pragma: no cover - compiled
    """Set jl (3, 3) to Jlog3: ``α I + β w wᵀ + ½ [w]×``, α = (θ/2) cot(θ/2), β = (1 − α)/θ²."""
    if theta < _SMALL_ANGLE:
        t2 = theta * theta
        alpha, beta = 1.0 - t2 / 12.0, 1.0 / 12.0 + t2 / 720.0
    else:
        st, ct = np.sin(theta), np.cos(theta)
        alpha = theta * st / (2.0 * (1.0 - ct))
        beta = 1.0 / (theta * theta) - st / (2.0 * theta * (1.0 - ct))
    for r in range(3):
        for c in range(3):
            jl[r, c] = beta * w[r] * w[c] + (alpha if r == c else 0.0)
    jl[0, 1] -= 0.5 * w[2]
    jl[0, 2] += 0.5 * w[1]
    jl[1, 0] += 0.5 * w[2]
    jl[1, 2] -= 0.5 * w[0]
    jl[2, 0] -= 0.5 * w[1]
    jl[2, 1] += 0.5 * w[0]


@numba.njit
def _evaluate(q, want_jac, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a,
              frame_joint, frame_rot, frame_pos, support, loop_start, loop_nsel, loop_sel,
              loop_log, loop_universal, loop_a, loop_a2, length, rot, pos, res, jac, sc, vs
              ):  # pragma: no cover - compiled
    """The closure residual res (m,) at q (and its Jacobian jac (m, nv) with ``want_jac``).

    Loop joint ``k``: ``M = M1⁻¹ M2 = (R, p)``, rows ``sel · (p ; L log3 R)`` and, universal,
    ``L a·R a2`` (:mod:`urdfscrew.mechanism.loop_joints`). Jacobian column of tree joint ``j``
    with world screw ``(ω ; v_O)`` moving F2 (``d = +1``) or F1 (``d = −1``) relative to the
    other: ``ṗ = R1ᵀ d (v_O + ω × p2)``, relative angular velocity in F2 ``ξ = R2ᵀ d ω``, ``ẇ =
    Jlog3(R) ξ``, universal ``L (a2 × Rᵀ a)·ξ``. Returns the largest ``|res|``.
    """
    _fk(q, parent, prismatic, idx_q, r0, p0, r0k, r0k2, r0a, rot, pos)
    r1, r2, rr = sc[0], sc[1], sc[2]
    jl = sc[3]
    vec = sc[4]  # rows: p1, p2, p, w, (scratch)
    full = vs[0]
    ra = vs[1]  # Rᵀ a (universal), its first 3
    xi = vs[2]  # its first 3
    if want_jac:
        for i in range(jac.shape[0]):
            for c in range(jac.shape[1]):
                jac[i, c] = 0.0
    err = 0.0
    for k in range(frame_joint.shape[0]):
        _frame(rot, pos, frame_joint[k, 0], frame_rot, frame_pos, k, 0, r1, vec[0])
        _frame(rot, pos, frame_joint[k, 1], frame_rot, frame_pos, k, 1, r2, vec[1])
        for a in range(3):
            for b in range(3):
                rr[a, b] = r1[0, a] * r2[0, b] + r1[1, a] * r2[1, b] + r1[2, a] * r2[2, b]
        for a in range(3):
            vec[2, a] = (r1[0, a] * (vec[1, 0] - vec[0, 0]) + r1[1, a] * (vec[1, 1] - vec[0, 1])
                         + r1[2, a] * (vec[1, 2] - vec[0, 2]))
        theta = 0.0
        if loop_log[k]:
            theta = _log3(rr, vec[3])
        else:
            vec[3, 0] = vec[3, 1] = vec[3, 2] = 0.0
        for a in range(3):
            full[a], full[3 + a] = vec[2, a], length * vec[3, a]
        st = loop_start[k]
        ns = loop_nsel[k]
        for e in range(ns):
            acc = 0.0
            for c in range(6):
                acc += loop_sel[k, e, c] * full[c]
            res[st + e] = acc
        if loop_universal[k]:
            acc = 0.0
            for a in range(3):
                for b in range(3):
                    acc += loop_a[k, a] * rr[a, b] * loop_a2[k, b]
            res[st + ns] = length * acc
        last = st + ns + (1 if loop_universal[k] else 0)
        for e in range(st, last):
            if not abs(res[e]) <= err:
                err = abs(res[e]) if np.isfinite(res[e]) else np.inf
        if not want_jac:
            continue
        if loop_log[k]:
            _jlog3(theta, vec[3], jl)
        if loop_universal[k]:
            for b in range(3):
                ra[b] = rr[0, b] * loop_a[k, 0] + rr[1, b] * loop_a[k, 1] + rr[2, b] * loop_a[k, 2]
        for j in range(1, parent.shape[0]):
            d = (1.0 if support[k, 1, j] else 0.0) - (1.0 if support[k, 0, j] else 0.0)
            if d == 0.0:
                continue
            wx = (rot[j, 0, 0] * axis[j, 0] + rot[j, 0, 1] * axis[j, 1]
                  + rot[j, 0, 2] * axis[j, 2])
            wy = (rot[j, 1, 0] * axis[j, 0] + rot[j, 1, 1] * axis[j, 1]
                  + rot[j, 1, 2] * axis[j, 2])
            wz = (rot[j, 2, 0] * axis[j, 0] + rot[j, 2, 1] * axis[j, 1]
                  + rot[j, 2, 2] * axis[j, 2])
            if prismatic[j]:
                ox = oy = oz = 0.0
                ux, uy, uz = d * wx, d * wy, d * wz
            else:
                ox, oy, oz = d * wx, d * wy, d * wz
                # v_O + ω × p2 = ω × (p2 − p_j) for the line through p_j
                dx = vec[1, 0] - pos[j, 0]
                dy = vec[1, 1] - pos[j, 1]
                dz = vec[1, 2] - pos[j, 2]
                ux, uy, uz = oy * dz - oz * dy, oz * dx - ox * dz, ox * dy - oy * dx
            for a in range(3):
                full[a] = r1[0, a] * ux + r1[1, a] * uy + r1[2, a] * uz
                xi[a] = r2[0, a] * ox + r2[1, a] * oy + r2[2, a] * oz
            for a in range(3):
                full[3 + a] = 0.0
                if loop_log[k]:
                    full[3 + a] = length * (jl[a, 0] * xi[0] + jl[a, 1] * xi[1]
                                            + jl[a, 2] * xi[2])
            col = idx_v[j]
            for e in range(ns):
                acc = 0.0
                for c in range(6):
                    acc += loop_sel[k, e, c] * full[c]
                jac[st + e, col] = acc
            if loop_universal[k]:
                a2 = loop_a2[k]
                cx = a2[1] * ra[2] - a2[2] * ra[1]
                cy = a2[2] * ra[0] - a2[0] * ra[2]
                cz = a2[0] * ra[1] - a2[1] * ra[0]
                jac[st + ns, col] = length * (cx * xi[0] + cy * xi[1] + cz * xi[2])
    return err


@numba.njit
def _damped_cholesky(jr, m, n, mu, g):  # pragma: no cover - compiled
    """Set the lower triangle of g (m, m) to L, L Lᵀ = J Jᵀ + μ s I, J = jr[:m, :n].

    ``s = max(1, tr(J Jᵀ)/m)``. Returns False when the matrix is not positive definite
    (non-finite entries).
    """
    trace = 0.0
    for i in range(m):
        for k in range(i + 1):
            acc = 0.0
            for f in range(n):
                acc += jr[i, f] * jr[k, f]
            g[i, k] = acc
        trace += g[i, i]
    damp = mu * max(1.0, trace / max(1, m))
    for i in range(m):
        g[i, i] += damp
        for k in range(i + 1):
            acc = g[i, k]
            for p in range(k):
                acc -= g[i, p] * g[k, p]
            if i == k:
                if not acc > 0.0:
                    return False
                g[i, i] = np.sqrt(acc)
            else:
                g[i, k] = acc / g[k, k]
    return True


@numba.njit
def _cholesky_solve(g, m, b, x):  # pragma: no cover - compiled
    """Set x (m,) to (L Lᵀ)⁻¹ b, L the lower triangle of g (:func:`_damped_cholesky`)."""
    for i in range(m):
        acc = b[i]
        for p in range(i):
            acc -= g[i, p] * x[p]
        x[i] = acc / g[i, i]
    for i in range(m - 1, -1, -1):
        acc = x[i]
        for p in range(i + 1, m):
            acc -= g[p, i] * x[p]
        x[i] = acc / g[i, i]


@numba.njit
def _operator(jac, red, op, jr, g, xs):  # pragma: no cover - compiled
    """Set op (n, m) to −Jᵀ (J Jᵀ + μ I)⁻¹ of J = jac · red, μ = 1e-12 max(1, tr(J Jᵀ)/m).

    The damped minimum-norm step of :class:`urdfscrew.closure.continuation.Continuation`,
    by a Cholesky factorisation of ``J Jᵀ + μ I``. Returns False when it is not positive
    definite (non-finite entries). ``jr`` (m, n), ``g`` (m, m), ``xs`` (m,): scratch.
    """
    m, n = jac.shape[0], red.shape[1]
    for i in range(m):
        for f in range(n):
            jr[i, f] = 0.0
    for i in range(m):
        for c in range(jac.shape[1]):
            x = jac[i, c]
            if x != 0.0:
                for f in range(n):
                    jr[i, f] += x * red[c, f]
    if not _damped_cholesky(jr, m, n, 1e-12, g):
        return False
    finite = True
    for f in range(n):  # op[f] = −(g⁻¹ jr[:, f])ᵀ
        _cholesky_solve(g, m, jr[:, f], xs)
        for i in range(m):
            op[f, i] = -xs[i]
            finite = finite and np.isfinite(op[f, i])
    return finite


@numba.njit(cache=True, error_model="numpy", nogil=True)
def strand(values, bounds, guesses, start, state_q, state_prev, flags, op, m, kind_q, secant,
           held_q, mimic_q, mimic_src, mimic_mult, mimic_off, red, v_to_q, parent, prismatic,
           idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a, frame_joint, frame_rot, frame_pos,
           support, loop_start, loop_nsel, loop_sel, loop_log, loop_universal, loop_a, loop_a2,
           length, thresh, max_chord, platform_joint, platform_rot, platform_pos, out_q,
           out_err, out_iter, out_rot, out_pos):  # pragma: no cover - compiled
    """Samples ``start, start + 1, ...`` of one or more strands, until one does not converge.

    The strands (runs) are ``values[bounds[r]:bounds[r + 1]]``, each from its guess
    ``guesses[r]`` (nq,): at a run's first sample the state is set as a fresh run's
    (``state_q = state_prev = guesses[r]``, ``flags = 0``), so the runs are assembled as
    separate calls would assemble them. State (in and out): ``state_q`` the guess of the next
    sample, ``state_prev`` the last assembled q, ``flags[0]`` 1 when ``state_prev`` holds one
    (secant predictor), ``flags[1]`` 1 when ``op`` holds a step operator. Each assembled sample
    ``i`` writes ``out_q[i]``, ``out_err[i]``, ``out_iter[i]`` and the platform placement
    ``out_rot[i]``, ``out_pos[i]``.

    Returns:
        the first sample that did not converge (its guess left in ``state_q``), or ``n``.
    """
    n = values.shape[0]
    run = 0
    nj = parent.shape[0]
    nv = red.shape[0]
    nfree = red.shape[1]
    rot = np.zeros((nj, 3, 3))
    pos = np.zeros((nj, 3))
    for k in range(3):
        rot[0, k, k] = 1.0
    sc = np.empty((5, 3, 3))
    vs = np.empty((3, 6))
    jr, g, xs = np.empty((m, nfree)), np.empty((m, m)), np.empty(m)  # _operator's scratch
    r = np.empty(m)
    r1 = np.empty(m)
    dr = np.empty(m)
    jac = np.empty((m, nv))
    dx = np.empty(nfree)
    q = np.empty(state_q.shape[0])
    q1 = np.empty(state_q.shape[0])
    for i in range(start, n):
        while bounds[run + 1] <= i:  # the run holding sample i (past empty ones)
            run += 1
        if i == bounds[run]:  # a run's first sample: a fresh start from its guess
            for c in range(q.shape[0]):
                state_q[c] = guesses[run, c]
                state_prev[c] = guesses[run, c]
            flags[0] = 0
            flags[1] = 0
        for c in range(q.shape[0]):
            q[c] = values[i, c] if kind_q else state_q[c]
        if not kind_q:
            for c in range(held_q.shape[0]):
                q[held_q[c]] = values[i, c]
        for e in range(mimic_q.shape[0]):
            q[mimic_q[e]] = mimic_mult[e] * q[mimic_src[e]] + mimic_off[e]
        chord, refreshes, total = 0, 0, 0
        err = _evaluate(q, False, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2,
                        r0a, frame_joint, frame_rot, frame_pos, support, loop_start,
                        loop_nsel, loop_sel, loop_log, loop_universal, loop_a, loop_a2,
                        length, rot, pos, r, jac, sc, vs)
        while err > thresh:
            if flags[1] == 0 or chord >= max_chord:
                if refreshes >= 2:
                    break
                err = _evaluate(q, True, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k,
                                r0k2, r0a, frame_joint, frame_rot, frame_pos, support,
                                loop_start, loop_nsel, loop_sel, loop_log, loop_universal,
                                loop_a, loop_a2, length, rot, pos, r, jac, sc, vs)
                flags[1] = 1 if _operator(jac, red, op, jr, g, xs) else 0
                refreshes, chord = refreshes + 1, 0
                if flags[1] == 0:
                    break
            for f in range(nfree):
                acc = 0.0
                for e in range(m):
                    acc += op[f, e] * r[e]
                dx[f] = acc
            for c in range(q.shape[0]):
                q1[c] = q[c]
            for c in range(nv):
                acc = 0.0
                for f in range(nfree):
                    acc += red[c, f] * dx[f]
                q1[v_to_q[c]] += acc
            for e in range(mimic_q.shape[0]):
                q1[mimic_q[e]] = mimic_mult[e] * q1[mimic_src[e]] + mimic_off[e]
            err1 = _evaluate(q1, False, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k,
                             r0k2, r0a, frame_joint, frame_rot, frame_pos, support,
                             loop_start, loop_nsel, loop_sel, loop_log, loop_universal,
                             loop_a, loop_a2, length, rot, pos, r1, jac, sc, vs)
            chord, total = chord + 1, total + 1
            fast = np.isfinite(err1) and err1 <= 0.5 * err
            if fast:  # "bad" Broyden: op += (−dx − op dr) drᵀ / drᵀdr
                dd = 0.0
                for e in range(m):
                    dr[e] = r1[e] - r[e]
                    dd += dr[e] * dr[e]
                if dd > 0.0 and np.isfinite(dd):
                    for f in range(nfree):
                        acc = 0.0
                        for e in range(m):
                            acc += op[f, e] * dr[e]
                        coef = (-dx[f] - acc) / dd
                        for e in range(m):
                            op[f, e] += coef * dr[e]
            if np.isfinite(err1) and err1 < err:
                for c in range(q.shape[0]):
                    q[c] = q1[c]
                for e in range(m):
                    r[e] = r1[e]
                err = err1
            if not fast:
                flags[1] = 0
        if not err <= thresh:
            flags[1] = 0  # the caller's robust assembly takes this sample; then a fresh start
            return i
        # rot, pos: the placements at q (its residual was the last evaluated: err is its)
        for a in range(3):
            for b in range(3):
                out_rot[i, a, b] = (rot[platform_joint, a, 0] * platform_rot[0, b]
                                    + rot[platform_joint, a, 1] * platform_rot[1, b]
                                    + rot[platform_joint, a, 2] * platform_rot[2, b])
            out_pos[i, a] = pos[platform_joint, a] + (
                rot[platform_joint, a, 0] * platform_pos[0]
                + rot[platform_joint, a, 1] * platform_pos[1]
                + rot[platform_joint, a, 2] * platform_pos[2])
        for c in range(q.shape[0]):
            out_q[i, c] = q[c]
        out_err[i] = err
        out_iter[i] = total
        # the next guess: the secant predictor q + (q − prev) (uniform steps), else q
        for c in range(q.shape[0]):
            state_q[c] = q[c] + (q[c] - state_prev[c]) if (secant and flags[0]) else q[c]
            state_prev[c] = q[c]
        flags[0] = 1
    return n


@numba.njit(cache=True, error_model="numpy", nogil=True)
def closure_at(q, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a, frame_joint,
               frame_rot, frame_pos, support, loop_start, loop_nsel, loop_sel, loop_log,
               loop_universal, loop_a, loop_a2, length, m, nv):  # pragma: no cover - compiled
    """The residual (m,) and its Jacobian (m, nv) at q, as the strand computes them."""
    nj = parent.shape[0]
    rot = np.zeros((nj, 3, 3))
    pos = np.zeros((nj, 3))
    for k in range(3):
        rot[0, k, k] = 1.0
    res = np.empty(m)
    jac = np.empty((m, nv))
    _evaluate(q, True, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a,
              frame_joint, frame_rot, frame_pos, support, loop_start, loop_nsel, loop_sel,
              loop_log, loop_universal, loop_a, loop_a2, length, rot, pos, res, jac,
              np.empty((5, 3, 3)), np.empty((3, 6)))
    return res, jac


@numba.njit
def _damped_solve(jr, r, mu, y):  # pragma: no cover - compiled
    """Set y (m,) to (J Jᵀ + μ s I)⁻¹ r, J = jr (m, n), s = max(1, tr(J Jᵀ)/m) (Cholesky).

    The damped system of :func:`urdfscrew.closure.closing.close_loops`. Returns False when
    ``J Jᵀ + μ s I`` is not positive definite (non-finite entries).
    """
    m, n = jr.shape
    g = np.empty((m, m))
    if not _damped_cholesky(jr, m, n, mu, g):
        return False
    _cholesky_solve(g, m, r, y)
    return np.isfinite(y).all()


@numba.njit(cache=True, error_model="numpy", nogil=True)
def close_damped(q, m, mimic_q, mimic_src, mimic_mult, mimic_off, red, v_to_q, parent,
                 prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a, frame_joint,
                 frame_rot, frame_pos, support, loop_start, loop_nsel, loop_sel, loop_log,
                 loop_universal, loop_a, loop_a2, length, thresh, max_iter, stall_steps,
                 stall_decrease):  # pragma: no cover - compiled
    """:func:`urdfscrew.closure.closing.close_loops`'s iteration on q (nq,), in place.

    The same damped Newton (Levenberg–Marquardt) steps ``Δ = −Jᵀ (J Jᵀ + μ s I)⁻¹ r`` in the
    free rates (the columns of ``red``), the same acceptance, damping schedule, stall rule
    and limits. Returns (the largest ``|r|`` at the returned q, the iterations used).
    """
    nj = parent.shape[0]
    nv = red.shape[0]
    nfree = red.shape[1]
    rot = np.zeros((nj, 3, 3))
    pos = np.zeros((nj, 3))
    for k in range(3):
        rot[0, k, k] = 1.0
    sc = np.empty((5, 3, 3))
    vs = np.empty((3, 6))
    r = np.empty(m)
    r1 = np.empty(m)
    jac = np.empty((m, nv))
    jr = np.empty((m, nfree))
    y = np.empty(m)
    q1 = np.empty(q.shape[0])
    err = _evaluate(q, True, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2, r0a,
                    frame_joint, frame_rot, frame_pos, support, loop_start, loop_nsel,
                    loop_sel, loop_log, loop_universal, loop_a, loop_a2, length, rot, pos, r,
                    jac, sc, vs)
    mu, it, stalled, last = 1e-12, 0, 0, 1.0
    while err > thresh and it < max_iter and stalled < stall_steps:
        it += 1
        for i in range(m):
            for f in range(nfree):
                acc = 0.0
                for c in range(nv):
                    acc += jac[i, c] * red[c, f]
                jr[i, f] = acc
        if not _damped_solve(jr, r, mu, y):
            mu *= 100.0
            continue
        for c in range(q.shape[0]):
            q1[c] = q[c]
        for c in range(nv):  # q1 = q + red (−Jᵀ y) (one-freedom joints: integrate is a sum)
            acc = 0.0
            for f in range(nfree):
                step = 0.0
                for i in range(m):
                    step -= jr[i, f] * y[i]
                acc += red[c, f] * step
            q1[v_to_q[c]] += acc
        for e in range(mimic_q.shape[0]):
            q1[mimic_q[e]] = mimic_mult[e] * q1[mimic_src[e]] + mimic_off[e]
        err1 = _evaluate(q1, False, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k, r0k2,
                         r0a, frame_joint, frame_rot, frame_pos, support, loop_start,
                         loop_nsel, loop_sel, loop_log, loop_universal, loop_a, loop_a2,
                         length, rot, pos, r1, jac, sc, vs)
        norm0, norm1 = 0.0, 0.0
        for i in range(m):
            norm0 += r[i] * r[i]
            norm1 += r1[i] * r1[i]
        norm0, norm1 = np.sqrt(norm0), np.sqrt(norm1)
        if norm1 < norm0:
            rel = (norm0 - norm1) / norm0
            stalled = stalled + 1 if rel < min(stall_decrease, last) else 0
            last = rel
            for c in range(q.shape[0]):
                q[c] = q1[c]
            err = err1
            if err1 <= thresh:
                for i in range(m):
                    r[i] = r1[i]
            else:  # the Jacobian only if another step follows
                err = _evaluate(q, True, parent, prismatic, idx_q, idx_v, axis, r0, p0, r0k,
                                r0k2, r0a, frame_joint, frame_rot, frame_pos, support,
                                loop_start, loop_nsel, loop_sel, loop_log, loop_universal,
                                loop_a, loop_a2, length, rot, pos, r, jac, sc, vs)
            mu = max(mu / 10.0, 1e-15)
        else:
            mu *= 10.0
            if mu > 1e8:
                break
    return err, it
