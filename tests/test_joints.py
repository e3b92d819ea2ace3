"""Every joint built and checked: ISO tables against values typed from the standards, the
joint graph reaching every made part, shaft stacks, the planter's seats, and a broken slot
found as a collision (exit 1)."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
import shapely

from conftest import TEMPLATES
from geomgen.cli import main
from geomgen.joints import fits, tables
from geomgen.joints.check import check_joints
from geomgen.joints.model import FRAME, reach
from geomgen.manufacturing.routes import CONTEXT_KINDS
from geomgen.mechanisms import planter
from geomgen.params import load_params
from geomgen.pipeline import build

# typed from ISO 286-2:2010 Tables (um): (zone, size) -> (lower, upper)
ISO286 = {("H7", 12): (0, 18), ("g6", 12): (-17, -6), ("h6", 12): (-11, 0), ("P7", 12): (-29, -11),
          ("M7", 21): (-21, 0), ("m6", 8): (6, 15), ("H7", 8): (0, 15), ("C11", 8): (80, 170),
          ("D10", 8): (40, 98), ("H7", 4): (0, 12), ("m6", 4): (4, 12), ("k6", 20): (2, 15)}
# typed from ISO 15 (d x D x B, mm)
ISO15 = {"61801": (12, 21, 5), "6001": (12, 28, 8), "6201": (12, 32, 10), "608": (8, 22, 7), "6004": (20, 42, 12)}
# ISO 273 medium clearance holes and tap drills (mm)
ISO273 = {"M3": (3.4, 2.5), "M4": (4.5, 3.3), "M5": (5.5, 4.2), "M6": (6.6, 5.0), "M8": (9.0, 6.8)}


@pytest.fixture(scope="module")
def planter_asm():
    return build(load_params(TEMPLATES / "planter.toml"))


def test_iso286_zones_and_fits_equal_the_standard():
    for (zone, size), want in ISO286.items():
        assert fits.deviations(zone, size) == want, zone
    assert fits.fit_clearance("H7", "g6", 12) == (6, 35)
    assert fits.fit_clearance("P7", "h6", 12) == (-29, 0)
    assert fits.fit_clearance("C11", "m6", 8) == (65, 164)
    assert fits.bearing_clearance("shaft", "h6", 12) == (-8, 11)        # ISO 492 bore 0/-8
    assert fits.bearing_clearance("housing", "M7", 21) == (-21, 9)      # ISO 492 outer 0/-9
    with pytest.raises(ValueError, match="outside"):
        fits.deviations("H7", 80)


def test_bearings_screws_and_rings_equal_their_standards():
    got = {b.designation: (b.d, b.D, b.B) for b in tables.bearings()}
    for name, dims in ISO15.items():
        assert got[name] == dims
    for thread, (medium, tap) in ISO273.items():
        s = tables.screw(thread)
        assert (s.hole_medium, s.tap_drill) == (medium, tap)
    assert tables.ring("DIN 471", 12).designation == "DIN 471 12x1"
    assert tables.ring("DIN 471", 12).g == 11.5


@pytest.mark.parametrize("name", ["planter", "seedmeter", "pickup"])
def test_joint_graph_reaches_every_made_part(name):
    a = build(load_params(TEMPLATES / f"{name}.toml"))
    made = {q.name for q in a.parts if q.kind not in CONTEXT_KINDS}
    assert made - reach(a.joints) == set()
    assert any(FRAME in j.parts for j in a.joints)
    for j in a.joints:
        assert j.kind in ("revolute", "fixed", "slider")
        # every joint is built: its element, holes and solids are parts, none a row only
        assert "not built" not in j.element and "not modelled" not in j.element, j.joint
        if j.fit is not None and j.fit[1] != "ISO 492" and j.clearance_um is not None and j.bore_mm:
            if j.housing_clearance_um is None:
                assert j.clearance_um == fits.fit_clearance(j.fit[0], j.fit[1], j.shaft_mm)


def test_planter_moving_pairs_are_joined(planter_asm):
    """Each pair the planter moves against each other on one arm is joined, directly or through
    the pins and shafts it runs on."""
    joined = {frozenset(j.parts) for j in planter_asm.joints}
    for a, b in (("arm1/back_duckbill_plate", "arm1/pin_C"), ("arm1/front_duckbill_plate", "arm1/pin_E"),
                 ("arm1/push_rod", "arm1/guide_pins"), ("arm1/planet_gear", "arm1/cam_shaft"),
                 ("carrier_plate", "sun_shaft"), ("idler_1", "idler_shaft_1"), ("arm1/push_rod", "arm1/cam")):
        assert frozenset((a, b)) in joined
    kinds = {frozenset(j.parts): j.kind for j in planter_asm.joints}
    assert kinds[frozenset(("arm1/front_duckbill_plate", "arm1/pin_E"))] == "slider"
    assert kinds[frozenset(("carrier_plate", "sun_shaft"))] == "revolute"


def test_shafts_are_cut_to_their_stacks(planter_asm):
    for st in planter_asm.stacks:
        part = planter_asm.part(st.shaft)
        z = part.vertices[:, 2]
        assert z.max() - z.min() == pytest.approx(st.length, abs=1e-9)
        assert part.shape.add[0].stock.length_mm == pytest.approx(st.length)
        assert st.items[0].z0 == pytest.approx(z.min()) and st.items[-1].z1 == pytest.approx(z.max())
    sun = next(s for s in planter_asm.stacks if s.shaft == "sun_shaft")
    assert [it.what for it in sun.items][1:4] == ["through the sprocket (clear of it)", "DIN 471 12x1 ring",
                                                  "bearing 61801-2RS 12x21x5"]


def test_planter_seats_hold_and_bearing_seats_are_cut(planter_asm):
    verdicts = check_joints(planter_asm, planter_asm.joints)
    assert verdicts and all(v.holds for v in verdicts), [v.message() for v in verdicts if not v.holds]
    carrier = planter_asm.part("carrier_plate").profile
    assert any(abs(c.r - 10.5) < 1e-9 and abs(c.cx) < 1e-9 for c in carrier.circles)     # 61801's D / 2
    planet = planter_asm.part("arm1/planet_gear").profile
    assert sorted(round(c.r, 3) for c in planet.circles) == [1.65, 1.65, 1.65, 10.5]       # M4 tap drill 3.3
    arm = planter_asm.part("arm1/arm_plate").profile
    assert sum(1 for c in arm.circles if abs(c.r - 2.25) < 1e-9) == 3                     # M4 medium 4.5


def test_the_front_plate_slot_is_cut(planter_asm):
    prof = planter_asm.part("arm1/front_duckbill_plate").profile
    assert prof.holes, "the slot pin E runs in is not cut"
    hole = shapely.Polygon(np.asarray(prof.holes[0].xy))
    assert hole.area > np.pi * 4.05 ** 2 * 1.2                      # longer than a round bore


def test_a_broken_slot_is_a_collision_and_exit_1(tmp_path, monkeypatch):
    """With the slot left uncut (the old zero-width band), pin E sits in solid plate: exit 1."""
    real = planter._front_plate

    def no_slot(*args, **kw):
        p = args[0]
        part = real(*args, **kw)
        prof = replace(part.profile, holes=())
        from geomgen.parts.solid import extrude_plate
        return extrude_plate(part.name, prof, part.thickness, tol=p.output.tolerance, color=part.color,
                             kind=part.kind)

    monkeypatch.setattr(planter, "_front_plate", no_slot)
    # the joint check finds it, not the sweep: sweep only the pairs of the slot's two plates
    real_pairs = planter.planter_pairs
    monkeypatch.setattr(planter, "planter_pairs", lambda *a, **k: tuple(
        q for q in real_pairs(*a, **k) if {q.a, q.b} <= {"arm1/pin_E", "arm1/front_duckbill_plate",
                                                          "arm1/back_duckbill_plate"}))
    out = tmp_path / "o"
    assert main(["check", str(TEMPLATES / "planter.toml"), "--out", str(out), "-q"]) == 1
    report = json.loads((out / "report.json").read_text())
    bad = [c for c in report["interference"]["joint_checks"] if not c["holds"]]
    assert any(c["part"].endswith("pin_E") and c["in"].endswith("front_duckbill_plate") for c in bad)
    assert any(p["collides"] and p["a"].endswith("pin_E") for p in report["interference"]["pairs"])


def test_report_has_the_joint_table(planter_out):
    report = json.loads((planter_out / "report.json").read_text())
    rows = report["manufacturing"]["joints"]
    assert {"joint", "parts", "kind", "element", "fit", "bore_mm", "shaft_mm", "clearance_um"} <= set(rows[0])
    bearing = next(r for r in rows if r["element"].startswith("bearing 61801"))
    assert bearing["fit"]["pair"] == "M7/h6" and bearing["clearance_um"] == [-8, 11]
    # the sun shaft: 20 mm in the frame's bracket, 21 mm down past the sprocket, the carrier and the sun gear
    assert report["manufacturing"]["shafts"][0]["length_mm"] == 61.0
    assert "## Joints" in (planter_out / "report.md").read_text()
    bom = (planter_out / "bom.csv").read_text()
    # 5 bearings: the carrier's, 2 idlers', 2 planets'; screws: 3 per arm plate and 2 per back lug
    # (M4x12), 2 per front lug (M4x8), each into its own tapped hole; rings: 2 on the sun shaft and
    # 3 on each idler and cam shaft
    assert "bearing 61801-2RS 12x21x5,bought,,,5," in bom
    assert "ISO 4762 M4x12,bought,,,10," in bom and "ISO 4762 M4x8,bought,,,4," in bom
    # tapped M4: 3 per planet, 2 per lug plate, and the carrier's 4 for the sprocket; M3: 2 per arm plate's ear
    assert "tap M4,machining,,hole 3.3 mm as cut,18," in bom and "tap M3,machining,,hole 2.5 mm as cut,4," in bom
    assert "ISO 4762 M4x20,bought,,,4,,sprocket_screws" in bom and "ISO 4762 M3x6,bought,,,4," in bom
    assert "DIN 471 12x1,bought,,,14," in bom


def test_a_screw_head_in_the_cams_way_is_found(tmp_path, monkeypatch):
    """Screws on a bolt circle the cam sweeps over: the sweep finds their heads (exit 1)."""
    from geomgen.mechanisms import planter_joints
    monkeypatch.setattr(planter_joints, "BOLT_ROOM", -4.0)
    real_pairs = planter.planter_pairs           # the screws' pairs alone, to keep the test short
    monkeypatch.setattr(planter, "planter_pairs", lambda *a, **k: tuple(
        q for q in real_pairs(*a, **k) if "arm_screws" in q.a or "arm_screws" in q.b))
    out = tmp_path / "o"
    assert main(["check", str(TEMPLATES / "planter.toml"), "--out", str(out), "-q", "--step", "10"]) == 1
    pairs = json.loads((out / "report.json").read_text())["interference"]["pairs"]
    hit = {(p["a"], p["b"]) for p in pairs if p["collides"]}
    assert ("arm1/arm_screws", "arm1/cam") in hit


def _with_hardware(tmp_path, table: str):
    path = tmp_path / "planter.toml"
    path.write_text((TEMPLATES / "planter.toml").read_text() + f"\n[hardware]\n{table}\n")
    return path


def test_hardware_named_in_the_template_is_used_and_checked(tmp_path, capsys):
    p = load_params(_with_hardware(tmp_path, 'bearing = "6001"'))
    asm = planter.build(p)
    seat = max(c.r for c in asm.part("arm1/planet_gear").profile.circles)
    assert seat == 14.0                                             # 6001: 12 x 28 x 8
    row = next(j for j in asm.joints if j.joint == "arm 1 planet on the cam shaft")
    assert row.element == "bearing 6001-2RS 12x28x8" and row.why == "named in [hardware]"
    bad = _with_hardware(tmp_path, 'bearing = "6201"')             # 10 mm wide: not in a 12 mm gear with rings
    assert main(["check", str(bad), "--out", str(tmp_path / "o"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "hardware.load_class" in err or "hardware" in err
    assert not (tmp_path / "o").exists()


def test_a_load_class_with_no_bearing_that_fits_is_refused(tmp_path, capsys):
    heavy = _with_hardware(tmp_path, 'load_class = "heavy"')         # series 02: none fits the 6 mm carrier
    assert main(["check", str(heavy), "--out", str(tmp_path / "o"), "-q"]) == 2
    assert "hardware.load_class" in capsys.readouterr().err


def _smaller_carrier(tmp_path, extra: str = ""):
    """The planter with 27 teeth on every gear (Rd 108 mm): its planets' roots leave no room for M4."""
    text = (TEMPLATES / "planter.toml").read_text()
    for key in ("z_sun", "z_idler", "z_planet"):
        text = text.replace(f"{key} = 30", f"{key} = 27")
    path = tmp_path / "small.toml"
    path.write_text(text.replace("Rd = 120.0", "Rd = 108.0") + extra)
    return path


def test_a_smaller_carrier_gets_smaller_screws_and_the_report_says_why(tmp_path, capsys):
    asm = planter.build(load_params(_smaller_carrier(tmp_path)))
    row = next(j for j in asm.joints if j.joint == "arm 1 arm plate on its planet")
    assert "M3" in row.element and "M3 picked by geomgen" in row.why and "M4 does not fit" in row.why
    assert asm.part("arm1/arm_screws").catalogue.startswith("ISO 4762 M3")
    # named, M4 is refused with the key and nothing is written
    named = _smaller_carrier(tmp_path, '\n[hardware]\nscrew = "M4"\n')
    assert main(["check", str(named), "--out", str(tmp_path / "o"), "-q"]) == 2
    assert "hardware.screw" in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_without_the_rod_end_pin_the_joint_check_fails_naming_it(tmp_path, monkeypatch, capsys):
    """Pin F carries the push rod's push into lever CF: built without it, generate exits 1 and
    names the joint it leaves unheld."""
    from geomgen.mechanisms import planter_links
    real_parts = planter_links.pin_parts

    def without_F(spans, tol):
        parts, why = real_parts(spans, tol)
        return {k: v for k, v in parts.items() if k != "pin_F"}, why
    monkeypatch.setattr(planter_links, "pin_parts", without_F)
    real_pairs = planter.planter_pairs           # a few pairs without pin F, to keep the test short
    monkeypatch.setattr(planter, "planter_pairs", lambda *a, **k: tuple(
        q for q in real_pairs(*a, **k) if "pin_F" not in q.a + q.b and "arm_screws" in q.a + q.b))
    out = tmp_path / "o"
    assert main(["check", str(TEMPLATES / "planter.toml"), "--out", str(out), "-q", "--step", "10"]) == 1
    err = capsys.readouterr().err
    assert "joint arm 1 push rod end F on lever CF: arm1/pin_F is not built" in err
    checks = json.loads((out / "report.json").read_text())["interference"]["joint_checks"]
    bad = {c["joint"] for c in checks if not c["holds"]}
    assert bad == {f"arm {k} {j}" for k in (1, 2) for j in ("pin F in lever CF", "push rod end F on lever CF")}


def test_pin_F_bears_in_the_rod_ends_slot_over_the_cycle(planter_out):
    """Pin F stays in the slot across the rod's end with half its running fit's least clearance."""
    checks = json.loads((planter_out / "report.json").read_text())["interference"]["joint_checks"]
    row = next(c for c in checks if c["joint"] == "arm 1 push rod end F on lever CF")
    assert row["holds"] and row["part"] == "arm1/pin_F" and row["in"] == "arm1/push_rod"
    assert row["required_min_gap_mm"] > 0 and row["min_gap_mm"] >= row["required_min_gap_mm"]


def test_a_set_of_screws_is_one_screws_mesh_at_each_place_or_their_union_where_heads_meet():
    """Screws whose heads stay apart are one screw's mesh copied to each point: a closed mesh of
    the union's volume and bounds; heads that overlap are united, so the set weighs less."""
    import manifold3d as m3d
    import trimesh

    from geomgen.joints.hardware import screws
    from geomgen.parts.solid import cylinder_z
    s = tables.screw("M4")
    apart = [(0.0, 0.0), (20.0, 0.0), (0.0, 15.0)]
    part = screws("set", s, 12.0, apart, 5.0, tol=0.01, grip=8.0)
    union = m3d.Manifold.batch_boolean(
        [cylinder_z(r, a, b, 0.01 * 0.25).translate((x, y, 0.0)) for x, y in apart
         for r, a, b in ((s.dk / 2, 5.0, 5.0 + s.k), (s.d / 2, -3.0, 5.0), (s.tap_drill / 2, -7.0, -3.0))],
        m3d.OpType.Add)
    mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent and part.count == 3
    assert part.volume == pytest.approx(union.volume(), rel=1e-9)
    assert mesh.volume == pytest.approx(part.volume, rel=1e-9)
    lo, hi = np.array(union.bounding_box()[:3]), np.array(union.bounding_box()[3:])
    assert np.allclose(part.vertices.min(axis=0), lo) and np.allclose(part.vertices.max(axis=0), hi)
    close = screws("close", s, 12.0, [(0.0, 0.0), (s.dk * 0.8, 0.0)], 5.0, tol=0.01, grip=8.0)
    one = screws("one", s, 12.0, [(0.0, 0.0)], 5.0, tol=0.01, grip=8.0)
    assert one.volume < close.volume < 2.0 * one.volume
    assert trimesh.Trimesh(close.vertices, close.faces, process=False).is_watertight
