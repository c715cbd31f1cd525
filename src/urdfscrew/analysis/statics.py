"""Statics: the actuator efforts and limb constraint reactions that hold a platform load.

A load ``w = (f ; m_O)`` (world frame, moment about the world origin; given about a load point
``p`` as ``(f ; m_p)``, ``m_O = m_p + p × f``) acts on the platform. Each limb ``i`` pushes on
the platform with a wrench in its transmission space: ``F_i = (τ_i / (Sa_i ∘ Se_i)) Se_i +
Σ_j μ_ij c_ij``, ``Se_i`` the elimination screw of its actuator (:mod:`.actuation`), ``c_ij``
its constraint basis wrenches. Equilibrium is ``Σ_i F_i + w = 0``. The joint effort of an
actuator is ``τ_i = F_i ∘ Sa_i`` (force along a prismatic joint's direction, torque about a
revolute axis, positive along the joint's positive motion); the passive joints carry no effort
since ``Se_i`` and ``c_ij`` are reciprocal to them. Virtual work: ``τ · θ̇ + w ∘ ẋ = 0`` for
every motion (the actuators' power balances the load's).

The linear system is solved in the normalised frame (forces, and moments divided by the
characteristic length ``L``; revolute efforts divided by ``L``), so the minimum-norm choices
below are unit-free and frame-invariant:

- **redundant actuation**: efforts are not unique; the minimum-norm efforts are given, with a
  basis of the *preload* (effort changes that hold no load: the null space);
- **redundant constraints** (statically indeterminate reactions, e.g. a planar mechanism's
  limbs all holding the same planar constraints): the minimum-norm reactions, said so;
- **singular**: a load component that does work on a motion neither the actuators nor the
  constraints resist (a DKS, a CS, or under-actuation) has no finite balance: no efforts are
  given and the motion is named; the actuators taking part in the lost balance are those whose
  efforts grow without bound as the configuration approaches it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..batch.redundant_limbs import redundant_limbs
from ..errors import UsageError
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws.screw import Screw, swap_halves
from .actuation import Actuation
from .mobility import MobilityResult

#: Relative size below which a singular value of the equilibrium matrix counts as zero.
STATICS_TOL = 1e-9


@dataclass(frozen=True)
class Statics:
    """The balance of a platform load (module docstring).

    Attributes:
        load: shape (6,), the load ``(f ; m_O)`` (world frame, about the origin).
        load_point: shape (3,), the point the load was given about.
        actuators: the actuated joints; kinds: "force" (prismatic) or "torque" per actuator.
        efforts: per actuator, its effort (N or N·m for a load in N, N·m and lengths in m);
            None when the load cannot be balanced.
        balanced: whether finite efforts hold the load.
        unbalanced: the platform twists (world frame) the load does work on that nothing
            resists (empty when balanced).
        unbounded: the actuators whose efforts grow without bound towards that balance.
        preload: shape (k, n_act), a basis of effort changes that hold no load (redundant
            actuation; each row of unit norm in the normalised units), k = 0 if none.
        limbs: per limb its name, its constraint magnitudes (along its basis wrenches) and
            its resultant wrench on the platform (``(f ; m_O)``).
        indeterminate: the constraint reactions are not unique (minimum-norm ones given).
        length: the characteristic length.
    """

    load: np.ndarray
    load_point: np.ndarray
    actuators: tuple[str, ...]
    kinds: tuple[str, ...]
    efforts: tuple[float, ...] | None
    balanced: bool
    unbalanced: tuple[Screw, ...]
    unbounded: tuple[str, ...]
    preload: np.ndarray
    limbs: tuple[tuple[str, tuple[float, ...], np.ndarray], ...]
    constraint_wrenches: tuple[tuple[Screw, ...], ...]
    indeterminate: bool
    length: float = 1.0

    @property
    def largest_effort(self) -> float:
        """The largest ``|effort|`` (inf when the load cannot be balanced)."""
        if self.efforts is None:
            return float("inf")
        return max((abs(e) for e in self.efforts), default=0.0)

    def to_dict(self) -> dict:
        """JSON-ready form (the "statics" key of ``analyse --load ... --json``)."""
        p = self.load_point
        return {"load": self.load.tolist(), "load_point": p.tolist(),
                "actuators": list(self.actuators), "kinds": list(self.kinds),
                "efforts": None if self.efforts is None else list(self.efforts),
                "balanced": self.balanced,
                "unbalanced": [t.vector.tolist() for t in self.unbalanced],
                "unbounded": list(self.unbounded),
                "preload": self.preload.tolist(), "indeterminate": self.indeterminate,
                "limbs": [{"name": n, "constraint_magnitudes": list(mu),
                           "constraint_wrenches": [c.vector.tolist() for c in cw],
                           "force": w[:3].tolist(),
                           "moment_about_load_point": (w[3:] - np.cross(p, w[:3])).tolist()}
                          for (n, mu, w), cw in zip(self.limbs, self.constraint_wrenches,
                                                    strict=True)]}


def check_load(load: object, point: object | None = None) -> tuple[np.ndarray,
                                                                   np.ndarray | None]:
    """A load (shape (6,)) and load point (shape (3,) or None) as finite float arrays.

    Raises:
        UsageError: not six (three) finite numbers.
    """
    out = []
    for value, size, name, what in ((load, 6, "load", "FX FY FZ MX MY MZ"),
                                    (point, 3, "load point", "X Y Z")):
        if value is None and size == 3:
            out.append(None)
            continue
        try:
            arr = np.asarray(value, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            arr = np.zeros(0)
        if arr.size != size or not np.all(np.isfinite(arr)):
            raise UsageError(f"the {name} must be {size} finite numbers ({what})")
        out.append(arr)
    return out[0], out[1]


def load_wrench(load: Sequence[float], point: Sequence[float]) -> np.ndarray:
    """Shape (6,): ``(f ; m_p)`` about ``point`` as ``(f ; m_O)`` about the world origin."""
    w, p = check_load(load, point)
    return np.concatenate([w[:3], w[3:] + np.cross(p, w[:3])])


def _null(a: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    u, sv, vt = np.linalg.svd(a, full_matrices=True)
    rank = int(np.sum(sv > tol * max(float(sv[0]), 1e-300))) if sv.size else 0
    return u, sv, vt, rank


def statics(mech: Mechanism, state: Configuration, mobility: MobilityResult, act: Actuation,
            load: Sequence[float], load_point: Sequence[float] | None = None,
            transmission_tol: float = 1e-9) -> Statics:
    """The efforts and reactions that hold ``load`` on the platform (module docstring).

    Args:
        mech: the mechanism; state: an assembled configuration.
        mobility: the platform mobility there (limb constraint systems).
        act: the actuation (elimination and actuation screws).
        load: six numbers ``FX FY FZ MX MY MZ`` (world frame; force units, force × length).
        load_point: shape (3,), the point the moment is about (default: the platform frame's
            origin).
        transmission_tol: below this ``|Sa ∘ Se⊥|`` (unit screws, normalised) an actuator is at
            an inverse singularity: it carries no effort, its limb holds the wrench by itself.

    Raises:
        UsageError: the load is not six finite numbers, or the load point not three.

    A kinematically redundant limb (serial, more joint freedoms than 6: a 7R arm) has no
    elimination screws; its wrench on the platform is an unknown ``F`` reciprocal to its
    passive joints, and its actuators' efforts are ``F ∘ S`` (``τ = Jᵀ F``).
    """
    check_load(load, load_point)
    scale = mech.scale(state)
    L = mech.length
    if load_point is None:
        load_point = mech.platform_xyzrpy(state.q)[:3]
    point = np.asarray(load_point, dtype=float).reshape(3)
    w = load_wrench(load, point)
    n_act = len(act.actuators)
    kinds = tuple("torque" if float(np.linalg.norm(sa.vector[:3])) > 0 else "force"
                  for sa in act.actuation_screws)
    units = np.array([L if k == "torque" else 1.0 for k in kinds])  # effort = unknown × unit
    limb_no = {lb.name: k for k, lb in enumerate(mobility.limbs)}
    red = redundant_limbs(mech)
    in_red = [red[limb_no[name]] for name in act.limbs]
    # Unknowns: x = [τ' of ordinary actuators | passive magnitudes | F' of redundant limbs].
    cols, e_rows, lost = [], [], []
    for i, (sa, se) in enumerate(zip(act.actuation_screws, act.elimination_screws,
                                     strict=True)):
        if in_red[i]:
            continue
        if se is None or act.transmission[i] < transmission_tol:
            lost.append(i)
            continue
        gain = float(sa.vector @ swap_halves(se.vector))
        cols.append(scale.normalise(se.vector[None])[0] * units[i] / gain)
        e_rows.append((i, len(cols) - 1))
    n_tau = len(cols)
    owners, norms, bases, carried = [], [], [], []
    for k, lb in enumerate(mobility.limbs):
        basis = () if red[k] else lb.constraint.interpretable_basis()
        bases.append(tuple(basis))
        for c in basis:
            row = scale.normalise(c.vector[None])[0]
            nr = float(np.linalg.norm(row))
            cols.append(row / nr)
            owners.append(k)
            norms.append(nr)
            carried.append(c.vector / nr)
    for i in lost:  # an actuator at an IKS: its limb holds its transmission wrench passively
        se = act.elimination_screws[i]
        if se is not None:
            row = scale.normalise(se.vector[None])[0]
            cols.append(row / np.linalg.norm(row))
            owners.append(limb_no[act.limbs[i]])
            norms.append(0.0)  # not a basis wrench: no magnitude reported
            carried.append(se.vector / float(np.linalg.norm(row)))
    n_cols = len(cols)
    red_limbs = [k for k in range(len(mobility.limbs)) if red[k]]
    a = np.zeros((6, n_cols + 6 * len(red_limbs)))
    if n_cols:
        a[:, :n_cols] = np.array(cols).T
    extra_rows = []
    screws = mech.edge_screws(state)
    acts = set(act.actuators)
    for r, k in enumerate(red_limbs):
        a[:, n_cols + 6 * r: n_cols + 6 * r + 6] = np.eye(6)
        for e in mech.limbs[k].edges:
            if mech.graph.edges[e].name in acts:
                continue
            for srow in screws[e]:
                row = np.zeros(a.shape[1])
                row[n_cols + 6 * r: n_cols + 6 * r + 6] = swap_halves(
                    scale.normalise(srow[None])[0])
                extra_rows.append(row)
    # efforts' = E x
    e = np.zeros((n_act, a.shape[1]))
    for i, c in e_rows:
        e[i, c] = 1.0
    for i in range(n_act):
        if in_red[i]:
            r = red_limbs.index(limb_no[act.limbs[i]])
            sa_n = scale.normalise(act.actuation_screws[i].vector[None])[0]
            e[i, n_cols + 6 * r: n_cols + 6 * r + 6] = swap_halves(sa_n) * (L / units[i])
    a_full = np.vstack([a, *extra_rows]) if extra_rows else a
    b = np.concatenate([-scale.normalise(w[None])[0], np.zeros(len(extra_rows))])
    u, sv, vt, rank = _null(a_full, STATICS_TOL) if a_full.size else (
        np.eye(a_full.shape[0]), np.zeros(0), np.zeros((0, 0)), 0)
    x0 = vt[:rank].T @ ((u[:, :rank].T @ b) / sv[:rank]) if rank else np.zeros(a_full.shape[1])
    resid = b - a_full @ x0
    bnorm = max(float(np.linalg.norm(b)), 1e-300)
    null = vt[rank:]
    if float(np.linalg.norm(resid)) > 1e-7 * bnorm:
        # The load works on twists reciprocal to every column: the left null space of a.
        twists = []
        for col in u[:6, rank:].T:
            if float(np.linalg.norm(col)) > 1e-9 and abs(float(col @ resid[:6])) > 1e-7 * bnorm:
                twists.append(Screw.from_vector(
                    scale.denormalise(swap_halves(col)[None])[0]).normalized())
        moving = (e @ null.T) if null.size else np.zeros((n_act, 0))
        unb = tuple(act.actuators[i] for i in range(n_act)
                    if i not in lost and moving.size and float(np.abs(moving[i]).max()) > 1e-6)
        return Statics(w, point, tuple(act.actuators), kinds, None, False, tuple(twists), unb,
                       np.zeros((0, n_act)), tuple(), tuple(bases), False, L)
    q = _row_span((e @ null.T).T) if null.size else np.zeros((0, n_act))
    tau0 = e @ x0
    tau = tau0 - (q.T @ (q @ tau0) if q.size else 0.0)
    # the unknowns that give these efforts, minimum-norm: [A; E] x = [b; τ']
    x = np.linalg.lstsq(np.vstack([a_full, e]), np.concatenate([b, tau]), rcond=None)[0]
    passive = x[n_tau:n_cols]
    indeterminate = bool(null.size) and float(np.abs(null[:, n_tau:]).max()) > 1e-6
    efforts = tuple(float(t * units[i]) for i, t in enumerate(tau))
    results = []
    for k, lb in enumerate(mobility.limbs):
        mags = tuple(float(passive[j - n_tau] / norms[j - n_tau])
                     for j in range(n_tau, n_cols) if owners[j - n_tau] == k
                     and norms[j - n_tau] > 0)
        total = np.zeros(6)
        for j in range(n_tau, n_cols):
            if owners[j - n_tau] == k:
                total += passive[j - n_tau] * carried[j - n_tau]
        for i, _ in e_rows:
            if limb_no[act.limbs[i]] == k:
                se, sa = act.elimination_screws[i], act.actuation_screws[i]
                total += efforts[i] / float(sa.vector @ swap_halves(se.vector)) * se.vector
        if red[k]:
            r = red_limbs.index(k)
            total += scale.denormalise(x[n_cols + 6 * r: n_cols + 6 * r + 6][None])[0]
        results.append((lb.name, mags, total))
    pre = q * units[None, :] if q.size else np.zeros((0, n_act))
    return Statics(w, point, tuple(act.actuators), kinds, efforts, True, (), (), pre,
                   tuple(results), tuple(bases), indeterminate, L)


def _row_span(rows: np.ndarray) -> np.ndarray:
    """Orthonormal rows spanning ``rows`` (relative threshold :data:`STATICS_TOL`)."""
    if rows.size == 0:
        return np.zeros((0, rows.shape[1]))
    _, sv, vt = np.linalg.svd(rows, full_matrices=False)
    return vt[: int(np.sum(sv > 1e-6 * max(1.0, float(sv[0]))))]
