"""Which cells of a map hold a joint beyond its file's limits, said in a note.

A map follows the kinematics: its cells are assembled without the joint limits of the file
(:mod:`urdfscrew.mechanism.joint_limits`), as a sweep's samples are. A cell counted reachable
can then hold a joint the real mechanism cannot reach, and a user reading the map's
reachable set as the robot's would be misled without a word. :func:`limits_note` counts, per
joint, the reachable cells where it is beyond its limits (the rule of
:func:`~urdfscrew.mechanism.joint_limits.limit_masks`: a revolute angle is outside only when
no whole number of turns brings it inside) and the range of each axis over them, read chunk
by chunk (a ``.zarr`` map's arrays stay on disk).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np

from ..mechanism.joint_limits import limit_masks
from ..mechanism.mechanism import Mechanism
from ..screws.wording import counted
from .grids import Grid

#: The note's opening words (a note that starts so is about the cells: recomputed on a re-run).
LIMITS_NOTE_START = "joints beyond their file's limits at "
_LIMITS_RE = re.compile(re.escape(LIMITS_NOTE_START) + r"\d+ of \d+ reachable cells.*")


def is_limits_note(note: str) -> bool:
    """Whether ``note`` is a note of :func:`limits_note`."""
    return _LIMITS_RE.fullmatch(note) is not None


def limits_note(mech: Mechanism, grid: Grid, q: object, reachable: object,
                blocks: Sequence[tuple[slice, ...]]) -> str | None:
    """The note on the reachable cells with a joint beyond its limits, or None (there are none).

    Args:
        mech: the mechanism.
        grid: the map's grid (its axes name the note's ranges).
        q: the map's configurations, shape ``grid.shape + (nq,)`` (NumPy or zarr; NaN where
            not reachable).
        reachable: shape ``grid.shape``, bool.
        blocks: the grid's chunks (slices), read one at a time.

    Returns:
        e.g. ``"joints beyond their file's limits at 12 of 1600 reachable cells (limits are not
        imposed: the map follows the kinematics): R1 at 12 cells (x -0.3 to -0.2, y 0.1 to
        0.3)"``; the ranges are in the axes' units.
    """
    nq = mech.model.nq
    counts: dict[str, int] = {}
    lows: dict[str, np.ndarray] = {}
    highs: dict[str, np.ndarray] = {}
    any_cells = 0
    total = 0
    for blk in blocks:
        ok = np.asarray(reachable[blk], dtype=bool)
        total += int(ok.sum())
        if not ok.any():
            continue
        qs = np.asarray(q[blk], dtype=float).reshape(-1, nq)
        flat_ok = ok.reshape(-1)
        masks = limit_masks(mech, qs[flat_ok])
        if not masks:
            continue
        coords = _coordinates(grid, blk)[flat_ok]
        either = np.zeros(int(flat_ok.sum()), dtype=bool)
        for name, m in masks.items():
            either |= m
            counts[name] = counts.get(name, 0) + int(m.sum())
            lo, hi = coords[m].min(axis=0), coords[m].max(axis=0)
            lows[name] = np.minimum(lows.get(name, lo), lo)
            highs[name] = np.maximum(highs.get(name, hi), hi)
        any_cells += int(either.sum())
    if not counts:
        return None
    parts = []
    for name in counts:  # in the model's order (limit_masks')
        ranges = ", ".join(_range(a.name, lo, hi) for a, lo, hi
                           in zip(grid.axes, lows[name], highs[name], strict=True))
        parts.append(f"{name} at {counted(counts[name], 'cell')} ({ranges})")
    return (f"{LIMITS_NOTE_START}{any_cells} of {total} reachable cells (limits are not imposed:"
            " the map follows the kinematics; the map's reachable set is the kinematics', not"
            " the robot's): " + "; ".join(parts))


def _coordinates(grid: Grid, blk: tuple[slice, ...]) -> np.ndarray:
    """Shape (cells of ``blk``, axes): each cell's axis values, in C order."""
    values = [a.values[s] for a, s in zip(grid.axes, blk, strict=True)]
    mesh = np.meshgrid(*values, indexing="ij")
    return np.stack([m.reshape(-1) for m in mesh], axis=1)


def _range(name: str, lo: float, hi: float) -> str:
    return f"{name} {lo:.6g}" if lo == hi else f"{name} {lo:.6g} to {hi:.6g}"

