"""Time `geomgen generate` on the seed-meter template, stage by stage.

Run: .venv/bin/python benchmarks/stages.py [--repeat N] [--step DEG]

Prints each stage's median wall time and its share of the whole run measured in
the same process (the baseline), so figures compare across machines, and the
sweep's narrow-phase query count.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from geomgen.export.dxf import write_dxf
from geomgen.export.stl import write_stl
from geomgen.export.usd import write_usd
from geomgen.interference.sweep import sweep
from geomgen.mechanisms import seedmeter
from geomgen.params import load_params
from geomgen.pipeline import _usd_options, run

TEMPLATE = Path(__file__).resolve().parent.parent / "templates" / "seedmeter.toml"


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--step", type=float, default=None, help="sweep step, deg (default: the template's)")
    args = ap.parse_args()
    params = load_params(TEMPLATE)
    step = args.step or params.output.sweep_step
    run(TEMPLATE, Path(tempfile.mkdtemp()) / "warm", step_deg=step)   # imports warmed once
    times: dict[str, list[float]] = {}
    queries = 0
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as d:
            tmp = Path(d)
            rec = {}
            rec["parameters"], _ = _timed(lambda: load_params(TEMPLATE))
            rec["parts (profiles + solids)"], assembly = _timed(lambda: seedmeter.build(params))
            phases = np.arange(0.0, 360.0 - 1e-9, step)
            rec["interference sweep"], results = _timed(lambda: sweep(assembly, phases))
            queries = sum(r.distance_queries for r in results)
            rec["stl"], _ = _timed(lambda: [write_stl(p, tmp / f"{i}.stl") for i, p in enumerate(assembly.parts)])
            rec["dxf"], _ = _timed(lambda: [write_dxf(p.profile, tmp / f"{i}.dxf")
                                           for i, p in enumerate(assembly.parts) if p.dxf])
            rec["usd (animated)"], _ = _timed(
                lambda: write_usd(assembly, tmp / "s.usda", **_usd_options(assembly, params, results)))
            rec["generate (whole run)"], _ = _timed(lambda: run(TEMPLATE, tmp / "out", step_deg=step))
            for k, v in rec.items():
                times.setdefault(k, []).append(v)
    whole = statistics.median(times["generate (whole run)"])
    print(f"seedmeter generate, sweep step {step:g} deg, median of {args.repeat} runs; "
          f"baseline = the whole run in this process")
    print(f"{'stage':<28}{'seconds':>10}{'x whole run':>14}")
    for k, v in times.items():
        med = statistics.median(v)
        print(f"{k:<28}{med:>10.3f}{med / whole:>14.3f}")
    print(f"narrow-phase distance queries in the sweep: {queries}")


if __name__ == "__main__":
    main()
