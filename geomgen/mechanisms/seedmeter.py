"""Pneumatic-needle planetary seed meter (seed 002): gear train and carrier plate.

Machine frame: x forward, y up, z lateral; gears turn about z.  The sun is fixed
at the origin; planet i sits at carrier angle -90 + i * 360 / N degrees (the
paper's M1..M4 at -90, 0, 90 and 180), turned so that its teeth mesh the sun.
"""

from __future__ import annotations

import math
from dataclasses import replace

from geomgen.mechanisms.assembly import Assembly, Placement
from geomgen.params.errors import GeometryError
from geomgen.params.seedmeter import SeedMeterParams
from geomgen.parts.solid import extrude_plate
from geomgen.profiles.contour import Circle, PlateProfile, circle_contour
from geomgen.profiles.gear import GearSpec, gear_outline, min_teeth_without_undercut, radii
from geomgen.profiles.gearpair import (check_centre_distance, contact_ratio, measure_backlash,
                                       mesh_rotation, working_pressure_angle)

SUN_COLOR = (0.62, 0.64, 0.68)
PLANET_COLOR = (0.20, 0.45, 0.80)
CARRIER_COLOR = (0.90, 0.55, 0.15)


def gear_specs(p: SeedMeterParams) -> tuple[GearSpec, GearSpec]:
    """Sun and planet gear specs; each gear is thinned by half the mesh backlash."""
    gt = p.gear_train
    common = dict(m=gt.m, alpha=math.radians(gt.alpha), ha=gt.ha, hf=gt.hf, rho_f=gt.rho_f,
                  thinning=gt.backlash / 2.0)
    return GearSpec(z=gt.Z1, x=gt.x1, **common), GearSpec(z=gt.Z2, x=gt.x2, **common)


def planet_angles(p: SeedMeterParams) -> list[float]:
    """Carrier angle of each planet at phase 0, rad."""
    n = p.gear_train.N
    return [math.radians(-90.0 + 360.0 * i / n) for i in range(n)]


def _check_layout(p: SeedMeterParams, sun: GearSpec, planet: GearSpec) -> None:
    gt, cr = p.gear_train, p.carrier
    rs, rp = radii(sun), radii(planet)
    n = gt.N
    if n > 1 and 2.0 * gt.R1 * math.sin(math.pi / n) <= 2.0 * rp.ra:
        raise GeometryError(
            f"{n} planets of tip diameter {2 * rp.ra:.2f} mm do not fit around the sun: "
            f"neighbouring centres are {2 * gt.R1 * math.sin(math.pi / n):.2f} mm apart",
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
    if n > 1 and 2.0 * planet_r >= 2.0 * gt.R1 * math.sin(math.pi / n):
        raise GeometryError("neighbouring planet shaft bores overlap in the carrier",
                            key="carrier.planet_shaft_bore",
                            allowed=f"< {2 * gt.R1 * math.sin(math.pi / n):.2f} mm")


def build(p: SeedMeterParams) -> Assembly:
    """Build the seed meter's gear train and carrier plate.

    Raises:
        GeometryError: the centre distance does not close, the planets or bores do not fit.
    """
    gt, cr = p.gear_train, p.carrier
    tol = p.output.tolerance
    sun, planet = gear_specs(p)
    check_centre_distance(sun, planet, gt.R1, key="gear_train.R1",
                          what=f"sun Z1 = {gt.Z1} and planet Z2 = {gt.Z2}")
    _check_layout(p, sun, planet)
    warnings = []
    sun_outline, sun_half = gear_outline(sun, tol)
    planet_outline, planet_half = gear_outline(planet, tol)
    for label, g, ht in (("sun", sun, sun_half), ("planet", planet, planet_half)):
        if ht.undercut:
            warnings.append(f"{label} gear: {g.z} teeth are undercut by the rack (fewer than "
                            f"{min_teeth_without_undercut(g):.1f}); the root is cut as the rack would cut it")

    sun_prof = PlateProfile(sun_outline, circles=(Circle(0.0, 0.0, gt.sun_bore / 2.0),),
                            label=f"sun_gear m{gt.m:g} z{gt.Z1}")
    planet_prof = PlateProfile(planet_outline, circles=(Circle(0.0, 0.0, gt.planet_bore / 2.0),),
                               label=f"planet_gear m{gt.m:g} z{gt.Z2}")
    angles = planet_angles(p)
    carrier_holes = [Circle(0.0, 0.0, (cr.sun_shaft_bore + cr.fit_clearance) / 2.0)]
    carrier_holes += [Circle(gt.R1 * math.cos(a), gt.R1 * math.sin(a),
                             (cr.planet_shaft_bore + cr.fit_clearance) / 2.0) for a in angles]
    carrier_prof = PlateProfile(circle_contour(cr.outer_radius), circles=tuple(carrier_holes),
                                label="carrier_plate")

    parts = [extrude_plate("sun_gear", sun_prof, gt.b, tol=tol, color=SUN_COLOR, kind="gear")]
    placements = {"sun_gear": Placement((0.0, 0.0, 0.0), 0.0)}
    planet_part = extrude_plate("planet_gear_1", planet_prof, gt.b, tol=tol, color=PLANET_COLOR, kind="gear")
    for i, a in enumerate(angles, start=1):
        name = f"planet_gear_{i}"
        parts.append(planet_part if i == 1 else replace(planet_part, name=name))
        turn = math.degrees(mesh_rotation(gt.Z1, 0.0, gt.Z2, a))
        placements[name] = Placement((gt.R1 * math.cos(a), gt.R1 * math.sin(a), 0.0), turn)
    parts.append(extrude_plate("carrier_plate", carrier_prof, cr.thickness, tol=tol,
                               color=CARRIER_COLOR, kind="plate"))
    placements["carrier_plate"] = Placement((0.0, 0.0, gt.b + cr.gap), 0.0)

    rs, rp = radii(sun), radii(planet)
    aw = working_pressure_angle(sun.alpha, sun.z, planet.z, sun.x, planet.x)
    derived = {
        "gears": {
            name: {"teeth": g.z, "module_mm": g.m, "profile_shift": g.x,
                   "pitch_diameter_mm": 2 * rd.r, "base_diameter_mm": 2 * rd.rb,
                   "tip_diameter_mm": 2 * rd.ra, "root_diameter_mm": 2 * rd.rf,
                   "tooth_thinning_mm": g.thinning, "undercut": ht.undercut,
                   "min_teeth_without_undercut": min_teeth_without_undercut(g)}
            for name, g, rd, ht in (("sun_gear", sun, rs, sun_half), ("planet_gear", planet, rp, planet_half))
        },
        "sun_planet_mesh": {
            "centre_distance_mm": gt.R1,
            "working_pressure_angle_deg": math.degrees(aw),
            "contact_ratio": contact_ratio(sun, planet),
            "backlash_mm": gt.backlash,
            # what the sampled outlines give: chords lie inside the flanks, adding up to ~2 tol
            "backlash_of_sampled_profiles_mm": measure_backlash(sun, planet, gt.R1, tol),
            "planet_speed_ratio": 1.0 + gt.Z1 / gt.Z2,
        },
        "carrier_radius_mm": gt.R1,
        "housing_margin_mm": p.housing.R2 - (gt.R1 + rp.ra),
        "K": p.needles.L / gt.R1,
    }
    references = {"K": {"published": 1.2, "source": "seed 002, section 3.3"}}
    return Assembly("seedmeter", tuple(parts), placements, derived, references, tuple(warnings))

