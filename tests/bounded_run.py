"""Running ``python -m urdfscrew`` under a time limit and an address-space cap (hostile inputs).

A bomb that regresses must fail its test, not exhaust the shared machine: the child's address
space is capped (``RLIMIT_AS``) and it is killed past twice the time bound. The child's own
peak resident memory is its ``VmHWM`` (``/proc/self/status``), written at exit by a bootstrap
that then runs ``urdfscrew`` as ``python -m`` does: ``wait4``'s ``ru_maxrss`` is not the child's
own, as Linux carries the high-water mark across ``execve`` from the forked copy of the parent
(a pytest process of 420 MB late in a full run made a 0.4 s refusal read 423 MB).
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from typing import NamedTuple

#: Runs ``urdfscrew`` as ``python -m urdfscrew`` does, and at exit writes the process's peak
#: resident memory (kB, ``VmHWM``: the mm's high-water mark, fresh after ``execve``) to the
#: file named by ``URDFSCREW_TEST_PEAK``.
BOOTSTRAP = """
import atexit, os, runpy, sys


def _peak():
    with open("/proc/self/status", encoding="ascii") as f:
        kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
    with open(os.environ["URDFSCREW_TEST_PEAK"], "w", encoding="ascii") as f:
        f.write(str(kb))


atexit.register(_peak)
sys.argv = ["urdfscrew", *sys.argv[1:]]
runpy.run_module("urdfscrew", run_name="__main__", alter_sys=True)
"""


class BoundedRun(NamedTuple):
    """The end of one bounded run: exit code, stdout and stderr text, seconds, peak MB.

    ``peak_mb`` is NaN when the child left no report (killed: past the time bound).
    """

    code: int
    out: str
    err: str
    seconds: float
    peak_mb: float


def run_bounded(argv: list[str], seconds: float, address_space_gb: float = 3.0) -> BoundedRun:
    """``python -m urdfscrew ARGV``, killed after ``2 * seconds``, address space capped."""

    def limit() -> None:
        size = int(address_space_gb * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (size, size))

    with (tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err,
          tempfile.TemporaryDirectory() as tmp):
        peak_file = os.path.join(tmp, "peak")
        env = {**os.environ, "URDFSCREW_TEST_PEAK": peak_file}
        start = time.monotonic()
        proc = subprocess.Popen([sys.executable, "-c", BOOTSTRAP, *argv], stdout=out,
                                stderr=err, stdin=subprocess.DEVNULL, preexec_fn=limit, env=env)
        timer = threading.Timer(2 * seconds, proc.kill)
        timer.start()
        _, status, _ = os.wait4(proc.pid, 0)
        timer.cancel()
        proc.returncode = os.waitstatus_to_exitcode(status)
        elapsed = time.monotonic() - start
        out.seek(0)
        err.seek(0)
        try:
            with open(peak_file, encoding="ascii") as f:
                peak_mb = int(f.read()) / 1024
        except (OSError, ValueError):
            peak_mb = float("nan")
        return BoundedRun(proc.returncode, out.read().decode("utf-8", "replace"),
                          err.read().decode("utf-8", "replace"), elapsed, peak_mb)
