"""Pneumatic-needle planetary seed meter (seed 002): parts, motion, checked pairs, metrics.

Machine frame: x forward, y up, z lateral; every part turns about z.  The sun is
fixed at the origin.  Planet i (1..N) starts at carrier angle -90 + (i - 1) 360 / N
deg (the paper's M1..M4 at -90, 0, 90, 180); the carrier turns clockwise, so at
phase p (deg) the planet is at psi = psi0 - p and its manifold's needles point at
2 psi + phi0 (see ``geomgen.kinematics.seedmeter``).

Along z, from the middle out: the 12 needle rows and the hopper between its end
plates; then on each side (``left/`` at -z, ``right/`` at +z) the carrier plate,
the gears, the partition (port) plate, all inside the planet shell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import partial
from typing import Any

import numpy as np

from geomgen.kinematics import seedmeter as kin
from geomgen.mechanisms import seedmeter_drive as drive
from geomgen.mechanisms import seedmeter_fixings as fixings
from geomgen.mechanisms import seedmeter_hopper_fixings as ends
from geomgen.mechanisms import seedmeter_housing as shells
from geomgen.mechanisms.seedmeter_joints import seedmeter_joints, seedmeter_shafts
from geomgen.mechanisms.seedmeter_suction import suction_goals, suction_metrics
from geomgen.mechanisms.seedmeter_metrics import seedmeter_metrics, speed_ratio_planet
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed
from geomgen.mechanisms import seedmeter_loads
from geomgen.mechanisms.registry import Mechanism, Plot, register
from geomgen.memo import memo
from geomgen.mechanisms.traces import seedmeter_traces
from geomgen.params.errors import GeometryError
from geomgen.params.seedmeter import SeedMeterParams
from geomgen.parts.manifold import needle_manifold_part
from geomgen.parts.shape import StockCut, prism_shape
from geomgen.parts.solid import Part, extrude_plate
from geomgen.profiles.contour import Circle, Contour, PlateProfile, circle_contour
from geomgen.profiles.gear import GearSpec, HalfTooth, gear_outline, gear_specs, min_teeth_without_undercut, radii
from geomgen.profiles.gearpair import (check_centre_distance, contact_ratio, measure_backlash,
                                       mesh_rotation, working_pressure_angle)
from geomgen.profiles.hopper import HopperSection, hopper_section
from geomgen.profiles.shapes import arc_slot, polygon_contours, strip_of_disc

SUN_COLOR = (0.62, 0.64, 0.68)
PLANET_COLOR = (0.20, 0.45, 0.80)
CARRIER_COLOR = (0.90, 0.55, 0.15)
MANIFOLD_COLOR = (0.25, 0.70, 0.35)
HOPPER_COLOR = (0.85, 0.80, 0.55)
HOUSING_COLOR = (0.50, 0.50, 0.55)
PORT_COLOR = (0.75, 0.35, 0.35)
SIDES = ("left", "right")


@dataclass(frozen=True)
class SeedMeterData:
    """What the seed meter's plots draw from.

    Attributes:
        hopper_section: the hopper's section (``geomgen.profiles.hopper``).
        planet_start_deg: each planet's carrier angle at phase 0, deg (one per manifold).
        planet_speed_ratio: the planet's absolute turn per carrier turn.
    """

    hopper_section: HopperSection
    planet_start_deg: tuple[float, ...]
    planet_speed_ratio: float


def planet_start_angles(p: SeedMeterParams) -> list[float]:
    """Carrier angle of each planet at phase 0, deg."""
    n = p.gear_train.N
    return [-90.0 + 360.0 * i / n for i in range(n)]


def needle_z(p: SeedMeterParams, manifold: int = 1) -> list[float]:
    """Lateral positions of the needle rows on manifold 1..N, mm, centred on z = 0;
    even-numbered manifolds are offset by ``needles.stagger``."""
    n, s = p.needles.rows, p.needles.row_spacing
    off = p.needles.stagger if manifold % 2 == 0 else 0.0
    return [(k - (n - 1) / 2.0) * s + off for k in range(n)]


def z_layout(p: SeedMeterParams) -> dict[str, tuple[float, float]]:
    """Lateral extent (z0, z1) of each right-hand part, mm; the left side mirrors it."""
    half = p.needles.rows * p.needles.row_spacing / 2.0
    h, cr, gt, ac = p.hopper, p.carrier, p.gear_train, p.air_chamber
    end = (half, half + h.wall)
    carrier = (end[1] + h.end_gap, end[1] + h.end_gap + cr.thickness)
    gears = (carrier[1] + cr.gap, carrier[1] + cr.gap + gt.b)
    port = (gears[1] + cr.gap, gears[1] + cr.gap + ac.plate_thickness)
    return {"hopper": (-half, half), "hopper_end_plate": end, "carrier_plate": carrier,
            "gears": gears, "port_plate": port, "manifold": (-(gears[1] + cr.gap / 2), gears[1] + cr.gap / 2),
            "housing": (carrier[0] - cr.gap, port[0])}


def _z_place(side: str, z: tuple[float, float]) -> float:
    """z of a part frame (plate from 0 to thickness) on ``side``."""
    return z[0] if side == "right" else -z[1]


def _check_layout(p: SeedMeterParams, sun: GearSpec, planet: GearSpec) -> None:
    gt, cr, nd = p.gear_train, p.carrier, p.needles
    rs, rp = radii(sun), radii(planet)
    n = gt.N
    spacing = 2.0 * gt.R1 * math.sin(math.pi / n) if n > 1 else math.inf
    if spacing <= 2.0 * rp.ra:
        raise GeometryError(
            f"{n} planets of tip diameter {2 * rp.ra:.2f} mm do not fit around the sun: "
            f"neighbouring centres are {spacing:.2f} mm apart",
            key="gear_train.N", allowed=f"at most {int(math.pi / math.asin(min(1.0, rp.ra / gt.R1)))}")
    for key, bore, rd in (("gear_train.sun_bore", gt.sun_bore, rs), ("gear_train.planet_bore", gt.planet_bore, rp)):
        if bore / 2.0 > rd.rf - gt.m:
            raise GeometryError(
                f"bore {bore:g} mm leaves less than one module of rim under the root circle "
                f"(root diameter {2 * rd.rf:.2f} mm)", key=key,
                allowed=f"<= {2 * (rd.rf - gt.m):.2f} mm")
    if p.housing.R2 <= gt.R1 + gt.m * gt.Z2 / 2.0:
        raise GeometryError("the planet shell must enclose the planets (eq. 22: R2 > R1 + m Z2 / 2)",
                            key="housing.R2", allowed=f"> {gt.R1 + gt.m * gt.Z2 / 2.0:g} mm")
    planet_r = (cr.planet_shaft_bore + cr.fit_clearance) / 2.0
    sun_r = (cr.sun_shaft_bore + cr.fit_clearance) / 2.0
    if gt.R1 + planet_r >= cr.outer_radius:
        raise GeometryError("planet shaft bores break through the carrier's rim",
                            key="carrier.outer_radius", allowed=f"> {gt.R1 + planet_r:.2f} mm")
    if sun_r + planet_r >= gt.R1:
        raise GeometryError("sun and planet shaft bores overlap in the carrier",
                            key="carrier.sun_shaft_bore", allowed=f"< {2 * (gt.R1 - planet_r):.2f} mm")
    if 2.0 * planet_r >= spacing:
        raise GeometryError("neighbouring planet shaft bores overlap in the carrier",
                            key="carrier.planet_shaft_bore", allowed=f"< {spacing:.2f} mm")
    if nd.L >= spacing:
        raise GeometryError(
            f"needles of {nd.L:g} mm reach the neighbouring manifold {spacing:.2f} mm away (eq. 24)",
            key="needles.L", allowed=f"< {spacing:.2f} mm")
    tube_out = p.manifold.d_inner + 2 * p.manifold.wall
    if tube_out > gt.planet_bore + 1e-9 or tube_out > cr.planet_shaft_bore + 1e-9:
        raise GeometryError(
            f"the manifold tube ({tube_out:g} mm outside) does not pass the planet and carrier bores",
            key="manifold.wall", allowed=f"d_inner + 2 wall <= {min(gt.planet_bore, cr.planet_shaft_bore):g} mm")
    if nd.d_bore + 2 * nd.wall >= tube_out:
        raise GeometryError("needles wider than the manifold tube", key="needles.d_bore",
                            allowed=f"d_bore + 2 wall < {tube_out:g} mm")
    if nd.D_x >= nd.d_bore:
        raise GeometryError("suction hole wider than the needle bore", key="needles.D_x",
                            allowed=f"< {nd.d_bore:g} mm")


def _port_plate(p: SeedMeterParams, screw_holes: tuple[Circle, ...], r_plate: float) -> PlateProfile:
    """Partition plate of radius ``r_plate`` (mm) closing the planet shell's end: the manifold ends
    pass over a 300 deg vacuum port and a 60 deg pressure port; ``screw_holes`` take the screws
    that hold the sun shaft's end and the plate on the shell's flange."""
    gt, ac = p.gear_train, p.air_chamber
    width = p.manifold.d_inner
    gap = (ac.partition_width / 2.0 + width / 2.0) / gt.R1
    rel = math.radians(ac.release_angle)
    pos = math.radians(ac.positive_sector)
    neg = math.radians(ac.negative_sector)
    if abs(ac.positive_sector + ac.negative_sector - 360.0) > 1e-6:
        raise GeometryError("the negative and positive sectors must make up 360 deg",
                            key="air_chamber.positive_sector", allowed=f"{360 - ac.negative_sector:g} deg")
    if pos <= 2 * gap:
        raise GeometryError("the positive sector is too narrow for its port", key="air_chamber.positive_sector")
    # clockwise carrier: after the release partition the manifolds move to smaller angles
    holes = (arc_slot(gt.R1, width, rel - pos + gap, rel - gap),
             arc_slot(gt.R1, width, rel + gap, rel + neg - gap))
    return PlateProfile(circle_contour(r_plate), holes=holes, circles=screw_holes, label="port_plate 300/60")


@dataclass(frozen=True)
class Layout:
    """Where the seed meter's parts sit and how they turn.

    Attributes:
        R1: carrier radius, mm.  phi0: needle angle to the planet's radius, deg.
        ratio: the planet's absolute turn per carrier turn.
        psi0: each planet's carrier angle at phase 0, deg.  mesh0: each planet gear's turn
            at phase 0 that meshes it with the sun, deg.
        z_of: lateral extent (z0, z1) of each right-hand part, mm (the left side mirrors it).
        hopper_z0: the hopper's first face, mm.
    """

    R1: float
    phi0: float
    ratio: float
    psi0: tuple[float, ...]
    mesh0: tuple[float, ...]
    z_of: dict[str, tuple[float, float]]
    hopper_z0: float


def seedmeter_motion(lay: Layout, phase_deg: np.ndarray) -> dict[str, Poses]:
    """Every part's poses at the phases (n,) deg: the carrier turns clockwise, the planets and
    their manifolds go round it, the sun, port plates, shells and hopper stay."""
    ph = np.asarray(phase_deg, dtype=float)
    n = len(ph)
    out: dict[str, Poses] = {}
    for i, a0 in enumerate(lay.psi0, start=1):
        psi = kin.carrier_angles(a0, ph)
        c = kin.planet_centres(lay.R1, psi)
        xyz = np.column_stack([c, np.zeros(n)])
        out[f"manifold_{i}"] = Poses(xyz, np.degrees(kin.needle_angles(psi, lay.phi0, lay.ratio)))
        for side in SIDES:
            zz = np.full(n, _z_place(side, lay.z_of["planet_gear"]))
            out[f"{side}/planet_gear_{i}"] = Poses(np.column_stack([c, zz]), lay.mesh0[i - 1] - lay.ratio * ph)
    for side in SIDES:
        for name in ("sun_gear", "port_plate", "housing", "hopper_end_plate"):
            out[f"{side}/{name}"] = fixed((0.0, 0.0, _z_place(side, lay.z_of[name])), 0.0, n)
        out[f"{side}/carrier_plate"] = Poses(
            np.tile([0.0, 0.0, _z_place(side, lay.z_of["carrier_plate"])], (n, 1)), -ph)
        out[f"{side}/sun_shaft"] = fixed((0.0, 0.0, 0.0), 0.0, n)
    out["hopper"] = fixed((0.0, 0.0, lay.hopper_z0), 0.0, n)
    return out


def train_gears(p: SeedMeterParams) -> tuple[GearSpec, GearSpec]:
    """Sun and planet, checked: the centre distance closes and the train fits the carrier."""
    gt = p.gear_train
    sun, planet = gear_specs(gt, [(gt.Z1, gt.x1), (gt.Z2, gt.x2)])
    check_centre_distance(sun, planet, gt.R1, key="gear_train.R1",
                          what=f"sun Z1 = {gt.Z1} and planet Z2 = {gt.Z2}")
    _check_layout(p, sun, planet)
    return sun, planet


def _hopper(p: SeedMeterParams, ratio: float) -> HopperSection:
    gt, nd, hp = p.gear_train, p.needles, p.hopper
    try:
        return hopper_section(R1=gt.R1, L=nd.L, needle_radius=nd.d_bore / 2 + nd.wall,
                              phi0_deg=nd.phi0, Dc=hp.Dc, Hc=hp.Hc, clearance=hp.clearance,
                              wall=hp.wall, tol=p.output.tolerance, ratio=ratio)
    except ValueError as exc:
        raise GeometryError(str(exc), key="hopper.Hc") from None


def _profiles(p: SeedMeterParams, sun_outline: Contour, planet_outline: Contour, section: HopperSection,
              psi0: list[float], end_holes: tuple[Circle, ...], channels: tuple[Circle, ...]
              ) -> dict[str, PlateProfile]:
    """The 2D profiles of the gears, carrier, hopper end plate (``end_holes``: its screws'), planet
    shell and hopper trough (``channels``: its screws' tapped channels)."""
    gt, cr, hp = p.gear_train, p.carrier, p.hopper
    trough_outer, trough_holes = polygon_contours(section.trough)
    return {
        "carrier_plate": PlateProfile(
            circle_contour(cr.outer_radius),
            circles=(Circle(0.0, 0.0, (cr.sun_shaft_bore + cr.fit_clearance) / 2.0),
                     *(Circle(gt.R1 * math.cos(math.radians(a)), gt.R1 * math.sin(math.radians(a)),
                              (cr.planet_shaft_bore + cr.fit_clearance) / 2.0) for a in psi0)),
            label="carrier_plate"),
        "sun_gear": PlateProfile(sun_outline, circles=(Circle(0.0, 0.0, gt.sun_bore / 2.0),),
                                 label=f"sun_gear m{gt.m:g} z{gt.Z1}"),
        "planet_gear": PlateProfile(planet_outline, circles=(Circle(0.0, 0.0, gt.planet_bore / 2.0),),
                                    label=f"planet_gear m{gt.m:g} z{gt.Z2}"),
        "hopper_end_plate": PlateProfile(strip_of_disc(hp.Dc / 2.0, section.bottom_y, section.top_y),
                                         circles=end_holes, label="hopper_end_plate"),
        "housing": PlateProfile(circle_contour(p.housing.R2),
                                circles=(Circle(0.0, 0.0, p.housing.R2 - p.housing.wall),), label="planet_shell"),
        "hopper": PlateProfile(trough_outer, holes=trough_holes, circles=channels, label="hopper"),
    }


def _plates(p: SeedMeterParams, prof: dict[str, PlateProfile], zl: dict[str, tuple[float, float]],
            port_holes: tuple[Circle, ...], port_r: float) -> dict[str, Part]:
    """Every part extruded from a profile, once (the sides and planets are copies)."""
    gt, cr, hp, tol = p.gear_train, p.carrier, p.hopper, p.output.tolerance
    hz = zl["housing"]
    housing = extrude_plate("housing", prof["housing"], hz[1] - hz[0], tol=tol, color=HOUSING_COLOR,
                            kind="shell", dxf=False)
    # the planet shell is cut from tube: no printer bed or sheet takes a ring of its size
    housing = replace(housing, shape=prism_shape(prof["housing"], hz[1] - hz[0], stock=StockCut(
        f"tube D{2 * p.housing.R2:g} x {p.housing.wall:g}", hz[1] - hz[0])))
    return {
        "sun_gear": extrude_plate("sun_gear", prof["sun_gear"], gt.b, tol=tol, color=SUN_COLOR, kind="gear"),
        "planet_gear": extrude_plate("planet_gear", prof["planet_gear"], gt.b, tol=tol, color=PLANET_COLOR,
                                     kind="gear"),
        "carrier_plate": extrude_plate("carrier_plate", prof["carrier_plate"], cr.thickness, tol=tol,
                                       color=CARRIER_COLOR, kind="plate"),
        "port_plate": extrude_plate("port_plate", _port_plate(p, port_holes, port_r), p.air_chamber.plate_thickness,
                                    tol=tol, color=PORT_COLOR, kind="plate"),
        "hopper_end_plate": extrude_plate("hopper_end_plate", prof["hopper_end_plate"], hp.wall, tol=tol,
                                          color=HOPPER_COLOR, kind="plate"),
        "housing": housing,
        "hopper": extrude_plate("hopper", prof["hopper"], zl["hopper"][1] - zl["hopper"][0], tol=tol,
                                color=HOPPER_COLOR, kind="hopper", dxf=False),
    }


def _manifolds(p: SeedMeterParams, zl: dict[str, tuple[float, float]]) -> dict[int, Part]:
    """The needle manifold of odd (1) and even (2) planets: the same unless the rows are staggered."""
    nd, mf, tol = p.needles, p.manifold, p.output.tolerance
    mz = zl["manifold"]
    if max(needle_z(p, 2)) + nd.d_bore / 2 + nd.wall > zl["hopper"][1]:
        raise GeometryError("staggered needle rows run past the hopper's end plates", key="needles.stagger",
                            allowed=f"<= {zl['hopper'][1] - nd.d_bore / 2 - nd.wall - max(needle_z(p, 1)):.1f} mm")
    out = {}
    for parity in (1, 2):
        dims: dict[str, Any] = dict(d_inner=mf.d_inner, wall=mf.wall, z0=mz[0], z1=mz[1],
                                    needle_z=needle_z(p, parity), L=nd.L, d_bore=nd.d_bore, needle_wall=nd.wall,
                                    cap=nd.cap, D_x=nd.D_x)
        try:
            out[parity] = _manifold_part(tol, **dims)
        except ValueError as exc:
            raise GeometryError(str(exc), key="needles.L") from None
        if not nd.stagger:
            out[2] = out[1]
            break
    return out


@memo(maxsize=8)
def _manifold_part(tol: float, **dims: Any) -> Part:
    """One needle manifold of ``dims`` (``needle_manifold``'s, mm) as a part with its exact shape.

    Raises:
        ValueError: the needles do not fit the manifold.
    """
    return needle_manifold_part(**dims, tol=tol, color=MANIFOLD_COLOR)


def _named_parts(n: int, plates: dict[str, Part], manifolds: dict[int, Part]) -> list[Part]:
    """Both sides' plates, the manifolds and the hopper, named, in their stable order."""
    parts: list[Part] = []
    for side in SIDES:
        parts.append(replace(plates["sun_gear"], name=f"{side}/sun_gear"))
        parts += [replace(plates["planet_gear"], name=f"{side}/planet_gear_{i}") for i in range(1, n + 1)]
        parts += [replace(plates[k], name=f"{side}/{k}")
                  for k in ("carrier_plate", "port_plate", "housing", "hopper_end_plate")]
    parts += [replace(manifolds[2 - i % 2], name=f"manifold_{i}") for i in range(1, n + 1)]
    parts.append(plates["hopper"])
    return parts


def _gear_data(sun: GearSpec, planet: GearSpec, halves: tuple[HalfTooth, HalfTooth]) -> dict[str, dict]:
    return {name: {"teeth": g.z, "module_mm": g.m, "profile_shift": g.x,
                   "pitch_diameter_mm": 2 * rd.r, "base_diameter_mm": 2 * rd.rb,
                   "tip_diameter_mm": 2 * rd.ra, "root_diameter_mm": 2 * rd.rf,
                   "tooth_thinning_mm": g.thinning, "undercut": ht.undercut,
                   "min_teeth_without_undercut": min_teeth_without_undercut(g)}
            for name, g, rd, ht in (("sun_gear", sun, radii(sun), halves[0]),
                                    ("planet_gear", planet, radii(planet), halves[1]))}


def _derived(p: SeedMeterParams, sun: GearSpec, planet: GearSpec, halves: tuple[HalfTooth, HalfTooth],
             section: HopperSection, zl: dict[str, tuple[float, float]], ratio: float) -> dict[str, Any]:
    """Computed dimensions for report.json (units in the key names)."""
    gt, nd, hp, mf = p.gear_train, p.needles, p.hopper, p.manifold
    r_out = mf.d_inner / 2.0 + mf.wall
    aw = working_pressure_angle(sun.alpha, sun.z, planet.z, sun.x, planet.x)
    return {
        "gears": _gear_data(sun, planet, halves),
        "sun_planet_mesh": {
            "centre_distance_mm": gt.R1,
            "working_pressure_angle_deg": math.degrees(aw),
            "contact_ratio": contact_ratio(sun, planet),
            "backlash_mm": gt.backlash,
            # what the sampled outlines give: chords lie inside the flanks, adding up to ~2 tol
            "backlash_of_sampled_profiles_mm": measure_backlash(sun, planet, gt.R1, p.output.tolerance),
            "planet_speed_ratio": ratio,
        },
        "hopper": {
            "overall_width_mm": (hp.Dc if section.bottom_y < 0.0 < section.top_y else
                                 2.0 * math.sqrt((hp.Dc / 2) ** 2 - min(section.bottom_y ** 2, section.top_y ** 2))),
            "overall_height_mm": section.top_y - section.bottom_y,
            "bottom_y_mm": section.bottom_y,
            "floor_y_mm": section.floor_y,
            "lowest_tip_y_mm": section.lowest_tip_y,
            "floor_clearance_mm": section.lowest_tip_y - section.floor_y,
            "manifold_ring_margin_mm": (gt.R1 - r_out) - hp.Dc / 2.0,
            "max_width_between_manifolds_mm": 4.0 * gt.m * gt.Z2 / 2.0,
            "length_mm": zl["hopper"][1] - zl["hopper"][0],
        },
        "carrier_radius_mm": gt.R1,
        "housing_margin_mm": p.housing.R2 - p.housing.wall - (gt.R1 + radii(planet).ra),
        "K": nd.L / gt.R1,
        "lateral_layout_mm": {k: list(v) for k, v in zl.items()},
    }


def _adjacent_needles(p: SeedMeterParams, ratio: float) -> tuple[dict[str, Any], list[str]]:
    """Whether neighbouring manifolds' needles point at each other (and where), with its warning."""
    gt, nd = p.gear_train, p.needles
    # adjacent manifolds' needles point at each other when the leading one is at psi*
    spacing = 2.0 * gt.R1 * math.sin(math.pi / gt.N)
    psi_star = (90.0 + 180.0 / gt.N - nd.phi0) / (ratio - 1.0)
    needle_d = nd.d_bore + 2 * nd.wall
    crossing = 2.0 * nd.L > spacing and nd.stagger < needle_d
    data = {"point_at_each_other_at_carrier_angle_deg": psi_star,
            "reach_sum_mm": 2.0 * nd.L, "manifold_spacing_mm": spacing,
            "rows_staggered_mm": nd.stagger, "cross": crossing}
    warnings = [] if not crossing else [
        f"needles in the same rows on neighbouring manifolds point at each other when the leading "
        f"manifold passes carrier angle {psi_star:g} deg: 2 L = {2 * nd.L:g} mm > {spacing:.1f} mm "
        f"between manifolds (eq. 24 checks a needle against the neighbouring tube only); "
        f"needles.stagger >= {needle_d:g} mm would let them pass between each other"]
    return data, warnings


def build(p: SeedMeterParams) -> Assembly:
    """Build the whole seed meter.

    Raises:
        GeometryError: the centre distance does not close, the planets, bores, needles or
            hopper do not fit.
    """
    gt, tol = p.gear_train, p.output.tolerance
    sun, planet = train_gears(p)
    zl = z_layout(p)
    ratio = speed_ratio_planet(p)
    sun_outline, sun_half = gear_outline(sun, tol)
    planet_outline, planet_half = gear_outline(planet, tol)
    warnings = [f"{label} gear: {g.z} teeth are undercut by the rack (fewer than "
                f"{min_teeth_without_undercut(g):.1f}); the root is cut as the rack would cut it"
                for label, g, ht in (("sun", sun, sun_half), ("planet", planet, planet_half)) if ht.undercut]
    section = _hopper(p, ratio)
    psi0 = planet_start_angles(p)
    fx = fixings.sun_fixing(p, zl)
    hx, hf = shells.housing_fixing(p, zl), ends.hopper_fixing(p, zl, section, fx)
    plates = _plates(p, _profiles(p, sun_outline, planet_outline, section, psi0, ends.end_plate_holes(hf),
                                  ends.trough_channels(hf)), zl,
                     (*fixings.port_plate_holes(fx), *shells.port_plate_holes(hx)), hx.port_r)
    shafts, stacks = seedmeter_shafts(p, zl, tol)
    shafts = [ends.tapped_inner_end(fixings.tapped_shaft(q, fx, sg, tol), hf, sg, tol)
              for q, sg in zip(shafts, (-1.0, 1.0))]
    dp = drive.drive_plan(p, zl)
    parts = [q if q.name != f"{dp.side}/carrier_plate" else drive.carrier_with_holes(q, dp, tol)
             for q in _named_parts(gt.N, plates, _manifolds(p, zl))]
    parts += [*shafts, *fixings.sun_screws(fx, tol), *drive.drive_parts(dp, tol), *shells.housing_parts(hx, tol),
              *ends.hopper_screws(hf, tol)]
    mesh0 = tuple(math.degrees(mesh_rotation(gt.Z1, 0.0, gt.Z2, math.radians(a))) for a in psi0)
    z_of = {"sun_gear": zl["gears"], "planet_gear": zl["gears"], "carrier_plate": zl["carrier_plate"],
            "port_plate": zl["port_plate"], "housing": zl["housing"], "hopper_end_plate": zl["hopper_end_plate"]}
    lay = Layout(gt.R1, p.needles.phi0, ratio, tuple(psi0), mesh0, z_of, zl["hopper"][0])
    derived = _derived(p, sun, planet, (sun_half, planet_half), section, zl, ratio)
    derived["adjacent_needles"], crossing = _adjacent_needles(p, ratio)
    derived["drive"] = drive.drive_data(p, dp)
    warnings += crossing
    metrics, refs = seedmeter_metrics(p, section)
    metrics["suction"], failures = suction_metrics(p, section, ratio, psi0[0])
    metrics["goals"] = suction_goals(metrics["suction"])
    refs["K"] = {"published": 1.2, "source": "seed 002, section 3.3"}
    refs["hopper.overall_width_mm"] = {"published": 130.0, "source": "seed 002, section 3.3 (Dc)"}
    return Assembly("seedmeter", tuple(parts), partial(_motion, lay, dp, hx),
                    (*_pairs(gt.N, 360.0 / gt.Z1), *drive.drive_pairs(dp, gt.N), *fixings.fixing_pairs(gt.N),
                     *shells.housing_pairs(gt.N, dp.side), *ends.hopper_pairs(gt.N, dp.side)),
                    derived, metrics, refs, tuple(warnings), 360.0, SeedMeterData(section, tuple(psi0), ratio),
                    tuple(failures),
                    joints=(*seedmeter_joints(p, gt.N), *fixings.fixing_joints(fx), *drive.drive_joints(dp),
                            *shells.housing_joints(hx), *ends.hopper_joints(hf)),
                    stacks=stacks)


def _motion(lay: Layout, dp: drive.DrivePlan, hx: shells.HousingFixing, phase_deg: np.ndarray) -> dict[str, Poses]:
    """Every part's poses: ``seedmeter_motion``, the sprocket's, which turns with the carrier, and
    the standing fixings'."""
    return {**seedmeter_motion(lay, phase_deg), **drive.drive_motion(dp, phase_deg),
            **fixings.fixing_motion(phase_deg), **shells.housing_motion(hx, phase_deg),
            **ends.hopper_motion(phase_deg)}


def _pairs(n: int, mesh_period_deg: float) -> tuple[PairSpec, ...]:
    pairs: list[PairSpec] = []
    ms = [f"manifold_{i}" for i in range(1, n + 1)]
    for i, a in enumerate(ms):
        for b in ms[i + 1:]:
            pairs.append(PairSpec(a, b))
        pairs.append(PairSpec(a, "hopper"))
        for side in SIDES:
            pairs += [PairSpec(a, f"{side}/hopper_end_plate"), PairSpec(a, f"{side}/port_plate"),
                      PairSpec(a, f"{side}/sun_gear"), PairSpec(a, f"{side}/housing"),
                      PairSpec(a, f"{side}/carrier_plate", "joint")]
    for side in SIDES:
        planets = [f"{side}/planet_gear_{i}" for i in range(1, n + 1)]
        for i, a in enumerate(planets):
            pairs.append(PairSpec(f"{side}/sun_gear", a, "mesh", mesh_period_deg))
            for b in planets[i + 1:]:
                pairs.append(PairSpec(a, b))
            pairs += [PairSpec(a, f"{side}/housing"), PairSpec(a, f"{side}/carrier_plate"),
                      PairSpec(a, f"{side}/port_plate")]
        pairs += [PairSpec(f"{side}/sun_gear", f"{side}/carrier_plate"),
                  PairSpec(f"{side}/carrier_plate", f"{side}/housing")]
        # the fixed sun shaft against what turns past it (its seats are the joint check's)
        pairs += [PairSpec(f"{side}/sun_shaft", q) for q in (*planets, *ms)]
    return tuple(pairs)


def _plots(a: Assembly, p: SeedMeterParams, tol: float) -> list[Plot]:
    from geomgen.export.plots import plot_gear_mesh, plot_seedmeter_paths, plot_suction
    return [("mesh.png", "Sun gear meshing planet 2",
             lambda path: plot_gear_mesh(a, "left/sun_gear", "left/planet_gear_2", path, tol=tol)),
            ("tip_path.png", "Needle-tip path and hopper (cf. seed 002, Fig. 11b)",
             lambda path: plot_seedmeter_paths(a, p, path)),
            ("suction.png", "Suction one seed needs against what the hole gives, from the seeds to release",
             lambda path: plot_suction(a.metrics["suction"], path))]


MECHANISM = register(Mechanism("seedmeter", SeedMeterParams, build, _plots, traces=seedmeter_traces,
                              loads=seedmeter_loads.load_model))
