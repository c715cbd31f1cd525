"""Mounting (mounting.py): the assembly nearest a drawn configuration that is open."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import reader_fixtures as fx
import urdfscrew as us
from urdfscrew.closure.equations import closure_residual
from urdfscrew.closure.mounting import Mounting, mount


def _load_epr(tmp_path, mech: fx.Mech) -> us.Mechanism:
    files = fx.write(tmp_path, fx.epr_files(mech))
    return us.load(str(files["robot.urdf"]), platform=mech.platform)


@pytest.mark.parametrize("make", [fx.five_bar, fx.delta, fx.spherical_3rrr])
def test_mount_closes_and_stays_near_the_drawing(tmp_path, make):
    spec = make()
    m = _load_epr(tmp_path, spec)
    q0 = m.reference_q()
    drawn = float(np.abs(closure_residual(m, q0)).max())
    assert m.needs_mounting and drawn > 0.3 * m.length
    state, info = mount(m)
    assert isinstance(info, Mounting)
    assert float(np.abs(closure_residual(m, state.q)).max()) <= 1e-9 * m.length
    assert info.drawn_residual == pytest.approx(drawn)
    # q = δ closes the loops (the fixture's construction), so the nearest assembly is at most
    # |δ| from the drawing; the one found must not be farther than that (with margin)
    delta = np.linalg.norm(list(spec.offsets.values()))
    assert info.distance <= 1.5 * delta
    assert info.distance == pytest.approx(np.linalg.norm(pin.difference(m.model, q0, state.q)))
    # the mounted configuration is the reference now; mounting is done once
    assert not m.needs_mounting and m.mounting is info
    np.testing.assert_allclose(m.reference_q(), state.q)


def test_default_assembly_mounts_and_reports(tmp_path):
    m = _load_epr(tmp_path, fx.five_bar())
    a = us.analyse(m, finite=False)
    assert a.mounting is not None and a.mounting.residual <= 1e-9 * m.length
    d = a.to_dict()["configuration"]["mounting"]
    assert d["restarts"] == a.mounting.restarts and d["drawn_residual"] > 0.03
    # holding actuators starts from the mounted configuration
    acts = {"mot1": m.joint_value(m.reference_q(), "mot1") + 0.05,
            "mot2": m.joint_value(m.reference_q(), "mot2") - 0.05}
    s = m.assemble(actuators=acts)
    assert s.residual <= 1e-9 * m.length
    assert m.joint_value(s.q, "mot1") == pytest.approx(acts["mot1"])


def test_urdfscrew_files_are_not_mounted():
    m = us.load("fivebar")
    assert not m.needs_mounting
    us.analyse(m, finite=False)
    assert m.mounting is None


def test_many_legs_mount(tmp_path):
    # 72 velocity coordinates, 16 closures. The parts are independent mechanisms on one base,
    # so the mechanism mobility is the sum of theirs (derived in test_epr_format.py): two
    # Delta-like 9 each and six 5-bars 2 each, 30 in all; the platform (the first Delta's)
    # keeps its 3T.
    spec = fx.many_legs()
    m = _load_epr(tmp_path, spec)
    assert m.model.nv == 72 and len(m.loop_joints) == 16
    a = us.analyse(m, actuators=[], finite=False)
    assert a.configuration.residual <= 1e-9 * m.length
    assert (a.mobility.dof, a.mobility.motion_type, a.mobility.mechanism) == (3, "3T0R", 30)


def test_unmountable_is_one_assembly_error(tmp_path):
    spec = fx.five_bar()
    spec.closures[0].frame[:3, 3] += (3.0, 0.0, 0.0)  # frame B 3 m off: out of reach
    files = fx.epr_files(spec)
    # keep frame A where the legs can reach; move only B: rewrite A from the unshifted spec
    good = fx.epr_files(fx.five_bar())["robot.urdf"]
    a_line = next(ln for ln in good.split("</joint>") if '<child link="closedloop1_A"/>' in ln)
    bad_a = next(ln for ln in files["robot.urdf"].split("</joint>")
                 if '<child link="closedloop1_A"/>' in ln)
    files["robot.urdf"] = files["robot.urdf"].replace(bad_a, a_line)
    paths = fx.write(tmp_path, files)
    m = us.load(str(paths["robot.urdf"]))
    with pytest.raises(us.AssemblyError, match="cannot mount the mechanism") as err:
        m.assemble()
    assert "\n" not in str(err.value) and "closedloop1_A~closedloop1_B" in str(err.value)
    assert m.needs_mounting


def test_sweep_of_a_file_drawn_open_starts_from_its_mounting(tmp_path):
    m = _load_epr(tmp_path, fx.five_bar())
    probe = _load_epr(tmp_path / "probe", fx.five_bar())
    state, _ = mount(probe)
    a0 = [probe.joint_value(state.q, "mot1"), probe.joint_value(state.q, "mot2")]
    path = us.linear_path("actuators", a0, [a0[0] + 0.05, a0[1] - 0.05], 4)
    result = us.sweep(m, path)
    assert result.complete and m.mounting is not None
