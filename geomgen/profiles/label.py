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


NOTE_HEIGHTS = (2.5, 2.0, 1.5)
"""Text heights tried for a hole's note, mm."""


def note_strokes(profile: PlateProfile, tol: float, *, avoid: list[np.ndarray] | None = None) -> list[np.ndarray]:
    """Glyph outlines of each round hole's note, beside its hole inside the part where they fit
    (clear of the other holes, the other notes and the glyphs ``avoid``, such as the label), mm;
    a note that fits nowhere is left to the BOM."""
    notes = [c for c in profile.circles if c.note]
    if not notes:
        return []
    part = shapely.Polygon(discretize(profile.outer, tol), [discretize(h, tol) for h in profile.holes])
    for c in profile.circles:
        part = part.difference(shapely.Point(c.cx, c.cy).buffer(c.r, quad_segs=32))
    room = part.buffer(-0.8)
    if avoid:
        room = room.difference(shapely.MultiPoint(np.vstack(avoid)).envelope.buffer(0.5))
    font = FontProperties(family="DejaVu Sans")
    out: list[np.ndarray] = []
    for c in notes:
        placed = _place_note(c, room, font)
        if placed is not None:
            glyphs, box = placed
            out += glyphs
            room = room.difference(box.buffer(0.5))
    return out


def _place_note(c, room: shapely.Geometry, font: FontProperties):
    for height in NOTE_HEIGHTS:
        tp = TextPath((0.0, 0.0), c.note, size=height, prop=font)
        ext = tp.get_extents()
        w, h = ext.width, ext.height
        for a in np.radians(np.arange(0.0, 360.0, 22.5)):
            gap = c.r + 1.0
            # the box's nearest corner region beside the hole, in the direction a
            cx = c.cx + np.cos(a) * (gap + w / 2.0)
            cy = c.cy + np.sin(a) * (gap + h / 2.0)
            box = shapely.box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
            if room.contains(box):
                dx, dy = cx - w / 2 - ext.x0, cy - h / 2 - ext.y0
                return [np.asarray(p) + (dx, dy) for p in tp.to_polygons(closed_only=True)], box
    return None
