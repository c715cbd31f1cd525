"""Finite-motion check: which first-order freedoms of a mechanism are real motions.

Method. Let ``Θ`` (rows orthonormal) span the null space of the closure Jacobian at ``q``: the
first-order freedoms, in joint coordinates where prismatic joints are divided by the
characteristic length ``L`` (so every coordinate is an angle). For each row ``θ_k`` the
configuration is stepped to ``q ⊕ ε θ_k`` (``ε = 1e-3`` by default) and re-assembled with the
damped minimum-norm Newton iteration of :mod:`urdfscrew.closure.assembly`, which returns a nearby
closed configuration ``q_k``. If the solution set near ``q`` is a smooth manifold with tangent space
``T``, then ``(q_k ⊖ q) / ε ≈ P_T θ_k`` up to ``O(ε)``. The singular values of the matrix of
these displacements are therefore ≈ 1 along real (finite) freedoms and ≈ 0 along freedoms that
exist to first order only (e.g. a triangle with three collinear joints, infinitesimally mobile
but rigid). A freedom counts as finite when its singular value exceeds ``threshold = 0.5``.

Limits: at a bifurcation (two branches of motion crossing) the displacements follow the branch
nearest each step, and the count is that of the dominant branch; a freedom that is finite but
of high order (a cusp) may be counted as first order only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..closure.assembly import assemble
from ..closure.freedoms import coordinate_scales, mechanism_freedoms
from ..errors import AssemblyError
from ..mechanism.mechanism import Configuration, Mechanism


@dataclass(frozen=True)
class FiniteMotionResult:
    """The finite-motion check (see :mod:`urdfscrew.analysis.finite_motion`).

    Attributes:
        first_order: mechanism DOF to first order.
        finite: how many of them are real finite motions.
        ratios: per first-order direction, the fraction of a small step that survives
            re-assembly (≈1 finite, ≈0 first order only); sorted decreasing.
        step: the step used (rad, or length / L for prismatic joints).
        threshold: ratio above which a direction counts as finite.
    """

    first_order: int
    finite: int
    ratios: tuple[float, ...]
    step: float
    threshold: float

    @property
    def all_finite(self) -> bool:
        """True when every first-order freedom is a finite motion."""
        return self.finite == self.first_order

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"first_order": self.first_order, "finite": self.finite,
                "ratios": list(self.ratios), "step": self.step, "threshold": self.threshold}


def finite_motion(mech: Mechanism, state: Configuration, tol: float, step: float = 1e-3,
                  threshold: float = 0.5) -> FiniteMotionResult:
    """Run the check of the module docstring at an assembled configuration."""
    theta, _ = mechanism_freedoms(mech, state.q, tol)
    m = theta.shape[0]
    if not mech.loop_joints or m == 0:
        return FiniteMotionResult(m, m, tuple([1.0] * m), step, threshold)
    red = mech.rate_reduction()
    w = coordinate_scales(mech)
    pinv = np.linalg.pinv(red)
    disp = []
    for row in theta:
        q1 = mech.apply_mimic(pin.integrate(mech.model, state.q, red @ (w * row) * step))
        try:
            q2 = assemble(mech, q1).q
            d = pinv @ pin.difference(mech.model, state.q, q2)
            disp.append(d / w / step)
        except AssemblyError:
            disp.append(np.zeros_like(row))
    sv = np.linalg.svd(np.array(disp), compute_uv=False)
    sv = np.concatenate([sv, np.zeros(m - sv.size)])
    finite = int(np.sum(sv > threshold))
    return FiniteMotionResult(m, finite, tuple(float(x) for x in sv), step, threshold)
