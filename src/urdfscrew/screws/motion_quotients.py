"""Motion quotients: what a singular configuration gains, said with the simplest screws.

At a constraint singularity (CS) the platform motion system ``H`` is larger than the generic
one; at a direct singularity (DKS) the locked motion is larger than under-actuation allows. What
is gained is the *quotient* ``H / G`` (``G ⊆ H`` the generic, or allowed, system): one class
``m + G`` per gained freedom, not a particular screw. Adding a member of ``G`` to a gained
motion gives the same gained freedom, so the reported screw is a choice, made here:

1. :func:`limit_subsystem` brings ``G`` to this configuration. ``G`` is known at nearby
   configurations only (it is not defined at the singular point itself); its limit here is
   estimated from two nearby systems, ``ε`` and ``ε/2`` away along one direction, by Richardson
   extrapolation of their orthogonal projectors (normalised frame), ``2 P(ε/2) − P(ε)`` (error
   ``O(ε²)``), restricted to ``H``: its ``g`` leading eigenvectors there. With one nearby system
   it is the ``g``-subspace of ``H`` nearest to it (error ``O(ε)``). A system that does not
   change with the pose (a spherical wrist's rotations about its centre) is recovered exactly.
2. :func:`quotient_representatives` chooses, per gained freedom, the simplest representative:

   a. **translations** first: the couples of ``H`` (Euclidean) orthogonal to the couples of
      ``G``, as many as ``dim(H ∩ couples) − dim(G ∩ couples)``. Any couple of ``H`` outside
      ``G`` represents a gained class; these are independent modulo ``G``.
   b. then one **rotation** per remaining freedom: its direction ``e`` is a unit vector of the
      directions of ``H`` orthogonal to those of ``G`` and of the chosen couples (axis-aligned
      where possible: :func:`urdfscrew.screws.interpretation.nice_directions`). The members of ``H``
      with direction ``e`` differ by couples of ``H``; among them, the line (zero pitch) whose
      axis passes nearest a reference point: the common point of the lines of ``H`` when there
      is one (the centre of a spherical motion, the meeting point of a CS pencil), else the
      centre of the normalised frame.
   c. where no member with direction ``e`` is a line, the line ``m + g`` (``g`` in ``G``) of
      the class nearest to it on the pitch quadric, else that member itself (a screw).

Directions, couples, lines and the reference point move with the mechanism under rigid motions
and do not depend on the length unit, so the choice does not either.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..linalg.lapack_svd import svd as lapack_svd
from .interpretation import common_point, nice_directions
from .screw import Screw
from .systems import ScrewSystem

#: Geometric rank decisions on unit direction sets (angles, not singular values of data).
_ANGLE_TOL = 1e-6


#: Richardson weights of the projectors at ``ε, ε/2, ε/4`` (by how many are known): the
#: combination cancels the terms of order ``ε`` (two) and ``ε²`` (three).
RICHARDSON = {1: (1.0,), 2: (-1.0, 2.0), 3: (1.0 / 3.0, -2.0, 8.0 / 3.0)}


def limit_subsystem(here: ScrewSystem, order: int, nearby: Sequence[ScrewSystem]
                    ) -> ScrewSystem:
    """The ``order``-subsystem of ``here`` that nearby systems converge to (module docstring).

    Args:
        here: the system at the singular configuration (it contains the limit).
        order: the order of the limit (the generic order).
        nearby: 1 to 3 systems ``ε``, ``ε/2``, ``ε/4`` away along one direction.
    """
    h = here.normalised_basis
    if order <= 0 or h.shape[0] == 0 or not nearby:
        return ScrewSystem.from_normalised_rows(np.zeros((0, 6)), here.scale, here.tol)
    if order >= h.shape[0]:
        return here

    def projector(s: ScrewSystem) -> np.ndarray:
        n = s.rescaled(here.scale).normalised_basis
        return n.T @ n

    weights = RICHARDSON[min(3, len(nearby))]
    p = sum(wt * projector(s) for wt, s in zip(weights, nearby[:3], strict=False))
    w, v = np.linalg.eigh(h @ p @ h.T)
    top = v[:, np.argsort(w)[::-1][:order]]
    return ScrewSystem.from_normalised_rows(top.T @ h, here.scale, here.tol)


def snap_couples(limit: ScrewSystem, here: ScrewSystem, tol: float) -> ScrewSystem:
    """``limit`` with each member that is a couple to within ``tol`` made a couple of ``here``.

    A limit extrapolated from nearby systems is known only to about ``√tol`` of the rank
    tolerance (the nearby systems are ill-conditioned so close to a singularity): a translation
    of the limit (a parallelogram's coupler translating) comes out with a direction part of
    that size, and read literally it is a rotation about a line ``1 / direction`` lengths away.
    The members of ``limit`` whose direction part is at most ``tol`` (unit rows, normalised
    frame) are replaced by their projections on the couples of ``here`` (``here`` contains the
    limit; its couples are decided at its own tolerance); the other members are kept.

    Args:
        limit: the limit system, a subsystem of ``here`` up to its error.
        here: the system at the singular configuration.
        tol: the accuracy of the limit (relative, unit rows in the normalised frame).

    Returns:
        The snapped system (``limit`` itself when nothing is snapped).
    """
    lim = limit.rescaled(here.scale).normalised_basis
    h = here.normalised_basis
    if lim.shape[0] == 0 or h.shape[0] == 0:
        return limit
    hu, hs, _ = lapack_svd(h[:, :3], full_matrices=True)
    hs = np.concatenate([hs, np.zeros(h.shape[0] - hs.size)])
    couples = hu[:, hs <= here.direction_threshold].T @ h
    if couples.shape[0] == 0:
        return limit
    couples[:, :3] = 0.0
    _, _, cv = lapack_svd(couples, full_matrices=False)
    lu, ls, _ = lapack_svd(lim[:, :3], full_matrices=True)
    ls = np.concatenate([ls, np.zeros(lim.shape[0] - ls.size)])
    near = ls <= tol
    if not near.any():
        return limit
    snapped = (lu[:, near].T @ lim @ cv.T) @ cv
    rows = np.vstack([lu[:, ~near].T @ lim, snapped])
    return ScrewSystem.from_normalised_rows(rows, here.scale, limit.tol)


def _couple_directions(system: ScrewSystem) -> np.ndarray:
    """Shape (t, 3): orthonormal directions of ``system ∩ couples`` (world frame)."""
    dirs = [b.vector[3:] for b, k in zip(system.interpretable_basis(), system.kinds(),
                                          strict=True) if k == "couple"]
    if not dirs:
        return np.zeros((0, 3))
    _, _, vt = lapack_svd(np.array(dirs))
    return vt[: len(dirs)]


def _direction_space(system: ScrewSystem) -> np.ndarray:
    """Shape (r, 3): orthonormal basis of the directions ``s`` of the members of ``system``."""
    if system.order == 0:
        return np.zeros((0, 3))
    _, _, vt = lapack_svd(system.normalised_basis[:, :3])
    return vt[: system.rotations]


def _complement(space: np.ndarray, sub: np.ndarray, count: int) -> np.ndarray:
    """``count`` orthonormal directions of ``space`` (rows) orthogonal to ``sub`` (rows)."""
    if count <= 0 or space.shape[0] == 0:
        return np.zeros((0, 3))
    rest = space - (space @ sub.T) @ sub if sub.shape[0] else space
    _, sv, vt = lapack_svd(rest)
    keep = min(count, int(np.sum(sv > _ANGLE_TOL)))
    return nice_directions(vt[:keep]) if keep else np.zeros((0, 3))


def reference_point(here: ScrewSystem) -> np.ndarray:
    """The common point of the lines of ``here`` (world), else its frame's centre."""
    basis, kinds = here.interpretable_basis(), here.kinds()
    scale = here.scale
    rows = scale.normalise(np.array([b.vector for b in basis]).reshape(-1, 6))
    is_couple = np.array([k == "couple" for k in kinds], dtype=bool)
    cdirs = rows[is_couple][:, 3:]
    if cdirs.shape[0]:
        cdirs = cdirs / np.linalg.norm(cdirs, axis=1)[:, None]
    p = common_point(rows[~is_couple], cdirs, here.tol)
    c = np.asarray(scale.centre, dtype=float)
    return c if p is None else p * scale.length + c


def _member_with_direction(here: ScrewSystem, e: np.ndarray) -> np.ndarray:
    """A member of ``here`` with direction ``e`` (world ray coordinates)."""
    h = here.normalised_basis
    a, *_ = np.linalg.lstsq(h[:, :3].T, e, rcond=None)
    return here.scale.denormalise((a @ h)[None, :])[0]


def _nearest_line(x: np.ndarray, couples: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, bool]:
    """``x + c`` (``c`` a couple of ``couples``) of zero pitch with its axis nearest ``ref``.

    Returns (screw, is_line): without a couple that changes the pitch, the member nearest
    ``ref`` and False unless ``x`` is already a line.
    """
    e, y = x[:3] / np.linalg.norm(x[:3]), x[3:] / np.linalg.norm(x[:3])
    y = y - np.cross(ref, e)  # moment about ref: the axis distance is |y| for a line
    ce = couples @ e if couples.shape[0] else np.zeros(0)
    if ce.size and float(ce @ ce) > _ANGLE_TOL**2:
        lam = (float(e @ y) - float(ce @ (couples @ y))) / float(ce @ ce)
        b = -(couples @ y) - lam * ce
        y = y + b @ couples
        ok = True
    else:
        if couples.shape[0]:
            y = y - (couples @ y) @ couples
        ok = abs(float(e @ y)) <= _ANGLE_TOL * max(1.0, float(np.linalg.norm(y)))
    if ok:
        y = y - e * float(e @ y)
    return np.concatenate([e, y + np.cross(ref, e)]), ok


def _line_in_class(x: np.ndarray, sub: ScrewSystem) -> np.ndarray | None:
    """A line ``x + g`` (``g`` in ``sub``) with the smallest coefficient, or None."""
    if sub.order == 0:
        return None
    scale = sub.scale
    xn = scale.normalise(x[None, :])[0]
    xn = xn / np.linalg.norm(xn)
    g = sub.normalised_basis

    def form(u: np.ndarray, v: np.ndarray) -> float:
        return 0.5 * float(u[:3] @ v[3:] + v[:3] @ u[3:])

    qg = np.array([[form(a, b) for b in g] for a in g])
    _, vecs = np.linalg.eigh(qg)
    best: tuple[float, np.ndarray] | None = None
    for d in (vecs.T @ g):
        a2, a1, a0 = form(d, d), form(xn, d), form(xn, xn)
        if abs(a2) < 1e-14:
            roots = [] if abs(a1) < 1e-14 else [-a0 / (2.0 * a1)]
        else:
            disc = a1 * a1 - a2 * a0
            roots = [] if disc < 0 else [(-a1 + sgn * np.sqrt(disc)) / a2 for sgn in (1, -1)]
        for beta in roots:
            v = xn + beta * d
            if np.linalg.norm(v[:3]) > _ANGLE_TOL and (best is None or abs(beta) < best[0]):
                best = (abs(beta), v)
    return None if best is None else scale.denormalise(best[1][None, :])[0]


def quotient_representatives(here: ScrewSystem, sub: ScrewSystem | None) -> tuple[Screw, ...]:
    """One simplest screw per freedom of ``here`` outside ``sub`` (module docstring).

    Args:
        here: the larger system (platform motion at a CS, locked motion at a DKS).
        sub: the generic or allowed system, contained in ``here`` (see :func:`limit_subsystem`);
            None or the zero system: every freedom of ``here`` (its interpretable basis).

    Returns:
        ``here.order − sub.order`` unit screws (|s| = 1, or |s0| = 1 for a couple).
    """
    if sub is None or sub.order == 0:
        return here.interpretable_basis()
    k = here.order - sub.order
    if k <= 0:
        return ()
    sub = sub.rescaled(here.scale)
    ch, cs = _couple_directions(here), _couple_directions(sub)
    gained = _complement(ch, cs, min(k, ch.shape[0] - cs.shape[0]))
    out = [Screw(np.zeros(3), d) for d in gained]
    rest = k - len(out)
    if rest <= 0:
        return tuple(out)
    wider = sub
    if gained.shape[0]:
        wider = sub.union(ScrewSystem(np.hstack([np.zeros_like(gained), gained]),
                                      tol=here.tol, scale=here.scale))
    dirs = _complement(_direction_space(here), _direction_space(wider), rest)
    ref = reference_point(here)
    for e in dirs:
        x, is_line = _nearest_line(_member_with_direction(here, e), ch, ref)
        if not is_line:
            x = _line_in_class(x, wider)
            if x is None:
                x, _ = _nearest_line(_member_with_direction(here, e), ch, ref)
        s, s0 = x[:3], x[3:]
        n = float(np.linalg.norm(s))
        out.append(Screw(s / n, s0 / n))
    return tuple(out)
