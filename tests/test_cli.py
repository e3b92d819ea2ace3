"""The command line as a user runs it: real processes, real exit codes, real folders."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, TEMPLATES


def geomgen(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, str(ROOT / "cli.py"), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("cmd", [[], ["generate"], ["check"], ["templates"], ["new"]])
def test_every_command_has_help(cmd):
    r = geomgen(*cmd, "--help")
    assert r.returncode == 0
    assert "usage: geomgen" in r.stdout


def test_templates_lists_all_three():
    r = geomgen("templates")
    assert r.returncode == 0
    names = [line.split()[0] for line in r.stdout.splitlines()]
    assert names == ["pickup", "planter", "seedmeter"]


def test_new_prints_a_template_that_validates(tmp_path):
    r = geomgen("new", "seedmeter")
    assert r.returncode == 0
    assert r.stdout == (TEMPLATES / "seedmeter.toml").read_text()
    (tmp_path / "mine.toml").write_text(r.stdout)
    g = geomgen("generate", str(tmp_path / "mine.toml"), "--out", str(tmp_path / "o"), "--formats", "dxf")
    assert g.returncode == 0, g.stderr
    assert sorted(p.name for p in (tmp_path / "o" / "dxf").iterdir())[0] == "carrier_plate.dxf"
    assert not (tmp_path / "o" / "stl").exists()
    assert geomgen("new", "tractor").returncode == 2


def test_generate_default_out_folder(tmp_path):
    (tmp_path / "seedmeter.toml").write_text((TEMPLATES / "seedmeter.toml").read_text())
    r = geomgen("generate", "seedmeter.toml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "seedmeter" / "report.json").is_file()
    assert len(list((tmp_path / "out" / "seedmeter" / "stl").glob("*.stl"))) == 6


def test_bad_input_exits_2_and_writes_nothing(tmp_path):
    text = (TEMPLATES / "seedmeter.toml").read_text().replace("R1 = 78.0 ", "R1 = 80.0 ")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    r = geomgen("generate", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    assert "bad.toml" in r.stderr and "gear_train.R1" in r.stderr and "78.0000" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "o").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]


def test_check_writes_the_report_alone(tmp_path):
    r = geomgen("check", str(TEMPLATES / "seedmeter.toml"), "--out", str(tmp_path / "c"))
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == [".geomgen", "mesh.png", "report.json", "report.md"]


def test_not_yet_generated_mechanism_is_refused(tmp_path):
    r = geomgen("generate", str(TEMPLATES / "planter.toml"), "--out", str(tmp_path / "p"))
    assert r.returncode == 2
    assert "planter" in r.stderr
    assert not (tmp_path / "p").exists()


def test_foreign_folder_is_not_replaced(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    r = geomgen("generate", str(TEMPLATES / "seedmeter.toml"), "--out", str(out))
    assert r.returncode == 2
    assert "not written by geomgen" in r.stderr
    assert (out / "notes.txt").read_text() == "keep me"
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


def test_rerun_replaces_own_folder(tmp_path):
    out = tmp_path / "o"
    assert geomgen("generate", str(TEMPLATES / "seedmeter.toml"), "--out", str(out), "-q").returncode == 0
    (out / "stale.stl").write_text("x")
    r = geomgen("generate", str(TEMPLATES / "seedmeter.toml"), "--out", str(out), "--formats", "usd", "-q")
    assert r.returncode == 0
    assert r.stdout == ""
    assert not (out / "stale.stl").exists() and not (out / "stl").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["o"]


def test_bad_formats_and_step():
    assert geomgen("generate", str(TEMPLATES / "seedmeter.toml"), "--formats", "obj").returncode == 2
    assert geomgen("generate", str(TEMPLATES / "seedmeter.toml"), "--step", "0").returncode == 2


def test_small_tooth_counts_warn_about_undercut(tmp_path):
    text = (TEMPLATES / "seedmeter.toml").read_text()
    for old, new in (("Z1 = 39 ", "Z1 = 12 "), ("Z2 = 39 ", "Z2 = 12 "), ("R1 = 78.0 ", "R1 = 24.0 "),
                     ("sun_bore = 20.0 ", "sun_bore = 8.0 "), ("planet_bore = 24.0 ", "planet_bore = 8.0 "),
                     ("outer_radius = 100.0 ", "outer_radius = 36.0 "),
                     ("sun_shaft_bore = 20.0 ", "sun_shaft_bore = 8.0 "),
                     ("planet_shaft_bore = 24.0 ", "planet_shaft_bore = 8.0 ")):
        assert old in text
        text = text.replace(old, new, 1)
    small = tmp_path / "small.toml"
    small.write_text(text)
    r = geomgen("generate", str(small), "--out", str(tmp_path / "o"), "--formats", "stl")
    assert r.returncode == 0, r.stderr
    assert "undercut" in r.stderr
    report = (tmp_path / "o" / "report.json").read_text()
    assert '"undercut": true' in report


def test_kerf_that_closes_a_hole_is_refused(tmp_path):
    text = (TEMPLATES / "seedmeter.toml").read_text()
    text = text.replace("sun_bore = 20.0 ", "sun_bore = 1.5 ", 1).replace("kerf = 0.0 ", "kerf = 1.8 ", 1)
    bad = tmp_path / "kerf.toml"
    bad.write_text(text)
    r = geomgen("generate", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2, r.stderr
    assert "kerf.toml" in r.stderr and "output.kerf" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kerf.toml"]
