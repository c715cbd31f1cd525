"""Joint centres at N configurations, compiled: the rules of :mod:`.joint_centres_batch`.

For the compiled transmission series (:mod:`.transmission_kernels`), which needs the centres
its indices use at each configuration (a kernel of its own: numba's cache keys a kernel by its
own file, so none inlines another file's code). The rules are those of
:func:`urdfscrew.batch.joint_centres_batch.joint_centres_batch`, per configuration:

1. a spherical or universal loop joint's centre is the least-squares point of its lines; a
   joint with an axis has its centre where its axis meets its neighbours' axes (the mean of
   those points), where one does;
2. else (a) the point of its axis nearest the centres of step 1 of its limb's other joints,
   else (b) nearest its limb's other axes that are not parallel to it, else nearest ``c``.

A configuration where a decision lies within ``band`` of its threshold (two axes meet:
``MEET_ANGLE``, ``MEET_DISTANCE``; not parallel: ``MEET_ANGLE²``) is declined (False), for
the NumPy path.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# Reassociation and contraction only: NaN and infinity keep their IEEE meaning.
_FAST_MATH = {"nsz", "arcp", "contract", "reassoc"}


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _near(value, threshold, band):  # pragma: no cover - compiled
    """``value`` within a factor ``band`` of ``threshold`` (either side)."""
    return threshold / band < value < threshold * band


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _line_axis(rows, i, r, u, f):  # pragma: no cover - compiled
    """Set u, f (3) to the unit direction and foot of row ``r`` (a line) of configuration i."""
    s0, s1, s2 = rows[i, r, 0], rows[i, r, 1], rows[i, r, 2]
    m0, m1, m2 = rows[i, r, 3], rows[i, r, 4], rows[i, r, 5]
    ns2 = s0 * s0 + s1 * s1 + s2 * s2
    ns = math.sqrt(ns2)
    u[0], u[1], u[2] = s0 / ns, s1 / ns, s2 / ns
    f[0] = (s1 * m2 - s2 * m1) / ns2
    f[1] = (s2 * m0 - s0 * m2) / ns2
    f[2] = (s0 * m1 - s1 * m0) / ns2


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _step_one(rows, i, length, first, last, kind, lrows, lrow0, adj_rows, adj_r0, meet_angle,
              meet_distance, band, out, found, u, f, ou, of, amat,
              bvec):  # pragma: no cover - compiled
    """Step 1 of joints [first, last) at configuration i: out (m, 3), found (m,) 1 or 0.

    False: declined (a decision within ``band`` of its threshold, or no located point).
    """
    for j in range(first, last):
        lo, hi = lrow0[j], lrow0[j + 1]
        if kind[j] == 0:  # the least-squares point of a located joint's lines
            for a in range(3):
                bvec[a] = 0.0
                for b in range(3):
                    amat[a, b] = 0.0
            for e in range(lo, hi):
                _line_axis(rows, i, lrows[e], u, f)
                uf = u[0] * f[0] + u[1] * f[1] + u[2] * f[2]
                for a in range(3):
                    bvec[a] += f[a] - u[a] * uf
                    for b in range(3):
                        amat[a, b] += (1.0 if a == b else 0.0) - u[a] * u[b]
            # A⁻¹ b by the adjugate (its rows the columns' cross products), as _lines_point
            det = (amat[0, 0] * (amat[1, 1] * amat[2, 2] - amat[2, 1] * amat[1, 2])
                   + amat[1, 0] * (amat[2, 1] * amat[0, 2] - amat[0, 1] * amat[2, 2])
                   + amat[2, 0] * (amat[0, 1] * amat[1, 2] - amat[1, 1] * amat[0, 2]))
            if not abs(det) > 0.0:
                return False
            for a in range(3):
                a1, a2 = (a + 1) % 3, (a + 2) % 3
                x0 = amat[1, a1] * amat[2, a2] - amat[2, a1] * amat[1, a2]
                x1 = amat[2, a1] * amat[0, a2] - amat[0, a1] * amat[2, a2]
                x2 = amat[0, a1] * amat[1, a2] - amat[1, a1] * amat[0, a2]
                out[j, a] = (x0 * bvec[0] + x1 * bvec[1] + x2 * bvec[2]) / det
            found[j] = 1
            continue
        # the mean of the points where the axis meets its neighbours' axes
        _line_axis(rows, i, lrows[lo], u, f)
        total = 0.0
        count = 0
        for e in range(adj_r0[j], adj_r0[j + 1]):
            _line_axis(rows, i, adj_rows[e], ou, of)
            x0 = u[1] * ou[2] - u[2] * ou[1]
            x1 = u[2] * ou[0] - u[0] * ou[2]
            x2 = u[0] * ou[1] - u[1] * ou[0]
            sn = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
            d0, d1, d2 = of[0] - f[0], of[1] - f[1], of[2] - f[2]
            safe = sn if sn > meet_angle else 1.0
            dist = abs(d0 * x0 + d1 * x1 + d2 * x2) / safe
            if _near(sn, meet_angle, band) or (
                    sn > meet_angle and _near(dist, meet_distance * length, band)):
                return False
            if sn > meet_angle and dist <= meet_distance * length:
                y0 = d1 * ou[2] - d2 * ou[1]
                y1 = d2 * ou[0] - d0 * ou[2]
                y2 = d0 * ou[1] - d1 * ou[0]
                total += (y0 * x0 + y1 * x1 + y2 * x2) / (safe * safe)
                count += 1
        found[j] = 1 if count > 0 else 0
        if count > 0:
            t = total / count
            for a in range(3):
                out[j, a] = f[a] + t * u[a]
    return True


@numba.njit(cache=True, error_model="numpy", nogil=True, fastmath=_FAST_MATH)
def joint_centres(rows, centres, length, kind, lrows, lrow0, adj_rows, adj_r0, wanted,
                  mates, mate_r0, mrows, mrow0, meet_angle, meet_distance,
                  band):  # pragma: no cover - compiled
    """The centres (N, wanted, 3) of rows (N, rows, 6) and where they are clear (N,) bool.

    Joint ``j`` of the tables (``kind`` 0: located, 1: with an axis) has its line rows
    ``lrows[lrow0[j]: lrow0[j + 1]]`` and its neighbours' ``adj_rows[adj_r0[j]: adj_r0[j +
    1]]``; the wanted joints come first (``wanted[w]``), then their limbs' other joints:
    ``mates[mate_r0[w]: mate_r0[w + 1]]`` (step 2a), with their line rows ``mrows[mrow0[w]:
    mrow0[w + 1]]`` (step 2b). ``centres`` (N, 3): the decision centres ``c``.
    """
    n, m, nw = rows.shape[0], kind.shape[0], wanted.shape[0]
    pts = np.zeros((n, nw, 3))
    ok = np.zeros(n, np.bool_)
    one = np.zeros((m, 3))
    found = np.zeros(m, np.int64)
    u, f, ou, of, bvec = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    amat = np.zeros((3, 3))
    for i in range(n):
        # step 1 of the wanted (the first joints of the tables); of their mates only where one
        # of them is not found there (as the NumPy path)
        good = _step_one(rows, i, length, 0, nw, kind, lrows, lrow0, adj_rows, adj_r0,
                         meet_angle, meet_distance, band, one, found, u, f, ou, of, amat, bvec)
        for w in range(nw):
            if good and found[w] == 0:
                good = _step_one(rows, i, length, nw, m, kind, lrows, lrow0, adj_rows, adj_r0,
                                 meet_angle, meet_distance, band, one, found, u, f, ou, of,
                                 amat, bvec)
                break
        for w in range(nw):
            if not good:
                break
            j = wanted[w]
            if found[j] == 1:
                for a in range(3):
                    pts[i, w, a] = one[j, a]
                continue
            _line_axis(rows, i, lrows[lrow0[j]], u, f)
            total = 0.0
            count = 0
            for e in range(mate_r0[w], mate_r0[w + 1]):  # 2a: nearest the mates' centres
                if found[mates[e]] == 1:
                    k = mates[e]
                    total += (u[0] * (one[k, 0] - f[0]) + u[1] * (one[k, 1] - f[1])
                              + u[2] * (one[k, 2] - f[2]))
                    count += 1
            if count > 0:
                t = total / count
            else:  # 2b: nearest the mates' axes not parallel to it, else nearest c
                num = den = 0.0
                for e in range(mrow0[w], mrow0[w + 1]):
                    _line_axis(rows, i, mrows[e], ou, of)
                    x0 = u[1] * ou[2] - u[2] * ou[1]
                    x1 = u[2] * ou[0] - u[0] * ou[2]
                    x2 = u[0] * ou[1] - u[1] * ou[0]
                    sin2 = x0 * x0 + x1 * x1 + x2 * x2
                    if _near(sin2, meet_angle * meet_angle, band):
                        good = False
                    if sin2 > meet_angle * meet_angle:
                        uo = ou[0] * u[0] + ou[1] * u[1] + ou[2] * u[2]
                        num += ((u[0] - ou[0] * uo) * (of[0] - f[0])
                                + (u[1] - ou[1] * uo) * (of[1] - f[1])
                                + (u[2] - ou[2] * uo) * (of[2] - f[2]))
                        den += sin2
                if den > 0.0:
                    t = num / den
                else:
                    t = (u[0] * (centres[i, 0] - f[0]) + u[1] * (centres[i, 1] - f[1])
                         + u[2] * (centres[i, 2] - f[2]))
            for a in range(3):
                pts[i, w, a] = f[a] + t * u[a]
        ok[i] = good
    return pts, ok
