"""The sweep/map series (urdfscrew.analysis.performance) equal what analyse reports.

The series take a cheaper path (the canonical elimination screws, no Jacobians); the values
must be analyse's (whose transmission indices and efforts are checked by hand in
test_transmission.py and test_statics.py) at drawn and nearby configurations.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.analysis.performance import PerformanceSeries
from urdfscrew.analysis.singularities import nearby_configurations
from urdfscrew.analysis.statics import statics
from urdfscrew.errors import UsageError

LOAD = (1.0, 2.0, -30.0, 0.1, 0.2, 0.3)


@pytest.mark.parametrize("model", ["fivebar", "3rps", "3rpr", "6ups", "agileeye", "3upu"])
def test_series_equal_analyse(model):
    mech = us.load(model)
    state = mech.assemble()
    states = [state, *nearby_configurations(mech, state, 1e-9, samples=2, step=0.05)]
    series = PerformanceSeries(tuple(mech.resolve_actuators(None)), None, LOAD).compute(
        mech, np.array([s.q for s in states]), 1e-9)
    for i, st in enumerate(states):
        a = us.analyse(mech, st, finite=False)
        t = a.transmission
        assert series["lti"][i] == pytest.approx(t.lti, abs=1e-12)
        assert series["transmission_input"][i] == pytest.approx(min(t.input), abs=1e-12)
        assert series["transmission_output"][i] == pytest.approx(
            min(v for v in t.output if v is not None), abs=1e-12)
        if t.ci is None:
            assert np.isnan(series["constraint_index"][i])
        else:
            assert series["constraint_index"][i] == pytest.approx(t.ci, abs=1e-12)
        s = statics(mech, st, a.mobility, a.actuation, LOAD)
        assert series["max_effort"][i] == pytest.approx(s.largest_effort, rel=1e-9)


def test_a_bad_load_is_refused_before_any_configuration():
    with pytest.raises(UsageError, match="finite"):
        PerformanceSeries(("P1",), load=(0, 0, float("nan"), 0, 0, 0))
