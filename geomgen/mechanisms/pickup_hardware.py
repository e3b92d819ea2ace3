"""The pick-up's drive and fixings as parts: cylinder I, its bracket and pins, and every fixed
joint's screws, with their poses, the pairs the sweep checks them in, their joint rows and stacks.

Layers (z, mm) are the pick-up's (``pickup``): the frame plate and the bracket stand on the
machine frame's face (``Drive.z_frame``); cylinder I in its drive layer above the frame plate; the
crank, its lever and the follower above it; the arm above them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d as m3d
import numpy as np

from geomgen.joints import fits, tables
from geomgen.joints.hardware import FINE
from geomgen.joints.model import FRAME, Joint, Seat
from geomgen.joints.stack import Stack, stack_of
from geomgen.mechanisms.assembly import PairSpec, Poses, fixed
from geomgen.mechanisms.pickup_drive import Drive, bracket, bracket_screw_points, cylinder_parts, drive_pins, \
    drive_poses, drive_rings, pin_length, produced_swing, running_fit, spacer_z
from geomgen.mechanisms.pickup_fixings import TAB_T, Z_TO_X, Z_TO_Y, Fixings, arm_points, clearance_holes, \
    frame_plate_points, screw_text, screws_to, turned
from geomgen.parts.shape import Box, Rod, Shape
from geomgen.memo import memo
from geomgen.parts.solid import Part, cylinder_z, part_from_manifold

FRAME_SCREWS, BRACKET_SCREWS, ARM_SCREWS = "frame_plate_screws", "cylinder_bracket_screws", "cylinder_II_screws"
SIDES = (("left", -1.0), ("right", 1.0))


@dataclass(frozen=True)
class Kit:
    """What the drive and the fixings add: the parts, the screws' places (mm) and lengths, and why."""

    drive: Drive
    fix: Fixings
    parts: tuple[Part, ...]
    lengths: dict[str, float]
    pin_why: dict[str, str]
    play: float


def frame_plate_holes(fix: Fixings, l1: float, l4: float, A: tuple[float, float], link_w: float) -> list:
    """The frame plate's clearance holes for its screws to the machine frame."""
    return clearance_holes(fix.frame, frame_plate_points(l1, l4, A, link_w, fix.frame))


def _tab(lo: tuple[float, float, float], hi: tuple[float, float, float], s: tables.Screw, sgn: float
         ) -> tuple[float, float, float]:
    """A baffle's screw tabs: their length along the wall and their z range (tray frame, mm)."""
    tab = s.dk + 2.0
    return (tab, hi[2], hi[2] + tab) if sgn > 0 else (tab, lo[2] - tab, lo[2])


def baffle_holes(lo: tuple[float, float, float], hi: tuple[float, float, float], s: tables.Screw, sgn: float
                 ) -> list[tuple[float, float]]:
    """The (x, z) centres of a baffle's two tab holes (tray frame, mm)."""
    tab, z0, z1 = _tab(lo, hi, s, sgn)
    return [(lo[0] + tab / 2.0, (z0 + z1) / 2.0), (hi[0] - tab / 2.0, (z0 + z1) / 2.0)]


@memo(maxsize=32)
def baffle(name: str, lo: tuple[float, float, float], hi: tuple[float, float, float], s: tables.Screw, sgn: float,
           color, tol: float) -> tuple[Part, tuple[tuple[float, float], ...]]:
    """A baffle wall (box lo..hi, tray frame, mm) with a screw tab on its outer side at each end,
    ``TAB_T`` thick on the tray, holed for ``s``; returns it and the tabs' hole centres (x, z)."""
    tab, z0, z1 = _tab(lo, hi, s, sgn)
    holes = baffle_holes(lo, hi, s, sgn)
    boxes = [Box(lo, hi), Box((lo[0], lo[1], z0), (lo[0] + tab, lo[1] + TAB_T, z1)),
             Box((hi[0] - tab, lo[1], z0), (hi[0], lo[1] + TAB_T, z1))]
    cuts = [Rod(s.hole_medium / 2.0, (x, lo[1] - 0.5, z), (x, lo[1] + TAB_T + 0.5, z)) for x, z in holes]
    solid = m3d.Manifold.batch_boolean([m3d.Manifold.cube(tuple(np.subtract(b.hi, b.lo))).translate(b.lo)
                                        for b in boxes], m3d.OpType.Add)
    for x, z in holes:
        hole = cylinder_z(s.hole_medium / 2.0, -0.5, TAB_T + 1.0, tol * FINE).rotate((-90.0, 0.0, 0.0))
        solid = solid - hole.translate((x, lo[1], z))
    part = part_from_manifold(name, solid, profile=None, thickness=0.0, color=color, kind="baffle",
                              shape=Shape(tuple(boxes), tuple(cuts)))
    return part, tuple(holes)


def kit_parts(drive: Drive, fix: Fixings, *, link_t: float, z_link: float, z_arm: float,
              frame_pts: list[tuple[float, float]], l5: float, plate: tuple[float, float, float, float, float],
              baffle_holes: dict[str, list[tuple[float, float]]], tray: tuple[float, float],
              tol: float, play: float) -> Kit:
    """Cylinder I, its bracket and pins, and the screws (each in the frame of the part it moves with).
    ``plate`` = (thickness, y_tip, length - inset, zc, width/4) of the clamp plates; ``tray`` = (y_s,
    tray thickness); ``baffle_holes`` each baffle's tab holes (x, z) in the tray frame (mm)."""
    f, s = fix.frame, fix.small
    b_pts = bracket_screw_points(drive, f.dk)
    parts = [*cylinder_parts(drive, play=play, tol=tol), bracket(drive, clearance_holes(f, b_pts), tol=tol)]
    pins, pin_why = drive_pins(drive, z_link=z_link, link_t=link_t, tol=tol)
    parts += pins
    bz0, bz1 = drive.bracket_z
    parts += [screws_to(FRAME_SCREWS, f, frame_pts, drive.z_layer, link_t, tol=tol),
              screws_to(BRACKET_SCREWS, f, b_pts, bz1, bz1 - bz0, tol=tol),
              screws_to(ARM_SCREWS, s, arm_points(l5), z_arm, link_t, tol=tol, up=False)]
    t, y_tip, u_hole, zc, v_hole = plate
    for side, sgn in SIDES:
        # built along z with heads on z = 0 and shanks up, turned so that z runs out through the plate
        pts = [(y_tip + u_hole, sgn * (zc + v)) for v in (-v_hole, v_hole)]
        built = screws_to(f"clamp_screws_{side}", s, pts, 0.0, t, tol=tol, up=False)
        parts.append(turned(built, Z_TO_X[sgn]))
    y_s, tray_t = tray
    for name, holes in baffle_holes.items():
        built = screws_to(f"{name}_screws", s, [(x, -z) for x, z in holes], y_s + TAB_T, TAB_T + tray_t, tol=tol)
        parts.append(turned(built, Z_TO_Y))
    lengths = {q.name: float(q.catalogue.split("x")[-1]) for q in parts if q.kind == "screw"}
    return Kit(drive, fix, tuple(parts), lengths, pin_why, play)


def kit_poses(kit: Kit, phi: np.ndarray, crank: Poses, arm: Poses, plates: dict[str, Poses], tray: Poses
              ) -> dict[str, Poses]:
    """Each added part's poses at crank angles ``phi`` (n,) rad, from those of the parts they move with."""
    n = len(phi)
    out = drive_poses(kit.drive, phi)
    for name in ("cylinder_bracket", "pin_P", FRAME_SCREWS, BRACKET_SCREWS):
        out[name] = fixed((0.0, 0.0, 0.0), 0.0, n)
    out["pin_L"] = crank
    if any(q.name == "spacer_L" for q in kit.parts):
        out["spacer_L"] = crank
    out[ARM_SCREWS] = arm
    for side, _ in SIDES:
        out[f"clamp_screws_{side}"] = plates[side]
    for side, _ in SIDES:
        out[f"baffle_{side}_screws"] = tray
    return out


def kit_pairs(effector: list[str], fixed_parts: list[str], held: tuple[float, float], spacer_l: bool
              ) -> list[PairSpec]:
    """The sweep's pairs for the added parts: cylinder I, its rod and pin L against every part they
    do not join (the lever and the bracket included: they pass beside them); the bracket, pin P and
    the frame's screws against every moving part; the arm's, plates' and baffles' screws against
    what they pass.  ``effector``: the effector's moving parts; ``held``: the block's held window;
    ``spacer_l``: whether pin L carries a spacer sleeve."""
    drive_moving = ["cylinder_I", "cylinder_I_rod", "pin_L", *(["spacer_L"] if spacer_l else [])]
    own = {"cylinder_I": {"cylinder_I_rod", "pin_P"}, "cylinder_I_rod": {"cylinder_I", "pin_L", "spacer_L"},
           "pin_L": {"crank", "cylinder_I_rod", "spacer_L"}, "spacer_L": {"crank", "pin_L", "cylinder_I_rod"}}
    linkage = ["crank", "follower", "arm", "pin_C", "pin_D", *effector, ARM_SCREWS,
               *(f"clamp_screws_{side}" for side, _ in SIDES)]
    still = ["frame_plate", "pin_O", "pin_A", "spacer_O", "spacer_A", "cylinder_bracket", "pin_P", FRAME_SCREWS,
             BRACKET_SCREWS, *fixed_parts, *(f"baffle_{side}_screws" for side, _ in SIDES)]
    pairs = [PairSpec(a, b) for a in drive_moving for b in linkage + still if b not in own[a]]
    pairs += [PairSpec(a, b) for a in ("cylinder_bracket", "pin_P", FRAME_SCREWS, BRACKET_SCREWS) for b in linkage]
    pairs += [PairSpec("cylinder_I", b) for b in ("pin_L", *(["spacer_L"] if spacer_l else []))]
    pairs += [PairSpec(ARM_SCREWS, b) for b in ("crank", "follower", "frame_plate", "pin_O", "pin_A", *fixed_parts)]
    for side, _ in SIDES:
        pairs += [PairSpec(f"clamp_screws_{side}", b) for b in ("frame_plate", *fixed_parts)]
        pairs += [PairSpec(f"baffle_{side}_screws", b) for b in effector + [f"clamp_screws_{q}" for q, _ in SIDES]]
        pairs += [PairSpec(f"baffle_{side}_screws", "gripped_block", "clearance", None, (0.0, held[1]))]
    seen, out = set(), []
    for q in pairs:
        key = frozenset((q.a, q.b))
        if key not in seen and q.a != q.b:
            seen.add(key)
            out.append(q)
    return out


def _screw_seats(name: str, pts: list[tuple[float, float]], s: tables.Screw, in_part: str) -> tuple[Seat, ...]:
    return tuple(Seat(name, p, s.d / 2.0, in_part, (s.hole_medium - s.d) / 2.0) for p in pts)


def kit_joints(kit: Kit, frame_pts: list[tuple[float, float]], l5: float) -> list[Joint]:
    """The joint rows of cylinder I and of every fixed joint's screws, with their seats."""
    d, f, s, ln = kit.drive, kit.fix.frame, kit.fix.small, kit.lengths
    c = d.cyl
    assert c.rod_end is not None
    e = c.rod_end
    b_pts = bracket_screw_points(d, f.dk)
    press = ("H7", "m6")
    bore, shaft = running_fit(d, kit.play)
    c_min = fits.fit_clearance(bore, shaft, c.CD)[0] / 1000.0
    frame_into = f"the machine frame's tapped {f.thread} holes (tap drill D{f.tap_drill:g})"
    L = d.lever_local
    return [
        Joint("frame plate on the frame", ("frame_plate", FRAME), "fixed",
              screw_text(4, f, ln[FRAME_SCREWS], "the frame plate", frame_into),
              why=f"{kit.fix.why['frame']}; two rows across the plate between the crank's reach and the "
                  f"follower's hub", seats=_screw_seats(FRAME_SCREWS, frame_pts, f, "frame_plate")),
        Joint("cylinder I's bracket on the frame", ("cylinder_bracket", FRAME), "fixed",
              screw_text(2, f, ln[BRACKET_SCREWS], "the bracket", frame_into),
              why=f"{kit.fix.why['frame']}; behind pin P, away from the cylinder",
              seats=_screw_seats(BRACKET_SCREWS, b_pts, f, "cylinder_bracket")),
        Joint("pin P in cylinder I's bracket", ("pin_P", "cylinder_bracket"), "fixed",
              f"pin D{c.CD:g} m6, pressed in (H7), a DIN 471 {c.CD:g} ring at its free end", press, c.CD, c.CD,
              fits.fit_clearance(*press, c.CD), kit.pin_why["pin_P"], (Seat("pin_P", d.P, c.CD / 2.0,
                                                                          "cylinder_bracket", 0.0),)),
        Joint("cylinder I on pin P", ("cylinder_I", "pin_P"), "revolute",
              f"{c.designation(d.stroke)}: its rear clevis (CD {c.CD:g}, EW {c.EW:g}) on pin P", (bore, shaft),
              c.CD, c.CD, fits.fit_clearance(bore, shaft, c.CD), f"{d.why['cylinder']}; {d.why['pivot']}",
              (Seat("pin_P", d.P, c.CD / 2.0, "cylinder_I", c_min / 2.0),)),
        Joint("cylinder I's rod in its barrel", ("cylinder_I_rod", "cylinder_I"), "slider",
              f"the cylinder's own guide, stroke {d.stroke:g} mm", why=d.why["stroke"]),
        Joint("pin L in the lever", ("pin_L", "crank"), "fixed",
              f"pin D{e.d:g} m6, pressed in (H7), a DIN 471 {e.d:g} ring at its free end", press, e.d, e.d,
              fits.fit_clearance(*press, e.d), f"{kit.pin_why['pin_L']}; {d.why['lever']}",
              (Seat("pin_L", L, e.d / 2.0, "crank", 0.0),)),
        Joint("cylinder I's rod end on pin L", ("cylinder_I_rod", "pin_L"), "revolute",
              f"{e.designation} on the rod's {c.KK} thread: its inner ring on pin L (H7/m6), turning in its "
              "spherical bearing", press, e.d, e.d, fits.fit_clearance(*press, e.d),
              "the rod end's pin follows the lever's pin at every phase",
              (Seat("pin_L", L, e.d / 2.0, "cylinder_I_rod", 0.0),)),
        Joint("cylinder II on the arm", ("cylinder_II", "arm"), "fixed",
              screw_text(4, s, ln[ARM_SCREWS], "the arm", "cylinder II's flange (its own tapped holes)"),
              why=f"{kit.fix.why['small']}; two rows on the arm's tail beside the flange",
              seats=_screw_seats(ARM_SCREWS, arm_points(l5), s, "arm")),
        *screw_rows(kit),
    ]


def screw_rows(kit: Kit) -> list[Joint]:
    """Each set of screws (and pin L's spacer) joined to the part it holds, so that the joint graph
    reaches it from the frame."""
    held = {FRAME_SCREWS: "frame_plate", BRACKET_SCREWS: "cylinder_bracket", ARM_SCREWS: "arm",
            **{f"clamp_screws_{side}": f"clamp_plate_{side}" for side, _ in SIDES},
            **{f"baffle_{side}_screws": f"baffle_{side}" for side, _ in SIDES}}
    out = [Joint(f"{q.name.replace('_', ' ')}", (q.name, held[q.name]), "fixed", f"{q.count} x {q.catalogue}",
                 why=f"they hold the {held[q.name].replace('_', ' ')}") for q in kit.parts if q.name in held]
    if any(q.name == "spacer_L" for q in kit.parts):
        out.append(Joint("spacer on pin L", ("spacer_L", "pin_L"), "fixed", "a sleeve on pin L over the rod end",
                         why="it holds the rod end down on its ring, at the drive layer's mid plane"))
    for pin, turns in (("O", "crank"), ("A", "follower")):
        out.append(Joint(f"spacer on pin {pin}", (f"spacer_{pin}", f"pin_{pin}"), "fixed",
                         f"a sleeve on pin {pin} across the drive layer",
                         why=f"it holds the {turns} up off the frame plate, above cylinder I's layer"))
    return out


def small_joint_text(kit: Kit, name: str, through: str, into: str) -> str:
    """The element of a joint held by the small screws ``name`` (2 each)."""
    return screw_text(2, kit.fix.small, kit.lengths[name], through, into)


def kit_stacks(kit: Kit, z_link: float, link_t: float) -> tuple[Stack, ...]:
    """Pins L's and P's axial stacks, mm."""
    d, rings = kit.drive, drive_rings(kit.drive)
    c = d.cyl
    assert c.rod_end is not None
    e = c.rod_end
    top = {q.name: float(q.vertices[:, 2].max()) for q in kit.parts if q.name == "pin_P"}
    eye0 = d.zc - e.B / 2.0
    rear0 = d.zc - c.EW / 2.0
    bottom = float(next(q for q in kit.parts if q.name == "pin_L").vertices[:, 2].min())
    sp = spacer_z(d, z_link)
    spacer = [] if sp is None else [("spacer sleeve", *sp)]
    return (stack_of("pin_L", [("ring", bottom, eye0, rings["pin_L"].designation), ("rod end", eye0, eye0 + e.B),
                               *spacer, ("lever (pressed)", z_link, z_link + link_t)]),
            stack_of("pin_P", [("bracket (pressed)", *d.bracket_z), ("rear clevis", rear0, rear0 + c.EW),
                               ("ring", rear0 + c.EW, top["pin_P"], rings["pin_P"].designation)]))


def drive_metrics(kit: Kit, phi_cycle: np.ndarray, template_swing_deg: float, pressure_mpa: float) -> dict:
    """Cylinder I's figures for report.json: designation, bore, stroke, lever radius, the crank swing
    its stroke produces beside the template's, and its pin-to-pin lengths over the cycle."""
    d = kit.drive
    c = d.cyl
    length = pin_length(d, phi_cycle)
    arm = d.r * math.cos(d.swing / 2.0)
    return {"designation": c.designation(d.stroke), "bore_mm": c.bore, "stroke_mm": d.stroke,
            "rod_end": c.rod_end.designation if c.rod_end else "", "lever_radius_mm": d.r,
            "pivot_P_mm": list(d.P), "closed_length_mm": d.closed, "extended_length_mm": d.closed + d.stroke,
            "length_over_cycle_mm": [float(length.min()), float(length.max())],
            "crank_swing_produced_deg": produced_swing(d), "crank_swing_template_deg": template_swing_deg,
            "least_lever_arm_mm": arm,
            "push_force_N": c.force(pressure_mpa), "pull_force_N": c.force(pressure_mpa, pull=True),
            "least_torque_N_m": c.force(pressure_mpa, pull=True) * arm / 1000.0, "why": dict(d.why)}


def tab_room(baffle_half_x: float, edge: float) -> float:
    """Room along a baffle past the block's end for a screw tab, mm."""
    return baffle_half_x - edge / 2.0 - 1.0


APART_MM = 5.0
"""Least gap between two parts' swept boxes for their pair to be left out of the sweep, mm."""


def swept_boxes(parts: tuple[Part, ...] | list[Part], poses: dict[str, Poses]) -> dict[str, np.ndarray]:
    """Each part's box over the cycle (2, 3) mm: its own box's corners placed at every sampled
    pose, grown by the farthest any corner moves between two samples (the motion is in the xy
    plane: a corner between two samples lies within that of both)."""
    if not parts:
        return {}
    lo = np.array([q.vertices.min(axis=0) for q in parts])                 # (p, 3) each part's own box
    hi = np.array([q.vertices.max(axis=0) for q in parts])
    c = np.stack([poses[q.name].cos_sin[0] for q in parts])[:, :, None]     # (p, n, 1)
    s = np.stack([poses[q.name].cos_sin[1] for q in parts])[:, :, None]
    t = np.stack([poses[q.name].translate for q in parts])                  # (p, n, 3)
    cx = np.stack([lo[:, 0], lo[:, 0], hi[:, 0], hi[:, 0]], axis=1)[:, None, :]   # (p, 1, 4) corners
    cy = np.stack([lo[:, 1], hi[:, 1], lo[:, 1], hi[:, 1]], axis=1)[:, None, :]
    wx = c * cx - s * cy + t[:, :, 0:1]                                     # (p, n, 4), mm
    wy = s * cx + c * cy + t[:, :, 1:2]
    if wx.shape[1] > 1:
        step = np.sqrt(np.diff(wx, axis=1) ** 2 + np.diff(wy, axis=1) ** 2).max(axis=(1, 2))
    else:
        step = np.zeros(len(parts))
    z0 = (lo[:, 2][:, None] + t[:, :, 2]).min(axis=1)
    z1 = z0 + hi[:, 2] - lo[:, 2]
    box = np.stack([np.column_stack([wx.min(axis=(1, 2)) - step, wy.min(axis=(1, 2)) - step, z0]),
                    np.column_stack([wx.max(axis=(1, 2)) + step, wy.max(axis=(1, 2)) + step, z1])], axis=1)  # (p, 2, 3)
    return {q.name: box[i] for i, q in enumerate(parts)}


def near_pairs(pairs: list[PairSpec], boxes: dict[str, np.ndarray]) -> list[PairSpec]:
    """The pairs whose parts' swept boxes (``swept_boxes``) come within ``APART_MM``; the others
    never meet over the cycle."""
    if not pairs:
        return []
    a = np.array([boxes[q.a] for q in pairs])                   # (k, 2, 3)
    b = np.array([boxes[q.b] for q in pairs])
    near = np.all(a[:, 0] <= b[:, 1] + APART_MM, axis=1) & np.all(b[:, 0] <= a[:, 1] + APART_MM, axis=1)
    return [q for q, keep in zip(pairs, near) if keep]
