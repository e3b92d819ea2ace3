"""Same results on any machine: the lock and the bounds agree, the certificate does not hang on
boolean noise, a certificate that falls short says so, and the report names the versions."""

from __future__ import annotations

import json
import re
import sys
import tomllib
from dataclasses import replace
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
from packaging.requirements import Requirement

from conftest import ROOT, TEMPLATES
from geomgen import cli
from geomgen.interference import advancement, planar
from geomgen.interference.sweep import sweep
from geomgen.interference.tolerance import certified_floor
from geomgen.mechanisms.assembly import Assembly
from geomgen.pipeline import run


def _locked() -> dict[str, str]:
    """{normalised name: version} of every package in requirements.lock."""
    text = (ROOT / "requirements.lock").read_text()
    return {_norm(m.group(1)): m.group(2) for m in re.finditer(r"^([A-Za-z0-9_.\-]+)==(\S+) \\$", text, re.M)}


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def test_the_lock_pins_every_dependency_within_the_ranges_with_hashes():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    locked = _locked()
    wanted = project["dependencies"] + [d for extra in project["optional-dependencies"].values() for d in extra]
    for spec in map(Requirement, wanted):
        name = _norm(spec.name)
        assert name in locked, f"{spec.name} is not in requirements.lock"
        assert spec.specifier.contains(locked[name], prereleases=True), (spec, locked[name])
    text = (ROOT / "requirements.lock").read_text()
    assert text.count("--hash=sha256:") >= len(locked)
    if Path(sys.prefix).resolve() == (ROOT / ".venv").resolve():
        # make's venv runs the suite with what the lock pins (test-lowest and test-newest do not)
        for name in ("numpy", "manifold3d", "shapely", "python-fcl", "trimesh"):
            assert metadata.version(name) == locked[name], name


def _pair_alone(asm: Assembly, a: str, b: str, parts=None):
    pair = next(p for p in asm.pairs if (p.a, p.b) == (a, b))
    chosen = parts or {p.name: p for p in asm.parts if p.name in (a, b)}
    (r,) = sweep(Assembly("t", tuple(chosen.values()), asm.motion, (pair,), cycle_deg=asm.cycle_deg),
                 np.arange(0.0, 360.0, 5.0))
    return r


def _dz(asm: Assembly, a: str, b: str) -> float:
    pl = asm.placements
    return float(pl[a].translate[2] - pl[b].translate[2])


def _roughened(part, z_lo: float, z_hi: float, by: float):
    """The part with the vertices of its tube's outer surface (r = 12 mm) outside z_lo..z_hi
    pushed out radially by ``by`` mm: manifold3d 4.0's bore-rim noise, a little worse."""
    v = part.vertices.copy()
    r = np.hypot(v[:, 0], v[:, 1])
    pick = ((v[:, 2] < z_lo) | (v[:, 2] > z_hi)) & (np.abs(r - 12.0) < 0.05)
    assert pick.sum() > 10
    v[pick, :2] *= (1.0 + by / r[pick])[:, None]
    return replace(part, vertices=v)


@pytest.mark.parametrize("noise_mm", [0.0, 1e-3])
def test_the_manifold_against_the_hopper_takes_the_exact_2d_path(seedmeter_assembly, noise_mm):
    # the tube's slice in the hopper's height is the whole 2D story: what lies beyond it sticks
    # out by no more than the noise, which the bound carries, so noise never changes the path
    asm = seedmeter_assembly
    parts = {p.name: p for p in asm.parts if p.name in ("manifold_1", "hopper")}
    dz = _dz(asm, "manifold_1", "hopper")
    hop = parts["hopper"]
    lo, hi = -dz, hop.thickness - dz                     # the hopper's height in the tube's frame
    if noise_mm:
        parts["manifold_1"] = _roughened(parts["manifold_1"], lo, hi, noise_mm)
    pp = planar.prism_pair(parts["manifold_1"], hop, dz)
    assert pp is not None and pp.rest is None
    assert pp.slack <= planar.REST_BAND_MM and (pp.slack >= noise_mm or noise_mm == 0.0)
    r = _pair_alone(asm, "manifold_1", "hopper", parts)
    assert not r.collides
    assert r.queries.path > 0 and r.queries.distance == 0      # the 2D walk, no FCL
    assert r.min_clearance_mm == pytest.approx(1.0, abs=0.01)
    assert certified_floor(r.min_clearance_mm) <= r.certified_min_mm <= r.min_clearance_mm
    assert r.min_clearance_mm - r.certified_min_mm >= pp.slack     # the slack is carried, not assumed 0


def test_a_pair_that_cannot_be_tightened_is_named_and_the_flag_is_false(tmp_path, monkeypatch, capsys):
    # no budget to raise a certificate after the walk: the walk's own steps leave the far pairs
    # certified to about half their clearance, which the guarantee does not allow
    for name in ("TIGHTEN_BUDGET", "FALLBACK_BUDGET", "REFINE_BUDGET", "SCAN_BUDGET"):
        monkeypatch.setattr(advancement, name, 0)
    monkeypatch.setattr(advancement, "COVER", 10**6)
    out = tmp_path / "pickup"
    code = cli.main(["check", str(TEMPLATES / "pickup.toml"), "--out", str(out), "--step", "5", "-q"])
    assert code == 1                                    # the published set's push into the tray
    report = json.loads((out / "report.json").read_text())
    st = report["interference"]["stats"]
    assert st["all_clear_pairs_certified"] is False
    short = {(s["a"], s["b"]) for s in st["uncertified_pairs"]}
    assert short
    pairs = {(p["a"], p["b"]): p for p in report["interference"]["pairs"]}
    for a, b in short:
        p = pairs[(a, b)]                              # each keeps the certificate it has
        assert not p["collides"] and p["certified_min_clearance_mm"] < certified_floor(p["min_clearance_mm"])
    for p in pairs.values():                           # and no other pair is short
        if (p["a"], p["b"]) not in short and "certified_min_clearance_mm" in p:
            assert p["certified_min_clearance_mm"] >= certified_floor(p["min_clearance_mm"]) - 1e-9
    err = capsys.readouterr().err
    md = (out / "report.md").read_text()
    for a, b in short:
        assert f"could not certify {a} x {b}" in err
        assert f"could not certify {a} x {b}" in md and f"{a} x {b}" in st["guarantee"]
    assert "Not kept for" in md


def test_the_report_names_the_versions_that_made_it(tmp_path):
    run(TEMPLATES / "pickup.toml", tmp_path / "a", report_only=True, step_deg=10.0)
    run(TEMPLATES / "pickup.toml", tmp_path / "b", report_only=True, step_deg=10.0)
    ra, rb = ((tmp_path / d / "report.json").read_bytes() for d in ("a", "b"))
    assert ra == rb                                     # still byte-identical on one machine
    prov = json.loads(ra)["provenance"]
    import platform
    assert prov["python"] == platform.python_version()
    for name in ("numpy", "trimesh", "manifold3d", "python-fcl", "usd-core", "shapely", "ezdxf"):
        assert prov["packages"][name] == metadata.version(name), name
    assert prov["packages"]["OCP"] == metadata.version("cadquery-ocp-novtk")
    md = (tmp_path / "a" / "report.md").read_text()
    assert f"manifold3d {metadata.version('manifold3d')}" in md
