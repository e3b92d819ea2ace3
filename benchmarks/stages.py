"""Time `geomgen generate` on the seed-meter template, stage by stage.

Run: .venv/bin/python benchmarks/stages.py [--repeat N]

Prints each stage's median wall time and its share of the whole run measured in
the same process (the baseline), so figures compare across machines.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from geomgen.export.dxf import write_dxf
from geomgen.export.plots import plot_gear_mesh
from geomgen.export.stl import write_stl
from geomgen.export.usd import write_usd
from geomgen.mechanisms import seedmeter
from geomgen.params import load_params
from geomgen.pipeline import run

TEMPLATE = Path(__file__).resolve().parent.parent / "templates" / "seedmeter.toml"


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    run(TEMPLATE, Path(tempfile.mkdtemp()) / "warm")   # imports and caches warmed once
    times: dict[str, list[float]] = {}
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as d:
            tmp = Path(d)
            rec = {}
            rec["parameters"] = _timed(lambda: load_params(TEMPLATE))
            params = load_params(TEMPLATE)
            t0 = time.perf_counter()
            assembly = seedmeter.build(params)
            rec["profiles + solids"] = time.perf_counter() - t0
            rec["stl"] = _timed(lambda: [write_stl(p, tmp / f"{p.name}.stl") for p in assembly.parts])
            rec["dxf"] = _timed(lambda: [write_dxf(p.profile, tmp / f"{p.name}.dxf") for p in assembly.parts])
            rec["usd"] = _timed(lambda: write_usd(assembly, tmp / "s.usda"))
            rec["plot"] = _timed(lambda: plot_gear_mesh(assembly, "sun_gear", "planet_gear_2", tmp / "m.png"))
            rec["generate (whole run)"] = _timed(lambda: run(TEMPLATE, tmp / "out"))
            for k, v in rec.items():
                times.setdefault(k, []).append(v)
    whole = statistics.median(times["generate (whole run)"])
    print(f"seedmeter generate, median of {args.repeat} runs; baseline = the whole run in this process")
    print(f"{'stage':<24}{'seconds':>10}{'x whole run':>14}")
    for k, v in times.items():
        med = statistics.median(v)
        print(f"{k:<24}{med:>10.3f}{med / whole:>14.3f}")


if __name__ == "__main__":
    main()
