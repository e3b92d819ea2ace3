"""The planter's duckbill shells: a closed beak that holds the plug, flat patterns that
unfold to the formed parts, bends in the DXF, and the jaws' joint in the sweep."""

from __future__ import annotations

import json
import math

import ezdxf
import fcl
import manifold3d as m3d
import numpy as np
import pytest
import shapely

from conftest import TEMPLATES
from geomgen.cli import main
from geomgen.mechanisms import planter
from geomgen.params import load_params
from geomgen.parts.solid import cylinder_z, shape_manifold, to_manifold
from geomgen.profiles.contour import discretize
from geomgen.sheetmetal.bends import bend_allowance, neutral_radius, outside_setback
from geomgen.sheetmetal.channel import Jaw, flat_pattern, formed_shape


@pytest.fixture(scope="module")
def built():
    p = load_params(TEMPLATES / "planter.toml")
    return p, planter.build(p)


def test_bend_formulas():
    assert bend_allowance(90.0, inside_radius=1.0, thickness=1.0, k=0.44) == pytest.approx(math.pi / 2 * 1.44)
    assert bend_allowance(180.0, inside_radius=2.0, thickness=1.5, k=0.5) == pytest.approx(math.pi * 2.75)
    assert outside_setback(90.0, inside_radius=1.0, thickness=1.0) == pytest.approx(2.0)
    assert neutral_radius(20.0, thickness=1.0, k=0.44) == pytest.approx(20.44)
    for bad in (dict(angle_deg=0.0), dict(angle_deg=200.0)):
        with pytest.raises(ValueError, match="bend angle"):
            bend_allowance(inside_radius=1.0, thickness=1.0, k=0.44, **bad)
    with pytest.raises(ValueError, match="K-factor"):
        bend_allowance(90.0, inside_radius=1.0, thickness=1.0, k=0.7)


def _fcl(solid: m3d.Manifold):
    mesh = solid.to_mesh64()
    bvh = fcl.BVHModel()
    v, f = np.asarray(mesh.vert_properties)[:, :3], np.asarray(mesh.tri_verts, dtype=np.int64)
    bvh.beginModel(len(v), len(f))
    bvh.addSubModel(v, f)
    bvh.endModel()
    return fcl.CollisionObject(bvh, fcl.Transform())


def _placed(part, pose, i: int) -> m3d.Manifold:
    return to_manifold(part).transform(pose.matrices()[i][:3, :])


def test_the_closed_beak_holds_the_plug_with_its_clearance_and_no_way_down(built):
    p, asm = built
    phase = 300.0                                     # arm 1 closed (the jaws close at 230 deg)
    poses = asm.motion(np.array([phase]))
    beak = asm.derived["beak"]
    B = poses["arm1/arm_plate"].translate[0]
    z0, z1 = planter._layers(p).sheet
    r, c = p.plug.diameter / 2.0, p.plug.clearance
    plug = cylinder_z(r, 0.0, p.plug.height, 0.01).rotate((-90.0, 0.0, 0.0))      # axis along +y
    at = (B[0] + beak["tip_mm"][0], B[1] + beak["plug_seat_y_mm"], (z0 + z1) / 2.0)
    shells = [_placed(asm.part(f"arm1/{k}"), poses[f"arm1/{k}"], 0) for k in ("back_duckbill", "front_duckbill")]
    seated = plug.translate(at)
    gaps = []
    for shell in shells:
        assert (seated ^ shell).volume() == 0.0
        gaps.append(fcl.distance(_fcl(seated), _fcl(shell), fcl.DistanceRequest(), fcl.DistanceResult()))
    # clear of both shells by the stated clearance, and by no more at the steeper web (it seats the plug)
    assert min(gaps) == pytest.approx(c, abs=0.02), gaps
    # the beak narrows below the plug: moved down by its clearance across the steeper web, and
    # a millimetre more, it meets a shell
    steep = math.radians(min(asm.derived["theta_o1_deg"], asm.derived["theta_o2_deg"]))
    lower = plug.translate((at[0], at[1] - c / math.sin(steep) - 1.0, at[2]))
    assert sum((lower ^ s).volume() for s in shells) > 0.0
    # and the joint between the closed jaws is far narrower than the plug
    assert p.duckbill.joint_gap < p.plug.diameter / 10.0
    # the plug stands on the beak's axis above the tip, inside the beak's walls
    assert z1 - z0 - 2.0 * p.duckbill.thickness >= p.plug.diameter + 2.0 * c


def _pattern_area(profile) -> float:
    outer = shapely.Polygon(discretize(profile.outer, 0.01))
    return outer.area - sum(math.pi * h.r ** 2 for h in profile.circles)


@pytest.mark.parametrize("key", ["back_duckbill", "front_duckbill"])
def test_flat_pattern_unfolds_to_the_formed_shell(built, key):
    p, asm = built
    part = asm.part(f"arm1/{key}")
    t = p.duckbill.thickness
    # a sheet of constant thickness has volume t x its mid-surface area
    mid_area = part.volume / t
    assert _pattern_area(part.profile) == pytest.approx(mid_area, rel=0.02)
    assert len(part.profile.bends) == 2
    for bend in part.profile.bends:
        assert bend.angle_deg == 90.0 and bend.inside_radius_mm == p.manufacturing.bend_radius
    assert part.thickness == t and part.kind == "duckbill"
    # the formed solid is one closed shell with the lug's two holes
    assert to_manifold(part).genus() == 2


def test_a_wider_bend_radius_takes_more_sheet():
    base = dict(apex=(30.0, -140.0), tilt_deg=12.0, back=True, top_y=-6.0, gap=1.0, z0=0.0, z1=60.0,
                thickness=1.0, k=0.44, lug_height=12.0, hole_d=4.5)
    areas = []
    for r in (1.0, 4.0):
        jaw = Jaw(radius=r, **base)
        formed = shape_manifold(formed_shape(jaw), 0.01)
        area = _pattern_area(flat_pattern(jaw, "j"))
        assert area == pytest.approx(formed.volume() / jaw.thickness, rel=0.02)      # BA follows the radius
        areas.append(area)
    assert areas[1] < areas[0]            # rounder corners: less sheet across the channel


def test_the_pattern_dxf_carries_its_bends(tmp_path):
    out = tmp_path / "o"
    assert main(["generate", str(TEMPLATES / "planter.toml"), "--out", str(out), "--step", "10",
                 "--formats", "dxf", "-q"]) == 0
    doc = ezdxf.readfile(out / "dxf" / "arm1__back_duckbill.dxf")
    assert doc.units == 4
    msp = doc.modelspace()
    cut = [e for e in msp if e.dxf.layer == "CUT"]
    assert any(e.dxftype() == "LWPOLYLINE" and e.closed for e in cut)
    assert sum(e.dxftype() == "CIRCLE" for e in cut) == 2                     # the lug's bolt holes
    bends = [e for e in msp if e.dxf.layer == "BEND"]
    assert len(bends) == 2
    for e in bends:
        xdata = e.get_xdata("GEOMGEN")
        assert xdata[0].value == "bend up 90 deg, inside R1"
        assert (xdata[1].value, xdata[2].value, xdata[3].value) == (90.0, "up", 1.0)
    report = json.loads((out / "report.json").read_text())
    sheets = report["manufacturing"]["sheets"]
    steel = [s for s in sheets if s["material"] == "stainless steel 304"]
    assert steel and {"arm1/back_duckbill", "arm2/front_duckbill"} <= {q for s in steel for q in s["parts"]}
    assert all(s["thickness_mm"] == 1.0 for s in steel)
    sheet = ezdxf.readfile(out / steel[0]["path"])
    assert sum(e.dxf.layer == "BEND" for e in sheet.modelspace()) == 2 * len(steel[0]["parts"])


def test_jaws_that_close_onto_each_other_collide(tmp_path):
    # with no gap at the joint the closed jaws' faces meet: the jaw pair is in the sweep
    text = (TEMPLATES / "planter.toml").read_text()
    src = tmp_path / "nogap.toml"
    src.write_text(text.replace("joint_gap = 1.0 ", "joint_gap = 0.0 ", 1))
    out = tmp_path / "o"
    assert main(["check", str(src), "--out", str(out), "--step", "10", "-q"]) == 1
    pairs = json.loads((out / "report.json").read_text())["interference"]["pairs"]
    hit = {(q["a"], q["b"]) for q in pairs if q["collides"]}
    assert ("arm1/back_duckbill", "arm1/front_duckbill") in hit
