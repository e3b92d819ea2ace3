"""Planting mechanism (seed 000): kinematics against closed forms, and the generated outputs."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest

from geomgen.kinematics import planter as kin
from geomgen.kinematics.cam import CamCycle, LAWS, law, lift, synthesise
from geomgen.mechanisms import planter
from geomgen.params import GeometryError, load_params, parse_params

from conftest import ROOT, TEMPLATES


@pytest.fixture(scope="module")
def params():
    return load_params(TEMPLATES / "planter.toml")


@pytest.fixture(scope="module")
def assembly(params):
    return planter.build(params)


def test_tips_meet_when_closed(params):
    st = planter.arm_state(params, np.array([0.0, 10.0, 300.0, 359.0]))   # closed dwell
    assert np.abs(st["P"] - st["Q"]).max() < 1e-9
    g = planter.arm_geometry(params)
    # L5 is derived, not published: the closed tips meet at H midway between C and D
    assert st["P"][0, 0] == pytest.approx((g.C[0] + g.D[0]) / 2, abs=1e-9)
    assert g.L5 == pytest.approx(149.895, abs=1e-3)


def test_open_jaws_are_wide_and_level(assembly, params):
    row = assembly.metrics["spacings"][0]
    assert row["jaw_opening_at_bottom_mm"] > 1.3 * params.plug.diameter
    assert row["tip_level_difference_open_mm"] < 2.0          # about 1 deg across the opening
    # fully open through the bottom of the loop (phase 90)
    st = planter.arm_state(params, np.array([85.0, 90.0, 160.0]))
    assert np.ptp(st["s"]) == pytest.approx(0.0, abs=1e-12)
    assert st["s"][0] == pytest.approx(planter.arm_geometry(params).s_closed + params.cam.stroke)


def test_lambda_and_forward_speed(assembly, params):
    gt = params.gear_train
    for row in assembly.metrics["spacings"]:
        S = row["spacing_mm"]
        assert row["lambda"] == pytest.approx(2 * math.pi * gt.Rd / (gt.n_arms * S))
        # 60 plants/min with two arms: S = v * 1 s
        assert row["forward_speed_mm_s"] == pytest.approx(S)


def test_loop_height_of_a_pure_trochoid():
    Rd, S = 120.0, 280.0
    lam = kin.speed_ratio(Rd, S, 2)
    ph = np.arange(0.0, 360.0, 0.05)
    v = kin.forward_speed(S, math.pi, 2)
    B = kin.carrier_point(Rd, ph) + np.column_stack([v * np.radians(ph) / math.pi, np.zeros(len(ph))])
    # the loop closes where sin(th) / th = 1 / lambda, th from the bottom: height Rd (1 - cos th)
    lo, hi = 1e-6, math.pi
    for _ in range(100):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if math.sin(mid) / mid > 1 / lam else (lo, mid)
    assert kin.loop_height(B) == pytest.approx(Rd * (1 - math.cos(lo)), abs=1e-3)
    # no loop when lambda < 1
    slow = kin.carrier_point(Rd, ph) + np.column_stack([3 * v * np.radians(ph) / math.pi, np.zeros(len(ph))])
    assert kin.loop_height(slow) == 0.0


@pytest.mark.parametrize("name", LAWS)
def test_motion_laws_are_smooth_rises(name):
    u = np.linspace(0, 1, 2001)
    y, v, a = law(name, u)
    assert y[0] == pytest.approx(0) and y[-1] == pytest.approx(1)
    assert v[0] == pytest.approx(0, abs=1e-9) and v[-1] == pytest.approx(0, abs=1e-9)
    assert np.gradient(y, u) == pytest.approx(v, abs=2e-2)
    assert np.all(np.diff(y) >= -1e-12)


def test_cam_synthesis_pitch_curve_and_pressure_angle():
    cyc = CamCycle("cycloidal", 40.0, 40.0, 90.0, 60.0, 3.2)
    cam = synthesise(cyc, 18.94, 6.0)
    h, v, _ = lift(cyc, cam.phase_deg)
    assert np.hypot(*cam.pitch.T) == pytest.approx(18.94 + h)
    assert np.hypot(*(cam.pitch - cam.working).T) == pytest.approx(np.full(len(h), 6.0))
    assert cam.max_pressure_angle_deg == pytest.approx(np.degrees(np.arctan(np.abs(v) / (18.94 + h))).max())
    assert cam.max_pressure_angle_deg < 30.0 and not cam.undercut
    # a steep, short rise is flagged
    steep = synthesise(CamCycle("cycloidal", 40.0, 10.0, 90.0, 60.0, 3.2), 18.94, 6.0)
    assert steep.max_pressure_angle_deg > 30.0


def test_arm_stays_level_from_the_gear_train(assembly, params):
    assert planter.planet_turn_ratio(params) == 0.0
    poses = assembly.motion(np.array([0.0, 77.0, 200.0]))
    for k in (1, 2):
        assert np.allclose(poses[f"arm{k}/arm_plate"].rotate_z, 0.0)
    # a planet with other teeth would turn the arm: refused
    text = (TEMPLATES / "planter.toml").read_text().replace("z_planet = 30 ", "z_planet = 32 ", 1)
    with pytest.raises(GeometryError, match="sun's tooth count"):
        planter.build(parse_params(text, "x.toml"))


def test_centre_distance_must_close_on_Rd():
    text = (TEMPLATES / "planter.toml").read_text().replace("Rd = 120.0 ", "Rd = 121.0 ", 1)
    with pytest.raises(GeometryError) as exc:
        planter.build(parse_params(text, "x.toml"))
    assert exc.value.key == "gear_train.Rd"


def _run(tmp_path, text, *args):
    f = tmp_path / "planter.toml"
    f.write_text(text)
    return subprocess.run([sys.executable, str(ROOT / "cli.py"), "generate", str(f), "--out", str(tmp_path / "o"),
                           *args], capture_output=True, text=True, timeout=600, cwd=ROOT,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})


def test_cam_law_outside_the_arccos_domain_is_refused(tmp_path):
    text = re.sub(r"^stroke = [0-9.]+ ", "stroke = 30.0 ", (TEMPLATES / "planter.toml").read_text(), count=1,
                  flags=re.M)
    assert "stroke = 30.0 " in text
    r = _run(tmp_path, text)
    assert r.returncode == 2, r.stderr
    assert "cam.stroke" in r.stderr and "arccos" in r.stderr
    assert not (tmp_path / "o").exists()


def test_long_duckbills_hit_the_other_arm(tmp_path):
    text = (TEMPLATES / "planter.toml").read_text().replace("L4 = 145.0 ", "L4 = 330.0 ", 1)
    assert "L4 = 330.0 " in text
    r = _run(tmp_path, text, "--step", "5", "--formats", "stl")
    assert r.returncode == 1, r.stderr
    pairs = json.loads((tmp_path / "o" / "report.json").read_text())["interference"]["pairs"]
    between = [p for p in pairs if p["collides"] and p["a"].startswith("arm1/") and p["b"].startswith("arm2/")]
    assert any("duckbill" in p["a"] or "duckbill" in p["b"] for p in between)


def test_generate_writes_every_part(planter_out):
    report = json.loads((planter_out / "report.json").read_text())
    # the template's cam law keeps both arms' duckbills off the planted plugs
    plugs = [p for p in report["interference"]["pairs"] if p["a"].startswith("plug_")]
    assert len(plugs) == 12 and not any(p["collides"] for p in plugs)
    assert report["derived"]["front_duckbill_length_mm"] == pytest.approx(149.895, abs=1e-3)
    rows = report["metrics"]["spacings"]
    assert [row["spacing_mm"] for row in rows] == [280, 310, 345]
    for key in ("lambda", "loop_height_mm", "hole_size_mm", "trajectory_height_mm"):
        assert all(key in row for row in rows)
    dxf = {p.name for p in (planter_out / "dxf").iterdir()}
    for name in ("sun_gear", "idler_1", "carrier_plate", "arm1__cam", "arm1__push_rod",
                 "arm1__back_duckbill_plate", "arm1__front_duckbill_plate", "arm1__arm_plate"):
        assert f"{name}.dxf" in dxf
    assert len(list((planter_out / "stl").glob("*.stl"))) == len(report["parts"])
