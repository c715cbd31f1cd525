"""Kinematic pairs as the user wrote them: S, U and C written as chains of 1-DOF joints.

URDF has no spherical, universal or cylindrical joint, so a model writes one as two or three
1-DOF tree joints with no link length between them (the macros ``spherical_joint``,
``universal_joint``, ``cylindrical_joint`` of models/macros.urdf.xacro: ``S1_x, S1_y, S1_z``;
``U1_1, U1_2``; ``C1_R, C1_P``). :func:`joint_pairs` recognises such groups, whatever their
names, and names every joint of the mechanism as the pair it belongs to:

- consecutive tree joints form a group when each body between two of them is joined to
  nothing else (no other joint, tree or loop, and neither base nor platform), and the joints'
  frame origins coincide (to ``tol × L``) in the reference configuration: no link length;
- three revolutes of independent directions (``|det| > DIRECTION_TOL``) are an **S**; two
  revolutes not parallel a **U**; a revolute and a prismatic joint along the same direction
  (either order) a **C**. A chain longer than a pair is cut from its base end, the longest pair
  first (``R R R R`` at one point: an S, then the last revolute alone).

Every other joint is a pair of one joint: ``R``, ``P``, ``H`` for tree joints, the loop joint's
own type for loop joints (a ``spherical`` loop joint is an S). The recognition depends only on
the model's structure and on its geometry in one configuration: consecutive joints with
coincident origins keep them in every configuration (the origin of a joint is on the axis of
the joint before it).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .kinematic_graph import edge_groups
from .memo import by_mechanism
from .pinocchio_adapter import joint_kind

if TYPE_CHECKING:
    from .mechanism import Mechanism

#: The smallest |sin| between a U's axes, and |det| of an S's three axis directions.
DIRECTION_TOL = 1e-6
#: Relative tolerance (of ``L``) on the distance between joint origins of one pair.
ORIGIN_TOL = 1e-9

#: The letter of a pair of one joint, by its type (joint_kind's, or the loop joint's).
LETTERS = {"revolute": "R", "continuous": "R", "prismatic": "P", "helical": "H",
           "spherical": "S", "universal": "U", "cylindrical": "C", "planar": "E"}
#: The type of a pair in words, by its letter (the figures' joint types).
TYPES = {"R": "revolute", "P": "prismatic", "H": "helical", "S": "spherical",
         "U": "universal", "C": "cylindrical", "E": "planar"}


@dataclass(frozen=True)
class Pair:
    """A kinematic pair of the mechanism: one joint, or a group written as several.

    Attributes:
        name: the pair's name: the joint's own, or for a group the joints' common name
            (``S1`` for ``S1_x, S1_y, S1_z``; the joints joined by ``+`` when they share none).
        kind: ``"S"``, ``"U"``, ``"C"`` for a group; the joint's letter (``R``, ``P``, ``H``,
            ``S``, ``U``, ``C``, ``E``) or its type in words (another type) for one joint.
        joints: the joints it is written as, in order from the base side.
        edges: their indices among the graph's edges.
    """

    name: str
    kind: str
    joints: tuple[str, ...]
    edges: tuple[int, ...]

    @property
    def type(self) -> str:
        """The pair's type in words ("spherical", "universal", "revolute", ...)."""
        return TYPES.get(self.kind, self.kind)

    def to_dict(self) -> dict:
        """JSON-ready form: name, kind, type and joints."""
        return {"name": self.name, "kind": self.kind, "type": self.type,
                "joints": list(self.joints)}


def joint_pairs(mech: Mechanism) -> tuple[Pair, ...]:
    """Every pair of ``mech``, in the order of their first edge (module docstring).

    Computed once per mechanism state (:func:`~urdfscrew.mechanism.memo.by_mechanism`: again
    after anything it depends on changes), in its reference configuration (its own data
    untouched).
    """
    return by_mechanism(mech, "joint_pairs", None, lambda: _recognise(mech))


def centre_structure(mech: Mechanism) -> tuple[list[tuple[int, ...]], list[tuple[int, ...]]]:
    """:func:`~urdfscrew.mechanism.kinematic_graph.edge_groups`, the pairs' joints kept together.

    A joint of an S or U written as revolutes has its centre where its axis meets the other
    axes of its pair (they meet at one point, the pair's centre), not where it meets every
    axis next to it: an RSSR's S written ``SB_x, SB_y, SB_z`` after the crank ``RA`` has
    ``SB_x``'s axis meeting ``RA``'s at the crank's pivot too, and the mean of the two meetings
    put its centre half-way along the crank. So each such joint's neighbours (``adjacent``)
    are its pair's other joints; ``groups`` (its limb) is unchanged.
    """
    groups, adjacent = edge_groups(mech.graph)
    adjacent = list(adjacent)
    for p in joint_pairs(mech):
        if p.kind in ("S", "U") and len(p.edges) > 1:
            for i in p.edges:
                adjacent[i] = tuple(j for j in p.edges if j != i)
    return list(groups), adjacent


def pair_names(joints: Sequence[str], pairs: Sequence[Pair]) -> list[str]:
    """``joints`` named as their pairs: each group once, where its first joint is."""
    of = {j: p for p in pairs for j in p.joints}
    out: list[str] = []
    for j in joints:
        name = of[j].name if j in of else j
        if name not in out:
            out.append(name)
    return out


def _edge_type(mech: Mechanism, i: int) -> str:
    n_tree = mech.model.njoints - 1
    if i < n_tree:
        return joint_kind(mech.model.joints[i + 1]).type
    return mech.loop_joints[i - n_tree].type


def _recognise(mech: Mechanism) -> tuple[Pair, ...]:
    g = mech.graph
    model = mech.model
    n_tree = model.njoints - 1
    data = model.createData()
    pin.forwardKinematics(model, data, mech.reference_q())
    degree = [0] * len(g.bodies)
    for e in g.edges:
        degree[e.parent] += 1
        degree[e.child] += 1
    # the 1-DOF tree joints (edge i is Pinocchio joint i + 1), their origin and direction
    line: dict[int, tuple[str, np.ndarray, np.ndarray]] = {}
    for i in range(n_tree):
        jm = model.joints[i + 1]
        kind = joint_kind(jm)
        if kind.type in ("revolute", "prismatic") and kind.axis is not None:
            m = data.oMi[i + 1]
            line[i] = (kind.type, m.translation.copy(), m.rotation @ np.asarray(kind.axis))
    inner = {g.base, g.platform}
    nxt: dict[int, int] = {}  # edge -> the next edge through a body joined to nothing else
    for i, e in enumerate(g.edges):
        if i not in line or e.child in inner or degree[e.child] != 2:
            continue
        for k, f in enumerate(g.edges):
            if k != i and k in line and f.parent == e.child:
                nxt[i] = k
    starts = [i for i in line if i in nxt and i not in nxt.values()]
    grouped: dict[int, tuple[str, tuple[int, ...]]] = {}
    for s in starts:
        chain = [s]
        while chain[-1] in nxt:
            chain.append(nxt[chain[-1]])
        k = 0
        while k < len(chain):
            for size in (3, 2):
                kind = _pair_kind([line[c] for c in chain[k:k + size]], mech.length)
                if len(chain[k:k + size]) == size and kind:
                    grouped[chain[k]] = (kind, tuple(chain[k:k + size]))
                    k += size
                    break
            else:
                k += 1
    members = {c for _, cs in grouped.values() for c in cs}
    names = set(mech.joint_names) | {lj.name for lj in mech.loop_joints}
    out = []
    for i, e in enumerate(g.edges):
        if i in grouped:
            kind, cs = grouped[i]
            joints = tuple(g.edges[c].name for c in cs)
            out.append(Pair(_group_name(joints, names), kind, joints, cs))
        elif i not in members:
            t = _edge_type(mech, i)
            out.append(Pair(e.name, LETTERS.get(t, t), (e.name,), (i,)))
    return tuple(out)


def _pair_kind(lines: list[tuple[str, np.ndarray, np.ndarray]], length: float) -> str | None:
    """"S", "U" or "C" when these consecutive joints are one, else None."""
    origins = np.array([p for _, p, _ in lines])
    if float(np.ptp(origins, axis=0).max()) > ORIGIN_TOL * max(length, 1e-300):
        return None
    types = [t for t, _, _ in lines]
    dirs = [d / np.linalg.norm(d) for _, _, d in lines]
    if len(lines) == 3 and types == ["revolute"] * 3:
        return "S" if abs(float(np.linalg.det(np.array(dirs)))) > DIRECTION_TOL else None
    if len(lines) == 2 and types == ["revolute"] * 2:
        return "U" if float(np.linalg.norm(np.cross(*dirs))) > DIRECTION_TOL else None
    if len(lines) == 2 and sorted(types) == ["prismatic", "revolute"]:
        return "C" if float(np.linalg.norm(np.cross(*dirs))) < DIRECTION_TOL else None
    return None


def _group_name(joints: tuple[str, ...], names: set[str]) -> str:
    """The joints' common name (their common prefix without a trailing ``_ - .``).

    Only where the prefix is the group's own: no joint outside the group begins with it (nor
    is named it), so that two groups never share a name (a Panda's ``panda_joint1, 2`` and
    ``panda_joint5, 6`` are ``panda_joint1+panda_joint2`` and ``panda_joint5+panda_joint6``,
    not both ``panda_joint``); else the joints' names joined by ``+``.
    """
    prefix = joints[0]
    for j in joints[1:]:
        while not j.startswith(prefix):
            prefix = prefix[:-1]
    prefix = re.sub(r"[_\-.\s]+$", "", prefix)
    if not prefix or prefix in names or any(
            n.startswith(prefix) for n in names if n not in joints):
        return "+".join(joints)
    return prefix
