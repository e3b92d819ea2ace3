"""Kerf offsets of plate profiles: outer contours grow and holes shrink by half the kerf."""

from __future__ import annotations

import numpy as np
import shapely

from geomgen.profiles.contour import Contour, PlateProfile, as_circle, circle_contour, discretize


class KerfError(ValueError):
    """The kerf offset closes a contour or a hole."""


def kerf_offset(profile: PlateProfile, kerf: float, tol: float) -> PlateProfile:
    """The profile with outer contours grown and holes shrunk by ``kerf / 2`` (mm).

    Arcs of offset contours become chords within ``tol``; circles stay circles.
    """
    if kerf <= 0:
        return profile
    half = kerf / 2.0

    def offset(c: Contour, d: float) -> Contour:
        circle = as_circle(c)
        if circle is not None:
            if circle.r + d <= 0:
                raise KerfError(f"kerf {kerf} mm closes a contour of {profile.label}")
            return circle_contour(circle.r + d, circle.cx, circle.cy)
        poly = shapely.Polygon(discretize(c, tol))
        out = poly.buffer(d, join_style="mitre", mitre_limit=4.0)
        if out.is_empty or out.geom_type != "Polygon":
            raise KerfError(f"kerf {kerf} mm closes a contour of {profile.label}")
        xy = np.asarray(shapely.orient_polygons(out).exterior.coords)[:-1]
        return Contour(xy, np.zeros(len(xy)))

    circles = []
    for c in profile.circles:
        if c.r - half <= 0:
            raise KerfError(f"kerf {kerf} mm is wider than a hole of {profile.label}")
        circles.append(type(c)(c.cx, c.cy, c.r - half))
    return PlateProfile(offset(profile.outer, half), tuple(offset(h, -half) for h in profile.holes),
                        tuple(circles), profile.label, bends=profile.bends, rolls=profile.rolls)
