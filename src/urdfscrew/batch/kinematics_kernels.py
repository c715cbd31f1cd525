"""The compiled gather: screw rows and decision centres of N configurations in one loop.

The NumPy gather of :class:`~urdfscrew.batch.plan.BatchPlan` steps joint by joint over the whole
batch (:mod:`urdfscrew.mechanism.batched_kinematics`,
:func:`urdfscrew.mechanism.loop_joints.screw_rows`, the anchors,
:func:`urdfscrew.screws.decision_frame.decision_centres`,
:func:`urdfscrew.screws.systems.normalise_rows`); each step is a few NumPy calls on (N, 3, 3)
stacks, and their number, not the arithmetic, sets its cost. Here one compiled loop (numba, cached
on disk) walks the configurations and does the same arithmetic for each, in scratch arrays of a few
hundred numbers (:mod:`urdfscrew.batch.kinematics_kernels_numba`, imported only when they run):

1. forward kinematics, Pinocchio's ``oMi[j] = oMi[parent] · jointPlacement[j] · M_j(q_j)``,
   the rotation by Rodrigues' ``r0 + sin q (r0 K) + (1 − cos q)(r0 K²)`` as in
   :class:`~urdfscrew.mechanism.batched_kinematics.BatchedKinematics`;
2. the screw rows in ray coordinates ``(ω ; v_O)``: a revolute tree joint ``(w ; p × w)``, a
   prismatic one ``(0 ; w)`` (``w = R a``); a loop joint's rows as
   :func:`urdfscrew.mechanism.loop_joints.row_table` describes them, through its frame F1;
3. the anchor: the mean of the mechanism's fixed points (else the base frame's origin), each
   ``oMi[joint] · lever`` (:meth:`urdfscrew.Mechanism.fixed_point_levers`);
4. the decision centre, by the rule of :func:`~urdfscrew.screws.decision_frame.decision_centres`:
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

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from ..closure import continuation_kernels as ck
from ..mechanism.loop_joints import row_table
from ..screws import rank_decisions as rd
from ..screws.decision_frame import DEGENERATE

_kernels: dict = {"fns": None, "tried": False}


class GatherTables(NamedTuple):
    """The fixed structure of a gather as flat arrays (one mechanism, any configurations).

    Attributes:
        parent, prismatic, idx_q, axis, r0, p0, r0k, r0k2, r0a: the joint tables of
            :attr:`urdfscrew.mechanism.batched_kinematics.BatchedKinematics.tables`, (nj, ...).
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
        joint_tables: :attr:`~urdfscrew.mechanism.batched_kinematics.BatchedKinematics.tables`.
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


def spherical_blocks(mech, loop_starts) -> tuple[np.ndarray, np.ndarray]:
    """(first rows, row counts), int arrays: the spherical loop joints' blocks of rows."""
    blocks = [(start, len(row_table(lj))) for lj, start in
              zip(mech.loop_joints, loop_starts, strict=True) if lj.type == "spherical"]
    return (np.array([b for b, _ in blocks], np.int64),
            np.array([d for _, d in blocks], np.int64))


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

    The rule of the SVDs (:func:`urdfscrew.screws.rank_decisions.compiled_for`: below the minimum
    batch numba is never imported), and the kernels must compile.
    """
    return rd.compiled_for(n) and available()


def available() -> bool:
    """True when the compiled kernels can run (numba importable and compiling)."""
    return _get() is not None


#: About how long numba takes to compile every kernel on a first use (s, on 2 shared cores):
#: the small SVDs, the gather and the continuation (measured by ``benchmarks/sweep.py
#: --first-use``).
COMPILE_SECONDS = 60.0


def compile_pending() -> bool:
    """True when a compiled kernel is not in numba's on-disk cache: its first use compiles it.

    False when every kernel will load from the cache, or none will run (numba missing, or
    ``URDFSCREW_KERNELS=numpy``). Imports numba and the kernels' modules, compiles nothing
    (:func:`urdfscrew.closure.continuation_kernels.numba_cached`).
    """
    if rd.environment_backend() == "numpy":
        return False
    try:
        from ..closure import continuation_kernels_numba as cn
        from ..linalg import small_svd_kernels as sk
        from . import kinematics_kernels_numba as kn
    except Exception:  # noqa: BLE001 - no numba: nothing compiles
        return False
    kernels = (sk.block_svd, kn.gather, kn.normalise, kn.orthonormalise, cn.strand)
    return any(ck.numba_cached(k) is False for k in kernels)


def prepare(notice: Callable[[float], None] | None = None, transmission: bool = False) -> bool:
    """Load every compiled kernel now, compiling those not cached, before the work uses them.

    The hook for "no silent compile": the library never prints, so a caller that wants to say
    why the first run waits passes ``notice``, called with :data:`COMPILE_SECONDS` before
    anything compiles (only when :func:`compile_pending`); the CLI writes it on stderr. With
    ``transmission`` also the transmission series' kernels
    (:mod:`urdfscrew.batch.transmission_kernels`, their seconds added when they compile).

    Returns:
        True when the compiled kernels run (else NumPy and the reference continuation do).
    """
    from . import transmission_kernels as tk

    pending = compile_pending()
    extra = transmission and tk.compile_pending()
    if notice is not None and (pending or extra):
        notice((COMPILE_SECONDS if pending else 0.0) + (tk.COMPILE_SECONDS if extra else 0.0))
    if rd.backend() != "compiled":
        return False
    if transmission:
        tk.available()
    return available() and ck.available()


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
            from . import kinematics_kernels_numba as kn

            fns = {"gather": kn.gather, "normalise": kn.normalise,
                   "orthonormalise": kn.orthonormalise}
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
