"""Loop joints: their closure residuals, the residuals' Jacobians, and their screws.

A loop joint holds a frame F1 fixed in ``link1`` and a frame F2 fixed in ``link2``. Let
``M = M1⁻¹ M2 = (R, p)`` be F2 seen from F1, ``w = log3(R)`` (rad) and ``a, b, c`` an orthonormal
triad with ``a`` the joint axis, all in F1 coordinates. The loop is closed when:

============  ==============================================  =========
type          residual                                         equations
============  ==============================================  =========
fixed         ``p``, ``w``                                      6
revolute      ``p``, ``b·w``, ``c·w``                           5
prismatic     ``b·p``, ``c·p``, ``w``                           5
cylindrical   ``b·p``, ``c·p``, ``b·w``, ``c·w``                4
universal     ``p``, ``a · R a2`` (a2: second axis, F2 frame)   4
spherical     ``p``                                             3
planar        ``a·p``, ``b·w``, ``c·w``                         3
============  ==============================================  =========

``b·w = c·w = 0`` holds exactly when the relative rotation is about ``a`` (angles below π).
Angular rows are multiplied by the mechanism's characteristic length ``L`` so that every row is a
length. Jacobians use Pinocchio's LOCAL frame Jacobians ``J1, J2`` (linear first, 6 × nv): the
velocity of F2 relative to F1, in F2, is ``ξ = J2 − Ad(M⁻¹) J1``; then ``ṗ = R ξ_v`` and
``ẇ = Jlog3(R) ξ_ω``.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from ..formats.mechanism_format import LoopJointSpec
from ..screws.screw import Screw, cross
from .batched_kinematics import times_fixed

#: Number of closure equations per loop-joint type.
EQUATIONS = {"fixed": 6, "revolute": 5, "continuous": 5, "prismatic": 5, "cylindrical": 4,
             "universal": 4, "spherical": 3, "planar": 3}


def loop_cut_hint(reader: str, joint: str) -> str:
    """How to make the loop joint ``joint`` a tree joint (to actuate it), for a file's reader."""
    if reader == "sdf":
        return ("an SDF file's loop joints are those its spanning tree, grown depth first from"
                f" the base in file order, leaves over: write '{joint}' before the other joints"
                " of its loop to actuate it")
    return "to actuate it, close the loop at another of its joints instead"


def triad(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An orthonormal ``(a, b, c)`` with ``a`` along ``axis`` (shape (3,) each)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    helper = np.eye(3)[int(np.argmin(np.abs(a)))]
    b = np.cross(a, helper)
    b /= np.linalg.norm(b)
    return a, b, np.cross(a, b)


def placement(xyz: Sequence[float], rpy: Sequence[float]) -> pin.SE3:
    """The SE3 of an URDF origin (``xyz`` in length units, ``rpy`` in radians)."""
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.asarray(xyz, dtype=float))


def residual(spec: LoopJointSpec, m1: pin.SE3, m2: pin.SE3, length: float) -> np.ndarray:
    """Closure residual (length units), shape (EQUATIONS[type],).

    Args:
        spec: the loop joint.
        m1, m2: world placements of F1 and F2.
        length: characteristic length multiplying angular rows.
    """
    return _residual_and_jacobian(spec, m1, m2, None, None, length)[0]


def residual_and_jacobian(spec: LoopJointSpec, m1: pin.SE3, m2: pin.SE3, j1: np.ndarray,
                          j2: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Closure residual and its Jacobian with respect to the joint velocities.

    Args:
        spec: the loop joint.
        m1, m2: world placements of F1 and F2.
        j1, j2: LOCAL frame Jacobians of F1 and F2, shape (6, nv), Pinocchio's ``(v ; ω)``.
        length: characteristic length multiplying angular rows.

    Returns:
        (r, J): shapes (m,) and (m, nv).
    """
    return _residual_and_jacobian(spec, m1, m2, j1, j2, length)


@functools.lru_cache(maxsize=256)
def _selection(jtype: str, axis: tuple[float, float, float] | None) -> np.ndarray:
    """Shape (m, 6): the rows of ``(p ; L w)`` that form the residual (universal: 3 of them)."""
    z3, i3 = np.zeros((3, 3)), np.eye(3)
    if jtype == "fixed":
        return np.eye(6)
    if jtype in ("spherical", "universal"):
        return np.hstack([i3, z3])
    a, b, c = triad(np.asarray(axis))
    bc = np.vstack([b, c])
    z2 = np.zeros((2, 3))
    blocks = {
        "revolute": [[i3, z3], [z2, bc]],
        "continuous": [[i3, z3], [z2, bc]],
        "prismatic": [[bc, z2], [z3, i3]],
        "cylindrical": [[bc, z2], [z2, bc]],
        "planar": [[a[None, :], np.zeros((1, 3))], [z2, bc]],
    }[jtype]
    return np.block(blocks)


def residual_selection(jtype: str, axis: Sequence[float] | None) -> np.ndarray:
    """Shape (m, 6): the rows of ``(p ; L w)`` that form a loop joint's residual.

    ``m`` is :data:`EQUATIONS` of the type, except universal (3: its fourth row ``L a·R a2`` is
    not a row of ``(p ; L w)``). A copy.
    """
    return _selection(jtype, None if axis is None else tuple(float(x) for x in axis)).copy()


def _residual_and_jacobian(spec, m1, m2, j1, j2, length):
    m = m1.inverse() * m2
    rot, p = m.rotation, m.translation
    if j1 is None and spec.type in ("spherical", "universal"):
        # the residual only: these select the translation rows (no rotation log needed)
        if spec.type == "spherical":
            return np.array(p), None
        a = triad(np.asarray(spec.axis))[0]
        return np.append(p, length * float(a @ rot @ np.asarray(spec.axis2))), None
    w = pin.log3(rot)
    sel = _selection(spec.type, spec.axis)
    r = sel @ np.concatenate([p, length * w])
    jac = None
    if j1 is not None:
        xi = j2 - m.inverse().action @ j1
        full = np.vstack([rot @ xi[:3], length * (pin.Jlog3(rot) @ xi[3:])])
        jac = sel @ full
    if spec.type == "universal":
        a = triad(np.asarray(spec.axis))[0]
        a2 = np.asarray(spec.axis2)
        r = np.append(r, length * float(a @ rot @ a2))
        if jac is not None:
            jac = np.vstack([jac, length * (np.cross(a2, rot.T @ a) @ xi[3:])])
    return r, jac


def dof_labels(spec: LoopJointSpec) -> list[str]:
    """Labels of the loop joint's freedoms, in the order of :func:`screw_rows`."""
    t = spec.type
    suffixes = {"fixed": [], "revolute": None, "continuous": None, "prismatic": None,
                "cylindrical": ["R", "P"], "universal": ["1", "2"], "spherical": ["x", "y", "z"],
                "planar": ["Tb", "Tc", "R"]}[t]
    if suffixes is None:
        return [spec.name]
    return [f"{spec.name}[{s}]" for s in suffixes]


#: Where a loop-joint screw's direction is given (:func:`row_table`): the world frame, F1, F2.
WORLD, FRAME1, FRAME2 = 0, 1, 2


@functools.lru_cache(maxsize=256)
def _row_table(jtype: str, axis: tuple[float, float, float] | None,
               axis2: tuple[float, float, float] | None
               ) -> tuple[tuple[bool, int, tuple[float, float, float]], ...]:
    if jtype == "fixed":
        return ()
    if jtype == "spherical":
        return tuple((True, WORLD, tuple(e)) for e in np.eye(3).tolist())
    a, b, c = (tuple(v.tolist()) for v in triad(np.asarray(axis)))
    table = {
        "revolute": [(True, FRAME1, a)],
        "continuous": [(True, FRAME1, a)],
        "prismatic": [(False, FRAME1, a)],
        "cylindrical": [(True, FRAME1, a), (False, FRAME1, a)],
        "universal": [(True, FRAME1, a), (True, FRAME2, None)],
        "planar": [(False, FRAME1, b), (False, FRAME1, c), (True, FRAME1, a)],
    }.get(jtype)
    if table is None:  # pragma: no cover - validated in description
        raise ValueError(jtype)
    return tuple((line, src, tuple(float(x) for x in axis2) if d is None else d)
                 for line, src, d in table)


def row_table(spec: LoopJointSpec) -> tuple[tuple[bool, int, tuple[float, float, float]], ...]:
    """How each of the loop joint's screws is made, in :func:`dof_labels` order.

    Returns:
        per freedom ``(is_line, frame, d)``: a line through F1's origin (``is_line``) or a
        couple, with direction ``R d`` where ``R`` is the rotation of ``frame`` (:data:`WORLD`:
        the identity, :data:`FRAME1`, :data:`FRAME2`) and ``d`` (3,) given in that frame. The
        one description of the loop-joint screws, for :func:`screw_rows` and the compiled
        gather (:mod:`urdfscrew.batch.kinematics_kernels`).
    """
    axis = None if spec.axis is None else tuple(float(x) for x in spec.axis)
    axis2 = None if spec.axis2 is None else tuple(float(x) for x in spec.axis2)
    return _row_table(spec.type, axis, axis2)


def screw_rows(spec: LoopJointSpec, r1: np.ndarray, p1: np.ndarray, r2: np.ndarray
               ) -> np.ndarray:
    """World-frame twists of link2 relative to link1 allowed by the (closed) loop joint.

    Args:
        spec: the loop joint.
        r1: shape (N, 3, 3), rotation of frame F1; p1: shape (N, 3), its origin (length units).
        r2: shape (N, 3, 3), rotation of frame F2 (universal only).

    Returns:
        shape (N, dofs, 6), ray coordinates, unit directions; in :func:`dof_labels` order
        (made as :func:`row_table` says).
    """
    n = p1.shape[0]
    table = row_table(spec)
    out = np.zeros((n, len(table), 6))
    for k, (is_line, frame, d) in enumerate(table):
        d = np.asarray(d, dtype=float)
        w = np.broadcast_to(d, (n, 3)) if frame == WORLD else times_fixed(
            r1 if frame == FRAME1 else r2, d)
        if is_line:
            out[:, k, :3] = w
            out[:, k, 3:] = cross(p1, w)
        else:
            out[:, k, 3:] = w
    return out


def loop_screw_rows(spec: LoopJointSpec, r1: np.ndarray, p1: np.ndarray, r2: np.ndarray
                    ) -> np.ndarray:
    """:func:`screw_rows` of one configuration: shape (dofs, 6), the same values bit for bit.

    Args:
        spec: the loop joint.
        r1: shape (3, 3), rotation of frame F1; p1: shape (3,), its origin; r2: shape (3, 3),
            rotation of frame F2.

    The directions are the same products (``R d`` by NumPy's matmul, as
    :func:`~urdfscrew.mechanism.batched_kinematics.times_fixed`), the moments the same
    differences of products as :func:`urdfscrew.screws.screw.cross`, in Python floats: one
    array is made, not one per operation.
    """
    table = row_table(spec)
    a0, a1, a2 = np.asarray(p1, dtype=float).reshape(3).tolist()
    rows = []
    for is_line, frame, d in table:
        if frame == WORLD:
            b0, b1, b2 = d
        else:
            b0, b1, b2 = ((r1 if frame == FRAME1 else r2) @ np.asarray(d, dtype=float)).tolist()
        if is_line:
            rows.append([b0, b1, b2, a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
        else:
            rows.append([0.0, 0.0, 0.0, b0, b1, b2])
    return np.array(rows, dtype=float).reshape(len(table), 6)


def joint_screws(spec: LoopJointSpec, m1: pin.SE3, m2: pin.SE3) -> list[tuple[str, Screw]]:
    """World-frame twists of link2 relative to link1 allowed by the (closed) loop joint.

    Returns:
        ``(label, screw)`` per freedom, e.g. ``("S2[x]", line(...))``; none for ``fixed``.
    """
    rows = screw_rows(spec, m1.rotation[None], m1.translation[None], m2.rotation[None])[0]
    return [(lab, Screw.from_vector(r)) for lab, r in zip(dof_labels(spec), rows, strict=True)]
