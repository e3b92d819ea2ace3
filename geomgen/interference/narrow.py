"""Narrow-phase queries on placed parts: FCL distance and contact, containment, overlap.

One FCL geometry per part mesh, built once: an ``fcl.Convex`` when the part is convex
(20-130 us a distance query against 0.2-25 ms for a mesh, NOTES.md), else a BVH.
Every query is counted by kind, with the time spent inside FCL, so a sweep can report
what it did and a benchmark can compare its wall time with the raw FCL time.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import fcl
import numpy as np

from geomgen.parts.solid import Part, to_manifold


@dataclass
class Queries:
    """Counts of the queries a sweep ran, by kind, and the seconds spent inside them.

    Attributes:
        distance: ``fcl.distance`` calls.  collide: ``fcl.collide`` calls.
        planar_distance, planar_overlap: the same answered in 2D against a plate (shapely).
        containment: point-in-mesh tests (FCL sees surfaces only).
        overlap: manifold3d intersections (penetration volume and depth).
        bound: cheap box lower bounds evaluated at single phases during a walk.
        path: phase intervals bounded in 2D by following the near features (``paths``).
        narrow_seconds: wall time inside the FCL and shapely calls.
    """

    distance: int = 0
    collide: int = 0
    planar_distance: int = 0
    planar_overlap: int = 0
    containment: int = 0
    overlap: int = 0
    bound: int = 0
    path: int = 0
    narrow_seconds: float = 0.0

    KINDS = ("distance", "collide", "planar_distance", "planar_overlap", "containment", "overlap", "bound",
             "path")

    def add(self, other: "Queries") -> None:
        """Add another tally into this one."""
        for k in self.KINDS:
            setattr(self, k, getattr(self, k) + getattr(other, k))
        self.narrow_seconds += other.narrow_seconds

    @property
    def narrow(self) -> int:
        """Narrow-phase queries: distances and contact tests, by FCL or in 2D."""
        return self.distance + self.collide + self.planar_distance + self.planar_overlap

    def as_dict(self) -> dict[str, int]:
        """The counts (no timing: report files stay byte-identical run to run)."""
        return {k: getattr(self, k) for k in self.KINDS}


class Geometry:
    """A mesh's FCL geometry, built at its first use (a pair the 2D walk settles never
    needs it), shared by the parts with that mesh."""

    def __init__(self, part: Part) -> None:
        self.part = part
        self._geom: object | None = None

    @property
    def geom(self) -> object:
        if self._geom is None:
            self._geom = fcl_geometry(self.part)[0]
        return self._geom


@dataclass
class Body:
    """A part's FCL geometry and its slab bounds (see ``bounds.slab_boxes``).

    Attributes:
        part: the part.  shared: its mesh's FCL geometry, built when first asked for.
        corners: (s, 8, 3) local box corners of each slab.  rings: (s, 4) r_min, r_max, z0, z1.
        convex: the mesh is convex (its FCL geometry is an ``fcl.Convex``).
        circle: the part's ``motion_bound.bounding_circle``.
    """

    part: Part
    shared: Geometry
    corners: np.ndarray
    rings: np.ndarray
    convex: bool = False
    circle: tuple[np.ndarray, float] = field(default=(np.zeros(2), 0.0))
    _obj: fcl.CollisionObject | None = field(default=None, repr=False)

    @property
    def geom(self) -> object:
        """The FCL geometry (built once per mesh)."""
        return self.shared.geom

    @property
    def obj(self) -> fcl.CollisionObject:
        """This part's collision object, placed by each query (made at its first use)."""
        if self._obj is None:
            self._obj = fcl.CollisionObject(self.geom, fcl.Transform())
        return self._obj


def is_convex(vertices: np.ndarray, faces: np.ndarray, tol: float = 1e-7) -> bool:
    """Whether a closed mesh (vertices (n, 3) mm, outward faces (k, 3)) is convex: every
    vertex lies on or behind the plane of every face."""
    tri = vertices[faces]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normal, axis=1)
    keep = length > 1e-12
    normal = normal[keep] / length[keep, None]
    offset = np.einsum("ij,ij->i", normal, tri[keep, 0])
    if len(normal) * len(vertices) > 4e7:          # too large to test at once: not a simple shape
        return False
    scale = max(float(np.ptp(vertices, axis=0).max()), 1.0)
    return bool(np.all(vertices @ normal.T - offset <= tol * scale))


def convex_mesh(part: Part) -> bool:
    """Whether the part's mesh is simple and convex enough to be an ``fcl.Convex``."""
    return len(part.faces) <= 2000 and is_convex(np.asarray(part.vertices, dtype=float),
                                                 np.asarray(part.faces, dtype=np.int64))


def fcl_geometry(part: Part) -> tuple[object, bool]:
    """(geometry, convex) for a part: ``fcl.Convex`` when convex, else a BVH model."""
    v = np.ascontiguousarray(part.vertices, dtype=float)
    f = np.ascontiguousarray(part.faces, dtype=np.int64)
    if convex_mesh(part):
        flat = np.column_stack([np.full(len(f), 3), f]).ravel()
        return fcl.Convex(v, len(f), flat), True
    bvh = fcl.BVHModel()
    bvh.beginModel(len(v), len(f))
    bvh.addSubModel(v, f)
    bvh.endModel()
    return bvh, False


def transform(m: np.ndarray) -> fcl.Transform:
    """An FCL transform from a 4x4 column-vector matrix."""
    return fcl.Transform(m[:3, :3], m[:3, 3])


def distance(a: Body, b: Body, ma: np.ndarray, mb: np.ndarray, q: Queries) -> float:
    """Distance (mm) between two placed parts; 0 when their surfaces meet (or cross)."""
    a.obj.setTransform(transform(ma))
    b.obj.setTransform(transform(mb))
    t0 = time.perf_counter()
    d = float(fcl.distance(a.obj, b.obj, fcl.DistanceRequest(), fcl.DistanceResult()))
    q.narrow_seconds += time.perf_counter() - t0
    q.distance += 1
    return max(d, 0.0)       # convex pairs report a negative depth when overlapping


def collide(a: Body, b: Body, ma: np.ndarray, mb: np.ndarray, q: Queries) -> bool:
    """Whether the surfaces of two placed parts meet."""
    a.obj.setTransform(transform(ma))
    b.obj.setTransform(transform(mb))
    t0 = time.perf_counter()
    hit = fcl.collide(a.obj, b.obj, fcl.CollisionRequest(), fcl.CollisionResult()) > 0
    q.narrow_seconds += time.perf_counter() - t0
    q.collide += 1
    return hit


def winding_number(point: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> float:
    """Generalised winding number of a closed, outward-wound mesh about ``point`` (3,):
    1 inside, 0 outside (the sum of the triangles' signed solid angles over 4 pi)."""
    a, b, c = (vertices[faces[:, k]] - point for k in range(3))
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", b, c) * la
           + np.einsum("ij,ij->i", c, a) * lb)
    return float(np.sum(2.0 * np.arctan2(det, den)) / (4.0 * np.pi))


def inside(inner: Body, outer: Body, mi: np.ndarray, mo: np.ndarray, q: Queries) -> bool:
    """Whether a vertex of ``inner`` lies inside ``outer`` (both placed)."""
    q.containment += 1
    p = inner.part.vertices[:1]
    world = p @ mi[:3, :3].T + mi[:3, 3]
    local = (world - mo[:3, 3]) @ mo[:3, :3]
    return winding_number(local[0], outer.part.vertices, outer.part.faces) > 0.5


def holds(outer: Body, inner: Body, mo: np.ndarray, mi: np.ndarray, q: Queries) -> bool:
    """Whether every vertex of ``inner`` lies inside the convex part ``outer`` (both placed):
    FCL treats a convex part as solid, so it reports this as plain contact."""
    q.containment += 1
    world = inner.part.vertices @ mi[:3, :3].T + mi[:3, 3]
    local = (world - mo[:3, 3]) @ mo[:3, :3]
    tri = outer.part.vertices[outer.part.faces]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    offset = np.einsum("ij,ij->i", normal, tri[:, 0])
    return bool(np.all(local @ normal.T - offset < 0.0))


def penetration(a: Body, b: Body, ma: np.ndarray, mb: np.ndarray,
                q: Queries) -> tuple[float, float, np.ndarray]:
    """Intersection volume (mm^3), thinnest extent (mm) and centre (3,) of two placed parts."""
    q.overlap += 1
    inter = to_manifold(a.part).transform(ma[:3, :]) ^ to_manifold(b.part).transform(mb[:3, :])
    vol = float(inter.volume())
    if vol <= 0.0:
        return 0.0, 0.0, ma[:3, 3].copy()
    pts = np.asarray(inter.to_mesh64().vert_properties)[:, :3]
    centred = pts - pts.mean(axis=0)            # thinnest extent along the principal axes
    _, _, axes = np.linalg.svd(centred, full_matrices=False)
    proj = centred @ axes.T
    depth = float(np.min(proj.max(axis=0) - proj.min(axis=0)))
    return vol, depth, (pts.min(axis=0) + pts.max(axis=0)) / 2.0


__all__ = ["Body", "Geometry", "Queries", "collide", "convex_mesh", "distance", "fcl_geometry", "holds", "inside",
           "is_convex", "penetration", "transform", "winding_number"]
