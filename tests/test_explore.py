"""geomgen explore: study files, samplers, the store, resume after SIGKILL, the process pool
and a Dask LocalCluster giving the same rows, killed workers, and the best designs."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from geomgen.cli import main
from geomgen.explore import keypaths
from geomgen.explore.evaluate import measure
from geomgen.explore.ranking import dominated, fronts
from geomgen.explore.samplers import grid, grid_levels, sobol
from geomgen.explore.study import Constraint, Variable
from geomgen.explore.tomledit import set_values
from geomgen.params import parse_params

ROOT = Path(__file__).resolve().parent.parent
PICKUP = ROOT / "templates" / "pickup.toml"

# A narrow box around a pick-up linkage that pulls away cleanly (found by the shipped study):
# about half its candidates are feasible, the rest settle before the sweep or collide.
STUDY = """\
base = "pickup.toml"
sampler = "sobol"
budget = 8
seed = 3
[vary]
"linkage.l1" = [63.0, 68.0]
"linkage.l2" = [150.0, 160.0]
"linkage.l3" = [90.0, 97.0]
"linkage.l4" = [145.0, 152.0]
"linkage.l5" = [280.0, 295.0]
"linkage.theta2" = [26.0, 30.0]
[constraints]
"interference.collides" = false
"metrics.min_transmission_angle_deg" = { min = 50.0 }
"metrics.dy_E_mm" = { min = 0.0 }
[objectives]
"metrics.dx_E_mm" = "min"
"metrics.dy_E_mm" = "min"
"""


def _study(folder: Path, text: str = STUDY, name: str = "study.toml") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "pickup.toml").write_text(PICKUP.read_text())
    path = folder / name
    path.write_text(text)
    return path


def _cli(*args: str | Path, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "geomgen", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def _rows(out: Path) -> list[str]:
    db = sqlite3.connect(out / "study.sqlite")
    try:
        return [r for (r,) in db.execute("SELECT row FROM rows ORDER BY id")]
    finally:
        db.close()


def _wait_rows(out: Path, n: int, proc: subprocess.Popen, limit: float = 120) -> None:
    end = time.monotonic() + limit
    while time.monotonic() < end:
        assert proc.poll() is None, "the study finished before it could be interrupted"
        if (out / "study.sqlite").exists():
            try:
                if len(_rows(out)) >= n:
                    return
            except sqlite3.Error:
                pass
        time.sleep(0.05)
    raise AssertionError("no rows appeared")


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """The test study run uninterrupted on a 2-process pool."""
    folder = tmp_path_factory.mktemp("explore")
    study = _study(folder)
    out = folder / "ref"
    r = _cli("explore", study, "--out", out, "--workers", "2")
    assert r.returncode == 0, r.stderr
    return out


# --- pure parts -------------------------------------------------------------------------

def test_keypaths_wildcards_and_values():
    data = {"m": {"s": [{"g": {"a": {"met": True}, "b": {"met": False}}}, {"g": {"a": {"met": True}}}]}}
    assert [p for p, _ in keypaths.leaves(data, "m.s.*.g.*.met")] == \
        ["m.s.0.g.a.met", "m.s.0.g.b.met", "m.s.1.g.a.met"]
    assert keypaths.get(data, "m.s.1.g.a.met") is True
    with pytest.raises(KeyError):
        keypaths.leaves(data, "m.s.2")
    value, violation = measure(Constraint("m.s.*.g.*.met", equals=True), data)
    assert value is False and violation == 1.0
    nums = {"x": [1.0, 4.0, 2.5]}
    assert measure(Constraint("x.*", lo=2.0), nums) == (1.0, 1.0)
    assert measure(Constraint("x.*", hi=3.0), nums) == (4.0, 1.0)


def test_samplers_repeat_and_cover():
    vs = (Variable("a", lo=0.0, hi=1.0), Variable("b", lo=10.0, hi=20.0), Variable("c", values=(1, 2, 3)))
    one, two = sobol(vs, 16, seed=5), sobol(vs, 16, seed=5)
    assert one == two and sobol(vs, 16, seed=6) != one
    a = np.array([c["a"] for c in one])
    assert np.all((a >= 0) & (a <= 1)) and len(set(a)) == 16          # one point per 1/16 stratum
    assert sorted(np.floor(a * 16).astype(int)) == list(range(16))
    assert {c["c"] for c in one} == {1, 2, 3}
    assert all(round(c["b"], 2) == c["b"] for c in one)                  # the 0.01 resolution
    assert grid_levels(vs, 30) == [3, 3, 3]
    g = grid(vs, 30)
    assert len(g) == 27 and g[0] == {"a": 0.0, "b": 10.0, "c": 1} and g[-1] == {"a": 1.0, "b": 20.0, "c": 3}


def test_fronts():
    pts = np.array([[1.0, 5.0], [2.0, 2.0], [5.0, 1.0], [3.0, 3.0], [2.0, 2.0], [6.0, 6.0]])
    assert dominated(pts).tolist() == [False, False, False, True, False, True]
    assert [f.tolist() for f in fronts(pts)] == [[0, 1, 2, 4], [3], [5]]


def test_set_values_keeps_comments_and_reads_back():
    text = PICKUP.read_text()
    out = set_values(text, {"linkage.l1": 66.5, "linkage.theta2": -2.25, "cycle.lift_fraction": 0.2}, "note")
    params = parse_params(out).model_dump(mode="json")
    assert params["linkage"]["l1"] == 66.5 and params["linkage"]["theta2"] == -2.25
    assert params["cycle"]["lift_fraction"] == 0.2
    assert "l1 = 66.5" in out and "# note (was 75.10)" in out
    assert out.count("(published)") == text.count("(published)") - 2        # l1 and theta2 replaced
    base = parse_params(text).model_dump(mode="json")
    base["linkage"].update(l1=66.5, theta2=-2.25)
    base["cycle"]["lift_fraction"] = 0.2
    assert params == base


# --- bad study files ----------------------------------------------------------------------

BAD = [
    ('"linkage.l9" = [1.0, 2.0]', "vary.linkage.l9", "key path"),
    ('"linkage.l1" = [80.0, 60.0]', "vary.linkage.l1", "reversed"),
    ('"linkage.l1" = [60.0, 60.0]', "vary.linkage.l1", "empty"),
    ('"linkage.theta2" = [-100.0, 0.0]', "vary.linkage.theta2", "<= 90"),
    ('"linkage.l1" = "long"', "vary.linkage.l1", "[lo, hi]"),
]


@pytest.mark.parametrize("line,key,words", BAD)
def test_bad_vary_is_refused(tmp_path, capsys, line, key, words):
    study = _study(tmp_path, f'base = "pickup.toml"\nbudget = 4\n[vary]\n{line}\n')
    out = tmp_path / "out"
    assert main(["explore", str(study), "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert str(study) in err and key in err and words in err and "allowed" in err
    assert not out.exists()


@pytest.mark.parametrize("head,table,key,words", [
    ('sampler = "annealing"', "", "sampler", "grid, sobol, nsga2"),
    ("budget = 0", "", "budget", "whole number 1 to"),
    ("budget = -5", "", "budget", "whole number 1 to"),
    ('base = "missing.toml"', "", "base", "does not exist"),
    ("", '[constraints]\n"metrics.no_such_metric" = { min = 1.0 }', "constraints.metrics.no_such_metric",
     "report.json"),
    ("", '[objectives]\n"metrics.dx_E" = "min"', "objectives.metrics.dx_E", "report.json"),
    ("", '[objectives]\n"metrics.dx_E_mm" = "smallest"', "objectives.metrics.dx_E_mm", '"min" or "max"'),
    ("", '[constraints]\n"interference.collides" = { min = 1.0 }', "constraints.interference.collides",
     "true or false"),
    ("colour = 1", "", "colour", "keys base"),
])
def test_bad_study_is_refused(tmp_path, capsys, head, table, key, words):
    lines = ['base = "pickup.toml"' if not head.startswith("base") else head,
             "budget = 4" if not head.startswith("budget") else head]
    if head and not head.startswith(("base", "budget")):
        lines.append(head)
    study = _study(tmp_path, "\n".join(lines) + '\n[vary]\n"linkage.l1" = [60.0, 70.0]\n' + table + "\n")
    out = tmp_path / "out"
    assert main(["explore", str(study), "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert f"key '{key}'" in err and words in err and "allowed" in err, err
    assert not out.exists()


def test_none_feasible_is_exit_1_and_shows_how_close(tmp_path):
    study = _study(tmp_path, STUDY.replace("min = 50.0", "min = 89.0").replace("budget = 8", "budget = 4"))
    out = tmp_path / "out"
    assert main(["explore", str(study), "--out", str(out), "--workers", "1", "-q"]) == 1
    md = (out / "study.md").read_text()
    assert "Feasible: 0 of 4 candidates." in md and "How close it gets" in md
    assert "4 were settled before the sweep" in md
    assert list((out / "best").iterdir()) == []


# --- the run, its outputs and its store ----------------------------------------------------

def test_outputs_and_best_designs_pass_check(reference, tmp_path):
    import pyarrow.parquet as pq
    csv_lines = (reference / "results.csv").read_text().splitlines()
    head = csv_lines[0].split(",")
    assert head[0] == "id" and head[1:7] == ["linkage.l1", "linkage.l2", "linkage.l3", "linkage.l4", "linkage.l5",
                                               "linkage.theta2"]
    assert head[7:] == ["interference.collides", "metrics.min_transmission_angle_deg", "metrics.dy_E_mm",
                        "metrics.dx_E_mm", "feasible", "min_clearance_mm", "stage", "error"]
    assert len(csv_lines) == 9
    table = pq.read_table(reference / "results.parquet")
    assert table.num_rows == 8 and table.column_names == head
    feasible = table.column("feasible").to_pylist()
    best = sorted((reference / "best").glob("*.toml"))
    assert 0 < len(best) <= sum(feasible) < 8          # some feasible, some not
    md = (reference / "study.md").read_text()
    assert f"**Feasible: {sum(feasible)} of 8 candidates.**" in md and "| base |" in md
    assert (reference / "pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for f in best:
        text = f.read_text()
        assert f"candidate {int(f.stem)}" in text and "study study" in text
        assert main(["check", str(f), "--out", str(tmp_path / f.stem), "-q"]) == 0
        report = json.loads((tmp_path / f.stem / "report.json").read_text())
        row = json.loads(_rows(reference)[int(f.stem)])
        assert report["interference"]["min_clearance_mm"] == row["min_clearance_mm"]
        assert report["metrics"]["dx_E_mm"] == row["columns"]["metrics.dx_E_mm"]


def test_resume_after_sigkill_gives_the_same_rows(reference, tmp_path):
    study = _study(tmp_path)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "geomgen", "explore", str(study), "--out", str(out),
                             "--workers", "2"], cwd=ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _wait_rows(out, 3, proc)
    os.killpg(proc.pid, signal.SIGKILL)              # the study and its pool workers, at once
    proc.wait()
    kept = _rows(out)
    assert 3 <= len(kept) < 9
    again = _cli("explore", study, "--out", out, "--workers", "2")
    assert again.returncode == 2 and "--resume" in again.stderr          # never silently mixed
    r = _cli("explore", study, "--out", out, "--workers", "2", "--resume")
    assert r.returncode == 0, r.stderr
    assert set(kept) <= set(_rows(out))                         # nothing redone or lost
    assert _rows(out) == _rows(reference)
    for name in ("results.csv", "results.parquet", "study.md", "pareto.png"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    assert sorted(p.name for p in (out / "best").iterdir()) == sorted(p.name for p in (reference / "best").iterdir())


def test_a_killed_pool_worker_loses_no_candidate(reference, tmp_path):
    study = _study(tmp_path)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "geomgen", "explore", str(study), "--out", str(out),
                             "--workers", "2", "-q"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _wait_rows(out, 2, proc)
    children = Path(f"/proc/{proc.pid}/task/{proc.pid}/children").read_text().split()
    assert children
    os.kill(int(children[0]), signal.SIGKILL)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert _rows(out) == _rows(reference)


def test_the_folder_is_locked(tmp_path, capsys):
    from geomgen.explore.store import lock, unlock
    study = _study(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    fd = lock(out)
    try:
        assert main(["explore", str(study), "--out", str(out), "-q"]) == 4
        assert "another study is writing" in capsys.readouterr().err
    finally:
        unlock(fd)
    assert not (out / "study.sqlite").exists()


def test_a_full_disk_is_exit_4(tmp_path, capsys, monkeypatch):
    from geomgen.explore import store
    study = _study(tmp_path, STUDY.replace("budget = 8", "budget = 2"))

    def full(self, row):
        raise store._sqlite_error(sqlite3.OperationalError("database or disk is full"), self.path)
    monkeypatch.setattr(store.Store, "put", full)
    assert main(["explore", str(study), "--out", str(tmp_path / "out"), "--workers", "1", "-q"]) == 4
    assert "disk is full" in capsys.readouterr().err


def test_nsga2_replays_on_resume(tmp_path):
    text = STUDY.replace('sampler = "sobol"', 'sampler = "nsga2"\npopulation = 4')
    study = _study(tmp_path, text)
    whole = tmp_path / "whole"
    assert main(["explore", str(study), "--out", str(whole), "--workers", "2", "-q"]) in (0, 1)
    rows = _rows(whole)
    assert len(rows) == 9
    part = tmp_path / "part"                     # as if killed after candidate 5, mid-generation 2
    part.mkdir()
    db = sqlite3.connect(part / "study.sqlite")
    src = sqlite3.connect(whole / "study.sqlite")
    src.backup(db)
    db.execute("DELETE FROM rows WHERE id > 5")
    db.commit()
    db.close()
    src.close()
    assert main(["explore", str(study), "--out", str(part), "--workers", "2", "--resume", "-q"]) in (0, 1)
    assert _rows(part) == rows
    assert (part / "results.csv").read_bytes() == (whole / "results.csv").read_bytes()
    later = [json.loads(r)["values"] for r in rows[5:]]
    assert all(63.0 <= v["linkage.l1"] <= 68.0 for v in later)


# --- Dask ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as c:
        yield c


def test_a_local_cluster_gives_the_pools_rows_with_a_worker_killed(reference, cluster, tmp_path):
    """The study on a 2-worker LocalCluster, one worker killed mid-run: the nanny starts a new
    one, the scheduler reruns its task, and the rows are the process pool's, byte for byte."""
    from distributed import Client
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    study = _study(tmp_path)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "geomgen", "explore", str(study), "--out", str(out),
                             "--scheduler", cluster.scheduler_address, "-q"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _wait_rows(out, 2, proc)
    with Client(cluster.scheduler_address) as client:
        busy = client.processing()                      # worker address -> the keys it runs
        victim = next((w for w, keys in sorted(busy.items()) if keys), sorted(busy)[0])
        pid = client.run(os.getpid, workers=[victim])[victim]
        os.kill(pid, signal.SIGKILL)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert _rows(out) == _rows(reference)
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()


def test_a_candidate_past_its_time_limit_is_recorded(tmp_path):
    study = _study(tmp_path, 'base = "pickup.toml"\nsampler = "grid"\nbudget = 1\ntime_limit = 0.1\n'
                             '[vary]\n"linkage.l1" = { values = [66.5] }\n')
    out = tmp_path / "out"
    assert main(["explore", str(study), "--out", str(out), "--workers", "1", "-q"]) == 1
    row = json.loads(_rows(out)[1])            # built in 15 ms, swept in about 1 s: stopped in the sweep
    assert row["stage"] == "time limit" and "time limit of 0.1 s" in row["error"] and not row["feasible"]
    assert "time limit,over the time limit of 0.1 s" in (out / "results.csv").read_text()


def test_a_folder_of_other_files_and_a_bad_address_are_refused(tmp_path, capsys):
    study = _study(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.json").write_text("{}")
    assert main(["explore", str(study), "--out", str(out), "-q"]) == 2
    assert "not a study's" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["report.json"]
    with pytest.raises(SystemExit) as exc:
        main(["explore", str(study), "--scheduler", "127.0.0.1:8786"])
    assert exc.value.code == 2 and "tcp://host:port" in capsys.readouterr().err
