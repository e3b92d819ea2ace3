"""The seed meter's and the pick-up's joint tables: which element joins each pair of parts,
with its ISO 286 fit from the bores their templates give.

Their shafts and pins are not yet built as parts (the planter's are, ``planter_joints``): the
rows name what the workshop fits into the bores the plates already have.
"""

from __future__ import annotations

from geomgen.joints import fits
from geomgen.joints.model import FRAME, Joint, Seat
from geomgen.joints.stack import Stack, stack_of
from geomgen.parts.solid import Part

SHAFT_ZONE = "h6"


def _press(name: str, parts: tuple[str, str], d: float, why: str, seat: Seat) -> Joint:
    """A shaft of ``d`` mm pressed (P7/h6) into its part's bore, its seat followed by the check."""
    return Joint(name, parts, "fixed", "press fit", ("P7", SHAFT_ZONE), d, d, fits.fit_clearance("P7", SHAFT_ZONE, d),
                 why, (seat,))


def _zones(fit: str) -> tuple[str, str]:
    """``D10/h6`` -> (``D10``, ``h6``)."""
    bore, shaft = fit.split("/")
    return bore, shaft


def seedmeter_shafts(p, zl: dict[str, tuple[float, float]], tol: float) -> tuple[list[Part], tuple[Stack, ...]]:
    """Each side's fixed sun shaft (ground rod of the sun's bore), from the carrier's inner face
    to the port plate it is screwed to, and its stack (the machine frame, z along the rows)."""
    from geomgen.joints.hardware import shaft
    car, gears, port = zl["carrier_plate"], zl["gears"], zl["port_plate"]
    parts, stacks = [], []
    for side, sign in (("left", -1.0), ("right", 1.0)):
        z0, z1 = sorted((sign * car[0], sign * port[0]))
        parts.append(shaft(f"{side}/sun_shaft", p.gear_train.sun_bore, z0, z1, tol=tol))
        c0, c1 = sorted((sign * car[0], sign * car[1]))
        g0, g1 = sorted((sign * gears[0], sign * gears[1]))
        face = z1 if sign > 0 else z0
        stacks.append(stack_of(f"{side}/sun_shaft", [("carrier (turns on it)", c0, c1), ("sun gear (pressed)", g0, g1),
                                                     ("port plate's face", face, face)]))
    return parts, tuple(stacks)


def seedmeter_joints(p, n: int) -> tuple[Joint, ...]:
    """The seed meter's joints: each side's housing and port plate on the frame, the sun shaft
    screwed to the port plate, the sun pressed onto it and the carrier turning on it; the
    manifolds, pressed into their planets, are the planets' shafts and turn in the carriers."""
    gt, cr = p.gear_train, p.carrier
    d, dm = gt.sun_bore, gt.planet_bore
    run = _zones(fits.nearest_clearance_fit(cr.fit_clearance, d, shaft_zone=SHAFT_ZONE))
    run_m = _zones(fits.nearest_clearance_fit(cr.fit_clearance, dm, shaft_zone=SHAFT_ZONE))
    c_run, c_run_m = fits.fit_clearance(*run, d), fits.fit_clearance(*run_m, dm)
    out: list[Joint] = [Joint("hopper on the frame", ("hopper", FRAME), "fixed", "4 x ISO 4762 M5 into the frame",
                              why="the hopper is fixed")]
    for side in ("left", "right"):
        s = f"{side}/"
        out += [Joint(f"{side} housing on the frame", (s + "housing", FRAME), "fixed", "4 x ISO 4762 M5 into the frame",
                      why="the housing is fixed"),
                Joint(f"{side} port plate in its housing", (s + "port_plate", s + "housing"), "fixed",
                      "4 x ISO 4762 M4", why="the air chamber's plate is fixed"),
                Joint(f"{side} hopper end plate", (s + "hopper_end_plate", "hopper"), "fixed", "4 x ISO 4762 M4",
                      why="it closes the hopper's end"),
                Joint(f"{side} sun shaft on the port plate", (s + "sun_shaft", s + "port_plate"), "fixed",
                      "3 x ISO 4762 M5 through the port plate into the shaft's end", why="the sun does not turn"),
                _press(f"{side} sun gear on the sun shaft", (s + "sun_gear", s + "sun_shaft"), d,
                       "pressed on ground rod", Seat(s + "sun_shaft", (0.0, 0.0), d / 2.0, s + "sun_gear", 0.0)),
                Joint(f"{side} carrier on the sun shaft", (s + "carrier_plate", s + "sun_shaft"), "revolute",
                      f"its bore on the sun shaft D{d:g} {SHAFT_ZONE}", run, d, d, c_run,
                      f"the ISO fit whose clearance holds carrier.fit_clearance = {cr.fit_clearance:g} mm",
                      (Seat(s + "sun_shaft", (0.0, 0.0), d / 2.0, s + "carrier_plate", c_run[0] / 2000.0),))]
        for i in range(1, n + 1):
            m = f"manifold_{i}"
            seat = Seat(m, (0.0, 0.0), dm / 2.0, f"{s}planet_gear_{i}", 0.0)
            out += [_press(f"manifold {i} pressed into its {side} planet", (f"{s}planet_gear_{i}", m), dm,
                           "the manifold tube is the planet's shaft", seat)]
            if side == "left":
                out.append(Joint(f"manifold {i} in the carriers", (m, s + "carrier_plate"), "revolute",
                                 f"the tube D{dm:g} in the carriers' bores", run_m, dm, dm, c_run_m,
                                 f"the ISO fit whose clearance holds carrier.fit_clearance = {cr.fit_clearance:g} mm",
                                 tuple(Seat(m, (0.0, 0.0), dm / 2.0, f"{sd}/carrier_plate", c_run_m[0] / 2000.0)
                                       for sd in ("left", "right"))))
    return tuple(out)


def pickup_joints(pin_d: float, play: float, bolt_d: float, l1: float, l2: float, l3: float,
                  A: tuple[float, float]) -> tuple[Joint, ...]:
    """The pick-up's joints: the four pins pressed into the frame plate (O, A) and the arm (C, D),
    the crank and follower turning on them, the cylinders screwed to the arm, the clamp plates
    bolted to the finger's jaws and the pads bonded to them."""
    bore, shaft = _zones(fits.nearest_clearance_fit(play, pin_d, shaft_zone="m6"))
    c_min = fits.fit_clearance(bore, shaft, pin_d)[0] / 1000.0
    press = fits.fit_clearance("H7", "m6", pin_d)
    r = pin_d / 2.0
    out = [Joint("frame plate on the frame", ("frame_plate", FRAME), "fixed", "4 x ISO 4762 M6 into the frame",
                 why="the linkage's ground")]
    for pin, held_by, at, turns in (("O", "frame_plate", (0.0, 0.0), "crank"), ("A", "frame_plate", A, "follower"),
                                    ("C", "arm", (0.0, 0.0), "crank"), ("D", "arm", (0.0, -l2), "follower")):
        name = f"pin_{pin}"
        out += [Joint(f"pin {pin} in the {held_by.replace('_', ' ')}", (name, held_by), "fixed",
                      f"pin D{pin_d:g} m6, pressed in (H7), a DIN 471 {pin_d:g} ring at its free end",
                      ("H7", "m6"), pin_d, pin_d, press, "a dowel's press fit", (Seat(name, at, r, held_by, 0.0),)),
                Joint(f"{turns} on pin {pin}", (turns, name), "revolute", f"its bore on pin {pin}", (bore, shaft),
                      pin_d, pin_d, fits.fit_clearance(bore, shaft, pin_d),
                      f"the ISO fit whose clearance holds the template's {play:g} mm bore play",
                      (Seat(name, at, r, turns, c_min / 2.0),))]
    out += [Joint("cylinder II on the arm", ("cylinder_II", "arm"), "fixed", "4 x ISO 4762 M4 (its mounting flange)",
                  why="the catalogue cylinder's own holes"),
            Joint("finger cylinder on cylinder II's rod", ("finger_cylinder", "cylinder_II"), "slider",
                  "cylinder II's guided rod", why="it drops the finger"),
            Joint("baffles on the frame", ("baffle_left", FRAME), "fixed", "2 x ISO 4762 M4", why="fixed"),
            Joint("baffles on the frame (right)", ("baffle_right", FRAME), "fixed", "2 x ISO 4762 M4", why="fixed")]
    for side in ("left", "right"):
        out += [Joint(f"{side} clamp plate on its jaw", (f"clamp_plate_{side}", "finger_cylinder"), "slider",
                      f"2 x ISO 4762 M{bolt_d:g} through its D{bolt_d + play:g} holes into the jaw",
                      why="the jaw slides"),
                Joint(f"{side} pad on its plate", (f"pad_{side}", f"clamp_plate_{side}"), "fixed", "bonded",
                      why="a soft pad")]
    return tuple(out)


def pickup_stacks() -> tuple[Stack, ...]:
    """The pick-up's pins' axial stacks (the links' layers of ``pickup``)."""
    from geomgen.mechanisms.pickup import LINK_T, Z_ARM, Z_FRAME, Z_LINK
    low = [("frame plate (pressed)", Z_FRAME, Z_FRAME + LINK_T), ("crank or follower", Z_LINK, Z_LINK + LINK_T)]
    high = [("crank or follower", Z_LINK, Z_LINK + LINK_T), ("arm (pressed)", Z_ARM, Z_ARM + LINK_T)]
    return tuple(stack_of(f"pin_{n}", items) for n, items in (("O", low), ("A", low), ("C", high), ("D", high)))
