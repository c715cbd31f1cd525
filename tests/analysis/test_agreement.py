"""``analysis.agreement``: decisions compared exactly, floats to round-off of their vector."""

import math

from urdfscrew.analysis.agreement import ROUND_OFF, differences, largest_difference


def test_equal_results_agree_and_their_largest_difference_is_zero():
    a = {"dof": 3, "singular": False, "type": "1T2R", "sv": [0.7, 0.5], "index": 0.4,
         "screw": None}
    assert differences(a, dict(a)) == []
    assert largest_difference(a, a) == 0.0


def test_a_flag_an_order_a_text_or_a_key_that_changes_is_a_difference():
    a = {"dof": 3, "singular": False, "type": "1T2R", "extra": 1}
    for key, value in (("dof", 4), ("singular", True), ("type", "2T1R")):
        d = differences(a, {**a, key: value})
        assert len(d) == 1 and d[0].startswith(f"result.{key}:")
    assert differences(a, {k: v for k, v in a.items() if k != "extra"})  # a key missing
    assert differences({"x": [1.0, 2.0]}, {"x": [1.0]})  # a list length
    assert differences({"x": 1}, {"x": 1.0})  # an int is not a float
    assert differences({"x": None}, {"x": 0.0})


def test_floats_agree_to_the_tolerance_relative_to_their_vector():
    # A point (228, 140, 3.1e-10): the last coordinate is round-off of a vector of size 228;
    # moving it by 4.4e-11 changes the vector by 4.4e-11 / 228 = 1.9e-13 < 1e-11 of it.
    a = {"point": [-227.97718951753114, 140.09197157548752, 3.1162124702828457e-10]}
    b = {"point": [-227.97718951738244, 140.09197157538114, 3.5572295998962017e-10]}
    assert differences(a, b) == []
    # (−227.97718951753114 + 227.97718951738244) / 227.977... = 6.5e-13, the largest
    assert math.isclose(largest_difference(a, b), 1.487e-10 / 227.97718951753114, rel_tol=1e-3)
    # a lone float: relative to itself (at least 1): 2.0 vs 2.0 (1 + 1e-10) differs by 1e-10
    assert differences({"x": 2.0}, {"x": 2.0 * (1 + 1e-10)})
    assert differences({"x": 2.0}, {"x": 2.0 * (1 + 1e-12)}) == []
    assert differences({"x": 2.0}, {"x": 2.0 * (1 + 1e-12)}, rtol=1e-13)
    # below 1 the floor is 1: 1e-14 vs 2e-14 is a change of 1e-14 of 1
    assert differences({"x": 1e-14}, {"x": 2e-14}) == []
    assert differences({"x": 1e-3}, {"x": 1e-3 + 2 * ROUND_OFF})


def test_nan_agrees_with_nan_only():
    assert differences({"x": [math.nan, 1.0]}, {"x": [math.nan, 1.0]}) == []
    assert differences({"x": math.nan}, {"x": 0.0})
