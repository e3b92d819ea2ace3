"""The planter's load paths: the carrier on the sun shaft, driven by the chain's torque on its
sprocket; each arm's idler and planet on their shafts, their meshes, the cam and the lever
train of ``planter_joints``; the spring between its pins; and the soil on the beak."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from geomgen.joints.model import FRAME
from geomgen.joints.tables import chain
from geomgen.loads import links as lk
from geomgen.loads.analysis import LoadModel
from geomgen.loads.checks import SCREWS_NOT_CHECKED
from geomgen.loads.elements import ChainDrive, Strut
from geomgen.loads.friction import joint_friction
from geomgen.loads.motion import Kinematics, local_point, world_point
from geomgen.loads.solver import Load
from geomgen.mechanisms.assembly import Assembly
from geomgen.memo import by_identity
from geomgen.params.planter import PlanterParams

DRIVE = "chain drive on the carrier's sprocket"


def load_model(assembly: Assembly, p: PlanterParams, kin: Kinematics, ideal: bool) -> LoadModel:
    """The links and loads at the frames of ``kin`` (``geomgen.loads.analysis.LoadModel``)."""
    from geomgen.mechanisms.planter import train_specs
    (sun, idler, planet), _, _ = train_specs(p)
    lp = p.loads
    springs = {q.name for q in assembly.parts if q.kind == "spring"}
    out: list[lk.Link] = []
    for j in assembly.joints:
        if not springs & set(j.parts):
            out += lk.joint_links(kin, j, joint_friction(j, lp.bearing_friction, lp.plain_friction))
    r = [g.m * g.z / 2.0 for g in (sun, idler, planet)]
    for k in (1, 2):
        out.append(lk.mesh(kin, f"sun and idler {k}", "sun_gear", f"idler_{k}", r[0], r[1], sun.alpha))
        out.append(lk.mesh(kin, f"idler {k} and arm {k}'s planet", f"idler_{k}", f"arm{k}/planet_gear",
                           r[1], r[2], sun.alpha))
    # the chain turns the sprocket, whose screws carry the torque into the carrier
    out.append(lk.torque(kin, DRIVE, FRAME, "sprocket", ("carrier_plate", (0.0, 0.0))))
    loads = [ld for k in (1, 2) for ld in _spring(assembly, kin, k)]
    notes = ["Each arm's spring is massless (its grams ride on its pins); its force is Fi + k x along the line "
             "of its pins.",
             "The meshes carry their tangential force at the pitch point and, besides, tan(alpha) times it "
             "along the line of centres; tooth friction is left out."]
    if not ideal and lp.soil_resistance > 0:
        soil, note = soil_loads(assembly, p, kin)
        loads += soil
        notes.append(note)
    gears = {"sun_gear": sun, **{f"idler_{k}": idler for k in (1, 2)},
             **{f"arm{k}/planet_gear": planet for k in (1, 2)}}
    return LoadModel(out, loads, DRIVE, "sprocket", "the carrier's axis A, the sun shaft's centre (0, 0)",
                     "torque", notes=tuple(notes), gears=gears, elements=_elements(assembly, p),
                     not_checked=(SCREWS_NOT_CHECKED,
                                  "the funnel strap's spot welds (their load shares a loop of fixed joints)",
                                  "the cams' and the push rods' contact (Hertz) stress at the rods' round ends",
                                  "the press fits' torque capacity (the sun gear's on its shaft: its joint's moment)",
                                  "moments across the shafts (tilting, out of the plane of motion), and fatigue"))


def _elements(assembly: Assembly, p: PlanterParams) -> tuple:
    """The push rods (struts between the roller and pin F) and the chain on the sprocket."""
    c = chain(p.drive.chain)
    out: list = [ChainDrive(DRIVE, "sprocket", p.drive.chain, c.p / (2.0 * math.sin(math.pi / p.drive.z)))]
    for k in (1, 2):
        rod = assembly.part(f"arm{k}/push_rod")
        mid = np.abs(rod.vertices[:, 0] - rod.vertices[:, 0].mean()) < 0.2 * np.ptp(rod.vertices[:, 0])
        width = float(np.ptp(rod.vertices[mid, 1]))
        mats = assembly_materials(assembly, p)
        out.append(Strut(rod.name, (f"arm {k} roller on its cam", f"arm {k} push rod end F on lever CF"),
                         p.arm.L1, width, rod.thickness, mats[rod.kind], "pinned-pinned",
                         f"arm {k}'s push rod between its roller and pin F"))
    return tuple(out)


def assembly_materials(assembly: Assembly, p: PlanterParams) -> dict[str, str]:
    """The material of each part family (``manufacturing.routes.materials``)."""
    from geomgen.manufacturing.routes import materials
    return materials(assembly, p.manufacturing)


def _spring(assembly: Assembly, kin: Kinematics, k: int) -> list[Load]:
    """Arm k's spring: Fi + k (L - L0) pulling its pins together, L from its poses."""
    sp = assembly.metrics.get("spring")
    name = f"arm{k}/spring"
    if not sp or not kin.has(name):
        return []
    pose = kin.poses[1][name]
    c, s = pose.cos_sin
    u = np.column_stack([c, s])
    length = pose.stretch * sp["installed_length_mm"]
    force = (sp["initial_tension_N"] + sp["rate_N_mm"] * (length - sp["free_length_mm"]))[:, None] * u
    fixed = pose.translate[:, :2] * 1e-3
    moving = fixed + length[:, None] * 1e-3 * u
    return [Load(f"arm {k} spring", f"arm{k}/spring_pin_arm", force, fixed),
            Load(f"arm {k} spring", f"arm{k}/spring_pin_lever", -force, moving)]


def soil_loads(assembly: Assembly, p: PlanterParams, kin: Kinematics) -> tuple[list[Load], str]:
    """The soil's resistance on each beak as it penetrates: the penetration resistance times the
    closed beak's section at the surface, upward, half at each tip, while the tips go down
    through the soil below the surface."""
    from geomgen.mechanisms.planter import arm_state
    loads = []
    table: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}     # the arms' beaks are alike: one table
    for k in (1, 2):
        st = arm_state(p, kin.phases_deg - 180.0 * (k - 1))
        plate = kin.poses[1][f"arm{k}/arm_plate"]
        tips = {"back": world_point(plate, st["Q"]), "front": world_point(plate, st["P"])}
        low = np.minimum(tips["back"][:, 1], tips["front"][:, 1])
        surface = float(low.min()) + p.operation.depth
        key = b"".join(assembly.part(f"arm{k}/{s}_duckbill").vertices.tobytes() for s in ("back", "front"))
        if key not in table:
            table[key] = closed_sections(assembly, kin, k, p.operation.depth)
        heights, areas = table[key]
        area = np.interp(surface - low, heights, areas, left=0.0) * 1e-6              # m^2
        for side, tip in tips.items():
            part = f"arm{k}/{side}_duckbill"
            v = kin.velocity(part, local_point(kin.poses[1][part], tip)[0])
            down = (v[:, 1] < 0) & (surface - low > 0)
            up = np.column_stack([np.zeros(len(v)), 0.5 * p.loads.soil_resistance * 1e6 * area * down])
            loads.append(Load(f"soil on arm {k}'s beak", part, up, tip * 1e-3, external=True))
    peak = max(float(np.abs(ld.force[:, 1]).max()) for ld in loads) * 2.0
    note = (f"The soil resists the beak as it goes down below the surface with {p.loads.soil_resistance:g} MPa "
            f"([loads] soil_resistance, a designer's value) over the closed beak's section at the surface, upward, "
            f"half at each tip: at most {peak:.0f} N on a beak. "
            f"Left out: the soil's drag as the beak moves along the row in the ground and the force to open the "
            f"jaws in it.")
    return loads, note


def closed_sections(assembly: Assembly, kin: Kinematics, k: int, depth_mm: float, step: float = 2.0
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(heights above the tips mm, areas mm^2): the area arm k's closed beak encloses in
    horizontal planes up to ``depth_mm`` above its lowest point (the convex hull of the two
    shells' sections), at the frame where its jaws are closed (its own phase 0: arm 2 runs half
    a turn behind arm 1)."""
    shells = [assembly.part(f"arm{k}/{s}_duckbill") for s in ("back", "front")]
    closed = int(np.argmin(np.abs(kin.phases_deg - 180.0 * (k - 1))))
    angles = [float(kin.poses[1][s.name].rotate_z[closed]) for s in shells]
    shifts = [(float(kin.poses[1][s.name].translate[closed, 0]), float(kin.poses[1][s.name].translate[closed, 1]))
              for s in shells]
    return _sections(shells[0].vertices, shells[0].faces, shells[1].vertices, shells[1].faces,
                     tuple(angles), tuple(shifts), depth_mm, step)


@by_identity(maxsize=16)
def _sections(v0: np.ndarray, f0: np.ndarray, v1: np.ndarray, f1: np.ndarray, angles_deg: tuple[float, ...],
              shifts: tuple[tuple[float, float], ...], depth_mm: float, step: float) -> tuple[np.ndarray, np.ndarray]:
    """``closed_sections`` of the two shells' meshes (vertices, faces) turned by ``angles_deg`` about z
    and moved by ``shifts`` (mm): kept while the shells and their closed pose are unchanged."""
    placed = []
    for v, angle, shift in zip((v0, v1), angles_deg, shifts):
        a = np.radians(angle)
        rot = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
        placed.append(v @ rot.T + [shift[0], shift[1], 0.0])
    bottom = min(float(v[:, 1].min()) for v in placed)
    heights = np.arange(0.0, depth_mm + step, step)
    # a closed section's hull is the hull of where the mesh's edges cross its plane
    cuts = [edge_crossings(v, f, bottom, heights) for v, f in zip(placed, (f0, f1))]
    xz = np.vstack([c[0] for c in cuts])
    plane = np.concatenate([c[1] for c in cuts])
    order = np.argsort(plane, kind="stable")
    xz, plane = xz[order], plane[order]
    bounds = np.searchsorted(plane, np.arange(len(heights) + 1))
    areas = np.zeros(len(heights))
    for i in range(1, len(heights)):
        pts = xz[bounds[i]:bounds[i + 1]]
        if len(pts) >= 3 and np.ptp(pts[:, 0]) > 0 and np.ptp(pts[:, 1]) > 0:
            try:
                areas[i] = ConvexHull(pts).volume
            except QhullError:                          # the points lie on one line: no area
                areas[i] = 0.0
    return heights, areas


def edge_crossings(vertices: np.ndarray, faces: np.ndarray, y0: float, heights: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """(points (p, 2) as (x, z) mm, plane index (p,)): where the edges of a mesh (vertices (n, 3) mm,
    faces (k, 3)) meet the planes y = y0 + heights (mm, ascending), an edge lying in a plane by both
    its ends."""
    pairs = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1).astype(np.int64)
    code = np.unique(pairs[:, 0] * len(vertices) + pairs[:, 1])          # each edge once, in (a, b) order
    e = np.column_stack([code // len(vertices), code % len(vertices)])
    ya, yb = vertices[e[:, 0], 1] - y0, vertices[e[:, 1], 1] - y0
    first = np.searchsorted(heights, np.minimum(ya, yb), side="left")
    n = np.maximum(np.searchsorted(heights, np.maximum(ya, yb), side="right") - first, 0)
    edge = np.repeat(np.arange(len(e)), n)
    plane = np.repeat(first - np.concatenate([[0], np.cumsum(n)[:-1]]), n) + np.arange(int(n.sum()))
    da, db = ya[edge], yb[edge]
    span = np.where(db != da, db - da, 1.0)
    t = np.where(db != da, (heights[plane] - da) / span, 0.0)
    a, b = vertices[e[edge, 0]], vertices[e[edge, 1]]
    return (a + t[:, None] * (b - a))[:, [0, 2]], plane
