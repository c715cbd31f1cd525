"""Interpretable bases: couples and line vectors inside a screw system (the Klein quadric).

Works on an orthonormal basis in the normalised frame of :mod:`urdfscrew.screws.systems`; a member
``x = (s ; m)`` is a line iff ``s · m = 0`` and ``s ≠ 0``, and a couple iff ``s = 0``. Both
conditions are invariant under the normalisation (a shift of the moment centre adds ``c × s`` to
``m``, which is orthogonal to ``s``; dividing ``m`` by a length keeps zeros), so lines and couples
found there are lines and couples in the world frame.
"""

from __future__ import annotations

import numpy as np

from ..linalg.lapack_lstsq import lstsq
from ..linalg.lapack_qr import qr_q
from ..linalg.lapack_svd import svd as lapack_svd
from .screw import cross, vector_norm

#: The 3 x 3 identity (read-only): the coordinate axes of :func:`nice_directions`.
_EYE3 = np.eye(3)
_EYE3.setflags(write=False)


def _row_norms(x: np.ndarray) -> np.ndarray:
    """``numpy.linalg.norm(x, axis=1)`` as NumPy computes it, without its dispatch."""
    return np.sqrt(np.add.reduce(x * x, axis=1))


def _orthonormal_rows(rows: np.ndarray) -> np.ndarray:
    if rows.shape[0] == 0:
        return rows
    return qr_q(rows.T).T[: rows.shape[0]]


def _isotropic_vectors(q: np.ndarray, tol: float) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Split R^r into vectors with ``aᵀ Q a = 0`` (as many independent ones as exist) and rest.

    Returns (isotropic, anisotropic): together a basis of R^r.
    """
    r = q.shape[0]
    lam, vec = np.linalg.eigh(q)
    thr = tol * max(1.0, float(np.abs(lam).max(initial=0.0)))
    zero = [vec[:, i] for i in range(r) if abs(lam[i]) <= thr]
    pos = [(lam[i], vec[:, i]) for i in range(r) if lam[i] > thr]
    neg = [(lam[i], vec[:, i]) for i in range(r) if lam[i] < -thr]
    if not pos or not neg:
        # Semidefinite: only the null space is isotropic.
        return zero, [v for _, v in pos + neg]
    # Pair every eigen-direction of the larger sign set with one of the other sign.
    major, minor = (pos, neg) if len(pos) >= len(neg) else (neg, pos)
    iso = list(zero)
    lam_j, e_j = minor[0]
    for lam_i, e_i in major:
        iso.append(np.sqrt(abs(lam_j)) * e_i + np.sqrt(abs(lam_i)) * e_j)
    lam_i0, e_i0 = major[0]
    iso.append(np.sqrt(abs(lam_j)) * e_i0 - np.sqrt(abs(lam_i0)) * e_j)
    for lam_k, e_k in minor[1:]:
        iso.append(np.sqrt(abs(lam_i0)) * e_k + np.sqrt(abs(lam_k)) * e_i0)
    return iso, []


def nice_directions(dirs: np.ndarray) -> np.ndarray:
    """An axis-aligned-as-possible orthonormal basis of the span of the rows of ``dirs``.

    Args:
        dirs: shape (d, 3), orthonormal rows spanning a subspace of R^3.

    Returns:
        shape (d, 3): the coordinate axes projected on the subspace, largest first,
        Gram-Schmidt orthonormalised, each with its largest component positive.
    """
    d = dirs.shape[0]
    if d == 0:
        return dirs
    proj = dirs.T @ dirs
    cands = sorted((proj @ e for e in _EYE3), key=lambda v: -vector_norm(v))
    out: list[np.ndarray] = []
    for v in cands:
        for u in out:
            v = v - u * float(u @ v)
        n = vector_norm(v)
        if n > 1e-6:
            out.append(v / n)
        if len(out) == d:
            break
    res = np.array(out)
    for i, row in enumerate(res.tolist()):
        mags = [abs(x) for x in row]
        j = mags.index(max(mags))  # the first largest, as numpy.argmax
        if row[j] < 0:
            res[i] = -res[i]
    return res


def _skew(v: np.ndarray) -> np.ndarray:
    x, y, z = v.tolist()
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def common_point(members: np.ndarray, couple_dirs: np.ndarray, tol: float) -> np.ndarray | None:
    """A point P with every member = a line through P + a couple of ``couple_dirs``, or None.

    Args:
        members: shape (r, 6), non-couple members (normalised frame).
        couple_dirs: shape (t, 3), orthonormal directions of the couples in the system.
        tol: relative tolerance on the least-squares residual.
    """
    if members.shape[0] == 0:
        return None
    proj = _EYE3
    if couple_dirs.shape[0]:
        proj = proj - couple_dirs.T @ couple_dirs
    scale = _row_norms(members[:, :3])
    a = np.vstack([proj @ _skew(row[:3]) / n for row, n in zip(members, scale, strict=True)])
    b = np.concatenate([-proj @ row[3:] / n for row, n in zip(members, scale, strict=True)])
    # A direction the members leave free (parallel lines: along them; a couple's direction)
    # has a singular value of round-off size, not exactly 0: cut at ``tol``, so the point stays
    # the minimum-norm one instead of jumping along it by round-off / round-off. The rows are
    # of unit scale (unit directions, projected), so the cut is absolute: where every singular
    # value is round-off (lines along the couples' complement, e.g. a planar motion's z-lines
    # beside its in-plane couples: any point will do) the point is the frame's centre, not
    # round-off over round-off.
    cut = max(float(tol), 1e-12)
    if vector_norm(a.reshape(-1)) <= cut:
        p = np.zeros(3)
    else:
        p = lstsq(a, b, cut)
    res = vector_norm(a @ p - b)
    if res > 1e3 * tol * max(1.0, vector_norm(b), vector_norm(p)):
        return None
    return p


def interpretable_rows(nbasis: np.ndarray, tol: float) -> list[tuple[str, np.ndarray]]:
    """Couples, then lines, then screws spanning the rows of ``nbasis``.

    Args:
        nbasis: shape (k, 6), orthonormal basis in the normalised frame.
        tol: tolerance on singular values (relative to unit rows).

    Returns:
        k pairs ``(kind, row)`` with kind in {"couple", "line", "screw"}; rows in the
        normalised frame, not unit.
    """
    k = nbasis.shape[0]
    if k == 0:
        return []
    a = nbasis[:, :3]
    u, sv, _ = lapack_svd(a, full_matrices=True)
    r = sum(1 for x in sv.tolist() if x > tol)
    couples = u[:, r:].T @ nbasis
    couples[:, :3] = 0.0
    couples = _orthonormal_rows(couples)
    if couples.shape[0]:
        couples[:, 3:] = nice_directions(couples[:, 3:])
    w = u[:, :r].T @ nbasis  # r members whose directions are independent
    out: list[tuple[str, np.ndarray]] = [("couple", c) for c in couples]
    if r == 0:
        return out
    sw, mw = w[:, :3], w[:, 3:]
    cdirs = couples[:, 3:]  # (t, 3) orthonormal couple directions
    g = cdirs @ sw.T  # (t, r): the couple components of each member's direction
    if g.size and vector_norm(g) > tol:
        # Some directions lean on a couple of S: every member can be made a line.
        _, gsv, gvt = lapack_svd(g, full_matrices=True)
        gr = sum(1 for x in gsv.tolist() if x > tol)
        a0 = gvt[0]
        coeffs = [gvt[i] for i in range(gr)] + [gvt[i] + a0 for i in range(gr, r)]
        lines = []
        for c in coeffs:
            x = c @ w
            s, m = x[:3], x[3:]
            uu = cdirs @ s
            beta = -float(s @ m) / float(uu @ uu) * uu
            lines.append(np.concatenate([s, m + beta @ cdirs]))
        return out + _tidy_lines(np.array(lines), cdirs, tol)
    q = 0.5 * (sw @ mw.T + mw @ sw.T)
    iso, aniso = _isotropic_vectors(q, tol)
    if not aniso:
        return out + _tidy_lines(np.array([c @ w for c in iso]), cdirs, tol)
    out += [("line", c @ w) for c in iso]
    out += [("screw", c @ w) for c in aniso]
    return out


def _tidy_lines(lines: np.ndarray, cdirs: np.ndarray, tol: float) -> list[tuple[str, np.ndarray]]:
    """Lines through a common point (if there is one) along axis-aligned directions."""
    p = common_point(lines, cdirs, tol)
    if p is None:
        return [("line", x) for x in lines]
    s = lines[:, :3] / _row_norms(lines[:, :3])[:, None]
    dirs = nice_directions(_orthonormal_rows(s))
    return [("line", np.concatenate([d, cross(p, d)])) for d in dirs]
