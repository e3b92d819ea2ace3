"""Print-ready bodies: each laid on its largest flat face that fits the bed, split when none does.

Pure geometry (manifold3d, trimesh, shapely): nothing here writes a file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d as m3d
import numpy as np
import shapely
import trimesh

from geomgen.parts.shape import Prism, Shape, frame_matrix, made_primitives
from geomgen.parts.solid import cross_section, cylinder_z, shape_manifold
from geomgen.profiles.contour import discretize

ALIGN_PIN_D = 3.0
"""Alignment dowel between printed segments, mm (a common 3 mm steel dowel)."""
ALIGN_HOLE_CLEARANCE = 0.2
"""Added to the dowel diameter for its printed hole, mm."""
ALIGN_PIN_DEPTH = 6.0
"""Depth of each dowel hole on either side of a cut, mm (so the dowel is 12 mm long)."""
ALIGN_WALL = 2.0
"""Least material between a dowel hole and the outline, mm."""
MAX_SEGMENTS = 64
"""More segments than this are not worth printing: the part goes unrouted."""
FACE_CANDIDATES = 8
"""How many of the largest flat faces are tried, largest first."""


@dataclass(frozen=True)
class PrintPiece:
    """One printed body, placed on the bed.

    Attributes:
        mesh: the body, lying on z = 0 inside the bed, mm.
        size_mm: its extent (x, y, z), mm.
        on_largest_face: whether it lies on its largest flat face.
    """

    mesh: trimesh.Trimesh
    size_mm: tuple[float, float, float]
    on_largest_face: bool


@dataclass(frozen=True)
class PrintPlan:
    """How a part is printed: its pieces, and the dowels that join them."""

    pieces: tuple[PrintPiece, ...]
    dowels: int = 0


def _to_trimesh(solid: m3d.Manifold) -> trimesh.Trimesh:
    mesh = solid.to_mesh64()
    return trimesh.Trimesh(vertices=np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3],
                           faces=np.asarray(mesh.tri_verts, dtype=np.int64), process=False)


def _face_down(normal: np.ndarray) -> np.ndarray:
    """A 4 x 4 rotation that turns ``normal`` to -z."""
    return trimesh.geometry.align_vectors(normal, np.array([0.0, 0.0, -1.0]))


def lay_flat(mesh: trimesh.Trimesh, bed: tuple[float, float, float]) -> PrintPiece | None:
    """The mesh on its largest flat face that fits ``bed`` (x, y, z mm), centred on it; None if none fits.

    Each candidate face is turned down, then the outline's smallest bounding rectangle is
    aligned with the bed's axes (either way round).
    """
    areas = np.asarray(mesh.facets_area)
    order = np.argsort(-areas, kind="stable")[:FACE_CANDIDATES]
    largest = float(areas[order[0]]) if len(order) else 0.0
    for rank, k in enumerate(order):
        down = _face_down(np.asarray(mesh.facets_normal[k]))
        v = trimesh.transform_points(mesh.vertices, down)
        to_rect, extent = trimesh.bounds.oriented_bounds_2D(v[:, :2])
        turn = np.eye(4)
        turn[:2, :2] = to_rect[:2, :2]
        turn[:2, 3] = to_rect[:2, 2]
        v = trimesh.transform_points(v, turn)
        size = v.max(axis=0) - v.min(axis=0)
        if size[0] > bed[0] or size[1] > bed[1]:
            swap = trimesh.transformations.rotation_matrix(math.pi / 2, [0, 0, 1])
            v = trimesh.transform_points(v, swap)
            size = v.max(axis=0) - v.min(axis=0)
        if size[0] > bed[0] + 1e-9 or size[1] > bed[1] + 1e-9 or size[2] > bed[2] + 1e-9:
            continue
        lo, hi = v.min(axis=0), v.max(axis=0)
        v = v - np.array([(lo[0] + hi[0] - bed[0]) / 2.0, (lo[1] + hi[1] - bed[1]) / 2.0, lo[2]])
        faces = mesh.faces if np.linalg.det(down[:3, :3]) > 0 else mesh.faces[:, ::-1]
        placed = trimesh.Trimesh(vertices=v, faces=faces, process=False)
        return PrintPiece(placed, (float(size[0]), float(size[1]), float(size[2])),
                          rank == 0 or math.isclose(float(areas[k]), largest, rel_tol=1e-6))
    return None


def _dowel_points(prism: Prism, tol: float) -> list[tuple[float, float]]:
    """Two dowel positions in the prism's section, as far apart as the outline allows (mm)."""
    prof = prism.profile
    section = shapely.Polygon(discretize(prof.outer, tol), [discretize(h, tol) for h in prof.holes])
    for c in prof.circles:
        section = section.difference(shapely.Point(c.cx, c.cy).buffer(c.r))
    room = section.buffer(-(ALIGN_PIN_D / 2.0 + ALIGN_HOLE_CLEARANCE + ALIGN_WALL))
    if room.is_empty:
        return []
    polys = [room] if room.geom_type == "Polygon" else list(room.geoms)
    xy = np.vstack([np.asarray(p.exterior.coords) for p in polys])
    d = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2)
    i, j = np.unravel_index(int(np.argmax(d)), d.shape)
    return [(float(xy[i][0]), float(xy[i][1])), (float(xy[j][0]), float(xy[j][1]))]


def _split_prism(prism: Prism, n: int, tol: float) -> tuple[list[m3d.Manifold], int]:
    """The prism's solid cut across its length into n equal segments, with dowel holes at each cut."""
    solid = m3d.Manifold.extrude(cross_section(prism.profile, tol), prism.height)
    cuts = [prism.height * k / n for k in range(1, n)]
    points = _dowel_points(prism, tol)
    r = (ALIGN_PIN_D + ALIGN_HOLE_CLEARANCE) / 2.0
    holes = [cylinder_z(r, z - ALIGN_PIN_DEPTH, z + ALIGN_PIN_DEPTH, tol).translate((x, y, 0.0))
             for z in cuts for x, y in points]
    if holes:
        solid = solid - m3d.Manifold.batch_boolean(holes, m3d.OpType.Add)
    pieces = []
    rest = solid
    for z in cuts:
        below, above = rest.split_by_plane((0.0, 0.0, 1.0), z)[::-1]
        pieces.append(below)
        rest = above
    pieces.append(rest)
    return pieces, len(holes)


def plan_print(shape: Shape, bed: tuple[float, float, float], tol: float) -> PrintPlan | None:
    """Print-ready pieces of a part's made body (its stock pieces left out).

    A body that fits the bed lies on its largest flat face that fits.  A single prism
    that does not (an extruded profile such as the hopper) is cut across its length
    into the fewest equal segments that fit, with two dowel holes at each cut.

    Returns:
        The plan, or None when no orientation or split fits the bed.
    """
    body = made_primitives(shape)
    whole = lay_flat(_to_trimesh(shape_manifold(body, tol)), bed)
    if whole is not None:
        return PrintPlan((whole,))
    if len(body.add) != 1 or body.cut or not isinstance(body.add[0], Prism):
        return None
    prism = body.add[0]
    for n in range(2, MAX_SEGMENTS + 1):
        if prism.height / n < 2.0 * ALIGN_PIN_DEPTH + 2.0:
            break
        solids, dowel_holes = _split_prism(prism, n, tol)
        placed = [lay_flat(_to_trimesh(s.transform(frame_matrix(prism.frame)[:3, :])), bed) for s in solids]
        if all(p is not None for p in placed):
            return PrintPlan(tuple(p for p in placed if p is not None), dowel_holes)
    return None
