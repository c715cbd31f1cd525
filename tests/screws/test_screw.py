"""Tests of urdfscrew.screws.screw: constructors, geometry, kinds, reciprocal product, motions."""

import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.screws.screw import Screw


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def test_line_is_direction_and_moment_about_origin():
    # Line along x through (0, 1, 0): s = (1,0,0), s0 = r × s = (0,1,0) × (1,0,0) = (0,0,-1).
    sc = us.line([2, 0, 0], [0, 1, 0])
    np.testing.assert_allclose(sc.vector, [1, 0, 0, 0, 0, -1])
    assert sc.kind == "line"
    assert sc.pitch == 0.0
    np.testing.assert_allclose(sc.point, [0, 1, 0])


def test_point_is_foot_of_perpendicular_from_origin():
    # Through (5, 2, 0) along x: the foot of the perpendicular from O is (0, 2, 0).
    sc = us.line([1, 0, 0], [5, 2, 0])
    np.testing.assert_allclose(sc.point, [0, 2, 0])
    np.testing.assert_allclose(sc.point_nearest([3, 0, 7]), [3, 2, 0])


def test_couple_has_infinite_pitch_and_no_point():
    sc = us.couple([0, 0, 3])
    np.testing.assert_allclose(sc.vector, [0, 0, 0, 0, 0, 1])
    assert sc.kind == "couple"
    assert math.isinf(sc.pitch)
    assert sc.point is None and sc.axis is None
    np.testing.assert_allclose(sc.direction, [0, 0, 1])


def test_general_screw_pitch_and_axis():
    # Pitch 0.2 about z through (1, 0, 0): s0 = (1,0,0)×(0,0,1) + 0.2 (0,0,1) = (0,-1,0.2).
    sc = us.screw([0, 0, 1], [1, 0, 0], 0.2)
    np.testing.assert_allclose(sc.vector, [0, 0, 1, 0, -1, 0.2])
    assert sc.kind == "screw"
    assert sc.pitch == pytest.approx(0.2)
    np.testing.assert_allclose(sc.point, [1, 0, 0])
    np.testing.assert_allclose(sc.axis.vector, us.line([0, 0, 1], [1, 0, 0]).vector)


def test_from_vector_round_trip_and_amplitude():
    # 3 × the line along y through (2, 0, 0): (r×s)_z = r_x s_y - r_y s_x = 2·3 = 6.
    v = np.array([0, 3, 0, 0, 0, 6.0])
    sc = Screw.from_vector(v)
    np.testing.assert_allclose(sc.vector, v)
    assert sc.amplitude == pytest.approx(3.0)
    np.testing.assert_allclose(sc.normalized().vector, v / 3)
    np.testing.assert_allclose(sc.point, [2, 0, 0])


def test_kind_uses_characteristic_length():
    # A screw of pitch 1e-6 m is a line at the scale of 1e-6 / 1e-9 = 1000 m.
    sc = us.screw([1, 0, 0], [0, 0, 0], 1e-6)
    assert sc.classify(length=1.0) == "screw"
    assert sc.classify(length=1e4) == "line"


def test_reciprocal_product_definition():
    a = np.array([1, 2, 3, 4, 5, 6.0])
    b = np.array([-1, 0, 2, 1, -3, 0.5])
    expected = a[:3] @ b[3:] + b[:3] @ a[3:]
    assert us.reciprocal_product(a, b) == pytest.approx(expected)
    assert us.reciprocal_product(Screw.from_vector(a), b) == pytest.approx(expected)


def test_two_lines_product_is_minus_distance_times_sine():
    # Seed §2.1: L1 ∘ L2 = -a sin α. Line along x through O, line along y through (0, 0, d).
    d = 0.7
    l1, l2 = us.line([1, 0, 0], [0, 0, 0]), us.line([0, 1, 0], [0, 0, d])
    # r2 × s2 = (0,0,d) × (0,1,0) = (-d, 0, 0); s1·(r2×s2) = -d; α = 90°, a = d.
    assert us.reciprocal_product(l1, l2) == pytest.approx(-d)


def test_transform_preserves_reciprocal_product_and_moves_axis():
    rng = np.random.default_rng(1)
    for _ in range(50):
        rot, p = random_rotation(rng), rng.normal(size=3) * 10
        a, b = Screw.from_vector(rng.normal(size=6)), Screw.from_vector(rng.normal(size=6))
        ta, tb = a.transformed(rot, p), b.transformed(rot, p)
        assert us.reciprocal_product(ta, tb) == pytest.approx(us.reciprocal_product(a, b))
        assert ta.pitch == pytest.approx(a.pitch)
    ln = us.line([1, 0, 0], [0, 1, 0])
    rot = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])  # 90° about z
    moved = ln.transformed(rot, [1, 1, 1])
    # The point (0,1,0) goes to (-1,0,0)+(1,1,1) = (0,1,1); the direction to (0,1,0).
    np.testing.assert_allclose(moved.vector, us.line([0, 1, 0], [0, 1, 1]).vector, atol=1e-12)


def test_unit_change_scales_moments_only():
    ln = us.line([0, 0, 1], [0.3, 0, 0])
    mm = ln.with_length_unit(1000)
    np.testing.assert_allclose(mm.point, [300, 0, 0])
    assert mm.kind == "line"


@pytest.mark.parametrize(
    "maker, args, match",
    [
        (us.line, ([0, 0, 0], [1, 2, 3]), "non-zero"),
        (us.couple, ([0, 0, 0],), "non-zero"),
        (us.line, ([1, 0], [0, 0, 0]), r"shape \(3,\)"),
        (us.line, ([1, 0, float("nan")], [0, 0, 0]), "finite"),
        (us.line, ([1, 0, 0], [0, float("inf"), 0]), "finite"),
        (us.screw, ([1, 0, 0], [0, 0, 0], float("inf")), "couple"),
        (Screw.from_vector, ([1, 2, 3, 4, 5],), r"shape \(6,\)"),
        (Screw.from_vector, ("abc",), "6 numbers|shape"),
    ],
)
def test_bad_input_raises_screw_error(maker, args, match):
    with pytest.raises(us.ScrewError, match=match):
        maker(*args)


def test_zero_screw_has_no_kind():
    with pytest.raises(us.ScrewError, match="zero screw"):
        _ = Screw.from_vector(np.zeros(6)).kind


def test_bad_rotation_rejected():
    with pytest.raises(us.ScrewError, match="orthogonal"):
        us.line([1, 0, 0], [0, 0, 0]).transformed(np.eye(3) * 2, [0, 0, 0])


def test_screw_is_immutable():
    sc = us.line([1, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError):
        sc.s[0] = 5.0
