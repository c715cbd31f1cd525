"""``analyse`` where a mimic joint couples limbs (:mod:`urdfscrew.batch.coupled_limbs`).

The limb systems are reported limb by limb as usual. The platform motion, its DOF, the locked
motion and the singularity flags come from the coupled computation (the image of the mechanism's
first-order freedoms): the platform constraint is the reciprocal of that motion, and the
redundant constraints count ``Σ limb constraint orders + couplings − platform constraint
order`` (each cross-limb mimic adds one equation, hence at most one constraint wrench, so the
count is never negative). The generic DOF is the most common one at the nearby configurations
of :func:`~urdfscrew.analysis.singularities.nearby_configurations` (ties: the smaller DOF),
the DOF here when none assembles.

What is supported there: mobility (DOF, type, motion, Lie closure, idle, locked DOF and
motion), the direct, inverse and constraint flags with the direct and inverse indices of
:mod:`urdfscrew.batch.coupled_limbs`, under-actuation against the generic DOF. Not computed: the
elimination screws and Jacobians (``actuation``), the transmission indices, the constraint
index, the gained motions at a CS; the limb-wise rules behind them do not hold when the
actuators drive joints of several limbs at once. A warning line says so.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..batch.coupled_limbs import CoupledPlatform, coupled_platform, cross_limb_mimics
from ..errors import AnalysisError
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws.motion_quotients import reference_point
from ..screws.wording import counted, describe_screw
from .mobility import LimbMobility, MobilityResult, is_lie_closed
from .singularities import Singularity, nearby_configurations


def coupled_mobility(mech: Mechanism, state: Configuration, limbs: Sequence[LimbMobility],
                     acts: Sequence[str], tol: float, theta: np.ndarray, sv: np.ndarray,
                     **extra: object) -> tuple[MobilityResult, CoupledPlatform]:
    """The :class:`MobilityResult` of a coupled mechanism and the coupled platform behind it.

    Raises:
        AnalysisError: idle would be negative (an internal inconsistency).
    """
    cp = coupled_platform(mech, state.q, tol, acts, freedoms=(theta, sv))
    pm = cp.motion
    pc = pm.reciprocal()
    redundant = (sum(lb.constraint.order for lb in limbs) + len(cross_limb_mimics(mech))
                 - pc.order)
    if cp.idle < 0 or redundant < 0:
        raise AnalysisError(f"{mech.name}: internal error: idle {cp.idle}, redundant"
                            f" constraints {redundant} from the coupled computation")
    more: dict = {**extra, "mechanism": cp.mechanism, "idle": cp.idle}
    if acts:
        more.update(actuated=tuple(acts), locked_dof=cp.locked.order, locked_motion=cp.locked)
    result = MobilityResult(tuple(limbs), pc, pm, redundant, is_lie_closed(pm), tol,
                            mech.length, **more)
    return result, cp


def generic_dof(mech: Mechanism, state: Configuration, tol: float, theta: np.ndarray,
                here: int) -> int:
    """The most common coupled DOF nearby (ties: the smaller); ``here`` where none assembles."""
    nearby = nearby_configurations(mech, state, tol, freedoms=theta)
    dofs = [coupled_platform(mech, st.q, tol).dof for st in nearby]
    if not dofs:
        return here
    return max(set(dofs), key=lambda v: (dofs.count(v), -v))


def classify_coupled(mech: Mechanism, result: MobilityResult, cp: CoupledPlatform,
                     acts: Sequence[str], generic: int, tol: float) -> Singularity:
    """The singularity flags of a coupled mechanism (module docstrings); ``generic`` its DOF."""
    texts = []
    cs = result.dof > generic
    if cs:
        texts.append(("constraint", f"constraint singularity: the platform DOF rises from"
                      f" {generic} to {result.dof}"))
    n_act = len(acts)
    iks = dks = under = False
    indices: dict[str, float] = {}
    unc: tuple = ()
    if acts:
        iks = cp.idle_actuated
        if iks:
            texts.append(("inverse", "inverse kinematic singularity: the actuators can move"
                          " with the platform still"))
        allowed = max(0, result.dof - n_act)
        dks = result.locked_dof > allowed
        if dks:
            unc = tuple(cp.locked.interpretable_basis()) if allowed == 0 else ()
            texts.append(("direct", "direct kinematic singularity: with the actuators locked"
                          " the platform can still move"
                          + (": " + "; ".join(describe_screw(
                              sc, "twist", mech.length,
                              reference=reference_point(result.platform_motion))
                              for sc in unc) if unc else "")))
        under = n_act < generic
        if under:
            texts.append(("underactuated", f"under-actuated: {counted(n_act, 'actuator')} for"
                          f" {generic} DOF ({counted(generic - n_act, 'motion')} uncontrolled"
                          " by design)"))
        indices = {"direct": cp.index_direct, "inverse": cp.index_inverse}
    text = "; ".join(t for _, t in texts) if texts else "no singularity"
    return Singularity(iks, dks, cs, under, indices, 6 - generic, unc, (), text, mech.length,
                       (), (), unc, None, tuple(texts))


def analyse_coupled(mech: Mechanism, state: Configuration, limbs: Sequence[LimbMobility],
                    acts: Sequence[str], tol: float, theta: np.ndarray, sv: np.ndarray,
                    generic_constraint_order: int | None, singularities: bool,
                    **extra: object) -> tuple[MobilityResult, Singularity | None]:
    """Mobility and singularity classification of a coupled mechanism at ``state``."""
    result, cp = coupled_mobility(mech, state, limbs, acts, tol, theta, sv, **extra)
    if not (acts or singularities):
        return result, None
    generic = (generic_dof(mech, state, tol, theta, result.dof)
               if generic_constraint_order is None else 6 - int(generic_constraint_order))
    if acts:
        cp = coupled_platform(mech, state.q, tol, acts, generic, (theta, sv))
    return result, classify_coupled(mech, result, cp, acts, generic, tol)


__all__ = ["analyse_coupled", "classify_coupled", "coupled_mobility", "generic_dof"]
