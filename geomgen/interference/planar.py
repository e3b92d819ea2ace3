"""Exact distance between a part and a z-prism, computed in 2D.

Every part turns about z and keeps its height, so against a plate (a profile extruded
along z) the distance of the part's slice inside the plate's z range is the 2D distance
between that slice's outline seen along z and the plate's section: the nearest points
can always be taken at the same height.  The rest of the part, above or below the
plate, is no nearer than its own outline's 2D distance.  When that is no less than the
slice's, the 2D figure is the 3D distance; otherwise the caller asks FCL.  A shapely
distance between outlines of about a thousand vertices costs ~0.2 ms, against 1-9 ms
for FCL on long parallel meshes (a needle manifold along its hopper, two gear faces).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import manifold3d as m3d
import numpy as np
import shapely
from shapely import affinity

from geomgen.parts.solid import Part, to_manifold


SLIVER_MM2 = 1e-6
"""Rings of a projection with less area than this (mm^2) are slivers, left out (manifold3d
3.0 gives a few, of zero area, for a bent sheet seen edge-on)."""


def outline(solid: m3d.Manifold) -> shapely.Geometry:
    """The outline (x-y, mm) of a solid seen along z, as one polygonal shapely geometry."""
    rings = [np.asarray(r, dtype=float) for r in solid.project().to_polygons()]
    polys = [_areas(shapely.make_valid(shapely.Polygon(r))) for r in rings if len(r) >= 3]
    polys = sorted((q for q in polys if q.area >= SLIVER_MM2), key=lambda q: -q.area)
    if not polys:
        return shapely.Polygon()
    # rings nest properly (outer, hole, island ...): even-odd fill is a symmetric difference
    out = polys[0]
    for q in polys[1:]:
        out = shapely.symmetric_difference(out, q)
    return _areas(out)


def _areas(geom: shapely.Geometry) -> shapely.Geometry:
    """The polygonal parts of a geometry, as one (a difference or a repair can leave a stray
    line or point where rings touch; only the areas count)."""
    areas = [g for g in shapely.get_parts(geom) if g.geom_type in ("Polygon", "MultiPolygon") and not g.is_empty]
    return shapely.union_all(areas) if areas else shapely.Polygon()


def _slices(part: Part, z0: float, z1: float, band: float | None = None
            ) -> tuple[shapely.Geometry | None, shapely.Geometry | None]:
    """Outlines of the part's slice with z0 <= z <= z1 (its frame) and of the rest (of the
    rest within ``band`` of that slab only, if given)."""
    solid = to_manifold(part)
    lo, hi = float(part.vertices[:, 2].min()), float(part.vertices[:, 2].max())
    if hi <= z0 or lo >= z1:
        return None, outline(solid)
    inside = solid.trim_by_plane((0.0, 0.0, 1.0), z0).trim_by_plane((0.0, 0.0, -1.0), -z1)
    rest = []
    if lo < z0:
        below = solid.trim_by_plane((0.0, 0.0, -1.0), -z0)
        rest.append(below if band is None else below.trim_by_plane((0.0, 0.0, 1.0), z0 - band))
    if hi > z1:
        above = solid.trim_by_plane((0.0, 0.0, 1.0), z1)
        rest.append(above if band is None else above.trim_by_plane((0.0, 0.0, -1.0), -(z1 + band)))
    rest_outline = None
    if rest:
        rest_outline = shapely.union_all([outline(r) for r in rest if not r.is_empty()])
    return (outline(inside) if not inside.is_empty() else None), rest_outline


def is_prism(part: Part) -> bool:
    """Whether the part is a plate: its profile extruded along +z from 0 to its thickness."""
    if part.profile is None or part.thickness <= 0:
        return False
    z = part.vertices[:, 2]
    return bool(np.all((np.abs(z) < 1e-9) | (np.abs(z - part.thickness) < 1e-9)))


REST_BAND_MM = 0.002
"""How far (mm) the outline of the rest of a part may stick out of its slice's outline and
still be left out of the 2D model.  Boolean and rounding noise puts it there: manifold3d
4.0 leaves bore-rim vertices about 1e-3 mm off their circle, and the seed meter's tube end
then sticks out of its slice by 2e-5 mm.  What sticks out is carried into the bound
(``PrismPair.slack``), so this only decides the speed, never the guarantee."""
_SLACK_STEPS = (0.0, 1e-6, 1e-5, 1e-4, 1e-3, REST_BAND_MM)
"""The excesses tried, smallest first: a fixed ladder, so that noise well below a step
never changes the slack a pair takes."""


def rest_excess(rest: shapely.Geometry, inside: shapely.Geometry) -> float | None:
    """The least step of ``_SLACK_STEPS`` (mm) by which ``inside`` grown holds ``rest``, or
    None when none up to ``REST_BAND_MM`` does.  (GEOS rounds a buffer's arcs by chords
    inside them, so what the grown outline holds lies within the step of ``inside``.)"""
    for e in _SLACK_STEPS:
        grown = inside if e == 0.0 else shapely.buffer(inside, e)
        if shapely.difference(rest, grown).is_empty:
            return e
    return None


@dataclass
class PrismPair:
    """A part a against a prism b, both in their own frames.

    Attributes:
        swapped: a is the pair's second part (the prism is the first).
        inside: outline of a's slice within b's z range (a's frame), or None.
        rest: outline of the rest of a, or None when a lies within b's z range or that
            outline lies within ``inside`` grown by ``slack`` (then it is never nearer
            than the slice less ``slack``).
        section: b's section (b's frame).
        slack: how far (mm) the rest's outline may stick out of the slice's where ``rest``
            is None: the 2D distance of the slice overstates the parts' by at most this.
    """

    swapped: bool
    inside: shapely.Geometry
    rest: shapely.Geometry | None
    section: shapely.Geometry
    slack: float = 0.0

    @property
    def inside_edges(self) -> shapely.Geometry:
        """The boundary of ``inside`` (computed once)."""
        if "_ie" not in self.__dict__:
            self.__dict__["_ie"] = self.inside.boundary
        return self.__dict__["_ie"]

    @property
    def section_edges(self) -> shapely.Geometry:
        """The boundary of ``section`` (computed once)."""
        if "_se" not in self.__dict__:
            self.__dict__["_se"] = self.section.boundary
        return self.__dict__["_se"]


def prism_pair(a: Part, b: Part, dz: float, band: float | None = None) -> PrismPair | None:
    """The 2D set-up for parts a and b at a fixed height offset dz = z_a - z_b (mm), with
    whichever is a plate as the prism; None when neither is, or they do not share a height.

    Args:
        band: keep in ``rest`` only what lies within this height (mm) beyond the plate's
            faces (the rest is at least that far from the plate); None: all of it.
    """
    for part, prism, offset, swapped in ((a, b, dz, False), (b, a, -dz, True)):
        if not is_prism(prism):
            continue
        inside, rest = _slices(part, -offset, prism.thickness - offset, band)
        if inside is None or inside.is_empty:
            continue
        section = outline(to_manifold(prism))
        slack = rest_excess(rest, inside) if rest is not None else 0.0
        if slack is None:
            return PrismPair(swapped, inside, rest, section)
        # the rest's outline lies within the slice's grown by the slack: never nearer in 2D
        # than the slice less the slack
        return PrismPair(swapped, inside, None, section, slack)
    return None


def _placed(pp: PrismPair, geom: shapely.Geometry, ma: np.ndarray, mb: np.ndarray) -> shapely.Geometry:
    """``geom`` (in the non-prism part's frame) placed in the prism's frame."""
    mp, mo = (ma, mb) if pp.swapped else (mb, ma)
    rel = np.linalg.inv(mp) @ mo
    return affinity.affine_transform(geom, [rel[0, 0], rel[0, 1], rel[1, 0], rel[1, 1], rel[0, 3], rel[1, 3]])


def distance(pp: PrismPair, ma: np.ndarray, mb: np.ndarray) -> tuple[float | None, float]:
    """(distance in mm between the parts' surfaces, or None when the rest of the part may be
    nearer; seconds spent).  0 where the outlines cross; not 0 for a part wholly inside
    the prism (see ``overlaps``).  A real distance between points of the two parts, at most
    ``pp.slack`` above theirs.

    Args:
        pp: the set-up.  ma, mb: the pair's two 4x4 placements, in the pair's order.
    """
    t0 = time.perf_counter()
    # between outlines' boundaries: GEOS skips its overlap test, and an overlap that crosses
    # no boundary (one inside the other) is found by ``overlaps`` where the caller needs it
    d = float(shapely.distance(_placed(pp, pp.inside_edges, ma, mb), pp.section_edges))
    if pp.rest is not None and not pp.rest.is_empty:
        if float(shapely.distance(_placed(pp, pp.rest, ma, mb), pp.section)) < d:
            return None, time.perf_counter() - t0
    return d, time.perf_counter() - t0


def inside_distance(pp: PrismPair, ma: np.ndarray, mb: np.ndarray) -> float:
    """Distance (mm) between the other part's slice within the prism's height and the prism:
    a real distance between the two parts' points, so never below the parts' distance."""
    return float(shapely.distance(_placed(pp, pp.inside_edges, ma, mb), pp.section_edges))


def holds(pp: PrismPair, ma: np.ndarray, mb: np.ndarray) -> bool:
    """Whether the other part's slice lies wholly inside the prism's section (an overlap
    with no surfaces crossing inside the prism's height)."""
    return bool(shapely.contains(pp.section, _placed(pp, pp.inside, ma, mb)))


def overlaps(pp: PrismPair, ma: np.ndarray, mb: np.ndarray) -> tuple[bool | None, float]:
    """(whether the parts overlap or touch, or None when the rest of the part might; seconds)."""
    t0 = time.perf_counter()
    hit = bool(shapely.intersects(_placed(pp, pp.inside, ma, mb), pp.section))
    if not hit and pp.rest is not None and not pp.rest.is_empty:
        if shapely.intersects(_placed(pp, pp.rest, ma, mb), pp.section):
            return None, time.perf_counter() - t0
    return hit, time.perf_counter() - t0


def projection_pair(a: Part, b: Part, dz: float) -> tuple[shapely.Geometry, shapely.Geometry] | None:
    """The outlines (each in its own frame) of two parts seen along z, when their z ranges
    overlap at the height offset dz = z_a - z_b (mm): their 2D distance is a lower bound on
    the 3D one.  None when the ranges do not overlap."""
    za = a.vertices[:, 2] + dz
    zb = b.vertices[:, 2]
    if za.max() <= zb.min() or zb.max() <= za.min():
        return None
    return outline(to_manifold(a)), outline(to_manifold(b))
