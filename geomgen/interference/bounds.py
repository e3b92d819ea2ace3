"""Cheap lower bounds on the distance of two placed parts, vectorised over phases.

Each part is cut into slabs along its local z (at the z levels of its vertices, so a
needle manifold becomes tube and needle slabs), each slab with its local box and its
ring (radii about the part's own z axis, the axis every part turns about).  The world
boxes and rings of two parts' slabs give a lower bound on their distance at each phase
for a few microseconds of numpy; only where it is small does a narrow-phase query run.
"""

from __future__ import annotations

import numpy as np

Z_ROUND = 1e-6
"""The z levels of the slabs are rounded to this (mm)."""


def _axis_distance(tri: np.ndarray) -> np.ndarray:
    """(k,) distance in x-y from the z axis to each triangle (k, 3, 3) seen along z."""
    p = tri[:, :, :2]
    a, b, c = p[:, 0], p[:, 1], p[:, 2]

    def cross(u, v):
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    o = np.zeros_like(a)
    s1, s2, s3 = cross(b - a, o - a), cross(c - b, o - b), cross(a - c, o - c)
    inside = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))

    def seg(u, v):
        d = v - u
        t = np.clip(-(u * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-300), 0.0, 1.0)
        q = u + t[:, None] * d
        return np.hypot(q[:, 0], q[:, 1])

    dist = np.minimum(np.minimum(seg(a, b), seg(b, c)), seg(c, a))
    return np.where(inside, 0.0, dist)


def slab_boxes(vertices: np.ndarray, faces: np.ndarray, max_slabs: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """Local boxes (s, 2, 3) and rings (s, 4) covering a mesh slab by slab along z, mm.

    Slabs run between the mesh's distinct vertex z levels (at most ``max_slabs``
    evenly spaced otherwise); each holds every triangle that reaches into it, cut to
    the slab in z.  A ring is (r_min, r_max, z0, z1) about the local z axis, the
    axis every part turns about.  Neighbouring slabs with the same bounds merge.
    """
    zs = np.unique(np.round(vertices[:, 2], 6))          # to Z_ROUND
    if len(zs) > max_slabs + 1:
        zs = np.linspace(zs[0], zs[-1], max_slabs + 1)
    tri = vertices[faces]
    tlo, thi = tri.min(axis=1), tri.max(axis=1)
    rmax = np.hypot(tri[:, :, 0], tri[:, :, 1]).max(axis=1)
    rmin = _axis_distance(tri)
    boxes: list[np.ndarray] = []
    rings: list[np.ndarray] = []
    for z0, z1 in zip(zs[:-1], zs[1:]):
        sel = (tlo[:, 2] <= z1) & (thi[:, 2] >= z0)   # faces lying in a slab boundary count
        if not sel.any():
            continue
        lo = np.r_[tlo[sel, :2].min(axis=0), z0]
        hi = np.r_[thi[sel, :2].max(axis=0), z1]
        ring = np.array([rmin[sel].min(), rmax[sel].max(), z0, z1])
        if (boxes and np.allclose(boxes[-1][0, :2], lo[:2]) and np.allclose(boxes[-1][1, :2], hi[:2])
                and np.allclose(rings[-1][:2], ring[:2])):
            boxes[-1][1, 2] = z1
            rings[-1][3] = z1
        else:
            boxes.append(np.array([lo, hi]))
            rings.append(ring)
    if not boxes:
        boxes.append(np.array([vertices.min(axis=0), vertices.max(axis=0)]))
        rings.append(np.array([0.0, np.inf, -np.inf, np.inf]))
    out_boxes, out_rings = np.array(boxes), np.array(rings)
    # the slabs' levels are rounded to 1e-6 mm: grown by that, they still hold every vertex
    out_boxes[:, 0, 2] -= Z_ROUND
    out_boxes[:, 1, 2] += Z_ROUND
    out_rings[:, 2] -= Z_ROUND
    out_rings[:, 3] += Z_ROUND
    return out_boxes, out_rings


def world_boxes(corners: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World AABBs (lo, hi), each (n, s, 3), of slab corners (s, 8, 3) under transforms (n, 4, 4)."""
    s, k = corners.shape[:2]
    w = (m[:, :3, :3] @ corners.reshape(s * k, 3).T)            # (n, 3, s * k), one batched product
    w = w.transpose(0, 2, 1).reshape(len(m), s, k, 3) + m[:, None, None, :3, 3]
    return w.min(axis=2), w.max(axis=2)


def lower_bound(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray],
                ra: np.ndarray, rb: np.ndarray, ma: np.ndarray, mb: np.ndarray, *,
                mask: np.ndarray | None = None) -> np.ndarray:
    """(n,) lower bound on the distance of two slabbed parts at each phase, mm.

    Per slab pair, the larger of the world-box gap and the ring gap (parts turn about
    z, so a slab stays within its ring about the part's axis), then the smallest over
    slab pairs (over those where ``mask`` (s_a, s_b) is true, if given).
    """
    (alo, ahi), (blo, bhi) = a, b
    gap = np.maximum(0.0, np.maximum(alo[:, :, None, :] - bhi[:, None, :, :],
                                     blo[:, None, :, :] - ahi[:, :, None, :]))
    box = np.sqrt((gap ** 2).sum(axis=3))
    d = np.hypot(*(ma[:, :2, 3] - mb[:, :2, 3]).T)[:, None, None]
    za0, za1 = ra[None, :, None, 2] + ma[:, 2, 3][:, None, None], ra[None, :, None, 3] + ma[:, 2, 3][:, None, None]
    zb0, zb1 = rb[None, None, :, 2] + mb[:, 2, 3][:, None, None], rb[None, None, :, 3] + mb[:, 2, 3][:, None, None]
    dz = np.maximum(0.0, np.maximum(za0 - zb1, zb0 - za1))
    amin, amax = ra[None, :, None, 0], ra[None, :, None, 1]
    bmin, bmax = rb[None, None, :, 0], rb[None, None, :, 1]
    dxy = np.maximum(0.0, np.maximum(np.maximum(d - amax - bmax, bmin - d - amax), amin - d - bmax))
    ring = np.sqrt(dxy ** 2 + dz ** 2)
    per_pair = np.maximum(box, ring)
    if mask is not None:
        per_pair = np.where(mask[None], per_pair, np.inf)
    return per_pair.min(axis=(1, 2))


def ring_bound(ra: np.ndarray, rb: np.ndarray, ta: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """(n,) lower bound on the distance of two slabbed parts at each phase from their rings
    alone (no boxes: a few flops a phase), mm.

    Args:
        ra, rb: (s, 4) rings (r_min, r_max, z0, z1) of each part's slabs.
        ta, tb: (n, 3) positions of each part's axis.
    """
    d = np.hypot(*(ta[:, :2] - tb[:, :2]).T)[:, None, None]
    za0, za1 = ra[None, :, None, 2] + ta[:, 2, None, None], ra[None, :, None, 3] + ta[:, 2, None, None]
    zb0, zb1 = rb[None, None, :, 2] + tb[:, 2, None, None], rb[None, None, :, 3] + tb[:, 2, None, None]
    dz = np.maximum(0.0, np.maximum(za0 - zb1, zb0 - za1))
    amin, amax = ra[None, :, None, 0], ra[None, :, None, 1]
    bmin, bmax = rb[None, None, :, 0], rb[None, None, :, 1]
    dxy = np.maximum(0.0, np.maximum(np.maximum(d - amax - bmax, bmin - d - amax), amin - d - bmax))
    return np.sqrt(dxy ** 2 + dz ** 2).min(axis=(1, 2))


def boxes_hold(inner: tuple[np.ndarray, np.ndarray], outer: tuple[np.ndarray, np.ndarray], i: int) -> bool:
    """Whether the overall box of ``inner`` lies inside that of ``outer`` at phase i."""
    ilo, ihi = inner[0][i].min(axis=0), inner[1][i].max(axis=0)
    olo, ohi = outer[0][i].min(axis=0), outer[1][i].max(axis=0)
    return bool(np.all(ilo >= olo) and np.all(ihi <= ohi))


def slab_corners(boxes: np.ndarray) -> np.ndarray:
    """(s, 8, 3) corners of slab boxes (s, 2, 3)."""
    idx = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
    return np.stack([np.stack([b[idx[:, 0], 0], b[idx[:, 1], 1], b[idx[:, 2], 2]], axis=1) for b in boxes])
