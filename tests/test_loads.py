"""The loads over the cycle: with [loads] ideal = true the drive's power is the rate of change of
the machine's energy, computed here by its own path: finite differences of kinetic, potential
and spring energy over the poses the USD stage holds at its time codes."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import trimesh

from geomgen.loads.analysis import machine_parts
from geomgen.manufacturing.routes import materials
from geomgen.params import load_params
from geomgen.pipeline import build

TEMPLATES = Path(__file__).resolve().parents[1] / "templates"


def _variant(tmp_path: Path, name: str, extra: str, edits: dict[str, str] | None = None) -> Path:
    text = (TEMPLATES / f"{name}.toml").read_text(encoding="utf-8")
    for pattern, repl in (edits or {}).items():
        text, n = re.subn(pattern, repl, text, count=1, flags=re.M)
        assert n == 1, pattern
    path = tmp_path / f"{name}.toml"
    path.write_text(text + "\n" + extra, encoding="utf-8")
    return path


def _usd_poses(assembly, path: Path) -> tuple[dict[str, tuple[np.ndarray, np.ndarray, np.ndarray | None]], float]:
    """part -> (translate (n, 3) mm, rotate z (n,) deg, x scale (n,) or None) at every time
    code of the written stage, and its seconds per time code."""
    from pxr import Usd, UsdGeom
    from geomgen.export.usd import prim_path, write_usd
    frames = np.linspace(0.0, assembly.cycle_deg, 181)
    write_usd(assembly, path, phases_deg=frames, period_s=assembly.metrics["cycle_period_s"])
    stage = Usd.Stage.Open(str(path))
    codes = range(int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode()) + 1)
    out = {}
    for part in assembly.parts:
        xf = UsdGeom.Xformable(stage.GetPrimAtPath(prim_path(assembly.mechanism, part.name)))
        ops = {op.GetOpName(): op for op in xf.GetOrderedXformOps()}
        t = np.array([list(ops["xformOp:translate"].Get(c)) for c in codes])
        r = np.array([ops["xformOp:rotateZ"].Get(c) for c in codes], dtype=float)
        s = np.array([ops["xformOp:scale"].Get(c)[0] for c in codes]) if "xformOp:scale" in ops else None
        out[part.name] = (t, r, s)
    return out, 1.0 / stage.GetTimeCodesPerSecond()


def _periodic(y: np.ndarray, dt: float) -> np.ndarray:
    """Fourth-order central differences (n, ...) over one periodic cycle of samples y (n - 1, ...)
    whose last sample (left out) repeats the first; the result repeats it too."""
    d = (8 * (np.roll(y, -1, axis=0) - np.roll(y, 1, axis=0)) - (np.roll(y, -2, axis=0) - np.roll(y, 2, axis=0))) \
        / (12 * dt)
    return np.concatenate([d, d[:1]])


def _window(x: np.ndarray, dt: float) -> np.ndarray:
    """Fourth-order central differences of x (m + 4,) padded by 2 samples each side: (m,)."""
    return (8 * (x[3:-1] - x[1:-3]) - (x[4:] - x[:-4])) / (12 * dt)


def _energy(assembly, params, poses, dt) -> tuple[np.ndarray, np.ndarray]:
    """(the machine's energy (n,) J at the time codes, the largest of its parts' energy rates (n,) W)."""
    mats = materials(assembly, params.manufacturing)
    from geomgen.loads.mass import part_density
    from geomgen.loads.motion import kinematics
    kin = kinematics(assembly.motion, assembly.cycle_deg, assembly.metrics["cycle_period_s"], 3)
    total = 0.0
    rates = []
    for name in machine_parts(assembly, kin):
        part = assembly.part(name)
        rho = part_density(part, mats.get(part.kind, "steel"))[0]
        mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
        m = mesh.volume * rho * 1e-9
        c = mesh.center_mass[:2]
        izz = mesh.moment_inertia[2, 2] * rho * 1e-15
        t, r, _ = poses[name]
        a = np.radians(r)
        xy = np.column_stack([np.cos(a) * c[0] - np.sin(a) * c[1] + t[:, 0],
                              np.sin(a) * c[0] + np.cos(a) * c[1] + t[:, 1]]) * 1e-3
        v = _periodic(xy[:-1], dt)
        y = a[:-1]
        turn = np.unwrap(np.concatenate([y[-2:], y, y[:2]]))          # a window across the seam, unwrapped
        w = _window(turn, dt)
        w = np.concatenate([w, w[:1]])
        e = 0.5 * m * (v ** 2).sum(axis=1) + 0.5 * izz * w ** 2 + m * 9.81 * xy[:, 1]
        total = total + e
        rates.append(np.abs(_periodic(e[:-1], dt)))
    sp = assembly.metrics.get("spring")
    if sp:
        for _, _, s in poses.values():
            if s is not None:
                x = (s * sp["installed_length_mm"] - sp["free_length_mm"]) * 1e-3
                total = total + sp["initial_tension_N"] * x + 0.5 * sp["rate_N_mm"] * 1e3 * x ** 2
    return total, np.max(rates, axis=0)


@pytest.mark.parametrize("name, edits", [
    ("planter", None), ("pickup", None), ("seedmeter", None),
    ("planter", {r"^plants_per_min = .*$": "plants_per_min = 40"}),
    ("seedmeter", {r"^n = .*$": "n = 22.0"}),
])
def test_ideal_drive_power_is_the_energy_rate(tmp_path, name, edits):
    path = _variant(tmp_path, name, "[loads]\nideal = true\n", edits)
    params = load_params(path)
    assembly = build(params)
    drive = assembly.metrics["drive"]
    assert drive["ideal"] is True
    poses, dt = _usd_poses(assembly, tmp_path / "stage.usda")
    assert dt == pytest.approx(drive["time_s"][1] - drive["time_s"][0], rel=1e-9)    # time codes are real time
    energy, rates = _energy(assembly, params, poses, dt)
    rate = _periodic(energy[:-1], dt)
    power = np.asarray(drive["power_W"])
    assert len(power) == len(poses[assembly.parts[0].name][0]) == 181
    scale = max(float(np.abs(power).max()), float(rates.max()))
    assert float(np.abs(power - rate).max()) <= 0.02 * scale, (np.abs(power - rate).max(), scale)


def test_a_bought_part_weighs_its_catalogue_mass_or_says_it_is_estimated():
    from dataclasses import replace
    from geomgen.loads.mass import mass_props
    from geomgen.mechanisms import registry
    planter = registry.get("planter").build(load_params(TEMPLATES / "planter.toml"))
    ring = planter.part("carrier_bearing")                  # 61801: its catalogue row holds no mass
    steel = mass_props(ring, "bought")
    assert steel.mass_kg == pytest.approx(ring.volume * 7850e-9, rel=0.01) and "100Cr6" in steel.source
    held = mass_props(replace(ring, catalogue="bearing 6000-2RS 10x26x8"), "bought")      # SKF lists 19 g
    assert held.mass_kg == pytest.approx(0.019, rel=1e-9) and "catalogue mass" in held.source
    pickup = registry.get("pickup").build(load_params(TEMPLATES / "pickup.toml"))
    barrel = mass_props(pickup.part("cylinder_I"), "catalogue")
    assert barrel.source.startswith("estimated") and barrel.mass_kg > 0


def test_a_fixed_joints_wrench_sums_its_side_in_one_order(seedmeter_params):
    """The wrench a fixed joint puts on its side is the same bits whatever order the side's
    parts come in (a set's order moves with Python's hash seed: report.json must not)."""
    from geomgen.loads.fixed import _wrench_on
    res = build(seedmeter_params).loads.result
    side = sorted(res.need)
    f1, m1 = _wrench_on(res, side)
    f2, m2 = _wrench_on(res, side[::-1])
    assert np.array_equal(f1, f2) and np.array_equal(m1, m2)
