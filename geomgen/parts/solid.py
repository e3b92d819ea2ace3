"""Plate solids extruded from 2D profiles with manifold3d, checked to be closed 2-manifolds."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import manifold3d as m3d
import numpy as np

from geomgen.memo import memo
from geomgen.parts.shape import Primitive, Prism, Rod, Shape, prism_shape
from geomgen.profiles.contour import PlateProfile, arc_segments, discretize


@dataclass(frozen=True)
class Part:
    """One part of a mechanism.

    Attributes:
        name: unique in its mechanism, e.g. ``"planet_gear_1"``.
        vertices: (n, 3) float64, mm, in the part frame.
        faces: (k, 3) int32 counter-clockwise (outward) triangles.
        profile: the 2D profile of a plate part (extruded along +z), else None.
        thickness: plate thickness, mm (0 for non-plate parts).
        color: display colour, RGB 0..1.
        kind: a short word for the report (``"gear"``, ``"plate"``).
        volume: the solid's volume, mm^3.
        dxf: whether the part is cut from plate and gets a DXF.
        tol: the chordal tolerance its profile was tessellated with, mm (plates).
        shape: the exact solid in the part frame (CAD, print and stock routes), None for
            parts that are not made (seedlings, plugs, blocks).
        catalogue: for a bought part, what to order (its mesh is the envelope the sweep uses).
        count: how many of that item the part holds (a set of screws is one part).
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    profile: PlateProfile | None
    thickness: float
    color: tuple[float, float, float]
    kind: str
    volume: float
    dxf: bool = True
    tol: float = 0.0
    shape: Shape | None = None
    catalogue: str = ""
    count: int = 1


class SolidError(RuntimeError):
    """manifold3d did not return a valid closed manifold."""


def cross_section(profile: PlateProfile, tol: float) -> m3d.CrossSection:
    """The profile as a manifold3d CrossSection: outer minus holes and circles.

    Args:
        profile: the plate profile.
        tol: chordal tolerance for arcs and circles, mm.
    """
    cs = m3d.CrossSection([_ccw(discretize(profile.outer, tol))])
    cuts = [m3d.CrossSection([_ccw(discretize(h, tol))]) for h in profile.holes]
    for c in profile.circles:
        n = max(8, arc_segments(c.r, 2 * math.pi, tol))
        cuts.append(m3d.CrossSection.circle(c.r, n).translate((c.cx, c.cy)))
    return m3d.CrossSection.batch_boolean([cs, *cuts], m3d.OpType.Subtract) if cuts else cs


def _ccw(xy: np.ndarray) -> np.ndarray:
    """The polygon counter-clockwise (manifold3d gives a clockwise one zero area)."""
    area = np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1])
    return xy if area > 0 else xy[::-1]


def extrude_plate(name: str, profile: PlateProfile, thickness: float, *, tol: float,
                  color: tuple[float, float, float], kind: str, dxf: bool = True) -> Part:
    """Extrude a plate profile to ``thickness`` (mm) along +z from z = 0 (kept for the next call
    with an equal profile, ``geomgen.memo``).

    Raises:
        SolidError: the boolean or the extrusion failed, or the result is not a
            closed 2-manifold of positive volume.
    """
    return replace(_extruded(name, profile, thickness, tol, color, kind, dxf), profile=profile)


@memo()
def _extruded(name: str, profile: PlateProfile, thickness: float, tol: float,
              color: tuple[float, float, float], kind: str, dxf: bool) -> Part:
    cs = cross_section(profile, tol)
    if cs.is_empty() or cs.area() <= 0:
        raise SolidError(f"{name}: the 2D profile is empty (wrong winding or self-intersection)")
    solid = m3d.Manifold.extrude(cs, thickness)
    part = part_from_manifold(name, solid, profile=profile, thickness=thickness,
                              color=color, kind=kind, dxf=dxf)
    return replace(part, tol=tol, shape=prism_shape(profile, thickness))


def part_from_manifold(name: str, solid: m3d.Manifold, *, profile: PlateProfile | None,
                       thickness: float, color: tuple[float, float, float], kind: str,
                       dxf: bool = False, shape: Shape | None = None) -> Part:
    """Check a manifold3d solid and turn it into a Part (float64 mesh)."""
    status = solid.status()
    if status != m3d.Error.NoError:
        raise SolidError(f"{name}: manifold3d status {status.name}")
    if solid.is_empty() or solid.volume() <= 0:
        raise SolidError(f"{name}: empty solid")
    mesh = solid.to_mesh64()
    verts = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
    faces = np.asarray(mesh.tri_verts, dtype=np.int32)
    return Part(name=name, vertices=np.ascontiguousarray(verts), faces=faces, profile=profile,
                thickness=thickness, color=color, kind=kind, volume=float(solid.volume()),
                dxf=dxf and profile is not None, shape=shape)


@memo(maxsize=64)
def shaped_part(name: str, shape: Shape, tol: float, *, profile: PlateProfile | None, thickness: float,
                color: tuple[float, float, float], kind: str, dxf: bool = False) -> Part:
    """The part whose solid is ``shape`` (``shape_manifold`` within ``tol``, mm), with ``shape`` as its
    exact solid; kept for the next call with equal arguments (``geomgen.memo``).

    Raises:
        SolidError: the booleans give an invalid or empty solid.
    """
    return part_from_manifold(name, shape_manifold(shape, tol), profile=profile, thickness=thickness, color=color,
                              kind=kind, dxf=dxf, shape=shape)


def cylinder_z(radius: float, z0: float, z1: float, tol: float) -> m3d.Manifold:
    """A solid cylinder on the z axis from z0 to z1 (mm), faceted within ``tol`` (mm)."""
    n = max(8, arc_segments(radius, 2 * math.pi, tol))
    return m3d.Manifold.cylinder(z1 - z0, radius, radius, n).translate((0.0, 0.0, z0))


def cylinder_x(radius: float, x0: float, x1: float, tol: float, *, z: float = 0.0) -> m3d.Manifold:
    """A solid cylinder on a line parallel to x (through (0, 0, z)) from x0 to x1 (mm)."""
    return cylinder_z(radius, x0, x1, tol).rotate((0.0, 90.0, 0.0)).translate((0.0, 0.0, z))


def to_manifold(part: Part) -> m3d.Manifold:
    """The part's mesh back as a manifold3d solid (for booleans on placed parts), in float64
    (``Mesh64``): a float32 cast moves a vertex 450 mm out by about 1e-5 mm, enough to make
    outlines that should coincide cross (``planar.prism_pair``)."""
    # fresh writable copies: manifold3d 3.x does not take read-only arrays
    mesh = m3d.Mesh64(vert_properties=np.array(part.vertices, dtype=np.float64, order="C"),
                      tri_verts=np.array(part.faces, dtype=np.uint64, order="C"))
    return m3d.Manifold(mesh)


def _rod_manifold(rod: Rod, tol: float) -> m3d.Manifold:
    """A cylinder between the rod's end points (a cone with ``radius_end``, a sector with ``wedge``)."""
    a, b = np.asarray(rod.start, dtype=float), np.asarray(rod.end, dtype=float)
    axis = b - a
    length = float(np.linalg.norm(axis))
    if rod.wedge is not None:
        from geomgen.parts.shape import wedge_frame
        r1 = rod.radius if rod.radius_end is None else rod.radius_end
        sweep = rod.wedge[1]
        n = max(2, arc_segments(max(rod.radius, r1), math.radians(sweep), tol))
        section = m3d.CrossSection([[(0.0, 0.0), (rod.radius, 0.0), (r1, length), (0.0, length)]])
        solid = m3d.Manifold.revolve(section, int(math.ceil(n * 360.0 / sweep)), sweep)
        return solid.transform(wedge_frame(rod)[:3, :])
    if rod.radius_end is None or rod.radius_end == rod.radius:
        cyl = cylinder_z(rod.radius, 0.0, length, tol)
    else:
        n = max(8, arc_segments(max(rod.radius, rod.radius_end), 2 * math.pi, tol))
        cyl = m3d.Manifold.cylinder(length, rod.radius, rod.radius_end, n)
    u = axis / length
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, u[2]))))
    turn = math.degrees(math.atan2(u[1], u[0]))
    return cyl.rotate((0.0, tilt, 0.0)).rotate((0.0, 0.0, turn)).translate(tuple(a))


def primitive_manifold(q: Primitive, tol: float) -> m3d.Manifold:
    """One primitive of a ``Shape`` as a manifold3d solid, curves within ``tol`` (mm)."""
    if isinstance(q, Prism):
        solid = m3d.Manifold.extrude(cross_section(q.profile, tol), q.height).translate((0.0, 0.0, q.z0))
        if q.frame is not None:
            solid = solid.transform(np.asarray(q.frame, dtype=float))
        return solid
    if isinstance(q, Rod):
        return _rod_manifold(q, tol)
    lo, hi = np.asarray(q.lo, dtype=float), np.asarray(q.hi, dtype=float)
    return m3d.Manifold.cube(tuple(hi - lo)).translate(tuple(lo))


def shape_manifold(shape: Shape, tol: float) -> m3d.Manifold:
    """A ``Shape`` as a manifold3d solid.

    Raises:
        SolidError: the booleans give an invalid or empty solid.
    """
    solid = m3d.Manifold.batch_boolean([primitive_manifold(q, tol) for q in shape.add], m3d.OpType.Add)
    if shape.cut:
        cut = m3d.Manifold.batch_boolean([primitive_manifold(q, tol) for q in shape.cut], m3d.OpType.Add)
        solid = solid - cut
    if solid.status() != m3d.Error.NoError or solid.is_empty():
        raise SolidError("the shape gives no valid solid")
    return solid
