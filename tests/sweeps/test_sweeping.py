"""Sweeps along pose, actuator and q paths: series, located events, failed samples, CSV input."""

import csv
import json

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from parallel_geometry import RPR, Z, line, planar_base, planar_platform, rpr_concurrent_phi
from parallel_geometry import same_screw as same
from urdfscrew.errors import UsageError
from urdfscrew.formats.models import example_robot_data_robots

POSE = ("x", "y", "z", "roll", "pitch", "yaw")


def rpr_dks_determinant(x, y, phi, rb=RPR["rb"], rp=RPR["rp"]):
    """Hand-made DKS test of the R-actuated 3-RPR (seed Example 8).

    The line through A_i perpendicular to leg i is {X : u_i · X = u_i · A_i}, u_i the unit leg.
    Three such lines are concurrent (a common point (X, 1)) or parallel (a point at infinity
    (d, 0)) iff the homogeneous 3 × 3 system [u_i, −u_i · A_i] is singular: det = 0.
    """
    rows = []
    for a_i, b_i in zip(planar_platform(x, y, phi, rp), planar_base(rb), strict=True):
        u = (a_i - b_i) / np.linalg.norm(a_i - b_i)
        rows.append([u[0], u[1], -u @ a_i])
    return float(np.linalg.det(np.array(rows)))


@pytest.fixture(scope="module")
def rpr():
    return us.load("3rpr")


# --------------------------------------------------------------------------------------------
# 3-RPR through the Example 8 direct singularity
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rpr_crossing(rpr):
    # φ from φ* − 0.15 to φ* + 0.25 at x = y = 0: t* = 0.15 / 0.4 = 0.375, not a sample of the
    # 20-step grid (multiples of 0.05), so the sweep has to refine.
    phs = rpr_concurrent_phi()
    start, end = [0, 0, 0, 0, 0, phs - 0.15], [0, 0, 0, 0, 0, phs + 0.25]
    return us.sweep(rpr, us.linear_path("pose", start, end, 20)), 0.375


def test_hand_determinant_vanishes_at_the_concurrent_pose():
    # Cross-check of the two hand derivations: cos φ* = rp/rb is a zero of the determinant,
    # with a sign change across it.
    phs = rpr_concurrent_phi()
    assert abs(rpr_dks_determinant(0, 0, phs)) < 1e-15
    assert rpr_dks_determinant(0, 0, phs - 0.01) * rpr_dks_determinant(0, 0, phs + 0.01) < 0


def test_sweep_locates_the_example8_dks(rpr_crossing):
    res, t_star = rpr_crossing
    assert res.t.size == 21
    assert res.failed == ()
    dks = [e for e in res.events if e.kind == "DKS"]
    assert len(dks) == 1
    e = dks[0]
    assert abs(e.t - t_star) < 1e-6
    assert e.index < 1e-6
    assert res.q.shape == (21, 7)
    assert len(e.motions) == 1
    assert same(e.motions[0].vector, line(Z, [0, 0, 0]), tol=1e-6)
    assert "direct kinematic singularity" in e.text


def test_sweep_event_configuration_is_at_the_singular_pose(rpr, rpr_crossing):
    res, _ = rpr_crossing
    e = next(e for e in res.events if e.kind == "DKS")
    rpr.update(e.q)
    m = rpr.data.oMf[rpr.model.getBodyId("platform")]
    assert np.allclose(m.translation, 0.0, atol=1e-9)
    yaw = pin.rpy.matrixToRpy(m.rotation)[2]
    assert abs(yaw - rpr_concurrent_phi()) < 1e-6 * 0.4


def test_sweep_reports_only_the_dks_on_the_crossing_path(rpr_crossing):
    # x = y = 0 with φ in [φ* − 0.15, φ* + 0.25] has no IKS (no leg through its base-R centre:
    # legs have length ≥ rb − rp > 0 and the elimination screw passes through A_i ≠ B_i) and
    # no CS (planar: constant 3-system of constraints).
    res, _ = rpr_crossing
    # The hand determinant changes sign exactly once on the path, at t* = 0.375.
    phs = rpr_concurrent_phi()
    dets = np.array([rpr_dks_determinant(0, 0, phs - 0.15 + 0.4 * s)
                     for s in np.linspace(0, 1, 401)])
    assert np.count_nonzero(np.diff(np.sign(dets))) == 1
    assert [e.kind for e in res.events] == ["DKS"]
    assert np.all(res.series["constraint"] == 0.0)
    assert np.all(res.series["dof"] == 3.0)
    assert res.generic_constraint_order == 3


def test_sweep_series_have_one_value_per_sample(rpr_crossing):
    res, t_star = rpr_crossing
    names = {"dof", "constraint_order", "locked_dof", "index_inverse", "index_direct",
             "index_constraint", "inverse", "direct", "constraint", "underactuated"}
    assert names <= set(res.series)  # the documented series (more may be added)
    for v in res.series.values():
        assert v.shape == (21,)
    # The sampled direct index is smallest at a sample next to t*.
    i = int(np.argmin(res.series["index_direct"]))
    assert abs(res.t[i] - t_star) <= 0.05 + 1e-12


def test_singular_sample_on_the_grid_gives_one_event(rpr):
    # Symmetric path: sample 10 (t = 0.5) is exactly at φ*; one event, not one per neighbour.
    phs = rpr_concurrent_phi()
    res = us.sweep(rpr, us.linear_path("pose", [0, 0, 0, 0, 0, phs - 0.2],
                                       [0, 0, 0, 0, 0, phs + 0.2], 20), refine=False)
    assert res.series["direct"][10] == 1.0
    assert res.series["direct"][9] == 0.0 and res.series["direct"][11] == 0.0
    assert [(e.kind, e.t) for e in res.events] == [("DKS", 0.5)]


def test_sweep_event_does_not_depend_on_the_length_unit():
    # All README lengths of the 3-RPR ×1000 (rb, rp, x, y): the path of poses in mm crosses the
    # same singularity at the same t* = 0.375.
    mech = us.load("3rpr", {"rb": "400", "rp": "150", "x": "20", "y": "10"})
    phs = rpr_concurrent_phi()
    res = us.sweep(mech, us.linear_path("pose", [0, 0, 0, 0, 0, phs - 0.15],
                                        [0, 0, 0, 0, 0, phs + 0.25], 20))
    assert [e.kind for e in res.events] == ["DKS"]
    assert abs(res.events[0].t - 0.375) < 1e-6


def test_underactuated_sweep_has_no_events():
    # 3-UPU (3T1R, seed Example 5) along a 3T1R pose path: under-actuated at every sample (three
    # P actuators for four DOF), which is not a singularity.
    mech = us.load("3upu")
    res = us.sweep(mech, us.linear_path("pose", [0, 0, 0.3, 0, 0, 0],
                                        [0.02, 0.01, 0.32, 0, 0, 0.2], 4))
    assert res.failed == ()
    assert res.events == ()
    assert np.all(res.series["underactuated"] == 1.0)
    assert np.all(res.series["dof"] == 4.0)
    for k in ("inverse", "direct", "constraint"):
        assert np.all(res.series[k] == 0.0), k


def test_path_without_singularity_reports_no_event(rpr):
    # A small path around the (generic) drawn pose; the hand determinant keeps one sign and stays
    # away from 0 over the whole path, so there is no DKS, and no IKS/CS (as above).
    start = [RPR["x"], RPR["y"], 0, 0, 0, RPR["phi"]]
    end = [RPR["x"] - 0.03, RPR["y"] + 0.02, 0, 0, 0, RPR["phi"] + 0.15]
    dets = [rpr_dks_determinant(*(np.array(start) + s * (np.array(end) - start))[[0, 1, 5]])
            for s in np.linspace(0, 1, 201)]
    assert min(np.abs(dets)) > 0.2 * max(np.abs(dets))
    assert np.all(np.sign(dets) == np.sign(dets[0]))
    res = us.sweep(rpr, us.linear_path("pose", start, end, 8))
    assert res.events == ()
    assert res.failed == ()
    assert np.all(res.series["direct"] == 0.0)
    assert np.all(res.series["inverse"] == 0.0)


def test_unreachable_sample_is_reported_and_the_sweep_goes_on():
    # 3-RRR: l1 + l2 = 0.5, so a platform centre at x = 1.5 puts A_2 and A_3 more than 0.5 from
    # their bases B_2, B_3 (|B| = 0.4): sample t = 2 cannot assemble; the others can.
    mech = us.load("3rrr")
    base = np.array([0.02, 0.01, 0, 0, 0, 0.2])
    far = base + [1.48, 0, 0, 0, 0, 0]
    vals = np.array([base, base + [0.005, 0, 0, 0, 0, 0], far, base + [0, 0.005, 0, 0, 0, 0],
                     base + [0, 0.01, 0, 0, 0, 0.02]])
    res = us.sweep(mech, us.Path("pose", np.arange(5.0), vals, POSE))
    assert len(res.failed) == 1
    t_fail, msg = res.failed[0]
    assert t_fail == 2.0
    assert isinstance(msg, str) and msg
    for k, v in res.series.items():
        # indices NaN there; counts and flags masked there (ints and bools elsewhere)
        missing = np.ma.getmaskarray(v) | np.isnan(np.ma.filled(v.astype(float), np.nan))
        assert missing.tolist() == [False, False, True, False, False], k
    assert np.isnan(res.q[2]).all()
    # Samples after the failure are assembled at their own poses.
    for i in (3, 4):
        mech.update(res.q[i])
        m = mech.data.oMf[mech.model.getBodyId("platform")]
        assert np.allclose(m.translation[:2], vals[i, :2], atol=1e-9)
    d = res.to_dict()
    json.dumps(d, allow_nan=False)  # NaN series entries become null
    assert d["series"]["dof"][2] is None
    assert d["failed"] == [{"t": 2.0, "message": msg}]


def test_actuator_path_holds_the_actuators_at_the_path_values():
    mech = us.load("3rps")
    start, end = [0.0, 0.0, 0.0], [0.02, -0.01, 0.015]
    res = us.sweep(mech, us.linear_path("actuators", start, end, 4, ["P1", "P2", "P3"]))
    assert res.failed == ()
    for i, t in enumerate(res.t):
        for j, name in enumerate(("P1", "P2", "P3")):
            want = start[j] + t * (end[j] - start[j])
            assert mech.joint_value(res.q[i], name) == pytest.approx(want, abs=1e-12)
    assert np.all(res.series["dof"] == 3.0)


def test_actuator_path_with_an_unknown_column_is_a_usage_error():
    mech = us.load("3rps")
    with pytest.raises(UsageError):
        us.sweep(mech, us.linear_path("actuators", [0.0], [0.01], 2, ["nope"]))


def test_actuator_path_without_columns_drives_the_actuators_in_order():
    # No columns: the values are the mechanism's actuators in order, P1 P2 P3 for the bundled
    # 3rps (its <actuator> elements), resolved at sweep time; the same sweep as with columns.
    mech = us.load("3rps")
    assert tuple(mech.actuators) == ("P1", "P2", "P3")
    start, end = [0.0, 0.0, 0.0], [0.02, -0.01, 0.015]
    bare = us.linear_path("actuators", start, end, 4)
    assert bare.columns is None
    named = us.sweep(mech, us.linear_path("actuators", start, end, 4, ["P1", "P2", "P3"]))
    res = us.sweep(mech, bare)
    assert res.failed == () and res.actuators == ("P1", "P2", "P3")
    np.testing.assert_array_equal(res.q, named.q)
    for i, t in enumerate(res.t):
        for j, name in enumerate(("P1", "P2", "P3")):
            want = start[j] + t * (end[j] - start[j])
            assert mech.joint_value(res.q[i], name) == pytest.approx(want, abs=1e-12)
    # The actuators given to sweep, in their order: the first value now drives P3.
    rev = us.sweep(mech, bare, ["P3", "P2", "P1"])
    assert rev.failed == ()
    for i, t in enumerate(rev.t):
        for j, name in enumerate(("P3", "P2", "P1")):
            want = start[j] + t * (end[j] - start[j])
            assert mech.joint_value(rev.q[i], name) == pytest.approx(want, abs=1e-12)


def test_actuator_path_without_columns_needs_one_value_per_actuator():
    mech = us.load("3rps")
    two = us.linear_path("actuators", [0.0, 0.0], [0.01, 0.01], 4)
    with pytest.raises(UsageError) as exc:
        us.sweep(mech, two)
    msg = str(exc.value)
    assert "2 values per sample" in msg and "3 actuators (P1, P2, P3)" in msg
    three = us.linear_path("actuators", [0.0] * 3, [0.01] * 3, 4)
    with pytest.raises(UsageError, match=r"3 values per sample .* 2 actuators \(P1, P3\)"):
        us.sweep(mech, three, ["P1", "P3"])
    with pytest.raises(UsageError, match="no actuators"):
        us.sweep(mech, three, [])


def test_path_columns_must_match_the_values():
    with pytest.raises(UsageError, match="3 values per sample but 2 column names"):
        us.linear_path("actuators", [0.0] * 3, [0.01] * 3, 4, ["P1", "P2"])
    with pytest.raises(UsageError, match="a pose path needs 6 values"):
        us.linear_path("pose", [0.0] * 5, [0.1] * 5, 4)
    p = us.linear_path("q", [0.0] * 3, [1.0] * 3, 2)
    assert p.columns == ("q0", "q1", "q2")


def test_sweep_to_the_workspace_boundary_reports_the_stretched_limb_iks():
    # 3-RRR, y = φ = 0, x from 0 to −0.3 in 15 steps: limb 1 is fully stretched at
    # x* = rb − rp − (l1 + l2) = −0.22 (t* = 0.22 / 0.3 = 0.7333..., sample 11), which is the
    # IKS of seed §4.4 (E_1 on the line B_1 A_1, so Se passes through B_1: Sa ∘ Se = 0); beyond
    # it |A_1 − B_1| > l1 + l2 and the samples cannot assemble.
    mech = us.load("3rrr")
    res = us.sweep(mech, us.linear_path("pose", [0, 0, 0, 0, 0, 0], [-0.3, 0, 0, 0, 0, 0], 15))
    t_star = 0.22 / 0.3
    assert [t for t, _ in res.failed] == pytest.approx(list(res.t[res.t > t_star + 1e-9]))
    iks = [e for e in res.events if e.kind == "IKS"]
    assert len(iks) == 1
    assert abs(iks[0].t - t_star) < 1e-6
    assert iks[0].boundary == "leaves" and iks[0].index < 1e-9


# --------------------------------------------------------------------------------------------
# UR5 wrist singularity on a q path
# --------------------------------------------------------------------------------------------
needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")


@pytest.fixture(scope="module")
def ur5_sweep():
    mech = us.load("ur5")
    acts = list(mech.joint_names)
    # wrist_2 (q4) from −0.27 to 0.23, the other joints generic: t* = 0.27 / 0.5 = 0.54, not a
    # sample of the 10-step grid.
    q0 = np.array([0.1, -0.5, 0.8, -0.4, -0.27, 0.3])
    q1 = q0.copy()
    q1[4] = 0.23
    t = np.linspace(0.0, 1.0, 11)
    vals = q0[None, :] + t[:, None] * (q1 - q0)[None, :]
    res = us.sweep(mech, us.Path("q", t, vals, tuple(f"q{i}" for i in range(6))), acts)
    return mech, res, 0.54


@needs_erd
def test_ur5_wrist_axes_align_at_wrist2_zero():
    # Independent of urdfscrew: Pinocchio's world joint axes at wrist_2 = 0. The UR wrist
    # singularity: wrist_3 becomes parallel to shoulder_lift, elbow and wrist_1, and four
    # parallel revolute axes span at most a 3-system (one rotation direction, two translations).
    mech = us.load("ur5")
    model = mech.model
    data = model.createData()
    q = np.array([0.1, -0.5, 0.8, -0.4, 0.0, 0.3])
    pin.computeJointJacobians(model, data, q)
    axes = []
    for j in range(1, model.njoints):
        jac = pin.getJointJacobian(model, data, j, pin.ReferenceFrame.WORLD)
        axes.append(np.asarray(jac)[3:, model.joints[j].idx_v])
    for k in (1, 2, 5):
        assert np.linalg.norm(np.cross(axes[k], axes[3])) < 1e-12
    q[4] = 0.2
    pin.computeJointJacobians(model, data, q)
    jac = pin.getJointJacobian(model, data, 6, pin.ReferenceFrame.WORLD)
    assert np.linalg.norm(np.cross(np.asarray(jac)[3:, model.joints[6].idx_v], axes[3])) > 0.1


@needs_erd
def test_ur5_sweep_finds_the_wrist_singularity(ur5_sweep):
    mech, res, t_star = ur5_sweep
    assert res.failed == ()
    iks = [e for e in res.events if e.kind == "IKS"]
    assert len(iks) == 1
    assert abs(iks[0].t - t_star) < 1e-6
    assert abs(iks[0].q[4]) < 1e-6
    assert iks[0].index < 1e-6
    assert "inverse kinematic singularity" in iks[0].text
    # Away from it no flag is on.
    assert np.all(res.series["inverse"] == 0.0)


@needs_erd
def test_ur5_wrist_singularity_is_not_a_direct_singularity(ur5_sweep):
    # With all six joints locked a serial chain cannot move (locked DOF 0 along the whole path),
    # so there is no DKS: seed §4.4.1 (ẋ ≠ 0 with θ̇ = 0 impossible). (Regression: the direct
    # index, built from the elimination screws, also dips to 0 as the wrist axes align, and a
    # DKS event with the text "no singularity" used to be reported there.)
    _, res, _ = ur5_sweep
    assert np.all(res.series["locked_dof"] == 0.0)
    assert [e for e in res.events if e.kind == "DKS"] == []


# --------------------------------------------------------------------------------------------
# Paths and trajectories
# --------------------------------------------------------------------------------------------
def test_linear_path_samples_and_interpolation():
    p = us.linear_path("pose", [0, 0, 0, 0, 0, 0], [1, 2, 3, 0, 0, 0.5], 4)
    assert p.kind == "pose" and p.columns == POSE
    assert np.allclose(p.t, [0, 0.25, 0.5, 0.75, 1.0])
    assert np.allclose(p.values[2], [0.5, 1, 1.5, 0, 0, 0.25])
    assert np.allclose(p.at(0.125), [0.125, 0.25, 0.375, 0, 0, 0.0625])


@pytest.mark.parametrize(
    ("t", "values", "kind"),
    [([0.0, 1.0, 1.0], np.zeros((3, 6)), "pose"),       # not strictly increasing
     ([0.0, 2.0, 1.0], np.zeros((3, 6)), "pose"),       # decreasing
     ([0.0, np.nan], np.zeros((2, 6)), "pose"),         # NaN parameter
     ([0.0, 1.0], [[0.0] * 6, [np.nan] + [0.0] * 5], "pose"),  # NaN value
     ([0.0, 1.0], [[0.0] * 6, [np.inf] + [0.0] * 5], "pose"),  # inf value
     ([0.0], np.zeros((1, 6)), "pose"),                 # one sample
     ([0.0, 1.0], np.zeros((2, 6)), "velocity")],       # unknown kind
)
def test_bad_paths_are_usage_errors(t, values, kind):
    with pytest.raises(UsageError):
        us.Path(kind, np.asarray(t, dtype=float), np.asarray(values, dtype=float), POSE)


def test_linear_path_rejects_mismatched_ends_and_zero_steps():
    with pytest.raises(UsageError):
        us.linear_path("pose", [0] * 6, [0] * 5, 4)
    with pytest.raises(UsageError):
        us.linear_path("pose", [0] * 6, [1] * 6, 0)


def write_csv(path, header, rows):
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return str(path)


def test_read_trajectory_kinds(tmp_path, rpr):
    # Pose columns in any order are reordered to x, y, z, roll, pitch, yaw.
    f = write_csv(tmp_path / "pose.csv", ["t", "yaw", "x", "y", "z", "roll", "pitch"],
                  [[0, 0.3, 0.02, 0.01, 0, 0, 0], [1, 0.4, 0.03, 0.01, 0, 0, 0]])
    p = us.read_trajectory(f, rpr, rpr.actuators)
    assert p.kind == "pose" and p.columns == POSE
    assert np.allclose(p.values[1], [0.03, 0.01, 0, 0, 0, 0.4])
    f = write_csv(tmp_path / "act.csv", ["t", "R1_base", "R2_base"], [[0, 0, 0], [1, 0.1, 0.2]])
    p = us.read_trajectory(f, rpr, rpr.actuators)
    assert p.kind == "actuators" and p.columns == ("R1_base", "R2_base")
    f = write_csv(tmp_path / "q.csv", ["t"] + [f"q{i}" for i in range(7)],
                  [[0] + [0.0] * 7, [1] + [0.01] * 7])
    p = us.read_trajectory(f, rpr, rpr.actuators)
    assert p.kind == "q" and p.values.shape == (2, 7)


@pytest.mark.parametrize(
    ("header", "rows"),
    [(["t", "x", "y", "bogus"], [[0, 0, 0, 0], [1, 0, 0, 0]]),          # unknown column
     (["time", "x", "y", "z", "roll", "pitch", "yaw"], [[0] * 7, [1] * 7]),  # no t column
     (["t", "x", "y", "z", "roll", "pitch", "yaw"], [[0] * 7, [0] * 7]),     # t not increasing
     (["t", "x", "y", "z", "roll", "pitch", "yaw"], [[0] * 7, [1, "nan", 0, 0, 0, 0, 0]]),
     (["t", "x", "y", "z", "roll", "pitch", "yaw"], [[0] * 7, [1, "abc", 0, 0, 0, 0, 0]]),
     (["t", "x", "y", "z", "roll", "pitch", "yaw"], [[0] * 7]),              # one row
     (["t", "q0", "q1"], [[0, 0, 0], [1, 0, 0]])],                           # not all q
)
def test_bad_trajectories_are_usage_errors(tmp_path, rpr, header, rows):
    f = write_csv(tmp_path / "bad.csv", header, rows)
    with pytest.raises(UsageError):
        us.read_trajectory(f, rpr, rpr.actuators)


def test_missing_trajectory_file_is_a_usage_error(tmp_path, rpr):
    with pytest.raises(UsageError):
        us.read_trajectory(str(tmp_path / "nope.csv"), rpr, rpr.actuators)


def test_sweep_csv_output_has_a_header_and_one_row_per_sample(tmp_path, rpr):
    res = us.sweep(rpr, us.linear_path("pose", [0.02, 0.01, 0, 0, 0, 0.3],
                                       [0.02, 0.01, 0, 0, 0, 0.32], 2), refine=False)
    out = tmp_path / "series.csv"
    res.write_csv(str(out))
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t", "R1_base", "R2_base", "R3_base", "x", "y", "z", "roll", "pitch",
                       "yaw", "pose_deviation", *res.series, "assembled"]
    assert len(rows) == 1 + res.t.size
    assert [float(r[0]) for r in rows[1:]] == pytest.approx(list(res.t))
    # the platform pose of each sample, in the convention of the path: (0.02, 0.01, yaw)
    yaws = [float(r[rows[0].index("yaw")]) for r in rows[1:]]
    assert yaws == pytest.approx([0.3, 0.31, 0.32], abs=1e-9)
    assert all(float(r[rows[0].index("x")]) == pytest.approx(0.02, abs=1e-9) for r in rows[1:])


def test_trajectory_with_a_duplicate_column_is_refused(tmp_path):
    p = tmp_path / "dup.csv"
    p.write_text("t,x,x\n0,1,2\n1,2,3\n")
    with pytest.raises(us.UsageError, match=r"dup\.csv: column 'x' appears more than once"):
        us.read_trajectory(str(p), us.load("3rps"), ())


def test_trajectory_errors_name_the_file(tmp_path):
    p = tmp_path / "back.csv"
    p.write_text("t,R1\n0,0\n0,0.1\n")
    with pytest.raises(us.UsageError, match=r"back\.csv: path parameter t must be strictly"):
        us.read_trajectory(str(p), us.load("3rps"), ("R1",))


def test_actuator_path_must_drive_exactly_the_actuators(tmp_path):
    # A trajectory that gives only P1 and P2 of the 3-RPS (actuators P1, P2, P3) would leave P3
    # free while analysing it as actuated: refused, naming both sets.
    mech = us.load("3rps")
    p = tmp_path / "two.csv"
    p.write_text("t,P1,P2\n0,0,0\n1,0.01,0.01\n", encoding="utf-8")
    path = us.read_trajectory(str(p), mech, mech.actuators)
    with pytest.raises(UsageError, match="drives P1, P2 but the actuators are P1, P2, P3"):
        us.sweep(mech, path)
    # The same joints named as the actuators are accepted.
    res = us.sweep(mech, path, actuators=["P1", "P2"])
    assert res.complete


# -- named pose paths: the free coordinates not named are held (issue 23 §1) ---------------------


def test_3rps_named_z_sweep_holds_roll_and_pitch_at_every_sample():
    # z 0.3 -> 0.4 names one of the 3-RPS's free coordinates (z, roll, pitch): roll and pitch
    # are held at the drawn pose's 0 (models/3rps/README.md). At zero tilt R = Rz(yaw) and
    # t_i . A_i = t_i . p + rp sin(yaw) = 0 for the three limbs; summed (sum t_i = 0): yaw = 0,
    # then x = y = 0. So every sample is the pure z move (0, 0, z, 0, 0, 0).
    mech = us.load("3rps")
    res = us.sweep(mech, us.linear_path("pose", {"z": 0.3}, {"z": 0.4}, 8), refine=False)
    assert res.complete
    want = np.zeros((9, 6))
    want[:, 2] = np.linspace(0.3, 0.4, 9)
    np.testing.assert_allclose(res.platform_pose, want, atol=1e-10)
    assert res.pose_given == ("z",) and res.pose_followed == ("x", "y", "yaw")
    assert res.pose_held == pytest.approx({"roll": 0.0, "pitch": 0.0}, abs=1e-12)
    d = res.to_dict()["pose"]
    assert d["given"] == ["z"] and d["followed"] == ["x", "y", "yaw"]
    assert set(d["held"]) == {"roll", "pitch"}
    assert res.path_columns == ("z",)  # the path as given


def test_3rps_analyse_sweep_and_map_agree_on_a_named_pose_from_a_tilted_start():
    # From a start tilted to roll 0.1, pitch -0.05 (z 0.35), the named pose {"z": 0.3} holds
    # that tilt in the single assembly, the sweep's first sample and the map's first cell
    # alike; x, y, yaw follow it (parallel_geometry.rps_followed: t_i . A_i = 0).
    from parallel_geometry import rps_followed

    mech = us.load("3rps")
    start = mech.assemble(pose={"z": 0.35, "roll": 0.1, "pitch": -0.05})
    x, y, yaw = rps_followed(0.3, 0.1, -0.05)
    want = [x, y, 0.3, 0.1, -0.05, yaw]
    single = mech.platform_xyzrpy(mech.assemble(q=start.q, pose={"z": 0.3}))
    res = us.sweep(mech, us.linear_path("pose", {"z": 0.3}, {"z": 0.32}, 2), refine=False,
                   start=start.q)
    grid = us.workspace_map(mech, ["z=0.3:0.32:2"], over="pose", start=start.q,
                            boundaries=False)
    np.testing.assert_allclose(single, want, atol=1e-10)
    np.testing.assert_allclose(res.platform_pose[0], want, atol=1e-10)
    np.testing.assert_allclose(grid.platform_pose[0], want, atol=1e-10)
    assert res.pose_held == pytest.approx({"roll": 0.1, "pitch": -0.05}, abs=1e-10)


def test_a_sweep_says_where_joints_leave_their_file_limits():
    # tests/mechanism/test_joint_limits.py's slider-crank, RB limited to [-0.5, 0.5]: with the
    # crank at θ = TH0 + RA, RB = -asin(A sin θ / B) - θ; sweeping RA from -TH0 to 0 (θ from 0
    # to TH0) RB leaves its limits where θ + asin(A sin θ / B) > 0.5.
    import math

    from slider_crank import SLIDER_CRANK, TH0, A, B

    mech = us.Mechanism.from_urdf_string(
        SLIDER_CRANK.replace('<limit lower="-6.3" upper="6.3"', '<limit lower="-0.5" upper="0.5"'))
    t = np.linspace(0.0, 1.0, 21)
    ra = -TH0 + TH0 * t
    res = us.sweep(mech, us.Path("actuators", t, ra[:, None], ("RA",)), refine=False)
    theta = TH0 + ra
    beyond = theta + np.arcsin(A * np.sin(theta) / B) > 0.5
    assert 0 < beyond.sum() < t.size
    (note,) = [n for n in res.notes if "beyond their file's limits" in n]
    assert f"RB at {int(beyond.sum())} samples (t = {t[beyond].min():.6g} to 1)" in note
    assert "limits are not imposed" in note
    assert math.isclose(res.t[-1], 1.0)
