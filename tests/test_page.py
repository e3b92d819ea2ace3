"""report.html: the GLB places every part as the USD does, windowed parts are hidden outside
their windows in both, and the page works in headless Chromium (skipped without it)."""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np
import pygltflib
import pytest
from pxr import Usd, UsdGeom

from geomgen.export.gltf import glb_bytes
from geomgen.export.usd import build_stage, prim_path
from geomgen.mechanisms.assembly import part_windows
from geomgen.params import load_params
from geomgen.pipeline import build, run

from conftest import SWEEP_STEP, TEMPLATES

MECHANISMS = ["seedmeter", "planter", "pickup"]


def _channel(doc: pygltflib.GLTF2, blob: bytes, accessor: int) -> np.ndarray:
    acc = doc.accessors[accessor]
    view = doc.bufferViews[acc.bufferView]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[acc.type]
    data = np.frombuffer(blob, dtype=np.float32, count=acc.count * width, offset=view.byteOffset)
    return data.reshape(acc.count, width) if width > 1 else data


def _glb_pose(doc: pygltflib.GLTF2, blob: bytes, node: int, t: float) -> tuple[np.ndarray, bool]:
    """The node's 4x4 local matrix and whether it is shown, at time ``t`` s (glTF sampling)."""
    n = doc.nodes[node]
    trs = {"translation": np.array(n.translation or [0, 0, 0], float),
           "rotation": np.array(n.rotation or [0, 0, 0, 1], float),
           "scale": np.array(n.scale or [1, 1, 1], float)}
    for ch in doc.animations[0].channels if doc.animations else []:
        if ch.target.node != node:
            continue
        s = doc.animations[0].samplers[ch.sampler]
        times, values = _channel(doc, blob, s.input), _channel(doc, blob, s.output)
        i = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
        if s.interpolation == "STEP":
            trs[ch.target.path] = values[i if t < times[-1] else -1].astype(float)
            continue
        u = (t - times[i]) / (times[i + 1] - times[i])
        v = (1 - u) * values[i] + u * values[i + 1]
        trs[ch.target.path] = v / np.linalg.norm(v) if ch.target.path == "rotation" else v
    x, y, z, w = trs["rotation"]
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    shown = bool(trs["scale"][0] > 0.5)
    # a shown node's scale is 1, or a spring's stretch along its axis (a hidden one's is 0)
    m[:3, :3], m[:3, 3] = (rot @ np.diag(trs["scale"]) if shown else rot), trs["translation"]
    return m, shown


@pytest.mark.parametrize("name", MECHANISMS)
def test_glb_and_usd_place_every_part_alike_at_8_phases(name, tmp_path):
    assembly = build(load_params(TEMPLATES / f"{name}.toml"))
    frames = np.linspace(0.0, assembly.cycle_deg, 181)
    windows = part_windows(assembly)
    stage = build_stage(assembly, tmp_path / "a.usda", phases_deg=frames, period_s=2.0, windows=windows)
    doc = pygltflib.GLTF2.load_from_bytes(glb_bytes(assembly, phases_deg=frames, period_s=2.0, windows=windows))
    blob = doc.binary_blob()
    nodes = {doc.nodes[i].name: i for i in doc.nodes[0].children}
    assert sorted(nodes) == sorted(p.name for p in assembly.parts)
    phases = np.array([0.0, 13.3, 45.0, 91.7, 137.0, 200.05, 271.5, 333.3]) * assembly.cycle_deg / 360.0
    hidden = 0
    for ph in phases:
        code = ph / assembly.cycle_deg * 180.0
        for part, node in nodes.items():
            prim = stage.GetPrimAtPath(prim_path(assembly.mechanism, part))
            usd = np.array(UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(Usd.TimeCode(code))).T
            glb, shown = _glb_pose(doc, blob, node, ph / assembly.cycle_deg * 2.0)
            np.testing.assert_allclose(glb[:3, :3], usd[:3, :3], atol=1e-5, err_msg=f"{part} at {ph}")
            np.testing.assert_allclose(glb[:3, 3], usd[:3, 3], atol=1e-3, err_msg=f"{part} at {ph}")
            vis = UsdGeom.Imageable(prim).ComputeVisibility(Usd.TimeCode(code)) != UsdGeom.Tokens.invisible
            assert shown == vis, (part, ph)
            if part in windows:
                inside = windows[part][0] <= frames[int(np.floor(code + 1e-9))] < windows[part][1]
                assert shown == inside, (part, ph)
                hidden += not shown
    if name != "seedmeter":
        assert windows and hidden > 0          # the plugs and the gripped block go out of sight


@pytest.fixture(scope="module")
def pages(tmp_path_factory, seedmeter_out) -> dict[str, Path]:
    out = {"seedmeter": seedmeter_out / "report.html"}        # generated once for the whole suite
    for name in ("planter", "pickup"):
        folder = tmp_path_factory.mktemp("page") / name
        run(TEMPLATES / f"{name}.toml", folder, report_only=True, step_deg=SWEEP_STEP)
        out[name] = folder / "report.html"
    return out


def test_the_page_holds_the_report_and_the_hooks(pages):
    text = pages["seedmeter"].read_text()
    md = (pages["seedmeter"].parent / "report.md").read_text()
    for heading in re.findall(r"^## (.+)$", md, flags=re.M):
        assert f"<h2>{heading.replace('&', '&amp;')}</h2>" in text, heading
    assert text.count("data:image/png;base64,") == md.count("](") - md.count("](best/")
    assert 'id="viewer"' in text and 'type="range" id="phase"' in text and 'id="phase-value"' in text
    rows = re.findall(r'<tr data-phase="([^"]+)" data-a="([^"]+)" data-b="([^"]+)">', text)
    import json
    pairs = json.loads((pages["seedmeter"].parent / "report.json").read_text())["interference"]["pairs"]
    assert len(rows) == len(pairs)
    worst = min(pairs, key=lambda p: p["min_clearance_mm"])
    assert rows[0] == (f"{worst['phase_deg']:g}", worst["a"], worst["b"])
    assert "Three.js Authors" in text or "three.js authors" in text.lower()
    assert "http://" not in text.split("<script", 1)[0] and "https://" not in text.split("<script", 1)[0]


def _canvas(page) -> np.ndarray:
    from PIL import Image
    shot = page.locator("#viewer canvas").screenshot()
    return np.asarray(Image.open(io.BytesIO(shot)).convert("RGB"), dtype=np.int16)


@pytest.mark.parametrize("name", MECHANISMS)
def test_the_page_draws_and_moves_in_chromium(browser, pages, name):
    page = browser.new_page(viewport={"width": 1100, "height": 800})
    errors, requests = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    url = pages[name].resolve().as_uri()
    page.goto(url)
    page.wait_for_selector("#viewer[data-ready=true]", timeout=60_000)
    page.wait_for_timeout(300)
    first = _canvas(page)
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 50          # not a blank canvas
    assert first.std() > 5
    page.evaluate("""() => { const s = document.getElementById('phase');
        s.value = String(+s.max * 0.37); s.dispatchEvent(new Event('input')); }""")
    page.wait_for_timeout(300)
    moved = _canvas(page)
    assert np.abs(moved - first).max() > 60 and (np.abs(moved - first).sum(axis=2) > 30).mean() > 0.002
    assert page.text_content("#phase-value") != "0.0"
    if name == "seedmeter":                       # the worst colliding pair: the needles at the top
        row = page.locator("tr[data-phase]").first
        assert row.get_attribute("data-a").startswith("manifold_")
        row.click()
        page.wait_for_timeout(200)
        assert float(page.text_content("#phase-value")) == pytest.approx(float(row.get_attribute("data-phase")))
    assert errors == []
    assert set(requests) == {url}
    page.close()
