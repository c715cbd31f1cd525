"""The sweep's HTML view along the path's own coordinate, its failed part shaded (issue 27 §2)."""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.sweeps.sweeping import SERIES, SweepResult, typed_series

pytest.importorskip("plotly")


def test_the_view_plots_against_the_actuator_and_shades_the_failed_samples():
    from urdfscrew.figures.interactive import view

    mech = us.load("3rpr")  # closed at q = 0 (models/README.md): every good sample drawn there
    t = np.linspace(0, 1, 5)
    ok = np.array([True, True, True, False, False])
    idx = np.where(ok, 0.5, np.nan)
    series = {s: typed_series(s, idx if s.startswith("index") else np.where(ok, 0.0, np.nan))
              for s in SERIES}
    q = np.where(ok[:, None], 0.0, np.nan) * np.ones((5, mech.model.nq))
    # one actuator moves, R1_base from 0 to 0.4: the abscissa; samples 3, 4 failed
    values = np.column_stack([0.4 * t, np.zeros(5), np.zeros(5)])
    sw = SweepResult("3rpr", tuple(mech.actuators), t, series, (),
                     tuple((float(x), "no") for x in t[~ok]), q, 3,
                     path_kind="actuators", path_columns=tuple(mech.actuators),
                     path_values=values)
    fig = view(mech, sw)
    assert fig.layout.xaxis.title.text == mech.actuators[0]
    index = next(tr for tr in fig.data if tr.meta and tr.meta.get("part") == "index")
    np.testing.assert_allclose(np.array(index.x, dtype=float), 0.4 * t)
    # shaded from the last assembled sample (t = 0.5: R1_base 0.2) to the path's end (0.4)
    (shape,) = fig.layout.shapes
    assert (shape.x0, shape.x1) == pytest.approx((0.2, 0.4))
