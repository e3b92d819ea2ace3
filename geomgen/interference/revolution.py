"""A lower bound on two parts' distance at every angle of a turn about one fixed axis.

Where part b, seen from part a, only turns about one axis fixed in both (a planet on its
carrier, a carrier in its housing, a sprocket's screws against the housing) and their z offset
is fixed, the distance between them is never less than the distance between their images in
the (r, z) half-plane, r being the distance from that axis: two points at (r1, z1) and (r2, z2)
come nearest, over every turn of one about the axis, at hypot(r1 - r2, z1 - z2).  Each
triangle's image lies in a box, from its least distance to the axis to its farthest vertex
and over its z range; the nearest two boxes of the two parts bound the distance of their
surfaces at every phase.  Where that bound is positive the surfaces never meet, so one part
is inside the other at every phase or at none: one distance query answers which.

A part that turns about an axis fixed in a carrier, the carrier turning about an axis fixed in
the other part (a planet seen from the housing), is bounded the same way about the carrier's
axis: a point at rho from its own axis, that axis R from the carrier's, lies between |R - rho|
and R + rho from the carrier's axis at every phase (``orbit_boxes``).

A part that only swings through part of a turn (a cylinder on its trunnion, 1.4 deg) is
bounded in (r, phi, z): each triangle's image also keeps the arc of angles phi it spans about
the axis, the moving part's arcs widened by the angles it turns through (``turn_range``), and
two boxes whose arcs stay apart by an angle gap are at least sqrt(dr^2 + dz^2 + 2 r_a r_b
(1 - cos gap)) apart, r_a and r_b their least radii (``sector_distance``).

Pure numpy and shapely on a part's own mesh; nothing here queries FCL.
"""

from __future__ import annotations

import numpy as np
import shapely

from geomgen.mechanisms.assembly import Poses

AXIS_TOL_MM = 1e-7
"""How far (mm) a pose may be from a turn about the fitted axis for the motion to count as one."""
PAD_MM = 1e-6
"""Each image box is grown by this much (mm), so that rounding can only lower the bound."""
FIT_PHASES = 64
"""Phases the axis is fitted at (it is then checked at every phase)."""
PAD_RAD = 1e-9
"""Each arc is grown by this much (rad), so that rounding can only lower the bound."""
MAX_SWING_RAD = np.pi / 2.0
"""A part turning through more than this is left to the full turn's images."""
SECTOR_REACH_MM = 5.0
"""Arcs are weighed only for parts nearer than this (mm): their images' boxes within it are few,
and a pair further apart is certified to 2 % of its distance by the walk in a few queries."""


def fixed_axis(pa: Poses, pb: Poses) -> tuple[np.ndarray, np.ndarray] | None:
    """The axis (x, y) in a's frame and in b's (mm, each (2,)) about which b turns as seen from a
    over the poses given (each over the same n phases), or None where b's motion seen from a is
    not such a turn or their z offset changes."""
    dz = pa.translate[:, 2] - pb.translate[:, 2]
    if float(np.ptp(dz)) > AXIS_TOL_MM:
        return None
    n = len(pa.rotate_z)
    pick = np.unique(np.linspace(0, n - 1, min(n, FIT_PHASES)).astype(int))
    c, s, t = _seen_from(pa, pb, pick)
    # c_a - R(phi) c_b = t at every phase: fitted at up to FIT_PHASES of them, then checked at
    # those (most pairs fail there) and at all
    m = np.zeros((2 * len(pick), 4))
    m[0::2, 0], m[0::2, 2], m[0::2, 3] = 1.0, -c, s
    m[1::2, 1], m[1::2, 2], m[1::2, 3] = 1.0, -s, -c
    x = np.linalg.lstsq(m, t.reshape(-1), rcond=None)[0]
    if not np.all(np.isfinite(x)):
        return None
    for at in (pick, None):
        c, s, t = _seen_from(pa, pb, at)
        ra = x[0] - (c * x[2] - s * x[3]) - t[:, 0]
        rb = x[1] - (s * x[2] + c * x[3]) - t[:, 1]
        if max(float(np.abs(ra).max(initial=0.0)), float(np.abs(rb).max(initial=0.0))) > AXIS_TOL_MM:
            return None
    return x[:2], x[2:]


def _seen_from(pa: Poses, pb: Poses, at: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(cos, sin) of b's turn seen from a, each (m,), and b's origin in a's frame (m, 2), mm, at
    the phases ``at`` (all where None)."""
    (ca, sa), (cb, sb) = pa.cos_sin, pb.cos_sin
    ta, tb = pa.translate[:, :2], pb.translate[:, :2]
    if at is not None:
        ca, sa, cb, sb, ta, tb = ca[at], sa[at], cb[at], sb[at], ta[at], tb[at]
    d = tb - ta
    t = np.column_stack([ca * d[:, 0] + sa * d[:, 1], -sa * d[:, 0] + ca * d[:, 1]])
    return ca * cb + sa * sb, ca * sb - sa * cb, t


def rz_boxes(vertices: np.ndarray, faces: np.ndarray, axis: np.ndarray, dz: float = 0.0) -> np.ndarray:
    """(m, 4) boxes (r_min, z_min, r_max, z_max), mm, each holding the image of one triangle of
    the mesh ``vertices`` (n, 3), ``faces`` (m, 3) in the (r, z) half-plane about the vertical
    axis through ``axis`` (2,), its z moved by ``dz``, each grown by ``PAD_MM``."""
    tri = np.asarray(vertices, dtype=float)[np.asarray(faces)]        # (m, 3, 3)
    p = tri[:, :, :2] - np.asarray(axis, dtype=float)                   # (m, 3, 2) from the axis
    r_max = np.sqrt((p ** 2).sum(axis=2)).max(axis=1)
    q = np.roll(p, -1, axis=1)
    e = q - p                                                           # edges
    den = (e ** 2).sum(axis=2)
    u = np.clip(np.where(den > 0, -(p * e).sum(axis=2) / np.where(den > 0, den, 1.0), 0.0), 0.0, 1.0)
    edge = np.sqrt(((p + u[:, :, None] * e) ** 2).sum(axis=2)).min(axis=1)
    cross = p[:, :, 0] * e[:, :, 1] - p[:, :, 1] * e[:, :, 0]          # the axis's side of each edge
    inside = np.all(cross >= 0.0, axis=1) | np.all(cross <= 0.0, axis=1)
    r_min = np.where(inside, 0.0, edge)
    z = tri[:, :, 2] + dz
    return np.column_stack([r_min - PAD_MM, z.min(axis=1) - PAD_MM,
                            r_max + PAD_MM, z.max(axis=1) + PAD_MM])


def orbit_boxes(vertices: np.ndarray, faces: np.ndarray, axis: np.ndarray, R: float, dz: float = 0.0) -> np.ndarray:
    """(m, 4) boxes (r_min, z_min, r_max, z_max), mm, each holding every point of one triangle at
    every phase in the (r, z) half-plane about a carrier's axis, for a part (its mesh
    ``vertices`` (n, 3), ``faces`` (m, 3)) that turns about ``axis`` (2,) of its frame, that axis
    ``R`` mm from the carrier's, its z moved by ``dz``."""
    own = rz_boxes(vertices, faces, axis, dz)                 # rho range and z range
    lo, hi = own[:, 0], own[:, 2]
    near = np.where((lo <= R) & (R <= hi), 0.0, np.minimum(np.abs(R - lo), np.abs(R - hi)))
    return np.column_stack([near - PAD_MM, own[:, 1], R + hi + PAD_MM, own[:, 3]])


def merged(boxes: np.ndarray, cell: float) -> np.ndarray:
    """(k, 4) boxes each holding the boxes (m, 4) (``rz_boxes``) whose centres share a square
    ``cell`` mm wide: fewer boxes, their distances lowered by about a cell at most."""
    if cell <= 0.0:
        raise ValueError("the cell must be wider than 0 mm")
    ij = np.floor(np.column_stack([boxes[:, 0] + boxes[:, 2], boxes[:, 1] + boxes[:, 3]]) / (2.0 * cell))
    ij = (ij - ij.min(axis=0)).astype(np.int64)
    _, group = np.unique(ij[:, 0] * (int(ij[:, 1].max()) + 1) + ij[:, 1], return_inverse=True)
    group = group.reshape(-1)
    out = np.empty((int(group.max()) + 1, 4))
    out[:, :2], out[:, 2:] = np.inf, -np.inf
    for col in (0, 1):
        np.minimum.at(out[:, col], group, boxes[:, col])
        np.maximum.at(out[:, col + 2], group, boxes[:, col + 2])
    return out


def box_distance(boxes_a: np.ndarray, boxes_b: np.ndarray) -> float:
    """The least distance (mm) between a box of ``boxes_a`` and one of ``boxes_b`` ((m, 4) each,
    ``rz_boxes``); 0 where two meet."""
    if len(boxes_a) > len(boxes_b):
        boxes_a, boxes_b = boxes_b, boxes_a
    tree = shapely.STRtree(shapely.box(*boxes_b.T))
    _, dist = tree.query_nearest(shapely.box(*boxes_a.T), return_distance=True, all_matches=False)
    return float(dist.min())


def turn_range(pa: Poses, pb: Poses) -> tuple[float, float]:
    """(least, greatest) angle (rad, unwrapped) b turns through seen from a over the poses given,
    each widened by the largest turn between two of them (b's turn between two samples stays
    within that of the samples either side by less than a step: the motion bound's assumption)."""
    c, s, _ = _seen_from(pa, pb)
    psi = np.unwrap(np.arctan2(s, c))
    step = float(np.abs(np.diff(psi)).max(initial=0.0))
    return float(psi.min()) - step, float(psi.max()) + step


def arcs(vertices: np.ndarray, faces: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """(m, 2) the arc (from, to) of angles (rad) each triangle of the mesh ``vertices`` (n, 3),
    ``faces`` (m, 3) spans about the vertical axis through ``axis`` (2,), grown by ``PAD_RAD``;
    (-inf, inf) for one whose x-y outline holds the axis or spans half a turn."""
    tri = np.asarray(vertices, dtype=float)[np.asarray(faces)]
    p = tri[:, :, :2] - np.asarray(axis, dtype=float)
    a = np.arctan2(p[:, :, 1], p[:, :, 0])
    d = np.angle(np.exp(1j * (a - a[:, :1])))                 # each vertex from the first, within a half turn
    lo, hi = a[:, 0] + d.min(axis=1), a[:, 0] + d.max(axis=1)
    e = np.roll(p, -1, axis=1) - p
    cross = p[:, :, 0] * e[:, :, 1] - p[:, :, 1] * e[:, :, 0]
    holds = np.all(cross >= 0.0, axis=1) | np.all(cross <= 0.0, axis=1) | (hi - lo >= np.pi - 1e-6)
    return np.column_stack([np.where(holds, -np.inf, lo - PAD_RAD), np.where(holds, np.inf, hi + PAD_RAD)])


def sector_distance(boxes_a: np.ndarray, arcs_a: np.ndarray, boxes_b: np.ndarray, arcs_b: np.ndarray,
                    turn: tuple[float, float], reach: float) -> float:
    """A lower bound (mm) on the distance of two meshes' surfaces, b turning about the axis by an
    angle within ``turn`` (rad, ``turn_range``): their (r, z) boxes (``rz_boxes``, (m, 4)) and arcs
    (``arcs``, (m, 2)), b's widened by the turn; at most ``reach`` (only box pairs whose (r, z)
    images come within ``reach`` are weighed: the arcs can only raise the others)."""
    tree = shapely.STRtree(shapely.box(*boxes_b.T))
    grown = boxes_a + np.array([-reach, -reach, reach, reach])
    ia, ib = tree.query(shapely.box(*grown.T))                 # boxes within reach along r and z (a superset)
    if len(ia) == 0:
        return reach
    A, B = boxes_a[ia], boxes_b[ib]
    dr = np.maximum(0.0, np.maximum(A[:, 0] - B[:, 2], B[:, 0] - A[:, 2]))
    dz = np.maximum(0.0, np.maximum(A[:, 1] - B[:, 3], B[:, 1] - A[:, 3]))
    (a0, a1), (b0, b1) = arcs_a[ia].T, arcs_b[ib].T + np.array([[turn[0]], [turn[1]]])
    full = ~np.isfinite(a0) | ~np.isfinite(b0)
    with np.errstate(invalid="ignore"):
        centres = np.abs(np.angle(np.exp(1j * ((a0 + a1) - (b0 + b1)) / 2.0)))
        gap = centres - (a1 - a0) / 2.0 - (b1 - b0) / 2.0
    gap = np.where(full, 0.0, np.clip(np.nan_to_num(gap, nan=0.0), 0.0, np.pi))
    rr = np.maximum(A[:, 0], 0.0) * np.maximum(B[:, 0], 0.0)
    return min(reach, float(np.sqrt((dr ** 2 + dz ** 2 + 2.0 * rr * (1.0 - np.cos(gap))).min())))
