"""Tests of urdfscrew.closure.continuation: chord Newton along a path closes loops like assemble."""

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.closure.assembly import POSE_TOL
from urdfscrew.closure.continuation import Continuation
from urdfscrew.closure.equations import ASSEMBLY_TOL, closure_equations
from urdfscrew.formats.models import bundled_model_names


@pytest.mark.parametrize("name", ["3rps", "6ups", "rdelta", "3rpr"])
def test_actuator_path_closes_and_holds_the_actuators(name):
    mech = us.load(name)
    cont = Continuation(mech, "actuators", mech.actuators)
    guess = mech.reference_q()
    k = len(mech.actuators)
    for s in np.linspace(0.0, 0.02, 11):
        values = s * np.cos(np.arange(k))
        st = cont.solve(values, guess)
        # Loops closed to the assembly tolerance, checked independently of the solver.
        r = closure_equations(mech, st.q, jacobian=False).residual
        assert np.abs(r).max() <= ASSEMBLY_TOL * mech.length
        for joint, v in zip(mech.actuators, values, strict=True):
            assert mech.joint_value(st.q, joint) == pytest.approx(v, abs=1e-12)
        # The same assembly mode as the robust solver from the same guess.
        ref = mech.assemble(q=guess, actuators=values)
        assert np.abs(pin.difference(mech.model, ref.q, st.q)).max() < 1e-6
        guess = st.q


def test_pose_path_reaches_the_poses():
    mech = us.load("3rpr")
    cont = Continuation(mech, "pose")
    guess = mech.reference_q()
    fid = mech.model.getBodyId("platform")
    for yaw in np.linspace(0.3, 0.5, 9):
        pose = np.array([0.02, 0.01, 0.0, 0.0, 0.0, yaw])
        st = cont.solve(pose, guess)
        pin.framesForwardKinematics(mech.model, mech.data, st.q)
        m = mech.data.oMf[fid]
        np.testing.assert_allclose(m.translation, pose[:3], atol=1e-9)
        np.testing.assert_allclose(pin.rpy.matrixToRpy(m.rotation), pose[3:], atol=1e-9)
        guess = st.q


def test_unreachable_values_fall_back_and_raise():
    mech = us.load("3rps")
    cont = Continuation(mech, "actuators", mech.actuators)
    with pytest.raises(us.AssemblyError, match="cannot close loop"):
        cont.solve(np.array([10.0, 0.0, 0.0]), mech.reference_q())


# -- pose paths typed to 8 significant digits on lower-mobility platforms ----------------------
def sig8(values) -> np.ndarray:
    return np.array([float(f"{v:.8g}") for v in values])


def rps_pose(z, roll, pitch, rp=0.15):
    """The 3-RPS pose with free z, roll, pitch: each S centre A_i = p + R rp u_i lies in the
    plane of its R joint, t_i . A_i = 0 (t_i the R axis, horizontal), 3 equations for x, y, yaw
    (Newton, numerical Jacobian). They do not involve z: along a z path x, y, yaw stay put."""
    ths = 2 * np.pi * np.arange(3) / 3
    us_ = [np.array([np.cos(t), np.sin(t), 0.0]) for t in ths]
    ts = [np.array([-np.sin(t), np.cos(t), 0.0]) for t in ths]

    def g(v):
        p = np.array([v[0], v[1], z])
        r = pin.rpy.rpyToMatrix(roll, pitch, v[2])
        return np.array([t @ (p + r @ (rp * u)) for t, u in zip(ts, us_, strict=True)])

    v = np.zeros(3)
    for _ in range(30):
        jac = np.array([(g(v + 1e-7 * e) - g(v - 1e-7 * e)) / 2e-7 for e in np.eye(3)]).T
        v = v - np.linalg.solve(jac, g(v))
    return np.array([v[0], v[1], z, roll, pitch, v[2]])


def test_3rps_pose_path_typed_to_8_digits_assembles_every_sample():
    mech = us.load("3rps")
    start = sig8(rps_pose(0.3612345678901, 0.4712345678901, -0.3812345678901))
    end = start.copy()
    end[2] = 0.38123457
    res = us.sweep(mech, us.linear_path("pose", start, end, steps=20), refine=False)
    assert res.failed == ()
    path = us.linear_path("pose", start, end, steps=20)
    for q, target in zip(res.q, path.values, strict=True):
        p = mech.platform_xyzrpy(q)
        # z, roll, pitch exactly; x, y, yaw those of the motion (constant along the path).
        np.testing.assert_allclose(p[[2, 3, 4]], target[[2, 3, 4]], atol=1e-12 * mech.length)
        np.testing.assert_allclose(p[[0, 1, 5]], rps_pose(*target[[2, 3, 4]])[[0, 1, 5]],
                                   atol=1e-12)
    # The rounding is above the closure tolerance: the exact-pose solver failed every sample.
    dev = np.linalg.norm((rps_pose(*start[[2, 3, 4]]) - start) * [1, 1, 1, 1, 1, mech.length])
    assert dev > ASSEMBLY_TOL * mech.length


def test_continuation_reports_the_pose_deviation():
    mech = us.load("3rrr")  # planar: z = 4e-9 is off the motion, x, y, yaw are free
    cont = Continuation(mech, "pose")
    guess = mech.reference_q()
    for yaw in np.linspace(0.2, 0.3, 6):
        pose = np.array([0.02, 0.01, 4e-9, 0.0, 0.0, yaw])
        st = cont.solve(pose, guess)
        assert st.pose_deviation == pytest.approx(4e-9, rel=1e-6)
        np.testing.assert_allclose(mech.platform_xyzrpy(st)[[0, 1, 5]], pose[[0, 1, 5]],
                                   atol=1e-12 * mech.length)
        guess = st.q
    with pytest.raises(us.AssemblyError, match="z is off the platform's motion by 0.01"):
        cont.solve(np.array([0.02, 0.01, 1e-2, 0.0, 0.0, 0.3]), guess)


def test_3rrr_pose_path_slightly_off_its_plane_assembles_every_sample():
    mech = us.load("3rrr")
    start, end = [0.021234568, 0.011234568, 4e-9, 0, 0, 0.23123457], \
        [0.031234568, 0.0012345679, 4e-9, 0, 0, 0.33123457]
    res = us.sweep(mech, us.linear_path("pose", start, end, steps=20))
    assert res.failed == ()


@pytest.mark.skipif("fivebar" not in bundled_model_names(), reason="no fivebar model")
def test_fivebar_pose_path_typed_to_8_digits_assembles_every_sample():
    # Distal link 1 is the platform (frame at P); free x, y, and its yaw follows:
    # yaw = angle(P - B1) - angle(P0 - B1(P0)), B1 on the circles (A1, l1) and (P, l2), left of
    # A1 -> P; A1 = (-0.1, 0), l1 = 0.2, l2 = 0.25, P0 = (0.03, 0.3) (models/fivebar/README.md).
    a1, l1, l2 = np.array([-0.1, 0.0]), 0.2, 0.25

    def yaw(p):
        def b1(p):
            d = np.linalg.norm(p - a1)
            a = (l1**2 - l2**2 + d**2) / (2 * d)
            u = (p - a1) / d
            return a1 + a * u + np.sqrt(l1**2 - a**2) * np.array([-u[1], u[0]])
        v, v0 = p - b1(p), np.array([0.03, 0.3]) - b1(np.array([0.03, 0.3]))
        return np.arctan2(v[1], v[0]) - np.arctan2(v0[1], v0[0])

    mech = us.load("fivebar")
    p0, p1 = np.array([0.0412345678901, 0.2912345678901]), np.array([0.0413, 0.2914])
    start = sig8([*p0, 0, 0, 0, yaw(p0)])
    end = sig8([*p1, 0, 0, 0, yaw(p1)])
    path = us.linear_path("pose", start, end, steps=20)
    # A straight line in (x, y, yaw) is off the curved motion between its ends; on this short
    # path by less than the limit (checked against the reference), so every sample assembles.
    gap = max(mech.length * abs(yaw(v[:2]) - v[5]) for v in path.values)
    assert ASSEMBLY_TOL * mech.length < gap < 0.5 * POSE_TOL * mech.length
    res = us.sweep(mech, path, refine=False)
    assert res.failed == ()
    for q, target in zip(res.q, path.values, strict=True):
        np.testing.assert_allclose(mech.platform_xyzrpy(q)[:2], target[:2],
                                   atol=1e-12 * mech.length)


def test_follow_assembles_a_run_and_skips_a_sample_that_cannot_be():
    # The run shared by sweeps and maps: every sample closes its loops and holds its values
    # (checked independently of the solver); an unreachable sample in the middle is recorded
    # with its message and a NaN row, and the run goes on from the last assembled sample.
    mech = us.load("3rps")
    cont = Continuation(mech, "actuators", mech.actuators)
    values = np.outer(np.linspace(0.0, 0.02, 7), [1.0, -0.5, 0.25])
    values[3] = [10.0, 0.0, 0.0]  # 10 L beyond the legs' reach
    run = cont.follow(values, mech.reference_q())
    assert run.ok.tolist() == [True, True, True, False, True, True, True]
    assert list(run.errors) == [3] and "cannot close loop" in run.errors[3]
    assert np.isnan(run.q[3]).all()
    for i in np.flatnonzero(run.ok):
        r = closure_equations(mech, run.q[i], jacobian=False).residual
        assert np.abs(r).max() <= ASSEMBLY_TOL * mech.length
        for joint, v in zip(mech.actuators, values[i], strict=True):
            assert mech.joint_value(run.q[i], joint) == pytest.approx(v, abs=1e-12)


def test_a_pose_run_updates_its_step_operator_and_reaches_the_same_poses(monkeypatch):
    # The README's 3-RPS (platform free in z, roll, pitch; x, y, yaw follow) along roll from 0
    # to 0.2 at z = 0.35: with the chord operator updated by Broyden's rule between refreshes
    # (as the actuator runs are), each sample reaches the same configuration as with the
    # operator frozen between refreshes (the solution is isolated: loops closed, z, roll, pitch
    # met), within the assembly tolerance, in fewer chord steps over the run.
    mech = us.load("3rps")
    t = np.linspace(0.0, 1.0, 41)
    values = np.column_stack([np.full_like(t, 0.35), 0.2 * t, np.zeros_like(t)])

    def run():
        cont = Continuation(mech, "pose", ("z", "roll", "pitch"))
        guess = mech.assemble(pose={"z": 0.35, "roll": 0.0, "pitch": 0.0}).q
        states = []
        for v in values:
            st = cont.solve(v, guess)
            states.append(st)
            guess = st.q
        return states

    updated = run()
    frozen_update = Continuation._broyden

    def frozen(self, dx, dr):  # the operator kept as refreshed (the rule before)
        return None

    monkeypatch.setattr(Continuation, "_broyden", frozen)
    frozen_states = run()
    monkeypatch.setattr(Continuation, "_broyden", frozen_update)
    fid = mech.model.getFrameId(mech.platform)
    for a, b, v in zip(updated, frozen_states, values, strict=True):
        assert np.abs(pin.difference(mech.model, a.q, b.q)).max() < 1e-8
        assert np.abs(closure_equations(mech, a.q).residual).max() <= ASSEMBLY_TOL * mech.length
        pin.framesForwardKinematics(mech.model, mech.data, a.q)
        m = mech.data.oMf[fid]
        assert m.translation[2] == pytest.approx(v[0], abs=1e-9)
        np.testing.assert_allclose(pin.rpy.matrixToRpy(m.rotation)[:2], v[1:], atol=1e-9)
    assert sum(s.iterations for s in updated) < sum(s.iterations for s in frozen_states)
