"""Batched forward kinematics equals Pinocchio's, configuration by configuration."""

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.formats.models import SERIAL_ROBOTS, bundled_model_names, example_robot_data_robots
from urdfscrew.mechanism.batched_kinematics import BatchedKinematics
from urdfscrew.mechanism.pinocchio_adapter import twists_from_jacobian

MODELS = [*bundled_model_names(), "ur5"]
needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")
#: MODELS, the example-robot-data robots skipped when it is not installed.
PARAMS = [pytest.param(n, marks=needs_erd) if n in SERIAL_ROBOTS else n for n in MODELS]


@pytest.mark.parametrize("name", PARAMS)
def test_placements_and_joint_screws_match_pinocchio(name):
    mech = us.load(name)
    model, data = mech.model, mech.data
    kin = BatchedKinematics(model)
    assert kin.supported  # every bundled model has revolute and prismatic joints only
    rng = np.random.default_rng(len(name))
    qs = np.array([pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
                   for _ in range(5)]) + 0.0 * rng.normal()
    rot, pos = kin.placements(qs)
    tw = kin.twists(rot, pos)
    for i, q in enumerate(qs):
        pin.computeJointJacobians(model, data, q)
        for j in range(1, model.njoints):
            np.testing.assert_allclose(rot[i, j], data.oMi[j].rotation, atol=1e-12)
            np.testing.assert_allclose(pos[i, j], data.oMi[j].translation, atol=1e-12)
        jac = np.asarray(data.J).reshape(6, model.nv)
        np.testing.assert_allclose(tw[i], twists_from_jacobian(jac[None])[0], atol=1e-12)


@pytest.mark.parametrize("name", ["3rps", "6ups", "3upu", "rdelta"])
def test_gather_equals_the_pinocchio_gather(name):
    mech = us.load(name)
    plan = BatchPlan(mech)
    q0 = mech.assemble().q
    qs = q0[None] + 0.01 * np.random.default_rng(0).normal(size=(4, q0.size))
    rows, centres = plan.gather(qs)
    plan.kinematics.supported = False  # the per-configuration Pinocchio path
    rows_p, centres_p = plan.gather(qs)
    np.testing.assert_allclose(rows, rows_p, atol=1e-12)
    np.testing.assert_allclose(centres, centres_p, atol=1e-12)
