"""The 2D distance against plates agrees with FCL on the 3D meshes."""

from __future__ import annotations

import numpy as np
import pytest

from geomgen.interference import narrow, planar
from geomgen.interference.grid import _body
from geomgen.mechanisms.assembly import pose_matrices
from geomgen.parts.solid import cylinder_x, cylinder_z, extrude_plate, part_from_manifold
from geomgen.profiles.contour import Contour, PlateProfile, circle_contour


def _plate():
    # an L-shaped plate 8 mm thick with a round hole: not convex
    outer = Contour(np.array([[0.0, 0.0], [80.0, 0.0], [80.0, 20.0], [20.0, 20.0], [20.0, 60.0], [0.0, 60.0]]),
                    np.zeros(6))
    prof = PlateProfile(outer, holes=(Contour(circle_contour(4.0, 10.0, 10.0).xy[::-1].copy(),
                                              -circle_contour(4.0, 10.0, 10.0).bulge),))
    return extrude_plate("plate", prof, 8.0, tol=0.01, color=(1, 1, 1), kind="plate")


def _pinned_tube():
    # a tube along z, longer than the plate is thick, with a radial pin in the plate's height
    solid = cylinder_z(3.0, -30.0, 30.0, 0.01) + cylinder_x(1.0, 0.0, 15.0, 0.01, z=4.0)
    return part_from_manifold("tube", solid, profile=None, thickness=0.0, color=(1, 1, 1), kind="tube")


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_planar_distance_is_the_mesh_distance(seed):
    plate, tube = _plate(), _pinned_tube()
    pp = planar.prism_pair(tube, plate, 0.0)
    assert pp is not None and not pp.swapped
    assert pp.rest is None          # the tube above and below shows inside the slice's outline
    a, b = _body(tube), _body(plate)
    rng = np.random.default_rng(seed)
    q = narrow.Queries()
    checked = 0
    for _ in range(60):
        xy = rng.uniform([-20.0, -20.0], [100.0, 80.0])
        ma = pose_matrices(np.array([[xy[0], xy[1], 0.0]]), rng.uniform(0.0, 360.0, 1))[0]
        mb = pose_matrices(np.zeros((1, 3)), np.zeros(1))[0]
        d, _ = planar.distance(pp, ma, mb)
        hit, _ = planar.overlaps(pp, ma, mb)
        if narrow.collide(a, b, ma, mb, q) or narrow.inside(a, b, ma, mb, q):
            # outlines cross, or the slice lies inside the section (the tube through the plate)
            assert hit and (d == 0.0 or planar.holds(pp, ma, mb))
            continue
        assert not hit
        assert d == pytest.approx(narrow.distance(a, b, ma, mb, q), abs=1e-6)
        checked += 1
    assert checked > 20


def test_the_rest_of_a_part_nearer_than_its_slice_sends_the_query_to_fcl():
    # a pin above the plate's height reaching further than anything inside it
    plate = _plate()
    solid = cylinder_z(3.0, -30.0, 30.0, 0.01) + cylinder_x(1.0, 0.0, 25.0, 0.01, z=20.0)
    tube = part_from_manifold("tube", solid, profile=None, thickness=0.0, color=(1, 1, 1), kind="tube")
    pp = planar.prism_pair(tube, plate, 0.0)
    assert pp.rest is not None
    ma = pose_matrices(np.array([[50.0, 45.0, 0.0]]), np.array([-90.0]))[0]    # pin over the plate
    mb = np.eye(4)
    d, _ = planar.distance(pp, ma, mb)
    assert d is None
    hit, _ = planar.overlaps(pp, ma, mb)
    assert hit is None
