"""The memory a workspace map holds, estimated before any work (urdfscrew.maps.workspace).

Issue 22: a 1000 × 1000 × 1000 map without ``--out`` passed the 10⁹-cell cap and tried to
allocate about 100 GB. The estimate counts the arrays the map holds, from their documented
dtypes (MapResult's docstring), by hand:

- ``reachable`` bool 1, ``reason`` int8 1, ``dof translations rotations constraint_order
  locked_dof`` int16 5 × 2, ``lie_closed inverse direct constraint underactuated`` bool 5,
  ``index_inverse index_direct index_constraint`` float64 3 × 8: 41 bytes a cell;
- ``q``: 8 bytes per coordinate;
- the platform poses (6 float64) and pose deviations (1 float64): 56 bytes;
- the summary's temporaries: 3 float64, 24 bytes.
"""

from __future__ import annotations

import resource
import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.maps.grids import Axis, Grid
from urdfscrew.maps.map_result import ARRAYS
from urdfscrew.maps.workspace import MAX_MAP_MEMORY, check_map_memory, map_memory

BY_HAND = 1 + 1 + 5 * 2 + 5 + 3 * 8  # 41 bytes a cell, without q


def grid(*ns: int) -> Grid:
    return Grid(tuple(Axis(f"a{i}", 0.0, 1.0, n) for i, n in enumerate(ns)))


def test_the_estimate_per_cell_is_the_documented_arrays():
    g = grid(10, 3)
    assert map_memory(g, 7) == 30 * (BY_HAND + 7 * 8 + 56 + 24)
    assert map_memory(g, 0) == 30 * (BY_HAND + 56 + 24)
    assert map_memory(g, 7, zarr_store=True) == 30 * 2  # reachable and reason read whole


def test_the_estimate_covers_what_a_map_holds():
    # A 3-RPS actuator map of 10 cells: its stored arrays add up to the hand count, and with
    # the platform poses (6 float64 a cell, when the map derives them) stay below the estimate.
    mech = us.load("3rps")
    m = us.workspace_map(mech, ["P1=-0.12:0.0:5", "P2=0.0:0.05:2"], over="actuators",
                         boundaries=False)
    nq = mech.model.nq
    held = sum(np.asarray(getattr(m, name)).nbytes for name in (*ARRAYS, "q"))
    assert held == 10 * (BY_HAND + 8 * nq)
    poses = getattr(m, "platform_pose", None)
    if poses is not None:
        assert np.asarray(poses).nbytes == 10 * 48
        held += 10 * 48
    assert held < map_memory(grid(5, 2), nq) <= held + 10 * (56 + 24)


def test_the_limit_is_where_the_estimate_passes_it():
    per_cell = BY_HAND + 7 * 8 + 56 + 24  # 177
    most = MAX_MAP_MEMORY // per_cell
    check_map_memory(grid(most), 7, None)
    with pytest.raises(us.UsageError):
        check_map_memory(grid(most + 1), 7, None)
    check_map_memory(grid(1000, 1000, 1000), 7, "m.zarr")  # kept in a store: 2 GB read


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (4 * 2**30, 4 * 2**30))


@pytest.mark.parametrize("out", [None, "m.npz"])
def test_a_billion_cell_map_in_memory_is_refused_with_the_estimate_and_the_way_out(
        tmp_path, out):
    # 3-RPR (P actuation), a pose map of 10⁹ cells: nq = 7, so about 177 GB (by hand: 10⁹ ×
    # (41 + 56 + 56 + 24) bytes). Bounds: 120 s, 4 GB of address space (the allocation it
    # tried before failed there as a MemoryError traceback instead of taking 100 GB).
    nq = us.load("3rpr", {"actuation": "P"}).model.nq
    assert nq == 7
    argv = [sys.executable, "-m", "urdfscrew", "map", "3rpr", "--arg", "actuation:=P",
            "--over", "pose", "--axis", "x=-0.1:0.1:1000", "--axis", "y=-0.1:0.1:1000",
            "--axis", "yaw=0:0.6:1000", "--quiet"]
    if out:
        argv += ["--out", str(tmp_path / out)]
    res = subprocess.run(argv, capture_output=True, text=True, timeout=120,
                         preexec_fn=_limit_memory)
    assert res.returncode == 2, res.stderr[-3000:]
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr[-3000:]
    held = " until the .npz is written" if out else ""
    assert lines[0] == ("urdfscrew: error: the map would hold about 177 GB in memory"
                        f"{held} (1,000,000,000 cells of 177 bytes); at most 4 GB are held:"
                        " keep it in a Zarr store instead (--out MAP.zarr; out= in"
                        " workspace_map), written and read chunk by chunk")
    assert not list(tmp_path.iterdir())  # nothing written
