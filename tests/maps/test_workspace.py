"""Workspace maps against independent references, and their reproducibility.

- Planar 3-RPR with prismatic actuators at fixed orientation: the direct singularity locus in
  (x, y) is where the three legs' lines are concurrent or parallel (derived below); every
  boundary point lies on it, and the cells on either side are on opposite sides of it.
- 3-RPS actuator map: the reachable set ends at folds of the closure with the actuators held
  (checked by a finite-difference Jacobian), and the points there are DKS.
- Serial, local processes, other chunkings and a Dask LocalCluster give identical arrays.
"""

import math

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.closure.equations import closure_residual
from urdfscrew.errors import UsageError
from urdfscrew.maps.workspace import workspace_map

# The bundled 3rpr's geometry (models/3rpr/README.md): base joints B_i = rb (cos θ_i, sin θ_i),
# platform joints A_i = (x, y) + rp (cos(θ_i + φ), sin(θ_i + φ)), θ_i = 2π(i−1)/3.
RB, RP = 0.4, 0.15
PHI = 0.3


def leg_lines_det(x: float, y: float, phi: float = PHI) -> float:
    """det of the legs' line coordinates (a_i, b_i, c_i), a_i x + b_i y + c_i = 0.

    With the prismatic joints actuated, locking them leaves each leg an R-R dyad, whose only
    force on the platform is along the leg's line. The platform is uncontrolled exactly when
    the three leg forces do not span the planar wrenches: three lines of the plane are
    concurrent or parallel iff the 3×3 matrix of their coefficients is singular.
    """
    rows = []
    for i in range(3):
        th = 2 * math.pi * i / 3
        b = np.array([RB * math.cos(th), RB * math.sin(th)])
        a = np.array([x + RP * math.cos(th + phi), y + RP * math.sin(th + phi)])
        d = a - b
        n = np.array([-d[1], d[0]])  # the line's normal
        rows.append([n[0], n[1], -n @ b])
    return float(np.linalg.det(np.array(rows)))


def distance_to_locus(x: float, y: float) -> float:
    """First-order distance to det = 0: |det| / |∇det| (central differences)."""
    h = 1e-7
    gx = (leg_lines_det(x + h, y) - leg_lines_det(x - h, y)) / (2 * h)
    gy = (leg_lines_det(x, y + h) - leg_lines_det(x, y - h)) / (2 * h)
    return abs(leg_lines_det(x, y)) / math.hypot(gx, gy)


@pytest.fixture(scope="module")
def rpr():
    return us.load("3rpr", {"actuation": "P"})


@pytest.fixture(scope="module")
def rpr_map(rpr):
    # x from 0.15 to 0.3 crosses the locus (a closed curve of radius about 0.26 at φ = 0.3).
    return workspace_map(rpr, ["x=0.15:0.3:6", "y=-0.05:0.05:3"], over="pose",
                         fixed={"yaw": PHI})


def test_rpr_boundary_points_lie_on_the_analytic_locus(rpr, rpr_map):
    m = rpr_map
    assert m.reachable.all()
    dks = [p for p in m.boundaries if p.kind == "DKS"]
    assert len(dks) >= 2
    for p in dks:
        x, y = p.coordinates
        assert distance_to_locus(x, y) < 1e-6 * rpr.length
        # The platform is where the point says (the pose convention of sweep).
        assert np.allclose(rpr.platform_xyzrpy(p.q)[[0, 1, 5]], [x, y, PHI], atol=1e-9)
        assert p.change == "gained" and len(p.motions) >= 1 and not p.reachable_edge
        # The cells on either side are on opposite sides of the locus, and not singular.
        lo = p.cell
        hi = tuple(i + (1 if k == 0 else 0) for k, i in enumerate(lo)) if p.axis == "x" else \
            tuple(i + (1 if k == 1 else 0) for k, i in enumerate(lo))
        d_lo = leg_lines_det(*m.axes[0].values[[lo[0]]], m.axes[1].values[lo[1]])
        d_hi = leg_lines_det(*m.axes[0].values[[hi[0]]], m.axes[1].values[hi[1]])
        assert d_lo * d_hi < 0
        assert not m.direct[lo] and not m.direct[hi]


def test_rpr_flags_and_fields_match_the_analytic_condition(rpr_map):
    m = rpr_map
    xs, ys = m.axes[0].values, m.axes[1].values
    det = np.array([[leg_lines_det(x, y) for y in ys] for x in xs])
    assert m.index_direct.shape == (6, 3) and m.q.shape[:2] == (6, 3)
    # Far from the locus at every cell (|det| ≥ 1e-4): no cell is flagged, all are 3-DOF.
    assert np.abs(det).min() > 1e-4
    assert not m.direct.any() and np.all(m.dof == 3) and np.all(m.locked_dof == 0)
    # The smallest direct index on each x line is at a cell next to the sign change.
    for j in range(3):
        change = int(np.nonzero(np.diff(np.sign(det[:, j])))[0][0])
        assert int(np.argmin(m.index_direct[:, j])) in (change, change + 1)


def fd_held_jacobian(mech, q, held):
    """The closure Jacobian with the ``held`` joints fixed, by central differences."""
    red = mech.rate_reduction(held)
    eps = 1e-6
    cols = []
    for k in range(red.shape[1]):
        dq = red[:, k] * eps
        cols.append((closure_residual(mech, pin.integrate(mech.model, q, dq))
                     - closure_residual(mech, pin.integrate(mech.model, q, -dq))) / (2 * eps))
    return np.array(cols).T


@pytest.fixture(scope="module")
def rps():
    return us.load("3rps")


@pytest.fixture(scope="module")
def rps_map(rps):
    return workspace_map(rps, ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"], over="actuators",
                         chunk_cells=8)


def test_rps_reachable_edge_is_a_dks_fold(rps, rps_map):
    m = rps_map
    assert 0 < m.reachable.sum() < m.reachable.size
    edge = [p for p in m.boundaries if p.reachable_edge]
    assert edge and all(p.kind == "DKS" for p in edge)
    for p in edge:
        s = np.linalg.svd(fd_held_jacobian(rps, p.q, rps.actuators), compute_uv=False)
        assert s[-1] / s[0] < 1e-6  # the held closure loses rank: a fold
        k = [a.name for a in m.axes].index(p.axis)
        nxt = tuple(i + (1 if j == k else 0) for j, i in enumerate(p.cell))
        assert m.reachable[p.cell] != m.reachable[nxt]
        vals = [rps.joint_value(p.q, a) for a in ("P1", "P2")]
        assert np.allclose(vals, p.coordinates, atol=1e-9)
    # A regular reachable cell is far from a fold (the check above can fail).
    i = np.argwhere(m.reachable)[0]
    s = np.linalg.svd(fd_held_jacobian(rps, m.q[tuple(i)], rps.actuators), compute_uv=False)
    assert s[-1] / s[0] > 1e-3
    # Every edge from a reachable to an unreachable cell has its point.
    for k in range(2):
        a = np.moveaxis(m.reachable, k, 0)
        for i0, j in np.argwhere(a[:-1] != a[1:]):
            cell = (i0, j) if k == 0 else (j, i0)
            assert any(p.axis == m.axes[k].name and p.cell == cell for p in edge), cell
    assert m.unreachable[1][0] == int((~m.reachable).sum())


def same_maps(a, b):
    for name, x in a.arrays().items():
        y = b.arrays()[name]
        assert np.array_equal(np.asarray(x), np.asarray(y), equal_nan=True), name
    assert [p.to_dict() for p in a.boundaries] == [p.to_dict() for p in b.boundaries]


def test_identical_for_chunking_and_processes(rps, rps_map):
    axes = ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"]
    same_maps(rps_map, workspace_map(rps, axes, over="actuators", chunk_cells=4096))
    same_maps(rps_map, workspace_map(rps, axes, over="actuators", chunk_cells=4, workers=2))


def test_identical_on_dask_with_a_worker_killed(rps, rps_map, tmp_path):
    distributed = pytest.importorskip("distributed")
    import os
    import signal

    axes = ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        same_maps(rps_map, workspace_map(rps, axes, over="actuators", chunk_cells=4,
                                         executor=client))
        killed = []

        def kill_one(done, total):
            if not killed:  # mid-map: one worker dies; its chunks are retried elsewhere
                pids = client.run(os.getpid)
                pid = sorted(pids.values())[0]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)

        out = tmp_path / "m.zarr"
        got = workspace_map(rps, axes, over="actuators", chunk_cells=4, executor=client,
                            out=str(out), progress=kill_one)
        assert killed
        same_maps(rps_map, got)


class Interrupt(Exception):
    pass


@pytest.mark.parametrize("ext", ["npz", "zarr"])
def test_resume_after_an_interruption(rps, rps_map, tmp_path, ext):
    if ext == "zarr":
        pytest.importorskip("zarr")
    axes = ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"]
    out = str(tmp_path / f"m.{ext}")
    calls = []

    def stop(done, total):
        calls.append(done)
        if len(calls) == 2:
            raise Interrupt

    with pytest.raises(Interrupt):
        workspace_map(rps, axes, over="actuators", chunk_cells=8, out=out, progress=stop)
    again = workspace_map(rps, axes, over="actuators", chunk_cells=8, out=out)
    assert again.resumed_chunks == 2
    same_maps(rps_map, again)
    from urdfscrew.maps.storage import load_map

    same_maps(rps_map, load_map(out))
    with pytest.raises(UsageError, match="holds another map"):
        workspace_map(rps, ["P1=-0.12:0.0:5", "P2=0.0:0.15:5"], over="actuators",
                      chunk_cells=8, out=out)


@pytest.mark.parametrize("kwargs, match", [
    ({"axes": ["yaw=0:1:3"], "over": "actuators"},
     r"not a coordinate of the map \(--over actuators\)"),
    ({"axes": ["P1=0:1:3"], "over": "pose"}, r"not a coordinate of the map \(--over pose\)"),
    ({"axes": ["x=0:1:3"], "over": "wrench"}, "over must be one of"),
    ({"axes": ["z=0:1:3"], "over": "pose", "fixed": {"z": 0.1}}, "both on an axis and fixed"),
    ({"axes": ["x=0:1:3"], "over": "pose", "fixed": {"bogus": 0.1}}, "fixed value 'bogus'"),
    ({"axes": ["z=0:1:3"], "over": "pose", "out": "m.txt"}, "must end in .npz or .zarr"),
    # the 3-RPS moves freely in z, roll, pitch; x follows the motion
    ({"axes": ["x=0:1:3"], "over": "pose"}, "x is not a free coordinate of the platform"),
])
def test_bad_arguments(rps, kwargs, match):
    with pytest.raises(UsageError, match=match):
        workspace_map(rps, **kwargs)


def interrupted(mech, out, axes=("P1=-0.12:0.0:5", "P2=0.0:0.15:4"), after=1, **kw):
    """Start a map of ``mech`` kept in ``out`` and stop it after ``after`` chunks (8 cells)."""
    calls = []

    def stop(done, total):
        calls.append(done)
        if len(calls) == after:
            raise Interrupt

    with pytest.raises(Interrupt):
        workspace_map(mech, list(axes), over="actuators", chunk_cells=8, out=out,
                      progress=stop, **kw)


@pytest.mark.parametrize("ext", ["npz", "zarr"])
def test_a_resume_with_another_xacro_argument_is_refused(rps, rps_map, tmp_path, ext):
    # Issue 22: the same --out with --arg h:=0.45 resumed the chunks of h = 0.35 and mixed the
    # two models (|Δq| 0.28 against a fresh map). h moves the platform: another mechanism.
    if ext == "zarr":
        pytest.importorskip("zarr")
    out = str(tmp_path / f"m.{ext}")
    interrupted(rps, out)
    taller = us.load("3rps", {"h": "0.45"})
    with pytest.raises(UsageError) as info:
        workspace_map(taller, ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"], over="actuators",
                      chunk_cells=8, out=out)
    msg = str(info.value)
    assert "\n" not in msg and out in msg
    assert "the model differs from the one the map was started with" in msg
    assert "xacro arguments h differ" in msg
    # The store is untouched: the original model resumes it, identical to a fresh map.
    again = workspace_map(rps, ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"], over="actuators",
                          chunk_cells=8, out=out)
    assert again.resumed_chunks == 1
    same_maps(rps_map, again)


def test_a_resume_from_an_edited_file_is_refused(tmp_path):
    from urdfscrew.formats.models import read_model_text, resolve_model

    text = read_model_text(resolve_model("3rps"))
    model = tmp_path / "robot.urdf"
    model.write_text(text)
    out = str(tmp_path / "m.npz")
    interrupted(us.load(str(model)), out)
    # The first revolute joint's origin moved by 1 mm along z, nothing else.
    import xml.etree.ElementTree as ET

    root = ET.fromstring(text)
    joint = next(j for j in root.iter("joint") if j.get("type") == "revolute")
    origin = joint.find("origin")
    xyz = [float(v) for v in origin.get("xyz").split()]
    origin.set("xyz", " ".join(repr(v + (0.001 if i == 2 else 0.0)) for i, v in enumerate(xyz)))
    model.write_text(ET.tostring(root, encoding="unicode"))
    with pytest.raises(UsageError, match="the model differs from the one the map was started"
                       r" with \(its file or the reader options changed\)"):
        workspace_map(us.load(str(model)), ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"],
                      over="actuators", chunk_cells=8, out=out)


@pytest.mark.parametrize("change, words", [
    ({"tol": 1e-7}, "the rank tolerance differs (the map was started with 1e-09)"),
    ({"actuators": ["P1", "P2", "R3"]}, "the actuators differ (the map was started with P1, P2,"
                                        " P3)"),
])
def test_a_resume_with_other_options_says_which(rps, tmp_path, change, words):
    out = str(tmp_path / "m.npz")
    interrupted(rps, out, axes=("P1=-0.12:0.0:5", "P2=0.0:0.15:4"))
    with pytest.raises(UsageError) as info:
        workspace_map(rps, ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"], over="actuators",
                      chunk_cells=8, out=out, **change)
    assert words in str(info.value)
    assert "model differs" not in str(info.value)


def test_a_resume_by_another_version_is_refused(rps, tmp_path, monkeypatch):
    import urdfscrew.maps.workspace as ws

    out = str(tmp_path / "m.npz")
    interrupted(rps, out)
    real = ws.software_versions()
    monkeypatch.setattr(ws, "software_versions", lambda: {**real, "urdfscrew": "99.0"})
    with pytest.raises(UsageError, match="started by another version"):
        workspace_map(rps, ["P1=-0.12:0.0:5", "P2=0.0:0.15:4"], over="actuators",
                      chunk_cells=8, out=out)


def test_the_fingerprint_follows_the_mechanism_only(rps):
    from urdfscrew.formats.models import read_model_text, resolve_model
    from urdfscrew.maps.workspace import mechanism_fingerprint

    fp = mechanism_fingerprint(rps)
    assert fp == mechanism_fingerprint(us.load("3rps"))  # another load of the same file
    assert fp == mechanism_fingerprint(us.load("3rps", {"h": "0.35"}))  # the default, given
    assert fp != mechanism_fingerprint(us.load("3rps", {"h": "0.45"}))
    # A comment and a visual change no number of a map (Pinocchio's model holds neither):
    # the same fingerprint; a moved joint does change it.
    import xml.etree.ElementTree as ET

    text = read_model_text(resolve_model("3rps"))
    plain = mechanism_fingerprint(us.Mechanism.from_urdf_string(text, "3rps"))
    root = ET.fromstring(text)
    base = next(ln for ln in root.iter("link") if ln.get("name") == "base")
    ET.SubElement(ET.SubElement(ET.SubElement(base, "visual"), "geometry"), "box",
                  size="1 1 1")
    root.append(ET.Comment("a note"))
    decorated = us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"), "3rps")
    assert mechanism_fingerprint(decorated) == plain
    origin = next(j for j in root.iter("joint") if j.get("type") == "prismatic").find("origin")
    origin.set("rpy", "0 0 0.001")
    moved = us.Mechanism.from_urdf_string(ET.tostring(root, encoding="unicode"), "3rps")
    assert mechanism_fingerprint(moved) != plain
    # Assembling (which may mount a mechanism drawn open) does not change it.
    rps.assemble()
    assert mechanism_fingerprint(rps) == fp


@pytest.mark.parametrize("name, args", [("3rps", None), ("6ups", None),
                                        ("3rpr", {"actuation": "P"})])
def test_platform_poses_batched_are_pinocchios(name, args):
    # The cells' platform poses in one batch (no per-cell Pinocchio call), against Pinocchio's
    # forward kinematics of each configuration, the frame's placement read back as xyz + rpy.
    from urdfscrew.maps.workspace import platform_poses

    mech = us.load(name, args)
    # one-freedom joints only (the batched kinematics' domain): any reals are a q
    qs = np.random.default_rng(3).uniform(-1.0, 1.0, (7, mech.model.nq))
    fid = mech.model.getBodyId(mech.platform)
    for q, got in zip(qs, platform_poses(mech, qs), strict=True):
        pin.framesForwardKinematics(mech.model, mech.data, q)
        m = mech.data.oMf[fid]
        np.testing.assert_allclose(got[:3], m.translation, atol=1e-12)
        np.testing.assert_allclose(pin.rpy.rpyToMatrix(*got[3:]), m.rotation, atol=1e-12)
