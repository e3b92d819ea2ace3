"""Bend allowance and setbacks of a sheet bent about a straight line.

The neutral surface of a bend lies K t out from the inside surface (K the K-factor,
0 <= K <= 0.5), so the length of sheet a bend takes up, flat, is its arc there:
BA = theta (r + K t), theta in radians, r the inside radius.  The outside setback of a
bend of theta is OSSB = (r + t) tan(theta / 2): a leg measured to the outside of the
formed part gives that much less flat (Machinery's Handbook, "Sheet metal"; DIN 6935).
"""

from __future__ import annotations

import math


def _check(inside_radius: float, thickness: float, k: float) -> None:
    if inside_radius < 0.0:
        raise ValueError(f"inside bend radius {inside_radius} mm: must be >= 0")
    if thickness <= 0.0:
        raise ValueError(f"sheet thickness {thickness} mm: must be > 0")
    if not 0.0 <= k <= 0.5:
        raise ValueError(f"K-factor {k}: must be in [0, 0.5]")


def bend_allowance(angle_deg: float, *, inside_radius: float, thickness: float, k: float) -> float:
    """BA (mm): the flat length of a bend of ``angle_deg`` (0..180) about ``inside_radius``
    (mm) in a sheet ``thickness`` (mm) thick, K-factor ``k``.

    Raises:
        ValueError: an argument is out of range.
    """
    _check(inside_radius, thickness, k)
    if not 0.0 < angle_deg <= 180.0:
        raise ValueError(f"bend angle {angle_deg} deg: must be in (0, 180]")
    return math.radians(angle_deg) * (inside_radius + k * thickness)


def outside_setback(angle_deg: float, *, inside_radius: float, thickness: float) -> float:
    """OSSB (mm) = (r + t) tan(theta / 2) of a bend of ``angle_deg`` (0..180, exclusive of 180).

    Raises:
        ValueError: an argument is out of range.
    """
    _check(inside_radius, thickness, 0.0)
    if not 0.0 < angle_deg < 180.0:
        raise ValueError(f"bend angle {angle_deg} deg: must be in (0, 180)")
    return (inside_radius + thickness) * math.tan(math.radians(angle_deg) / 2.0)


def neutral_radius(radius: float, *, thickness: float, k: float, inside: bool = True) -> float:
    """The radius (mm) of the neutral surface of a sheet rolled to ``radius`` (mm): K t out
    from the inside surface, the inside being at ``radius`` if ``inside`` else ``radius - t``.

    Raises:
        ValueError: an argument is out of range.
    """
    _check(0.0, thickness, k)
    r_in = radius if inside else radius - thickness
    if r_in < 0.0:
        raise ValueError(f"radius {radius} mm is less than the {thickness} mm sheet")
    return r_in + k * thickness
