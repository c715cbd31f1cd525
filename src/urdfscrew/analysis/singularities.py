"""Singularities at a configuration: inverse (IKS), direct (DKS) and constraint (CS) (seed §4.4).

- **IKS**: a limb loses motion (its motion order is below the most common order at nearby
  configurations, found when the generic order is not given), or an actuator's elimination screw
  is reciprocal to its own joint screw (or none exists, the limb having lost that motion).
  Index ``inverse``: the smallest of (a) the transmissions ``|Sa ∘ Se⊥|`` over the actuators,
  with ``Sa`` and the canonical ``Se⊥`` (:mod:`urdfscrew.analysis.actuation`) unit rows of the
  normalised frame, and (b) the *limb motion indices* ``σ_g / σ_1`` of each limb's motion
  decision at its generic order ``g`` (:meth:`urdfscrew.batch.plan.BatchPlan.limb_motion_index`;
  below ``tol`` exactly when the limb's motion order is below ``g``). Both go continuously to
  0 as the singularity is approached, so the index is 0 at every IKS, with or without
  actuators. The per-limb values are in ``limb_indices``. In a kinematically redundant limb
  (serial, more joint freedoms than ``g``: a 7R arm) an actuator on its self-motion has no
  elimination screw anywhere, which is redundancy, not an IKS: there (a) is left out and the
  limb's motion index decides (:mod:`urdfscrew.batch.redundant_limbs`).
- **DKS**: with the actuators locked the platform can still move beyond what under-actuation
  explains (:mod:`urdfscrew.batch.direct_decision`, shared with the batch). Index: ``σ_k / σ_1`` of
  the matrix of the platform constraint's orthonormal basis and the canonical elimination
  screws ``Se⊥`` (normalised frame; a redundant limb's actuation wrenches instead),
  ``k = min(6, rows)``. Away from a CS: ``locked DOF >
  max(0, DOF − actuators)``. At a CS the DOF itself rises and the gained motion is free
  whatever the actuators do; so there the platform constraint in that matrix is the
  *generic* one (the reciprocal of the generic motion's limit, :func:`generic_limit`), and
  the DKS is a locked motion *within the generic motion* beyond ``max(0, generic DOF −
  actuators)``: motion spaces compared, not counts. The index is then continuous through the
  CS point (0 where a DKS coincides with the CS, as at a 3-UPU wrist whose legs all meet the
  vertical through its centre). Uncontrolled motions: that locked motion, modulo the limit of
  the nearby locked motion where under-actuation allows some, as simplest screws.
- **CS**: the platform constraint order drops below its generic value, so the platform gains
  motion with the actuators free. The generic value is the most common order (ties: the larger)
  at ``samples`` nearby assembled configurations (random steps of ``step`` rad, prismatic joints
  scaled by ``L``, along the mechanism's first-order freedoms, from a fixed seed, closed by
  Gauss–Newton in those scaled coordinates), or a value the caller gives. Index: ``σ_g / σ_1``
  of the stacked limb constraint bases (normalised frame), ``g`` the generic order (0 at a CS).
  Gained motions: the quotient of the motion here by the generic motion's limit here
  (:func:`generic_limit`: where nearby configurations lie on different motion modes, the mode
  whose motion system is Lie closed is preferred, else the first), one simplest screw per
  gained freedom: a translation where one is gained, else a rotation about a line through the
  common point of the lines here (:mod:`urdfscrew.screws.motion_quotients`).
- **Under-actuation** (fewer actuators than DOF) is reported as such, not as a singularity.

Every index is unit-free and invariant under rigid motions: all are computed in the normalised
frame of :mod:`urdfscrew.screws.systems`. A flag is raised when its index is below ``tol``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..batch.coupled_limbs import coupled_platform, cross_limb_mimics
from ..batch.direct_decision import direct_decision
from ..batch.plan import BatchPlan
from ..batch.redundant_limbs import actuation_wrenches, counted_rows, redundant_limbs
from ..closure.assembly import assemble
from ..closure.equations import ASSEMBLY_TOL, closure_equations
from ..closure.freedoms import coordinate_scales, mechanism_freedoms
from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.memo import by_mechanism
from ..screws import rank_decisions as rd
from ..screws.motion_quotients import (
    limit_subsystem,
    quotient_representatives,
    reference_point,
    snap_couples,
)
from ..screws.screw import Screw
from ..screws.systems import ScrewSystem
from ..screws.wording import counted, describe_screw, screw_to_dict
from .actuation import Actuation
from .mobility import MobilityResult, is_lie_closed


@dataclass(frozen=True)
class Singularity:
    """Singularity classification at one configuration.

    Attributes:
        inverse, direct, constraint, underactuated: the flags.
        indices: "inverse", "direct", "constraint": closeness measures (module docstring).
        generic_constraint_order: the platform constraint order away from a CS.
        motions: the gained (CS) then the uncontrolled (DKS) platform motions.
        lost: actuators at an IKS.
        limb_indices: per limb, its motion index (empty when the generic limb orders are not
            known).
        text: a sentence per finding.
        gained: the CS part of ``motions``: one simplest screw per freedom gained beyond the
            generic motion (:mod:`urdfscrew.screws.motion_quotients`).
        uncontrolled: the DKS part: one per locked freedom beyond what under-actuation allows.
        generic_motion: the generic motion's limit here (the system the gained motions are
            outside of), at a CS; else None.
        findings: ``(kind, sentence)`` per finding, kind "inverse", "direct", "constraint" or
            "underactuated": the sentences of ``text``.
    """

    inverse: bool
    direct: bool
    constraint: bool
    underactuated: bool
    indices: dict[str, float]
    generic_constraint_order: int
    motions: tuple[Screw, ...]
    lost: tuple[str, ...]
    text: str
    length: float = 1.0
    limb_indices: tuple[float, ...] = ()
    gained: tuple[Screw, ...] = ()
    uncontrolled: tuple[Screw, ...] = ()
    generic_motion: ScrewSystem | None = None
    findings: tuple[tuple[str, str], ...] = ()

    def to_dict(self) -> dict:
        """JSON-ready form (the "singularity" key of ``analyse --json``)."""
        return {"inverse": self.inverse, "direct": self.direct, "constraint": self.constraint,
                "underactuated": self.underactuated, "indices": dict(self.indices),
                "generic_constraint_order": self.generic_constraint_order,
                "motions": [screw_to_dict(s, "twist", self.length) for s in self.motions],
                "lost": list(self.lost), "text": self.text,
                "limb_indices": list(self.limb_indices),
                "gained": [screw_to_dict(s, "twist", self.length) for s in self.gained],
                "uncontrolled": [screw_to_dict(s, "twist", self.length)
                                 for s in self.uncontrolled],
                "generic_motion": None if self.generic_motion is None
                else self.generic_motion.name("twist")}


def batch_plan(mech: Mechanism, actuators: Sequence[str] | None = ()) -> BatchPlan:
    """The mechanism's :class:`~urdfscrew.batch.plan.BatchPlan` for ``actuators``, made once.

    The plan is the mechanism's fixed structure (rows of every joint, limbs, actuators,
    kinematic tables): it depends on nothing else, so it is kept on the mechanism
    (:func:`urdfscrew.mechanism.memo.by_mechanism`) and made again only when the mechanism
    changes. ``actuators`` None: the model's; ``()``: none.
    """
    acts = mech.resolve_actuators(actuators)
    return by_mechanism(mech, "batch plan", acts, lambda: BatchPlan(mech, acts))


def constraint_stack(limb_constraints: list[ScrewSystem]) -> np.ndarray:
    """Shape (Σk, 6): the limb constraint bases stacked, in their (shared) normalised frame."""
    rows = [c.normalised_basis for c in limb_constraints]
    return np.vstack(rows) if rows else np.zeros((0, 6))


def ratio_index(rows: np.ndarray, k: int) -> float:
    """``σ_k / σ_1`` of ``rows`` (0 if it has fewer than ``k`` singular values; 1 if k = 0)."""
    if k <= 0:
        return 1.0
    if rows.shape[0] == 0:
        return 0.0
    return float(rd.index_ratio(rd.svd(rows, compute_uv=False), k))


def nearby_configurations(mech: Mechanism, state: Configuration, tol: float, samples: int = 4,
                          step: float = 1e-2, seed: int = 0,
                          freedoms: np.ndarray | None = None) -> list[Configuration]:
    """Assembled configurations a small random step away along the first-order freedoms.

    Each step is a fixed random joint-space vector (seeded) projected on the freedoms: the
    projector does not depend on the (arbitrary) basis of the freedoms, so the samples, and
    what is derived from them, move with the mechanism under rigid motions. ``freedoms``: the
    Θ of :func:`~urdfscrew.closure.freedoms.mechanism_freedoms` at ``state`` and ``tol``, when
    the caller has it (default: computed here).
    """
    theta = mechanism_freedoms(mech, state.q, tol)[0] if freedoms is None else freedoms
    if theta.shape[0] == 0:
        return []
    red, w = mech.rate_reduction(), coordinate_scales(mech)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(samples):
        g = rng.normal(size=theta.shape[1])
        d = theta.T @ (theta @ g)
        nd = float(np.linalg.norm(d))
        if nd == 0.0:
            continue
        d = d / nd
        q1 = mech.apply_mimic(pin.integrate(mech.model, state.q, red @ (w * d) * step))
        q1, eq = _scaled_newton(mech, q1, red, w, equations=True)
        try:
            closed = _closed_as_is(mech, q1, eq)
            out.append(assemble(mech, q1) if closed is None else closed)
        except AssemblyError:
            continue
    return out


def _closed_as_is(mech: Mechanism, q: np.ndarray, eq) -> Configuration | None:
    """``assemble(mech, q)`` for a ``q`` whose closure equations ``eq`` show it closed.

    That call would evaluate the same equations at the same ``q`` (mimic joints applied: it is
    idempotent), find them within the assembly tolerance and return ``q`` unchanged, with no
    iteration; None where ``eq`` is unknown or not within it (then ``assemble`` runs).
    """
    if eq is None:
        return None
    err = float(np.abs(eq.residual).max(initial=0.0))
    if not err <= max(ASSEMBLY_TOL * mech.length, mech.closure_floor):
        return None
    residuals = {name: float(np.linalg.norm(eq.residual[s])) for name, s in eq.slices.items()}
    return Configuration(mech.apply_mimic(mech.check_q(q).copy()), err, residuals, 0)


def _scaled_newton(mech: Mechanism, q: np.ndarray, red: np.ndarray, w: np.ndarray,
                   iterations: int = 30, equations: bool = False):
    """``q`` brought onto the closure set by minimum-norm Gauss–Newton in scaled coordinates.

    Prismatic rates divided by ``L`` (as the freedoms): near a singularity, where several
    assembly modes meet, the closed configuration reached does not depend on the length unit.
    The result is only a starting point for :func:`urdfscrew.closure.assembly.assemble`.
    With ``equations``: ``(q, the closure equations at q)``, the equations None when the
    iterations ran out (the last ones evaluated are not at the q returned).
    """
    for _ in range(iterations):
        eq = closure_equations(mech, q)
        if eq.residual.size == 0 or float(np.abs(eq.residual).max()) < 1e-13 * mech.length:
            return (q, eq) if equations else q
        jac = eq.jacobian @ red * w[None, :] / mech.length
        # rcond: a file closed at its precision has directions of its rounding's size (below
        # its rank floor, closure.mounting) that Newton must not follow.
        dx = np.linalg.lstsq(jac, -eq.residual / mech.length,
                             rcond=max(1e-12, mech.rank_floor))[0]
        q = mech.apply_mimic(pin.integrate(mech.model, q, red @ (w * dx)))
    return (q, None) if equations else q


class GenericOrders(NamedTuple):
    """The orders of a mechanism away from singularities, near a configuration.

    Attributes:
        generic_constraint_order: the platform constraint order.
        generic_motion: a nearby platform motion system of that order, or None.
        generic_limb_orders: per limb, its motion order, or None (not known).
        nearby: the nearby configuration of ``generic_motion``, or None.
    """

    generic_constraint_order: int | None
    generic_motion: ScrewSystem | None = None
    generic_limb_orders: tuple[int, ...] | None = None
    nearby: Configuration | None = None


def platform_constraint(mech: Mechanism, state: Configuration, tol: float
                        ) -> tuple[ScrewSystem, tuple[int, ...]]:
    """The platform constraint system at ``state`` and the limb motion orders.

    Where a mimic joint couples limbs, the reciprocal of the coupled platform motion
    (:mod:`urdfscrew.batch.coupled_limbs`), not the union of the limb constraints.
    """
    motions = [mech.limb_motion(state, lb, tol) for lb in mech.limbs]
    if cross_limb_mimics(mech):
        return (coupled_platform(mech, state.q, tol).motion.reciprocal(),
                tuple(m.order for m in motions))
    pc = motions[0].reciprocal()
    for m in motions[1:]:
        pc = pc.union(m.reciprocal())
    return pc, tuple(m.order for m in motions)


def generic_platform(mech: Mechanism, state: Configuration, tol: float, samples: int = 4
                     ) -> GenericOrders:
    """Generic values near ``state``.

    Returns:
        The :class:`GenericOrders`. Each generic value is the most common one among the
        nearby configurations (ties: the larger); this configuration's own only when no nearby
        configuration assembles. So a configuration whose constraint order is raised (e.g. a
        limb at an inverse singularity) does not lift the generic value. The generic motion is
        that of the first nearby configuration of the generic order whose motion system is
        closed under the Lie bracket, else of the first: where nearby configurations lie on
        different motion modes (a CS is often where modes meet), the mode whose motion type
        persists (e.g. a wrist's spherical mode) is the generic one.
    """
    nearby = nearby_configurations(mech, state, tol, samples)
    found = [platform_constraint(mech, st, tol) for st in nearby]
    if not found:
        pc, limb_orders = platform_constraint(mech, state, tol)
        return GenericOrders(pc.order, pc.reciprocal(), limb_orders)

    def mode(values):
        return max(set(values), key=lambda v: (values.count(v), v))

    orders = [pc.order for pc, _ in found]
    generic = mode(orders)
    cands = [(p.reciprocal(), st) for (p, _), st in zip(found, nearby, strict=True)
             if p.order == generic]
    motion, st = next(((m, st) for m, st in cands if is_lie_closed(m)), cands[0])
    limbs = tuple(mode([lo[k] for _, lo in found]) for k in range(len(mech.limbs)))
    return GenericOrders(generic, motion, limbs, st)


def generic_limit(mech: Mechanism, state: Configuration, here: ScrewSystem,
                  generic: GenericOrders, tol: float) -> ScrewSystem | None:
    """The generic platform motion at ``state``: the limit of the nearby systems, inside ``here``.

    From the nearby configuration of ``generic`` (``ε`` away) and those closed from the
    joint-space points at ``1/2`` and ``1/4`` of the way to it (``ε/2``, ``ε/4`` away on the same
    side), all closed in scaled coordinates and to ``1e-14 L`` (near a CS the closure is
    ill-conditioned along the gained motion, and the systems are sensitive to it), extrapolated
    (:func:`urdfscrew.screws.motion_quotients.limit_subsystem`). None without a nearby generic
    motion.
    """
    far, order = generic.generic_motion, generic.generic_constraint_order
    if far is None or order is None or far.order != 6 - order:
        return None
    systems = [far]
    if generic.nearby is not None:
        polished = _tight_motion(mech, generic.nearby.q, order, tol)
        if polished is not None:
            systems = [polished]
            for frac in (0.5, 0.25):
                q = mech.apply_mimic(pin.interpolate(mech.model, state.q, generic.nearby.q, frac))
                m = _tight_motion(mech, q, order, tol)
                if m is None:
                    break
                systems.append(m)
    # The limit is known to about √tol (the nearby systems are ill-conditioned this close to
    # the CS): a translation is a translation to that accuracy, not a far rotation.
    return snap_couples(limit_subsystem(here, 6 - order, systems), here, float(np.sqrt(tol)))


def is_near(mech: Mechanism, state: Configuration, other: Configuration | None) -> bool:
    """Whether ``other`` is a nearby configuration of ``state`` (a generic limit can use it).

    Within :data:`NEAR_DISTANCE` of it in scaled joint coordinates (prismatic coordinates
    divided by ``L``, as the freedoms), the distance of :func:`nearby_configurations`' steps:
    a configuration farther away (a sweep's generic orders come from near its first sample)
    would extrapolate the limit over a long way.
    """
    return other is not None and scaled_distance(mech, state, other) <= NEAR_DISTANCE


def scaled_distance(mech: Mechanism, a: Configuration, b: Configuration) -> float:
    """The joint-space distance from ``a`` to ``b``, prismatic coordinates divided by ``L``."""
    red, w = mech.rate_reduction(), coordinate_scales(mech)
    dq = pin.difference(mech.model, a.q, b.q)
    rates = np.linalg.lstsq(red * w[None, :], dq, rcond=None)[0] if red.size else dq
    return float(np.linalg.norm(rates))


#: Largest scaled joint-space distance of a configuration used as "nearby" (four steps of
#: :func:`nearby_configurations`).
NEAR_DISTANCE = 4e-2


def _tight_motion(mech: Mechanism, q: np.ndarray, order: int, tol: float
                  ) -> ScrewSystem | None:
    """The platform motion at ``q`` closed tightly, if its constraint order is ``order``.

    Closed to ``1e-14 L``, or to the first of ``1e-13 L`` ... ``1e-10 L`` reachable (the rounding
    floor of the closure grows with the distance of the mechanism from the world origin).
    """
    red, w = mech.rate_reduction(), coordinate_scales(mech)
    q = _scaled_newton(mech, q, red, w)
    for closure in (TIGHT_CLOSURE, 1e-13, 1e-12, 1e-11, 1e-10):
        try:
            st = assemble(mech, q, tol=closure)
            break
        except AssemblyError:
            continue
    else:
        return None
    pc, _ = platform_constraint(mech, st, tol)
    return pc.reciprocal() if pc.order == order else None


#: Closure tolerance (relative to ``L``) of the configurations behind a generic limit.
TIGHT_CLOSURE = 1e-14


def classify(mech: Mechanism, state: Configuration, mobility: MobilityResult,
             act: Actuation | None, tol: float, generic_constraint_order: int | None = None,
             generic_motion: ScrewSystem | None = None,
             generic_limb_orders: Sequence[int] | None = None,
             limb_here: tuple[np.ndarray, np.ndarray] | None = None) -> Singularity:
    """Classify the configuration (module docstring).

    ``limb_here``: the limb motion orders and indices at ``state`` (each shape (limbs,), at
    ``generic_limb_orders``) when the caller decided them with the generic orders
    (:meth:`urdfscrew.batch.plan.BatchPlan.limb_decisions`); default: decided here.
    """
    generic = GenericOrders(generic_constraint_order, generic_motion,
                            None if generic_limb_orders is None else tuple(generic_limb_orders))
    if generic_constraint_order is None:
        generic = generic_platform(mech, state, tol)
    generic_order = generic.generic_constraint_order
    limb_generic = generic.generic_limb_orders
    scale = mech.scale(state)
    texts, lost = [], []
    gained: tuple[Screw, ...] = ()
    unc: tuple[Screw, ...] = ()
    here = mobility.platform_motion
    # Constraint singularity.
    k_stack = constraint_stack([lb.constraint for lb in mobility.limbs])
    cs_index = ratio_index(k_stack, generic_order)
    cs = mobility.constraint_order < generic_order
    limit = None
    if cs:
        if generic.generic_motion is None or not is_near(mech, state, generic.nearby):
            found = generic_platform(mech, state, tol)
            if found.generic_constraint_order == generic_order:
                generic = found._replace(generic_limb_orders=limb_generic)
        limit = generic_limit(mech, state, here, generic, tol)
        gained = quotient_representatives(here, limit)
        beyond = "" if limit is None else f" beyond its generic motion ({limit.name('twist')})"
        texts.append(("constraint", f"constraint singularity: the platform constraint order"
                      f" drops from {generic_order} to {mobility.constraint_order}, and the"
                      f" platform gains{beyond}: " + _describe(gained, here, mech.length)))
    losing = []
    limb_indices: tuple[float, ...] = ()
    if limb_generic is not None:
        if limb_here is None:
            orders, limb_idx = batch_plan(mech).limb_motions(state.q[None], limb_generic, tol)
            limb_here = (orders[0], limb_idx[0])
        limb_indices = tuple(float(x) for x in limb_here[1])
        for lb, g, order in zip(mobility.limbs, limb_generic, limb_here[0], strict=True):
            if order < g:
                losing.append(f"{lb.name} loses {counted(int(g - order), 'motion')} (its motion"
                              f" order drops from {g} to {order})")
    n_act = 0 if act is None else len(act.actuators)
    generic_dof = 6 - generic_order
    under = act is not None and n_act < generic_dof
    iks = bool(losing)
    dks = False
    if losing:
        texts.append(("inverse", "inverse kinematic singularity: " + "; ".join(losing)))
    indices = {"constraint": cs_index}
    if limb_indices:
        indices["inverse"] = min(limb_indices)
    if act is not None:
        # An actuator of a kinematically redundant limb has no elimination screw anywhere: its
        # limb's motion index decides (urdfscrew.batch.redundant_limbs).
        redundant = redundant_limbs(mech, limb_generic)
        limb_no = {lb.name: k for k, lb in enumerate(mech.limbs)}
        in_redundant = [redundant[limb_no[name]] for name in act.limbs]
        trans = [t for t, r in zip(act.transmission, in_redundant, strict=True) if not r]
        indices["inverse"] = min([*trans, *limb_indices, 1.0])
        for a, se, t, r in zip(act.actuators, act.elimination_screws, act.transmission,
                               in_redundant, strict=True):
            if not r and (se is None or t < tol):
                lost.append(a)
        if lost:
            iks = True
            who = ("actuator " + lost[0] + " cannot move the platform" if len(lost) == 1 else
                   "actuators " + ", ".join(lost) + " cannot move the platform independently")
            texts.append(("inverse", f"{'' if losing else 'inverse kinematic singularity: '}"
                          f"{who} (elimination screw reciprocal to the joint screw: the limb"
                          " has lost a motion)"))
        at_limit = cs and limit is not None
        c_rows = (limit.reciprocal() if at_limit else mobility.platform_constraint
                  ).rescaled(scale).normalised_basis
        rows = _actuation_rows(mech, state, mobility, act, redundant, scale, tol)
        perps = rows[np.linalg.norm(rows, axis=1) > 0]
        clear = bool(np.all(rd.clearly_above(np.asarray(trans), tol))) and perps.shape[0] > 0
        index, flag = direct_decision(c_rows[None], rows[None], np.array([clear]),
                                      np.array([mobility.locked_dof or 0]),
                                      np.array([mobility.dof]), generic_dof, n_act, tol,
                                      np.array([at_limit]), counted=counted_rows(
                                          mech, [limb_no[name] for name in act.limbs],
                                          limb_generic))
        indices["direct"] = float(index[0])
        if flag[0]:
            dks = True
            allowed = max(0, (generic_dof if at_limit else mobility.dof) - n_act)
            unc = _uncontrolled(mech, state, mobility, act, generic, c_rows, perps,
                                clear and at_limit, allowed, scale, tol)
            texts.append(("direct", "direct kinematic singularity: with the actuators locked"
                          " the platform can still move"
                          + (" (within its generic motion)" if cs else "")
                          + ": " + _describe(unc, mobility.platform_motion, mech.length)))
        if under:
            texts.append(("underactuated", f"under-actuated: {counted(n_act, 'actuator')} for"
                          f" {generic_dof} DOF ({counted(generic_dof - n_act, 'motion')}"
                          " uncontrolled by design)"))
    text = "; ".join(t for _, t in texts) if texts else "no singularity"
    return Singularity(iks, dks, cs, under, indices, generic_order, gained + unc,
                       tuple(lost), text, mech.length, limb_indices, gained, unc, limit,
                       tuple(texts))


def _actuation_rows(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                    act: Actuation, redundant: Sequence[bool], scale, tol: float) -> np.ndarray:
    """Shape (actuators, 6): the rows the actuators add to the direct matrix (normalised frame).

    Each actuator's canonical elimination screw; in a kinematically redundant limb, its
    actuation wrenches instead (:func:`urdfscrew.batch.redundant_limbs.actuation_wrenches`,
    the rule of the batch), in the slots of its actuators.
    """
    rows = act.canonical.copy()
    for k, lb in enumerate(mech.limbs):
        slots = [i for i, name in enumerate(act.limbs) if name == lb.name]
        if not (redundant[k] and slots):
            continue
        held = [act.actuators[i] for i in slots]
        w = mech.limb_motion(state, lb, tol, locked=held).reciprocal().rescaled(scale)
        c = mobility.limbs[k].constraint.rescaled(scale)
        rows[slots] = actuation_wrenches(w.normalised_basis[None], c.normalised_basis[None],
                                         len(slots))[0]
    return rows


def _describe(screws: Sequence[Screw], system: ScrewSystem, length: float) -> str:
    """The screws as twists, each axis point nearest the common point of ``system``'s lines."""
    ref = reference_point(system)
    return "; ".join(describe_screw(sc, "twist", length, reference=ref) for sc in screws)


def _uncontrolled(mech: Mechanism, state: Configuration, mobility: MobilityResult,
                  act: Actuation, generic: GenericOrders, c_rows: np.ndarray,
                  perps: np.ndarray, at_limit: bool, allowed: int, scale, tol: float
                  ) -> tuple[Screw, ...]:
    """The locked motion beyond the allowance: one simplest screw per uncontrolled freedom.

    The locked motion within the generic motion (reciprocal of the generic constraint and the
    elimination screws; the velocity-closure locked motion where an actuator does not transmit
    clearly), modulo the limit of the nearby locked motion when under-actuation allows some.
    """
    if at_limit:
        rows = np.vstack([c_rows, perps])
        # √tol: the generic limit's accuracy (urdfscrew.batch.direct_decision)
        locked = ScrewSystem(scale.denormalise(rows), tol=np.sqrt(tol), scale=scale).reciprocal()
    elif mobility.locked_motion is not None:
        locked = mobility.locked_motion
    else:
        return ()
    allowed_sys = None
    if allowed > 0:
        if not is_near(mech, state, generic.nearby):
            generic = generic_platform(mech, state, tol)
        if generic.nearby is not None:
            far = mech.body_motion(generic.nearby, mech.graph.platform, tol=tol,
                                   locked=act.actuators)
            if far.order == allowed:
                allowed_sys = limit_subsystem(locked, allowed, [far])
    return quotient_representatives(locked, allowed_sys)
