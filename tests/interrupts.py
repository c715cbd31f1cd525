"""Ctrl-C in a test: ``python -m urdfscrew`` run in a session of its own, interrupted as a
terminal interrupts it (SIGINT to every process of its group) once its worker processes run.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass


@dataclass(frozen=True)
class Interrupted:
    """What an interrupted command did.

    Attributes:
        code: its exit code (None: still running ``wait`` seconds after the interrupt; it
            was then killed).
        stdout, stderr: its output.
        seconds: from the interrupt to its exit.
        workers_seen: worker processes it had when interrupted.
        group_left: processes of its group still alive a second after it exited (workers
            that outlived it).
    """

    code: int | None
    stdout: str
    stderr: str
    seconds: float
    workers_seen: int
    group_left: bool


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as fh:
            return [int(c) for c in fh.read().split()]
    except OSError:
        return []


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - a process we cannot signal: alive
        return True
    return True


def interrupt(argv: list[str], workers: int, settle: float = 1.0, start_timeout: float = 120,
              wait: float = 10.0) -> Interrupted:
    """Run ``urdfscrew argv``; SIGINT its group ``settle`` s after ``workers`` children run.

    Bounds: ``start_timeout`` s for the workers to appear (then the interrupt is sent
    anyway), ``wait`` s for the exit (then the group is killed).
    """
    p = subprocess.Popen([sys.executable, "-m", "urdfscrew", *argv], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        t0 = time.monotonic()
        while len(_children(p.pid)) < workers and p.poll() is None:
            if time.monotonic() - t0 > start_timeout:
                break
            time.sleep(0.05)
        seen = len(_children(p.pid))
        time.sleep(settle)
        t1 = time.monotonic()
        os.killpg(p.pid, signal.SIGINT)
        try:
            out, err = p.communicate(timeout=wait)
            code: int | None = p.returncode
        except subprocess.TimeoutExpired:
            code = None
            os.killpg(p.pid, signal.SIGKILL)
            out, err = p.communicate()
        seconds = time.monotonic() - t1
        t2 = time.monotonic()
        while _group_alive(p.pid) and time.monotonic() - t2 < 1.0:
            time.sleep(0.05)
        left = _group_alive(p.pid)
        if left:
            os.killpg(p.pid, signal.SIGKILL)
        return Interrupted(code, out, err, seconds, seen, left)
    finally:
        if p.poll() is None:  # pragma: no cover - the test failed midway
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
