"""The interference sweep on parts with known answers, and on the seed meter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geomgen.interference.motion_bound import bounding_circle, cumulative, segment_bounds
from geomgen.interference.advancement import REFINE_BUDGET, SCAN_BUDGET
from geomgen.interference.sweep import sweep
from geomgen.interference.tolerance import certified_floor
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed
from geomgen.parts.solid import cylinder_z, part_from_manifold, to_manifold
import manifold3d as m3d


def _tube(name: str, radius: float, length: float = 200.0, tol: float = 0.001):
    solid = cylinder_z(radius, -length / 2, length / 2, tol) - cylinder_z(radius - 2.0, -length, length, tol)
    return part_from_manifold(name, solid, profile=None, thickness=0.0, color=(1, 1, 1), kind="tube")


def _two_tubes(centre_distance) -> Assembly:
    """Tube a at the origin; tube b beside it at centre distance d(phase) along x."""
    a, b = _tube("a", 10.0), _tube("b", 10.0)

    def motion(ph):
        n = len(ph)
        d = centre_distance(np.radians(ph))
        return {"a": fixed((0.0, 0.0, 0.0), 0.0, n),
                "b": Poses(np.column_stack([d, np.zeros(n), np.zeros(n)]), ph * 3.0)}

    return Assembly("test", (a, b), motion, (PairSpec("a", "b"),))


def test_parallel_tubes_clearance_is_analytic():
    # centre distance 30 + 5 cos(phase): smallest 25 at 180 deg, so the gap is 25 - 20 = 5 mm
    asm = _two_tubes(lambda p: 30.0 + 5.0 * np.cos(p))
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    assert not r.collides
    assert r.min_clearance_mm == pytest.approx(5.0, abs=0.01)
    assert r.phase_deg == pytest.approx(180.0, abs=1.0)


def test_colliding_tubes_are_caught_at_the_right_phases():
    # centre distance 30 + 15 cos(phase) < 20 (touching) when cos < -2/3: 131.8 .. 228.2 deg
    asm = _two_tubes(lambda p: 30.0 + 15.0 * np.cos(p))
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    assert r.collides
    lo, hi = math.degrees(math.acos(-2 / 3)), 360 - math.degrees(math.acos(-2 / 3))
    # the ends are located to the walk's fine step (0.01 deg), not the 1 deg samples
    (first, last), = r.colliding_ranges_deg
    assert first == pytest.approx(lo, abs=0.011) and first >= lo - 1e-9
    assert last == pytest.approx(hi, abs=0.011) and last <= hi + 1e-9
    assert r.phase_deg == pytest.approx(180.0, abs=25.0)
    assert r.min_clearance_mm < 0.0
    assert r.penetration_volume_mm3 > 0.0


def test_a_part_wholly_inside_another_is_caught():
    big = part_from_manifold("big", m3d.Manifold.cube((100, 100, 100), True), profile=None,
                             thickness=0.0, color=(1, 1, 1), kind="box")
    small = part_from_manifold("small", m3d.Manifold.cube((10, 10, 10), True), profile=None,
                               thickness=0.0, color=(1, 1, 1), kind="box")

    def motion(ph):
        n = len(ph)
        # the small box wanders inside the big one, never touching its faces
        return {"big": fixed((0.0, 0.0, 0.0), 0.0, n),
                "small": Poses(np.column_stack([20 * np.cos(np.radians(ph)), np.zeros(n), np.zeros(n)]), ph)}

    (r,) = sweep(Assembly("test", (big, small), motion, (PairSpec("big", "small"),)), np.arange(0.0, 360.0, 10.0))
    assert r.collides and r.contained
    assert r.penetration_volume_mm3 == pytest.approx(1000.0, rel=1e-6)


def test_far_parts_cost_few_distance_queries():
    asm = _two_tubes(lambda p: 500.0 + 0.0 * p)
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    # a handful to measure and certify, not one per phase: the tube's spin loosens the bound
    assert r.distance_queries <= 1 + REFINE_BUDGET + SCAN_BUDGET
    assert r.min_clearance_mm == pytest.approx(480.0, abs=0.01)
    assert certified_floor(r.min_clearance_mm) <= r.certified_min_mm <= r.min_clearance_mm


def test_seedmeter_neighbouring_needles_collide_where_they_point_at_each_other(seedmeter_report):
    pairs = {(p["a"], p["b"]): p for p in seedmeter_report["interference"]["pairs"]}
    assert seedmeter_report["interference"]["collides"] is True
    # manifold 3 starts at 90 deg, manifold 4 at 180: they face each other when 3 is at 45,
    # that is at phase 45 (carrier clockwise)
    p34 = pairs[("manifold_3", "manifold_4")]
    assert p34["collides"] and p34["phase_deg"] == pytest.approx(45.0)
    (lo, hi), = p34["colliding_phases_deg"]
    assert lo < 45.0 < hi and 45.0 - lo == pytest.approx(hi - 45.0)
    assert seedmeter_report["derived"]["adjacent_needles"]["point_at_each_other_at_carrier_angle_deg"] == 45.0
    # opposite manifolds never meet; the hopper, gears and housing stay clear
    assert not pairs[("manifold_1", "manifold_3")]["collides"]
    for (a, b), p in pairs.items():
        if not (a.startswith("manifold") and b.startswith("manifold")):
            assert not p["collides"], (a, b)
            assert p["min_clearance_mm"] > 0.0, (a, b)
    # the gears mesh with play, checked not ignored
    mesh = [p for p in pairs.values() if p["kind"] == "mesh"]
    assert len(mesh) == 8 and all(0.0 < p["min_clearance_mm"] < 0.2 for p in mesh)
    # the hopper clears the manifold ring by Dc: (78 - 12) - 65 = 1 mm
    assert pairs[("manifold_1", "hopper")]["min_clearance_mm"] == pytest.approx(1.0, abs=0.02)


def _blade_and_post(post_radius: float) -> Assembly:
    """A blade 0.4 mm thin from r = 10 to 70 mm spinning at 20 x the phase (20 deg per
    1 deg of phase, so its tip moves 24 mm between 1 deg samples), and a fixed post of
    radius 1 mm at ``post_radius`` and 10 deg: the blade sweeps through the post at
    phases 0.5 + 18 m deg, never at a whole degree."""
    blade = part_from_manifold("blade", m3d.Manifold.cube((60.0, 0.4, 10.0)).translate((10.0, -0.2, -5.0)),
                               profile=None, thickness=0.0, color=(1, 1, 1), kind="blade")
    post = part_from_manifold("post", cylinder_z(1.0, -20.0, 20.0, 0.001), profile=None, thickness=0.0,
                              color=(1, 1, 1), kind="post")
    at = (post_radius * math.cos(math.radians(10.0)), post_radius * math.sin(math.radians(10.0)), 0.0)

    def motion(ph):
        n = len(ph)
        return {"blade": Poses(np.zeros((n, 3)), 20.0 * ph), "post": fixed(at, 0.0, n)}

    return Assembly("test", (blade, post), motion, (PairSpec("blade", "post"),))


def test_a_thin_fast_part_between_samples_is_caught():
    asm = _blade_and_post(50.0)
    # a fixed 1 deg sweep sees nothing: no overlap at any whole degree (manifold3d, not FCL)
    poses = asm.motion(np.arange(0.0, 360.0, 1.0))
    blade, post = (to_manifold(asm.part(n)) for n in ("blade", "post"))
    mats = {n: poses[n].matrices() for n in ("blade", "post")}
    assert all((blade.transform(mats["blade"][i][:3]) ^ post.transform(mats["post"][i][:3])).volume() == 0.0
               for i in range(360))
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    assert r.collides
    # once per turn of the blade: 20 runs, each centred on 0.5 + 18 m deg, about 0.14 deg long
    assert len(r.colliding_ranges_deg) == 20
    for m, (lo, hi) in enumerate(r.colliding_ranges_deg):
        assert lo < 0.5 + 18.0 * m < hi
        assert 0.05 < hi - lo < 0.2
    assert r.penetration_volume_mm3 > 0.0


def test_a_thin_fast_part_that_clears_gets_a_certified_clearance():
    # the post 75 mm out: 75 - 1 - 70 = 4 mm past the blade's tip corner... at best
    asm = _blade_and_post(75.0)
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    tip = math.hypot(70.0, 0.2)             # the blade's outer corners
    assert not r.collides
    assert r.min_clearance_mm == pytest.approx(75.0 - 1.0 - tip, abs=0.01)
    assert certified_floor(r.min_clearance_mm) <= r.certified_min_mm <= r.min_clearance_mm


def test_the_motion_bound_holds_between_fine_phases():
    # a rod 50 mm long swinging about one end and sliding to and fro, and a fixed cube its
    # tip runs straight at: the distance falls almost as fast as the bound allows, never faster
    rod = part_from_manifold("a", m3d.Manifold.cube((50.0, 1.0, 1.0)).translate((0.0, -0.5, -0.5)),
                             profile=None, thickness=0.0, color=(1, 1, 1), kind="rod")
    cube = part_from_manifold("b", m3d.Manifold.cube((2.0, 2.0, 2.0), True), profile=None,
                              thickness=0.0, color=(1, 1, 1), kind="cube")

    def motion(ph):
        n = len(ph)
        x = 5.0 * np.sin(np.radians(2.0 * ph))
        return {"a": Poses(np.column_stack([x, np.zeros(n), np.zeros(n)]), 60.0 * np.sin(np.radians(ph))),
                "b": fixed((48.0, 30.0, 0.0), 0.0, n)}

    asm = Assembly("test", (rod, cube), motion, (PairSpec("a", "b"),))
    ph = np.linspace(0.0, 360.0, 3601)
    poses = asm.motion(ph)
    circles = {n: bounding_circle(asm.part(n).vertices) for n in ("a", "b")}
    S = cumulative(segment_bounds(poses["a"], poses["b"], circles["a"], circles["b"]))
    bodies = {n: _fcl_body(asm.part(n)) for n in ("a", "b")}
    mats = {n: poses[n].matrices() for n in ("a", "b")}
    d = np.array([_fcl_distance(bodies, mats, i) for i in range(len(ph))])
    gap = 5
    change, bound = np.abs(d[gap:] - d[:-gap]), S[gap:] - S[:-gap]
    assert np.all(change <= bound + 1e-9)
    assert (change / bound).max() > 0.95          # and it is nearly reached


def _fcl_body(part):
    import fcl
    bvh = fcl.BVHModel()
    bvh.beginModel(len(part.vertices), len(part.faces))
    bvh.addSubModel(part.vertices, part.faces)
    bvh.endModel()
    return fcl.CollisionObject(bvh, fcl.Transform())


def _fcl_distance(bodies, mats, i):
    import fcl
    for n, o in bodies.items():
        o.setTransform(fcl.Transform(mats[n][i][:3, :3], mats[n][i][:3, 3]))
    return fcl.distance(bodies["a"], bodies["b"], fcl.DistanceRequest(), fcl.DistanceResult())


def test_the_report_carries_the_certificate(seedmeter_out, seedmeter_report):
    inter = seedmeter_report["interference"]
    st = inter["stats"]
    assert set(st["queries"]) >= {"distance", "collide", "planar_distance", "planar_overlap", "containment"}
    assert st["phases_evaluated"] > inter["phases"]          # the walk checks between samples
    assert st["certified_tolerance"] == "max(0.01 mm, 2 % of the clearance)"
    assert st["all_clear_pairs_certified"] is True
    for p in inter["pairs"]:
        if p["collides"] or p["kind"] == "joint":
            assert "certified_min_clearance_mm" not in p
            continue
        # never more than the stated tolerance below the reported clearance, never above it
        c, m = p["certified_min_clearance_mm"], p["min_clearance_mm"]
        assert certified_floor(m) - 1e-9 <= c <= m + 1e-9, (p["a"], p["b"])
    md = (seedmeter_out / "report.md").read_text()
    assert st["guarantee"] in md and md.count("Guarantee:") == 1


def test_pairs_in_the_same_relative_motion_share_one_verdict(seedmeter_report):
    # both sides' gear trains turn alike: the right side's mesh is the left side's, computed once
    pairs = {(p["a"], p["b"]): p for p in seedmeter_report["interference"]["pairs"]}
    left, right = pairs[("left/sun_gear", "left/planet_gear_1")], pairs[("right/sun_gear", "right/planet_gear_1")]
    assert {k: v for k, v in left.items() if k not in ("a", "b")} == {k: v for k, v in right.items()
                                                                      if k not in ("a", "b")}
