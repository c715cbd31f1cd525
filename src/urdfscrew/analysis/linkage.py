"""Linkage mobility: a mechanism analysed without a platform, one block per loop group.

Without a platform there are no limbs and no platform motion; what remains is the mechanism
itself (the closure equations of :mod:`urdfscrew.closure.assembly` in the independent tree
coordinates, mimic joints folded into their leaders):

- **mobility** ``M``: the dimension of the null space of the closure Jacobian (first order,
  :func:`urdfscrew.closure.freedoms.mechanism_freedoms`), with the finite-motion check;
- **redundant closure constraints**: closure equations minus the Jacobian's rank;
- **Grübler–Kutzbach** ``GK = 6 (n − 1 − j) + Σ f − c``
  (:func:`urdfscrew.analysis.mobility.grubler_kutzbach`). With the URDF tree as spanning tree,
  ``n − 1 − j = −(loop joints)``, and the count of unknowns and equations gives exactly
  ``M = GK + redundant``: the redundant constraints are what the count misses (a planar
  four-bar: GK −2, 3 redundant, M 1);
- **idle freedoms**: the first-order freedoms that move no joint centre and no centre of mass
  (points of :meth:`urdfscrew.mechanism.mechanism.Mechanism.joint_centres`, which for a revolute
  joint is a point of its axis, and the mass centres of the bodies with mass): the spin of an S–S
  rod about its S–S line, which a URDF tree spells as revolute joints about the S centre with
  massless links between them;
- **mobility change**: the first-order mobility here against the most common value at nearby
  assembled configurations (:func:`urdfscrew.analysis.singularities.nearby_configurations`); where
  they differ (the parallelogram folded flat, where it can switch to the anti-parallelogram: 2 here,
  1 nearby) the configuration is flagged;
- **locked**: the mobility with the actuated joints held (0: the actuators drive the linkage).

**Loop groups.** Each loop joint closes one fundamental cycle of the tree: the tree path
between the bodies it joins. Two loops belong to the same group when their cycles share a body
other than the base (or a tree coordinate, through a mimic joint). Closure rows of different
groups involve disjoint coordinates, so the Jacobian is block diagonal and each group has its
own mobility, redundancy and count ``GK_g = (its tree coordinates) + Σ_loops f − 6 (its
loops)``, with ``M_g = GK_g + redundant_g``; joints on no cycle (serial chains, a free-floating
leg's hip chain) add one freedom each (``open``). The legs of a legged robot come out as one
group per leg.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..closure.equations import closure_equations
from ..closure.freedoms import coordinate_scales, mechanism_freedoms
from ..mechanism.mechanism import Configuration, Mechanism
from .finite_motion import FiniteMotionResult
from .mobility import grubler_kutzbach


@dataclass(frozen=True)
class LoopGroup:
    """Loops sharing bodies, and what they allow.

    Attributes:
        name: ``"loop group 1"``, ... in the order of their first loop joint.
        loop_joints: the group's loop joints.
        joints: the tree joints on the group's cycles, then its loop joints.
        actuators: the actuated joints among ``joints``.
        mobility: first-order freedoms of the group's coordinates.
        equations: the group's closure equations; redundant: minus their rank.
        grubler_kutzbach: the group's count (module docstring).
        locked: the group's mobility with its actuators held (None without actuators).
    """

    name: str
    loop_joints: tuple[str, ...]
    joints: tuple[str, ...]
    actuators: tuple[str, ...]
    mobility: int
    equations: int
    redundant: int
    grubler_kutzbach: int
    locked: int | None

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"name": self.name, "loop_joints": list(self.loop_joints),
                "joints": list(self.joints), "actuators": list(self.actuators),
                "mobility": self.mobility, "equations": self.equations,
                "redundant_constraints": self.redundant,
                "grubler_kutzbach": self.grubler_kutzbach, "locked_dof": self.locked}


@dataclass(frozen=True)
class LinkageMobility:
    """The mobility of a mechanism without a platform (module docstring).

    Attributes:
        mechanism: first-order mobility; idle: the freedoms moving no joint or mass centre.
        equations, redundant_constraints: closure equations and their redundancy.
        grubler_kutzbach: the spatial count.
        groups: the loop groups; open_joints: movable joints on no loop.
        nearby: the first-order mobility at nearby configurations (most common; None when none
            could be assembled); mobility_changes: it differs from ``mechanism``.
        actuators, locked_dof: the actuated joints and the mobility with them held.
        finite: the finite-motion check (None if not run).
        tol, length: rank tolerance and characteristic length; singular_values: of the scaled
            closure Jacobian.
    """

    mechanism: int
    idle: int
    equations: int
    redundant_constraints: int
    grubler_kutzbach: int
    groups: tuple[LoopGroup, ...]
    open_joints: tuple[str, ...]
    nearby: int | None
    actuators: tuple[str, ...]
    locked_dof: int | None
    finite: FiniteMotionResult | None
    tol: float
    length: float
    singular_values: tuple[float, ...] = ()

    @property
    def mobility_changes(self) -> bool:
        """True when the mobility here differs from the mobility nearby."""
        return self.nearby is not None and self.nearby != self.mechanism

    def to_dict(self) -> dict:
        """JSON-ready form (the "mobility", "loop_groups", ... keys of ``analyse --json``)."""
        return {
            "mobility": {"platform": None, "mechanism": self.mechanism, "idle": self.idle,
                         "redundant_constraints": self.redundant_constraints,
                         "closure_equations": self.equations,
                         "grubler_kutzbach": self.grubler_kutzbach,
                         "nearby": self.nearby, "mobility_changes": self.mobility_changes,
                         "finite": None if self.finite is None else self.finite.all_finite,
                         "locked_dof": self.locked_dof},
            "loop_groups": [g.to_dict() for g in self.groups],
            "open_joints": list(self.open_joints),
            "finite_motion": None if self.finite is None else self.finite.to_dict(),
            "tolerance": {"rank": self.tol, "length": self.length,
                          "mechanism_singular_values": list(self.singular_values)},
        }


def rank_of(sv: np.ndarray, tol: float) -> int:
    """How many singular values ``sv`` (descending) count: above ``tol × max(1, σ_1)``."""
    sv = np.asarray(sv, dtype=float).reshape(-1)
    if sv.size == 0:
        return 0
    return int(np.sum(sv > tol * max(1.0, float(sv[0]))))


def _rank(a: np.ndarray, tol: float) -> int:
    if a.size == 0:
        return 0
    return rank_of(np.linalg.svd(a, compute_uv=False), tol)


def _cycle(mech: Mechanism, u: int, v: int) -> tuple[set[int], list[int]]:
    """Bodies and tree joints (Pinocchio ids) of the tree path between bodies ``u`` and ``v``."""
    parents = mech.model.parents

    def up(b: int) -> list[int]:
        out = [b]
        while b != 0:
            b = int(parents[b])
            out.append(b)
        return out

    pu, pv = up(u), up(v)
    common = set(pu) & set(pv)
    lca = next(b for b in pu if b in common)
    path = pu[:pu.index(lca)] + pv[:pv.index(lca)]
    return set(path) | {lca}, path  # a body above lca is not on the cycle; joint id = child


def loop_groups(mech: Mechanism) -> list[tuple[list[int], list[str]]]:
    """Per group, ``(loop joint indices, free tree joints on its cycles)``, in loop order."""
    g = mech.graph
    free = mech.free_joints
    cycles = []
    for k, e in enumerate(g.edges[len(g.edges) - len(mech.loop_joints):]):
        bodies, joints = _cycle(mech, e.parent, e.child)
        cols = set()
        for j in joints:
            name = mech.model.names[j]
            cols.add(mech.mimic[name][0] if name in mech.mimic else name)
        cycles.append((k, bodies - {g.base}, cols))
    parent = list(range(len(cycles)))

    def find(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for a in range(len(cycles)):
        for b in range(a):
            if cycles[a][1] & cycles[b][1] or cycles[a][2] & cycles[b][2]:
                parent[find(a)] = find(b)
    groups: dict[int, tuple[list[int], set[str]]] = {}
    for k, _, cols in cycles:
        loops, names = groups.setdefault(find(k), ([], set()))
        loops.append(k)
        names |= cols
    return [(loops, [n for n in free if n in names]) for loops, names in groups.values()]


def point_velocities(mech: Mechanism, state: Configuration, twists: np.ndarray, scale
                     ) -> np.ndarray:
    """Shape (m, 3 p): the velocities of the mechanism's points under ``m`` motions.

    The points are the joint centres (on both bodies of each joint with one) and the centres
    of mass of the bodies with mass (module docstring); ``twists`` shape (m, bodies, 6) are body
    twists in ``scale``'s normalised frame (velocities come out divided by ``L``). Zero columns
    when there is no point.
    """
    centres = mech.joint_centres(state)
    points: list[tuple[int, np.ndarray]] = []
    for e, c in zip(mech.graph.edges, centres, strict=True):
        if c is not None:
            points += [(e.parent, c), (e.child, c)]
    mech.update(state.q)
    for j, lever in mech.mass_levers:
        points.append((j, mech.data.oMi[j].act(lever)))
    m = twists.shape[0]
    if not points or m == 0:
        return np.zeros((m, 3 * len(points)))
    c0, L = np.asarray(scale.centre), scale.length
    vel = []
    for body, p in points:
        t = twists[:, body, :]  # (ω ; v_c / L) per motion
        vel.append(t[:, 3:] + np.cross(t[:, :3], (np.asarray(p) - c0) / L))
    return np.hstack(vel)


def idle_freedoms(mech: Mechanism, state: Configuration, tol: float) -> int:
    """First-order freedoms moving no joint centre and no centre of mass (module docstring)."""
    edges = list(range(len(mech.graph.edges)))
    sol, scale, tol = mech.motion_solution(state, edges, tol)
    n = sol.twists.shape[0]
    if n == 0:
        return 0
    vel = point_velocities(mech, state, sol.twists, scale)
    return n if vel.shape[1] == 0 else n - _rank(vel, tol)


def nearby_mobility(mech: Mechanism, state: Configuration, tol: float) -> int | None:
    """The most common first-order mobility at nearby configurations (ties: the smaller)."""
    from .singularities import nearby_configurations

    counts = Counter(mechanism_freedoms(mech, c.q, tol)[0].shape[0]
                     for c in nearby_configurations(mech, state, tol))
    if not counts:
        return None
    return min(counts, key=lambda m: (-counts[m], m))


def linkage_mobility(mech: Mechanism, state: Configuration, actuators: Sequence[str],
                     tol: float, finite: FiniteMotionResult | None = None) -> LinkageMobility:
    """The linkage analysis of the module docstring at an assembled configuration."""
    theta, sv = mechanism_freedoms(mech, state.q, tol)
    eq = closure_equations(mech, state.q)
    free = mech.free_joints
    jac = np.zeros((eq.residual.size, len(free)))
    if eq.residual.size:
        jac = eq.jacobian @ mech.rate_reduction() * coordinate_scales(mech)[None, :] / mech.length
    acts = tuple(actuators)
    groups, on_loops = [], set()
    for i, (loops, cols) in enumerate(loop_groups(mech)):
        rows = np.concatenate([np.arange(eq.slices[mech.loop_joints[k].name].start,
                                         eq.slices[mech.loop_joints[k].name].stop)
                               for k in loops]).astype(int)
        ci = [free.index(c) for c in cols]
        block = jac[np.ix_(rows, ci)]
        rank = _rank(block, tol)
        loop_f = sum(len(mech.graph.edges[len(mech.graph.edges) - len(mech.loop_joints) + k].dofs)
                     for k in loops)
        tree = [n for n in mech.joint_names if n in cols
                or (n in mech.mimic and mech.mimic[n][0] in cols)]
        g_acts = tuple(a for a in acts if a in cols)
        locked = None
        if g_acts:
            keep = [j for j, c in zip(ci, cols, strict=True) if c not in g_acts]
            locked = len(keep) - _rank(jac[np.ix_(rows, keep)], tol)
        names = tuple(mech.loop_joints[k].name for k in loops)
        groups.append(LoopGroup(f"loop group {i + 1}", names, (*tree, *names), g_acts,
                                len(cols) - rank, rows.size, rows.size - rank,
                                len(cols) + loop_f - 6 * len(loops), locked))
        on_loops |= set(cols)
    open_joints = tuple(n for n in free if n not in on_loops)
    locked_dof = None
    if acts:
        locked_dof = int(mechanism_freedoms(mech, state.q, tol, held=acts)[0].shape[0])
    m = int(theta.shape[0])
    rank = len(free) - m
    return LinkageMobility(m, idle_freedoms(mech, state, tol), int(eq.residual.size),
                           int(eq.residual.size) - rank, grubler_kutzbach(mech), tuple(groups),
                           open_joints, nearby_mobility(mech, state, tol), acts, locked_dof,
                           finite, tol, mech.length, tuple(float(x) for x in np.atleast_1d(sv)))
