"""Joint centres of N configurations at once: the rules of :mod:`urdfscrew.screws.decision_frame`.

:meth:`urdfscrew.mechanism.mechanism.Mechanism.joint_centres` per configuration, vectorised over
the batch from the gathered world screw rows (:meth:`urdfscrew.batch.plan.BatchPlan.gather`):
a spherical or universal loop joint's centre (the point its lines meet, least squares: the
frame origin its rows are written through), an axis where it meets its neighbours' axes, else
nearest the other centres of its limb, else nearest its limb's axes, else nearest ``c``. Every
per-configuration decision (two axes meet or not, which case applies) is taken per
configuration, as a mask. Which rows are lines is the joint's type, the same in every
configuration; a configuration where it is not (a zero row) is reported in ``irregular``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..mechanism.pairs import centre_structure
from ..screws.decision_frame import MEET_ANGLE, MEET_DISTANCE, axes
from ..screws.screw import cross


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _lines_point(u: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Shape (N, 3): the point nearest the lines (N, k, 3) ``(u, f)`` (least squares)."""
    eye = np.eye(3)
    a = np.einsum("nk,ij->nij", np.ones(u.shape[:2]), eye) - np.einsum("nki,nkj->nij", u, u)
    b = (f - u * _dot(u, f)[..., None]).sum(axis=1)
    # A⁻¹ b by the adjugate (A symmetric, well conditioned: lines not all parallel)
    c0, c1, c2 = a[:, :, 0], a[:, :, 1], a[:, :, 2]
    adj = np.stack([cross(c1, c2), cross(c2, c0), cross(c0, c1)], axis=1)
    return np.einsum("nij,nj->ni", adj, b) / _dot(c0, cross(c1, c2))[:, None]


def _step_one(i, located, axis, lines, adjacent, n, length):
    """An edge's centre from its type or where its axis meets its neighbours' (or None)."""
    if located[i]:
        return _lines_point(*lines[i]), np.ones(n, bool)
    if not axis[i]:
        return None
    u, f = lines[i][0][:, 0], lines[i][1][:, 0]
    total, count = np.zeros(n), np.zeros(n)
    for j in adjacent[i]:
        for r in range(lines[j][0].shape[1]):
            ou, of = lines[j][0][:, r], lines[j][1][:, r]
            cr = cross(u, ou)
            sin = np.linalg.norm(cr, axis=-1)
            d = of - f
            safe = np.where(sin > MEET_ANGLE, sin, 1.0)
            ok = (sin > MEET_ANGLE) & (np.abs(_dot(d, cr)) / safe <= MEET_DISTANCE * length)
            total += np.where(ok, _dot(cross(d, ou), cr) / safe**2, 0.0)
            count += ok
    t = np.divide(total, count, out=np.zeros(n), where=count > 0)
    return f + t[:, None] * u, count > 0


def joint_centres_batch(mech, edge_rows: Sequence[slice], rows: np.ndarray, centres: np.ndarray,
                        wanted: Sequence[int]) -> tuple[dict[int, np.ndarray | None], np.ndarray]:
    """The centres of edges ``wanted`` at N configurations (module docstring).

    Args:
        mech: the mechanism; edge_rows: per graph edge, its rows in ``rows``.
        rows: shape (N, rows, 6), world joint screws; centres: shape (N, 3), the decision
            centres ``c`` (length units).
        wanted: the graph edges whose centres are returned.

    Returns:
        ({edge: shape (N, 3) world centre, or None for a joint without one}, irregular (N,):
        configurations where a joint's rows are not of its type's kind, to be done one by one).
    """
    n = rows.shape[0]
    length = mech.length
    n_tree = mech.model.njoints - 1
    u_all, f_all, _, line_all = axes(rows)
    irregular = np.any(line_all != line_all[:1], axis=1)
    keep = line_all[0]
    lines = [(u_all[:, sl][:, keep[sl]], f_all[:, sl][:, keep[sl]]) for sl in edge_rows]
    located = [False] * n_tree + [lj.type in ("spherical", "universal") for lj in mech.loop_joints]
    has_axis = [True] * n_tree + [lj.type in ("revolute", "continuous", "cylindrical")
                                  for lj in mech.loop_joints]
    groups, adjacent = centre_structure(mech)
    axis = [ax and not loc and lines[i][0].shape[1] > 0
            for i, (ax, loc) in enumerate(zip(has_axis, located, strict=True))]
    memo: dict[int, tuple[np.ndarray, np.ndarray] | None] = {}

    def known(i: int) -> tuple[np.ndarray, np.ndarray] | None:
        """Step 1 of edge ``i``: (point (N, 3), defined (N,)), or None (no such point)."""
        if i not in memo:
            memo[i] = _step_one(i, located, axis, lines, adjacent, n, length)
        return memo[i]

    out: dict[int, np.ndarray | None] = {}
    for i in wanted:
        if located[i]:
            out[i] = known(i)[0]
            continue
        if not axis[i]:
            out[i] = None
            continue
        point, done = known(i)
        if done.all():
            out[i] = point
            continue
        u, f = lines[i][0][:, 0], lines[i][1][:, 0]
        others = [j for j in groups[i] if j != i]
        # 2a. nearest the centres of step 1 among the limb's other joints
        total, count = np.zeros(n), np.zeros(n)
        for j in others:
            kj = known(j)
            if kj is not None:
                total += np.where(kj[1], _dot(u, kj[0] - f), 0.0)
                count += kj[1]
        near = f + np.divide(total, count, out=np.zeros(n), where=count > 0)[:, None] * u
        # 2b. nearest the other axes of the limb, else nearest c
        num, den = np.zeros(n), np.zeros(n)
        for j in others:
            for r in range(lines[j][0].shape[1]):
                ou, of = lines[j][0][:, r], lines[j][1][:, r]
                sin2 = np.sum(cross(u, ou) ** 2, axis=-1)
                skew = sin2 > MEET_ANGLE**2
                pu = u - ou * _dot(ou, u)[:, None]
                num += np.where(skew, _dot(pu, of - f), 0.0)
                den += np.where(skew, sin2, 0.0)
        axes_pt = f + np.divide(num, den, out=np.zeros(n), where=den > 0)[:, None] * u
        centre_pt = f + _dot(u, centres - f)[:, None] * u
        fallback = np.where((den > 0)[:, None], axes_pt, centre_pt)
        out[i] = np.where(done[:, None], point,
                          np.where((count > 0)[:, None], near, fallback))
    return out, irregular
