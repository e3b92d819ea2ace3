"""Evaluations for the design page on a pool of worker processes, each given up after a time limit.

The server validates a request's parameters itself (pydantic, a millisecond); a valid set goes
to the pool, which builds the mechanism and computes its figures (``geomgen.api.evaluate``) or
its 3D model (``geomgen.api.model_glb``).  An evaluation past its limit is answered as given up,
and the pool is replaced, so a stuck one costs nothing after its answer.
"""

from __future__ import annotations

import asyncio
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any


class GaveUp(Exception):
    """An evaluation ran past its time limit, or its worker was lost."""


def _warm() -> None:
    """Import what every evaluation needs, once per worker."""
    from geomgen import api                                 # noqa: F401
    from geomgen.mechanisms import registry
    registry.mechanisms()


def evaluate_task(data: dict[str, Any]) -> tuple[str, Any]:
    """In a worker: ("ok", evaluate's result) or ("invalid", [{key, message}]) for parameters the
    mechanism cannot be built from."""
    from geomgen import api
    try:
        return "ok", api.evaluate(api.parse(data, name="the page's parameters"))
    except api.ParamError as exc:
        return "invalid", [{"key": exc.key or "", "message": str(exc)}]


def model_task(data: dict[str, Any]) -> tuple[str, Any]:
    """In a worker: ("ok", GLB bytes) or ("invalid", [{key, message}])."""
    from geomgen import api
    try:
        return "ok", api.model_glb(api.parse(data, name="the page's parameters"))
    except api.ParamError as exc:
        return "invalid", [{"key": exc.key or "", "message": str(exc)}]


class Evaluator:
    """A pool of ``workers`` spawned processes that runs tasks with a time limit of ``limit_s``."""

    def __init__(self, workers: int, limit_s: float) -> None:
        self.workers, self.limit_s = workers, limit_s
        self.pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_warm)

    def warm(self) -> None:
        """Start every worker now, so that the first requests do not wait for their imports."""
        for f in [self.pool.submit(_warm) for _ in range(self.workers)]:
            f.result()

    async def run(self, task: Any, data: dict[str, Any]) -> tuple[str, Any]:
        """``task(data)`` on the pool.

        Raises:
            GaveUp: it ran past the limit (the pool is replaced) or its worker died.
        """
        pool = self.pool
        try:
            future = asyncio.wrap_future(pool.submit(task, data))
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
