"""The seed meter's hopper on its end plates, and the end plates on the sun shafts.

The hopper lies inside the ring the manifold tubes sweep, so no member of the machine's frame can
reach it across that ring: it is carried at its ends by the fixed sun shafts, which run through
the carriers' bores to the hopper's end plates.  Each end plate is held on its sun shaft's inner
end by screws (ISO 4762) through its clearance holes (ISO 273 medium), heads on its inner face in
the hopper's end, into tapped holes in the shaft's end; and the hopper's trough is held on each
end plate by screws through the plate's clearance holes into channels of the tap drill's diameter
printed along the trough's walls where they are thick enough, tapped at both ends (the trough stays
one extruded section), heads on the plate's outer face inside the manifolds' ring.

Machine frame, mm; the end plates, the hopper, the shafts and these screws stand still.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from geomgen.joints import hardware
from geomgen.joints.model import Joint, Seat
from geomgen.joints.select import pick_screw
from geomgen.joints.tables import Screw
from geomgen.mechanisms.assembly import PairSpec, Poses, fixed
from geomgen.mechanisms.seedmeter_fixings import SunFixing
from geomgen.params.errors import GeometryError
from geomgen.parts.solid import Part
from geomgen.profiles.contour import Circle

WEB = 1.5
"""Least printed material round a tapped hole in the trough's end, mm."""
RING_ROOM = 2.0
"""Least radial gap between a trough screw's head and the manifold tubes' ring, mm."""
SHAFT_TURN = 60.0
"""The end plate's screws in the shaft's inner end are turned this far from those in its outer end, deg."""
SIDES = ("left", "right")


@dataclass(frozen=True)
class HopperFixing:
    """The end plates' screws (machine frame, mm).

    Attributes:
        trough_screw, trough_length, why_trough: the screws into the trough, their length, why.
        trough_points: their centres (x, y), two on each of the trough's side walls.
        trough_depth: the thread tapped in each end of the trough's channels.
        shaft_screw, shaft_length, why_shaft: the screws into the sun shaft's inner end.
        shaft_points: their centres.  shaft_depth: their tapped holes' depth.
        plate_z: the right end plate's (inner, outer) faces; the left mirrors them.
    """

    trough_screw: Screw
    trough_length: float
    why_trough: str
    trough_points: tuple[tuple[float, float], ...]
    trough_depth: float
    shaft_screw: Screw
    shaft_length: float
    why_shaft: str
    shaft_points: tuple[tuple[float, float], ...]
    shaft_depth: float
    plate_z: tuple[float, float]


def _room(trough: shapely.Polygon, end_plate: shapely.Polygon, ring_r: float, s: Screw) -> shapely.Geometry:
    """Where a screw ``s`` of the trough may stand (x >= 0): its tapped hole WEB inside the trough's
    wall, its head on the end plate and RING_ROOM inside the manifold tubes' ring."""
    head = s.dk / 2.0
    room = trough.buffer(-(s.tap_drill / 2.0 + WEB), quad_segs=32).intersection(end_plate.buffer(-head, quad_segs=32))
    room = room.intersection(shapely.Point(0.0, 0.0).buffer(ring_r - RING_ROOM - head, quad_segs=128))
    return room.intersection(shapely.box(0.0, -1e4, 1e4, 1e4))


def _trough_points(room: shapely.Geometry, s: Screw) -> tuple[tuple[float, float], ...] | None:
    """Two screws on each side wall: the highest and the lowest point of the room on x >= 0, and
    their mirrors; None where the room is empty or the two heads would touch."""
    if room.is_empty:
        return None
    polys = [room] if room.geom_type == "Polygon" else list(getattr(room, "geoms", []))
    xy = np.vstack([np.asarray(p.exterior.coords) for p in polys if p.geom_type == "Polygon"])
    top, low = xy[int(np.argmax(xy[:, 1]))], xy[int(np.argmin(xy[:, 1]))]
    if math.hypot(*(top - low)) < s.dk + 1.0:
        return None
    pts = [(round(float(x), 3), round(float(y), 3)) for x, y in (top, low)]
    return tuple(pts + [(-x, y) for x, y in pts])


def hopper_fixing(p, zl: dict[str, tuple[float, float]], section, sun: SunFixing) -> HopperFixing:
    """Choose the end plates' screws: into the trough ``[hardware] screw``, else M4 or the next
    smaller that fits its walls; into the sun shaft the sun shafts' own thread.

    Raises:
        GeometryError: no thread fits the trough's walls, or the shaft's holes would meet.
    """
    t = p.hopper.wall
    ring_r = p.gear_train.R1 - p.manifold.d_inner / 2.0 - p.manifold.wall

    rooms: dict[str, shapely.Geometry] = {}

    def room(q: Screw) -> shapely.Geometry:                 # the chosen screw's is asked for twice
        if q.thread not in rooms:
            rooms[q.thread] = _room(section.trough, section.end_plate, ring_r, q)
        return rooms[q.thread]

    def misfit(q: Screw) -> str | None:
        if _trough_points(room(q), q) is None:
            return (f"the trough's walls leave no room for two tapped holes with {WEB:g} mm round them and heads "
                    f"{RING_ROOM:g} mm inside the manifolds' ring")
        return None
    try:
        st, why_t = pick_screw(p.hardware.screw, misfit, preferred="M4", what="the hopper's end plate screws")
    except ValueError as exc:
        raise GeometryError(str(exc), key="hardware.screw", allowed="a smaller thread, or leave it out") from None
    pts = _trough_points(room(st), st)
    assert pts is not None
    lt = hardware.screw_length(st, t, tapped=True)
    ss = sun.screw
    ls = hardware.screw_length(ss, t, tapped=True)
    end = zl["hopper_end_plate"]
    shaft_len = zl["port_plate"][0] - end[1]
    depth_s = ls - t + 2.0
    if depth_s + sun.depth > shaft_len - 1e-9:
        raise GeometryError(f"the sun shafts' tapped holes at both ends ({depth_s:g} and {sun.depth:g} mm) meet in "
                            f"the {shaft_len:g} mm shaft", key="hopper.end_gap", allowed="a longer gap")
    shaft_pts = tuple(hardware.bolt_circle(sun.bolt_r, tuple(SHAFT_TURN + a for a in (0.0, 120.0, 240.0))))
    why_t = (f"{why_t}; {lt:g} mm, the shortest ISO 4762 length through the {t:g} mm end plate with 1.5 d of thread "
             f"in the printed trough; where its walls are thickest, heads {RING_ROOM:g} mm or more inside the "
             f"manifolds' ring")
    why_s = (f"the sun shafts' thread ({ss.thread}); {ls:g} mm, the shortest ISO 4762 length through the {t:g} mm "
             f"end plate with 1.5 d of thread in the shaft's inner end, turned {SHAFT_TURN:g} deg from its outer "
             f"end's holes")
    return HopperFixing(st, lt, why_t, pts, lt - t + 2.0, ss, ls, why_s, shaft_pts, depth_s, end)


def end_plate_holes(fx: HopperFixing) -> tuple[Circle, ...]:
    """The end plate's clearance holes (ISO 273 medium): to the trough and to the sun shaft."""
    return (*(Circle(x, y, fx.trough_screw.hole_medium / 2.0) for x, y in fx.trough_points),
            *(Circle(x, y, fx.shaft_screw.hole_medium / 2.0) for x, y in fx.shaft_points))


def trough_channels(fx: HopperFixing) -> tuple[Circle, ...]:
    """The channels of the tap drill's diameter printed along the trough's walls, tapped at both ends."""
    s = fx.trough_screw
    return tuple(Circle(x, y, s.tap_drill / 2.0) for x, y in fx.trough_points)


def tapped_inner_end(shaft: Part, fx: HopperFixing, sign: float, tol: float) -> Part:
    """The sun shaft with the end plate's tapped holes in its inner end as well."""
    face = sign * fx.plate_z[1]
    z0, z1 = sorted((face - sign * 1.0, face + sign * fx.shaft_depth))
    s = fx.shaft_screw
    return hardware.tapped(shaft, s, fx.shaft_points, z0, z1,
                           f"{len(fx.shaft_points)} x tap {s.thread}, {fx.shaft_depth:g} deep, in the hopper end "
                           f"plate's end, turned {SHAFT_TURN:g} deg", tol=tol)


def hopper_screws(fx: HopperFixing, tol: float) -> list[Part]:
    """Each side's ``<side>/end_plate_screws`` (into the trough, heads on the end plate's outer
    face) and ``<side>/end_plate_shaft_screws`` (into the sun shaft, heads on its inner face)."""
    out = []
    for side, sign in (("left", -1.0), ("right", 1.0)):
        out += [hardware.screws(f"{side}/end_plate_screws", fx.trough_screw, fx.trough_length,
                                list(fx.trough_points), sign * fx.plate_z[1], tol=tol, up=sign > 0,
                                grip=fx.plate_z[1] - fx.plate_z[0]),
                hardware.screws(f"{side}/end_plate_shaft_screws", fx.shaft_screw, fx.shaft_length,
                                list(fx.shaft_points), sign * fx.plate_z[0], tol=tol, up=sign < 0,
                                grip=fx.plate_z[1] - fx.plate_z[0])]
    return out


def hopper_motion(phase_deg: np.ndarray) -> dict[str, Poses]:
    """The end plates' screws stand still."""
    n = len(np.asarray(phase_deg))
    return {f"{side}/{hw}": fixed((0.0, 0.0, 0.0), 0.0, n) for side in SIDES
            for hw in ("end_plate_screws", "end_plate_shaft_screws")}


def hopper_pairs(n: int, drive_side: str) -> list[PairSpec]:
    """The end plates' screws against what turns past them: the manifolds and the carriers and,
    on its side, the sprocket and its screws; the sun shafts against the sprocket."""
    out = []
    for side in SIDES:
        movers = [*(f"manifold_{i}" for i in range(1, n + 1)), f"{side}/carrier_plate"]
        if side == drive_side:
            movers += [f"{side}/sprocket", f"{side}/sprocket_screws", f"{side}/sprocket_spacers"]
            out.append(PairSpec(f"{side}/sun_shaft", f"{side}/sprocket"))
        out += [PairSpec(f"{side}/{hw}", q) for hw in ("end_plate_screws", "end_plate_shaft_screws") for q in movers]
    return out


def hopper_joints(fx: HopperFixing) -> list[Joint]:
    """Each side's end plate on its sun shaft, the hopper on the end plate, and their screws."""
    st, ss = fx.trough_screw, fx.shaft_screw
    gt, gs = (st.hole_medium - st.d) / 2.0, (ss.hole_medium - ss.d) / 2.0
    out = []
    for side in SIDES:
        s = f"{side}/"
        out += [Joint(f"{side} hopper end plate on the sun shaft", (s + "hopper_end_plate", s + "sun_shaft"), "fixed",
                      f"{len(fx.shaft_points)} x ISO 4762 {ss.thread}x{fx.shaft_length:g} through the end plate "
                      f"(ISO 273 medium {ss.hole_medium:g}) into tapped holes in the shaft's inner end "
                      f"(tap drill {ss.tap_drill:g})", None, ss.hole_medium, ss.d, (2000.0 * gs, 2000.0 * gs),
                      fx.why_shaft, tuple(Seat(s + "end_plate_shaft_screws", pt, ss.d / 2.0, s + "hopper_end_plate",
                                               gs) for pt in fx.shaft_points)),
                Joint(f"{side} hopper end plate shaft screws", (s + "end_plate_shaft_screws", s + "hopper_end_plate"),
                      "fixed", f"ISO 4762 {ss.thread}x{fx.shaft_length:g}",
                      why="they carry the hopper on the sun shaft"),
                Joint(f"{side} hopper end plate", (s + "hopper_end_plate", "hopper"), "fixed",
                      f"{len(fx.trough_points)} x ISO 4762 {st.thread}x{fx.trough_length:g} through the end plate "
                      f"(ISO 273 medium {st.hole_medium:g}) into the trough's printed channels (tap drill "
                      f"{st.tap_drill:g}), tapped {fx.trough_depth:g} deep at each end", None, st.hole_medium, st.d,
                      (2000.0 * gt, 2000.0 * gt), fx.why_trough,
                      tuple(Seat(s + "end_plate_screws", pt, st.d / 2.0, s + "hopper_end_plate", gt)
                            for pt in fx.trough_points)),
                Joint(f"{side} hopper end plate screws", (s + "end_plate_screws", s + "hopper_end_plate"), "fixed",
                      f"ISO 4762 {st.thread}x{fx.trough_length:g}", why="they close the hopper's end and carry it")]
    return out
