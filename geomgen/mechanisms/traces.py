"""The 2D traces the design page draws: each mechanism's working path with what it works against.

Pure: each function takes the built assembly and its parameters and returns
``{"paths": {name: (n, 2) array}, "outlines": {name: (m, 2) array}}`` in the machine frame
(x forward, y up, mm).  ``paths`` are the moving points the designer tunes (the duckbill tips,
the effector, the needle tip); ``outlines`` are the fixed things they work against (the ridge
surface and the plug, the tray and its blocks, the hopper), closed polygons or polylines.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely

from geomgen.mechanisms.assembly import Assembly, pose_matrices
from geomgen.memo import by_identity

Traces = dict[str, dict[str, np.ndarray]]

MAX_POINTS = 721
"""Points per path sent to the page (a path is resampled to at most this many)."""


def thin(path: np.ndarray, n: int = MAX_POINTS) -> np.ndarray:
    """``path`` (k, 2) with at most ``n`` of its points, evenly picked, its ends kept."""
    if len(path) <= n:
        return path
    return path[np.unique(np.linspace(0, len(path) - 1, n).round().astype(int))]


def planter_traces(assembly: Assembly, params: Any) -> Traces:
    """Arm 1's back (Q) and front (P) tip paths at each spacing, the ridge surface below them
    and the plug planted at the lowest point (as seed 000, Fig. 10)."""
    paths, outlines = {}, {}
    r, h = params.plug.diameter / 2.0, params.plug.height
    for S, info in assembly.data.paths.items():
        P, Q = info["P"], info["Q"]
        paths[f"Q {S:g}"] = thin(Q)
        paths[f"P {S:g}"] = thin(P)
        surface = min(P[:, 1].min(), Q[:, 1].min()) + params.operation.depth
        lo, hi = min(P[:, 0].min(), Q[:, 0].min()), max(P[:, 0].max(), Q[:, 0].max())
        outlines[f"ridge {S:g}"] = np.array([[lo, surface], [hi, surface]])
        x0, y0 = info["plant_x"], info["bottom_y"]
        outlines[f"plug {S:g}"] = np.array([[x0 - r, y0], [x0 + r, y0], [x0 + r, y0 + h], [x0 - r, y0 + h],
                                            [x0 - r, y0]])
    return {"paths": paths, "outlines": outlines}


def placed_hull(vertices: np.ndarray, m: np.ndarray) -> np.ndarray:
    """The outline (k, 2) seen along z of a part's ``vertices`` (n, 3) placed by the 4 x 4 matrix
    ``m`` (a turn about z and a shift): the convex hull of their (x, y), closed.  The hull is
    taken in the part's frame, once per mesh, and placed: a rigid motion keeps it the hull."""
    local = _local_hull(vertices)
    return local @ m[:2, :2].T + m[:2, 3]


@by_identity(maxsize=64)
def _local_hull(vertices: np.ndarray) -> np.ndarray:
    hull = shapely.convex_hull(shapely.multipoints(vertices[:, :2]))
    return np.asarray(hull.exterior.coords) if hull.geom_type == "Polygon" else np.asarray(hull.coords)


def pickup_traces(assembly: Assembly, params: Any) -> Traces:
    """The end effector's path (the finger cylinder's mount) over the cycle, and the tray with
    its blocks and baffles at pick-up."""
    ph = np.linspace(0.0, assembly.cycle_deg, 721)
    poses = assembly.motion(ph)
    paths = {"effector": poses["finger_cylinder"].translate[:, :2]}
    outlines = {}
    for part in assembly.parts:                 # at pick-up (phase 0): poses[...][0]
        if part.name.startswith(("tray", "baffle")) or part.name == "gripped_block":
            label = "gripped block at pick-up" if part.name == "gripped_block" else part.name
            at = poses[part.name]
            outlines[label] = placed_hull(part.vertices, pose_matrices(at.translate[:1], at.rotate_z[:1])[0])
    return {"paths": paths, "outlines": outlines}


def seedmeter_traces(assembly: Assembly, params: Any) -> Traces:
    """The needle tip's path relative to the machine over one carrier turn, the hopper's
    section with its seed surface, and the manifolds' ring (as seed 002, Fig. 11b)."""
    from geomgen.kinematics import seedmeter as kin
    gt, nd = params.gear_train, params.needles
    psi = np.radians(np.arange(0.0, 360.01, 0.5))
    tips = kin.tip_positions(gt.R1, nd.L, psi, nd.phi0, assembly.data.planet_speed_ratio)
    sec = assembly.data.hopper_section
    outlines = {"hopper": np.asarray(sec.trough.exterior.coords),
                "hopper end plate": np.asarray(sec.end_plate.exterior.coords)}
    surface = sec.floor_y + params.hopper.seed_layer
    inside = sec.trough.convex_hull.intersection(shapely.LineString([(-1e4, surface), (1e4, surface)]))
    if not inside.is_empty:
        x0, _, x1, _ = inside.bounds
        outlines["seed surface"] = np.array([[x0, surface], [x1, surface]])
    r_out = params.manifold.d_inner / 2.0 + params.manifold.wall
    a = np.linspace(0.0, 2.0 * np.pi, 181)
    for label, r in (("manifolds' ring, inner", gt.R1 - r_out), ("manifolds' ring, outer", gt.R1 + r_out)):
        outlines[label] = np.column_stack([r * np.cos(a), r * np.sin(a)])
    return {"paths": {"needle tip": tips[:, :2]}, "outlines": outlines}
