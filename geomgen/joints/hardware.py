"""Solids of the standard elements, each a ``Part`` with its exact ``Shape``: a shaft cut from
ground rod, a bearing's and a bush's envelope, a set of socket head cap screws, spacers.

Pure geometry in the frame of the part they move with; z is along the axes, mm.
"""

from __future__ import annotations

import math
from dataclasses import replace

import manifold3d as m3d
import numpy as np

from geomgen.joints.tables import Bearing, Bush, Screw
from geomgen.memo import memo
from geomgen.parts.shape import Prism, Rod, Shape, StockCut
from geomgen.parts.solid import Part, cross_section, cylinder_z, part_from_manifold, to_manifold
from geomgen.profiles.contour import Circle, PlateProfile, circle_contour

STEEL = (0.25, 0.25, 0.28)
FINE = 0.25
"""Hardware is faceted this much finer than the template's tolerance: its small circles would
otherwise lose more than 0.5 % of their area."""
BEARING_COLOR = (0.75, 0.72, 0.35)
SCREW_COLOR = (0.12, 0.12, 0.12)


def bolt_circle(r: float, angles_deg: tuple[float, ...]) -> list[tuple[float, float]]:
    """Points (x, y) on a circle of radius ``r`` (mm) about the origin at ``angles_deg`` from +x."""
    return [(r * math.cos(math.radians(a)), r * math.sin(math.radians(a))) for a in angles_deg]


@memo(maxsize=64)
def tapped(shaft: Part, s: Screw, points: list[tuple[float, float]] | tuple[tuple[float, float], ...], z0: float,
           z1: float, note: str, *, tol: float) -> Part:
    """``shaft`` (a stock rod's part) with holes of ``s``'s tap drill at ``points`` from z0 to z1
    (mm), to be tapped: its solid cut, their exact rods added to its shape's cuts and ``note``
    to its stock's drilling."""
    r = s.tap_drill / 2.0
    rods = [Rod(r, (x, y, z0), (x, y, z1)) for x, y in points]
    holes = [cylinder_z(r, z0, z1, tol * FINE).translate((x, y, 0.0)) for x, y in points]
    solid = to_manifold(shaft) - m3d.Manifold.batch_boolean(holes, m3d.OpType.Add)
    assert shaft.shape is not None
    rod = shaft.shape.add[0]
    assert isinstance(rod, Rod) and rod.stock is not None
    stock = StockCut(rod.stock.item, rod.stock.length_mm, (*rod.stock.drilling, note))
    return part_from_manifold(shaft.name, solid, profile=None, thickness=0.0, color=shaft.color, kind=shaft.kind,
                              shape=Shape((replace(rod, stock=stock), *shaft.shape.add[1:]), (*shaft.shape.cut, *rods)))


@memo()
def shaft(name: str, d: float, z0: float, z1: float, *, tol: float, zone: str = "h6",
          xy: tuple[float, float] = (0.0, 0.0)) -> Part:
    """A shaft of diameter ``d`` from z0 to z1 at ``xy`` (mm), cut from ground rod of ``zone``.

    Raises:
        ValueError: z1 <= z0 or d <= 0.
    """
    if z1 <= z0 or d <= 0:
        raise ValueError(f"shaft {name}: needs d > 0 and z1 > z0 (got d = {d:g}, {z0:g} to {z1:g} mm)")
    x, y = xy
    rod = Rod(d / 2.0, (x, y, z0), (x, y, z1), StockCut(f"ground steel rod D{d:g} {zone}", round(z1 - z0, 3)))
    return part_from_manifold(name, cylinder_z(d / 2.0, z0, z1, tol * FINE).translate((x, y, 0.0)), profile=None,
                              thickness=0.0, color=STEEL, kind="shaft", shape=Shape((rod,)))


@memo()
def ring_solid(name: str, r_in: float, r_out: float, z0: float, height: float, *, tol: float, kind: str,
               color: tuple[float, float, float], catalogue: str = "", stock: StockCut | None = None,
               xy: tuple[float, float] = (0.0, 0.0)) -> Part:
    """An annulus r_in..r_out from z0 by ``height`` at ``xy`` (mm): a bearing's or a bush's envelope,
    a spacer."""
    x, y = xy
    prof = PlateProfile(circle_contour(r_out, x, y), circles=(Circle(x, y, r_in),), label="")
    ring = _ring(r_in, r_out, z0, height, tol)
    return Part(name=name, vertices=ring.vertices + (x, y, 0.0), faces=ring.faces, profile=None, thickness=0.0,
                color=color, kind=kind, volume=ring.volume, dxf=False,
                shape=Shape((Prism(prof, z0, height, None, stock),)), catalogue=catalogue)


@memo()
def _ring(r_in: float, r_out: float, z0: float, height: float, tol: float) -> Part:
    """The annulus r_in..r_out from z0 by ``height`` (mm) about the z axis: ``ring_solid``'s mesh,
    moved to each place it is used."""
    prof = PlateProfile(circle_contour(r_out, 0.0, 0.0), circles=(Circle(0.0, 0.0, r_in),), label="")
    solid = m3d.Manifold.extrude(cross_section(prof, tol * FINE), height).translate((0.0, 0.0, z0))
    return part_from_manifold("ring", solid, profile=None, thickness=0.0, color=STEEL, kind="ring")


def bearing(name: str, b: Bearing, z0: float, *, tol: float, seal: str = "-2RS",
            xy: tuple[float, float] = (0.0, 0.0)) -> Part:
    """A deep-groove ball bearing's envelope (d x D x B) from z0, bought by designation."""
    return ring_solid(name, b.d / 2.0, b.D / 2.0, z0, b.B, tol=tol, kind="bearing", color=BEARING_COLOR,
                      catalogue=bearing_designation(b, seal), xy=xy)


def bearing_designation(b: Bearing, seal: str = "-2RS") -> str:
    """``bearing 6001-2RS 12x28x8``."""
    return f"bearing {b.designation}{seal} {b.d:g}x{b.D:g}x{b.B:g}"


def bush(name: str, b: Bush, length: float, z0: float, *, tol: float, xy: tuple[float, float] = (0.0, 0.0)) -> Part:
    """A copper alloy bush of ISO 4379 form C (d1 x d2 x length) from z0."""
    return ring_solid(name, b.d1 / 2.0, b.d2 / 2.0, z0, length, tol=tol, kind="bush", color=(0.8, 0.5, 0.2),
                      catalogue=f"bush ISO 4379 C{b.d1:g}x{b.d2:g}x{length:g} CuSn8P", xy=xy)


def screw_length(s: Screw, grip: float, *, tapped: bool) -> float:
    """The shortest standard ISO 4762 length for a clamped ``grip`` (mm): into a tapped hole it
    engages 1.5 d of thread; through a nut, the nut's height (0.8 d) and two pitches more.

    Raises:
        ValueError: no standard length is long enough.
    """
    need = grip + (1.5 * s.d if tapped else 0.8 * s.d + 0.5 * s.d)
    for length in s.lengths:
        if length >= need - 1e-9:
            return length
    raise ValueError(f"no ISO 4762 {s.thread} screw is {need:g} mm long or more")


@memo()
def screws(name: str, s: Screw, length: float, points: list[tuple[float, float]], z_head: float, *,
           tol: float, up: bool = True, grip: float | None = None) -> Part:
    """A set of ISO 4762 screws at ``points`` (mm), heads seated on z = z_head, shanks running down
    (``up``: heads above) by ``length``; bought, one catalogue line with its count.  Past ``grip``
    (mm, into a tapped hole) the envelope narrows to the tap drill: the thread is cut into the
    part, so the envelope and the tapped part only touch.

    Screws whose boxes stay apart are one screw's mesh copied to each point (``_side_by_side``);
    heads that may meet are united."""
    grip = length if grip is None else min(grip, length)
    spans = _screw_spans(s, length, z_head, up, grip)
    prims = tuple(Rod(r, (x, y, t0), (x, y, t1)) for x, y in points for r, t0, t1 in spans)
    shape = Shape(prims)
    one = _one_screw(spans, tol)
    placed = [replace(one, vertices=one.vertices + (x, y, 0.0)) for x, y in points]
    part = _side_by_side(name, placed, shape)
    if part is None:
        solids = [cylinder_z(r, t0, t1, tol * FINE).translate((x, y, 0.0)) for x, y in points for r, t0, t1 in spans]
        part = part_from_manifold(name, m3d.Manifold.batch_boolean(solids, m3d.OpType.Add), profile=None,
                                  thickness=0.0, color=SCREW_COLOR, kind="screw", shape=shape)
    return replace(part, catalogue=f"ISO 4762 {s.thread}x{length:g}", count=len(points))


def _screw_spans(s: Screw, length: float, z_head: float, up: bool, grip: float) -> list[tuple[float, float, float]]:
    """One screw's coaxial cylinders (radius, z from, z to) mm: its head, its shank to ``grip``
    and past it the tap drill's envelope."""
    sign = 1.0 if up else -1.0
    h0, h1 = sorted((z_head, z_head + sign * s.k))
    spans = [(s.d / 2.0, z_head, z_head - sign * grip)]
    if grip < length:
        spans.append((s.tap_drill / 2.0, z_head - sign * grip, z_head - sign * length))
    return [(s.dk / 2.0, h0, h1), *((r, min(za, zb), max(za, zb)) for r, za, zb in spans)]


@memo()
def _one_screw(spans: list[tuple[float, float, float]], tol: float) -> Part:
    """The solid of one screw on the z axis: the union of its ``spans`` (``_screw_spans``)."""
    solid = m3d.Manifold.batch_boolean([cylinder_z(r, t0, t1, tol * FINE) for r, t0, t1 in spans], m3d.OpType.Add)
    return part_from_manifold("screw", solid, profile=None, thickness=0.0, color=SCREW_COLOR, kind="screw")


def spacers(name: str, od: float, id_: float, points: list[tuple[float, float]], z0: float, height: float, *,
            tol: float) -> Part:
    """Spacer sleeves od x id_ (mm) at ``points`` from z0 by ``height``, cut from steel tube."""
    stock = StockCut(f"steel tube D{od:g} x {(od - id_) / 2.0:g}", round(height, 3))
    return merged(name, [ring_solid(name, id_ / 2.0, od / 2.0, z0, height, tol=tol, kind="spacer", color=STEEL,
                                    stock=stock, xy=p) for p in points])


@memo(maxsize=64)
def merged(name: str, parts: list[Part]) -> Part:
    """Several solids of one kind as one part (disjoint pins), their shapes united: side by side
    where their boxes are apart (``_side_by_side``), else by a union."""
    prims = tuple(pr for q in parts if q.shape is not None for pr in q.shape.add)
    apart = _side_by_side(name, parts, Shape(prims))
    if apart is not None:
        return apart
    solid = m3d.Manifold.batch_boolean([m3d.Manifold(m3d.Mesh64(vert_properties=q.vertices.copy(),
                                                                tri_verts=q.faces.astype("uint64")))
                                        for q in parts], m3d.OpType.Add)
    return part_from_manifold(name, solid, profile=None, thickness=0.0, color=parts[0].color, kind=parts[0].kind,
                              shape=Shape(prims))


def _side_by_side(name: str, parts: list[Part], shape: Shape) -> Part | None:
    """``parts`` (closed meshes of one kind) as one part with ``shape``, their meshes laid side by
    side, where no two of their boxes meet (the union of disjoint solids is their meshes
    together); None where two may meet and only a union says what their solid is."""
    lo = np.array([q.vertices.min(axis=0) for q in parts])
    hi = np.array([q.vertices.max(axis=0) for q in parts])
    touch = np.all((lo[:, None, :] <= hi[None, :, :] + 1e-6) & (lo[None, :, :] <= hi[:, None, :] + 1e-6), axis=2)
    if np.any(touch & ~np.eye(len(parts), dtype=bool)):
        return None
    starts = np.cumsum([0] + [len(q.vertices) for q in parts[:-1]])
    return Part(name=name, vertices=np.concatenate([q.vertices for q in parts]),
                faces=np.concatenate([q.faces + k for q, k in zip(parts, starts)]).astype(np.int32),
                profile=None, thickness=0.0, color=parts[0].color, kind=parts[0].kind,
                volume=float(sum(q.volume for q in parts)), dxf=False, shape=shape)


def spacer_block(name: str, od: float, id_: float, points: list[tuple[float, float]], z0: float, height: float, *,
                 tol: float) -> Part:
    """One spacer block round two screws too close for a sleeve each: the hull of their sleeves'
    discs (``od``) with both bores (``id_``), from z0 by ``height`` (mm), cut from flat bar."""
    import shapely

    from geomgen.profiles.shapes import polygon_contours
    (ax, ay), (bx, by) = points
    hull = shapely.LineString(points).buffer(od / 2.0, quad_segs=16)
    outer, _ = polygon_contours(hull)
    prof = PlateProfile(outer, circles=tuple(Circle(x, y, id_ / 2.0) for x, y in points), label="")
    span = float(np.hypot(bx - ax, by - ay))
    stock = StockCut(f"steel flat bar {od:g} x {height:g}", round(span + od, 3),
                     (f"2 holes D{id_:g}, {span:.2f} mm apart, ends rounded R{od / 2:g}",))
    solid = m3d.Manifold.extrude(cross_section(prof, tol * FINE), height).translate((0.0, 0.0, z0))
    return part_from_manifold(name, solid, profile=None, thickness=0.0, color=STEEL, kind="spacer",
                              shape=Shape((Prism(prof, z0, height, None, stock),)))


def dowels(name: str, d: float, z0: float, z1: float, points: list[tuple[float, float]], *,
           tol: float, short_max: float = 0.0, free_end: str = "top") -> tuple[Part, str]:
    """Pins of diameter ``d`` for the stack z0..z1 at ``points`` (mm): bought ISO 2338 m6 dowels
    where a standard length fits it (``select.pick_dowel``: equal, or up to ``short_max`` shorter,
    the gap at the ``free_end``, "top" or "bottom"), else cut from ground rod m6 to the stack.
    Returns the part (several points: one part, one BOM line with its count) and why.

    Raises:
        ValueError: z1 <= z0, d <= 0, no points, or ``free_end`` not "top" or "bottom".
    """
    from geomgen.joints.select import pick_dowel
    if not points or free_end not in ("top", "bottom"):
        raise ValueError(f"pins {name}: need points and a free end 'top' or 'bottom' (got {free_end!r})")
    length, bought, why = pick_dowel(d, round(z1 - z0, 3), short_max)
    if free_end == "top":
        z1 = z0 + length
    else:
        z0 = z1 - length
    rods = [shaft(name, d, z0, z1, tol=tol, zone="m6", xy=p) for p in points]
    part = rods[0] if len(rods) == 1 else merged(name, rods)
    if not bought:
        return part, why
    prims = tuple(replace(pr, stock=None) for pr in part.shape.add) if part.shape is not None else ()
    return replace(part, shape=Shape(prims), kind="pin", catalogue=f"pin ISO 2338 {d:g}x{length:g} m6",
                   count=len(points)), why
