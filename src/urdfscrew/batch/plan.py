"""Batched analysis: the mobility and singularity indices of many assembled configurations.

The same decisions as :func:`urdfscrew.analysis.mechanism_analysis.analyse` (per-limb systems,
union, reciprocal, translations, Lie closure, locked DOF, the three singularity indices and flags),
computed for ``N`` configurations at once:

1. one tight Pinocchio loop gathers every joint twist (``computeJointJacobians``), loop-frame
   placement and the mechanism's anchor point into arrays; the loop-joint screws and the
   normalisation (the centre nearest the joint axes and the length ``L`` of
   :mod:`urdfscrew.screws.decision_frame`, the same function as for one configuration) are then
   vectorised;
2. every span, reciprocal and union is a batched SVD (``numpy.linalg.svd`` on stacks), with
   ranks decided per configuration by the same rule as :class:`~urdfscrew.ScrewSystem`;
   variable orders are carried as fixed-size bases with masks.

Limbs with internal loops or mimic joints use the batched velocity-closure null space
(:mod:`urdfscrew.mechanism.kinematic_graph`); serial limbs the span of their screws. The generic
platform constraint order is the value given, else the largest order in the batch. Mechanism
mobility and the finite-motion check are not batched (they need re-assembly); see :func:`analyse`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..errors import AnalysisError, UsageError
from ..mechanism.batched_kinematics import BatchedKinematics, times_fixed
from ..mechanism.kinematic_graph import Limb
from ..mechanism.loop_joints import screw_rows
from ..mechanism.mechanism import Mechanism
from ..mechanism.pinocchio_adapter import twists_from_jacobian
from ..screws import rank_decisions as rd
from ..screws.decision_frame import decision_centres
from ..screws.screw import swap_halves
from ..screws.systems import DEFAULT_TOL, check_tol, normalise_rows
from . import batched_rows as br
from . import kinematics_kernels as kk
from .batch_result import BatchResult
from .coupled_batch import analyse_coupled, cross_limb_mimics
from .direct_decision import direct_decision
from .limb_decisions import LimbDecisions, decisions_of_one, limb_index, one_layout
from .redundant_limbs import actuation_wrenches, counted_rows, redundant_limbs, serial_limbs


class LimbPlan(NamedTuple):
    """A limb's place in the batched screw rows.

    Attributes:
        limb: the limb.
        serial: True when its motion system is the span of its screws (no internal loop, no
            mimic joint); otherwise it goes through velocity closure.
        rows: indices of its joints' rows in the gathered screw array.
    """

    limb: Limb
    serial: bool
    rows: np.ndarray


class ActuatorPlan(NamedTuple):
    """An actuated joint's place: its name, its limb's index and its graph edge's index."""

    joint: str
    limb: int
    edge: int


class BatchPlan:
    """The fixed structure of a mechanism for batched evaluation.

    Args:
        mech: the mechanism (with a platform).
        actuators: actuated joints (default: the model's).
    """

    def __init__(self, mech: Mechanism, actuators: Sequence[str] | None = None) -> None:
        if mech.platform is None:
            raise AnalysisError(f"{mech.name}: no platform; batched analysis and sweeps"
                                " follow a platform (name one with --platform LINK, or"
                                " analyse the linkage at one configuration)")
        self.mech = mech
        self.actuators = mech.resolve_actuators(actuators)
        g = mech.graph
        model = mech.model
        self.tree_v = [model.joints[j].idx_v for j in range(1, model.njoints)]
        self.n_tree = len(self.tree_v)
        slices, start = [], 0
        for e in g.edges:
            slices.append(slice(start, start + len(e.dofs)))
            start += len(e.dofs)
        self.edge_rows = slices
        self.n_rows = start
        self.frames = [mech.loop_frame_ids(k) for k in range(len(mech.loop_joints))]
        self.kinematics = BatchedKinematics(model)
        loops = [sl.start for sl in self.edge_rows[self.n_tree:]]
        self.tables = kk.gather_tables(mech, self.kinematics.tables, self.frames, loops,
                                       self.n_rows) if self.kinematics.supported else None
        self.spherical_blocks = kk.spherical_blocks(mech, loops)
        self.limbs: list[LimbPlan] = []
        for lb, serial in zip(g.limbs, serial_limbs(mech), strict=True):
            rows = np.concatenate([np.arange(self.n_rows)[slices[i]] for i in lb.edges])
            self.limbs.append(LimbPlan(lb, serial, rows))
        #: For one configuration (limb_decisions.decisions_of_one): the spherical loop joints'
        #: rows, the other multi-freedom loop joints' row slices, the limbs by row count.
        self.one_layout = one_layout(self)
        self.actuator_plans: list[ActuatorPlan] = []
        for a in self.actuators:
            for k, plan in enumerate(self.limbs):
                if a in plan.limb.joints:
                    ei = next(i for i in plan.limb.edges if g.edges[i].name == a)
                    self.actuator_plans.append(ActuatorPlan(a, k, ei))
                    break
            else:
                raise UsageError(f"actuator '{a}' is not in a limb between base and platform")

    # -- gathering --------------------------------------------------------------------------
    def gather(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World screw rows (N, rows, 6) and normalisation centres (N, 3) at ``qs`` (N, nq).

        Batched forward kinematics when every joint allows it, compiled
        (:mod:`urdfscrew.batch.kinematics_kernels`) or in NumPy
        (:mod:`urdfscrew.mechanism.batched_kinematics`), else one Pinocchio pass per configuration.
        """
        mech = self.mech
        n = qs.shape[0]
        nf = len(self.frames)
        if self.kinematics.supported and kk.wanted(n):
            return kk.gather(self.tables, qs)
        if self.kinematics.supported:
            kin = self.kinematics
            rot, pos = kin.placements(qs)
            tw = kin.twists(rot, pos)
            frames = mech.model.frames
            f1 = [frames[a] for a, _ in self.frames]
            f2 = [frames[b] for _, b in self.frames]
            r1 = np.stack([times_fixed(rot[:, f.parentJoint], f.placement.rotation)
                           for f in f1], axis=1) if nf else np.empty((n, 0, 3, 3))
            p1 = np.stack([kin.act(rot, pos, f.parentJoint, f.placement.translation)
                           for f in f1], axis=1) if nf else np.empty((n, 0, 3))
            r2 = np.stack([times_fixed(rot[:, f.parentJoint], f.placement.rotation)
                           for f in f2], axis=1) if nf else np.empty((n, 0, 3, 3))
            levers, (bj, bl) = mech.fixed_point_levers()
            if levers:
                anchors = np.mean([kin.act(rot, pos, j, lv) for j, lv in levers], axis=0)
            else:
                anchors = kin.act(rot, pos, bj, bl)
        else:
            tw, r1, p1, r2, anchors = self._gather_pinocchio(qs)
        rows = np.empty((n, self.n_rows, 6))
        rows[:, : self.n_tree] = tw[:, self.tree_v]
        for k, lj in enumerate(mech.loop_joints):
            sl = self.edge_rows[self.n_tree + k]
            rows[:, sl] = screw_rows(lj, r1[:, k], p1[:, k], r2[:, k])
        return rows, decision_centres(rows, anchors)

    def _gather_pinocchio(self, qs: np.ndarray):
        """Joint twists, loop-frame placements and anchors from Pinocchio, per configuration."""
        mech, model, data = self.mech, self.mech.model, self.mech.data
        n = qs.shape[0]
        jac = np.empty((n, 6, model.nv))
        nf = len(self.frames)
        r1 = np.empty((n, nf, 3, 3))
        p1 = np.empty((n, nf, 3))
        r2 = np.empty((n, nf, 3, 3))
        anchors = np.empty((n, 3))
        for i in range(n):
            pin.computeJointJacobians(model, data, qs[i])
            jac[i] = np.asarray(data.J).reshape(6, model.nv)
            anchors[i] = mech.frame_anchor(data)
            for k, (f1, f2) in enumerate(self.frames):
                m1 = pin.updateFramePlacement(model, data, f1)
                m2 = pin.updateFramePlacement(model, data, f2)
                r1[i, k], p1[i, k] = m1.rotation, m1.translation
                r2[i, k] = m2.rotation
        return twists_from_jacobian(jac), r1, p1, r2, anchors

    def normalise(self, rows: np.ndarray, centres: np.ndarray) -> np.ndarray:
        """(s ; (s0 − c × s)/L) for every row (N, rows, 6), centres (N, 3)."""
        if kk.wanted(rows.shape[0]):
            return kk.normalise(rows, centres, self.mech.length)
        return normalise_rows(rows, centres, self.mech.length)

    def joint_bases(self, nrows: np.ndarray) -> np.ndarray:
        """Normalised rows (N, rows, 6) with each multi-freedom loop joint's rows orthonormal.

        A spherical, universal, cylindrical or planar loop joint's screws are one basis of its
        motion system among many (a spherical one's lines run along arbitrary axes through its
        centre). Replacing them by an orthonormal basis of the same span (normalised frame)
        leaves every span unchanged and makes the singular values behind the limb decisions
        depend on the joint, not on how its frame is written: ``Σ Bᵀ B`` of an orthonormal
        block is the projector onto its span, whatever basis is chosen.

        A spherical joint's rows ``(e_i ; m × e_i)`` (``m`` its centre from ``c``, over ``L``)
        always have full rank and the Gram matrix ``I + |m|² I − m mᵀ`` (eigenvalues 1 and
        ``1 + |m|²``): modified Gram–Schmidt orthonormalises them to round-off, with the same
        span as the singular vectors (:func:`urdfscrew.batch.kinematics_kernels.orthonormal_rows`,
        compiled or in NumPy). The other types (a universal joint can lose rank) take the
        leading right singular vectors.
        """
        starts, sizes = self.spherical_blocks
        if kk.wanted(nrows.shape[0]):
            out = kk.orthonormalise(nrows, starts, sizes)
        else:
            out = nrows.copy()
            for start, size in zip(starts, sizes, strict=True):
                out[:, start: start + size] = kk.orthonormal_rows(out[:, start: start + size])
        for k, lj in enumerate(self.mech.loop_joints):
            sl = self.edge_rows[self.n_tree + k]
            d = sl.stop - sl.start
            if d > 1 and lj.type != "spherical":  # the leading right singular vectors
                out[:, sl] = rd.svd(out[:, sl])[1][:, :d]
        return out

    # -- limb systems -----------------------------------------------------------------------
    def limb_constraint(self, k: int, nrows: np.ndarray, tol: float,
                        locked: Sequence[int] = ()) -> tuple[np.ndarray, np.ndarray]:
        """Batched limb constraint system (masked basis (N, 6, 6), mask) in the normalised frame.

        A serial limb's is the reciprocal of the span of its screws; a limb with internal loops
        uses the velocity-closure null space.
        """
        plan = self.limbs[k]
        if plan.serial:
            keep = [r for r in plan.rows if r not in set(locked)]
            if not locked:
                return self.serial_decomposition(k, nrows, tol)[:2]
            vt, rmask, _, _ = br.reciprocal_of_rows(nrows[:, keep], tol)
            return vt, rmask
        if not locked:
            return self._graph_unlocked(k, nrows, tol)[:2]
        return self._graph_constraint(plan.limb, nrows, tol, locked)[:2]

    def _graph_unlocked(self, k: int, nrows: np.ndarray, tol: float):
        """:meth:`_graph_constraint` of limb ``k`` with nothing locked (cached per pass)."""
        key = ("graph", k)
        if key not in self._cache:
            self._cache[key] = self._graph_constraint(self.limbs[k].limb, nrows, tol, ())
        return self._cache[key]

    def limb_motion_index(self, k: int, nrows: np.ndarray, tol: float, generic: int
                          ) -> np.ndarray:
        """Shape (N,): how far limb ``k`` is from losing motion below order ``generic``.

        ``σ_g / σ_1`` of the limb's motion decision (``g`` = ``generic``): for a serial limb
        the singular values of its unit joint screws (normalised frame), for a limb with
        internal loops those of its velocity-closure platform twists, against
        ``max(1, σ_1)``. It is below ``tol`` exactly when the limb's motion order is below
        ``generic`` (the same rule as the order), and goes continuously to 0 as the limb
        approaches the loss. 1 where ``generic`` is 0.
        """
        n = nrows.shape[0]
        if generic <= 0:
            return np.ones(n)
        return limb_index(self._limb_singular_values(k, nrows, tol), generic,
                          self.limbs[k].serial)

    def _limb_singular_values(self, k: int, nrows: np.ndarray, tol: float) -> np.ndarray:
        """The singular values (N, m) behind limb ``k``'s motion decision (cached per pass)."""
        if self.limbs[k].serial:
            return self.serial_decomposition(k, nrows, tol)[3]
        return self._graph_unlocked(k, nrows, tol)[2]

    def serial_decomposition(self, k: int, nrows: np.ndarray, tol: float):
        """SVD of a serial limb's swapped unit screw rows (cached per call of :meth:`analyse`).

        Returns (vt, reciprocal mask, u, σ, rank, rows, unit rows): the reciprocal
        (constraint) basis is ``vt[mask]``; ``u, σ, vt[:rank]`` give the pseudo-inverse used for
        elimination screws. The decision is :func:`rank_decisions.span`'s, written out to keep
        the unit rows.
        """
        key = ("serial", k)
        if key not in self._cache:
            rows = self.limbs[k].rows
            unit = rd.unit_rows(nrows[:, rows])
            u, sv, vt = rd.svd(swap_halves(unit), compute_uv=True, compute_u=True)
            rank = rd.rank(sv, tol)
            rmask = np.arange(6)[None, :] >= rank[:, None]
            self._cache[key] = (vt, rmask, u, sv, rank, list(rows), unit)
        return self._cache[key]

    def dual(self, k: int, row: int, nrows: np.ndarray, tol: float) -> np.ndarray:
        """Unit ``Se⊥`` of the joint row ``row`` of serial limb ``k``; zero where none exists.

        The vector ``e`` of the limb screws' row space with ``swap(S_j) · e = δ_ja`` is
        reciprocal to every other joint of the limb and orthogonal to its constraints, so
        ``e / |e|`` is the canonical elimination screw, and ``1 / |e|`` the transmission.
        """
        vt, _, u, sv, rank, rows, a = self.serial_decomposition(k, nrows, tol)
        pos = rows.index(row)
        m = sv.shape[1]
        keep = np.arange(m)[None, :] < rank[:, None]
        inv = np.divide(1.0, sv, out=np.zeros_like(sv), where=keep & (sv > 0))
        coef = u[:, pos, :m] * inv  # (N, m): Σ⁺ Uᵀ e_a
        e = (coef[:, None, :] @ vt[:, :m, :])[:, 0]
        target = np.zeros(len(rows))
        target[pos] = 1.0
        resid = np.linalg.norm((swap_halves(a) @ e[:, :, None])[:, :, 0] - target[None, :], axis=1)
        ne = np.linalg.norm(e, axis=-1, keepdims=True)
        ok = (resid < 1e-6)[:, None] & (ne > 0)
        return np.divide(e, ne, out=np.zeros_like(e), where=ok)

    def _graph_constraint(self, lb, nrows, tol, locked):
        g = self.mech.graph
        n = nrows.shape[0]
        edges = [g.edges[i] for i in lb.edges]
        bodies = sorted({b for e in edges for b in (e.parent, e.child)} - {g.base})
        col_of = {b: 6 * c for c, b in enumerate(bodies)}
        rates = sorted({ri for e in edges for ri, _ in e.rates})
        rate_col = {ri: 6 * len(bodies) + c for c, ri in enumerate(rates)}
        nvar = 6 * len(bodies) + len(rates)
        a = np.zeros((n, 6 * len(edges), nvar))
        locked_set = set(locked)
        for k, (ei, e) in enumerate(zip(lb.edges, edges, strict=True)):
            r = slice(6 * k, 6 * k + 6)
            if e.child in col_of:
                a[:, r, col_of[e.child]: col_of[e.child] + 6] += np.eye(6)
            if e.parent in col_of:
                a[:, r, col_of[e.parent]: col_of[e.parent] + 6] -= np.eye(6)
            sl = self.edge_rows[ei]
            for d, (ri, mult) in enumerate(e.rates):
                row = sl.start + d
                if row in locked_set:
                    continue
                scr = rd.unit_rows(nrows[:, row])
                a[:, r, rate_col[ri]] -= mult * scr
        sv, vt = rd.svd(a)
        rank = rd.rank(sv, tol, absolute=True)
        null_mask = np.arange(nvar)[None, :] >= rank[:, None]
        pc = col_of[g.platform]
        proj = vt[:, :, pc: pc + 6] * null_mask[..., None]
        vt6, rmask, _, sv6 = br.reciprocal_of_rows(proj, tol, absolute=True)
        return vt6, rmask, sv6

    def start_pass(self, qs: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Rows, centres, joint bases of ``qs`` (the last analyse's if same ``qs``, ``tol``)."""
        q = np.asarray(qs, dtype=float).reshape(-1, self.mech.model.nq)
        last = getattr(self, "_last_pass", None)
        if last and last[5] is self._cache and last[1] == tol and np.array_equal(last[0], q):
            return last[2:5]
        rows, centres = self.gather(q)
        self._cache = {}
        return rows, centres, self.joint_bases(self.normalise(rows, centres))

    def limb_motions(self, qs: np.ndarray, generic_limb_orders: Sequence[int], tol: float
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Per configuration and limb, its motion order and motion index.

        Args:
            qs: shape (N, nq), assembled configurations.
            generic_limb_orders: per limb, its motion order away from singularities.
            tol: rank tolerance.

        Returns:
            (orders, indices), each shape (N, limbs); see :meth:`limb_motion_index`.
        """
        q = np.asarray(qs, dtype=float).reshape(-1, self.mech.model.nq)
        rows, centres = self.gather(q)
        nrows = self.joint_bases(self.normalise(rows, centres))
        self._cache = {}
        orders = np.stack([6 - self.limb_constraint(k, nrows, tol)[1].sum(axis=1)
                           for k in range(len(self.limbs))], axis=1)
        idx = np.stack([self.limb_motion_index(k, nrows, tol, int(g))
                        for k, g in enumerate(generic_limb_orders)], axis=1)
        return orders, idx

    def limb_decisions(self, qs: np.ndarray, tol: float) -> LimbDecisions:
        """The limb and platform constraint orders of configurations ``qs`` (N, nq), one pass.

        The decisions of :meth:`analyse` and :meth:`limb_motions` (the same rows, bases and
        rules), without what they derive from them, and with what the limb motion index at
        any generic order needs (:meth:`LimbDecisions.indices`): generic orders found among
        some of the configurations can then be applied to the others without a second pass.
        """
        q = np.asarray(qs, dtype=float).reshape(-1, self.mech.model.nq)
        rows, centres = self.gather(q)
        return self.normalised_limb_decisions(self.normalise(rows, centres), tol)

    def normalised_limb_decisions(self, normalised: np.ndarray, tol: float) -> LimbDecisions:
        """:meth:`limb_decisions` of normalised screw rows (N, rows, 6) already at hand.

        The rows of :meth:`gather` after :meth:`normalise`; one configuration's are its
        :meth:`~urdfscrew.mechanism.mechanism.Mechanism.normalised_edge_screws` stacked (the
        same joint screws, from Pinocchio's forward kinematics rather than the batched one:
        equal to round-off). One configuration of serial limbs is decided without the batch
        (:func:`~urdfscrew.batch.limb_decisions.decisions_of_one`: the same orders).
        """
        if normalised.shape[0] == 1:
            one = decisions_of_one(self, normalised[0], tol)
            if one is not None:
                return one
        return self.batched_limb_decisions(normalised, tol)

    def batched_limb_decisions(self, normalised: np.ndarray, tol: float) -> LimbDecisions:
        """:meth:`normalised_limb_decisions` in the batch, whatever N."""
        nrows = self.joint_bases(normalised)
        self._cache = {}
        limb_c = [self.limb_constraint(k, nrows, tol) for k in range(len(self.limbs))]
        stack = np.concatenate([br.masked_rows(b, m) for b, m in limb_c], axis=1)
        _, _, um, _ = br.reciprocal_of_rows(stack, tol)
        return LimbDecisions(
            np.stack([6 - m.sum(axis=1) for _, m in limb_c], axis=1), um.sum(axis=1),
            tuple(self._limb_singular_values(k, nrows, tol) for k in range(len(self.limbs))),
            tuple(plan.serial for plan in self.limbs))

    # -- the analysis ------------------------------------------------------------------------
    def analyse(self, qs: object, tol: float | None = None,
                generic_constraint_order: int | None = None,
                generic_limb_orders: Sequence[int] | None = None,
                chunk: int = 2048) -> BatchResult:
        """Analyse configurations ``qs`` (N, nq), already assembled.

        Args:
            qs: shape (N, nq), assembled Pinocchio configurations.
            tol: rank tolerance.
            generic_constraint_order: the platform constraint order away from constraint
                singularities (default: the largest in the batch).
            generic_limb_orders: per limb, the motion order away from singularities; a limb
                below it is an inverse singularity (default: not checked).
            chunk: configurations per batched pass (bounds the memory).
        """
        tol = check_tol(DEFAULT_TOL if tol is None else tol)
        q = np.asarray(qs, dtype=float)
        if q.ndim != 2 or q.shape[1] != self.mech.model.nq:
            raise UsageError(f"qs must have shape (N, {self.mech.model.nq}), got {q.shape}")
        if not np.all(np.isfinite(q)):
            raise UsageError("qs must be finite (no NaN or inf)")
        if q.shape[0] and cross_limb_mimics(self.mech):  # limbs coupled: .coupled_batch
            return analyse_coupled(self, q, tol, generic_constraint_order, generic_limb_orders)
        parts = [self._analyse_chunk(q[i: i + chunk], tol, generic_constraint_order,
                                     generic_limb_orders) for i in range(0, q.shape[0], chunk)]
        if not parts:
            raise UsageError("qs holds no configuration")
        fields = {}
        for name in BatchResult.__dataclass_fields__:
            vals = [getattr(p, name) for p in parts]
            fields[name] = np.concatenate(vals) if isinstance(vals[0], np.ndarray) else vals[0]
        generic = (max(p.generic_constraint_order for p in parts)
                   if generic_constraint_order is None else int(generic_constraint_order))
        fields["generic_constraint_order"] = generic
        fields["index_constraint"] = br.cs_index(fields["stack_singular_values"], generic)
        fields["constraint"] = fields["constraint_order"] < generic
        if self.actuators:
            fields["underactuated"] = np.full(q.shape[0], len(self.actuator_plans) < 6 - generic)
        return BatchResult(**fields)

    def _analyse_chunk(self, q: np.ndarray, tol: float, generic_constraint_order: int | None,
                       generic_limb_orders: Sequence[int] | None) -> BatchResult:
        rows, centres = self.gather(q)
        nrows = self.joint_bases(self.normalise(rows, centres))
        self._cache: dict = {}
        self._last_pass = (q, tol, rows, centres, nrows, self._cache)  # kept for start_pass
        n = q.shape[0]
        limb_c = [self.limb_constraint(k, nrows, tol) for k in range(len(self.limbs))]
        c_orders = np.stack([m.sum(axis=1) for _, m in limb_c], axis=1)
        stack = np.concatenate([br.masked_rows(b, m) for b, m in limb_c], axis=1)
        mb, mm, um, sv_stack = br.reciprocal_of_rows(stack, tol)
        ub = swap_halves(mb)
        c_order = um.sum(axis=1)
        dof = mm.sum(axis=1)
        motion = br.masked_rows(mb, mm)
        motion_mask = mm[:, mm.any(axis=0)]
        # the motion inherits the conditioning of the union's decision (ScrewSystem.reciprocal)
        cond = np.broadcast_to(rd.conditioning(sv_stack, c_order), (n,))
        rotations = rd.direction_counts(motion, None, tol, cond)
        translations = dof - rotations
        lie = rd.lie_closed(motion, motion_mask, tol)
        generic = int(c_order.max()) if generic_constraint_order is None \
            else int(generic_constraint_order)
        cs_index = br.cs_index(sv_stack, generic)
        nan = np.full(n, np.nan)
        res = dict(locked_dof=np.full(n, -1), index_inverse=nan.copy(), index_direct=nan.copy(),
                   inverse=np.zeros(n, bool), direct=np.zeros(n, bool),
                   underactuated=np.zeros(n, bool))
        if self.actuators:
            self._actuated(nrows, limb_c, ub, um, dof, generic, tol, res, generic_limb_orders)
        limb_idx = np.ones((n, len(self.limbs)))
        if generic_limb_orders is not None:
            g = np.asarray(generic_limb_orders, dtype=int)
            limb_idx = np.stack([self.limb_motion_index(k, nrows, tol, int(g[k]))
                                 for k in range(len(self.limbs))], axis=1)
            res["inverse"] = res["inverse"] | np.any(6 - c_orders < g[None, :], axis=1)
            # The inverse index covers both causes: an actuator that stops transmitting and a
            # limb that loses motion (NaN-free minimum: no actuators leaves only the limbs).
            res["index_inverse"] = np.fmin(res["index_inverse"], limb_idx.min(axis=1))
        return BatchResult(dof, translations, rotations, c_order,
                           c_orders.sum(axis=1) - c_order, lie, res["locked_dof"],
                           res["index_inverse"], res["index_direct"], cs_index,
                           res["inverse"], res["direct"], c_order < generic,
                           res["underactuated"], c_orders, limb_idx, generic, tol,
                           br.padded(sv_stack, stack.shape[1] if stack.shape[1] < 6 else 6))

    def _actuated(self, nrows, limb_c, ub, um, dof, generic, tol, res, generic_limb_orders):
        n = nrows.shape[0]
        locked_by_limb: dict[int, list[int]] = {}
        for ap in self.actuator_plans:
            locked_by_limb.setdefault(ap.limb, []).append(self.edge_rows[ap.edge].start)
        # A kinematically redundant limb adds its actuation wrenches, not elimination screws,
        # and its actuators no transmission (urdfscrew.batch.redundant_limbs).
        redundant = redundant_limbs(self.mech, generic_limb_orders)
        wrenches = {k: iter(np.swapaxes(actuation_wrenches(
            br.masked_rows(*self.limb_constraint(k, nrows, tol, locked=rows)),
            br.masked_rows(*limb_c[k]), len(rows)), 0, 1))
            for k, rows in locked_by_limb.items() if redundant[k]}
        trans, perps = [], []
        extra: dict[int, list[np.ndarray]] = {}
        for ap in self.actuator_plans:
            k = ap.limb
            row = self.edge_rows[ap.edge].start
            if redundant[k]:
                perps.append(next(wrenches[k]))
                extra.setdefault(k, []).append(perps[-1])
                continue
            if self.limbs[k].serial:
                perp = self.dual(k, row, nrows, tol)
                extra.setdefault(k, []).append(perp)
            else:
                wb, wm = self.limb_constraint(k, nrows, tol, locked=[row])
                cb, cm = limb_c[k]
                w_rows, c_rows = br.masked_rows(wb, wm), br.masked_rows(cb, cm)
                # dim W = dim C + 1: P_W − P_C = Se⊥ Se⊥ᵀ; its largest column, normalised.
                dp = np.einsum("nki,nkj->nij", w_rows, w_rows) - np.einsum("nki,nkj->nij",
                                                                            c_rows, c_rows)
                col = np.argmax(np.einsum("nii->ni", dp), axis=1)
                v = np.take_along_axis(dp, col[:, None, None], axis=2)[..., 0]
                nv = np.linalg.norm(v, axis=-1, keepdims=True)
                ok = nv > max(tol, 1e-12) * 10.0
                perp = np.divide(v, nv, out=np.zeros_like(v), where=ok)
            sa = nrows[:, row]
            sa = sa / np.linalg.norm(sa, axis=-1, keepdims=True)
            trans.append(np.abs(np.einsum("nd,nd->n", sa, swap_halves(perp))))
            perps.append(perp)
        n_act = len(self.actuator_plans)
        trans = np.stack(trans, axis=1) if trans else np.ones((n, 1))
        res["index_inverse"] = trans.min(axis=1)
        res["inverse"] = trans.min(axis=1) < tol
        rows = np.concatenate([br.masked_rows(ub, um), np.stack(perps, axis=1)], axis=1)
        sv = rd.svd(rows, compute_uv=False)
        # Where every actuator transmits clearly, the locked DOF comes from the wrench matrix
        # behind the direct index (as in analysis.locked_motion); elsewhere from the limbs.
        wrank = rd.rank(sv, tol)
        clear = np.all(rd.clearly_above(trans, tol), axis=1)
        lrank = self._locked_rank(np.flatnonzero(~clear), nrows, limb_c, locked_by_limb, extra,
                                  tol, n)
        locked = 6 - np.where(clear, wrank, lrank)
        # The shared DKS rule, with the constraint here: no generic limit at a CS in a batch.
        res["index_direct"], res["direct"] = direct_decision(
            br.masked_rows(ub, um), np.stack(perps, axis=1), clear, locked, dof, 6 - generic, n_act,
            tol,
            singular_values=sv, counted=counted_rows(
                self.mech, [ap.limb for ap in self.actuator_plans], generic_limb_orders))
        res["locked_dof"] = locked
        res["underactuated"] = np.full(n, n_act < 6 - generic)

    def _locked_rank(self, idx, nrows, limb_c, locked_by_limb, extra, tol, n):
        """Order (N,) of the limbs' constraints with the actuators locked, at rows ``idx``.

        Only the configurations ``idx`` are decomposed (those where an actuator does not
        transmit clearly); the others get 0 and are not used.
        """
        out = np.zeros(n, dtype=np.int64)
        if idx.size == 0:
            return out
        lc = []
        for k in range(len(self.limbs)):
            b, m = limb_c[k]
            if k in locked_by_limb and self.limbs[k].serial:
                # Locked serial limb: its constraints plus the elimination screws of its locked
                # joints span the reciprocal of its other joints.
                lc.append(np.concatenate([br.masked_rows(b[idx], m[idx]),
                                          np.stack(extra[k], axis=1)[idx]], axis=1))
            elif k in locked_by_limb:
                lc.append(br.masked_rows(*self.limb_constraint(k, nrows[idx], tol,
                                                               locked_by_limb[k])))
            else:
                lc.append(br.masked_rows(b[idx], m[idx]))
        out[idx] = rd.rank(rd.svd(np.concatenate(lc, axis=1), compute_uv=False), tol)
        return out


def analyse_batch(mech: Mechanism, qs: object, actuators: Sequence[str] | None = None,
                  tol: float | None = None, generic_constraint_order: int | None = None
                  ) -> BatchResult:
    """Batched analysis of assembled configurations ``qs`` (N, nq); see the module docstring."""
    return BatchPlan(mech, actuators).analyse(qs, tol, generic_constraint_order)
