"""``analyse``: the mobility of a mechanism at one assembled configuration.

Ties the mechanism layer to :mod:`urdfscrew.analysis.mobility`: limb motion systems come from
velocity closure over each limb's joints (internal loops closed), the mechanism's own mobility from
the null space of all loop-closure equations (:mod:`urdfscrew.analysis.finite_motion`), and the
Grübler–Kutzbach count from the kinematic graph: ``6 (n − 1 − j) + Σ f`` with ``n`` rigid
bodies (base included), ``j`` joints and ``f`` their freedoms.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..batch.coupled_limbs import coupling_note, cross_limb_mimics
from ..batch.redundant_limbs import limb_freedoms, serial_limbs
from ..closure.equations import check_closed
from ..closure.freedoms import mechanism_freedoms
from ..errors import AnalysisError
from ..mechanism.joint_limits import outside_limits
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws import rank_decisions as rd
from ..screws.systems import DEFAULT_TOL, ScrewSystem, check_tol
from .actuation import Actuation, actuation
from .coupled_analysis import analyse_coupled
from .file_precision import PrecisionReport, file_precision_report
from .finite_motion import finite_motion
from .linkage import LinkageMobility, linkage_mobility
from .mobility import LimbMobility, MobilityResult, combine_limbs, grubler_kutzbach
from .redundancy import idle_and_redundancy
from .singularities import (
    GenericOrders,
    Singularity,
    batch_plan,
    classify,
    constraint_stack,
    generic_platform,
    nearby_configurations,
    ratio_index,
)
from .transmission import Transmission
from .transmission_stacked import transmission


@dataclass(frozen=True)
class Analysis:
    """The result of :func:`analyse`.

    Attributes:
        model: the mechanism's name.
        configuration: where it was analysed.
        actuators: the actuated joints used (empty: none).
        mobility: the platform's mobility (with mechanism mobility, idle DOF, GK); None for a
            mechanism without a platform.
        linkage: for a mechanism without a platform, its mobility per loop group
            (:mod:`urdfscrew.analysis.linkage`); else None.
        actuation, singularity: the Jacobians and the singularity flags (with actuators).
        reader: the reader that read the model file (:data:`urdfscrew.formats.registry.READERS`).
        warnings: what the reader noticed (one line each).
        mounting: how the mechanism was mounted (:class:`urdfscrew.closure.mounting.Mounting`) when
            its file drew it unassembled, else None.
        platform_pose: the platform's pose at the configuration, ``(x, y, z, roll, pitch,
            yaw)`` (length units, URDF roll-pitch-yaw in radians: the convention of
            :func:`urdfscrew.mechanism.poses.pose_se3`); None without a platform.
        transmission: the transmission and constraint indices of the actuators
            (:mod:`urdfscrew.analysis.transmission`); None without actuators.
        platform_fallback: why the file's default platform was given up and the mechanism
            analysed as a linkage (one line:
            :func:`urdfscrew.mechanism.loading.linkage_if_actuators_outside`), else None.
        file_precision: the rank decisions within the file's written precision
            (:mod:`urdfscrew.analysis.file_precision`), None for an exact file.
    """

    model: str
    configuration: Configuration
    actuators: tuple[str, ...]
    mobility: MobilityResult | None
    actuation: Actuation | None = None
    singularity: Singularity | None = None
    linkage: LinkageMobility | None = None
    reader: str = "urdfscrew"
    warnings: tuple[str, ...] = ()
    mounting: object | None = None
    platform_pose: tuple[float, ...] | None = None
    transmission: Transmission | None = None
    platform_fallback: str | None = None
    file_precision: PrecisionReport | None = None

    def __repr__(self) -> str:
        """A short summary (the systems and arrays are not printed; see :meth:`to_dict`)."""
        if self.mobility is None:
            what = ("linkage" if self.linkage is None
                    else f"linkage, mobility={self.linkage.mechanism}")
        else:
            what = f"dof={self.mobility.dof}, motion_type={self.mobility.motion_type!r}"
        return (f"Analysis(model={self.model!r}, {what}, singular={self.singular},"
                f" actuators={self.actuators!r})")

    @property
    def singular(self) -> bool:
        """True at a singular configuration.

        A flag (IKS, DKS, CS) is on, or the platform DOF differs from its generic value
        (``6 −`` the generic constraint order).
        """
        s = self.singularity
        if s is None:
            return False
        return (s.inverse or s.direct or s.constraint
                or self.mobility.dof != 6 - s.generic_constraint_order)

    @property
    def lie_reason(self) -> str | None:
        """Why the platform motion is not Lie closed (the ``lie_reason`` of the JSON).

        None when it is closed; ``"singular"`` at a singular configuration (:attr:`singular`),
        where the bracket test sees the motion lost or gained there, not the motion type;
        ``"parasitic"`` otherwise (the axes move with the pose).
        """
        if self.mobility is None or self.mobility.lie_closed:
            return None
        return "singular" if self.singular else "parasitic"

    def pose_dict(self) -> dict:
        """The pose keys of the JSON's ``configuration`` (docs/analysis.md).

        ``platform_pose`` (by name, or None without a platform), ``pose_deviation``, and for a
        configuration assembled to a pose ``pose_given`` (the coordinates given, with their
        target values), ``pose_held`` (for a named pose, the free coordinates it did not
        name, held at the starting configuration's values: empty when none) and
        ``pose_followed`` (the others, with the values they took: empty for a six-number
        pose); all None otherwise.
        """
        c = self.configuration
        pose = None if self.platform_pose is None else dict(zip(
            ("x", "y", "z", "roll", "pitch", "yaw"), self.platform_pose, strict=True))
        given = None if c.pose_target is None else dict(c.pose_target)
        held = None if given is None else dict(c.pose_held or {})
        followed = None if given is None or pose is None else {
            k: v for k, v in pose.items() if k not in given and k not in held}
        return {"platform_pose": pose, "pose_deviation": c.pose_deviation,
                "pose_given": given, "pose_held": held, "pose_followed": followed}

    def to_dict(self) -> dict:
        """The JSON of ``urdfscrew analyse --json`` (keys documented in the README)."""
        d = {"model": self.model,
             "reader": self.reader,
             "warnings": list(self.warnings),
             "platform_fallback": self.platform_fallback,
             "configuration": {"q": self.configuration.q.tolist(),
                               "residual": self.configuration.residual,
                               "iterations": self.configuration.iterations,
                               "mounting": (None if self.mounting is None
                                            else self.mounting.to_dict()),
                               "actuator_deviation": self.configuration.actuator_deviation,
                               "note": self.configuration.note,
                               **self.pose_dict()},
             "actuators": list(self.actuators)}
        if self.mobility is None:
            if self.linkage is not None:
                d.update(self.linkage.to_dict())
            return d
        d.update(self.mobility.to_dict())
        d["mobility"]["lie_reason"] = self.lie_reason
        if self.actuation is not None:
            d["jacobian"] = self.actuation.to_dict()
        if self.singularity is not None:
            d["singularity"] = self.singularity.to_dict()
        if self.transmission is not None:
            d["transmission"] = self.transmission.to_dict()
        if self.file_precision is not None and self.file_precision.decisions:
            d["file_precision"] = self.file_precision.to_dict()  # and a flag on each decision
            for p in self.file_precision.decisions:
                if p.key.startswith("limbs."):
                    d["limbs"][int(p.key[6:])]["within_file_precision"] = True
                elif p.key == "locked":
                    d["mobility"]["locked_within_file_precision"] = True
                else:
                    d[{"finite": "finite_motion"}.get(p.key, p.key)]["within_file_precision"] = True
        return d


def analyse(mech: Mechanism, state: Configuration | None = None,
            actuators: Sequence[str] | None = None, tol: float | None = None,
            finite: bool = True, singularities: bool = True,
            generic_constraint_order: int | None = None,
            generic_limb_orders: Sequence[int] | None = None,
            transmission_indices: bool = True, redundancy: bool = True) -> Analysis:
    """Mobility analysis of ``mech`` at ``state`` (default: assembled from the drawn pose).

    Args:
        mech: the mechanism (it must have a platform).
        state: an assembled configuration: its loops must close to the assembly tolerance
            (``1e-10 L``, :data:`~urdfscrew.closure.equations.ASSEMBLY_TOL`), checked here;
            assemble a q with ``mech.assemble(q=...)`` first.
        actuators: actuated joint names (default: the model's ``<actuator>`` elements; an
            empty sequence for none).
        tol: rank tolerance (default :data:`~urdfscrew.screws.systems.DEFAULT_TOL`).
        finite: run the finite-motion check.
        singularities: classify singularities (always done when actuators are given).
        generic_constraint_order: the platform constraint order away from constraint
            singularities (default: found from nearby configurations).
        generic_limb_orders: per limb, its motion order away from singularities (with a given
            ``generic_constraint_order``; default: found from nearby configurations, or not
            checked when ``generic_constraint_order`` is given).
        transmission_indices: compute the transmission and constraint indices
            (``transmission``; False: None there, as for a sweep's event descriptions, which
            do not use them).
        redundancy: find the idle motions' kinds and the actuation's redundancy
            (``mobility.idle_kinds``, ``mobility.redundancy``; False: left empty and None, as
            for a sweep's or a map's event descriptions, which read only the singularity; the
            classification does not depend on them).

    Without a platform the result holds the linkage analysis (:mod:`urdfscrew.analysis.linkage`) in
    ``linkage`` and ``mobility`` is None.

    Raises:
        AnalysisError: no limb joins base and platform, or a model with no movable joint and
            no platform (nothing to analyse).
        AssemblyError: ``state`` does not close the loops (the message names the worst loop
            and its residual): a result there would describe a mechanism that is not there.

    The systems of one configuration are derived once per call
    (:meth:`~urdfscrew.mechanism.mechanism.Mechanism.memoised`), and the generic orders are
    decided in one batch (:func:`generic_orders`), or taken as the orders here where those
    are at their structural bounds with a clear margin (:func:`orders_at_bounds`: no nearby
    configuration closed); for many configurations,
    :func:`~urdfscrew.analysis.many.analyse_many` runs the batched engine on all of them.
    """
    with mech.memoised():
        return _analyse(mech, state, actuators, tol, finite, singularities,
                        generic_constraint_order, generic_limb_orders, transmission_indices,
                        redundancy)


def _analyse(mech: Mechanism, state: Configuration | None, actuators: Sequence[str] | None,
             tol: float | None, finite: bool, singularities: bool,
             generic_constraint_order: int | None,
             generic_limb_orders: Sequence[int] | None,
             transmission_indices: bool = True, redundancy: bool = True) -> Analysis:
    """:func:`analyse` (its arguments, in order)."""
    tol = check_tol(tol if tol is not None else DEFAULT_TOL)
    if mech.platform is None and not mech.free_joints:
        raise AnalysisError(f"{mech.name}: nothing to analyse: no movable joint and no"
                            " platform; add joints, or <mechanism base=... platform=...>")
    if state is None:
        state = mech.assemble()
    else:
        check_closed(mech, mech.check_q(state.q))
    # A file closed at its precision (closure.mounting.FilePrecision) decides above its rounding.
    tol = max(tol, mech.rank_floor)
    acts = mech.resolve_actuators(actuators)
    if mech.platform is None:
        fm = finite_motion(mech, state, tol) if finite else None
        return Analysis(mech.name, state, acts, None,
                        linkage=linkage_mobility(mech, state, acts, tol, fm),
                        reader=mech.reader, warnings=_warnings(mech, state),
                        mounting=mech.mounting, platform_fallback=mech.platform_fallback)
    limbs = _limb_mobilities(mech, state, tol)
    theta, sv = mechanism_freedoms(mech, state.q, tol)
    extra: dict = {
        "mechanism": int(theta.shape[0]),
        "grubler_kutzbach": grubler_kutzbach(mech),
        "mechanism_singular_values": tuple(float(x) for x in np.atleast_1d(sv)),
    }
    if finite:
        extra["finite"] = finite_motion(mech, state, tol)
    if cross_limb_mimics(mech):  # limbs coupled by a mimic joint: the limb-wise rule fails
        return _coupled(mech, state, limbs, acts, tol, theta, sv, generic_constraint_order,
                        singularities, extra)
    result = combine_limbs(limbs, tol, mech.length, **extra)
    result = _with_idle(result)
    if redundancy:
        kinds, found = idle_and_redundancy(mech, state, result.idle or 0, result.dof, acts, tol)
        result = replace(result, idle_kinds=kinds, redundancy=found)
    result, act, sing = _classification(mech, state, result, acts, tol, singularities,
                                        generic_constraint_order, generic_limb_orders, theta)
    if (result.redundancy is not None and sing is not None
            and (sing.inverse or sing.direct or sing.constraint)):
        result = replace(result, redundancy=replace(result.redundancy, at_singularity=True))
    trans = None if act is None or not transmission_indices else transmission(
        mech, state, result, act, sing.generic_constraint_order, tol, theta)
    if _nothing_to_tell(sing, result.dof):
        sing = replace(sing, text=structure_text(result.mechanism, acts))
    precision = file_precision_report(mech, state, result, tol)
    line = None if precision is None else precision.warning()
    return Analysis(mech.name, state, acts, result, act, sing, reader=mech.reader,
                    warnings=_warnings(mech, state, line), mounting=mech.mounting,
                    file_precision=precision,
                    platform_pose=tuple(float(v) for v in mech.platform_xyzrpy(state.q)),
                    transmission=trans)


def singularity_at(mech: Mechanism, state: Configuration, actuators: Sequence[str],
                   tol: float, generic_constraint_order: int | None,
                   generic_limb_orders: Sequence[int] | None) -> Singularity | None:
    """The singularity :func:`analyse` finds at ``state``, computed alone.

    ``analyse(mech, state, actuators, tol, finite=False, singularities=True, ...)`` with the
    given generic orders, its ``singularity`` only: the limb systems, their union, the
    actuation and the classification, without what the classification does not read (the
    mechanism's own freedoms, needed only for a structure's text; the transmission indices,
    the redundancy, the warnings, the platform pose). The same functions on the same inputs,
    so the same result (a sweep's or a map's event description reads only this). Limbs coupled
    by a mimic joint, or no platform: the full analysis' singularity.

    Raises:
        as :func:`analyse`.
    """
    with mech.memoised():
        return _singularity(mech, state, actuators, tol, generic_constraint_order,
                            generic_limb_orders)


def _singularity(mech: Mechanism, state: Configuration, actuators: Sequence[str],
                 tol: float | None, generic_constraint_order: int | None,
                 generic_limb_orders: Sequence[int] | None) -> Singularity | None:
    """:func:`singularity_at` (its arguments, in order), within its memo."""
    tol = check_tol(tol if tol is not None else DEFAULT_TOL)
    if mech.platform is None or cross_limb_mimics(mech):
        return _analyse(mech, state, actuators, tol, False, True, generic_constraint_order,
                        generic_limb_orders, False, False).singularity
    check_closed(mech, mech.check_q(state.q))
    tol = max(tol, mech.rank_floor)
    acts = mech.resolve_actuators(actuators)
    result = combine_limbs(_limb_mobilities(mech, state, tol), tol, mech.length)
    result, _, sing = _classification(mech, state, result, acts, tol, True,
                                      generic_constraint_order, generic_limb_orders, None)
    if _nothing_to_tell(sing, result.dof):
        theta = mechanism_freedoms(mech, state.q, tol)[0]
        sing = replace(sing, text=structure_text(int(theta.shape[0]), acts))
    return sing


def _limb_mobilities(mech: Mechanism, state: Configuration, tol: float) -> list[LimbMobility]:
    """Each limb's motion and constraint systems at ``state`` (step 1 of the procedure).

    Raises:
        AnalysisError: no limb joins the base to the platform.
    """
    limbs = []
    for lb in mech.limbs:
        motion = mech.limb_motion(state, lb, tol)
        limbs.append(LimbMobility(lb.name, lb.joints, motion, motion.reciprocal()))
    if not limbs:
        raise AnalysisError(f"{mech.name}: no limb joins the base to the platform")
    return limbs


def _classification(mech: Mechanism, state: Configuration, result: MobilityResult,
                    acts: tuple[str, ...], tol: float, singularities: bool,
                    generic_constraint_order: int | None,
                    generic_limb_orders: Sequence[int] | None, theta: np.ndarray | None
                    ) -> tuple[MobilityResult, Actuation | None, Singularity | None]:
    """The actuation, the locked motion and the singularity of :func:`analyse`.

    ``theta``: the first-order freedoms at ``state``, when known (else found where the generic
    orders are). Returns ``result`` with the locked motion, the actuation (None without
    actuators) and the singularity (None without actuators unless ``singularities``).
    """
    act = sing = here = None
    if generic_constraint_order is None and (acts or singularities):
        generic, here = generic_orders_here(mech, state, tol, theta)
        generic_constraint_order = generic.generic_constraint_order
        generic_limb_orders = generic.generic_limb_orders
    elif generic_limb_orders is not None and (acts or singularities):
        # given orders (a sweep's): the limb decisions here on the mechanism's own screws
        # rather than a forward-kinematics pass of the batch (equal to round-off)
        b = decisions_here(mech, state, tol)
        here = (np.asarray(b.limb_orders, dtype=int)[0],
                b.indices(tuple(int(g) for g in generic_limb_orders))[0])
    if acts:
        act = actuation(mech, state, acts, result.platform_constraint, tol)
        locked = locked_motion(mech, state, acts, result, act, tol)
        result = replace(result, actuated=acts, locked_dof=locked.order, locked_motion=locked)
        sing = classify(mech, state, result, act, tol, generic_constraint_order,
                        generic_limb_orders=generic_limb_orders, limb_here=here)
    elif singularities:
        sing = classify(mech, state, result, None, tol, generic_constraint_order,
                        generic_limb_orders=generic_limb_orders, limb_here=here)
    return result, act, sing


def _warnings(mech: Mechanism, state: Configuration, *lines: str | None) -> tuple[str, ...]:
    """The warnings of an analysis: the mechanism's, ``lines``, then the joints off limits.

    ``lines`` None are left out; the joints beyond their file's limits
    (:mod:`urdfscrew.mechanism.joint_limits`) in one line, which says limits are not imposed.
    """
    out = [*mech.warnings, *(x for x in lines if x)]
    beyond = outside_limits(mech, state.q)
    if beyond:
        out.append("; ".join(b.words() for b in beyond) + ": joint limits are not imposed (the"
                   " analysis is of the kinematics; start from --q within them to stay there)")
    return tuple(out)


def _coupled(mech: Mechanism, state: Configuration, limbs: list, acts: tuple[str, ...],
             tol: float, theta: np.ndarray, sv: np.ndarray, generic_constraint_order,
             singularities: bool, extra: dict) -> Analysis:
    """:func:`analyse` of limbs coupled by mimic joints (:mod:`.coupled_analysis`)."""
    result, sing = analyse_coupled(mech, state, limbs, acts, tol, theta, sv,
                                   generic_constraint_order, singularities, **extra)
    kinds, redundancy = idle_and_redundancy(mech, state, result.idle, result.dof, acts, tol)
    result = replace(result, idle_kinds=kinds, redundancy=redundancy)
    if _nothing_to_tell(sing, result.dof):
        sing = replace(sing, text=structure_text(result.mechanism, acts))
    return Analysis(mech.name, state, acts, result, None, sing, reader=mech.reader,
                    warnings=_warnings(mech, state, coupling_note(mech)), mounting=mech.mounting,
                    platform_pose=tuple(float(v) for v in mech.platform_xyzrpy(state.q)))


def _nothing_to_tell(sing: Singularity | None, dof: int) -> bool:
    """Whether the platform cannot move and nothing is singular (:func:`structure_text`)."""
    return (sing is not None and dof == 0
            and not (sing.inverse or sing.direct or sing.constraint))


def structure_text(mechanism: int | None, actuators: Sequence[str]) -> str:
    """The singularity text where the platform has 0 DOF (no singularity can be told there).

    ``mechanism`` is the mechanism's mobility (0: a structure, which locks its actuators).
    """
    text = "not defined: the platform cannot move (0 DOF)"
    if mechanism == 0:
        text += "; a structure" + (" (it locks the actuators itself)" if actuators else "")
    return text


def generic_orders(mech: Mechanism, state: Configuration, tol: float) -> GenericOrders:
    """The generic orders of :func:`~urdfscrew.analysis.singularities.generic_platform`, batched.

    The same nearby configurations (:func:`~urdfscrew.analysis.singularities.nearby_configurations`)
    and the same rule (each value the most common one among them, ties to the larger), with
    their platform constraint and limb motion orders decided in one batch by the engine of
    sweeps and maps (:class:`~urdfscrew.batch.plan.BatchPlan`: the rank rules of one
    configuration) instead of one screw system at a time. The generic motion is not kept: the
    classification finds it again where it needs it (at a constraint singularity). Where a
    mimic joint couples limbs, :func:`~urdfscrew.analysis.singularities.generic_platform` (its
    platform constraint is the coupled one; the batch's limb-wise union does not apply).
    """
    if cross_limb_mimics(mech):
        return generic_platform(mech, state, tol)._replace(generic_motion=None, nearby=None)
    return _generic_orders(mech, state, tol, None, False)[0]


def generic_orders_here(mech: Mechanism, state: Configuration, tol: float,
                        freedoms: np.ndarray | None = None
                        ) -> tuple[GenericOrders, tuple[np.ndarray, np.ndarray] | None]:
    """:func:`generic_orders`, and the limb decisions at ``state`` in the same batch.

    ``state`` joins the nearby configurations in one pass of the engine
    (:meth:`~urdfscrew.batch.plan.BatchPlan.limb_decisions`): its limb motion orders and
    indices at the generic limb orders are those
    :func:`~urdfscrew.analysis.singularities.classify` would decide in a pass of its own.
    Where the orders here are at their upper bounds with a clear margin
    (:func:`orders_at_bounds`), they are the generic orders, and no nearby configuration is
    closed.

    Args:
        mech, state, tol: as :func:`generic_orders`.
        freedoms: the first-order freedoms Θ at ``state`` and ``tol``, when known.

    Returns:
        (the generic orders, (limb orders (limbs,), limb indices (limbs,)) at ``state``, or
        None where no nearby configuration assembled).
    """
    theta = mechanism_freedoms(mech, state.q, tol)[0] if freedoms is None else freedoms
    if theta.shape[0] and all(serial_limbs(mech)):
        b = decisions_here(mech, state, tol)
        limbs = tuple(int(o) for o in b.limb_orders[0])
        indices = b.indices(limbs)[0]
        if orders_at_bounds(mech, state, b, indices, tol):
            return (GenericOrders(int(b.constraint_order[0]), None, limbs),
                    (np.asarray(b.limb_orders, dtype=int)[0], indices))
    return _generic_orders(mech, state, tol, theta, True)


def decisions_here(mech: Mechanism, state: Configuration, tol: float):
    """The batch's limb decisions at ``state`` alone, on the mechanism's own screws there.

    :meth:`~urdfscrew.batch.plan.BatchPlan.limb_decisions` of ``state.q`` without its forward
    kinematics: the rows are ``mech.normalised_edge_screws(state)``, already computed
    (Pinocchio's; the batch's own agree to round-off).
    """
    rows = np.concatenate(mech.normalised_edge_screws(state))[None]
    return batch_plan(mech).normalised_limb_decisions(rows, tol)


#: The smallest index ``σ_r / σ_1`` of a decision at its bound for which
#: :func:`orders_at_bounds` holds (the nearby configurations are ``1e-2`` away: about 8 times
#: the largest change of these indices seen over such a step on the bundled models, 6e-3).
NEAR_MARGIN = 0.05


def orders_at_bounds(mech: Mechanism, state: Configuration, here, indices: np.ndarray,
                     tol: float) -> bool:
    """Whether the generic orders near ``state`` are the orders here, with no probe needed.

    The generic orders (:func:`generic_orders`) are the most common orders at nearby
    configurations a step of ``1e-2`` (scaled joint coordinates) away. Each order is a
    numerical rank ``r`` of rows that move continuously with the configuration, decided by
    ``σ_r > tol σ_1``. Two facts bound it nearby:

    - *from below* (rank is lower semicontinuous, with Weyl's inequality
      ``|σ_i(A + E) − σ_i(A)| ≤ ‖E‖₂`` for the numerical rank): where ``σ_r / σ_1 ≥ m``
      here, the rank nearby is still ``≥ r`` as long as the rows move by less than about
      ``m σ_1`` in the step (``σ_1 ≥ 1``: the rows are unit screws);
    - *from above*, structurally: a serial limb (no internal loop, no mimic joint) with
      ``n`` joint freedoms has motion order ``≤ min(6, n)`` everywhere; where every limb's
      motion order is at its bound, the limb constraint orders are ``6 − min(6, n_k)``
      nearby too, and the platform constraint (the union of the limb constraints) has order
      ``≤ min(6, Σ_k (6 − min(6, n_k)))``.

    So where every limb is serial, every limb order here equals its bound, the platform
    constraint order here equals its bound, and each of these decisions has
    ``σ_r / σ_1 ≥`` :data:`NEAR_MARGIN` (the limb motion indices of ``here``, and the
    constraint index of the stacked limb constraint bases), every nearby configuration has
    the same orders, so their most common values (the generic orders) are the orders here.
    The margin assumes the unit rows move by less than ``NEAR_MARGIN`` over the step (the
    largest change of these indices over it on the bundled models is 6e-3: a rate of about
    0.6 per unit step, the rows being unit screws in a frame scaled by the mechanism's size).
    Nothing is assumed where the bounds are not reached (a limb with an internal loop, a
    limb or platform below its bound as at an inverse or constraint singularity, or the
    3-UPU, whose platform constraint order 2 is below the bound 3) or the margin is thin:
    there the nearby configurations decide. A structure (no first-order freedom) has no
    nearby configuration and is not judged here either.

    Args:
        mech: the mechanism; state: an assembled configuration.
        here: the :class:`~urdfscrew.batch.limb_decisions.LimbDecisions` of ``state`` alone.
        indices: shape (limbs,): the limb motion indices of ``here`` at its own limb orders.
        tol: rank tolerance.
    """
    bounds = [min(6, n) for n in limb_freedoms(mech)]
    orders = [int(o) for o in here.limb_orders[0]]
    if orders != bounds or not all(serial_limbs(mech)):
        return False
    if np.any(np.asarray(indices) < NEAR_MARGIN):
        return False
    order = min(6, sum(6 - b for b in bounds))
    if int(here.constraint_order[0]) != order:
        return False
    stack = constraint_stack([mech.limb_motion(state, lb, tol).reciprocal()
                              for lb in mech.limbs])
    return ratio_index(stack, order) >= NEAR_MARGIN


def _generic_orders(mech: Mechanism, state: Configuration, tol: float,
                    freedoms: np.ndarray | None, here: bool):
    nearby = nearby_configurations(mech, state, tol, freedoms=freedoms)
    if not nearby:
        return generic_platform(mech, state, tol), None
    qs = np.array([st.q for st in ([state] if here else []) + nearby])
    b = batch_plan(mech).limb_decisions(qs, tol)
    first = 1 if here else 0

    def mode(values):
        return max(set(values), key=lambda v: (values.count(v), v))

    limb_orders = np.asarray(b.limb_orders, dtype=int)
    generic = GenericOrders(mode([int(o) for o in b.constraint_order[first:]]), None,
                            tuple(mode([int(o) for o in limb_orders[first:, k]])
                                  for k in range(limb_orders.shape[1])))
    if not here:
        return generic, None
    return generic, (limb_orders[0], b.indices(generic.generic_limb_orders)[0])


def locked_motion(mech: Mechanism, state: Configuration, acts: Sequence[str],
                  result: MobilityResult, act: Actuation, tol: float) -> ScrewSystem:
    """The platform twists left with the actuators locked.

    When every actuator transmits clearly (transmission above ``100 × tol``: its elimination
    screw is well defined), the reciprocal of the platform constraints together with the
    canonical elimination screws: the very matrix behind the direct singularity index, so the
    locked DOF and the index decide alike. Otherwise (an actuator at or near an inverse
    singularity) from velocity closure with the actuated joints locked.
    """
    perps = act.canonical
    trans = np.asarray(act.transmission, dtype=float)
    if perps.shape[0] and np.all(rd.clearly_above(trans, tol)):
        scale = result.platform_constraint.scale
        rows = np.vstack([result.platform_constraint.normalised_basis, perps])
        wrenches = ScrewSystem(scale.denormalise(rows), tol=tol, scale=scale)
        return wrenches.reciprocal()
    return mech.body_motion(state, mech.graph.platform, tol=tol, locked=acts)


def _with_idle(r: MobilityResult) -> MobilityResult:
    """``r`` with ``idle = mechanism − dof``; never negative (an internal error if it were)."""
    idle = None if r.mechanism is None else r.mechanism - r.dof
    if idle is not None and idle < 0:
        raise AnalysisError(f"internal error: platform DOF {r.dof} above the mechanism's"
                            f" mobility {r.mechanism} (idle {idle}); please report this model")
    return replace(r, idle=idle)
