"""An analysis prints short: its headline, not its systems and arrays (issue 27 §2)."""

import urdfscrew as us


def test_an_analysis_prints_in_one_short_line():
    # README (models): the 3-RPS has 3 DOF, 1T2R, with its sliders P1..P3 actuated
    text = repr(us.analyse(us.load("3rps"), finite=False))
    assert len(text) < 200 and "\n" not in text, text
    assert text == ("Analysis(model='3rps', dof=3, motion_type='1T2R', singular=False,"
                    " actuators=('P1', 'P2', 'P3'))")
