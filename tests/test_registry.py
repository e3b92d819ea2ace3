"""A fourth mechanism registered from outside geomgen/ generates end to end."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from typing import Literal

import numpy as np
import pytest
import shapely
from pydantic import Field

from geomgen.mechanisms import registry
from geomgen.mechanisms.assembly import Assembly, PairSpec, Poses
from geomgen.params import load_params
from geomgen.params.common import Length, ManufacturingSettings, OutputSettings, Table
from geomgen.parts.solid import extrude_plate
from geomgen.pipeline import run
from geomgen.profiles.contour import Circle, PlateProfile
from geomgen.profiles.shapes import polygon_contours


class Bars(Table):
    """Two bars on pivots ``D`` apart, turning past each other in opposite senses."""

    L: Length = Field(description="pivot to the bar's end-circle centre, mm")
    w: Length = Field(description="bar width, mm")
    D: Length = Field(description="distance between the pivots, mm")


class TurnstileParams(Table):
    mechanism: Literal["turnstile"]
    bars: Bars
    output: OutputSettings = OutputSettings()
    manufacturing: ManufacturingSettings = ManufacturingSettings()


def build_turnstile(p: TurnstileParams) -> Assembly:
    b, tol = p.bars, p.output.tolerance
    poly = shapely.LineString([(0.0, 0.0), (b.L, 0.0)]).buffer(b.w / 2.0, quad_segs=16)
    outer, _ = polygon_contours(poly)
    prof = PlateProfile(outer, circles=(Circle(0.0, 0.0, 2.0),), label="bar")
    bar = extrude_plate("bar", prof, 5.0, tol=tol, color=(0.3, 0.5, 0.8), kind="plate")
    left, right = (replace(bar, name=n) for n in ("left_bar", "right_bar"))

    def motion(phase_deg: np.ndarray) -> dict[str, Poses]:
        ph = np.asarray(phase_deg, dtype=float)
        n = len(ph)
        return {"left_bar": Poses(np.zeros((n, 3)), ph),
                "right_bar": Poses(np.tile([b.D, 0.0, 0.0], (n, 1)), 180.0 - ph)}

    return Assembly("turnstile", (left, right), motion, (PairSpec("left_bar", "right_bar"),),
                    metrics={"closest_analytic_mm": b.D - 2.0 * (b.L + b.w / 2.0)})


TEMPLATE = """mechanism = "turnstile"
[bars]
L = 40.0
w = 10.0
D = 95.0
"""


@pytest.fixture
def turnstile():
    registry.register(registry.Mechanism("turnstile", TurnstileParams, build_turnstile))
    yield
    registry.unregister("turnstile")


def test_a_toy_mechanism_generates_end_to_end(turnstile, tmp_path):
    src = tmp_path / "turnstile.toml"
    src.write_text(TEMPLATE)
    assert load_params(src).mechanism == "turnstile"
    out = tmp_path / "out"
    result = run(src, out, step_deg=5.0)
    rep = json.loads((out / "report.json").read_text())
    assert rep["mechanism"] == "turnstile" and not rep["interference"]["collides"]
    # the bars point at each other at phase 0: D - 2 (L + w / 2) = 5 mm, chords inside the arcs
    assert rep["interference"]["min_clearance_mm"] == pytest.approx(5.0, abs=0.02)
    assert rep["interference"]["pairs"][0]["phase_deg"] == pytest.approx(0.0, abs=1e-6) or \
        rep["interference"]["pairs"][0]["phase_deg"] == pytest.approx(180.0, abs=1e-6)
    for rel in ("stl/left_bar.stl", "dxf/right_bar.dxf", "turnstile.usda", "assembly.step", "bom.csv"):
        assert (out / rel).is_file(), rel
    assert [r["process"] for r in rep["manufacturing"]["parts"]] == ["laser", "laser"]
    assert result.out_dir == out


def test_an_unregistered_mechanism_is_refused_by_name(tmp_path):
    src = tmp_path / "turnstile.toml"
    src.write_text(TEMPLATE)
    from geomgen.params import ParamError
    with pytest.raises(ParamError, match="unknown mechanism") as err:
        load_params(src)
    assert "\"seedmeter\"" in str(err.value)


def _tubes(fig) -> int:
    return sum(1 for p in fig.axes[0].patches if p.get_gid() == "manifold_tube")


def test_seedmeter_plot_draws_one_tube_per_manifold():
    """N = 3 built from the template, and N = 6 start angles: the plot draws from the data."""
    from geomgen.export.plots import seedmeter_paths_figure
    from geomgen.mechanisms.seedmeter import planet_start_angles
    from geomgen.params import parse_params
    from geomgen.pipeline import build
    from conftest import TEMPLATES

    text = (TEMPLATES / "seedmeter.toml").read_text()
    new, n = re.subn(r"^N = 4\b", "N = 3", text, count=1, flags=re.M)
    assert n == 1
    p3 = parse_params(new)
    a3 = build(p3)
    assert len([q for q in a3.parts if q.name.startswith("manifold_")]) == 3
    assert _tubes(seedmeter_paths_figure(a3, p3)) == 3
    p6 = p3.model_copy(update={"gear_train": p3.gear_train.model_copy(update={"N": 6})})
    a6 = replace(a3, data=replace(a3.data, planet_start_deg=tuple(planet_start_angles(p6))))
    assert _tubes(seedmeter_paths_figure(a6, p6)) == 6
