"""Actuation: elimination screws and the Jacobians of ``J_x ẋ = J_θ θ̇`` (seed §4.3).

For an actuated joint ``a`` of a limb, an **elimination screw** ``Se`` is a wrench reciprocal to
every other joint of the limb (internal loops closed) but not to ``a``: it lies in
``W = (limb motion with a locked)⊥`` and not in the limb constraint system ``C = (limb motion)⊥``.
Applying it to the limb's twist equation eliminates every other joint rate:
``Se ∘ ẋ = θ̇_a (Sa ∘ Se)``. ``Se`` is defined up to adding members of ``C``; a geometrically
simple one is chosen, in this order:

1. the line through two of the other joints' centres (e.g. the seed's 3-RRR: the line through
   the two passive joint centres; the 3-RPS with P actuated: the line along the leg). Centres
   come from the axes (:meth:`~urdfscrew.Mechanism.joint_centres`: an S or U centre, the point
   where a revolute axis meets its neighbours' axes, else the point of it nearest those
   centres), never from where the URDF draws a joint frame; prismatic joints have none;
2. a line through one of those centres along one of the other joints' axes;
3. otherwise the member of an interpretable basis of ``W`` farthest from ``C``
   (a line where one exists; e.g. the 3-RPS with R actuated: the force through the S centre
   perpendicular to leg and R axis).

The Jacobians stack one row per actuator, ``J_x`` row ``= swap(Se)`` (so that
``J_x ẋ = Se ∘ ẋ`` for a twist ``ẋ = (ω ; v_O)``) and ``J_θ[i, i] = Sa_i ∘ Se_i``, then one row per
basis wrench ``c`` of the platform constraint system (``c ∘ ẋ = 0``, zero in ``J_θ``), so that
``J_x`` is square for a fully actuated lower-mobility mechanism.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import UsageError
from ..linalg.lapack_svd import svd as lapack_svd
from ..mechanism.closure_shortcuts import rates_held
from ..mechanism.kinematic_graph import Limb
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.memo import by_configuration
from ..screws.screw import Screw, cross, swap_halves, vector_norm
from ..screws.systems import ScrewSystem
from ..screws.wording import screw_to_dict


@dataclass(frozen=True)
class Actuation:
    """Elimination screws and Jacobians at one configuration.

    Attributes:
        actuators: actuated joint names.
        limbs: the limb of each actuator.
        actuation_screws: each actuator's joint twist ``Sa`` (world frame).
        elimination_screws: each actuator's ``Se`` (world-frame wrench), or None when none
            exists (the other joints already span the actuator's effect: the limb has lost it).
        transmission: per actuator, ``|Sa ∘ Se⊥|`` in the normalised frame with unit ``Sa``
            and ``Se⊥`` (unit-free; 0 at an inverse kinematic singularity). ``Se⊥`` is the
            canonical elimination screw: the unit member of ``W`` orthogonal to ``C`` in the
            normalised frame, so the index does not depend on the representative chosen.
        canonical: shape (n_act, 6): the ``Se⊥`` rows (normalised frame; zero rows where none).
        platform_constraint: the platform constraint system behind ``constraint_wrenches``
            and the Jacobians' constraint rows; None where no Jacobians are made
            (:func:`urdfscrew.analysis.performance` indices: ``jx`` and ``jtheta`` then have no
            rows).
        length: characteristic length used in the normalisation.

    Derived when first asked for (a sweep's or a map's event reads only the elimination
    screws and transmissions): ``constraint_wrenches``, the interpretable basis of the
    platform constraint system; ``jx``, shape (n_act + n_c, 6); ``jtheta``, shape
    (n_act + n_c, n_act).
    """

    actuators: tuple[str, ...]
    limbs: tuple[str, ...]
    actuation_screws: tuple[Screw, ...]
    elimination_screws: tuple[Screw | None, ...]
    transmission: tuple[float, ...]
    canonical: np.ndarray
    platform_constraint: ScrewSystem | None
    length: float

    @cached_property
    def constraint_wrenches(self) -> tuple[Screw, ...]:
        """The interpretable basis of the platform constraint system (``()`` without one)."""
        pc = self.platform_constraint
        return () if pc is None else pc.interpretable_basis()

    @cached_property
    def jx(self) -> np.ndarray:
        """Shape (n_act + n_c, 6): ``swap(Se)`` per actuator (0 without one), then ``swap(c)``."""
        if self.platform_constraint is None:
            return np.zeros((0, 6))
        rows_se = [np.zeros(6) if se is None else se.vector for se in self.elimination_screws]
        cw = self.constraint_wrenches
        return np.vstack([swap_halves(np.array(rows_se).reshape(-1, 6)),
                          swap_halves(np.array([c.vector for c in cw]).reshape(-1, 6))])

    @cached_property
    def jtheta(self) -> np.ndarray:
        """Shape (n_act + n_c, n_act): ``Sa_i ∘ Se_i`` on the diagonal (0 without ``Se_i``)."""
        n_a = len(self.actuators)
        if self.platform_constraint is None:
            return np.zeros((0, n_a))
        jt = np.zeros((n_a + len(self.constraint_wrenches), n_a))
        for i, (sa, se) in enumerate(zip(self.actuation_screws, self.elimination_screws,
                                         strict=True)):
            if se is not None:
                jt[i, i] = float(sa.vector @ swap_halves(se.vector))
        return jt

    def to_dict(self) -> dict:
        """JSON-ready form (the "jacobian" key of ``analyse --json``)."""
        L = self.length
        return {
            "actuators": list(self.actuators),
            "limbs": list(self.limbs),
            "Jx": self.jx.tolist(),
            "Jtheta": self.jtheta.tolist(),
            "elimination_screws": [None if s is None else screw_to_dict(s, "wrench", L)
                                   for s in self.elimination_screws],
            "actuation_screws": [screw_to_dict(s, "twist", L) for s in self.actuation_screws],
            "transmission": list(self.transmission),
        }


def _unit_normalised(system_scale, x: np.ndarray) -> np.ndarray:
    v = system_scale.normalise(x[None, :])[0]
    n = vector_norm(v)
    return v / n if n > 0 else v


def _dot(a: list[float], b: list[float]) -> float:
    total = 0.0
    for x, y in zip(a, b, strict=True):
        total += x * y
    return total


def _off(v: list[float], basis: list[list[float]]) -> float:
    """``|v − Bᵀ (B v)|``: the distance of ``v`` (6 floats) from the span of orthonormal B."""
    coef = [_dot(b, v) for b in basis]
    r = list(v)
    for c, b in zip(coef, basis, strict=True):
        for j in range(6):
            r[j] -= b[j] * c
    return math.sqrt(_dot(r, r))


def _normalised_row(s: list[float], s0: list[float], centre, length: float) -> list[float]:
    """:meth:`~urdfscrew.screws.systems.Scale.normalise` of one row ``(s ; s0)``, in floats."""
    c0, c1, c2 = centre
    return [s[0], s[1], s[2], (s0[0] - (c1 * s[2] - c2 * s[1])) / length,
            (s0[1] - (c2 * s[0] - c0 * s[2])) / length,
            (s0[2] - (c0 * s[1] - c1 * s[0])) / length]


def _directions(rows: list[np.ndarray]) -> list[np.ndarray]:
    """The distinct unit directions of joint screw rows (a line's ``s``, a couple's ``s0``)."""
    dirs: list[np.ndarray] = []
    for row in rows:
        d = row[:3] if vector_norm(row[:3]) > 1e-12 else row[3:]
        nd = vector_norm(d)
        if not any(abs(abs(float(d @ q) / nd)) > 1 - 1e-12 for q in dirs):
            dirs.append(d / nd)
    return dirs


def _candidates(points: list[np.ndarray], rows: list[np.ndarray], length: float):
    """The candidate lines in the order of the module docstring, as (unit s, moment s0).

    ``line(d, p)``'s coordinates, the same arithmetic without the Screw (made for the one
    chosen only); the directions of ``rows`` (:func:`_directions`) found only if the lines
    through two centres are not enough.
    """
    for p1, p2 in itertools.combinations(points, 2):
        d = p2 - p1
        if vector_norm(d) > 1e-6 * length:
            s = d / vector_norm(d)
            yield s, cross(p1, s)
    dirs = _directions(rows)
    for p in points:
        for d in dirs:
            s = d / vector_norm(d)
            yield s, cross(p, s)


def canonical_elimination(w: np.ndarray, c: np.ndarray, tol: float) -> np.ndarray | None:
    """The unit member of span(w) orthogonal to span(c) (orthonormal rows, normalised frame).

    Returns None when span(w) ⊆ span(c) (no elimination screw exists).
    """
    resid = w - (w @ c.T) @ c if c.size else w
    if resid.shape[0] == 0:
        return None
    _, sv, vt = lapack_svd(resid, full_matrices=False)
    if sv[0] <= max(tol, 1e-12) * 10.0:
        return None
    v = vt[0]
    j = int(np.argmax(np.abs(v)))
    return v if v[j] >= 0 else -v


@by_configuration
def locked_limb_motion(mech: Mechanism, state: Configuration, limb: Limb, actuator: str,
                       tol: float) -> ScrewSystem:
    """The platform twists ``limb`` allows with ``actuator`` locked (memoised per configuration).

    The system of ``mech.limb_motion(state, limb, tol, locked=[actuator])``, from the limb's
    own velocity-closure solution with the actuator's rates held at zero
    (:func:`~urdfscrew.mechanism.kinematic_graph.rates_held`) instead of a closure solved
    again: for a serial limb (no internal loop, no rate shared by two of its joints) that
    is the same null space, so the order and singular values are those of the locked solve
    to round-off; its basis is another orthonormal basis of the same span, and its
    reciprocal ``W`` comes from the same SVD (``span_reciprocal``). Used where only the span
    counts (membership, projections, orders); a limb with internal loops or a
    mimic joint, or columns that do not pass :func:`rates_held`'s check, solves the locked
    closure.
    """
    g = mech.graph
    edges = [g.edges[i] for i in limb.edges]
    rates = [ri for e in edges for ri, _ in e.rates]
    cols = [ri for e in edges if e.name == actuator for ri, _ in e.rates]
    if limb.internal_loops == 0 and cols and len(set(rates)) == len(rates):
        full, scale, tol = mech.motion_solution(state, list(limb.edges), tol, ())
        # full row rank (the serial case): one freedom per rate
        held = rates_held(full, cols) if full.rates.shape[0] == len(rates) else None
        if held is not None:
            # its reciprocal W is used through its span (elimination screws: membership,
            # projections): from the same SVD
            return ScrewSystem.from_normalised_rows(held @ full.twists[:, g.platform, :], scale,
                                                    tol, span_reciprocal=True)
    return mech.limb_motion(state, limb, tol, locked=[actuator])


def elimination_screw(mech: Mechanism, state: Configuration, limb: Limb | int | str,
                      actuator: str,
                      tol: float) -> tuple[Screw | None, Screw, float, np.ndarray | None]:
    """The elimination screw of ``actuator`` in ``limb`` (module docstring).

    Returns:
        (Se or None, Sa, transmission index, canonical Se⊥ row or None).
    """
    lb = mech.limb(limb)
    return _elimination(mech, state, lb, actuator, tol, mech.scale(state),
                        mech.edge_screws(state), mech.joint_centres(state))


def _elimination(mech: Mechanism, state: Configuration, lb: Limb, actuator: str, tol: float,
                 scale, screws: list[np.ndarray], pts_all: list[np.ndarray | None]
                 ) -> tuple[Screw | None, Screw, float, np.ndarray | None]:
    """:func:`elimination_screw` with the configuration's scale, edge screws and centres."""
    full = mech.limb_motion(state, lb, tol)
    c, w = full.reciprocal(), locked_limb_motion(mech, state, lb, actuator, tol).reciprocal()
    edges = [mech.graph.edges[i] for i in lb.edges]
    ia = next(i for i in lb.edges if mech.graph.edges[i].name == actuator)
    sa = Screw.from_vector(screws[ia][0])
    sa_n = _unit_normalised(scale, sa.vector)
    perp = canonical_elimination(w.normalised_basis, c.rescaled(w.scale).normalised_basis, tol)
    if w.order <= c.order or perp is None:
        return None, sa, 0.0, None
    transmission = abs(float(sa_n @ swap_halves(perp)))
    points, rows = [], []
    for i, e in zip(lb.edges, edges, strict=True):
        if e.name == actuator:
            continue
        p = pts_all[i]
        if p is not None and not any(vector_norm(p - q) <= 1e-9 * mech.length
                                     for q in points):
            points.append(p)
        rows.extend(screws[i])
    # A candidate x is in W (w.contains), off C (c.residual) and transmits (its unit
    # normalised row against Sa's): the three tests of its one normalised row, in Python
    # floats (the same products as the projections' matrix products, summed in order)
    bw, bc = w.normalised_basis.tolist(), c.normalised_basis.tolist()
    inside = max(w.tol, 1e-12) * 10.0
    swapped_sa = swap_halves(sa_n).tolist()
    centre, length = scale.centre, scale.length
    for sv, s0 in _candidates(points, rows, mech.length):
        v = _normalised_row(sv.tolist(), s0.tolist(), centre, length)
        n = math.sqrt(_dot(v, v))
        if n == 0.0:
            r_w = r_c = 0.0
        else:
            v = [x / n for x in v]
            r_w, r_c = _off(v, bw), _off(v, bc)
        if r_w <= inside and r_c > 1e-6 and abs(_dot(swapped_sa, v)) > 1e3 * tol:
            return Screw(sv, s0), sa, transmission, perp
    # the interpretable basis depends on the basis of W, not only on its span: the locked
    # closure's, as it always was
    basis = mech.limb_motion(state, lb, tol, locked=[actuator]).reciprocal().interpretable_basis()
    best = max(basis, key=lambda b: (c.residual(b), b.classify(length=mech.length) == "line"))
    return best, sa, transmission, perp


def actuation(mech: Mechanism, state: Configuration, actuators: Sequence[str],
              platform_constraint: ScrewSystem, tol: float) -> Actuation:
    """Elimination screws and Jacobians for the given actuators.

    Raises:
        UsageError: an actuator outside every limb.
    """
    limb_of = {}
    for lb in mech.limbs:
        for j in lb.joints:
            limb_of.setdefault(j, lb)
    sas, ses, trans, limbs, perps = [], [], [], [], []
    scale, screws, centres = mech.scale(state), mech.edge_screws(state), mech.joint_centres(state)
    for a in actuators:
        if a not in limb_of:
            raise UsageError(f"actuator '{a}' is not in a limb between base and platform")
        se, sa, t, perp = _elimination(mech, state, limb_of[a], a, tol, scale, screws, centres)
        perps.append(np.zeros(6) if perp is None else perp)
        sas.append(sa)
        ses.append(se)
        trans.append(t)
        limbs.append(limb_of[a].name)
    return Actuation(tuple(actuators), tuple(limbs), tuple(sas), tuple(ses), tuple(trans),
                     np.array(perps).reshape(-1, 6), platform_constraint, mech.length)
