"""Candidates per minute of `geomgen explore` with 1 and with 2 workers, and the share of
candidates the cheap constraints settle before the sweep.

Run: .venv/bin/python benchmarks/explore.py [--studies pickup,planter] [--budget N] [--repeat N]

Each study runs in this process (the CLI's ``run_study``) into a fresh temporary folder, on a
process pool of 1 and then 2 workers; the figure is the median wall time of ``--repeat`` runs.
The 1-worker run is the baseline measured in the same run: the target is a speed-up of at least
1.7 on 2 cores.  The rows of the two runs are compared: they must be identical.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections import Counter
from pathlib import Path

from geomgen.explore.loop import run_study
from geomgen.explore.study import load_study

ROOT = Path(__file__).resolve().parent.parent
EARLY = ("validation", "build", "constraints")


def _run(study_path: Path, budget: int | None, workers: int) -> tuple[float, dict]:
    study = load_study(study_path, budget=budget)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        outcome = run_study(study, Path(tmp) / "out", workers=workers)
        return time.perf_counter() - t0, outcome.rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--studies", default="pickup,planter")
    ap.add_argument("--budget", type=int, default=None, help="candidates (default: pickup 128, planter 16)")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    budgets = {"pickup": 128, "planter": 16, "seedmeter": 8}
    print("| study | candidates | settled before the sweep | 1 worker (cand/min) | 2 workers (cand/min) "
          "| speed-up | rows identical |")
    print("|---|---|---|---|---|---|---|")
    for name in args.studies.split(","):
        path = ROOT / "templates" / "studies" / f"{name}.toml"
        budget = args.budget or budgets.get(name, 16)
        times: dict[int, list[float]] = {1: [], 2: []}
        rows: dict[int, dict] = {}
        for _ in range(args.repeat):
            for workers in (1, 2):
                t, rows[workers] = _run(path, budget, workers)
                times[workers].append(t)
        n = len(rows[1])                       # the candidates and the base design
        stages = Counter(r["stage"] for i, r in rows[1].items() if i > 0)
        early = sum(stages[s] for s in EARLY) / max(n - 1, 1)
        rate = {w: 60.0 * n / statistics.median(ts) for w, ts in times.items()}
        print(f"| {name} | {n - 1} | {100 * early:.0f} % | {rate[1]:.1f} | {rate[2]:.1f} | "
              f"{rate[2] / rate[1]:.2f} | {'yes' if rows[1] == rows[2] else 'NO'} |")


if __name__ == "__main__":
    main()
