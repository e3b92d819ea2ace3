"""Sweep a mechanism's checked pairs over a phase grid with python-fcl.

One BVH per part, built once.  Each part is cut into slabs along its local z (at
the z levels of its vertices, so a needle manifold becomes tube and needle slabs),
each slab with its local box.  For each pair and phase the slabs' world AABBs give
a lower bound on the parts' distance (vectorised over phases): where the boxes overlap
``fcl.collide`` decides contact; the smallest clearance is found branch-and-bound,
computing ``fcl.distance`` at phases in order of their lower bound until the bound
exceeds the best distance found.  FCL does not see a part wholly inside another:
that is tested with a point-in-mesh query wherever one box holds the other.  A
colliding pair gets its intersection volume from manifold3d at the worst of its
colliding phases, and a depth estimate (the intersection's thinnest extent).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import fcl
import manifold3d as m3d
import numpy as np

from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses
from geomgen.parts.solid import Part, inflated_plate, to_manifold

Progress = Callable[[str], None]

ABS_TOL_MM = 0.01


def slack(clearance: float) -> float:
    """How far (mm) a reported minimum clearance may exceed the smallest over the sampled
    phases (the search stops once no phase left can beat the best found by more than this)."""
    return ABS_TOL_MM if math.isfinite(clearance) else 0.0


@dataclass
class PairResult:
    """The sweep's verdict on one pair.

    Attributes:
        a, b: part names.  kind: the pair's kind (see PairSpec).
        min_clearance_mm: smallest distance over the sweep; negative: the penetration depth.
        phase_deg: the phase of that minimum (of the deepest overlap when colliding).
        collides: the parts overlap, or one lies inside the other, at some phase.
        contained: one part lies wholly inside the other at some phase.
        colliding_phases_deg: every sampled phase where they overlap.
        penetration_volume_mm3: intersection volume at the worst phase (colliding pairs).
        distance_queries: narrow-phase distance queries spent on the pair.
        point: centre of the intersection at the worst phase (colliding pairs), mm.
    """

    a: str
    b: str
    kind: str
    min_clearance_mm: float
    phase_deg: float
    collides: bool
    contained: bool = False
    colliding_phases_deg: list[float] = field(default_factory=list)
    penetration_volume_mm3: float = 0.0
    distance_queries: int = 0
    point: tuple[float, float, float] | None = None

    def as_dict(self) -> dict:
        """The report.json entry."""
        d = {"a": self.a, "b": self.b, "kind": self.kind,
             "min_clearance_mm": self.min_clearance_mm, "phase_deg": self.phase_deg,
             "collides": self.collides}
        if self.collides:
            d["contained"] = self.contained
            d["colliding_phases_deg"] = _ranges(self.colliding_phases_deg)
            d["penetration_volume_mm3"] = self.penetration_volume_mm3
        return d


def _ranges(phases: list[float]) -> list[list[float]]:
    """Sorted phases as [first, last] runs of consecutive grid phases."""
    if not phases:
        return []
    ph = sorted(phases)
    steps = np.diff(ph)
    step = float(np.min(steps)) if len(steps) else 0.0
    runs, start, prev = [], ph[0], ph[0]
    for x in ph[1:]:
        if x - prev > step * 1.5:
            runs.append([start, prev])
            start = x
        prev = x
    runs.append([start, prev])
    return runs


@dataclass
class _Body:
    part: Part
    geom: fcl.BVHModel
    obj: fcl.CollisionObject
    corners: np.ndarray          # (s, 8, 3) local box corners of each slab
    rings: np.ndarray            # (s, 4): r_min, r_max about the local z axis, z0, z1


def _axis_distance(tri: np.ndarray) -> np.ndarray:
    """(k,) distance in x-y from the z axis to each triangle (k, 3, 3) seen along z."""
    p = tri[:, :, :2]
    a, b, c = p[:, 0], p[:, 1], p[:, 2]

    def cross(u, v):
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    o = np.zeros_like(a)
    s1, s2, s3 = cross(b - a, o - a), cross(c - b, o - b), cross(a - c, o - c)
    inside = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))

    def seg(u, v):
        d = v - u
        t = np.clip(-(u * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-300), 0.0, 1.0)
        q = u + t[:, None] * d
        return np.hypot(q[:, 0], q[:, 1])

    dist = np.minimum(np.minimum(seg(a, b), seg(b, c)), seg(c, a))
    return np.where(inside, 0.0, dist)


def slab_boxes(vertices: np.ndarray, faces: np.ndarray, max_slabs: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """Local boxes (s, 2, 3) and rings (s, 4) covering a mesh slab by slab along z, mm.

    Slabs run between the mesh's distinct vertex z levels (at most ``max_slabs``
    evenly spaced otherwise); each holds every triangle that reaches into it, cut to
    the slab in z.  A ring is (r_min, r_max, z0, z1) about the local z axis, the
    axis every part turns about.  Neighbouring slabs with the same bounds merge.
    """
    zs = np.unique(np.round(vertices[:, 2], 6))
    if len(zs) > max_slabs + 1:
        zs = np.linspace(zs[0], zs[-1], max_slabs + 1)
    tri = vertices[faces]
    tlo, thi = tri.min(axis=1), tri.max(axis=1)
    rmax = np.hypot(tri[:, :, 0], tri[:, :, 1]).max(axis=1)
    rmin = _axis_distance(tri)
    boxes: list[np.ndarray] = []
    rings: list[np.ndarray] = []
    for z0, z1 in zip(zs[:-1], zs[1:]):
        sel = (tlo[:, 2] <= z1) & (thi[:, 2] >= z0)   # faces lying in a slab boundary count
        if not sel.any():
            continue
        lo = np.r_[tlo[sel, :2].min(axis=0), z0]
        hi = np.r_[thi[sel, :2].max(axis=0), z1]
        ring = np.array([rmin[sel].min(), rmax[sel].max(), z0, z1])
        if (boxes and np.allclose(boxes[-1][0, :2], lo[:2]) and np.allclose(boxes[-1][1, :2], hi[:2])
                and np.allclose(rings[-1][:2], ring[:2])):
            boxes[-1][1, 2] = z1
            rings[-1][3] = z1
        else:
            boxes.append(np.array([lo, hi]))
            rings.append(ring)
    if not boxes:
        boxes.append(np.array([vertices.min(axis=0), vertices.max(axis=0)]))
        rings.append(np.array([0.0, np.inf, -np.inf, np.inf]))
    return np.array(boxes), np.array(rings)


def _body(part: Part) -> _Body:
    bvh = fcl.BVHModel()
    bvh.beginModel(len(part.vertices), len(part.faces))
    bvh.addSubModel(part.vertices, part.faces)
    bvh.endModel()
    boxes, rings = slab_boxes(part.vertices, part.faces)
    idx = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
    corners = np.stack([np.stack([b[idx[:, 0], 0], b[idx[:, 1], 1], b[idx[:, 2], 2]], axis=1) for b in boxes])
    return _Body(part, bvh, fcl.CollisionObject(bvh, fcl.Transform()), corners, rings)


def _world_boxes(corners: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World AABBs (lo, hi), each (n, s, 3), of slab corners (s, 8, 3) under transforms (n, 4, 4)."""
    w = np.einsum("nij,skj->nski", m[:, :3, :3], corners) + m[:, None, None, :3, 3]
    return w.min(axis=2), w.max(axis=2)


def _lower_bound(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray],
                 ra: np.ndarray, rb: np.ndarray, ma: np.ndarray, mb: np.ndarray) -> np.ndarray:
    """(n,) lower bound on the distance of two slabbed parts at each phase, mm.

    Per slab pair, the larger of the world-box gap and the ring gap (parts turn about
    z, so a slab stays within its ring about the part's axis), then the smallest over
    slab pairs.
    """
    (alo, ahi), (blo, bhi) = a, b
    gap = np.maximum(0.0, np.maximum(alo[:, :, None, :] - bhi[:, None, :, :],
                                     blo[:, None, :, :] - ahi[:, :, None, :]))
    box = np.sqrt((gap ** 2).sum(axis=3))
    d = np.hypot(*(ma[:, :2, 3] - mb[:, :2, 3]).T)[:, None, None]
    za0, za1 = ra[None, :, None, 2] + ma[:, 2, 3][:, None, None], ra[None, :, None, 3] + ma[:, 2, 3][:, None, None]
    zb0, zb1 = rb[None, None, :, 2] + mb[:, 2, 3][:, None, None], rb[None, None, :, 3] + mb[:, 2, 3][:, None, None]
    dz = np.maximum(0.0, np.maximum(za0 - zb1, zb0 - za1))
    amin, amax = ra[None, :, None, 0], ra[None, :, None, 1]
    bmin, bmax = rb[None, None, :, 0], rb[None, None, :, 1]
    dxy = np.maximum(0.0, np.maximum(np.maximum(d - amax - bmax, bmin - d - amax), amin - d - bmax))
    ring = np.sqrt(dxy ** 2 + dz ** 2)
    return np.maximum(box, ring).min(axis=(1, 2))


def _boxes_hold(inner: tuple[np.ndarray, np.ndarray], outer: tuple[np.ndarray, np.ndarray], i: int) -> bool:
    """Whether the overall box of ``inner`` lies inside that of ``outer`` at phase i."""
    ilo, ihi = inner[0][i].min(axis=0), inner[1][i].max(axis=0)
    olo, ohi = outer[0][i].min(axis=0), outer[1][i].max(axis=0)
    return bool(np.all(ilo >= olo) and np.all(ihi <= ohi))


def _transform(m: np.ndarray) -> fcl.Transform:
    return fcl.Transform(m[:3, :3], m[:3, 3])


def _distance(a: _Body, b: _Body, ma: np.ndarray, mb: np.ndarray) -> float:
    a.obj.setTransform(_transform(ma))
    b.obj.setTransform(_transform(mb))
    return float(fcl.distance(a.obj, b.obj, fcl.DistanceRequest(), fcl.DistanceResult()))


def _collide(a: _Body, b: _Body, ma: np.ndarray, mb: np.ndarray) -> bool:
    a.obj.setTransform(_transform(ma))
    b.obj.setTransform(_transform(mb))
    return fcl.collide(a.obj, b.obj, fcl.CollisionRequest(), fcl.CollisionResult()) > 0


def winding_number(point: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> float:
    """Generalised winding number of a closed, outward-wound mesh about ``point`` (3,):
    1 inside, 0 outside (the sum of the triangles' signed solid angles over 4 pi)."""
    a, b, c = (vertices[faces[:, k]] - point for k in range(3))
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", b, c) * la
           + np.einsum("ij,ij->i", c, a) * lb)
    return float(np.sum(2.0 * np.arctan2(det, den)) / (4.0 * np.pi))


def _inside(inner: _Body, outer: _Body, mi: np.ndarray, mo: np.ndarray) -> bool:
    """Whether a vertex of ``inner`` lies inside ``outer`` (both placed)."""
    p = inner.part.vertices[:1]
    world = p @ mi[:3, :3].T + mi[:3, 3]
    local = (world - mo[:3, 3]) @ mo[:3, :3]
    return winding_number(local[0], outer.part.vertices, outer.part.faces) > 0.5


def _manifold(body: _Body, m: np.ndarray) -> m3d.Manifold:
    return to_manifold(body.part).transform(m[:3, :])


def _penetration(a: _Body, b: _Body, ma: np.ndarray, mb: np.ndarray) -> tuple[float, float, np.ndarray]:
    """Intersection volume (mm^3), thinnest extent (mm) and centre (3,) of the two placed parts."""
    inter = _manifold(a, ma) ^ _manifold(b, mb)
    vol = float(inter.volume())
    if vol <= 0.0:
        return 0.0, 0.0, ma[:3, 3].copy()
    pts = np.asarray(inter.to_mesh64().vert_properties)[:, :3]
    # thinnest extent along the intersection's principal axes
    centred = pts - pts.mean(axis=0)
    _, _, axes = np.linalg.svd(centred, full_matrices=False)
    proj = centred @ axes.T
    depth = float(np.min(proj.max(axis=0) - proj.min(axis=0)))
    return vol, depth, (pts.min(axis=0) + pts.max(axis=0)) / 2.0


def sweep(assembly: Assembly, phases_deg: np.ndarray, *,
          progress: Progress = lambda s: None) -> list[PairResult]:
    """Check every pair of ``assembly`` at ``phases_deg``.

    Args:
        assembly: parts, motion and pairs.
        phases_deg: (n,) phases to sample, deg.
        progress: called with a short status as pairs finish.

    Returns:
        One result per pair, in the assembly's pair order.
    """
    phases = np.asarray(phases_deg, dtype=float)
    names = {n for pr in assembly.pairs for n in (pr.a, pr.b)}
    shared: dict[int, _Body] = {}     # parts that share a mesh share a BVH
    bodies = {}
    for p in assembly.parts:
        if p.name in names:
            key = id(p.vertices)
            if key not in shared:
                shared[key] = _body(p)
            s = shared[key]
            bodies[p.name] = _Body(p, s.geom, fcl.CollisionObject(s.geom, fcl.Transform()), s.corners,
                                   s.rings)
    poses: dict[str, Poses] = assembly.motion(phases)
    mats = {n: poses[n].matrices() for n in bodies}
    boxes = {n: _world_boxes(bodies[n].corners, mats[n]) for n in bodies}
    results = []
    for k, pair in enumerate(assembly.pairs, start=1):
        results.append(_sweep_pair(pair, bodies, mats, boxes, phases))
        if k % 5 == 0 or k == len(assembly.pairs):
            progress(f"interference {k}/{len(assembly.pairs)} pairs")
    return results


def _sweep_pair(pair: PairSpec, bodies, mats, boxes, phases) -> PairResult:
    a, b = bodies[pair.a], bodies[pair.b]
    ma, mb = mats[pair.a], mats[pair.b]
    bound = _lower_bound(boxes[pair.a], boxes[pair.b], a.rings, b.rings, ma, mb)
    checked = np.arange(len(phases))
    if pair.window_deg is not None:
        lo, hi = pair.window_deg
        checked = checked[(phases >= lo) & (phases <= hi)]
        bound = np.where((phases >= lo) & (phases <= hi), bound, np.inf)
    if pair.kind == "joint":
        # a turn about the common axis: the same contact state all round; check 8 phases
        checked = np.unique(np.linspace(0, len(phases) - 1, 8).astype(int))
    touching = checked[bound[checked] == 0.0]
    hits = [int(i) for i in touching if _collide(a, b, ma[i], mb[i])]
    touched = set(hits)
    contained = False
    for i in touching:
        if i in touched:
            continue
        if ((_boxes_hold(boxes[pair.a], boxes[pair.b], i) and _inside(a, b, ma[i], mb[i])) or
                (_boxes_hold(boxes[pair.b], boxes[pair.a], i) and _inside(b, a, mb[i], ma[i]))):
            hits.append(int(i))
            contained = True
    if hits:
        hits.sort()
        sample = hits if len(hits) <= 3 else [hits[j] for j in np.linspace(0, len(hits) - 1, 3).astype(int)]
        pen = [(_penetration(a, b, ma[i], mb[i]), i) for i in sample]
        (vol, depth, centre), worst = max(pen, key=lambda t: t[0][0])
        if contained and vol == 0.0:
            depth = 0.0
        return PairResult(pair.a, pair.b, pair.kind, -depth, float(phases[worst]), True, contained,
                          [float(phases[i]) for i in hits], vol, 0, tuple(map(float, centre)))
    if pair.kind == "joint":
        order = checked
    elif pair.period_deg:
        # the relative motion repeats: the gap over one period is the gap over the cycle
        order = np.nonzero(phases - phases[0] < pair.period_deg - 1e-9)[0]
        order = order[np.argsort(bound[order], kind="stable")]
    else:
        order = np.argsort(bound, kind="stable")
    if len(order) > 16:
        # a coarse pass first finds a good best early, so the bounds and the grown plate
        # then skip most of the rest
        coarse = order[order % 8 == 0]
        order = np.concatenate([coarse, order[order % 8 != 0]])
    best, where, queries = math.inf, int(order[0]), 0
    twin, builds = None, 0    # a plate of the pair grown short of the threshold: a cheap test
    for i in order:
        threshold = best - slack(best)
        if bound[i] >= threshold:
            continue
        if queries >= 4 and pair.kind != "joint" and builds < 3 and (twin is None or twin[0] > threshold):
            # built once a few distances are known, a little short so that later gains keep it valid
            twin = _twin(a, b, ma, mb, boxes[pair.a], boxes[pair.b], 0.9 * best - 2.0 * slack(best))
            builds += 1
        if twin is not None and twin[0] <= threshold and twin[1].clear_of(i):
            continue
        d = _distance(a, b, ma[i], mb[i])
        queries += 1
        if d < best:
            best, where = d, int(i)
    if not math.isfinite(best):       # nothing within the window came close enough to ask
        where = int(checked[np.argmin(bound[checked])]) if len(checked) else 0
        best = float(bound[where]) if len(checked) else math.inf
    return PairResult(pair.a, pair.b, pair.kind, float(best), float(phases[where]), False,
                      distance_queries=queries)


class _TwinCheck:
    """``collide`` against a plate grown by delta: no contact (and not inside it) means the
    other part is more than delta from the plate."""

    def __init__(self, other: _Body, grown: _Body, mo: np.ndarray, mg: np.ndarray,
                 boxes_o: tuple[np.ndarray, np.ndarray]) -> None:
        self.other, self.grown, self.mo, self.mg = other, grown, mo, mg
        self.boxes_o = boxes_o                       # the sweep's own, not computed again
        self.boxes_g = _world_boxes(grown.corners, mg)

    def clear_of(self, i: int) -> bool:
        if _collide(self.other, self.grown, self.mo[i], self.mg[i]):
            return False
        if _boxes_hold(self.boxes_o, self.boxes_g, i) and _inside(self.other, self.grown, self.mo[i], self.mg[i]):
            return False
        return True


def _twin(a: _Body, b: _Body, ma: np.ndarray, mb: np.ndarray, boxes_a, boxes_b, delta: float):
    """(delta, check) for the pair's plate grown by ``delta``, or None."""
    if delta <= 0:
        return None
    for plate, other, mp, mo, boxes_o in ((b, a, mb, ma, boxes_a), (a, b, ma, mb, boxes_b)):
        grown = inflated_plate(plate.part, delta)
        if grown is not None:
            return delta, _TwinCheck(other, _body(grown), mo, mp, boxes_o)
    return None


def summary(results: list[PairResult], phases_deg: np.ndarray) -> dict:
    """The ``interference`` block of report.json."""
    step = float(np.min(np.diff(phases_deg))) if len(phases_deg) > 1 else 0.0
    return {
        "collides": any(r.collides for r in results),
        "min_clearance_mm": min((r.min_clearance_mm for r in results), default=math.inf),
        "step_deg": step,
        "phases": int(len(phases_deg)),
        "pairs": [r.as_dict() for r in results],
        "stats": {"distance_queries": int(sum(r.distance_queries for r in results)),
                  "clearance_tolerance": f"{ABS_TOL_MM} mm"},
    }


def _family(name: str) -> str:
    """A part name without its side and number: ``right/planet_gear_2`` -> ``planet_gear``."""
    return name.rsplit("/", 1)[-1].rstrip("0123456789").rstrip("_")


def clearance_curves(assembly: Assembly, results: list[PairResult], phases_deg: np.ndarray, *,
                     count: int = 8) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """Exact clearance against phase for the closest pair of each of the ``count`` closest
    kinds of pair (for the report's plots).

    Returns:
        {(a, b): (phases (m,), clearances (m,))}; a colliding phase has clearance 0.
    """
    ranked, kinds = [], set()
    for r in sorted((r for r in results if r.kind != "joint"), key=lambda r: r.min_clearance_mm):
        kind = tuple(_family(n) for n in (r.a, r.b))      # one curve per kind of pair
        if kind not in kinds and len(ranked) < count:
            kinds.add(kind)
            ranked.append(r)
    names = {n for r in ranked for n in (r.a, r.b)}
    bodies = {p.name: _body(p) for p in assembly.parts if p.name in names}
    poses = assembly.motion(np.asarray(phases_deg, dtype=float))
    mats = {n: poses[n].matrices() for n in bodies}
    out = {}
    for r in ranked:
        a, b = bodies[r.a], bodies[r.b]
        hit = set(np.round(r.colliding_phases_deg, 9))
        d = np.array([0.0 if round(float(p), 9) in hit or _collide(a, b, mats[r.a][i], mats[r.b][i])
                      else _distance(a, b, mats[r.a][i], mats[r.b][i])
                      for i, p in enumerate(phases_deg)])
        out[(r.a, r.b)] = (np.asarray(phases_deg, dtype=float), d)
    return out
