"""The bound on two parts' distance over a turn about a fixed axis (``interference.revolution``)."""

from __future__ import annotations

import math
from dataclasses import replace

import fcl
import manifold3d as m3d
import numpy as np
import pytest

from geomgen.interference import revolution
from geomgen.interference.sweep import sweep
from geomgen.interference.tolerance import certified_floor, tolerance
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses, fixed
from geomgen.parts.solid import part_from_manifold


def _poses(x: np.ndarray, y: np.ndarray, turn_deg: np.ndarray, z: float = 0.0) -> Poses:
    return Poses(np.column_stack([x, y, np.full(len(x), z)]), np.asarray(turn_deg, dtype=float))


def test_a_planet_on_its_carrier_turns_about_its_own_axis():
    phase = np.linspace(0.0, 360.0, 721)
    a = np.radians(phase)
    carrier = _poses(np.zeros_like(a), np.zeros_like(a), phase)
    # the planet's frame origin 5 mm off its axis, which sits 40 mm out on the carrier
    spin = -2.5 * phase
    cx, cy = 40.0 * np.cos(a), 40.0 * np.sin(a)
    off = np.radians(phase + spin)
    planet = _poses(cx - (5.0 * np.cos(off)), cy - (5.0 * np.sin(off)), phase + spin)
    axes = revolution.fixed_axis(carrier, planet)
    assert axes is not None
    assert axes[0] == pytest.approx([40.0, 0.0], abs=1e-9)       # in the carrier's frame
    assert axes[1] == pytest.approx([5.0, 0.0], abs=1e-9)        # in the planet's
    # seen from the housing the planet orbits: no fixed axis; nor where the z offset changes
    housing = _poses(np.zeros_like(a), np.zeros_like(a), np.zeros_like(a))
    assert revolution.fixed_axis(housing, planet) is None
    lifted = Poses(carrier.translate + np.column_stack([0 * a, 0 * a, np.sin(a)]), carrier.rotate_z)
    assert revolution.fixed_axis(lifted, planet) is None


def _mesh(solid: m3d.Manifold):
    part = part_from_manifold("p", solid, profile=None, thickness=0.0, color=(0.5, 0.5, 0.5), kind="plate")
    return part.vertices, part.faces


def _fcl(v: np.ndarray, f: np.ndarray) -> fcl.BVHModel:
    m = fcl.BVHModel()
    m.beginModel(len(v), len(f))
    m.addSubModel(v, f)
    m.endModel()
    return m


def _sampled_min(va, fa, vb, fb, turns_deg: np.ndarray, axis_b: tuple[float, float]) -> float:
    """The FCL distance of a (fixed) and b turned about ``axis_b`` (a's frame) at each turn."""
    ga, gb = _fcl(va, fa), _fcl(vb, fb)
    out = math.inf
    for t in turns_deg:
        c, s = math.cos(math.radians(t)), math.sin(math.radians(t))
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        shift = np.array([axis_b[0], axis_b[1], 0.0]) - rot @ np.array([axis_b[0], axis_b[1], 0.0])
        r = fcl.DistanceResult()
        d = fcl.distance(fcl.CollisionObject(ga), fcl.CollisionObject(gb, fcl.Transform(rot, shift)),
                         fcl.DistanceRequest(), r)
        out = min(out, d)
    return out


def test_the_image_bound_is_exact_for_a_disc_and_never_above_the_distance():
    # a faceted disc of radius 10 about the axis, a block from r = 20 out at its height: their
    # least distance over a turn is 10 mm exactly (a vertex of the disc points at the block)
    disc = _mesh(m3d.Manifold.cylinder(5.0, 10.0, 10.0, 48))
    block = _mesh(m3d.Manifold.cube((2.0, 3.0, 4.0)).translate((20.0, -1.5, 0.5)))
    a = revolution.rz_boxes(*disc, np.zeros(2))
    b = revolution.rz_boxes(*block, np.zeros(2))
    bound = revolution.box_distance(a, b)
    assert bound == pytest.approx(10.0, abs=1e-5) and bound <= 10.0
    turns = np.arange(0.0, 360.0, 0.25)
    assert bound <= _sampled_min(*disc, *block, turns, (0.0, 0.0)) + 1e-9
    # a plate with a hole under a bar with a bump 0.5 mm above it, the axis off both origins
    plate = m3d.Manifold.cube((60.0, 40.0, 3.0)).translate((-30.0, -20.0, 0.0))
    plate = plate - m3d.Manifold.cylinder(3.0, 6.0, 6.0, 32).translate((15.0, 5.0, 0.0))
    arm = m3d.Manifold.cube((20.0, 4.0, 2.0)).translate((8.0, -2.0, 4.0)) + \
        m3d.Manifold.cube((4.0, 4.0, 1.0)).translate((20.0, -2.0, 3.5))
    pa, pb = _mesh(plate), _mesh(arm)
    axis = (3.0, -2.0)
    bound = revolution.box_distance(revolution.rz_boxes(*pa, np.array(axis)), revolution.rz_boxes(*pb, np.array(axis)))
    truth = _sampled_min(*pa, *pb, turns, axis)
    assert bound <= truth + 1e-9 and truth == pytest.approx(0.5, abs=1e-6)
    assert bound == pytest.approx(0.5, abs=1e-5)


def test_merged_boxes_hold_theirs_and_lower_the_bound_by_a_cell_at_most():
    rng = np.random.default_rng(3)
    lo = rng.uniform(0.0, 50.0, (400, 2))
    boxes = np.column_stack([lo, lo + rng.uniform(0.0, 2.0, (400, 2))])
    other = boxes[:200] + np.array([60.0, 3.0, 60.0, 3.0])
    for cell in (0.5, 4.0):
        m = revolution.merged(boxes, cell)
        assert len(m) < len(boxes)
        # every box lies inside some merged box
        held = ((boxes[:, None, 0] >= m[None, :, 0]) & (boxes[:, None, 1] >= m[None, :, 1])
                & (boxes[:, None, 2] <= m[None, :, 2]) & (boxes[:, None, 3] <= m[None, :, 3])).any(axis=1)
        assert held.all()
        exact = revolution.box_distance(boxes, other)
        assert exact - 2 * (cell + 2.0) <= revolution.box_distance(m, other) <= exact
    with pytest.raises(ValueError):
        revolution.merged(boxes, 0.0)


def test_a_turn_seen_from_far_off_is_certified_in_a_few_queries():
    # a hub turning in a frame, a screw head 30 mm off its rim: the motion bound alone would
    # need a node every fraction of a degree; the images certify it with one distance query
    hub = part_from_manifold("hub", m3d.Manifold.cylinder(6.0, 40.0, 40.0, 96) -
                             m3d.Manifold.cube((8.0, 8.0, 6.0)).translate((30.0, -4.0, 0.0)),
                             profile=None, thickness=0.0, color=(0.5, 0.5, 0.5), kind="plate")
    head = part_from_manifold("head", m3d.Manifold.cylinder(4.0, 4.0, 4.0, 32).translate((75.0, 0.0, 1.0)),
                              profile=None, thickness=0.0, color=(0.1, 0.1, 0.1), kind="screw")

    def motion(phase_deg: np.ndarray) -> dict[str, Poses]:
        n = len(phase_deg)
        return {"hub": Poses(np.zeros((n, 3)), np.asarray(phase_deg, dtype=float)),
                "head": fixed((0.0, 0.0, 0.0), 0.0, n)}

    asm = Assembly("test", (hub, head), motion, (PairSpec("head", "hub"),))
    (r,) = sweep(asm, np.arange(0.0, 360.0, 1.0))
    m, c = r.min_clearance_mm, r.certified_min_mm
    assert not r.collides and m == pytest.approx(31.0, abs=0.03)     # within the hub's facets
    assert certified_floor(m) <= c <= m and m - c <= tolerance(m)
    assert r.queries.distance <= 3
    # the faceted hub's vertices reach 40 mm: no turn brings it nearer than the bound
    verts = [(hub.vertices, hub.faces), (head.vertices, head.faces)]
    assert c <= _sampled_min(*verts[1], *verts[0], np.arange(0.0, 360.0, 0.5), (0.0, 0.0)) + 1e-9


def test_a_planet_seen_from_the_housing_is_bounded_about_the_carriers_axis():
    # a toothed planet (a 12-sided star) turning about its axis 60 mm out on a carrier, a post
    # fixed 20 mm beyond its orbit: no phase brings them nearer than the orbit's image allows,
    # and some phase comes within a hundredth of a millimetre of it
    star = m3d.CrossSection([[(16.0 * math.cos(k * math.pi / 12), 16.0 * math.sin(k * math.pi / 12)) if k % 2 == 0
                              else (13.0 * math.cos(k * math.pi / 12), 13.0 * math.sin(k * math.pi / 12))
                              for k in range(24)]])
    planet = _mesh(m3d.Manifold.extrude(star, 5.0))
    post = _mesh(m3d.Manifold.cylinder(5.0, 3.0, 3.0, 32).translate((99.0, 0.0, 0.0)))
    boxes = revolution.orbit_boxes(*planet, np.zeros(2), 60.0)
    assert boxes[:, 0].min() == pytest.approx(60.0 - 16.0, abs=1e-5)
    assert boxes[:, 2].max() == pytest.approx(60.0 + 16.0, abs=1e-5)
    bound = revolution.box_distance(revolution.rz_boxes(*post, np.zeros(2)), boxes)
    assert bound == pytest.approx(99.0 - 3.0 * math.cos(math.pi / 32) - 76.0, abs=0.05)
    ga, gb = _fcl(*post), _fcl(*planet)
    truth = math.inf
    for phase in np.arange(0.0, 360.0, 0.5):
        orbit, spin = math.radians(phase), math.radians(-3.7 * phase)
        rot = np.array([[math.cos(orbit + spin), -math.sin(orbit + spin), 0.0],
                        [math.sin(orbit + spin), math.cos(orbit + spin), 0.0], [0.0, 0.0, 1.0]])
        at = np.array([60.0 * math.cos(orbit), 60.0 * math.sin(orbit), 0.0])
        truth = min(truth, fcl.distance(fcl.CollisionObject(ga), fcl.CollisionObject(gb, fcl.Transform(rot, at)),
                                        fcl.DistanceRequest(), fcl.DistanceResult()))
    assert bound <= truth + 1e-9 and truth - bound < 0.5


def test_the_sweep_certifies_a_planet_against_the_housing_in_a_few_queries():
    star = m3d.CrossSection([[(16.0 * math.cos(k * math.pi / 12), 16.0 * math.sin(k * math.pi / 12)) if k % 2 == 0
                              else (13.0 * math.cos(k * math.pi / 12), 13.0 * math.sin(k * math.pi / 12))
                              for k in range(24)]])
    parts = (part_from_manifold("planet", m3d.Manifold.extrude(star, 5.0), profile=None, thickness=0.0,
                                color=(0.5, 0.5, 0.5), kind="gear"),
             part_from_manifold("carrier", m3d.Manifold.cylinder(3.0, 30.0, 30.0, 64).translate((0.0, 0.0, -10.0)),
                                profile=None, thickness=0.0, color=(0.5, 0.5, 0.5), kind="plate"),
             part_from_manifold("post", m3d.Manifold.cylinder(5.0, 3.0, 3.0, 32).translate((99.0, 0.0, 0.0)),
                                profile=None, thickness=0.0, color=(0.1, 0.1, 0.1), kind="post"))

    def motion(phase_deg: np.ndarray) -> dict[str, Poses]:
        ph = np.asarray(phase_deg, dtype=float)
        a = np.radians(ph)
        n = len(ph)
        return {"planet": Poses(np.column_stack([60.0 * np.cos(a), 60.0 * np.sin(a), np.zeros(n)]), ph - 3.7 * ph),
                "carrier": Poses(np.zeros((n, 3)), ph), "post": fixed((0.0, 0.0, 0.0), 0.0, n)}

    asm = Assembly("test", parts, motion, (PairSpec("post", "planet"), PairSpec("post", "carrier")))
    r = sweep(asm, np.arange(0.0, 360.0, 1.0))[0]
    m, c = r.min_clearance_mm, r.certified_min_mm
    assert not r.collides and certified_floor(m) <= c <= m and m - c <= tolerance(m)
    assert c == pytest.approx(20.0, abs=0.02)            # the tips' circle, 76 mm out, against the post
    assert r.queries.distance <= 60


def test_a_planet_bounded_by_its_orbit_but_nearest_elsewhere_is_left_to_the_general_walk(seedmeter_assembly):
    """The seed meter's frame screws against a planet: the orbit image bounds them at 13.0 mm
    everywhere, but where their boxes are nearest they are 24.6 mm apart, so that one query does
    not certify them.  What is left is finding the minimum: the general walk's, which stops at
    the floor, not the 2D walk, which certifies every phase again (36 090 bounds and 78 path
    queries where it ran)."""
    a = seedmeter_assembly
    pair = PairSpec("left/housing_frame_screws", "left/planet_gear_2")
    asm = replace(a, pairs=(pair, PairSpec("left/housing_frame_screws", "left/carrier_plate")))  # the carrier's frame
    r = sweep(asm, np.arange(0.0, a.cycle_deg, 1.0))[0]
    m, c = r.min_clearance_mm, r.certified_min_mm
    assert not r.collides and certified_floor(m) <= c <= m and m - c <= tolerance(m)
    assert c == pytest.approx(13.0, abs=0.01) and m < 13.0 + tolerance(13.0)
    # FCL at every 0.5 deg never finds them nearer than the certificate
    poses = a.motion(np.arange(0.0, a.cycle_deg, 0.5))
    objs = {}
    for name in (pair.a, pair.b):
        part = a.part(name)
        objs[name] = (_fcl(part.vertices, part.faces), poses[name].matrices())
    least = math.inf
    for k in range(len(objs[pair.a][1])):
        o = [fcl.CollisionObject(g, fcl.Transform(ms[k][:3, :3], ms[k][:3, 3])) for g, ms in objs.values()]
        least = min(least, fcl.distance(o[0], o[1], fcl.DistanceRequest(), fcl.DistanceResult()))
    assert c <= least + 1e-9 and least == pytest.approx(m, abs=tolerance(m))
    assert r.queries.path == 0 and r.queries.bound < 1000


def test_a_swing_through_part_of_a_turn_is_bounded_by_its_arcs():
    """A bar swinging 10 deg about an axis, a block 60 deg round from it: over a whole turn the
    bar would hit the block, so their (r, z) images meet; over its swing their arcs keep apart,
    and the bound is never above the distance sampled every 0.05 deg of the swing."""
    bar = _mesh(m3d.Manifold.cube((35.0, 4.0, 4.0)).translate((5.0, -2.0, -2.0)))       # 5 to 40 mm along +x
    block = _mesh(m3d.Manifold.cube((10.0, 10.0, 4.0)).translate((-5.0, -5.0, -2.0))
                  .translate((25.0 * math.cos(math.radians(70.0)), 25.0 * math.sin(math.radians(70.0)), 0.0)))
    turns = np.radians(np.linspace(0.0, 10.0, 201))
    pa = _poses(np.zeros(201), np.zeros(201), np.zeros(201))
    pb = _poses(np.zeros(201), np.zeros(201), np.degrees(turns))
    lo, hi = revolution.turn_range(pa, pb)
    assert lo < 0.0 < math.radians(10.0) < hi < math.radians(10.1)
    axis = np.zeros(2)
    boxes_a, boxes_b = revolution.rz_boxes(*block, axis), revolution.rz_boxes(*bar, axis)
    assert revolution.box_distance(boxes_a, boxes_b) == 0.0            # a whole turn would meet
    bound = revolution.sector_distance(boxes_a, revolution.arcs(*block, axis), boxes_b, revolution.arcs(*bar, axis),
                                       (lo, hi), 50.0)
    least = _sampled_min(*block, *bar, np.degrees(turns), (0.0, 0.0))
    assert 3.0 < bound <= least + 1e-9 and least < 20.0
    # swung the other way, away from the block, it keeps further; swung 45 deg it may reach it
    arcs = (revolution.arcs(*block, axis), revolution.arcs(*bar, axis))
    away = revolution.sector_distance(boxes_a, arcs[0], boxes_b, arcs[1], (-hi, -lo), 50.0)
    assert bound < away <= _sampled_min(*block, *bar, -np.degrees(turns), (0.0, 0.0)) + 1e-9
    assert revolution.sector_distance(boxes_a, arcs[0], boxes_b, arcs[1], (0.0, math.radians(45.0)), 50.0) == 0.0


def test_a_triangle_round_the_axis_spans_every_angle():
    v = np.array([[1.0, 0.0, 0.0], [-1.0, 1.0, 0.0], [-1.0, -1.0, 0.0], [3.0, 1.0, 0.0], [4.0, 1.0, 0.0]])
    f = np.array([[0, 1, 2], [0, 3, 4]])
    arc = revolution.arcs(v, f, np.zeros(2))
    assert np.isinf(arc[0]).all() and np.isfinite(arc[1]).all()
    assert arc[1, 0] <= 0.0 and arc[1, 1] == pytest.approx(math.atan2(1.0, 3.0), abs=1e-8)


def test_the_pickups_cylinder_on_its_trunnion_is_certified_in_one_query():
    """Cylinder I swings 1.4 deg on its trunnion in its bracket, 0.5 mm from its cheeks: its arcs
    certify it with one distance query (381 and a 0.491 mm certificate by the walk), and FCL over
    the cycle never finds it nearer than the certificate."""
    from pathlib import Path

    from geomgen.params import load_params
    from geomgen.pipeline import build
    a = build(load_params(Path(__file__).resolve().parent.parent / "templates" / "pickup.toml"))
    for other in ("cylinder_bracket", "cylinder_bracket_screws"):
        pair = PairSpec("cylinder_I", other)
        r = sweep(replace(a, pairs=(pair,)), np.arange(0.0, a.cycle_deg, 1.0))[0]
        m, c = r.min_clearance_mm, r.certified_min_mm
        assert not r.collides and certified_floor(m) <= c <= m and m - c <= tolerance(m) / 50.0
        assert r.queries.distance == 1 and r.queries.path == 0
        poses = a.motion(np.arange(0.0, a.cycle_deg, 0.5))
        objs = [(_fcl(a.part(n).vertices, a.part(n).faces), poses[n].matrices()) for n in (pair.a, pair.b)]
        least = math.inf
        for k in range(len(objs[0][1])):
            o = [fcl.CollisionObject(g, fcl.Transform(ms[k][:3, :3], ms[k][:3, 3])) for g, ms in objs]
            least = min(least, fcl.distance(o[0], o[1], fcl.DistanceRequest(), fcl.DistanceResult()))
        assert c <= least + 1e-9 and least == pytest.approx(m, abs=tolerance(m))
