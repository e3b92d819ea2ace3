"""Shared fixtures: the bundled templates and one generated seed-meter output."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from geomgen.pipeline import run

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"
SWEEP_STEP = 5.0   # the tests' sweep step, deg: coarse enough to be quick, on the 45 deg grid


@pytest.fixture(scope="session")
def seedmeter_toml() -> Path:
    return TEMPLATES / "seedmeter.toml"


@pytest.fixture(scope="session")
def seedmeter_params():
    from geomgen.params import load_params
    return load_params(TEMPLATES / "seedmeter.toml")


@pytest.fixture(scope="session")
def seedmeter_assembly(seedmeter_params):
    from geomgen.mechanisms import seedmeter
    return seedmeter.build(seedmeter_params)


@pytest.fixture(scope="session")
def seedmeter_out(tmp_path_factory, seedmeter_toml) -> Path:
    """The seed-meter template generated once into a temporary folder."""
    out = tmp_path_factory.mktemp("gen") / "seedmeter"
    run(seedmeter_toml, out, step_deg=SWEEP_STEP)
    return out


@pytest.fixture(scope="session")
def seedmeter_report(seedmeter_out) -> dict:
    return json.loads((seedmeter_out / "report.json").read_text())


@pytest.fixture(scope="session")
def planter_out(tmp_path_factory) -> Path:
    """The planter template generated once (coarse sweep) into a temporary folder."""
    out = tmp_path_factory.mktemp("gen") / "planter"
    run(TEMPLATES / "planter.toml", out, step_deg=10.0)
    return out
