"""The general walk: conservative advancement over one pair's phase range, then the search
for its smallest clearance and the tightening of its certificate.

At a checked phase the walk knows a lower bound d on the distance (a slab-box bound, else
an exact query: FCL, or 2D against a plate); the next phase it checks is the furthest one
the parts cannot reach in between (``motion_bound``).  Between checks with bounds d_i, d_j
and motion bound D the distance is at least (d_i + d_j - D) / 2 (``interval_bound``).  A
contact stops the advance: its run is crossed a sampling step at a time and its ends found
to the fine step, so no collision hides between checks.  Afterwards the smallest
clearance is searched for between the checks (``refine``), and the weakest intervals are
halved until the certificate is within the tolerance (``tighten``), within
``TIGHTEN_BUDGET`` queries and ``FALLBACK_BUDGET`` more while it stays below the
guarantee's floor.  ``PairState`` holds one pair's queries, cached and counted.
"""
from __future__ import annotations

import heapq
import math

import numpy as np

from geomgen.interference import narrow, planar, planar_walk
from geomgen.interference.bounds import boxes_hold, lower_bound, ring_bound, world_boxes
from geomgen.interference.grid import Grid
from geomgen.interference.motion_bound import cumulative, furthest_node
from geomgen.interference.narrow import Body, Queries
from geomgen.interference.tolerance import ABS_TOL_MM, certified_floor, certified_goal, refine_tolerance
from geomgen.mechanisms.assembly import PairSpec

WALK_FRACTION = 0.5
"""The general walk steps as far as lets a clear pair come closer than its clearance by
``ABS_TOL_MM`` plus this fraction of it between checks; ``tighten`` then brings the
certificate within the tolerance."""
REFINE_BUDGET = 24
"""Distance queries a pair may spend refining its minimum after the walk."""
REFINE_STALE = 6
"""Refinement away from the best stops after this many queries in a row that found
nothing lower."""
COVER = 16
"""After the walk, every COVER-th sampling phase is measured unless its box bound rules it out."""
TIGHTEN_BUDGET = 400
"""Distance queries a pair may spend raising its certificate to the tolerance."""
FALLBACK_BUDGET = 1600
"""Further distance queries a pair may spend when, after ``TIGHTEN_BUDGET``, its certificate
still lies below the guarantee's floor (``tolerance.certified_floor``), to bring it halfway
from the floor to the goal; a pair still short after them is named in the report as not
certified to the tolerance."""
SCAN_BUDGET = 16
"""Sampling phases a pair may measure after the walk, where its certificate is weakest first."""


def step_target(clearance: float) -> float:
    """The distance (mm) the walk lets a pair approach before its next check, given the
    smallest clearance found so far.  Between checks i and j the bound is
    (d_i + d_j - D) / 2 >= (d_j + target) / 2, so ``target = (1 - 2 r) c - 2 ABS_TOL``
    (r = ``WALK_FRACTION``) keeps it above c - ABS_TOL - r c; never below 0."""
    if not math.isfinite(clearance):
        return 0.0
    return max(0.0, (1.0 - 2.0 * WALK_FRACTION) * clearance - 2.0 * ABS_TOL_MM)



DENSE_BLOCK = 2000
"""Fine nodes the ring bound is computed for at once."""
DENSE_SLAB_PAIRS = 16
"""Slab pairs (of the two parts) up to which the ring bound at every fine phase is taken
slab by slab; beyond, each part's rings are merged into one."""


def _merged_ring(rings: np.ndarray) -> np.ndarray:
    """The ring (1, 4) holding all of a part's slab rings (s, 4)."""
    return np.array([[rings[:, 0].min(), rings[:, 1].max(), rings[:, 2].min(), rings[:, 3].max()]])



class PairState:
    """The queries of one pair at fine nodes, cached, counted."""

    def __init__(self, pair: PairSpec, bodies: dict[str, Body], grid: Grid) -> None:
        self.pair, self.grid = pair, grid
        self.a, self.b = bodies[pair.a], bodies[pair.b]
        self.q = Queries()
        self.exact: dict[int, float] = {}      # fine node -> distance (0: colliding)
        self.contact: dict[int, bool] = {}     # fine node -> whether the parts overlap there
        self.hits: set[int] = set()            # fine nodes found colliding
        self.queried: set[int] = set()         # fine nodes where FCL was asked
        self.contained = False
        self.coarse_bound = lower_bound(grid.boxes[pair.a], grid.boxes[pair.b], self.a.rings, self.b.rings,
                                        grid.mats[pair.a], grid.mats[pair.b])
        # the motion is planar: where the parts' z offset is fixed, slabs apart in z stay apart
        dz = grid.poses[pair.a].translate[:, 2] - grid.poses[pair.b].translate[:, 2]
        self.moving_z = bool(np.ptp(dz) > 1e-9)
        za = self.a.rings[:, 2:4] + dz[0]
        zb = self.b.rings[:, 2:4]
        gap = np.maximum(0.0, np.maximum(za[:, None, 0] - zb[None, :, 1], zb[None, :, 0] - za[:, None, 1]))
        self.z_gap = gap                       # (s_a, s_b) z gap of each slab pair, mm (at phase 0)
        self.z_split = bool((gap > 0.0).any())
        self.z_floor = float(gap[gap > 0.0].min()) if self.z_split else math.inf
        self.overlap_z = (gap == 0.0) if (gap == 0.0).any() else None
        self._nodes: dict[int, tuple] = {}     # fine node -> transforms and slab world boxes
        self._mats: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._bounds: dict[tuple[int, bool], float] = {}
        # in 2D where that is the quicker way (measured, benchmarks/sweep.py): a part that is
        # not a plate against a plate (FCL is slow on long parallel meshes), and gear teeth
        # in mesh; two plates apart otherwise go to FCL (GEOS is slow on a gear in a ring)
        flat = pair.kind == "mesh" or planar.is_prism(self.a.part) != planar.is_prism(self.b.part)
        self.prism = grid.prism_pair(self.a, self.b, float(dz[0])) if flat and not self.moving_z else None
        # how much a distance measured in 2D may overstate the parts' (``planar.PrismPair.slack``)
        self.slack = self.prism.slack if self.prism is not None else 0.0
        # a lower bound (mm) on the parts' distance over the whole range, known before the
        # general walk (the 2D walk's certificate where its verdict could not stand)
        self.floor = -math.inf
        self.flat_misses = 0

    def evaluated(self) -> int:
        """Distinct fine nodes where a narrow-phase query ran."""
        return len(self.queried)

    def mats(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """The two parts' 4x4 transforms at fine node i (computed once)."""
        m = self._mats.get(i)
        if m is None:
            m = self._mats[i] = (self.grid.matrix(self.pair.a, i), self.grid.matrix(self.pair.b, i))
        return m

    def _node(self, i: int) -> tuple[np.ndarray, np.ndarray, tuple, tuple]:
        """(ma, mb, boxes of a, boxes of b) at fine node i, computed once."""
        if i not in self._nodes:
            ma, mb = self.mats(i)
            self._nodes[i] = (ma, mb, world_boxes(self.a.corners, ma[None]), world_boxes(self.b.corners, mb[None]))
        return self._nodes[i]

    def bound(self, i: int) -> float:
        """Box lower bound on the distance at fine node i, mm."""
        g = self.grid
        if i % g.k == 0 and i // g.k < len(g.phases):
            return float(self.coarse_bound[i // g.k])
        return self._node_bound(i, None)

    def _node_bound(self, i: int, mask: np.ndarray | None) -> float:
        """Box bound at fine node i, over the slab pairs in ``mask`` only if given; cached."""
        key = (i, mask is not None)
        if key not in self._bounds:
            self.q.bound += 1
            ma, mb, ba, bb = self._node(i)
            self._bounds[key] = float(lower_bound(ba, bb, self.a.rings, self.b.rings, ma[None], mb[None],
                                                  mask=mask)[0])
        return self._bounds[key]

    def dense_setup(self, w0: int, w1: int, within: float) -> None:
        """Prepare ``dense_bound`` over fine nodes w0..w1: the slab pairs nearer in z than
        ``within`` (mm) count, their rings merged into one per part where they are many;
        the rest are never nearer than their z gap (the z offset is fixed here)."""
        gap = self.z_gap
        keep = gap < within
        self._dense_floor = float(gap[~keep].min()) if (~keep).any() else math.inf
        ia, ib = np.flatnonzero(keep.any(axis=1)), np.flatnonzero(keep.any(axis=0))
        ra, rb = self.a.rings[ia], self.b.rings[ib]
        if len(ia) * len(ib) > DENSE_SLAB_PAIRS:
            ra, rb = _merged_ring(ra), _merged_ring(rb)
        self._dense_rings = (ra, rb) if len(ia) and len(ib) else None
        self._dense_range = (w0, w1)
        self._dense: np.ndarray | None = None

    def dense_bound(self, i: int, j: int) -> np.ndarray:
        """(j - i + 1,) ring lower bounds on the distance at every fine node i..j (within the
        range of ``dense_setup``), mm; computed in blocks of ``DENSE_BLOCK`` nodes as needed."""
        w0, w1 = self._dense_range
        if self._dense is None:
            self._dense = np.full(w1 - w0 + 1, np.nan)
        out = self._dense
        for b0 in range((i - w0) // DENSE_BLOCK * DENSE_BLOCK, j - w0 + 1, DENSE_BLOCK):
            b1 = min(b0 + DENSE_BLOCK, w1 - w0 + 1)
            if not np.isnan(out[b0]):
                continue
            out[b0:b1] = self._dense_floor
            if self._dense_rings is not None:
                ra, rb = self._dense_rings
                ta = self.grid.poses[self.pair.a].translate[w0 + b0:w0 + b1]
                tb = self.grid.poses[self.pair.b].translate[w0 + b0:w0 + b1]
                out[b0:b1] = np.minimum(ring_bound(ra, rb, ta, tb), self._dense_floor)
            self.q.bound += b1 - b0
        return out[i - w0:j - w0 + 1]

    def _holds(self, i: int) -> bool:
        """Whether one part's box holds the other's at fine node i (containment possible)."""
        _, _, ba, bb = self._node(i)
        return boxes_hold(ba, bb, 0) or boxes_hold(bb, ba, 0)

    def _inside(self, i: int) -> bool:
        """Whether one part lies inside the other at fine node i (where one box holds the other)."""
        ma, mb, ba, bb = self._node(i)
        return ((boxes_hold(ba, bb, 0) and narrow.inside(self.a, self.b, ma, mb, self.q)) or
                (boxes_hold(bb, ba, 0) and narrow.inside(self.b, self.a, mb, ma, self.q)))

    def colliding(self, i: int) -> bool:
        """Whether the parts overlap (or one holds the other) at fine node i."""
        if i in self.contact:
            return self.contact[i]
        hit = False
        if self.bound(i) == 0.0:
            self.queried.add(i)
            ma, mb = self.mats(i)
            flat = None
            if self.prism is not None:
                flat, secs = planar.overlaps(self.prism, ma, mb)
                self.q.planar_overlap += 1
                self.q.narrow_seconds += secs
            if flat is not None:
                hit = flat
                if hit and self.prism is not None and planar.holds(self.prism, ma, mb):
                    self.contained = True
            else:
                hit = narrow.collide(self.a, self.b, ma, mb, self.q)
                if not hit and self._inside(i):
                    self.contained = hit = True
                elif hit and not self.contained and (
                        (self.b.convex and narrow.holds(self.b, self.a, mb, ma, self.q))
                        or (self.a.convex and narrow.holds(self.a, self.b, ma, mb, self.q))):
                    self.contained = True
        self.contact[i] = hit
        if hit:
            self.hits.add(i)
            self.exact[i] = 0.0
        return hit

    def distance(self, i: int, *, containment: bool = True) -> float:
        """Distance at fine node i, mm; 0 where the parts overlap.

        Args:
            containment: also test whether one part lies inside the other where one box
                holds the other.  The walk leaves it out: moving continuously, a part
                cannot get inside another without its surface crossing the other's.
        """
        if i in self.exact:
            return self.exact[i]
        if self.contact.get(i, False):
            return 0.0
        ma, mb = self.mats(i)
        self.queried.add(i)
        d = None
        if self.prism is not None:
            d, secs = planar.distance(self.prism, ma, mb)
            self.q.planar_distance += 1
            self.q.narrow_seconds += secs
            if d is not None and (d == 0.0 or containment) and self.colliding(i):
                return 0.0                         # crossing outlines, or one inside the other
        if d is None:
            if self.prism is not None:
                self.flat_misses += 1
                if self.flat_misses >= 3:          # the rest of the part is the nearer: FCL
                    self.prism = None
            d = narrow.distance(self.a, self.b, ma, mb, self.q)
            if d == 0.0 or (containment and i not in self.contact and self._holds(i)):
                if self.colliding(i):              # meeting surfaces, or one inside the other
                    return 0.0
        self.exact[i] = d
        return d

    def overlap_value(self, i: int, d: float) -> float:
        """Lower bound (mm) on the distance of the slab pairs that overlap in z at node i,
        given a lower bound ``d`` on the whole distance there (inf: no such pairs)."""
        if self.moving_z or not self.z_split:
            return d
        return max(d, self.walk_bound(i))

    def walk_bound(self, i: int) -> float:
        """Lower bound (mm) on the distance of the slab pairs that overlap in z at fine node
        i (the others keep their z gap, ``z_floor``, at every phase)."""
        if self.moving_z or not self.z_split:
            return self.bound(i)
        if self.overlap_z is None:
            return math.inf
        return self._node_bound(i, self.overlap_z)



Node = tuple[int, float, float]
"""A checked fine node: (index, lower bound on the distance, lower bound on the distance of
the slab pairs that overlap in z)."""


def walk(pc: PairState, w0: int, w1: int) -> tuple[list[tuple[int, int]], list[Node], np.ndarray]:
    """Conservative advancement from fine node w0 to w1.

    Returns:
        The colliding runs (first, last fine node), the checked nodes, and the motion bound
        S over the range (S[i - w0]: cumulative, mm).
    """
    g = pc.grid
    if w1 > w0:
        S = cumulative(g.motion_bound(pc.pair.a, pc.pair.b)[w0:w1])
    else:
        S = np.zeros(1)
    best = min(pc.exact.values(), default=math.inf)
    nodes: list[Node] = []
    ranges: list[tuple[int, int]] = []

    def reach(i: int, full: float, over: float) -> int:
        """The next node to check: as far as the parts cannot close the allowance."""
        target = 0.0 if pc.hits else step_target(best)
        allowance = full - target
        if pc.z_floor >= (0.0 if pc.hits else max(0.0, best - ABS_TOL_MM - WALK_FRACTION * best)):
            allowance = max(allowance, over - target)   # the z-apart slab pairs hold the floor
        return furthest_node(S, i - w0, allowance, w1 - w0) + w0

    i = w0
    while True:
        full = pc.bound(i)
        if full == 0.0 and pc.distance(i, containment=i == w0) == 0.0 and pc.colliding(i):
            first = last = i
            while last < w1:                     # through the collision by coarse steps
                j = min(last + g.k, w1)
                if not pc.colliding(j):
                    lo, hi = last, j             # then back to its end, to the fine step
                    while hi - lo > 1:
                        mid = (lo + hi) // 2
                        lo, hi = (mid, hi) if pc.colliding(mid) else (lo, mid)
                    last = lo
                    break
                last = j
            ranges.append((first, last))
            nodes += [(first, 0.0, 0.0), (last, 0.0, 0.0)]
            if last >= w1:
                break
            i = last + 1
            continue
        if i in pc.exact:
            full = pc.exact[i]
            best = min(best, full)
        over = pc.overlap_value(i, full)
        weak = full < best if i >= w1 else reach(i, full, over) < min(i + g.k, w1)
        if weak:                                  # the box bound is too weak here: ask FCL
            full = pc.distance(i, containment=False)
            if full == 0.0 and pc.colliding(i):
                continue                          # a contact: handled above
            best = min(best, full)
            over = pc.overlap_value(i, full)
        nodes.append((i, full, over))
        if i >= w1:
            break
        # every node up to the next is certified; a forced single step (too little allowance
        # for one fine segment) is checked at its end, and the two-sided bound shows its doubt
        i = reach(i, full, over)
    return ranges, nodes, S


def interval_bound(vi: float, vj: float, moved: float) -> float:
    """Lowest distance (mm) possible between two phases with distance bounds vi and vj
    when neither part can move more than ``moved`` against the other in between."""
    if math.isinf(vi) and math.isinf(vj):
        return math.inf
    if abs(vi - vj) <= moved:
        return (vi + vj - moved) / 2.0
    return max(vi, vj) - moved


def certified_between(pc: PairState, u: Node, v: Node, moved: float) -> float:
    """Certified lower bound (mm) between two checked nodes: from the distance bounds, or
    from the z-overlapping slab pairs' bounds and the z gap of the rest."""
    return max(interval_bound(u[1], v[1], moved),
               min(pc.z_floor, interval_bound(u[2], v[2], moved)))


def refine(pc: PairState, walked: list[Node], S: np.ndarray, w0: int) -> float:
    """Find and measure the smallest clearance between the walk's checks.

    First every ``COVER``-th sampling phase, then the sampling phases in the intervals with
    the weakest certificate (up to ``SCAN_BUDGET``), each unless its box bound rules out
    beating the best clearance measured; then, around the best, the intervals whose
    certified bound lies more than ``refine_tolerance`` below it are halved (up to
    ``REFINE_BUDGET`` distance queries), and elsewhere the weakest ones, until
    ``REFINE_STALE`` in a row find nothing lower.

    Returns:
        The certified minimum over the walk (mm): the smallest interval bound.
    """
    g = pc.grid
    known = {n[0]: n for n in walked}
    lo, hi = min(known), max(known)

    def merged() -> list[Node]:
        for i, d in pc.exact.items():         # every distance measured joins the nodes
            if lo <= i <= hi and (i not in known or known[i][1] < d):
                known[i] = (i, d, pc.overlap_value(i, d))
        return sorted(known.values())

    nodes = merged()
    if len(nodes) == 1:
        return float(max(nodes[0][1], min(pc.z_floor, nodes[0][2])))

    def bound_of(t: int) -> float:
        """Certified bound over the interval from node t to node t + 1."""
        u, v = nodes[t], nodes[t + 1]
        return certified_between(pc, u, v, S[v[0] - w0] - S[u[0] - w0])

    def bounds() -> list[float]:
        return [bound_of(t) for t in range(len(nodes) - 1)]

    # every COVER-th sampling phase the box bound cannot rule out, nearest first: a far
    # pair's walk takes long steps, and its minimum may lie between them
    measure(pc, [(pc.bound(i), i) for i in range(lo - lo % (COVER * g.k), hi + 1, COVER * g.k)
                  if lo <= i and i not in pc.exact])
    nodes = merged()
    # then the sampling phases where the certificate is weakest (and the box bound allows better)
    b, at = bounds(), np.array([n[0] for n in nodes])
    idx = np.array([i for i in range(lo - lo % g.k + (g.k if lo % g.k else 0), hi + 1, g.k) if i not in pc.exact],
                   dtype=int)
    if len(idx):
        within = np.asarray(b)[np.clip(np.searchsorted(at, idx) - 1, 0, len(b) - 1)]
        box = np.array([pc.bound(int(i)) for i in idx]) if idx[-1] // g.k >= len(g.phases) else \
            pc.coarse_bound[idx // g.k]
        measure(pc, list(zip(np.maximum(box, within).tolist(), idx.tolist())), SCAN_BUDGET)
    nodes = merged()

    b = bounds()
    stale = 0
    for _ in range(REFINE_BUDGET):
        best = min(pc.exact[n[0]] for n in nodes if n[0] in pc.exact)
        tol = refine_tolerance(best)
        here = next(t for t, n in enumerate(nodes) if pc.exact.get(n[0]) == best)
        local = [t for t in (here - 1, here) if 0 <= t < len(b) and b[t] < best - tol
                 and nodes[t + 1][0] - nodes[t][0] > 1]
        if local:                                # beside the best: halve the weaker side
            t = min(local, key=lambda t: (b[t], t))
        else:
            if stale >= REFINE_STALE:
                break                            # elsewhere the bound is loose, not the minimum low
            open_ = [t for t, x in enumerate(b) if x < best - tol and nodes[t + 1][0] - nodes[t][0] > 1]
            if not open_:
                break
            t = min(open_, key=lambda t: (b[t], t))     # branch and bound: the weakest first
        mid = (nodes[t][0] + nodes[t + 1][0]) // 2
        d = pc.distance(mid, containment=False)
        nodes.insert(t + 1, (mid, d, pc.overlap_value(mid, d)))
        b[t:t + 1] = [bound_of(t), bound_of(t + 1)]
        if not local:
            stale = stale + 1 if d > best - tol else 0
        if d == 0.0:
            break
    return tighten(pc, nodes, b, S, w0)


def tighten(pc: PairState, nodes: list[Node], b: list[float], S: np.ndarray, w0: int) -> float:
    """Raise every interval's certified bound to ``tolerance.certified_goal`` of the
    smallest clearance measured: first by the ring bound at each of its fine nodes, then
    by halving it with a distance query (``TIGHTEN_BUDGET`` queries, and ``FALLBACK_BUDGET``
    more while it stays below the guarantee's floor), weakest first.

    Args:
        nodes: the checked nodes, in order; b: the bound over each interval between them.
        S: the cumulative motion bound from fine node w0.

    Returns:
        The certified minimum (mm): the smallest interval bound.
    """
    lo, hi = nodes[0][0], nodes[-1][0]
    pc.dense_setup(lo, hi, math.inf)
    segments = np.diff(S)
    best = min(pc.exact[n[0]] for n in nodes if n[0] in pc.exact)
    # (bound, first node, last node, ring bound taken); no interval lies below the floor
    raised = pc.floor + pc.slack
    heap = [(max(b[t], raised), nodes[t], nodes[t + 1], False) for t in range(len(b))]
    heapq.heapify(heap)
    final: list[float] = []
    spent = 0
    while heap:
        bound, u, v, densed = heap[0]
        if bound >= certified_goal(best) + pc.slack:
            break
        heapq.heappop(heap)
        i, j = u[0], v[0]
        if not densed:
            ring = planar_walk.chain(pc.dense_bound(i, j), segments[i - w0:j - w0])
            heapq.heappush(heap, (max(bound, ring), u, v, True))
            continue
        # past the budget, only what lies below the floor goes on (to halfway from the floor to
        # the goal, so that rounding never decides), within the fallback budget
        halfway = (certified_floor(best) + certified_goal(best)) / 2.0 + pc.slack
        if j - i <= 1 or (spent >= TIGHTEN_BUDGET and (bound >= halfway
                                                      or spent >= TIGHTEN_BUDGET + FALLBACK_BUDGET)):
            final.append(bound)                   # as far as it goes
            continue
        mid = (i + j) // 2
        d = pc.distance(mid, containment=False)
        spent += 1
        if d == 0.0:
            final.append(0.0)
            break
        best = min(best, d)
        m = (mid, d, pc.overlap_value(mid, d))
        heapq.heappush(heap, (max(certified_between(pc, u, m, S[mid - w0] - S[i - w0]), raised), u, m, False))
        heapq.heappush(heap, (max(certified_between(pc, m, v, S[j - w0] - S[mid - w0]), raised), m, v, False))
    return float(min(final + [h[0] for h in heap]))


def measure(pc: PairState, candidates: list[tuple[float, int]], limit: int | None = None) -> None:
    """Measure the distance at candidate nodes, (lower bound, node) weakest first, up to
    ``limit`` of them, until a bound rules out beating the best clearance measured."""
    best = min(pc.exact.values())
    for weakest, i in sorted(candidates)[:limit]:
        if weakest >= best - refine_tolerance(best):
            break
        best = min(best, pc.distance(i, containment=False))
