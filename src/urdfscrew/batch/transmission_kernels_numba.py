"""The numba kernel of :mod:`urdfscrew.batch.transmission_kernels` (imports numba: load lazily).

Kept apart so that the package imports without numba, and at module level so that numba's
on-disk cache can key it. What it computes, and when it declines a configuration, is described
in :mod:`urdfscrew.batch.transmission_kernels`. Helpers take whole arrays and indices (a slice
is a new array object per call, whose reference counting costs more than the arithmetic).
"""

from __future__ import annotations

import math

import numba
import numpy as np

_EPS = 2.220446049250313e-16
# Reassociation and contraction only: NaN and infinity keep their IEEE meaning (declined
# configurations are NaN, the smallest constraint index starts at infinity).
_FAST_MATH = {"nsz", "arcp", "contract", "reassoc"}
_SWEEPS = 30  # one-sided Jacobi on 3 columns converges in 3-6 sweeps (quadratically)


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _near(value, threshold, band):  # pragma: no cover - compiled
    """``value`` within a factor ``band`` of ``threshold`` (either side)."""
    return threshold / band < value < threshold * band


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _svd3(w, r, jm, sig):  # pragma: no cover - compiled
    """One-sided Jacobi on the 3 columns of w[:r] (overwritten): ``w₀ = w jmᵀ``, σ = |w_j|.

    ``jm`` (3, 3) accumulates the rotations: its column j is the right singular vector of
    σ_j (not sorted). A column at round-off of the whole (``≤ r ε |w|``) is not rotated: its
    σ is that round-off.
    """
    for a in range(3):
        for b in range(3):
            jm[a, b] = 1.0 if a == b else 0.0
    fro = 0.0
    for k in range(r):
        for a in range(3):
            fro += w[k, a] * w[k, a]
    floor = (r * _EPS) ** 2 * fro
    for _ in range(_SWEEPS):
        rotated = False
        for p in range(2):
            for q in range(p + 1, 3):
                alpha = beta = gamma = 0.0
                for k in range(r):
                    alpha += w[k, p] * w[k, p]
                    beta += w[k, q] * w[k, q]
                    gamma += w[k, p] * w[k, q]
                if alpha <= floor or beta <= floor:
                    continue
                if abs(gamma) <= r * _EPS * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for k in range(r):
                    wp, wq = w[k, p], w[k, q]
                    w[k, p] = c * wp - s * wq
                    w[k, q] = s * wp + c * wq
                for k in range(3):
                    jp, jq = jm[k, p], jm[k, q]
                    jm[k, p] = c * jp - s * jq
                    jm[k, q] = s * jp + c * jq
        if not rotated:
            break
    for a in range(3):
        acc = 0.0
        for k in range(r):
            acc += w[k, a] * w[k, a]
        sig[a] = math.sqrt(acc)


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _span_decision(sig, band):  # pragma: no cover - compiled
    """(rank, clear) of singular values (3,) by the rule of ``transmission_batch._span``.

    Kept: ``σ > SPAN_TOL max(1, σ₁)`` (``SPAN_TOL`` = 1e-9) with ``σ₁ > 0``; not clear when a
    value lies within ``100 × band`` of the threshold (the reference's margin, widened).
    """
    top = max(sig[0], sig[1], sig[2])
    ref = max(1.0, top)
    rank = 0
    clear = True
    for a in range(3):
        if top > 0.0 and sig[a] > 1e-9 * ref:
            rank += 1
        if _near(sig[a], 1e-9 * ref, 100.0 * band):
            clear = False
    return rank, clear


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _invert6(a, x):  # pragma: no cover - compiled
    """Set x = a⁻¹ (6, 6), Gauss-Jordan with partial pivoting (a overwritten); False: singular."""
    for r in range(6):
        for c in range(6):
            x[r, c] = 1.0 if r == c else 0.0
    for col in range(6):
        piv = col
        best = abs(a[col, col])
        for r in range(col + 1, 6):
            if abs(a[r, col]) > best:
                best = abs(a[r, col])
                piv = r
        if best == 0.0:
            return False
        if piv != col:
            for c in range(6):
                a[col, c], a[piv, c] = a[piv, c], a[col, c]
                x[col, c], x[piv, c] = x[piv, c], x[col, c]
        d = 1.0 / a[col, col]
        for c in range(6):
            a[col, c] *= d
            x[col, c] *= d
        for r in range(6):
            if r != col:
                fct = a[r, col]
                if fct != 0.0:
                    for c in range(6):
                        a[r, c] -= fct * a[col, c]
                        x[r, c] -= fct * x[col, c]
    return True


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _frobenius(a):  # pragma: no cover - compiled
    acc = 0.0
    for r in range(a.shape[0]):
        for c in range(a.shape[1]):
            acc += a[r, c] * a[r, c]
    return math.sqrt(acc)


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _power(wr, tw, pt, has_point, length, band):  # pragma: no cover - compiled
    """(normalised power, clear) of wrench ``wr`` (6) on twist ``tw`` (6), ``pt`` (3) its point.

    ``transmission_batch._power`` of one pair; not clear when ``top / scale`` lies within
    ``band`` of its 1e-12 threshold (the value would switch to 0 there).
    """
    f0, f1, f2, m0, m1, m2 = wr[0], wr[1], wr[2], wr[3], wr[4], wr[5]
    w0, w1, w2, v0, v1, v2 = tw[0], tw[1], tw[2], tw[3], tw[4], tw[5]
    power = abs(f0 * v0 + f1 * v1 + f2 * v2 + m0 * w0 + m1 * w1 + m2 * w2)
    nf = math.sqrt(f0 * f0 + f1 * f1 + f2 * f2)
    nm = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
    nw = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    nv = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    couple = (nf <= 1e-12 * nm / length) or not has_point
    p0 = 0.0 if couple else pt[0]
    p1 = 0.0 if couple else pt[1]
    p2 = 0.0 if couple else pt[2]
    den = nf if nf > 0.0 else 1.0
    h = (f0 * m0 + f1 * m1 + f2 * m2) / (den * den)
    x0 = v0 + (w1 * p2 - w2 * p1) + h * w0
    x1 = v1 + (w2 * p0 - w0 * p2) + h * w1
    x2 = v2 + (w0 * p1 - w1 * p0) + h * w2
    nvp = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    if couple:
        top, scale = nm * nw, nm * (nw + nv / length)
    else:
        top, scale = nf * nvp, nf * (nvp + nw * length)
    clear = not (scale > 0.0 and _near(top / scale, 1e-12, band))
    if top <= 1e-12 * scale or top == 0.0:
        return 0.0, clear
    return min(1.0, power / top), clear


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _nearest_on(wr, ref, out):  # pragma: no cover - compiled
    """Set out (3) to the point of the axis of line wrench ``wr`` (6) nearest ``ref`` (3)."""
    s0, s1, s2 = wr[0], wr[1], wr[2]
    ss = s0 * s0 + s1 * s1 + s2 * s2
    a0 = (s1 * wr[5] - s2 * wr[4]) / ss
    a1 = (s2 * wr[3] - s0 * wr[5]) / ss
    a2 = (s0 * wr[4] - s1 * wr[3]) / ss
    ns = math.sqrt(ss)
    d0, d1, d2 = s0 / ns, s1 / ns, s2 / ns
    t = (ref[0] - a0) * d0 + (ref[1] - a1) * d1 + (ref[2] - a2) * d2
    out[0], out[1], out[2] = a0 + d0 * t, a1 + d1 * t, a2 + d2 * t


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _denormalise(x, c, length, out):  # pragma: no cover - compiled
    """Set out (6) to the normalised row x (6) about centre c (3) in world coordinates."""
    out[0], out[1], out[2] = x[0], x[1], x[2]
    out[3] = x[3] * length + (c[1] * x[2] - c[2] * x[1])
    out[4] = x[4] * length + (c[2] * x[0] - c[0] * x[2])
    out[5] = x[5] * length + (c[0] * x[1] - c[1] * x[0])


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _load_point(q, i, chain, prismatic, idx_q, r0, p0, r0k, r0k2, r0a, plat_trans, rot, pos,
                loc, out):  # pragma: no cover - compiled
    """Set out (3) to the platform frame's origin at configuration i (its chain's placements)."""
    for a in range(3):
        pos[0, a] = 0.0
        for b in range(3):
            rot[0, a, b] = 1.0 if a == b else 0.0
    for h in range(chain.shape[0]):
        j = chain[h]
        qj = q[i, idx_q[j]]
        for a in range(3):
            pos[h + 1, a] = pos[h, a] + (rot[h, a, 0] * p0[j, 0] + rot[h, a, 1] * p0[j, 1]
                                         + rot[h, a, 2] * p0[j, 2])
        if prismatic[j]:
            for a in range(3):
                pos[h + 1, a] += (rot[h, a, 0] * r0a[j, 0] + rot[h, a, 1] * r0a[j, 1]
                                  + rot[h, a, 2] * r0a[j, 2]) * qj
                for b in range(3):
                    loc[a, b] = r0[j, a, b]
        else:
            sq, cq = math.sin(qj), 1.0 - math.cos(qj)
            for a in range(3):
                for b in range(3):
                    loc[a, b] = r0[j, a, b] + sq * r0k[j, a, b] + cq * r0k2[j, a, b]
        for a in range(3):
            for b in range(3):
                rot[h + 1, a, b] = (rot[h, a, 0] * loc[0, b] + rot[h, a, 1] * loc[1, b]
                                    + rot[h, a, 2] * loc[2, b])
    m = chain.shape[0]
    for a in range(3):
        out[a] = pos[m, a] + (rot[m, a, 0] * plat_trans[0] + rot[m, a, 1] * plat_trans[1]
                              + rot[m, a, 2] * plat_trans[2])


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _twist_of(fx, col, c, length, tn, tw):  # pragma: no cover - compiled
    """Set tw (6) to the world twist swap(v) / |v| of column ``col`` of fx (normalised, c)."""
    nv = 0.0
    for a in range(6):
        nv += fx[a, col] * fx[a, col]
    nv = math.sqrt(nv)
    for a in range(3):
        tn[a] = fx[a + 3, col] / nv
        tn[a + 3] = fx[a, col] / nv
    _denormalise(tn, c, length, tw)


@numba.njit(cache=True, error_model="numpy", nogil=True, fastmath=_FAST_MATH)
def transmission_clear(q, rows, nrows, centres, length, tol, lvt, lsv, lrank, limb_rows,
                       limb_r0, act_limb, act_pos, act_row, act_out, act_in, limb_out,
                       limb_single, line_pattern, pts_all, pts_ok, generic, has_load, load,
                       point_given, point, chain, prismatic, idx_q, r0, p0, r0k, r0k2, r0a,
                       plat_trans, band):  # pragma: no cover - compiled
    """The transmission indices and largest effort of configurations where they are clear.

    See :func:`urdfscrew.batch.transmission_kernels.transmission_clear` (the arguments, the
    rules, what is declined). Returns (input (N, na), output (N, na), lti (N,),
    constraint index (N,), largest effort (N,), ok (N,) bool); NaN where not ok.
    """
    n, nl, na = q.shape[0], lvt.shape[1], act_limb.shape[0]
    inp = np.full((n, na), np.nan)
    outp = np.full((n, na), np.nan)
    lti = np.full(n, np.nan)
    cidx = np.full(n, np.nan)
    effort = np.full(n, np.nan)
    ok = np.zeros(n, np.bool_)
    amat, jml = np.zeros((3, 3)), np.zeros((3, 3))
    sigl, gam = np.zeros(3), np.zeros(3)
    velk = np.zeros((6, 3))
    perp, line, onpt = np.zeros((na, 6)), np.zeros((na, 6)), np.zeros((na, 3))
    vout, cpt = np.zeros(3), np.zeros(3)
    coef, sa, tw, tn, cw, bl = (np.zeros(6), np.zeros(6), np.zeros(6), np.zeros(6),
                                np.zeros(6), np.zeros(6))
    fm, fx, wk = np.zeros((6, 6)), np.zeros((6, 6)), np.zeros((6, 6))
    limb_row = np.zeros(nl, np.int64)
    rot, pos = np.zeros((chain.shape[0] + 1, 3, 3)), np.zeros((chain.shape[0] + 1, 3))
    alpha, beta, units, gains = np.zeros(na), np.zeros(na), np.zeros(na), np.zeros(na)
    for i in range(n):
        c = centres[i]
        pts = pts_all[i]
        c0, c1, c2 = c[0], c[1], c[2]
        # -- every row of the kind it had at the batch's first configuration ----------------
        good = True
        for r in range(rows.shape[1]):
            s2 = rows[i, r, 0] ** 2 + rows[i, r, 1] ** 2 + rows[i, r, 2] ** 2
            m2 = rows[i, r, 3] ** 2 + rows[i, r, 4] ** 2 + rows[i, r, 5] ** 2
            if (s2 > 1e-24 * m2 and s2 > 0.0) != line_pattern[r] or (
                    m2 > 0.0 and _near(s2 / m2, 1e-24, band)):
                good = False
        if not good or not pts_ok[i]:
            continue
        # -- the limbs' constraint orders: the rows of F = [C ; W] --------------------------
        nc = 0
        for k in range(nl):
            order = 6 - lrank[i, k]
            good = good and order <= 1 and (order == 1) == limb_single[k]
            limb_row[k] = nc
            nc += order
        if not good or nc + na != 6:
            continue
        for k in range(nl):
            for j in range(6 - lrank[i, k]):
                for a in range(6):
                    fm[limb_row[k] + j, a] = lvt[i, k, lrank[i, k] + j, a]
        # -- per actuator: Se⊥, the transmission wrench, the input index --------------------
        for ia in range(na):
            k, rk, ra = act_limb[ia], lrank[i, act_limb[ia]], act_row[ia]
            # Se⊥ ∝ e = Σ_j (uᵀ e_a)_j / σ_j vt_j, with (uᵀ e_a)_j = swap(unit_a)·vt_j / σ_j
            nu = math.sqrt(nrows[i, ra, 0] ** 2 + nrows[i, ra, 1] ** 2 + nrows[i, ra, 2] ** 2
                           + nrows[i, ra, 3] ** 2 + nrows[i, ra, 4] ** 2 + nrows[i, ra, 5] ** 2)
            for j in range(rk):
                sv = lsv[i, k, j]
                dot = 0.0
                for a in range(3):
                    dot += (nrows[i, ra, a + 3] * lvt[i, k, j, a]
                            + nrows[i, ra, a] * lvt[i, k, j, a + 3])
                coef[j] = dot / nu / (sv * sv) if sv > 0.0 else 0.0
            ne = 0.0
            for a in range(6):
                acc = 0.0
                for j in range(rk):
                    acc += coef[j] * lvt[i, k, j, a]
                perp[ia, a] = acc
                ne += acc * acc
            res = 0.0  # |swap(unit rows) e − δ_actuator|: e exact to round-off, or declined
            for e in range(limb_r0[k], limb_r0[k + 1]):
                rr = limb_rows[e]
                nrm = 0.0
                dot = 0.0
                for a in range(3):
                    nrm += nrows[i, rr, a] ** 2 + nrows[i, rr, a + 3] ** 2
                    dot += nrows[i, rr, a + 3] * perp[ia, a] + nrows[i, rr, a] * perp[ia, a + 3]
                dot = (dot / math.sqrt(nrm) if nrm > 0.0 else 0.0) - (1.0 if e - limb_r0[k] ==
                                                                      act_pos[ia] else 0.0)
                res += dot * dot
            if not (math.sqrt(res) <= 1e-10 and ne > 0.0):
                good = False
                break
            ne = math.sqrt(ne)
            for a in range(6):
                perp[ia, a] /= ne
            # the transmission |Sa ∘ Se⊥| of the actuator's unit normalised screw
            for a in range(6):
                sa[a] = rows[i, ra, a]
            x0 = (sa[3] - (c1 * sa[2] - c2 * sa[1])) / length
            x1 = (sa[4] - (c2 * sa[0] - c0 * sa[2])) / length
            x2 = (sa[5] - (c0 * sa[1] - c1 * sa[0])) / length
            nsa = math.sqrt(sa[0] ** 2 + sa[1] ** 2 + sa[2] ** 2 + x0 * x0 + x1 * x1 + x2 * x2)
            trans = abs(sa[0] * perp[ia, 3] + sa[1] * perp[ia, 4] + sa[2] * perp[ia, 5]
                        + x0 * perp[ia, 0] + x1 * perp[ia, 1] + x2 * perp[ia, 2]) / nsa
            if trans < 1e-6 * band:  # near an IKS (the NumPy path's CLEAR)
                good = False
                break
            # V': velocities of the output point under the locked limb's basis (projected off
            # Se⊥); g: under Se⊥'s twist. V = V' + c gᵀ, Vᵀ V = V'ᵀ V' + g gᵀ.
            so = act_out[ia]
            e0, e1, e2 = (pts[so, 0] - c0) / length, (pts[so, 1] - c1) / length, \
                (pts[so, 2] - c2) / length
            for j in range(rk):
                dp = 0.0
                for a in range(6):
                    dp += lvt[i, k, j, a] * perp[ia, a]
                y0 = lvt[i, k, j, 0] - dp * perp[ia, 0]
                y1 = lvt[i, k, j, 1] - dp * perp[ia, 1]
                y2 = lvt[i, k, j, 2] - dp * perp[ia, 2]
                z0 = lvt[i, k, j, 3] - dp * perp[ia, 3]
                z1 = lvt[i, k, j, 4] - dp * perp[ia, 4]
                z2 = lvt[i, k, j, 5] - dp * perp[ia, 5]
                velk[j, 0] = y0 + (z1 * e2 - z2 * e1)
                velk[j, 1] = y1 + (z2 * e0 - z0 * e2)
                velk[j, 2] = y2 + (z0 * e1 - z1 * e0)
            g0 = perp[ia, 0] + (perp[ia, 4] * e2 - perp[ia, 5] * e1)
            g1 = perp[ia, 1] + (perp[ia, 5] * e0 - perp[ia, 3] * e2)
            g2 = perp[ia, 2] + (perp[ia, 3] * e1 - perp[ia, 4] * e0)
            _svd3(velk, rk, jml, sigl)
            lock_rank, clear = _span_decision(sigl, band)
            # V in V' 's right singular basis: diag(σ') + γ γᵀ, γ = J'ᵀ g. Its kept part and
            # γ's part off it: M = [[σ'_kept, 0], [γ_keptᵀ, |γ_off|]], σ_min(M) ≥ 1/|M⁻¹|_F;
            # the rest of V is σ'_off (and round-off): the rank of V one more, clearly.
            topl = max(1.0, max(sigl[0], sigl[1], sigl[2]))
            fro = g0 * g0 + g1 * g1 + g2 * g2
            off = inv = noise = 0.0
            for a in range(3):
                gam[a] = g0 * jml[0, a] + g1 * jml[1, a] + g2 * jml[2, a]
                fro += sigl[a] * sigl[a]
                if sigl[a] > 1e-9 * topl:
                    inv += 1.0 / (sigl[a] * sigl[a])
                else:
                    off += gam[a] * gam[a]
                    noise += sigl[a] * sigl[a]
            if not (clear and off > 0.0):
                good = False  # marginal, or no force transmits (the couple rule)
                break
            low = 0.0
            for a in range(3):
                if sigl[a] > 1e-9 * topl:
                    low += gam[a] * gam[a] / (sigl[a] * sigl[a])
            low = 1.0 / math.sqrt(inv + (low + 1.0) / off)
            fro = math.sqrt(fro)
            if not (low > 1e-7 * band * max(1.0, fro)
                    and math.sqrt(noise) + 8.0 * _EPS * fro < 1e-11 / band):
                good = False
                break
            # the force: g less its part in span V' (J' 's kept columns), unit, sign fixed
            for a in range(3):
                if sigl[a] > 1e-9 * topl:
                    g0 -= gam[a] * jml[0, a]
                    g1 -= gam[a] * jml[1, a]
                    g2 -= gam[a] * jml[2, a]
            ng = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
            g0, g1, g2 = g0 / ng, g1 / ng, g2 / ng
            big = g0
            if abs(g1) > abs(big):
                big = g1
            if abs(g2) > abs(big):
                big = g2
            if big < 0.0:
                g0, g1, g2 = -g0, -g1, -g2
            px, py, pz = pts[so, 0], pts[so, 1], pts[so, 2]
            line[ia, 0], line[ia, 1], line[ia, 2] = g0, g1, g2
            line[ia, 3], line[ia, 4], line[ia, 5] = py * g2 - pz * g1, pz * g0 - px * g2, \
                px * g1 - py * g0
            _nearest_on(line[ia], pts[so], vout)
            for a in range(3):
                onpt[ia, a] = vout[a]
            _nearest_on(line[ia], pts[act_in[ia]], vout)
            val, clear = _power(line[ia], sa, vout, True, length, band)
            if not clear:
                good = False
                break
            inp[i, ia] = val
            w = nc + ia  # row w of F: the wrench normalised about c
            fm[w, 0], fm[w, 1], fm[w, 2] = g0, g1, g2
            fm[w, 3] = (line[ia, 3] - (c1 * g2 - c2 * g1)) / length
            fm[w, 4] = (line[ia, 4] - (c2 * g0 - c0 * g2)) / length
            fm[w, 5] = (line[ia, 5] - (c0 * g1 - c1 * g0)) / length
            # W = α Se⊥ + β C (the limb's locked reciprocal), for the efforts below
            alpha[ia] = beta[ia] = 0.0
            for a in range(6):
                alpha[ia] += fm[w, a] * perp[ia, a]
                if lrank[i, k] == 5:
                    beta[ia] += fm[w, a] * fm[limb_row[k], a]
            res = nw = 0.0
            for a in range(6):
                d = fm[w, a] - alpha[ia] * perp[ia, a] - (
                    beta[ia] * fm[limb_row[k], a] if lrank[i, k] == 5 else 0.0)
                res += d * d
                nw += fm[w, a] * fm[w, a]
            if not res <= 1e-20 * nw:
                good = False
                break
            units[ia] = length if sa[0] ** 2 + sa[1] ** 2 + sa[2] ** 2 > 0.0 else 1.0
            for a in range(6):
                tn[a] = perp[ia, a]
            _denormalise(tn, c, length, tw)  # Se⊥ in world coordinates; its gain
            gains[ia] = (sa[0] * tw[3] + sa[1] * tw[4] + sa[2] * tw[5] + sa[3] * tw[0]
                         + sa[4] * tw[1] + sa[5] * tw[2])
            if gains[ia] == 0.0:
                good = False
                break
        if not good:
            inp[i, :] = np.nan
            continue
        # -- F⁻¹: column j reciprocal to every row of F but j --------------------------------
        for a in range(6):
            for b in range(6):
                wk[a, b] = fm[a, b]
        if not _invert6(wk, fx):
            inp[i, :] = np.nan
            continue
        low = 1.0 / _frobenius(fx)  # σ₆(F) ≥ 1 / |F⁻¹|_F and σ₁(F) ≤ |F|_F
        if not (low > 1e-4 * band * max(1.0, _frobenius(fm))
                and low > tol * band * math.sqrt(nc + 1.0)):
            inp[i, :] = np.nan  # not the NumPy path's clear duals, or its platform rank
            continue
        for ia in range(na):
            _twist_of(fx, nc + ia, c, length, tn, tw)
            val, clear = _power(line[ia], tw, onpt[ia], True, length, band)
            good = good and clear
            outp[i, ia] = val
        # -- the constraint index: each order-one limb's wrench on its restricted twist ------
        kappa = np.inf
        defined = generic < 0 or nc == generic
        for k in range(nl):
            if not (defined and good and lrank[i, k] == 5):
                continue
            _twist_of(fx, limb_row[k], c, length, tn, tw)
            for a in range(6):
                tn[a] = fm[limb_row[k], a]
            _denormalise(tn, c, length, cw)
            nsc = math.sqrt(cw[0] ** 2 + cw[1] ** 2 + cw[2] ** 2)
            nmc = math.sqrt(cw[3] ** 2 + cw[4] ** 2 + cw[5] ** 2)
            ratio = nsc / (nmc if nmc > 0.0 else 1.0)
            if _near(ratio, 1e-9, 100.0 * band) or limb_out[k] < 0:
                good = False
                break
            couple = nsc <= 1e-9 * nmc
            if not couple:
                _nearest_on(cw, pts[limb_out[k]], vout)
            val, clear = _power(cw, tw, vout, not couple, length, band)
            good = good and clear
            kappa = min(kappa, val)
        # -- the largest effort: [Se⊥ d, C] x = b, b = −load normalised, d = units / gain ----
        # With v_i = F⁻¹'s column of W_i (reciprocal to C and the other W_j, hence to the
        # other Se⊥_j): x_i = α_i (b · v_i) / d_i. A⁻¹ = D⁻¹ Π (F⁻¹ T)ᵀ with F = T [C ; Se⊥]:
        # |A⁻¹|_F ≤ |F⁻¹ T|_F max(1, 1 / min |d|), |A|_F² = Σ d² + nc.
        if has_load and good:
            if point_given:
                for a in range(3):
                    cpt[a] = point[a]
            else:
                _load_point(q, i, chain, prismatic, idx_q, r0, p0, r0k, r0k2, r0a, plat_trans,
                            rot, pos, amat, cpt)
            f0, f1, f2 = load[0], load[1], load[2]
            bl[0], bl[1], bl[2] = -f0, -f1, -f2
            bl[3] = -(load[3] + (cpt[1] * f2 - cpt[2] * f1) - (c1 * f2 - c2 * f1)) / length
            bl[4] = -(load[4] + (cpt[2] * f0 - cpt[0] * f2) - (c2 * f0 - c0 * f2)) / length
            bl[5] = -(load[5] + (cpt[0] * f1 - cpt[1] * f0) - (c0 * f1 - c1 * f0)) / length
            fro_a = float(nc)
            dmin = np.inf
            for a in range(6):  # F⁻¹ T: the C columns gain β_i F⁻¹[:, W_i], the W ones α_i
                for b in range(6):
                    wk[a, b] = fx[a, b]
            for ia in range(na):
                d = units[ia] / gains[ia]
                fro_a += d * d
                dmin = min(dmin, abs(d))
                if lrank[i, act_limb[ia]] == 5:
                    for a in range(6):
                        wk[a, limb_row[act_limb[ia]]] += beta[ia] * fx[a, nc + ia]
                for a in range(6):
                    wk[a, nc + ia] = alpha[ia] * fx[a, nc + ia]
            bound = _frobenius(wk) * max(1.0, 1.0 / dmin)
            if not 1.0 / (math.sqrt(fro_a) * bound) > 1e-5 * band:
                good = False
            largest = 0.0
            for ia in range(na):
                bv = 0.0
                for a in range(6):
                    bv += bl[a] * fx[a, nc + ia]
                x = alpha[ia] * bv * gains[ia] / units[ia]
                largest = max(largest, abs(x * units[ia]))
            effort[i] = largest
        if not good:
            inp[i, :] = np.nan
            outp[i, :] = np.nan
            effort[i] = np.nan
            continue
        low = np.inf
        for ia in range(na):
            low = min(low, inp[i, ia], outp[i, ia])
        lti[i] = low
        cidx[i] = kappa if (defined and kappa < np.inf) else np.nan
        ok[i] = True
    return inp, outp, lti, cidx, effort, ok
