"""The boundary search of maps: the lockstep refinement against the sweep's, its progress, and
skipping it.

The reference is the sweep's event search run line by line, each point re-assembled and
analysed alone (:func:`urdfscrew.maps.boundaries.line_points` without ``known``, the search of
every map before issue 26); the lockstep search (:mod:`urdfscrew.maps.edge_search`) must
locate the same points, to the refinement's tolerance, with the same words.
"""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.maps import boundaries as bd
from urdfscrew.maps import execution
from urdfscrew.maps.grids import Grid, parse_axis
from urdfscrew.maps.storage import load_map
from urdfscrew.maps.workspace import workspace_map

RPR_AXES = ["x=0.15:0.3:6"]  # crosses the DKS curve (radius about 0.26) at y = 0
HELD = {"y": 0.0, "yaw": 0.3}


@pytest.fixture(scope="module")
def rpr():
    return us.load("3rpr", {"actuation": "P"})


def reference_execute(job, task, lockstep=execution.execute):
    """The search of every map before issue 26: line by line, nothing known in advance."""
    if task[0] == "chunk":
        return lockstep(job, task)
    points, notes = [], []
    for axis, items in task[1]:
        for outer, qs, series in items:
            p, n = bd.line_points(job, axis, outer, qs, series)
            points += p
            notes += n
    return points, notes


@pytest.mark.parametrize("axes, held", [
    (RPR_AXES, HELD),
    # both axes: the lines along x and along y searched in one task's lockstep
    (["x=0.12:0.24:4", "y=0.12:0.24:4"], {"yaw": 0.3}),
])
def test_lockstep_search_finds_the_reference_points(rpr, monkeypatch, axes, held):
    fast = workspace_map(rpr, axes, over="pose", fixed=held)
    monkeypatch.setattr(execution, "execute", reference_execute)
    ref = workspace_map(rpr, axes, over="pose", fixed=held)
    assert len(ref.boundaries) >= 1  # the curve crosses the grid: the test tests something
    assert len({p.axis for p in ref.boundaries}) == len(axes)  # on lines of every axis
    assert len(fast.boundaries) == len(ref.boundaries)
    for a, b in zip(fast.boundaries, ref.boundaries, strict=True):
        assert (a.kind, a.axis, a.cell, a.change, a.text) == (b.kind, b.axis, b.cell, b.change,
                                                              b.text)
        assert np.abs(a.coordinates - b.coordinates).max() <= 2 * bd.T_TOL * 0.15
    assert fast.notes == ref.notes


def test_the_boundary_search_reports_its_progress(rpr):
    calls = []
    m = workspace_map(rpr, RPR_AXES, over="pose", fixed=HELD,
                      progress=lambda d, n: calls.append((d, n)))
    cells = [c for c in calls if c[1] == 6]
    assert cells[-1] == (6, 6)
    after = calls[len(cells):]
    # The search starts at 0 of its lines, counts up, and ends with all of them.
    lines = after[0][1]
    assert after[0] == (0, lines) and after[-1] == (lines, lines) and lines >= 1
    assert all(n == lines for _, n in after)
    assert [d for d, _ in after] == sorted(d for d, _ in after)
    assert m.boundaries and m.boundaries_searched


def test_no_boundaries_skips_the_search_and_says_so(rpr):
    calls = []
    m = workspace_map(rpr, RPR_AXES, over="pose", fixed=HELD, boundaries=False,
                      progress=lambda d, n: calls.append((d, n)))
    assert m.boundaries == () and not m.boundaries_searched
    assert all(n == 6 for _, n in calls)
    assert m.to_dict(arrays=False)["boundaries_searched"] is False


class Interrupt(Exception):
    pass


def counting_map(rpr, axes, out=None, progress=None):
    """The map, and the kinds of the tasks it ran (``"chunk"``, ``"lines"``)."""
    import unittest.mock

    ran = []

    def count(job, task, run=execution.execute):
        ran.append(task[0])
        return run(job, task)

    with unittest.mock.patch.object(execution, "execute", count):
        m = workspace_map(rpr, axes, over="pose", fixed={"yaw": 0.3}, chunk_cells=6, out=out,
                          progress=progress)
    return m, ran


@pytest.mark.parametrize("ext", ["npz", "zarr"])
def test_an_interrupted_boundary_search_resumes_with_its_finished_tasks(rpr, tmp_path, ext):
    # Interrupted once the first boundary task (a group of lines) is done: the re-run reads
    # it back instead of searching it again, its progress starts there, and the map is the
    # uninterrupted one.
    if ext == "zarr":
        pytest.importorskip("zarr")
    axes = ["x=0.15:0.3:6", "y=-0.05:0.05:2"]
    ref, ran = counting_map(rpr, axes)
    tasks = ran.count("lines")
    assert tasks >= 2 and ref.boundaries
    out = str(tmp_path / f"m.{ext}")
    calls = []

    def stop(done, total):
        calls.append((done, total))
        if len(calls) > 2 and calls[-2][0] == 0 and done > 0:  # the search's first task
            raise Interrupt

    with pytest.raises(Interrupt):
        workspace_map(rpr, axes, over="pose", fixed={"yaw": 0.3}, chunk_cells=6, out=out,
                      progress=stop)
    first = calls[-1]
    again_calls = []
    again, ran = counting_map(rpr, axes, out, lambda d, n: again_calls.append((d, n)))
    assert ran.count("lines") == tasks - 1 and "chunk" not in ran
    start = again_calls.index((0, first[1]))
    assert again_calls[start + 1] == first
    assert [p.to_dict() for p in again.boundaries] == [p.to_dict() for p in ref.boundaries]
    assert again.notes == ref.notes


def ran_tasks(mech, axes, **kw):
    """The map, and the kinds of the tasks it ran (``"chunk"``, ``"lines"``)."""
    import unittest.mock

    ran = []

    def count(job, task, run=execution.execute):
        ran.append(task[0])
        return run(job, task)

    with unittest.mock.patch.object(execution, "execute", count):
        m = workspace_map(mech, axes, **kw)
    return m, ran


# The 3-RPR pose map (one boundary point, every cell reachable) and the 3-RPS actuator map
# (boundary points, and cells where a loop cannot be closed: the first error is kept).
RERUN = {"3rpr": ("3rpr", RPR_AXES, {"over": "pose", "fixed": {"yaw": 0.3}}),
         "3rps": ("3rps", ["P1=-0.12:0.0:5", "P2=0.0:0.05:2"], {"over": "actuators"})}


@pytest.mark.parametrize("name", list(RERUN))
def test_a_rerun_of_a_finished_npz_map_reads_its_boundaries_back(rpr, tmp_path, name):
    # Found by a new-user trial: re-running a finished .npz map with the same output searched
    # its boundaries again and kept each task in MAP.npz.partial/, which finishing the map had
    # removed: "No such file or directory", exit 1. A finished map is read back whole, its
    # cells and the boundary points in the file: no task runs, no .partial folder appears,
    # the file is not rewritten, and the result is the first run's.
    model, axes, kw = RERUN[name]
    mech = rpr if model == "3rpr" else us.load(model)
    out = tmp_path / "m.npz"
    first, ran = ran_tasks(mech, axes, out=str(out), chunk_cells=6, **kw)  # 1 or 2 chunks
    assert "lines" in ran and first.boundaries  # the first run searched, and found points
    assert name == "3rpr" or first.unreachable  # the 3-RPS: the first error is read back
    written = out.read_bytes()
    again, ran = ran_tasks(mech, axes, out=str(out), chunk_cells=6, **kw)
    assert ran == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.npz"]
    assert out.read_bytes() == written
    chunks = len(Grid(tuple(parse_axis(a) for a in axes)).chunks(6))
    assert (first.resumed_chunks, again.resumed_chunks) == (0, chunks)
    assert (first.read_back, again.read_back) == (False, True)
    assert {**again.to_dict(), "resumed_chunks": 0, "read_back": False} == first.to_dict()
    assert np.array_equal(again.q, first.q, equal_nan=True)


def test_a_finished_npz_map_without_boundaries_searches_them_on_a_rerun(rpr, tmp_path):
    # Written with boundaries=False, the file holds no points: a re-run asking for them
    # searches (the cells read back) and writes them into the file, as a fresh map finds them.
    axes = RPR_AXES
    out = tmp_path / "m.npz"
    workspace_map(rpr, axes, over="pose", fixed={"yaw": 0.3}, chunk_cells=6, out=str(out),
                  boundaries=False)
    ref, _ = counting_map(rpr, axes)
    again, ran = counting_map(rpr, axes, str(out))
    assert "chunk" not in ran and ran.count("lines") >= 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.npz"]
    assert {**again.to_dict(), "resumed_chunks": 0} == ref.to_dict()
    back = load_map(str(out))
    assert [p.to_dict() for p in back.boundaries] == [p.to_dict() for p in ref.boundaries]
