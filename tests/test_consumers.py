"""The outputs in the programs that consume them; each test skips when its program is absent."""

from __future__ import annotations

import shutil
import subprocess

import pytest
import trimesh


@pytest.mark.skipif(shutil.which("openscad") is None, reason="openscad not installed")
def test_openscad_imports_dxf_without_warning(seedmeter_out, tmp_path):
    for name in ("left__sun_gear", "left__carrier_plate", "left__port_plate", "left__hopper_end_plate"):
        dxf = seedmeter_out / "dxf" / f"{name}.dxf"
        scad = tmp_path / f"{name}.scad"
        scad.write_text(f'$fn = 720; linear_extrude(1) import("{dxf}");\n')
        out = tmp_path / f"{name}.stl"
        r = subprocess.run(["openscad", "-o", str(out), str(scad)], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        assert "WARNING" not in r.stderr and "ERROR" not in r.stderr, r.stderr
        # every layer imported: the label strokes enclose no area, the cut area is the part's
        # (OpenSCAD 2021 reads bulges as chords; they sag less than the 0.01 mm tolerance)
        ours = trimesh.load_mesh(seedmeter_out / "stl" / f"{name}.stl")
        theirs = trimesh.load_mesh(out)
        thickness = ours.bounds[1][2] - ours.bounds[0][2]
        assert theirs.volume == pytest.approx(ours.volume / thickness, rel=2e-3)


@pytest.mark.skipif(shutil.which("prusa-slicer") is None, reason="prusa-slicer not installed")
def test_prusaslicer_reads_manifold_and_slices(seedmeter_out, tmp_path):
    stl = seedmeter_out / "stl" / "left__sun_gear.stl"
    info = subprocess.run(["prusa-slicer", "--info", str(stl)], capture_output=True, text=True, timeout=300)
    assert info.returncode == 0, info.stderr
    fields = dict(line.split(" = ", 1) for line in info.stdout.splitlines() if " = " in line)
    assert fields["manifold"].strip() == "yes"
    assert int(fields["number_of_parts"]) == 1
    assert float(fields["volume"]) == pytest.approx(trimesh.load_mesh(stl).volume, rel=1e-4)
    gcode = tmp_path / "sun.gcode"
    r = subprocess.run(["prusa-slicer", "--export-gcode", "--output", str(gcode), str(stl)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert gcode.stat().st_size > 10_000


@pytest.mark.skipif(shutil.which("admesh") is None, reason="admesh not installed")
def test_admesh_finds_no_defects(seedmeter_out):
    for name in ("left__planet_gear_1", "manifold_1", "hopper"):
        r = subprocess.run(["admesh", str(seedmeter_out / "stl" / f"{name}.stl")],
                           capture_output=True, text=True, timeout=120)
        out = r.stdout
        for key in ("Edges fixed", "Facets removed", "Facets added", "Facets reversed", "Backwards edges"):
            line = next(l for l in out.splitlines() if l.strip().startswith(key))
            assert line.split(":")[1].split()[0] == "0", (name, line)


@pytest.mark.skipif(shutil.which("openscad") is None, reason="openscad not installed")
def test_openscad_imports_planter_dxf(planter_out, tmp_path):
    from geomgen.mechanisms import planter
    from geomgen.params import load_params
    from geomgen.profiles.contour import profile_area

    from conftest import TEMPLATES
    asm = planter.build(load_params(TEMPLATES / "planter.toml"))
    for name in ("arm1/arm_plate", "arm1/cam", "arm1/push_rod", "arm1/back_duckbill_plate",
                 "arm1/front_duckbill_plate", "carrier_plate", "idler_1"):
        dxf = planter_out / "dxf" / f"{name.replace('/', '__')}.dxf"
        scad = tmp_path / "p.scad"
        scad.write_text(f'$fn = 720; linear_extrude(1) import("{dxf}");\n')
        r = subprocess.run(["openscad", "-o", str(tmp_path / "p.stl"), str(scad)], capture_output=True,
                           text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        assert "WARNING" not in r.stderr and "ERROR" not in r.stderr, (name, r.stderr)
        area = trimesh.load_mesh(tmp_path / "p.stl").volume
        assert area == pytest.approx(profile_area(asm.part(name).profile), rel=2e-3), name
