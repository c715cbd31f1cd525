"""Motion/force transmission and constraint indices (power coefficients) at one configuration.

The indices of the motion/force transmissibility literature, beside (not instead of) the
singularity indices of :mod:`urdfscrew.analysis.singularities`:

- **input transmission index** of actuator ``i`` (Wang, Wu & Liu, *Mech. Mach. Theory* 45
  (2010)): ``λ_i = |$_T ∘ $_I| / max``, ``$_I`` the actuated joint's twist, ``$_T`` the
  limb's transmission wrench. 0 exactly where the wrench does no work on the actuator
  (an inverse kinematic singularity of that actuator).
- **output transmission index** ``η_i = |$_T ∘ $_O| / max``, ``$_O`` the platform twist with
  the other actuators locked (reciprocal to the platform constraints and the other
  transmission wrenches; where that motion has more than one freedom, under-actuation, the
  member on which ``$_T`` does the most power, in the normalised frame). 0 exactly at a
  direct kinematic singularity. **LTI** = the smallest ``λ_i``, ``η_i`` (Wang et al. 2010).
- **constraint index** of each limb constraint wrench ``$_C`` (Liu, Wu & Wang, *J. Mech.
  Robot.* 4 (2012) 041001): ``κ = |$_C ∘ $_R| / max``, ``$_R`` the *restricted twist*, the
  platform twist reciprocal to every transmission wrench and every other constraint wrench.
  0 exactly at a constraint singularity. Defined, as in that paper, where the limb constraints
  are not redundant (their orders add up to the generic platform constraint order); else
  None (a planar mechanism's limbs all apply the same planar constraints).

**Normalisation** (the "maximum power coefficient"). For a wrench of pitch ``h`` whose axis
passes through its application point ``p`` with unit direction ``f``, and a twist
``(ω ; v_O)``: ``$_T ∘ $ = f · (v_p + h ω)`` with ``v_p = v_O + ω × p``; its maximum over the
wrench's direction (its axis turned about ``p``, pitch kept) is ``|v_p + h ω|``, which is
Wang et al.'s ``sqrt((h_T + h_O)² + d_max²)`` with ``d_max`` the distance from ``p`` to the
twist axis. For a couple ``m``: ``m · ω``, maximum ``|ω|``. Each index is a cosine, in
[0, 1], unit-free, and frame-invariant (only geometry enters). Where the maximum is 0 (the
twist leaves ``p`` still) so is the power: the index is 0.

**Transmission wrench** (``$_T``). Defined up to the limb's constraints; the literature's
choice is the force the limb passes to the platform. Here: the force through ``p`` (the centre
of the limb's joint on the platform) whose direction is in ``W`` (reciprocal to the limb's
joints with the actuator locked) and orthogonal to the forces through ``p`` the limb's
constraints hold (a 3-RPS leg: along the leg; a five-bar distal link: along it; a proximal
link driving the platform joint directly: perpendicular to it); where no force through ``p``
transmits (a spherical wrist), the couple chosen the same way; else the elimination screw of
:mod:`urdfscrew.analysis.actuation`. The input index uses the point of that axis nearest the
centre of the first joint after the actuator (toward the platform).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..batch.redundant_limbs import redundant_limbs
from ..closure.freedoms import mechanism_freedoms
from ..linalg.lapack_svd import svd as lapack_svd
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.memo import by_mechanism
from ..screws.screw import Screw, couple, cross, line, swap_halves, vector_norm
from ..screws.systems import ScrewSystem
from ..screws.wording import screw_to_dict
from .actuation import Actuation, locked_limb_motion
from .mobility import MobilityResult

#: The share of the maximum below which a direction is dropped from a span (unit-free).
SPAN_TOL = 1e-9

#: The field's usual threshold of good transmission (LTI ≥ 0.7: pressure angle ≤ 45.6°).
GOOD_TRANSMISSION = 0.7


@dataclass(frozen=True)
class Transmission:
    """Transmission and constraint indices at one configuration (module docstring).

    Attributes:
        actuators: the actuated joints; limbs: the limb of each.
        input: per actuator, ``λ_i`` in [0, 1], or None for an actuator of a kinematically
            redundant limb (a 7R arm: it has no transmission wrench of its own, which is
            redundancy, not a singularity).
        output: per actuator, ``η_i`` in [0, 1], or None where locking the others leaves no
            platform motion (redundant actuation: the index is not defined).
        lti: the local transmission index, the smallest of ``input`` and ``output`` (None
            when none is defined).
        constraint: per limb constraint wrench, ``κ`` in [0, 1], or None when the limb
            constraints are redundant (not defined); ``ci`` their smallest (None likewise).
        constraint_limbs: the limb of each ``constraint`` entry.
        wrenches: the transmission wrench of each actuator (world frame; None where the limb
            has lost the actuator's motion).
        output_twists: per actuator, ``$_O`` (world frame, unit ω or unit v), or None.
        length: the characteristic length (for the JSON form of the screws).
        immobile: the actuators whose joint rate is zero in every motion of the mechanism
            (they cannot move: their indices are None).
        reason: why no index is defined (e.g. ``"the platform cannot move: 0 DOF"``), or None.
    """

    actuators: tuple[str, ...]
    limbs: tuple[str, ...]
    input: tuple[float | None, ...]
    output: tuple[float | None, ...]
    lti: float | None
    constraint: tuple[float, ...] | None
    constraint_limbs: tuple[str, ...]
    ci: float | None
    wrenches: tuple[Screw | None, ...]
    output_twists: tuple[Screw | None, ...]
    length: float = 1.0
    immobile: tuple[str, ...] = ()
    reason: str | None = None

    def good(self, threshold: float = GOOD_TRANSMISSION) -> bool:
        """Whether the LTI reaches ``threshold`` (good transmission; False when undefined)."""
        return self.lti is not None and self.lti >= threshold

    def to_dict(self) -> dict:
        """JSON-ready form (the "transmission" key of ``analyse --json``)."""
        L = self.length
        return {"actuators": list(self.actuators), "limbs": list(self.limbs),
                "input": list(self.input), "output": list(self.output), "lti": self.lti,
                "constraint": None if self.constraint is None else list(self.constraint),
                "constraint_limbs": list(self.constraint_limbs), "ci": self.ci,
                "wrenches": [None if w is None else screw_to_dict(w, "wrench", L)
                             for w in self.wrenches],
                "output_twists": [None if t is None else screw_to_dict(t, "twist", L)
                                  for t in self.output_twists],
                "immobile": list(self.immobile), "reason": self.reason}


def power_coefficient(wrench: np.ndarray, twist: np.ndarray, point: np.ndarray | None,
                      length: float) -> float:
    """``|w ∘ t| / max``: the normalised power of a wrench on a twist (module docstring).

    Args:
        wrench: shape (6,), ``(f ; m_O)`` (world frame).
        twist: shape (6,), ``(ω ; v_O)`` (world frame).
        point: shape (3,), the application point on the wrench's axis (None for a couple).
        length: the characteristic length (what "0" means for a velocity at ``point``).

    Returns:
        A value in [0, 1]; 0 where the maximum vanishes.
    """
    f, m = wrench[:3], wrench[3:]
    w, v = twist[:3], twist[3:]
    power = abs(float(f @ v + m @ w))
    nf = vector_norm(f)
    if nf <= 1e-12 * vector_norm(m) / length or point is None:
        top = vector_norm(m) * vector_norm(w)
        scale = vector_norm(m) * (vector_norm(w)
                                            + vector_norm(v) / length)
    else:
        h = float(f @ m) / nf ** 2
        vp = v + cross(w, point) + h * w
        top = nf * vector_norm(vp)
        scale = nf * (vector_norm(vp) + vector_norm(w) * length)
    if top <= 1e-12 * scale or top == 0.0:
        return 0.0
    return min(1.0, power / top)


def _span(rows: np.ndarray) -> np.ndarray:
    """Orthonormal rows spanning ``rows`` (directions below ``SPAN_TOL`` × the largest dropped)."""
    if rows.shape[0] == 0:
        return np.zeros((0, rows.shape[1]))
    _, sv, vt = lapack_svd(rows, full_matrices=False)
    if sv.size == 0 or sv[0] <= 0.0:
        return np.zeros((0, rows.shape[1]))
    return vt[: int(np.sum(sv > SPAN_TOL * max(1.0, sv[0])))]


def _velocities(system: ScrewSystem, point: np.ndarray, length: float) -> tuple[np.ndarray,
                                                                                  np.ndarray]:
    """Shape (k, 3) each: ``v_p / L`` and ``ω`` of a system's basis (normalised frame rows)."""
    scale = system.scale
    rows = system.normalised_basis
    c = np.asarray(scale.centre)
    w = rows[:, :3]
    vp = rows[:, 3:] + cross(w, point - c) / length
    return vp, w


def _orthogonal_in(full: np.ndarray, locked: np.ndarray) -> np.ndarray | None:
    """The unit vector of span(full) orthogonal to span(locked), or None (none stands out)."""
    q = _span(locked)
    b = _span(full)
    if b.shape[1] == 3 and b.shape[0] == q.shape[0] + 1 and q.shape[0] in (1, 2):
        # span(locked) ⊂ span(full) one dimension smaller (a limb's locked motion is in its
        # motion): the residual below is (b f) fᵀ, its one singular value |b f| = 1, f the
        # unit vector of span(full) orthogonal to span(locked): the normal of locked's plane
        # when full spans R³, else (full a plane, locked a line in it) the plane's normal
        # crossed with that line
        d = cross(q[0], q[1]) if q.shape[0] == 2 else cross(cross(b[0], b[1]), q[0])
        d = d / vector_norm(d)
        return d if d[int(np.argmax(np.abs(d)))] > 0 else -d
    resid = b - (b @ q.T) @ q if q.size else b
    if resid.shape[0] == 0:
        return None
    _, sv, vt = lapack_svd(resid, full_matrices=False)
    if sv[0] <= 1e-6:
        return None
    d = vt[0]
    return d if d[int(np.argmax(np.abs(d)))] > 0 else -d


def transmission_wrench(full: ScrewSystem, locked: ScrewSystem, point: np.ndarray,
                        length: float) -> Screw | None:
    """The limb's transmission wrench through ``point`` (module docstring), or None.

    Args:
        full: the limb's motion system; locked: with the actuator locked.
        point: shape (3,), the application point (world frame, length units).
        length: the characteristic length.

    Returns:
        The unit force through ``point`` (or the unit couple) in ``W = locked⊥`` orthogonal to
        those in ``C = full⊥``; None when neither exists.
    """
    vf, wf = _velocities(full, point, length)
    vl, wl = _velocities(locked, point, length)
    # A force f through p is reciprocal to a twist iff f · v_p = 0: the forces through p in
    # W are span(v_p of locked)⊥, those in C span(v_p of full)⊥; the wanted one lies in
    # span(v_p of full) and is orthogonal to span(v_p of locked).
    f = _orthogonal_in(vf, vl)
    if f is not None:
        return line(f, point)
    m = _orthogonal_in(wf, wl)
    return None if m is None else couple(m)


def _platform_distances(mech: Mechanism, edges: Sequence[int]) -> dict[int, int]:
    """Per limb edge, the number of joints between it and the platform (0: on the platform)."""
    g = mech.graph
    dist = {g.platform: 0}
    frontier = [g.platform]
    while frontier:
        nxt = []
        for b in frontier:
            for i in edges:
                e = g.edges[i]
                for u, v in ((e.parent, e.child), (e.child, e.parent)):
                    if u == b and v not in dist and v != g.base:
                        dist[v] = dist[b] + 1
                        nxt.append(v)
        frontier = nxt
    far = len(edges) + 1
    return {i: min(dist.get(g.edges[i].parent, far), dist.get(g.edges[i].child, far))
            for i in edges}


def application_points(mech: Mechanism, state: Configuration, edges: Sequence[int],
                       actuator: int | None) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The output and input reference points of a limb's transmission wrench (world frame).

    ``actuator`` is the edge index of the actuated joint (None: only the output point).

    The output point is the centre of the limb's joint nearest the platform (the first with a
    centre, counting from the platform); the input point the centre of the joint nearest the
    actuator on its platform side. None where the limb has no such centre.
    """
    centres = mech.joint_centres(state)
    # structural (the graph alone): kept on the mechanism
    dist = by_mechanism(mech, "platform distances", tuple(edges),
                        lambda: _platform_distances(mech, edges))
    located = sorted((dist[i], i) for i in edges if centres[i] is not None and i != actuator)
    out = located[0][1] if located else None
    after = [(d, i) for d, i in located if actuator in dist and d < dist[actuator]]
    inp = max(after)[1] if after else out
    return (None if out is None else np.asarray(centres[out], dtype=float),
            None if inp is None else np.asarray(centres[inp], dtype=float))


def _best_twist(rows: np.ndarray, wrench_n: np.ndarray) -> np.ndarray | None:
    """The unit twist (normalised frame) reciprocal to ``rows`` with the most power of ``wrench_n``.

    ``rows`` and ``wrench_n`` are normalised-frame wrenches. None when ``rows`` leave no twist.
    """
    if rows.shape[0]:
        _, sv, vt = lapack_svd(rows, full_matrices=True)
        rank = int(np.sum(sv > SPAN_TOL * max(1.0, float(sv[0])) * 1e3))
        null = vt[rank:]
    else:
        null = np.eye(6)
    if null.shape[0] == 0:
        return None
    n = null.T @ (null @ wrench_n)
    nn = vector_norm(n)
    if nn <= 1e-14:
        n = null[0]
        nn = vector_norm(n)
    return swap_halves(n / nn)


#: :func:`restricted_twists` decides where the smallest singular value of its six rows is
#: above this multiple of the rank threshold of :func:`_best_twist`.
RESTRICTED_MARGIN = 100.0


def restricted_twists(rows: np.ndarray) -> np.ndarray | None:
    """Per row ``i`` of six wrench rows, :func:`_best_twist` of the other five and row ``i``.

    Where the six rows ``F`` (normalised frame) are independent, the twists reciprocal to
    all rows but ``i`` are the multiples of ``F⁻¹``'s column ``i``, ``g_i`` (``F g_i = e_i``),
    and the one with the most power of row ``i`` is ``g_i / |g_i|`` (its power ``F_i · g_i``
    is positive): one decomposition of ``F`` for the six twists instead of one per twist.
    The five rows of each keep full rank, as :func:`_best_twist`'s rule would decide, since
    their singular values interlace ``F``'s (``σ_5`` of five rows ``≥ σ_6(F)``, ``σ_1 ≤
    σ_1(F)``): that is certain where ``σ_6(F)`` exceeds :data:`RESTRICTED_MARGIN` times the
    threshold ``1e3 SPAN_TOL max(1, σ_1(F))``. Elsewhere (near a direct or constraint
    singularity, where the rows lose rank) None: ask :func:`_best_twist` row by row.

    Args:
        rows: shape (6, 6), non-zero wrench rows.

    Returns:
        Shape (6, 6): the unit twists (rows, ray coordinates ``(ω ; v)``), or None.
    """
    if rows.shape != (6, 6):
        return None
    u, sv, vt = lapack_svd(rows, full_matrices=True)
    if not sv[5] > RESTRICTED_MARGIN * SPAN_TOL * 1e3 * max(1.0, float(sv[0])):
        return None
    g = (vt.T / sv) @ u.T  # F⁻¹: its columns are the g_i
    g = (g / np.sqrt(np.sum(g * g, axis=0))).T
    return swap_halves(g)


def _world_twist(scale, row_n: np.ndarray) -> np.ndarray:
    return scale.denormalise(row_n[None])[0]


def moves_in_self_motion(mech: Mechanism, state: Configuration, limb, joint: str) -> bool:
    """Whether a self-motion of the serial ``limb`` at ``state`` moves ``joint``.

    The self-motions are the joint rates whose twists cancel (the null space of the limb's
    unit joint screws in the normalised frame, at ``1e-9`` of the largest singular value); the
    joint moves in one when its rate there is above ``1e-6`` (the rates are a unit basis).
    True too where the screws span fewer than ``min(6, n)`` (the limb has lost a motion here:
    these are not its generic self-motions).
    """
    screws = mech.normalised_edge_screws(state)
    cols, names = [], []
    for i in limb.edges:
        for r in screws[i]:
            cols.append(r / max(vector_norm(r), 1e-300))
            names.append(mech.graph.edges[i].name)
    m = np.array(cols).T
    _, sv, vt = lapack_svd(m, full_matrices=True)
    rank = int(np.sum(sv > 1e-9 * max(float(sv[0]), 1e-300))) if sv.size else 0
    if rank < min(6, len(names)):
        return True
    null = vt[rank:]
    at = [k for k, n in enumerate(names) if n == joint]
    return bool(null.size and np.abs(null[:, at]).max() > 1e-6)


def transmission(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                 act: Actuation, generic_constraint_order: int | None,
                 tol: float, freedoms: np.ndarray | None = None) -> Transmission:
    """The transmission and constraint indices of ``act``'s actuators (module docstring).

    Args:
        mech: the mechanism; state: an assembled configuration.
        mobility: its platform mobility (limb systems, platform constraint).
        act: the actuation (elimination screws, limbs of the actuators).
        generic_constraint_order: the platform constraint order away from constraint
            singularities (decides whether the limb constraints are redundant); None: this
            configuration's.
        tol: rank tolerance of the limb systems.
        freedoms: the mechanism's first-order freedoms at ``state`` (shape (m, n_free), rows
            over :attr:`~urdfscrew.mechanism.mechanism.Mechanism.free_joints`; default: found
            here). An actuator whose column is zero cannot move; with 0 platform DOF, or with
            no actuator able to move, no index is defined (``reason`` says why).
    """
    undefined, immobile = undefined_transmission(mech, state, mobility, act, tol, freedoms)
    if undefined is not None:
        return undefined
    scale = mech.scale(state)
    L = mech.length
    limb_no = {lb.name: k for k, lb in enumerate(mech.limbs)}
    red = redundant_limbs(mech)
    wrenches, inputs, points = [], [], []
    for a, limb_name, sa, se in zip(act.actuators, act.limbs, act.actuation_screws,
                                    act.elimination_screws, strict=True):
        lb = mech.limbs[limb_no[limb_name]]
        # A limb with more joint freedoms than motions whose self-motions leave the actuator
        # still (an RSSR's S-S rod spinning idle) keeps an elimination screw: the crank
        # transmits along the rod, as any limb; where a self-motion moves the actuator (a 7R
        # arm's elbow swivel) it has no transmission wrench of its own.
        if red[limb_no[limb_name]] and (se is None or moves_in_self_motion(mech, state, lb, a)):
            # (also at a configuration where the limb has lost a motion: its self-motions
            # there are not the generic ones)
            wrenches.append(None)
            points.append(None)
            inputs.append(None)
            continue
        ia = next(i for i in lb.edges if mech.graph.edges[i].name == a)
        p_out, p_in = application_points(mech, state, lb.edges, ia)
        wrench = None
        if se is not None:
            full = mobility.limbs[limb_no[limb_name]].motion.rescaled(scale)
            locked = locked_limb_motion(mech, state, lb, a, tol).rescaled(scale)
            if p_out is not None:
                wrench = transmission_wrench(full, locked, p_out, L)
            if wrench is None:
                wrench = se.normalized()
        wrenches.append(wrench)
        points.append(None if wrench is None else wrench.point_nearest(p_out)
                      if p_out is not None else wrench.point_nearest(scale.centre))
        if wrench is None:
            inputs.append(0.0)
        else:
            p = wrench.point_nearest(p_in if p_in is not None else scale.centre)
            inputs.append(power_coefficient(wrench.vector, sa.vector, p, L))
    c_rows = mobility.platform_constraint.rescaled(scale).normalised_basis
    w_rows = [np.zeros(6) if w is None else scale.normalise(w.vector[None])[0]
              for w in wrenches]
    outputs, twists = [], []
    # every twist at once where the constraints and wrenches are six independent rows
    nc = c_rows.shape[0]
    fast = (restricted_twists(np.vstack([c_rows, *w_rows]))
            if nc + len(w_rows) == 6 and all(w is not None for w in wrenches) else None)
    for i, w in enumerate(wrenches):
        if w is None:
            outputs.append(None if inputs[i] is None else 0.0)
            twists.append(None)
            continue
        if fast is not None:
            t = fast[nc + i]
        else:
            others = [w_rows[j] for j in range(len(wrenches)) if j != i]
            rows = np.vstack([c_rows, *others]) if others else c_rows
            rows = rows[np.linalg.norm(rows, axis=1) > 0] if rows.size else rows.reshape(0, 6)
            t = _best_twist(rows, w_rows[i] / vector_norm(w_rows[i]))
        if t is None:
            outputs.append(None)
            twists.append(None)
            continue
        tw = _world_twist(scale, t)
        twists.append(Screw.from_vector(tw).normalized())
        outputs.append(power_coefficient(w.vector, tw, points[i], L))
    constraint, c_limbs = _constraint_indices(mech, state, mobility, w_rows,
                                              generic_constraint_order, scale)
    return transmission_result(act, inputs, outputs, constraint, c_limbs, wrenches, twists, L,
                               immobile)


def transmission_result(act: Actuation, inputs: list, outputs: list, constraint: list | None,
                        c_limbs: list, wrenches: list, twists: list, length: float,
                        immobile: tuple[str, ...]) -> Transmission:
    """The :class:`Transmission` of the indices found, with the immobile actuators' undefined.

    ``inputs``, ``outputs``: per actuator (changed here: None for an immobile one, whose rate is
    zero in every motion, so no power passes through it); ``constraint`` per limb of order one
    (None: not defined), ``c_limbs`` their names; the LTI and the constraint index are the
    smallest defined.
    """
    for i, a in enumerate(act.actuators):
        if a in immobile:
            inputs[i] = outputs[i] = None
    defined = [v for v in (*inputs, *outputs) if v is not None]
    return Transmission(tuple(act.actuators), tuple(act.limbs), tuple(inputs), tuple(outputs),
                        float(min(defined)) if defined else None,
                        None if constraint is None else tuple(constraint), tuple(c_limbs),
                        None if not constraint else float(min(constraint)),
                        tuple(wrenches), tuple(twists), length, immobile)


def undefined_transmission(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                           act: Actuation, tol: float, freedoms: np.ndarray | None = None
                           ) -> tuple[Transmission | None, tuple[str, ...]]:
    """(The transmission where no index is defined, else None; the immobile actuators).

    No index is defined with 0 platform DOF, or when no actuator can move
    (:func:`immobile_actuators`); the arguments are :func:`transmission`'s.
    """
    immobile = immobile_actuators(mech, state, act.actuators, tol, freedoms)
    reason = ("the platform cannot move: 0 DOF" if mobility.dof == 0 else
              "the actuated joints cannot move in the mechanism" if act.actuators
              and len(immobile) == len(act.actuators) else None)
    if reason is None:
        return None, immobile
    none = (None,) * len(act.actuators)
    return (Transmission(tuple(act.actuators), tuple(act.limbs), none, none, None, None, (),
                         None, none, none, mech.length, immobile, reason), immobile)


#: Below this norm (rows orthonormal, so at most 1) a joint's column of the freedoms is zero.
IMMOBILE_TOL = 1e-6


def immobile_actuators(mech: Mechanism, state: Configuration, actuators: Sequence[str],
                       tol: float, freedoms: np.ndarray | None = None) -> tuple[str, ...]:
    """The actuators whose joint rate is zero in every first-order motion of the mechanism.

    Args:
        mech: the mechanism; state: an assembled configuration.
        actuators: actuated joint names (those not among the free joints are not judged).
        tol: rank tolerance of the closure Jacobian.
        freedoms: :func:`~urdfscrew.closure.freedoms.mechanism_freedoms` at ``state`` (shape
            (m, n_free)); default: found here.
    """
    theta = mechanism_freedoms(mech, state.q, tol)[0] if freedoms is None else freedoms
    col = {n: j for j, n in enumerate(mech.free_joints)}
    return tuple(a for a in actuators if a in col and (
        theta.shape[0] == 0 or vector_norm(theta[:, col[a]]) < IMMOBILE_TOL))


def _constraint_indices(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                        w_rows: list[np.ndarray], generic_order: int | None, scale
                        ) -> tuple[list[float] | None, list[str]]:
    """Per limb constraint wrench, ``κ`` (module docstring), or None when not defined."""
    limbs = mobility.limbs
    orders = [lb.constraint.order for lb in limbs]
    generic = mobility.constraint_order if generic_order is None else generic_order
    if sum(orders) != generic:
        return None, []
    L = mech.length
    bases, names, pts = [], [], []
    for k, lb in enumerate(limbs):
        limb = mech.limbs[k]
        p_out, _ = application_points(mech, state, limb.edges, None)
        system = lb.constraint
        # a 1-system's basis is its one screw (up to scale): no interpretation needed
        basis = ([Screw.from_vector(system.basis[0])] if system.order == 1
                 else system.interpretable_basis())
        for c in basis:
            bases.append(c.vector)
            names.append(lb.name)
            pts.append(None if p_out is None else c.point_nearest(p_out))
    if not bases:
        return [], []
    rows_n = scale.normalise(np.array(bases))
    all_rows = np.vstack([rows_n, *w_rows])
    fast = (restricted_twists(all_rows) if all_rows.shape[0] == 6
            and np.all(np.einsum("ij,ij->i", all_rows, all_rows) > 0) else None)
    out = []
    for j, c in enumerate(bases):
        if fast is not None:
            out.append(power_coefficient(c, _world_twist(scale, fast[j]), pts[j], L))
            continue
        others = [rows_n[i] for i in range(len(bases)) if i != j]
        rows = np.vstack([*others, *w_rows]) if others or w_rows else np.zeros((0, 6))
        rows = rows[np.linalg.norm(rows, axis=1) > 0]
        t = _best_twist(rows, rows_n[j] / vector_norm(rows_n[j]))
        if t is None:
            out.append(0.0)
            continue
        out.append(power_coefficient(c, _world_twist(scale, t), pts[j], L))
    return out, names
