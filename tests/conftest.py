"""Shared fixtures: the bundled templates and their generated outputs, made once for the whole run."""

from __future__ import annotations

import fcntl
import json
import os
import shutil
from collections.abc import Callable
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


def pytest_configure(config) -> None:
    """Under pytest-xdist, each worker (and what it starts: sweeps, servers, studies) runs on its
    own share of the cores, as geomgen on a machine that size would: a sweep then sizes its pool
    to the worker's share (``pipeline.sweep_workers``) instead of every test's sweep starting a
    pool as wide as the machine, all at once.  Tests that pass ``workers=2`` still get two."""
    worker, count = os.environ.get("PYTEST_XDIST_WORKER", ""), int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    if not worker.startswith("gw") or count < 2 or not hasattr(os, "sched_setaffinity"):
        return
    cores = sorted(os.sched_getaffinity(0))
    share = max(1, len(cores) // count)
    first = (int(worker[2:]) * share) % len(cores)
    os.sched_setaffinity(0, set(cores[first:first + share]))


def shared_output(tmp_path_factory, name: str, make: Callable[[Path], object]) -> Path:
    """The folder ``make(folder)`` fills, made once for the whole run: pytest-xdist's workers share
    it (the first to ask makes it under a lock, the others wait and read it).  Tests only read it."""
    root = tmp_path_factory.getbasetemp()
    if "PYTEST_XDIST_WORKER" in os.environ:
        root = root.parent                          # the folder every worker's base folder is in
    folder, done = root / f"shared-{name}", root / f"shared-{name}.done"
    with open(root / f"shared-{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.exists():
            shutil.rmtree(folder, ignore_errors=True)
            folder.mkdir()
            make(folder)
            done.touch()
    return folder


@pytest.fixture(scope="session")
def seedmeter_out(tmp_path_factory, seedmeter_toml) -> Path:
    """The seed-meter template generated once into a temporary folder."""
    return shared_output(tmp_path_factory, "seedmeter",
                         lambda f: run(seedmeter_toml, f / "seedmeter", step_deg=SWEEP_STEP)) / "seedmeter"


@pytest.fixture(scope="session")
def seedmeter_report(seedmeter_out) -> dict:
    return json.loads((seedmeter_out / "report.json").read_text())


@pytest.fixture(scope="session")
def planter_out(tmp_path_factory) -> Path:
    """The planter template generated once (coarse sweep) into a temporary folder."""
    return shared_output(tmp_path_factory, "planter",
                         lambda f: run(TEMPLATES / "planter.toml", f / "planter", step_deg=10.0)) / "planter"


@pytest.fixture(scope="session")
def pickup_out(tmp_path_factory) -> Path:
    """The pick-up template generated once (coarse sweep) into a temporary folder."""
    return shared_output(tmp_path_factory, "pickup",
                         lambda f: run(TEMPLATES / "pickup.toml", f / "pickup", step_deg=10.0)) / "pickup"


@pytest.fixture(scope="session")
def pickup_checked(tmp_path_factory) -> Path:
    """``geomgen check`` of the pick-up template (its own sweep step), made once: a previous
    output to copy where a test needs one."""
    return shared_output(tmp_path_factory, "pickup-check",
                         lambda f: run(TEMPLATES / "pickup.toml", f / "pickup", report_only=True)) / "pickup"


def assert_only_strength_fails(report: dict) -> None:
    """The planter's template exits 1 only for its strength rows (README, "Loads and strength"):
    its sweep is clear, and each failure is a strength row below its minimum."""
    assert report["interference"]["collides"] is False
    bad = [(r["part"], r["check"]) for r in report["strength"] if not r["ok"]]
    assert bad and report["failures"]
    assert all(any(f.startswith(f"{part}: {check} ") for part, check in bad) for f in report["failures"])


CHROMIUM = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (apt-get install chromium)")
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--use-gl=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--no-first-run"])
        yield b
        b.close()


class Server:
    """A ``geomgen serve`` process on a free port: its base URL, token, folder and process."""

    def __init__(self, params: Path, token: str = "test-token-0123") -> None:
        import subprocess
        import sys
        self.folder, self.token = params.parent, token
        self.proc = subprocess.Popen([sys.executable, "-m", "geomgen", "serve", str(params), "--port", "0",
                                      "--token", token, "--no-browser"], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, cwd=params.parent)
        assert self.proc.stdout is not None
        self.first_line = self.proc.stdout.readline().rstrip("\n")
        if not self.first_line.startswith("serving "):
            self.proc.kill()
            raise RuntimeError(f"geomgen serve did not start: {self.first_line!r} {self.proc.stderr.read()}")
        self.url = self.first_line.split(" ", 1)[1]
        self.base = self.url.split("/?token=")[0]
        self.port = int(self.base.rsplit(":", 1)[1])

    def request(self, method: str, path: str, body=None, *, token: str | None = None, raw: bytes | None = None,
                headers: dict | None = None, timeout: float = 60.0):
        """(status, parsed JSON or bytes) of one request."""
        import urllib.error
        import urllib.request
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        h = {"Authorization": f"Bearer {self.token if token is None else token}", "Content-Type": "application/json"}
        h.update(headers or {})
        req = urllib.request.Request(self.base + path, data=data, method=method, headers=h)
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                status, content, kind = r.status, r.read(), r.headers.get("content-type", "")
        except urllib.error.HTTPError as exc:
            status, content, kind = exc.code, exc.read(), exc.headers.get("content-type", "")
        return status, (json.loads(content) if "json" in kind else content)

    def stop(self, sig=None) -> int:
        """Stop it with SIGTERM (or ``sig``); its exit status.  It must stop, not within a time:
        stopped while its workers warm, it waits for their first evaluation, which a loaded CI
        machine can stretch past 5 s (the bound here only keeps a hung server from hanging the suite)."""
        import signal
        if self.proc.poll() is None:
            self.proc.send_signal(sig or signal.SIGTERM)
        return self.proc.wait(timeout=60)


@pytest.fixture(scope="module")
def planter_server(tmp_path_factory):
    """``geomgen serve`` on a copy of the planter template in a folder of its own."""
    folder = tmp_path_factory.mktemp("serve")
    params = folder / "planter.toml"
    params.write_text((TEMPLATES / "planter.toml").read_text(encoding="utf-8"), encoding="utf-8")
    server = Server(params)
    yield server
    assert server.stop() == 0
