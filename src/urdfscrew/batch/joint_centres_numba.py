"""Joint centres at one configuration, compiled: the rules of :mod:`.joint_centres_batch`.

For the compiled transmission series (:mod:`.transmission_kernels`), which needs the centres
its indices use at each configuration (a kernel of its own: numba's cache keys a kernel by its
own file, so none inlines another file's code). The rules are those of
:func:`urdfscrew.batch.joint_centres_batch.joint_centres_batch` for the two cases met there: a
spherical or universal loop joint's centre (the least-squares point of its lines), and a joint
with an axis where its axis meets its neighbours' axes (the mean of those points). A
configuration where a neighbour's meeting lies within ``band`` of the thresholds
(``MEET_ANGLE``, ``MEET_DISTANCE``), or where an axis meets none (the batch's steps 2a and 2b),
is declined: False, for the NumPy path.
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
    """u, f (3) = unit direction and foot of row ``r`` (a line) of configuration ``i``."""
    s0, s1, s2 = rows[i, r, 0], rows[i, r, 1], rows[i, r, 2]
    m0, m1, m2 = rows[i, r, 3], rows[i, r, 4], rows[i, r, 5]
    ns2 = s0 * s0 + s1 * s1 + s2 * s2
    ns = math.sqrt(ns2)
    u[0], u[1], u[2] = s0 / ns, s1 / ns, s2 / ns
    f[0] = (s1 * m2 - s2 * m1) / ns2
    f[1] = (s2 * m0 - s0 * m2) / ns2
    f[2] = (s0 * m1 - s1 * m0) / ns2


@numba.njit(inline="always", fastmath=_FAST_MATH)
def _centres_at(rows, i, length, slot_kind, slot_rows, slot_r0, adj_rows, adj_r0, meet_angle,
             meet_distance, band, pts, u, f, ou, of, amat, bvec):  # pragma: no cover - compiled
    """Fill pts (slots, 3) at configuration i (joint_centres_batch's rules); False: declined."""
    for s in range(slot_kind.shape[0]):
        if slot_kind[s] == 0:  # the least-squares point of a located joint's lines
            for a in range(3):
                bvec[a] = 0.0
                for b in range(3):
                    amat[a, b] = 0.0
            for e in range(slot_r0[s], slot_r0[s + 1]):
                _line_axis(rows, i, slot_rows[e], u, f)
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
                pts[s, a] = (x0 * bvec[0] + x1 * bvec[1] + x2 * bvec[2]) / det
            continue
        # the mean of the points where the axis meets its neighbours' axes
        _line_axis(rows, i, slot_rows[slot_r0[s]], u, f)
        total = 0.0
        count = 0
        for e in range(adj_r0[s], adj_r0[s + 1]):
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
        if count == 0:  # steps 2a/2b of the rule: the NumPy path's
            return False
        t = total / count
        for a in range(3):
            pts[s, a] = f[a] + t * u[a]
    return True


@numba.njit(cache=True, error_model="numpy", nogil=True, fastmath=_FAST_MATH)
def joint_centres(rows, length, slot_kind, slot_rows, slot_r0, adj_rows, adj_r0, meet_angle,
                  meet_distance, band):  # pragma: no cover - compiled
    """The centres (N, slots, 3) of rows (N, rows, 6) and where they are clear (N,) bool.

    Slot ``s`` is a located joint (``slot_kind`` 0: its line rows ``slot_rows[slot_r0[s]:
    slot_r0[s + 1]]``) or a joint with an axis (1: its first line row there; its neighbours'
    line rows ``adj_rows[adj_r0[s]: adj_r0[s + 1]]``).
    """
    n, ns = rows.shape[0], slot_kind.shape[0]
    pts = np.zeros((n, ns, 3))
    ok = np.zeros(n, np.bool_)
    one = np.zeros((ns, 3))
    u, f, ou, of, bvec = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    amat = np.zeros((3, 3))
    for i in range(n):
        ok[i] = _centres_at(rows, i, length, slot_kind, slot_rows, slot_r0, adj_rows, adj_r0,
                            meet_angle, meet_distance, band, one, u, f, ou, of, amat, bvec)
        for s in range(ns):
            for a in range(3):
                pts[i, s, a] = one[s, a]
    return pts, ok
