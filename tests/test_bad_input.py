"""Bad parameter files: exit status 2, one clear line naming the file and key, nothing written."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from geomgen.cli import main
from geomgen.params import ParamError, parse_params

from bad.cases import CASES
from conftest import ROOT, TEMPLATES

BAD = Path(__file__).parent / "bad"


def test_the_corpus_is_large_and_complete():
    assert len(CASES) >= 40
    assert sorted(c[0] for c in CASES) == sorted(p.name for p in BAD.glob("*.toml"))


@pytest.mark.parametrize("name, words", CASES, ids=[c[0] for c in CASES])
def test_bad_file_exits_2_with_one_clear_line(name, words, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["generate", str(BAD / name), "--out", str(out), "--step", "30"])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("geomgen: error: ") and str(BAD / name) in lines[0]
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert "Traceback" not in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_a_hopper_wider_than_the_free_space_is_interference_not_bad_input(tmp_path, capsys):
    # exit 1, not 2: the file is valid, the hopper hits the manifolds; files are written
    text = (TEMPLATES / "seedmeter.toml").read_text()
    text = text.replace("Dc = 130.0 ", "Dc = 140.0 ", 1).replace("stagger = 0.0 ", "stagger = 20.0 ", 1)
    f = tmp_path / "wide.toml"
    f.write_text(text)
    assert main(["generate", str(f), "--out", str(tmp_path / "o"), "--step", "15", "--formats", "stl"]) == 1
    report = json.loads((tmp_path / "o" / "report.json").read_text())
    hits = {(p["a"], p["b"]) for p in report["interference"]["pairs"] if p["collides"]}
    assert ("manifold_1", "hopper") in hits


def test_a_sweep_that_would_take_hours_is_refused_with_the_estimate(tmp_path, capsys):
    code = main(["check", str(TEMPLATES / "seedmeter.toml"), "--out", str(tmp_path / "o"), "--step", "0.01"])
    err = capsys.readouterr().err
    assert code == 2
    assert "output.sweep_step" in err and "pair-phases" in err
    assert not (tmp_path / "o").exists()


def test_out_cannot_climb_out(tmp_path, capsys):
    code = main(["check", str(TEMPLATES / "pickup.toml"), "--out", str(tmp_path / "a" / ".." / "b")])
    assert code == 2 and "'..'" in capsys.readouterr().err


def test_part_names_cannot_leave_the_folder():
    from geomgen.pipeline import safe_name
    assert safe_name("arm1/back_duckbill") == "arm1__back_duckbill"
    for bad in ("../x", "/etc/passwd", "a/../b", "", "a b"):
        with pytest.raises(ValueError):
            safe_name(bad)


def test_user_files_are_kept_and_never_overwritten(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["check", str(TEMPLATES / "pickup.toml"), "--out", str(out), "--step", "30"]) == 1
    (out / "notes.txt").write_text("mine")
    assert main(["generate", str(TEMPLATES / "pickup.toml"), "--out", str(out), "--step", "30",
                 "--formats", "dxf"]) == 1
    assert (out / "notes.txt").read_text() == "mine"
    # a foreign folder: refused, then with --force written beside the user's files
    foreign = tmp_path / "f"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("keep")
    assert main(["check", str(TEMPLATES / "pickup.toml"), "--out", str(foreign)]) == 2
    assert main(["check", str(TEMPLATES / "pickup.toml"), "--out", str(foreign), "--step", "30", "--force"]) == 1
    assert (foreign / "keep.txt").read_text() == "keep" and (foreign / "report.json").is_file()
    # a user's file with the name of one geomgen writes is not overwritten
    clash = tmp_path / "c"
    clash.mkdir()
    (clash / "report.md").write_text("my notes")
    assert main(["check", str(TEMPLATES / "pickup.toml"), "--out", str(clash), "--step", "30", "--force"]) == 2
    assert (clash / "report.md").read_text() == "my notes"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c", "f", "o"]


def _consistent(folder: Path) -> None:
    report = json.loads((folder / "report.json").read_text())
    for f in report["files"]:
        assert hashlib.sha256((folder / f["path"]).read_bytes()).hexdigest() == f["sha256"], f["path"]


def test_a_killed_run_leaves_the_previous_output_intact(tmp_path, pickup_out):
    out = tmp_path / "o"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    shutil.copytree(pickup_out, out)                         # a previous output: geomgen generate's
    _consistent(out)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    # the seed meter into the same folder, killed while it writes its files (seconds of work)
    slow = subprocess.Popen([sys.executable, str(ROOT / "cli.py"), "generate", str(TEMPLATES / "seedmeter.toml"),
                             "--out", str(out), "--step", "5", "-q"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and not any(p.name.startswith(".o.tmp-") for p in tmp_path.iterdir()):
        time.sleep(0.05)
    time.sleep(1.0)
    slow.send_signal(signal.SIGKILL)
    slow.wait()
    _consistent(out)
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    # the next run clears the killed run's temporary folder
    again = subprocess.run([sys.executable, str(ROOT / "cli.py"), "check", str(TEMPLATES / "pickup.toml"),
                            "--out", str(out), "--step", "30", "-q"], env=env, capture_output=True, timeout=300)
    assert again.returncode == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]


NUMBER = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64), st.integers(-10**6, 10**6),
                   st.text(max_size=5), st.booleans())


@settings(max_examples=60, deadline=None)
@given(key=st.sampled_from(["m", "Z1", "Z2", "R1", "L", "Dc", "Hc", "R2", "backlash", "tolerance", "x1"]),
       value=NUMBER)
def test_any_value_either_loads_or_is_a_clear_error(key, value):
    import re
    text = (TEMPLATES / "seedmeter.toml").read_text()
    lit = repr(value).lower() if isinstance(value, bool) else (
        '"' + value.replace('\\\\', '').replace('"', '') + '"' if isinstance(value, str) else
        ("nan" if value != value else ("inf" if value == float("inf")
                                       else ("-inf" if value == float("-inf") else repr(value)))))
    text = re.sub(rf"^{key} = [^#\n]*", f"{key} = {lit} ", text, count=1, flags=re.M)
    try:
        parse_params(text, "h.toml")
    except ParamError as exc:
        assert str(exc).startswith("h.toml")


@settings(max_examples=25, deadline=None)
@given(z=st.integers(6, 120), m=st.floats(0.5, 6.0), x=st.floats(-0.4, 0.8), tol=st.sampled_from([0.01, 0.05]))
def test_any_valid_gear_is_a_closed_manifold(z, m, x, tol):
    import math
    from geomgen.parts.solid import extrude_plate
    from geomgen.profiles.contour import PlateProfile
    from geomgen.profiles.gear import GearSpec, gear_outline
    g = GearSpec(m=m, z=z, alpha=math.radians(20.0), x=x)
    try:
        outline, _ = gear_outline(g, tol)
    except ValueError:
        return                                 # pointed teeth or no room for the root: refused cleanly
    part = extrude_plate("g", PlateProfile(outline), 5.0, tol=tol, color=(1, 1, 1), kind="gear")
    import trimesh
    mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
    assert mesh.is_watertight and mesh.volume > 0


@settings(max_examples=60, deadline=None)
@given(l1=st.floats(5, 400), l2=st.floats(5, 400), l3=st.floats(5, 400), l4=st.floats(5, 400),
       tilt=st.floats(-60, 60), tray=st.floats(1, 60))
def test_any_four_bar_either_closes_or_is_refused(l1, l2, l3, l4, tilt, tray):
    import math
    from geomgen.kinematics.fourbar import FourBar, closure_residual, working_range
    fb = FourBar(l1, l2, l3, l4, 335.0, math.radians(tilt))
    try:
        _, pose = working_range(fb, math.radians(tray), 0.0, steps=91)
    except ValueError as exc:
        assert "cannot move the arm" in str(exc)
        return
    assert closure_residual(fb, pose).max() < 1e-6


@settings(max_examples=40, deadline=None)
@given(stroke=st.floats(0.1, 60.0), rise=st.floats(5.0, 120.0),
       law_name=st.sampled_from(["cycloidal", "poly345", "modified_sine"]))
def test_any_cam_law_either_drives_the_jaws_or_is_refused(stroke, rise, law_name):
    import re
    text = (TEMPLATES / "planter.toml").read_text()
    for key, value in (("stroke", stroke), ("rise", rise), ("law", f'"{law_name}"')):
        text = re.sub(rf"^{key} = [^#\n]*", f"{key} = {value} ", text, count=1, flags=re.M)
    from geomgen.mechanisms import planter
    import numpy as np
    try:
        p = parse_params(text, "cam.toml")
        st_ = planter.arm_state(p, np.arange(0.0, 360.0, 5.0))
    except ParamError as exc:
        assert exc.key is not None and exc.key.startswith("cam.")
        return
    assert np.all(np.isfinite(st_["P"])) and np.all(np.isfinite(st_["Q"]))
