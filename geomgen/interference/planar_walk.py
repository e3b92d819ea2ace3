"""The certified sweep of a pair whose distance is a 2D one: branch and bound on intervals.

Every part turns about z and keeps its height, so for a pair that overlaps in z the
distance is a 2D distance between outlines (``planar``): exact against a plate, and a
lower bound between two parts seen along z.  The phase range is cut at the sampling
phases; each interval gets the bound of ``paths.interval_bound``, which follows the near
vertex-edge pairs along their paths, and is halved until its bound lies within the
certified tolerance of the smallest distance found (``certified_goal``).  Intervals whose
cheap box bound already lies above that are never evaluated.

A pair whose outlines overlap at the first phase, or whose bound falls to zero anywhere,
is left to the general walk (``advancement.walk``), which finds and locates collisions.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
import shapely
from shapely import affinity

from geomgen.interference.motion_bound import two_sided
from geomgen.interference.paths import Features, Motion2D, features, interval_bound
from geomgen.interference.tolerance import ABS_TOL_MM, REL_TOL, certified_goal, refine_goal, tolerance

SAMPLE_MM = 0.15
"""The paths are sampled so that no point moves further than this between samples (mm)."""
MAX_STRIDE = 50
"""Fine phases between path samples at most."""
INEXACT_REFINE = 4
"""Where the 2D distance only bounds the 3D one, the search may spend this many times
``REFINE_WORK``: it must be complete for the verdict to stand."""
REFINE_SAMPLE_MM = 0.05
"""How far a point may move between path samples while the smallest distance is sought (mm)."""
LOWS = 6
"""Dips of the 2D distance where a pair whose 2D distance is only a bound is measured in 3D."""
CUT_DEG = 1.0
"""The first intervals are at most this long, deg."""
SEEDS = 3
"""Sampling phases measured first, where the box bound is least."""
MAX_INTERVALS = 4000
"""Intervals a pair may follow before it is left to the general walk."""
REFINE_WORK = 100_000
"""Near pairs times phases a pair may evaluate after its certificate, to measure its
smallest distance (a fixed count, so that the result never depends on the machine)."""


@dataclass
class Model:
    """Two outlines, one moving in the other's frame, and whether their 2D distance is the
    parts' 3D distance (``exact``) or only a lower bound on it.

    Attributes:
        moving, fixed: features (``paths.features``), each in its own part's frame.
        moving_geom, fixed_geom: the same outlines as shapely geometry.
        moving_is_a: the moving outline belongs to the pair's first part.
        slack: how much (mm) the 2D distance of an exact model may overstate the parts'
            (``planar.PrismPair.slack``); the walk aims that much higher and its
            certificate is that much lower.
    """

    moving: Features
    fixed: Features
    moving_geom: shapely.Geometry
    fixed_geom: shapely.Geometry
    moving_is_a: bool
    exact: bool
    slack: float = 0.0


def model(moving_geoms: list[shapely.Geometry], fixed_geom: shapely.Geometry, *, moving_is_a: bool,
          exact: bool, slack: float = 0.0) -> Model | None:
    """The 2D model of a pair, or None when an outline is empty.

    Args:
        slack: how much (mm) the outlines' distance may overstate the parts' (>= 0).
    """
    if slack < 0.0:
        raise ValueError(f"slack {slack} mm: must be >= 0")
    geoms = [g for g in moving_geoms if g is not None and not g.is_empty]
    if not geoms or fixed_geom is None or fixed_geom.is_empty:
        return None
    whole = shapely.union_all(geoms)
    return Model(features(geoms), features([fixed_geom]), whole, fixed_geom, moving_is_a, exact, slack)


def motion(c: np.ndarray, s: np.ndarray, tx: np.ndarray, ty: np.ndarray) -> Motion2D:
    """``Motion2D`` from the cosine, sine and offset of the moving part in the fixed one's frame."""
    return Motion2D(np.asarray(c, float), np.asarray(s, float), np.asarray(tx, float), np.asarray(ty, float))


def distance_at(m: Model, mo: Motion2D, i: int) -> tuple[float, bool]:
    """(2D distance between the outlines' boundaries at fine phase i, whether they overlap)."""
    placed = affinity.affine_transform(m.moving_geom, [mo.c[i], -mo.s[i], mo.s[i], mo.c[i], mo.tx[i], mo.ty[i]])
    if shapely.intersects(placed, m.fixed_geom):
        return 0.0, True
    return float(shapely.distance(placed, m.fixed_geom)), False


@dataclass
class Found:
    """What the planar walk found over its range.

    Attributes:
        certified: lower bound on the parts' distance at every phase of the range, mm: on
            the 2D distance, less the model's ``slack``.
        best: the smallest 2D distance measured, mm, at fine phase ``node``.
        samples: (fine phase index, distance) pairs measured on the way, for the plots.
        intervals: intervals evaluated.  phases: fine phases evaluated.
        lows: the fine phases of the deepest dips of the 2D distance, deepest first.
        complete: no interval may hold a distance more than ``AIM`` of the tolerance below ``best``
            (the search for it ended within ``REFINE_WORK``).
    """

    certified: float
    best: float
    node: int
    samples: list[tuple[int, float]]
    intervals: int
    phases: int
    lows: list[int]
    complete: bool


def walk(m: Model, mo: Motion2D, w0: int, w1: int, *, k: int, h: float, segments: np.ndarray,
         box: dict[int, float], dense: Callable[[int, int], np.ndarray] | None) -> Found | None:
    """Branch and bound over fine phases w0..w1.

    First every interval is brought up to ``certified_goal`` of the smallest distance
    found; then the intervals whose near pairs may come closest are followed at every
    fine phase, until none may come closer than ``refine_goal`` (at most
    ``REFINE_WORK`` of them), so that the smallest distance is measured too.

    Args:
        m, mo: the pair's 2D model and the moving outline's placement at every fine phase.
        w0, w1: the first and last fine phase of the range.
        k: fine phases per sampling step: the first cuts (and every ``CUT_DEG``).
        h: the fine step, deg.
        segments: (w1 - w0,) bound per fine segment on how far a point moves against the other.
        box: cheap lower bounds on the distance at some fine phases (the sampling ones).
        dense: dense(i, j) gives the cheap bound at every fine phase i..j (j - i + 1,),
            tried on a first interval before its near features are followed; None: never.

    Returns:
        What was found, or None when the outlines overlap or may meet in the range.
    """
    state = _State(m, mo, w0, w1, k=k, h=h, segments=segments, box=box, dense=dense)
    if not state.seed():
        return None
    if not state.search(lambda c: certified_goal(c) + m.slack, limit=MAX_INTERVALS):
        return None
    state.refine()
    return state.found()


class _State:
    """The intervals of one pair's planar walk, in a heap by their lower bound.

    Each entry is (bound, first, last, stage): stage 0 has the cheap bound from the
    sampling phases, stage 1 the dense box bound too (or needs none), stage 2 the near
    features' bound over that very interval (splitting it is the only way on).
    """

    def __init__(self, m: Model, mo: Motion2D, w0: int, w1: int, *, k: int, h: float, segments: np.ndarray,
                 box: dict[int, float], dense: Callable[[int, int], np.ndarray] | None) -> None:
        self.m, self.mo, self.w0, self.w1, self.k, self.mo_h = m, mo, w0, w1, k, h
        self.segments, self.box, self.dense = segments, box, dense
        self.S = np.concatenate([[0.0], np.cumsum(segments)])
        self.best, self.node = math.inf, w0
        self.samples: list[tuple[int, float]] = []
        self.heap: list[tuple[float, int, int, int]] = []
        self.final: list[float] = []         # bounds of single fine steps, followed
        self.near: dict[tuple[int, int], float] = {}     # the near pairs' own bound, by interval
        self.lowest: dict[tuple[int, int], tuple[float, int]] = {}   # least f and where, by interval
        self.intervals = self.phases = self.work = 0
        self.complete = False               # the smallest distance measured to ``refine_goal``

    def measure(self, i: int) -> bool:
        """Measure the 2D distance at fine phase i; False where the outlines overlap."""
        d, hit = distance_at(self.m, self.mo, i)
        if hit:
            return False
        self.samples.append((i, d))
        if d < self.best:
            self.best, self.node = d, i
        self.phases += 1
        return True

    def moved(self, i: int, j: int) -> float:
        return float(self.S[j - self.w0] - self.S[i - self.w0])

    def seed(self) -> bool:
        """The first measurements and the first intervals (between sampling phases)."""
        w0, w1, k = self.w0, self.w1, self.k
        if not self.measure(w0):
            return False
        # a few sampling phases where the box bound is least: a realistic goal from the start
        for _, c in sorted((v, c) for c, v in self.box.items())[:SEEDS]:
            if c != w0 and not self.measure(c):
                return False
        # cut at the sampling phases, and at least every CUT_DEG (the walk's result does not
        # depend on a coarse sampling step)
        h = float(self.mo_h)
        every = max(1, min(k, int(round(CUT_DEG / h))))
        cuts = sorted({w0, w1, *range(w0 - w0 % k + k, w1, k), *range(w0 - w0 % every + every, w1, every)})
        for i, j in zip(cuts[:-1], cuts[1:]):
            heapq.heappush(self.heap, (self._cheap(i, j), i, j, 0))
        return True

    def _cheap(self, i: int, j: int) -> float:
        bi, bj = self.box.get(i), self.box.get(j)
        if bi is None or bj is None:
            return -math.inf
        return chain(np.array([bi, bj]), np.array([self.moved(i, j)]))

    def search(self, goal_of: Callable[[float], float], *, limit: int, give_up: bool = False) -> bool:
        """Raise the weakest intervals until every bound reaches goal_of(best).

        Returns False when the parts may meet, or when ``limit`` intervals are spent
        unless ``give_up`` (then the search just stops there).
        """
        while self.heap:
            lb, i, j, stage = self.heap[0]
            goal = goal_of(self.best)
            if lb >= goal:
                return True
            if self.intervals >= limit:
                return give_up
            if goal <= 0.0:
                return False
            heapq.heappop(self.heap)
            if stage == 0:                        # the box bound at every fine phase first
                if self.dense is not None and j > i:
                    lb = max(lb, chain(self.dense(i, j), self.segments[i - self.w0:j - self.w0]))
                heapq.heappush(self.heap, (lb, i, j, 1))
                continue
            if stage == 2:
                if j - i <= 1:                    # one fine step: its bound is final
                    if lb <= 0.0:
                        return False
                    self.final.append(lb)
                    continue
                mid = (i + j) // 2
                heapq.heappush(self.heap, (lb, i, mid, 1))
                heapq.heappush(self.heap, (lb, mid, j, 1))
                continue
            bound = self.follow(i, j, goal)
            if bound is None:                     # too much at once: halve it first
                if j - i <= 1:
                    return False
                mid = (i + j) // 2
                heapq.heappush(self.heap, (lb, i, mid, 1))
                heapq.heappush(self.heap, (lb, mid, j, 1))
                continue
            if bound <= 0.0:
                return False                      # they may meet: the general walk decides
            heapq.heappush(self.heap, (max(lb, bound), i, j, 2))
        return True

    def refine(self) -> None:
        """Follow, at every fine phase, the intervals whose near pairs may come closer than
        ``refine_goal`` of the smallest distance, nearest first (``REFINE_WORK`` at most)."""
        estimate = {(i, j): lb for lb, i, j, stage in self.heap if stage < 2}   # closed by the box bound
        estimate.update(self.near)
        order = sorted((v, i, j) for (i, j), v in estimate.items())
        self.complete = True
        spent = self.work
        for v, i, j in order:
            if v >= refine_goal(self.best):
                break
            if self.work - spent >= REFINE_WORK * (1 if self.m.exact else INEXACT_REFINE):
                self.complete = False
                break
            self.follow(i, j, refine_goal(self.best), sample_mm=REFINE_SAMPLE_MM)

    def follow(self, i: int, j: int, goal: float, sample_mm: float = 0.0) -> float | None:
        """The near features' bound over fine phases i..j (``paths.interval_bound``), the
        paths sampled so that no point moves more than ``sample_mm`` (default
        ``SAMPLE_MM``) between samples."""
        self.intervals += 1
        moved = self.moved(i, j)
        fastest = float(self.segments[i - self.w0:j - self.w0].max()) if j > i else 0.0
        # samples as far apart as the tolerance allows (a tenth of it), at least SAMPLE_MM
        spacing = sample_mm or max(SAMPLE_MM, tolerance(self.best) / 10.0)
        stride = int(min(MAX_STRIDE, max(1, spacing // max(fastest, 1e-9))))
        # a little beyond the goal, so that the pairs left out end up clear of it; where the
        # 2D distance only bounds the 3D one, out to ``refine_goal`` from the start, so that
        # the search for the smallest distance has near pairs to go on everywhere
        reach = max(goal, 0.0) if self.m.exact else max(goal, refine_goal(self.best), 0.0)
        ib = interval_bound(self.m.moving, self.m.fixed, self.mo, i, j, radius=reach + moved + 1e-6,
                            moved=moved, stride=stride, goal=goal)
        if ib is None:
            return None
        # where no pair came near, all that is known is the bound of the pairs left out
        self.near[(i, j)] = min(ib.near, ib.bound)
        self.work += ib.work
        self.phases += len(ib.nodes)
        # every f is the distance of a real vertex-edge pair, so the outlines are no farther
        # apart there: the smallest is where to look (re-measured exactly in ``found``)
        t = int(np.argmin(ib.f))
        if math.isfinite(ib.f[t]):
            self.lowest[(i, j)] = (float(ib.f[t]), int(ib.nodes[t]))
            if ib.f[t] < self.best:
                self.best, self.node = float(ib.f[t]), int(ib.nodes[t])
        # for the clearance plot: the phases where f is the distance, or within the certified
        # tolerance of it (the distance lies between ``reliable`` and f)
        ok = np.isfinite(ib.f) & (ib.f - np.minimum(ib.f, ib.reliable) <= np.maximum(ABS_TOL_MM, REL_TOL * ib.f))
        step = max(1, len(ib.nodes) // 8)
        self.samples += [(int(ib.nodes[q]), float(ib.f[q])) for q in range(0, len(ib.nodes), step) if ok[q]]
        return ib.bound

    def found(self) -> Found:
        exact, _ = distance_at(self.m, self.mo, self.node)       # f was a bound from above there
        if exact < self.best:
            self.best = exact
        self.samples.append((self.node, self.best))
        # a bound on the parts' distance: the outlines' less what they may overstate it by
        certified = min([h[0] for h in self.heap] + self.final + [self.best]) - self.m.slack
        # where the distance dips lowest, interval by interval: where to measure in 3D when
        # the 2D distance is only a bound
        dips = sorted(set(self.lowest.values()))
        lows = [n for _, n in dips[:LOWS]]
        return Found(float(certified), self.best, self.node, self.samples, self.intervals, self.phases, lows,
                     self.complete)


def chain(b: np.ndarray, segments: np.ndarray) -> float:
    """Lower bound (mm) over an interval from lower bounds b (m,) at its fine phases and
    the motion bound of each fine segment (m - 1,): between two phases the distance falls
    no faster than the motion bound allows from either end."""
    if len(b) < 2:
        return float(b.min()) if len(b) else -math.inf
    return float(two_sided(b[:-1], b[1:], segments).min())
