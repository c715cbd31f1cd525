"""Mobility: the exact DOF of a platform, its type, and the constraints behind it (seed §4.2).

The procedure of the seed's Fig. 9, at one configuration:

1. each limb's motion system (internal loops closed) and its constraint system (reciprocal);
2. the platform constraint system is the union of the limb constraint systems; the redundant
   (common or over-) constraints number ``Σ limb constraint orders − platform constraint order``;
3. the platform motion system is its reciprocal: ``dof = order``,
   ``translations = dim(M ∩ couples)``, ``rotations = dof − translations``.

Beyond that, for a mechanism: its own mobility from all loop-closure equations at once, the idle
DOF (mechanism − platform), the spatial Grübler–Kutzbach count, whether the platform motion
system is closed under the Lie bracket (a subalgebra, as the motions of a subgroup are: 3T,
spherical, Schoenflies, planar; necessary for the motion type to persist, not sufficient: a
1-system is always closed) and a finite-motion check (:mod:`urdfscrew.analysis.finite_motion`).

The Lie bracket of twists ``(ω ; v)`` is ``[ξ1, ξ2] = (ω1 × ω2 ; ω1 × v2 − ω2 × v1)``; it is
tested in the normalised frame of the system (a shift of origin and a change of unit are Lie
algebra automorphisms), a bracket counting as inside when its distance from the system is below
``10 × tol`` times its norm.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..errors import AnalysisError, UsageError
from ..screws import rank_decisions as rd
from ..screws.systems import Scale, ScrewSystem

if TYPE_CHECKING:
    from ..mechanism.mechanism import Mechanism
    from .finite_motion import FiniteMotionResult
    from .redundancy import ActuationRedundancy, IdleKinds
from ..screws.screw import check_rows, lie_bracket
from ..screws.wording import screw_to_dict


@dataclass(frozen=True)
class LimbMobility:
    """One limb's systems.

    Attributes:
        name: limb name.
        joints: its joints' labels.
        motion: platform twists the limb allows (internal loops closed).
        constraint: the wrenches it exerts on the platform (reciprocal of ``motion``).
    """

    name: str
    joints: tuple[str, ...]
    motion: ScrewSystem
    constraint: ScrewSystem

    def to_dict(self) -> dict:
        """JSON-ready form (keys of ``analyse --json``'s "limbs" entries)."""
        L = self.constraint.scale.length
        return {
            "name": self.name,
            "joints": list(self.joints),
            "motion_order": self.motion.order,
            "constraint_order": self.constraint.order,
            "constraints": [screw_to_dict(s, "wrench", L)
                            for s in self.constraint.interpretable_basis()],
            "constraint_name": self.constraint.name("wrench"),
            "singular_values": self.motion.singular_values.tolist(),
        }


@dataclass(frozen=True)
class MobilityResult:
    """The mobility of a platform.

    Attributes:
        limbs: per-limb systems.
        platform_constraint: union of the limb constraint systems.
        platform_motion: its reciprocal.
        dof, translations, rotations: of ``platform_motion``.
        constraint_order: order of ``platform_constraint``.
        redundant_constraints: Σ limb constraint orders − ``constraint_order``.
        lie_closed: ``platform_motion`` closed under the Lie bracket.
        actuated: per limb, the actuated joint indices or labels (None if not given).
        locked_dof: platform DOF with the actuated joints locked (None if not given).
        locked_motion: the platform motion system with the actuators locked (or None).
        mechanism: the mechanism's own first-order mobility (for screw-level input from the
            screws alone: :func:`platform_mobility`).
        idle: ``mechanism − dof``, the freedoms that leave the platform still.
        grubler_kutzbach: the spatial Grübler–Kutzbach count (None for screw-level input).
        finite: the finite-motion check (None if not run).
        tol: rank tolerance; length: characteristic length (model units).
        idle_kinds: the idle freedoms by kind (self-motion, appendage, spin in a loop;
            :mod:`urdfscrew.analysis.redundancy`); None for screw-level input.
        redundancy: the actuation redundancy, when there are more actuators than the platform
            freedoms they control; else None.
    """

    limbs: tuple[LimbMobility, ...]
    platform_constraint: ScrewSystem
    platform_motion: ScrewSystem
    redundant_constraints: int
    lie_closed: bool
    tol: float
    length: float
    actuated: tuple | None = None
    locked_dof: int | None = None
    locked_motion: ScrewSystem | None = None
    mechanism: int | None = None
    idle: int | None = None
    grubler_kutzbach: int | None = None
    finite: FiniteMotionResult | None = None
    mechanism_singular_values: tuple[float, ...] = ()
    idle_kinds: IdleKinds | None = None
    redundancy: ActuationRedundancy | None = None

    @property
    def dof(self) -> int:
        """Platform degrees of freedom."""
        return self.platform_motion.order

    @property
    def translations(self) -> int:
        """Pure translations in the platform motion system."""
        return self.platform_motion.translations

    @property
    def rotations(self) -> int:
        """``dof − translations``."""
        return self.platform_motion.rotations

    @property
    def constraint_order(self) -> int:
        """Order of the platform constraint system."""
        return self.platform_constraint.order

    @property
    def motion_type(self) -> str:
        """E.g. ``"1T2R"``."""
        return f"{self.translations}T{self.rotations}R"

    @property
    def marginal(self) -> bool:
        """True if any rank decision behind the result lies near the tolerance."""
        systems = [self.platform_motion, self.platform_constraint]
        systems += [lb.motion for lb in self.limbs]
        if self.locked_motion is not None:
            systems.append(self.locked_motion)
        return any(s.marginal for s in systems)

    def to_dict(self) -> dict:
        """JSON-ready form (the "mobility", "limbs", "platform" keys of ``analyse --json``)."""
        L = self.length
        return {
            "mobility": {
                "platform": self.dof,
                "translations": self.translations,
                "rotations": self.rotations,
                "type": self.motion_type,
                "mechanism": self.mechanism,
                "idle": self.idle,
                "idle_kinds": None if self.idle_kinds is None else self.idle_kinds.to_dict(),
                "redundant_constraints": self.redundant_constraints,
                "grubler_kutzbach": self.grubler_kutzbach,
                "lie_closed": self.lie_closed,
                "finite": None if self.finite is None else self.finite.all_finite,
                "locked_dof": self.locked_dof,
                "marginal": self.marginal,
                "actuation_redundancy": (None if self.redundancy is None
                                         else self.redundancy.to_dict()),
            },
            "limbs": [lb.to_dict() for lb in self.limbs],
            "platform": {
                "constraint_order": self.constraint_order,
                "constraints": [screw_to_dict(s, "wrench", L)
                                for s in self.platform_constraint.interpretable_basis()],
                "constraint_name": self.platform_constraint.name("wrench"),
                "motion_order": self.dof,
                "motions": [screw_to_dict(s, "twist", L)
                            for s in self.platform_motion.interpretable_basis()],
                "motion_name": self.platform_motion.name("twist"),
            },
            "finite_motion": None if self.finite is None else self.finite.to_dict(),
            "tolerance": {
                "rank": self.tol,
                "length": L,
                "platform_constraint_singular_values":
                    self.platform_constraint.singular_values.tolist(),
                "platform_motion_direction_singular_values":
                    self.platform_motion.direction_singular_values.tolist(),
                "mechanism_singular_values": list(self.mechanism_singular_values),
            },
        }


__all__ = ["LimbMobility", "MobilityResult", "is_lie_closed", "lie_bracket"]


def is_lie_closed(system: ScrewSystem) -> bool:
    """True if every bracket of two members of ``system`` lies in it (a Lie subalgebra).

    The rule is :func:`urdfscrew.screws.rank_decisions.lie_closed` (normalised frame).
    """
    return bool(rd.lie_closed(system.normalised_basis, None, system.tol))


def combine_limbs(limbs: Sequence[LimbMobility], tol: float, length: float, **extra: object
                  ) -> MobilityResult:
    """Steps 2–3 of the procedure from the limb systems."""
    if not limbs:
        raise AnalysisError("no limb joins the base to the platform")
    # One decision over all limb constraints at once (not pairwise unions), so the singular
    # values behind the platform constraint order do not depend on the order of the limbs.
    first = limbs[0].constraint
    scale = first.scale
    rows = np.vstack([lb.constraint.rescaled(scale).basis for lb in limbs]).reshape(-1, 6)
    pc = ScrewSystem(rows, tol=first.tol, scale=scale)
    pm = pc.reciprocal()
    redundant = sum(lb.constraint.order for lb in limbs) - pc.order
    return MobilityResult(tuple(limbs), pc, pm, redundant, is_lie_closed(pm), tol, length,
                          **extra)


def platform_mobility(limbs: Sequence[object], actuated: Sequence[Sequence[int]] | None = None,
                      length: float | None = None, centre: object | None = None,
                      tol: float | None = None) -> MobilityResult:
    """Mobility of a platform held by serial limbs given as joint screws.

    Args:
        limbs: per limb, array-like (k_i, 6): its joint twists in ray coordinates (world frame).
            Each limb is taken as a serial chain: its motion system is their span.
        actuated: per limb, indices of its actuated joints (or None).
        length, centre: the normalised frame (default: derived from all the screws together).
        tol: rank tolerance.

    Returns:
        A :class:`MobilityResult`; ``grubler_kutzbach`` is None.

    The mechanism's first-order mobility and its idle freedoms come from the screws alone.
    With ``S_i`` the ``n_i × 6`` matrix of limb ``i``'s joint screws (rows) and ``θ_i`` its joint
    rates, the limbs hold one platform twist ``t`` when ``S_iᵀ θ_i = t`` for every ``i``; the
    mechanism mobility is the dimension of the solutions ``(θ_1, …, θ_k)`` (``t`` is then
    ``S_1ᵀ θ_1``). A twist ``t`` is reached by limb ``i`` iff it lies in the limb's motion system
    ``M_i = span(S_i)``, so the twists of the solutions fill ``M = ∩ M_i``, the platform motion
    system (reciprocal of the union of the limb constraints); for each such ``t`` the rates
    ``θ_i`` are a particular solution plus ``ker S_iᵀ``, of dimension ``n_i − rank S_i``. Hence::

        mechanism = dim M + Σ_i (n_i − rank S_i),    idle = mechanism − dof = Σ_i (n_i − rank S_i)

    (``rank S_i`` = the limb's motion order): the idle freedoms move joints without moving the
    platform, e.g. an S–P–S leg spinning about its S–S line, or the self-motion of a limb with
    more joints than its motion order. Every rank is the order of a :class:`ScrewSystem` decided
    in the common normalised frame with ``tol``, so ``idle`` is never negative and
    ``mechanism − dof`` is exactly ``idle``.
    """
    rows = [check_rows(lb, f"limb {i + 1} screws") for i, lb in enumerate(limbs)]
    if not rows:
        raise UsageError("platform_mobility needs at least one limb")
    allrows = np.vstack(rows)
    if length is None:
        scale = Scale.from_rows(allrows, tol)
        if centre is not None:
            scale = Scale.given(scale.length, centre)
    else:
        scale = Scale.given(length, (0.0, 0.0, 0.0) if centre is None else centre)
    systems = []
    for i, r in enumerate(rows):
        m = ScrewSystem(r, tol=tol, scale=scale)
        systems.append(LimbMobility(f"limb {i + 1}", tuple(str(k) for k in range(len(r))), m,
                                    m.reciprocal()))
    tol_used = systems[0].motion.tol
    extra: dict = {}
    if actuated is not None:
        if len(actuated) != len(rows):
            raise UsageError(f"actuated has {len(actuated)} entries for {len(rows)} limbs")
        locked_limbs = []
        for i, (r, act) in enumerate(zip(rows, actuated, strict=True)):
            idx = [int(a) for a in (act or [])]
            for a in idx:
                if not 0 <= a < len(r):
                    raise UsageError(f"limb {i + 1}: actuated joint index {a} out of range"
                                     f" 0..{len(r) - 1}")
            keep = [k for k in range(len(r)) if k not in idx]
            m = ScrewSystem(r[keep], tol=tol, scale=scale)
            locked_limbs.append(m.reciprocal())
        lc = locked_limbs[0]
        for c in locked_limbs[1:]:
            lc = lc.union(c)
        lm = lc.reciprocal()
        extra = {"actuated": tuple(tuple(int(a) for a in (act or [])) for act in actuated),
                 "locked_dof": lm.order, "locked_motion": lm}
    idle = sum(len(r) - lb.motion.order for r, lb in zip(rows, systems, strict=True))
    result = combine_limbs(systems, tol_used, scale.length, **extra)
    return replace(result, mechanism=result.dof + idle, idle=idle)


def grubler_kutzbach(mech: Mechanism) -> int:
    """The spatial Grübler–Kutzbach mobility ``6 (n − 1 − j) + Σ f − c`` of the graph.

    ``n`` bodies (base included), ``j`` joints, ``f`` their freedoms, ``c`` the mimic couplings
    (one equation each: a mimic joint moves with the joint it follows).
    """
    g = mech.graph
    n = len(g.bodies)
    j = len(g.edges)
    # A mimic joint is a joint (its freedom counted in f) plus one coupling equation with the
    # joint it follows: it adds no freedom of its own.
    f = sum(len(e.dofs) for e in g.edges) - sum(1 for e in g.edges if e.name in mech.mimic)
    return 6 * (n - 1 - j) + f
