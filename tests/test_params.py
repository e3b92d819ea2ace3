"""Parameter files: the templates validate, bad ones get one clear message naming file, key and range."""

from __future__ import annotations

import pytest

from geomgen.params import ParamError, load_params, parse_params
from geomgen.params.pickup import PickupParams
from geomgen.params.planter import PlanterParams
from geomgen.params.seedmeter import SeedMeterParams

from conftest import TEMPLATES


@pytest.mark.parametrize("name, model", [("seedmeter", SeedMeterParams), ("planter", PlanterParams),
                                         ("pickup", PickupParams)])
def test_templates_validate(name, model):
    p = load_params(TEMPLATES / f"{name}.toml")
    assert isinstance(p, model)
    assert p.mechanism == name


def test_published_values_are_in_the_templates():
    s = load_params(TEMPLATES / "seedmeter.toml")
    assert (s.gear_train.Z1, s.gear_train.Z2, s.gear_train.m, s.gear_train.b) == (39, 39, 2.0, 10.0)
    assert (s.gear_train.R1, s.needles.L, s.hopper.Dc, s.hopper.Hc, s.housing.R2) == (78, 95, 130, 60, 130)
    p = load_params(TEMPLATES / "planter.toml")
    assert (p.arm.L1, p.arm.L2, p.arm.L3, p.arm.L4, p.gear_train.Rd) == (83, 22, 38, 145, 120)
    assert p.arm.C == (105, -22) and p.arm.D == (165, -17)
    assert p.operation.spacings == [280, 310, 345]
    k = load_params(TEMPLATES / "pickup.toml")
    lk = k.linkage
    assert (lk.l1, lk.l2, lk.l3, lk.l4, lk.l5) == (75.10, 122.08, 100.42, 171.32, 335.26)
    assert k.linkage.theta2 == 13.5


def test_every_template_key_has_a_comment():
    for path in TEMPLATES.glob("*.toml"):
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if "=" in line and not line.lstrip().startswith("#"):
                assert "#" in line, f"{path.name}:{n} has no comment: {line}"


def _seedmeter(replace_from: str, replace_to: str) -> str:
    text = (TEMPLATES / "seedmeter.toml").read_text()
    assert replace_from in text
    return text.replace(replace_from, replace_to, 1)


@pytest.mark.parametrize("old, new, key, words", [
    ("Z1 = 39 ", "Z1 = 3 ", "gear_train.Z1", ">= 6"),
    ("m = 2.0 ", "m = nan ", "gear_train.m", "finite"),
    ("m = 2.0 ", "m = -2.0 ", "gear_train.m", "> 0.05"),
    ("L = 95.0 ", "L44 = 95.0 ", "needles.L44", "did you mean 'needles.L'"),
    ("R1 = 78.0 ", "# R1 = 78.0 ", "gear_train.R1", "missing"),
    ("Z2 = 39 ", 'Z2 = "many" ', "gear_train.Z2", "valid integer"),
    ("alpha = 20.0 ", "alpha = 80.0 ", "gear_train.alpha", "<= 35"),
])
def test_bad_values_name_file_key_and_range(old, new, key, words):
    with pytest.raises(ParamError) as exc:
        parse_params(_seedmeter(old, new), "bad.toml")
    msg = str(exc.value)
    assert msg.startswith("bad.toml: ")
    assert f"'{key}'" in msg
    assert words in msg


def test_not_toml_and_empty():
    with pytest.raises(ParamError, match="not valid TOML"):
        parse_params("a = [", "x.toml")
    with pytest.raises(ParamError, match="empty"):
        parse_params("  \n", "x.toml")
    with pytest.raises(ParamError, match="unknown mechanism"):
        parse_params('mechanism = "tractor"', "x.toml")


def test_missing_file(tmp_path):
    with pytest.raises(ParamError, match="cannot read"):
        load_params(tmp_path / "nope.toml")
