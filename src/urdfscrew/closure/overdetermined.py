"""Actuator values that over-determine a mechanism: loops closed, values met in least squares.

More actuators than the freedoms they control (a planar 4-RRR with its four base joints held
has 3 DOF) make holding them an over-determined problem: the values must satisfy the
mechanism's relations among them, and values typed to 8 digits satisfy them only to their
rounding, so the loops cannot be closed with every value held exactly. Then:

- a start: the loops closed holding as many actuators as are independent (chosen in order by
  column-pivoted elimination on their rates over the mechanism's freedoms, at the loops closed
  from the guess with nothing held);
- the unknowns are every free joint (none held), the loops are closed exactly and the actuated
  coordinates driven to their values in the least-squares sense, by prioritised Gauss–Newton:
  the minimum-norm closure step ``Δc = −Jc⁺ c``, then within the null space ``Z`` of the
  closure Jacobian the least-squares step of the actuated coordinates,
  ``Δ = Δc − Z (G Z)⁺ (d + G Δc)`` (``G`` selects them, prismatic ones divided by ``L``; ``d``
  the differences reached − given, so scaled);
- the values over-determine the mechanism when there are more actuators than the mechanism
  has first-order freedoms, at the start (the loops closed from the guess with nothing held;
  not at the solution, which for values past a fold of the forward kinematics would be the
  fold, where the actuators lose rank): by as many relations as actuators are dependent there.
  Otherwise nothing is tried here;
- the **actuator deviation** (per actuator, value reached − value given) is accepted when its
  norm (angles in rad, prismatic values divided by ``L``) is at most :data:`ACTUATOR_TOL`
  ``= 1e-6``: values of size up to 10 typed to 8 significant digits are off by at most
  ``5e-7``; beyond it the values are refused with how far they are from consistent.

Where the values do not over-determine, a least-squares miss means they are out of reach: the
caller's error stands.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from ..errors import AssemblyError
from ..mechanism.loop_joints import EQUATIONS
from ..mechanism.mechanism import Configuration, Mechanism
from .closing import close_loops
from .equations import closure_equations
from .freedoms import coordinate_scales, mechanism_freedoms

#: Largest accepted norm of the actuator deviation (rad; prismatic values divided by ``L``).
ACTUATOR_TOL = 1e-6
#: Relative singular-value cut of the closure Jacobian and of ``G Z``.
RANK_CUT = 1e-8


def _pinv(a: np.ndarray) -> tuple[np.ndarray, int, np.ndarray]:
    """The pseudo-inverse of ``a`` (m, n) on its singular values above ``RANK_CUT × σ_1``.

    Returns:
        (pseudo-inverse (n, m), rank r, an orthonormal basis of the null space as columns).
    """
    n = a.shape[1]
    if a.size == 0:
        return np.zeros(a.shape[::-1]), 0, np.eye(n)
    u, s, vt = np.linalg.svd(a, full_matrices=True)
    r = int(np.sum(s > RANK_CUT * s[0])) if s.size and s[0] > 0 else 0
    return vt[:r].T @ (u[:, :r].T / s[:r, None]), r, vt[r:].T


def _start(mech: Mechanism, q0: np.ndarray, names: list[str], red: np.ndarray,
           thresh: float, max_iter: int, compiled: bool = False
           ) -> tuple[np.ndarray, int] | None:
    """``q0`` closed holding an independent subset of the actuators ``names`` (module doc).

    Returns:
        (the configuration, how many actuators are independent), or None when the loops cannot
        be closed, or when every actuator is independent (nothing is over-determined: held
        values that cannot be met are out of reach, as past a fold of the forward kinematics,
        where the actuators lose rank only at the fold itself).
    """
    # The freedoms are at least the free rates less the closure equations (the Jacobian's
    # rank is at most its rows): no more actuators than that cannot over-determine, whatever
    # the configuration; so no closure is needed to tell (the robust assembly of each sample of
    # a sweep past a fold asked this of every one).
    equations = sum(EQUATIONS.get(lj.type, 6) for lj in mech.loop_joints)
    if len(names) <= red.shape[1] - equations:
        return None
    try:
        free = close_loops(mech, q0, red, thresh, max_iter, compiled).q
    except AssemblyError:
        return None
    theta, _ = mechanism_freedoms(mech, free, RANK_CUT)
    if len(names) <= theta.shape[0]:
        # No more actuators than freedoms: not over-determined by count, and near a fold of
        # the forward kinematics two independent actuators look dependent.
        return None
    rates = theta[:, [mech.free_joints.index(a) for a in names]] if theta.size else \
        np.zeros((0, len(names)))
    keep: list[int] = []
    basis = np.zeros((rates.shape[0], 0))
    for i in range(len(names)):  # in order: a column independent of those kept
        col = rates[:, i] - basis @ (basis.T @ rates[:, i]) if basis.size else rates[:, i]
        if float(np.linalg.norm(col)) > 1e-6:
            basis = np.hstack([basis, (col / np.linalg.norm(col))[:, None]])
            keep.append(i)
    if len(keep) == len(names):
        return None
    held = [names[i] for i in keep]
    try:
        return (close_loops(mech, q0, mech.rate_reduction(held), thresh, max_iter, compiled).q,
                len(keep))
    except AssemblyError:
        return None


def hold_least_squares(mech: Mechanism, q0: np.ndarray, targets: Mapping[str, float],
                       thresh: float, max_iter: int = 100,
                       compiled: bool = False) -> Configuration | None:
    """Close the loops with ``targets`` met in least squares, if they over-determine (module doc).

    Args:
        mech: the mechanism.
        q0: shape (nq,), the guess (mimic joints applied).
        targets: actuated joint -> value (rad or length units).
        thresh: the closure tolerance (length units).
        max_iter: iteration limit.
        compiled: close the loops of the start compiled
            (:func:`~urdfscrew.closure.closing.close_loops`'s ``compiled``).

    Returns:
        The configuration, with ``actuator_deviation`` per actuator; None when the values do not
        over-determine the mechanism there, or the loops cannot be closed (the caller's error
        then stands).

    Raises:
        AssemblyError: the values over-determine the mechanism and their deviation exceeds
            :data:`ACTUATOR_TOL` (the message gives it, per actuator).
    """
    names = list(targets)
    red = mech.rate_reduction()
    w = coordinate_scales(mech)
    cols = [mech.free_joints.index(a) for a in names]
    unit = w[cols]  # L for a prismatic joint: its difference is divided by L
    goal = np.array([float(targets[a]) for a in names])
    g = np.zeros((len(cols), red.shape[1]))
    g[np.arange(len(cols)), cols] = 1.0 / unit
    start = _start(mech, np.asarray(q0, dtype=float), names, red, thresh, max_iter, compiled)
    if start is None:
        return None
    q, rank = start
    it = 0
    while True:
        eq = closure_equations(mech, q)
        c = eq.residual
        d = (np.array([mech.joint_value(q, a) for a in names]) - goal) / unit
        pc, _, z = _pinv(eq.jacobian @ red)
        gz_pinv, _, _ = _pinv(g @ z)
        dc = -(pc @ c)
        step = dc - z @ (gz_pinv @ (d + g @ dc))
        err = float(np.abs(c).max(initial=0.0))
        if (err <= thresh and float(np.abs(g @ step).max(initial=0.0)) <= thresh / mech.length) \
                or it >= max_iter:
            break
        it += 1
        q = mech.apply_mimic(pin.integrate(mech.model, q, red @ step))
    if not err <= thresh:
        return None
    deviation = {a: float(x * u) for a, x, u in zip(names, d, unit, strict=True)}
    size = float(np.linalg.norm(d))
    if size > ACTUATOR_TOL:
        each = ", ".join(f"{a} {v:+.3g}" for a, v in deviation.items())
        n_rel, one = len(cols) - rank, len(cols) == 1
        what = "the actuator value" if len(cols) == 1 else f"the {len(cols)} actuator values"
        relations = ("1 relation" if n_rel == 1 else f"{n_rel} relations") + (
            "" if len(cols) == 1 else " among them")
        raise AssemblyError(
            f"{mech.name}: {what} over-determine{'s' if one else ''} the {rank}"
            f" freedom{'' if rank == 1 else 's'} {'it controls' if one else 'they control'}"
            f" ({relations}) and {'is' if one else 'are'} {size:.3g} from"
            f" consistent (least-squares deviation, rad or /L; accepted up to {ACTUATOR_TOL:g},"
            f" e.g. values typed to 8 digits): reached − given {each}",
            {"actuators": size}, it)
    residuals = {name: float(np.linalg.norm(c[s])) for name, s in eq.slices.items()}
    return Configuration(q.copy(), err, residuals, it, actuator_deviation=deviation)
