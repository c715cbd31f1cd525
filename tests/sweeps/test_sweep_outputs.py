"""A sweep's outputs with their coordinates and types (issue 27 §2).

The CSV and the Python series carry the actuator values and the platform pose per sample,
counts as ints and flags as bools; the path's own coordinate (the one column that changes)
is the abscissa of the plot.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.sweeps.events import SweepEvent
from urdfscrew.sweeps.sweeping import SERIES, SweepResult, typed_series

COUNTS = ("dof", "translations", "rotations", "constraint_order", "locked_dof")
FLAGS = ("lie_closed", "inverse", "direct", "constraint", "underactuated")
INDICES = ("index_inverse", "index_direct", "index_constraint")


@pytest.fixture(scope="module")
def crank(tmp_path_factory):
    # The 3-RPR's first base joint from 0.3 to 0.32 rad, the others held: a one-actuator
    # path, 5 samples (t = 0, 0.25, ..., 1), the driven value 0.3 + 0.02 t.
    mech = us.load("3rpr")
    out = tmp_path_factory.mktemp("sweep") / "s.csv"
    res = us.sweep(mech, us.linear_path("actuators", [0.3, 0.3, 0.3], [0.32, 0.3, 0.3], 4),
                   refine=False, csv_path=str(out))
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return mech, res, rows, out


def test_the_csv_names_the_actuator_columns_after_the_joints(crank):
    mech, res, rows, out = crank
    with open(out, newline="", encoding="utf-8") as fh:
        header = next(csv.reader(fh))
    assert header[:4] == ["t", *mech.actuators]
    assert header[4:11] == ["x", "y", "z", "roll", "pitch", "yaw", "pose_deviation"]
    assert set(SERIES) <= set(header)
    # the actuators are held at the path's values: 0.3 + 0.02 t, 0.3, 0.3
    for row in rows:
        t = float(row["t"])
        assert float(row[mech.actuators[0]]) == pytest.approx(0.3 + 0.02 * t, abs=1e-10)
        assert float(row[mech.actuators[1]]) == pytest.approx(0.3, abs=1e-10)
    # the 3-RPR is planar: its platform stays at z = roll = pitch = 0
    assert all(abs(float(r["z"])) < 1e-9 and abs(float(r["roll"])) < 1e-9 for r in rows)


def test_csv_counts_are_ints_and_flags_are_bools(crank):
    _, _, rows, _ = crank
    for row in rows:
        for k in COUNTS:
            assert row[k] == str(int(row[k])), (k, row[k])  # "3", never "3.0"
        for k in FLAGS:
            assert row[k] in ("true", "false"), (k, row[k])
        for k in INDICES:
            float(row[k])
    # the planar 3-RPR: 3 DOF (2 translations, 1 rotation), platform constraint order 3
    assert {(r["dof"], r["translations"], r["rotations"], r["constraint_order"])
            for r in rows} == {("3", "2", "1", "3")}


def test_python_series_are_ints_bools_and_floats(crank):
    _, res, _, _ = crank
    for k in COUNTS:
        assert res.series[k].dtype == np.int64, k
    for k in FLAGS:
        assert res.series[k].dtype == np.bool_, k
    for k in INDICES:
        assert res.series[k].dtype == np.float64, k
    assert res.series["dof"].tolist() == [3] * 5
    assert res.series["direct"].tolist() == [False] * 5
    d = res.to_dict()
    assert d["series"]["dof"] == [3] * 5 and d["series"]["inverse"] == [False] * 5


def test_a_failed_sample_is_masked_in_counts_and_flags_and_empty_in_the_csv(tmp_path):
    values = np.array([1.0, np.nan, 3.0])
    dof = typed_series("dof", values)
    assert dof.dtype == np.int64 and np.ma.getmaskarray(dof).tolist() == [False, True, False]
    assert dof.tolist() == [1, None, 3]
    flag = typed_series("direct", np.array([1.0, np.nan, 0.0]))
    assert flag.tolist() == [True, None, False]
    out = tmp_path / "f.csv"
    with us.sweeps.sweeping.SeriesCsv(str(out), ("A",)) as w:
        w.write(np.arange(3.0), {s: values for s in SERIES})
    rows = list(csv.DictReader(open(out, newline="", encoding="utf-8")))
    assert [r["dof"] for r in rows] == ["1", "", "3"]
    assert [r["direct"] for r in rows] == ["true", "", "true"]
    assert rows[1]["index_direct"] == "nan"


def test_an_added_series_is_a_float_column(tmp_path):
    # a series named by a later module (a transmission index) is written as floats
    out = tmp_path / "g.csv"
    with us.sweeps.sweeping.SeriesCsv(str(out), (), ("dof", "transmission")) as w:
        w.write(np.arange(2.0), {"dof": np.array([2.0, 2.0]),
                                 "transmission": np.array([0.5, 0.25])})
    rows = list(csv.DictReader(open(out, newline="", encoding="utf-8")))
    assert [r["transmission"] for r in rows] == ["0.5", "0.25"]
    assert [r["dof"] for r in rows] == ["2", "2"]


def test_the_path_coordinate_is_the_one_column_that_changes(crank):
    mech, res, _, _ = crank
    name, values = res.coordinate
    assert name == mech.actuators[0]
    np.testing.assert_allclose(values, 0.3 + 0.02 * np.linspace(0, 1, 5))
    assert res.to_dict()["coordinate"]["name"] == name
    # two columns changing: no single coordinate, t
    two = SweepResult("m", ("a", "b"), np.linspace(0, 1, 3), {}, (), (), np.zeros((3, 1)), None,
                      path_kind="actuators", path_columns=("a", "b"),
                      path_values=np.array([[0, 0], [1, 1], [2, 2.0]]))
    assert two.coordinate[0] == "t"


def test_the_json_gives_q_with_its_joint_names(crank):
    mech, res, _, _ = crank
    d = res.to_dict()
    assert len(d["q_names"]) == mech.model.nq == len(d["q"][0])
    assert set(mech.joint_names) <= set(d["q_names"])  # 1-coordinate joints by their names
    np.testing.assert_allclose(d["q"][0], res.q[0])
    assert d["actuator_values"][mech.actuators[1]] == pytest.approx([0.3] * 5, abs=1e-10)


def test_a_sweep_result_prints_short(crank):
    _, res, _, _ = crank
    text = repr(res)
    assert len(text) < 300, text
    assert text.startswith("SweepResult(model='3rpr', samples=5, failed=0, events=0")


def _synthetic(n_failed_from: int = 6) -> SweepResult:
    # 9 samples of a one-actuator path p = -0.1 t; samples from index 6 on failed; a DKS
    # located at t = 0.7 with index 1e-12 (far below any plot floor).
    t = np.linspace(0, 1, 9)
    ok = np.arange(9) < n_failed_from
    idx = np.where(ok, 0.5 - 0.4 * t, np.nan)
    series = {s: (idx if s.startswith("index") else np.where(ok, 0.0, np.nan)) for s in SERIES}
    q = np.where(ok[:, None], 0.0, np.nan) * np.ones((9, 2))
    event = SweepEvent("DKS", 0.7, np.zeros(2), 1e-12, (), "direct kinematic singularity")
    return SweepResult("m", ("p",), t, {k: typed_series(k, v) for k, v in series.items()},
                       (event,), tuple((float(x), "no") for x in t[~ok]), q, 3,
                       path_kind="actuators", path_columns=("p",),
                       path_values=(-0.1 * t)[:, None])


def test_failed_intervals_run_from_the_last_assembled_sample_to_the_path_end():
    res = _synthetic()
    (span,) = res.failed_intervals()
    assert span == pytest.approx((0.625, 1.0))  # t[5] = 0.625, t[8] = 1


def test_the_plot_shows_the_whole_path_the_failed_part_shaded_and_the_event_at_the_floor():
    from matplotlib.patches import Rectangle

    from urdfscrew.figures.pictures import plot_sweep

    fig = plot_sweep(_synthetic())
    axes = fig.axes
    # abscissa: the actuator value, the whole path 0 .. -0.1 (read left to right)
    lo, hi = axes[-1].get_xlim()
    assert lo > 0 > -0.1 > hi
    assert axes[-1].get_xlabel().startswith("p (")
    # the failed stretch p in [-0.0625, -0.1] shaded in every panel
    for ax in axes:
        spans = [p for p in ax.patches if isinstance(p, Rectangle)]
        xs = sorted(x for p in spans for x in (p.get_x(), p.get_x() + p.get_width()))
        assert xs == pytest.approx([-0.1, -0.0625]), xs
    # the DKS (index 1e-12) is drawn at the direct panel's floor, as a marked point
    direct = next(ax for ax in axes if ax.get_ylabel().startswith("direct"))
    floor = direct.get_ylim()[0]
    marks = [ln for ln in direct.lines if ln.get_marker() == "v"]
    assert len(marks) == 1
    assert marks[0].get_xdata()[0] == pytest.approx(-0.07)
    assert marks[0].get_ydata()[0] == pytest.approx(floor)


def test_a_failed_samples_row_keeps_the_commanded_actuator_values(tmp_path):
    # The 3-PRS driven from 0 to P1 = -0.15 leaves its reachable set part way (README: a DKS
    # at t = 0.61): the rows past it are not assembled, yet keep the commanded P1 = -0.15 t
    # (the linear path) and P2 = P3 = 0, with assembled = false and the pose NaN.
    mech = us.load("3prs")
    out = tmp_path / "f.csv"
    res = us.sweep(mech, us.linear_path("actuators", [0, 0, 0], [-0.15, 0, 0], 20),
                   refine=False, csv_path=str(out))
    assert not res.complete
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    a1, a2, a3 = mech.actuators
    failed = [r for r in rows if r["assembled"] == "false"]
    assert failed and len(failed) == int(np.isnan(res.q).any(axis=1).sum())
    for r in rows:
        t = float(r["t"])
        assert float(r[a1]) == pytest.approx(-0.15 * t, abs=1e-9)
        assert float(r[a2]) == pytest.approx(0.0, abs=1e-9)
        assert float(r[a3]) == pytest.approx(0.0, abs=1e-9)
    assert all(r["x"] == "nan" for r in failed)
    assert all(r["assembled"] == "true" and r["x"] != "nan" for r in rows
               if r not in failed)
    # the result's own CSV writes the same rows
    again = tmp_path / "g.csv"
    res.write_csv(str(again))
    assert again.read_text() == out.read_text()


def test_commanded_fills_the_named_pose_coordinates_of_a_failed_row():
    from urdfscrew.sweeps.series_files import commanded

    ok = np.array([True, False])
    poses = np.array([[0.1, 0.2, 0.3, 0.0, 0.0, 0.0], [np.nan] * 6])
    values = np.array([[0.3, 0.0], [0.35, 0.4]])  # z, roll
    p, a = commanded("pose", ("z", "roll"), values, (), ok, poses, np.zeros((2, 0)))
    assert np.array_equal(p[0], poses[0])  # an assembled row: as it was
    assert p[1, 2] == 0.35 and p[1, 3] == 0.4
    assert np.isnan(p[1, [0, 1, 4, 5]]).all()
    assert a.shape == (2, 0)
