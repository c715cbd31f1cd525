"""The compiled gather: screw rows and decision centres of N configurations in one loop.

The NumPy gather of :class:`~urdfscrew.batch.BatchPlan` steps joint by joint over the whole
batch (:mod:`urdfscrew.batched_kinematics`, :func:`urdfscrew.loop_joints.screw_rows`, the anchors,
:func:`urdfscrew.decision_frame.decision_centres`, :func:`urdfscrew.screw_systems.normalise_rows`);
each step is a few NumPy calls on (N, 3, 3) stacks, and their number, not the arithmetic, sets
its cost. Here one compiled loop (numba, cached on disk) walks the configurations and does the
same arithmetic for each, in scratch arrays of a few hundred numbers:

1. forward kinematics, Pinocchio's ``oMi[j] = oMi[parent] · jointPlacement[j] · M_j(q_j)``,
   the rotation by Rodrigues' ``r0 + sin q (r0 K) + (1 − cos q)(r0 K²)`` as in
   :class:`~urdfscrew.batched_kinematics.BatchedKinematics`;
2. the screw rows in ray coordinates ``(ω ; v_O)``: a revolute tree joint ``(w ; p × w)``, a
   prismatic one ``(0 ; w)`` (``w = R a``); a loop joint's rows as
   :func:`urdfscrew.loop_joints.row_table` describes them, through its frame F1;
3. the anchor: the mean of the mechanism's fixed points (else the base frame's origin), each
   ``oMi[joint] · lever`` (:meth:`urdfscrew.Mechanism.fixed_point_levers`);
4. the decision centre, by the rule of :func:`~urdfscrew.decision_frame.decision_centres`:
   ``a = Σ_lines (I − u uᵀ)``, ``b = Σ_lines (I − u uᵀ) f``, ``c = anchor + a⁺ (b − a anchor)``
   with the eigenvalues of ``a`` below ``DEGENERATE`` × the largest dropped. The 3 × 3
   symmetric eigenproblem is solved by cyclic Jacobi rotations to round-off (backward stable,
   as LAPACK's ``syevd`` behind :func:`numpy.linalg.eigh`).

Two smaller kernels normalise rows (``(s ; (s0 − c × s)/L)``) and orthonormalise blocks of rows
by modified Gram–Schmidt (:func:`orthonormal_rows` is its NumPy reference, the same operations
in the same order).

Which path runs: :func:`wanted` is True for batches of at least
``rank_decisions``' minimum batch on the compiled backend (checked in that order, so a single
configuration never imports numba) when numba imports and compiles (:func:`available`); else
the NumPy path, never a different answer (``tests/test_kinematics_kernels.py`` compares the two
to 1e-12 on every bundled model with a platform).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import rank_decisions as rd
from .decision_frame import DEGENERATE
from .loop_joints import FRAME1, WORLD, row_table

_kernels: dict = {"fns": None, "tried": False}

_JACOBI_SWEEPS = 30  # cyclic Jacobi on 3 × 3 converges in 3-5 sweeps (quadratically)


class GatherTables(NamedTuple):
    """The fixed structure of a gather as flat arrays (one mechanism, any configurations).

    Attributes:
        parent, prismatic, idx_q, axis, r0, p0, r0k, r0k2, r0a: the joint tables of
            :attr:`urdfscrew.batched_kinematics.BatchedKinematics.tables`, (nj, ...).
        frame_joint: (nf, 2) parent joints of each loop joint's frames F1, F2.
        frame_rot: (nf, 2, 3, 3) their rotations in those joints' frames.
        frame_pos: (nf, 3) F1's origin in its joint's frame.
        loop_row: (m,) the row of each loop-joint freedom; ``loop_frame`` (m,) its loop joint;
            ``loop_line`` (m,) line (True) or couple; ``loop_source`` (m,) the frame its
            direction is given in (``loop_joints.WORLD``, ``FRAME1``, ``FRAME2``);
            ``loop_dir`` (m, 3) that direction.
        anchor_joint: (a,) joints of the anchor points; ``anchor_point`` (a, 3) the points in
            their frames (the anchor is their mean).
        n_rows: rows per configuration (the tree joints first, row ``i`` is joint ``i + 1``).
    """

    parent: np.ndarray
    prismatic: np.ndarray
    idx_q: np.ndarray
    axis: np.ndarray
    r0: np.ndarray
    p0: np.ndarray
    r0k: np.ndarray
    r0k2: np.ndarray
    r0a: np.ndarray
    frame_joint: np.ndarray
    frame_rot: np.ndarray
    frame_pos: np.ndarray
    loop_row: np.ndarray
    loop_frame: np.ndarray
    loop_line: np.ndarray
    loop_source: np.ndarray
    loop_dir: np.ndarray
    anchor_joint: np.ndarray
    anchor_point: np.ndarray
    n_rows: int


def gather_tables(mech, joint_tables: dict[str, np.ndarray], frames, loop_starts, n_rows: int
                  ) -> GatherTables:
    """The :class:`GatherTables` of a mechanism whose joints the batched kinematics supports.

    Args:
        mech: the :class:`~urdfscrew.Mechanism`.
        joint_tables: :attr:`~urdfscrew.batched_kinematics.BatchedKinematics.tables`.
        frames: per loop joint, its Pinocchio frame ids (F1, F2).
        loop_starts: per loop joint, its first row.
        n_rows: rows per configuration.
    """
    model = mech.model
    nf = len(frames)
    frame_joint = np.zeros((nf, 2), np.int64)
    frame_rot = np.zeros((nf, 2, 3, 3))
    frame_pos = np.zeros((nf, 3))
    for k, pair in enumerate(frames):
        for side, fid in enumerate(pair):
            f = model.frames[fid]
            frame_joint[k, side] = int(f.parentJoint)
            frame_rot[k, side] = np.asarray(f.placement.rotation)
        frame_pos[k] = np.asarray(model.frames[pair[0]].placement.translation)
    loop = [(start + m, k, line, src, d)
            for k, (lj, start) in enumerate(zip(mech.loop_joints, loop_starts, strict=True))
            for m, (line, src, d) in enumerate(row_table(lj))]
    levers, base = mech.fixed_point_levers()
    points = levers or [base]
    return GatherTables(
        *(np.ascontiguousarray(joint_tables[k]) for k in
          ("parent", "prismatic", "idx_q", "axis", "r0", "p0", "r0k", "r0k2", "r0a")),
        frame_joint, frame_rot, frame_pos,
        np.array([r[0] for r in loop], np.int64), np.array([r[1] for r in loop], np.int64),
        np.array([r[2] for r in loop], np.bool_), np.array([r[3] for r in loop], np.int64),
        np.array([r[4] for r in loop], float).reshape(-1, 3),
        np.array([j for j, _ in points], np.int64),
        np.array([p for _, p in points], float).reshape(-1, 3), int(n_rows))


def orthonormal_rows(rows: np.ndarray) -> np.ndarray:
    """Modified Gram–Schmidt on rows (N, d, 6): orthonormal rows (N, d, 6) of the same span.

    For full-rank rows whose Gram matrix is well conditioned (``BatchPlan.joint_bases`` uses
    it on spherical loop joints, whose Gram matrix ``I + |m|² I − m mᵀ`` has eigenvalues 1 and
    ``1 + |m|²``). The NumPy reference of the compiled :func:`orthonormalise`.
    """
    out = np.array(rows, dtype=float)
    d = out.shape[1]
    for i in range(d):
        for j in range(i):
            out[:, i] -= np.einsum("nk,nk->n", out[:, j], out[:, i])[:, None] * out[:, j]
        out[:, i] /= np.sqrt(np.einsum("nk,nk->n", out[:, i], out[:, i]))[:, None]
    return out


def wanted(n: int) -> bool:
    """True when a batch of ``n`` configurations should use the compiled kernels.

    The batch size is checked first: below ``rank_decisions``' minimum batch, numba is never
    imported.
    """
    return n >= rd._state["min_batch"] and rd.backend() == "compiled" and available()


def available() -> bool:
    """True when the compiled kernels can run (numba importable and compiling)."""
    return _get() is not None


def gather(tables: GatherTables, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World screw rows (N, n_rows, 6) and decision centres (N, 3) at ``qs`` (N, nq).

    Raises:
        RuntimeError: when the kernels are not :func:`available`.
    """
    fns = _require()
    return fns["gather"](np.ascontiguousarray(qs, dtype=float), *tables[:-1], tables.n_rows,
                         DEGENERATE)


def normalise(rows: np.ndarray, centres: np.ndarray, length: float) -> np.ndarray:
    """``(s ; (s0 − c × s)/L)`` of rows (N, k, 6) with centres (N, 3) (not unit)."""
    return _require()["normalise"](np.ascontiguousarray(rows, dtype=float),
                                   np.ascontiguousarray(centres, dtype=float), float(length))


def orthonormalise(rows: np.ndarray, starts: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """A copy of rows (N, k, 6) with the blocks ``[start, start + size)`` made orthonormal.

    Modified Gram–Schmidt, as :func:`orthonormal_rows`.
    """
    return _require()["orthonormalise"](np.ascontiguousarray(rows, dtype=float),
                                        np.asarray(starts, np.int64),
                                        np.asarray(sizes, np.int64))


def _require():
    fns = _get()
    if fns is None:
        raise RuntimeError("the compiled gather needs numba; use the numpy backend")
    return fns


def _get():
    if not _kernels["tried"]:
        _kernels["tried"] = True
        try:
            fns = _build()
            # compile (or load the cache) now, on a one-joint chain, not mid-analysis
            one = GatherTables(np.zeros(2, np.int64), np.zeros(2, np.bool_),
                               np.zeros(2, np.int64), np.eye(3)[:2], np.zeros((2, 3, 3)),
                               np.zeros((2, 3)), np.zeros((2, 3, 3)), np.zeros((2, 3, 3)),
                               np.zeros((2, 3)), np.zeros((0, 2), np.int64),
                               np.zeros((0, 2, 3, 3)), np.zeros((0, 3)),
                               np.zeros(0, np.int64), np.zeros(0, np.int64),
                               np.zeros(0, np.bool_), np.zeros(0, np.int64), np.zeros((0, 3)),
                               np.zeros(1, np.int64), np.zeros((1, 3)), 1)
            rows, centres = fns["gather"](np.zeros((1, 1)), *one[:-1], 1, DEGENERATE)
            fns["orthonormalise"](fns["normalise"](rows, centres, 1.0),
                                  np.zeros(1, np.int64), np.ones(1, np.int64))
            _kernels["fns"] = fns
        except Exception:  # noqa: BLE001 - any failure of numba means: use NumPy
            _kernels["fns"] = None
    return _kernels["fns"]


def _build():  # noqa: C901 - the kernels, compiled together
    import numba

    # Helpers take whole arrays and indices: a slice would be a new array object per call,
    # whose reference counting costs more than the arithmetic.
    jit = numba.njit(cache=True, error_model="numpy", nogil=True)
    inline = numba.njit(cache=True, error_model="numpy", nogil=True, inline="always")

    @inline
    def matmul3(a, ia, b, ib, out, io):  # pragma: no cover - compiled; out[io] = a[ia] b[ib]
        for r in range(3):
            for c in range(3):
                out[io, r, c] = (a[ia, r, 0] * b[ib, 0, c] + a[ia, r, 1] * b[ib, 1, c]
                                 + a[ia, r, 2] * b[ib, 2, c])

    @inline
    def matvec3(a, ia, v, iv, out, io):  # pragma: no cover - compiled; out[io] = a[ia] v[iv]
        for r in range(3):
            out[io, r] = a[ia, r, 0] * v[iv, 0] + a[ia, r, 1] * v[iv, 1] + a[ia, r, 2] * v[iv, 2]

    @inline
    def put_row(rows, i, r, is_line, d, idx, p, ip):  # pragma: no cover - compiled
        """rows[i, r] = the line (d ; p × d) through p[ip], or the couple (0 ; d), d = d[idx]."""
        d0, d1, d2 = d[idx, 0], d[idx, 1], d[idx, 2]
        if is_line:
            rows[i, r, 0], rows[i, r, 1], rows[i, r, 2] = d0, d1, d2
            rows[i, r, 3] = p[ip, 1] * d2 - p[ip, 2] * d1
            rows[i, r, 4] = p[ip, 2] * d0 - p[ip, 0] * d2
            rows[i, r, 5] = p[ip, 0] * d1 - p[ip, 1] * d0
        else:
            rows[i, r, 0] = rows[i, r, 1] = rows[i, r, 2] = 0.0
            rows[i, r, 3], rows[i, r, 4], rows[i, r, 5] = d0, d1, d2

    @inline
    def eigh3(m, w, v):  # pragma: no cover - compiled; m (3, 3) -> v diag(w) vᵀ, m destroyed
        for r in range(3):
            for c in range(3):
                v[r, c] = 1.0 if r == c else 0.0
        for _ in range(_JACOBI_SWEEPS):  # cyclic Jacobi rotations
            rotated = False
            for p in range(2):
                for q in range(p + 1, 3):
                    apq = m[p, q]
                    # below this the off-diagonal entry is round-off of the diagonal ones
                    if abs(apq) <= 1e-18 * (abs(m[p, p]) + abs(m[q, q])):
                        continue
                    rotated = True
                    theta = (m[q, q] - m[p, p]) / (2.0 * apq)
                    t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                    if theta < 0.0:
                        t = -t
                    c = 1.0 / np.sqrt(t * t + 1.0)
                    s = t * c
                    for k in range(3):  # m <- Gᵀ m G, v <- v G
                        x, y = m[k, p], m[k, q]
                        m[k, p], m[k, q] = c * x - s * y, s * x + c * y
                    for k in range(3):
                        x, y = m[p, k], m[q, k]
                        m[p, k], m[q, k] = c * x - s * y, s * x + c * y
                    for k in range(3):
                        x, y = v[k, p], v[k, q]
                        v[k, p], v[k, q] = c * x - s * y, s * x + c * y
                    m[p, q] = m[q, p] = 0.0  # what the rotation annihilates (round-off)
            if not rotated:
                break
        for k in range(3):
            w[k] = m[k, k]

    @inline
    def centre(rows, i, anchor, degenerate, out, a, m, v, w):  # pragma: no cover - compiled
        """out[i] = the decision centre of rows[i] with anchor (3,) (decision_centres)."""
        bx = by = bz = 0.0
        for r in range(3):
            for c in range(3):
                a[r, c] = 0.0
        lines = 0
        for r in range(rows.shape[1]):
            s0, s1, s2 = rows[i, r, 0], rows[i, r, 1], rows[i, r, 2]
            m0, m1, m2 = rows[i, r, 3], rows[i, r, 4], rows[i, r, 5]
            ns2 = s0 * s0 + s1 * s1 + s2 * s2
            nm2 = m0 * m0 + m1 * m1 + m2 * m2
            if not (ns2 > 1e-24 * nm2 and ns2 > 0.0):
                continue  # a couple (or zero): not a line
            lines += 1
            inv = 1.0 / np.sqrt(ns2)
            inv2 = inv * inv
            u0, u1, u2 = s0 * inv, s1 * inv, s2 * inv
            f0 = (s1 * m2 - s2 * m1) * inv2
            f1 = (s2 * m0 - s0 * m2) * inv2
            f2 = (s0 * m1 - s1 * m0) * inv2
            uf = u0 * f0 + u1 * f1 + u2 * f2
            bx += f0 - u0 * uf
            by += f1 - u1 * uf
            bz += f2 - u2 * uf
            a[0, 0] -= u0 * u0
            a[0, 1] -= u0 * u1
            a[0, 2] -= u0 * u2
            a[1, 1] -= u1 * u1
            a[1, 2] -= u1 * u2
            a[2, 2] -= u2 * u2
        for r in range(3):
            a[r, r] += lines
        a[1, 0], a[2, 0], a[2, 1] = a[0, 1], a[0, 2], a[1, 2]
        rhs0 = bx - (a[0, 0] * anchor[0] + a[0, 1] * anchor[1] + a[0, 2] * anchor[2])
        rhs1 = by - (a[1, 0] * anchor[0] + a[1, 1] * anchor[1] + a[1, 2] * anchor[2])
        rhs2 = bz - (a[2, 0] * anchor[0] + a[2, 1] * anchor[1] + a[2, 2] * anchor[2])
        for r in range(3):
            for c in range(3):
                m[r, c] = a[r, c]
        eigh3(m, w, v)
        top = max(w[0], max(w[1], w[2]))
        for c in range(3):
            out[i, c] = anchor[c]
        for k in range(3):
            if w[k] > degenerate * top and top > 0.0:
                coef = (v[0, k] * rhs0 + v[1, k] * rhs1 + v[2, k] * rhs2) / w[k]
                for c in range(3):
                    out[i, c] += v[c, k] * coef

    @jit
    def gather(qs, parent, prismatic, idx_q, axis, r0, p0, r0k, r0k2, r0a, frame_joint,
               frame_rot, frame_pos, loop_row, loop_frame, loop_line, loop_source, loop_dir,
               anchor_joint, anchor_point, n_rows, degenerate):  # pragma: no cover - compiled
        n = qs.shape[0]
        nj = parent.shape[0]
        nf = frame_joint.shape[0]
        na = anchor_joint.shape[0]
        rows = np.zeros((n, n_rows, 6))
        centres = np.empty((n, 3))
        frot = frame_rot.reshape(2 * nf, 3, 3)  # F1 of loop k at 2k, F2 at 2k + 1
        rot = np.zeros((nj, 3, 3))
        pos = np.zeros((nj, 3))
        for k in range(3):
            rot[0, k, k] = 1.0
        local = np.empty((1, 3, 3))
        tmp = np.empty((2, 3))  # tmp[0]: a lever arm, tmp[1]: a direction
        r12 = np.empty((2 * nf, 3, 3))  # world rotations of F1 (2k) and F2 (2k + 1)
        p1 = np.empty((nf, 3))
        anchor = np.empty(3)
        a = np.empty((3, 3))
        m = np.empty((3, 3))
        v = np.empty((3, 3))
        w = np.empty(3)
        for i in range(n):
            for j in range(1, nj):
                pj = parent[j]
                matvec3(rot, pj, p0, j, tmp, 0)
                q = qs[i, idx_q[j]]
                if prismatic[j]:
                    matmul3(rot, pj, r0, j, rot, j)
                    matvec3(rot, pj, r0a, j, tmp, 1)
                    for c in range(3):
                        pos[j, c] = pos[pj, c] + tmp[0, c] + tmp[1, c] * q
                else:
                    sq, cq = np.sin(q), 1.0 - np.cos(q)
                    for r in range(3):
                        for c in range(3):
                            local[0, r, c] = r0[j, r, c] + sq * r0k[j, r, c] + cq * r0k2[j, r, c]
                    matmul3(rot, pj, local, 0, rot, j)
                    for c in range(3):
                        pos[j, c] = pos[pj, c] + tmp[0, c]
                matvec3(rot, j, axis, j, tmp, 1)  # the axis is fixed under the joint's motion
                put_row(rows, i, j - 1, not prismatic[j], tmp, 1, pos, j)
            for k in range(nf):
                j1 = frame_joint[k, 0]
                matmul3(rot, j1, frot, 2 * k, r12, 2 * k)
                matmul3(rot, frame_joint[k, 1], frot, 2 * k + 1, r12, 2 * k + 1)
                matvec3(rot, j1, frame_pos, k, tmp, 0)
                for c in range(3):
                    p1[k, c] = pos[j1, c] + tmp[0, c]
            for e in range(loop_row.shape[0]):
                k = loop_frame[e]
                if loop_source[e] == WORLD:
                    put_row(rows, i, loop_row[e], loop_line[e], loop_dir, e, p1, k)
                else:
                    side = 2 * k if loop_source[e] == FRAME1 else 2 * k + 1
                    matvec3(r12, side, loop_dir, e, tmp, 1)
                    put_row(rows, i, loop_row[e], loop_line[e], tmp, 1, p1, k)
            for c in range(3):
                anchor[c] = 0.0
            for e in range(na):
                ja = anchor_joint[e]
                matvec3(rot, ja, anchor_point, e, tmp, 0)
                for c in range(3):
                    anchor[c] += pos[ja, c] + tmp[0, c]
            for c in range(3):
                anchor[c] /= na
            centre(rows, i, anchor, degenerate, centres, a, m, v, w)
        return rows, centres

    @jit
    def normalise(rows, centres, length):  # pragma: no cover - compiled
        n, k = rows.shape[0], rows.shape[1]
        out = np.empty((n, k, 6))
        for i in range(n):
            c0, c1, c2 = centres[i, 0], centres[i, 1], centres[i, 2]
            for r in range(k):
                s0, s1, s2 = rows[i, r, 0], rows[i, r, 1], rows[i, r, 2]
                out[i, r, 0], out[i, r, 1], out[i, r, 2] = s0, s1, s2
                out[i, r, 3] = (rows[i, r, 3] - (c1 * s2 - c2 * s1)) / length
                out[i, r, 4] = (rows[i, r, 4] - (c2 * s0 - c0 * s2)) / length
                out[i, r, 5] = (rows[i, r, 5] - (c0 * s1 - c1 * s0)) / length
        return out

    @jit
    def orthonormalise(rows, starts, sizes):  # pragma: no cover - compiled
        out = rows.copy()
        for i in range(out.shape[0]):
            for b in range(starts.shape[0]):
                s0 = starts[b]
                for r in range(s0, s0 + sizes[b]):
                    for p in range(s0, r):  # modified Gram–Schmidt: against each earlier row
                        dot = 0.0
                        for c in range(6):
                            dot += out[i, p, c] * out[i, r, c]
                        for c in range(6):
                            out[i, r, c] -= dot * out[i, p, c]
                    nrm = 0.0
                    for c in range(6):
                        nrm += out[i, r, c] * out[i, r, c]
                    nrm = np.sqrt(nrm)
                    for c in range(6):
                        out[i, r, c] /= nrm
        return out

    return {"gather": gather, "normalise": normalise, "orthonormalise": orthonormalise}
