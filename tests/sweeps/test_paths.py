"""Paths to sweep: reading a trajectory CSV (urdfscrew.sweeps.paths.read_trajectory).

Issue 22: a row with one value more than the header has columns was silently cut to the
header's length. Every row must hold exactly one number per column; the error names the file
and the line (counted in the file: the header is line 1).
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.errors import UsageError
from urdfscrew.sweeps.paths import read_trajectory

HEADER = "t,x,y,z,roll,pitch,yaw\n"


@pytest.fixture(scope="module")
def rps():
    return us.load("3rps")


def write(tmp_path, text: str) -> str:
    path = tmp_path / "T.csv"
    path.write_text(text)
    return str(path)


def test_a_pose_trajectory_is_read_as_written(rps, tmp_path):
    path = write(tmp_path, HEADER + "0,0,0,0.35,0,0,0\n\n0.5,0.01,0,0.36,0,0,0.1\n")
    p = read_trajectory(path, rps, rps.actuators)
    assert p.kind == "pose"
    assert np.array_equal(p.t, [0.0, 0.5])
    assert np.array_equal(p.values, [[0, 0, 0.35, 0, 0, 0], [0.01, 0, 0.36, 0, 0, 0.1]])


@pytest.mark.parametrize("row, count", [("1,0,0,0.36,0,0,0,7", 8),  # one value too many
                                        ("1,0,0,0.36,0,0", 6),  # one too few
                                        ("1,0,0,0.36,0,0,0,", 8)])  # a trailing separator
def test_a_row_of_another_length_is_refused_naming_its_line(rps, tmp_path, row, count):
    # The header is line 1, the first row line 2, a blank line 3: the bad row is line 4.
    path = write(tmp_path, HEADER + "0,0,0,0.35,0,0,0\n\n" + row + "\n")
    with pytest.raises(UsageError) as info:
        read_trajectory(path, rps, rps.actuators)
    msg = str(info.value)
    assert msg.startswith(f"{path}: line 4: {count} values for the 7 columns of the header")
    assert "\n" not in msg


def test_an_actuator_trajectory_row_too_long_is_refused(rps, tmp_path):
    path = write(tmp_path, "t,P1,P2,P3\n0,0,0,0\n1,0.01,0.01,0.01,0.5\n")
    with pytest.raises(UsageError, match="line 3: 5 values for the 4 columns"):
        read_trajectory(path, rps, rps.actuators)


def test_holding_adds_constant_columns_in_pose_order():
    # A named path z 0.3 -> 0.4 holding roll 0.1, pitch -0.05: five samples, the held columns
    # constant, the columns in x y z roll pitch yaw order; the given ones are still z only.
    p = us.linear_path("pose", {"z": 0.3}, {"z": 0.4}, 4)
    h = p.holding({"pitch": -0.05, "roll": 0.1})
    assert h.columns == ("z", "roll", "pitch") and h.held == ("roll", "pitch")
    assert h.given == ("z",) and h.named
    np.testing.assert_allclose(h.values, [[0.3 + 0.025 * k, 0.1, -0.05] for k in range(5)],
                               atol=1e-15)
    assert h.pose(h.values[0]) == pytest.approx({"z": 0.3, "roll": 0.1, "pitch": -0.05})
    assert p.holding({}) is p and p.holding({"z": 1.0}) is p  # nothing to add


def test_holding_names_only_pose_coordinates():
    p = us.linear_path("pose", {"z": 0.3}, {"z": 0.4}, 4)
    with pytest.raises(UsageError, match="cannot hold 'height': the pose coordinates are x y z"):
        p.holding({"height": 0.0})
