"""Rank decisions within a file's written precision (after an analysis).

A file whose loops close exactly may write its axes rounded (``Mechanism.written``:
:mod:`urdfscrew.formats.written_precision`, ``ε`` relative). Its positions are then off by up to
``ε S`` (``S`` the size of its coordinates: the larger of ``L`` and the largest frame
coordinate) and its unit axes by ``ε``, so axes meant to meet miss each other by up to a few
``ε_L = ε max(S, L) / L`` in units of ``L``. A singular value the rounding created is then of
order ``ε_L`` (a first-order perturbation of the rows: Weyl's bound) at the drawn
configuration, and up to ``√ε_L`` at a configuration solved from the rounded closure near a
fold (the solution moves by the square root of a perturbation of a tangent system). The band
``[ε_L, √ε_L]`` is the same mapping as for a closure gap (:mod:`urdfscrew.closure.mounting`:
rank floor ``√(gap / L)``).

A decision is **within the file's precision** when its deciding singular value (relative to
``max(1, σ₁)``: the smallest kept, or the largest dropped) is one the rounding could have made
or unmade: a kept value below ``√ε_L``, or a dropped one of at least ``ε_L`` (below the
tolerance: only with a tolerance above ``ε_L``). The decision is not changed (a floor of
``√ε_L`` from a bound, not a measured gap, would move every rounded file's singularities); it
is reported, with the remedy: decide above the rounding (``--tol``,
:attr:`PrecisionReport.remedy_tol`) or write more digits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..mechanism.mechanism import Configuration, Mechanism


@dataclass(frozen=True)
class PrecisionDecision:
    """One rank decision within the file's precision (module docstring).

    Attributes:
        system: what was decided (``"limb 2 motion/constraint system"``, ``"platform
            constraint system"``, ``"mechanism mobility"``, ...).
        key: where its flag is in the JSON (``"limbs.1"``, ``"platform"``, ``"mobility"``,
            ``"locked"``, ``"finite"``).
        order: the order decided (for ``"finite"``: the freedoms found finite).
        value: the deciding singular value, relative to ``max(1, σ₁)`` (for ``"finite"``: the
            largest ratio below the check's threshold).
        kept: True for the smallest kept value, False for the largest dropped.
    """

    system: str
    key: str
    order: int
    value: float
    kept: bool

    def text(self) -> str:
        """The decision in words."""
        if self.key == "finite":
            return (f"{self.system} ({self.order} finite; a freedom kept {self.value:.2g} of"
                    " its step: the re-assembly closes only to the rounding)")
        return (f"{self.system} (order {self.order}, {'kept' if self.kept else 'dropped'}"
                f" singular value {self.value:.2g})")

    def to_dict(self) -> dict:
        """JSON-ready form (``singular_value``: the finite-motion ratio for that check)."""
        return {"system": self.system, "order": self.order, "singular_value": self.value,
                "kept": self.kept}


@dataclass(frozen=True)
class PrecisionReport:
    """The decisions of an analysis within its file's written precision.

    Attributes:
        relative: the file's precision ``ε`` (relative rounding of its numbers).
        digits: the fewest significant digits of its rounded numbers.
        band: ``(ε_L, √ε_L)`` (relative singular values).
        tol: the rank tolerance of the analysis.
        decisions: the decisions in the band (empty: none).
    """

    relative: float
    digits: int
    band: tuple[float, float]
    tol: float
    decisions: tuple[PrecisionDecision, ...]

    @property
    def remedy_tol(self) -> float | None:
        """The tolerance the warning suggests, or None (only more digits can tell).

        When every decision in the band is a kept value of at most ``ε_L`` (the size of a
        first-order rounding) and the tolerance is below a tenth of ``ε_L``: the smallest power
        of ten at least twice the largest of them (read as rounding, they are then dropped).
        Otherwise no tolerance is suggested: a value between ``ε_L`` and ``√ε_L``, or one left
        under a tolerance already near the rounding's bound, may be the geometry's. A rule of
        thumb: the singular values are in the JSON.
        """
        kept = [d.value for d in self.decisions if d.kept]
        if (len(kept) < len(self.decisions) or not kept or max(kept) > self.band[0]
                or self.tol >= 0.1 * self.band[0]):
            return None
        return 10.0 ** math.ceil(math.log10(2.0 * max(kept)))

    def warning(self) -> str | None:
        """One line naming the decisions, or None when there are none."""
        if not self.decisions:
            return None
        each = "; ".join(d.text() for d in self.decisions)
        return (f"rank decisions within the file's precision (numbers written to"
                f" {self.digits} significant digits, rounding up to {self.relative:.2g};"
                f" singular values {self.band[0]:.2g} to {self.band[1]:.2g} may be rounding):"
                f" {each}; the answer may depend on digits beyond the file's precision: "
                + self.remedy())

    def remedy(self) -> str:
        """What to do: a tolerance above the rounding (:attr:`remedy_tol`), or more digits."""
        if self.remedy_tol is None:
            return "write the file with more digits"
        return (f"decide above its rounding with --tol {self.remedy_tol:.0e}, or write the"
                " file with more digits")

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"relative": self.relative, "digits": self.digits, "band": list(self.band),
                "tol": self.tol, "decisions": [d.to_dict() for d in self.decisions]}


def precision_band(mech: Mechanism, state: Configuration) -> tuple[float, float] | None:
    """``(ε_L, √ε_L)`` at ``state`` (module docstring), or None for an exact file."""
    written = mech.written
    if written is None:
        return None
    mech.update(state.q)
    size = max(mech.length, max((float(np.abs(m.translation).max()) for m in mech.data.oMf),
                                default=0.0))
    eps = written.relative * size / mech.length
    return eps, math.sqrt(eps)


def _deciding(sv, order: int) -> tuple[float | None, float | None]:
    sv = np.asarray(sv, dtype=float)
    if sv.size == 0:
        return None, None
    ref = max(1.0, float(sv[0]))
    kept = float(sv[order - 1]) / ref if order > 0 else None
    dropped = float(sv[order]) / ref if order < sv.size else None
    return kept, dropped


def file_precision_report(mech: Mechanism, state: Configuration, result, tol: float
                          ) -> PrecisionReport | None:
    """The decisions of a platform analysis within the file's precision, or None (exact file).

    Args:
        mech: the mechanism analysed.
        state: the configuration.
        result: its :class:`~urdfscrew.analysis.mobility.MobilityResult`.
        tol: the rank tolerance used.
    """
    band = precision_band(mech, state)
    if band is None:
        return None
    lo, hi = band
    systems = [(f"limb {k + 1} motion/constraint system", f"limbs.{k}", lb.motion.order,
                lb.motion.singular_values) for k, lb in enumerate(result.limbs)]
    systems.append(("platform constraint/motion system", "platform",
                    result.platform_constraint.order, result.platform_constraint.singular_values))
    if result.locked_motion is not None:
        systems.append(("platform motion with the actuators locked", "locked",
                        result.locked_motion.order, result.locked_motion.singular_values))
    msv = np.asarray(result.mechanism_singular_values, dtype=float)
    if msv.size:
        rank = int(np.sum(msv > tol * max(1.0, float(msv[0]))))
        systems.append(("mechanism mobility (closure Jacobian)", "mobility", rank, msv))
    out = []
    for name, key, order, sv in systems:
        kept, dropped = _deciding(sv, order)
        if kept is not None and tol <= kept < hi:
            out.append(PrecisionDecision(name, key, order, kept, True))
        elif dropped is not None and lo <= dropped < tol:
            out.append(PrecisionDecision(name, key, order, dropped, False))
    fm = result.finite
    if fm is not None and fm.finite < fm.first_order:
        # a freedom the rounded file's geometry makes rigid at second order: the re-assembly
        # after a step closes the loops only to the rounding (module docstring)
        out.append(PrecisionDecision("finite-motion check", "finite", fm.finite,
                                     float(fm.ratios[fm.finite]), False))
    written = mech.written
    return PrecisionReport(written.relative, written.digits, band, tol, tuple(out))


__all__ = ["PrecisionDecision", "PrecisionReport", "file_precision_report", "precision_band"]
