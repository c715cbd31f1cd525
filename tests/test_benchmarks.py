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
    for ln in lines:
        assert "agree(200)=True" in ln
        assert "batched/naive" in ln and "/s" in ln
