"""Screw systems: spans of screws, with their reciprocal, union and intersection.

All rank decisions are made in a **normalised frame**, so that orders do not depend on the length
unit or on where the world frame sits:

1. the moment parts are taken about a centre ``c`` and divided by a characteristic length
   ``L``: ``(s ; s0) -> (s ; (s0 - c × s) / L)``;
2. every row is scaled to unit norm (a screw's amplitude does not change the span);
3. the span's order is the number of singular values above ``tol × σ_max``.

By default ``c`` is the point nearest to all the screws' axes in the least-squares sense (it
moves with the screws under rigid motions; along directions where that point is not determined,
such as the common direction of parallel axes, moments do not depend on it), and ``L`` is the
larger of the RMS distance from ``c`` to the axes and the RMS pitch. When that is negligible
(at most ``max(1e-9, ε / tol)`` of the largest coordinate or pitch in the data, ε the float
precision: all axes through one point, zero pitch; a finer length would turn the moments'
round-off, about ε times the coordinates, into geometry at the rank tolerance), ``L`` is that
largest length, and 1 model unit when every length is below 1e-12 (then
every moment about ``c`` is zero and ``L`` does not matter). A mechanism passes its own
``length`` and ``centre`` so that all its systems share one frame. The default frame reads a
row whose direction part nearly cancels (``|s|`` below ~1e-6 of ``|s0|``, e.g. a combination of
screws) as a line that far away and is dragged towards it: for such data pass ``length`` and
``centre``.

The reciprocal product of two normalised screws is ``(a ∘ b) / L``, so reciprocity is decided in
the same frame. Intersections are computed as the reciprocal of the union of reciprocals.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ScrewError
from . import rank_decisions as rd
from .decision_frame import axes, axis_spread, decision_centres
from .rank_decisions import DEFAULT_TOL, DIRECTION_ERROR_FACTOR, MARGIN_FACTOR
from .screw import Screw, as_vector, check_rows, check_vector, cross, vector_norm

__all__ = ["DEFAULT_TOL", "DIRECTION_ERROR_FACTOR", "MARGIN_FACTOR", "Scale", "ScrewSystem",
           "check_tol", "normalise_rows"]


def _conditioning(sv: np.ndarray, rank: int) -> float:
    """``σ_1 / σ_rank`` of a decision (1 for rank 0)."""
    return float(rd.conditioning(sv, rank))


def normalise_rows(rows: np.ndarray, centres: np.ndarray, length: float) -> np.ndarray:
    """World rows (..., k, 6) -> normalised ``(s ; (s0 - c × s)/L)`` (not unit).

    ``centres`` has shape (3,) or (..., 3) (one centre per leading index of ``rows``).
    """
    c = np.asarray(centres, dtype=float)[..., None, :]
    s = rows[..., :3]
    return np.concatenate([s, (rows[..., 3:] - cross(c, s)) / length], axis=-1)


@dataclass(frozen=True)
class Scale:
    """The normalised frame of rank decisions.

    Attributes:
        centre: shape (3,), the point moments are taken about (length units).
        length: the characteristic length (length units, > 0).
        explicit: True when given by the caller rather than derived from screws.
    """

    centre: tuple[float, float, float]
    length: float
    explicit: bool = False

    @classmethod
    def from_rows(cls, rows: np.ndarray, tol: float | None = None) -> Scale:
        """The default scale of a set of screws (see the module docstring).

        ``tol``: the rank tolerance the scale serves (default :data:`DEFAULT_TOL`): the length
        is never below ``ε / tol`` of the largest coordinate or pitch (ε the float precision),
        where the moments' round-off would reach the tolerance.

        The centre and spread are those of :mod:`urdfscrew.screws.decision_frame` (the point nearest
        the axes, free directions taken from the origin; RMS distance to the axes or pitch).
        """
        if rows.shape[0] == 0:
            return cls((0.0, 0.0, 0.0), 1.0)
        _, feet, pitches, is_line = axes(rows)
        if not np.any(is_line):
            return cls((0.0, 0.0, 0.0), 1.0)
        centre = decision_centres(rows[None], np.zeros((1, 3)))[0]
        largest = max(float(np.abs(feet[is_line]).max()), float(np.abs(pitches).max()),
                      float(np.abs(centre).max()))
        if largest <= 1e-12:
            return cls(tuple(float(x) for x in centre), 1.0)
        spread = max(axis_spread(rows, centre))
        if spread <= max(1e-9, _ROUNDOFF / check_tol(tol)) * largest:
            spread = largest  # a finer length would read the moments' round-off as geometry
        return cls(tuple(float(x) for x in centre), spread)

    @classmethod
    def given(cls, length: float, centre: object = (0.0, 0.0, 0.0)) -> Scale:
        """A caller-given scale.

        Raises:
            ScrewError: if ``length`` is not a positive finite number.
        """
        try:
            val = float(length)
        except (TypeError, ValueError) as exc:
            raise ScrewError(f"length must be a positive number, got {length!r}") from exc
        if not np.isfinite(val) or val <= 0:
            raise ScrewError(f"length must be a positive finite number, got {length!r}")
        c = check_vector(centre, 3, "centre")
        return cls(tuple(float(x) for x in c), val, True)

    def normalise(self, rows: np.ndarray) -> np.ndarray:
        """Shape (k, 6) world rows -> normalised rows ``(s ; (s0 - c × s)/L)`` (not unit)."""
        return normalise_rows(rows, self.centre, self.length)

    def denormalise(self, rows: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`normalise`."""
        c = np.asarray(self.centre)
        s = rows[:, :3]
        return np.concatenate([s, rows[:, 3:] * self.length + cross(c, s)], axis=1)


def _unit_rows(rows: np.ndarray) -> np.ndarray:
    """Unit rows, zero rows dropped (they carry no screw)."""
    return rd.unit_rows(rows[np.linalg.norm(rows, axis=1) > 0])


def _common_scale(a: ScrewSystem, b: ScrewSystem) -> Scale:
    if a.scale == b.scale:
        return a.scale
    if a.scale.explicit:
        return a.scale
    if b.scale.explicit:
        return b.scale
    # Basis rows come out of SVDs: a couple carries round-off in its direction part (relative
    # size ~1e-16 in its own normalised frame, far more once denormalised), which
    # Scale.from_rows would read as a line ~1e12 L away. Decide couples in each system's own
    # normalised frame, where rows have unit norm, before deriving the common scale.
    rows = []
    for sys_ in (a, b):
        nb = sys_.normalised_basis.copy()
        nb[np.linalg.norm(nb[:, :3], axis=1) <= _COUPLE_ROUNDOFF, :3] = 0.0
        rows.append(sys_.scale.denormalise(nb))
    return Scale.from_rows(np.vstack(rows), min(a.tol, b.tol))


#: The smallest default length a moved system keeps, relative to its centre's distance from
#: the origin (:meth:`ScrewSystem.transformed`).
_RESOLVABLE = 1e-6

#: The float precision: moments carry a round-off of about this times the coordinates, so a
#: default length below ``_ROUNDOFF / tol`` of them would read it at the rank tolerance
#: (:meth:`Scale.from_rows`): with a pitch of 1e-9 beside unit coordinates as the length, the
#: round-off read 2e-7 against the default tolerance 1e-9, and two proportional screws were
#: found independent.
_ROUNDOFF = float(np.finfo(float).eps)

#: In a normalised frame (unit rows), a direction part this small is round-off: a couple.
_COUPLE_ROUNDOFF = 1e-9


class ScrewSystem:
    """The span of a set of screws (a *k-system*), with a well-conditioned basis.

    Args:
        rows: array-like (k, 6), screws in ray coordinates ``(s ; s0)``; any ``k >= 0``,
            possibly dependent. A sequence of :class:`Screw` is accepted too.
        length: characteristic length of the problem (length units); default derived from
            the screws (module docstring).
        centre: array-like (3,), the point moments are taken about in decisions; default derived.
        tol: relative tolerance of rank decisions (default :data:`DEFAULT_TOL`).

    Attributes:
        order: the dimension of the span.
        basis: shape (order, 6), a basis in world ray coordinates (orthonormal in the
            normalised frame).
        singular_values: shape (min(k, 6),), of the unit-normalised rows, behind the order.
        conditioning: ``σ_1 / σ_order`` of that decision (inherited by the reciprocal).
        scale: the :class:`Scale` used.
        tol: the tolerance used.
    """

    __hash__ = None  # type: ignore[assignment]

    def __init__(
        self,
        rows: object = (),
        length: float | None = None,
        centre: object | None = None,
        tol: float | None = None,
        *,
        scale: Scale | None = None,
    ) -> None:
        arr = check_rows(rows)
        if scale is None:
            if length is None and centre is None:
                scale = Scale.from_rows(arr, tol)
            elif length is None:
                scale = Scale(tuple(check_vector(centre, 3, "centre")),
                              Scale.from_rows(arr, tol).length)
            else:
                scale = Scale.given(length, (0.0, 0.0, 0.0) if centre is None else centre)
        self.tol = check_tol(tol)
        self.scale = scale
        unit = _unit_rows(scale.normalise(arr))
        if unit.shape[0] == 0:
            self._nbasis = np.zeros((0, 6))
            self.singular_values = np.zeros(0)
            self.conditioning = 1.0
        else:
            sv, vt = rd.svd(unit)
            rank = int(rd.rank(sv, self.tol))
            self._nbasis = vt[:rank].copy()
            self.singular_values = sv
            self.conditioning = _conditioning(sv, rank)
        self._derived()

    @classmethod
    def from_normalised_rows(cls, rows: np.ndarray, scale: Scale, tol: float | None = None,
                             span_reciprocal: bool = False) -> ScrewSystem:
        """The span of rows already in ``scale``'s normalised frame, *not* unit-normalised.

        For rows whose magnitudes carry meaning (e.g. projections of an orthonormal null-space
        basis): a singular value counts if it exceeds ``tol × max(1, σ_max)``, so that rows of
        pure round-off give the zero system.

        With ``span_reciprocal``, its :meth:`reciprocal` is taken from the same decomposition
        (the swapped right singular vectors past the order: ``(swap S)⊥ = swap(S⊥)``) instead
        of a second one: the same span, another orthonormal basis of it, for a system whose
        reciprocal is used through its span only (memberships, projections, orders).
        """
        tol = check_tol(tol)
        arr = np.asarray(rows, dtype=float).reshape(-1, 6)
        if arr.shape[0] == 0:
            return cls._from_normalised(np.zeros((0, 6)), scale, tol, np.zeros(0), 1.0)
        sv, vt = rd.svd(arr)
        rank = int(rd.rank(sv, tol, absolute=True))
        cond = _conditioning(sv, rank)
        out = cls._from_normalised(vt[:rank].copy(), scale, tol, sv, cond)
        if span_reciprocal:
            out._cache["reciprocal"] = cls._from_normalised(
                np.concatenate([vt[rank:, 3:], vt[rank:, :3]], axis=1), scale, tol, sv, cond)
        return out

    @classmethod
    def _from_normalised(
        cls, nbasis: np.ndarray, scale: Scale, tol: float, singular_values: np.ndarray,
        conditioning: float = 1.0,
    ) -> ScrewSystem:
        obj = cls.__new__(cls)
        obj.tol = tol
        obj.scale = scale
        obj._nbasis = nbasis
        obj.singular_values = singular_values
        obj.conditioning = conditioning
        obj._derived()
        return obj

    def _derived(self) -> None:
        self._nbasis.setflags(write=False)
        self._basis: np.ndarray | None = None  # the world basis, made when first asked for
        self.singular_values.setflags(write=False)
        # A system is immutable (read-only arrays): what is derived from it is kept on it.
        self._cache: dict = {}

    @property
    def basis(self) -> np.ndarray:
        """Shape (order, 6): the basis in world ray coordinates (read-only)."""
        if self._basis is None:
            b = self.scale.denormalise(self._nbasis)
            b.setflags(write=False)
            self._basis = b
        return self._basis

    # -- sizes ------------------------------------------------------------------------------
    @property
    def order(self) -> int:
        """The dimension of the span."""
        return int(self._nbasis.shape[0])

    def __len__(self) -> int:
        return self.order

    @property
    def normalised_basis(self) -> np.ndarray:
        """Shape (order, 6): orthonormal basis in the normalised frame (see :class:`Scale`)."""
        return self._nbasis

    @property
    def direction_singular_values(self) -> np.ndarray:
        """Shape (order,): singular values of the direction parts of the normalised basis.

        Those above ``tol`` count the rotations (or forces); the others, the couples inside.
        """
        if self.order == 0:
            return np.zeros(0)
        if "direction_sv" not in self._cache:
            sv = rd.svd(self._nbasis[:, :3], compute_uv=False)
            out = np.concatenate([sv, np.zeros(self.order - sv.size)])
            out.setflags(write=False)
            self._cache["direction_sv"] = out
            return out
        return self._cache["direction_sv"]

    @property
    def direction_threshold(self) -> float:
        """Direction singular values at or below this count as zero (couples).

        ``max(tol, 100 ε κ)``, with κ the :attr:`conditioning` of the decision that made the
        basis: near a singularity the basis is known only to ``ε κ``, and a couple of the system
        would otherwise show a spurious direction part of that size.
        """
        return float(rd.direction_threshold(self.tol, self.conditioning))

    @property
    def rotations(self) -> int:
        """``order - translations``: the dimension of the space of directions ``s`` in S."""
        return int(np.sum(self.direction_singular_values > self.direction_threshold))

    @property
    def translations(self) -> int:
        """``dim(S ∩ couples)``: pure translations (twists) or pure moments (wrenches) in S."""
        return self.order - self.rotations

    @property
    def marginal(self) -> bool:
        """True if a decision could flip with small noise.

        That is, a singular value behind :attr:`order` or :attr:`translations` lies within
        :data:`MARGIN_FACTOR` of the tolerance.
        """
        return bool(rd.marginal(self.singular_values, self.tol, self.direction_singular_values,
                                self.direction_threshold))

    # -- algebra ----------------------------------------------------------------------------
    def reciprocal(self) -> ScrewSystem:
        """The reciprocal system: every screw ``y`` with ``x ∘ y = 0`` for all ``x`` in S.

        Its order is ``6 - order``; it shares this system's scale and tolerance.
        """
        if "reciprocal" in self._cache:
            return self._cache["reciprocal"]
        if self.order == 0:
            nb = np.eye(6)
        else:
            # x∘y = swap(x) · y: the reciprocal is the orthogonal complement of swap(basis).
            nb = rd.complement(self._nbasis)[self.order :]
        out = ScrewSystem._from_normalised(nb.copy(), self.scale, self.tol,
                                           self.singular_values, self.conditioning)
        self._cache["reciprocal"] = out
        return out

    def rescaled(self, scale: Scale) -> ScrewSystem:
        """The same system with its rank decisions made in ``scale``'s normalised frame."""
        if scale == self.scale:
            return self
        key = ("rescaled", scale)
        if key in self._cache:
            return self._cache[key]
        out = ScrewSystem(self.basis, tol=self.tol, scale=scale)
        self._cache[key] = out
        return out

    def union(self, other: ScrewSystem) -> ScrewSystem:
        """The span of both systems (the smallest system containing both)."""
        _check_system(other)
        scale = _common_scale(self, other)
        rows = np.vstack([self.rescaled(scale).basis, other.rescaled(scale).basis])
        return ScrewSystem(rows, tol=self.tol, scale=scale)

    def intersection(self, other: ScrewSystem) -> ScrewSystem:
        """The screws common to both systems: ``(S⊥ ∪ T⊥)⊥``."""
        _check_system(other)
        scale = _common_scale(self, other)
        a, b = self.rescaled(scale), other.rescaled(scale)
        return a.reciprocal().union(b.reciprocal()).reciprocal()

    def residual(self, x: object) -> float:
        """Distance of the unit-normalised screw ``x`` from S in the normalised frame (0..1)."""
        v = self.scale.normalise(as_vector(x)[None, :])[0]
        n = vector_norm(v)
        if n == 0.0:
            return 0.0
        v = v / n
        return vector_norm(v - self._nbasis.T @ (self._nbasis @ v))

    def contains(self, x: object) -> bool:
        """True if the screw ``x`` (a Screw or a 6-vector) lies in S, to the tolerance."""
        return self.residual(x) <= max(self.tol, 1e-12) * 10.0

    def contains_system(self, other: ScrewSystem) -> bool:
        """True if every screw of ``other`` lies in S."""
        _check_system(other)
        return all(self.contains(row) for row in other.basis)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ScrewSystem):
            return NotImplemented
        if self.order != other.order:
            return False
        return self.contains_system(other) and other.contains_system(self)

    # -- interpretation ---------------------------------------------------------------------
    def interpretable_basis(self) -> tuple[Screw, ...]:
        """A basis of couples first, then line vectors, then general screws only if needed.

        The couples span ``S ∩ couples``. The lines are the most a basis can hold: members of S
        with ``s · s0 = 0`` (the Klein quadric), found exactly: where S holds a couple ``c``
        with ``s · c ≠ 0``, a member with direction ``s`` is brought to zero pitch by adding
        that couple; otherwise the pitch is a quadratic form on the directions, and its
        isotropic vectors (pairs of opposite-sign eigen-directions, and its null space) give
        the lines. General screws remain only when that form is definite on a subspace.
        Each screw is returned with unit amplitude (|s| = 1, or |s0| = 1 for a couple).
        """
        if "interpretable" in self._cache:
            return self._cache["interpretable"]
        out = []
        for kind, row in self._interpretable_rows():
            w = self.scale.denormalise(row[None, :])[0]
            s, s0 = w[:3], w[3:]
            if kind == "couple":
                out.append(Screw(np.zeros(3), s0 / vector_norm(s0)))
                continue
            ns = vector_norm(s)
            s, s0 = s / ns, s0 / ns
            if kind == "line":
                s0 = s0 - s * float(s @ s0)
            out.append(Screw(s, s0))
        self._cache["interpretable"] = tuple(out)
        return tuple(out)

    def kinds(self) -> tuple[str, ...]:
        """The kinds of :meth:`interpretable_basis`, classified in this system's frame."""
        return tuple(k for k, _ in self._interpretable_rows())

    def _interpretable_rows(self) -> tuple[tuple[str, np.ndarray], ...]:
        """:func:`~urdfscrew.screws.interpretation.interpretable_rows` of this system (cached)."""
        if "interpretable rows" not in self._cache:
            from .interpretation import interpretable_rows

            self._cache["interpretable rows"] = tuple(interpretable_rows(self._nbasis, self.tol))
        return self._cache["interpretable rows"]

    def name(self, role: str | None = None) -> str:
        """A geometric name for the whole system, e.g. "all forces through (0, 0, 0)".

        Args:
            role: ``"twist"``, ``"wrench"`` or None (plain "line"/"couple" words).
        """
        from .wording import name_system

        return name_system(self, role)

    def describe(self, role: str | None = None) -> list[str]:
        """One sentence per screw of :meth:`interpretable_basis`."""
        from .wording import describe_screw

        return [
            describe_screw(sc, role, length=self.scale.length, tol=self.tol)
            for sc in self.interpretable_basis()
        ]

    def transformed(self, rotation: object, translation: object) -> ScrewSystem:
        """The system moved by the rigid motion ``x -> R x + p`` (scale moved alike).

        A default scale's length is kept, but not below ``1e-6 |c'|`` (``c'`` the moved
        centre): moments about the origin carry a round-off of about ``1e-16 |c'|``, and a
        finer length would read it as geometry. (A single line 1e-11 from the origin has a
        default length of 1e-11; moved 0.5 away, that length would resolve nothing but noise.)
        """
        screws = [Screw.from_vector(b).transformed(rotation, translation) for b in self.basis]
        rows = np.array([sc.vector for sc in screws]).reshape(-1, 6)
        c = np.asarray(rotation, dtype=float) @ np.asarray(self.scale.centre) + np.asarray(
            translation, dtype=float
        )
        length = self.scale.length
        if not self.scale.explicit:
            length = max(length, _RESOLVABLE * vector_norm(c))
        scale = Scale(tuple(float(x) for x in c), length, self.scale.explicit)
        return ScrewSystem(rows, tol=self.tol, scale=scale)

    def to_dict(self, role: str | None = None) -> dict:
        """JSON-ready summary: order, counts, interpretable basis, decision data."""
        from .wording import screw_to_dict

        return {
            "order": self.order,
            "translations": self.translations,
            "rotations": self.rotations,
            "name": self.name(role),
            "screws": [
                screw_to_dict(sc, role, self.scale.length) for sc in self.interpretable_basis()
            ],
            "singular_values": self.singular_values.tolist(),
            "tol": self.tol,
            "length": self.scale.length,
            "marginal": self.marginal,
        }

    def __repr__(self) -> str:
        return f"ScrewSystem(order={self.order}, {self.translations}T{self.rotations}R)"


def check_tol(tol: float | None) -> float:
    """A validated rank tolerance in (0, 1); None gives :data:`DEFAULT_TOL`.

    Raises:
        ScrewError: not a number in (0, 1).
    """
    if tol is None:
        return DEFAULT_TOL
    try:
        val = float(tol)
    except (TypeError, ValueError) as exc:
        raise ScrewError(f"tol must be a number in (0, 1), got {tol!r}") from exc
    if not (0.0 < val < 1.0):
        raise ScrewError(f"tol must be a number in (0, 1), got {tol!r}")
    return val


def _check_system(other: object) -> None:
    if not isinstance(other, ScrewSystem):
        raise ScrewError(f"expected a ScrewSystem, got {type(other).__name__}")
