"""The planter's duckbill jaws: two sheet-metal shells that close into one hollow beak.

The beak's tip is H, where the tips meet closed; its axis is the vertical through H; the
joint between the jaws is the vertical plane through the axis square to the row plane.
The back jaw's web lies on the closed line from H towards the back pivot C, the front
jaw's on the line towards D, so each jaw opens about its own pivot as the flat duckbills
did (``sheetmetal.channel``).  Their walls close the beak at the sides of the duckbill
layer; the near wall of each carries the lug it is fixed to its duckbill plate by.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import shapely

from geomgen.kinematics import planter as kin
from geomgen.kinematics.catch import catch
from geomgen.params.errors import ParamError
from geomgen.params.planter import PlanterParams
from geomgen.parts.solid import Part, shaped_part
from geomgen.sheetmetal.channel import Jaw, flat_pattern, formed_shape, seat_height
from geomgen.sheetmetal.cone import Frustum, formed
from geomgen.sheetmetal.cone import flat_pattern as cone_pattern


def jaws(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float],
         tap_d: float | None = None) -> tuple[Jaw, Jaw]:
    """(back, front) jaws in the arm frame (origin B), over the lateral extent ``z`` (mm).
    With ``tap_d`` (the lug screws' tap drill, mm) the front lug's holes are placed where their
    tapped holes clear pin E's slot; without it they stay at their default places (the figures
    that do not depend on the holes: the beak, the funnel).

    Raises:
        ParamError: the closed beak cannot hold the plug with its clearance, or the mouth
            does not lie above the tip.
    """
    dk, mf = p.duckbill, p.manufacturing
    Pc, Qc = (t[0] for t in kin.tips(g, np.zeros(1), np.zeros(1)))
    H = (float(Qc[0]), float(Qc[1]))
    top = min(g.C[1], g.D[1]) - dk.mouth_below_pivot
    if top <= H[1] + 1.0:
        raise ParamError(f"the mouth {dk.mouth_below_pivot:g} mm below the lower pivot lies below the tip",
                         key="duckbill.mouth_below_pivot",
                         allowed=f"< {min(g.C[1], g.D[1]) - H[1] - 1.0:.1f} mm")
    if z[1] - z[0] <= 2.0 * (mf.bend_radius + dk.thickness):
        raise ParamError(f"a {dk.width:g} mm beak is too narrow to bend its side walls with a {mf.bend_radius:g} mm "
                         f"radius from {dk.thickness:g} mm sheet", key="duckbill.width",
                         allowed=f"> {2.0 * (mf.bend_radius + dk.thickness):g} mm")
    for name, tilt in (("back", g.theta_o1), ("front", g.theta_o2)):
        if not 0.0 < math.degrees(tilt) < 45.0:
            raise ParamError(f"the {name} jaw would lean {math.degrees(tilt):.1f} deg from the vertical: the pivots C "
                             "and D and the closed tip do not make a duckbill", key="arm.L4",
                             allowed="lengths and pivots that lean each jaw between 0 and 45 deg")
    common = dict(apex=H, top_y=top, gap=dk.joint_gap, z0=z[0], z1=z[1], thickness=dk.thickness,
                  radius=mf.bend_radius, k=mf.k_factor, lug_height=dk.lug_height, hole_d=dk.lug_hole)
    back = Jaw(tilt_deg=math.degrees(g.theta_o1), back=True, **common)     # type: ignore[arg-type]
    front = Jaw(tilt_deg=math.degrees(g.theta_o2), back=False, **common)  # type: ignore[arg-type]
    if tap_d is not None:
        front = _clear_holes(p, g, front, tap_d)
    r, c = p.plug.diameter / 2.0, p.plug.clearance
    inside = (z[1] - z[0]) / 2.0 - dk.thickness
    if r + c > inside:
        raise ParamError(f"a {p.plug.diameter:g} mm plug with {c:g} mm clearance does not fit between the "
                         f"walls of a {dk.width:g} mm beak", key="duckbill.width",
                         allowed=f">= {2.0 * (r + c + dk.thickness):g} mm")
    seat = seat_height((back, front), r, c)
    if seat >= top:
        raise ParamError(f"the closed beak is too narrow for a {p.plug.diameter:g} mm plug with {c:g} mm "
                         f"clearance: it would sit {seat - top:.1f} mm above the mouth",
                         key="duckbill.mouth_below_pivot", allowed=f"< {min(g.C[1], g.D[1]) - seat:.1f} mm")
    return back, front


def jaw_parts(p: PlanterParams, g: kin.ArmGeometry, shells: tuple[Jaw, Jaw], colors: tuple) -> dict[str, Part]:
    """The back and front duckbill shells (``jaws``, arm frame), each in its pivot's frame (C, D),
    formed, with its flat pattern as the profile the laser cuts."""
    tol = p.output.tolerance
    out = {}
    for key, jaw, pivot, color in zip(("back_duckbill", "front_duckbill"), shells, (g.C, g.D), colors):
        local = _moved(jaw, pivot)
        shape = formed_shape(local)
        part = shaped_part(key, shape, tol, profile=flat_pattern(local, key), thickness=p.duckbill.thickness,
                           color=color, kind="duckbill", dxf=True)
        out[key] = part
    return out


def _moved(jaw: Jaw, origin: tuple[float, float]) -> Jaw:
    """The jaw in a frame whose origin is ``origin`` (arm frame, mm)."""
    holes = None if jaw.hole_xy is None else tuple((x - origin[0], y - origin[1]) for x, y in jaw.hole_xy)
    return replace(jaw, apex=(jaw.apex[0] - origin[0], jaw.apex[1] - origin[1]), top_y=jaw.top_y - origin[1],
                   hole_xy=holes)


LUG_EDGE = 1.5
"""Least material between a lug hole and the lug's edge, mm."""
TAP_WALL = 1.0
"""Least material between a tapped hole in the front plate and pin E's slot, mm."""
FRONT_PLATE_R = 9.0
"""Half the width of the front duckbill plate about its axis from D towards pin E, mm."""


def _clear_holes(p: PlanterParams, g: kin.ArmGeometry, jaw: Jaw, tap_d: float) -> Jaw:
    """The front jaw with its lug holes where their tapped holes in the front plate keep
    ``TAP_WALL`` from pin E's slot and from the plate's edge: the default places if they do,
    else the two places in the lug furthest apart that do (arm frame).

    Raises:
        ParamError: the lug has no two such places.
    """
    dk = p.duckbill
    s = np.linspace(g.s_closed, g.s_closed + p.cam.stroke, 64)
    E = kin.pin_E(g, kin.theta1(g, s))
    slot = shapely.LineString(E).buffer((dk.pin_diameter + dk.fit_clearance) / 2.0 + 0.5 + tap_d / 2.0 + TAP_WALL)
    # and within the front plate, which runs from D towards E, with a wall round the tapped hole
    plate = shapely.LineString([g.D, tuple(E[0])]).buffer(FRONT_PLATE_R - tap_d / 2.0 - TAP_WALL)
    room = plate.difference(slot)
    if all(room.contains(shapely.Point(h)) for h in jaw.holes()):
        return jaw
    x0, x1, y0, y1 = jaw.lug_box()
    m = LUG_EDGE + jaw.hole_d / 2.0
    gx, gy = np.meshgrid(np.arange(x0 + m, x1 - m + 1e-9, 0.25), np.arange(y0 + m, y1 - m + 1e-9, 0.25),
                         indexing="ij")                     # x outer, y inner
    inside = shapely.contains_xy(room, gx.ravel(), gy.ravel())
    pts = np.column_stack([gx.ravel()[inside], gy.ravel()[inside]])
    need = jaw.hole_d + 1.0                 # a 1 mm web between them (their spacers join in one block)
    best = None
    if len(pts) >= 2:
        i, j = np.triu_indices(len(pts), k=1)              # every pair once, in order
        d = np.hypot(pts[i, 0] - pts[j, 0], pts[i, 1] - pts[j, 1])
        far = float(d.max())
        if far > need + 1e-9:
            k = int(np.flatnonzero(d >= far - 1e-9)[0])    # of equally far pairs, the first
            best = ((float(pts[i[k], 0]), float(pts[i[k], 1])), (float(pts[j[k], 0]), float(pts[j[k], 1])))
    if best is None:
        raise ParamError(f"the front duckbill's lug has no two places for its holes on the front plate clear of pin "
                         f"E's slot (the tapped holes {TAP_WALL:g} mm from it and from the plate's edge, {need:g} mm "
                         "apart)", key="duckbill.lug_height", allowed="a taller lug")
    return replace(jaw, hole_xy=tuple(sorted(best)))


def beak_data(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float]) -> dict[str, object]:
    """The closed beak's figures for report.json (arm frame, mm)."""
    back, front = jaws(p, g, z)
    seat = seat_height((back, front), p.plug.diameter / 2.0, p.plug.clearance)
    return {"shell": p.duckbill.shell, "tip_mm": list(back.apex), "mouth_y_mm": back.top_y,
            "mouth_length_mm": (back.top_y - back.apex[1]) * (math.tan(math.radians(back.tilt_deg))
                                                              + math.tan(math.radians(front.tilt_deg))),
            "inside_width_mm": (z[1] - z[0]) - 2.0 * p.duckbill.thickness,
            "plug_seat_y_mm": seat, "plug_above_mouth_mm": seat + p.plug.height - back.top_y,
            "joint_gap_mm": p.duckbill.joint_gap}


def funnel(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float]) -> Frustum:
    """The receiving funnel in the arm frame: its outlet, the plug's diameter plus twice its
    clearance inside, stands ``funnel.gap`` above the shells' mouth on the beak's axis.

    Raises:
        ParamError: the inlet is no wider than the outlet.
    """
    back, _ = jaws(p, g, z)
    fu = p.funnel
    outlet = p.plug.diameter / 2.0 + p.plug.clearance
    if fu.inlet_diameter / 2.0 <= outlet:
        raise ParamError(f"a {fu.inlet_diameter:g} mm inlet is no wider than the {2 * outlet:g} mm outlet "
                         "(the plug and its clearance)", key="funnel.inlet_diameter", allowed=f"> {2 * outlet:g} mm")
    bottom = back.top_y + fu.gap
    f = Frustum((back.apex[0], (z[0] + z[1]) / 2.0), bottom, bottom + fu.height, outlet, fu.inlet_diameter / 2.0,
                fu.thickness, p.manufacturing.k_factor, 0.0)
    _, _, s_bottom, _ = f.neutral()
    if math.degrees(fu.seam_tab / s_bottom) >= 90.0:
        raise ParamError(f"a {fu.seam_tab:g} mm seam tab would span 90 deg or more of the funnel's flat pattern, "
                         f"whose outlet edge there has a {s_bottom:.2f} mm radius", key="funnel.seam_tab",
                         allowed=f"< {s_bottom * math.pi / 2.0:.2f} mm")
    return replace(f, tab_deg=math.degrees(fu.seam_tab / s_bottom))


def funnel_part(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float], color) -> Part:
    """The funnel as a part (arm frame), formed, with its flat pattern as its profile."""
    f = funnel(p, g, z)
    tol = p.output.tolerance
    shape = formed(f)
    return shaped_part("funnel", shape, tol, profile=cone_pattern(f, "funnel", tol), thickness=f.thickness,
                       color=color, kind="funnel", dxf=True)


def catch_metrics(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float], motion, omega: float) -> list[dict]:
    """``metrics.catch``: where a plug dropped from the feeding tube crosses arm 1's funnel
    inlet, one row per spacing (in the machine frame the plug falls straight down, so the
    figures are the same at every spacing: only the forward speed changes); none without a
    ``[feeding]`` table."""
    if p.feeding is None:
        return []
    f = funnel(p, g, z)
    local = np.array([f.centre[0], f.y_top, f.centre[1], 1.0])

    def inlet_at(phases: np.ndarray) -> np.ndarray:
        m = motion(np.asarray(phases, dtype=float))["arm1/funnel"].matrices()     # (n, 4, 4)
        return (m @ local)[:, :2]

    feed = p.feeding
    fu = catch(exit_xy=(feed.exit[0], feed.exit[1]), release_deg=feed.release_phase, omega=omega, inlet_at=inlet_at,
               inlet_radius=f.r_top, plug_radius=p.plug.diameter / 2.0)
    return [{"spacing_mm": S, "release_phase_deg": feed.release_phase, **fu, "inlet_radius_mm": f.r_top}
            for S in p.operation.spacings]
