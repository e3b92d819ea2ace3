"""Where candidates run: a local process pool, or a Dask distributed cluster.

Each candidate is judged whole by one worker (``evaluate``), so a row does not depend on where
it ran.  A worker that dies has its unfinished candidates run again; one that keeps killing
its worker is recorded as failed after ``MAX_ATTEMPTS``.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Callable, Protocol

from geomgen.explore.evaluate import ERROR_VIOLATION, evaluate
from geomgen.explore.study import Study

MAX_ATTEMPTS = 3
"""Times a candidate is started before a worker death is blamed on it."""

Task = tuple[int, dict[str, Any]]
OnRow = Callable[[dict[str, Any]], None]


class Runner(Protocol):
    """Runs candidates and hands each finished row to ``on_row`` in the calling process."""

    def run(self, study: Study, tasks: list[Task], on_row: OnRow) -> None:
        """Judge every task; returns when all have been handed on."""
        ...

    def close(self) -> None:
        """Stop the workers (and a cluster the runner started)."""
        ...


class Unreachable(Exception):
    """The Dask scheduler cannot be reached (or its cluster not started)."""


def lost_row(study: Study, cid: int, values: dict[str, Any], why: str) -> dict[str, Any]:
    """The row of a candidate whose worker died every time it ran."""
    return {"id": cid, "values": values, "columns": {}, "objectives": [None] * len(study.objectives),
            "feasible": False, "min_clearance_mm": None, "violation": ERROR_VIOLATION, "stage": "internal",
            "error": why}


def one_thread() -> None:
    """Keep a worker to one core: its BLAS and OpenMP pools to one thread (a pool has one
    worker per core; more threads would only contend for them)."""
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)


class PoolRunner:
    """A pool of ``workers`` forked processes on this machine."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self.pool: ProcessPoolExecutor | None = None

    def _executor(self) -> ProcessPoolExecutor:
        if self.pool is None:
            import geomgen.interference.sweep  # noqa: F401  (imported once here, not in every worker)
            methods = multiprocessing.get_all_start_methods()
            ctx = multiprocessing.get_context("fork" if "fork" in methods else None)
            self.pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx, initializer=one_thread)
        return self.pool

    def run(self, study: Study, tasks: list[Task], on_row: OnRow) -> None:
        """Judge every task on the pool; a broken pool is made again and its tasks resubmitted."""
        pending = dict(tasks)
        attempts = dict.fromkeys(pending, 0)
        while pending:
            pool = self._executor()
            futures = {pool.submit(evaluate, study, cid, values): cid for cid, values in pending.items()}
            for cid in pending:
                attempts[cid] += 1
            broken = False
            waiting = set(futures)
            while waiting and not broken:
                done, waiting = wait(waiting, return_when=FIRST_COMPLETED)
                for f in sorted(done, key=lambda f: futures[f]):
                    if isinstance(f.exception(), BrokenProcessPool):
                        broken = True
                        continue
                    on_row(f.result())
                    pending.pop(futures[f])
            if broken:
                for f in waiting:                # finished before the pool broke: keep them
                    if f.done() and f.exception() is None:
                        on_row(f.result())
                        pending.pop(futures[f])
                self.pool.shutdown(wait=False, cancel_futures=True)     # type: ignore[union-attr]
                self.pool = None
                for cid in [c for c in pending if attempts[c] >= MAX_ATTEMPTS]:
                    on_row(lost_row(study, cid, pending.pop(cid),
                                    f"its worker process died each of the {MAX_ATTEMPTS} times it ran"))

    def close(self) -> None:
        """Stop the pool."""
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None


class DaskRunner:
    """A Dask distributed cluster: one at ``address`` (``tcp://`` or ``tls://``; Dask's own
    TLS settings apply), or with ``address == "local"`` a LocalCluster of ``workers``
    single-threaded processes that listens on 127.0.0.1 only."""

    def __init__(self, address: str, workers: int) -> None:
        from distributed import Client, LocalCluster
        self.cluster = None
        try:
            if address == "local":
                self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                            host="127.0.0.1", dashboard_address=None)
                self.client = Client(self.cluster)
            else:
                self.client = Client(address, security=None)    # None: Dask's configured security (TLS)
        except (OSError, TimeoutError) as exc:
            if self.cluster is not None:
                self.cluster.close()
            raise Unreachable(f"cannot reach the Dask scheduler at {address}: {exc}") from None

    def run(self, study: Study, tasks: list[Task], on_row: OnRow) -> None:
        """Judge every task on the cluster; the scheduler reruns the tasks of a worker that dies."""
        from distributed import as_completed
        futures = {self.client.submit(evaluate, study, cid, values, key=f"geomgen-{study.digest[:16]}-{cid}",
                                      pure=False): (cid, values) for cid, values in tasks}
        for f in as_completed(list(futures)):
            cid, values = futures[f]
            try:
                row = f.result()
            except Exception as exc:        # KilledWorker: the task killed workers again and again
                row = lost_row(study, cid, values, f"its Dask task failed: {type(exc).__name__}: {exc}")
            f.release()
            on_row(row)

    def close(self) -> None:
        """Close the client (and the LocalCluster it started)."""
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
