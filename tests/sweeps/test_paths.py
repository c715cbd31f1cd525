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
