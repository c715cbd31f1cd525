"""The normalised frame of a mechanism's rank decisions, and its joint centres, from its axes.

Where a URDF puts a revolute joint's frame along the joint's own axis is a matter of writing:
moving it (and the child link's contents back) gives the same mechanism. So nothing here is
taken from joint-frame origins. A mechanism's joint screws are **lines** (revolute axes, the
lines of revolute, cylindrical, universal and spherical loop joints) and **couples** (prismatic
joints: a direction, no location); a line's unit direction ``u`` and any point ``f`` of it are
all that count. Besides the lines, a mechanism fixes a few **points** F: the centres of its
spherical and universal loop joints (their type fixes the point) and the centres of mass of
its bodies with positive mass (physical: drawing frames elsewhere does not move them).

- **Centre** ``c`` (at every configuration): the point nearest all joint axes in the
  least-squares sense, ``Σ_i (I − u_i u_iᵀ)(c − f_i) = 0``. Along directions where that does not
  determine ``c`` (eigenvalues of ``Σ_i (I − u_i u_iᵀ)`` below 1e-9 of the largest: the common
  direction of parallel axes, every direction when there is no axis) ``c`` takes the component
  of the *anchor*: the mean of F, or the base frame's origin when F is empty. Moments of the
  joint screws about ``c`` do not depend on that component (it is along their directions).
- **Length** ``L`` (at the reference configuration): the larger of the RMS distance from ``c``
  to the axes and the RMS pitch. When the axes all pass through ``c`` (a spherical mechanism:
  spread at most 1e-9 of the largest coordinate in the data, i.e. round-off), the normalised
  rows of lines through ``c`` and the unit rows of couples do not depend on ``L``, so no order
  or index does; ``L`` then only sets tolerances (assembly, the finite-motion step), and is the
  RMS distance of F from ``c``; when F holds no point away from ``c`` either, the RMS distance
  of the joint-frame origins from ``c`` (the only case where how frames are drawn matters, and
  then to tolerances only); else 1 model unit.
- **Joint centres** (the points elimination screws go through, and where joints are drawn):
  (1) a spherical or universal loop joint's frame origin (the type fixes it); for a joint with
  an axis (revolute, continuous, cylindrical), the point of its axis where it meets the axes of
  the joints next to it (sharing a body, so that meeting is a property of that body, not of the
  configuration; an S or U joint written as concurrent revolutes gives its centre; the mean of
  those points where several). (2) Any other joint with an axis: the point of its axis nearest
  the centres (1) of the other joints of its limb (least squares), else nearest the other axes
  of its limb, else (all of them parallel to it) nearest ``c``. A revolute loop joint's frame
  origin is not used (its type fixes the line, not a point on it). A prismatic or planar joint
  has no centre (None).

All of these move with the mechanism under rigid motions, scale with the length unit and do not
change when a revolute joint's frame slides along its axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .screw import cross as cross3

#: Relative threshold of "not determined" directions and of round-off spreads.
DEGENERATE = 1e-9

#: Two axes meet when they are not parallel (sine of the angle above this) ...
MEET_ANGLE = 1e-6
#: ... and their distance is below this fraction of ``L``.
MEET_DISTANCE = 1e-9


def axes(rows: np.ndarray, pitches: bool = True
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, np.ndarray]:
    """The axes of screw rows ``(..., k, 6)``.

    Returns:
        (u, f, pitch, is_line): unit directions and feet (points nearest the frame origin),
        shape (..., k, 3); pitches (None without ``pitches``) and the mask of rows with a
        direction, shape (..., k). Couples (and zero rows) have ``is_line`` False and zeros
        elsewhere. Each row's values do not depend on the leading shape.
    """
    s, s0 = rows[..., :3], rows[..., 3:]
    ns2 = np.einsum("...i,...i->...", s, s)
    nm2 = np.einsum("...i,...i->...", s0, s0)
    is_line = (ns2 > 1e-24 * nm2) & (ns2 > 0)
    safe = np.where(is_line, ns2, 1.0)
    u = s / np.sqrt(safe)[..., None] * is_line[..., None]
    f = cross3(s, s0) / safe[..., None] * is_line[..., None]
    if not pitches:
        return u, f, None, is_line
    pitch = np.einsum("...i,...i->...", s, s0) / safe * is_line
    return u, f, pitch, is_line


def anchor_point(fixed: np.ndarray, base: np.ndarray) -> np.ndarray:
    """The anchor (3,): the mean of the fixed points (m, 3), or ``base`` when there are none."""
    return fixed.mean(axis=0) if fixed.shape[0] else np.asarray(base, dtype=float)


def decision_centres(rows: np.ndarray, anchors: np.ndarray, lines: tuple | None = None
                     ) -> np.ndarray:
    """Centres ``c`` (N, 3) of joint screw rows (N, k, 6), with anchors (N, 3) (module doc).

    ``lines``: the rows' :func:`axes` when known (``pitches`` not needed).
    """
    u, f, _, is_line = axes(rows, pitches=False) if lines is None else lines  # 0 off lines
    # a = Σ_lines (I − u uᵀ), b = Σ_lines (I − u uᵀ) f, without the (N, k, 3, 3) stack
    a = is_line.sum(axis=1)[:, None, None] * np.eye(3) - np.einsum("nki,nkj->nij", u, u)
    b = f.sum(axis=1) - np.einsum("nki,nk->ni", u, np.einsum("nkj,nkj->nk", u, f))
    w, v = np.linalg.eigh(a)
    top = w[:, -1:]
    keep = (w > DEGENERATE * top) & (top > 0)
    inv = np.divide(1.0, w, out=np.zeros_like(w), where=keep)
    rhs = b - np.einsum("nij,nj->ni", a, anchors)
    step = np.einsum("nij,nj,nj->ni", v, inv, np.einsum("nji,nj->ni", v, rhs))
    return anchors + step


def axis_spread(rows: np.ndarray, centre: np.ndarray) -> tuple[float, float]:
    """(RMS distance from ``centre`` to the axes of rows (k, 6), RMS pitch); 0 without axes."""
    u, f, pitch, is_line = axes(rows)
    if not np.any(is_line):
        return 0.0, 0.0
    u, f, pitch = u[is_line], f[is_line], pitch[is_line]
    off = centre[None, :] - f
    dist = off - u * np.einsum("ki,ki->k", off, u)[:, None]
    return (float(np.sqrt(np.mean(np.sum(dist**2, axis=1)))),
            float(np.sqrt(np.mean(pitch**2))))


def characteristic_length(rows: np.ndarray, fixed: np.ndarray, origins: np.ndarray,
                          centre: np.ndarray, round_off: float = DEGENERATE) -> float:
    """``L`` of joint screw rows (k, 6) with centre ``c`` (module docstring).

    Args:
        rows: the joint screws at the reference configuration.
        fixed: the mechanism's fixed points (m, 3).
        origins: joint-frame origins (n, 3), for the last fallback and the round-off scale.
        centre: ``c`` at that configuration.
        round_off: spreads up to this fraction of the largest coordinate are round-off (the
            axes concurrent): :data:`DEGENERATE`, or a file's precision for a file whose
            closures are accepted at it (:mod:`urdfscrew.closure.mounting`).
    """
    _, f, _, _ = axes(rows)
    coords = [np.abs(centre).max(initial=0.0), np.abs(f).max(initial=0.0),
              np.abs(fixed).max(initial=0.0), np.abs(origins).max(initial=0.0)]
    floor = max(DEGENERATE, round_off) * max(coords)
    spread, pitch = axis_spread(rows, centre)
    for value in (max(spread, pitch), _rms_distance(fixed, centre),
                  _rms_distance(origins, centre)):
        if value > floor and value > 0:
            return value
    return 1.0


def _rms_distance(points: np.ndarray, centre: np.ndarray) -> float:
    if points.shape[0] == 0:
        return 0.0
    return float(np.sqrt(np.mean(np.sum((points - centre[None, :]) ** 2, axis=1))))


def joint_centres(edge_rows: Sequence[np.ndarray], points: Sequence[np.ndarray | None],
                  has_axis: Sequence[bool], groups: Sequence[Sequence[int]],
                  adjacent: Sequence[Sequence[int]], centre: np.ndarray,
                  length: float, lines: tuple | None = None) -> list[np.ndarray | None]:
    """Per edge, its centre (module docstring), or None for a joint without one.

    Args:
        edge_rows: per edge, its screws (d, 6).
        points: per edge, the point its type fixes (spherical, universal), else None.
        has_axis: per edge, True when its centre lies on its (first) line row.
        groups: per edge, the edges that make up "its limb".
        adjacent: per edge, the edges of its group next to it (sharing a body): their axes
            and its own are fixed in that body, so whether they meet does not depend on q.
        centre: ``c``.
        length: ``L``.
        lines: the :func:`axes` of the edges' rows stacked, when known.
    """
    # the axes of every edge's rows in one pass (row by row: the same values), split per edge;
    # then each edge's few 3-vectors in Python floats (the same products, sums in order)
    blocks = [np.asarray(rows, dtype=float).reshape(-1, 6) for rows in edge_rows]
    u_all, f_all, _, line_all = (axes(np.concatenate([np.zeros((0, 6)), *blocks]), False)
                                 if lines is None else lines)
    u_list, f_list, is_line = u_all.tolist(), f_all.tolist(), line_all.tolist()
    lines = []
    start = 0
    for rows in blocks:
        stop = start + rows.shape[0]
        lines.append([(u_list[k], f_list[k]) for k in range(start, stop) if is_line[k]])
        start = stop
    axis = [axial and pt is None and len(lines[i]) > 0
            for i, (pt, axial) in enumerate(zip(points, has_axis, strict=True))]
    # 1. points fixed by the joint type, and where an axis meets its neighbours' axes
    known: list[list[float] | None] = [
        None if pt is None else np.asarray(pt, dtype=float).reshape(3).tolist() for pt in points]
    for i in range(len(points)):
        if axis[i]:
            u, f = lines[i][0]
            t = [_meeting(u, f, ou, of, length) for j in adjacent[i] if j != i
                 for ou, of in lines[j]]
            t = [x for x in t if x is not None]
            if t:
                known[i] = _along(f, u, _mean(t))
    # 2. the others: nearest the centres of step 1 in the limb, else its axes, else c
    out: list[np.ndarray | None] = [None if k is None else np.array(k) for k in known]
    for i in range(len(points)):
        if not axis[i] or known[i] is not None:
            continue
        u, f = lines[i][0]
        others = [j for j in groups[i] if j != i]
        pts = [known[j] for j in others if known[j] is not None]
        if pts:
            out[i] = np.array(_along(f, u, _mean([
                u[0] * (p[0] - f[0]) + u[1] * (p[1] - f[1]) + u[2] * (p[2] - f[2])
                for p in pts])))
            continue
        ou = np.array([a for j in others for a, _ in lines[j]]).reshape(-1, 3)
        of = np.array([b for j in others for _, b in lines[j]]).reshape(-1, 3)
        out[i] = _nearest_on_axis(np.array(u), np.array(f), ou, of, centre)
    return out


def _mean(values: list[float]) -> float:
    """The mean of a few floats, summed in order (as NumPy's mean of fewer than 8)."""
    total = 0.0
    for v in values:
        total += v
    return total / len(values)


def _along(f: list[float], u: list[float], t: float) -> list[float]:
    """``f + t u`` of 3-vectors (floats)."""
    return [f[0] + t * u[0], f[1] + t * u[1], f[2] + t * u[2]]


def _meeting(u: list[float], f: list[float], ou: list[float], of: list[float],
             length: float) -> float | None:
    """The parameter ``t`` of the point ``f + t u`` where the two axes meet, or None.

    3-vectors as lists of floats.
    """
    c0 = u[1] * ou[2] - u[2] * ou[1]
    c1 = u[2] * ou[0] - u[0] * ou[2]
    c2 = u[0] * ou[1] - u[1] * ou[0]
    sin = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
    if sin <= MEET_ANGLE:
        return None
    d0, d1, d2 = of[0] - f[0], of[1] - f[1], of[2] - f[2]
    if abs(d0 * c0 + d1 * c1 + d2 * c2) / sin > MEET_DISTANCE * length:
        return None
    e0 = d1 * ou[2] - d2 * ou[1]
    e1 = d2 * ou[0] - d0 * ou[2]
    e2 = d0 * ou[1] - d1 * ou[0]
    return (e0 * c0 + e1 * c1 + e2 * c2) / sin**2


def _nearest_on_axis(u: np.ndarray, f: np.ndarray, ou: np.ndarray, of: np.ndarray,
                     centre: np.ndarray) -> np.ndarray:
    """The point of the axis (u, f) nearest the axes (ou, of) (least squares).

    Axes parallel to it do not count; without any other, the point nearest ``centre``.
    """
    sin2 = np.sum(cross3(u[None, :], ou) ** 2, axis=1)
    skew = sin2 > MEET_ANGLE**2
    if not np.any(skew):
        return f + float(u @ (centre - f)) * u
    # Σ uᵀ P_k (f + t u − f_k) = 0, P_k = I − u_k u_kᵀ
    pu = u[None, :] - ou[skew] * (ou[skew] @ u)[:, None]
    d = of[skew] - f[None, :]
    return f + float(np.sum(np.einsum("ki,ki->k", pu, d)) / np.sum(sin2[skew])) * u
