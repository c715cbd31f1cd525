"""Grids of workspace maps: axis parsing, shapes, lines and chunks."""

import numpy as np
import pytest

from urdfscrew.errors import UsageError
from urdfscrew.maps.grids import Axis, Grid, parse_axis, parse_fix


def test_parse_axis_round_trip():
    a = parse_axis("x=-0.1:0.1:41")
    assert (a.name, a.lo, a.hi, a.n) == ("x", -0.1, 0.1, 41)
    assert parse_axis(a.spec()) == a
    assert a.values[0] == -0.1 and a.values[-1] == 0.1 and a.values.size == 41
    assert a.step == pytest.approx(0.2 / 40)


@pytest.mark.parametrize("text, match", [
    ("x=0:1", "NAME=LO:HI:N"), ("x", "NAME=LO:HI:N"), ("x=a:1:3", "numbers"),
    ("x=0:1:2.5", "integer"), ("x=1:0:3", "LO must be less than HI"),
    ("x=0:1:1", "N must be at least 2"), ("=0:1:3", "needs a name"),
    ("x=0:inf:3", "finite"),
])
def test_parse_axis_rejects(text, match):
    with pytest.raises(UsageError, match=match):
        parse_axis(text)


@pytest.mark.parametrize("text", ["yaw", "yaw=", "yaw=abc", "=1", "yaw=nan"])
def test_parse_fix_rejects(text):
    with pytest.raises(UsageError, match="NAME=VALUE"):
        parse_fix(text)


def test_parse_fix():
    assert parse_fix("yaw=0.3") == ("yaw", 0.3)


def test_grid_rejects_repeats_and_empty():
    with pytest.raises(UsageError, match="twice"):
        Grid((Axis("x", 0, 1, 2), Axis("x", 0, 1, 3)))
    with pytest.raises(UsageError, match="at least one"):
        Grid(())


def test_chunks_cover_the_grid_once():
    g = Grid((Axis("a", 0, 1, 3), Axis("b", 0, 1, 5), Axis("c", 0, 1, 4)))
    assert g.shape == (3, 5, 4) and g.size == 60 and g.n_lines == 15
    seen = np.zeros(g.shape, int)
    for block in g.chunks(8):  # 2 lines of 4 cells per chunk
        assert [s.stop - s.start for s in block][0] == 1
        seen[block] += 1
        lines = list(g.chunk_lines(block))
        assert len(lines) == block[1].stop - block[1].start
    assert np.all(seen == 1)
    assert g.chunk_shape(8) == (1, 2, 4)
    assert g.line_index(7) == (1, 2)
    assert Grid((Axis("a", 0, 1, 7),)).chunks(2) == [(slice(0, 7),)]
