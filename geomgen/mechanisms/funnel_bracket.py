"""The receiving funnel's bracket: a stainless strap that holds the funnel on the arm plate.

The funnel (``sheetmetal.cone``) stands on the beak's axis, its near wall leaning towards the
arm's plates as it widens.  The strap lies flat on that wall's outside along its near
generatrix (the line of the cone nearest the plates, in the plane x = the funnel's axis),
where it is spot-welded, runs on past the funnel's rim along the same line, and is bent by
the cone's half angle to lie flat on the top face of an ear of the arm plate, to which it is
screwed (ISO 4762, into tapped holes in the ear; ISO 273 medium holes in the strap).

The section (the arm frame's y-z plane at the funnel's x): leg A's inner face is the cone's
tangent plane along the generatrix, so the strap touches the funnel along that line and
stands off it by w^2 / 8 r at its edges; the bend's inside radius is the template's
``manufacturing.bend_radius``; leg B's underside is the ear's top face (the arm layer's top).
Lengths in mm, angles in rad unless named deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import shapely

from geomgen.joints import hardware
from geomgen.joints.model import Joint, Seat
from geomgen.joints.select import pick_screw
from geomgen.joints.tables import Screw
from geomgen.params.errors import GeometryError
from geomgen.params.planter import PlanterParams
from geomgen.parts.shape import Prism, Rod, Shape
from geomgen.parts.solid import Part, shaped_part
from geomgen.profiles.contour import BendLine, Circle, Contour, PlateProfile
from geomgen.sheetmetal.bends import bend_allowance
from geomgen.sheetmetal.cone import Frustum

WIDTH = 12.0
"""The strap's width, mm."""
THICKNESS = 1.5
"""The strap's sheet, mm (stainless, as the funnel)."""
ON_FUNNEL = 16.0
"""How far leg A runs down the funnel's wall from its rim (slant), mm."""
WELDS = (4.0, 11.0)
"""The spot welds' slant distances below the funnel's rim, on the strap's centre line, mm."""
RIM_ROOM = 1.0
"""Least slant run of leg A above the rim before the bend begins, mm."""
SCREW_PITCH = 10.0
"""Between the strap's two screws along leg B, mm."""
EAR_WEB = 2.0
"""Material round the ear's tapped holes beyond the strap's half width, mm."""


@dataclass(frozen=True)
class BracketPlan:
    """The strap's section and its screws (arm frame, mm; ``gamma`` rad).

    Attributes:
        x: the strap's centre plane (the funnel's axis).  gamma: the bend (the cone's half angle).
        p0: leg A's lower end on its inner face (y, z).  ta, tb: the bend's tangent points on
            the inner face (y, z).  centre: the bend's centre (y, z).  leg_a, leg_b: the straight
            legs' lengths.  y_end: leg B's far end.  z_face: the ear's top face.
        screw, length, why: the screws and why.  screw_y: their y on the strap's centre line.
        radius, k: the bend's inside radius and K-factor.
    """

    x: float
    gamma: float
    p0: tuple[float, float]
    ta: tuple[float, float]
    tb: tuple[float, float]
    centre: tuple[float, float]
    leg_a: float
    leg_b: float
    y_end: float
    z_face: float
    screw: Screw
    length: float
    why: str
    screw_y: tuple[float, float]
    radius: float
    k: float

    @property
    def points(self) -> list[tuple[float, float]]:
        """The screws' centres (x, y) in the arm frame."""
        return [(self.x, y) for y in self.screw_y]


def _screw_misfit(s: Screw, plate_t: float) -> str | None:
    """Why ``s`` cannot hold the strap into the ``plate_t`` thick ear (a sentence), or None."""
    try:
        length = hardware.screw_length(s, THICKNESS, tapped=True)
    except ValueError as exc:
        return str(exc)
    if length > THICKNESS + plate_t + 1e-9:
        return (f"its shortest length with 1.5 d of thread ({length:g} mm) stands out under the arm plate's "
                f"{plate_t:g} mm ear")
    return None


def _bend(f: Frustum, z_face: float, r: float) -> tuple[float, float, np.ndarray, float]:
    """The bend's centre (y, z), leg A's tangent point (y, z) on the strap's inner face, and the
    slant from the funnel's rim up to it, mm: leg A's inner face on the funnel's outside near
    generatrix (z = a - y tan g), leg B's underside on the ear's face ``z_face``."""
    g = f.half_angle
    a = f.centre[1] - f.r_bottom + f.y_bottom * math.tan(g) - f.thickness / math.cos(g)
    oz = z_face + THICKNESS + r
    oy = (r - oz * math.cos(g) + a * math.cos(g)) / math.sin(g)
    ta = np.array([oy, oz]) - r * np.array([math.sin(g), math.cos(g)])    # r back along leg A's inner normal
    return oy, oz, ta, float(ta[0] - f.y_top) / math.cos(g)


def bracket_plan(p: PlanterParams, f: Frustum, z_face: float, plate_t: float) -> BracketPlan:
    """Where the strap runs over ``f`` (the funnel, arm frame) to the ear whose top face is
    ``z_face``, ``plate_t`` thick, and the screws that hold it.

    Raises:
        GeometryError: the funnel's rim lies too near the arm's layer for the strap to pass
            over it, or no screw fits the ear (naming the key).
    """
    g, r = f.half_angle, p.manufacturing.bend_radius
    xc = f.centre[0]
    oy, oz, ta, rim_s = _bend(f, z_face, r)
    if rim_s < RIM_ROOM:
        lo, hi = f.r_bottom, f.r_top                      # the widest inlet that leaves RIM_ROOM, by bisection
        for _ in range(60):
            mid = (lo + hi) / 2.0
            lo, hi = (mid, hi) if _bend(replace(f, r_top=mid), z_face, r)[3] >= RIM_ROOM else (lo, mid)
        raise GeometryError(f"the funnel's rim stands {rim_s:.2f} mm (slant) from where its bracket must bend onto "
                            f"the arm plate's ear, less than {RIM_ROOM:g} mm: its near side comes too close to the "
                            "arm's layer", key="funnel.inlet_diameter",
                            allowed=f"<= {2.0 * lo:.1f} mm") from None
    if (f.y_top - f.y_bottom) / math.cos(g) < ON_FUNNEL + 1.0:
        raise GeometryError(f"the funnel's wall, {(f.y_top - f.y_bottom) / math.cos(g):.1f} mm along its slant, is "
                            f"shorter than its bracket's {ON_FUNNEL:g} mm on it", key="funnel.height",
                            allowed=f">= {math.ceil((ON_FUNNEL + 1.0) * math.cos(g) * 10.0) / 10.0:g} mm")
    leg_a = float(rim_s + ON_FUNNEL)
    p0 = ta - leg_a * np.array([math.cos(g), -math.sin(g)])
    try:
        s, why = pick_screw(p.hardware.screw, lambda q: _screw_misfit(q, plate_t), what="the funnel bracket's screws")
    except ValueError as exc:
        raise GeometryError(str(exc), key="hardware.screw", allowed="a smaller thread, or leave it out") from None
    length = hardware.screw_length(s, THICKNESS, tapped=True)
    first = oy + r + THICKNESS + s.dk / 2.0 + 0.5
    ys = (round(first, 3), round(first + SCREW_PITCH, 3))
    y_end = ys[1] + 2.0 * s.hole_medium
    why = (f"{why}; {length:g} mm, the shortest ISO 4762 length through the {THICKNESS:g} mm strap with 1.5 d of "
           f"thread in the {plate_t:g} mm ear")
    return BracketPlan(xc, g, (float(p0[0]), float(p0[1])), (float(ta[0]), float(ta[1])), (oy, z_face + THICKNESS),
                       (oy, oz), leg_a, y_end - oy, y_end, z_face, s, length, why, ys, r, p.manufacturing.k_factor)


def section(bp: BracketPlan) -> Contour:
    """The strap's section in the (y, z) plane, counter-clockwise, its bend a true arc."""
    g, r, t = bp.gamma, bp.radius, THICKNESS
    m_a = np.array([math.sin(g), math.cos(g)])
    m_b = np.array([0.0, 1.0])
    o = np.asarray(bp.centre)
    up_a = np.array([math.cos(g), -math.sin(g)])
    ta_out, tb_out = o - (r + t) * m_a, o - (r + t) * m_b
    p0_in, p0_out = np.asarray(bp.p0), np.asarray(bp.p0) - t * m_a
    end_in, end_out = np.array([bp.y_end, bp.z_face + t]), np.array([bp.y_end, bp.z_face])
    q = math.tan(g / 4.0)
    pts = np.array([p0_out, ta_out, tb_out, end_out, end_in, bp.tb, bp.ta, p0_in])
    bulges = np.array([0.0, q, 0.0, 0.0, 0.0, -q, 0.0, 0.0])
    assert shapely.Polygon(pts).exterior.is_ccw and np.allclose(p0_in + bp.leg_a * up_a, bp.ta)
    return Contour(pts, bulges)


def formed(bp: BracketPlan) -> Shape:
    """The formed strap (arm frame): its section extruded across x by WIDTH, its screw holes drilled."""
    rot = ((0.0, 0.0, 1.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0))   # (y, z, x) -> (x, y, z)
    prism = Prism(PlateProfile(section(bp)), bp.x - WIDTH / 2.0, WIDTH, rot)
    holes = tuple(Rod(bp.screw.hole_medium / 2.0, (x, y, bp.z_face - 1.0), (x, y, bp.z_face + THICKNESS + 1.0))
                  for x, y in bp.points)
    return Shape((prism,), holes)


def flat_pattern(bp: BracketPlan) -> PlateProfile:
    """The strap flat: leg A, the bend's allowance BA = gamma (r + K t), leg B; U along it from
    leg A's end, V across; the screw holes in leg B and the bend line."""
    ba = bend_allowance(math.degrees(bp.gamma), inside_radius=bp.radius, thickness=THICKNESS, k=bp.k)
    u_end = bp.leg_a + ba + bp.leg_b
    w = WIDTH / 2.0
    outer = Contour(np.array([[0.0, -w], [u_end, -w], [u_end, w], [0.0, w]]), np.zeros(4))
    holes = tuple(Circle(bp.leg_a + ba + (y - bp.tb[0]), 0.0, bp.screw.hole_medium / 2.0) for y in bp.screw_y)
    u_b = bp.leg_a + ba / 2.0
    bend = BendLine((u_b, -w), (u_b, w), round(math.degrees(bp.gamma), 3), "up", bp.radius)
    return PlateProfile(outer, circles=holes, label="funnel bracket", bends=(bend,))


def bracket_parts(bp: BracketPlan, tol: float, color) -> dict[str, Part]:
    """The strap (arm frame, formed, its flat pattern as its profile) and its screws."""
    shape = formed(bp)
    strap = shaped_part("funnel_bracket", shape, tol, profile=flat_pattern(bp), thickness=THICKNESS, color=color,
                        kind="bracket", dxf=True)
    screws = hardware.screws("funnel_bracket_screws", bp.screw, bp.length, bp.points, bp.z_face + THICKNESS,
                             tol=tol, grip=THICKNESS)
    return {"funnel_bracket": strap, "funnel_bracket_screws": screws}


def ear(bp: BracketPlan, plate: shapely.Geometry) -> shapely.Geometry:
    """The arm plate with the ear the strap is screwed to: a stem from the plate's top edge at
    the strap's x up past its last screw, the strap's width and EAR_WEB wider."""
    top = shapely.get_coordinates(shapely.intersection(plate, shapely.LineString([(bp.x, -1e4), (bp.x, 1e4)])))
    if not len(top):
        raise GeometryError(f"the funnel's axis (x = {bp.x:g} mm) lies beyond the arm plate, so no ear can carry its "
                            "bracket", key="arm.D", allowed="pivots that put the beak's tip over the arm plate")
    y_lo = float(top[:, 1].max()) - 2.0
    half = WIDTH / 2.0 + EAR_WEB
    stem = shapely.LineString([(bp.x, y_lo), (bp.x, bp.y_end)]).buffer(half, cap_style="round", quad_segs=16)
    return shapely.union(plate, stem)


def ear_taps(bp: BracketPlan) -> list[Circle]:
    """The tapped holes in the ear the strap's screws go into."""
    return [Circle(x, y, bp.screw.tap_drill / 2.0, f"tap {bp.screw.thread}") for x, y in bp.points]


def weld_points(bp: BracketPlan) -> list[tuple[float, float, float]]:
    """The spot welds (x, y, z) on the strap's inner face, on the funnel's near generatrix."""
    up = np.array([math.cos(bp.gamma), -math.sin(bp.gamma)])
    rim = np.asarray(bp.ta) - (bp.leg_a - ON_FUNNEL) * up
    return [(bp.x, float(q[0]), float(q[1])) for q in (rim - s * up for s in WELDS)]


def bracket_joints(bp: BracketPlan, k: int) -> list[Joint]:
    """Arm ``k``'s funnel on its arm plate: the strap welded to the funnel and screwed to the ear."""
    a, s = f"arm{k}/", bp.screw
    gap = (s.hole_medium - s.d) / 2.0
    return [Joint(f"arm {k} funnel on the arm", (a + "funnel", a + "arm_plate"), "fixed",
                  "its bracket, a stainless strap spot-welded to the funnel and screwed to the arm plate's ear",
                  why="the funnel is fixed to the arm"),
            Joint(f"arm {k} funnel bracket on the funnel", (a + "funnel_bracket", a + "funnel"), "fixed",
                  f"{len(WELDS)} resistance spot welds on the funnel's near generatrix, "
                  f"{' and '.join(f'{w:g}' for w in WELDS)} mm below its rim",
                  why="stainless on stainless, welded: no fastener stands inside the funnel where the plug slides"),
            Joint(f"arm {k} funnel bracket on the arm plate", (a + "funnel_bracket", a + "arm_plate"), "fixed",
                  f"{len(bp.points)} x ISO 4762 {s.thread}x{bp.length:g} through the strap (ISO 273 medium "
                  f"{s.hole_medium:g}) into tapped holes in the ear (tap drill {s.tap_drill:g})",
                  None, s.hole_medium, s.d, (2000.0 * gap, 2000.0 * gap), bp.why,
                  # the seats: each screw's thread in its tapped hole in the ear (the strap's holes are
                  # in its flat pattern, not in its formed frame)
                  tuple(Seat(a + "funnel_bracket_screws", pt, s.tap_drill / 2.0, a + "arm_plate", 0.0)
                        for pt in bp.points)),
            Joint(f"arm {k} funnel bracket screws", (a + "funnel_bracket_screws", a + "arm_plate"), "fixed",
                  f"ISO 4762 {s.thread}x{bp.length:g}", why="they hold the bracket")]
