"""Events of a sweep: singularities located between samples and refined.

Where a flag switches on between samples, or an index has a local minimum below
``threshold``, the path parameter is refined by golden-section search on the index over the
bracketing samples (re-assembling at every trial, warm-started), to ``t_tol``. An event is
reported when the flag is on there (DKS, CS) or, for an IKS, the refined index is below
``zero_tol``, with ``t*``, the configuration, the kind and the motions in words.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .analysis import Analysis, analyse
from .errors import AssemblyError
from .mechanism import Configuration, Mechanism
from .paths import Path, assemble_at
from .singularities import GenericOrders
from .wording import screw_to_dict

#: Singularity kinds: the flag and index name, and its abbreviation in events.
KINDS = {"inverse": "IKS", "direct": "DKS", "constraint": "CS"}


@dataclass(frozen=True)
class SweepEvent:
    """A located singularity.

    Attributes:
        kind: "IKS", "DKS" or "CS".
        t: the refined parameter value.
        q: the configuration there.
        index: the index value there.
        motions: the uncontrolled / gained motions (twists).
        text: the classification in words.
    """

    kind: str
    t: float
    q: np.ndarray
    index: float
    motions: tuple
    text: str
    length: float = 1.0

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"kind": self.kind, "t": self.t, "configuration": {"q": self.q.tolist()},
                "index": self.index,
                "motions": [screw_to_dict(m, "twist", self.length) for m in self.motions],
                "text": self.text}


def evaluate(mech: Mechanism, state: Configuration, acts: Sequence[str], tol: float,
             generic: GenericOrders) -> Analysis:
    """The analysis of a sweep sample (no finite-motion check; the sweep's generic orders)."""
    return analyse(mech, state, acts, tol=tol, finite=False, singularities=True,
                   generic_constraint_order=generic.generic_constraint_order,
                   generic_limb_orders=generic.generic_limb_orders)


def golden_section(f: Callable[[float], float], a: float, b: float, t_tol: float
                   ) -> tuple[float, float]:
    """The minimiser of ``f`` on ``[a, b]`` by golden-section search, to ``t_tol``: (t, f(t))."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    while b - a > t_tol:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    t = 0.5 * (a + b)
    return t, f(t)


def find_events(mech: Mechanism, path: Path, acts: Sequence[str], tol: float,
                generic: GenericOrders, series: dict[str, np.ndarray],
                states: Sequence[Configuration | None], refine: bool, threshold: float,
                zero_tol: float, t_tol: float) -> list[SweepEvent]:
    """The located singularities of a sweep (module docstring).

    Args:
        series: the sweep's series (``index_<kind>`` and the flags), shape (N,) each.
        states: per sample, its assembled configuration or None where it failed.
    """
    events: list[SweepEvent] = []
    n = path.t.size
    for key, kind in KINDS.items():
        idx = series[f"index_{key}"]
        flag = series[key]
        if np.all(np.isnan(idx)):
            continue
        cands = set()
        for i in range(n):
            if np.isnan(idx[i]):
                continue
            left = idx[i - 1] if i > 0 else np.inf
            right = idx[i + 1] if i + 1 < n else np.inf
            left = np.inf if np.isnan(left) else left
            right = np.inf if np.isnan(right) else right
            if idx[i] <= left and idx[i] <= right and idx[i] < threshold:
                cands.add(i)
            if i > 0 and flag[i] == 1.0 and flag[i - 1] == 0.0:
                cands.add(i)
        for i in sorted(cands):
            lo, hi = max(0, i - 1), min(n - 1, i + 1)
            base = states[i] if states[i] is not None else None
            if base is None:
                continue
            cache: dict[float, tuple] = {}

            def f(t, base=base, cache=cache, key=key):
                try:
                    st = assemble_at(mech, path, t, base.q)
                except AssemblyError:
                    return np.inf
                a = evaluate(mech, st, acts, tol, generic)
                cache[t] = (st, a)
                return a.singularity.indices.get(key, np.inf)

            if refine and hi > lo:
                t_star, val = golden_section(f, float(path.t[lo]), float(path.t[hi]), t_tol)
                if t_star not in cache:
                    continue
                st, a = cache[t_star]
            else:
                t_star, val = float(path.t[i]), float(idx[i])
                st = states[i]
                a = evaluate(mech, st, acts, tol, generic)
            sing = a.singularity
            # DKS and CS need their flag on at t* (their indices can also dip where an
            # elimination screw is ill-defined, e.g. at a serial robot's IKS); an IKS is its
            # index reaching zero.
            if getattr(sing, key) or (key == "inverse" and val < zero_tol):
                if events and events[-1].kind == kind and abs(events[-1].t - t_star) < 1e3 * t_tol:
                    continue
                motions = sing.motions
                events.append(SweepEvent(kind, float(t_star), st.q.copy(), float(val),
                                         tuple(motions), sing.text, mech.length))
    events.sort(key=lambda e: e.t)
    return events
