"""The digits rule of :mod:`urdfscrew.formats.written_precision` (counted by hand here)."""

from __future__ import annotations

import pytest

import urdfscrew as us
from urdfscrew.formats.models import read_model_text, resolve_model
from urdfscrew.formats.written_precision import significant_digits, written_precision

BUNDLED = ("3rps", "3prs", "3upu", "3prrr", "rdelta", "3rrr", "3rpr", "agileeye", "fivebar",
           "6ups", "fourbar", "parallelogram")


@pytest.mark.parametrize("token,expected", [
    ("0.123457", (6, 6)),   # leading zeros never count
    ("0.123450", (5, 6)),   # a written trailing 0 counts as written, not as significant
    ("0.35", (2, 2)),
    ("1500", (2, 2)),       # an integer's trailing zeros are not significant
    ("-1.5e-3", (2, 2)),
    ("1.23457e-05", (6, 6)),
    ("0.30000000000000004", (17, 17)),
])
def test_significant_digits(token, expected):
    assert significant_digits(token) == expected


def _urdf(origin: str, axis: str, inertial: str = "0 0 0") -> str:
    return (f'<robot name="r"><link name="a"><inertial><origin xyz="{inertial}"/></inertial>'
            f'</link><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
            f'<child link="b"/><origin xyz="{origin}" rpy="0 0 0"/><axis xyz="{axis}"/>'
            '</joint></robot>')


def test_designer_values_and_full_doubles_are_exact():
    assert written_precision(_urdf("0.35 -0.0254 1", "0 0 1")) is None
    assert written_precision(_urdf("0.1 0.30000000000000004 0", "0 0 1")) is None


def test_six_digits_give_half_a_unit_of_the_sixth():
    # 0.5 * 10^(1 - 6) = 5e-6; the 5-digit 0.70711 is one digit shorter than the file's
    # 6-digit numbers (%g dropped a last 0), so it is read at 6 digits
    wp = written_precision(_urdf("0.123457 0.0234568 0", "0.70711 0.707107 0"))
    assert (wp.relative, wp.digits, wp.rounded, wp.numbers) == (
        pytest.approx(5e-6), 6, 4, 9)


def test_five_digits_alone_are_read_at_five():
    wp = written_precision(_urdf("0.12346 0 0", "0 0 1"))
    assert (wp.relative, wp.digits) == (pytest.approx(5e-5), 5)


def test_inertial_numbers_place_no_axis():
    assert written_precision(_urdf("0 0 0.5", "0 0 1", inertial="0.123457 0 0")) is None


def test_sdf_pose_text_and_mjcf_attributes_are_read():
    sdf = ('<sdf version="1.7"><model name="m"><link name="a"><pose>0.123457 0 0 0 0 0</pose>'
           '</link></model></sdf>')
    assert written_precision(sdf).digits == 6
    mjcf = ('<mujoco><worldbody><body pos="0 0 0.1"><joint axis="0.267261 0.534522 0.801784"/>'
            '<geom pos="0.111111 0 0"/></body></worldbody></mujoco>')
    wp = written_precision(mjcf)
    assert (wp.digits, wp.rounded) == (6, 3)  # the geom's number is not geometry of joints


@pytest.mark.parametrize("name", BUNDLED)
def test_the_bundled_models_are_exact(name):
    # every bundled model writes designer values or full doubles: no written precision, so
    # no analysis of them reports a decision within it
    assert written_precision(read_model_text(resolve_model(name), {})) is None
    assert us.load(name).written is None
