"""The interference sweep on parts with known answers, and on the seed meter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geomgen.interference.sweep import sweep
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed
from geomgen.parts.solid import cylinder_z, part_from_manifold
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
    assert min(r.colliding_phases_deg) == math.ceil(lo)
    assert max(r.colliding_phases_deg) == math.floor(hi)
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


def test_far_parts_cost_no_distance_queries_beyond_the_first():
    asm = _two_tubes(lambda p: 500.0 + 0.0 * p)
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    assert r.distance_queries == 1
    assert r.min_clearance_mm == pytest.approx(480.0, abs=0.01)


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
