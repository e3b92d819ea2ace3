"""Closed 2D contours with true arcs (DXF bulges), round holes, and plate profiles.

A contour is a closed sequence of vertices; the bulge at vertex i belongs to the
segment from vertex i to vertex i+1 (DXF convention: ``tan(angle / 4)``, positive
counter-clockwise, 0 for a straight segment).  Outer contours run counter-clockwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Contour:
    """A closed contour.

    Attributes:
        xy: (n, 2) float64 vertices, mm, the last one not repeating the first.
        bulge: (n,) float64 DXF bulges, one per segment starting at each vertex.
    """

    xy: np.ndarray
    bulge: np.ndarray

    def __post_init__(self) -> None:
        if self.xy.ndim != 2 or self.xy.shape[1] != 2 or len(self.xy) < 2:
            raise ValueError("a contour needs an (n >= 2, 2) vertex array")
        if self.bulge.shape != (len(self.xy),):
            raise ValueError("a contour needs one bulge per vertex")


@dataclass(frozen=True)
class Circle:
    """A round hole: centre (mm) and radius (mm); ``note`` is the work it needs after cutting
    (``ream Ø12 H7``, ``tap M4``), engraved beside it and listed in the BOM."""

    cx: float
    cy: float
    r: float
    note: str = ""


@dataclass(frozen=True)
class BendLine:
    """A bend line of a sheet-metal flat pattern (the pattern's frame, mm): the sheet is bent
    along a-b by ``angle_deg`` (0..180), ``direction`` "up" (towards +z of the pattern) or
    "down", about an inside radius ``inside_radius_mm``."""

    a: tuple[float, float]
    b: tuple[float, float]
    angle_deg: float
    direction: str
    inside_radius_mm: float

    def __post_init__(self) -> None:
        if not 0.0 < self.angle_deg <= 180.0:
            raise ValueError(f"bend angle {self.angle_deg} deg: must be in (0, 180]")
        if self.direction not in ("up", "down"):
            raise ValueError(f"bend direction {self.direction!r}: must be 'up' or 'down'")
        if self.inside_radius_mm < 0.0:
            raise ValueError(f"inside bend radius {self.inside_radius_mm} mm: must be >= 0")

    def note(self) -> str:
        """The bend in words, e.g. ``"bend up 90 deg, inside R1"``."""
        return f"bend {self.direction} {self.angle_deg:g} deg, inside R{self.inside_radius_mm:g}"


@dataclass(frozen=True)
class PlateProfile:
    """The 2D shape of a plate part: one outer contour, inner contours and round holes; for a
    sheet-metal part, its flat pattern with the bend lines (``bends``)."""

    outer: Contour
    holes: tuple[Contour, ...] = ()
    circles: tuple[Circle, ...] = ()
    label: str = ""
    extra: dict = field(default_factory=dict, compare=False)
    bends: tuple[BendLine, ...] = ()
    rolls: tuple[str, ...] = ()

    @property
    def sheet_metal(self) -> bool:
        """Whether this is a flat pattern, formed after cutting (bent or rolled)."""
        return bool(self.bends or self.rolls)

    def forming(self) -> list[str]:
        """What is done to the cut pattern, in words: each bend, then each roll."""
        return [b.note() for b in self.bends] + list(self.rolls)


def circle_contour(r: float, cx: float = 0.0, cy: float = 0.0) -> Contour:
    """A full circle as a counter-clockwise contour of two half-circle bulges."""
    if r <= 0:
        raise ValueError("radius must be positive")
    xy = np.array([[cx + r, cy], [cx - r, cy]])
    return Contour(xy, np.array([1.0, 1.0]))


def as_circle(contour: Contour) -> Circle | None:
    """The circle a contour traces, if it is one full circle (two half-circle bulges), else None."""
    if len(contour.xy) != 2 or not np.allclose(np.abs(contour.bulge), 1.0) or contour.bulge[0] != contour.bulge[1]:
        return None
    (x0, y0), (x1, y1) = contour.xy
    return Circle((x0 + x1) / 2.0, (y0 + y1) / 2.0, math.hypot(x1 - x0, y1 - y0) / 2.0)


def arc_segments(r: float, sweep: float, tol: float) -> int:
    """Chords needed so that an arc of radius ``r`` (mm) and ``sweep`` (rad) sags <= ``tol`` (mm)."""
    if tol <= 0:
        raise ValueError("tolerance must be positive")
    if r <= tol:
        return max(1, math.ceil(abs(sweep) / (math.pi / 2)))
    step = 2.0 * math.acos(1.0 - tol / r)
    return max(1, math.ceil(abs(sweep) / step))


def bulge_arc(p0: np.ndarray, p1: np.ndarray, bulge: float) -> tuple[np.ndarray, float, float, float]:
    """Centre, radius, start angle and signed sweep of the arc from p0 to p1 with ``bulge``."""
    sweep = 4.0 * math.atan(bulge)
    chord = p1 - p0
    c = float(np.hypot(*chord))
    r = c / (2.0 * abs(math.sin(sweep / 2.0)))
    mid = (p0 + p1) / 2.0
    # distance from chord midpoint to centre, toward the left of travel for ccw arcs
    h = r * math.cos(sweep / 2.0) * (1 if bulge > 0 else -1)
    normal = np.array([-chord[1], chord[0]]) / c
    centre = mid + normal * h
    a0 = math.atan2(p0[1] - centre[1], p0[0] - centre[0])
    return centre, r, a0, sweep


def discretize(contour: Contour, tol: float) -> np.ndarray:
    """The contour as a polygon: (m, 2) vertices, arcs split into chords sagging <= ``tol`` mm."""
    pts: list[np.ndarray] = []
    n = len(contour.xy)
    for i in range(n):
        p0 = contour.xy[i]
        b = float(contour.bulge[i])
        pts.append(p0[None, :])
        if b != 0.0:
            p1 = contour.xy[(i + 1) % n]
            centre, r, a0, sweep = bulge_arc(p0, p1, b)
            k = arc_segments(r, sweep, tol)
            a = a0 + sweep * np.arange(1, k) / k
            pts.append(centre + r * np.column_stack([np.cos(a), np.sin(a)]))
    return np.vstack(pts)


def contour_area(contour: Contour) -> float:
    """Exact signed area of a contour with its arcs, mm^2 (positive counter-clockwise)."""
    xy = contour.xy
    nxt = np.roll(xy, -1, axis=0)
    area = 0.5 * float(np.sum(xy[:, 0] * nxt[:, 1] - nxt[:, 0] * xy[:, 1]))
    for p0, p1, b in zip(xy, nxt, contour.bulge):
        if b != 0.0:
            _, r, _, sweep = bulge_arc(p0, p1, float(b))
            area += 0.5 * r * r * (sweep - math.sin(sweep))
    return area


def profile_area(profile: PlateProfile) -> float:
    """Exact area of a plate profile, mm^2: outer minus holes and circles."""
    area = abs(contour_area(profile.outer))
    area -= sum(abs(contour_area(h)) for h in profile.holes)
    area -= sum(math.pi * c.r * c.r for c in profile.circles)
    return area


def rotate_points(xy: np.ndarray, angle: float) -> np.ndarray:
    """Rotate (n, 2) points by ``angle`` rad about the origin."""
    c, s = math.cos(angle), math.sin(angle)
    return xy @ np.array([[c, s], [-s, c]])


def split_arcs(contour: Contour, tol: float) -> Contour:
    """The same contour with each arc split into sub-arcs whose chords sag <= ``tol`` (mm).

    Readers that honour bulges still get true arcs; readers that ignore them (OpenSCAD
    2021 reads every bulged segment as its chord) get the shape within ``tol``.
    """
    xy_out: list[np.ndarray] = []
    b_out: list[float] = []
    n = len(contour.xy)
    for i in range(n):
        p0, b = contour.xy[i], float(contour.bulge[i])
        if b == 0.0:
            xy_out.append(p0)
            b_out.append(0.0)
            continue
        centre, r, a0, sweep = bulge_arc(p0, contour.xy[(i + 1) % n], b)
        k = arc_segments(r, sweep, tol)
        sub = math.tan(sweep / k / 4.0)
        for j in range(k):
            a = a0 + sweep * j / k
            xy_out.append(p0 if j == 0 else centre + r * np.array([math.cos(a), math.sin(a)]))
            b_out.append(sub)
    return Contour(np.array(xy_out), np.array(b_out))
