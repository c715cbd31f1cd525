"""A mechanism: a Pinocchio model of the URDF tree plus its loop joints.

Rigid bodies are Pinocchio's joint bodies (links merged through fixed joints); body 0 is the
universe, which holds the URDF root, i.e. the base. Every movable tree joint and every loop joint
is an edge of the :class:`~urdfscrew.mechanism.kinematic_graph.KinematicGraph`. Joint twists come
from ``computeJointJacobians`` (world frame, about the origin) through
:mod:`urdfscrew.mechanism.pinocchio_adapter`; loop-joint screws from the frames of the closed loop.

The **characteristic length** ``L`` (at the reference configuration: the neutral q, or the
assembled configuration the model was loaded with) and the **centre** of decisions (at the
configuration analysed) come from the joint axes themselves, never from where joint frames are
drawn (:mod:`urdfscrew.screws.decision_frame`): rank decisions and closure tolerances are relative
to them, so they depend on the mechanism, not on how its URDF is written.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from ..errors import ModelError, UsageError
from ..formats.mechanism_format import (  # MAX_COORDINATE: read from here by closure
    MAX_COORDINATE,  # noqa: F401
    LoopJointSpec,
    MechanismDescription,
    read_description,
)
from ..screws.decision_frame import (
    DEGENERATE,
    anchor_point,
    axes,
    characteristic_length,
    decision_centres,
    joint_centres,
)
from ..screws.screw import Screw
from ..screws.systems import DEFAULT_TOL, Scale, ScrewSystem
from .configuration import Configuration, JointScrew, checked_q
from .constraint_models import loop_joint_specs
from .free_flyer import lock_free_flyer
from .kinematic_graph import Edge, Limb, edge_groups, graph_of_model, solve_motion
from .loop_joints import loop_cut_hint, loop_screw_rows, placement
from .memo import by_configuration, by_mechanism, memoised
from .pairs import centre_structure
from .pinocchio_adapter import model_from_urdf_xml, model_mimics, twists_from_jacobian


class Mechanism:
    """A closed- or open-chain mechanism.

    Build it with :func:`urdfscrew.load`, :meth:`from_description` or :meth:`from_pinocchio`.

    Attributes:
        name: model name.
        model: the Pinocchio model (with one extra frame per loop-joint side).
        graph: bodies, edges, limbs.
        base, platform: link names.
        loop_joints: the loop joints.
        actuators: default actuated joints (from ``<actuator>``).
        length: the characteristic length ``L`` (length units).
        mass_levers: per Pinocchio joint carrying mass, its index and the centre of mass in
            the joint's frame, shape (3,).
    """

    def __init__(self, model: pin.Model, loop_joints: Sequence[LoopJointSpec], base: str,
                 platform: str | None, actuators: Sequence[str] = (),
                 mimic: Mapping[str, tuple[str, float, float]] | None = None,
                 name: str = "mechanism", description: MechanismDescription | None = None):
        self.name = name
        self.description = description
        self.model = model.copy()
        self.loop_joints = tuple(loop_joints)
        self.base, self.platform = base, platform
        self.actuators = tuple(actuators)
        self.mimic = dict(mimic or {})
        self._check_links()
        self._frames = [self._add_loop_frames(lj) for lj in self.loop_joints]
        self.data = self.model.createData()
        base_frame = self._body_frame(self.base)
        plat_frame = None if self.platform is None else self._body_frame(self.platform)
        self.graph = graph_of_model(self.model, self.loop_joints, self._frames, self.mimic,
                                    base_frame, plat_frame, self.name)
        self._joint_names = tuple(self.model.names[j] for j in range(1, self.model.njoints))
        self._free_joints = tuple(n for n in self._joint_names if n not in self.mimic)
        self._tree_v = tuple(int(jm.idx_v) for jm in list(self.model.joints)[1:])  # rows of J
        self._reductions: dict[tuple[str, ...], np.ndarray] = {}
        self._q_ref = pin.neutral(self.model)
        self._base_frame = self._body_frame(self.base)
        self.mass_levers: tuple[tuple[int, np.ndarray], ...] = tuple(
            (j, inertia.lever.copy()) for j, inertia in enumerate(self.model.inertias)
            if inertia.mass > 0)
        self._located = tuple(k for k, lj in enumerate(self.loop_joints)
                              if lj.type in ("spherical", "universal"))
        #: A file's precision (closure.mounting): axis spread read as concurrent in ``L``,
        #: residual counted as closed, least rank tolerance (the defaults change nothing).
        self.round_off, self.closure_floor, self.rank_floor = DEGENERATE, 0.0, 0.0
        self.written = None  #: the file's written precision (formats.written_precision), or None
        self.length = 1.0
        self.length = self._characteristic_length(self._q_ref)
        #: True while the drawn configuration is known not to close the loops: the default
        #: assembly then mounts the mechanism (:mod:`urdfscrew.closure.mounting`) first.
        self.needs_mounting = False
        #: How the mechanism was mounted (a :class:`urdfscrew.closure.mounting.Mounting`), or None.
        self.mounting = None
        self.platform_fallback: str | None = None  #: why a default platform was dropped (load)
        self._memo: dict | None = None  # see memoised()

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def from_description(cls, desc: MechanismDescription) -> Mechanism:
        """Build the Pinocchio model of a validated description.

        The model is ``desc.model`` when the reader built one (formats that are not URDF),
        else it is built from ``desc.urdf``. ``desc.drawn_q`` (when given) becomes the
        reference configuration, where assembly starts. A free-flyer root joint of a model a
        reader built (an MJCF free joint) is locked at its drawn placement, with a warning
        (:func:`urdfscrew.mechanism.free_flyer.lock_free_flyer`).
        """
        if desc.model is not None:
            model = desc.model
        else:
            built = model_from_urdf_xml(desc.urdf)
            if built.model is None or built.errors:
                # An urdfdom error with a model built anyway (e.g. a malformed <inertial>,
                # replaced by zeros) is refused too: the file is not valid URDF.
                msg = "; ".join(built.errors[:3]) or built.failure
                raise ModelError(f"Pinocchio cannot read the URDF: {msg}", desc.source)
            if built.console:
                sys.stderr.write(built.console)
            model = built.model
        model, desc = lock_free_flyer(model, desc)
        mimic = model_mimics(model, desc.joints, desc.source)
        mech = cls(model, desc.loop_joints, desc.base, desc.platform, desc.actuators, mimic,
                   name=desc.source, description=desc)
        if desc.drawn_q is not None:
            mech.set_reference(np.asarray(desc.drawn_q, dtype=float))
        mech.needs_mounting = not desc.drawn_assembled and bool(desc.loop_joints)
        return mech

    @property
    def reader(self) -> str:
        """The reader that read the file (``"urdfscrew"`` when built from Pinocchio objects)."""
        return self.description.reader if self.description is not None else "urdfscrew"

    @property
    def warnings(self) -> tuple[str, ...]:
        """What the reader noticed that the user should know (one line each)."""
        return self.description.warnings if self.description is not None else ()

    @classmethod
    def from_pinocchio(cls, model: pin.Model, loop_joints: Sequence[object], base: str,
                       platform: str | None, actuators: Sequence[str] = (),
                       mount: bool | None = None) -> Mechanism:
        """A mechanism from an existing Pinocchio model (links are its BODY frames).

        Args:
            model: the tree; every joint must have one freedom (revolute, prismatic, ...).
            loop_joints: the closures: :class:`LoopJointSpec` and/or Pinocchio's own
                ``pin.RigidConstraintModel`` (as example-parallel-robots' loader and
                toolbox-parallel-robots build them): ``CONTACT_3D`` (the two placements'
                origins coincide) becomes a ``spherical`` loop joint, ``CONTACT_6D`` (the two
                frames coincide) a ``fixed`` one, between the BODY frames of ``joint1_id`` and
                ``joint2_id`` with the placements re-expressed in them (the reference frame
                of the constraint does not change where it closes). Named ``name``, or
                ``constraint<k>`` when empty.
            base, platform: BODY frame names.
            actuators: the actuated joint names.
            mount: whether the model's neutral configuration may leave the loops open, so
                that the default assembly mounts it (:mod:`urdfscrew.closure.mounting`); default:
                True when constraint models are given (their loaders' models are drawn open).

        Raises:
            UsageError: a constraint of another type, with a desired placement, or on a
                joint without a BODY frame.
        """
        specs, given = loop_joint_specs(model, loop_joints)
        mech = cls(model, specs, base, platform, actuators, name=model.name or "model")
        mech.needs_mounting = given if mount is None else bool(mount)
        return mech

    @classmethod
    def from_urdf_string(cls, text: str, source: str = "<string>",
                         platform: str | None = None, base: str | None = None) -> Mechanism:
        """A mechanism from URDF text with the mechanism extensions."""
        return cls.from_description(read_description(text, source, platform=platform,
                                                     base=base))

    def _body_frame(self, link: str) -> int:
        if not self.model.existBodyName(link):
            raise ModelError(f"unknown link '{link}'", self.name)
        return self.model.getBodyId(link)

    def _check_links(self) -> None:
        self._body_frame(self.base)
        if self.platform is not None:
            self._body_frame(self.platform)
        names = {self.model.names[j] for j in range(1, self.model.njoints)}
        for a in self.actuators:
            if a not in names:
                raise ModelError(f"actuator '{a}' is not a joint of the model", self.name)
            if a in self.mimic:
                raise ModelError(f"actuator '{a}' is a mimic joint; actuate the joint it"
                                 " follows", self.name)

    def _add_loop_frames(self, lj: LoopJointSpec) -> tuple[int, int]:
        ids = []
        for side, link, xyz, rpy in ((1, lj.link1, lj.xyz1, lj.rpy1),
                                     (2, lj.link2, lj.xyz2, lj.rpy2)):
            body = self.model.frames[self._body_frame(link)]
            frame = pin.Frame(f"{lj.name}__frame{side}", body.parentJoint,
                              self._body_frame(link), body.placement * placement(xyz, rpy),
                              pin.FrameType.OP_FRAME)
            ids.append(self.model.addFrame(frame, False))
        return ids[0], ids[1]

    # -- coordinates ------------------------------------------------------------------------
    @property
    def limbs(self) -> tuple[Limb, ...]:
        """The limbs (each with its name, joints and number of internal loops)."""
        return self.graph.limbs

    @property
    def joint_names(self) -> list[str]:
        """Tree joint names, in Pinocchio order."""
        return list(self._joint_names)

    @property
    def free_joints(self) -> list[str]:
        """Tree joints with their own coordinate (mimic joints excluded)."""
        return list(self._free_joints)

    def reference_q(self) -> np.ndarray:
        """The drawn configuration: Pinocchio's neutral q with mimic joints applied."""
        return self.apply_mimic(self._q_ref.copy())

    def apply_mimic(self, q: np.ndarray) -> np.ndarray:
        """Set every mimic joint's coordinate from the joint it follows (in place; returned)."""
        for name, (target, mult, off) in self.mimic.items():
            # Through joint values, so that continuous joints (nq = 2: cos, sin) follow too.
            self.set_joint_value(q, name, mult * self.joint_value(q, target) + off)
        return q

    def joint_value(self, q: np.ndarray, joint: str) -> float:
        """The joint coordinate (rad or length units) of a 1-DOF tree joint."""
        jm = self.model.joints[self._joint_id(joint)]
        if jm.nq == 2:
            return float(np.arctan2(q[jm.idx_q + 1], q[jm.idx_q]))
        return float(q[jm.idx_q])

    def set_joint_value(self, q: np.ndarray, joint: str, value: float) -> None:
        """Set a 1-DOF tree joint's coordinate in ``q`` (in place)."""
        jm = self.model.joints[self._joint_id(joint)]
        if jm.nq == 2:
            q[jm.idx_q: jm.idx_q + 2] = (np.cos(value), np.sin(value))
        else:
            q[jm.idx_q] = value

    def resolve_actuators(self, actuators: Sequence[str] | None) -> tuple[str, ...]:
        """The actuators to use: the given ones (validated) or the model's ``<actuator>`` set.

        Raises:
            UsageError: an unknown or mimic joint, or a joint listed twice.
        """
        if actuators is None:
            return tuple(self.actuators)
        acts = tuple(actuators)
        loops = {lj.name for lj in self.loop_joints}
        for a in acts:
            if a in loops:
                raise UsageError(f"actuator '{a}' is a loop joint; actuators are tree joints:"
                                 f" {', '.join(self.free_joints)}"
                                 f" ({loop_cut_hint(self.reader, a)})")
            if a not in self.free_joints:
                raise UsageError(f"unknown actuator '{a}'; movable joints are: "
                                 + ", ".join(self.free_joints))
        twice = sorted({a for a in acts if acts.count(a) > 1})
        if twice:
            raise UsageError(f"actuator '{twice[0]}' is listed twice")
        return acts

    def rate_reduction(self, held: Sequence[str] = ()) -> np.ndarray:
        """Shape (nv, n_free): joint velocities from the free rates.

        Columns are the free joints (mimic joints folded into their leader, ``held`` joints
        removed), in :attr:`free_joints` order; row ``idx_v`` of a mimic joint carries its
        multiplier. The matrix is cached per set of held joints and read-only.
        """
        key = tuple(sorted(set(held)))
        cached = self._reductions.get(key)
        if cached is None:
            cached = self._build_reduction(key)
            cached.setflags(write=False)
            self._reductions[key] = cached
        return cached

    def _build_reduction(self, held: Sequence[str]) -> np.ndarray:
        model = self.model
        cols = [n for n in self.free_joints if n not in held]
        e = np.zeros((model.nv, len(cols)))
        col_of = {}
        for c, name in enumerate(cols):
            iv = model.joints[model.getJointId(name)].idx_v
            e[iv, c] = 1.0
            col_of[name] = c
        for name, (target, mult, _) in self.mimic.items():
            if target in col_of:
                e[model.joints[model.getJointId(name)].idx_v, col_of[target]] = mult
        return e

    def _joint_id(self, joint: str) -> int:
        if joint not in self.joint_names:
            raise UsageError(f"unknown joint '{joint}'; joints are: " + ", ".join(self.free_joints))
        return self.model.getJointId(joint)

    def check_q(self, q: object) -> np.ndarray:
        """Validate a configuration vector (shape (nq,), finite); a Configuration gives its q."""
        return checked_q(q, self.model.nq, self.joint_names)

    # -- kinematics -------------------------------------------------------------------------
    def update(self, q: np.ndarray) -> None:
        """Forward kinematics, frame placements and joint Jacobians at ``q``."""
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)

    def loop_frames(self, index: int) -> tuple[pin.SE3, pin.SE3]:
        """World placements of loop joint ``index``'s two frames (after :meth:`update`)."""
        f1, f2 = self._frames[index]
        return self.data.oMf[f1], self.data.oMf[f2]

    def loop_frame_ids(self, index: int) -> tuple[int, int]:
        """Pinocchio frame ids of loop joint ``index``'s two frames."""
        return self._frames[index]

    def _points(self) -> np.ndarray:
        pts = [self.data.oMi[j].translation for j in range(1, self.model.njoints)]
        pts += [self.data.oMf[f].translation for pair in self._frames for f in pair]
        return np.array(pts).reshape(-1, 3)

    def fixed_points(self, data: pin.Data | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The points the mechanism fixes, and the base frame's origin, after forward kinematics.

        Args:
            data: Pinocchio data with joint placements at the configuration (default: this
                mechanism's, after :meth:`update`).

        Returns:
            (F, base): shape (m, 3), the centres of the spherical and universal loop joints and
            the centres of mass of the bodies with positive mass; shape (3,), the base origin.
        """
        data = self.data if data is None else data
        levers, (bj, bl) = self.fixed_point_levers()
        pts = [data.oMi[j].act(lever) for j, lever in levers]
        return np.array(pts, dtype=float).reshape(-1, 3), np.asarray(data.oMi[bj].act(bl))

    def fixed_point_levers(self) -> tuple[tuple[tuple[int, np.ndarray], ...],
                                          tuple[int, np.ndarray]]:
        """Where the points of :meth:`fixed_points` sit: (joint id, point (3,) in its frame).

        Returns:
            (one pair per fixed point, in :meth:`fixed_points` order; the base origin's pair),
            kept on the mechanism, the points read-only.
        """
        return by_mechanism(self, "fixed point levers", None, self._point_levers)

    def _point_levers(self):
        frames = self.model.frames
        levers = [(int(frames[self._frames[k][0]].parentJoint),
                   np.array(frames[self._frames[k][0]].placement.translation))
                  for k in self._located]
        levers += [(int(j), np.array(lever)) for j, lever in self.mass_levers]
        base = frames[self._base_frame]
        base = (int(base.parentJoint), np.array(base.placement.translation))
        for _, lever in [*levers, base]:
            lever.setflags(write=False)
        return tuple(levers), base

    def frame_anchor(self, data: pin.Data | None = None) -> np.ndarray:
        """The anchor (3,) of the decision centre (see :mod:`urdfscrew.screws.decision_frame`)."""
        return anchor_point(*self.fixed_points(data))

    def _characteristic_length(self, q: np.ndarray) -> float:
        rows = np.concatenate([np.zeros((0, 6)), *self.edge_screws(q)])
        centre = decision_centres(rows[None], self.frame_anchor()[None])[0]
        return characteristic_length(rows, self.fixed_points()[0], self._points(), centre,
                                     self.round_off)

    def set_reference(self, q: np.ndarray) -> None:
        """Use ``q`` as the reference configuration (recomputes ``L``)."""
        self._q_ref = self.check_q(q).copy()
        self.length = self._characteristic_length(self._q_ref)

    def memoised(self):
        """A block in which the systems of a configuration are computed once (:mod:`.memo`)."""
        return memoised(self)

    @by_configuration
    def scale(self, state: Configuration | np.ndarray) -> Scale:
        """The :class:`Scale` of rank decisions at a configuration (centre from the axes)."""
        rows = np.concatenate([np.zeros((0, 6)), *self.edge_screws(state)])  # data at q
        lines = tuple(None if x is None else x[None] for x in self.edge_lines(state))
        c = decision_centres(rows[None], self.frame_anchor()[None], lines)[0]
        return Scale(tuple(float(x) for x in c), self.length, True)

    @by_configuration
    def edge_lines(self, state: Configuration | np.ndarray) -> tuple:
        """The :func:`~urdfscrew.screws.decision_frame.axes` of :meth:`edge_screws` stacked."""
        return axes(np.concatenate([np.zeros((0, 6)), *self.edge_screws(state)]), False)

    @by_configuration
    def joint_centres(self, state: Configuration | np.ndarray) -> list[np.ndarray | None]:
        """Per graph edge, the joint's centre, or None for a joint without one.

        From the axes, not from joint-frame origins (rules in
        :mod:`urdfscrew.screws.decision_frame`): S and U loop joints their centre, joints with an
        axis the point where it meets the axes next to it (else nearest those centres of its limb,
        else nearest its axes, else nearest the decision centre), prismatic and planar joints none.
        """
        screws = self.edge_screws(state)
        centre = np.array(self.scale(state).centre)  # the decision centre of these screws
        n_tree = self.model.njoints - 1
        points: list[np.ndarray | None] = [None] * n_tree
        axial = [True] * n_tree
        for k, lj in enumerate(self.loop_joints):
            m1, _ = self.loop_frames(k)
            points.append(m1.translation.copy() if k in self._located else None)
            axial.append(lj.type in ("revolute", "continuous", "cylindrical"))
        groups, adjacent = by_mechanism(self, "edge groups", None, lambda: centre_structure(self))
        return joint_centres(screws, points, axial, groups, adjacent, centre, self.length,
                             self.edge_lines(state))

    def edge_points(self, state: Configuration | np.ndarray) -> list[np.ndarray]:
        """Per graph edge, shape (3,): where the joint is drawn.

        Its :meth:`joint_centres` entry; for a joint without a centre, the mean of the centres
        of its limb's joints on the bodies it joins, else its frame origin.
        """
        centres = self.joint_centres(state)
        origins = [self.data.oMi[j].translation.copy() for j in range(1, self.model.njoints)]
        origins += [self.data.oMf[f1].translation.copy() for f1, _ in self._frames]
        edges, groups = self.graph.edges, edge_groups(self.graph)[0]
        out = []
        for i, (c, e) in enumerate(zip(centres, edges, strict=True)):
            if c is None:
                near = [centres[j] for j in groups[i] if j != i and centres[j] is not None
                        and {edges[j].parent, edges[j].child} & {e.parent, e.child}]
                c = np.mean(near, axis=0) if near else origins[i]
            out.append(c)
        return out

    @by_configuration(refresh=True)
    def edge_screws(self, state: Configuration | np.ndarray) -> list[np.ndarray]:
        """Per graph edge, shape (dofs, 6): its world-frame screws (ray coordinates)."""
        q = self.check_q(state.q if isinstance(state, Configuration) else state)
        self.update(q)
        # Eigen-to-numpy turns a 6 x 1 Jacobian (nv = 1) into shape (6,): restore the columns.
        twists = twists_from_jacobian(np.asarray(self.data.J).reshape(6, self.model.nv))
        out = [twists[i: i + 1].copy() for i in self._tree_v]  # a row per tree joint
        for k, lj in enumerate(self.loop_joints):
            m1, m2 = self.loop_frames(k)
            out.append(loop_screw_rows(lj, m1.rotation, m1.translation, m2.rotation))
        return out

    def joint_screws(self, state: Configuration | np.ndarray) -> list[JointScrew]:
        """Labelled world-frame screws of every joint freedom, loop joints included."""
        screws = self.edge_screws(state)
        out = []
        for e, rows in zip(self.graph.edges, screws, strict=True):
            mim = self.mimic.get(e.name)
            for label, row in zip(e.dofs, rows, strict=True):
                out.append(JointScrew(label, e.name, Screw.from_vector(row), e.loop,
                                      None if mim is None else (mim[0], mim[1])))
        return out

    # -- motion systems ---------------------------------------------------------------------
    @by_configuration
    def motion_solution(self, state: Configuration | np.ndarray, edge_idx: Sequence[int],
                        tol: float | None, locked: Sequence[str] = ()):
        """The motions of every body allowed by the given edges, in the normalised frame.

        Returns:
            ``(solution, scale, tol)``: the
            :func:`~urdfscrew.mechanism.kinematic_graph.solve_motion` solution (``twists`` shape (n,
            bodies, 6), normalised: moments about ``scale.centre`` divided by ``scale.length``), the
            scale used and the tolerance.
        """
        tol = DEFAULT_TOL if tol is None else tol
        scale = self.scale(state)
        normalised = self.normalised_edge_screws(state)
        edges, rows = [], []
        for i in edge_idx:
            e = self.graph.edges[i]
            if e.name in locked:
                e = Edge(e.name, e.parent, e.child, (), (), e.loop)
                rows.append(np.zeros((0, 6)))
            else:
                rows.append(normalised[i])
            edges.append(e)
        sol = solve_motion(len(self.graph.bodies), edges, rows, self.graph.base,
                           self.graph.n_rates, tol)
        return sol, scale, tol

    @by_configuration
    def normalised_edge_screws(self, state: Configuration | np.ndarray) -> list[np.ndarray]:
        """Per graph edge, shape (dofs, 6): :meth:`edge_screws` in :meth:`scale`'s frame."""
        screws = self.edge_screws(state)
        rows = self.scale(state).normalise(np.concatenate([np.zeros((0, 6)), *screws]))
        ends = list(itertools.accumulate(s.shape[0] for s in screws))  # views, as numpy.split
        return [rows[e - s.shape[0]: e] for s, e in zip(screws, ends, strict=True)]

    @by_configuration
    def body_motion(self, state: Configuration | np.ndarray, body: int,
                    edge_idx: Sequence[int] | None = None, tol: float | None = None,
                    locked: Sequence[str] = ()) -> ScrewSystem:
        """The motion system (world twists) of ``body`` allowed by the given edges.

        Args:
            state: the configuration.
            body: body index.
            edge_idx: edges taking part (default: all).
            tol: rank tolerance (default :data:`~urdfscrew.screws.systems.DEFAULT_TOL`).
            locked: joint names held still.
        """
        idx = range(len(self.graph.edges)) if edge_idx is None else edge_idx
        sol, scale, tol = self.motion_solution(state, list(idx), tol, locked)
        return ScrewSystem.from_normalised_rows(sol.twists[:, body, :], scale, tol)

    def limb_motion(self, state: Configuration | np.ndarray, limb: Limb | int | str,
                    tol: float | None = None, locked: Sequence[str] = ()) -> ScrewSystem:
        """The platform twists a limb allows, its internal loops closed."""
        if self.graph.platform is None:
            raise UsageError("this mechanism has no platform")
        lb = self.limb(limb)
        return self.body_motion(state, self.graph.platform, lb.edges, tol, locked)

    def limb(self, limb: Limb | int | str) -> Limb:
        """The limb given by itself, its index or its name.

        Raises:
            UsageError: no such limb (the message lists the limbs).
        """
        if isinstance(limb, Limb):
            return limb
        for i, lb in enumerate(self.graph.limbs):
            if limb in (i, lb.name):
                return lb
        raise UsageError(f"unknown limb {limb!r}; limbs are: "
                         + ", ".join(lb.name for lb in self.graph.limbs))

    # -- platform pose ----------------------------------------------------------------------
    def platform_pose(self, state: Configuration | np.ndarray) -> np.ndarray:
        """Shape (4, 4): the platform's pose at ``state``, as a homogeneous transform.

        The placement ``[[R, p], [0 0 0 1]]`` of the platform's link frame in the base frame
        (the URDF root, Pinocchio's world): ``p`` its origin in the model's length units, the
        columns of ``R`` its axes. It is the pose ``assemble(pose=...)`` reaches.

        Raises:
            UsageError: the mechanism has no platform, or ``state`` is not a valid q.
        """
        if self.platform is None:
            raise UsageError("this mechanism has no platform")
        q = self.check_q(state.q if isinstance(state, Configuration) else state)
        pin.forwardKinematics(self.model, self.data, q)
        frame = self.model.getBodyId(self.platform)
        return pin.updateFramePlacement(self.model, self.data, frame).homogeneous.copy()

    def platform_xyzrpy(self, state: Configuration | np.ndarray) -> np.ndarray:
        """Shape (6,): the platform's pose at ``state`` as ``(x, y, z, roll, pitch, yaw)``.

        :meth:`platform_pose` in the convention of ``assemble(pose=...)``
        (:func:`urdfscrew.mechanism.poses.pose_se3`): the origin in length units, then URDF
        roll-pitch-yaw in radians about the base frame's fixed axes, ``R = Rz(yaw) Ry(pitch)
        Rx(roll)``, with pitch in [−π/2, π/2] and roll, yaw in [−π, π].

        Raises:
            UsageError: the mechanism has no platform, or ``state`` is not a valid q.
        """
        m = self.platform_pose(state)
        return np.concatenate([m[:3, 3], pin.rpy.matrixToRpy(m[:3, :3])])

    def assemble(self, q: object | None = None, actuators: object | None = None,
                 pose: object | None = None, **kwargs) -> Configuration:
        """Close every loop; see :func:`urdfscrew.closure.assembly.assemble`.

        A convenience: closing loops is the ``closure`` package's, a layer above this one, so
        it is imported here on first use (the one import against the layer order, declared in
        the import-linter contracts of ``pyproject.toml``).
        """
        from ..closure.assembly import assemble

        return assemble(self, q=q, actuators=actuators, pose=pose, **kwargs)

    def __repr__(self) -> str:
        return (f"Mechanism({self.name!r}, {len(self.graph.limbs)} limbs,"
                f" {len(self.loop_joints)} loop joints)")

