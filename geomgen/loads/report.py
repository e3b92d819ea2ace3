"""What report.json holds of the loads: ``metrics.drive``, each joint's peak load, each part's mass."""

from __future__ import annotations

import numpy as np

from geomgen.loads.analysis import LoadResult
from geomgen.loads.links import Link, slide_direction



def _trapz(y: np.ndarray, t: np.ndarray) -> float:
    """The trapezoidal integral of y (n,) over t (n,)."""
    return float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2.0)


def _axis(res: LoadResult, ln: Link) -> np.ndarray:
    """(n, 2) unit axis of a linear actuator: from its barrel's origin to its rod's (its push)."""
    a = res.kin.position(ln.a, (0.0, 0.0))
    b = res.kin.position(ln.b, (0.0, 0.0))
    d = b - a
    n = np.linalg.norm(d, axis=1, keepdims=True)
    if float(n.min()) > 1e-6:
        return d / n
    return slide_direction(res.kin, ln.a, (ln.b, (0.0, 0.0)))       # its origin on the barrel's: its path


def drive_series(res: LoadResult, i: int) -> np.ndarray:
    """(n,) a drive link's torque (N m, on its driven part) or axial force (N, pushing the rod out)."""
    ln, w = res.model.links[i], res.wrench[i]
    if ln.kind == "torque":
        return w[:, 2]
    return np.einsum("ni,ni->n", w[:, :2], _axis(res, ln))


def _rms(x: np.ndarray, t: np.ndarray) -> float:
    """Root mean square over the cycle by the trapezoidal rule."""
    return float(np.sqrt(_trapz(x ** 2, t) / (t[-1] - t[0]))) if t[-1] > t[0] else float(np.abs(x).max())


def drive_metrics(res: LoadResult) -> dict:
    """``metrics.drive``: the input, one sample per USD time code of its torque or force and of
    the power all drives put in, and their peaks."""
    m = res.model
    i = res.link(m.drive)[0]
    series = drive_series(res, i)
    t = res.kin.time_s
    key = "torque_Nm" if m.unit == "torque" else "force_N"
    peak = "peak_torque_Nm" if m.unit == "torque" else "peak_force_N"
    rms = "rms_torque_Nm" if m.unit == "torque" else "rms_force_N"
    power = res.drive_power
    out = {
        "input": {"part": m.drive_part, "link": m.drive, "axis": m.axis},
        "ideal": res.ideal,
        "time_s": [float(v) for v in t], "phase_deg": [float(v) for v in res.kin.phases_deg],
        key: [float(v) for v in series], "power_W": [float(v) for v in power],
        peak: float(np.abs(series).max()), rms: _rms(series, t),
        "peak_power_W": float(np.abs(power).max()),
        "mean_power_W": float(_trapz(power, t) / (t[-1] - t[0])),
        "balance_residual": res.residual,
        "notes": list(m.notes),
    }
    others = [j for j, ln in enumerate(m.links) if ln.drive and j != i]
    if others:
        out["other_actuators"] = [{"link": m.links[j].name, "peak_force_N": float(np.abs(drive_series(res, j)).max()),
                                   "peak_power_W": float(np.abs(res.power[j]).max())} for j in others]
    return out


def joint_peaks(res: LoadResult) -> dict[str, tuple[float, float]]:
    """joint or link name -> (its peak force N, the phase deg where it occurs), over its links
    (a shaft in two carriers is one joint)."""
    out: dict[str, tuple[float, float]] = {}
    for ln, w in zip(res.model.links, res.wrench):
        f = np.linalg.norm(w[:, :2], axis=1)
        k = int(np.argmax(f))
        if ln.name not in out or f[k] > out[ln.name][0]:
            out[ln.name] = (float(f[k]), float(res.kin.phases_deg[k]))
    return out
