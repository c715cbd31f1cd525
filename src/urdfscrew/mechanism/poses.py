"""Platform poses: the convention, pose coordinates and their Jacobian, free coordinates.

**Convention.** A pose is the placement of the platform's link frame in the base (world) frame:
``(x, y, z)`` in the model's length units and URDF roll-pitch-yaw ``(roll, pitch, yaw)`` in
radians, about the *fixed* axes x, then y, then z, i.e. ``R = Rz(yaw) Ry(pitch) Rx(roll)``
(:func:`pose_se3`; the inverse is Pinocchio's ``matrixToRpy``, pitch in [−π/2, π/2]).

**Pose coordinates.** To compare a platform placement with a target, :class:`PoseGoal` uses the
six coordinates ``d = (x − x*, y − y*, z − z*, L Δroll, L Δpitch, L Δyaw)`` (angle differences
wrapped to (−π, π], times the characteristic length ``L``, so every row is a length). Near
gimbal lock (``|cos pitch*| < 1e-3``) roll and yaw are not separate coordinates; there the
orientation rows are ``L`` times the rotation vector of ``R*ᵀ R`` (named rx, ry, rz).

**Free coordinates.** A platform with fewer than 6 freedoms moves only along some of these
coordinates; :func:`free_coordinates` picks, from the platform's tangent space in pose
coordinates, as many coordinates as it has freedoms, the best-conditioned set first (greedy
pivoting, ties to the earlier coordinate). The other coordinates are *blocked*: they follow from
the free ones, and the target's value of them is only met if it lies on the motion.

**Named poses.** A pose may also be a mapping of coordinate names to values, e.g.
``{"z": 0.35, "roll": 0.2, "pitch": 0.0}`` (:func:`named_pose`): the named coordinates are
targets; they must be free coordinates of the platform (independent on its motion,
:func:`independent`). The free coordinates not named are *held* at their value in the starting
configuration (the drawn or assembled pose, or the guess: :meth:`PoseGoal.holding`, chosen by
:func:`complete_chart`), and the dependent ones follow the motion. So ``{"z": 0.3}`` for a
3-RPS moves the platform along z with roll and pitch held, not tilted. All six names are the
six-number form.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from ..errors import UsageError
from ..formats.mechanism_format import MAX_COORDINATE

#: Names of the pose coordinates (rpy form and, near gimbal lock, rotation-vector form).
RPY_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")
ROTVEC_NAMES = ("x", "y", "z", "rx", "ry", "rz")
#: Relative singular-value floor of a pose Jacobian's rank (its free coordinates).
RANK_TOL = 1e-6
#: Smallest singular value of the given coordinates' rows of the orthonormal tangent basis for
#: them to be free coordinates (they parametrise the motion; :func:`independent`).
INDEPENDENT = 0.1
_GIMBAL = 1e-3
ALL = tuple(range(6))


def named_pose(pose: Mapping) -> tuple[tuple[int, ...], np.ndarray]:
    """The coordinates and values of a named pose ``{name: value}`` (module docstring).

    Returns:
        ``(given, values)``: the indices of the named coordinates into :data:`RPY_NAMES`,
        increasing, and shape (6,) values (0 where not named).

    Raises:
        UsageError: an unknown name, no name, a non-finite or out-of-range value, a pitch
            outside [−π/2, π/2], or roll or yaw named with a pitch at ±π/2 (gimbal lock).
    """
    if not pose:
        raise UsageError("a named pose needs at least one coordinate (x y z roll pitch yaw)")
    values = np.zeros(6)
    given = []
    for name, value in pose.items():
        key = str(name).strip()
        if key not in RPY_NAMES:
            raise UsageError(f"unknown pose coordinate '{key}'; the coordinates are"
                             f" {' '.join(RPY_NAMES)}")
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise UsageError(f"pose coordinate {key} must be a number") from None
        if not np.isfinite(v):
            raise UsageError("pose must be finite (no NaN or inf)")
        if abs(v) > MAX_COORDINATE:
            raise UsageError(f"pose values must lie within ±{MAX_COORDINATE:g} (length units and"
                             f" radians), got {abs(v):g}")
        i = RPY_NAMES.index(key)
        values[i] = v
        given.append(i)
    if 4 in given and abs(values[4]) > np.pi / 2:
        raise UsageError(f"pitch must lie in [-pi/2, pi/2] (URDF roll-pitch-yaw), got"
                         f" {values[4]:g}")
    if 4 in given and abs(np.cos(values[4])) < _GIMBAL and ({3, 5} & set(given)):
        raise UsageError("at pitch = ±pi/2 roll and yaw are one rotation (gimbal lock): give"
                         " the pose as six numbers or a 4x4 matrix")
    return tuple(sorted(given)), values


def pose_se3(pose: object) -> pin.SE3:
    """A platform pose: ``pin.SE3``, a 4×4 matrix, or ``(x, y, z, roll, pitch, yaw)``.

    The 6-number form is in the module's convention: length units, then URDF roll-pitch-yaw in
    radians about the fixed axes x, y, z (``R = Rz(yaw) Ry(pitch) Rx(roll)``).

    Raises:
        UsageError: for any other shape, or non-finite values.
    """
    if isinstance(pose, pin.SE3):
        return pose
    arr = np.asarray(pose, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise UsageError("pose must be finite (no NaN or inf)")
    if arr.size and float(np.abs(arr).max()) > MAX_COORDINATE:
        raise UsageError(f"pose values must lie within ±{MAX_COORDINATE:g} (length units and"
                         f" radians), got {float(np.abs(arr).max()):g}")
    if arr.shape == (4, 4):
        rot = arr[:3, :3]
        if (not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9)
                or not np.allclose(rot.T @ rot, np.eye(3), atol=1e-9)
                or np.linalg.det(rot) < 0):
            raise UsageError("a 4x4 pose must be a rigid transform: rotation block orthonormal"
                             " with determinant +1, last row 0 0 0 1")
        return pin.SE3(arr)
    if arr.shape == (6,):
        return pin.SE3(pin.rpy.rpyToMatrix(*arr[3:]), arr[:3])
    raise UsageError(f"pose must be 6 numbers x y z roll pitch yaw, got shape {arr.shape}")


def xyzrpy(placement: pin.SE3) -> np.ndarray:
    """Shape (6,): ``(x, y, z, roll, pitch, yaw)`` of a placement.

    The inverse of :func:`pose_se3`: pitch in [−π/2, π/2], roll and yaw in [−π, π].
    """
    return np.concatenate([placement.translation, pin.rpy.matrixToRpy(placement.rotation)])


def _wrap(angles: np.ndarray) -> np.ndarray:
    return (angles + np.pi) % (2.0 * np.pi) - np.pi


@dataclass(frozen=True)
class PoseGoal:
    """A target pose and its coordinates (module docstring).

    Attributes:
        se3: the target placement.
        xyz: shape (3,), its position.
        rpy: shape (3,), its canonical roll, pitch, yaw (``matrixToRpy`` of its rotation).
        rotvec: True near gimbal lock: orientation compared as a rotation vector.
        given: the coordinates driven (indices into :data:`RPY_NAMES`, increasing): all six,
            or a named pose's, with the held ones.
        held: those of ``given`` held at the starting configuration's value rather than named
            (:meth:`holding`).
    """

    se3: pin.SE3 | None
    xyz: np.ndarray
    rpy: np.ndarray
    rotvec: bool
    given: tuple[int, ...] = ALL
    held: tuple[int, ...] = ()

    @classmethod
    def of(cls, pose: object) -> PoseGoal:
        """The goal of a pose in any form :func:`pose_se3` accepts, or a named pose.

        A named pose (a mapping, :func:`named_pose`) of fewer than six coordinates has no
        ``se3``; its ``given`` are the named coordinates and ``xyz``, ``rpy`` hold their
        values (0 elsewhere). All six names make the six-number form.
        """
        if isinstance(pose, Mapping):
            given, values = named_pose(pose)
            if len(given) < 6:
                return cls(None, values[:3].copy(), values[3:].copy(), False, given)
            pose = values
        m = pose_se3(pose)
        rpy = pin.rpy.matrixToRpy(m.rotation)
        return cls(m, m.translation.copy(), rpy, bool(abs(np.cos(rpy[1])) < _GIMBAL))

    @property
    def partial(self) -> bool:
        """True for a named pose of fewer than six coordinates (the others follow)."""
        return len(self.given) < 6

    def targets(self) -> dict[str, float]:
        """The given (named) coordinates' target values by name (length units, radians)."""
        vals = np.concatenate([self.xyz, self.rpy])
        return {self.names[i]: float(vals[i]) for i in self.given if i not in self.held}

    def held_targets(self) -> dict[str, float]:
        """The held coordinates' values by name (length units, radians; empty if none)."""
        vals = np.concatenate([self.xyz, self.rpy])
        return {self.names[i]: float(vals[i]) + 0.0 for i in self.held}  # no -0.0

    def holding(self, coordinates: Sequence[int], start: np.ndarray) -> PoseGoal:
        """This named pose with ``coordinates`` also driven, held at their ``start`` values.

        Args:
            coordinates: indices into :data:`RPY_NAMES` (the free coordinates not named).
            start: shape (6,), the starting configuration's ``x y z roll pitch yaw``.

        Returns:
            The goal whose ``given`` are the named and the held coordinates and whose ``held``
            are the latter; a six-number goal, or no coordinates, is returned unchanged.
        """
        extra = sorted(set(int(i) for i in coordinates) - set(self.given))
        if not self.partial or not extra:
            return self
        vals = np.concatenate([self.xyz, self.rpy])
        vals[extra] = np.asarray(start, dtype=float)[extra]
        given = tuple(sorted(set(self.given) | set(extra)))
        held = tuple(sorted(set(self.held) | set(extra)))
        if len(given) == 6:  # a platform of six freedoms: the six-number form, marked held
            return replace(PoseGoal.of(vals), held=held)
        return PoseGoal(None, vals[:3].copy(), vals[3:].copy(), False, given, held)

    @property
    def names(self) -> tuple[str, ...]:
        """The six coordinate names."""
        return ROTVEC_NAMES if self.rotvec else RPY_NAMES

    def error(self, placement: pin.SE3, length: float) -> np.ndarray:
        """Shape (6,): the pose coordinates ``d`` of ``placement`` relative to the goal.

        Length units; angle differences (wrapped) times ``length``.
        """
        if self.rotvec:
            rot = length * pin.log3(self.se3.rotation.T @ placement.rotation)
        else:
            rot = length * _wrap(pin.rpy.matrixToRpy(placement.rotation) - self.rpy)
        return np.concatenate([placement.translation - self.xyz, rot])

    def jacobian(self, placement: pin.SE3, local_jacobian: np.ndarray,
                 length: float) -> np.ndarray:
        """Shape (6, nv): ``∂d/∂v``, the Jacobian of :meth:`error`.

        From the platform's LOCAL frame Jacobian ``local_jacobian`` (Pinocchio's linear-first
        ``(v ; ω)``, shape (6, nv)).
        """
        rot = placement.rotation
        pos = rot @ local_jacobian[:3]
        if self.rotvec:
            ang = pin.Jlog3(self.se3.rotation.T @ rot) @ local_jacobian[3:]
        else:
            rpy = pin.rpy.matrixToRpy(rot)
            ang = pin.rpy.computeRpyJacobianInverse(rpy, pin.LOCAL) @ local_jacobian[3:]
        return np.vstack([pos, length * ang])


def free_coordinates(tangent: np.ndarray, previous: Sequence[int] | None = None
                     ) -> tuple[int, ...]:
    """The free pose coordinates of a platform whose motion spans ``tangent``'s columns.

    Args:
        tangent: shape (6, k), platform velocities in pose coordinates (``∂d/∂u`` on the
            closure's null space).
        previous: the free coordinates chosen at a nearby configuration. They are kept while
            they still parametrise the motion (the smallest singular value of their rows of the
            orthonormal tangent basis at least 0.1, checked through the Frobenius norm of the
            inverse), and also when the rank dropped (near a singularity), so that they do not
            flicker along a path.

    Returns:
        Indices into the six coordinates, increasing: as many as the rank of ``tangent``
        (singular values above :data:`RANK_TOL` times the largest), chosen greedily, the
        coordinate whose row of the orthonormal tangent basis is longest (after removing the
        chosen ones) first.
    """
    return free_chart(tangent, previous)[0]


def tangent_basis(tangent: np.ndarray) -> np.ndarray:
    """Shape (6, r): an orthonormal basis of ``tangent``'s column space (rank at RANK_TOL)."""
    w, vecs = np.linalg.eigh(tangent @ tangent.T)  # ascending
    top = float(w[-1]) if w.size else 0.0
    rank = int(np.sum(w > RANK_TOL ** 2 * top)) if top > 0.0 else 0
    return vecs[:, w.size - rank:]


def independent(tangent: np.ndarray, coordinates: Sequence[int]) -> bool:
    """True when the platform moves in ``coordinates`` independently (they are free ones).

    Their rows of the orthonormal tangent basis have a smallest singular value of at least
    :data:`INDEPENDENT`: the motion can be driven in them (locally parametrised by them), so
    giving their values leaves the other coordinates to follow. The test is unit-free
    (pose coordinates are lengths, angles times ``L``) and does not depend on the basis.
    """
    idx = list(coordinates)
    basis = tangent_basis(tangent)
    if len(idx) > basis.shape[1]:
        return False
    if not idx:
        return True
    return float(np.linalg.svd(basis[idx], compute_uv=False)[-1]) >= INDEPENDENT


def complete_chart(tangent: np.ndarray, forced: Sequence[int]) -> tuple[int, ...]:
    """The free coordinates of ``tangent`` that contain ``forced`` (greedy pivoting after them).

    ``forced`` (independent, :func:`independent`) are taken first, then the greedy choice of
    :func:`free_coordinates` among the others, up to the rank. Increasing indices.
    """
    basis = tangent_basis(tangent)
    lev = basis @ basis.T
    chosen: list[int] = []
    for _ in range(basis.shape[1]):
        diag = lev.diagonal().copy()
        diag[chosen] = -1.0
        todo = [i for i in forced if i not in chosen]
        i = todo[0] if todo else int(np.argmax(diag))
        if lev[i, i] <= 0.0:
            break
        chosen.append(i)
        col = lev[:, i] / np.sqrt(lev[i, i])
        lev = lev - np.outer(col, col)
    return tuple(sorted(chosen))


def free_chart(tangent: np.ndarray, previous: Sequence[int] | None = None, mu: float = 0.0,
               driven: Sequence[int] | None = None) -> tuple[tuple[int, ...], np.ndarray]:
    """:func:`free_coordinates` and the damped pseudo-inverse of their rows of ``tangent``.

    The orthonormal tangent basis comes from the eigenvectors of ``T Tᵀ`` (6 × 6: cheaper
    than a singular value decomposition of ``T``). With ``driven`` (a named pose's given
    coordinates) the coordinates are those, whatever the tangent.

    Returns:
        ``(free, pinv)``: ``pinv = T_Fᵀ (T_F T_Fᵀ + δ I)⁻¹``, shape (k, len(free)), with
        ``δ = mu`` times the mean squared singular value of ``T_F`` (at least ``mu``).
    """
    k = tangent.shape[1]
    gram = tangent @ tangent.T
    free: tuple[int, ...] | None = None
    if driven is not None:
        free = tuple(driven)
    else:
        w, vecs = np.linalg.eigh(gram)  # ascending
        top = float(w[-1]) if w.size else 0.0
        rank = int(np.sum(w > RANK_TOL ** 2 * top)) if top > 0.0 else 0
        basis = vecs[:, w.size - rank:]
    if previous is not None and free is None:
        prev = tuple(previous)
        if len(prev) > rank:
            free = prev
        elif len(prev) == rank and (rank == 0 or np.linalg.norm(
                np.linalg.inv(basis[list(prev)])) <= 10.0):
            free = prev
    if free is None:  # greedy = pivoted Cholesky of the leverage matrix B Bᵀ
        lev = basis @ basis.T
        chosen: list[int] = []
        for _ in range(rank):
            diag = lev.diagonal().copy()
            diag[chosen] = -1.0
            i = int(np.argmax(diag))
            chosen.append(i)
            col = lev[:, i] / np.sqrt(lev[i, i])
            lev = lev - np.outer(col, col)
        free = tuple(sorted(chosen))
    if not free:
        return free, np.zeros((k, 0))
    idx = list(free)
    sub = gram[idx][:, idx]
    damp = mu * max(1.0, float(np.trace(sub)) / len(idx))
    return free, np.linalg.solve(sub + damp * np.eye(len(idx)), tangent[idx]).T


def _join(words: Sequence[str]) -> str:
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def deviation_message(names: Sequence[str], d: np.ndarray, free: Sequence[int],
                      length: float, limit: float, nearest: bool = False) -> str:
    """One line: which pose coordinates cannot be reached, by how much, and what moves.

    Args:
        names: the six coordinate names.
        d: shape (6,), the pose coordinates at the best configuration (angles times ``length``).
        free: the free coordinates (:func:`free_coordinates`).
        length: the characteristic length.
        limit: the acceptance threshold relative to ``length`` (``limit × length`` for a
            position, ``limit`` rad for an angle).
        nearest: ``d`` is at the nearest reachable pose in the least-squares sense (the free
            coordinates too could not be met): every coordinate that is off is named.
    """
    candidates = list(range(6)) if nearest else [i for i in range(6) if i not in free]
    worst = max((abs(d[i]) for i in candidates), default=0.0)
    off = [i for i in candidates if abs(d[i]) >= 0.1 * worst] or [int(np.argmax(np.abs(d)))]
    vals = [f"{abs(d[i]):.3g}" if i < 3 else f"{abs(d[i]) / length:.3g} rad" for i in off]
    verb = "is" if len(off) == 1 else "are"
    where = "out of the platform's reach" if nearest else "off the platform's motion"
    moves = (f"the platform moves in {', '.join(names[i] for i in free)} here" if free
             else "the platform does not move here")
    if free and not nearest:  # a named pose of those would let the others follow
        moves += (f" (name only {', '.join(names[i] for i in free)} and the others follow the"
                  " motion)")
    limits = ([f"{limit:g} L = {limit * length:.3g}"] if any(i < 3 for i in off) else []) + (
        [f"{limit:g} rad"] if any(i >= 3 for i in off) else [])  # an angle's limit in rad
    return (f"{_join([names[i] for i in off])} {verb} {where} by {_join(vals)}"
            f" (limit {_join(limits)}); {moves}")
