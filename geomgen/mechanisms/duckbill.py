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

from geomgen.kinematics import planter as kin
from geomgen.params.errors import ParamError
from geomgen.params.planter import PlanterParams
from geomgen.parts.solid import Part, part_from_manifold, shape_manifold
from geomgen.sheetmetal.channel import Jaw, flat_pattern, formed_shape, seat_height


def jaws(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float]) -> tuple[Jaw, Jaw]:
    """(back, front) jaws in the arm frame (origin B), over the lateral extent ``z`` (mm).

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
    common = dict(apex=H, top_y=top, gap=dk.joint_gap, z0=z[0], z1=z[1], thickness=dk.thickness,
                  radius=mf.bend_radius, k=mf.k_factor, lug_height=dk.lug_height, hole_d=dk.lug_hole)
    back = Jaw(tilt_deg=math.degrees(g.theta_o1), back=True, **common)     # type: ignore[arg-type]
    front = Jaw(tilt_deg=math.degrees(g.theta_o2), back=False, **common)   # type: ignore[arg-type]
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


def jaw_parts(p: PlanterParams, g: kin.ArmGeometry, z: tuple[float, float], colors: tuple) -> dict[str, Part]:
    """The back and front duckbill shells, each in its pivot's frame (C, D), formed, with
    its flat pattern as the profile the laser cuts."""
    tol = p.output.tolerance
    out = {}
    for key, jaw, pivot, color in zip(("back_duckbill", "front_duckbill"), jaws(p, g, z), (g.C, g.D), colors):
        local = _moved(jaw, pivot)
        shape = formed_shape(local)
        part = part_from_manifold(key, shape_manifold(shape, tol), profile=flat_pattern(local, key),
                                  thickness=p.duckbill.thickness, color=color, kind="duckbill", dxf=True,
                                  shape=shape)
        out[key] = part
    return out


def _moved(jaw: Jaw, origin: tuple[float, float]) -> Jaw:
    """The jaw in a frame whose origin is ``origin`` (arm frame, mm)."""
    return replace(jaw, apex=(jaw.apex[0] - origin[0], jaw.apex[1] - origin[1]), top_y=jaw.top_y - origin[1])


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
