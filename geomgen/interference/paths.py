"""A tight lower bound on a 2D distance over a phase interval, from the near features' paths.

Two outlines at a distance: their nearest points are a vertex of one and an edge of the
other, so the distance at any phase is the least vertex-to-edge distance, taken both ways
(the moving outline's vertices against the fixed outline's edges, in the fixed frame, and
the fixed vertices against the moving edges, in the moving frame).  Over an interval in
which no point of either moves more than D against the other (``motion_bound``), a
vertex-edge pair farther apart than R at the interval's start stays farther than R - D
throughout.  The pairs nearer than R are few; their distances are computed exactly at
every fine phase of the interval (numpy, vectorised), and between fine phases none can
fall by more than the fine segment's own motion bound.  Their least value f(t) is a real
distance, so the distance at t is min(f(t), R - D) at least and f(t) at most.

Unlike the motion bound alone, this follows the geometry: a needle tip sliding along the
hopper floor, or a gear tooth rolling through mesh, keeps a constant distance while moving
fast, and the bound stays at that distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.spatial import cKDTree

from geomgen.interference.motion_bound import ARC_MARGIN, two_sided

PIECE_MM = 2.0
"""Edges are indexed in pieces no longer than this (the distance to an edge is the least
distance to its pieces)."""
MAX_WORK = 400_000
"""Largest near pairs x fine phases an interval may evaluate; beyond, the caller splits it."""
NEIGHBOURS = 48
"""Edge pieces asked of the k-d tree per vertex at once (a vertex with more in reach asks again)."""


@dataclass
class Features:
    """An outline's vertices and edges (its own frame, mm), the edges indexed in pieces.

    Attributes:
        points: (n, 2) vertices.  a, b: (m, 2) each edge piece's ends.
        tree: k-d tree of the pieces' midpoints.  half: the longest piece's half length.
    """

    points: np.ndarray
    a: np.ndarray
    b: np.ndarray
    tree: cKDTree
    half: float


def features(geoms: list[shapely.Geometry]) -> Features:
    """The vertices and edge pieces of outlines (polygons, their holes included).

    Raises:
        ValueError: there is no edge at all.
    """
    starts, ends = [], []
    for g in geoms:
        if g is None or g.is_empty:
            continue
        for line in shapely.get_parts(shapely.boundary(g)):
            xy = shapely.get_coordinates(line)
            if len(xy) >= 2:
                starts.append(xy[:-1])
                ends.append(xy[1:])
    if not starts:
        raise ValueError("an outline with no edges")
    a, b = np.concatenate(starts), np.concatenate(ends)
    length = np.hypot(*(b - a).T)
    keep = length > 1e-12
    a, b, length = a[keep], b[keep], length[keep]
    pieces = np.maximum(1, np.ceil(length / PIECE_MM)).astype(int)
    edge = np.repeat(np.arange(len(a)), pieces)
    first = np.repeat(np.cumsum(pieces) - pieces, pieces)
    k = np.arange(len(edge)) - first
    frac0 = (k / pieces[edge])[:, None]
    frac1 = ((k + 1) / pieces[edge])[:, None]
    pa = a[edge] + frac0 * (b[edge] - a[edge])
    pb = a[edge] + frac1 * (b[edge] - a[edge])
    points = np.unique(np.round(np.concatenate([a, b]), 12), axis=0)
    half = float(np.max(np.hypot(*(pb - pa).T))) / 2.0
    return Features(points, pa, pb, cKDTree((pa + pb) / 2.0), half)


@dataclass
class Motion2D:
    """The moving outline's placement in the fixed outline's frame at each fine phase:
    x' = R(t) x + (tx, ty), with R(t) = [[c, -s], [s, c]].  Each array (N,)."""

    c: np.ndarray
    s: np.ndarray
    tx: np.ndarray
    ty: np.ndarray


def _near(pts: np.ndarray, f: Features, radius: float, slack: float) -> tuple[np.ndarray, np.ndarray]:
    """(point index, edge piece index) pairs that can matter over the interval: points
    nearer than ``radius`` to the outline, each with the pieces no farther than its
    nearest piece plus ``slack`` (twice the interval's motion bound: a farther piece
    can never become that point's nearest)."""
    if len(pts) == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    approx, _ = f.tree.query(pts, k=1, distance_upper_bound=radius + 2.0 * f.half)
    cand = np.flatnonzero(np.isfinite(approx))
    if len(cand) == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    # the nearest piece's midpoint is within half a piece of the nearest point on it
    reach = np.minimum(radius, approx[cand] + f.half + slack) + f.half
    k = min(NEIGHBOURS, f.tree.n)
    dist, idx = f.tree.query(pts[cand], k=k, distance_upper_bound=float(reach.max()))
    dist, idx = dist.reshape(len(cand), k), idx.reshape(len(cand), k)
    within = dist <= reach[:, None]
    full = within[:, -1] & (k < f.tree.n)        # maybe more pieces in reach than were asked for
    rows, cols = np.nonzero(within & ~full[:, None])
    pi, ei = cand[rows], idx[rows, cols]
    if full.any():
        lists = f.tree.query_ball_point(pts[cand[full]], r=reach[full])
        counts = np.fromiter((len(x) for x in lists), dtype=int, count=len(lists))
        pi = np.concatenate([pi, np.repeat(cand[full], counts)])
        ei = np.concatenate([ei, np.fromiter((e for x in lists for e in x), dtype=int, count=int(counts.sum()))])
    d = _point_segment(pts[pi], f.a[ei], f.b[ei])
    nearest = np.full(len(pts), np.inf)
    np.minimum.at(nearest, pi, d)
    ok = (nearest[pi] < radius) & (d <= nearest[pi] + slack)
    return pi[ok], ei[ok]


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of points p (..., 2) from segments a-b (..., 2), mm."""
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-300), 0.0, 1.0)
    q = a + t[..., None] * ab
    return np.hypot(p[..., 0] - q[..., 0], p[..., 1] - q[..., 1])


@dataclass
class IntervalBound:
    """What ``interval_bound`` found over fine phases i..j.

    Attributes:
        bound: lower bound on the distance at every phase of the interval, mm.
        nodes: the fine phases sampled.
        f: least distance of the near vertex-edge pairs at each of them (a real distance:
            the outlines are no farther apart), inf where none is near.
        reliable: f is the outlines' distance wherever f < ``reliable`` (mm).
        near: the near pairs' own bound (the pairs left out not counted): where the
            smallest distance of the interval probably lies.
        work: near pairs times phases sampled (what the evaluation cost).
    """

    bound: float
    near: float
    work: int
    nodes: np.ndarray
    f: np.ndarray
    reliable: float


def interval_bound(moving: Features, fixed: Features, motion: Motion2D, i: int, j: int, *,
                   radius: float, moved: float, stride: int = 1, goal: float | None = None
                   ) -> IntervalBound | None:
    """Lower bound on the distance of two outlines over fine phases i..j.

    Args:
        moving, fixed: the two outlines' features, each in its own frame.
        motion: the moving outline's placement in the fixed frame at every fine phase.
        i, j: first and last fine phase of the interval (i <= j).
        radius: vertex-edge pairs nearer than this (mm) at phase i are followed exactly.
        moved: bound (mm) on how far any point moves against the other outline from i to j.
        stride: the paths are sampled every ``stride`` fine phases (and at j).
        goal: the bound wanted (mm; default radius - moved): pairs whose plain bound
            between samples reaches it are not followed along their chords.

    Between fine phases each near vertex moves no further than its own chord there, raised
    to the largest of it and its neighbours' and by the arc margin (as ``motion_bound``
    does for whole parts).

    Returns:
        The bound, or None when more than ``MAX_WORK`` pair-phases would be evaluated
        (split the interval).
    """
    if j < i or radius < 0 or moved < 0:
        raise ValueError("need i <= j, radius >= 0 and moved >= 0")
    if goal is None:
        goal = radius - moved
    c, s, tx, ty = motion.c[i], motion.s[i], motion.tx[i], motion.ty[i]
    placed = np.column_stack([c * moving.points[:, 0] - s * moving.points[:, 1] + tx,
                              s * moving.points[:, 0] + c * moving.points[:, 1] + ty])
    dx, dy = fixed.points[:, 0] - tx, fixed.points[:, 1] - ty
    back = np.column_stack([c * dx + s * dy, -s * dx + c * dy])
    mp, me = _near(placed, fixed, radius, 2.0 * moved)
    fp, fe = _near(back, moving, radius, 2.0 * moved)
    if j < i + stride:
        stride = max(1, j - i)
    nodes = np.unique(np.r_[np.arange(i, j, stride), j])
    n = len(nodes)
    if (len(mp) + len(fp)) * (n + 2) > MAX_WORK:
        return None
    # one sample beyond each end, for the neighbours' chords
    ext = np.r_[max(i - stride, 0), nodes, min(j + stride, len(motion.c) - 1)]
    C, S = motion.c[ext][None, :], motion.s[ext][None, :]
    TX, TY = motion.tx[ext][None, :], motion.ty[ext][None, :]
    f = np.full(n, math.inf)
    seg = np.full(max(n - 1, 0), math.inf)
    for pts_idx, edge_idx, own, other, forward in ((mp, me, moving, fixed, True), (fp, fe, fixed, moving, False)):
        if not len(pts_idx):
            continue
        uniq, inv = np.unique(pts_idx, return_inverse=True)
        v = own.points[uniq]
        if forward:               # the moving outline's vertices, in the fixed frame
            x = C * v[:, 0:1] - S * v[:, 1:2] + TX
            y = S * v[:, 0:1] + C * v[:, 1:2] + TY
        else:                     # the fixed outline's vertices, seen from the moving one
            ddx, ddy = v[:, 0:1] - TX, v[:, 1:2] - TY
            x, y = C * ddx + S * ddy, -S * ddx + C * ddy
        p = np.stack([x[inv, 1:-1], y[inv, 1:-1]], axis=-1)
        ea, eb = other.a[edge_idx][:, None, :], other.b[edge_idx][:, None, :]
        d = _point_segment(p, ea, eb)
        f = np.minimum(f, d.min(axis=0))
        if n > 1:
            # between samples a vertex moves no further than its path length L, so the pair
            # keeps (d0 + d1 - L) / 2; where that is short of the goal (a vertex sliding
            # along an edge), it runs along its chord within ``_deviation`` of it, and the
            # chord's distance from the edge less that bounds the pair's distance
            length, dev = _path_steps(x, y)
            length, dev = length[:, 1:-1][inv], dev[:, 1:-1][inv]
            da, db = d[:, :-1], d[:, 1:]
            low = two_sided(da, db, length)
            short = low < goal
            if short.any():
                r, q = np.nonzero(short)
                exact = _segment_segment(p[r, q], p[r, q + 1], ea[r, 0], eb[r, 0], da[r, q], db[r, q]) - dev[r, q]
                low[r, q] = np.maximum(low[r, q], exact)
            seg = np.minimum(seg, low.min(axis=0))
    far = radius - moved
    path = float(f[0]) if n == 1 else float(seg.min())
    return IntervalBound(min(path, far), path, (len(mp) + len(fp)) * n, nodes, f, far)


def _path_steps(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(v, m - 1) bounds on each vertex's path over each step of its sampled path (v, m):
    its length, and how far it strays from the step's chord, mm.

    As ``motion_bound`` assumes for whole parts, a path turns within a step by no more than
    twice what it turns at the step's ends (the angles between successive chords): then it
    lies in the lens of circular arcs through the chord's ends turning that much, whose
    height is c tan(turn / 4) / 2.  Where the path may turn back (a quarter turn or more),
    the ellipse bound holds instead: a path no longer than L (the chord raised to its
    neighbours' and by the arc margin) between ends c apart strays at most sqrt(L^2 - c^2) / 2.
    """
    dx, dy = np.diff(x, axis=1), np.diff(y, axis=1)
    length = np.hypot(dx, dy)
    if length.shape[1] == 0:
        return length, length
    padded = np.concatenate([length[:, :1], length, length[:, -1:]], axis=1)
    wide = np.maximum(np.maximum(padded[:, :-2], padded[:, 1:-1]), padded[:, 2:])
    one_minus_cos = np.zeros((len(x), length.shape[1] + 1))
    turn = np.full((len(x), length.shape[1] + 1), np.pi)      # unknown at the ends: the worst
    if length.shape[1] > 1:
        den = length[:, :-1] * length[:, 1:]
        dot = dx[:, :-1] * dx[:, 1:] + dy[:, :-1] * dy[:, 1:]
        cross = dx[:, :-1] * dy[:, 1:] - dy[:, :-1] * dx[:, 1:]
        ok = den > 1e-18
        one_minus_cos[:, 1:-1] = np.where(ok, 1.0 - dot / np.where(ok, den, 1.0), 0.0)
        turn[:, 1:-1] = np.where(ok, np.abs(np.arctan2(cross, dot)), np.pi)
    worst = np.maximum(one_minus_cos[:, :-1], one_minus_cos[:, 1:])
    bound = wide * (1.0 + np.maximum(ARC_MARGIN, np.pi ** 2 / 24.0 * worst)) + 1e-12
    ellipse = np.sqrt(np.maximum(bound * bound - length * length, 0.0)) / 2.0
    within = 2.0 * np.maximum(turn[:, :-1], turn[:, 1:]) + 1e-3
    lens = length * np.tan(np.minimum(within, np.pi / 2) / 4.0) / 2.0
    return bound, np.where(within < np.pi / 2, lens, ellipse) + 1e-12


def _segment_segment(p0: np.ndarray, p1: np.ndarray, a: np.ndarray, b: np.ndarray,
                     d0: np.ndarray, d1: np.ndarray) -> np.ndarray:
    """Distance of segments p0-p1 (..., 2) from segments a-b (broadcast), mm, given the
    distances d0, d1 of p0 and p1 from a-b: 0 where they cross, else the least distance
    of an end point from the other segment."""
    da = _point_segment(np.broadcast_to(a, p0.shape), p0, p1)
    db = _point_segment(np.broadcast_to(b, p0.shape), p0, p1)
    out = np.minimum(np.minimum(d0, d1), np.minimum(da, db))

    def side(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0])

    ab_a, ab_b = np.broadcast_to(a, p0.shape), np.broadcast_to(b, p0.shape)
    crossing = ((side(p0, p1, ab_a) * side(p0, p1, ab_b) < 0.0)
                & (side(ab_a, ab_b, p0) * side(ab_a, ab_b, p1) < 0.0))
    return np.where(crossing, 0.0, out)
