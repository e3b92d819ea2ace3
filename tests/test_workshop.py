"""The workshop outputs: routes, print-ready STLs, nested sheets, bom.csv and the STEP assembly,
re-read by their own libraries and by the programs that consume them (skipped when absent)."""

from __future__ import annotations

import csv
import itertools
import json
import math
import re
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import ezdxf
import numpy as np
import pytest
import shapely
import trimesh

from conftest import ROOT, TEMPLATES, shared_output
from geomgen.cli import main
from geomgen.manufacturing.routes import PROCESSES
from geomgen.pipeline import run

SMALL = {"printer_bed": "[180.0, 180.0, 180.0]", "sheet": "[400.0, 300.0]"}


def _set(text: str, key: str, value: str) -> str:
    """The parameter text with ``key = value`` in place of the key's line (its comment kept)."""
    new, n = re.subn(rf"^{key} = [^#\n]*", f"{key} = {value}  ", text, count=1, flags=re.M)
    assert n == 1, key
    return new


def _small_copy(tmp: Path, name: str) -> Path:
    """The template with a 180 mm cube printer bed and a 400 x 300 mm sheet."""
    text = (TEMPLATES / f"{name}.toml").read_text()
    for k, v in SMALL.items():
        text = _set(text, k, v)
    path = tmp / f"{name}_small.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="session")
def seedmeter_small_out(tmp_path_factory) -> Path:
    return shared_output(tmp_path_factory, "seedmeter_small",
                         lambda f: run(_small_copy(f, "seedmeter"), f / "out", step_deg=15.0)) / "out"


@pytest.fixture(scope="session")
def outputs(seedmeter_out, planter_out, pickup_out, seedmeter_small_out) -> dict[str, Path]:
    return {"seedmeter": seedmeter_out, "planter": planter_out, "pickup": pickup_out,
            "seedmeter_small": seedmeter_small_out}


NAMES = ["seedmeter", "planter", "pickup", "seedmeter_small"]


def _report(out: Path) -> dict:
    return json.loads((out / "report.json").read_text())


@pytest.mark.parametrize("name", NAMES)
def test_every_part_has_a_route_and_its_files(outputs, name):
    out = outputs[name]
    rep = _report(out)
    mf = rep["manufacturing"]
    assert [r["part"] for r in mf["parts"]] == [p["name"] for p in rep["parts"]]
    listed = {f["path"] for f in rep["files"]}
    for row in mf["parts"]:
        assert row["process"] in PROCESSES
        assert row.get("fits", True), row
        assert row["quantity"] == 1
        for f in row["files"]:
            assert f in listed and (out / f).is_file()
        if row["process"] == "laser":
            assert row["thickness_mm"] > 0 and any(f.endswith(".dxf") for f in row["files"])
        if row["process"] == "print":
            assert row["files"] and all(f.startswith("print/") and f.endswith(".stl") for f in row["files"])
            assert row["on_largest_flat_face"]
        if row["process"] == "stock":
            assert row["stock"] and all(s["cut_length_mm"] > 0 for s in row["stock"])
    assert not any("no route" in w for w in rep["warnings"])
    expected_bed = [180.0] * 3 if name.endswith("small") else [250.0, 210.0, 220.0]
    assert mf["printer_bed_mm"] == expected_bed


def test_routes_of_the_published_parts(outputs):
    proc = {n: {r["part"]: r["process"] for r in _report(outputs[n])["manufacturing"]["parts"]} for n in NAMES}
    assert proc["seedmeter"]["hopper"] == "print"                   # 840 mm: printed in segments
    assert proc["seedmeter"]["manifold_1"] == "stock"                # tube with 12 needles
    assert proc["seedmeter"]["left/housing"] == "stock"              # a 260 mm ring, cut from tube
    assert proc["seedmeter"]["left/sun_gear"] == "laser"
    assert proc["planter"]["arm1/back_duckbill"] == "laser"            # a flat pattern, then bent
    assert proc["planter"]["carrier_plate"] == "laser"
    assert proc["planter"]["plug_280/arm1"] == "context"
    assert proc["pickup"]["finger_cylinder"] == "bought"
    assert proc["pickup"]["arm"] == "laser"
    assert proc["pickup"]["gripped_block"] == proc["pickup"]["tray"] == "context"


def _print_files(out: Path) -> list[tuple[str, Path]]:
    rows = _report(out)["manufacturing"]["parts"]
    return [(r["part"], out / f) for r in rows if r["process"] == "print" for f in r["files"]]


@pytest.mark.parametrize("name", NAMES)
def test_print_stls_lie_on_their_largest_flat_face_inside_the_bed(outputs, name):
    out = outputs[name]
    bed = _report(out)["manufacturing"]["printer_bed_mm"]
    files = _print_files(out)
    # the planter prints nothing now that its duckbills are sheet metal
    assert bool(files) == (name != "planter")
    for _, path in files:
        mesh = trimesh.load_mesh(path, process=True)
        assert mesh.is_watertight and mesh.volume > 0, path
        lo, hi = mesh.bounds
        assert lo[2] == pytest.approx(0.0, abs=1e-6)
        assert np.all(lo >= -1e-6) and np.all(hi <= np.asarray(bed) + 1e-6), (path, lo, hi)
        areas = np.asarray(mesh.facets_area)
        largest = np.nonzero(areas >= areas.max() * (1 - 1e-6))[0]      # a sheet's two faces tie
        down = [k for k in largest if mesh.facets_normal[k][2] < -1 + 1e-9
                and np.allclose(mesh.vertices[mesh.facets_boundary[k].ravel()][:, 2], 0.0, atol=1e-6)]
        assert down, path


def test_hopper_is_split_into_segments_joined_by_dowels(outputs, seedmeter_assembly):
    for name, pieces in (("seedmeter", 4), ("seedmeter_small", 5)):
        files = [p for part, p in _print_files(outputs[name]) if part == "hopper"]
        assert len(files) == pieces
        volumes = [trimesh.load_mesh(f).volume for f in files]
        dowel_hole = math.pi * (3.2 / 2) ** 2 * 6.0
        holes = 2 * 2 * (pieces - 1)
        whole = seedmeter_assembly.part("hopper").volume
        assert sum(volumes) == pytest.approx(whole - holes * dowel_hole, rel=2e-3)
    bom = _bom(outputs["seedmeter_small"])
    dowels = [r for r in bom if r["item"].startswith("steel dowel")]
    assert dowels and int(dowels[0]["quantity"]) == 2 * 4


@pytest.mark.skipif(shutil.which("prusa-slicer") is None, reason="prusa-slicer not installed")
@pytest.mark.parametrize("name", NAMES)
def test_prusaslicer_slices_every_print_stl_on_the_bed_cleanly(outputs, name, tmp_path):
    out = outputs[name]
    x, y, z = _report(out)["manufacturing"]["printer_bed_mm"]
    for _, path in _print_files(out):
        r = subprocess.run(["prusa-slicer", "--export-gcode", "--bed-shape", f"0x0,{x:g}x0,{x:g}x{y:g},0x{y:g}",
                            "--max-print-height", f"{z:g}", "--output", str(tmp_path / "p.gcode"), str(path)],
                           capture_output=True, text=True, timeout=300)
        text = (r.stdout + r.stderr).lower()
        assert r.returncode == 0, (path, r.stdout, r.stderr)
        assert "warning" not in text and "error" not in text, (path, r.stdout, r.stderr)
        assert (tmp_path / "p.gcode").stat().st_size > 0


def _sheet_outlines(path: Path) -> list[shapely.Polygon]:
    """The parts' outer outlines on a sheet DXF: the CUT contours not inside another."""
    doc = ezdxf.readfile(path)
    assert not doc.audit().has_errors
    polys = []
    for e in doc.modelspace().query("LWPOLYLINE CIRCLE"):
        if e.dxf.layer != "CUT":
            continue
        if e.dxftype() == "CIRCLE":
            polys.append(shapely.Point(e.dxf.center.x, e.dxf.center.y).buffer(e.dxf.radius, quad_segs=64))
        else:
            assert e.closed
            pts = [(v.x, v.y) for v in ezdxf.path.make_path(e).flattening(0.01)]
            polys.append(shapely.Polygon(pts).buffer(0))
    outer = [p for i, p in enumerate(polys)
             if not any(j != i and q.area > p.area and q.contains(p) for j, q in enumerate(polys))]
    return outer


@pytest.mark.parametrize("name", NAMES)
def test_sheets_hold_every_laser_part_once_without_overlap(outputs, name):
    out = outputs[name]
    mf = _report(out)["manufacturing"]
    laser = Counter(r["part"] for r in mf["parts"] if r["process"] == "laser")
    on_sheets = Counter(p for s in mf["sheets"] for p in s["parts"])
    assert on_sheets == laser
    gap = mf["nesting_gap_mm"]
    for s in mf["sheets"]:
        w, h = s["size_mm"]
        assert [w, h] == mf["sheet_mm"]
        outlines = _sheet_outlines(out / s["path"])
        assert len(outlines) == len(s["parts"])
        for p in outlines:
            x0, y0, x1, y1 = p.bounds
            assert x0 >= gap - 1e-6 and y0 >= gap - 1e-6 and x1 <= w - gap + 1e-6 and y1 <= h - gap + 1e-6
        for a, b in itertools.combinations(outlines, 2):
            assert a.distance(b) >= gap - 0.02, s["path"]
        used = sum(p.area for p in outlines)
        assert 0 < s["utilisation"] <= used / (w * h) + 1e-6


@pytest.mark.skipif(shutil.which("openscad") is None, reason="openscad not installed")
def test_openscad_imports_every_sheet_without_warning(outputs, tmp_path):
    for name in NAMES:
        for s in _report(outputs[name])["manufacturing"]["sheets"]:
            scad = tmp_path / "s.scad"
            scad.write_text(f'linear_extrude(1) import("{outputs[name] / s["path"]}");\n')
            r = subprocess.run(["openscad", "-o", str(tmp_path / "s.stl"), str(scad)], capture_output=True,
                               text=True, timeout=300)
            assert r.returncode == 0 and "WARNING" not in r.stderr, (s["path"], r.stderr)


def _bom(out: Path) -> list[dict]:
    with open(out / "bom.csv", newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.parametrize("name", NAMES)
def test_bom_counts_every_made_part(outputs, name):
    out = outputs[name]
    rows = _bom(out)
    mf = _report(out)["manufacturing"]
    def route(bom_process: str) -> str:          # sheet metal is cut on the laser, then formed
        return "laser" if bom_process.startswith("sheet metal: laser, then bend/roll") else bom_process

    count = {p["name"]: p.get("count", 1) for p in _report(out)["parts"]}
    for process in ("laser", "print", "bought"):
        parts = [r["part"] for r in mf["parts"] if r["process"] == process]
        # the shafts' retaining rings are bought by the stack, not as parts
        lines = [r for r in rows if route(r["process"]) == process and not r["item"].startswith("DIN 47")]
        in_bom = [p for r in lines for p in r["parts"].split()]
        assert sorted(in_bom) == sorted(parts)
        assert sum(int(r["quantity"]) for r in lines) == sum(count[p] for p in parts)
    assert not any(r["process"] == "context" for r in rows)
    assert "## Bill of materials" in (out / "report.md").read_text()


def test_bom_lists_the_manifold_stock(seedmeter_out):
    rows = {r["item"]: r for r in _bom(seedmeter_out)}
    tube = rows["tube D24 x 2"]
    assert tube["process"] == "stock" and int(tube["quantity"]) == 4 and "12 radial holes" in tube["size"]
    assert int(rows["tube D12 x 1"]["quantity"]) == 48                 # the needles


FREECAD_SCRIPT = """
import json, sys, Part
shape = Part.read(sys.argv[-2])
json.dump({"solids": [s.Volume for s in shape.Solids], "valid": shape.isValid()}, open(sys.argv[-1], "w"))
"""


@pytest.mark.skipif(shutil.which("freecadcmd") is None, reason="freecad not installed")
@pytest.mark.parametrize("name", ["seedmeter", "planter", "pickup"])
def test_freecad_reads_the_step_with_one_solid_per_made_part(outputs, name, tmp_path):
    out = outputs[name]
    mf = _report(out)["manufacturing"]
    made = [r["part"] for r in mf["parts"] if r["process"] in ("laser", "print", "stock")]
    solids = mf["step_solids"]
    # every made part, and the bought elements as envelopes named by their designation
    assert [p for p in dict.fromkeys(s["part"] for s in solids) if p in made] == made
    bought = {r["part"]: r["catalogue"] for r in mf["parts"] if r["process"] == "bought"}
    for s in solids:
        if s["part"] in bought:
            assert s["name"].endswith(f"[{bought[s['part']]}]")
    script = tmp_path / "read.py"
    script.write_text(FREECAD_SCRIPT)
    result = tmp_path / "r.json"
    r = subprocess.run(["freecadcmd", str(script), "--pass", str(out / "assembly.step"), str(result)],
                       capture_output=True, text=True, timeout=600)
    if not result.exists():          # older freecadcmd runs the script with no arguments after it
        code = FREECAD_SCRIPT.replace("sys.argv[-2]", repr(str(out / "assembly.step"))).replace(
            "sys.argv[-1]", repr(str(result)))
        script.write_text(code)
        r = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, timeout=600)
    got = json.loads(result.read_text())
    assert got["valid"], r.stdout
    assert len(got["solids"]) == len(solids)
    for s, vol in zip(solids, got["solids"]):
        assert vol == pytest.approx(s["volume_mm3"], rel=5e-3), s["name"]
    volume = {p["name"]: p["volume_mm3"] for p in _report(out)["parts"]}
    pieces = {p: sum(1 for s in solids if s["part"] == p) for p in volume}
    for s, vol in zip(solids, got["solids"]):
        assert vol * pieces[s["part"]] == pytest.approx(volume[s["part"]], rel=5e-3), s["name"]


def test_step_is_ap214_with_true_circles_and_named_solids(outputs):
    text = (outputs["pickup"] / "assembly.step").read_text()
    assert "AUTOMOTIVE_DESIGN" in text and "CIRCLE(" in text and "'arm'" in text
    gears = (outputs["planter"] / "assembly.step").read_text()
    assert "B_SPLINE_CURVE_WITH_KNOTS" in gears


@pytest.mark.parametrize("setting, value, key", [
    ("printer_bed", "[0.0, 210.0, 220.0]", "manufacturing.printer_bed"),
    ("printer_bed", "[-250.0, 210.0, 220.0]", "manufacturing.printer_bed"),
    ("printer_bed", "[nan, 210.0, 220.0]", "manufacturing.printer_bed"),
    ("printer_bed", "[5.0, 5.0, 5.0]", "manufacturing.printer_bed"),
    ("sheet", "[inf, 400.0]", "manufacturing.sheet"),
    ("sheet", "[20.0, 20.0]", "manufacturing.sheet"),
    ("nesting_gap", "-1.0", "manufacturing.nesting_gap"),
    ("baffle", '"PETG"\nspoke = "steel"', "manufacturing.materials.spoke"),
])
def test_bad_manufacturing_settings_exit_2_and_write_nothing(tmp_path, capsys, setting, value, key):
    text = _set((TEMPLATES / "pickup.toml").read_text(), setting, value)
    src = tmp_path / "bad.toml"
    src.write_text(text)
    out = tmp_path / "o"
    assert main(["generate", str(src), "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert key in err and "allowed" in err, err
    assert not out.exists()


def test_gap_narrower_than_the_kerf_is_refused(tmp_path, capsys):
    text = _set(_set((TEMPLATES / "pickup.toml").read_text(), "kerf", "0.2"), "nesting_gap", "0.1")
    src = tmp_path / "bad.toml"
    src.write_text(text)
    assert main(["check", str(src), "--out", str(tmp_path / "o"), "-q"]) == 2
    err = capsys.readouterr().err
    assert "manufacturing.nesting_gap" in err, err


def test_a_part_too_big_for_every_route_is_a_warning(tmp_path):
    """330 mm duckbill shells: their flat patterns fit no 300 mm sheet, and a sheet-metal part
    is made no other way: named in a warning, never left out."""
    text = (TEMPLATES / "planter.toml").read_text().replace("L4 = 145.0 ", "L4 = 330.0 ", 1)
    text = _set(text, "sheet", "[300.0, 300.0]")
    src = tmp_path / "long.toml"
    src.write_text(text)
    out = tmp_path / "o"
    r = subprocess.run([sys.executable, str(ROOT / "cli.py"), "check", str(src), "--out", str(out), "--step", "10"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode in (0, 1), r.stderr
    rep = _report(out)
    rows = {row["part"]: row for row in rep["manufacturing"]["parts"]}
    assert rows["arm1/back_duckbill"]["fits"] is False and "flat pattern" in rows["arm1/back_duckbill"]["note"]
    assert any(w.startswith("arm1/back_duckbill: no route") for w in rep["warnings"])
    assert "arm1/back_duckbill: no route" in r.stderr


def test_step_gear_flanks_are_b_splines_within_the_tolerance():
    """The STEP wire of a gear (B-splines through the sampled flanks, true arcs) stays within
    output.tolerance of the involute outline sampled 20 times finer."""
    from OCP.BRepAdaptor import BRepAdaptor_Curve
    from OCP.GeomAbs import GeomAbs_BSplineCurve, GeomAbs_Circle
    from OCP.TopAbs import TopAbs_EDGE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    from geomgen.export.step import contour_wire
    from geomgen.params import load_params
    from geomgen.profiles.contour import discretize
    from geomgen.profiles.gear import gear_outline, gear_specs

    tol = 0.01
    gt = load_params(TEMPLATES / "seedmeter.toml").gear_train
    sun, _ = gear_specs(gt, [(gt.Z1, gt.x1), (gt.Z2, gt.x2)])
    coarse, _ = gear_outline(sun, tol)
    fine, _ = gear_outline(sun, tol / 20)
    exact = shapely.LinearRing(discretize(fine, tol / 20))
    kinds = Counter()
    worst = 0.0
    explorer = TopExp_Explorer(contour_wire(coarse), TopAbs_EDGE)
    as_edge = getattr(TopoDS, "Edge", None) or TopoDS.Edge_s      # OCP 8, OCP 7
    while explorer.More():
        curve = BRepAdaptor_Curve(as_edge(explorer.Current()))
        kinds[curve.GetType()] += 1
        for u in np.linspace(curve.FirstParameter(), curve.LastParameter(), 9):
            p = curve.Value(float(u))
            worst = max(worst, exact.distance(shapely.Point(p.X(), p.Y())))
        explorer.Next()
    assert kinds[GeomAbs_BSplineCurve] >= 2 * sun.z          # both flanks of every tooth
    assert kinds[GeomAbs_Circle] >= sun.z                    # tip arcs
    assert worst <= tol + tol / 20


def test_sheet_reports_the_corner_its_nest_uses(outputs):
    for name in NAMES:
        mf = _report(outputs[name])["manufacturing"]
        for s in mf["sheets"]:
            outlines = _sheet_outlines(outputs[name] / s["path"])
            x1 = max(p.bounds[2] for p in outlines)
            y1 = max(p.bounds[3] for p in outlines)
            w, h = s["used_mm"]
            assert x1 <= w + 1e-6 <= s["size_mm"][0] + 1e-6 and y1 <= h + 1e-6 <= s["size_mm"][1] + 1e-6


FREECAD_OVERLAPS = """
import itertools, json, sys, Part
solids = Part.read(sys.argv[-3]).Solids
skip = {tuple(p) for p in json.load(open(sys.argv[-2]))}
out = []
for (i, a), (j, b) in itertools.combinations(enumerate(solids), 2):
    if (i, j) not in skip and a.BoundBox.intersect(b.BoundBox):
        v = a.common(b).Volume
        if v > 0.5:
            out.append([i, j, v])
json.dump(out, open(sys.argv[-1], "w"))
"""


@pytest.mark.skipif(shutil.which("freecadcmd") is None, reason="freecad not installed")
@pytest.mark.parametrize("name", ["seedmeter", "planter", "pickup"])
def test_no_two_step_solids_overlap_but_a_named_press_fit(outputs, name, tmp_path):
    """FreeCAD's common() of every two solids of the STEP (shafts, bearings and screws in place):
    none over 0.5 mm^3, unless the joint table names a press fit between their parts.  Pairs the
    sweep certified clear over the whole cycle (phase 0 with them) are left to its certificate."""
    out = outputs[name]
    report = _report(out)
    names = [s["part"] for s in report["manufacturing"]["step_solids"]]
    press = {frozenset(j["parts"]) for j in report["manufacturing"]["joints"]
             if j["clearance_um"] is not None and j["clearance_um"][1] <= 0}
    clear = {frozenset((p["a"], p["b"])) for p in report["interference"]["pairs"]
             if not p["collides"] and p.get("window_deg") is None and p.get("certified_min_clearance_mm", 0.0) > 0.0}
    skip = [[i, j] for i, j in itertools.combinations(range(len(names)), 2) if frozenset((names[i], names[j])) in clear]
    (tmp_path / "skip.json").write_text(json.dumps(skip))
    script = tmp_path / "overlaps.py"
    script.write_text(FREECAD_OVERLAPS)
    result = tmp_path / "o.json"
    args = [str(out / "assembly.step"), str(tmp_path / "skip.json"), str(result)]
    subprocess.run(["freecadcmd", str(script), "--pass", *args], capture_output=True, text=True, timeout=900)
    if not result.exists():          # older freecadcmd runs the script with no arguments after it
        code = FREECAD_OVERLAPS
        for k, arg in zip((-3, -2, -1), args):
            code = code.replace(f"sys.argv[{k}]", repr(arg))
        script.write_text(code)
        subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True, timeout=900)
    bad = [(names[i], names[j], v) for i, j, v in json.loads(result.read_text())
           if frozenset((names[i], names[j])) not in press]
    assert not bad
