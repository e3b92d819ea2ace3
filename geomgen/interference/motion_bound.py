"""How far any point of one part can move against another between two phases.

Pure numpy on poses sampled on a fine phase grid; nothing here queries FCL.

Every part turns about its own z axis and translates (``Poses``), so the motion of
part a seen from part b is planar: a turn phi(t) = theta_a - theta_b and a
translation of a's frame.  A point p of a lies within rho of a's bounding centre o, so
its displacement in b's frame from t0 to t1 is at most

    |o(t1) - o(t0)| + rho * |phi(t1) - phi(t0)|

(the translation of the centre plus the turn of the offset).  The distance between the
two parts can shrink by no more than that.  Seen from a, the points of b give a second
bound; the smaller of the two holds.  Summed over the segments of the fine grid, with
each segment's chord raised to the largest of it and its two neighbours (a chord is
shorter than the arc it spans, and a turn reversing inside a segment shows in its
neighbours' chords) plus a relative margin, the cumulative sum S gives

    dist(t) >= dist(t_i) - (S[j] - S[i])   for every t in [t_i, t_j].
"""

from __future__ import annotations

import numpy as np

from geomgen.mechanisms.assembly import Poses

ARC_MARGIN = 1e-3
"""Least relative allowance for the arc of a fine segment beyond its chord (see
``arc_margin``, which raises it where the path turns between successive chords)."""


def bounding_circle(vertices: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre (2,) of the x-y box of ``vertices`` (n, 3) and the largest x-y distance of a
    vertex from it (mm): every vertex lies within that radius of the centre."""
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0:
        raise ValueError("vertices must be a non-empty (n, 3) array")
    c = (v[:, :2].min(axis=0) + v[:, :2].max(axis=0)) / 2.0
    return c, float(np.max(np.hypot(v[:, 0] - c[0], v[:, 1] - c[1])))


def _chords(pa: Poses, pb: Poses, centre: np.ndarray, rho: float) -> np.ndarray:
    """(n - 1,) displacement bound of the points of a, seen from b, over each segment,
    with the arc margin."""
    (ca, sa), (cb, sb) = pa.cos_sin, pb.cos_sin
    # a's bounding centre in the machine frame, then in b's frame
    t = pa.translate - pb.translate
    wx = ca * centre[0] - sa * centre[1] + t[:, 0]
    wy = sa * centre[0] + ca * centre[1] + t[:, 1]
    dx = np.diff(cb * wx + sb * wy)
    dy = np.diff(cb * wy - sb * wx)
    dz = np.diff(t[:, 2])
    turn = np.abs(np.diff(np.radians(pa.rotate_z - pb.rotate_z)))
    if turn.max(initial=0.0) > np.pi:             # a turn recorded across +-180 deg: the short way
        turn = np.abs((turn + np.pi) % (2.0 * np.pi) - np.pi)
    length = np.sqrt(dx * dx + dy * dy + dz * dz)
    margin = arc_margin(dx, dy, dz, length)
    margin += 1.0
    out = rho * turn
    out += length
    out *= margin
    return out


def arc_margin(dx: np.ndarray, dy: np.ndarray, dz: np.ndarray, length: np.ndarray) -> np.ndarray:
    """(m,) relative margin of each segment's arc beyond its chord, from the turning
    between it and its neighbours (chords (dx, dy, dz), each (m,), of lengths (m,)).

    An arc turning by alpha exceeds its chord by about alpha^2 / 24 of it; the margin is
    twice that, from alpha^2 <= (pi^2 / 2)(1 - cos alpha) on [0, pi], and at least
    ``ARC_MARGIN``.
    """
    m = len(length)
    one_minus_cos = np.zeros(m + 1)           # at each inner node
    if m > 1:
        den = length[:-1] * length[1:]
        dot = dx[:-1] * dx[1:] + dy[:-1] * dy[1:] + dz[:-1] * dz[1:]
        ok = den > 1e-18
        one_minus_cos[1:-1] = np.where(ok, 1.0 - dot / np.where(ok, den, 1.0), 0.0)
    worst = np.maximum(one_minus_cos[:-1], one_minus_cos[1:])
    worst *= np.pi ** 2 / 24.0
    return np.maximum(worst, ARC_MARGIN, out=worst)


def chords(p: Poses, frame: Poses, circle: tuple[np.ndarray, float]) -> np.ndarray:
    """(n - 1,) bound, mm, on how far any point of a part moves within each segment of the
    phase grid, seen from ``frame`` (another part's poses, or a fixed frame).

    Args:
        p, frame: poses at the same n >= 2 phases.
        circle: the part's ``bounding_circle`` in its own frame.
    """
    n = len(p.rotate_z)
    if n < 2 or len(frame.rotate_z) != n:
        raise ValueError("the part and the frame need poses at the same n >= 2 phases")
    return widen(_chords(p, frame, *circle))


def widen(c: np.ndarray) -> np.ndarray:
    """Each segment's bound raised to the largest of it and its neighbours (a turn that
    reverses inside a segment shows in its neighbours' chords)."""
    if len(c) < 2:
        return c
    padded = np.concatenate([c[:1], c, c[-1:]])
    return np.maximum(np.maximum(padded[:-2], padded[1:-1]), padded[2:])


def segment_bounds(pa: Poses, pb: Poses, circle_a: tuple[np.ndarray, float],
                   circle_b: tuple[np.ndarray, float], *,
                   frames: tuple[tuple[np.ndarray, np.ndarray], ...] = (),
                   direct: tuple[bool, bool] = (True, True)) -> np.ndarray:
    """(n - 1,) bound, mm, on how much the distance of parts a and b can shrink within
    each segment of the phase grid the poses were sampled on.

    The smallest of: a's points seen from b, b's seen from a, and for each frame F in
    ``frames`` (given as the two parts' ``chords`` seen from F) their sum: each bounds
    the change of the distance, so the smallest does.

    Args:
        pa, pb: the two parts' poses at the same n >= 2 phases.
        circle_a, circle_b: each part's ``bounding_circle`` in its own frame.
        frames: (chords of a, chords of b) seen from other frames, each (n - 1,).
        direct: whether to take a's points seen from b, and b's seen from a (leave one
            out where a frame in ``frames`` gives the same: a part that never moves).
    """
    c = np.full(len(pa.rotate_z) - 1, np.inf)
    if direct[0]:
        c = np.minimum(c, chords(pa, pb, circle_a))
    if direct[1]:
        c = np.minimum(c, chords(pb, pa, circle_b))
    for ca, cb in frames:
        c = np.minimum(c, ca + cb)
    return c


def cumulative(bounds: np.ndarray) -> np.ndarray:
    """(n,) running sum S of segment bounds (n - 1,), S[0] = 0: the displacement bound
    between nodes i < j is S[j] - S[i]."""
    return np.concatenate([[0.0], np.cumsum(bounds)])


def two_sided(da: np.ndarray, db: np.ndarray, moved: np.ndarray) -> np.ndarray:
    """Lower bound (mm) on a distance anywhere between two phases where it is at least da
    and db, when it can fall by no more than ``moved`` between them (elementwise): from
    either end, (da + db - moved) / 2 where the ends are within ``moved`` of each other,
    else the smaller end."""
    return np.where(np.abs(da - db) <= moved, (da + db - moved) / 2.0, np.minimum(da, db))


def furthest_node(S: np.ndarray, i: int, allowance: float, last: int) -> int:
    """The furthest node j in (i, last] with S[j] - S[i] <= allowance (mm), at least i + 1.

    Args:
        S: cumulative bounds (n,).  i: the node just checked.  allowance: how far the
        parts may move before the next check.  last: the final node of the walk.
    """
    if i >= last:
        raise ValueError("the walk is already at its last node")
    j = int(S.searchsorted(S[i] + allowance, side="right")) - 1
    return min(max(j, i + 1), last)
