"""The transmission indices of one configuration with its actuators' arrays stacked.

:func:`urdfscrew.analysis.transmission.transmission` works actuator by actuator and screw by
screw: for the 3-RPS some forty cross products, eighty norms, six SVDs of 5 x 3 and 4 x 3
velocity matrices and eighteen power coefficients, each a few NumPy calls on 3-vectors, where
the calls, not the arithmetic, are the cost. :func:`stacked_transmission` computes the same
quantities with the actuators (and the limbs' constraints) stacked along a first axis:

- the velocities of each limb's full and locked bases at the wrench's output point, and their
  spans (:func:`~urdfscrew.analysis.transmission.transmission_wrench`), one SVD call per
  stack (NumPy's batched SVD decomposes each matrix by the same LAPACK call as one at a time:
  the same bits), the force direction by the closed form of
  :func:`~urdfscrew.analysis.transmission.transmission_wrench`'s one-dimension-less case (the
  same cross products); an actuator outside that case (a couple, no force found) is done by
  :func:`~urdfscrew.analysis.transmission.transmission_wrench` itself;
- the points of the wrenches' (and constraints') axes nearest the reference points, and every
  power coefficient (:func:`power_coefficients`, the rule of
  :func:`~urdfscrew.analysis.transmission.power_coefficient` on rows at once: the same
  comparisons, products summed in another order, so equal to round-off).

It applies where every actuator's limb transmits in the plain way: the limb is not
kinematically redundant, the actuator has an elimination screw, the limb has an output point,
the bases of the limbs have the same shapes (to stack), and every wrench and order-one
constraint is a line (a point on its axis); else None, and the actuator-by-actuator path runs.
The output and restricted twists come from
:func:`~urdfscrew.analysis.transmission.restricted_twists` where it decides; where it does
not, the actuator-by-actuator path runs too. The result is that path's to round-off (the same
decisions; tests/analysis/test_transmission_stacked.py).
"""

from __future__ import annotations

import math

import numpy as np

from ..batch.redundant_limbs import redundant_limbs
from ..linalg.lapack_svd import svd as lapack_svd
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws.screw import KIND_TOL, Screw, cross, line
from . import transmission as one_by_one
from .actuation import Actuation, locked_limb_motion
from .mobility import MobilityResult
from .transmission import (
    SPAN_TOL,
    Transmission,
    application_points,
    restricted_twists,
    transmission_result,
    transmission_wrench,
    undefined_transmission,
)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _power(wrench: list[float], twist: list[float], point: list[float],
           length: float) -> float:
    """:func:`~urdfscrew.analysis.transmission.power_coefficient` in Python floats."""
    f0, f1, f2, m0, m1, m2 = wrench
    w0, w1, w2, v0, v1, v2 = twist
    power = abs(f0 * v0 + f1 * v1 + f2 * v2 + (m0 * w0 + m1 * w1 + m2 * w2))
    nf = math.sqrt(f0 * f0 + f1 * f1 + f2 * f2)
    nm = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
    nw = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    if nf <= 1e-12 * nm / length:
        top = nm * nw
        scale = nm * (nw + math.sqrt(v0 * v0 + v1 * v1 + v2 * v2) / length)
    else:
        p0, p1, p2 = point
        h = (f0 * m0 + f1 * m1 + f2 * m2) / nf ** 2
        x0 = v0 + (w1 * p2 - w2 * p1) + h * w0
        x1 = v1 + (w2 * p0 - w0 * p2) + h * w1
        x2 = v2 + (w0 * p1 - w1 * p0) + h * w2
        nvp = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
        top = nf * nvp
        scale = nf * (nvp + nw * length)
    if top <= 1e-12 * scale or top == 0.0:
        return 0.0
    return min(1.0, power / top)


def power_coefficients(wrenches: np.ndarray, twists: np.ndarray, points: list,
                       length: float) -> list[float]:
    """:func:`~urdfscrew.analysis.transmission.power_coefficient` of rows (k, 6), (k, 6).

    Args:
        wrenches, twists: shape (k, 6), world frame; points: per wrench its application point
            (3 floats; every wrench here has one).
        length: the characteristic length.

    Returns:
        The k normalised powers: the scalar rule's comparisons on the same products, in
        Python floats (3-vectors cost less so than as arrays), summed in their order (equal
        to round-off to NumPy's dot products).
    """
    return [_power(w, t, p, length) for w, t, p in zip(wrenches.tolist(), twists.tolist(),
                                                       points, strict=True)]


def nearest_points(rows: np.ndarray, refs: list) -> list | None:
    """Per row (k, 6), the point of its axis nearest its ``refs`` entry; None for a couple.

    :meth:`~urdfscrew.screws.screw.Screw.point_nearest` of each row (its kind decided by
    :meth:`~urdfscrew.screws.screw.Screw.classify`'s defaults), in Python floats: a list of
    k lists of 3 floats.
    """
    out = []
    for (s0, s1, s2, m0, m1, m2), (r0, r1, r2) in zip(rows.tolist(), refs, strict=True):
        ss = s0 * s0 + s1 * s1 + s2 * s2
        ns, nm = math.sqrt(ss), math.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
        if ns <= KIND_TOL * nm:
            return None
        a0, a1, a2 = (s1 * m2 - s2 * m1) / ss, (s2 * m0 - s0 * m2) / ss, (s0 * m1 - s1 * m0) / ss
        d0, d1, d2 = s0 / ns, s1 / ns, s2 / ns
        t = (r0 - a0) * d0 + (r1 - a1) * d1 + (r2 - a2) * d2
        out.append([a0 + d0 * t, a1 + d1 * t, a2 + d2 * t])
    return out


def _spans(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`~urdfscrew.analysis.transmission._span` of a stack (n, k, 3): (vt, ranks)."""
    _, sv, vt = lapack_svd(rows, full_matrices=False)
    top = sv[:, 0]
    rank = np.where(top > 0.0, np.sum(sv > SPAN_TOL * np.maximum(1.0, top)[:, None], axis=1), 0)
    return vt, rank


def _force(b: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The closed form of ``transmission._orthogonal_in`` (spans b, q of the same rows)."""
    d = cross(q[0], q[1]) if q.shape[0] == 2 else cross(cross(b[0], b[1]), q[0])
    d = d / float(np.sqrt(d @ d))
    return d if d[int(np.argmax(np.abs(d)))] > 0 else -d


def transmission(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                 act: Actuation, generic_constraint_order: int | None, tol: float,
                 freedoms: np.ndarray | None = None) -> Transmission:
    """:func:`~urdfscrew.analysis.transmission.transmission` (its arguments).

    Stacked where :func:`stacked_transmission` applies, else actuator by actuator.
    """
    undefined, immobile = undefined_transmission(mech, state, mobility, act, tol, freedoms)
    if undefined is not None:
        return undefined
    out = stacked_transmission(mech, state, mobility, act, generic_constraint_order, tol,
                               immobile)
    if out is not None:
        return out
    return one_by_one.transmission(mech, state, mobility, act, generic_constraint_order, tol,
                                   freedoms)


def stacked_transmission(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                         act: Actuation, generic_constraint_order: int | None, tol: float,
                         immobile: tuple[str, ...]) -> Transmission | None:
    """:func:`~urdfscrew.analysis.transmission.transmission` where it applies (module doc).

    Args:
        as :func:`~urdfscrew.analysis.transmission.transmission`; ``immobile`` its immobile
        actuators (the platform moving, not every actuator immobile).

    Returns:
        The transmission, or None where this path does not apply.
    """
    na = len(act.actuators)
    if na == 0 or any(se is None for se in act.elimination_screws):
        return None
    limb_no = {lb.name: k for k, lb in enumerate(mech.limbs)}
    ks = [limb_no[name] for name in act.limbs]
    red = redundant_limbs(mech)
    if any(red[k] for k in ks):
        return None
    scale = mech.scale(state)
    L = mech.length
    c = np.asarray(scale.centre)
    outs, ins, fulls, lockeds = [], [], [], []
    for a, k in zip(act.actuators, ks, strict=True):
        lb = mech.limbs[k]
        ia = next(i for i in lb.edges if mech.graph.edges[i].name == a)
        p_out, p_in = application_points(mech, state, lb.edges, ia)
        if p_out is None:
            return None
        outs.append(p_out)
        ins.append(p_in)
        fulls.append(mobility.limbs[k].motion.rescaled(scale))
        lockeds.append(locked_limb_motion(mech, state, lb, a, tol).rescaled(scale))
    if (len({s.order for s in fulls}) != 1 or len({s.order for s in lockeds}) != 1
            or fulls[0].order == 0 or lockeds[0].order == 0):
        return None
    p_out = np.array(outs)
    rel = (p_out - c)[:, None, :]
    vel = []
    for systems in (fulls, lockeds):
        rows = np.stack([s.normalised_basis for s in systems])
        w = rows[..., :3]
        vel.append(_spans(rows[..., 3:] + cross(w, np.broadcast_to(rel, w.shape)) / L))
    (bf, rf), (bl, rl) = vel
    wrenches = []
    for i in range(na):
        if rf[i] == rl[i] + 1 and rl[i] in (1, 2):
            wrenches.append(line(_force(bf[i, :rf[i]], bl[i, :rl[i]]), outs[i]))
            continue
        w = transmission_wrench(fulls[i], lockeds[i], outs[i], L)
        wrenches.append(w if w is not None else act.elimination_screws[i].normalized())
    w_world = np.array([w.vector for w in wrenches])
    p_ref = np.array([c if p is None else p for p in ins])
    points = nearest_points(w_world, p_out.tolist())
    p_input = nearest_points(w_world, p_ref.tolist())
    if points is None or p_input is None:
        return None
    sa = np.array([s.vector for s in act.actuation_screws])
    inputs = power_coefficients(w_world, sa, p_input, L)
    c_rows = mobility.platform_constraint.rescaled(scale).normalised_basis
    w_rows = scale.normalise(w_world)
    nc = c_rows.shape[0]
    fast = restricted_twists(np.vstack([c_rows, w_rows])) if nc + na == 6 else None
    if fast is None:
        return None
    tw = scale.denormalise(fast[nc:])
    twists = [Screw.from_vector(t).normalized() for t in tw]
    outputs = power_coefficients(w_world, tw, points, L)
    constraint, c_limbs = _constraint_indices(mech, state, mobility, w_rows,
                                              generic_constraint_order, scale)
    if constraint is False:
        return None
    return transmission_result(act, inputs, outputs, constraint, c_limbs, wrenches, twists, L,
                               immobile)


def _constraint_indices(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                        w_rows: np.ndarray, generic_order: int | None, scale):
    """``transmission._constraint_indices`` where every limb constraint has order one.

    Returns (indices, limbs) as it does, or (False, []) where this path does not apply (a
    limb constraint of another order, a couple, or six rows the restricted twists do not
    decide).
    """
    limbs = mobility.limbs
    orders = [lb.constraint.order for lb in limbs]
    generic = mobility.constraint_order if generic_order is None else generic_order
    if sum(orders) != generic:
        return None, []
    if any(o > 1 for o in orders):
        return False, []
    with_one = [k for k, o in enumerate(orders) if o == 1]
    if not with_one:
        return [], []
    refs = []
    for k in with_one:
        p_out, _ = application_points(mech, state, mech.limbs[k].edges, None)
        if p_out is None:
            return False, []
        refs.append(p_out)
    bases = np.array([limbs[k].constraint.basis[0] for k in with_one])
    rows_n = scale.normalise(bases)
    all_rows = np.vstack([rows_n, w_rows])
    pts = nearest_points(bases, np.array(refs).tolist())
    if pts is None or all_rows.shape[0] != 6 or not np.all(_dot(all_rows, all_rows) > 0):
        return False, []
    fast = restricted_twists(all_rows)
    if fast is None:
        return False, []
    twists = scale.denormalise(fast[: len(with_one)])
    return (power_coefficients(bases, twists, pts, mech.length),
            [limbs[k].name for k in with_one])
