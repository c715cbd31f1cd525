"""Singularities at a configuration: inverse (IKS), direct (DKS) and constraint (CS) (seed §4.4).

- **IKS**: a limb loses motion (its motion order is below the most common order at nearby
  configurations, found when the generic order is not given), or an actuator's elimination screw
  is reciprocal to its own joint screw (or none exists, the limb having lost that motion).
  Index ``inverse``: the smallest of (a) the transmissions ``|Sa ∘ Se⊥|`` over the actuators,
  with ``Sa`` and the canonical ``Se⊥`` (:mod:`urdfscrew.actuation`) unit rows of the
  normalised frame, and (b) the *limb motion indices* ``σ_g / σ_1`` of each limb's motion
  decision at its generic order ``g`` (:meth:`urdfscrew.batch.BatchPlan.limb_motion_index`;
  below ``tol`` exactly when the limb's motion order is below ``g``). Both go continuously to
  0 as the singularity is approached, so the index is 0 at every IKS, with or without
  actuators. The per-limb values are in ``limb_indices``.
- **DKS**: with the actuators locked the platform can still move beyond what under-actuation
  explains: ``locked DOF > max(0, DOF − actuators)``. Index: ``σ_k / σ_1`` of the matrix of the
  platform constraint's orthonormal basis and the canonical elimination screws ``Se⊥`` (normalised
  frame), ``k = min(6, rows)``.
- **CS**: the platform constraint order drops below its generic value, so the platform gains
  motion with the actuators free. The generic value is the most common order (ties: the larger)
  at ``samples`` nearby assembled configurations (random steps of ``step`` rad, prismatic joints
  scaled by ``L``, along the mechanism's first-order freedoms, from a fixed seed), or a value the
  caller gives. Index: ``σ_g / σ_1`` of the stacked limb constraint bases
  (normalised frame), ``g`` the generic order (0 at a CS).
- **Under-actuation** (fewer actuators than DOF) is reported as such, not as a singularity.

Every index is unit-free and invariant under rigid motions: all are computed in the normalised
frame of :mod:`urdfscrew.screw_systems`. A flag is raised when its index is below ``tol``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from .actuation import Actuation
from .assembly import assemble
from .batch import BatchPlan
from .errors import AssemblyError
from .finite_motion import coordinate_scales, mechanism_freedoms
from .mechanism import Configuration, Mechanism
from .mobility import MobilityResult
from .screw_systems import ScrewSystem
from .screws import Screw
from .wording import describe_screw, screw_to_dict


@dataclass(frozen=True)
class Singularity:
    """Singularity classification at one configuration.

    Attributes:
        inverse, direct, constraint, underactuated: the flags.
        indices: "inverse", "direct", "constraint": closeness measures (module docstring).
        generic_constraint_order: the platform constraint order away from a CS.
        motions: the uncontrolled (DKS) and gained (CS) platform motions.
        lost: actuators at an IKS.
        limb_indices: per limb, its motion index (empty when the generic limb orders are not
            known).
        text: a sentence per finding.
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

    def to_dict(self) -> dict:
        """JSON-ready form (the "singularity" key of ``analyse --json``)."""
        return {"inverse": self.inverse, "direct": self.direct, "constraint": self.constraint,
                "underactuated": self.underactuated, "indices": dict(self.indices),
                "generic_constraint_order": self.generic_constraint_order,
                "motions": [screw_to_dict(s, "twist", self.length) for s in self.motions],
                "lost": list(self.lost), "text": self.text,
                "limb_indices": list(self.limb_indices)}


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
    sv = np.linalg.svd(rows, compute_uv=False)
    if sv.size < k or sv[0] == 0:
        return 0.0
    return float(sv[k - 1] / sv[0])


def nearby_configurations(mech: Mechanism, state: Configuration, tol: float, samples: int = 4,
                          step: float = 1e-2, seed: int = 0) -> list[Configuration]:
    """Assembled configurations a small random step away along the first-order freedoms.

    Each step is a fixed random joint-space vector (seeded) projected on the freedoms: the
    projector does not depend on the (arbitrary) basis of the freedoms, so the samples, and
    what is derived from them, move with the mechanism under rigid motions.
    """
    theta, _ = mechanism_freedoms(mech, state.q, tol)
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
        try:
            out.append(assemble(mech, q1))
        except AssemblyError:
            continue
    return out


class GenericOrders(NamedTuple):
    """The orders of a mechanism away from singularities, near a configuration.

    Attributes:
        generic_constraint_order: the platform constraint order.
        generic_motion: a nearby platform motion system of that order, or None.
        generic_limb_orders: per limb, its motion order, or None (not known).
    """

    generic_constraint_order: int | None
    generic_motion: ScrewSystem | None = None
    generic_limb_orders: tuple[int, ...] | None = None


def generic_platform(mech: Mechanism, state: Configuration, tol: float, samples: int = 4
                     ) -> GenericOrders:
    """Generic values near ``state``.

    Returns:
        The :class:`GenericOrders`. Each generic value is the most common one among the
        nearby configurations (ties: the larger); this configuration's own only when no nearby
        configuration assembles. So a configuration whose constraint order is raised (e.g. a
        limb at an inverse singularity) does not lift the generic value.
    """
    def systems(st):
        motions = [mech.limb_motion(st, lb, tol) for lb in mech.limbs]
        pc = motions[0].reciprocal()
        for m in motions[1:]:
            pc = pc.union(m.reciprocal())
        return pc, tuple(m.order for m in motions)

    found = [systems(st) for st in nearby_configurations(mech, state, tol, samples)]
    if not found:
        pc, limb_orders = systems(state)
        return GenericOrders(pc.order, pc.reciprocal(), limb_orders)

    def mode(values):
        return max(set(values), key=lambda v: (values.count(v), v))

    orders = [pc.order for pc, _ in found]
    generic = mode(orders)
    pc = next(p for p, _ in found if p.order == generic)
    limbs = tuple(mode([lo[k] for _, lo in found]) for k in range(len(mech.limbs)))
    return GenericOrders(generic, pc.reciprocal(), limbs)


def classify(mech: Mechanism, state: Configuration, mobility: MobilityResult,
             act: Actuation | None, tol: float, generic_constraint_order: int | None = None,
             generic_motion: ScrewSystem | None = None,
             generic_limb_orders: Sequence[int] | None = None) -> Singularity:
    """Classify the configuration (module docstring)."""
    if generic_constraint_order is None:
        generic_constraint_order, generic_motion, generic_limb_orders = generic_platform(
            mech, state, tol)
    generic_order = generic_constraint_order
    limb_generic = generic_limb_orders
    scale = mech.scale(state)
    texts, motions, lost = [], [], []
    # Constraint singularity.
    k_stack = constraint_stack([lb.constraint for lb in mobility.limbs])
    cs_index = ratio_index(k_stack, generic_order)
    cs = mobility.constraint_order < generic_order
    if cs:
        if generic_motion is None:
            generic_motion = generic_platform(mech, state, tol).generic_motion
        gained = _gained(mobility.platform_motion, generic_motion)
        motions += gained
        texts.append(f"constraint singularity: the platform constraint order drops from"
                     f" {generic_order} to {mobility.constraint_order}; the platform gains "
                     + "; ".join(describe_screw(g, "twist", mech.length) for g in gained))
    losing = []
    limb_indices: tuple[float, ...] = ()
    if limb_generic is not None:
        orders, limb_idx = BatchPlan(mech, ()).limb_motions(state.q[None], limb_generic, tol)
        limb_indices = tuple(float(x) for x in limb_idx[0])
        for lb, g, order in zip(mobility.limbs, limb_generic, orders[0], strict=True):
            if order < g:
                losing.append(f"{lb.name} loses {g - order} motion(s) (its motion"
                              f" order drops from {g} to {order})")
    n_act = 0 if act is None else len(act.actuators)
    generic_dof = 6 - generic_order
    under = act is not None and n_act < generic_dof
    iks = bool(losing)
    dks = False
    if losing:
        texts.append("inverse kinematic singularity: " + "; ".join(losing))
    indices = {"constraint": cs_index}
    if limb_indices:
        indices["inverse"] = min(limb_indices)
    if act is not None:
        trans = list(act.transmission)
        indices["inverse"] = min([*trans, *limb_indices, 1.0])
        for a, se, t in zip(act.actuators, act.elimination_screws, trans, strict=True):
            if se is None or t < tol:
                lost.append(a)
        if lost:
            iks = True
            who = ("actuator " + lost[0] + " cannot move the platform" if len(lost) == 1 else
                   "actuators " + ", ".join(lost) + " cannot move the platform independently")
            texts.append(f"inverse kinematic singularity: {who} (elimination screw reciprocal"
                         " to the joint screw: the limb has lost a motion)")
        pc = mobility.platform_constraint.rescaled(scale)
        perps = act.canonical[np.linalg.norm(act.canonical, axis=1) > 0]
        arr = np.vstack([pc.normalised_basis, perps])
        indices["direct"] = ratio_index(arr, min(6, arr.shape[0]))
        locked = mobility.locked_dof or 0
        allowed = max(0, mobility.dof - n_act)
        if locked > allowed:
            dks = True
            lm = mobility.locked_motion
            unc = list(lm.interpretable_basis()) if lm is not None else []
            motions += unc
            texts.append("direct kinematic singularity: with the actuators locked the platform"
                         " can still move: "
                         + "; ".join(describe_screw(u, "twist", mech.length) for u in unc))
        if under:
            texts.append(f"under-actuated: {n_act} actuators for {generic_dof} DOF"
                         f" ({generic_dof - n_act} motion(s) uncontrolled by design)")
    text = "; ".join(texts) if texts else "no singularity"
    return Singularity(iks, dks, cs, under, indices, generic_order, tuple(motions),
                       tuple(lost), text, mech.length, limb_indices)


def _gained(here: ScrewSystem, generic: ScrewSystem | None) -> list[Screw]:
    """Motions of ``here`` outside the nearby generic motion system."""
    if generic is None or generic.order >= here.order:
        return list(here.interpretable_basis())
    b = here.normalised_basis
    g = generic.normalised_basis
    resid = b - (b @ g.T) @ g
    _, _, vt = np.linalg.svd(resid, full_matrices=False)
    extra = vt[: here.order - generic.order]
    extra = extra - (extra @ g.T) @ g  # keep inside `here`, away from `generic`
    extra = (extra @ b.T) @ b
    sys_ = ScrewSystem.from_normalised_rows(extra, here.scale, here.tol)
    return list(sys_.interpretable_basis())
