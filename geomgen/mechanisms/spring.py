"""The planter's tension spring: sized so that the push rod's roller stays on the cam.

The spring runs from a pin on the arm plate to a pin on the back lever (between C and F),
so that opening the jaws stretches it: through the lever and the rod it presses the roller
onto the cam and closes the jaws.  The follower train's masses and moments of inertia come
from the parts' meshes and their materials' densities, its accelerations from the cam law
(``kinematics.follower``).  Unless the template gives a spring (``[spring]``), the lightest
standard wire (index D / d = 8) is chosen whose spring holds the roller on with a safety
factor on the force the motion needs, within the allowable shear stress.

Wire and stresses (EN 13906-2, cylindrical helical extension springs; EN 10270-1, patented
cold-drawn spring steel wire, grade SH): G = 81 500 MPa; allowable shear 0.45 Rm; the
initial tension made by coiling, 60 MPa of shear (the low end of what is made at C = 8).
"""

from __future__ import annotations

import math

import numpy as np

from geomgen.kinematics import follower
from geomgen.kinematics.cam import CamCycle, lift
from geomgen.kinematics import planter as kin
from geomgen.params.errors import ParamError
from geomgen.params.planter import PlanterParams
from geomgen.parts.inertia import mesh_props
from geomgen.parts.solid import Part
from geomgen.strength import materials as materials_table

SHEAR_MODULUS_MPA = 81_500.0
"""G of spring steel wire, MPa (EN 13906-2)."""
WIRE_RM_MPA = {0.5: 2480.0, 0.6: 2420.0, 0.7: 2370.0, 0.8: 2320.0, 0.9: 2270.0, 1.0: 2230.0, 1.2: 2170.0,
               1.4: 2110.0, 1.6: 2060.0, 1.8: 2010.0, 2.0: 1970.0, 2.5: 1880.0, 3.0: 1820.0}
"""Least tensile strength Rm (MPa) of EN 10270-1 grade SH wire by diameter (mm)."""
ALLOWABLE_SHARE = 0.45
"""Allowable shear stress as a share of Rm (EN 13906-2, extension springs)."""
INITIAL_SHEAR_MPA = 60.0
"""Shear stress of the initial tension coiled in, MPa."""
INDEX = 8.0
"""Spring index D / d of a sized spring."""
SAFETY = 2.0
"""Factor on the force the motion needs from the spring, when it is sized."""
FLOOR_N = 2.0
"""Least contact force a sized spring keeps at the roller, N."""
LEVER_SHARE = 0.3
"""The lever's anchor lies this share of the way from F towards C."""
SPRING_TILT_DEG = 20.0
"""The spring rises this much from its fixed anchor to the lever's, deg."""


def group(parts: list[Part], materials: dict[str, str]) -> follower.Group:
    """Mass, moment of inertia about the frame's z axis and centre of mass of parts that share
    a frame (a pivot at its origin): from their meshes and densities."""
    mass = inertia = 0.0
    moment = np.zeros(2)
    for part in parts:
        volume, at, izz_per_rho = mesh_props(part.vertices, part.faces)
        rho = materials_table.density(materials[part.kind])
        m = volume * rho * 1e-9
        c = np.asarray(at, dtype=float)
        izz = izz_per_rho * rho * 1e-15 + m * float(c[0] ** 2 + c[1] ** 2) * 1e-6
        mass, inertia, moment = mass + m, inertia + izz, moment + m * c[:2]
    centre = moment / mass if mass > 0 else moment
    return follower.Group(mass, inertia, (float(centre[0]), float(centre[1])))


def _train(p: PlanterParams, g: kin.ArmGeometry, parts: dict[str, Part], materials: dict[str, str],
           state: dict[str, np.ndarray], h1: np.ndarray, h2: np.ndarray, phases: np.ndarray, omega: float,
           spring: np.ndarray | None = None) -> dict[str, np.ndarray]:
    rod = group([parts["push_rod"]], materials).mass
    back = group([parts["back_duckbill_plate"], parts["back_duckbill"]], materials)
    front = group([parts["front_duckbill_plate"], parts["front_duckbill"]], materials)
    phi = np.radians(phases)
    # arm 1 rides on B = Rd (cos phi, -sin phi): its frame accelerates by -omega^2 B (it does not turn)
    B = p.gear_train.Rd * 1e-3 * np.column_stack([np.cos(phi), -np.sin(phi)])
    return follower.rod_force(g, s=state["s"], h1=h1, h2=h2, omega=omega, accel_frame=-omega ** 2 * B,
                              rod_mass=rod, back=back, front=front, spring=spring)


def free_length(wire_d: float, coil_d: float, active: float) -> float:
    """Length (mm) inside the hooks of an extension spring with a full loop at each end:
    its close-wound body, (n + 1) d, and two loops of D - d."""
    return (active + 1.0) * wire_d + 2.0 * (coil_d - wire_d)


def _size(need: np.ndarray, stretch: np.ndarray, installed: float) -> tuple[float, float, float, float, float]:
    """(wire d, coil D, active coils, initial tension, pre-extension) of the lightest standard
    spring that fits between anchors ``installed`` mm apart closed and whose force
    Fi + k (x0 + stretch) covers ``need`` (n,) N at the stretches (n,) mm past closed, within
    the allowable stress: the thinnest wire that has such a spring, and of its coil counts
    the one that is least stressed."""
    for d, rm in sorted(WIRE_RM_MPA.items()):
        D = INDEX * d
        fi = math.pi * d ** 3 * INITIAL_SHEAR_MPA / (8.0 * D)
        best: tuple[float, float, float] | None = None
        n = 3.0
        while free_length(d, D, n) < installed:
            k = follower.rate(SHEAR_MODULUS_MPA, d, D, n)
            x0 = installed - free_length(d, D, n)
            closed = fi + k * x0
            tau = float(follower.tau_wahl(closed + k * float(stretch.max()), D, d))
            if closed >= float(np.max(need - k * stretch)) and tau <= ALLOWABLE_SHARE * rm:
                if best is None or tau < best[0]:
                    best = (tau, n, x0)
            n += 1.0
        if best is not None:
            return d, D, best[1], fi, best[2]
    raise ParamError("no standard spring wire up to 3 mm fits the anchors and holds the roller on the cam within "
                     "its allowable stress at this speed", key="operation.plants_per_min",
                     allowed="a lower planting rate")


def spring_design(p: PlanterParams, g: kin.ArmGeometry, parts: dict[str, Part], materials: dict[str, str], *,
                  cycle: CamCycle, phases: np.ndarray, state: dict[str, np.ndarray], cam_phase: np.ndarray,
                  pressure_deg: np.ndarray, omega: float) -> dict:
    """The spring, its anchors and its figures (``metrics.spring``), sized unless given.

    Args:
        parts: one arm's parts in their own frames (push rod, both duckbill plates and shells).
        materials: the material of each part family.
        cycle: the cam law.  phases: (n,) phases over one turn, deg, and ``state`` the arm's
            state there (``planter.arm_state``).
        cam_phase, pressure_deg: the cam's pressure angle (deg) at phases (deg).
        omega: carrier speed, rad/s.
    """
    _, h1, h2 = lift(cycle, phases)
    F0 = (g.C[0] - g.L2 * math.cos(g.alpha), g.C[1] + g.L2 * math.sin(g.alpha))
    lever = ((F0[0] - g.C[0]) * (1.0 - LEVER_SHARE), (F0[1] - g.C[1]) * (1.0 - LEVER_SHARE))
    lever_world = (g.C[0] + lever[0], g.C[1] + lever[1])
    u = (math.cos(math.radians(SPRING_TILT_DEG)), math.sin(math.radians(SPRING_TILT_DEG)))
    nominal = 40.0

    def fixed_at(length: float) -> tuple[float, float]:
        return (lever_world[0] - length * u[0], lever_world[1] - length * u[1])

    free = _train(p, g, parts, materials, state, h1, h2, phases, omega)
    demand = -(free["inertia"] - free["body"])
    length, dl = follower.anchor_path(g, state["s"], fixed_at(nominal), lever)
    if np.any(dl <= 0.0):
        raise ParamError("the tension spring's anchors (on the arm plate and the back lever between C and F) "
                         "would not stretch it as the jaws open with this lever", key="arm.alpha",
                         allowed="a lever CF that leans so that F moves forward as the jaws open")
    sp = p.spring
    if sp is None:
        need = (SAFETY * np.maximum(demand, 0.0) + FLOOR_N) / dl
        d, D, n, fi, x0 = _size(need, length - length[0], nominal)
    else:
        d, D, n, x0 = sp.wire_d, sp.coil_d, float(sp.active_coils), sp.pre_extension
        fi = sp.initial_tension if sp.initial_tension is not None else \
            math.pi * d ** 3 * INITIAL_SHEAR_MPA / (8.0 * D)
    k = follower.rate(SHEAR_MODULUS_MPA, d, D, n)
    l0 = free_length(d, D, n)
    fixed = fixed_at(l0 + x0)
    length, dl = follower.anchor_path(g, state["s"], fixed, lever)
    force = fi + k * (length - l0)
    train = _train(p, g, parts, materials, state, h1, h2, phases, omega, spring=force * dl)
    alpha = np.radians(np.interp(phases, cam_phase, pressure_deg, period=360.0))
    contact = train["total"] / np.cos(alpha)
    rm = min(WIRE_RM_MPA.items(), key=lambda kv: abs(kv[0] - d))[1]
    tau = float(follower.tau_wahl(float(force.max()), D, d))
    return {
        "sized": sp is None, "material": "spring steel wire EN 10270-1 SH",
        "designation": f"tension spring d{d:g} x D{D:g} x L0 {l0:.1f} mm, {n:g} active coils, "
                       f"{k:.3f} N/mm, Fi {fi:.2f} N",
        "wire_d_mm": d, "coil_D_mm": D, "active_coils": n, "rate_N_mm": k, "initial_tension_N": fi,
        "free_length_mm": l0, "installed_length_mm": float(length[0]),
        "max_extension_mm": float(length.max() - l0), "max_force_N": float(force.max()),
        "max_shear_MPa": tau, "allowable_shear_MPa": ALLOWABLE_SHARE * rm,
        "min_contact_force_N": float(contact.min()),
        "min_contact_phase_deg": float(phases[int(np.argmin(contact))]),
        "anchors_mm": {"arm_plate": list(fixed), "back_lever_from_C": list(lever)},
        "shear_modulus_MPa": SHEAR_MODULUS_MPA, "safety_factor_sized": SAFETY,
        "holds": bool(contact.min() > 0.0), "within_stress": bool(tau <= ALLOWABLE_SHARE * rm),
    }


PIN_D_MM = 4.0
"""Diameter of the spring's anchor pins, mm (cut from steel rod, pressed into their plates)."""


def part_materials(settings, kinds: tuple[str, ...]) -> dict[str, str]:
    """The material of each part family among ``kinds``: the template's, else the default."""
    from geomgen.manufacturing.routes import DEFAULT_MATERIALS
    return {k: settings.materials.get(k, DEFAULT_MATERIALS.get(k, "steel")) for k in kinds}


def spring_failures(spring: dict) -> list[str]:
    """What is wrong with the spring, naming the margin: a roller that lifts off, a wire overstressed."""
    out = []
    if not spring["holds"]:
        out.append(f"the tension spring cannot hold the push rod's roller on the cam: the contact force falls to "
                   f"{spring['min_contact_force_N']:.2f} N at carrier phase {spring['min_contact_phase_deg']:g} deg "
                   f"(a margin of {spring['min_contact_force_N']:.2f} N below 0); a stiffer or more preloaded "
                   "spring is needed")
    if not spring["within_stress"]:
        out.append(f"the tension spring is overstressed: {spring['max_shear_MPa']:.0f} MPa in its wire against "
                   f"{spring['allowable_shear_MPa']:.0f} MPa allowed (a margin of "
                   f"{spring['allowable_shear_MPa'] - spring['max_shear_MPa']:.0f} MPa)")
    return out


def _with_hole(part: Part, x: float, y: float, z0: float, tol: float) -> Part:
    """The plate part with a press hole for an anchor pin at (x, y), mm (its own frame; the plate
    from z0 up)."""
    from dataclasses import replace

    from geomgen.parts.shape import translated
    from geomgen.parts.solid import extrude_plate
    from geomgen.profiles.contour import Circle
    assert part.profile is not None
    prof = replace(part.profile, circles=(*part.profile.circles, Circle(x, y, PIN_D_MM / 2.0,
                                                                        f"ream Ø{PIN_D_MM:g} H7")))
    plate = extrude_plate(part.name, prof, part.thickness, tol=tol, color=part.color, kind=part.kind, dxf=part.dxf)
    v = plate.vertices.copy()
    v[:, 2] += z0
    shape = None if plate.shape is None else translated(plate.shape, (0.0, 0.0, z0))
    return replace(plate, vertices=v, shape=shape)


def _anchor_pin(name: str, x: float, y: float, z0: float, z1: float, tol: float) -> Part:
    """A steel anchor pin along z at (x, y) from z0 up to at most z1, mm: an ISO 2338 dowel where
    one fits (``planter_links.SHORT_MAX``), else cut from ground dowel rod."""
    from geomgen.joints.hardware import dowels
    from geomgen.mechanisms.planter_links import SHORT_MAX
    return dowels(name, PIN_D_MM, z0, z1, [(x, y)], tol=tol, short_max=SHORT_MAX)[0]


def with_spring(p: PlanterParams, bodies: dict[str, Part], spring: dict, layers) -> dict[str, Part]:
    """One arm's parts with the spring's anchor pins pressed into the arm plate and the back
    lever (``spring_pin_arm``, ``spring_pin_lever``), and the spring (a bought part: its envelope
    at its closed length between the pins' surfaces, in the front plate's layer, which is free
    between the pins: the back lever's own layer holds the lever)."""
    from geomgen.parts.solid import cylinder_z, part_from_manifold
    tol = p.output.tolerance
    fx, fy = spring["anchors_mm"]["arm_plate"]
    lx, ly = spring["anchors_mm"]["back_lever_from_C"]
    out = dict(bodies)
    # each pin pressed into its plate: separate parts, so that each plate stays one slab
    out["arm_plate"] = _with_hole(bodies["arm_plate"], fx, fy, layers.arm[0], tol)
    out["back_duckbill_plate"] = _with_hole(bodies["back_duckbill_plate"], lx, ly, layers.back[0], tol)
    out["spring_pin_arm"] = _anchor_pin("spring_pin_arm", fx, fy, layers.arm[0], layers.front[1], tol)
    out["spring_pin_lever"] = _anchor_pin("spring_pin_lever", lx, ly, layers.back[0], layers.front[1], tol)
    # the envelope between the pins at closed, in its own frame: from the fixed pin along +x,
    # in the front layer's middle (the motion turns it to the lever's pin and stretches it);
    # its hooks round the pins are left out, so that it meets neither pin
    length = spring["installed_length_mm"]
    r = (spring["coil_D_mm"] + spring["wire_d_mm"]) / 2.0
    z_mid = (layers.front[0] + layers.front[1]) / 2.0
    hook = PIN_D_MM / 2.0 + 0.5
    env = cylinder_z(r, hook, length - hook, tol).rotate((0.0, 90.0, 0.0)).translate((0.0, 0.0, z_mid))
    part = part_from_manifold("spring", env, profile=None, thickness=0.0, color=(0.8, 0.5, 0.1), kind="spring")
    from dataclasses import replace
    from geomgen.parts.shape import Rod, Shape
    shape = Shape((Rod(r, (hook, 0.0, z_mid), (length - hook, 0.0, z_mid)),))
    out["spring"] = replace(part, shape=shape, catalogue=spring["designation"])
    return out
