"""The seed hopper's cross-section, shaped to the space the needles leave free.

The hopper is the strip of the disc of diameter Dc between its floor and floor + Hc,
less the region every needle sweeps over a whole carrier turn, grown by the
clearance.  So the floor follows the needle tips' arc (S2 outside S1) and the walls
follow the needles; the disc keeps it inside the manifolds' ring (radius
R1 - tube radius) when Dc is small enough, and the sweep checks that it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from geomgen.kinematics.seedmeter import needle_angles, planet_centres
from geomgen.memo import memo
from geomgen.profiles.shapes import contour_polygon, strip_of_disc


@dataclass(frozen=True)
class HopperSection:
    """The hopper cross-section in the machine x-y plane, mm.

    Attributes:
        trough: the trough's solid cross-section (floor and side walls).
        end_plate: the end plates' outline (the strip of the disc), as a shapely polygon.
        floor_y: the floor's top at its lowest point, mm.
        bottom_y, top_y: the hopper's overall bottom and top, mm.
        lowest_tip_y: the lowest point of the tips in the hopper, mm.
    """

    trough: shapely.Polygon
    end_plate: shapely.Polygon
    floor_y: float
    bottom_y: float
    top_y: float
    lowest_tip_y: float


def _needle_lines(R1: float, L: float, phi0_deg: float, step_deg: float, psi_range: tuple[float, float],
                  ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """(manifold axis (n, 2), tip (n, 2)) of one needle at every ``step_deg`` of ``psi_range`` (deg), mm."""
    psi = np.radians(np.arange(psi_range[0], psi_range[1] + step_deg / 2, step_deg))
    c = planet_centres(R1, psi)
    d = needle_angles(psi, phi0_deg, ratio)
    return c, c + L * np.column_stack([np.cos(d), np.sin(d)])


def needle_sweep(R1: float, L: float, needle_radius: float, phi0_deg: float, *,
                 step_deg: float = 0.25, psi_range: tuple[float, float] = (0.0, 360.0),
                 ratio: float = 2.0, grow: float = 0.0, within: shapely.Geometry | None = None) -> shapely.Geometry:
    """The x-y region one needle covers as its carrier angle runs over ``psi_range`` (deg),
    grown by ``grow`` (mm, round corners of 16 segments a quarter); with ``within``, only the
    poses that reach into it (what the region is cut from).

    Each pose is the needle as a flat-ended strip from the manifold axis to the tip.  The growth
    is applied to each pose before the union: growing a union is the union of the grown poses
    (a Minkowski sum distributes over a union), and 1441 small outlines are grown far faster
    than the union's long one.  A strip and a grown strip (a rectangle with a quarter circle
    round each corner, as a buffer draws it) are written down directly, not buffered.
    """
    c, tips = _needle_lines(R1, L, phi0_deg, step_deg, psi_range, ratio)
    strips = shapely.polygons(_rounded_strips(c, tips, needle_radius, 0.0))
    keep = np.ones(len(c), dtype=bool)
    if within is not None and grow > 0.0:
        # only a strip within ``grow`` of the region can reach it grown (its round corners lie
        # inside the true disc): the same poses kept, a third of them grown
        keep = shapely.dwithin(strips, within, grow * (1.0 + 1e-9) + 1e-9)
    if grow > 0.0:
        strips = shapely.polygons(_rounded_strips(c[keep], tips[keep], needle_radius, grow))
    if within is not None:
        strips = strips[shapely.intersects(strips, within)]
    return shapely.union_all(strips)


QUAD_SEGS = 16
"""Segments of each quarter circle of a grown strip."""


def _rounded_strips(a: np.ndarray, b: np.ndarray, half_width: float, grow: float) -> np.ndarray:
    """(n, k, 2) closed clockwise rings, mm: the strip of ``half_width`` along each segment
    a (n, 2) to b (n, 2), flat at both ends, grown by ``grow`` with a quarter circle of
    ``QUAD_SEGS`` segments round each corner (k = 5 ungrown, 4 (QUAD_SEGS + 1) + 1 grown)."""
    u = b - a
    u = u / np.linalg.norm(u, axis=1)[:, None]
    n = np.column_stack([-u[:, 1], u[:, 0]])                   # left of a -> b
    w = half_width * n
    # clockwise from a's left corner: each corner's arc turns from the outward normal of the
    # edge before it to that of the edge after it
    corners = [(a + w, n, -u), (b + w, u, n), (b - w, -n, u), (a - w, -u, -n)]
    if grow <= 0.0:
        return np.stack([a + w, b + w, b - w, a - w, a + w], axis=1)
    t = np.linspace(0.0, 0.5 * np.pi, QUAD_SEGS + 1)
    arcs = []
    for p, d0, d1 in corners:
        ang = np.cos(t)[None, :, None] * d1[:, None, :] + np.sin(t)[None, :, None] * d0[:, None, :]
        arcs.append(p[:, None, :] + grow * ang)
    ring = np.concatenate(arcs, axis=1)
    return np.concatenate([ring, ring[:, :1]], axis=1)


def lowest_strip_point(R1: float, L: float, needle_radius: float, phi0_deg: float, *, step_deg: float = 0.25,
                       psi_range: tuple[float, float] = (0.0, 180.0), ratio: float = 2.0) -> float:
    """The lowest y (mm) of ``needle_sweep`` over ``psi_range``: the lowest corner of a pose's strip
    (a strip's corners are its ends moved by the needle radius across it)."""
    c, tips = _needle_lines(R1, L, phi0_deg, step_deg, psi_range, ratio)
    u = tips - c
    across = needle_radius * np.abs(u[:, 0]) / np.linalg.norm(u, axis=1)        # |normal_y| times r
    return float((np.minimum(c[:, 1], tips[:, 1]) - across).min())


@memo(maxsize=16)
def hopper_section(*, R1: float, L: float, needle_radius: float, phi0_deg: float, Dc: float,
                   Hc: float, clearance: float, wall: float, tol: float, ratio: float = 2.0) -> HopperSection:
    """Shape the hopper to the needles' free space.

    Args:
        R1: carrier radius, mm.  L: needle length, mm.  needle_radius: needle outside radius, mm.
        phi0_deg: initial phase angle (eq. 6), deg.
        Dc: overall width (the disc's diameter), mm.  Hc: overall height, mm.
        clearance: gap kept from every needle, mm.  wall: floor thickness, mm.
        tol: chordal tolerance of the end plate's arcs, mm.

    Raises:
        ValueError: the hopper leaves no solid floor, or does not fit its own width.
    """
    lowest_tip = lowest_strip_point(R1, L, needle_radius, phi0_deg, ratio=ratio)
    floor_y = lowest_tip - clearance
    bottom_y = floor_y - wall
    top_y = bottom_y + Hc
    radius = Dc / 2.0
    if not -radius < bottom_y < top_y < radius:
        raise ValueError(f"a hopper {Hc:g} high from y = {bottom_y:.1f} does not fit a width of {Dc:g}")
    outline = contour_polygon(strip_of_disc(radius, bottom_y, top_y), tol)
    trough = outline.difference(needle_sweep(R1, L, needle_radius, phi0_deg, ratio=ratio, grow=clearance,
                                             within=outline))
    if trough.geom_type == "MultiPolygon":
        trough = max(trough.geoms, key=lambda g: g.area)
    if trough.is_empty or trough.bounds[1] > bottom_y + 1e-6:
        raise ValueError("the needles' sweep leaves the hopper no floor")
    return HopperSection(trough=trough, end_plate=outline, floor_y=floor_y, bottom_y=bottom_y,
                         top_y=top_y, lowest_tip_y=lowest_tip)
