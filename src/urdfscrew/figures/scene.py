"""What a view shows at one configuration, as plain data: the skeleton and the drawn screws.

No plotting library here: :mod:`urdfscrew.figures.interactive` turns a :class:`Scene` into plotly
traces, and tests check the data. The seed's convention (Zhao et al. 2009, §2): **twists dashed,
wrenches solid; a line vector has a solid arrowhead, a couple vector a hollow one**; a screw of
finite pitch is marked with its pitch.

Systems (one legend entry each, same list at every configuration of a view):

- per limb, its **joint twists** (one per joint freedom, drawn at the joint) and its
  **constraint wrenches** (a basis of the limb constraint system);
- for the platform, its **motion twists** and **constraint wrenches**;
- with actuators, the **actuation screws** (each actuated joint's twist, at the joint) and the
  **elimination screws** (one wrench per actuator, where it exists).

Line vectors are drawn on their axis, centred on the axis point nearest a reference point (the
joint for joint twists and actuation screws, the mean joint position of the limb for limb
systems, the platform centre for platform systems); couples are free vectors drawn from the
reference point. All coordinates are world-frame, in the model's length units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import UsageError
from ..mechanism.pairs import joint_pairs
from ..mechanism.pinocchio_adapter import joint_kind
from ..screws.wording import fmt_num, screw_to_dict

#: The systems a view can show, by key (``--show``); ``all`` is every one.
SHOW_KEYS = ("joint-twists", "limb-constraints", "platform-motions", "platform-constraints",
             "actuation", "elimination")
#: Shown at first when ``show`` is not given (the others are one legend click away).
DEFAULT_SHOW = ("limb-constraints", "platform-motions", "actuation", "elimination")
LEGEND = ("twists dashed, wrenches solid; line vector: solid arrowhead, couple: hollow"
          " arrowhead; h = pitch of a screw of finite pitch")
COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#bcbd22")
PLATFORM_COLOUR = "#000000"
ACTUATION_COLOUR = "#17becf"
ELIMINATION_COLOUR = "#7b4173"


@dataclass(frozen=True)
class SystemSpec:
    """One system of a view (one legend entry).

    Attributes:
        name: e.g. "limb 1 constraint wrenches", "platform motion twists".
        role: "twist" or "wrench" (dashed or solid).
        key: one of :data:`SHOW_KEYS`.
        colour: CSS colour.
    """

    name: str
    role: str
    key: str
    colour: str


@dataclass(frozen=True)
class ViewScrew:
    """One drawn screw.

    Attributes:
        system: the :class:`SystemSpec` name.
        role: "twist" or "wrench".
        kind: "line", "couple" or "screw".
        label: the joint freedom or actuator it belongs to ("" for a basis screw).
        start, end: shape (3,), the drawn segment; the arrowhead is at ``end``.
        plucker: shape (6,), ray coordinates ``(s ; s0)``.
        pitch: length units; None for a couple, 0 for a line.
        text: the screw in words (the ``text`` of its JSON form).
    """

    system: str
    role: str
    kind: str
    label: str
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    plucker: tuple[float, ...]
    pitch: float | None
    text: str

    @property
    def plucker_text(self) -> str:
        """``(s ; s0) = (a, b, c ; d, e, f)`` with 4 significant digits.

        A component below the decision tolerance (1e-9) of the largest prints as 0: round-off.
        """
        top = max((abs(x) for x in self.plucker), default=0.0)
        p = [fmt_num(x, floor=max(5e-13, 1e-9 * top)) for x in self.plucker]
        return f"(s ; s0) = ({', '.join(p[:3])} ; {', '.join(p[3:])})"


@dataclass(frozen=True)
class ViewJoint:
    """A pair of the skeleton: name, type ("revolute", "prismatic", "spherical", ...), point.

    A pair written as several joints (an S as ``S1_x, S1_y, S1_z``:
    :mod:`urdfscrew.mechanism.pairs`) is one ViewJoint, named as the pair, with its joints.
    """

    name: str
    type: str
    point: tuple[float, float, float]
    joints: tuple[str, ...] = ()


@dataclass(frozen=True)
class Scene:
    """Everything drawn at one configuration.

    Attributes:
        screws: the drawn screws, system by system.
        joints: every joint (tree and loop) at its drawn point.
        links: segments ``(start, end)`` between joints of the same moving link.
        base, platform: closed outlines through the joints on them, shape (n, 3) as tuples.
        summary: e.g. "3 DOF 1T2R".
    """

    screws: tuple[ViewScrew, ...]
    joints: tuple[ViewJoint, ...]
    links: tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]
    base: tuple[tuple[float, ...], ...]
    platform: tuple[tuple[float, ...], ...]
    summary: str

    def count(self, system: str, kind: str | None = None) -> int:
        """Number of screws drawn in ``system`` (of ``kind`` if given)."""
        return sum(1 for s in self.screws
                   if s.system == system and (kind is None or s.kind == kind))


def check_show(show: Sequence[str] | str | None) -> tuple[str, ...]:
    """The show keys, validated (``"all"`` or None for the defaults expanded).

    Raises:
        UsageError: an unknown key (the message lists the accepted ones).
    """
    if show is None:
        return DEFAULT_SHOW
    items = [show] if isinstance(show, str) else list(show)
    keys: list[str] = []
    for item in items:
        for k in (s.strip() for s in str(item).split(",")):
            if k == "all":
                keys.extend(SHOW_KEYS)
            elif k in SHOW_KEYS:
                keys.append(k)
            else:
                raise UsageError(f"show: unknown system {k!r}; accepted: "
                                 + ", ".join((*SHOW_KEYS, "all")))
    return tuple(dict.fromkeys(keys))


def systems(mech, actuators: Sequence[str]) -> tuple[SystemSpec, ...]:
    """The systems of a view of ``mech`` (the same at every configuration)."""
    out: list[SystemSpec] = []
    for k, lb in enumerate(mech.limbs):
        c = COLOURS[k % len(COLOURS)]
        out.append(SystemSpec(f"{lb.name} joint twists", "twist", "joint-twists", c))
        out.append(SystemSpec(f"{lb.name} constraint wrenches", "wrench", "limb-constraints", c))
    if mech.graph.platform is None:  # a linkage: its joint twists, one system
        return (SystemSpec("joint twists", "twist", "joint-twists", COLOURS[0]),)
    out.append(SystemSpec("platform motion twists", "twist", "platform-motions", PLATFORM_COLOUR))
    out.append(SystemSpec("platform constraint wrenches", "wrench", "platform-constraints",
                          PLATFORM_COLOUR))
    if actuators:
        out.append(SystemSpec("actuation screws", "twist", "actuation", ACTUATION_COLOUR))
        out.append(SystemSpec("elimination screws", "wrench", "elimination",
                              ELIMINATION_COLOUR))
    return tuple(out)


def edge_types(mech) -> list[str]:
    """Per graph edge, its joint type in words ("revolute", "prismatic", "spherical", ...)."""
    n_tree = mech.model.njoints - 1
    out = []
    for i in range(len(mech.graph.edges)):
        if i < n_tree:
            out.append(joint_kind(mech.model.joints[i + 1]).type)
        else:
            t = mech.loop_joints[i - n_tree].type
            out.append("revolute" if t == "continuous" else t)
    return out


def joint_types(mech) -> list[str]:
    """Per pair of the mechanism, its type in words.

    The pairs of :func:`~urdfscrew.mechanism.pairs.joint_pairs`: an S written as three
    revolutes is "spherical", a single joint its own type (:func:`edge_types`).
    """
    edges = edge_types(mech)
    return [edges[p.edges[0]] if len(p.edges) == 1 else p.type for p in joint_pairs(mech)]


def _tuple(x) -> tuple[float, ...]:
    return tuple(float(v) for v in x)


def _polygon(points: list[np.ndarray]) -> tuple[tuple[float, ...], ...]:
    """A closed outline through ``points`` (ordered by angle in their best-fit plane)."""
    if not points:
        return ()
    arr = np.unique(np.round(np.array(points), 12), axis=0)
    if arr.shape[0] >= 3:
        c = arr.mean(axis=0)
        _, _, vt = np.linalg.svd(arr - c)
        ang = np.arctan2((arr - c) @ vt[1], (arr - c) @ vt[0])
        arr = arr[np.argsort(ang)]
        arr = np.vstack([arr, arr[:1]])
    return tuple(_tuple(p) for p in arr)


def _skeleton(mech, state):
    """Joints, link segments, base and platform outlines, and the body anchor points.

    Joints are drawn at their centres
    (:meth:`~urdfscrew.mechanism.mechanism.Mechanism.edge_points`), except when every centre is the
    same point (a spherical mechanism such as the Agile Eye, whose axes all meet at one point): then
    at the joint frames' origins, as the model draws them, so the links can be seen.
    """
    pts = mech.edge_points(state)
    if len(pts) > 1 and float(np.ptp(np.array(pts), axis=0).max()) < 1e-6 * mech.length:
        pts = [mech.data.oMi[j].translation.copy() for j in range(1, mech.model.njoints)]
        pts += [mech.loop_frames(k)[0].translation.copy() for k in range(len(mech.loop_joints))]
    g = mech.graph
    anchor: dict[int, list[np.ndarray]] = {}
    for e, p in zip(g.edges, pts, strict=True):
        anchor.setdefault(e.parent, []).append(p)
        anchor.setdefault(e.child, []).append(p)
    links = []
    for body, members in anchor.items():
        if body in (g.base, g.platform):
            continue
        for a in range(len(members)):
            for b in range(a + 1, len(members)):
                if float(np.linalg.norm(members[a] - members[b])) > 1e-9 * mech.length:
                    links.append((_tuple(members[a]), _tuple(members[b])))
    # one marker per pair: an S written as three revolutes is one spherical joint
    joints = tuple(ViewJoint(pr.name, t, _tuple(np.mean([pts[i] for i in pr.edges], axis=0)),
                             pr.joints)
                   for pr, t in zip(joint_pairs(mech), joint_types(mech), strict=True))
    base = _polygon(anchor.get(g.base, []))
    platform = _polygon(anchor.get(g.platform, [])) if g.platform is not None else ()
    return pts, anchor, joints, tuple(links), base, platform


def _drawn(spec: SystemSpec, sc, ref: np.ndarray, half: float, L: float, label: str = "",
           couple_offset: np.ndarray | None = None) -> ViewScrew:
    """A screw drawn about ``ref``: a located axis centred there, a couple starting there."""
    d = screw_to_dict(sc, spec.role, L)
    direction = np.asarray(d["direction"])
    if d["kind"] == "couple":
        start = ref + (np.zeros(3) if couple_offset is None else couple_offset)
        end = start + direction * 2 * half
    else:
        p = sc.point_nearest(ref)
        start, end = p - direction * half, p + direction * half
    return ViewScrew(spec.name, spec.role, d["kind"], label, _tuple(start), _tuple(end),
                     _tuple(d["plucker"]), d["pitch"], d["text"])


def _screw(row):
    from ..screws.screw import Screw

    return Screw.from_vector(row)


def scene(mech, state, analysis, specs: Sequence[SystemSpec]) -> Scene:
    """The :class:`Scene` of ``mech`` at ``state`` with its :class:`~urdfscrew.analysis.Analysis`.

    Args:
        mech: the mechanism.
        state: the assembled configuration.
        analysis: ``analyse(mech, state, ...)`` at that configuration.
        specs: the systems (:func:`systems`), in legend order.
    """
    L = mech.length
    pts, anchor, joints, links, base, platform = _skeleton(mech, state)
    g = mech.graph
    by_name = {s.name: s for s in specs}
    edge_of = {e.name: i for i, e in enumerate(g.edges)}
    screws_of_edge = mech.edge_screws(state)
    plat_ref = (np.mean(np.array(anchor[g.platform]), axis=0)
                if g.platform is not None and g.platform in anchor
                else np.asarray(mech.scale(state).centre))
    out: list[ViewScrew] = []
    m = analysis.mobility
    if m is None:  # a linkage without a platform: the skeleton and joint twists only
        spec = by_name.get("joint twists")
        for i in range(len(g.edges)) if spec is not None else ():
            for label, row in zip(g.edges[i].dofs, screws_of_edge[i], strict=True):
                out.append(_drawn(spec, _screw(row), pts[i], 0.2 * L, L, label))
        return Scene(tuple(out), joints, links, base, platform,
                     f"linkage, mobility {analysis.linkage.mechanism}")

    def stacked(name, basis, ref, half):
        spec = by_name.get(name)
        if spec is None:
            return
        n_couple = 0
        for sc in basis:
            off = None
            if sc.classify(length=L) == "couple":
                off = np.array([0.0, 0.0, 0.15 * L]) * (1 + n_couple)
                n_couple += 1
            out.append(_drawn(spec, sc, ref, half, L, couple_offset=off))

    for lb, lm in zip(g.limbs, m.limbs, strict=True):
        ref = np.mean(np.array([pts[i] for i in lb.edges]), axis=0)
        spec = by_name.get(f"{lb.name} joint twists")
        for i in lb.edges if spec is not None else ():
            for label, row in zip(g.edges[i].dofs, screws_of_edge[i], strict=True):
                out.append(_drawn(spec, _screw(row), pts[i], 0.2 * L, L, label))
        stacked(f"{lb.name} constraint wrenches", lm.constraint.interpretable_basis(), ref,
                0.6 * L)
    stacked("platform motion twists", m.platform_motion.interpretable_basis(), plat_ref,
            0.6 * L)
    stacked("platform constraint wrenches", m.platform_constraint.interpretable_basis(),
            plat_ref, 0.6 * L)
    act = analysis.actuation
    if act is not None:
        for a, sa, se in zip(act.actuators, act.actuation_screws, act.elimination_screws,
                             strict=True):
            p = pts[edge_of[a]]
            if "actuation screws" in by_name:
                out.append(_drawn(by_name["actuation screws"], sa, p, 0.3 * L, L, a))
            if se is not None and "elimination screws" in by_name:
                out.append(_drawn(by_name["elimination screws"], se, p, 0.6 * L, L, a))
    summary = f"{m.dof} DOF {m.motion_type}"
    s = analysis.singularity
    if s is not None and (s.inverse or s.direct or s.constraint):
        kinds = [k for k, f in (("IKS", s.inverse), ("DKS", s.direct), ("CS", s.constraint)) if f]
        summary += f"; singular: {', '.join(kinds)}"
    return Scene(tuple(out), joints, links, base, platform, summary)


def planar_normal(rows: Sequence[np.ndarray], length: float,
                  tol: float = 1e-6) -> np.ndarray | None:
    """Shape (3,): the normal ``n`` of the plane of motion of twists ``rows``, or None.

    The twists are planar when every rotation (or screw) has its axis along one direction
    ``n`` with no translation along ``n`` (pitch 0), and every translation is normal to ``n``:
    they then lie in the planar subgroup ``{ω ∥ n, v ⊥ n}``.

    Args:
        rows: twists ``(ω ; v_O)``, each shape (6,).
        length: characteristic length (moments are divided by it).
        tol: relative tolerance on directions and pitches.
    """
    rows = [np.asarray(r, dtype=float) for r in rows]
    rows = [r for r in rows if np.linalg.norm(r) > 0]
    n = None
    for r in rows:
        w, v = r[:3], r[3:] / length
        if np.linalg.norm(w) > tol * np.linalg.norm(v):
            n = w / np.linalg.norm(w)
            break
    if n is None:
        return None
    for r in rows:
        w, v = r[:3], r[3:] / length
        nw, nv = float(np.linalg.norm(w)), float(np.linalg.norm(v))
        if nw > tol * nv and np.linalg.norm(np.cross(w / nw, n)) > tol:
            return None
        if abs(float(v @ n)) > tol * math.hypot(nw, nv):
            return None
    i = int(np.argmax(np.abs(n)))
    return n if n[i] > 0 else -n
