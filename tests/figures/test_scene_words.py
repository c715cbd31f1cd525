"""The view's hover words: round-off prints as 0 (issue 27 §2)."""

from urdfscrew.figures.scene import ViewScrew


def _line(plucker):
    return ViewScrew("s", "twist", "line", "", (0, 0, 0), (0, 0, 1), plucker, 0.0, "")


def test_plucker_round_off_prints_as_zero():
    # the z axis 2.734e-12 off the origin along x: s0 = r x s = (0, -2.734e-12, 0), round-off
    # beside |s| = 1 (below the 1e-9 decision tolerance)
    assert _line((0, 0, 1, 0, -2.734e-12, 0)).plucker_text == "(s ; s0) = (0, 0, 1 ; 0, 0, 0)"


def test_plucker_geometry_is_kept():
    # the z axis through (0.1, 0, 0): s0 = (0.1, 0, 0) x (0, 0, 1) = (0, -0.1, 0)
    assert _line((0, 0, 1, 0, -0.1, 0)).plucker_text == "(s ; s0) = (0, 0, 1 ; 0, -0.1, 0)"
