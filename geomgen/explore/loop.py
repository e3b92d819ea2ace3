"""The study loop: the sampler proposes, the runner judges, the store commits each row.

A resumed study replays the sampler over the stored rows, so it proposes the same candidates
and runs only those that are not stored yet.  Candidate 0 is the base design.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from geomgen.explore.runners import DaskRunner, PoolRunner, Runner
from geomgen.explore.samplers import make_sampler
from geomgen.explore.store import LOCK, STORE, Store, lock, unlock
from geomgen.explore.study import Study
from geomgen.params import ParamError

OUTPUTS = frozenset({STORE, f"{STORE}-journal", LOCK, "results.csv", "results.parquet", "best",
                     "pareto.png", "study.md"})
"""What a study writes into its folder (a folder holding anything else is not a study's)."""

Progress = Callable[[int, int, int], None]
"""progress(finished, total, feasible) after each finished candidate (the base design not counted)."""


@dataclass(frozen=True)
class Outcome:
    """A finished study: its rows by id (0 the base design) and the output folder."""

    out_dir: Path
    rows: dict[int, dict[str, Any]]

    @property
    def feasible(self) -> int:
        """How many candidates (not counting the base) are feasible."""
        return sum(1 for i, r in self.rows.items() if i > 0 and r["feasible"])


def _same(values: dict[str, Any]) -> str:
    return json.dumps(values, sort_keys=True)


def make_runner(*, workers: int, scheduler: str | None) -> Runner:
    """A Dask runner when a scheduler is named (``local`` starts one on 127.0.0.1), else a pool."""
    if scheduler:
        return DaskRunner(scheduler, workers)
    return PoolRunner(workers)


def run_study(study: Study, out_dir: Path, *, workers: int, scheduler: str | None = None, resume: bool = False,
              progress: Progress = lambda done, total, feasible: None) -> Outcome:
    """Run (or resume) a study into ``out_dir``, committing each finished candidate.

    Raises:
        Busy: another study is writing ``out_dir``.
        ParamError: ``out_dir`` holds another study, or one and ``resume`` is not given.
        WriteError: ``out_dir`` cannot be written.
        ValueError: the sampler cannot use the budget (a grid too small for its values).
    """
    sampler = make_sampler(study)            # before the folder is touched: it may refuse the budget
    if out_dir.is_dir() and not (out_dir / STORE).exists() and any(
            p.name not in OUTPUTS for p in out_dir.iterdir()):
        raise ParamError(f"{out_dir} holds files that are not a study's; give an empty or new --out",
                         key="--out")
    out_dir.mkdir(exist_ok=True)
    fd = lock(out_dir)
    try:
        store = Store(out_dir / STORE, study.digest, resume=resume)
        try:
            rows = _loop(study, sampler, store, workers=workers, scheduler=scheduler, progress=progress)
        finally:
            store.close()
    finally:
        unlock(fd)
    return Outcome(out_dir, rows)


def _loop(study: Study, sampler: Any, store: Store, *, workers: int, scheduler: str | None,
          progress: Progress) -> dict[int, dict[str, Any]]:
    rows = store.rows()
    by_values = {_same(r["values"]): r for i, r in sorted(rows.items()) if i > 0}
    total = study.budget
    runner: Runner | None = None
    state = {"feasible": sum(1 for i, r in rows.items() if i > 0 and r["feasible"])}

    def finish(row: dict[str, Any]) -> None:
        store.put(row)
        rows[row["id"]] = row
        if row["id"] > 0:
            by_values.setdefault(_same(row["values"]), row)
            state["feasible"] += bool(row["feasible"])
        progress(sum(1 for i in rows if i > 0), total, state["feasible"])

    try:
        next_id = 1
        todo: list[tuple[int, dict[str, Any]]] = [] if 0 in rows else [(0, {})]
        for batch in sampler.batches():
            ids = list(range(next_id, next_id + len(batch)))
            next_id += len(batch)
            for cid, values in zip(ids, batch):
                if cid in rows:
                    if _same(rows[cid]["values"]) != _same(values):
                        raise RuntimeError(f"stored candidate {cid} does not match the study's replay")
                elif _same(values) in by_values:        # proposed before: the same row, its own id
                    finish(dict(by_values[_same(values)], id=cid))
                else:
                    todo.append((cid, values))
            if todo:
                if runner is None:
                    runner = make_runner(workers=workers, scheduler=scheduler)
                runner.run(study, todo, finish)          # in id order: the order they start in
                todo = []
            sampler.tell([rows[cid] for cid in ids])
        total = sum(1 for i in rows if i > 0)           # a grid may hold fewer than the budget
        progress(total, total, state["feasible"])
    finally:
        if runner is not None:
            runner.close()
    return dict(sorted(rows.items()))

