"""Plate outlines built from lines and true arcs, and shapely polygons turned into contours."""

from __future__ import annotations

import math

import numpy as np
import shapely

from geomgen.profiles.contour import Contour


def strip_of_disc(radius: float, y0: float, y1: float) -> Contour:
    """The part of the disc of ``radius`` (centred at the origin) between y0 < y1, mm.

    Straight chords at y0 and y1, true arcs (bulges) at the sides.

    Raises:
        ValueError: the strip misses the disc.
    """
    if not (-radius < y0 < y1 < radius):
        raise ValueError("the strip must lie inside the disc")
    xb, xt = math.sqrt(radius ** 2 - y0 ** 2), math.sqrt(radius ** 2 - y1 ** 2)
    a_b, a_t = math.atan2(y0, xb), math.atan2(y1, xt)
    sweep = a_t - a_b
    xy = np.array([[-xb, y0], [xb, y0], [xt, y1], [-xt, y1]])
    bulge = np.array([0.0, math.tan(sweep / 4.0), 0.0, math.tan(sweep / 4.0)])
    return Contour(xy, bulge)


def arc_slot(radius: float, width: float, a0: float, a1: float) -> Contour:
    """A slot along the arc of ``radius`` from angle a0 to a1 (rad, a0 < a1), ``width`` wide,
    with round ends; counter-clockwise."""
    if not a1 > a0:
        raise ValueError("arc slot needs a0 < a1")
    h = width / 2.0
    if h >= radius:
        raise ValueError("arc slot wider than its radius")
    ro, ri = radius + h, radius - h
    b = math.tan((a1 - a0) / 4.0)
    xy = np.array([[ro * math.cos(a0), ro * math.sin(a0)], [ro * math.cos(a1), ro * math.sin(a1)],
                   [ri * math.cos(a1), ri * math.sin(a1)], [ri * math.cos(a0), ri * math.sin(a0)]])
    return Contour(xy, np.array([b, 1.0, -b, 1.0]))


def polygon_contours(poly: shapely.Polygon) -> tuple[Contour, tuple[Contour, ...]]:
    """A shapely polygon as an outer contour and hole contours (straight segments), mm."""
    poly = shapely.orient_polygons(poly)
    outer = np.asarray(poly.exterior.coords)[:-1]
    holes = tuple(np.asarray(r.coords)[:-1] for r in poly.interiors)
    return (Contour(outer, np.zeros(len(outer))),
            tuple(Contour(h[::-1], np.zeros(len(h))) for h in holes))


def contour_polygon(c: Contour, tol: float) -> shapely.Polygon:
    """A contour as a shapely polygon, arcs within ``tol`` mm."""
    from geomgen.profiles.contour import discretize
    return shapely.Polygon(discretize(c, tol))
