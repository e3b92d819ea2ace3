"""Seed-meter kinematics and metrics against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from geomgen.kinematics import seedmeter as kin



def test_needles_point_straight_down_at_top_and_bottom():
    d = np.degrees(kin.needle_angles(np.radians([90.0, -90.0]), 90.0)) % 360.0
    assert d == pytest.approx([270.0, 270.0])
    up = np.degrees(kin.needle_angles(np.radians([0.0, 180.0]), 90.0)) % 360.0
    assert up == pytest.approx([90.0, 90.0])


def test_planets_turn_twice_the_carrier(seedmeter_assembly):
    ph = np.array([0.0, 10.0, 200.0])
    poses = seedmeter_assembly.motion(ph)
    carrier = poses["left/carrier_plate"].rotate_z
    for i in range(1, 5):
        planet = poses[f"left/planet_gear_{i}"].rotate_z
        assert np.diff(planet) == pytest.approx(2 * np.diff(carrier))
        assert np.diff(poses[f"manifold_{i}"].rotate_z) == pytest.approx(2 * np.diff(carrier))


def test_metrics_match_closed_forms(seedmeter_assembly, seedmeter_params):
    m = seedmeter_assembly.metrics
    gt, nd, op = seedmeter_params.gear_train, seedmeter_params.needles, seedmeter_params.operation
    w = 2 * math.pi * op.n / 60
    assert m["lambda"] == pytest.approx(2 * math.pi * gt.R1 / (op.H * gt.N))
    # R1 = 2R, so the paper's 2(L - R) and 2(L + R) omega are (2L -+ R1) omega
    assert m["suction_speed_mm_s"] == pytest.approx((2 * nd.L - gt.R1) * w)
    assert m["release_speed_mm_s"] == pytest.approx((2 * nd.L + gt.R1) * w)
    v0 = w * gt.N * op.H / (2 * math.pi)
    assert m["forward_speed_mm_s"] == pytest.approx(v0)
    assert m["release_horizontal_absolute_velocity_mm_s"] == pytest.approx(v0 - (2 * nd.L + gt.R1) * w)
    hp = seedmeter_params.hopper
    assert m["immersion_depth_mm"] == pytest.approx(hp.seed_layer - hp.clearance, abs=1e-6)
    # each reported zero of the horizontal absolute velocity is one
    for z in m["zero_horizontal_velocity"]:
        v = kin.tip_velocities(gt.R1, nd.L, np.radians([z["carrier_angle_deg"]]), nd.phi0, w)[0]
        assert v0 + v[0] == pytest.approx(0.0, abs=0.05)
    assert m["zero_horizontal_velocity_in_positive_sector"] is True


def test_published_claims_stand_beside_ours(seedmeter_assembly):
    refs = seedmeter_assembly.references
    assert refs["release_horizontal_absolute_velocity_mm_s"]["published"] == 0.0
    assert seedmeter_assembly.metrics["release_horizontal_absolute_velocity_mm_s"] < -100.0
    assert refs["lambda"]["published"] == 1.53


def test_hopper_follows_the_tips(seedmeter_assembly, seedmeter_params):
    h = seedmeter_assembly.derived["hopper"]
    assert h["overall_width_mm"] == pytest.approx(seedmeter_params.hopper.Dc)
    assert h["overall_height_mm"] == pytest.approx(seedmeter_params.hopper.Hc)
    assert h["floor_clearance_mm"] == pytest.approx(seedmeter_params.hopper.clearance)
    # the lowest tip in the hopper is near R1 - L (the needle's flat end is 12 mm wide)
    assert h["lowest_tip_y_mm"] == pytest.approx(seedmeter_params.gear_train.R1 - seedmeter_params.needles.L, abs=0.5)
