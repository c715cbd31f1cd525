"""Limbs coupled by a mimic joint: the platform motion from the mechanism's first-order freedoms.

The platform motion system of :mod:`urdfscrew.analysis.mobility` is the intersection of the limb
motion systems (the reciprocal of the union of the limb constraints). That is exact when the limbs
are independent: each limb's joint rates may take any value that gives the common platform
twist. A ``<mimic>`` joint whose leader is in another limb (or outside every limb) ties rates of
different limbs together, one equation each, that no single limb sees: a geared five-bar
(``R2_base`` mimicking ``R1_base`` with multiplier −1) has limb systems of orders 2 and 3 whose
intersection is 2, yet one freedom.

Where such a coupling exists (:func:`cross_limb_mimics`), the platform motion is the **image of
the mechanism's first-order freedoms**: with ``Θ`` (m, n_free) the orthonormal rows of
:func:`urdfscrew.closure.freedoms.mechanism_freedoms` (scaled coordinates, mimic joints
following their leaders), the platform twist of freedom ``i`` is ``t_i = Σ_j S_j q̇_ij`` over
the tree joints ``j`` supporting the platform minus those supporting the base (world-frame
joint screws ``S_j``, ray coordinates ``(ω ; v_O)``), ``q̇_i = E (w ∘ Θ_i)`` (``E`` the rate
reduction, ``w`` the coordinate scales). The motion system is the span of the ``t_i``, decided
on their normalised rows with the absolute rule (:meth:`ScrewSystem.from_normalised_rows`: rows
of round-off give the zero system), so ``dof ≤ m`` and ``idle = m − dof ≥ 0`` by construction.
With the actuators locked the same with ``Θ`` of the mechanism whose actuated joints are held
(their mimic followers held with them). For independent limbs this is the same system as the
limb-wise rule; it is used only where a coupling makes the limb-wise rule wrong.

Singularities from the same matrices (``T`` (m, 6) the normalised platform twists of the
freedoms, ``A`` (m, a) the actuated columns of ``Θ``):

- **direct** (DKS): locked DOF ``> max(0, DOF − actuators)``; index ``σ_k(A)``,
  ``k = min(actuators, generic DOF)`` (1 for k = 0): the actuated share of the freedoms, 0 where
  a freedom moves the platform with every actuator still (when the idle freedoms move no
  actuator, locked DOF = DOF − rank A, so the index is 0 exactly where the flag is raised);
- **inverse** (IKS): a freedom leaves the platform still while an actuator moves; index
  ``min_c |Tᵀc| / |[T A]ᵀc|`` over the freedoms ``c`` that move an actuator (1 when none does;
  the smallest singular value of the platform rows of the right singular vectors of ``[T A]``),
  0 exactly there;
- **constraint** (CS): the DOF above its generic value (the caller's, from nearby
  configurations); no index is defined (NaN).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..closure.freedoms import coordinate_scales, mechanism_freedoms
from ..errors import AnalysisError
from ..mechanism.mechanism import Mechanism
from ..screws import rank_decisions as rd
from ..screws.systems import ScrewSystem


def cross_limb_mimics(mech: Mechanism) -> tuple[tuple[str, str], ...]:
    """The ``(mimic joint, leader)`` pairs not inside the same limbs, sorted.

    A pair couples limbs when the set of limbs holding the mimic joint differs from the set
    holding its leader (different limbs, or one of them outside every limb). Empty without a
    platform.
    """
    if mech.platform is None:
        return ()
    limbs_of: dict[str, set[int]] = {}
    for k, lb in enumerate(mech.limbs):
        for j in lb.joints:
            limbs_of.setdefault(j, set()).add(k)
    return tuple(sorted((name, target) for name, (target, _, _) in mech.mimic.items()
                        if limbs_of.get(name, set()) != limbs_of.get(target, set())))


def coupling_note(mech: Mechanism) -> str | None:
    """One line naming the couplings that make the platform motion a coupled computation."""
    pairs = cross_limb_mimics(mech)
    if not pairs:
        return None
    what = ", ".join(f"{m} mimics {t}" for m, t in pairs)
    return (f"limbs coupled by mimic joints ({what}): the platform motion, its DOF and the"
            " locked motion come from the mechanism's velocity closure, not the intersection"
            " of the limb motion systems; no actuation Jacobian, transmission or constraint"
            " index is computed for it")


def _support_rows(mech: Mechanism, link: str) -> np.ndarray:
    """Indices ``idx_v`` of the tree joints that move ``link`` (its support)."""
    model = mech.model
    fid = model.getFrameId(link, pin.FrameType.BODY)
    joint = model.frames[fid].parentJoint
    return np.array([model.joints[j].idx_v for j in model.supports[joint] if j > 0], dtype=int)


def platform_jacobian(mech: Mechanism, q: np.ndarray) -> np.ndarray:
    """Shape (nv, 6): row ``v`` the platform twist relative to the base per unit rate ``v``.

    World-frame ray coordinates; rows of joints that move neither, or both, are zero.
    """
    screws = mech.edge_screws(q)
    model = mech.model
    rows = np.zeros((model.nv, 6))
    for j in range(1, model.njoints):
        jm = model.joints[j]
        rows[jm.idx_v: jm.idx_v + jm.nv] = screws[j - 1]
    plat = np.zeros(model.nv, bool)
    plat[_support_rows(mech, mech.platform)] = True
    base = np.zeros(model.nv, bool)
    base[_support_rows(mech, mech.base)] = True
    sign = plat.astype(float) - base.astype(float)
    return rows * sign[:, None]


def freedom_twists(mech: Mechanism, q: np.ndarray, theta: np.ndarray,
                   held: Sequence[str] = ()) -> np.ndarray:
    """Shape (m, 6): the platform twist (world frame, ray coordinates) of each row of ``theta``.

    ``theta`` (m, n_free) in the scaled coordinates of
    :func:`~urdfscrew.closure.freedoms.mechanism_freedoms` with ``held``.
    """
    red = mech.rate_reduction(held)
    w = coordinate_scales(mech, held)
    rates = (np.asarray(theta) * w[None, :]) @ red.T
    return rates @ platform_jacobian(mech, q)


@dataclass(frozen=True)
class CoupledPlatform:
    """The coupled platform motion at one configuration (module docstring).

    Attributes:
        motion: the platform motion system (image of the freedoms).
        mechanism: the number ``m`` of first-order freedoms.
        freedoms: ``Θ`` shape (m, n_free); singular_values: the closure Jacobian's.
        locked: the motion with the actuators locked (None without actuators).
        index_direct, index_inverse: the indices (NaN without actuators).
        idle_actuated: a freedom leaves the platform still while an actuator moves.
    """

    motion: ScrewSystem
    mechanism: int
    freedoms: np.ndarray
    singular_values: np.ndarray
    locked: ScrewSystem | None = None
    index_direct: float = float("nan")
    index_inverse: float = float("nan")
    idle_actuated: bool = False

    @property
    def dof(self) -> int:
        """Platform DOF."""
        return self.motion.order

    @property
    def idle(self) -> int:
        """``mechanism − dof`` (never negative)."""
        return self.mechanism - self.dof


def held_with_followers(mech: Mechanism, joints: Sequence[str]) -> tuple[str, ...]:
    """``joints`` and every mimic joint following one of them (transitively)."""
    out = list(joints)
    grew = True
    while grew:
        grew = False
        for name, (target, _, _) in mech.mimic.items():
            if target in out and name not in out:
                out.append(name)
                grew = True
    return tuple(out)


def coupled_platform(mech: Mechanism, q: np.ndarray, tol: float,
                     actuators: Sequence[str] = (), generic_dof: int | None = None,
                     freedoms: tuple[np.ndarray, np.ndarray] | None = None) -> CoupledPlatform:
    """The platform motion, locked motion and indices at ``q`` (module docstring).

    Args:
        mech: the mechanism (with a platform); q: an assembled configuration (nq,).
        tol: rank tolerance.
        actuators: actuated (free) joints.
        generic_dof: the DOF away from singularities (for the direct index's ``k``; default
            the DOF here).
        freedoms: ``(Θ, σ)`` of :func:`mechanism_freedoms` at ``q`` and ``tol``, when known.

    Raises:
        AnalysisError: the DOF exceeds the freedoms (an internal inconsistency).
    """
    theta, sv = mechanism_freedoms(mech, q, tol) if freedoms is None else freedoms
    scale = mech.scale(q)
    twists = freedom_twists(mech, q, theta)
    rows = scale.normalise(twists) if twists.shape[0] else np.zeros((0, 6))
    motion = ScrewSystem.from_normalised_rows(rows, scale, tol)
    m = int(theta.shape[0])
    if motion.order > m:
        raise AnalysisError(f"{mech.name}: internal error: platform DOF {motion.order} above"
                            f" the mechanism's {m} first-order freedoms")
    if not actuators:
        return CoupledPlatform(motion, m, theta, sv)
    held = held_with_followers(mech, actuators)
    theta_l = mechanism_freedoms(mech, q, tol, held)[0]
    lt = freedom_twists(mech, q, theta_l, held)
    locked = ScrewSystem.from_normalised_rows(
        scale.normalise(lt) if lt.shape[0] else np.zeros((0, 6)), scale, tol)
    cols = [mech.free_joints.index(a) for a in actuators]
    a_rows = theta[:, cols] if m else np.zeros((0, len(cols)))
    k = min(len(cols), motion.order if generic_dof is None else int(generic_dof))
    direct = 1.0 if k <= 0 else float(_sigma(a_rows, k))
    inverse, idle_act = 1.0, False
    if m:
        both = np.hstack([rows, a_rows])
        s, vt = rd.svd(both)
        r = int(rd.rank(s, tol, absolute=True))
        moving = rd.rank(rd.svd(a_rows, compute_uv=False), tol, absolute=True) > 0
        if r and moving:
            inverse = float(np.linalg.svd(vt[:r, :6].T, compute_uv=False)[-1]) if r <= 6 else 0.0
            # a freedom with the platform still and an actuator moving: more freedoms that
            # move something than the platform twists they give
            idle_act = int(motion.order) < r
    return CoupledPlatform(motion, m, theta, sv, locked, direct, inverse, idle_act)


def _sigma(rows: np.ndarray, k: int) -> float:
    """``σ_k`` of ``rows`` (0 when it has fewer than ``k`` singular values)."""
    if rows.shape[0] < k:
        return 0.0
    return float(np.linalg.svd(rows, compute_uv=False)[k - 1])


def refuse_coupled(mech: Mechanism, what: str) -> None:
    """Raise where ``what`` (a limb-wise computation) does not apply: limbs coupled by mimics.

    Raises:
        AnalysisError: one line naming the couplings and what is not computed.
    """
    pairs = cross_limb_mimics(mech)
    if pairs:
        names = ", ".join(f"{m} mimics {t}" for m, t in pairs)
        raise AnalysisError(f"{mech.name}: {what} not defined where mimic joints couple limbs"
                            f" ({names}): its limb-wise rule does not apply; analyse, sweeps"
                            " and maps give the mobility and singularities without it")
