"""Screws in ray coordinates, direction first.

A screw is a 6-vector ``(s ; s0)``:

- a **line vector** (zero pitch) along direction ``s`` through point ``r`` is ``(s ; r × s)``;
  as a twist it is a rotation about that line, as a wrench a force along it;
- a **couple vector** (infinite pitch) along ``s`` is ``(0 ; s)``; as a twist a translation,
  as a wrench a pure moment;
- a **general screw** of pitch ``h`` is ``(s ; r × s + h s)``.

A twist is ``(ω ; v_O)`` and a wrench ``(f ; m_O)``, both about the origin ``O`` of the frame
they are written in. The reciprocal product ``a ∘ b = a_s · b_0 + b_s · a_0`` is the virtual
power of a wrench on a twist, and is invariant under rigid changes of frame.

Kinds are decided in a normalised frame: the moment part is divided by a characteristic
``length`` (default 1 model unit), so that a screw and the same screw expressed in millimetres
are classified alike when the caller passes the mechanism's own length.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..errors import ScrewError

#: Relative tolerance of kind decisions (line / couple / screw), see :meth:`Screw.classify`.
KIND_TOL = 1e-9

Kind = Literal["line", "couple", "screw"]


def vector_norm(v: object) -> float:
    """``float(numpy.linalg.norm(v))`` of a real array: the same bits, without its overhead.

    The 2-norm of a vector (the Frobenius norm of a matrix): ``sqrt(x · x)`` of the array
    flattened, which is how NumPy computes it.
    """
    x = np.asarray(v)
    if x.dtype != np.float64:
        x = x.astype(float)
    x = x.ravel(order="K")
    return math.sqrt(x.dot(x))


def check_vector(value: object, size: int, name: str) -> np.ndarray:
    """Return ``value`` as a finite float array of shape ``(size,)``.

    Raises:
        ScrewError: if the shape is wrong or an entry is NaN or infinite.
    """
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (size,):
        # an array already: the finiteness of its entries as floats (the common case)
        if all(math.isfinite(x) for x in value.tolist()):
            return value
        raise ScrewError(f"{name} must be finite, got {value.tolist()}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ScrewError(f"{name} must be {size} numbers, got {value!r}") from exc
    if arr.shape != (size,):
        raise ScrewError(f"{name} must have shape ({size},), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ScrewError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def check_rows(value: object, name: str = "screws") -> np.ndarray:
    """Return ``value`` as a finite float array of shape ``(k, 6)``, ``k >= 0``.

    A single 6-vector is accepted as one row; a Screw or a sequence of Screws too.

    Raises:
        ScrewError: if the shape is not ``(k, 6)`` or an entry is NaN or infinite.
    """
    if isinstance(value, Screw):
        return value.vector[None, :]
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, Screw) for v in value):
        return np.array([v.vector for v in value], dtype=float)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ScrewError(f"{name} must be an array of shape (k, 6), got {value!r}") from exc
    if arr.ndim == 1 and arr.size == 0:
        arr = arr.reshape(0, 6)
    if arr.ndim == 1 and arr.shape == (6,):
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 6:
        raise ScrewError(f"{name} must have shape (k, 6), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ScrewError(f"{name} must be finite; found NaN or inf")
    return arr


def unit_vector(direction: object, name: str) -> np.ndarray:
    """Shape (3,): ``direction`` divided by its norm.

    Raises:
        ScrewError: not a finite, non-zero 3-vector (the message names ``name``).
    """
    d = check_vector(direction, 3, name)
    n = vector_norm(d)
    if n == 0.0 or not math.isfinite(n):
        raise ScrewError(f"{name} must be a non-zero 3-vector, got {d.tolist()}")
    return d / n


@dataclass(frozen=True, eq=False)
class Screw:
    """An immutable screw ``(s ; s0)`` in ray coordinates.

    Attributes:
        s: shape (3,), the direction part (ω of a twist, f of a wrench).
        s0: shape (3,), the moment part about the origin (v_O of a twist, m_O of a wrench).
    """

    s: np.ndarray
    s0: np.ndarray

    def __post_init__(self) -> None:
        s = check_vector(self.s, 3, "screw direction part s").copy()
        s0 = check_vector(self.s0, 3, "screw moment part s0").copy()
        s.setflags(write=False)
        s0.setflags(write=False)
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "s0", s0)

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def from_vector(cls, vector: object) -> Screw:
        """Screw from a 6-vector ``(s ; s0)`` in ray coordinates."""
        v = check_vector(vector, 6, "screw")
        return cls(v[:3], v[3:])

    @property
    def vector(self) -> np.ndarray:
        """Shape (6,): ``(s ; s0)`` in ray coordinates (a fresh copy)."""
        return np.concatenate([self.s, self.s0])

    # -- geometry -------------------------------------------------------------------------
    def classify(self, tol: float = KIND_TOL, length: float = 1.0) -> Kind:
        """Decide the kind of the screw: ``"line"``, ``"couple"`` or ``"screw"``.

        The moment part is first divided by ``length`` (a characteristic length of the
        problem). The screw is a couple if ``|s| <= tol |s0| / length``; otherwise a line if
        ``|s · s0| / length <= tol |s| |(s ; s0/length)|``, i.e. if its pitch is below
        ``tol`` times ``length`` (roughly); otherwise a general screw.

        Raises:
            ScrewError: for the zero screw, which has no kind.
        """
        m = self.s0 / float(length)
        ns, nm = vector_norm(self.s), vector_norm(m)
        if ns == 0.0 and nm == 0.0:
            raise ScrewError("the zero screw has no kind (line, couple or screw)")
        if ns <= tol * nm:
            return "couple"
        if abs(float(self.s @ m)) <= tol * ns * math.hypot(ns, nm):
            return "line"
        return "screw"

    @functools.cached_property
    def kind(self) -> Kind:
        """``"line"``, ``"couple"`` or ``"screw"``, by :meth:`classify` with its defaults.

        Decided once (the screw is immutable: its arrays are read-only).
        """
        return self.classify()

    @property
    def pitch(self) -> float:
        """Pitch ``h = s·s0 / |s|²`` (length units); ``inf`` for a couple."""
        if self.kind == "couple":
            return math.inf
        return float(self.s @ self.s0) / float(self.s @ self.s)

    @property
    def amplitude(self) -> float:
        """``|s|``, or ``|s0|`` for a couple (rad/s, m/s, N or N·m by role)."""
        if self.kind == "couple":
            return vector_norm(self.s0)
        return vector_norm(self.s)

    @property
    def direction(self) -> np.ndarray:
        """Shape (3,): unit direction of the axis (of ``s0`` for a couple)."""
        v = self.s0 if self.kind == "couple" else self.s
        return v / vector_norm(v)

    @property
    def point(self) -> np.ndarray | None:
        """Shape (3,): the foot of the perpendicular from the origin; None for a couple."""
        if self.kind == "couple":
            return None
        return cross(self.s, self.s0) / float(self.s @ self.s)

    def point_nearest(self, reference: object) -> np.ndarray | None:
        """Shape (3,): the point of the axis nearest to ``reference``; None for a couple."""
        p = self.point
        if p is None:
            return None
        ref = check_vector(reference, 3, "reference point")
        d = self.direction
        return p + d * float((ref - p) @ d)

    @property
    def axis(self) -> Screw | None:
        """The axis as a unit line vector; None for a couple (its axis is not located)."""
        p = self.point
        if p is None:
            return None
        return line(self.direction, p)

    def normalized(self) -> Screw:
        """The screw divided by its :attr:`amplitude`."""
        a = self.amplitude
        return Screw(self.s / a, self.s0 / a)

    def scaled(self, factor: float) -> Screw:
        """The screw multiplied by ``factor``."""
        return Screw(self.s * factor, self.s0 * factor)

    def transformed(self, rotation: object, translation: object) -> Screw:
        """The screw moved by the rigid motion ``x -> R x + p``.

        Args:
            rotation: array-like (3, 3), a rotation matrix.
            translation: array-like (3,), the translation p (length units).

        Reciprocal products are invariant: ``a.transformed(R, p) ∘ b.transformed(R, p) = a ∘ b``.
        """
        rot = check_rotation(rotation)
        p = check_vector(translation, 3, "translation")
        s = rot @ self.s
        return Screw(s, rot @ self.s0 + cross(p, s))

    def with_length_unit(self, factor: float) -> Screw:
        """The screw with lengths multiplied by ``factor`` (e.g. 1000 for metres to millimetres).

        Positions scale, so the moment part of a line scales by ``factor``; the screw keeps
        its kind. A couple's moment part scales too (it stays a couple along the same direction).
        """
        return Screw(self.s, self.s0 * float(factor))

    def __repr__(self) -> str:
        v = np.array2string(self.vector, precision=6, suppress_small=True)
        return f"Screw({v})"


def check_rotation(rotation: object) -> np.ndarray:
    """Return ``rotation`` as a (3, 3) proper orthogonal matrix.

    Raises:
        ScrewError: if it is not a finite (3, 3) rotation matrix (tolerance 1e-6).
    """
    try:
        rot = np.asarray(rotation, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ScrewError(f"rotation must be a 3x3 matrix, got {rotation!r}") from exc
    if rot.shape != (3, 3) or not np.all(np.isfinite(rot)):
        raise ScrewError(f"rotation must be a finite 3x3 matrix, got shape {rot.shape}")
    if np.abs(rot.T @ rot - np.eye(3)).max() > 1e-6 or np.linalg.det(rot) < 0:
        raise ScrewError("rotation must be orthogonal with determinant +1")
    return rot


def line(direction: object, point: object) -> Screw:
    """Unit line vector (zero pitch) along ``direction`` through ``point``: ``(s ; r × s)``.

    Args:
        direction: array-like (3,), non-zero; normalised to unit length.
        point: array-like (3,), any point on the line (length units).
    """
    s = unit_vector(direction, "line direction")
    r = check_vector(point, 3, "line point")
    return Screw(s, cross(r, s))


def couple(direction: object) -> Screw:
    """Unit couple vector (infinite pitch) along ``direction``: ``(0 ; s)``."""
    s = unit_vector(direction, "couple direction")
    return Screw(np.zeros(3), s)


def screw(direction: object, point: object, pitch: float) -> Screw:
    """Unit screw of finite ``pitch`` (length units) about the axis through ``point``.

    ``(s ; r × s + h s)``; pitch 0 gives a line vector. Use :func:`couple` for infinite pitch.
    """
    h = float(pitch)
    if not math.isfinite(h):
        raise ScrewError(f"pitch must be finite (use couple() for infinite pitch), got {pitch!r}")
    s = unit_vector(direction, "screw direction")
    r = check_vector(point, 3, "screw point")
    return Screw(s, cross(r, s) + h * s)


def as_vector(x: object, name: str = "screw") -> np.ndarray:
    """A Screw or array-like (6,) as a float 6-vector in ray coordinates."""
    if isinstance(x, Screw):
        return x.vector
    return check_vector(x, 6, name)


def reciprocal_product(a: object, b: object) -> float:
    """The reciprocal product ``a ∘ b = a_s · b_0 + b_s · a_0``.

    Args:
        a: a Screw or array-like (6,) in ray coordinates.
        b: a Screw or array-like (6,) in ray coordinates.
    """
    va, vb = as_vector(a, "first screw"), as_vector(b, "second screw")
    return float(va[:3] @ vb[3:] + vb[:3] @ va[3:])


def swap_halves(rows: np.ndarray) -> np.ndarray:
    """Shape (..., 6) -> (..., 6): ``(a ; b) -> (b ; a)``.

    ``x ∘ y = x · swap_halves(y)``: the reciprocal product as a dot product. This is a
    property of ray coordinates, not a change of convention.
    """
    return np.concatenate([rows[..., 3:], rows[..., :3]], axis=-1)


def _broadcast(sa: tuple[int, ...], sb: tuple[int, ...]) -> tuple[int, ...]:
    """:func:`numpy.broadcast_shapes` of two shapes, without its cost (it builds iterators)."""
    if sa == sb:
        return sa
    n = max(len(sa), len(sb))
    pa, pb = (1,) * (n - len(sa)) + tuple(sa), (1,) * (n - len(sb)) + tuple(sb)
    out = []
    for x, y in zip(pa, pb, strict=True):
        if x != y and x != 1 and y != 1:
            raise ValueError(f"shapes {sa} and {sb} do not broadcast")
        out.append(y if x == 1 else x)
    return tuple(out)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Shape (..., 3): ``a × b`` of 3-vectors broadcast against each other.

    The same products and differences as :func:`numpy.cross` (the same bits), without its
    general-axis overhead, which dominates on stacks of small arrays.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape == (3,) == b.shape:  # one product: in Python floats (the same IEEE operations)
        a0, a1, a2 = a.tolist()
        b0, b1, b2 = b.tolist()
        return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
    if a.size == 3 and b.size <= 48 or b.size == 3 and a.size <= 48:
        # one 3-vector against a few (at most 16): in Python floats, then one array
        shape = _broadcast(a.shape, b.shape)
        if a.size == 3:
            a0, a1, a2 = a.ravel().tolist()
            rows = [[a1 * z - a2 * y, a2 * x - a0 * z, a0 * y - a1 * x]
                    for x, y, z in b.reshape(-1, 3).tolist()]
        else:
            b0, b1, b2 = b.ravel().tolist()
            rows = [[y * b2 - z * b1, z * b0 - x * b2, x * b1 - y * b0]
                    for x, y, z in a.reshape(-1, 3).tolist()]
        return np.array(rows, dtype=float).reshape(shape)
    if a.shape == b.shape and a.size <= 48:  # a few pairs: in Python floats, then one array
        rows = [[a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0]
                for (a0, a1, a2), (b0, b1, b2) in zip(a.reshape(-1, 3).tolist(),
                                                      b.reshape(-1, 3).tolist(), strict=True)]
        return np.array(rows, dtype=float).reshape(a.shape)
    if a.size == 3 and a.ndim <= b.ndim:  # one 3-vector against many: its entries as floats
        out = np.empty(_broadcast(a.shape, b.shape))
        a0, a1, a2 = a.ravel().tolist()
    elif b.size == 3 and b.ndim <= a.ndim:
        out = np.empty(_broadcast(a.shape, b.shape))
        b0, b1, b2 = b.ravel().tolist()
        a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
        np.subtract(a1 * b2, a2 * b1, out=out[..., 0])
        np.subtract(a2 * b0, a0 * b2, out=out[..., 1])
        np.subtract(a0 * b1, a1 * b0, out=out[..., 2])
        return out
    else:
        out = np.empty(_broadcast(a.shape, b.shape))
        a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    np.subtract(a1 * b2, a2 * b1, out=out[..., 0])
    np.subtract(a2 * b0, a0 * b2, out=out[..., 1])
    np.subtract(a0 * b1, a1 * b0, out=out[..., 2])
    return out


def lie_bracket(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Shape (..., 6): ``[ξa, ξb] = (ωa × ωb ; ωa × vb − ωb × va)`` of twists ``(ω ; v)``."""
    wa, va, wb, vb = a[..., :3], a[..., 3:], b[..., :3], b[..., 3:]
    return np.concatenate([cross(wa, wb), cross(wa, vb) - cross(wb, va)], axis=-1)
