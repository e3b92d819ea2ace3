"""Does a plug dropped from the feeding tube land in the funnel?

The tube is fixed to the machine; the plug leaves it with the machine's forward speed, so
in the machine frame it has no horizontal speed and falls straight down from the tube's
exit, y(t) = y0 - g t^2 / 2, whatever the plant spacing.  Meanwhile the funnel moves with
its arm.  The plug's centre crosses the plane of the funnel's inlet at the first time its
height falls to the inlet's; there its horizontal offset from the funnel's axis, against
the inlet's radius less the plug's, is the margin (seed 000's field trial lost plugs that
fell outside the duckbill).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
from scipy.optimize import brentq

G_MM_S2 = 9810.0
"""Gravity, mm/s^2."""
SCAN_DEG = 0.5
"""Phase step at which the first crossing is bracketed, deg."""


def catch(*, exit_xy: tuple[float, float], release_deg: float, omega: float,
          inlet_at: Callable[[np.ndarray], np.ndarray], inlet_radius: float, plug_radius: float,
          horizon_deg: float = 180.0) -> dict[str, float | bool | None]:
    """Where a plug released at ``release_deg`` crosses the funnel's inlet plane.

    Args:
        exit_xy: the tube's exit (x, y) in the machine frame, mm: the plug's centre at release.
        release_deg: the carrier phase at release, deg.  omega: the carrier's speed, rad/s.
        inlet_at: the inlet's centre (n, 2) (x, y) in the machine frame, mm, at carrier phases (n,), deg.
        inlet_radius, plug_radius: mm.
        horizon_deg: how far past the release the crossing is looked for, deg.

    Returns:
        ``fall_time_s``, ``crossing_phase_deg``, ``offset_mm`` (plug centre from the funnel's
        axis, along x), ``margin_mm`` (inlet radius - plug radius - offset), ``caught``; the
        figures None and ``caught`` False when the plug never reaches the inlet's plane.

    Raises:
        ValueError: omega or a radius is not positive.
    """
    if omega <= 0.0 or inlet_radius <= 0.0 or plug_radius <= 0.0:
        raise ValueError("omega and the radii must be positive")
    x0, y0 = exit_xy
    deg_per_s = math.degrees(omega)

    def gap(t: float) -> float:
        """The plug's centre height above the inlet's plane at time t (s) after release, mm."""
        return y0 - 0.5 * G_MM_S2 * t * t - float(inlet_at(np.array([release_deg + deg_per_s * t]))[0, 1])

    ts = np.arange(0.0, horizon_deg / deg_per_s, SCAN_DEG / deg_per_s)
    gaps = y0 - 0.5 * G_MM_S2 * ts * ts - inlet_at(release_deg + deg_per_s * ts)[:, 1]   # the scan, at once
    if gaps[0] <= 0.0:
        return {"fall_time_s": None, "crossing_phase_deg": None, "offset_mm": None, "margin_mm": None,
                "caught": False}
    below = np.flatnonzero(gaps <= 0.0)
    if len(below) == 0:
        return {"fall_time_s": None, "crossing_phase_deg": None, "offset_mm": None, "margin_mm": None,
                "caught": False}
    i = int(below[0])
    t = float(brentq(gap, float(ts[i - 1]), float(ts[i]), xtol=1e-12))
    phase = release_deg + deg_per_s * t
    offset = abs(x0 - float(inlet_at(np.array([phase]))[0, 0]))
    margin = inlet_radius - plug_radius - offset
    return {"fall_time_s": t, "crossing_phase_deg": phase % 360.0, "offset_mm": offset, "margin_mm": margin,
            "caught": bool(margin > 0.0)}
