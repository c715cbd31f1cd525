"""Tests of urdfscrew.continuation: chord Newton along a path closes every loop like assemble."""

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.assembly import ASSEMBLY_TOL, closure_equations
from urdfscrew.continuation import Continuation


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
