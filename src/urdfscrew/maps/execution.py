"""Running the tasks of a workspace map: in this process, in local processes, or on Dask.

A task is a tuple: ``("chunk", k, store)`` assembles and analyses chunk ``k`` (and, with a
store, writes it there; a Zarr store keeps the arrays, which are then not returned);
``("lines", groups)`` locates the boundary points of some grid lines (``(axis, items)`` per
group: the lines along ``axis``, searched together with the other groups'). :func:`run_tasks`
yields ``(task number, result)`` as tasks finish; the caller places each result by its number,
so the order of completion never matters.

- ``workers == 1`` and no executor: one after the other, here;
- ``workers > 1``: a pool of forked processes, which receive the job once (the initializer);
- an ``executor`` with ``submit`` (a ``dask.distributed.Client``, or a
  ``concurrent.futures`` executor): the job is sent once (Dask: scattered to every worker), then
  one task each. Dask retries the tasks of a worker that dies; every task is deterministic, so
  a retried chunk gives the same numbers.
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Iterator, Sequence

from ..errors import MissingDependency, UsageError

#: How long to wait for a Dask scheduler at an address before giving up.
CONNECT_TIMEOUT = "10s"
#: How long to wait (seconds) for a scheduler at an address to have a worker.
WORKER_TIMEOUT = 10.0
#: Times Dask retries a task whose worker died.
RETRIES = 3


def execute(job, task: tuple):
    """Run one task of ``job`` (a :class:`~urdfscrew.maps.cells.MapJob`; module docstring)."""
    if task[0] == "chunk":
        _, k, store = task
        res = job.run(k)
        if store is not None:
            store.write_chunk(job.grid, job.chunk_cells, res)
            if store.streams:  # the arrays stay in the store: the caller reads them there
                return type(res)(res.k, None, res.messages)
        return res
    from .boundaries import lines_points

    return lines_points(job, task[1])


_WORKER_JOB = None  # set in each worker process by the pool's initializer


def _init_worker(job) -> None:
    # Ctrl-C reaches every process of the terminal's group: a worker ignores it (no traceback
    # of its own) and the parent, interrupted, terminates the pool (run_tasks).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    global _WORKER_JOB
    _WORKER_JOB = job


def _run_in_worker(item: tuple[int, tuple]):
    assert _WORKER_JOB is not None, "the pool initializer sets the job"
    return item[0], execute(_WORKER_JOB, item[1])


def run_tasks(job, tasks: Sequence[tuple], workers: int = 1, executor=None
              ) -> Iterator[tuple[int, object]]:
    """``(i, result of tasks[i])`` for every task, in the order they finish (module docstring).

    Raises:
        UsageError: ``workers`` below 1.
    """
    if int(workers) < 1:
        raise UsageError(f"workers must be at least 1, got {workers}")
    if not tasks:
        return iter(())
    if executor is not None:
        return _on_executor(job, tasks, executor)
    if int(workers) == 1 or len(tasks) == 1:
        return ((i, execute(job, t)) for i, t in enumerate(tasks))
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    pool = ctx.Pool(min(int(workers), len(tasks)), initializer=_init_worker, initargs=(job,))

    def gen():
        try:
            yield from pool.imap_unordered(_run_in_worker, list(enumerate(tasks)))
        finally:
            pool.terminate()
            pool.join()

    return gen()


def _on_executor(job, tasks: Sequence[tuple], executor) -> Iterator[tuple[int, object]]:
    if _is_dask(executor):
        from distributed import as_completed

        remote = executor.scatter(job, broadcast=True)
        futs = {executor.submit(execute, remote, t, pure=False, retries=RETRIES): i
                for i, t in enumerate(tasks)}

        def gen_dask():
            try:
                for f in as_completed(futs):
                    yield futs[f], f.result()
            finally:
                for f in futs:
                    f.cancel()

        return gen_dask()
    from concurrent.futures import as_completed as cf_completed

    cfuts = {executor.submit(execute, job, t): i for i, t in enumerate(tasks)}

    def gen():
        try:
            for f in cf_completed(cfuts):
                yield cfuts[f], f.result()
        finally:
            for f in cfuts:
                f.cancel()

    return gen()


def _is_dask(executor) -> bool:
    """True for a ``distributed.Client`` (or a subclass of it), by isinstance.

    A client exists only once ``distributed`` is imported, so an executor is not one when it
    is not: no import of Dask for a ``concurrent.futures`` executor.
    """
    distributed = sys.modules.get("distributed")
    client = getattr(distributed, "Client", None)
    return isinstance(client, type) and isinstance(executor, client)


def dask_client(address: str | None, workers: int):
    """A Dask client: a new ``LocalCluster``, or the scheduler at ``address``.

    The local cluster has ``workers`` single-threaded processes; connecting to ``address``
    waits at most :data:`CONNECT_TIMEOUT`, then at most :data:`WORKER_TIMEOUT` for the
    scheduler to have a worker (without one, no task would ever run).

    Raises:
        MissingDependency: Dask (distributed) is not installed.
        UsageError: the scheduler cannot be reached, or it has no worker.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise MissingDependency("distributed", "--dask") from None
    if address:
        try:
            client = Client(address, timeout=CONNECT_TIMEOUT)
        except Exception as exc:  # which type distributed raises is distributed's choice
            reason = next((ln.strip() for ln in str(exc).splitlines() if ln.strip()),
                          type(exc).__name__)
            raise UsageError(f"--dask {address}: cannot reach a Dask scheduler there within"
                             f" {CONNECT_TIMEOUT} ({reason}); give tcp://HOST:PORT of a"
                             " running scheduler, or no address for a local cluster") from None
        try:
            client.wait_for_workers(1, timeout=WORKER_TIMEOUT)
        except Exception:  # distributed's timeout (its type is distributed's choice)
            client.close()
            raise UsageError(f"--dask {address}: the scheduler there has no worker (none came"
                             f" within {WORKER_TIMEOUT:g} s); start workers with 'dask worker"
                             f" {address}', or give no address for a local cluster") from None
        return client
    cluster = LocalCluster(n_workers=max(1, int(workers)), threads_per_worker=1,
                           processes=True, dashboard_address=None)
    return Client(cluster)
