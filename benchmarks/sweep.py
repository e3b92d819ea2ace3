"""The certified sweep against a fixed 0.1 deg sweep, on each bundled template.

Run: .venv/bin/python benchmarks/sweep.py [--fixed-step DEG] [--only NAME]

For each template, in this one process:

* the certified sweep at the template's step: its narrow-phase queries, wall time,
  and the time spent inside FCL by those same queries;
* a fixed sweep at 0.1 deg built from the same parts (box bounds as its broad phase,
  ``fcl.collide`` where a box bound is zero, the smallest distance over the samples
  found branch-and-bound, so it asks as little as a fixed sweep can), and the plain
  count of one query per pair and phase;
* ``geomgen generate`` end to end into a temporary folder.

It prints the ratios: queries (fixed / certified, target >= 10), the largest difference
of a pair's minimum clearance over the tolerance it is sought to
(``tolerance.refine_tolerance``, target <= 1), the sweep's wall time over its raw FCL
time (target <= 1.2: FCL, and shapely for the 2D queries) and the end-to-end time (target <= 2 s on 2 cores).
No figure is
asserted: timings vary run to run.
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from geomgen.interference import narrow
from geomgen.interference.bounds import lower_bound
from geomgen.interference.grid import make_bodies, make_grid
from geomgen.interference.sweep import _walk_range, sweep
from geomgen.interference.tolerance import refine_statement, refine_tolerance
from geomgen.params import load_params
from geomgen.pipeline import build, run

TEMPLATES = Path(__file__).resolve().parent.parent / "templates"


def fixed_sweep(assembly, step: float) -> tuple[dict, narrow.Queries, float]:
    """Minimum clearance (or -1 for a collision) per pair over a fixed grid of ``step`` deg.

    Returns:
        ({(a, b): clearance}, queries, wall seconds).
    """
    t0 = time.perf_counter()
    phases = np.arange(0.0, assembly.cycle_deg - 1e-9, step)
    names = {n for pr in assembly.pairs for n in (pr.a, pr.b)}
    bodies = make_bodies(assembly, names)
    grid = make_grid(assembly, names, phases, bodies)      # the same parts, poses and bounds
    q = narrow.Queries()
    out = {}
    for pair in assembly.pairs:
        a, b = bodies[pair.a], bodies[pair.b]
        ma, mb = grid.mats[pair.a], grid.mats[pair.b]
        bound = lower_bound(grid.boxes[pair.a], grid.boxes[pair.b], a.rings, b.rings, ma, mb)
        w0, w1 = _walk_range(pair, grid)
        idx = [i for i in range(len(phases)) if w0 <= i * grid.k <= w1]
        if pair.kind == "joint":
            idx = idx[:: max(1, len(idx) // 8)]
        hit = any(narrow.collide(a, b, ma[i], mb[i], q) for i in idx if bound[i] == 0.0)
        if hit:
            out[(pair.a, pair.b)] = -1.0
            continue
        best = math.inf
        for i in sorted(idx, key=lambda i: (bound[i], i)):
            if bound[i] >= best:
                break
            best = min(best, narrow.distance(a, b, ma[i], mb[i], q))
        out[(pair.a, pair.b)] = best
    return out, q, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fixed-step", type=float, default=0.1, help="step of the fixed sweep, deg")
    ap.add_argument("--only", default=None, help="one template: seedmeter, planter or pickup")
    args = ap.parse_args()
    names = [args.only] if args.only else ["seedmeter", "planter", "pickup"]
    rows = []
    for name in names:
        path = TEMPLATES / f"{name}.toml"
        params = load_params(path)
        assembly = build(params)
        step = params.output.sweep_step
        phases = np.arange(0.0, assembly.cycle_deg - 1e-9, step)
        t0 = time.perf_counter()
        results = sweep(assembly, phases)
        wall = time.perf_counter() - t0
        q = narrow.Queries()
        for r in results:
            q.add(r.queries)
        fixed, fq, fwall = fixed_sweep(assembly, args.fixed_step)
        plain = len(assembly.pairs) * int(round(assembly.cycle_deg / args.fixed_step))
        diff, worst = 0.0, ""
        for r in results:
            ref = fixed[(r.a, r.b)]
            if r.collides or ref < 0:
                if r.collides != (ref < 0):
                    # the fixed grid missed a collision between its samples (or found one we did not)
                    worst = f"{r.a} x {r.b}: collides {r.collides} here, {ref < 0} fixed"
                continue
            # the minimum is sought to refine_tolerance: a far pair's may lie that far above
            over = (r.min_clearance_mm - ref) / refine_tolerance(r.min_clearance_mm)
            if over > diff:
                diff, worst = over, f"{r.a} x {r.b}"
        with tempfile.TemporaryDirectory() as d:
            t1 = time.perf_counter()
            run(path, Path(d) / "out")
            e2e = time.perf_counter() - t1
        ours = q.narrow
        theirs = fq.narrow
        rows.append((name, len(assembly.pairs), ours, theirs, plain, diff, worst, wall, q.narrow_seconds, fwall, e2e))
        print(f"\n{name}: {len(assembly.pairs)} pairs, certified at {step:g} deg, fixed at {args.fixed_step:g} deg")
        print(f"  narrow-phase queries   certified {ours} ({q.distance} FCL distance, {q.collide} collide, "
              f"{q.planar_distance} + {q.planar_overlap} in 2D), "
              f"fixed {theirs} ({fq.distance} distance, {fq.collide} collide), plain fixed {plain}")
        print(f"  query ratio            fixed / certified = {theirs / max(ours, 1):.1f}  "
              f"(plain / certified = {plain / max(ours, 1):.0f})   target >= 10")
        print(f"  min clearance          certified exceeds fixed by at most {diff:.2f} of the search's "
              f"tolerance, {refine_statement()} ({worst or '-'})   target <= 1")
        print(f"  sweep wall time        {wall:.2f} s = {wall / max(q.narrow_seconds, 1e-9):.2f} x its raw query time "
              f"({q.narrow_seconds:.2f} s)   target <= 1.2;  fixed sweep {fwall:.2f} s "
              f"(= {fwall / max(wall, 1e-9):.1f} x certified)")
        print(f"  generate end to end    {e2e:.2f} s   target <= 2 s", flush=True)
    print("\n| template | pairs | queries certified | fixed 0.1 deg | ratio | max clearance diff (mm) "
          "| sweep / raw FCL | generate (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, pairs, ours, theirs, _plain, diff, _worst, wall, fcl_s, _fwall, e2e in rows:
        print(f"| {name} | {pairs} | {ours} | {theirs} | {theirs / max(ours, 1):.1f} | {diff:.4f} | "
              f"{wall / max(fcl_s, 1e-9):.2f} | {e2e:.2f} |")


if __name__ == "__main__":
    main()
