"""Triangle meshes made coarser to a face budget, by vertex clustering.

A drawn robot needs its links' shapes, not their CAD detail: a 200-sample animation of a robot
whose meshes hold 10⁵ triangles each would be gigabytes of HTML. :func:`decimate` puts the
vertices on a cubic grid, merges the vertices of each cell into their mean and drops the
triangles that collapse (two corners in one cell) and the duplicates (the same three
corners, either way round: a sheet folded onto itself is drawn once). The grid's cell is the
smallest (by bisection) for which at most ``max_faces`` triangles remain, so a mesh already
within budget is returned as it is. Clustering keeps the silhouette to within one cell; thin
features smaller than a cell vanish, which is what a budget means.
"""

from __future__ import annotations

import numpy as np


def _clustered(vertices: np.ndarray, faces: np.ndarray, cell: float
               ) -> tuple[np.ndarray, np.ndarray]:
    keys = np.floor((vertices - vertices.min(axis=0)) / cell).astype(np.int64)
    span = keys.max(axis=0) + 1
    flat = (keys[:, 0] * span[1] + keys[:, 1]) * span[2] + keys[:, 2]  # one integer a cell
    _, cluster, counts = np.unique(flat, return_inverse=True, return_counts=True)
    cluster = cluster.reshape(-1)
    merged = np.zeros((counts.size, 3))
    np.add.at(merged, cluster, vertices)
    merged /= counts[:, None]
    f = cluster[faces]
    keep = (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])
    f = f[keep]
    if f.size:  # one copy of each triangle, whatever its corners' order (either side)
        c = np.sort(f, axis=1)
        n = np.int64(counts.size)
        code = (c[:, 0] * n + c[:, 1]) * n + c[:, 2]
        _, first = np.unique(code, return_index=True)
        f = f[np.sort(first)]
    used, remap = np.unique(f.reshape(-1), return_inverse=True)
    return merged[used], remap.reshape(-1, 3).astype(np.int64)


def decimate(vertices: np.ndarray, faces: np.ndarray, max_faces: int
             ) -> tuple[np.ndarray, np.ndarray]:
    """The mesh with at most ``max_faces`` triangles (vertex clustering; module docstring).

    Args:
        vertices: shape (n, 3), any length unit.
        faces: shape (m, 3), vertex indices of each triangle.
        max_faces: the budget (≥ 1).

    Returns:
        (vertices, faces): shapes (n', 3) and (m', 3) with m' ≤ max_faces (m' may be 0 for a
        budget too small to keep any triangle of the shape); the input unchanged when
        m ≤ max_faces.
    """
    v = np.asarray(vertices, dtype=float).reshape(-1, 3)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(f) <= max_faces:
        return v, f
    if len(v) >= 2_000_000:  # the triangle codes below need n³ < 2⁶³
        raise ValueError("decimate takes meshes of fewer than 2 000 000 vertices")
    size = float(np.ptp(v, axis=0).max()) if len(v) else 0.0
    if size <= 0.0 or max_faces < 1:
        return v[:0], f[:0]
    lo, hi = 0.0, size * 1.01  # one cell holds everything at hi: no triangle is left
    best = _clustered(v, f, hi)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if mid <= 0.0:
            break
        cand = _clustered(v, f, mid)
        if len(cand[1]) <= max_faces:
            best, hi = cand, mid
        else:
            lo = mid
        if hi - lo < 1e-3 * hi:
            break
    return best
