"""The onshape-to-robot reader (onshape_format): closing_<name>_1/_2 frame pairs.

Expected mobilities are derived by hand (see tests/test_epr_format.py for the same three
mechanisms); the urdfscrew-format twin must give the same analysis.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import reader_fixtures as fx
import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.closure.equations import closure_residual

READER = "onshape-to-robot"


def _summary(a: us.Analysis) -> tuple:
    r = a.mobility
    return r.dof, r.motion_type, r.platform_constraint.order, r.mechanism, r.grubler_kutzbach


def _load(tmp_path, mech: fx.Mech, **kw) -> us.Mechanism:
    path = tmp_path / "robot.urdf"
    path.write_text(fx.onshape_text(mech))
    return us.load(str(path), platform=mech.platform, **kw)


@pytest.mark.parametrize(("make", "expected"), [
    # 5-bar with a point closure at P: planar 3 (5 - 1 - 5) + 5 = 2, 1T1R, order 4; GK 1
    (fx.five_bar, (2, "1T1R", 4, 2, 1)),
    # Delta-like: 3T, couples of order 3, six idle rod spins: 9; GK 9
    (fx.delta, (3, "3T0R", 3, 9, 9)),
    # spherical 3-RRR with two R-R-S limbs: 3R about O, forces through O; GK 1
    (fx.spherical_3rrr, (3, "0T3R", 3, 3, 1)),
])
def test_point_closures_match_the_urdfscrew_twin(tmp_path, make, expected):
    mech = make()
    m = _load(tmp_path, mech)
    assert m.reader == READER
    assert all(lj.type == "spherical" for lj in m.loop_joints)
    assert {lj.name for lj in m.loop_joints} == {f"closing_{c.name}" for c in mech.closures}
    drawn = float(np.abs(closure_residual(m, m.reference_q())).max()) / m.length
    assert drawn > 0.3  # drawn open: it must be mounted
    a = us.analyse(m, finite=False)
    assert a.configuration.residual <= 1e-9 * m.length
    assert _summary(a) == expected
    ref = tmp_path / "ref.urdf"
    ref.write_text(fx.urdfscrew_text(mech))
    assert _summary(us.analyse(us.load(str(ref)), finite=False)) == expected


def test_closing_frame_welds(tmp_path):
    # --closing frame: the closure frames coincide, so dist1 and dist2 are welded at P. The
    # 5-bar becomes a four-bar (base, prox1, dist1 = dist2, prox2; 4 revolutes): planar
    # 3 (4 - 1 - 4) + 4 = 1; the coupler's one motion is a rotation about its instantaneous
    # centre (0T1R), constraint order 5. Spatial GK: 6 (5 - 1 - 5) + 4 = -2.
    m = _load(tmp_path, fx.five_bar(), closing="frame")
    assert [lj.type for lj in m.loop_joints] == ["fixed"]
    a = us.analyse(m, finite=False)
    assert _summary(a) == (1, "0T1R", 5, 1, -2)


def test_cli_closing_option_and_reader(tmp_path, capsys):
    path = tmp_path / "robot.urdf"
    path.write_text(fx.onshape_text(fx.five_bar()))
    assert main(["analyse", str(path), "--no-finite", "--json", "--closing", "frame",
                 "--actuators", "mot1"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reader"] == READER and data["mobility"]["mechanism"] == 1
    assert main(["analyse", str(path), "--no-finite", "--closing", "weld"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--closing" in err and "point" in err


def test_lone_closing_frame_is_left_open_with_a_warning(tmp_path):
    text = fx.onshape_text(fx.five_bar()).replace("closing_coupler_2", "closing_other_2")
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    m = us.load(str(path))
    assert m.reader == READER and not m.loop_joints
    assert any("closing_coupler_1 (no closing_coupler_2)" in w for w in m.warnings)


def test_closure_looking_frames_without_closure_info_warn(tmp_path, capsys):
    # example-parallel-robots frames but no YAML: a tree, with a warning that says so
    files = fx.epr_files(fx.five_bar())
    (tmp_path / "robot.urdf").write_text(files["robot.urdf"])
    m = us.load(str(tmp_path / "robot.urdf"))
    assert m.reader == "urdfscrew" and not m.loop_joints
    assert any("look like closure frames" in w and "analysed as an open tree" in w
               for w in m.warnings)


def test_pair_on_one_body_is_refused(tmp_path, capsys):
    text = fx.onshape_text(fx.five_bar()).replace(
        '<parent link="dist2"/><child link="closing_coupler_2"/>',
        '<parent link="dist1"/><child link="closing_coupler_2"/>')
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    assert main(["analyse", str(path), "--no-finite"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "same rigid body ('dist1')" in err


def test_closure_that_cannot_be_mounted(tmp_path, capsys):
    import re

    text = re.sub(r'(<child link="closing_coupler_2"/><origin xyz=")[^"]*', r"\g<1>10 0 0",
                  fx.onshape_text(fx.five_bar()))
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    assert main(["analyse", str(path), "--no-finite"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "closing_coupler" in err
