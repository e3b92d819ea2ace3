"""Load on ``geomgen serve``: 16 concurrent clients, 20 evaluate requests each, against one server.

For each template it starts ``geomgen serve --port 0``, waits for its first line, and has 16
threads send 20 ``POST /api/evaluate`` each.  Every request carries a parameter set of its own
(one key nudged by a different small amount), so that no answer can be a repeat of another:
what a designer dragging a value sends.  It prints the p50, p95 and largest latency, how many
answers were 200, and, as the baseline measured in the same run, one ``geomgen.api.evaluate``
in this process with no server and no concurrency.

    .venv/bin/python benchmarks/serve.py [planter pickup seedmeter]
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import threading
import time
import tomllib
import urllib.error
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLIENTS, REQUESTS = 16, 20
NUDGE = {"planter": ("arm", "L4", 145.0), "pickup": ("linkage", "l5", None), "seedmeter": ("needles", "L", None)}
"""The key each request nudges, per template (None: start from the template's value)."""


def _start(template: Path) -> tuple[subprocess.Popen, str, str]:
    proc = subprocess.Popen([sys.executable, "-m", "geomgen", "serve", str(template), "--port", "0",
                             "--no-browser"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=ROOT)
    assert proc.stdout is not None
    line = proc.stdout.readline().strip()
    url = line.split(" ", 1)[1]
    base, token = url.split("/?token=")
    return proc, base, token


def _post(base: str, token: str, body: dict) -> tuple[int, float]:
    req = urllib.request.Request(base + "/api/evaluate", data=json.dumps(body).encode(), method="POST",
                                 headers={"Authorization": f"Bearer {token}", "Content-Type": "application/json"})
    t0 = time.perf_counter()
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            r.read()
            status = r.status
    except urllib.error.HTTPError as exc:
        status = exc.code
    return status, time.perf_counter() - t0


def run(name: str, clients: int = CLIENTS) -> dict:
    """The figures for one template with ``clients`` concurrent clients."""
    from geomgen import api
    template = ROOT / "templates" / f"{name}.toml"
    data = tomllib.loads(template.read_text(encoding="utf-8"))
    table, key, start = NUDGE[name]
    start = data[table][key] if start is None else start
    params = api.load(template)
    api.evaluate(params)
    t0 = time.perf_counter()
    for _ in range(5):
        api.evaluate(params)
    baseline = (time.perf_counter() - t0) / 5
    proc, base, token = _start(template)
    try:
        _post(base, token, {"params": data})         # the server is up
        times: list[float] = []
        codes: list[int] = []
        lock = threading.Lock()

        def client(c: int) -> None:
            for r in range(REQUESTS):
                body = json.loads(json.dumps(data))
                body[table][key] = start * (1.0 + 1e-4 * (c * REQUESTS + r + 1))
                status, dt = _post(base, token, {"params": body})
                with lock:
                    codes.append(status)
                    times.append(dt)
        threads = [threading.Thread(target=client, args=(c,)) for c in range(clients)]
        wall = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        wall = time.perf_counter() - wall
    finally:
        proc.terminate()
        proc.wait(10)
    q = statistics.quantiles(times, n=100)
    return {"template": name, "clients": clients, "requests": len(times), "ok": codes.count(200),
            "p50_ms": 1000 * q[49], "p95_ms": 1000 * q[94], "max_ms": 1000 * max(times), "per_s": len(times) / wall,
            "baseline_ms": 1000 * baseline}


def main(argv: list[str]) -> None:
    names = argv or ["planter", "pickup", "seedmeter"]
    print(f"{REQUESTS} evaluate requests per client, each a parameter set of its own; 16 clients at once, "
          "then one alone (a designer at the page)")
    print(f"{'template':<10} {'clients':>7} {'200s':>9} {'p50 ms':>8} {'p95 ms':>8} {'max ms':>8} {'req/s':>7} "
          f"{'1 evaluate ms':>14} {'p95/1':>6}")
    for name in names:
        for clients in (CLIENTS, 1):
            _row(run(name, clients))


def _row(r: dict) -> None:
    print(f"{r['template']:<10} {r['clients']:>7} {r['ok']:>4}/{r['requests']:<4} {r['p50_ms']:>8.0f} "
          f"{r['p95_ms']:>8.0f} "
              f"{r['max_ms']:>8.0f} {r['per_s']:>7.1f} {r['baseline_ms']:>14.0f} "
              f"{r['p95_ms'] / r['baseline_ms']:>6.1f}")


if __name__ == "__main__":
    main(sys.argv[1:])
