"""The certified sweep against the sweep a user would write: raw FCL at a fixed 1 deg.

Run: .venv/bin/python benchmarks/naive.py [--step DEG] [--templates a,b] [--repeat N] [--naive-repeat N]

For each template, in this one process:

* the certified sweep (``geomgen.interference.sweep``) at the template's step, best of N,
  on one worker (like for like) and on one per core (as ``generate`` runs it);
* the naive sweep over the same pairs, parts and poses: one ``fcl.BVHModel`` per part,
  and at every phase ``step`` deg apart (over the pair's window, if it has one) an
  ``fcl.distance`` query per pair, the minimum over the phases kept (best of
  ``--naive-repeat``, default 1: it takes a minute or more).

It prints the times and the ratios (target >= 25 on the seed meter and the planter), and
the largest amount by which the naive minimum lies below the certified one, which the
certificate forbids on a clear pair (the naive sweep sees only its samples, so it can miss
a minimum between them, never find one below the certificate).  No figure is asserted.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import fcl
import numpy as np

from geomgen.interference.sweep import sweep
from geomgen.params import load_params
from geomgen.pipeline import build, sweep_workers

TEMPLATES = Path(__file__).resolve().parent.parent / "templates"


def _body(part) -> fcl.CollisionObject:
    bvh = fcl.BVHModel()
    bvh.beginModel(len(part.vertices), len(part.faces))
    bvh.addSubModel(part.vertices, part.faces)
    bvh.endModel()
    return fcl.CollisionObject(bvh, fcl.Transform())


def naive_sweep(assembly, step: float) -> dict[tuple[str, str], float]:
    """{(a, b): smallest fcl.distance over phases ``step`` deg apart} (0: touching or overlapping)."""
    phases = np.arange(0.0, assembly.cycle_deg - 1e-9, step)
    names = {n for pr in assembly.pairs for n in (pr.a, pr.b)}
    parts = {p.name: p for p in assembly.parts if p.name in names}
    bodies = {n: _body(p) for n, p in parts.items()}
    poses = assembly.motion(phases)
    tf = {n: [fcl.Transform(m[:3, :3], m[:3, 3]) for m in poses[n].matrices()] for n in names}
    out = {}
    for pair in assembly.pairs:
        idx = range(len(phases))
        if pair.window_deg is not None:
            lo, hi = pair.window_deg
            idx = [i for i, p in enumerate(phases) if lo <= p < hi] or [int(np.argmin(abs(phases - lo)))]
        a, b = bodies[pair.a], bodies[pair.b]
        best = np.inf
        for i in idx:
            a.setTransform(tf[pair.a][i])
            b.setTransform(tf[pair.b][i])
            d = fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult())
            best = min(best, max(d, 0.0))
        out[(pair.a, pair.b)] = best
    return out


def _best_of(fn, repeat: int):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step", type=float, default=1.0, help="the naive sweep's step, deg")
    ap.add_argument("--templates", default="seedmeter,planter,pickup")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--naive-repeat", type=int, default=1)
    args = ap.parse_args()
    cores = sweep_workers()
    print(f"\n| template | pairs | certified, 1 worker (s) | certified, {cores} workers (s) "
          f"| raw FCL every {args.step:g} deg (s) | naive / certified, 1 worker | naive / certified, {cores} workers "
          "| naive below certified (mm) |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.templates.split(","):
        params = load_params(TEMPLATES / f"{name}.toml")
        assembly = build(params)
        phases = np.arange(0.0, assembly.cycle_deg - 1e-9, params.output.sweep_step)
        one_s, results = _best_of(lambda a=assembly, ph=phases: sweep(a, ph, workers=1), args.repeat)
        all_s, _ = _best_of(lambda a=assembly, ph=phases: sweep(a, ph, workers=cores), args.repeat)
        naive_s, naive = _best_of(lambda a=assembly: naive_sweep(a, args.step), args.naive_repeat)
        below = max((r.certified_min_mm - naive[(r.a, r.b)] for r in results
                     if not r.collides and r.certified_min_mm is not None), default=0.0)
        print(f"| {name} | {len(assembly.pairs)} | {one_s:.2f} | {all_s:.2f} | {naive_s:.2f} | {naive_s / one_s:.1f} "
              f"| {naive_s / all_s:.1f} | {max(below, 0.0):.4f} |", flush=True)

if __name__ == "__main__":
    main()
