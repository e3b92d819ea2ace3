"""Cylinder I and its rotary lever (seed 001, Fig. 2: I号气缸 and the 回转曲柄): what turns the
pick-up's crank.

The lever is the crank plate carried on past B to a pin L at the lever radius r; an ISO 6432
cylinder's rear clevis turns on a pin P pressed into a bracket screwed to the machine frame, and
its rod end (ISO 12240-4) on pin L.  The cylinder's two end stops are the crank's two ends over
the cycle: extended at pick-up (seed 001, section 1.2: cylinder I extends on the pick-up stroke),
retracted upright.  P lies on the line through the lever pin's two end positions, beyond the
retracted one, so that the pin-to-pin length grows by exactly the chord 2 r sin(swing / 2)
between them: r = stroke / (2 sin(swing / 2)).

Along z: the crank (and its lever) in the links' layer, the arm above it; cylinder I in a drive
layer of its own under the crank, between the crank's lower face and the frame plate's upper
face, so that no link ever passes through it (the arm sweeps over the crank's hub in many
linkages).  The rod end hangs under the lever on pin L, the cylinder's axis in its mid plane,
the barrel's envelope clear of the crank above and of the frame plate below; the rear clevis on
pin P over the bracket, which stands on the machine frame's face (the frame plate's underside).
The frame plate, and with it the machine frame's face, lies as far below the crank as that layer
needs; pins O and A cross the layer in spacer sleeves that hold the crank and the follower up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import manifold3d as m3d
import numpy as np
import shapely

from geomgen.joints import fits, hardware, tables
from geomgen.joints.cylinders import Cylinder, cylinder, cylinders
from geomgen.joints.select import pick_dowel
from geomgen.mechanisms.assembly import Poses
from geomgen.params.errors import GeometryError
from geomgen.params.pickup import PickupParams
from geomgen.parts.shape import Prism, Rod, Shape, translated
from geomgen.memo import memo
from geomgen.parts.solid import Part, cross_section, cylinder_x, extrude_plate, part_from_manifold
from geomgen.profiles.contour import Circle, PlateProfile
from geomgen.profiles.shapes import polygon_contours

HUB_ROOM = 2.0
"""Least gap between the rod end's eye and the crank's hub round B, mm (the rod end comes off its pin)."""
AXIAL_PLAY = 0.5
"""Axial gap between a part turning on a pin and the plate the pin is pressed into, mm."""
RING_LAND = 1.5
"""Pin length past the last part on it: the DIN 471 ring's groove and its land, mm."""
ROD_INSIDE = 5.0
"""How far the piston rod reaches into the barrel past the front cover at full stroke, mm."""
ROD_PLAY = 0.5
"""Radial gap between the rod and its passage in the barrel's envelope (the guide bush within), mm."""
BRACKET_PLATES = (5.0, 6.0, 8.0, 10.0, 12.0, 15.0)
"""Aluminium plate thicknesses the bracket is cut from, mm."""
DRIVE_COLOR = (0.15, 0.5, 0.3)
ROD_COLOR = (0.7, 0.7, 0.72)


@dataclass(frozen=True)
class Drive:
    """Cylinder I solved (mm, rad): the cylinder and its stroke, the lever radius ``r`` and its
    offset ``delta`` from the crank BC, the rear pivot P, the closed pin-to-pin length, the mid
    plane ``zc``, the crank's range over the cycle ``phi_ext`` (cylinder extended) and ``phi_ret``,
    the bracket plate's z range, the machine frame's face ``z_frame`` (the frame plate's underside)
    and ``z_layer`` (the drive layer's floor: the frame plate's upper face), and why each was chosen."""

    cyl: Cylinder
    stroke: float
    r: float
    delta: float
    P: tuple[float, float]
    closed: float
    zc: float
    phi_ext: float
    phi_ret: float
    bracket_z: tuple[float, float]
    z_frame: float
    z_layer: float
    why: dict[str, str]

    def lever_pin(self, phi: np.ndarray) -> np.ndarray:
        """Pin L in the machine frame (n, 2) at crank angles ``phi`` (n,) rad."""
        th = np.asarray(phi, dtype=float) + self.delta
        return self.r * np.column_stack([np.cos(th), np.sin(th)])

    @property
    def lever_local(self) -> tuple[float, float]:
        """Pin L in the crank's frame (B at the origin, C on +x), mm."""
        return (self.r * math.cos(self.delta), self.r * math.sin(self.delta))

    @property
    def swing(self) -> float:
        """The crank's range the cylinder must cover, rad."""
        return abs(self.phi_ext - self.phi_ret)


def pick_cylinder(p: PickupParams) -> tuple[Cylinder, str]:
    named = p.drive.bore
    if named is not None:
        c = cylinder(float(named))
        if c.rod_end is None:
            raise GeometryError(f"ISO 6432 bore {named} has an {c.KK} rod: no ISO 12240-4 rod end of that thread in "
                                "the table", key="drive.bore",
                                allowed=", ".join(f"{q.bore:g}" for q in cylinders() if q.rod_end))
        return c, f"bore {named} named in [drive]"
    c = next(q for q in cylinders() if q.rod_end is not None)
    assert c.rod_end is not None
    none = ", ".join(f"{q.bore:g}" for q in cylinders() if not q.rod_end)
    return c, (f"bore {c.bore:g}, the smallest ISO 6432 bore with a rod end in the table (an ISO 12240-4 E "
               f"{c.rod_end.d:g} on its {c.KK} rod; bores {none} have M4 rods, which series E has no rod end for)")


def _pick_stroke(p: PickupParams, c: Cylinder, swing: float, link_w: float) -> tuple[float, str]:
    assert c.rod_end is not None
    r_min = c.rod_end.d2 / 2.0 + link_w / 2.0 + HUB_ROOM
    chord = 2.0 * math.sin(swing / 2.0)
    rule = (f"r = stroke / (2 sin(swing / 2)) at least {r_min:g} mm, so that the rod end's D{c.rod_end.d2:g} eye "
            f"clears the crank's hub by {HUB_ROOM:g} mm")
    named = p.drive.stroke
    if named is not None:
        if not any(abs(named - s) < 1e-9 for s in c.strokes):
            raise GeometryError(f"stroke {named:g} mm is not a standard stroke of the ISO 6432 bore {c.bore:g}",
                                key="drive.stroke", allowed=", ".join(f"{s:g}" for s in c.strokes))
        if named / chord < r_min - 1e-9:
            raise GeometryError(f"stroke {named:g} mm gives a lever of {named / chord:.2f} mm: {rule}",
                                key="drive.stroke", allowed=f">= {r_min * chord:.2f} mm")
        return named, f"stroke {named:g} named in [drive]"
    for s in c.strokes:
        if s / chord >= r_min - 1e-9:
            return s, f"stroke {s:g}, the shortest standard stroke whose lever {rule}"
    raise GeometryError(f"no standard stroke of bore {c.bore:g} gives a lever of {r_min:g} mm", key="drive.bore",
                        allowed="a bore with longer strokes")


def solve_drive(p: PickupParams, phi: np.ndarray, *, link_w: float, z_link: float, link_t: float) -> Drive:
    """Size cylinder I for the crank angles ``phi`` (n,) rad over the cycle, ``phi[0]`` at pick-up;
    ``link_w`` the crank's width, ``z_link`` its lower face, ``link_t`` the frame plate's thickness (mm).
    The drive layer under the crank is as deep as the cylinder's envelope and the play each side.

    Raises:
        GeometryError: a named bore or stroke does not fit, or the cylinder cannot follow the crank.
    """
    ph = np.unwrap(np.asarray(phi, dtype=float))
    lo, hi = float(ph.min()), float(ph.max())
    phi_ext, phi_ret = (lo, hi) if abs(ph[0] - lo) <= abs(ph[0] - hi) else (hi, lo)
    swing = hi - lo
    if not 1e-3 < swing < math.pi * 0.9:
        raise GeometryError(f"the crank swings {math.degrees(swing):.2f} deg over the cycle: a cylinder on a lever "
                            "turns it through more than 0 and less than 162 deg", key="linkage.l1")
    c, why_bore = pick_cylinder(p)
    stroke, why_stroke = _pick_stroke(p, c, swing, link_w)
    assert c.rod_end is not None
    r = stroke / (2.0 * math.sin(swing / 2.0))
    delta = math.radians(p.drive.lever_angle) - (lo + hi) / 2.0
    closed = c.closed(stroke)
    l_ext = r * np.array([math.cos(phi_ext + delta), math.sin(phi_ext + delta)])
    l_ret = r * np.array([math.cos(phi_ret + delta), math.sin(phi_ret + delta)])
    P = l_ret + closed * (l_ret - l_ext) / float(np.linalg.norm(l_ret - l_ext))
    zc = z_link - AXIAL_PLAY - envelope_radius(c)
    z_layer = zc - envelope_radius(c) - AXIAL_PLAY
    z_frame = z_layer - link_t
    top = zc - c.EW / 2.0 - AXIAL_PLAY
    plates = [t for t in BRACKET_PLATES if t <= top - z_frame + 1e-9]
    if not plates:
        raise GeometryError(f"the rear clevis of bore {c.bore:g} ({c.EW:g} mm wide) leaves no room for a bracket",
                            key="drive.bore")
    drive = Drive(c, stroke, r, delta, (float(P[0]), float(P[1])), closed, zc, phi_ext, phi_ret,
                  (z_frame, z_frame + max(plates)), z_frame, z_layer,
                  {"cylinder": why_bore, "stroke": why_stroke,
                   "lever": f"lever radius {r:.3f} mm = stroke {stroke:g} / (2 sin({math.degrees(swing):.3f} / 2)); "
                            f"at mid swing it points {p.drive.lever_angle:g} deg from +x ([drive] lever_angle)",
                   "pivot": f"P on the line through the lever pin's end positions, {closed:.2f} mm (the closed "
                            f"length XC + stroke - AM + h) beyond the retracted one",
                   "layer": f"under the crank, in a drive layer {z_link - z_layer:g} mm deep (the envelope's "
                            f"D{2.0 * envelope_radius(c):g} and {AXIAL_PLAY:g} mm each side), which no link enters"})
    length = pin_length(drive, ph)
    if length.min() < closed - 1e-6 or length.max() > closed + stroke + 1e-6:
        raise GeometryError("cylinder I cannot follow the crank: its length leaves the stroke within the cycle",
                            key="drive.lever_angle")
    return drive


def envelope_radius(c: Cylinder) -> float:
    """Half the drive's depth along z about its axis: the largest of the barrel's envelope, the rear
    clevis, the rod end's inner ring and neck, mm."""
    assert c.rod_end is not None
    return max(c.KV / 2.0, c.EW / 2.0, c.rod_end.B / 2.0, shank_radius(c), c.MM / 2.0)


def shank_radius(c: Cylinder) -> float:
    """The rod end's neck, between its eye and the rod's thread (an envelope: a quarter of the eye's
    diameter), mm."""
    assert c.rod_end is not None
    return c.rod_end.d2 / 4.0


def spacer_z(d: Drive, z_link: float) -> tuple[float, float] | None:
    """Pin L's spacer sleeve between the rod end's eye and the lever's lower face ``z_link`` (mm),
    or None where the eye sits against the lever."""
    assert d.cyl.rod_end is not None
    eye1 = d.zc + d.cyl.rod_end.B / 2.0
    return (eye1, z_link) if z_link - eye1 > AXIAL_PLAY + 1e-9 else None


def pin_length(d: Drive, phi: np.ndarray) -> np.ndarray:
    """Cylinder I's pin-to-pin length (n,) mm at crank angles ``phi`` (n,) rad."""
    v = d.lever_pin(phi) - np.asarray(d.P)[None, :]
    return np.hypot(v[:, 0], v[:, 1])


def produced_swing(d: Drive) -> float:
    """The crank angle between the cylinder's end stops, deg: the lever angles where the pin-to-pin
    length is closed and closed + stroke, solved from the triangle B P L (law of cosines)."""
    P = np.asarray(d.P)
    dp, beta = float(np.hypot(*P)), math.atan2(P[1], P[0])

    def lever_angle(length: float, near: float) -> float:
        c = (dp ** 2 + d.r ** 2 - length ** 2) / (2.0 * d.r * dp)
        a = math.acos(max(-1.0, min(1.0, c)))
        return min((beta + a, beta - a), key=lambda t: abs(math.remainder(t - near, 2 * math.pi)))

    t_ret = lever_angle(d.closed, d.phi_ret + d.delta)
    t_ext = lever_angle(d.closed + d.stroke, d.phi_ext + d.delta)
    return abs(math.degrees(math.remainder(t_ext - t_ret, 2 * math.pi)))


def drive_poses(d: Drive, phi: np.ndarray) -> dict[str, Poses]:
    """The barrel (turning about P) and the rod (its rod end's pin on L) at crank angles ``phi`` (n,) rad."""
    L = d.lever_pin(phi)
    v = L - np.asarray(d.P)[None, :]
    alpha = np.degrees(np.arctan2(v[:, 1], v[:, 0]))
    n, zero = len(L), np.zeros(len(L))
    return {"cylinder_I": Poses(np.column_stack([np.full(n, d.P[0]), np.full(n, d.P[1]), zero]), alpha),
            "cylinder_I_rod": Poses(np.column_stack([L, zero]), alpha.copy())}


def bell_crank(d: Drive, l1: float, width: float, bore: float, thickness: float, z0: float, tol: float,
               color: tuple[float, float, float]) -> Part:
    """The crank BC carried on past B to the lever pin L: one plate ``thickness`` thick from z0, its
    running bores at B and C (``bore``) and pin L's press bore (the pin's own diameter), mm."""
    L = d.lever_local
    poly = shapely.union(shapely.LineString([(0.0, 0.0), (l1, 0.0)]).buffer(width / 2.0, quad_segs=16),
                         shapely.LineString([(0.0, 0.0), L]).buffer(width / 2.0, quad_segs=16))
    outer, _ = polygon_contours(poly)
    assert d.cyl.rod_end is not None
    pin = d.cyl.rod_end.d
    prof = PlateProfile(outer, circles=(Circle(0.0, 0.0, bore / 2.0), Circle(l1, 0.0, bore / 2.0),
                                        Circle(L[0], L[1], pin / 2.0, note=f"ream Ø{pin:g} H7")), label="crank")
    part = extrude_plate("crank", prof, thickness, tol=tol, color=color, kind="link")
    v = part.vertices.copy()
    v[:, 2] += z0
    return replace(part, vertices=v, shape=None if part.shape is None else translated(part.shape, (0.0, 0.0, z0)))


def _disc_profile(r_out: float, r_bore: float, neck: tuple[float, float, float] | None = None) -> PlateProfile:
    """A disc of ``r_out`` with a bore at the origin, joined by a neck (x0, x1, half width) along x (mm)."""
    poly = shapely.Point(0.0, 0.0).buffer(r_out, quad_segs=32)
    if neck is not None:
        x0, x1, hw = neck
        poly = shapely.union(poly, shapely.box(x0, -hw, x1, hw))
    outer, _ = polygon_contours(poly)
    return PlateProfile(outer, circles=(Circle(0.0, 0.0, r_bore),), label="")


@memo(maxsize=32)
def cylinder_parts(d: Drive, *, play: float, tol: float) -> tuple[Part, Part]:
    """Cylinder I's barrel (its rear clevis at P, the axis along its +x) and its rod with the rod end
    (the rod end's pin at the origin, the rod running back along -x), each bought and in its own
    frame; the axis lies at z = ``zc``.  The rear clevis's bore is CD + ``play``; the barrel's envelope
    has the rod's passage through its front cover, ``ROD_PLAY`` round the rod (mm)."""
    c, s, zc, fine = d.cyl, d.stroke, d.zc, tol * hardware.FINE
    assert c.rod_end is not None
    e = c.rod_end
    eye = _disc_profile(c.CD, (c.CD + play) / 2.0, (0.0, c.rear_reach + 1.0, c.CD))
    front = c.XC + s - c.WH                       # the front cover's face, from P
    eye_z = zc - c.EW / 2.0
    # the rod's passage: from the front cover back past where the rod's end lies fully retracted
    passage = (c.MM / 2.0 + ROD_PLAY, front - s - ROD_INSIDE - 1.0, front + 1.0)
    barrel = m3d.Manifold.extrude(cross_section(eye, fine), c.EW).translate((0.0, 0.0, eye_z)) + \
        cylinder_x(c.KV / 2.0, c.rear_reach, front, fine, z=zc) - \
        cylinder_x(passage[0], passage[1], passage[2], fine, z=zc)
    tube = Rod(c.KV / 2.0, (c.rear_reach, 0.0, zc), (front, 0.0, zc))
    bore = Rod(passage[0], (passage[1], 0.0, zc), (passage[2], 0.0, zc))
    b_part = part_from_manifold("cylinder_I", barrel, profile=eye, thickness=c.EW, color=DRIVE_COLOR,
                                kind="envelope", shape=Shape((Prism(eye, eye_z, c.EW), tube), (bore,)))
    end_prof = _disc_profile(e.d2 / 2.0, e.d / 2.0)
    shank_r = shank_radius(c)
    rod_tail = -(e.h + c.WH - c.AM + s + ROD_INSIDE)
    rod = m3d.Manifold.extrude(cross_section(end_prof, fine), e.B).translate((0.0, 0.0, zc - e.B / 2.0)) + \
        cylinder_x(shank_r, -e.h, -e.d2 / 2.0 + 1.0, fine, z=zc) + cylinder_x(c.MM / 2.0, rod_tail, -e.h, fine, z=zc)
    r_part = part_from_manifold("cylinder_I_rod", rod, profile=end_prof, thickness=e.B, color=ROD_COLOR,
                                kind="envelope",
                                shape=Shape((Prism(end_prof, zc - e.B / 2.0, e.B),
                                             Rod(shank_r, (-e.h, 0.0, zc), (-e.d2 / 2.0 + 1.0, 0.0, zc)),
                                             Rod(c.MM / 2.0, (rod_tail, 0.0, zc), (-e.h, 0.0, zc)))))
    return replace(b_part, catalogue=c.designation(s)), replace(r_part, catalogue=e.designation)


def bracket_dir(d: Drive) -> np.ndarray:
    """Unit vector from P away from the cylinder at mid swing: where the bracket and its screws go."""
    L = d.lever_pin(np.array([(d.phi_ext + d.phi_ret) / 2.0]))[0]
    v = np.asarray(d.P) - L
    return v / float(np.linalg.norm(v))


def bracket_screw_points(d: Drive, dk: float) -> list[tuple[float, float]]:
    """The bracket's two screws behind P, their heads clear of the rear clevis's eye (mm)."""
    u, P = bracket_dir(d), np.asarray(d.P)
    a = d.cyl.CD + dk / 2.0 + HUB_ROOM
    pts = [P + u * a, P + u * (a + dk + 2.0 * HUB_ROOM)]
    return [(float(q[0]), float(q[1])) for q in pts]


def bracket(d: Drive, holes: list[Circle], *, tol: float) -> Part:
    """Cylinder I's bracket: a plate from P back away from the cylinder, pin P's press bore and the
    screws' ``holes``; its round end at P stays inside the barrel's rear reach (mm)."""
    u, P = bracket_dir(d), np.asarray(d.P)
    hw = d.cyl.rear_reach - 1.0
    far = max(float(np.dot(np.array([h.cx, h.cy]) - P, u)) for h in holes) + hw
    poly = shapely.LineString([tuple(P), tuple(P + u * far)]).buffer(hw, quad_segs=16)
    outer, _ = polygon_contours(poly)
    prof = PlateProfile(outer, circles=(Circle(float(P[0]), float(P[1]), d.cyl.CD / 2.0,
                                               note=f"ream Ø{d.cyl.CD:g} H7"), *holes), label="cylinder_bracket")
    z0, z1 = d.bracket_z
    part = extrude_plate("cylinder_bracket", prof, z1 - z0, tol=tol, color=(0.5, 0.5, 0.55), kind="link")
    v = part.vertices.copy()
    v[:, 2] += z0
    return replace(part, vertices=v, shape=None if part.shape is None else translated(part.shape, (0.0, 0.0, z0)))


def drive_pins(d: Drive, *, z_link: float, link_t: float, tol: float) -> tuple[list[Part], dict[str, str]]:
    """Pin L pressed down through the lever (crank frame), flush with its upper face, with its spacer
    sleeve, and pin P up from the bracket (machine frame), each an ISO 2338 pin where a standard
    length equals its stack, else cut from ground rod; and why."""
    c = d.cyl
    assert c.rod_end is not None
    out, why = [], {}
    sp = spacer_z(d, z_link)
    if sp is not None:
        out.append(hardware.spacers("spacer_L", 2.0 * c.rod_end.d, c.rod_end.d + 0.2, [d.lever_local], sp[0],
                                    sp[1] - sp[0], tol=tol))
    for name, dia, xy, z0, z1, down in (("pin_L", c.rod_end.d, d.lever_local, d.zc - c.rod_end.B / 2.0 - RING_LAND,
                                         z_link + link_t, True),
                                        ("pin_P", c.CD, d.P, d.bracket_z[0], d.zc + c.EW / 2.0 + RING_LAND, False)):
        length, bought, text = pick_dowel(dia, z1 - z0)
        part = hardware.shaft(name, dia, z1 - length if down else z0, z1 if down else z0 + length, tol=tol,
                              zone="m6", xy=xy)
        if bought:
            part = replace(part, catalogue=f"ISO 2338 {dia:g} x {length:g} m6", kind="pin")
        out.append(part)
        why[name] = text
    return out, why


def drive_rings(d: Drive) -> dict[str, tables.Ring]:
    """The DIN 471 rings at pins L's and P's free ends."""
    assert d.cyl.rod_end is not None
    return {"pin_L": tables.ring("DIN 471", d.cyl.rod_end.d), "pin_P": tables.ring("DIN 471", d.cyl.CD)}


def running_fit(d: Drive, play: float) -> tuple[str, str]:
    """The rear clevis's fit on pin P: the ISO fit whose clearance holds ``play`` on m6."""
    bore, shaft = fits.nearest_clearance_fit(play, d.cyl.CD, shaft_zone="m6").split("/")
    return bore, shaft
