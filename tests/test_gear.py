"""Involute gear profiles: analytic flanks, chordal tolerance, tangent fillet, undercut, meshing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from geomgen.params import GeometryError
from geomgen.profiles.contour import discretize
from geomgen.profiles.gear import (GearSpec, flank_half_angle, gear_outline, half_tooth,
                                   involute_points, min_teeth_without_undercut, radii)
from geomgen.profiles.gearpair import (check_centre_distance, contact_ratio, measure_backlash,
                                       mesh_rotation, overlap_area, working_centre_distance)

A20 = math.radians(20.0)
SUN = GearSpec(m=2.0, z=39, alpha=A20, thinning=0.05)


def test_flank_vertices_lie_on_the_involute():
    ht = half_tooth(SUN, 0.01)
    r = radii(SUN)
    R = np.hypot(ht.flank[:, 0], ht.flank[:, 1])
    theta = np.arctan2(ht.flank[:, 1], ht.flank[:, 0])
    # polar form of the involute, independent of the roll-angle form used to build it
    err = np.abs(theta - flank_half_angle(SUN, R)) * R
    assert err.max() < 1e-6
    assert R.max() == pytest.approx(r.ra, abs=1e-9)
    # the flank starts on or above the base circle
    assert R.min() >= r.rb - 1e-9


@pytest.mark.parametrize("tol", [0.01, 0.002])
def test_chord_error_within_tolerance(tol):
    ht = half_tooth(SUN, tol)
    t = ht.flank_t
    fine = np.linspace(0, 1, 50)[1:-1]
    worst = 0.0
    for t0, t1 in zip(t[:-1], t[1:]):
        a, b = involute_points(SUN, np.array([t0, t1]))
        q = involute_points(SUN, t0 + (t1 - t0) * fine)
        d = b - a
        dist = np.abs((q[:, 0] - a[0]) * d[1] - (q[:, 1] - a[1]) * d[0]) / np.hypot(*d)
        worst = max(worst, dist.max())
    assert worst <= tol * (1 + 1e-9)
    assert worst > tol / 8          # not sampled absurdly finely either


def test_outline_circles_and_arc_bulges():
    c, _ = gear_outline(SUN, 0.01)
    r = radii(SUN)
    poly = discretize(c, 0.001)
    R = np.hypot(poly[:, 0], poly[:, 1])
    assert R.max() == pytest.approx(r.ra, abs=1e-6)
    assert R.min() == pytest.approx(r.rf, abs=1e-6)
    # one tip arc and one root arc per tooth, as true arcs
    assert np.count_nonzero(c.bulge) == 2 * SUN.z


def test_fillet_meets_flank_tangentially():
    ht = half_tooth(SUN, 1e-5)
    f, fl = ht.fillet, ht.flank
    d1 = f[-1] - f[-2]
    d2 = fl[1] - fl[0]
    turn = math.degrees(abs(math.atan2(d1[0] * d2[1] - d1[1] * d2[0], d1 @ d2)))
    assert turn < 0.5
    assert not ht.undercut


def test_undercut_is_detected_and_cut():
    g = GearSpec(m=2.0, z=10, alpha=A20)
    assert min_teeth_without_undercut(g) == pytest.approx(17.097, abs=1e-3)
    ht = half_tooth(g, 0.01)
    assert ht.undercut
    # the trochoid cuts below the base circle, inside where the involute would run
    R = np.hypot(ht.fillet[:, 0], ht.fillet[:, 1])
    assert R.max() > radii(g).rb - 1e-9
    assert half_tooth(GearSpec(m=2.0, z=18, alpha=A20)).undercut is False


def test_contact_ratio_textbook_value():
    g = GearSpec(m=2.0, z=20, alpha=A20)
    # 20/20 teeth, 20 deg, standard addendum: 1.557 (e.g. Shigley, Niemann)
    assert contact_ratio(g, g) == pytest.approx(1.557, abs=2e-3)


def test_centre_distance_must_close():
    p = GearSpec(m=2.0, z=39, alpha=A20)
    assert check_centre_distance(p, p, 78.0, key="R1", what="x") == pytest.approx(78.0)
    with pytest.raises(GeometryError, match="does not close") as exc:
        check_centre_distance(p, p, 79.0, key="gear_train.R1", what="sun and planet")
    assert exc.value.key == "gear_train.R1"
    a = GearSpec(m=2.0, z=39, alpha=A20, x=0.3)
    b = GearSpec(m=2.0, z=39, alpha=A20, x=-0.3)
    assert working_centre_distance(a, b) == pytest.approx(78.0, abs=1e-12)
    c = GearSpec(m=2.0, z=39, alpha=A20, x=0.25)
    assert working_centre_distance(c, c) > 78.0 + 0.9


@pytest.mark.parametrize("z1, z2, backlash", [(39, 39, 0.10), (17, 31, 0.20)])
def test_meshed_gears_do_not_overlap_and_backlash_measures(z1, z2, backlash):
    tol = 0.001
    g1 = GearSpec(m=2.0, z=z1, alpha=A20, thinning=backlash / 2)
    g2 = GearSpec(m=2.0, z=z2, alpha=A20, thinning=backlash / 2)
    a = working_centre_distance(g1, g2)
    nominal = mesh_rotation(z1, 0.0, z2, 0.0)
    assert overlap_area(g1, g2, a, nominal, tol) == 0.0
    # turned by the backlash, the teeth overlap
    assert overlap_area(g1, g2, a, nominal + 1.2 * backlash / radii(g2).r, tol) > 0.0
    assert measure_backlash(g1, g2, a, tol) == pytest.approx(backlash, abs=0.005)


def test_chords_add_backlash_within_the_tolerance():
    g = GearSpec(m=2.0, z=39, alpha=A20, thinning=0.05)
    coarse = measure_backlash(g, g, 78.0, 0.01)
    # chords lie inside the flanks: at most 2 tol / cos(alpha) more than stated
    assert 0.1 < coarse <= 0.1 + 2 * 0.01 / math.cos(A20)


def test_gears_without_backlash_bind_and_inverted_mesh_overlaps():
    g = GearSpec(m=2.0, z=39, alpha=A20)
    nominal = mesh_rotation(39, 0.0, 39, 0.0)
    # half a pitch off puts tooth against tooth: the check can fail
    assert overlap_area(g, g, 78.0, nominal + math.pi / 39, 0.002) > 1.0
    with pytest.raises(ValueError, match="overlap"):
        measure_backlash(g, GearSpec(m=2.0, z=39, alpha=A20, thinning=-0.2), 78.0, 0.002)
