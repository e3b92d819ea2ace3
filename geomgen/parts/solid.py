"""Plate solids extruded from 2D profiles with manifold3d, checked to be closed 2-manifolds."""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d as m3d
import numpy as np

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
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    profile: PlateProfile | None
    thickness: float
    color: tuple[float, float, float]
    kind: str
    volume: float


class SolidError(RuntimeError):
    """manifold3d did not return a valid closed manifold."""


def cross_section(profile: PlateProfile, tol: float) -> m3d.CrossSection:
    """The profile as a manifold3d CrossSection: outer minus holes and circles.

    Args:
        profile: the plate profile.
        tol: chordal tolerance for arcs and circles, mm.
    """
    outer = discretize(profile.outer, tol)
    cs = m3d.CrossSection([outer])
    cuts = [m3d.CrossSection([discretize(h, tol)[::-1]]) for h in profile.holes]
    for c in profile.circles:
        n = max(8, arc_segments(c.r, 2 * math.pi, tol))
        cuts.append(m3d.CrossSection.circle(c.r, n).translate((c.cx, c.cy)))
    for cut in cuts:
        cs = cs - cut
    return cs


def extrude_plate(name: str, profile: PlateProfile, thickness: float, *, tol: float,
                  color: tuple[float, float, float], kind: str) -> Part:
    """Extrude a plate profile to ``thickness`` (mm) along +z from z = 0.

    Raises:
        SolidError: the boolean or the extrusion failed, or the result is not a
            closed 2-manifold of positive volume.
    """
    cs = cross_section(profile, tol)
    if cs.is_empty() or cs.area() <= 0:
        raise SolidError(f"{name}: the 2D profile is empty (wrong winding or self-intersection)")
    solid = m3d.Manifold.extrude(cs, thickness)
    return part_from_manifold(name, solid, profile=profile, thickness=thickness,
                              color=color, kind=kind)


def part_from_manifold(name: str, solid: m3d.Manifold, *, profile: PlateProfile | None,
                       thickness: float, color: tuple[float, float, float], kind: str) -> Part:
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
                thickness=thickness, color=color, kind=kind, volume=float(solid.volume()))
