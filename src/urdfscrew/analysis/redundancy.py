"""Idle freedoms by kind, and actuation redundancy, from the mechanism's first-order freedoms.

The first-order freedoms ``Θ`` of the whole mechanism (velocity closure over every joint,
:meth:`urdfscrew.mechanism.mechanism.Mechanism.motion_solution`) give, per freedom, its joint
rates and every body's twist. The platform map ``P`` sends a freedom to the platform's twist;
its kernel holds the **idle** freedoms (``mechanism − DOF`` of them), the motions that leave the
platform still. They are of three kinds:

- **appendage**: moving only joints off every limb (a joint hanging from the platform or the
  base, such as a gripper finger): ``dim{x ∈ ker P : x moves no limb joint}``;
- **spin in a loop**: moving no joint centre and no centre of mass (points as in
  :func:`urdfscrew.analysis.linkage.point_velocities`) and only joints on the cycles the loop
  joints close (the spin of an RSSR's or an S–S leg's coupler about its own line), not counted
  among the appendages;
- **self-motion of a limb**: the rest, joints of the base-to-platform chain moving without
  moving the platform (a 7R arm's elbow swinging about its shoulder–wrist line; the arm held
  straight turning about that line, which moves no centre but is no loop's).

With actuators ``A`` (the map from a freedom to the actuated joints' rates):

- **over-determined**: ``actuators − rank A`` relations hold among the actuator rates (a planar
  4-RRR with its 4 base joints driven has 3 freedoms: one relation), so actuator values must
  agree with them;
- **actuated self-motions**: ``dim A(ker P)``, joint rates of the actuators that move no
  platform (all 7 joints of the 7R driven).

Their sum is the number of **redundant** actuators, ``actuators − (DOF − locked DOF)``: the
actuators beyond the platform freedoms they control.

Every rank is decided on orthonormal bases in the normalised frame with the rule of
:mod:`urdfscrew.analysis.linkage` (a singular value counts above ``tol × max(1, σ_1)``). Rates
are joint rates in the model's units (rad, or length units for prismatic joints), per freedom.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..linalg.lapack_svd import svd as lapack_svd
from ..mechanism.closure_shortcuts import certain_motion
from ..mechanism.mechanism import Configuration, Mechanism
from ..mechanism.memo import by_mechanism
from .linkage import loop_groups, point_velocities, rank_of


@dataclass(frozen=True)
class IdleKinds:
    """The idle freedoms by kind (module docstring); they add up to the idle total.

    Attributes:
        self_motion: joints of the limbs moving without moving the platform.
        appendage: joints off the limbs (appendages) moving.
        loop_spin: bodies of a loop spinning about their own joint line (no centre moves).
    """

    self_motion: int
    appendage: int
    loop_spin: int

    @property
    def total(self) -> int:
        """All idle freedoms."""
        return self.self_motion + self.appendage + self.loop_spin

    def to_dict(self) -> dict:
        """JSON-ready form (``mobility.idle_kinds`` of ``analyse --json``)."""
        return {"self_motion": self.self_motion, "appendage": self.appendage,
                "loop_spin": self.loop_spin}

    def words(self) -> str:
        """E.g. ``"1 self-motion, 1 appendage"`` (kinds present only; "" when none)."""
        parts = [(self.self_motion, "self-motion", "self-motions"),
                 (self.appendage, "appendage", "appendages"),
                 (self.loop_spin, "spin in a loop", "spins in a loop")]
        return ", ".join(f"{n} {one if n == 1 else many}" for n, one, many in parts if n)


@dataclass(frozen=True)
class ActuationRedundancy:
    """More actuators than the platform freedoms they control (module docstring).

    Attributes:
        actuators: how many.
        dof: the platform DOF here.
        redundant: ``over_determined + len(self_motions)``.
        over_determined: relations among the actuator rates.
        relations: per relation, its coefficients per actuator (``Σ c_i θ̇_i = 0``; the first
            of largest magnitude is 1).
        self_motions: per actuated self-motion, the joint rates of every free joint (the first
            of largest magnitude is 1; the platform stays still).
        at_singularity: the configuration is singular (IKS, DKS or CS): the counts are this
            point's first-order ones (at a DKS the actuator rates are dependent here only), not
            the mechanism's generic redundancy.
    """

    actuators: tuple[str, ...]
    dof: int
    redundant: int
    over_determined: int
    relations: tuple[dict[str, float], ...]
    self_motions: tuple[dict[str, float], ...]
    at_singularity: bool = False

    @property
    def headline(self) -> str:
        """``"actuation redundant: 4 actuators for 3 DOF (1 redundant)"``.

        At a singular configuration the line says that the counts are this point's.
        """
        where = (" here, at a singular configuration (first-order counts of this point, not"
                 " the generic redundancy)" if self.at_singularity else "")
        n = len(self.actuators)
        many = f"{n} {'actuator' if n == 1 else 'actuators'} for {self.dof} DOF"
        if self.dof == 0:  # a structure, or a platform that cannot move: none can be driven
            return (f"actuation redundant: {many} (the platform cannot move here, so"
                    f" {'the actuator drives no' if n == 1 else 'no actuator drives a'} motion"
                    f" of it){where}")
        return f"actuation redundant: {many} ({self.redundant} redundant){where}"

    def details(self) -> list[str]:
        """One sentence per redundancy: the relations, then the self-motions."""
        out = []
        n = len(self.actuators)
        if self.over_determined:
            vals = "the actuator value" if n == 1 else f"the {n} actuator values"
            rel = "1 relation" if self.over_determined == 1 else (
                f"{self.over_determined} relations")
            out.append(f"over-determined: {vals} must satisfy {rel} to be reached"
                       f"{'' if n == 1 else ' together'}; to first"
                       " order here: " + "; ".join(_combination(r) + " = 0"
                                                     for r in self.relations))
        for rates in self.self_motions:
            out.append("self-motion of the actuated joints (the platform stays still):"
                       " joint rates " + ", ".join(f"{j} {_num(v)}" for j, v in rates.items()))
        return out

    def to_dict(self) -> dict:
        """JSON-ready form (``mobility.actuation_redundancy`` of ``analyse --json``)."""
        return {"actuators": len(self.actuators), "dof": self.dof, "redundant": self.redundant,
                "at_singularity": self.at_singularity, "over_determined": self.over_determined,
                "relations": [dict(r) for r in self.relations],
                "self_motions": [dict(r) for r in self.self_motions],
                "text": self.headline, "details": self.details()}


def _num(v: float) -> str:
    return f"{v:.4g}" if abs(v) >= 5e-5 else "0"


def _combination(coeffs: dict[str, float]) -> str:
    terms = [(c, j) for j, c in coeffs.items() if abs(c) >= 5e-5]
    out = ""
    for i, (c, j) in enumerate(terms):
        sign = "-" if c < 0 else ("" if i == 0 else "+")
        mag = "" if abs(abs(c) - 1.0) < 5e-5 else f"{abs(c):.4g} "
        out += f"{' ' if i else ''}{sign}{' ' if i else ''}{mag}θ̇({j})"
    return out


def _unit_max(v: np.ndarray) -> np.ndarray:
    """``v`` scaled so that its first largest component (to 1e-9) is 1."""
    mag = np.abs(v)
    i = int(np.flatnonzero(mag >= mag.max() * (1.0 - 1e-9))[0]) if mag.size else 0
    return v / v[i] if mag.size and v[i] != 0 else v


def _null(a: np.ndarray, tol: float) -> np.ndarray:
    """Rows: an orthonormal basis of ``{x : x a = 0}`` (``a`` shape (k, m))."""
    if a.shape[0] == 0:
        return np.zeros((0, 0))
    if a.shape[1] == 0:
        return np.eye(a.shape[0])
    u, sv, _ = lapack_svd(a, full_matrices=True)
    return u[:, rank_of(sv, tol):].T


def _off_loop_rates(mech: Mechanism) -> list[int]:
    """Rate indices of the tree joints on no loop's cycle (serial chains, appendages)."""
    on = {name for _, names in loop_groups(mech) for name in names}
    return sorted({ri for e in mech.graph.edges if not e.loop and e.name not in on
                   and not (e.name in mech.mimic and mech.mimic[e.name][0] in on)
                   for ri, _ in e.rates})


def _rate_indices(mech: Mechanism) -> tuple[list[int], list[int], dict[str, int]]:
    """The rate indices on the limbs, those off every loop, and the free joints' columns.

    They depend on the mechanism alone (kept on it by
    :func:`~urdfscrew.mechanism.memo.by_mechanism`).
    """
    g = mech.graph
    on_limbs = sorted({ri for lb in g.limbs for i in lb.edges for ri, _ in g.edges[i].rates})
    return on_limbs, _off_loop_rates(mech), _rate_columns(mech)


def _actuator_columns(mech: Mechanism, actuators: Sequence[str]) -> list[int] | None:
    """The actuators' rate indices (kept on the mechanism), None when one has none."""
    cols = by_mechanism(mech, "rate columns", None, lambda: _rate_indices(mech))[2]
    act_cols = [cols[a] for a in actuators if a in cols]
    return act_cols if len(act_cols) == len(actuators) else None


def _rate_columns(mech: Mechanism) -> dict[str, int]:
    """Per free tree joint with one freedom, its rate index."""
    out = {}
    for e in mech.graph.edges:
        if not e.loop and e.name in mech.free_joints and len(e.rates) == 1:
            out[e.name] = int(e.rates[0][0])
    return out


def idle_and_redundancy(mech: Mechanism, state: Configuration, idle: int, dof: int,
                        actuators: Sequence[str], tol: float
                        ) -> tuple[IdleKinds, ActuationRedundancy | None]:
    """The idle freedoms by kind and the actuation redundancy at ``state`` (module docstring).

    Args:
        mech: the mechanism (with a platform).
        state: an assembled configuration.
        idle: the idle total (mechanism mobility − DOF); the kinds add up to it.
        dof: the platform DOF here.
        actuators: the actuated joints (may be empty).
        tol: rank tolerance.

    Returns:
        (kinds, redundancy or None when there are no actuators or none is redundant).
    """
    g = mech.graph
    if idle == 0:  # nothing to classify; the actuators' part needs only the span of the rates
        return IdleKinds(0, 0, 0), _redundancy_without_idle(mech, state, dof, actuators, tol)
    sol, scale, tol = mech.motion_solution(state, list(range(len(g.edges))), tol)
    n = sol.twists.shape[0]
    plat = sol.twists[:, g.platform, :] if n else np.zeros((0, 6))
    k = max(0, min(idle, n))
    coeffs = np.zeros((0, n))
    if n and k:
        u, _, _ = lapack_svd(plat, full_matrices=True)
        coeffs = u[:, n - k:].T  # the freedoms moving the platform least: the idle ones
    rates = coeffs @ sol.rates  # (k, n_rates)
    on_limbs, off_loops, cols = by_mechanism(mech, "rate columns", None,
                                             lambda: _rate_indices(mech))
    appendage = _null(rates[:, on_limbs], tol)
    if k:
        twists = np.einsum("kn,nbd->kbd", coeffs, sol.twists) if n else np.zeros((0, 0, 6))
        vel = point_velocities(mech, state, twists, scale)
    else:  # no idle freedom: nothing to classify (the null spaces below have no rows)
        vel = np.zeros((0, 0))
    spins = _null(np.hstack([vel, rates[:, off_loops]]), tol)
    both = _null(np.hstack([vel, rates[:, off_loops], rates[:, on_limbs]]), tol)
    spin_only = spins.shape[0] - both.shape[0]
    kinds = IdleKinds(k - appendage.shape[0] - spin_only, appendage.shape[0], spin_only)
    return kinds, _redundancy(mech, sol, rates, dof, actuators, tol)


def _redundancy_without_idle(mech: Mechanism, state: Configuration, dof: int,
                             actuators: Sequence[str], tol: float) -> ActuationRedundancy | None:
    """:func:`idle_and_redundancy`'s redundancy where no freedom is idle (no self-motion).

    Only the actuators' rates over the freedoms count then: a span. Where the closure's
    rank is certain (:func:`~urdfscrew.mechanism.closure_shortcuts.certain_motion`) and
    the actuators are independent over it, there is no redundancy, found without the SVD of
    the whole closure; otherwise (over-determined actuators: their relations are reported)
    the closure is solved as it always was.
    """
    if not actuators:
        return None
    act_cols = _actuator_columns(mech, actuators)
    if act_cols is None:
        return None
    g = mech.graph
    fast = certain_motion(len(g.bodies), list(g.edges), mech.normalised_edge_screws(state),
                          g.base, g.n_rates, tol)
    if (fast is not None and fast.rates.shape[0]
            and rank_of(lapack_svd(fast.rates[:, act_cols], compute_uv=False), tol)
            == len(act_cols)):
        return None
    sol, _, tol = mech.motion_solution(state, list(range(len(g.edges))), tol)
    return _redundancy(mech, sol, np.zeros((0, sol.rates.shape[1])), dof, actuators, tol)


def _redundancy(mech: Mechanism, sol, rates: np.ndarray, dof: int, actuators: Sequence[str],
                tol: float) -> ActuationRedundancy | None:
    """The actuation redundancy (or None) from the closure's solution ``sol``.

    ``rates`` (k, rates) are the joint rates of the idle freedoms.
    """
    if not actuators:
        return None
    cols = by_mechanism(mech, "rate columns", None, lambda: _rate_indices(mech))[2]
    act_cols = _actuator_columns(mech, actuators)
    if act_cols is None:
        return None
    n = sol.twists.shape[0]
    a_all = sol.rates[:, act_cols] if n else np.zeros((1, len(act_cols)))
    _, sv, vt = lapack_svd(a_all, full_matrices=True)
    over = len(actuators) - (rank_of(sv, tol) if n else 0)
    relations = tuple({a: float(c) for a, c in zip(actuators, _unit_max(row), strict=True)}
                      for row in vt[len(actuators) - over:])
    a_idle = rates[:, act_cols]
    moving = []
    if a_idle.size:
        u2, sv2, _ = lapack_svd(a_idle, full_matrices=False)
        moving = [_unit_max(u2[:, j] @ rates) for j in range(rank_of(sv2, tol))]
    names = [j for j in mech.free_joints if j in cols]
    self_motions = tuple({j: float(r[cols[j]]) for j in names} for r in moving)
    redundant = over + len(self_motions)
    if redundant <= 0:
        return None
    return ActuationRedundancy(tuple(actuators), dof, redundant, over, relations, self_motions)


def over_determined(mech: Mechanism, state: Configuration, actuators: Sequence[str],
                    tol: float) -> int:
    """How many relations hold among the actuator rates at ``state`` (``actuators − rank A``).

    0 when the actuated joints are independent (module docstring); joints that are not free
    tree joints with one freedom are left out.
    """
    cols = _rate_columns(mech)
    act_cols = [cols[a] for a in actuators if a in cols]
    if not act_cols:
        return 0
    sol, _, tol = mech.motion_solution(state, list(range(len(mech.graph.edges))), tol)
    if sol.rates.shape[0] == 0:
        return len(act_cols)
    return len(act_cols) - rank_of(lapack_svd(sol.rates[:, act_cols], compute_uv=False), tol)

