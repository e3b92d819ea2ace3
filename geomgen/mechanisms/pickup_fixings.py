"""The pick-up's fixed joints screwed: which ISO 4762 screws, where, their holes and solids.

Two threads (``[hardware]``): the frame screws hold the frame plate and cylinder I's bracket to the
machine frame, through ISO 273 medium clearance holes into the frame's own tapped holes; the small
screws hold cylinder II's flange to the arm (through the arm into the flange's tapped holes), the
clamp plates to the finger cylinder's jaws (through the plate into the jaw's tapped holes, heads on
the plate's inner face) and the baffles to the machine frame (through a tab at each end of the
baffle and through the tray).  Each solid is a bought set of screws with its count.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import manifold3d as m3d
import numpy as np

from geomgen.joints import hardware, tables
from geomgen.joints.select import pick_screw
from geomgen.params.errors import GeometryError
from geomgen.parts.shape import Box, Rod, Shape, transformed
from geomgen.memo import memo
from geomgen.parts.solid import Part, cylinder_z, part_from_manifold
from geomgen.profiles.contour import Circle

EDGE_ROOM = 1.0
"""Least material between a screw head and a plate's edge, or between two heads, mm."""
STEM_ROOM = 1.0
"""Least gap between a clamp plate's screw head and the seedling's stem, mm."""
ARM_SCREW_X = 7.0
"""Cylinder II's flange screws either side of the arm's centre line, mm."""
ARM_SCREW_Y = (14.0, 42.0)
"""Cylinder II's flange screws below E along the arm, mm (the flange spans its 60 mm envelope)."""
TAB_T = 3.0
"""Thickness of a baffle's screw tab on the tray, mm."""
TAP_DEEPER = 1.0
"""How far a tapped hole is drilled past the screw's end, mm."""


@dataclass(frozen=True)
class Fixings:
    """The two screw threads picked and why (``frame``: to the machine frame; ``small``: the rest)."""

    frame: tables.Screw
    small: tables.Screw
    why: dict[str, str]


def _frame_misfit(s: tables.Screw, plate_w: float) -> str | None:
    if 2.0 * s.dk + 3.0 * EDGE_ROOM > plate_w:
        return f"two D{s.dk:g} heads side by side do not fit the {plate_w:g} mm frame plate with {EDGE_ROOM:g} mm room"
    return None


def _small_misfit(s: tables.Screw, *, arm_w: float, plate_w: float, inset: float, grip_gap: float,
                  stem_r: float, tab_room: float) -> str | None:
    if s.dk / 2.0 + ARM_SCREW_X > arm_w / 2.0 - EDGE_ROOM / 2.0:
        return (f"its D{s.dk:g} heads, {ARM_SCREW_X:g} mm either side of the arm's centre line, overhang the "
                f"{arm_w:g} mm arm")
    if s.hole_medium / 2.0 > inset - EDGE_ROOM or s.dk > plate_w / 2.0 - EDGE_ROOM:
        return (f"its heads or D{s.hole_medium:g} holes do not fit the {plate_w:g} mm clamp plate {inset:g} mm "
                "from its root")
    if grip_gap / 2.0 - s.k < stem_r + STEM_ROOM:
        return f"its {s.k:g} mm heads on the plates' inner faces reach the stem at the {grip_gap:g} mm grip"
    if s.dk + 2.0 * EDGE_ROOM > tab_room:
        return f"a baffle's tab for its D{s.dk:g} head does not fit the {tab_room:g} mm past the neighbouring block"
    return None


def pick_fixings(named_frame: str | None, named_small: str | None, *, frame_w: float, arm_w: float,
                 plate_w: float, inset: float, grip_gap: float, stem_r: float, tab_room: float) -> Fixings:
    """Pick both threads from ``[hardware]`` and the room (mm): the frame plate ``frame_w`` wide, the
    arm ``arm_w``, the clamp plates ``plate_w`` with holes ``inset`` from the root, the plates'
    ``grip_gap`` round a stem of ``stem_r``, and ``tab_room`` along a baffle past the block.

    Raises:
        GeometryError: a named thread does not fit, or none does.
    """
    try:
        frame, why_f = pick_screw(named_frame, lambda s: _frame_misfit(s, frame_w), preferred="M6",
                                  what="the screws into the machine frame")
    except ValueError as exc:
        raise GeometryError(str(exc), key="hardware.frame_screw", allowed="M8 or a smaller thread, or leave it out") \
            from None
    try:
        small, why_s = pick_screw(named_small, lambda s: _small_misfit(
            s, arm_w=arm_w, plate_w=plate_w, inset=inset, grip_gap=grip_gap, stem_r=stem_r, tab_room=tab_room),
            preferred="M4", what="the small fixings")
    except ValueError as exc:
        raise GeometryError(str(exc), key="hardware.screw", allowed="M4 or a smaller thread, or leave it out") \
            from None
    return Fixings(frame, small, {"frame": why_f, "small": why_s})


def clearance_holes(s: tables.Screw, points: list[tuple[float, float]]) -> list[Circle]:
    """ISO 273 medium clearance holes for ``s`` at ``points`` (mm)."""
    return [Circle(float(x), float(y), s.hole_medium / 2.0) for x, y in points]


def frame_plate_points(l1: float, l4: float, A: tuple[float, float], link_w: float, s: tables.Screw
                       ) -> list[tuple[float, float]]:
    """The frame plate's four screws, two rows of two across the plate between B and A: past the
    crank's reach from B and the follower's hub at A (mm)."""
    u = np.asarray(A) / float(np.hypot(*A))
    n = np.array([-u[1], u[0]])
    rows = (l1 + link_w / 2.0 + s.dk / 2.0 + 2.0 * EDGE_ROOM + 2.0, l4 - 2.0 * link_w - s.dk)
    across = link_w * 0.375 + s.dk / 4.0
    pts = [u * a + n * b for a in rows for b in (-across, across)]
    return [(float(q[0]), float(q[1])) for q in pts]


def arm_points(l5: float) -> list[tuple[float, float]]:
    """Cylinder II's four flange screws in the arm's frame (C at the origin, E at (0, -l5)), mm."""
    return [(sx * ARM_SCREW_X, -l5 - dy) for dy in ARM_SCREW_Y for sx in (-1.0, 1.0)]


def screws_to(name: str, s: tables.Screw, points: list[tuple[float, float]], z_head: float, grip: float, *,
              tol: float, up: bool = True) -> Part:
    """A set of ``s`` screws along z, heads on z_head, through ``grip`` into tapped holes (mm)."""
    length = hardware.screw_length(s, grip, tapped=True)
    return hardware.screws(name, s, length, points, z_head, tol=tol, up=up, grip=grip)


def turned(part: Part, m: np.ndarray) -> Part:
    """``part`` (built along z) turned by the rotation ``m`` (3 x 3) into its placed frame."""
    v = np.ascontiguousarray(part.vertices @ m.T)
    m4 = np.eye(4)
    m4[:3, :3] = m
    return replace(part, vertices=v, shape=None if part.shape is None else transformed(part.shape, m4))


Z_TO_Y = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
"""(X, Y, Z) -> (X, Z, -Y): a screw built along z turned to stand along y (the tray's normal)."""
Z_TO_X = {1.0: np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
          -1.0: np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])}
"""(X, Y, Z) -> (Z, X, Y) or (-Z, X, -Y): a screw along z turned along +x or -x (a clamp plate's normal)."""


def screw_text(count: int, s: tables.Screw, length: float, through: str, into: str) -> str:
    """``4 x ISO 4762 M6x16 through D6.6 holes in the frame plate into ...`` for a joint row."""
    return f"{count} x ISO 4762 {s.thread}x{length:g} through ISO 273 medium D{s.hole_medium:g} holes in {through} " \
           f"into {into}"


@memo(maxsize=32)
def tapped_box(name: str, lo: tuple[float, float, float], hi: tuple[float, float, float], s: tables.Screw,
               points: list[tuple[float, float]], z0: float, z1: float, *, tol: float, color, kind: str,
               catalogue: str) -> Part:
    """A box lo..hi (mm) with ``s``'s tapped holes at ``points`` (x, y) along z from its face at z0 to
    the screw's end z1 and ``TAP_DEEPER`` on, cut at the tap drill (the screws' envelope narrows to it
    there, so the two only touch)."""
    r = s.tap_drill / 2.0
    a, b = sorted((z0, z1 + (TAP_DEEPER if z1 > z0 else -TAP_DEEPER)))
    a, b = a - (0.5 if z1 > z0 else 0.0), b + (0.0 if z1 > z0 else 0.5)
    solid = m3d.Manifold.cube(tuple(h - q for q, h in zip(lo, hi))).translate(lo)
    for x, y in points:
        solid = solid - cylinder_z(r, a, b, tol * hardware.FINE).translate((x, y, 0.0))
    part = part_from_manifold(name, solid, profile=None, thickness=0.0, color=color, kind=kind,
                              shape=Shape((Box(lo, hi),), tuple(Rod(r, (x, y, a), (x, y, b)) for x, y in points)))
    return replace(part, catalogue=catalogue)
