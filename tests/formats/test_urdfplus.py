"""The URDF+ reader: <loop> and <coupling> (Chignoli et al. 2024) into loop joints and mimics.

Fixtures: the bundled 5-bar, rotational Delta and Agile Eye redrawn so that they are NOT
assembled at q = 0 (closed_chain_fixtures.unassembled), written as URDF+. Expected mobilities
are derived by hand (see closed_chain_fixtures): 5-bar 2 (planar Grübler 3·4 − 2·5; its platform,
distal link 1, gets from limb 1 the span of two parallel z-lines: one rotation and one
translation, 1T1R), Delta 3T (the seed's Example 4), Agile Eye 3R (spherical Grübler 3·7 − 2·9).

Mounting from the drawn configuration is another helper's work; until it lands these tests
start assembly from an explicit q: the exact closure of the redrawn joints, scaled by 0.6.
"""

from __future__ import annotations

import numpy as np
import pytest

import closed_chain_fixtures as ccf
import urdfscrew as us
from urdfscrew.analysis.mechanism_analysis import analyse
from urdfscrew.cli.main import main
from urdfscrew.closure.equations import closure_residual
from urdfscrew.errors import AssemblyError, ModelError

#: (model, platform DOF, translations, rotations), derived by hand (module docstring).
EXPECTED = [("fivebar", 2, 1, 1), ("rdelta", 3, 3, 0), ("agileeye", 3, 0, 3)]


def write(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def start_q(mech, model: str) -> np.ndarray:
    q = mech.reference_q()
    for joint, angle in ccf.TURNED[model].items():
        q[mech.model.joints[mech.model.getJointId(joint)].idx_q] = -0.6 * angle
    return q


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("urdfplus")
    out = {}
    for model, *_ in EXPECTED:
        ours = ccf.unassembled(ccf.rendered(model), ccf.TURNED[model])
        out[model] = (write(d, f"{model}.urdf", ours),
                      write(d, f"{model}_plus.urdf", ccf.urdfplus_text(ours)),
                      write(d, f"{model}_acdc.urdf", ccf.urdfplus_text(ours, misspelt=True)))
    return out


@pytest.mark.parametrize(("model", "dof", "nt", "nr"), EXPECTED)
def test_same_mechanism_same_analysis(files, model, dof, nt, nr):
    ours_path, plus_path, _ = files[model]
    plus = us.load(plus_path, platform="platform")
    ours = us.load(ours_path)
    assert plus.reader == "urdfplus" and ours.reader == "urdfscrew"
    assert [lj.name for lj in plus.loop_joints] == [lj.name for lj in ours.loop_joints]
    # Not assembled where it is drawn.
    assert np.abs(closure_residual(plus, plus.reference_q())).max() > 1e-3
    conf = plus.assemble(start_q(plus, model))
    assert conf.residual < 1e-9
    a_plus = analyse(plus, conf, actuators=[])
    a_ours = analyse(ours, conf, actuators=[])
    m = a_plus.mobility
    assert (m.dof, m.translations, m.rotations) == (dof, nt, nr)
    assert a_plus.mobility.to_dict() == a_ours.mobility.to_dict()


@pytest.mark.parametrize(("model", "dof", "nt", "nr"), EXPECTED)
def test_drawn_open_files_are_mounted_by_default(files, model, dof, nt, nr):
    # URDF+ files are drawn as their authors left them: the default assembly mounts them (the
    # homotopy from the drawing), reported as for the other formats drawn open.
    plus = us.load(files[model][1], platform="platform")
    conf = plus.assemble()
    assert plus.mounting is not None and plus.mounting.drawn_residual > 1e-3
    assert conf.residual < 1e-9
    m = analyse(plus, conf, actuators=[]).mobility
    assert (m.dof, m.translations, m.rotations) == (dof, nt, nr)


def test_acdc4robot_dialect_reads_the_same(files):
    _, plus_path, acdc_path = files["fivebar"]
    a = us.load(plus_path, platform="platform")
    b = us.load(acdc_path, platform="platform")
    assert b.reader == "urdfplus"
    assert a.loop_joints == b.loop_joints


def test_loop_maps_onto_a_loop_joint(tmp_path):
    text = ccf.robot_text(loop='<loop name="L" type="prismatic"><predecessor link="a">'
                          '<origin xyz="0.1 0 0" rpy="0 0 0.5"/></predecessor>'
                          '<successor link="b"/><axis xyz="0 2 0"/></loop>')
    mech = us.load(write(tmp_path, "p.urdf", text), platform="b")
    (lj,) = mech.loop_joints
    assert (lj.type, lj.link1, lj.link2) == ("prismatic", "a", "b")
    assert lj.xyz1 == (0.1, 0.0, 0.0) and lj.rpy1 == (0.0, 0.0, 0.5)
    assert lj.xyz2 == (0.0, 0.0, 0.0) and lj.rpy2 == (0.0, 0.0, 0.0)   # origin omitted
    assert lj.axis == (0.0, 1.0, 0.0)


def test_axis_defaults_to_x_as_in_the_parser(tmp_path):
    text = ccf.robot_text(loop='<loop name="L" type="revolute"><predecessor link="a"/>'
                          '<successor link="b"/></loop>')
    (lj,) = us.load(write(tmp_path, "p.urdf", text), platform="b").loop_joints
    assert lj.axis == (1.0, 0.0, 0.0)


def test_coupling_is_a_mimic_joint(tmp_path, files):
    # The 5-bar's two base joints geared 1 : -1: one constraint on the 2-DOF linkage -> 1.
    text = open(files["fivebar"][1]).read().replace(
        "</robot>", '<coupling name="gear"><predecessor link="proximal1"/>'
        '<successor link="proximal2"/><ratio value="-1"/></coupling></robot>')
    mech = us.load(write(tmp_path, "c.urdf", text), platform="platform")
    assert mech.mimic == {"R2_base": ("R1_base", -1.0, 0.0)}
    conf = mech.assemble(start_q(mech, "fivebar"))
    q = conf.q
    idx = {n: mech.model.joints[mech.model.getJointId(n)].idx_q for n in ("R1_base", "R2_base")}
    assert q[idx["R2_base"]] == pytest.approx(-q[idx["R1_base"]])
    # The mechanism's own mobility (closure null space with the coupling): 2 - 1.
    assert analyse(mech, conf, actuators=[]).mobility.mechanism == 1


def test_coupling_through_two_joints_refused(tmp_path, files):
    text = open(files["fivebar"][1]).read().replace(
        "</robot>", '<coupling name="belt"><predecessor link="proximal1"/>'
        '<successor link="distal2"/><ratio value="2"/></coupling></robot>')
    with pytest.raises(ModelError, match=r"coupling name='belt'.*2 on the successor side"):
        us.load(write(tmp_path, "c.urdf", text))


BAD = [
    ('<loop name="L" type="spherical"><predecessor link="a"/><successor link="b"/></loop>',
     r"<loop name='L'> has type 'spherical'; URDF\+ loop types are revolute, continuous"),
    ('<loop name="L"><predecessor link="a"/><successor link="b"/></loop>',
     r"<loop name='L'> has no type attribute"),
    ('<loop name="L" type="fixed"><predecessor link="nope"/><successor link="b"/></loop>',
     r"<loop name='L'>: predecessor link 'nope' does not exist"),
    ('<loop name="L" type="fixed"><predecessor link="a"/></loop>',
     r"<loop name='L'> has no <successor link=...>"),
    ('<loop name="L" type="fixed"><predecessor link="a"><origin xyz="1 2"/></predecessor>'
     '<successor link="b"/></loop>', r"<loop name='L'> predecessor origin xyz='1 2' must have 3"),
    ('<loop name="L" type="revolute"><predecessor link="a"/><successor link="b"/>'
     '<axis xyz="0 0 0"/></loop>', r"<loop name='L'> axis='0 0 0' is a zero vector"),
    ('<loop name="L" type="revolute"><predecessor link="a"/><successor link="b"/><axis/></loop>',
     r"<loop name='L'>: <axis> has no xyz attribute"),
    ('<loop type="fixed"><predecessor link="a"/><successor link="b"/></loop>',
     r"a <loop> has no name attribute"),
    ('<loop name="j1" type="fixed"><predecessor link="a"/><successor link="b"/></loop>',
     r"<loop name='j1'>: the name is already used"),
    ('<loop name="L" type="fixed"><predecessor link="a"/><successor link="a"/></loop>',
     r"joins link 'a' to itself"),
    ('<coupling name="C"><predecessor link="a"/><successor link="b"/></coupling>',
     r"<coupling name='C'> needs <ratio value"),
    ('<coupling name="C"><predecessor link="a"/><successor link="b"/><ratio value="x"/>'
     '</coupling>', r"<coupling name='C'> ratio='x' is not 1 numbers"),
]


@pytest.mark.parametrize(("element", "message"), BAD)
def test_bad_input_is_one_line_exit_1(tmp_path, capsys, element, message):
    path = write(tmp_path, "bad.urdf", ccf.robot_text(loop=element))
    with pytest.raises(ModelError, match=message):
        us.load(path)
    assert main(["analyse", path]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("urdfscrew: error: ")
    assert "bad.urdf" in err


def test_closure_that_cannot_be_mounted(tmp_path, capsys):
    # Two links on revolute joints 0.2 apart whose loop frames would need to be 5 apart.
    element = ('<loop name="far" type="fixed"><predecessor link="a"><origin xyz="5 0 0"/>'
               '</predecessor><successor link="b"/></loop>')
    path = write(tmp_path, "far.urdf", ccf.robot_text(loop=element))
    mech = us.load(path, platform="b")
    with pytest.raises(AssemblyError):
        mech.assemble()
    assert main(["analyse", path]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("urdfscrew: error: ")


def test_plain_urdf_still_goes_to_the_urdfscrew_reader(files):
    assert us.load(files["fivebar"][0]).reader == "urdfscrew"
