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

from conftest import TEMPLATES, assert_only_strength_fails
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
    # its top stands in the funnel's outlet, clear of it by the clearance too
    funnel = _placed(asm.part("arm1/funnel"), poses["arm1/funnel"], 0)
    assert beak["plug_above_mouth_mm"] > p.funnel.gap
    assert (seated ^ funnel).volume() == 0.0
    assert fcl.distance(_fcl(seated), _fcl(funnel), fcl.DistanceRequest(), fcl.DistanceResult()) >= c - 0.02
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


def test_the_pattern_dxf_carries_its_bends(planter_out):
    out = planter_out                                   # the template generated (conftest)
    assert_only_strength_fails(json.loads((out / "report.json").read_text()))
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
    steel = [s for s in sheets if s["material"] == "stainless steel 304" and s["thickness_mm"] == 1.0]
    assert steel and {"arm1/back_duckbill", "arm2/front_duckbill"} <= {q for s in steel for q in s["parts"]}
    # the funnels' brackets, 1.5 mm, nest on a sheet of their own, each with its bend line
    straps = [s for s in sheets if s["material"] == "stainless steel 304" and s["thickness_mm"] == 1.5]
    assert {q for s in straps for q in s["parts"]} == {"arm1/funnel_bracket", "arm2/funnel_bracket"}
    strap = ezdxf.readfile(out / "dxf" / "arm1__funnel_bracket.dxf").modelspace()
    (bend,) = [e for e in strap if e.dxf.layer == "BEND"]
    assert bend.get_xdata("GEOMGEN")[0].value == "bend up 22.62 deg, inside R1"
    sheet = ezdxf.readfile(out / steel[0]["path"])
    jaws_there = [q for q in steel[0]["parts"] if q.endswith("duckbill")]
    assert sum(e.dxf.layer == "BEND" for e in sheet.modelspace()) == 2 * len(jaws_there)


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


def test_the_funnel_is_a_rolled_frustum_at_the_beaks_mouth(built):
    from geomgen.mechanisms.duckbill import funnel
    from geomgen.sheetmetal.cone import sector_area
    p, asm = built
    g = planter.arm_geometry(p)
    z = planter._layers(p).sheet
    f = funnel(p, g, z)
    beak = asm.derived["beak"]
    # its outlet holds the plug and its clearance, on the beak's axis just above the mouth
    assert f.r_bottom == pytest.approx(p.plug.diameter / 2.0 + p.plug.clearance)
    assert f.centre == pytest.approx((beak["tip_mm"][0], (z[0] + z[1]) / 2.0))
    assert f.y_bottom == pytest.approx(beak["mouth_y_mm"] + p.funnel.gap)
    assert 2.0 * f.r_top == pytest.approx(p.funnel.inlet_diameter)
    # rolled flat: an annular sector of 360 r / s at the neutral surface
    rb, rt, sb, st = f.neutral()
    assert f.sector_deg == pytest.approx(360.0 * rb / sb) == pytest.approx(360.0 * rt / st)
    assert 2.0 * math.pi * rb == pytest.approx(math.radians(f.sector_deg) * sb)       # the arcs are the circles
    part = asm.part("arm1/funnel")
    assert part.profile.sheet_metal and "roll to a cone" in part.profile.rolls[0]
    # the flat pattern, tab and all, against the formed funnel, tab and all (its volume over t)
    assert _pattern_area(part.profile) == pytest.approx(part.volume / f.thickness, rel=0.005)
    assert _pattern_area(part.profile) == pytest.approx(sector_area(f), rel=0.005)
    # the tab is a sector of the next sheet out, on the seam's side (+z), over the angle its arc spans
    from geomgen.sheetmetal.cone import tab_sweep_deg
    tab = part.shape.add[1]
    assert tab.wedge == ((0.0, 0.0, 1.0), pytest.approx(tab_sweep_deg(f)))
    assert tab.radius == pytest.approx(f.r_bottom + 2.0 * f.thickness / math.cos(f.half_angle))
    rb, _, sb, _ = f.neutral()
    assert math.radians(tab_sweep_deg(f)) * (rb + f.thickness / math.cos(f.half_angle)) == \
        pytest.approx(p.funnel.seam_tab)
    assert f.tab_deg * math.pi / 180.0 * sb == pytest.approx(p.funnel.seam_tab)


def test_the_funnel_bracket_lies_on_the_funnel_and_is_screwed_to_the_arm_plates_ear(built):
    from geomgen.mechanisms import funnel_bracket as fb
    from geomgen.mechanisms.duckbill import funnel
    p, asm = built
    lay = planter._layers(p)
    f = funnel(p, planter.arm_geometry(p), lay.sheet)
    bp = fb.bracket_plan(p, f, lay.arm[1], p.duckbill.plate_thickness)
    strap, cone = asm.part("arm1/funnel_bracket"), asm.part("arm1/funnel")
    # it touches the funnel without cutting into it: the welds lie on the cone's outside
    assert (to_manifold(strap) ^ to_manifold(cone)).volume() == pytest.approx(0.0, abs=1e-6)
    for x, y, z in fb.weld_points(bp):
        r_out = f.r_bottom + (y - f.y_bottom) * math.tan(f.half_angle) + f.thickness / math.cos(f.half_angle)
        assert math.hypot(x - f.centre[0], z - f.centre[1]) == pytest.approx(r_out, abs=1e-9)
        assert f.y_bottom < y < f.y_top
    # bent by the cone's half angle above the rim, leg B flat on the ear's top face
    assert bp.gamma == pytest.approx(math.atan2(f.r_top - f.r_bottom, f.y_top - f.y_bottom))
    assert bp.ta[0] > f.y_top and bp.tb[1] == pytest.approx(lay.arm[1] + fb.THICKNESS)
    assert strap.vertices[:, 2].min() == pytest.approx(lay.arm[1], abs=1e-6)
    # its flat pattern (legs and the bend's allowance) against the formed strap's volume over t
    assert _pattern_area(strap.profile) == pytest.approx(strap.volume / fb.THICKNESS, rel=0.005)
    ba = bend_allowance(math.degrees(bp.gamma), inside_radius=p.manufacturing.bend_radius, thickness=fb.THICKNESS,
                        k=p.manufacturing.k_factor)
    assert np.ptp(strap.profile.outer.xy[:, 0]) == pytest.approx(bp.leg_a + ba + bp.leg_b)
    # the M4 default would stand out under the 5 mm ear into the gears' layer: M3x6 is picked, and said
    assert (bp.screw.thread, bp.length) == ("M3", 6.0) and "M4 does not fit" in bp.why
    taps = [c for c in asm.part("arm1/arm_plate").profile.circles if c.note == "tap M3"]
    assert sorted((c.cx, c.cy) for c in taps) == sorted(bp.points)
    screws = asm.part("arm1/funnel_bracket_screws").vertices[:, 2]
    assert screws.min() == pytest.approx(lay.arm[1] + fb.THICKNESS - 6.0) and screws.min() > lay.arm[0]
    rows = {j.joint: j for j in asm.joints}
    assert "spot welds" in rows["arm 1 funnel bracket on the funnel"].element
    assert rows["arm 1 funnel bracket on the arm plate"].element.startswith("2 x ISO 4762 M3x6")


def _independent_catch(p, inlet_local: tuple[float, float]) -> float:
    """The margin from first principles: arm 1's funnel rides on B = Rd (cos phi, -sin phi) and
    does not turn (z_planet = z_sun); the plug falls from rest in the machine frame."""
    omega = 2.0 * math.pi * p.operation.plants_per_min / 60.0 / p.gear_train.n_arms
    x0, y0 = p.feeding.exit
    dt = 1e-6
    t = 0.0
    while True:
        phi = math.radians(p.feeding.release_phase) + omega * t
        bx, by = p.gear_train.Rd * math.cos(phi), -p.gear_train.Rd * math.sin(phi)
        if y0 - 0.5 * 9810.0 * t * t <= by + inlet_local[1]:
            break
        t += dt
    r_in = p.funnel.inlet_diameter / 2.0
    return r_in - p.plug.diameter / 2.0 - abs(x0 - (bx + inlet_local[0]))


def test_the_catch_margin_agrees_with_a_fall_computed_apart(built, tmp_path):
    from geomgen.mechanisms.duckbill import funnel
    p, asm = built
    assert p.gear_train.z_planet == p.gear_train.z_sun          # the arm translates: the check above holds
    f = funnel(p, planter.arm_geometry(p), planter._layers(p).sheet)
    rows = asm.metrics["catch"]
    assert [r["spacing_mm"] for r in rows] == list(p.operation.spacings)
    ours = rows[0]["margin_mm"]
    assert ours == pytest.approx(_independent_catch(p, (f.centre[0], f.y_top)), abs=0.1)
    assert ours > 0 and all(r["margin_mm"] == ours for r in rows)
    assert all(s["goals"]["7_plug_lands_in_funnel"]["met"] for s in asm.metrics["spacings"])
    # a tube 40 mm further back drops the plug outside the inlet: goal 7 fails, with its margin
    text = (TEMPLATES / "planter.toml").read_text().replace("exit = [135.0, 200.0]", "exit = [95.0, 200.0]", 1)
    src = tmp_path / "back.toml"
    src.write_text(text)
    out = tmp_path / "o"
    assert main(["check", str(src), "--out", str(out), "--step", "10", "-q"]) == 1
    report = json.loads((out / "report.json").read_text())
    assert_only_strength_fails(report)
    goal = report["metrics"]["spacings"][0]["goals"]["7_plug_lands_in_funnel"]
    assert goal["met"] is False and goal["value_mm"] < 0
    moved = p.model_copy(update={"feeding": p.feeding.model_copy(update={"exit": (95.0, 200.0)})})
    assert goal["value_mm"] == pytest.approx(_independent_catch(moved, (f.centre[0], f.y_top)), abs=0.1)
    assert "| 7 plug lands in funnel | **not met** (" in (out / "report.md").read_text()


def test_the_spring_figures_follow_their_formulas(built):
    p, asm = built
    sp = asm.metrics["spring"]
    d, D, n = sp["wire_d_mm"], sp["coil_D_mm"], sp["active_coils"]
    assert sp["rate_N_mm"] == pytest.approx(81_500.0 * d ** 4 / (8.0 * D ** 3 * n))
    C = D / d
    kw = (4 * C - 1) / (4 * C - 4) + 0.615 / C
    assert sp["max_shear_MPa"] == pytest.approx(8.0 * sp["max_force_N"] * D * kw / (math.pi * d ** 3))
    assert sp["max_shear_MPa"] <= sp["allowable_shear_MPa"]
    assert sp["max_force_N"] == pytest.approx(sp["initial_tension_N"] + sp["rate_N_mm"] * sp["max_extension_mm"])
    assert sp["free_length_mm"] == pytest.approx((n + 1) * d + 2 * (D - d))
    assert sp["installed_length_mm"] > sp["free_length_mm"]                  # always stretched
    assert sp["holds"] and sp["min_contact_force_N"] > 0.0
    assert sp["sized"] and not asm.failures
    # the spring is a bought item, and its anchors are pins in the arm plate and the back lever
    spring = asm.part("arm1/spring")
    assert spring.catalogue.startswith(f"tension spring d{d:g} x D{D:g}")
    assert all(q.b != "arm1/spring" and q.a != "arm1/spring" for q in asm.pairs)


def test_a_spring_too_weak_for_the_speed_lifts_the_roller_exit_1(tmp_path, capsys):
    text = (TEMPLATES / "planter.toml").read_text()
    src = tmp_path / "weak.toml"
    src.write_text(text + "\n[spring]\nwire_d = 0.5\ncoil_d = 6.0\nactive_coils = 60\ninitial_tension = 0.2\n")
    out = tmp_path / "o"
    assert main(["check", str(src), "--out", str(out), "--step", "10", "-q"]) == 1
    report = json.loads((out / "report.json").read_text())
    sp = report["metrics"]["spring"]
    assert not sp["sized"] and not sp["holds"] and sp["min_contact_force_N"] < 0.0
    assert not report["interference"]["collides"]                   # exit 1 for the spring alone
    err = capsys.readouterr().err
    margin = f"{sp['min_contact_force_N']:.2f} N"
    assert "cannot hold the push rod's roller" in err and margin in err
    assert any(margin in f for f in report["failures"])


def test_the_spring_is_stretched_between_its_pins_in_the_usd_at_every_phase(built, tmp_path):
    from pxr import Usd, UsdGeom

    from geomgen.export.usd import build_stage, prim_path
    p, asm = built
    sp = asm.metrics["spring"]
    phases = np.array([0.0, 45.0, 60.0, 100.0, 200.0, 300.0])
    stage = build_stage(asm, tmp_path / "s.usda", phases_deg=phases, period_s=1.0)
    prim = stage.GetPrimAtPath(prim_path("planter", "arm1/spring"))
    poses = asm.motion(phases)
    lever = np.r_[sp["anchors_mm"]["back_lever_from_C"], 0.0, 1.0]
    fixed = np.r_[sp["anchors_mm"]["arm_plate"], 0.0, 1.0]
    lengths = []
    for i in range(len(phases)):
        m = np.array(UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(Usd.TimeCode(i))).T
        start, end = m @ np.array([0.0, 0.0, 0.0, 1.0]), m @ np.array([sp["installed_length_mm"], 0.0, 0.0, 1.0])
        pin_lever = poses["arm1/back_duckbill_plate"].matrices()[i] @ lever
        pin_fixed = poses["arm1/arm_plate"].matrices()[i] @ fixed
        assert np.allclose(start[:2], pin_fixed[:2], atol=1e-6) and np.allclose(end[:2], pin_lever[:2], atol=1e-6)
        lengths.append(float(np.hypot(*(end - start)[:2])))
    # closed it is at its installed length; open (100 deg) it is longer by the stroke it takes
    assert lengths[0] == pytest.approx(sp["installed_length_mm"])
    assert max(lengths) == pytest.approx(sp["installed_length_mm"] + sp["max_extension_mm"]
                                         - (sp["installed_length_mm"] - sp["free_length_mm"]), abs=0.05)
