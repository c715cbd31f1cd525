"""Transmission and effort fields over a map's reachable cells; the good-transmission share.

From a finished :class:`~urdfscrew.maps.map_result.MapResult` (its assembled ``q`` per cell):
the local transmission index and, with a load, the largest actuator effort at every reachable
cell (:class:`urdfscrew.analysis.performance.PerformanceSeries`: the values ``analyse``
reports there), and the **good-transmission workspace**: the share of reachable cells with
``LTI ≥`` a threshold (0.7 by default, the field's usual choice).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis.performance import PerformanceSeries
from ..analysis.transmission import GOOD_TRANSMISSION
from ..mechanism.mechanism import Mechanism
from .map_result import MapResult


@dataclass(frozen=True)
class PerformanceMap:
    """The fields of :func:`performance_map`.

    Attributes:
        lti: shape of the grid, float64: the LTI (NaN where not reachable or not defined).
        max_effort: shape of the grid, float64, the largest ``|effort|`` for the load (inf
            where the load cannot be balanced), or None without a load.
        threshold: the good-transmission threshold.
        good: cells with ``LTI ≥ threshold``; reachable: reachable cells (with an LTI).
        load, load_point: as given (None without a load).
    """

    lti: np.ndarray
    max_effort: np.ndarray | None
    threshold: float
    good: int
    reachable: int
    load: tuple[float, ...] | None = None
    load_point: tuple[float, ...] | None = None

    @property
    def share(self) -> float:
        """The good-transmission share of the reachable cells (NaN when none has an LTI)."""
        return self.good / self.reachable if self.reachable else float("nan")

    def to_dict(self, arrays: bool = True) -> dict:
        """JSON-ready form (the "performance" key of ``map --json``)."""
        d = {"threshold": self.threshold, "good": self.good, "reachable": self.reachable,
             "share": None if not self.reachable else self.share, "load": self.load,
             "load_point": self.load_point}
        if arrays:
            d["lti"] = [None if np.isnan(v) else float(v) for v in self.lti.ravel()]
            d["max_effort"] = None if self.max_effort is None else [
                None if np.isnan(v) else (float(v) if np.isfinite(v) else "inf")
                for v in self.max_effort.ravel()]
        return d


def performance_map(mech: Mechanism, result: MapResult, actuators: Sequence[str] | None = None,
                    load: Sequence[float] | None = None,
                    load_point: Sequence[float] | None = None,
                    threshold: float = GOOD_TRANSMISSION) -> PerformanceMap:
    """The LTI (and the largest effort for ``load``) at every reachable cell of ``result``.

    Args:
        mech: the mechanism mapped; result: its map.
        actuators: the map's actuators (default: ``result.actuators``).
        load: a platform load ``FX FY FZ MX MY MZ`` (world frame), or None.
        load_point: shape (3,), the point of the load's moment (default: the platform frame's
            origin at each cell).
        threshold: the good-transmission threshold, in (0, 1].
    """
    acts = tuple(result.actuators if actuators is None else actuators)
    perf = PerformanceSeries(acts, result.generic_constraint_order,
                             None if load is None else tuple(float(v) for v in load),
                             None if load_point is None else tuple(float(v)
                                                                   for v in load_point))
    reach = np.asarray(result.reachable, dtype=bool)
    q = np.asarray(result.q, dtype=float).reshape(-1, mech.model.nq)
    flat = np.flatnonzero(reach.ravel())
    values = perf.compute(mech, q[flat], result.tol) if flat.size else {}
    lti = np.full(reach.size, np.nan)
    eff = np.full(reach.size, np.nan) if load is not None else None
    if flat.size:
        lti[flat] = values["lti"]
        if eff is not None:
            eff[flat] = values["max_effort"]
    defined = ~np.isnan(lti)
    return PerformanceMap(lti.reshape(reach.shape),
                          None if eff is None else eff.reshape(reach.shape), float(threshold),
                          int(np.sum(lti[defined] >= threshold)), int(defined.sum()),
                          perf.load, perf.load_point)
