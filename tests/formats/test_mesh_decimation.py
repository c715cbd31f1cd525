"""Meshes made coarser to a face budget (urdfscrew.formats.mesh_decimation)."""

from __future__ import annotations

import numpy as np
import pytest

from urdfscrew.formats.mesh_decimation import decimate


def uv_sphere(n: int) -> tuple[np.ndarray, np.ndarray]:
    """A unit sphere: n rings of n points and two poles; 2n cap and 2n(n−1) band triangles."""
    th = np.linspace(0, np.pi, n + 2)[1:-1]
    ph = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = np.array([[np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)]
                     for t in th for p in ph])
    v = np.vstack([ring, [[0, 0, 1], [0, 0, -1]]])
    top, bottom = len(ring), len(ring) + 1
    f = []
    for i in range(n):
        j = (i + 1) % n
        f.append((top, i, j))
        f.append((bottom, (n - 1) * n + j, (n - 1) * n + i))
        for r in range(n - 1):
            a, b, c, d = r * n + i, r * n + j, (r + 1) * n + i, (r + 1) * n + j
            f += [(a, c, b), (b, c, d)]
    return v, np.array(f)


def test_a_mesh_within_budget_is_returned_as_it_is():
    v, f = uv_sphere(8)
    v2, f2 = decimate(v, f, len(f))
    assert np.array_equal(v2, v) and np.array_equal(f2, f)


@pytest.mark.parametrize("budget", [50, 200, 1000])
def test_the_budget_is_met_and_the_shape_kept(budget):
    v, f = uv_sphere(40)  # 2·40 + 2·40·39 = 2·40² = 3200 triangles
    assert len(f) == 3200
    v2, f2 = decimate(v, f, budget)
    assert 0 < len(f2) <= budget
    # every kept vertex is the mean of input vertices of one grid cell: inside the unit ball,
    # and near the sphere (a cell is at most a few tenths of the radius at these budgets)
    r = np.linalg.norm(v2, axis=1)
    assert np.all(r <= 1 + 1e-12) and np.all(r > 0.6)
    # no triangle has a repeated corner, and no triangle appears twice
    assert np.all((f2[:, 0] != f2[:, 1]) & (f2[:, 1] != f2[:, 2]) & (f2[:, 0] != f2[:, 2]))
    assert len({tuple(sorted(t)) for t in f2.tolist()}) == len(f2)
    assert f2.max() < len(v2) and len(np.unique(f2)) == len(v2)  # no vertex left unused


def test_more_budget_keeps_more():
    v, f = uv_sphere(40)
    assert len(decimate(v, f, 100)[1]) <= len(decimate(v, f, 1000)[1])
