"""The sweep's certificate: shared verdicts, the directional bound, windows, workers, timings."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from dataclasses import replace

import manifold3d as m3d
import numpy as np
import pytest
import shapely

from conftest import ROOT, TEMPLATES
from geomgen.interference import paths, symmetry
from geomgen.interference.sweep import sweep
from geomgen.interference.tolerance import certified_floor, tolerance
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed
from geomgen.parts.solid import part_from_manifold
from geomgen.pipeline import run


def _box(name: str, length: float):
    """A 10 x 10 mm bar ``length`` long along x, from x = 0 (convex: FCL measures it exactly)."""
    solid = m3d.Manifold.cube((length, 10.0, 10.0)).translate((0.0, -5.0, -5.0))
    return part_from_manifold(name, solid, profile=None, thickness=0.0, color=(1, 1, 1), kind="bar")


def _turnstile(lengths: tuple[float, float, float, float]) -> Assembly:
    """Four bars on a hub turning once per cycle, 90 deg apart, pointing out from r = 20 mm,
    and a fixed post off to one side (so that each bar's smallest gap is at one phase)."""
    arms = [_box(f"arm_{k}", L) for k, L in enumerate(lengths, start=1)]
    post = part_from_manifold("post", m3d.Manifold.cube((8.0, 8.0, 30.0), True), profile=None, thickness=0.0,
                              color=(1, 1, 1), kind="post")

    def motion(ph):
        n = len(ph)
        out = {}
        for k in range(4):
            turn = ph + 90.0 * k
            a = np.radians(turn)
            out[f"arm_{k + 1}"] = Poses(np.column_stack([20.0 * np.cos(a), 20.0 * np.sin(a), np.zeros(n)]), turn)
        out["post"] = fixed((95.0, 30.0, 0.0), 0.0, n)
        return out

    pairs = tuple(PairSpec(f"arm_{k}", "post") for k in range(1, 5))
    pairs += tuple(PairSpec(f"arm_{k}", f"arm_{k % 4 + 1}") for k in range(1, 5))
    return Assembly("test", tuple(arms) + (post,), motion, pairs)


def _alone(asm: Assembly, pair: PairSpec, phases: np.ndarray):
    """The pair swept in an assembly of its own (nothing to share with)."""
    parts = tuple(p for p in asm.parts if p.name in (pair.a, pair.b))
    (r,) = sweep(Assembly("test", parts, asm.motion, (pair,)), phases)
    return r


def test_pairs_in_the_same_motion_up_to_a_phase_shift_share_one_verdict():
    asm = _turnstile((50.0, 50.0, 50.0, 50.0))
    phases = np.arange(0.0, 360.0, 1.0)
    results = {(r.a, r.b): r for r in sweep(asm, phases)}
    first = results[("arm_1", "post")]
    assert first.queries.narrow > 0 and not first.collides
    for k in (2, 3, 4):
        r = results[(f"arm_{k}", "post")]
        assert r.queries.narrow == 0                     # the verdict was not computed again
        assert r.min_clearance_mm == first.min_clearance_mm
        # less the (rounding) difference of the two motions
        assert first.certified_min_mm - 1e-9 <= r.certified_min_mm <= first.certified_min_mm
        # bar k is bar 1 a quarter turn later: its closest approach comes 90 (k - 1) deg earlier
        assert r.phase_deg == pytest.approx((first.phase_deg - 90.0 * (k - 1)) % 360.0, abs=1e-6)
        alone = _alone(asm, PairSpec(f"arm_{k}", "post"), phases)
        assert alone.min_clearance_mm == pytest.approx(r.min_clearance_mm, abs=0.01)
        assert alone.phase_deg == pytest.approx(r.phase_deg, abs=0.5)
    # neighbouring bars: all four in the same relative motion, one computed
    assert sum(results[(f"arm_{k}", f"arm_{k % 4 + 1}")].queries.narrow > 0 for k in range(1, 5)) == 1


def test_a_part_made_longer_does_not_share():
    asm = _turnstile((50.0, 50.0, 62.0, 50.0))
    phases = np.arange(0.0, 360.0, 1.0)
    results = {(r.a, r.b): r for r in sweep(asm, phases)}
    longer = results[("arm_3", "post")]
    assert longer.queries.narrow > 0                     # swept on its own
    assert longer.min_clearance_mm < results[("arm_1", "post")].min_clearance_mm - 5.0
    alone = _alone(asm, PairSpec("arm_3", "post"), phases)
    assert longer.min_clearance_mm == pytest.approx(alone.min_clearance_mm, abs=1e-9)
    # the two bars beside it meet it in motions of their own, unlike the other two pairs
    plan = symmetry.plan_shares(list(asm.pairs), {p.name: p for p in asm.parts},
                                asm.motion(np.arange(0.0, 360.0 + 1e-9, 0.01)), h=0.01, k=100, cycle=360.0)
    names = [(p.a, p.b) for p in asm.pairs]
    shared = {names[i] for i, s in enumerate(plan) if s is not None}
    assert ("arm_4", "post") in shared and ("arm_3", "post") not in shared
    assert ("arm_2", "arm_3") not in shared and ("arm_3", "arm_4") not in shared


def _rect(x0: float, x1: float, half: float) -> shapely.Polygon:
    return shapely.box(x0, -half, x1, half)


def _sampled_min(moving: shapely.Geometry, fixed_geom: shapely.Geometry, mo: paths.Motion2D,
                 i: int, j: int) -> float:
    """The exact 2D distance, sampled at every fine phase i..j."""
    out = math.inf
    for t in range(i, j + 1):
        placed = shapely.affinity.affine_transform(moving, [mo.c[t], -mo.s[t], mo.s[t], mo.c[t], mo.tx[t], mo.ty[t]])
        out = min(out, shapely.distance(placed, fixed_geom))
    return out


def test_the_directional_bound_follows_a_part_sliding_along_a_gap():
    # a needle tip at r = 100 mm turning over a concentric floor 1 mm beyond it: the gap
    # stays 1 mm while the tip travels 35 mm; the plain motion bound allows it to close
    tip = _rect(90.0, 100.0, 0.5)
    ring = [shapely.Point(0, 0).buffer(r, quad_segs=256) for r in (130.0, 101.0)]
    floor = ring[0].difference(ring[1])
    floor = floor.intersection(shapely.box(-200, -200, 200, 0.0))       # the lower half only
    ph = np.radians(np.linspace(-200.0, -160.0, 4001))                   # 0.01 deg steps
    mo = paths.Motion2D(np.cos(ph), np.sin(ph), np.zeros_like(ph), np.zeros_like(ph))
    i, j = 1000, 3000                                                    # 20 deg of it
    moved = 100.5 * math.radians(20.0) * 1.001                          # how far the tip can go
    ib = paths.interval_bound(paths.features([tip]), paths.features([floor]), mo, i, j,
                              radius=1.0 + moved, moved=moved, stride=5)
    truth = _sampled_min(tip, floor, mo, i, j)
    assert truth == pytest.approx(1.0, abs=3e-3)                          # the tip's corners
    assert ib.bound <= truth + 1e-9
    assert ib.bound >= truth - 0.005                                     # the gap, not gap - 35 mm
    # the plain bound from the two ends knows nothing of the direction
    assert (2.0 - moved) / 2.0 < 0.0


def test_the_directional_bound_holds_head_on_and_a_tenth_tighter_would_not():
    # the tip runs straight at a wall, slowing down: the distance falls by almost all the
    # bound allows, so a bound that allowed 10 % less fall would claim more than is true
    tip = _rect(0.0, 10.0, 0.5)
    wall = shapely.box(30.0, -20.0, 40.0, 20.0)
    t = np.linspace(0.0, 1.0, 2001)
    x = 15.0 * np.sin(t * math.pi / 2)                                   # 15 mm, then to rest
    mo = paths.Motion2D(np.ones_like(t), np.zeros_like(t), x, np.zeros_like(t))
    for i, j in ((0, 400), (0, 2000), (1500, 2000)):
        moved = float(np.abs(np.diff(x[i:j + 1])).sum()) * 1.001
        start = 20.0 - x[i]
        ib = paths.interval_bound(paths.features([tip]), paths.features([wall]), mo, i, j,
                                  radius=start + 1.0, moved=moved, stride=4)
        truth = _sampled_min(tip, wall, mo, i, j)
        allowed, fell = start - ib.bound, start - truth
        assert fell <= allowed + 1e-9, (i, j)           # the bound holds
        assert fell > 0.9 * allowed, (i, j)             # and shrinking its allowance by 10 % fails


def test_clear_pairs_are_certified_within_the_tolerance_on_every_template(seedmeter_report, planter_out,
                                                                           tmp_path):
    run(TEMPLATES / "pickup.toml", tmp_path / "pickup", report_only=True, step_deg=5.0)
    reports = [seedmeter_report, json.loads((planter_out / "report.json").read_text()),
               json.loads((tmp_path / "pickup" / "report.json").read_text())]
    for report in reports:
        inter = report["interference"]
        assert inter["stats"]["certified_tolerance"] == "max(0.01 mm, 2 % of the clearance)"
        for p in inter["pairs"]:
            if p["collides"] or p["kind"] == "joint":
                continue
            c, m = p["certified_min_clearance_mm"], p["min_clearance_mm"]
            assert certified_floor(m) - 1e-9 <= c <= m + 1e-9, (report["mechanism"], p["a"], p["b"])
            assert m - c <= tolerance(m) + 1e-9


def test_pairs_over_a_window_say_so(planter_out, tmp_path):
    run(TEMPLATES / "pickup.toml", tmp_path / "pickup", report_only=True, step_deg=5.0)
    for folder in (planter_out, tmp_path / "pickup"):
        report = json.loads((folder / "report.json").read_text())
        windowed = [p for p in report["interference"]["pairs"] if "window_deg" in p]
        assert windowed, report["mechanism"]
        md = (folder / "report.md").read_text()
        for p in windowed:
            lo, hi = p["window_deg"]
            assert 0.0 <= lo <= hi <= 360.0
            assert (f"[{lo:g}, {hi:g})" if hi > lo else f"{lo:g} at once") in md
    # the pick-up's block is checked only while it is held
    pickup = json.loads((tmp_path / "pickup" / "report.json").read_text())
    block = [p for p in pickup["interference"]["pairs"] if p["a"] == "gripped_block"]
    assert block and all("window_deg" in p for p in block)
    mesh = [p for p in json.loads((planter_out / "report.json").read_text())["interference"]["pairs"]
            if p["kind"] == "mesh"]
    assert mesh and all(p["period_deg"] > 0 for p in mesh)


def test_the_worker_count_does_not_change_the_verdicts(seedmeter_assembly):
    # every colliding needle pair and every fourth of the others (of several kinds): enough for
    # two workers to split them, at a quarter of the whole sweep's time
    pairs = tuple(pr for i, pr in enumerate(seedmeter_assembly.pairs)
                  if i % 4 == 0 or (pr.a.startswith("manifold") and pr.b.startswith("manifold")))
    some = replace(seedmeter_assembly, pairs=pairs)
    phases = np.arange(0.0, 360.0, 5.0)
    one = sweep(some, phases, workers=1)
    two = sweep(some, phases, workers=2)
    assert len(one) == len(pairs) > 40 and sum(r.collides for r in one) == 4
    assert len({pr.kind for pr in pairs}) > 1
    for r1, r2 in zip(one, two):
        assert (r1.a, r1.b, r1.collides, r1.colliding_ranges_deg) == (r2.a, r2.b, r2.collides, r2.colliding_ranges_deg)
        assert r1.min_clearance_mm == r2.min_clearance_mm and r1.certified_min_mm == r2.certified_min_mm
        assert r1.phase_deg == r2.phase_deg


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, str(ROOT / "cli.py"), *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600)


def test_a_coarse_step_still_finds_the_needles_meeting(tmp_path):
    r = _cli("check", str(TEMPLATES / "seedmeter.toml"), "--out", str(tmp_path / "o"), "--step", "30", "-q")
    assert r.returncode == 1, r.stderr
    pairs = {(p["a"], p["b"]): p for p in json.loads((tmp_path / "o" / "report.json").read_text())
             ["interference"]["pairs"]}
    p34 = pairs[("manifold_3", "manifold_4")]
    assert p34["collides"]
    runs = p34["colliding_phases_deg"]
    assert runs[0] == pytest.approx([38.76, 51.24], abs=0.011)
    # each neighbouring pair meets there once a turn: 45 deg + k 90 deg over the four
    centres = sorted(round((lo + hi) / 2.0, 1) % 360.0 for (a, b), p in pairs.items()
                     if a.startswith("manifold") and b.startswith("manifold") and p["collides"]
                     for lo, hi in p["colliding_phases_deg"])
    assert centres == [45.0, 135.0, 225.0, 315.0]


def test_timings_go_to_their_own_file_and_the_output_stays_the_same(tmp_path):
    plain = _cli("check", str(TEMPLATES / "pickup.toml"), "--out", str(tmp_path / "a"), "--step", "10", "-q")
    timed = _cli("check", str(TEMPLATES / "pickup.toml"), "--out", str(tmp_path / "b"), "--step", "10", "-q",
                 "--timings", str(tmp_path / "t.json"))
    assert plain.returncode == timed.returncode == 1
    data = json.loads((tmp_path / "t.json").read_text())
    assert set(data) == {"total_s", "stages_s"}
    assert {"parameters", "parts", "sweep", "report"} <= set(data["stages_s"])
    assert all(v >= 0.0 for v in data["stages_s"].values())
    assert sum(data["stages_s"].values()) <= data["total_s"] + 1e-6
    assert (tmp_path / "a" / "report.json").read_bytes() == (tmp_path / "b" / "report.json").read_bytes()
    assert not any("timing" in p.name for p in (tmp_path / "b").iterdir())
    missing = _cli("check", str(TEMPLATES / "pickup.toml"), "--out", str(tmp_path / "c"), "--step", "10", "-q",
                   "--timings", str(tmp_path / "no" / "t.json"))
    assert missing.returncode == 4 and "timings" in missing.stderr and not (tmp_path / "c").exists()
