"""Screws in words: round-off prints as 0, counts take the right number (issue 27 §2)."""

from __future__ import annotations

import numpy as np

from urdfscrew.screws.screw import couple, line, screw
from urdfscrew.screws.systems import ScrewSystem
from urdfscrew.screws.wording import counted, describe_screw, fmt_num


def test_a_point_coordinate_below_tol_times_length_prints_as_zero():
    # The z axis moved 2.734e-12 along x: at L = 0.23 and tol 1e-9 the decision floor is
    # 2.3e-10, so the offset is round-off and the line is the z axis itself.
    text = describe_screw(line([0, 0, 1], [2.734e-12, 0, 0]), "wrench", length=0.23)
    assert text == "force along the line through (0, 0, 0) with direction (0, 0, 1)"


def test_a_point_coordinate_above_the_floor_is_kept():
    text = describe_screw(line([0, 0, 1], [0.01, 0, 0]), "wrench", length=0.23)
    assert "(0.01, 0, 0)" in text


def test_a_round_off_pitch_prints_as_zero_not_minus_zero():
    # A screw whose pitch is -1e-12 (below 1e-9 x 1) reads "pitch 0", never "-0" or "-1e-12".
    text = describe_screw(screw([0, 0, 1], [0, 0, 0], -1e-12), "twist", length=1.0)
    assert "-0" not in text and "e-12" not in text


def test_a_system_name_drops_round_off_of_its_common_point():
    # Three forces through (1e-12, 0, 0): a bundle through the origin, to the tolerance.
    p = [1e-12, 0, 0]
    s = ScrewSystem([line([1, 0, 0], p), line([0, 1, 0], p), line([0, 0, 1], p)])
    assert "e-12" not in s.name("wrench")
    assert "(0, 0, 0)" in s.name("wrench")


def test_a_direction_component_below_tol_prints_as_zero():
    text = describe_screw(couple(np.array([3e-10, 0, 1])), "twist")
    assert text == "translation along (0, 0, 1)"


def test_fmt_num_never_writes_minus_zero():
    assert fmt_num(-0.0) == "0"
    assert fmt_num(-1e-12, floor=1e-10) == "0"
    assert fmt_num(-1e-12) == "-1e-12"


def test_counted_takes_the_number_of_its_count():
    assert counted(1, "limb") == "1 limb"
    assert counted(3, "limb") == "3 limbs"
    assert counted(0, "moment") == "0 moments"
    assert counted(1, "loop group") == "1 loop group"
