"""Transmission indices and the largest actuator effort of many configurations, as series.

For sweeps and maps (:mod:`urdfscrew.sweeps`, :mod:`urdfscrew.maps`): per assembled
configuration, the same numbers as ``analyse`` (:mod:`.transmission`, :mod:`.statics`):
computed for the whole batch at once (:mod:`urdfscrew.batch.transmission_batch`, equal to
round-off), and configuration by configuration on the single-configuration path (one memo block
each, :meth:`PerformanceSeries.at`, the reference) where the batch leaves a configuration: a
decision near its threshold (at and near singularities, where indices vanish or are not
defined), a limb constraint of order two or more, a kinematically redundant limb. So a series
entry equals what ``analyse`` reports at that sample.

Series (floats; NaN where a configuration is not given):

- ``lti``: the local transmission index; ``transmission_input`` and ``transmission_output``:
  the smallest input and output index over the actuators; ``constraint_index``: the smallest
  constraint index (NaN where not defined: redundant limb constraints);
- ``max_effort``: with a load, the largest ``|effort|`` over the actuators (force units for
  P, force × length for R, mixed as given); ``inf`` where the load cannot be balanced.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..batch.coupled_limbs import refuse_coupled
from ..batch.plan import BatchPlan
from ..batch.transmission_batch import transmission_batch
from ..errors import UsageError
from ..mechanism.mechanism import Configuration, Mechanism
from ..screws.screw import Screw, swap_halves
from .actuation import Actuation, canonical_elimination
from .mobility import LimbMobility, MobilityResult, combine_limbs
from .statics import check_load, statics
from .transmission import transmission

#: The series of :class:`PerformanceSeries`, in order (``max_effort`` only with a load).
TRANSMISSION_SERIES = ("lti", "transmission_input", "transmission_output", "constraint_index")


@dataclass(frozen=True)
class PerformanceSeries:
    """What to compute at each configuration (picklable, for worker processes).

    Attributes:
        actuators: the actuated joints.
        generic_constraint_order: the platform constraint order away from a CS (decides
            whether the limb constraints are redundant), or None (each configuration's).
        load: shape (6,), a platform load ``(f ; m_p)`` about ``load_point`` (world frame), or
            None (no ``max_effort`` series).
        load_point: shape (3,) or None (the platform frame's origin at each configuration).
    """

    actuators: tuple[str, ...]
    generic_constraint_order: int | None = None
    load: tuple[float, ...] | None = None
    load_point: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        """Check the load before any configuration is analysed (UsageError, one line)."""
        if self.load is not None:
            check_load(self.load, self.load_point)
        elif self.load_point is not None:
            raise UsageError("a load point without a load: give the load too")

    @property
    def names(self) -> tuple[str, ...]:
        """The series names, in order."""
        return TRANSMISSION_SERIES + (("max_effort",) if self.load is not None else ())

    def compute(self, mech: Mechanism, qs: np.ndarray, tol: float,
                plan: BatchPlan | None = None) -> dict[str, np.ndarray]:
        """The series at ``qs`` (shape (n, nq), assembled configurations), each shape (n,).

        Batched (:func:`urdfscrew.batch.transmission_batch.transmission_batch`, on ``plan`` or
        a plan of ``self.actuators``); the configurations it leaves (near a decision's
        threshold: at and near singularities) one by one through :meth:`at`, the reference.
        """
        refuse_coupled(mech, "the transmission series is")
        n = qs.shape[0]
        out = {name: np.full(n, np.nan) for name in self.names}
        if n == 0:
            return out
        if plan is None or tuple(plan.actuators) != tuple(self.actuators):
            plan = BatchPlan(mech, self.actuators)
        b = transmission_batch(plan, qs, tol, self.generic_constraint_order, self.load,
                               self.load_point)
        out["lti"], out["constraint_index"] = b.lti, b.constraint_index
        out["transmission_input"] = np.fmin.reduce(b.input, axis=1, initial=np.nan)
        out["transmission_output"] = np.fmin.reduce(b.output, axis=1, initial=np.nan)
        if self.load is not None:
            out["max_effort"] = b.max_effort
        for i in np.flatnonzero(b.fallback):
            for name, v in self.at(mech, Configuration(np.asarray(qs[i], dtype=float), 0.0),
                                   tol).items():
                out[name][i] = v
        return out

    def compute_reference(self, mech: Mechanism, qs: np.ndarray, tol: float,
                          plan: BatchPlan | None = None) -> dict[str, np.ndarray]:
        """:meth:`compute` one configuration at a time (:meth:`at`): the reference path.

        ``plan`` is not used (the signature of :meth:`compute`).
        """
        refuse_coupled(mech, "the transmission series is")
        n = qs.shape[0]
        out = {name: np.full(n, np.nan) for name in self.names}
        for i in range(n):
            values = self.at(mech, Configuration(np.asarray(qs[i], dtype=float), 0.0), tol)
            for name, v in values.items():
                out[name][i] = v
        return out

    def at(self, mech: Mechanism, state: Configuration, tol: float) -> dict[str, float]:
        """The series' values at one assembled configuration."""
        refuse_coupled(mech, "the transmission series is")
        with mech.memoised():
            limbs = []
            for lb in mech.limbs:
                motion = mech.limb_motion(state, lb, tol)
                limbs.append(LimbMobility(lb.name, lb.joints, motion, motion.reciprocal()))
            mob = combine_limbs(limbs, tol, mech.length)
            act = transmission_actuation(mech, state, self.actuators, mob, tol)
            t = transmission(mech, state, mob, act, self.generic_constraint_order, tol)
            out = {"lti": _value(t.lti), "transmission_input": _smallest(t.input),
                   "transmission_output": _smallest(t.output),
                   "constraint_index": _value(t.ci)}
            if self.load is not None:
                s = statics(mech, state, mob, act, self.load, self.load_point)
                out["max_effort"] = s.largest_effort
        return out


def transmission_actuation(mech: Mechanism, state: Configuration, actuators: Sequence[str],
                           mob: MobilityResult, tol: float) -> Actuation:
    """What :func:`.transmission` and :func:`.statics` read of an :class:`.Actuation`, cheaply.

    Each actuator's elimination screw is its canonical one (``Se⊥``,
    :func:`.actuation.canonical_elimination`) instead of the geometric choice of
    :func:`.actuation.elimination_screw` (no candidate search): any member of
    ``W`` outside ``C`` gives the same efforts, and the transmission indices use their own
    representative (:func:`.transmission.transmission_wrench`). No Jacobians.

    Raises:
        UsageError: an actuator outside every limb.
    """
    scale = mech.scale(state)
    limb_of = {}
    for k, lb in enumerate(mech.limbs):
        for j in lb.joints:
            limb_of.setdefault(j, k)
    screws = mech.edge_screws(state)
    sas, ses, trans, names, perps = [], [], [], [], []
    for a in actuators:
        if a not in limb_of:
            raise UsageError(f"actuator '{a}' is not in a limb between base and platform")
        k = limb_of[a]
        lb = mech.limbs[k]
        ia = next(i for i in lb.edges if mech.graph.edges[i].name == a)
        sa = Screw.from_vector(screws[ia][0])
        c = mob.limbs[k].constraint
        w = mech.limb_motion(state, lb, tol, locked=[a]).reciprocal()
        perp = canonical_elimination(w.normalised_basis, c.rescaled(w.scale).normalised_basis,
                                     tol)
        if w.order <= c.order or perp is None:
            ses.append(None)
            trans.append(0.0)
            perps.append(np.zeros(6))
        else:
            sa_n = scale.normalise(sa.vector[None])[0]
            sa_n = sa_n / float(np.linalg.norm(sa_n))
            trans.append(abs(float(sa_n @ swap_halves(perp))))
            ses.append(Screw.from_vector(w.scale.denormalise(perp[None])[0]))
            perps.append(perp)
        sas.append(sa)
        names.append(lb.name)
    return Actuation(tuple(actuators), tuple(names), tuple(sas), tuple(ses), tuple(trans),
                     np.array(perps).reshape(-1, 6), None, mech.length)


def _value(x: float | None) -> float:
    return float("nan") if x is None else float(x)


def _smallest(values: Sequence[float | None]) -> float:
    defined = [v for v in values if v is not None]
    return float(min(defined)) if defined else float("nan")
