"""Which grid lines the boundary search takes (boundaries.lines_candidate).

A line is searched when something can happen on it by the sweep's rules: reachability changes
along it, a flag is on at a cell, or an index has a minimum the sweep refines
(sweeps.events.dips: below THRESHOLD, or falling to it at least as fast as its own value), at
a line's end too. Checked: the rules on hand-made lines (the answers reasoned here), every line
of real maps decided in the stack as when decided alone, and that on every line not taken the
sweep's own search (line_points with nothing known) finds nothing.
"""

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.maps import boundaries as bd
from urdfscrew.maps.workspace import make_job, workspace_map
from urdfscrew.sweeps.events import KINDS, dips


def line(index_inverse, reachable=None, flag=None):
    """A line's reachability and series: the inverse index given, the others high and flat."""
    idx = np.asarray(index_inverse, dtype=float)
    ok = np.ones(idx.size, bool) if reachable is None else np.asarray(reachable, bool)
    series = {}
    for key in KINDS:
        series[f"index_{key}"] = np.where(ok, idx if key == "inverse" else 0.9, np.nan)
        on = np.zeros(idx.size) if flag is None or key != "direct" else np.asarray(flag, float)
        series[key] = np.where(ok, on, np.nan)
    return ok, series


RISE = [0.9, 0.8, 0.7, 0.6, 0.7, 0.8, 0.9]
CASES = [
    # flat: no minimum anywhere
    ("flat", line([0.5] * 7), False),
    # a shallow minimum far above the threshold: 0.6 >= 0.05, and its neighbours 0.7 are not
    # 0.6 above it (nor is the line's top, 0.9): the sweep refines nothing
    ("shallow minimum", line(RISE), False),
    ("deep minimum", line([0.9, 0.5, 0.2, 0.04, 0.2, 0.5, 0.9]), True),  # 0.04 < 0.05
    # 0.1 is above the threshold, but the index falls 0.2 to it from each neighbour (>= 0.1):
    # the V through them reaches 0 within a spacing
    ("steep V", line([0.9, 0.6, 0.3, 0.1, 0.3, 0.6, 0.9]), True),
    ("low end", line([0.04, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]), True),  # an end below its neighbour
    ("rising from the end", line([0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]), False),
    ("a cell not reachable", line(RISE, reachable=[1, 1, 1, 0, 1, 1, 1]), True),
    ("a flag on", line(RISE, flag=[0, 0, 1, 0, 0, 0, 0]), True),
]


@pytest.mark.parametrize(("name", "case", "expected"), CASES, ids=[c[0] for c in CASES])
def test_the_rules_on_hand_made_lines(name, case, expected):
    ok, series = case
    got = bd.lines_candidate(ok[None], {k: v[None] for k, v in series.items()})
    assert got.tolist() == [expected]
    if name == "shallow minimum":  # the sweep's rule agrees: no dip to refine at the minimum
        assert not dips(series["index_inverse"], list(ok), 3, bd.THRESHOLD)
    if name == "steep V":
        assert dips(series["index_inverse"], list(ok), 3, bd.THRESHOLD)


def map_lines(m, axis):
    """Every line of map ``m`` along ``axis``: outers, reachability (L, n), series, q."""
    arrays = m.arrays()
    n = m.shape[axis]
    ok = np.moveaxis(np.asarray(arrays["reachable"]), axis, -1).reshape(-1, n)
    series = {}
    for key in KINDS:
        for name in (key, f"index_{key}"):
            v = np.moveaxis(np.asarray(arrays[name], dtype=float), axis, -1).reshape(-1, n)
            series[name] = np.where(ok, v, np.nan)
    q = np.moveaxis(np.asarray(arrays["q"]), axis, -2).reshape(-1, n, arrays["q"].shape[-1])
    rest = [s for i, s in enumerate(m.shape) if i != axis]
    outers = [tuple(int(i) for i in np.unravel_index(j, rest)) for j in range(ok.shape[0])]
    return outers, ok, series, q


MAPS = {
    # a small 3-RPS grid well inside its workspace: its indices have shallow minima only
    "3rps inside": ("3rps", None, ["P1=-0.05:0.05:7", "P2=-0.05:0.05:7", "P3=-0.05:0.05:7"],
                    "actuators", {}),
    # the README's 3-RPR pose map, coarse: DKS curves cross it, its corners are unreachable
    "3rpr pose": ("3rpr", {"actuation": "P"}, ["x=-0.3:0.3:9", "y=-0.3:0.3:9"], "pose",
                  {"yaw": 0.3}),
}


@pytest.mark.parametrize("name", sorted(MAPS))
def test_lines_not_taken_hold_nothing_the_sweep_would_find(name):
    model, args, axes, over, fixed = MAPS[name]
    mech = us.load(model, args)
    m = workspace_map(mech, axes, over=over, fixed=fixed, boundaries=False)
    job = make_job(mech, axes, over, fixed, None, None, None, None, 4096)
    dropped_by_threshold = 0
    for axis in range(len(axes)):
        outers, ok, series, q = map_lines(m, axis)
        taken = bd.lines_candidate(ok, series)
        for j, outer in enumerate(outers):
            one = {k: v[j] for k, v in series.items()}
            alone = bd.lines_candidate(ok[j:j + 1], {k: v[j:j + 1] for k, v in series.items()})
            assert bool(taken[j]) == bool(alone[0])
            if taken[j]:
                continue
            points, _ = bd.line_points(job, axis, outer, q[j], one)  # the sweep's own rules
            assert points == []
            if any(np.any((v[1:-1] < v[:-2]) & (v[1:-1] <= v[2:]))
                   for k, v in one.items() if k.startswith("index_")):
                dropped_by_threshold += 1  # a minimum, but none the sweep refines
    if name == "3rps inside":
        assert dropped_by_threshold > 0  # the threshold rule is what these lines exercise
