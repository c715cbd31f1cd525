"""Transmission and effort series of a sweep (urdfscrew.analysis.performance), by hand.

The 3-PRS (models/3prs/README.md: vertical sliders at rb 0.3, legs to A_i = rp u_i + h z,
rp 0.15, h 0.2, l 0.25) at its drawn pose: each leg at cos⁻¹ 0.8 to its slider, so
λ = η = 0.8 (tests/analysis/test_transmission.py); under 30 N down on the platform centre the
constraint forces are horizontal, so each slider lifts a third: 10 N.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.analysis.performance import PerformanceSeries
from urdfscrew.cli.main import main


def test_sweep_series_hold_the_transmission_and_the_largest_effort(tmp_path):
    mech = us.load("3prs")
    path = us.linear_path("actuators", [0, 0, 0], [0.45, 0, 0], 4, ["P1", "P2", "P3"])
    out = tmp_path / "s.csv"
    r = us.sweep(mech, path, csv_path=str(out),
                 performance=PerformanceSeries((), load=(0, 0, -30, 0, 0, 0)))
    assert r.series["lti"][0] == pytest.approx(0.8, abs=1e-9)
    assert r.series["transmission_input"][0] == pytest.approx(0.8, abs=1e-9)
    assert r.series["max_effort"][0] == pytest.approx(10.0, rel=1e-9)
    # each sample's LTI is what analyse reports there
    a = us.analyse(mech, us.Configuration(r.q[2], 0.0), finite=False)
    assert r.series["lti"][2] == pytest.approx(a.transmission.lti, rel=1e-12)
    rows = list(csv.DictReader(out.open()))
    assert float(rows[0]["lti"]) == pytest.approx(0.8, abs=1e-9)
    assert float(rows[0]["max_effort"]) == pytest.approx(10.0, rel=1e-9)
    assert np.isfinite(r.series["index_direct"]).all()  # the other series as before


def test_sweep_command_reports_the_transmission_line(capsys):
    rc = main(["sweep", "3prs", "--from-actuators", "0", "0", "0", "--to-actuators", "0.45",
               "0", "0", "--steps", "4", "--transmission", "--load", "0", "0", "-30", "0", "0",
               "0"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "transmission: LTI" in out and "largest actuator effort for the load" in out
