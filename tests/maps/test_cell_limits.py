"""A map says which reachable cells hold a joint beyond its file's limits (maps.cell_limits).

The slider-crank of tests/slider_crank.py with its rod joint RB limited to [-0.5, 0.5]: with
the crank at θ = TH0 + RA the rod's angle to the x axis is -asin(A sin θ / B) (the slider on
the x axis), so RB = -asin(A sin θ / B) - θ and |RB| > 0.5 where θ + asin(A sin θ / B) > 0.5.
A map over RA from -TH0 to 0 (θ from 0 to TH0) crosses that bound: the cells beyond it are
counted by hand here and the note must name them, once, also when a kept map is read back.
"""

from __future__ import annotations

import numpy as np

import urdfscrew as us
from slider_crank import SLIDER_CRANK, TH0, A, B
from urdfscrew.maps.cell_limits import is_limits_note

LIMITED = SLIDER_CRANK.replace('<limit lower="-6.3" upper="6.3"',
                               '<limit lower="-0.5" upper="0.5"')
N = 21


def _expected():
    ra = np.linspace(-TH0, 0.0, N)
    theta = TH0 + ra
    return ra, theta + np.arcsin(A * np.sin(theta) / B) > 0.5


def test_a_map_names_the_cells_beyond_the_limits():
    mech = us.Mechanism.from_urdf_string(LIMITED)
    ra, beyond = _expected()
    assert 0 < beyond.sum() < N  # the bound is crossed inside the grid
    m = us.workspace_map(mech, [f"RA={-TH0!r}:0:{N}"], over="actuators", boundaries=False)
    assert np.asarray(m.reachable).all()
    (note,) = [n for n in m.notes if is_limits_note(n)]
    k = int(beyond.sum())
    assert note.startswith(f"joints beyond their file's limits at {k} of {N} reachable cells")
    assert f"RB at {k} cells (RA {ra[beyond].min():.6g} to {ra[beyond].max():.6g})" in note
    assert "limits are not imposed" in note
    assert "RA at" not in note  # the crank stays within its [-3.14, 3.14]


def test_no_note_within_the_limits():
    mech = us.Mechanism.from_urdf_string(SLIDER_CRANK)  # RB within [-6.3, 6.3] everywhere
    m = us.workspace_map(mech, [f"RA={-TH0!r}:0:{N}"], over="actuators", boundaries=False)
    assert not [n for n in m.notes if is_limits_note(n)]


def test_the_note_is_said_once_when_a_kept_map_is_read_back(tmp_path):
    mech = us.Mechanism.from_urdf_string(LIMITED)
    out = str(tmp_path / "m.npz")
    first = us.workspace_map(mech, [f"RA={-TH0!r}:0:{N}"], over="actuators", out=out,
                             chunk_cells=4)
    again = us.workspace_map(mech, [f"RA={-TH0!r}:0:{N}"], over="actuators", out=out,
                             chunk_cells=4)
    assert again.read_back
    notes = [n for n in again.notes if is_limits_note(n)]
    assert notes == [n for n in first.notes if is_limits_note(n)]
    assert len(notes) == 1
