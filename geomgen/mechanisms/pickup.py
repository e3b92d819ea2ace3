"""Reciprocating clamp pick-up device (seed 001): four-bar, end effector, tray; one cycle.

Machine frame: x forward, y up, z across the tray row.  The four-bar and its conventions
are in ``geomgen.kinematics.fourbar``; the published frame tilt leans the frame AB away
from the tray (theta2 toward -x) and the arm swings toward the tray (+x) at pick-up,
perpendicular to the tray.  The end effector hangs from E along the arm: cylinder II's
envelope, then (lowered by its stroke) the finger cylinder and the two clamp plates with
their pads; the gripped block rides between the plates from closing to release.

The cycle (phase 0..360 deg over T): close the gripper at pick-up, swing to upright (the
return stroke), lower, open to drop the block, lift, swing back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import partial

import manifold3d as m3d
import numpy as np
import shapely

from geomgen.kinematics.fourbar import FourBar, solve_pose
from geomgen.joints.hardware import screw_length, shaft, spacers
from geomgen.mechanisms.pickup_drive import AXIAL_PLAY, Drive, bell_crank, solve_drive
from geomgen.mechanisms.pickup_fixings import Fixings, arm_points, clearance_holes, frame_plate_points, pick_fixings, \
    tapped_box
from geomgen.mechanisms.pickup_hardware import Kit, baffle, baffle_holes, drive_metrics, kit_joints, kit_pairs, \
    kit_parts, kit_poses, kit_stacks, near_pairs, small_joint_text, swept_boxes
from geomgen.mechanisms.pickup_joints import pickup_joints, pickup_stacks
from geomgen.mechanisms.pickup_clamp import clamp_goal, clamp_metrics
from geomgen.mechanisms.pickup_cycle import check_linkage, four_bar, segments, stage_values
from geomgen.mechanisms.pickup_metrics import pickup_metrics
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed
from geomgen.memo import memo
from geomgen.mechanisms import pickup_loads
from geomgen.mechanisms.registry import Mechanism, Plot, register
from geomgen.mechanisms.traces import pickup_traces
from geomgen.params.pickup import PickupParams
from geomgen.parts.shape import Box, Prism, Shape, transformed, translated
from geomgen.parts.solid import Part, extrude_plate, part_from_manifold
from geomgen.profiles.contour import Circle, Contour, PlateProfile
from geomgen.profiles.shapes import polygon_contours

LINK_COLOR = (0.2, 0.45, 0.8)
FRAME_COLOR = (0.5, 0.5, 0.55)
TRAY_COLOR = (0.8, 0.75, 0.5)
BLOCK_COLOR = (0.45, 0.3, 0.15)
EFFECTOR_COLOR = (0.3, 0.3, 0.3)
PLATE_COLOR = (0.75, 0.2, 0.2)


def _box(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> m3d.Manifold:
    size = tuple(h - l for l, h in zip(lo, hi))
    return m3d.Manifold.cube(size).translate(lo)


def _solid(name: str, m: m3d.Manifold, color, kind: str) -> Part:
    return part_from_manifold(name, m, profile=None, thickness=0.0, color=color, kind=kind)


@memo(maxsize=32)
def _box_solid(name: str, lo: tuple[float, float, float], hi: tuple[float, float, float], color, kind: str) -> Part:
    """A box lo..hi (mm) as a part with no exact shape (the tray)."""
    return _solid(name, _box(lo, hi), color, kind)


def _box_part(name: str, lo: tuple[float, float, float], hi: tuple[float, float, float], color, kind: str,
              catalogue: str = "") -> Part:
    """A box-shaped part (mm) with its exact shape; ``catalogue`` for a bought one."""
    part = part_from_manifold(name, _box(lo, hi), profile=None, thickness=0.0, color=color, kind=kind,
                              shape=Shape((Box(lo, hi),)))
    return replace(part, catalogue=catalogue)


def _link(name: str, length: float, width: float, bores: list[tuple[float, float]], bore_d: float,
          thickness: float, z0: float, tol: float, color, holes: tuple[Circle, ...] = (),
          end: tuple[float, float] | None = None) -> Part:
    """A link plate along local -y (arm) or +x, with round ends, pin bores and screw ``holes``,
    from the first bore to ``end`` (the last bore where None)."""
    poly = shapely.LineString([bores[0], bores[-1] if end is None else end]).buffer(width / 2.0, quad_segs=16)
    outer, _ = polygon_contours(poly)
    prof = PlateProfile(outer, circles=tuple(Circle(x, y, bore_d / 2.0) for x, y in bores) + holes, label=name)
    part = extrude_plate(name, prof, thickness, tol=tol, color=color, kind="link")
    v = part.vertices.copy()
    v[:, 2] += z0
    shape = None if part.shape is None else translated(part.shape, (0.0, 0.0, z0))
    return replace(part, vertices=v, shape=shape)


PIN_D = 8.0
"""Pin diameter of the four-bar's joints, mm (bores add ``effector.fit_clearance``)."""
LINK_T = 6.0
"""Thickness of the frame plate, crank, follower and arm, mm."""
Z_LINK, Z_ARM = -6.5, 0.5
"""Lateral (z) position of the crank and follower, and of the arm, mm; the frame plate lies under
cylinder I's drive layer below the crank (``Drive.z_frame``)."""
FRAME_W, LINK_W, ARM_W = 30.0, 20.0, 24.0
"""Widths of the frame plate, of the crank and follower, and of the arm, mm."""
CYL2_HALF, CYL2_LEN = 15.0, 60.0
"""Cylinder II's envelope: half its section and its length along the arm, mm."""
MOUNT_GAP = 0.0
"""Between the arm's face and cylinder II's envelope, which is screwed to it, mm."""
BOLT_INSET = 8.0
"""The clamp plate's screws' distance from the plate's root, mm (their thread: ``[hardware] screw``)."""
ARM_TAIL = 45.0
"""The arm runs on past E by this, beside cylinder II's flange, to carry the flange's screws, mm."""
PAD_OVER = 5.0
"""How far a pad reaches past the gripped block along the arm, mm."""
STEM_R, STEM_SEGMENTS = 3.0, 32
"""The seedling stem above a block (``block.stem`` high): its radius (mm) and facets."""
TRAY_GAP = 0.5
"""Gap between the held block's far face and the tray surface at pick-up, mm."""
TRAY_HALF_X, TRAY_T, TRAY_HALF_Z = 150.0, 3.0, 200.0
"""The tray's half length across the row, its thickness and its half length along the row, mm."""
BAFFLE_HALF_X, BAFFLE_H, BAFFLE_T = 30.0, 30.0, 2.0
"""A tray baffle's half length, height and thickness, mm."""
SIDES = (("left", -1.0), ("right", 1.0))


@dataclass(frozen=True)
class Layout:
    """Where the pick-up's parts sit, from the linkage and the tray (mm, rad).

    Attributes:
        fb: the four-bar.  branch: its assembly branch.  working: its poses between pick-up
            and upright.  psi_pick: the arm angle at pick-up, rad.  A: the follower's pivot.
        zc: the effector's and the tray row's mid plane.  y_tip: the plate tips along the
            arm from E.  y_s: the tray surface in the tray frame.  E_pick: E at pick-up.
    """

    fb: FourBar
    branch: int
    working: dict
    psi_pick: float
    A: tuple[float, float]
    zc: float
    y_tip: float
    y_s: float
    E_pick: np.ndarray
    drive: Drive
    fix: Fixings


def _layout(p: PickupParams) -> Layout:
    fb = four_bar(p)
    psi_pick = math.radians(p.linkage.tray_angle)
    branch, working = check_linkage(p, fb, psi_pick)
    y_tip = -CYL2_LEN - p.effector.body[1] - p.effector.plate_length
    pose_pick = solve_pose(fb, np.array([psi_pick]), branch)
    assert pose_pick is not None                   # the working range holds the pick-up pose
    A = (float(fb.A[0]), float(fb.A[1]))
    drive = solve_drive(p, working["phi"], link_w=LINK_W, z_link=Z_LINK, link_t=LINK_T)
    ef, hw = p.effector, p.hardware
    fix = pick_fixings(hw.frame_screw, hw.screw, frame_w=FRAME_W, arm_w=ARM_W, plate_w=ef.plate_width,
                       inset=BOLT_INSET, grip_gap=p.block.edge + 2.0 * ef.pad, stem_r=STEM_R,
                       tab_room=BAFFLE_HALF_X - p.block.edge / 2.0 - 1.0)
    # cylinder II's flange is screwed to the arm's face: the effector's mid plane lies its half
    # section off that face, so that its envelope stands beside the arm, not through it
    return Layout(fb, branch, working, psi_pick, A, Z_ARM + LINK_T + MOUNT_GAP + CYL2_HALF, y_tip,
                  y_tip - TRAY_GAP + p.linkage.tray_offset, pose_pick["E"][0], drive, fix)


def _linkage_parts(p: PickupParams, lay: Layout) -> list[Part]:
    """Frame plate, crank, follower and arm, cut from plate with pin bores, and the four pins:
    O and A pressed into the frame plate, C and D into the arm (their bores the pin's own, H7),
    the crank and the follower turning on them (bores with the template's play), O and A in
    spacer sleeves across cylinder I's drive layer."""
    lk, tol = p.linkage, p.output.tolerance
    bore = PIN_D + p.effector.fit_clearance
    z_frame = lay.drive.z_frame
    frame = _link("frame_plate", lk.l4, FRAME_W, [(0.0, 0.0), lay.A], PIN_D, LINK_T, z_frame, tol, FRAME_COLOR,
                  tuple(clearance_holes(lay.fix.frame, frame_plate_points(lk.l1, lk.l4, lay.A, LINK_W,
                                                                          lay.fix.frame))))
    arm = _link("arm", lk.l5, ARM_W, [(0.0, 0.0), (0.0, -lk.l2), (0.0, -lk.l5)], PIN_D, LINK_T, Z_ARM, tol,
                LINK_COLOR, tuple(clearance_holes(lay.fix.small, arm_points(lk.l5))), (0.0, -lk.l5 - ARM_TAIL))
    pins = [shaft(f"pin_{n}", PIN_D, z0, z1, tol=tol, zone="m6", xy=xy) for n, xy, z0, z1 in (
        ("O", (0.0, 0.0), z_frame, Z_LINK + LINK_T), ("A", lay.A, z_frame, Z_LINK + LINK_T),
        ("C", (0.0, 0.0), Z_LINK, Z_ARM + LINK_T), ("D", (0.0, -lk.l2), Z_LINK, Z_ARM + LINK_T))]
    return [frame, bell_crank(lay.drive, lk.l1, LINK_W, bore, LINK_T, Z_LINK, tol, LINK_COLOR),
            _link("follower", lk.l3, LINK_W, [(0.0, 0.0), (lk.l3, 0.0)], bore, LINK_T, Z_LINK, tol, LINK_COLOR),
            arm, *pins, *(spacers(f"spacer_{n}", 2.0 * PIN_D, PIN_D + 0.2, [xy], z0, z1 - z0, tol=tol)
                          for n, xy in (("O", (0.0, 0.0)), ("A", lay.A)) for z0, z1 in (_spacer_z(lay.drive),))]


def _spacer_z(d: Drive) -> tuple[float, float]:
    """Pins O's and A's spacer sleeves across the drive layer: on the frame plate, the play under
    the crank and the follower (mm)."""
    return d.z_layer, Z_LINK - AXIAL_PLAY


def _clamp_plates(p: PickupParams, lay: Layout) -> list[Part]:
    """The two clamp plates, cut flat and stood on edge, each with its soft pad."""
    ef, zc, y_tip, w = p.effector, lay.zc, lay.y_tip, p.effector.plate_width
    # a clamp plate is cut flat: its profile lies in (u, v) = (along the arm from the tip, across
    # the row), with two bores where it bolts to the finger's jaw, and it is stood up on edge
    hole_r = lay.fix.small.hole_medium / 2.0
    rect = Contour(np.array([[0.0, -w / 2], [ef.plate_length, -w / 2], [ef.plate_length, w / 2], [0.0, w / 2]]),
                   np.zeros(4))
    plate_prof = PlateProfile(rect, circles=(Circle(ef.plate_length - BOLT_INSET, -w / 4, hole_r),
                                             Circle(ef.plate_length - BOLT_INSET, w / 4, hole_r)),
                              label="clamp_plate")
    flat = extrude_plate("clamp_plate", plate_prof, ef.plate_thickness, tol=p.output.tolerance, color=PLATE_COLOR,
                         kind="plate")
    stand = np.array([[0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 0.0, y_tip], [0.0, 1.0, 0.0, zc], [0.0, 0.0, 0.0, 1.0]])
    out = []
    for side, sgn in SIDES:
        # local x = 0 at the plate's inner face; placed at +-gap/2 by the motion
        v = flat.vertices
        x = v[:, 2] if sgn > 0 else -v[:, 2]
        stood = np.column_stack([x, y_tip + v[:, 0], zc + v[:, 1]])
        faces = flat.faces if sgn > 0 else flat.faces[:, ::-1]
        # the same placement without a mirror: the plate spans -t..0 in its own z on the left
        z0 = 0.0 if sgn > 0 else -ef.plate_thickness
        shape = transformed(Shape((Prism(plate_prof, z0, ef.plate_thickness),)), stand)
        out.append(replace(flat, name=f"clamp_plate_{side}", vertices=np.ascontiguousarray(stood),
                           faces=np.ascontiguousarray(faces), shape=shape))
        # the soft pad on the plate's inner face, over the block's height and a little more
        lo = (-ef.pad if sgn > 0 else 0.0, y_tip, zc - w / 2)
        hi = (0.0 if sgn > 0 else ef.pad, y_tip + p.block.edge + PAD_OVER, zc + w / 2)
        out.append(_box_part(f"pad_{side}", lo, hi, (0.1, 0.1, 0.1), "pad"))
    return out


def _effector_parts(p: PickupParams, lay: Layout) -> list[Part]:
    """Cylinder II's (its flange tapped for the arm's screws) and the finger cylinder's envelopes
    (bought), the clamp plates and pads."""
    ef, zc = p.effector, lay.zc
    # its flange's tapped holes for the arm's screws (from the arm's lower face up through the arm)
    s = lay.fix.small
    cyl2 = tapped_box("cylinder_II", (-CYL2_HALF, -CYL2_LEN, zc - CYL2_HALF), (CYL2_HALF, 0.0, zc + CYL2_HALF), s,
                      [(x, y + p.linkage.l5) for x, y in arm_points(p.linkage.l5)], zc - CYL2_HALF,
                      Z_ARM + screw_length(s, LINK_T, tapped=True), tol=p.output.tolerance, color=EFFECTOR_COLOR,
                      kind="envelope", catalogue=f"guide cylinder (cylinder II), stroke {ef.drop_stroke:g} mm, "
                                                 f"envelope {2 * CYL2_HALF:g} x {CYL2_LEN:g} x {2 * CYL2_HALF:g} mm")
    bx, by, bz = ef.body
    finger = _box_part("finger_cylinder", (-bx / 2, -CYL2_LEN - by, zc - bz / 2), (bx / 2, -CYL2_LEN, zc + bz / 2),
                       EFFECTOR_COLOR, "envelope",
                       catalogue=f"parallel finger cylinder, SMC MHZ2-20 class, bore {ef.bore:g} mm, "
                                 f"envelope {bx:g} x {by:g} x {bz:g} mm")
    return [cyl2, finger, *_clamp_plates(p, lay)]


def _block(name: str, p: PickupParams, y0: float, z: float) -> Part:
    """A substrate block from y0 along +y with its stem, centred on z (mm)."""
    return _block_part(name, p.block.edge, p.block.stem, y0, z)


@memo(maxsize=64)
def _block_part(name: str, e: float, stem: float, y0: float, z: float) -> Part:
    """A block of edge ``e`` from y0 along +y with a stem ``stem`` long, centred on z (mm)."""
    m = _box((-e / 2, y0, z - e / 2), (e / 2, y0 + e, z + e / 2)) + \
        m3d.Manifold.cylinder(stem, STEM_R, STEM_R, STEM_SEGMENTS).rotate((90.0, 0.0, 0.0)).translate(
            (0.0, y0 + e + stem, z))
    return _solid(name, m, BLOCK_COLOR, "block")


def _tray_parts(p: PickupParams, lay: Layout) -> tuple[list[Part], list[str]]:
    """The gripped block, and the tray at pick-up with its neighbouring blocks and baffles;
    returns the parts and the names of those fixed with the tray."""
    zc, y_s, pitch = lay.zc, lay.y_s, p.block.pitch
    tray = _box_solid("tray", (-TRAY_HALF_X, y_s - TRAY_T, zc - TRAY_HALF_Z), (TRAY_HALF_X, y_s, zc + TRAY_HALF_Z),
                      TRAY_COLOR, "tray")
    neighbours = [_block(f"tray_block_{'p' if k > 0 else 'm'}{abs(k)}", p, y_s, zc + k * pitch)
                  for k in (-2, -1, 1, 2)]
    baffles = [baffle(f"baffle_{side}", (-BAFFLE_HALF_X, y_s, zc + sgn * pitch / 2 - BAFFLE_T / 2),
                      (BAFFLE_HALF_X, y_s + BAFFLE_H, zc + sgn * pitch / 2 + BAFFLE_T / 2), lay.fix.small, sgn,
                      FRAME_COLOR, p.output.tolerance)[0] for side, sgn in SIDES]
    fixed_parts = [tray, *neighbours, *baffles]
    return [_block("gripped_block", p, lay.y_tip, zc), *fixed_parts], [q.name for q in fixed_parts]


def _pose(lay: Layout, st: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The four-bar's pose at the stages' arm angles ``st`` (``stage_values``)."""
    pose = solve_pose(lay.fb, st["psi"], lay.branch)
    if pose is None:
        raise ValueError("four-bar out of reach within the cycle")
    return pose


def crank_angle(p: PickupParams, lay: Layout, phase_deg: np.ndarray) -> np.ndarray:
    """(n,) rad: the crank's angle at the phases (n,) deg, as ``pickup_motion`` turns it."""
    return _pose(lay, stage_values(p, np.asarray(phase_deg, dtype=float)))["phi"]


def pickup_motion(p: PickupParams, lay: Layout, tray_parts: tuple[str, ...], kit: Kit | None, phase_deg: np.ndarray
                  ) -> dict[str, Poses]:
    """Every part's poses at the phases (n,) deg: the four-bar, cylinder I following the crank,
    the effector on the arm, the block held from closing to release, the tray fixed, each
    fixing's screws with the part they hold."""
    fb, A = lay.fb, lay.A
    ph = np.asarray(phase_deg, dtype=float)
    n = len(ph)
    st = stage_values(p, ph)
    pose = _pose(lay, st)
    zero = np.zeros(n)
    u = fb.arm_dir(st["psi"])
    psi_deg = np.degrees(st["psi"])
    out = {"frame_plate": fixed((0.0, 0.0, 0.0), 0.0, n), "pin_O": fixed((0.0, 0.0, 0.0), 0.0, n),
           "pin_A": fixed((0.0, 0.0, 0.0), 0.0, n), "spacer_O": fixed((0.0, 0.0, 0.0), 0.0, n),
           "spacer_A": fixed((0.0, 0.0, 0.0), 0.0, n),
           "crank": Poses(np.zeros((n, 3)), np.degrees(pose["phi"])),
           "follower": Poses(np.tile([A[0], A[1], 0.0], (n, 1)),
                             np.degrees(np.arctan2(pose["D"][:, 1] - A[1], pose["D"][:, 0] - A[0]))),
           "arm": Poses(np.column_stack([pose["C"], zero]), psi_deg),
           "pin_C": Poses(np.column_stack([pose["C"], zero]), psi_deg),
           "pin_D": Poses(np.column_stack([pose["C"], zero]), psi_deg),
           "cylinder_II": Poses(np.column_stack([pose["E"], zero]), psi_deg)}
    eff = pose["E"] + u * st["ext"][:, None]
    out["finger_cylinder"] = Poses(np.column_stack([eff, zero]), psi_deg)
    side_dir = np.column_stack([np.cos(st["psi"]), np.sin(st["psi"])])     # local +x
    for side, sgn in SIDES:
        off = eff + side_dir * (sgn * st["gap"] / 2.0)[:, None]
        out[f"clamp_plate_{side}"] = Poses(np.column_stack([off, zero]), psi_deg)
        out[f"pad_{side}"] = Poses(np.column_stack([off, zero]), psi_deg)
    held = st["held"]
    b_pos = np.where(held[:, None], eff, lay.E_pick[None, :])
    b_rot = np.where(held, psi_deg, math.degrees(lay.psi_pick))
    out["gripped_block"] = Poses(np.column_stack([b_pos, zero]), b_rot)
    for name in tray_parts:
        out[name] = fixed((lay.E_pick[0], lay.E_pick[1], 0.0), math.degrees(lay.psi_pick), n)
    if kit is not None:
        out.update(kit_poses(kit, pose["phi"], out["crank"], out["arm"],
                             {side: out[f"clamp_plate_{side}"] for side, _ in SIDES}, out["tray"]))
    return out


def _pairs(p: PickupParams, fixed_parts: list[str], parts: list[Part], poses: dict[str, Poses]
           ) -> tuple[list[PairSpec], int]:
    """The sweep's pairs, and how many of the drive's and the fixings' were left out because their
    parts' boxes over the cycle (``poses``, sampled each degree) stay apart: they never meet."""
    seg = {nme: (a, b) for nme, a, b in segments(p)}
    held_window = (seg["close"][1], seg["open"][0])
    movers = ["clamp_plate_left", "clamp_plate_right", "pad_left", "pad_right", "finger_cylinder", "arm", "cylinder_II"]
    pairs = [PairSpec(a, b) for a in movers for b in fixed_parts]
    pairs += [PairSpec("gripped_block", b, "clearance", None, held_window) for b in fixed_parts if b != "tray"]
    pairs += [PairSpec("gripped_block", "tray", "clearance", None, (held_window[0] + 1.0, held_window[1]))]
    # at pick-up, before closing, the open pads must clear the block standing between them
    pairs += [PairSpec(f"pad_{side}", "gripped_block", "clearance", None, (0.0, 0.0)) for side, _ in SIDES]
    pairs += [PairSpec("arm", "frame_plate"), PairSpec("finger_cylinder", "frame_plate"),
              PairSpec("clamp_plate_left", "frame_plate"), PairSpec("clamp_plate_right", "frame_plate")]
    # the pins against the links they do not join, and against what is fixed to the tray
    pins = {"pin_O": ("frame_plate", "crank"), "pin_A": ("frame_plate", "follower"),
            "pin_C": ("arm", "crank"), "pin_D": ("arm", "follower")}
    links = ("frame_plate", "crank", "follower", "arm")
    pairs += [PairSpec(pin, q) for pin, own in pins.items() for q in links if q not in own]
    pairs += [PairSpec(pin, q) for pin in ("pin_C", "pin_D") for q in fixed_parts]
    kit = kit_pairs([m for m in movers if m != "arm"], fixed_parts, held_window, "spacer_L" in poses)
    near = near_pairs(kit, swept_boxes(parts, poses))
    return pairs + near, len(kit) - len(near)


def build(p: PickupParams) -> Assembly:
    """Build the pick-up device over one cycle.

    Raises:
        GeometryError: the four-bar cannot reach both poses, or the stages do not fit the cycle.
    """
    lay = _layout(p)
    segs = segments(p)
    tray_parts, fixed_parts = _tray_parts(p, lay)
    kit = _kit(p, lay)
    parts = [*_linkage_parts(p, lay), *_effector_parts(p, lay), *tray_parts, *kit.parts]
    motion = partial(pickup_motion, p, lay, tuple(fixed_parts), kit)
    metrics, refs = pickup_metrics(p, lay.fb, lay.branch, lay.working)
    metrics["clamp"], failures = clamp_metrics(p, lay.fb, lay.branch)
    metrics["goals"] = {"clamp_holds_the_block": clamp_goal(metrics["clamp"])}
    crank_deg = np.degrees(crank_angle(p, lay, np.arange(0.0, 360.0, 0.25)))      # as the crank's poses hold it
    metrics["cylinder_I"] = drive_metrics(kit, crank_deg * DEG, metrics["crank_swing_deg"], p.effector.supply_pressure)
    derived = {"branch": lay.branch, "frame_tilt_deg": -p.linkage.theta2,
               "stages_deg": {nme: [a, b] for nme, a, b in segs},
               "A_mm": list(lay.A), "E_pick_mm": list(map(float, lay.E_pick)),
               "designed_contacts_not_swept": ["pads and plates on the gripped block (the grip)"],
               "joints_checked_not_swept": ["the pins O, A, C, D, L and P in their bores, the screws in their "
                                            "clearance holes (joint_checks)"]}
    frame_pts = frame_plate_points(p.linkage.l1, p.linkage.l4, lay.A, LINK_W, lay.fix.frame)
    small = {f"{side} clamp plate on its jaw": (small_joint_text(kit, f"clamp_screws_{side}", "the clamp plate",
                                                                 "the finger's jaw (its own tapped holes)"),
                                                 f"{lay.fix.why['small']}; heads on the plate's inner face, "
                                                 f"{BOLT_INSET:g} mm from its root")
             for side, _ in SIDES}
    small |= {f"baffle {side} on the frame": (small_joint_text(kit, f"baffle_{side}_screws", "its tabs and the tray",
                                                                "the machine frame's tapped holes"),
                                               f"{lay.fix.why['small']}; a tab at each end, on the side away "
                                               "from the gripped block") for side, _ in SIDES}
    joints = pickup_joints(PIN_D, p.effector.fit_clearance, p.linkage.l1, p.linkage.l2, p.linkage.l3, lay.A,
                           small) + tuple(kit_joints(kit, frame_pts, p.linkage.l5))
    pairs, apart = _pairs(p, fixed_parts, parts, motion(np.arange(0.0, 360.0, 1.0)))
    derived["pairs_apart_not_swept"] = apart
    return Assembly("pickup", tuple(parts), motion, tuple(pairs), derived, metrics, refs, (),
                    360.0, failures=tuple(failures), joints=joints,
                    stacks=pickup_stacks(LINK_T, lay.drive.z_frame, Z_LINK, Z_ARM, _spacer_z(lay.drive))
                    + kit_stacks(kit, Z_LINK, LINK_T))


DEG = math.pi / 180.0


def _kit(p: PickupParams, lay: Layout) -> Kit:
    """Cylinder I and the screws of every fixed joint, placed from the layout."""
    ef, lk = p.effector, p.linkage
    frame_pts = frame_plate_points(lk.l1, lk.l4, lay.A, LINK_W, lay.fix.frame)
    holes = {f"baffle_{side}": baffle_holes((-BAFFLE_HALF_X, lay.y_s, lay.zc + sgn * p.block.pitch / 2 - BAFFLE_T / 2),
                                            (BAFFLE_HALF_X, lay.y_s + BAFFLE_H,
                                             lay.zc + sgn * p.block.pitch / 2 + BAFFLE_T / 2), lay.fix.small, sgn)
             for side, sgn in SIDES}
    return kit_parts(lay.drive, lay.fix, link_t=LINK_T, z_link=Z_LINK, z_arm=Z_ARM,
                     frame_pts=frame_pts, l5=lk.l5,
                     plate=(ef.plate_thickness, lay.y_tip, ef.plate_length - BOLT_INSET, lay.zc, ef.plate_width / 4),
                     baffle_holes=holes, tray=(lay.y_s, TRAY_T), tol=p.output.tolerance, play=ef.fit_clearance)


def _plots(a: Assembly, p: PickupParams, tol: float) -> list[Plot]:
    from geomgen.export.plots import plot_pickup_path
    return [("effector_path.png", "End-effector path over the cycle (cf. seed 001, Figs. 4 and 9)",
             lambda path: plot_pickup_path(a, p, path))]


MECHANISM = register(Mechanism("pickup", PickupParams, build, _plots, traces=pickup_traces,
                              loads=pickup_loads.load_model))
