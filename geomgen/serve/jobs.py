"""Certified checks for the design page, each in a worker process of its own.

A job is ``geomgen check`` on a parameter file's text, run by ``geomgen.api.check`` in a spawned
process (so the server's threads are never forked) into a temporary folder that is removed
when it ends.  Its progress and its report come back over a pipe.  Cancelling a job
terminates its process, which stops its sweep's workers on the way out.
"""

from __future__ import annotations

import multiprocessing
import os
import re
import secrets
import shutil
import signal
import sys
import tempfile
import time
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

STATES = ("running", "done", "failed", "cancelled")
NICE = 10
"""How much lower a check runs than the server: a check in the background leaves the page's
evaluations (each a fraction of a second) the cores first, so edits still redraw at once."""
_SWEPT = re.compile(r"interference (\d+)/(\d+)")
_STAGES = {"reading parameters": 0.01, "workshop routes and nesting": 0.03, "interference sweep": 0.05,
           "plots": 0.92, "report": 0.95, "report.html": 0.97}


def progress_of(stage: str) -> float | None:
    """The fraction of a check done (0..1) when the pipeline reports ``stage``, or None.  The
    sweep's pairs take 5 % to 90 % of the way."""
    m = _SWEPT.match(stage)
    if m:
        return 0.05 + 0.85 * int(m.group(1)) / max(int(m.group(2)), 1)
    return _STAGES.get(stage)


def _stop(signum: int, frame: Any) -> None:
    sys.exit(128 + signum)          # unwinds the sweep's pool, which terminates its workers


def _run(text: str, name: str, conn: Connection) -> None:
    """The worker: check ``text`` as the file ``name``; sends ("progress", f) as it goes and
    ("done", report) or ("failed", message) at the end."""
    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, signal.SIG_IGN)            # the server stops its jobs itself
    if hasattr(os, "nice"):
        os.nice(NICE)                                       # the page's evaluations go first
    from geomgen import api
    from geomgen.params import ParamError
    tmp = Path(tempfile.mkdtemp(prefix="geomgen-check-"))
    last = [0.0]

    def progress(stage: str) -> None:
        f = progress_of(stage)
        if f is not None and f > last[0]:
            last[0] = f
            conn.send(("progress", f))
    try:
        path = tmp / name
        path.write_text(text, encoding="utf-8")
        report = api.check(path, tmp / "out", progress=progress)
        conn.send(("done", report))
    except ParamError as exc:
        conn.send(("failed", str(exc)))
    except Exception as exc:                                # a bug: the page shows it, the server goes on
        conn.send(("failed", f"internal error: {type(exc).__name__}: {exc}"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        conn.close()


@dataclass
class Job:
    """One check: its process, the pipe it reports on, and what it has said."""

    id: str
    client: str
    process: Any
    conn: Connection
    state: str = "running"
    progress: float = 0.0
    report: dict[str, Any] | None = None
    error: str = ""
    started: float = field(default_factory=time.monotonic)

    def poll(self) -> None:
        """Read what the worker has sent; a worker gone without a word has failed."""
        try:
            while self.state == "running" and self.conn.poll():
                kind, value = self.conn.recv()
                if kind == "progress":
                    self.progress = float(value)
                elif kind == "done":
                    self.state, self.progress, self.report = "done", 1.0, value
                else:
                    self.state, self.error = "failed", str(value)
        except (EOFError, OSError):
            pass
        if self.state == "running" and not self.process.is_alive():
            self.state, self.error = "failed", f"the check's process ended (exit {self.process.exitcode})"
        if self.state != "running":
            self._reap()

    def cancel(self) -> None:
        """Stop the worker (within a few seconds) and mark the job cancelled."""
        if self.state == "running":
            self.state = "cancelled"
        self._reap()

    def _reap(self) -> None:
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(3.0)
            if self.process.is_alive():
                self.process.kill()
                self.process.join(1.0)
        self.conn.close()

    def view(self) -> dict[str, Any]:
        """The job as ``GET /api/jobs/ID`` answers it."""
        out: dict[str, Any] = {"state": self.state, "progress": round(self.progress, 4)}
        if self.report is not None:
            out["report"] = self.report
        if self.error:
            out["error"] = self.error
        return out


class Jobs:
    """The server's check jobs: at most one running per client, at most ``limit`` in all."""

    def __init__(self, limit: int, keep: int = 32) -> None:
        self.limit, self.keep = limit, keep
        self.jobs: dict[str, Job] = {}
        self.ctx = multiprocessing.get_context("spawn")

    def running(self) -> list[Job]:
        """The jobs still running (each polled first)."""
        for job in self.jobs.values():
            job.poll()
        return [j for j in self.jobs.values() if j.state == "running"]

    def start(self, client: str, text: str, name: str) -> Job | None:
        """A new check of ``text`` for ``client``, cancelling the client's running one; None when
        ``limit`` checks of other clients are running."""
        running = self.running()
        for job in running:
            if job.client == client:
                job.cancel()
        if sum(job.state == "running" for job in running) >= self.limit:
            return None
        parent, child = self.ctx.Pipe(duplex=False)
        process = self.ctx.Process(target=_run, args=(text, name, child), name="geomgen-check")
        process.start()
        child.close()
        job = Job(secrets.token_hex(8), client, process, parent)
        self.jobs[job.id] = job
        finished = [k for k, j in self.jobs.items() if j.state != "running"]
        for k in finished[:max(0, len(self.jobs) - self.keep)]:      # forget the oldest finished
            del self.jobs[k]
        return job

    def get(self, job_id: str) -> Job | None:
        """The job ``job_id`` (polled), or None."""
        job = self.jobs.get(job_id)
        if job is not None:
            job.poll()
        return job

    def stop_all(self) -> None:
        """Cancel every running job at once (the server is stopping)."""
        running = [j for j in self.jobs.values() if j.state == "running"]
        for job in running:
            job.state = "cancelled"
            if job.process.is_alive():
                job.process.terminate()
        for job in running:
            job.cancel()
