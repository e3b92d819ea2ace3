"""A part's label as glyph outlines placed inside the part (for the ENGRAVE layer)."""

from __future__ import annotations

import numpy as np
import shapely
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import TextPath

from geomgen.profiles.contour import PlateProfile, discretize


def label_strokes(profile: PlateProfile, tol: float) -> list[np.ndarray]:
    """Glyph outlines of the label, placed inside the part where they fit, mm."""
    if not profile.label:
        return []
    part = shapely.Polygon(discretize(profile.outer, tol),
                           [discretize(h, tol) for h in profile.holes])
    for c in profile.circles:
        part = part.difference(shapely.Point(c.cx, c.cy).buffer(c.r, quad_segs=32))
    room = part.buffer(-1.0)
    font = FontProperties(family="DejaVu Sans")
    x0, y0, x1, y1 = part.bounds
    for height in (6.0, 5.0, 4.0, 3.0, 2.5, 2.0, 1.5):
        tp = TextPath((0.0, 0.0), profile.label, size=height, prop=font)
        ext = tp.get_extents()
        w, h = ext.width, ext.height
        for fx in np.linspace(0.5, 0.05, 10):       # centred across first, then toward an edge
            for fy in np.linspace(0.5, 0.05, 10):
                for sy in (1, -1):
                    cx = x0 + (x1 - x0) * fx
                    cy = (y0 + y1) / 2.0 + sy * (y1 - y0) * (0.5 - fy)
                    box = shapely.box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
                    if room.contains(box):
                        dx, dy = cx - w / 2 - ext.x0, cy - h / 2 - ext.y0
                        return [np.asarray(p) + (dx, dy)
                                for p in tp.to_polygons(closed_only=True)]
    return []
