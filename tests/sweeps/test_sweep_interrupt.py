"""A sweep interrupted (Ctrl-C with worker processes) and a sweep whose CSV cannot be written.

Issue 22: Ctrl-C during ``sweep --workers 2 --csv`` was still running 20 s later, with 45-64
lines of worker tracebacks (``pool.join`` waited for every chunk, and each worker printed its
own KeyboardInterrupt); ``--csv /dev/full`` ended in a traceback.
"""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest

import urdfscrew as us
from interrupts import interrupt
from urdfscrew.sweeps.sweeping import SERIES, SeriesCsv

SWEEP = ["sweep", "3rps", "--from-pose", "0", "0", "0.35", "0", "0", "0", "--to-pose", "0",
         "0", "0.36", "0", "0", "0", "--quiet"]


def test_ctrl_c_stops_a_sweep_with_workers_at_once_and_keeps_the_csv_rows_whole(tmp_path):
    # 20 000 samples in 79 chunks on 2 workers (about a minute of work): interrupted a second
    # after the workers start. Bounds: the exit within 3 s of the interrupt (10 s waited, then
    # killed), every process of the group gone 1 s later.
    out = tmp_path / "s.csv"
    r = interrupt([*SWEEP, "--steps", "20000", "--workers", "2", "--csv", str(out)], workers=2)
    assert r.workers_seen == 2
    assert r.code == 130, (r.code, r.stderr[-3000:])
    assert r.seconds < 3.0
    assert r.stderr == "urdfscrew: interrupted\n"  # the workers print nothing
    assert not r.group_left
    text = out.read_text()
    assert text.endswith("\n")
    rows = list(csv.reader(text.splitlines()))
    assert rows[0][:1] == ["t"] and len(rows) < 20002  # the header, and not every sample
    assert all(len(row) == len(rows[0]) for row in rows), "a row cut short"
    t = np.array([float(row[0]) for row in rows[1:]])
    assert np.all(np.diff(t) > 0)  # whole chunks, in order


def test_a_csv_on_a_full_device_is_refused_before_any_sample(tmp_path):
    # /dev/full accepts the open and refuses every write (ENOSPC): the header is written
    # through at once, so the refusal comes before the sweep's chunks.
    with pytest.raises(us.UsageError) as info:
        SeriesCsv("/dev/full")
    assert str(info.value).startswith("/dev/full: cannot write the CSV: ")
    res = subprocess.run([sys.executable, "-m", "urdfscrew", *SWEEP, "--steps", "2", "--csv",
                          "/dev/full"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr
    assert lines[0].startswith("urdfscrew: error: /dev/full: cannot write the CSV: ")
    assert res.stdout == ""


def test_a_write_that_fails_midway_is_a_usage_error_naming_the_csv(tmp_path):
    # The disk fills after the header: writing rows and closing raise our error, not OSError.
    path = tmp_path / "s.csv"
    out = SeriesCsv(str(path))
    out.fh.close()
    out.fh = open("/dev/full", "w", newline="", encoding="utf-8")  # noqa: SIM115
    out.w = csv.writer(out.fh)
    n = 500  # more than the file's buffer holds
    series = {s: np.zeros(n) for s in SERIES}
    with pytest.raises(us.UsageError, match=f"{path}: cannot write the CSV: "):
        out.write(np.arange(n, dtype=float), series)
        out.close()
    out.close(quiet=True)  # after a failure: nothing more is raised
