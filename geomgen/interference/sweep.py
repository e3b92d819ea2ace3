"""The certified interference sweep: every checked pair over the whole cycle.

Four ways, cheapest first, all on a fine phase grid (``FINE_DEG``):

* **Shared verdicts** (``symmetry``).  A pair in the same relative motion as an earlier
  one up to a phase shift (the four needle manifolds; arm 2 of the planter half a turn
  behind arm 1), with byte-identical meshes, takes that pair's verdict, shifted.  A pair of
  identical parts whose distance repeats is swept over one period of it.
* **The 2D walk** (``_planar``, ``planar_walk``, ``paths``).  Parts turn about z and keep
  their height, so where two parts overlap in height their distance is a 2D one: against
  a plate exactly, and seen along z a lower bound.  Phase intervals are bounded by
  following the near vertex-edge pairs along their paths, which keeps a constant gap
  constant while the parts slide past each other (a needle tip over the hopper floor, a
  gear in its ring), and halved until every bound lies within ``tolerance.certified_goal``
  of the smallest distance measured.
* **Far pairs** (``_separated``, ``separation``).  Parts whose boxes stay 5 mm apart are
  bounded at every phase by their separation along the directions across the gap between
  their hulls, found where they are nearest; a few distance queries settle them.
* **The general walk** (``advancement``), for collisions, parts moving in z and whatever
  the 2D walk cannot settle: conservative advancement with the motion bound, then the
  search for the smallest clearance and the tightening of the certificate (the 2D walk
  takes over where the parts move too fast for that).

Every clear pair's certified minimum lies within ``tolerance.tolerance`` (max(0.01 mm,
2 %)) of its measured minimum, or the report names the pair (``report.short_certificates``).
FCL does not see a part wholly inside another: the walk tests that where it starts (one
box holding the other), and moving continuously a part cannot get inside another without
its surface crossing the other's.  A colliding pair
gets its intersection volume from manifold3d at up to three of its colliding phases, and
a depth estimate (the intersection's thinnest extent).  Pairs are swept on forked worker
processes (``workers``); each pair whole by one of them, so the result never depends on
how many.
"""
from __future__ import annotations

import math
import multiprocessing
from dataclasses import replace
from typing import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from geomgen.interference import narrow, planar, planar_walk, separation, symmetry
from geomgen.interference.advancement import PairState, refine, walk
from geomgen.interference.grid import Grid, make_bodies, make_grid
from geomgen.interference.narrow import Body
from geomgen.interference.result import PairResult
from geomgen.interference.tolerance import certified_floor, certified_goal, refine_tolerance
from geomgen.mechanisms.assembly import Assembly, PairSpec

Progress = Callable[[str], None]


def sweep(assembly: Assembly, phases_deg: np.ndarray, *,
          progress: Progress = lambda s: None, workers: int = 1) -> list[PairResult]:
    """Check every pair of ``assembly`` over its whole cycle.

    Args:
        assembly: parts, motion and pairs.
        phases_deg: (n,) evenly spaced phases, deg: the coarse samples; the certified
            walk covers from the first to one step past the last.
        progress: called with a short status as pairs finish.
        workers: processes to sweep the pairs on (forked, so they share the parts and
            poses); 1 sweeps in this process.  The result does not depend on it.

    Returns:
        One result per pair, in the assembly's pair order.

    Raises:
        ValueError: the phases are not evenly spaced.
    """
    # BLAS on one thread: the products here are small, and a second thread spinning beside
    # a forked worker (or any other busy process) made the sweep 1.5 times slower
    with threadpool_limits(limits=1, user_api="blas"):
        return _sweep(assembly, phases_deg, progress=progress, workers=workers)


def _sweep(assembly: Assembly, phases_deg: np.ndarray, *, progress: Progress, workers: int) -> list[PairResult]:
    phases = np.asarray(phases_deg, dtype=float)
    names = {n for pr in assembly.pairs for n in (pr.a, pr.b)}
    bodies = make_bodies(assembly, names)
    grid = make_grid(assembly, names, phases, bodies)
    pairs = list(assembly.pairs)
    parts = {n: b.part for n, b in bodies.items()}
    plan = symmetry.plan_shares(pairs, parts, grid.poses, h=grid.h, k=grid.k, cycle=assembly.cycle_deg)
    own = [i for i, share in enumerate(plan) if share is None]
    # a pair of identical parts whose distance repeats (arm 1 against arm 2) is swept over
    # one period of its distance, as a gear mesh is
    periods = symmetry.self_periods([pairs[i] for i in own], parts, grid.poses, h=grid.h, k=grid.k,
                                    cycle=assembly.cycle_deg)
    tasks = [replace(pairs[i], period_deg=periods[t]) if t in periods else pairs[i] for t, i in enumerate(own)]
    swept = dict(zip(own, _sweep_pairs(tasks, bodies, grid, workers=workers, progress=progress,
                                       total=len(pairs))))
    results: list[PairResult] = []
    for i, pair in enumerate(pairs):
        share = plan[i]
        if share is None:
            results.append(replace(swept[i], window_deg=pair.window_deg, period_deg=pair.period_deg))
        else:
            results.append(_shared(assembly, results[share[0]], pair, share[1], float(grid.fine[0])))
    progress(f"interference {len(pairs)}/{len(pairs)} pairs")
    return results


_FORKED: tuple[list[PairSpec], dict[str, Body], "Grid"] | None = None
"""The pairs, bodies and grid a forked worker inherits from the sweep that forked it."""


def _forked_pair(index: int) -> tuple[int, PairResult]:
    assert _FORKED is not None
    pairs, bodies, grid = _FORKED
    return index, _sweep_pair(pairs[index], bodies, grid)


def _sweep_pairs(pairs: list[PairSpec], bodies: dict[str, Body], grid: "Grid", *, workers: int,
                 progress: Progress, total: int) -> list[PairResult]:
    """Each pair's verdict, in order: in this process, or on ``workers`` forked processes
    (each pair is swept whole by one of them, so the results are the same)."""
    global _FORKED
    done: list[PairResult] = []
    if workers <= 1 or len(pairs) < 2 or "fork" not in multiprocessing.get_all_start_methods():
        for k, pair in enumerate(pairs, start=1):
            done.append(_sweep_pair(pair, bodies, grid))
            if k % 5 == 0:
                progress(f"interference {k}/{len(pairs)} pairs swept ({total} in all)")
        return done
    # what every worker would otherwise build for itself: the FCL geometry of each mesh and
    # each part's motion bound seen from each frame
    for pair in pairs:
        for name in (pair.a, pair.b):
            _ = bodies[name].geom
            for f in range(len(grid.frames)):
                grid.chords(name, f)
    _FORKED = (pairs, bodies, grid)
    # the pairs of the largest meshes first, so that the workers finish together
    order = sorted(range(len(pairs)), key=lambda i: (-(len(bodies[pairs[i].a].part.vertices)
                                                       + len(bodies[pairs[i].b].part.vertices)), i))
    by_index: dict[int, PairResult] = {}
    try:
        with multiprocessing.get_context("fork").Pool(min(workers, len(pairs))) as pool:
            for k, (i, r) in enumerate(pool.imap_unordered(_forked_pair, order, chunksize=1), start=1):
                by_index[i] = r
                if k % 5 == 0:
                    progress(f"interference {k}/{len(pairs)} pairs swept ({total} in all)")
    finally:
        _FORKED = None
    return [by_index[i] for i in range(len(pairs))]


def _shared(assembly: Assembly, r: PairResult, pair: PairSpec, shift: symmetry.Shift,
            start: float) -> PairResult:
    """Pair ``pair``'s verdict from ``r``, the verdict of a pair in the same relative motion
    ``shift`` ahead: its phases moved back, its overlap's centre placed where it lies."""
    point = None
    if r.collides and r.point is not None:
        # the overlap is fixed to the part the pair's motion is seen from
        ref_then, ref_now = (r.a, pair.b) if shift.swapped else (r.b, pair.b)
        p_then = assembly.motion(np.array([r.phase_deg]))[ref_then]
        back = symmetry.wrap_phase(r.phase_deg - shift.deg, start, assembly.cycle_deg)
        p_now = assembly.motion(np.array([back]))[ref_now]
        m_then, m_now = p_then.matrices()[0], p_now.matrices()[0]
        local = np.linalg.solve(m_then, np.r_[r.point, 1.0])
        x, y, z = (m_now @ local)[:3]
        point = (float(x), float(y), float(z))
    return symmetry.shifted(r, a=pair.a, b=pair.b, shift=shift, start=start, cycle=assembly.cycle_deg,
                            point=point)


def _walk_range(pair: PairSpec, grid: Grid) -> tuple[int, int]:
    """First and last fine node the pair is checked over."""
    last = len(grid.fine) - 1
    if pair.window_deg is not None:
        lo, hi = pair.window_deg
        start = int(math.ceil((lo - grid.fine[0]) / grid.h - 1e-9))
        if hi <= lo:
            return start, start                   # a single phase
        end = int(math.ceil((hi - grid.fine[0]) / grid.h - 1e-9)) - 1     # up to, not at, its end
        return max(start, 0), min(max(end, start), last)
    if pair.period_deg:
        return 0, min(last, int(math.ceil(pair.period_deg / grid.h - 1e-9)))
    return 0, last


def _sweep_pair(pair: PairSpec, bodies: dict[str, Body], grid: Grid) -> PairResult:
    pc = PairState(pair, bodies, grid)
    result = _verdict(pair, pc, grid)
    if result.samples is None:
        nodes = sorted(pc.exact)
        result.samples = (grid.fine[nodes], np.array([pc.exact[i] for i in nodes]))
    return result


def _verdict(pair: PairSpec, pc: "PairState", grid: Grid) -> PairResult:
    k, n = grid.k, len(grid.phases)
    if pair.kind == "joint":
        # a turn about the common axis, bore and shaft round: the same state all round
        checks = [int(c) * k for c in np.unique(np.linspace(0, n - 1, 8).astype(int))]
        for i in checks:
            pc.colliding(i)
        if pc.hits:
            return _colliding_result(pc, [])
        best = checks[0]                 # the same gap all round: measured once
        pc.distance(best)
        return PairResult(pair.a, pair.b, pair.kind, pc.exact[best], float(grid.fine[best]), False,
                          queries=pc.q, phases_evaluated=pc.evaluated())
    w0, w1 = _walk_range(pair, grid)
    nearest = _nearest(pc, grid, w0, w1)            # where the parts' boxes are nearest
    if not pc.moving_z and pc.overlap_z is None:
        # every slab of one part is apart in z from every slab of the other, and stays so:
        # where they are nearest in x-y the distance is the z gap
        d = pc.distance(nearest)
        if d - pc.z_floor <= refine_tolerance(d):
            return PairResult(pair.a, pair.b, pair.kind, d, float(grid.fine[nearest]), False,
                              certified_min_mm=min(pc.z_floor, d), queries=pc.q, phases_evaluated=pc.evaluated())
    turned = _turned(pair, pc, grid, w0, w1, nearest)
    if turned is not None:
        return turned
    apart = _separated(pair, pc, grid, w0, w1, nearest)
    if apart is not None:
        return apart
    # where the images bound the pair (a floor above 0) but not at the phase their boxes are
    # nearest (a planet passing a frame screw: 13.0 mm bound and minimum, 24.6 mm there), what
    # is left is to find the minimum: the general walk does, and its tightening stops at the
    # floor; the 2D walk would certify every phase again, at 4 times the cost
    flat = _planar(pair, pc, grid, w0, w1) if pc.floor <= 0.0 else None
    if flat is not None:
        return flat
    ranges, nodes, S = walk(pc, w0, w1)
    if pc.hits:
        return _colliding_result(pc, ranges)
    if not pc.exact:                    # never near enough to ask: measure where nearest
        pc.distance(min(nodes, key=lambda n: (n[1], n[0]))[0])
    # the distances measured in 2D may overstate the parts' by the slack: so may the bounds
    certified = max(refine(pc, nodes, S, w0) - pc.slack, min(pc.floor, min(pc.exact.values())))
    best = min(pc.exact, key=lambda i: (pc.exact[i], i))
    if certified < certified_floor(pc.exact[best]):
        # the motion bound alone cannot certify a part this fast to the tolerance: the 2D
        # walk follows its near features (its bound holds for the 3D distance too)
        walked = _planar_walk(pair, pc, grid, w0, w1, convex=True)
        if walked is not None:
            certified = min(max(certified, walked[0].certified), pc.exact[best])
    return PairResult(pair.a, pair.b, pair.kind, pc.exact[best], float(grid.fine[best]), False,
                      certified_min_mm=certified, queries=pc.q, phases_evaluated=pc.evaluated())


SEPARATED_MM = 5.0
"""Pairs whose slab boxes stay at least this far apart at every sampling phase are first
certified by the directions across the gap between them (``separation``)."""
SEPARATION_QUERIES = 4
"""Distance queries that certification may spend, each adding the direction at its phase."""


def _separated(pair: PairSpec, pc: "PairState", grid: Grid, w0: int, w1: int, nearest: int) -> PairResult | None:
    """The verdict on two parts that stay far apart, certified by their separation along the
    directions across the gap from where their boxes are nearest (``nearest``, a fine node;
    ``separation``), or None: parts that come near, or whose near features are not convex
    (the hulls' distance falls short)."""
    if pair.kind in ("mesh", "joint"):
        return None
    if pc.bound(nearest) < SEPARATED_MM or _boxed(grid, pair, min(nearest // grid.k, len(grid.phases) - 1)):
        return None
    bound = separation.NodeBound(separation.hull_points(pc.a.part.vertices),
                                 separation.hull_points(pc.b.part.vertices), grid.poses[pair.a], grid.poses[pair.b],
                                 grid.turning((pair.a, pair.b)), (grid.still(pair.a), grid.still(pair.b)))
    moved = np.concatenate([[0.0], np.cumsum(grid.motion_bound(pair.a, pair.b))])
    at: int | None = nearest
    for _ in range(SEPARATION_QUERIES):
        if at is None or any(at == i for i, _ in bound.anchors):
            return None                     # a direction from there already, and still short
        bound.add(at, separation.direction(bound.pa, bound.pb, *pc.mats(at)))
        apart = float(bound(np.array([at]))[0])
        if apart <= 0.0:
            return None                     # the hulls meet there (a planet in its ring)
        d = pc.distance(at)
        if d <= 0.0 or apart < certified_goal(d):
            return None                     # the hulls lie nearer than the parts: not convex there
        best = min(pc.exact, key=lambda i: (pc.exact[i], i))
        low, at = separation.certify(bound, w0, w1, moved, certified_goal(pc.exact[best]))
        if at is None:
            return PairResult(pair.a, pair.b, pair.kind, pc.exact[best], float(grid.fine[best]), False,
                              certified_min_mm=min(low, pc.exact[best]), queries=pc.q,
                              phases_evaluated=pc.evaluated())
    return None


def _nearest(pc: "PairState", grid: Grid, w0: int, w1: int) -> int:
    """The node of w0, w0 + k, ... w1 where the pair's box bound is least (the first of equals)."""
    k, n = grid.k, len(grid.phases)
    if w0 % k:
        return min(range(w0, w1 + 1, k), key=lambda i: (pc.bound(i), i))
    last = min(w1 // k, n - 1)
    head = [(w0 // k + int(np.argmin(pc.coarse_bound[w0 // k:last + 1]))) * k] if w0 // k <= last else []
    tail = range(max(w0, (last + 1) * k), w1 + 1, k)     # the node that closes the cycle
    return min([*head, *tail], key=lambda i: (pc.bound(i), i))


def _boxed(grid: Grid, pair: PairSpec, c: int) -> bool:
    """Whether one part's box holds the other's at coarse phase c (a planet in its ring, a
    shaft through a carrier): their hulls meet, and no direction separates them."""
    (la, ha), (lb, hb) = ((grid.boxes[n][0][c].min(axis=0), grid.boxes[n][1][c].max(axis=0)) for n in (pair.a, pair.b))
    return bool(np.all(la <= lb) and np.all(hb <= ha) or np.all(lb <= la) and np.all(ha <= hb))


TURN_NODES = 40
"""A pair is tried as a turn about a fixed axis (``revolution``) where the motion bound would
need more than about this many nodes to certify it."""


def _turned(pair: PairSpec, pc: "PairState", grid: Grid, w0: int, w1: int, nearest: int) -> PairResult | None:
    """The verdict on two parts of which one only turns about an axis fixed in the other, or
    orbits it on a carrier, where their images about that axis (``revolution``) certify the
    distance measured where their boxes are nearest (``nearest``); else None, with that bound kept as the
    pair's floor for the walks.  Tried only where the walk would be long: a turn seen from far
    off, against the tolerance."""
    if pc.moving_z or pair.kind == "mesh":
        return None
    near = pc.bound(nearest)
    moved = float(grid.motion_bound(pair.a, pair.b)[w0:w1].sum())
    if near <= 0.0 or moved < TURN_NODES * refine_tolerance(near):
        return None
    d = pc.distance(nearest)                 # 0 where one part is inside the other: then at every phase
    if d <= 0.0:
        return None
    goal = d - refine_tolerance(d)
    cell = refine_tolerance(d) / 8.0
    bound = grid.revolution_bound(pc.a, pc.b, goal, cell)
    if bound is None:
        bound = grid.orbit_bound(pc.a, pc.b, goal, cell)
    if bound is None or bound <= 0.0:
        return None
    pc.floor = max(pc.floor, bound)
    if bound < goal:
        return None
    return PairResult(pair.a, pair.b, pair.kind, d, float(grid.fine[nearest]), False,
                      certified_min_mm=min(bound, d), queries=pc.q, phases_evaluated=pc.evaluated())


PROJECTION_MATCH_MM = 0.001
"""How closely (mm) the 3D distance must match the 2D minimum of two parts seen along z
for the 2D walk's verdict to stand."""
BAND_STEP_MM = 0.5
"""The band beyond a plate's faces is rounded up to a multiple of this (mm), to share models."""
def _planar(pair: PairSpec, pc: "PairState", grid: Grid, w0: int, w1: int) -> PairResult | None:
    """The verdict of the 2D branch and bound (``planar_walk``), or None where it does not
    apply: parts moving in z, no 2D model, outlines that overlap or may meet (the general
    walk finds the collisions), or a 2D bound too far below the parts' 3D distance."""
    walked = _planar_walk(pair, pc, grid, w0, w1)
    if walked is None:
        return None
    found, mdl = walked
    # whatever else is left to do, the 2D bound holds for the parts' distance over the range
    pc.floor = max(pc.floor, found.certified)
    d, node = found.best, found.node
    if not mdl.exact:
        # the 2D distance is a bound: the parts' own distance where it dips deepest
        # (every 2D distance is a lower bound on the 3D one, and the 2D minimum is measured
        # to ``ABS_TOL_MM``: where the 3D distance matches it, the 3D minimum is measured too;
        # elsewhere the parts' heights matter, and the general walk measures them)
        d, node = min((pc.distance(i, containment=False), i) for i in [found.node, *found.lows])
        if d == 0.0 or not found.complete or d - found.best > PROJECTION_MATCH_MM:
            return None
    nodes = sorted(dict(found.samples).items())
    result = PairResult(pair.a, pair.b, pair.kind, d, float(grid.fine[node]), False,
                        certified_min_mm=min(found.certified, d), queries=pc.q,
                        phases_evaluated=pc.evaluated() + found.phases)
    result.samples = (grid.fine[[n for n, _ in nodes]], np.array([v for _, v in nodes]))
    return result


def _planar_walk(pair: PairSpec, pc: "PairState", grid: Grid, w0: int, w1: int, *, convex: bool = False
                 ) -> tuple[planar_walk.Found, planar_walk.Model] | None:
    """The 2D walk over fine nodes w0..w1 and its model, or None where it does not apply.

    Args:
        convex: try two convex parts too (FCL measures them fast, so by default they go
            to the general walk).
    """
    if pc.moving_z:
        return None
    dz = float(grid.poses[pair.a].translate[0, 2] - grid.poses[pair.b].translate[0, 2])
    # what lies beyond a plate's faces by more than a distance between the two parts'
    # points at some phase is never the nearer at the smallest distance: only the band
    # up to it counts
    band = 0.0
    k = grid.k
    box = {c * k: float(pc.coarse_bound[c]) for c in range(len(grid.phases)) if w0 <= c * k <= w1}
    pp = grid.prism_pair(pc.a, pc.b, dz)
    if pp is not None:
        near = [w0] + [c for _, c in sorted((v, c) for c, v in box.items())[:planar_walk.SEEDS]]
        first = min(planar.inside_distance(pp, *pc.mats(i)) for i in near)
        if first <= 0.0:
            return None
        band = float(math.ceil(first / BAND_STEP_MM) * BAND_STEP_MM)
    mdl = grid.model(pc.a, pc.b, dz, band, convex=convex)
    if mdl is None or (not mdl.exact and min(box.values(), default=1.0) <= 0.0):
        return None          # seen along z, parts whose boxes meet overlap: the 2D view cannot help
    pc.dense_setup(w0, w1, band if pp is not None else math.inf)
    moving, fixed = (pair.a, pair.b) if mdl.moving_is_a else (pair.b, pair.a)
    mo = grid.motion2d(moving, fixed)
    segments = grid.motion_bound(pair.a, pair.b)[w0:w1]
    found = planar_walk.walk(mdl, mo, w0, w1, k=k, h=grid.h, segments=segments, box=box, dense=pc.dense_bound)
    pc.q.path += found.intervals if found is not None else 0
    return None if found is None else (found, mdl)


def _merge(ranges: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """Sorted, overlapping or touching runs of fine nodes merged."""
    out: list[tuple[int, int]] = []
    for lo, hi in sorted(ranges):
        if out and lo <= out[-1][1] + 1:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def _colliding_result(pc: PairState, ranges: list[tuple[int, int]]) -> PairResult:
    """The verdict on a colliding pair: its runs, and the overlap at up to three phases."""
    g = pc.grid
    runs = _merge(list(ranges) + [(i, i) for i in pc.hits])
    sample = sorted({(lo + hi) // 2 for lo, hi in sorted(runs, key=lambda r: (r[0] - r[1], r[0]))[:3]})
    sample = [i if i in pc.hits or pc.colliding(i) else runs[0][0] for i in sample]
    pen = [(narrow.penetration(pc.a, pc.b, *pc.mats(i), pc.q), i) for i in sorted(set(sample))]
    (vol, depth, centre), worst = max(pen, key=lambda t: (t[0][0], -t[1]))
    if pc.contained and vol == 0.0:
        depth = 0.0
    phase_ranges = [(float(g.fine[lo]), float(g.fine[hi])) for lo, hi in runs]
    if pc.pair.period_deg:
        # the relative motion repeats each period: so do its collisions
        end = float(g.fine[-1])
        shifted = []
        for m in range(1, int(math.ceil((end - g.fine[0]) / pc.pair.period_deg)) + 1):
            off = m * pc.pair.period_deg
            shifted += [(lo + off, min(hi + off, end)) for lo, hi in phase_ranges if lo + off <= end]
        phase_ranges = sorted(phase_ranges + shifted)
    return PairResult(pc.pair.a, pc.pair.b, pc.pair.kind, -depth, float(g.fine[worst]), True,
                      pc.contained, phase_ranges, vol, None, pc.q, pc.evaluated(),
                      (float(centre[0]), float(centre[1]), float(centre[2])))
