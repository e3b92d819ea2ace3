"""Far pairs certified by their separation along the directions across the gap (``interference.separation``)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import fcl
import manifold3d as m3d
import numpy as np
import pytest

from geomgen.api import load
from geomgen.interference import separation
from geomgen.interference.sweep import sweep
from geomgen.interference.tolerance import certified_floor, refine_tolerance, tolerance
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed, pose_matrices
from geomgen.parts.solid import Part, part_from_manifold
from geomgen.pipeline import build

ROOT = Path(__file__).resolve().parent.parent


def _part(name: str, solid: m3d.Manifold) -> Part:
    return part_from_manifold(name, solid, profile=None, thickness=0.0, color=(0.5, 0.5, 0.5), kind="plate")


def _fcl_min(a: Part, b: Part, pa: Poses, pb: Poses) -> np.ndarray:
    """FCL's distance of the two parts at each of their poses."""
    objs = []
    for part in (a, b):
        m = fcl.BVHModel()
        m.beginModel(len(part.vertices), len(part.faces))
        m.addSubModel(part.vertices, part.faces)
        m.endModel()
        objs.append(fcl.CollisionObject(m))
    ma, mb = pose_matrices(pa.translate, pa.rotate_z), pose_matrices(pb.translate, pb.rotate_z)
    out = []
    for x, y in zip(ma, mb):
        objs[0].setTransform(fcl.Transform(x[:3, :3], x[:3, 3]))
        objs[1].setTransform(fcl.Transform(y[:3, :3], y[:3, 3]))
        out.append(fcl.distance(objs[0], objs[1], fcl.DistanceRequest(), fcl.DistanceResult()))
    return np.array(out)


def _swing(phase_deg: np.ndarray) -> Poses:
    """A bar's pose swinging +-40 deg about a pivot 100 mm above the origin, once a cycle."""
    turn = -90.0 + 40.0 * np.sin(np.radians(phase_deg))
    return Poses(np.column_stack([np.zeros(len(phase_deg)), np.full(len(phase_deg), 100.0), np.zeros(len(phase_deg))]),
                 turn)


BAR = m3d.Manifold.cube((60.0, 8.0, 6.0)).translate((0.0, -4.0, 0.0))       # along its x from the pivot
BLOCK = m3d.Manifold.cube((30.0, 10.0, 6.0)).translate((-15.0, 0.0, 0.0))    # below it, 30 mm under its reach


def test_the_separation_along_the_gap_is_the_distance_of_convex_parts_and_never_above_it():
    bar, block = _part("bar", BAR), _part("block", BLOCK)
    phase = np.arange(0.0, 360.0, 7.5)
    pa, pb = _swing(phase), fixed((0.0, 0.0, 0.0), 0.0, len(phase))
    d = _fcl_min(bar, block, pa, pb)
    ha, hb = separation.hull_points(bar.vertices), separation.hull_points(block.vertices)
    ma, mb = pose_matrices(pa.translate, pa.rotate_z), pose_matrices(pb.translate, pb.rotate_z)
    nodes = np.arange(len(phase))
    for i in nodes:
        n = separation.direction(ha, hb, ma[i], mb[i])
        # along the direction found at a phase, the convex parts' separation is their distance there (to
        # a thousandth: the certificate needs a fiftieth)
        at = separation.separation(ha, hb, pa, pb, nodes[i:i + 1], [n])[0]
        assert at == pytest.approx(d[i], rel=1e-3) and at <= d[i] + 1e-9
        # and along it, at every other phase, a lower bound on theirs
        assert np.all(separation.separation(ha, hb, pa, pb, nodes, [n]) <= d + 1e-9)


def test_a_bar_swinging_over_a_block_far_below_is_certified_in_a_few_queries():
    bar, block = _part("bar", BAR), _part("block", BLOCK)

    def motion(phase_deg: np.ndarray) -> dict[str, Poses]:
        return {"bar": _swing(phase_deg), "block": fixed((0.0, 0.0, 0.0), 0.0, len(phase_deg))}

    asm = Assembly("test", (bar, block), motion, (PairSpec("bar", "block"),))
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    m, c = r.min_clearance_mm, r.certified_min_mm
    # the bar's lower corner reaches sqrt(60^2 + 4^2) below the pivot, 100 mm above the ground,
    # where it leans atan(4 / 60): the block's top is 10 mm high
    least = 100.0 - math.hypot(60.0, 4.0) - 10.0
    assert not r.collides and least <= m <= least + refine_tolerance(least)
    assert certified_floor(m) <= c <= least <= m and m - c <= tolerance(m)
    assert r.queries.distance <= 2
    fine = np.arange(0.0, 360.0, 0.05)
    assert c <= _fcl_min(bar, block, _swing(fine), fixed((0.0, 0.0, 0.0), 0.0, len(fine))).min() + 1e-9


def test_a_block_within_the_hull_of_a_fork_is_left_to_the_walk():
    # a fork whose tines reach past a block standing between them: the hulls overlap, so no
    # direction separates them, and the general walk certifies the pair
    fork = _part("fork", m3d.Manifold.cube((80.0, 60.0, 6.0)).translate((-40.0, 0.0, 0.0))
                 - m3d.Manifold.cube((40.0, 50.0, 8.0)).translate((-20.0, -1.0, -1.0)))
    block = _part("block", m3d.Manifold.cube((10.0, 10.0, 6.0)).translate((-5.0, 0.0, 0.0)))

    def motion(phase_deg: np.ndarray) -> dict[str, Poses]:
        n = len(phase_deg)
        shift = 4.0 * np.sin(np.radians(phase_deg))
        return {"fork": Poses(np.column_stack([shift, np.zeros(n), np.zeros(n)]), np.zeros(n)),
                "block": fixed((0.0, 5.0, 0.0), 0.0, n)}

    asm = Assembly("test", (fork, block), motion, (PairSpec("fork", "block"),))
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    m, c = r.min_clearance_mm, r.certified_min_mm
    assert not r.collides and m == pytest.approx(11.0, abs=0.01)       # the tines at +-20, swung 4 mm
    assert certified_floor(m) <= c <= m


def test_the_pick_ups_far_pairs_take_a_few_queries_and_hold_against_fcl():
    a = build(load(ROOT / "templates" / "pickup.toml"))
    pairs = [p for p in a.pairs if (p.a, p.b) in {("arm", "tray"), ("clamp_screws_right", "tray")}]
    assert len(pairs) == 2
    sub = replace(a, pairs=tuple(pairs))
    fine = np.arange(0.0, a.cycle_deg, 0.5)
    poses = a.motion(fine)
    for r in sweep(sub, np.arange(0.0, a.cycle_deg, 1.0)):
        assert not r.collides and r.queries.distance <= 4, (r.a, r.b, r.queries)
        m, c = r.min_clearance_mm, r.certified_min_mm
        assert certified_floor(m) <= c <= m
        d = _fcl_min(a.part(r.a), a.part(r.b), poses[r.a], poses[r.b])
        assert c <= d.min() + 1e-9 and math.isfinite(c)
