"""Duckbill planting mechanism kinematics (seed 000, eqs. 1-15), machine frame.

Arm frame: origin at the planet shaft B, x forward, y up; the arm translates without
turning.  The carrier turns clockwise: B = A + Rd (cos phi, -sin phi) (the paper's
eq. 13 writes +sin, which with x forward and y up would turn it counter-clockwise).
Phase phi is the carrier's turn in degrees from B level with A, forward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ArmGeometry:
    """The opening linkage (mm, rad)."""

    L1: float
    L2: float
    L3: float
    L4: float
    alpha: float
    beta: float
    C: tuple[float, float]
    D: tuple[float, float]

    @property
    def theta_o1(self) -> float:
        """Back duckbill CQ from the vertical when closed (eq. 3)."""
        return math.asin((self.D[0] - self.C[0]) / (2.0 * self.L4))

    @property
    def L5(self) -> float:
        """Front duckbill length D to P, from the tips meeting when closed."""
        dy = self.D[1] - self.C[1] + self.L4 * math.cos(self.theta_o1)
        return math.hypot(dy, (self.D[0] - self.C[0]) / 2.0)

    @property
    def theta_o2(self) -> float:
        """Front duckbill DP from the vertical when closed (eq. 3)."""
        return math.asin((self.D[0] - self.C[0]) / (2.0 * self.L5))

    @property
    def s_closed(self) -> float:
        """Roller-centre distance from B with the jaws closed: xC - L1 - L2 cos(alpha)."""
        return self.C[0] - self.L1 - self.L2 * math.cos(self.alpha)

    @property
    def s_range(self) -> tuple[float, float]:
        """Roller positions for which eq. 5 has a solution (arccos domain), mm."""
        return self.C[0] - self.L1 - self.L2, self.C[0] - self.L1 + self.L2


def theta1(g: ArmGeometry, s: np.ndarray) -> np.ndarray:
    """Back-plate turn (rad) for roller positions s (mm) (eq. 5).

    Raises:
        ValueError: an s outside the arccos domain.
    """
    c = (g.C[0] - np.asarray(s, dtype=float) - g.L1) / g.L2
    if np.any(np.abs(c) > 1.0 + 1e-12):
        raise ValueError("roller position outside the lever's reach (arccos domain)")
    return np.arccos(np.clip(c, -1.0, 1.0)) - g.alpha


def pin_E(g: ArmGeometry, th1: np.ndarray) -> np.ndarray:
    """Pin E (n, 2) after the back plate turns by th1 (eq. 8)."""
    a = g.beta - np.asarray(th1, dtype=float)
    return np.column_stack([g.C[0] + g.L3 * np.cos(a), g.C[1] + g.L3 * np.sin(a)])


def theta2(g: ArmGeometry, th1: np.ndarray) -> np.ndarray:
    """Front-plate turn (rad, counter-clockwise positive): the angle E D E' (eq. 10)."""
    e0 = pin_E(g, np.zeros(1))[0] - np.asarray(g.D)
    e = pin_E(g, th1) - np.asarray(g.D)
    return np.arctan2(e0[0] * e[:, 1] - e0[1] * e[:, 0], e @ e0)


def tips(g: ArmGeometry, th1: np.ndarray, th2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Front tip P and back tip Q (each (n, 2)) in the arm frame (eqs. 11-12)."""
    a1 = g.theta_o1 - np.asarray(th1, dtype=float)
    a2 = g.theta_o2 - np.asarray(th2, dtype=float)
    Q = np.column_stack([g.C[0] + g.L4 * np.sin(a1), g.C[1] - g.L4 * np.cos(a1)])
    P = np.column_stack([g.D[0] - g.L5 * np.sin(a2), g.D[1] - g.L5 * np.cos(a2)])
    return P, Q


def carrier_point(Rd: float, phase_deg: np.ndarray) -> np.ndarray:
    """B relative to A (n, 2), carrier clockwise, mm."""
    p = np.radians(np.asarray(phase_deg, dtype=float))
    return Rd * np.column_stack([np.cos(p), -np.sin(p)])


def forward_speed(spacing: float, omega: float, n_arms: int) -> float:
    """Forward speed (mm/s) for plant spacing S: S = 2 pi v / (omega n_arms)."""
    return spacing * omega * n_arms / (2.0 * math.pi)


def speed_ratio(Rd: float, spacing: float, n_arms: int) -> float:
    """lambda = Rd omega / v = 2 pi Rd / (n_arms S)."""
    return 2.0 * math.pi * Rd / (n_arms * spacing)


def self_crossing(path: np.ndarray) -> np.ndarray | None:
    """The point (2,) where a sampled path (n, 2) first crosses itself, or None (no loop).

    For each segment i, the first later segment j >= i + 2 it crosses (the first and the last
    segment do not count as crossing); of those crossings, the lowest.  A sweep along x finds the
    segments whose boxes touch; the crossing itself is the half-open test t, u in [0, 1).
    """
    p = path[:-1]
    d = path[1:] - path[:-1]
    n = len(p)
    if n < 3:
        return None
    i, j = _touching_boxes(path[:-1], path[1:])
    keep = (j >= i + 2) & ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]
    r, s = d[i], d[j]
    den = r[:, 0] * s[:, 1] - r[:, 1] * s[:, 0]
    qp = p[j] - p[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / den
        u = (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]) / den
    ok = (np.abs(den) > 1e-15) & (t >= 0) & (t < 1) & (u >= 0) & (u < 1)
    i, j, t = i[ok], j[ok], t[ok]
    if len(i) == 0:
        return None
    order = np.lexsort((j, i))
    i, t = i[order], t[order]
    first = np.r_[True, i[1:] != i[:-1]]             # each segment's first crossing
    points = p[i[first]] + t[first][:, None] * d[i[first]]
    return points[int(np.argmin(points[:, 1]))]


def _touching_boxes(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(i, j), i < j: every pair of segments a[k]-b[k] ((n, 2) each) whose bounding boxes touch
    or overlap, found by sorting the boxes along x (a path's short segments meet few others)."""
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    order = np.argsort(lo[:, 0], kind="stable")
    lo, hi = lo[order], hi[order]
    n = len(order)
    ends = np.searchsorted(lo[:, 0], hi[:, 0], side="right")          # later boxes starting in x reach
    counts = np.maximum(ends - np.arange(n) - 1, 0)
    first = np.repeat(np.arange(n), counts)
    second = first + 1 + np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)
    meet = (lo[second, 1] <= hi[first, 1]) & (lo[first, 1] <= hi[second, 1])
    i, j = order[first[meet]], order[second[meet]]
    return np.minimum(i, j), np.maximum(i, j)


def loop_height(path: np.ndarray) -> float:
    """Height (mm) of the path's loop: its self-crossing's y minus its lowest y; 0 if no loop."""
    x = self_crossing(path)
    return 0.0 if x is None else float(x[1] - path[:, 1].min())


def level_crossings(path: np.ndarray, y: float) -> np.ndarray:
    """x (mm) of every point where the sampled path (n, 2) crosses the line at height y."""
    a, b = path[:-1, 1] - y, path[1:, 1] - y
    k = np.nonzero(a * b < 0)[0]
    t = a[k] / (a[k] - b[k])
    return path[k, 0] + t * (path[k + 1, 0] - path[k, 0])
