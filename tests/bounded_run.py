"""Running ``python -m urdfscrew`` under a time limit and an address-space cap (hostile inputs).

A bomb that regresses must fail its test, not exhaust the shared machine: the child's address
space is capped (``RLIMIT_AS``) and it is killed past twice the time bound. The child's own
peak resident memory comes from ``wait4``.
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


class BoundedRun(NamedTuple):
    """The end of one bounded run: exit code, stdout and stderr text, seconds, peak MB."""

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

    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.monotonic()
        proc = subprocess.Popen([sys.executable, "-m", "urdfscrew", *argv], stdout=out,
                                stderr=err, stdin=subprocess.DEVNULL, preexec_fn=limit)
        timer = threading.Timer(2 * seconds, proc.kill)
        timer.start()
        _, status, usage = os.wait4(proc.pid, 0)
        timer.cancel()
        proc.returncode = os.waitstatus_to_exitcode(status)
        elapsed = time.monotonic() - start
        out.seek(0)
        err.seek(0)
        return BoundedRun(proc.returncode, out.read().decode("utf-8", "replace"),
                          err.read().decode("utf-8", "replace"), elapsed,
                          usage.ru_maxrss / 1024)
