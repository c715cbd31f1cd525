"""The kinematic graph: rigid bodies, joints between them, limbs, and velocity-level closure.

Links joined by fixed joints form one rigid **body**. Every movable tree joint and every
non-fixed loop joint is an **edge** from one body to another, carrying one screw per freedom:
the twist of the second body relative to the first is ``Σ θ_k S_k``.

Removing the base and the platform bodies splits the rest into connected components; a
component touching both is a **limb**, one touching only one of them (or neither) an
**appendage** (e.g. gripper fingers on an end effector). An edge joining base and platform
directly is a limb of its own. A limb holds only the edges on some simple path from the base
to the platform (through the limb's bodies); a branch hanging off a limb's body (a humanoid's
other arm and head off the torso of the chain from the floor to one hand) is an appendage.

Velocity closure (:func:`solve_motion`): unknowns are every body's twist ``V_b`` (the fixed
body's is zero) and every joint rate; each edge ``u → v`` gives ``V_v − V_u − Σ θ_k S_k = 0``.
The solution space holds exactly the motions compatible with every loop, internal loops
included; its projection on a body's twist is that body's motion system.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from ..errors import ModelError
from ..formats.mechanism_format import LoopJointSpec
from ..screws import rank_decisions as rd
from .loop_joints import dof_labels


@dataclass(frozen=True)
class Edge:
    """A joint between two bodies.

    Attributes:
        name: joint name.
        parent, child: body indices (the screws give child's twist relative to parent).
        dofs: labels of the joint's freedoms (one per screw), e.g. ``("S2[x]", ...)``.
        rates: for each freedom, ``(rate index, multiplier)``: mimic joints share the rate of
            the joint they follow, scaled.
        loop: True for a loop joint.
    """

    name: str
    parent: int
    child: int
    dofs: tuple[str, ...]
    rates: tuple[tuple[int, float], ...]
    loop: bool = False


@dataclass(frozen=True)
class Limb:
    """A limb: a connected set of bodies between base and platform.

    Attributes:
        name: "limb 1", "limb 2", ... in file order of their first joint.
        bodies: body indices inside the limb.
        edges: indices of the edges touching the limb (into the graph's edge list).
        joints: joint names, in edge order.
        internal_loops: independent loops inside the limb: its edges minus those of a
            spanning tree of its bodies and the base and platform it touches.
    """

    name: str
    bodies: tuple[int, ...]
    edges: tuple[int, ...]
    joints: tuple[str, ...]
    internal_loops: int

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        return {"name": self.name, "joints": list(self.joints),
                "internal_loops": self.internal_loops}


@dataclass(frozen=True)
class KinematicGraph:
    """Bodies and edges of a mechanism.

    Attributes:
        bodies: per body, the names of its links.
        edges: the joints between bodies.
        base, platform: body indices (platform None for a linkage).
        limbs, appendages: as in the module docstring.
        n_rates: number of independent joint rates (mimic joints excluded).
    """

    bodies: tuple[tuple[str, ...], ...]
    edges: tuple[Edge, ...]
    base: int
    platform: int | None
    n_rates: int
    limbs: tuple[Limb, ...] = field(default=())
    appendages: tuple[Limb, ...] = field(default=())

    def body_of(self, link: str) -> int:
        """The body holding ``link``."""
        for i, names in enumerate(self.bodies):
            if link in names:
                return i
        raise KeyError(link)


def _root(parent, i: int) -> int:
    """Union-find: the root of ``i`` in ``parent`` (a list or dict, compressed on the way)."""
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


def split_limbs(bodies: int, edges: list[Edge], base: int,
                platform: int | None) -> tuple[list[Limb], list[Limb]]:
    """Limbs and appendages (module docstring)."""
    removed = {base} if platform is None else {base, platform}
    parent = list(range(bodies))
    for e in edges:
        if e.parent not in removed and e.child not in removed:
            parent[_root(parent, e.parent)] = _root(parent, e.child)
    groups: dict[int, list[int]] = {}
    for b in range(bodies):
        if b not in removed:
            groups.setdefault(_root(parent, b), []).append(b)
    comps: list[tuple[int, list[int], list[int]]] = []
    for members in groups.values():
        ms = set(members)
        eidx = [i for i, e in enumerate(edges) if e.parent in ms or e.child in ms]
        comps.append((min(eidx) if eidx else 10**9, members, eidx))
    for i, e in enumerate(edges):
        if e.parent in removed and e.child in removed:
            comps.append((i, [], [i]))
    pieces: list[tuple[int, list[int], list[int], bool]] = []
    for first, members, eidx in comps:
        touched = {b for i in eidx for b in (edges[i].parent, edges[i].child)} & removed
        if platform is None or touched != {base, platform}:
            pieces.append((first, members, eidx, False))
            continue
        core = on_paths([(edges[i].parent, edges[i].child) for i in eidx], base, platform)
        limb_edges = [i for k, i in enumerate(eidx) if k in core]
        bodies = {b for i in limb_edges for b in (edges[i].parent, edges[i].child)} - removed
        pieces.append((min(limb_edges), sorted(bodies), limb_edges, True))
        pieces += _branches([i for k, i in enumerate(eidx) if k not in core], edges,
                            bodies | removed)
    pieces.sort(key=lambda c: c[0])
    limbs, apps = [], []
    for _, members, eidx, is_limb in pieces:
        touched = {b for i in eidx for b in (edges[i].parent, edges[i].child)} - set(members)
        # A spanning tree of the piece plus the other bodies it touches has
        # (members + touched - 1) edges; every further edge closes an internal loop.
        loops = len(eidx) - (len(members) + len(touched) - 1)
        target = limbs if is_limb else apps
        name = f"limb {len(limbs) + 1}" if is_limb else f"appendage {len(apps) + 1}"
        target.append(Limb(name, tuple(sorted(members)), tuple(eidx),
                           tuple(dict.fromkeys(edges[i].name for i in eidx)), max(0, loops)))
    return limbs, apps


def on_paths(links: Sequence[tuple[int, int]], s: int, t: int) -> set[int]:
    """The edges ``links`` (body pairs, parallel ones allowed) on a simple path from ``s`` to ``t``.

    They are the edges of the biconnected block that holds a virtual edge ``s``–``t``: an edge
    is on a simple ``s``–``t`` path exactly when it lies on a cycle with that edge. The blocks
    come from one depth-first search (Hopcroft–Tarjan, iterative, with a stack of edges).

    Returns:
        Indices into ``links``.
    """
    virtual = len(links)
    ends = [*links, (s, t)]
    adj: dict[int, list[tuple[int, int]]] = {}
    for k, (a, b) in enumerate(ends):
        adj.setdefault(a, []).append((b, k))
        adj.setdefault(b, []).append((a, k))
    disc, low = {s: 0}, {s: 0}
    stack: list[int] = []
    todo = [(s, -1, iter(adj[s]))]
    while todo:
        u, via, it = todo[-1]
        step = next(((v, k) for v, k in it if k != via), None)
        if step is not None:
            v, k = step
            if v not in disc:
                disc[v] = low[v] = len(disc)
                stack.append(k)
                todo.append((v, k, iter(adj[v])))
            elif disc[v] < disc[u]:  # a back edge to an ancestor
                stack.append(k)
                low[u] = min(low[u], disc[v])
            continue
        todo.pop()
        if not todo:
            break
        p = todo[-1][0]
        low[p] = min(low[p], low[u])
        if low[u] >= disc[p]:  # p separates the block through the edge p-u: pop it
            block = []
            while True:
                k = stack.pop()
                block.append(k)
                if k == via:
                    break
            if virtual in block:
                return {k for k in block if k != virtual}
    return set()


def _branches(eidx: list[int], edges: Sequence[Edge], outside: set[int]
              ) -> list[tuple[int, list[int], list[int], bool]]:
    """The edges of a limb's component off its base-platform paths, as appendages.

    Grouped by the bodies they share (not through ``outside``: the limb's bodies, base and
    platform).
    """
    group: dict[int, int] = {}
    parent = {i: i for i in eidx}
    for i in eidx:
        for b in (edges[i].parent, edges[i].child):
            if b in outside:
                continue
            if b in group:
                parent[_root(parent, i)] = _root(parent, group[b])
            else:
                group[b] = i
    out: dict[int, list[int]] = {}
    for i in eidx:
        out.setdefault(_root(parent, i), []).append(i)
    return [(min(es), sorted({b for i in es for b in (edges[i].parent, edges[i].child)}
                             - outside), es, False) for es in out.values()]


def edge_groups(graph: KinematicGraph) -> tuple[list[tuple[int, ...]], list[tuple[int, ...]]]:
    """The structure of the joint centres: per edge its group, and its neighbours in it.

    Returns:
        (groups, adjacent): per edge, "its limb" (the edges of the limb it is in, else every
        edge); per edge, the edges of its group next to it (sharing a body).
    """
    everything = tuple(range(len(graph.edges)))
    groups = [everything] * len(everything)
    for lb in graph.limbs:
        for i in lb.edges:
            groups[i] = tuple(lb.edges)
    edges = graph.edges
    adjacent = [tuple(j for j in groups[i] if j != i and {edges[j].parent, edges[j].child}
                      & {e.parent, e.child}) for i, e in enumerate(edges)]
    return groups, adjacent


@dataclass(frozen=True)
class MotionSolution:
    """Velocity-closure solution space.

    Attributes:
        rates: shape (n_free, n_rates): a basis of the feasible joint-rate vectors (rows).
        twists: shape (n_free, bodies, 6): the body twists of each basis vector.
        singular_values: of the closure matrix, behind the null-space dimension.
    """

    rates: np.ndarray
    twists: np.ndarray
    singular_values: np.ndarray


@functools.lru_cache(maxsize=256)
def _closure_template(n_bodies: int, edges: tuple[Edge, ...], fixed: int, n_rates: int
                      ) -> tuple[np.ndarray, np.ndarray, tuple | None]:
    """The velocity-closure matrix of :func:`solve_motion` without its screws, and its columns.

    It depends on the edges alone (read-only, kept): shape (6 edges, 6 bodies + rates), the
    body-twist blocks ``+I`` (child) and ``−I`` (parent); the mask of the columns kept (not
    the fixed body's, not an untouched body's, not an unused rate's); and where each screw
    goes, ``(rows (m, 6), columns (m, 1), multipliers (m, 1), the kept matrix, the columns in
    it (m, 1))`` for the m screws of the edges in order, or None where two screws of one edge
    share a rate (they add up in one entry).
    """
    nb = 6 * n_bodies
    a = np.zeros((6 * len(edges), nb + n_rates))
    for k, e in enumerate(edges):
        rows = slice(6 * k, 6 * k + 6)
        a[rows, 6 * e.child: 6 * e.child + 6] += np.eye(6)
        a[rows, 6 * e.parent: 6 * e.parent + 6] -= np.eye(6)
    keep = np.ones(nb + n_rates, dtype=bool)
    keep[6 * fixed: 6 * fixed + 6] = False
    used = np.zeros(n_rates, dtype=bool)
    for e in edges:
        for ri, _ in e.rates:
            used[ri] = True
    keep[nb:] &= used
    touched = np.zeros(n_bodies, dtype=bool)
    for e in edges:
        touched[e.parent] = touched[e.child] = True
    for b in range(n_bodies):
        if not touched[b]:
            keep[6 * b: 6 * b + 6] = False
    a.setflags(write=False)
    keep.setflags(write=False)
    slots = [(k, ri, mult) for k, e in enumerate(edges) for ri, mult in e.rates]
    fill = None
    if len({(k, ri) for k, ri, _ in slots}) == len(slots):
        rows = np.array([np.arange(6 * k, 6 * k + 6) for k, _, _ in slots],
                        dtype=np.intp).reshape(-1, 6)
        cols = np.array([nb + ri for _, ri, _ in slots], dtype=np.intp).reshape(-1, 1)
        mults = np.array([m for _, _, m in slots], dtype=float).reshape(-1, 1)
        # the kept matrix and the screws' columns in it (every rate an edge uses is kept)
        kept = a[:, keep]
        kept.setflags(write=False)
        kept_cols = (np.cumsum(keep) - 1)[cols]
        fill = (rows, cols, mults, kept, kept_cols)
    return a, keep, fill


def closure_matrix(n_bodies: int, edges: list[Edge], edge_screws: list[np.ndarray], fixed: int,
                   n_rates: int) -> tuple[np.ndarray, np.ndarray]:
    """The velocity-closure matrix of :func:`solve_motion` (its arguments) and its columns.

    Returns:
        (A, keep): ``A`` shape (6 edges, kept columns), the columns kept being the twists of
        the bodies the edges touch (not the fixed one's), in body order, then the rates they
        use, in rate order; ``keep`` the mask of those columns among ``6 n_bodies + n_rates``.
    """
    nb = 6 * n_bodies
    template, keep, fill = _closure_template(n_bodies, tuple(edges), fixed, n_rates)
    screws = (np.concatenate([np.zeros((0, 6)), *edge_screws]) if fill is not None
              and len(edge_screws) == len(edges) else None)
    if screws is not None and screws.shape[0] == fill[0].shape[0]:
        # every entry written once: the products and differences of the loop below, at once,
        # on the kept columns only
        a = fill[3].copy()
        a[fill[0], fill[4]] -= fill[2] * screws
        return a, keep
    a = template.copy()
    for k, (e, s) in enumerate(zip(edges, edge_screws, strict=True)):
        rows = slice(6 * k, 6 * k + 6)
        for (ri, mult), screw in zip(e.rates, s, strict=True):
            a[rows, nb + ri] -= mult * screw
    return a[:, keep], keep


def solve_motion(n_bodies: int, edges: list[Edge], edge_screws: list[np.ndarray], fixed: int,
                 n_rates: int, tol: float) -> MotionSolution:
    """Null space of the velocity-closure equations of the given edges.

    Args:
        n_bodies: number of bodies (twist unknowns; ``fixed`` has zero twist).
        edges: the edges taking part.
        edge_screws: per edge, shape (dofs, 6): its screws (normalised frame, unit rows).
        fixed: the body held still.
        n_rates: number of rate unknowns (indices used by edges' ``rates``).
        tol: relative tolerance on singular values.
    """
    nb = 6 * n_bodies
    sub, keep = closure_matrix(n_bodies, edges, edge_screws, fixed, n_rates)
    if sub.shape[0] == 0 or sub.shape[1] == 0:
        null = np.eye(sub.shape[1])
        sv = np.zeros(0)
    else:
        sv, vt = rd.svd(sub)
        rank = int(rd.rank(sv, tol, absolute=True))
        null = vt[rank:]
    full = np.zeros((null.shape[0], nb + n_rates))
    full[:, keep] = null
    twists = full[:, :nb].reshape(-1, n_bodies, 6)
    return MotionSolution(full[:, nb:], twists, sv)


def graph_of_model(m: pin.Model, loop_joints: Sequence[LoopJointSpec],
                   loop_frames: Sequence[tuple[int, int]],
                   mimic: Mapping[str, tuple[str, float, float]], base_frame: int,
                   platform_frame: int | None, name: str) -> KinematicGraph:
    """The kinematic graph of a Pinocchio tree (1-DOF joints) closed by loop joints.

    Args:
        m: the tree.
        loop_joints: the closures; ``loop_frames`` their two frames' ids in ``m``.
        mimic: joint -> (the joint it follows, multiplier, offset).
        base_frame, platform_frame: the BODY frames of the base and the platform (or None).
        name: the model's name, for errors.

    Raises:
        ModelError: a tree joint of several freedoms, an unknown mimicked joint, or a platform
            rigidly fixed to the base.
    """
    links_of: list[list[str]] = [[] for _ in range(m.njoints)]
    for f in m.frames:  # one pass (linear in the frames), in frame order
        if f.type == pin.FrameType.BODY:
            links_of[f.parentJoint].append(f.name)
    bodies = [tuple(names) for names in links_of]
    index = {m.names[j]: j for j in range(1, m.njoints)}
    edges: list[Edge] = []
    for j in range(1, m.njoints):
        joint = m.names[j]
        if m.joints[j].nv != 1:
            raise ModelError(f"joint '{joint}' has {m.joints[j].nv} velocity coordinates;"
                             " only 1-DOF tree joints are supported", name)
        if joint in mimic:
            target, mult, _ = mimic[joint]
            if target not in index:
                raise ModelError(f"joint '{joint}' mimics unknown joint '{target}'", name)
            rate = (m.joints[index[target]].idx_v, float(mult))
        else:
            rate = (m.joints[j].idx_v, 1.0)
        edges.append(Edge(joint, int(m.parents[j]), j, (joint,), (rate,)))
    n_rates = m.nv
    for lj, (f1, f2) in zip(loop_joints, loop_frames, strict=True):
        labels = dof_labels(lj)
        rates = tuple((n_rates + k, 1.0) for k in range(len(labels)))
        n_rates += len(labels)
        edges.append(Edge(lj.name, m.frames[f1].parentJoint, m.frames[f2].parentJoint,
                          tuple(labels), rates, loop=True))
    base = m.frames[base_frame].parentJoint
    plat = None if platform_frame is None else m.frames[platform_frame].parentJoint
    if plat is not None and plat == base:
        raise ModelError(f"the platform '{m.frames[platform_frame].name}' is rigidly fixed to"
                         " the base", name)
    limbs, apps = split_limbs(len(bodies), edges, base, plat)
    return KinematicGraph(tuple(bodies), tuple(edges), base, plat, n_rates, tuple(limbs),
                          tuple(apps))
