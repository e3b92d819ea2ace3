"""Cam motion laws and disc-cam synthesis for a translating roller follower.

A law maps the normalised time u in [0, 1] of a rise to the normalised lift and its
first two derivatives (per unit u).  A cycle is closed dwell, rise, open dwell,
return, each over a phase range.  The cam turns about the follower's axis line
(radial, zero offset); the pitch curve is the roller centre's path in the cam frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LAWS = ("cycloidal", "poly345", "modified_sine")


def law(name: str, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normalised lift y(u), y'(u), y''(u) of a rise, u in [0, 1] (clipped).

    Args:
        name: ``cycloidal``, ``poly345`` or ``modified_sine``.
        u: (n,) normalised time.

    Raises:
        ValueError: unknown law.
    """
    u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
    tp = 2.0 * np.pi
    if name == "cycloidal":
        return u - np.sin(tp * u) / tp, 1.0 - np.cos(tp * u), tp * np.sin(tp * u)
    if name == "poly345":
        return (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5, 30 * u ** 2 - 60 * u ** 3 + 30 * u ** 4,
                60 * u - 180 * u ** 2 + 120 * u ** 3)
    if name == "modified_sine":
        # Ott's modified sine: quarter sine of period 1/2 on [0, 1/8] and [7/8, 1], cycloid-like between
        k = 1.0 / (4.0 + np.pi)
        y, v, a = np.empty_like(u), np.empty_like(u), np.empty_like(u)
        m1, m3 = u <= 0.125, u >= 0.875
        m2 = ~(m1 | m3)
        x = u[m1]
        y[m1] = k * (np.pi * x - 0.25 * np.sin(4 * np.pi * x))
        v[m1] = k * np.pi * (1 - np.cos(4 * np.pi * x))
        a[m1] = k * 4 * np.pi ** 2 * np.sin(4 * np.pi * x)
        x = u[m2]
        y[m2] = k * (2.0 + np.pi * x - 9.0 / 4.0 * np.sin(np.pi / 3.0 * (1.0 + 4.0 * x)))
        v[m2] = k * (np.pi - 3.0 * np.pi * np.cos(np.pi / 3.0 * (1.0 + 4.0 * x)))
        a[m2] = k * 4.0 * np.pi ** 2 * np.sin(np.pi / 3.0 * (1.0 + 4.0 * x))
        x = u[m3]
        y[m3] = k * (4.0 + np.pi * x - 0.25 * np.sin(4 * np.pi * x))
        v[m3] = k * np.pi * (1 - np.cos(4 * np.pi * x))
        a[m3] = k * 4 * np.pi ** 2 * np.sin(4 * np.pi * x)
        return y, v, a
    raise ValueError(f"unknown cam law {name!r}; allowed: {', '.join(LAWS)}")


@dataclass(frozen=True)
class CamCycle:
    """Dwell-rise-dwell-return over one turn (deg): rise from ``rise_start`` for ``rise``,
    open dwell ``open_dwell``, return ``ret``; closed dwell for the rest."""

    law: str
    rise_start: float
    rise: float
    open_dwell: float
    ret: float
    stroke: float

    def __post_init__(self) -> None:
        if self.rise + self.open_dwell + self.ret > 360.0 + 1e-9:
            raise ValueError("rise, open dwell and return take more than one turn")
        if self.law not in LAWS:
            raise ValueError(f"unknown cam law {self.law!r}")


def lift(cycle: CamCycle, phase_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Follower lift h (mm), dh/dphi (mm/rad) and d2h/dphi2 (mm/rad^2) at each phase (deg)."""
    p = (np.asarray(phase_deg, dtype=float) - cycle.rise_start) % 360.0
    h = np.zeros_like(p)
    v = np.zeros_like(p)
    a = np.zeros_like(p)
    r1 = p < cycle.rise
    y, y1, y2 = law(cycle.law, p[r1] / cycle.rise)
    s = cycle.stroke
    br = np.radians(cycle.rise)
    h[r1], v[r1], a[r1] = s * y, s * y1 / br, s * y2 / br ** 2
    d = (p >= cycle.rise) & (p < cycle.rise + cycle.open_dwell)
    h[d] = s
    t0 = cycle.rise + cycle.open_dwell
    r2 = (p >= t0) & (p < t0 + cycle.ret)
    y, y1, y2 = law(cycle.law, (p[r2] - t0) / cycle.ret)
    bt = np.radians(cycle.ret)
    h[r2], v[r2], a[r2] = s * (1 - y), -s * y1 / bt, -s * y2 / bt ** 2
    return h, v, a


@dataclass(frozen=True)
class CamProfile:
    """A synthesised disc cam.

    Attributes:
        phase_deg: (n,) phases sampled.
        pitch: (n, 2) roller-centre path in the cam frame, mm.
        working: (n, 2) the cam's working profile (the pitch curve offset inward by the
            roller radius), mm.
        pressure_angle_deg: (n,) pressure angle.
        pitch_curvature_radius: (n,) signed radius of curvature of the pitch curve, mm
            (positive convex).
        min_convex_working_radius: smallest convex radius of the working profile, mm.
        undercut: the convex pitch radius drops to the roller radius or below somewhere.
        max_pressure_angle_deg: the largest pressure angle.
    """

    phase_deg: np.ndarray
    pitch: np.ndarray
    working: np.ndarray
    pressure_angle_deg: np.ndarray
    pitch_curvature_radius: np.ndarray
    min_convex_working_radius: float
    undercut: bool
    max_pressure_angle_deg: float


def synthesise(cycle: CamCycle, base_radius: float, roller_radius: float, *,
               step_deg: float = 0.25, direction: float = -1.0) -> CamProfile:
    """Synthesise a disc cam for a radial translating roller follower.

    Args:
        cycle: the lift law.
        base_radius: pitch base radius (roller centre distance at zero lift), mm.
        roller_radius: roller radius, mm.
        step_deg: sampling step, deg.
        direction: the cam's turn relative to the follower, +1 counter-clockwise, -1 clockwise.

    Returns:
        The profile; the follower's line is the cam frame's +x axis at phase 0.
    """
    ph = np.arange(0.0, 360.0, step_deg)
    h, v, a = lift(cycle, ph)
    r = base_radius + h
    # the follower line at angle -direction * phase in the cam frame
    th = -direction * np.radians(ph)
    # derivatives with respect to th: d/dth = -direction * d/dphi
    r1 = -direction * v
    r2 = a
    pitch = np.column_stack([r * np.cos(th), r * np.sin(th)])
    pressure = np.degrees(np.arctan2(np.abs(v), r))
    rho = (r ** 2 + r1 ** 2) ** 1.5 / (r ** 2 + 2 * r1 ** 2 - r * r2)
    # inward normal of the pitch curve (polar form)
    tx = r1 * np.cos(th) - r * np.sin(th)
    ty = r1 * np.sin(th) + r * np.cos(th)
    n = np.hypot(tx, ty)
    inward = np.column_stack([ty, -tx]) / n[:, None] * np.sign(-direction if direction else 1.0)
    # choose the normal that points toward the cam centre
    flip = np.einsum("ij,ij->i", inward, pitch) > 0
    inward[flip] *= -1
    working = pitch + roller_radius * inward
    convex = rho > 0
    min_convex = float(np.min(rho[convex]) - roller_radius) if convex.any() else float("inf")
    return CamProfile(ph, pitch, working, pressure, rho, min_convex,
                      bool(convex.any() and np.min(rho[convex]) <= roller_radius),
                      float(pressure.max()))
