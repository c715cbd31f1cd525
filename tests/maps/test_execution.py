"""Tests of urdfscrew.maps.execution: which executor runs the tasks, and a scheduler refused."""

from __future__ import annotations

import sys
import types
from concurrent.futures import Future, ThreadPoolExecutor

import pytest

import urdfscrew as us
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
