"""The benchmark script runs in its quick mode, so it cannot rot."""

import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "benchmarks" / "sweep.py"


def test_benchmark_quick_mode_runs_and_agrees_with_the_naive_baseline():
    res = subprocess.run([sys.executable, str(SCRIPT), "--quick"], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    lines = [ln for ln in res.stdout.splitlines() if "N=" in ln]
    assert len(lines) == 2  # 3rps and 6ups
    assert res.stdout.count("analysis stages:") == 2 and "6-UPS / 3-RPS cost" in res.stdout
    for ln in lines:
        assert "agree(200)=True" in ln
        assert "batched/naive" in ln and "/s" in ln


MAP_SCRIPT = SCRIPT.parent / "map.py"


def test_map_benchmark_quick_mode_runs_and_the_maps_agree():
    res = subprocess.run([sys.executable, str(MAP_SCRIPT), "--quick"], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    out = res.stdout
    for label in ("serial", "workers=2", "dask LocalCluster(2)"):
        assert label in out
    assert "cells/s" in out and "identical arrays: True" in out and "dask overhead" in out


MOUNTING = SCRIPT.with_name("mounting.py")


def test_mounting_benchmark_quick_mode_runs():
    res = subprocess.run([sys.executable, str(MOUNTING), "--quick"], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    lines = [ln for ln in res.stdout.splitlines() if "baseline/mount" in ln]
    assert len(lines) == 2  # fivebar and many_legs
    assert "nv=72 closures=16" in lines[1]


ANALYSE = SCRIPT.with_name("analyse.py")


def test_analyse_benchmark_quick_mode_runs_and_changes_no_result():
    res = subprocess.run([sys.executable, str(ANALYSE), "--quick"], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    out = res.stdout
    assert "before issue 23:" in out and "issue 23 start (baseline):" in out
    assert "start/now" in out and "before/now" in out
    assert "analyse_many, N=1:" in out and "analyse_many, N=20:" in out
    assert ("JSON of now against probes always, round-off shortcuts off, start, before"
            " (5 configurations): same decisions, floats within 1e-11: True") in out


def test_map_benchmark_takes_each_phase_from_its_least_disturbed_run():
    import importlib.util

    spec = importlib.util.spec_from_file_location("map_benchmark", MAP_SCRIPT)
    mb = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mb)
    runs = [{"t_cells": 2.0, "t_boundaries": 1.0, "t_finish": 0.2, "stages_cells": {"a": 1},
             "stages_boundaries": {"b": 1}},
            {"t_cells": 1.0, "t_boundaries": 1.5, "t_finish": 0.1, "stages_cells": {"a": 2},
             "stages_boundaries": {"b": 2}},
            {"t_cells": 1.5, "t_boundaries": 0.9, "t_finish": 0.3, "stages_cells": {"a": 3},
             "stages_boundaries": {"b": 3}}]
    r = mb.fastest(runs)
    assert (r["t_cells"], r["stages_cells"]) == (1.0, {"a": 2})  # the second run's cells
    assert (r["t_boundaries"], r["stages_boundaries"]) == (0.9, {"b": 3})  # the third's search
    assert r["t_finish"] == 0.1
    assert r["ratios"] == [0.5, 1.5, 0.6]  # every run's own boundaries / cells
