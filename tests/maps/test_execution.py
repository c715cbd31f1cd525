"""Tests of urdfscrew.maps.execution: which executor runs the tasks, a scheduler refused, Ctrl-C."""

from __future__ import annotations

import sys
import time
import types
from concurrent.futures import Future, ThreadPoolExecutor

import pytest

import urdfscrew as us
from interrupts import interrupt
from urdfscrew.maps.execution import dask_client, run_tasks


class Job:
    """A map job whose chunk k is 10 k (execute() calls job.run(k))."""

    def run(self, k):
        return 10 * k


TASKS = [("chunk", k, None) for k in range(5)]


class Pool(ThreadPoolExecutor):
    """A concurrent.futures executor from a module whose name starts like Dask's."""


Pool.__module__ = "distributed_helpers"


def test_an_executor_is_not_taken_for_dask_by_its_module_name():
    with Pool(2) as pool:
        assert sorted(run_tasks(Job(), TASKS, executor=pool)) == [(k, 10 * k) for k in range(5)]


def fake_distributed(monkeypatch, client_class):
    """``distributed`` in sys.modules as a stand-in with ``client_class`` as its Client."""
    fake = types.ModuleType("distributed")
    fake.Client = client_class
    fake.LocalCluster = None
    fake.as_completed = lambda futures: list(futures)
    monkeypatch.setitem(sys.modules, "distributed", fake)
    return fake


class Client:
    """Dask's client as run_tasks uses it: scatter, then submit with pure= and retries=."""

    def scatter(self, job, broadcast):
        assert broadcast
        return job

    def submit(self, fn, *args, pure, retries):
        f = Future()
        f.set_result(fn(*args))
        return f


class MyClient(Client):
    """A user's subclass of the client (its module is this test's, not distributed's)."""


def test_a_subclass_of_the_dask_client_runs_as_dask(monkeypatch):
    fake_distributed(monkeypatch, Client)
    assert sorted(run_tasks(Job(), TASKS, executor=MyClient())) == [(k, 10 * k)
                                                                     for k in range(5)]


def test_any_failure_to_reach_a_scheduler_is_one_usage_line(monkeypatch):
    class Refusing:
        def __init__(self, address, timeout):
            raise RuntimeError("\n  no scheduler answered  \nsecond line of detail")

    fake_distributed(monkeypatch, Refusing)
    with pytest.raises(us.UsageError) as info:
        dask_client("tcp://127.0.0.1:9", 1)
    msg = str(info.value)
    assert msg.startswith("--dask tcp://127.0.0.1:9: cannot reach a Dask scheduler there")
    assert "\n" not in msg and "no scheduler answered" in msg and "second line" not in msg


def test_a_scheduler_without_workers_is_one_usage_line_in_bounded_time(monkeypatch):
    # Issue 22: `--dask ADDR` to a scheduler with no worker failed after 13 s with a traceback
    # (distributed's TimeoutError from scatter). A real scheduler with no worker, in this
    # process; the wait shortened to 1 s. Bound: 30 s.
    distributed = pytest.importorskip("distributed")
    from urdfscrew.maps import execution

    monkeypatch.setattr(execution, "WORKER_TIMEOUT", 1.0, raising=False)
    with distributed.LocalCluster(n_workers=0, processes=False,
                                  dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        t0 = time.monotonic()
        with pytest.raises(us.UsageError) as info:
            dask_client(address, 1)
        assert time.monotonic() - t0 < 30
    msg = str(info.value)
    assert msg.startswith(f"--dask {address}: the scheduler there has no worker")
    assert f"'dask worker {address}'" in msg and "\n" not in msg


MAP = ["map", "3rpr", "--arg", "actuation:=P", "--over", "pose", "--axis", "x=-0.2:0.2:80",
       "--axis", "y=-0.2:0.2:80", "--fix", "yaw=0.3", "--quiet"]


@pytest.mark.parametrize("settle", [0.5, 2.0])
def test_ctrl_c_stops_a_map_with_workers_at_once_and_silently(tmp_path, settle):
    # Issue 22: Ctrl-C during `map --workers 2` printed the workers' tracebacks and hung about
    # one time in seven (a worker killed by its KeyboardInterrupt while holding the pool's
    # queue lock). A 6 400-cell map (about 2 minutes of work on 2 workers) interrupted once
    # its workers run. Bounds: exit within 3 s of the interrupt (10 s waited, then killed),
    # no process of the group left 1 s later.
    r = interrupt([*MAP, "--workers", "2", "--out", str(tmp_path / "m.npz")], workers=2,
                  settle=settle)
    assert r.workers_seen == 2
    assert r.code == 130, (r.code, r.stderr[-3000:])
    assert r.seconds < 3.0
    assert r.stderr == "urdfscrew: interrupted\n"
    assert not r.group_left
    assert not list(tmp_path.glob("*.tmp.npz")) and not list(tmp_path.glob("*/*.tmp.npz"))
