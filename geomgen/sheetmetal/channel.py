"""A duckbill jaw: half of a closed beak, bent from one sheet as a channel.

Closed, the beak is the V between the two jaws' webs, each a plane through the tip H
leaning ``tilt_deg`` from the vertical (the back jaw's back, the front jaw's forward),
closed at the sides by the jaws' walls, planes z = z0 and z = z1 parallel to the row
plane.  The joint between the jaws is the vertical plane x = xH through the beak's axis,
square to the row plane: each jaw stops ``gap / 2`` short of it, so closed they meet face
to face across the gap.  A jaw is one sheet bent twice, 90 deg each about an inside
radius r, web to walls; its near wall (z0) runs on above the mouth as a lug with two bolt
holes, the flange it is fixed to its duckbill plate by.

In the web's own axes, from H: u up along the web, n square to it into the beak.  The web
is the sheet at n in [-t, 0]; the walls are the sheet at n >= r beyond the bends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely import affinity

from geomgen.parts.shape import Box, Prism, Rod, Shape
from geomgen.profiles.contour import BendLine, Circle, PlateProfile
from geomgen.profiles.shapes import polygon_contours
from geomgen.sheetmetal.bends import bend_allowance

BIG = 1.0e4
"""Reach of the cutting boxes, mm."""
QUAD_SEGS = 32
"""Segments per quarter circle of the bends in the formed section."""


@dataclass(frozen=True)
class Jaw:
    """One jaw (part frame, mm and deg).

    Attributes:
        apex: the beak's tip H (x, y), on the web's inside.
        tilt_deg: the web's lean from the vertical, in (0, 45).
        back: the web leans back (x falls going up), else forward.
        top_y: the mouth: the web and the walls end at this height.
        gap: between the jaws at the joint plane x = apex x.
        z0, z1: the walls' outer faces (z0: the near wall, which carries the lug).
        thickness, radius, k: sheet thickness, inside bend radius, K-factor.
        lug_height: how far the lug stands above the mouth.  hole_d: its bolt holes.
        hole_xy: where the lug's two holes are (x, y), if not at 0.3 and 0.7 of its length
            at mid-height (to keep them off what lies behind the lug).
    """

    apex: tuple[float, float]
    tilt_deg: float
    back: bool
    top_y: float
    gap: float
    z0: float
    z1: float
    thickness: float
    radius: float
    k: float
    lug_height: float
    hole_d: float
    hole_xy: tuple[tuple[float, float], ...] | None = None

    def __post_init__(self) -> None:
        if not 0.0 < self.tilt_deg < 45.0:
            raise ValueError(f"jaw tilt {self.tilt_deg} deg: must be in (0, 45)")
        if self.top_y <= self.apex[1]:
            raise ValueError("the mouth must lie above the tip")
        if self.z1 - self.z0 <= 2.0 * (self.radius + self.thickness):
            raise ValueError(f"jaw width {self.z1 - self.z0} mm: must exceed 2 (r + t)")

    @property
    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """(e_u, e_n), each (2,): up the web, and square to it into the beak."""
        th = math.radians(self.tilt_deg)
        s = -1.0 if self.back else 1.0
        return np.array([s * math.sin(th), math.cos(th)]), np.array([-s * math.cos(th), math.sin(th)])

    @property
    def split_x(self) -> float:
        """The x of the jaw's face at the joint."""
        return self.apex[0] + (-1.0 if self.back else 1.0) * self.gap / 2.0

    def to_un(self, xy: np.ndarray) -> np.ndarray:
        """Points (m, 2) of the x-y plane in the web's axes (u, n)."""
        e_u, e_n = self.axes
        d = np.asarray(xy, dtype=float) - np.asarray(self.apex)
        return np.column_stack([d @ e_u, d @ e_n])

    def to_xy(self, un: np.ndarray) -> np.ndarray:
        """Points (m, 2) in the web's axes (u, n) back in the x-y plane."""
        e_u, e_n = self.axes
        un = np.asarray(un, dtype=float)
        return np.asarray(self.apex) + un[:, :1] * e_u + un[:, 1:2] * e_n

    def u_where(self, n: float) -> tuple[float, float]:
        """(first, last) u at which the line at depth n meets the joint plane and the mouth."""
        th = math.radians(self.tilt_deg)
        first = (self.gap / 2.0 + n * math.cos(th)) / math.sin(th)
        last = (self.top_y - self.apex[1] - n * math.sin(th)) / math.cos(th)
        return max(first, 0.0), last

    def lug_box(self) -> tuple[float, float, float, float]:
        """(x_lo, x_hi, y_lo, y_hi) of the lug: clear of the bend, up to the joint face."""
        th = math.radians(self.tilt_deg)
        web_x = self.apex[0] + (-1.0 if self.back else 1.0) * (self.top_y - self.apex[1]) * math.tan(th)
        inner = web_x + (1.0 if self.back else -1.0) * ((self.radius + self.thickness) / math.cos(th) + 0.5)
        lo, hi = sorted((inner, self.split_x))
        return lo, hi, self.top_y, self.top_y + self.lug_height

    def holes(self) -> list[tuple[float, float]]:
        """The lug's two bolt holes (x, y)."""
        if self.hole_xy is not None:
            return [tuple(h) for h in self.hole_xy]       # type: ignore[misc]
        x0, x1, y0, y1 = self.lug_box()
        return [(x0 + (x1 - x0) * f, (y0 + y1) / 2.0) for f in (0.3, 0.7)]


def _section(jaw: Jaw, n_max: float) -> shapely.Polygon:
    """The channel's section in (z, n): web at n in [-t, 0], walls at z0..z0+t and z1-t..z1
    up to n_max, joined by bends of inside radius r."""
    t, r, z0, z1 = jaw.thickness, jaw.radius, jaw.z0, jaw.z1
    ro = r + t
    outer = shapely.union_all([
        shapely.box(z0, -t + ro, z1, n_max), shapely.box(z0 + ro, -t, z1 - ro, n_max),
        shapely.Point(z0 + ro, r).buffer(ro, quad_segs=QUAD_SEGS),
        shapely.Point(z1 - ro, r).buffer(ro, quad_segs=QUAD_SEGS)])
    inner = shapely.union_all([
        shapely.box(z0 + t, r, z1 - t, n_max + 1.0), shapely.box(z0 + t + r, 0.0, z1 - t - r, n_max + 1.0),
        shapely.Point(z0 + t + r, r).buffer(r, quad_segs=QUAD_SEGS) if r > 0 else shapely.Polygon(),
        shapely.Point(z1 - t - r, r).buffer(r, quad_segs=QUAD_SEGS) if r > 0 else shapely.Polygon()])
    return shapely.difference(outer, inner)


def formed_shape(jaw: Jaw) -> Shape:
    """The formed jaw as a ``Shape`` (part frame): the channel section extruded up the web,
    cut at the joint plane and the mouth, the lug left standing, its holes drilled."""
    e_u, e_n = jaw.axes
    x0, x1, y0, y1 = jaw.lug_box()
    corners = np.array([[x0, y0], [x1, y0], [x0, y1], [x1, y1], [jaw.split_x, jaw.top_y]])
    n_max = float(jaw.to_un(corners)[:, 1].max()) + 5.0
    u_end = float(jaw.to_un(corners)[:, 0].max()) + jaw.thickness + 5.0
    u_start = -jaw.thickness
    ex, en, eu = np.array([0.0, 0.0, 1.0]), np.r_[e_n, 0.0], np.r_[e_u, 0.0]
    section = _section(jaw, n_max)
    cols = (ex, en, eu)
    if np.linalg.det(np.column_stack(cols)) < 0:          # keep the frame a rotation: (n, z) instead
        cols = (en, ex, eu)
        section = affinity.affine_transform(section, [0.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    outer, holes = polygon_contours(section)
    rot = np.column_stack(cols)
    origin = np.array([jaw.apex[0], jaw.apex[1], 0.0]) + u_start * eu
    frame = tuple((float(rot[i, 0]), float(rot[i, 1]), float(rot[i, 2]), float(origin[i])) for i in range(3))
    prism = Prism(PlateProfile(outer, holes=holes), 0.0, u_end - u_start, frame)
    back = jaw.back
    cuts: list = [
        Box((jaw.split_x, -BIG, -BIG), (BIG, BIG, BIG)) if back else Box((-BIG, -BIG, -BIG), (jaw.split_x, BIG, BIG)),
        Box((-BIG, jaw.top_y, jaw.z0 + jaw.thickness), (BIG, BIG, BIG)),
        Box((-BIG, jaw.top_y, -BIG), (x0, BIG, jaw.z0 + jaw.thickness + 0.01)) if back else
        Box((x1, jaw.top_y, -BIG), (BIG, BIG, jaw.z0 + jaw.thickness + 0.01)),
        Box((-BIG, y1, -BIG), (BIG, BIG, BIG)),
    ]
    cuts += [Rod(jaw.hole_d / 2.0, (hx, hy, jaw.z0 - 1.0), (hx, hy, jaw.z0 + jaw.thickness + 1.0))
             for hx, hy in jaw.holes()]
    return Shape((prism,), tuple(cuts))


def _wall(jaw: Jaw, near: bool) -> shapely.Geometry:
    """A wall's flat part in the x-y plane (n >= r, short of the joint, below the mouth),
    with the lug on the near wall."""
    th = math.radians(jaw.tilt_deg)
    reach = 4.0 * (jaw.top_y - jaw.apex[1]) / math.cos(th) + jaw.lug_height + 10.0
    band = shapely.Polygon(jaw.to_xy(np.array([[0.0, jaw.radius], [reach, jaw.radius], [reach, reach],
                                               [0.0, reach]])))
    keep = (shapely.box(-BIG, -BIG, jaw.split_x, jaw.top_y) if jaw.back
            else shapely.box(jaw.split_x, -BIG, BIG, jaw.top_y))
    wall = shapely.intersection(band, keep)
    if near:
        x0, x1, y0, y1 = jaw.lug_box()
        wall = shapely.union(wall, shapely.box(x0, y0 - 1e-9, x1, y1))
    return wall


def flat_pattern(jaw: Jaw, label: str) -> PlateProfile:
    """The jaw's flat pattern: the web between the bends, each bend's allowance
    BA = (pi / 2)(r + K t), and the walls unfolded beyond, the near one with its lug and
    holes.  U runs up the web, V across it from its middle (the near wall at V < 0)."""
    t, r = jaw.thickness, jaw.radius
    a = (jaw.z1 - jaw.z0) / 2.0 - (r + t)
    ba = bend_allowance(90.0, inside_radius=r, thickness=t, k=jaw.k)
    w0, w1 = jaw.u_where(-jaw.k * t)
    b0, b1 = jaw.u_where(r / 2.0)
    pieces = [shapely.box(w0, -a, w1, a), shapely.box(b0, a, b1, a + ba), shapely.box(b0, -a - ba, b1, -a)]

    def unfold(xy: np.ndarray, side: float) -> np.ndarray:
        un = jaw.to_un(xy)
        return np.column_stack([un[:, 0], side * (a + ba + un[:, 1] - r)])

    for near, side in ((True, -1.0), (False, 1.0)):
        wall = _wall(jaw, near)
        for poly in shapely.get_parts(wall):
            pieces.append(shapely.Polygon(unfold(np.asarray(poly.exterior.coords), side)))
    flat = shapely.union_all([shapely.buffer(pc, 1e-7, join_style="mitre") for pc in pieces])
    flat = shapely.buffer(flat, -1e-7, join_style="mitre")
    if flat.geom_type != "Polygon":
        flat = max(shapely.get_parts(flat), key=lambda g: g.area)
    outer, inner = polygon_contours(shapely.Polygon(flat.exterior))
    holes = tuple(Circle(float(u), float(v), jaw.hole_d / 2.0) for u, v in unfold(np.array(jaw.holes()), -1.0))
    bends = tuple(BendLine((b0, side * (a + ba / 2.0)), (b1, side * (a + ba / 2.0)), 90.0, "up", r)
                  for side in (-1.0, 1.0))
    return PlateProfile(outer, circles=holes, label=label, bends=bends)


def seat_height(jaws: tuple[Jaw, Jaw], radius: float, clearance: float) -> float:
    """The least height (mm, part frame of the jaws) of the bottom of a plug of ``radius``
    (mm) standing on the beak's axis, clear of both webs by ``clearance`` (mm)."""
    out = -math.inf
    for jaw in jaws:
        th = math.radians(jaw.tilt_deg)
        out = max(out, jaw.apex[1] + (radius + clearance / math.cos(th)) / math.tan(th))
    return out
