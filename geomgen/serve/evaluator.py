"""Evaluations for the design page on a pool of worker processes, each given up after a time limit.

The server validates a request's parameters itself (pydantic, a millisecond); a valid set goes
to the pool, which builds the mechanism and computes its figures (``geomgen.api.evaluate``) or
its 3D model (``geomgen.api.model_glb``).  An evaluation past its limit is answered as given up,
and the pool is replaced, so a stuck one costs nothing after its answer.
"""

from __future__ import annotations

import asyncio
import atexit
import gc
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any


GC_THRESHOLDS = (50_000, 20, 100)
"""The workers' garbage-collector thresholds (``gc.set_threshold``): a young collection every
50 000 allocations rather than Python's 700.  An evaluation frees nearly all it makes by
reference counting, so the collector's passes took about a tenth of a pick-up evaluation (in
one process, against none) and found little; what cycles remain are collected at the larger
threshold."""


class GaveUp(Exception):
    """An evaluation ran past its time limit, or its worker was lost."""


def _warm(path: str | None = None) -> None:
    """Import what every evaluation needs, and evaluate the served file once, so that the
    worker's caches (``geomgen.memo``: the parts a nudged parameter leaves alone) are filled
    before the first request: once per worker.  What is alive then stays alive, so it is frozen
    out of the garbage collector's full passes (a sixth of a seed-meter evaluation otherwise),
    and thawed as the worker exits."""
    from geomgen import api
    from geomgen.mechanisms import registry
    registry.mechanisms()
    if path is not None:
        try:
            api.evaluate(api.load(path))
        except api.ParamError:
            pass
    gc.collect()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLDS)
    atexit.register(gc.unfreeze)


def _noop() -> None:
    pass


def evaluate_task(data: dict[str, Any], name: str) -> tuple[str, Any]:
    """In a worker: ("ok", evaluate's result as JSON text) or ("invalid", [{key, message}]) for
    parameters the mechanism cannot be built from; ``name`` is the file the messages name."""
    from geomgen import api
    try:
        return "ok", api.evaluate_json(api.parse(data, name=name))
    except api.ParamError as exc:
        return "invalid", [{"key": exc.key or "", "message": str(exc)}]


def model_task(data: dict[str, Any], name: str) -> tuple[str, Any]:
    """In a worker: ("ok", GLB bytes) or ("invalid", [{key, message}]); ``name`` is the file the
    messages name."""
    from geomgen import api
    try:
        return "ok", api.model_glb(api.parse(data, name=name))
    except api.ParamError as exc:
        return "invalid", [{"key": exc.key or "", "message": str(exc)}]


class Evaluator:
    """A pool of ``workers`` spawned processes that runs tasks with a time limit of ``limit_s``;
    each worker evaluates the file ``warm_with`` as it starts."""

    def __init__(self, workers: int, limit_s: float, *, warm_with: str | None = None) -> None:
        self.workers, self.limit_s, self.warm_with = workers, limit_s, warm_with
        self.pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_warm, initargs=(self.warm_with,))

    def warm(self) -> None:
        """Start every worker now, so that the first requests wait neither for imports nor caches."""
        for f in [self.pool.submit(_noop) for _ in range(self.workers)]:
            f.result()

    async def run(self, task: Any, *args: Any) -> tuple[str, Any]:
        """``task(*args)`` on the pool.

        Raises:
            GaveUp: it ran past the limit (the pool is replaced) or its worker died.
        """
        pool = self.pool
        try:
            future = asyncio.wrap_future(pool.submit(task, *args))
            return await asyncio.wait_for(future, self.limit_s)
        except asyncio.TimeoutError:
            self._replace(pool)
            raise GaveUp(f"the evaluation gave up after {self.limit_s:g} s") from None
        except BrokenProcessPool:
            self._replace(pool)
            raise GaveUp("the evaluation's worker process was lost; try again") from None

    def _replace(self, pool: ProcessPoolExecutor) -> None:
        if pool is not self.pool:
            return                                          # another request replaced it already
        self.pool = self._new_pool()
        _kill(pool)

    def close(self) -> None:
        """Stop every worker."""
        _kill(self.pool)


def _kill(pool: ProcessPoolExecutor) -> None:
    processes = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            os.kill(p.pid, 9)
