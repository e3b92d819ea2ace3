"""Planetary-gear duckbill planting mechanism (seed 000): parts, motion, checked pairs, metrics.

Machine frame: x forward, y up, z lateral; the sun gear is fixed at the origin A and
the carrier turns clockwise.  Arm k (1, 2) hangs from planet shaft B_k at carrier angle
-phase + 180 (k - 1) deg.  Sun, idler and planet are collinear on each side; the planet
has the sun's tooth count, so the arm translates (the planet's turn is computed from
the train, not assumed).  In each arm frame (origin B, x forward, y up) the cam turns
with the carrier, the push rod translates along y = 0, the back duckbill turns about
C by -theta1 and the front duckbill about D by +theta2 (``geomgen.kinematics.planter``).

Along z: the carrier plate, the gears, the arm plate, cam and push rod, the back and
the front duckbill plates, and the duckbill sheets, in which both arms work (the row
plane).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, replace
from functools import partial
from typing import Any

import numpy as np
import shapely

from geomgen.kinematics import planter as kin
from geomgen.kinematics.cam import CamCycle, CamProfile, lift, synthesise
from geomgen.mechanisms.assembly import Assembly, Poses, fixed
from geomgen.mechanisms import funnel_bracket as fb
from geomgen.mechanisms import planter_drive as drive
from geomgen.mechanisms import planter_joints as pj
from geomgen.mechanisms import planter_links as links
from geomgen.mechanisms.planter_pairs import APART_MARGIN, arm_discs, far_apart, planter_pairs
from geomgen.mechanisms.duckbill import FRONT_PLATE_R, beak_data, catch_metrics, funnel, funnel_part, jaw_parts, jaws
from geomgen.mechanisms.spring import part_materials, spring_design, spring_failures, with_spring
from geomgen.mechanisms import planter_loads
from geomgen.mechanisms.registry import Mechanism, Plot, register
from geomgen.mechanisms.traces import planter_traces
from geomgen.params.errors import GeometryError
from geomgen.params.planter import PlanterParams
from geomgen.parts.shape import translated
from geomgen.parts.solid import Part, cylinder_z, extrude_plate, part_from_manifold
from geomgen.profiles.contour import Circle, Contour, PlateProfile
from geomgen.profiles.gear import GearSpec, gear_outline, gear_specs, radii
from geomgen.profiles.gearpair import check_centre_distance, contact_ratio, mesh_rotation
from geomgen.profiles.shapes import polygon_contours

GEAR_COLOR = (0.62, 0.64, 0.68)
ARM_COLORS = ((0.20, 0.45, 0.80), (0.85, 0.45, 0.20))
CARRIER_COLOR = (0.90, 0.75, 0.30)
PLUG_COLOR = (0.45, 0.30, 0.15)


@dataclass(frozen=True)
class PlanterData:
    """What the planter's plots draw from.

    Attributes:
        paths: per spacing (mm), the absolute tip paths P and Q of arm 1 and its planting point
            (``_tip_paths``).
        cam: the synthesised cam.
        state: roller position s (mm), theta1, theta2 (rad), tips P, Q over a turn in 0.25 deg
            steps (``arm_state``).
    """

    paths: dict[float, dict[str, Any]]
    cam: CamProfile
    state: dict[str, np.ndarray]


def arm_geometry(p: PlanterParams) -> kin.ArmGeometry:
    """The opening linkage of the template (mm, rad)."""
    a = p.arm
    return kin.ArmGeometry(a.L1, a.L2, a.L3, a.L4, math.radians(a.alpha), math.radians(a.beta), a.C, a.D)


def cam_cycle(p: PlanterParams) -> CamCycle:
    """The push rod's lift law of the template."""
    c = p.cam
    try:
        return CamCycle(c.law, c.rise_start, c.rise, c.open_dwell, c.ret, c.stroke)
    except ValueError as exc:
        raise GeometryError(str(exc), key="cam.rise", allowed="rise + open_dwell + ret <= 360 deg") from None


def arm_state(p: PlanterParams, phase_deg: np.ndarray) -> dict[str, np.ndarray]:
    """Roller position s (mm), theta1, theta2 (rad), tips P and Q (n, 2) in the arm frame.

    Raises:
        GeometryError: the cam law drives the roller past the lever's reach (arccos domain).
    """
    g = arm_geometry(p)
    h, _, _ = lift(cam_cycle(p), phase_deg)
    s = g.s_closed + h
    lo, hi = g.s_range
    if s.max() > hi + 1e-9 or s.min() < lo - 1e-9:
        raise GeometryError(
            f"the cam stroke drives the roller to {s.max():.2f} mm from B, past the lever's reach "
            f"({lo:g} to {hi:g} mm): theta1 = arccos((xC - s - L1) / L2) has no solution",
            key="cam.stroke", allowed=f"<= {hi - g.s_closed:.3f} mm")
    t1 = kin.theta1(g, s)
    t2 = kin.theta2(g, t1)
    P, Q = kin.tips(g, t1, t2)
    return {"s": s, "theta1": t1, "theta2": t2, "P": P, "Q": Q}


def planet_turn_ratio(p: PlanterParams) -> float:
    """The planet's absolute turn per carrier turn through the idler: 1 - z_sun / z_planet."""
    gt = p.gear_train
    return 1.0 - gt.z_sun / gt.z_planet


def _hull(points: list[tuple[float, float]], r: float) -> shapely.Polygon:
    return shapely.MultiPoint(points).buffer(r, quad_segs=16).convex_hull if len(points) > 1 else \
        shapely.Point(points[0]).buffer(r, quad_segs=16)


def _band(a: tuple[float, float], b: tuple[float, float], width: float) -> shapely.Polygon:
    return shapely.LineString([a, b]).buffer(width / 2.0, cap_style="flat")


def _plate(name: str, poly: shapely.Geometry, holes: list[Circle], thickness: float, tol: float,
           color, kind: str, label: str) -> Part:
    outer, inner = polygon_contours(poly.simplify(tol / 2))
    return extrude_plate(name, PlateProfile(outer, holes=inner, circles=tuple(holes), label=label),
                         thickness, tol=tol, color=color, kind=kind)


def _shift_z(part: Part, dz: float) -> Part:
    v = part.vertices.copy()
    v[:, 2] += dz
    shape = None if part.shape is None else translated(part.shape, (0.0, 0.0, dz))
    return replace(part, vertices=v, shape=shape)


Z_CARRIER = (-7.0, -1.0)
"""Lateral extent of the carrier plate, mm (the gears start at z = 0)."""
Z_GAP = 1.0
"""Axial gap between the stacked gears, arm plate, cam, lever and front plate, mm."""
SHEET_GAP = 2.0
"""Axial gap between the front plate and the duckbill shells, mm."""
CARRIER_MARGIN = 6.0
"""The carrier bar reaches this far past the planets' tip circles, mm."""
ARM_HULL_R, LEVER_HULL_R, FRONT_HULL_R = 12.0, 7.0, FRONT_PLATE_R
"""Rounding of the arm plate, the back lever plate and the front plate about their points, mm."""
FRONT_REACH, SLOT_SLACK = 8.0, 0.5
"""The front plate reaches this far past the slot, which is this much longer each end than pin E travels, mm."""
ROD_W = 8.0
"""Width of the push rod, mm."""
MIN_CAM_BASE = 2.0
"""Least base radius of the cam under the roller, mm."""
STATE_STEP = 0.25
"""Phase step of the arm state over a turn (metrics, slot, plots), deg."""
ARM_PLATE_COLOR, ROD_COLOR, CAM_COLOR = (0.5, 0.5, 0.5), (0.3, 0.3, 0.3), (0.7, 0.7, 0.2)
BACK_COLOR, FRONT_COLOR = (0.2, 0.6, 0.6), (0.6, 0.3, 0.6)
FUNNEL_COLOR = (0.75, 0.75, 0.8)


@dataclass(frozen=True)
class Layers:
    """Lateral extent (z0, z1) of each layer of an arm and the train, mm."""

    car: tuple[float, float]
    gear: tuple[float, float]
    arm: tuple[float, float]
    cam: tuple[float, float]
    back: tuple[float, float]
    front: tuple[float, float]
    sheet: tuple[float, float]


def _layers(p: PlanterParams) -> Layers:
    gt, t = p.gear_train, p.duckbill.plate_thickness
    arm = (gt.b + Z_GAP, gt.b + Z_GAP + t)
    cam = (arm[1] + Z_GAP, arm[1] + Z_GAP + t)
    back = (cam[1] + Z_GAP, cam[1] + Z_GAP + t)
    front = (back[1] + Z_GAP, back[1] + Z_GAP + t)
    return Layers(Z_CARRIER, (0.0, gt.b), arm, cam, back, front,
                  (front[1] + SHEET_GAP, front[1] + SHEET_GAP + p.duckbill.width))


@dataclass(frozen=True)
class Layout:
    """How the planter's parts move (mm, deg).

    Attributes:
        Rd: carrier radius.  a1: sun-idler centre distance.  ratio: the planet's (and arm's)
            turn per carrier turn.  idler_ratio: the idler's.  mesh_sun, mesh_planet: each
            arm's idler and planet turn at phase 0 that mesh them.  C, D: the lever pivots in
            the arm frame.  layers: the z layers.  plugs: name -> (spacing, arm, planting
            info).  omega: carrier speed, rad/s.  spring: the spring's fixed pin (arm frame),
            its pin on the back lever (from C) and its length closed, mm.
    """

    Rd: float
    a1: float
    ratio: float
    idler_ratio: float
    mesh_sun: tuple[float, float]
    mesh_planet: tuple[float, float]
    C: tuple[float, float]
    D: tuple[float, float]
    layers: Layers
    plugs: dict[str, tuple[float, int, dict]]
    omega: float
    spring: tuple[tuple[float, float], tuple[float, float], float] | None = None


def _arm_poses(p: PlanterParams, lay: Layout, k: int, ph: np.ndarray, out: dict[str, Poses]) -> None:
    """Arm k's idler, planet, arm plate, cam, push rod and duckbills at the phases (n,) deg."""
    n = len(ph)
    z0 = lay.layers.gear[0]
    # arm 2 is arm 1 half a turn later: its cam, lever and jaws run 180 deg behind
    st = arm_state(p, ph - 180.0 * (k - 1))
    ang = np.radians(-ph + 180.0 * (k - 1))
    I = lay.a1 * np.column_stack([np.cos(ang), np.sin(ang)])
    out[f"idler_{k}"] = Poses(np.column_stack([I, np.full(n, z0)]), lay.mesh_sun[k - 1] - lay.idler_ratio * ph)
    B, arm_turn = _arm_frame(lay, k, ph)
    out[f"arm{k}/planet_gear"] = Poses(np.column_stack([B, np.full(n, z0)]), lay.mesh_planet[k - 1] + arm_turn)
    zero = np.zeros(n)
    out[f"arm{k}/arm_plate"] = Poses(np.column_stack([B, zero]), arm_turn)
    out[f"arm{k}/funnel"] = Poses(np.column_stack([B, zero]), arm_turn)          # as ``funnel_motion``
    out[f"arm{k}/funnel_bracket"] = out[f"arm{k}/funnel_bracket_screws"] = out[f"arm{k}/funnel"]
    if lay.spring is not None:
        # from the arm plate's pin to the back lever's, stretched as the jaws open
        (fx, fy), (lx, ly), closed = lay.spring
        c, s_ = np.cos(-st["theta1"]), np.sin(-st["theta1"])
        to = np.column_stack([lay.C[0] + c * lx - s_ * ly - fx, lay.C[1] + s_ * lx + c * ly - fy])
        out[f"arm{k}/spring"] = Poses(np.column_stack([B[:, 0] + fx, B[:, 1] + fy, zero]),
                                      np.degrees(np.arctan2(to[:, 1], to[:, 0])) + arm_turn,
                                      np.hypot(to[:, 0], to[:, 1]) / closed)
    out[f"arm{k}/cam"] = Poses(np.column_stack([B, zero]), -ph + 180.0 * (k - 1))
    # the cam shaft is pressed into the carrier; the bearing turns with the planet, the screws
    # and spacers with the arm plate
    out[f"arm{k}/cam_shaft"] = out[f"arm{k}/cam"]
    out[f"arm{k}/planet_bearing"] = out[f"arm{k}/planet_gear"]
    out[f"arm{k}/arm_screws"] = out[f"arm{k}/spacers"] = out[f"arm{k}/arm_plate"]
    out[f"arm{k}/pin_C"] = out[f"arm{k}/pin_D"] = out[f"arm{k}/guide_pins"] = out[f"arm{k}/arm_plate"]
    out[f"arm{k}/spring_pin_arm"] = out[f"arm{k}/arm_plate"]
    out[f"idler_shaft_{k}"] = Poses(np.column_stack([I, zero]), -ph)
    out[f"idler_bearing_{k}"] = out[f"idler_{k}"]
    out[f"arm{k}/push_rod"] = Poses(np.column_stack([B[:, 0] + st["s"], B[:, 1], zero]), arm_turn)
    cpos = np.column_stack([B[:, 0] + lay.C[0], B[:, 1] + lay.C[1], zero])
    dpos = np.column_stack([B[:, 0] + lay.D[0], B[:, 1] + lay.D[1], zero])
    back = -np.degrees(st["theta1"]) + arm_turn
    front = np.degrees(st["theta2"]) + arm_turn
    out[f"arm{k}/back_duckbill_plate"] = Poses(cpos, back)
    out[f"arm{k}/back_duckbill"] = Poses(cpos, back)
    out[f"arm{k}/pin_E"] = out[f"arm{k}/pin_F"] = out[f"arm{k}/spring_pin_lever"] = Poses(cpos, back)
    out[f"arm{k}/back_lug_screws"] = out[f"arm{k}/back_lug_spacers"] = Poses(cpos, back)
    out[f"arm{k}/front_lug_screws"] = out[f"arm{k}/front_lug_spacers"] = Poses(dpos, front)
    out[f"arm{k}/front_duckbill_plate"] = Poses(dpos, front)
    out[f"arm{k}/front_duckbill"] = Poses(dpos, front)


def _arm_frame(lay: Layout, k: int, ph: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Arm k's pivot B (n, 2) mm and turn (n,) deg at the phases (n,) deg: the arm turns as its
    planet does, (1 - z_sun / z_planet) of the carrier's turn."""
    ang = np.radians(-ph + 180.0 * (k - 1))
    return lay.Rd * np.column_stack([np.cos(ang), np.sin(ang)]), -lay.ratio * ph


def funnel_motion(lay: Layout, phase_deg: np.ndarray) -> dict[str, Poses]:
    """Arm 1's funnel's poses alone at the phases (n,) deg, as ``planter_motion`` places it: what
    the plug's catch follows, without every other part's."""
    ph = np.asarray(phase_deg, dtype=float)
    B, arm_turn = _arm_frame(lay, 1, ph)
    return {"arm1/funnel": Poses(np.column_stack([B, np.zeros(len(ph))]), arm_turn)}


def planter_motion(p: PlanterParams, lay: Layout, phase_deg: np.ndarray) -> dict[str, Poses]:
    """Every part's poses at the phases (n,) deg: the carrier turns clockwise with both arms,
    the planted plugs stand in the ground, which moves back past the machine."""
    ph = np.asarray(phase_deg, dtype=float)
    n = len(ph)
    out = {"sun_gear": fixed((0.0, 0.0, lay.layers.gear[0]), 0.0, n),
           "carrier_plate": Poses(np.tile([0.0, 0.0, lay.layers.car[0]], (n, 1)), -ph),
           "sun_shaft": fixed((0.0, 0.0, 0.0), 0.0, n), "carrier_bearing": Poses(np.zeros((n, 3)), -ph)}
    for k in (1, 2):
        _arm_poses(p, lay, k, ph, out)
    z_row = (lay.layers.sheet[0] + lay.layers.sheet[1]) / 2.0
    for name, (S, k, info) in lay.plugs.items():
        # fixed in the ground, which moves back past the machine at v; arm 2 plants one
        # spacing further on, half a turn later
        x = info["plant_x"] + S * (k - 1) - info["v"] * np.radians(ph) / lay.omega
        out[name] = Poses(np.column_stack([x, np.full(n, info["bottom_y"]), np.full(n, z_row)]), np.zeros(n))
    return out


def train_specs(p: PlanterParams) -> tuple[tuple[GearSpec, GearSpec, GearSpec], float, float]:
    """Sun, idler and planet, checked to close on Rd; and the two centre distances, mm."""
    gt = p.gear_train
    sun, idler, planet = gear_specs(gt, [(gt.z_sun, 0.0), (gt.z_idler, 0.0), (gt.z_planet, 0.0)])
    if gt.z_planet != gt.z_sun:
        raise GeometryError("the planet must have the sun's tooth count so that the arm stays level",
                            key="gear_train.z_planet", allowed=f"{gt.z_sun}")
    a1 = check_centre_distance(sun, idler, gt.m * (gt.z_sun + gt.z_idler) / 2, key="gear_train.z_idler",
                               what="sun and idler")
    a2 = check_centre_distance(idler, planet, gt.m * (gt.z_idler + gt.z_planet) / 2, key="gear_train.z_idler",
                               what="idler and planet")
    if abs(a1 + a2 - gt.Rd) > 1e-6:
        raise GeometryError(
            f"sun, idler and planet in line reach {a1 + a2:.4f} mm, not the carrier radius Rd = {gt.Rd:g} mm",
            key="gear_train.Rd",
            allowed=f"{a1 + a2:.4f} mm, or tooth counts with m (z_sun + 2 z_idler + z_planet) / 2 = Rd")
    return (sun, idler, planet), a1, a2


def _cam(p: PlanterParams, g: kin.ArmGeometry) -> tuple[CamProfile, list[str]]:
    """The cam synthesised for the template's law, and warnings on its pressure angle and undercut."""
    cam = synthesise(cam_cycle(p), g.s_closed, p.cam.roller_radius, direction=-1.0)
    warnings = []
    if cam.max_pressure_angle_deg > p.cam.max_pressure_angle:
        warnings.append(f"cam pressure angle reaches {cam.max_pressure_angle_deg:.1f} deg, above "
                        f"{p.cam.max_pressure_angle:g} deg")
    if cam.undercut:
        warnings.append("the cam's convex pitch radius drops below the roller radius: undercut")
    if g.s_closed - p.cam.roller_radius <= MIN_CAM_BASE:
        raise GeometryError(f"the roller does not fit: the cam's base radius would be under {MIN_CAM_BASE:g} mm",
                            key="cam.roller_radius", allowed=f"< {g.s_closed - MIN_CAM_BASE:.2f} mm")
    return cam, warnings


def _train_parts(p: PlanterParams, specs: tuple[GearSpec, GearSpec, GearSpec], lay: Layers,
                 plan: pj.Plan, carrier_holes: list[Circle]) -> list[Part]:
    """Sun, both idlers, both planets and the carrier bar through A and both B, with their
    bores, bearing seats and tapped holes (``planter_joints``; ``carrier_holes``: the carrier's,
    the sprocket's taps among them), and the train's shafts and bearings."""
    gt, tol = p.gear_train, p.output.tolerance
    gears = {}
    # each planet turns against its arm plate by its mesh angle: its tapped holes turn back by it
    _, turn = mesh_angles(p)
    keys = (("sun_gear", "sun_gear", specs[0], 0.0), ("idler", "idler", specs[1], 0.0),
            ("planet_1", "planet", specs[2], turn[0]), ("planet_2", "planet", specs[2], turn[1]))
    for key, kind, spec, t in keys:
        outline, _ = gear_outline(spec, tol)
        prof = PlateProfile(outline, circles=tuple(pj.gear_circles(plan, kind, turn_deg=t)),
                            label=f"{kind} m{gt.m:g} z{spec.z}")
        gears[key] = extrude_plate(key, prof, gt.b, tol=tol, color=GEAR_COLOR, kind="gear")
    car_poly = _hull([(-gt.Rd, 0.0), (gt.Rd, 0.0)], radii(specs[2]).ra + CARRIER_MARGIN)
    return [gears["sun_gear"], *(replace(gears["idler"], name=f"idler_{k}") for k in (1, 2)),
            *(replace(gears[f"planet_{k}"], name=f"arm{k}/planet_gear") for k in (1, 2)),
            _plate("carrier_plate", car_poly, carrier_holes, lay.car[1] - lay.car[0], tol, CARRIER_COLOR, "plate",
                   "carrier_plate"),
            *pj.train_hardware(plan, lay, tol)]


def _rel(pt, o) -> tuple[float, float]:
    return (pt[0] - o[0], pt[1] - o[1])


def _front_plate(p: PlanterParams, g: kin.ArmGeometry, state0: dict[str, np.ndarray], E0: tuple,
                 taps: list[Circle] | None = None, keep_r: float = math.inf) -> Part:
    """The front duckbill plate about D, with the slot pin E runs in over the cycle (and the
    tapped holes ``taps`` its shell's lug is screwed to); it reaches past the slot by at most
    ``FRONT_REACH``, and never further than ``keep_r`` from D (the back lug's spacers pass there)."""
    dk, tol, D = p.duckbill, p.output.tolerance, g.D
    pin_r = (dk.pin_diameter + dk.fit_clearance) / 2.0
    e_rel = kin.pin_E(g, state0["theta1"]) - np.asarray(D)
    r_e = np.hypot(e_rel[:, 0], e_rel[:, 1])
    u = np.asarray(_rel(E0, D)) / math.hypot(*_rel(E0, D))
    slot_a = tuple(u * (r_e.min() - SLOT_SLACK))
    slot_b = tuple(u * (r_e.max() + SLOT_SLACK))
    # the pin's travel grown by the bore's radius: a line buffered (a zero-width band would be empty)
    slot = shapely.LineString([slot_a, slot_b]).buffer(pin_r, quad_segs=16)
    reach = max(0.0, min(FRONT_REACH, keep_r - FRONT_HULL_R - r_e.max()))
    front_poly = _hull([(0.0, 0.0), tuple(u * (r_e.max() + reach))], FRONT_HULL_R).difference(slot)
    return _plate("front_plate", front_poly, [Circle(0.0, 0.0, pin_r), *(taps or [])], dk.plate_thickness, tol,
                  FRONT_COLOR, "plate", "front_duckbill_plate")


def pin_spans(p: PlanterParams, g: kin.ArmGeometry, z: Layers) -> dict[str, links.PinSpan]:
    """One arm's pins: C, D, E, F and the guide pins (``planter_links.pin_spans``)."""
    E0 = tuple(kin.pin_E(g, np.zeros(1))[0])
    return links.pin_spans(p.duckbill.pin_diameter, z, g.C, g.D, _rel(E0, g.C), links.F_from_C(g), pj.GUIDE_X)


def _arm_bodies(p: PlanterParams, g: kin.ArmGeometry, cam: CamProfile, state0: dict[str, np.ndarray],
                z: Layers, plan: pj.Plan, pins: dict[str, links.PinSpan], bp: fb.BracketPlan) -> dict[str, Part]:
    """One arm's parts in the arm frame, at their z layers, before they are named per arm
    (``pins``: ``pin_spans``; ``bp``: the funnel's bracket, screwed to the arm plate's ear)."""
    dk, tol, C, D = p.duckbill, p.output.tolerance, g.C, g.D
    pin_r = (dk.pin_diameter + dk.fit_clearance) / 2.0
    E0 = tuple(kin.pin_E(g, np.zeros(1))[0])
    F_C = pins["pin_F"].points[0]                 # pin F in the lever's frame (origin C)
    # the pivot pins C and D are pressed into the arm plate: their bores are the pins' own diameter
    press_r = dk.pin_diameter / 2.0
    hub = shapely.Point(0.0, 0.0).buffer(max(ARM_HULL_R, pj.arm_hub_radius(plan)), quad_segs=16)
    arm_plate = _plate("arm_plate", fb.ear(bp, shapely.union_all([hub, _hull([C, D], ARM_HULL_R)]).convex_hull),
                       [*pj.arm_plate_circles(plan), *fb.ear_taps(bp), Circle(*C, press_r, pj.ream(2 * press_r, "H7")),
                        Circle(*D, press_r, pj.ream(2 * press_r, "H7")),
                        *(Circle(x, 0.0, pj.GUIDE_D / 2.0, pj.ream(pj.GUIDE_D, "H7")) for x in pj.GUIDE_X)],
                       dk.plate_thickness, tol, ARM_PLATE_COLOR, "plate", "arm_plate")
    cam_outer = Contour(cam.working[::-1].copy() if _area(cam.working) < 0 else cam.working.copy(),
                        np.zeros(len(cam.working)))
    cam_bore = Circle(0.0, 0.0, plan.d / 2.0, pj.ream(plan.d, pj.PRESS))
    cam_part = extrude_plate("cam", PlateProfile(cam_outer, circles=(cam_bore,), label="cam"),
                             dk.plate_thickness, tol=tol, color=CAM_COLOR, kind="cam")
    head, end_slot = links.rod_end(g, dk.pin_diameter, dk.fit_clearance, g.s_closed, p.cam.stroke)
    rod_poly = shapely.union_all([_band((0.0, 0.0), (g.L1, 0.0), ROD_W), head,
                                  shapely.Point(0.0, 0.0).buffer(p.cam.roller_radius, quad_segs=32)]
                                 ).difference(pj.guide_slot(plan, g.s_closed, p.cam.stroke)).difference(end_slot)
    rod = _plate("push_rod", rod_poly, [], dk.plate_thickness, tol, ROD_COLOR, "plate", "push_rod")
    # back duckbill: lever plate C-F-E with a bore at C and a pin at E
    shells = jaws(p, g, z.sheet, plan.screw.tap_drill)
    back_plate = _plate("back_plate", _hull([(0.0, 0.0), F_C, _rel(E0, C)], LEVER_HULL_R),
                        [Circle(0.0, 0.0, pin_r), Circle(*_rel(E0, C), press_r, pj.ream(2 * press_r, "H7")),
                         Circle(*F_C, press_r, pj.ream(2 * press_r, "H7")),
                         *pj.lug_taps(plan, shells[0], C)],
                        dk.plate_thickness, tol,
                        BACK_COLOR, "plate", "back_duckbill_plate")
    return {
        "arm_plate": _shift_z(replace(arm_plate, kind="arm"), z.arm[0]),
        "cam": _shift_z(cam_part, z.cam[0]),
        "push_rod": _shift_z(rod, z.cam[0]),
        "back_duckbill_plate": _shift_z(back_plate, z.back[0]),
        # the pivot pins C and D, pressed into the arm plate, through both duckbill plates; pin E,
        # pressed into the back lever, drives the front plate's slot; the push rod's guide pins
        **links.pin_parts(pins, tol)[0],
        "front_duckbill_plate": _shift_z(_front_plate(p, g, state0, E0, pj.lug_taps(plan, shells[1], D),
                                                      pj.lug_keep_r(plan, shells[0], D)), z.front[0]),
        # the duckbills: sheet-metal shells that close into one hollow beak, and the funnel
        # above it that catches the plug (``duckbill``)
        **jaw_parts(p, g, shells, (BACK_COLOR, FRONT_COLOR)),
        "funnel": funnel_part(p, g, z.sheet, FUNNEL_COLOR),
        **fb.bracket_parts(bp, tol, FUNNEL_COLOR),
        **pj.arm_hardware(plan, z, tol),
        **pj.lug_hardware(plan, z, shells, (C, D), dk.thickness, tol),
    }


def _arm_parts(bodies: dict[str, Part]) -> dict[int, dict[str, Part]]:
    """Both arms' parts, named ``arm<k>/...``; the arm plate and the sheets take the arm's colour."""
    coloured = ("arm_plate", "back_duckbill", "front_duckbill")
    return {k: {key: replace(part, name=f"arm{k}/{key}", color=ARM_COLORS[k - 1] if key in coloured else part.color)
                for key, part in bodies.items()} for k in (1, 2)}


def _plugs(p: PlanterParams, paths: dict) -> tuple[list[Part], dict[str, tuple[float, int, dict]]]:
    """The planted plugs, one per spacing and arm, standing where the tips are lowest."""
    tol = p.output.tolerance
    plug = part_from_manifold("plug", cylinder_z(p.plug.diameter / 2.0, 0.0, p.plug.height, tol).rotate(
        (-90.0, 0.0, 0.0)), profile=None, thickness=0.0, color=PLUG_COLOR, kind="plug")
    parts, info = [], {}
    for S in p.operation.spacings:
        for k in (1, 2):
            name = f"plug_{S:g}/arm{k}"
            parts.append(replace(plug, name=name))
            info[name] = (S, k, paths[S])
    return parts, info


def _derived(p: PlanterParams, g: kin.ArmGeometry, specs: tuple[GearSpec, GearSpec, GearSpec], a1: float,
             a2: float, cam: CamProfile) -> dict[str, Any]:
    """Computed dimensions for report.json (units in the key names)."""
    gt, pw = p.gear_train, p.cam
    sun, idler, planet = specs
    Pc, Qc = (t[0] for t in kin.tips(g, np.zeros(1), np.zeros(1)))
    return {
        "front_duckbill_length_mm": g.L5,
        "beak": beak_data(p, g, _layers(p).sheet),
        "theta_o1_deg": math.degrees(g.theta_o1), "theta_o2_deg": math.degrees(g.theta_o2),
        "closed_tip_mm": list(map(float, Qc)),
        "closed_tip_gap_mm": float(np.hypot(*(Pc - Qc))),
        "roller_closed_mm": g.s_closed, "roller_reach_mm": list(g.s_range),
        "gear_train": {"sun_idler_mm": a1, "idler_planet_mm": a2, "carrier_radius_mm": gt.Rd,
                       "planet_turn_per_carrier_turn": planet_turn_ratio(p),
                       "contact_ratio_sun_idler": contact_ratio(sun, idler),
                       "contact_ratio_idler_planet": contact_ratio(idler, planet)},
        "cam": {"law": pw.law, "pitch_base_radius_mm": g.s_closed, "roller_radius_mm": pw.roller_radius,
                "max_pressure_angle_deg": cam.max_pressure_angle_deg,
                "pressure_angle_flagged": cam.max_pressure_angle_deg > pw.max_pressure_angle,
                "min_convex_working_radius_mm": cam.min_convex_working_radius, "undercut": cam.undercut},
        "joints_checked_not_swept": ["the seats of every joint (joint_checks)", "each arm's rod end on its cam",
                                     "the tension spring between its pins (it stretches)"],
    }


def mesh_angles(p: PlanterParams) -> tuple[tuple[float, float], tuple[float, float]]:
    """Each arm's idler and planet turn at phase 0 that mesh them (deg); the planet's is also its
    turn against its arm plate, which the screws between them follow."""
    gt = p.gear_train
    mesh_sun = tuple(math.degrees(mesh_rotation(gt.z_sun, 0.0, gt.z_idler, math.radians(180.0 * (k - 1))))
                     for k in (1, 2))
    mesh_planet = tuple(math.degrees(mesh_rotation(gt.z_idler, math.radians(mesh_sun[k - 1]), gt.z_planet,
                                                   math.radians(180.0 * (k - 1)))) for k in (1, 2))
    return (mesh_sun[0], mesh_sun[1]), (mesh_planet[0], mesh_planet[1])


def _layout(p: PlanterParams, g: kin.ArmGeometry, a1: float, plugs: dict, omega: float,
            spring: dict | None = None) -> Layout:
    gt = p.gear_train
    mesh_sun, mesh_planet = mesh_angles(p)
    return Layout(gt.Rd, a1, planet_turn_ratio(p), 1.0 + gt.z_sun / gt.z_idler, (mesh_sun[0], mesh_sun[1]),
                  (mesh_planet[0], mesh_planet[1]), g.C, g.D, _layers(p), plugs, omega,
                  None if spring is None else (tuple(spring["anchors_mm"]["arm_plate"]),
                                               tuple(spring["anchors_mm"]["back_lever_from_C"]),
                                               spring["installed_length_mm"]))


def build(p: PlanterParams) -> Assembly:
    """Build the planting mechanism.

    Raises:
        GeometryError: the gear train does not close on Rd, or the cam law leaves the
            arccos domain.
    """
    gt = p.gear_train
    g = arm_geometry(p)
    specs, a1, a2 = train_specs(p)
    state_phases = np.arange(0.0, 360.0, STATE_STEP)
    state0 = arm_state(p, state_phases)
    cam, warnings = _cam(p, g)
    layers = _layers(p)
    plan = pj.plan(p, carrier_t=layers.car[1] - layers.car[0], gear_b=gt.b, root_r=radii(specs[2]).rf,
                   cam_r=float(np.max(np.hypot(cam.working[:, 0], cam.working[:, 1]))),
                   lugs=tuple((p.duckbill.thickness + layers.sheet[0] - z[1], z[1] - z[0])
                              for z in (layers.back, layers.front)))
    car_holes = pj.carrier_circles(plan, gt.Rd, a1)
    dp = drive.drive_plan(p, layers.car, plan.d, plan.ring.s, car_holes, radii(specs[2]).ra + CARRIER_MARGIN)
    plan = replace(plan, bracket_z=dp.bracket_z)
    pins = pin_spans(p, g, layers)
    bp = fb.bracket_plan(p, funnel(p, g, layers.sheet), layers.arm[1], p.duckbill.plate_thickness)
    bodies = _arm_bodies(p, g, cam, state0, layers, plan, pins, bp)
    omega = 2.0 * math.pi * p.operation.plants_per_min / 60.0 / gt.n_arms
    spring = spring_design(p, g, bodies, part_materials(p.manufacturing, ("plate", "duckbill")),
                           cycle=cam_cycle(p), phases=state_phases, state=state0, cam_phase=cam.phase_deg,
                           pressure_deg=cam.pressure_angle_deg, omega=omega)
    bodies = with_spring(p, bodies, spring, layers)
    arm_parts = _arm_parts(bodies)
    paths = _tip_paths(p, g, list(p.operation.spacings), omega)
    plug_parts, plug_info = _plugs(p, paths)
    parts = [*_train_parts(p, specs, layers, plan, [*car_holes, *drive.carrier_taps(dp)]),
             *drive.drive_parts(dp, p.output.tolerance), *arm_parts[1].values(), *arm_parts[2].values(), *plug_parts]
    lay = _layout(p, g, a1, plug_info, omega, spring)
    motion = partial(drive.with_drive, partial(planter_motion, p, lay), dp)
    metrics, references = planter_metrics(p, g, paths, state0, omega)
    _add_catch(metrics, catch_metrics(p, g, layers.sheet, partial(funnel_motion, lay), omega))
    # the poses over a turn, once, for the spring's path and the arms' discs
    poses = motion(state_phases)
    gap, at = pj.spring_path_gap(arm_parts[1]["front_duckbill_plate"], poses, state_phases, spring)
    spring["front_plate_gap_mm"] = gap
    metrics["spring"] = spring
    failures = spring_failures(spring)
    if gap <= 0.0:
        failures.append(f"the tension spring, in the front duckbill plate's layer, runs into that plate at carrier "
                        f"phase {at:g} deg ({gap:.2f} mm)")
    warnings = [*warnings, *failures]
    far = far_apart(arm_discs(arm_parts[1], poses, state_phases, gt.Rd), gt.Rd)
    pairs = (*planter_pairs(plug_info, 360.0 / gt.z_sun, arm_parts, far), *drive.drive_pairs())
    derived = _derived(p, g, specs, a1, a2, cam)
    derived["drive"] = drive.drive_data(p, dp)
    derived["cross_arm_pairs_apart"] = {
        "count": len(far),
        "rule": f"not swept: a part of each arm whose discs about their arm's B (holding the part at every phase) "
                f"stay more than {APART_MARGIN:g} mm apart while the two B's are 2 Rd apart in every direction"}
    return Assembly("planter", tuple(parts), motion, pairs, derived, metrics, references,
                    tuple(warnings), 360.0, PlanterData(paths, cam, state0), tuple(failures),
                    (*pj.joints(plan, g, spring is not None, p.cam.roller_radius, pins), *drive.drive_joints(dp),
                     *fb.bracket_joints(bp, 1), *fb.bracket_joints(bp, 2)),
                    tuple(pj.shaft_stacks(plan, layers)))


def _add_catch(metrics: dict, rows: list[dict]) -> None:
    """``metrics.catch``, and goal 7 (the dropped plug lands in the funnel) beside the six."""
    if not rows:
        metrics["catch"] = "no [feeding] table: where a dropped plug lands is not checked"
        return
    metrics["catch"] = rows
    for row, c in zip(metrics["spacings"], rows):
        goal = {"met": bool(c["caught"]),
                "note": "inlet radius - plug radius - the plug's offset from the funnel's axis where it crosses "
                        "the inlet" if c["margin_mm"] is not None else "the plug never reaches the inlet's plane"}
        if c["margin_mm"] is not None:
            goal["value_mm"] = c["margin_mm"]
        row["goals"]["7_plug_lands_in_funnel"] = goal


def _area(xy: np.ndarray) -> float:
    return 0.5 * float(np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1]))


def _tip_paths(p: PlanterParams, g: kin.ArmGeometry, spacings: list[float], omega: float) -> dict:
    """Absolute P and Q paths of arm 1 over one turn for each spacing, and its planting point."""
    ph = np.arange(0.0, 360.0, 0.1)
    st = arm_state(p, ph)
    out = {}
    for S in spacings:
        v = kin.forward_speed(S, omega, p.gear_train.n_arms)
        t = np.radians(ph) / omega
        B = kin.carrier_point(p.gear_train.Rd, ph) + np.column_stack([v * t, np.zeros_like(t)])
        P, Q = B + st["P"], B + st["Q"]
        low = int(np.argmin(np.minimum(P[:, 1], Q[:, 1])))
        bottom = float(min(P[:, 1].min(), Q[:, 1].min()))
        out[S] = {"phase": ph, "P": P, "Q": Q, "v": v, "bottom_y": bottom,
                  "plant_phase": float(ph[low]), "plant_x": float((P[low, 0] + Q[low, 0]) / 2.0)}
    return out


def planter_metrics(p: PlanterParams, g: kin.ArmGeometry, paths: dict, st: dict, omega: float
                    ) -> tuple[dict, dict]:
    """Metrics of the planter per spacing with its design goals, and the paper's figures beside them.

    Returns:
        (metrics, references): as ``seedmeter_metrics`` and ``pickup_metrics``.
    """
    op, plug = p.operation, p.plug
    ph = np.arange(0.0, 360.0, 0.25)
    h, _, _ = lift(cam_cycle(p), ph)
    open_ = h >= p.cam.stroke - 1e-9
    bottom = int(np.argmin(np.abs(ph - 90.0)))
    P, Q = st["P"], st["Q"]
    level = float(np.max(np.abs(P[open_, 1] - Q[open_, 1]))) if open_.any() else float("nan")
    jaw = float(P[bottom, 0] - Q[bottom, 0])
    rows = []
    for S, info in paths.items():
        Pp, Qp = info["P"], info["Q"]
        lowest = min(Pp[:, 1].min(), Qp[:, 1].min())
        surface = lowest + op.depth
        xs = np.concatenate([kin.level_crossings(Pp, surface), kin.level_crossings(Qp, surface)])
        hole = float(xs.max() - xs.min()) if len(xs) >= 2 else float("nan")
        loop = kin.loop_height(Qp)
        height = float(max(Pp[:, 1].max(), Qp[:, 1].max()) - lowest)
        # goals 2 and 3: while below the plug's top after planting, the back tip stays behind
        # the plug and the front tip ahead of it
        after = info["phase"] > info["plant_phase"]
        top = info["bottom_y"] + plug.height
        x0, r = info["plant_x"], plug.diameter / 2.0     # the paths are in the ground frame
        below = after & (Qp[:, 1] < top)
        back_ok = bool(np.all(Qp[below, 0] <= x0 - r + 1e-9)) if below.any() else True
        below_p = after & (Pp[:, 1] < top)
        front_ok = bool(np.all(Pp[below_p, 0] >= x0 + r - 1e-9)) if below_p.any() else True
        rows.append({
            "spacing_mm": S,
            "lambda": kin.speed_ratio(p.gear_train.Rd, S, p.gear_train.n_arms),
            "forward_speed_mm_s": info["v"],
            "loop_height_mm": loop,
            "trajectory_height_mm": height,
            "hole_size_mm": hole,
            "tip_level_difference_open_mm": level,
            "jaw_opening_at_bottom_mm": jaw,
            "goals": {
                "1_loop_higher_than_plug": {"met": loop > plug.height, "value_mm": loop, "plug_height_mm": plug.height},
                "2_back_tip_clear_of_plug": {"met": back_ok},
                "3_front_tip_clear_of_plug": {"met": front_ok},
                "4_small_hole": {"met": bool(hole <= op.hole_size_max), "value_mm": hole,
                                 "limit_mm": op.hole_size_max},
                "5_trajectory_height": {"met": height > op.trajectory_height_min, "value_mm": height,
                                        "limit_mm": op.trajectory_height_min},
                "6_duckbills_longer_than_plug": {"met": bool(min(g.L4, g.L5) > plug.height),
                                                 "value_mm": min(g.L4, g.L5),
                                                 "note": "the two arms' duckbills: see interference"},
            },
        })
    metrics = {"spacings": rows, "plants_per_min": op.plants_per_min, "carrier_speed_rad_s": omega,
               "cycle_period_s": 2.0 * math.pi / omega,
               "rotation_convention": "carrier turns clockwise seen from +z; the paper's eq. 13 writes +sin"}
    references = {"spacings": {"published": [280, 310, 345], "source": "seed 000, Tab. 2"},
                  "trajectory_height_mm": {"published": "> 200", "source": "seed 000, goal (5)"}}
    return metrics, references


def finish_metrics(metrics: dict, results: list) -> dict:
    """Goal 6 also needs the sweep: the two arms' duckbills never touch each other.

    Returns:
        A copy of ``metrics`` with goal 6 completed (``metrics`` is left as it was).
    """
    clash = [r for r in results if r.collides and r.a.startswith("arm1/") and r.b.startswith("arm2/")
             and "duckbill" in r.a and "duckbill" in r.b]
    metrics = copy.deepcopy(metrics)
    for row in metrics["spacings"]:
        goal = row["goals"]["6_duckbills_longer_than_plug"]
        goal["arms_duckbills_clear"] = not clash
        goal["met"] = bool(goal["met"] and not clash)
        goal["note"] = "and the two arms' duckbills never touch (interference sweep)"
    return metrics


def unswept_metrics(metrics: dict) -> tuple[dict, list[str]]:
    """Goal 6 before the sweep: unknown until the sweep shows the two arms' duckbills clear.

    Returns:
        (a copy of ``metrics`` with goal 6's ``met`` and ``arms_duckbills_clear`` None and its
        ``note`` saying so, the key paths of those three).
    """
    metrics = copy.deepcopy(metrics)
    pending = []
    for i, row in enumerate(metrics["spacings"]):
        goal = row["goals"]["6_duckbills_longer_than_plug"]
        goal["met"] = goal["arms_duckbills_clear"] = None
        goal["note"] = "and the two arms' duckbills never touch: known after the interference check"
        pending += [f"spacings.{i}.goals.6_duckbills_longer_than_plug.{k}" for k in ("met", "arms_duckbills_clear",
                                                                                     "note")]
    return metrics, pending


def _after_sweep(assembly: Assembly, results: list) -> Assembly:
    return replace(assembly, metrics=finish_metrics(assembly.metrics, results))


def _plots(a: Assembly, p: PlanterParams, tol: float) -> list[Plot]:
    from geomgen.export.plots import plot_cam, plot_planter_paths
    return [("tip_paths.png", "Duckbill tip paths P and Q at each spacing (cf. seed 000, Fig. 10)",
             lambda path: plot_planter_paths(a, p, path)),
            ("cam.png", "Cam law, pressure angle and profile", lambda path: plot_cam(a, path))]


MECHANISM = register(Mechanism("planter", PlanterParams, build, _plots, _after_sweep, traces=planter_traces,
                               unswept=unswept_metrics, loads=planter_loads.load_model))
