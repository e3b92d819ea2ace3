"""A far pair certified by separating directions: each part's support along a direction,
at many phases at once.

For any unit direction n, every point a of one part and b of the other satisfy
|a - b| >= n.(a - b) >= min_A n.a - max_B n.b, and over a closed mesh those extremes lie at
its convex hull's vertices.  So the parts' separation along n (``separation``) bounds their
distance from below at a phase, and for the n that points across the gap between the two
hulls (``direction``) it is the distance between the hulls: the parts' own distance where
their near features are convex, as they are for parts that stay far apart.  A planar motion
turns each part about z and moves it, so the support along one n at any set of phases is one
small matrix product.

Between two phases with bounds v_i and v_j the distance is at least (v_i + v_j - D) / 2,
D the motion bound over the interval (as ``advancement.interval_bound``).  ``certify`` splits
the intervals whose bound falls short of the goal, down to the fine step, and returns the
least bound over the range, or the node where no further split helps: there the sweep measures the
distance and adds the direction across the gap at that phase.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from geomgen.mechanisms.assembly import Poses
from geomgen.memo import by_identity

CONE_STEPS_RAD = (0.2, 0.05, 0.0125, 0.003, 0.0008)
"""Angular steps of ``direction``'s search about its first guess, rad (on convex parts it ends
within 1e-3 of their distance, ``tests/test_separation.py``; the certificate needs 2e-2)."""
CONE_SPOKES = 8
"""Directions tried round the current one at each step of ``direction``."""
START_INTERVALS = 16
"""Intervals ``certify`` first splits the range into (each split again while its bound falls short)."""
SPLIT = 2
"""Parts an interval whose bound falls short is split into (into 8, the planter took fewer
rounds of more phases each, and no less time)."""
MAX_NODES = 4096
"""Phases ``certify`` may bound along one set of directions before it gives up."""


@by_identity(maxsize=256)
def hull_points(vertices: np.ndarray) -> np.ndarray:
    """(h, 3) mm: the vertices (n, 3) of a mesh's convex hull (all of them for a flat one)."""
    try:
        return np.ascontiguousarray(vertices[ConvexHull(vertices).vertices])
    except (QhullError, ValueError):
        return np.ascontiguousarray(vertices)


def support(points: np.ndarray, poses: Poses, nodes: np.ndarray, n: np.ndarray) -> np.ndarray:
    """(m, 2): the least and the greatest of n . p over a part's ``points`` (h, 3) (its frame,
    mm) placed by ``poses`` at the fine ``nodes`` (m,), for the world direction ``n``: (3,),
    or (m, 3) one per node."""
    c, s = poses.cos_sin
    c, s = c[nodes], s[nodes]
    n = np.broadcast_to(n, (len(nodes), 3))
    local = np.column_stack([c * n[:, 0] + s * n[:, 1], c * n[:, 1] - s * n[:, 0], n[:, 2]])
    values = local @ points.T                                           # (m, h)
    shift = np.einsum("mk,mk->m", poses.translate[nodes], n)
    return np.column_stack([values.min(axis=1) + shift, values.max(axis=1) + shift])


def turned(n: np.ndarray, poses: Poses, anchor: int, nodes: np.ndarray) -> np.ndarray:
    """(m, 3): the world direction ``n`` (3,) at fine node ``anchor`` kept fixed in the frame
    that ``poses`` turn, at the ``nodes`` (m,)."""
    t = np.radians(poses.rotate_z[nodes] - poses.rotate_z[anchor])
    c, s = np.cos(t), np.sin(t)
    return np.column_stack([c * n[0] - s * n[1], s * n[0] + c * n[1], np.full(len(nodes), n[2])])


def separation(pa: np.ndarray, pb: np.ndarray, poses_a: Poses, poses_b: Poses, nodes: np.ndarray,
               directions: list[np.ndarray], still: tuple[bool, bool] = (False, False)) -> np.ndarray:
    """(m,) mm: the best separation of part a from part b along any of ``directions`` (each
    (3,) or (m, 3) per node, pointing from b towards a) at the fine ``nodes``: a lower bound on
    their distance; ``still``: whether each part keeps one pose (its support along a fixed
    direction is then taken once)."""
    out = np.full(len(nodes), -math.inf)
    for n in directions:
        lo = _support_at(pa, poses_a, nodes, n, still[0])[:, 0]
        hi = _support_at(pb, poses_b, nodes, n, still[1])[:, 1]
        out = np.maximum(out, lo - hi)
    return out


def _placed(points: np.ndarray, m: np.ndarray) -> np.ndarray:
    return points @ m[:3, :3].T + m[:3, 3]


def direction(pa: np.ndarray, pb: np.ndarray, ma: np.ndarray, mb: np.ndarray) -> np.ndarray:
    """(3,) the unit direction across the gap between the hulls of the points ``pa`` and
    ``pb`` (each (h, 3), their parts' frames) placed by the 4 x 4 ``ma`` and ``mb``: from b
    towards a, along which their separation is greatest.  The best of ``SPHERE`` directions
    spread over the sphere, then a narrowing cone about it (the separation is concave in the
    direction, so the search climbs to the top)."""
    a, b = _placed(pa, ma), _placed(pb, mb)
    scores = (a @ _SPHERE.T).min(axis=0) - (b @ _SPHERE.T).max(axis=0)
    k = int(np.argmax(scores))
    return _cone(a, b, _SPHERE[k], float(scores[k]))


def _fibonacci(count: int) -> np.ndarray:
    """(count, 3) unit directions spread evenly over the sphere."""
    i = np.arange(count) + 0.5
    z = 1.0 - 2.0 * i / count
    r = np.sqrt(1.0 - z * z)
    t = math.pi * (1.0 + 5.0 ** 0.5) * i
    return np.column_stack([r * np.cos(t), r * np.sin(t), z])


SPHERE = 400
"""Directions ``direction`` starts from (about 10 deg apart)."""
_SPHERE = _fibonacci(SPHERE)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / max(float(np.linalg.norm(v)), 1e-300)


def _cone(a: np.ndarray, b: np.ndarray, n: np.ndarray, score: float) -> np.ndarray:
    """The best direction found searching narrowing cones about ``n`` (separation ``score``)."""
    spokes = np.linspace(0.0, 2.0 * math.pi, CONE_SPOKES, endpoint=False)
    for step in CONE_STEPS_RAD:
        for _ in range(8):
            u = _unit(np.array([0.0, n[2], -n[1]]) if abs(n[0]) < 0.9 else np.array([-n[2], 0.0, n[0]]))
            v = np.array([n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]])
            tries = n[None, :] + step * (np.cos(spokes)[:, None] * u + np.sin(spokes)[:, None] * v)
            tries /= np.linalg.norm(tries, axis=1)[:, None]
            scores = (a @ tries.T).min(axis=0) - (b @ tries.T).max(axis=0)
            k = int(np.argmax(scores))
            if scores[k] <= score:
                break
            n, score = tries[k], float(scores[k])
    return n


def certify(bound: Callable[[np.ndarray], np.ndarray], w0: int, w1: int, moved: np.ndarray, goal: float
            ) -> tuple[float, int | None]:
    """(least bound over the fine nodes w0..w1 mm, None) where every interval's bound reaches
    ``goal``, else (that least bound so far, the weakest node, where halving no longer helps).

    Args:
        bound: the separation at fine nodes (m,) -> (m,) mm.
        moved: (N,) cumulative motion bound at the fine nodes (its differences bound an
            interval's), mm.
    """
    nodes = np.unique(np.linspace(w0, w1, min(w1 - w0, START_INTERVALS) + 1).round().astype(int))
    values = bound(nodes)
    while True:
        if len(nodes) == 1:
            return float(values[0]), (None if values[0] >= goal else int(nodes[0]))
        if values.min() < goal:
            return float(values.min()), int(nodes[int(np.argmin(values))])
        span = moved[nodes[1:]] - moved[nodes[:-1]]
        vi, vj = values[:-1], values[1:]
        low = np.where(np.abs(vi - vj) <= span, (vi + vj - span) / 2.0, np.maximum(vi, vj) - span)
        weak = low < goal
        if not weak.any():
            return float(min(low.min(), values.min())), None
        stuck = weak & (np.diff(nodes) <= 1)                 # a fine step: no halving left
        if stuck.any() or len(nodes) + int(weak.sum()) > MAX_NODES:
            at = int(np.argmin(np.where(stuck, low, np.inf))) if stuck.any() else int(np.argmin(low))
            return float(low.min()), int(nodes[at] if vi[at] <= vj[at] else nodes[at + 1])
        lo, width = nodes[:-1][weak], np.diff(nodes)[weak]
        mid = np.unique((lo[:, None] + width[:, None] * np.arange(1, SPLIT)[None, :] // SPLIT).ravel())
        mid = mid[~np.isin(mid, nodes)]
        nodes = np.concatenate([nodes, mid])
        values = np.concatenate([values, bound(mid)])
        order = np.argsort(nodes, kind="stable")
        nodes, values = nodes[order], values[order]


class NodeBound:
    """The pair's separation at fine nodes along the directions found at a growing set of
    anchor nodes, each kept fixed in the world and in each of the ``turning`` frames (the
    gap between two parts turns with the one that turns, or with the carrier both ride on);
    ``still``: whether each part keeps one pose."""

    def __init__(self, pa: np.ndarray, pb: np.ndarray, poses_a: Poses, poses_b: Poses,
                 turning: list[Poses], still: tuple[bool, bool]) -> None:
        self.pa, self.pb, self.poses_a, self.poses_b = pa, pb, poses_a, poses_b
        self.turning, self.still = turning, still
        self.anchors: list[tuple[int, np.ndarray]] = []

    def add(self, anchor: int, n: np.ndarray) -> None:
        """Keep direction ``n`` (3,), found at fine node ``anchor``."""
        self.anchors.append((anchor, n))

    def __call__(self, nodes: np.ndarray) -> np.ndarray:
        directions: list[np.ndarray] = []
        for anchor, n in self.anchors:
            directions.append(n)
            directions += [turned(n, poses, anchor, nodes) for poses in self.turning]
        return separation(self.pa, self.pb, self.poses_a, self.poses_b, nodes, directions, self.still)


def _support_at(points: np.ndarray, poses: Poses, nodes: np.ndarray, n: np.ndarray, still: bool) -> np.ndarray:
    """``support``, taken once for a part that keeps still along a fixed direction."""
    if still and n.ndim == 1:
        return np.broadcast_to(support(points, poses, nodes[:1], n), (len(nodes), 2))
    return support(points, poses, nodes, n)
