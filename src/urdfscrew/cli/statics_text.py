"""The statics block of ``analyse --load``: efforts and reactions in words, with units."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..screws.wording import describe_screw, fmt_vec
from .common import wrap

if TYPE_CHECKING:
    from ..analysis.mechanism_analysis import Analysis
    from ..analysis.statics import Statics

#: The unit of each effort kind, for a load in N and N·m and lengths in m.
UNITS = {"force": "N", "torque": "N·m"}


def statics_lines(a: Analysis, s: Statics) -> list[str]:
    """The report of :func:`urdfscrew.analysis.statics.statics` (≤ 100 columns)."""
    w, p = s.load, s.load_point
    m_p = w[3:] - np.cross(p, w[:3])
    floor = 1e-12 * max(float(np.abs(w[:3]).max()), float(np.abs(m_p).max()) / s.length, 1e-300)

    def num(v: float, unit_length: bool = False) -> str:
        return f"{0.0 if abs(v) < floor * (s.length if unit_length else 1.0) else v:.4g}"
    out = wrap(f"statics: load force {fmt_vec(w[:3], 1e-12)} N, moment {fmt_vec(m_p, 1e-12)} N·m"
               f" about {fmt_vec(p, 1e-12)} (world frame; N, N·m for lengths in m)", "  ")
    if not s.balanced:
        sing = a.singularity
        why = []
        if sing is not None and sing.direct:
            why.append("direct kinematic singularity: the actuators cannot hold it")
        if sing is not None and sing.constraint:
            why.append("constraint singularity: the constraints cannot carry it")
        if sing is not None and sing.underactuated and not why:
            why.append("under-actuated: no actuator controls that motion")
        moves = "; ".join(describe_screw(t, "twist", s.length) for t in s.unbalanced)
        out += wrap(f"no finite efforts balance this load: it does work on the {moves}, which"
                    " nothing resists" + (f" ({'; '.join(why)})" if why else ""), "    ")
        if s.unbounded:
            out += wrap("efforts that grow without bound towards here: "
                        + ", ".join(s.unbounded), "    ")
        return out
    each = ", ".join(f"{j} {num(e, k == 'torque')} {UNITS[k]}"
                     for j, e, k in zip(s.actuators, s.efforts, s.kinds, strict=True))
    out += wrap(f"actuator efforts: {each}", "    ")
    if s.preload.shape[0]:
        rows = "; ".join("(" + ", ".join(f"{v:.3g}" for v in row) + ")" for row in s.preload)
        out += wrap(f"redundant actuation: the minimum-norm efforts; efforts holding no load"
                    f" (preload, any multiple of): {rows}", "    ")
    if s.indeterminate:
        out += wrap("constraint reactions statically indeterminate (redundant constraints):"
                    " the minimum-norm reactions", "    ")
    for (name, mags, wr), basis in zip(s.limbs, s.constraint_wrenches, strict=True):
        m = wr[3:] - np.cross(p, wr[:3])
        mu = ", ".join(f"{num(v, c.classify(length=s.length) == 'couple')}"
                       f" {'N·m' if c.classify(length=s.length) == 'couple' else 'N'}"
                       for v, c in zip(mags, basis, strict=True))
        out += wrap(f"{name}: constraint reactions ({mu or 'none'}) along its constraint basis;"
                    f" on the platform: force {fmt_vec(wr[:3], floor)} N, moment"
                    f" {fmt_vec(m, floor * s.length)} N·m about the load point", "    ")
    return out
